//! Seed eq 16, the exponential damper law `F(v) = A e^(-k v) + B e^(q v)`, and its
//! Levenberg-Marquardt fit to measured damper data (`ridelab fit-damper`).

use super::DamperSpec;
use crate::foundation::error::{Error, Result};
use serde::Serialize;
use std::path::Path;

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
}

impl ExponentialFit {
    /// The fitted curve as a damper spec.
    pub fn spec(&self) -> DamperSpec {
        DamperSpec::Exponential { a_n: self.a_n, k_s_per_m: self.k_s_per_m, b_n: self.b_n, q_s_per_m: self.q_s_per_m }
    }

    /// Fitted force (N) at velocity `v_m_s`.
    pub fn force_n(&self, v_m_s: f64) -> f64 {
        self.a_n * (-self.k_s_per_m * v_m_s).exp() + self.b_n * (self.q_s_per_m * v_m_s).exp()
    }
}

/// Least-squares problem of eq 16 for Levenberg-Marquardt.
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
        let (a, k, b, q) = (self.p[0], self.p[1], self.p[2], self.p[3]);
        let r = self.v.iter().zip(&self.f).map(|(&v, &f)| a * (-k * v).exp() + b * (q * v).exp() - f);
        let r = nalgebra::DVector::from_iterator(self.v.len(), r);
        r.iter().all(|x| x.is_finite()).then_some(r)
    }

    fn jacobian(&self) -> Option<nalgebra::OMatrix<f64, nalgebra::Dyn, nalgebra::U4>> {
        let (a, k, b, q) = (self.p[0], self.p[1], self.p[2], self.p[3]);
        let mut j = nalgebra::OMatrix::<f64, nalgebra::Dyn, nalgebra::U4>::zeros(self.v.len());
        for (i, &v) in self.v.iter().enumerate() {
            let ek = (-k * v).exp();
            let eq = (q * v).exp();
            j[(i, 0)] = ek;
            j[(i, 1)] = -a * v * ek;
            j[(i, 2)] = eq;
            j[(i, 3)] = b * v * eq;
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
/// The start is the best of a grid of exponent pairs (k, q), for each of which (A, B) follow from
/// linear least squares; LM then refines all four parameters together.
pub fn fit_exponential_damper(file: &Path, v_m_s: &[f64], f_n: &[f64]) -> Result<ExponentialFit> {
    if v_m_s.len() < 5 {
        return Err(Error::input(file, "rows", "need at least 5 points to fit 4 parameters"));
    }
    let v_span = v_m_s.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if v_span <= 0.0 {
        return Err(Error::input(file, "v_m_s", "velocities are all zero"));
    }
    let mut best: Option<(f64, [f64; 4])> = None;
    let grid: Vec<f64> = (-12..=12).map(|i| i as f64 * 0.5 / v_span).filter(|x| *x != 0.0).collect();
    for &k in &grid {
        for &q in &grid {
            if let Some((a, b, sse)) = linear_amplitudes(v_m_s, f_n, k, q)
                && best.is_none_or(|(s, _)| sse < s)
            {
                best = Some((sse, [a, k, b, q]));
            }
        }
    }
    let (_, p0) = best.ok_or_else(|| Error::input(file, "f_n", "no start point gives a finite fit"))?;
    let problem = Eq16Problem { v: v_m_s.to_vec(), f: f_n.to_vec(), p: nalgebra::Vector4::from(p0) };
    let (solved, _report) = levenberg_marquardt::LevenbergMarquardt::new().minimize(problem);
    let mut p = [solved.p[0], solved.p[1], solved.p[2], solved.p[3]];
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
    };
    let n = f_n.len() as f64;
    let mean = f_n.iter().sum::<f64>() / n;
    let ss_tot: f64 = f_n.iter().map(|f| (f - mean).powi(2)).sum();
    let errors: Vec<f64> = v_m_s.iter().zip(f_n).map(|(&v, &f)| fit.force_n(v) - f).collect();
    let ss_res: f64 = errors.iter().map(|e| e * e).sum();
    Ok(ExponentialFit {
        r_squared: 1.0 - ss_res / ss_tot,
        max_abs_error_n: errors.iter().fold(0.0, |m, e| m.max(e.abs())),
        rms_error_n: (ss_res / n).sqrt(),
        ..fit
    })
}
