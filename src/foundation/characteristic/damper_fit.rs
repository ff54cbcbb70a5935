//! Seed eq 16, the exponential damper law `F(v) = A e^(-k v) + B e^(q v)`, and its
//! Levenberg-Marquardt fit to measured damper data (`ridelab fit-damper`).

use super::DamperSpec;
use crate::foundation::error::{Error, Result};
use serde::Serialize;

/// Result of fitting seed eq 16 to a measured damper curve.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ExponentialFit {
    /// A (N).
    pub a_n: f64,
    /// k (s/m).
    pub k_s_per_m: f64,
    /// B (N).
    pub b_n: f64,
    /// q (s/m).
    pub q_s_per_m: f64,
    /// Coefficient of determination of the fit.
    pub r_squared: f64,
    /// Largest |F_fit - F_data| (N).
    pub max_abs_error_n: f64,
    /// RMS of F_fit - F_data (N).
    pub rms_error_n: f64,
    /// Conditioning: `max(|A|, |B|)` over the largest measured |F|. Far above 1 the two terms
    /// cancel each other (k and q near 0: the data are nearly linear in v), and the coefficients
    /// mean little on their own.
    pub cancellation: f64,
}

/// Above this [`ExponentialFit::cancellation`] the fit's terms cancel and a warning is due.
pub const CANCELLATION_WARNING: f64 = 20.0;

/// Below this R^2 eq 16 does not describe the data (a digressive damper, for example, which eq 16
/// with `k, q >= 0` cannot bend to) and a warning is due.
pub const R_SQUARED_WARNING: f64 = 0.99;

impl ExponentialFit {
    /// The fitted curve as a damper spec.
    pub fn spec(&self) -> DamperSpec {
        DamperSpec::Exponential { a_n: self.a_n, k_s_per_m: self.k_s_per_m, b_n: self.b_n, q_s_per_m: self.q_s_per_m }
    }

    /// What a user should know before using the fit: its terms cancel, or eq 16 does not
    /// describe the data.
    pub fn warnings(&self) -> Vec<String> {
        let mut w = Vec::new();
        if self.r_squared < R_SQUARED_WARNING {
            w.push(format!(
                "R^2 = {:.4} (max error {:.0} N): eq 16 with k, q >= 0 does not describe these data (a digressive damper cannot be written so); a damper table keeps the measured curve",
                self.r_squared, self.max_abs_error_n
            ));
        }
        if self.cancellation > CANCELLATION_WARNING {
            w.push(format!(
                "A and B are {:.0} times the largest measured force and cancel each other (k = {:.3}, q = {:.3} s/m): the fit is ill-conditioned",
                self.cancellation, self.k_s_per_m, self.q_s_per_m
            ));
        }
        w
    }

    /// Fitted force (N) at velocity `v_m_s`.
    pub fn force_n(&self, v_m_s: f64) -> f64 {
        self.a_n * (-self.k_s_per_m * v_m_s).exp() + self.b_n * (self.q_s_per_m * v_m_s).exp()
    }
}

/// Least-squares problem of eq 16 for Levenberg-Marquardt, in the parameters `(A, s, B, t)` with
/// `k = s^2`, `q = t^2`: the exponents keep the signs the form assumes.
struct Eq16Problem {
    v: Vec<f64>,
    f: Vec<f64>,
    p: nalgebra::Vector4<f64>,
}

impl levenberg_marquardt::LeastSquaresProblem<f64, nalgebra::Dyn, nalgebra::U4> for Eq16Problem {
    type ResidualStorage = nalgebra::VecStorage<f64, nalgebra::Dyn, nalgebra::U1>;
    type JacobianStorage = nalgebra::VecStorage<f64, nalgebra::Dyn, nalgebra::U4>;
    type ParameterStorage = nalgebra::ArrayStorage<f64, 4, 1>;

    fn set_params(&mut self, p: &nalgebra::Vector4<f64>) {
        self.p = *p;
    }

    fn params(&self) -> nalgebra::Vector4<f64> {
        self.p
    }

    fn residuals(&self) -> Option<nalgebra::DVector<f64>> {
        let (a, k, b, q) = (self.p[0], self.p[1] * self.p[1], self.p[2], self.p[3] * self.p[3]);
        let r = self.v.iter().zip(&self.f).map(|(&v, &f)| a * (-k * v).exp() + b * (q * v).exp() - f);
        let r = nalgebra::DVector::from_iterator(self.v.len(), r);
        r.iter().all(|x| x.is_finite()).then_some(r)
    }

    fn jacobian(&self) -> Option<nalgebra::OMatrix<f64, nalgebra::Dyn, nalgebra::U4>> {
        let (a, s, b, t) = (self.p[0], self.p[1], self.p[2], self.p[3]);
        let mut j = nalgebra::OMatrix::<f64, nalgebra::Dyn, nalgebra::U4>::zeros(self.v.len());
        for (i, &v) in self.v.iter().enumerate() {
            let ek = (-s * s * v).exp();
            let eq = (t * t * v).exp();
            j[(i, 0)] = ek;
            j[(i, 1)] = -2.0 * a * s * v * ek;
            j[(i, 2)] = eq;
            j[(i, 3)] = 2.0 * b * t * v * eq;
        }
        j.iter().all(|x| x.is_finite()).then_some(j)
    }
}

/// For fixed exponents (k, q) eq 16 is linear in (A, B): solves that 2x2 least-squares problem and
/// returns (A, B, sum of squared residuals).
fn linear_amplitudes(v: &[f64], f: &[f64], k: f64, q: f64) -> Option<(f64, f64, f64)> {
    let (mut s11, mut s12, mut s22, mut r1, mut r2) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (&vi, &fi) in v.iter().zip(f) {
        let e1 = (-k * vi).exp();
        let e2 = (q * vi).exp();
        s11 += e1 * e1;
        s12 += e1 * e2;
        s22 += e2 * e2;
        r1 += e1 * fi;
        r2 += e2 * fi;
    }
    let det = s11 * s22 - s12 * s12;
    if det.abs() < 1e-12 * s11 * s22 {
        return None;
    }
    let a = (r1 * s22 - r2 * s12) / det;
    let b = (s11 * r2 - s12 * r1) / det;
    let sse: f64 = v.iter().zip(f).map(|(&vi, &fi)| (a * (-k * vi).exp() + b * (q * vi).exp() - fi).powi(2)).sum();
    sse.is_finite().then_some((a, b, sse))
}

/// Fits seed eq 16, `F(v) = A e^(-k v) + B e^(q v)`, to damper data by Levenberg-Marquardt.
///
/// The start is the best of a grid of exponent pairs (k, q) > 0, for each of which (A, B) follow
/// from linear least squares; LM then refines all four parameters together with `k, q >= 0`.
/// Refused: equal forces (nothing to fit) and a fitted curve that does not oppose motion (the
/// check the vehicle file's damper gets). [`ExponentialFit::warnings`] says when the fit is
/// ill-conditioned or poor.
pub fn fit_exponential_damper(v_m_s: &[f64], f_n: &[f64]) -> Result<ExponentialFit> {
    if v_m_s.len() < 5 {
        return Err(Error::invalid("rows", "need at least 5 points to fit 4 parameters"));
    }
    let v_span = v_m_s.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if v_span <= 0.0 {
        return Err(Error::invalid("v_m_s", "velocities are all zero"));
    }
    let f_span = f_n.iter().fold(0.0f64, |m, f| m.max(f.abs()));
    let mean = f_n.iter().sum::<f64>() / f_n.len() as f64;
    if f_n.iter().all(|f| (f - mean).abs() <= 1e-12 * f_span.max(1e-300)) {
        return Err(Error::invalid("f_n", "forces are all equal: a damper with no damping, nothing to fit"));
    }
    let mut best: Option<(f64, [f64; 4])> = None;
    let grid: Vec<f64> = (1..=24).map(|i| i as f64 * 0.25 / v_span).collect();
    for &k in &grid {
        for &q in &grid {
            if let Some((a, b, sse)) = linear_amplitudes(v_m_s, f_n, k, q)
                && best.is_none_or(|(s, _)| sse < s)
            {
                best = Some((sse, [a, k, b, q]));
            }
        }
    }
    let (_, p0) = best.ok_or_else(|| Error::invalid("f_n", "no start point gives a finite fit"))?;
    let start = nalgebra::Vector4::new(p0[0], p0[1].sqrt(), p0[2], p0[3].sqrt());
    let problem = Eq16Problem { v: v_m_s.to_vec(), f: f_n.to_vec(), p: start };
    let (solved, _report) = levenberg_marquardt::LevenbergMarquardt::new().minimize(problem);
    let mut p = [solved.p[0], solved.p[1] * solved.p[1], solved.p[2], solved.p[3] * solved.p[3]];
    let sse = |p: &[f64; 4]| -> f64 {
        v_m_s.iter().zip(f_n).map(|(&v, &f)| (p[0] * (-p[1] * v).exp() + p[2] * (p[3] * v).exp() - f).powi(2)).sum()
    };
    if sse(&p).is_nan() || sse(&p) > sse(&p0) {
        p = p0;
    }
    let fit = ExponentialFit {
        a_n: p[0],
        k_s_per_m: p[1],
        b_n: p[2],
        q_s_per_m: p[3],
        r_squared: 0.0,
        max_abs_error_n: 0.0,
        rms_error_n: 0.0,
        cancellation: p[0].abs().max(p[2].abs()) / f_span,
    };
    let n = f_n.len() as f64;
    let ss_tot: f64 = f_n.iter().map(|f| (f - mean).powi(2)).sum();
    let errors: Vec<f64> = v_m_s.iter().zip(f_n).map(|(&v, &f)| fit.force_n(v) - f).collect();
    let ss_res: f64 = errors.iter().map(|e| e * e).sum();
    let fit = ExponentialFit {
        r_squared: 1.0 - ss_res / ss_tot,
        max_abs_error_n: errors.iter().fold(0.0, |m, e| m.max(e.abs())),
        rms_error_n: (ss_res / n).sqrt(),
        ..fit
    };
    super::Damper::from_spec("f_n", &fit.spec()).map_err(|e| {
        let why = match e {
            Error::Invalid { reason, .. } => reason,
            other => other.to_string(),
        };
        Error::invalid("f_n", format!("the fitted eq 16 curve is no damper: {why}; are the forces extension-positive?"))
    })?;
    Ok(fit)
}
