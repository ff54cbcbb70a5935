//! Suspension characteristics (force laws): springs, dampers, bump and rebound stops, and the
//! scaling of a base shape by one coefficient (seed eq 15, `F_opt(x) = C_opt F(x)`).
//!
//! Sign convention, used by every model in ridelab:
//! - suspension **compression** `x` (m) is positive when sprung and unsprung masses approach;
//!   spring compression is measured from the spring's free length;
//! - damper **velocity** `v` (m/s) is positive in **extension** (rebound), `v = -dx/dt`;
//! - spring force is positive when it pushes the masses apart; damper force is positive in
//!   extension, i.e. it resists extension by pulling the masses together.
//!
//! [`Strut::force_n`] combines them into the one force the models need: the force pushing the
//! masses apart, `F = C_k F_spring(x) + F_stops(x) - C_c F_damper(-dx/dt)`.

use crate::foundation::error::{Error, Result, check_positive};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// A tabulated curve `y(x)` with monotone piecewise-cubic (Fritsch-Carlson PCHIP) interpolation.
///
/// Extrapolation rule: beyond either end the curve continues as a straight line with the end
/// point's tangent, so force keeps rising at the last measured rate.
#[derive(Debug, Clone, PartialEq)]
pub struct MonotoneTable {
    x: Vec<f64>,
    y: Vec<f64>,
    /// Tangents dy/dx at the knots.
    m: Vec<f64>,
    /// Uniform grid over the knot range, each cell no wider than a quarter of the narrowest
    /// segment, so it meets at most two segments: finding the segment is O(1) (the hot path of
    /// every ride simulation).
    cells: Vec<Cell>,
    /// 1 / cell width.
    inv_cell: f64,
    /// End knots and tangents, for the linear extrapolation.
    ends: [(f64, f64, f64); 2],
}

/// One grid cell of a [`MonotoneTable`]: the cubic(s) of the segment(s) it meets, re-expressed in
/// the cell's own coordinate `u` in [0, 1), `y = q0 + q1 u + q2 u^2 + q3 u^3`; `hi` applies from
/// `u >= split` (a knot inside the cell; `split > 1` when there is none).
#[derive(Debug, Clone, PartialEq)]
struct Cell {
    split: f64,
    lo: [f64; 4],
    hi: [f64; 4],
}

impl MonotoneTable {
    /// Builds the table; `x` must be strictly increasing and `y` non-decreasing (a spring or damper
    /// whose force falls with deflection or velocity is not physical). `key` names the table in
    /// errors.
    pub fn new(file: &Path, key: &str, x: &[f64], y: &[f64]) -> Result<Self> {
        if x.len() != y.len() {
            return Err(Error::input(
                file,
                key,
                format!("the two columns differ in length ({} and {})", x.len(), y.len()),
            ));
        }
        if x.len() < 2 {
            return Err(Error::input(file, key, "a table needs at least two points"));
        }
        for (i, (&xi, &yi)) in x.iter().zip(y).enumerate() {
            if !xi.is_finite() || !yi.is_finite() {
                return Err(Error::input(file, format!("{key}[{i}]"), "values must be finite"));
            }
        }
        for i in 1..x.len() {
            if x[i] <= x[i - 1] {
                return Err(Error::input(
                    file,
                    format!("{key}[{i}]"),
                    format!("abscissae must increase strictly ({} after {})", x[i], x[i - 1]),
                ));
            }
            if y[i] < y[i - 1] {
                return Err(Error::input(
                    file,
                    format!("{key}[{i}]"),
                    format!("force must not decrease ({} after {}): not monotone", y[i], y[i - 1]),
                ));
            }
        }
        let n = x.len();
        let delta: Vec<f64> = (0..n - 1).map(|i| (y[i + 1] - y[i]) / (x[i + 1] - x[i])).collect();
        let mut m = vec![0.0; n];
        m[0] = delta[0];
        m[n - 1] = delta[n - 2];
        for i in 1..n - 1 {
            // Fritsch-Carlson: weighted harmonic mean of neighbouring secants, zero at extrema.
            if delta[i - 1] * delta[i] <= 0.0 {
                m[i] = 0.0;
            } else {
                let h0 = x[i] - x[i - 1];
                let h1 = x[i + 1] - x[i];
                let w1 = 2.0 * h1 + h0;
                let w2 = h1 + 2.0 * h0;
                m[i] = (w1 + w2) / (w1 / delta[i - 1] + w2 / delta[i]);
            }
        }
        // Segment i as a cubic in t = (x - x_i) / h_i (Hermite basis expanded).
        let segment = |i: usize| -> [f64; 4] {
            let h = x[i + 1] - x[i];
            let (y0, y1, m0, m1) = (y[i], y[i + 1], h * m[i], h * m[i + 1]);
            [y0, m0, 3.0 * (y1 - y0) - 2.0 * m0 - m1, 2.0 * (y0 - y1) + m0 + m1]
        };
        let span = x[n - 1] - x[0];
        let narrowest = (0..n - 1).map(|i| x[i + 1] - x[i]).fold(f64::INFINITY, f64::min);
        let count = ((4.0 * span / narrowest).ceil() as usize).clamp(1, 1 << 16);
        let width = span / count as f64;
        // Segment i's cubic in the coordinate u of a cell starting at xc: t = a + b u.
        let in_cell = |i: usize, xc: f64| -> [f64; 4] {
            let c = segment(i);
            let inv_h = 1.0 / (x[i + 1] - x[i]);
            let (a, b) = ((xc - x[i]) * inv_h, width * inv_h);
            [
                c[0] + a * (c[1] + a * (c[2] + a * c[3])),
                b * (c[1] + a * (2.0 * c[2] + 3.0 * a * c[3])),
                b * b * (c[2] + 3.0 * a * c[3]),
                b * b * b * c[3],
            ]
        };
        let cells = (0..count)
            .map(|k| {
                let xc = x[0] + k as f64 * width;
                let i = x.partition_point(|&xi| xi <= xc).clamp(1, n - 1) - 1;
                let lo = in_cell(i, xc);
                if i + 1 < n - 1 && x[i + 1] < xc + width {
                    Cell { split: (x[i + 1] - xc) / width, lo, hi: in_cell(i + 1, xc) }
                } else {
                    Cell { split: 2.0, hi: lo, lo }
                }
            })
            .collect();
        let ends = [(x[0], y[0], m[0]), (x[n - 1], y[n - 1], m[n - 1])];
        Ok(MonotoneTable { x: x.to_vec(), y: y.to_vec(), m, cells, inv_cell: 1.0 / width, ends })
    }

    /// Knot abscissae.
    pub fn x(&self) -> &[f64] {
        &self.x
    }

    /// Knot ordinates.
    pub fn y(&self) -> &[f64] {
        &self.y
    }

    /// Interpolated value at `x`.
    #[inline(always)]
    pub fn eval(&self, x: f64) -> f64 {
        let [(x0, y0, m0), (x1, y1, m1)] = self.ends;
        if x <= x0 {
            return y0 + m0 * (x - x0);
        }
        if x >= x1 {
            return y1 + m1 * (x - x1);
        }
        // x lies strictly inside the table here, so the i32 conversion cannot saturate.
        let s = (x - x0) * self.inv_cell;
        let k = (s as i32 as usize).min(self.cells.len() - 1);
        let cell = &self.cells[k];
        let u = s - k as f64;
        let q = if u >= cell.split { &cell.hi } else { &cell.lo };
        // Estrin's scheme: shorter dependency chain than Horner's.
        (q[0] + q[1] * u) + (q[2] + q[3] * u) * (u * u)
    }

    /// Slope dy/dx at `x` (one-sided at knots is not needed: PCHIP is C1).
    pub fn slope(&self, x: f64) -> f64 {
        let n = self.x.len();
        if x <= self.x[0] {
            return self.m[0];
        }
        if x >= self.x[n - 1] {
            return self.m[n - 1];
        }
        let i = self.x.partition_point(|&xi| xi <= x) - 1;
        let h = self.x[i + 1] - self.x[i];
        let t = (x - self.x[i]) / h;
        let t2 = t * t;
        let d00 = (6.0 * t2 - 6.0 * t) / h;
        let d10 = 3.0 * t2 - 4.0 * t + 1.0;
        let d01 = (-6.0 * t2 + 6.0 * t) / h;
        let d11 = 3.0 * t2 - 2.0 * t;
        d00 * self.y[i] + d10 * self.m[i] + d01 * self.y[i + 1] + d11 * self.m[i + 1]
    }
}

/// A spring as written in a vehicle file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum SpringSpec {
    /// Linear coil spring `F = k x`.
    Linear {
        /// Rate k (N/m).
        rate_n_per_m: f64,
    },
    /// Tabulated spring, e.g. a progressive leaf spring with a helper leaf (seed Fig. 7).
    Table {
        /// Compression from free length (m), strictly increasing.
        compression_m: Vec<f64>,
        /// Force (N) at each compression, non-decreasing.
        force_n: Vec<f64>,
    },
}

/// A damper as written in a vehicle file; velocity positive in extension.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum DamperSpec {
    /// Linear damper `F = c v`.
    Linear {
        /// Coefficient c (N s/m).
        coefficient_n_s_per_m: f64,
    },
    /// Seed eq 16: `F(v) = A e^(-k v) + B e^(q v)`.
    Exponential {
        /// A (N).
        a_n: f64,
        /// k (s/m).
        k_s_per_m: f64,
        /// B (N).
        b_n: f64,
        /// q (s/m).
        q_s_per_m: f64,
    },
    /// Tabulated damper curve.
    Table {
        /// Velocity (m/s, extension positive), strictly increasing.
        velocity_m_s: Vec<f64>,
        /// Force (N, extension positive), non-decreasing.
        force_n: Vec<f64>,
    },
}

/// A bump or rebound stop: an elastomer that stiffens progressively once the travel from the
/// design (static, base curves) position exceeds its clearance:
/// `F = k p + k3 p^3` for penetration `p > 0`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StopSpec {
    /// Free travel from the design ride position before the stop touches (m).
    pub clearance_m: f64,
    /// Initial rate k (N/m).
    pub rate_n_per_m: f64,
    /// Cubic stiffening k3 (N/m^3).
    #[serde(default)]
    pub cubic_n_per_m3: f64,
}

/// A spring ready to evaluate.
#[derive(Debug, Clone, PartialEq)]
pub enum Spring {
    /// `F = k x`.
    Linear(f64),
    /// Monotone table of compression (m) -> force (N).
    Table(MonotoneTable),
}

impl Spring {
    /// Checks the spec and builds the spring; `key` is the spec's key path for errors.
    pub fn from_spec(file: &Path, key: &str, spec: &SpringSpec) -> Result<Self> {
        match spec {
            SpringSpec::Linear { rate_n_per_m } => {
                Ok(Spring::Linear(check_positive(file, &format!("{key}.rate_n_per_m"), *rate_n_per_m)?))
            }
            SpringSpec::Table { compression_m, force_n } => {
                let t = MonotoneTable::new(file, &format!("{key}.force_n"), compression_m, force_n)?;
                if t.y()[t.y().len() - 1] <= t.y()[0] {
                    return Err(Error::input(file, format!("{key}.force_n"), "spring table has zero stiffness"));
                }
                Ok(Spring::Table(t))
            }
        }
    }

    /// Force (N) at compression `x_m` from free length (unscaled base shape).
    #[inline(always)]
    pub fn force_n(&self, x_m: f64) -> f64 {
        match self {
            Spring::Linear(k) => k * x_m,
            Spring::Table(t) => t.eval(x_m),
        }
    }

    /// Local rate dF/dx (N/m).
    pub fn rate_n_per_m(&self, x_m: f64) -> f64 {
        match self {
            Spring::Linear(k) => *k,
            Spring::Table(t) => t.slope(x_m),
        }
    }

    /// Compression (m) at which the (unscaled) spring carries `force_n`: the static ride position
    /// under a preload. Solved by bisection on the monotone curve.
    pub fn compression_for_force_m(&self, force_n: f64) -> f64 {
        match self {
            Spring::Linear(k) => force_n / k,
            Spring::Table(_) => {
                let (mut lo, mut hi) = (-1.0, 1.0);
                while self.force_n(hi) < force_n && hi < 1e3 {
                    hi *= 2.0;
                }
                while self.force_n(lo) > force_n && lo > -1e3 {
                    lo *= 2.0;
                }
                for _ in 0..200 {
                    let mid = 0.5 * (lo + hi);
                    if self.force_n(mid) < force_n {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                0.5 * (lo + hi)
            }
        }
    }
}

/// A damper ready to evaluate.
#[derive(Debug, Clone, PartialEq)]
pub enum Damper {
    /// `F = c v`.
    Linear(f64),
    /// Seed eq 16 with (A, k, B, q).
    Exponential {
        /// A (N).
        a: f64,
        /// k (s/m).
        k: f64,
        /// B (N).
        b: f64,
        /// q (s/m).
        q: f64,
    },
    /// Monotone table of velocity (m/s) -> force (N).
    Table(MonotoneTable),
}

impl Damper {
    /// Checks the spec and builds the damper.
    pub fn from_spec(file: &Path, key: &str, spec: &DamperSpec) -> Result<Self> {
        let d = match spec {
            DamperSpec::Linear { coefficient_n_s_per_m } => {
                Damper::Linear(check_positive(file, &format!("{key}.coefficient_n_s_per_m"), *coefficient_n_s_per_m)?)
            }
            DamperSpec::Exponential { a_n, k_s_per_m, b_n, q_s_per_m } => {
                for (name, v) in [("a_n", a_n), ("k_s_per_m", k_s_per_m), ("b_n", b_n), ("q_s_per_m", q_s_per_m)] {
                    if !v.is_finite() {
                        return Err(Error::input(file, format!("{key}.{name}"), "must be finite"));
                    }
                }
                Damper::Exponential { a: *a_n, k: *k_s_per_m, b: *b_n, q: *q_s_per_m }
            }
            DamperSpec::Table { velocity_m_s, force_n } => {
                let t = MonotoneTable::new(file, &format!("{key}.force_n"), velocity_m_s, force_n)?;
                if t.y()[t.y().len() - 1] <= t.y()[0] {
                    return Err(Error::input(file, format!("{key}.force_n"), "damper table has zero damping"));
                }
                Damper::Table(t)
            }
        };
        // A damper must dissipate: force and velocity share their sign.
        for v in [-2.0, -1.0, -0.5, -0.1, 0.1, 0.5, 1.0, 2.0] {
            let f = d.force_n(v) - d.force_n(0.0);
            if f * v <= 0.0 {
                return Err(Error::input(
                    file,
                    key,
                    format!("damper force must oppose motion (at v = {v} m/s it is {f:.1} N relative to v = 0)"),
                ));
            }
        }
        Ok(d)
    }

    /// Force (N, extension positive) at velocity `v_m_s` (extension positive), unscaled.
    #[inline(always)]
    pub fn force_n(&self, v_m_s: f64) -> f64 {
        match self {
            Damper::Linear(c) => c * v_m_s,
            Damper::Exponential { a, k, b, q } => a * (-k * v_m_s).exp() + b * (q * v_m_s).exp(),
            Damper::Table(t) => t.eval(v_m_s),
        }
    }

    /// Linear-equivalent coefficient near zero velocity (N s/m), from a +-0.1 m/s secant.
    pub fn equivalent_coefficient_n_s_per_m(&self) -> f64 {
        (self.force_n(0.1) - self.force_n(-0.1)) / 0.2
    }
}

/// A stop resolved to absolute spring compression.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stop {
    /// Compression (m) at which the stop touches; for a rebound stop, contact is below it.
    pub contact_compression_m: f64,
    /// Initial rate (N/m).
    pub rate_n_per_m: f64,
    /// Cubic stiffening (N/m^3).
    pub cubic_n_per_m3: f64,
}

impl Stop {
    /// Force (N, >= 0) for penetration `p_m` (zero when `p_m <= 0`).
    #[inline]
    pub fn force_n(&self, p_m: f64) -> f64 {
        if p_m <= 0.0 { 0.0 } else { self.rate_n_per_m * p_m + self.cubic_n_per_m3 * p_m * p_m * p_m }
    }
}

fn check_stop(file: &Path, key: &str, s: &StopSpec) -> Result<()> {
    check_positive(file, &format!("{key}.clearance_m"), s.clearance_m)?;
    check_positive(file, &format!("{key}.rate_n_per_m"), s.rate_n_per_m)?;
    if !s.cubic_n_per_m3.is_finite() || s.cubic_n_per_m3 < 0.0 {
        return Err(Error::input(file, format!("{key}.cubic_n_per_m3"), "must be finite and >= 0"));
    }
    Ok(())
}

/// One suspension strut (spring, damper, stops) as written in a vehicle file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StrutSpec {
    /// Main spring.
    pub spring: SpringSpec,
    /// Damper.
    pub damper: DamperSpec,
    /// Bump (compression) stop.
    pub bump_stop: Option<StopSpec>,
    /// Rebound (extension) stop.
    pub rebound_stop: Option<StopSpec>,
}

/// Scaling coefficients of the base shapes (seed eq 15): the design variables.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scales {
    /// Spring scale C_k (1 = base design).
    pub spring: f64,
    /// Damper scale C_c (1 = base design).
    pub damper: f64,
}

impl Default for Scales {
    fn default() -> Self {
        Scales { spring: 1.0, damper: 1.0 }
    }
}

/// A strut ready to evaluate: the base curves, their scales (eq 15), and stops fixed in the body
/// geometry (stops are not scaled).
#[derive(Debug, Clone, PartialEq)]
pub struct Strut {
    /// Base spring shape.
    pub spring: Spring,
    /// Base damper shape.
    pub damper: Damper,
    /// Bump stop, resolved to absolute compression.
    pub bump: Option<Stop>,
    /// Rebound stop, resolved to absolute compression.
    pub rebound: Option<Stop>,
    /// Scales applied to spring and damper.
    pub scales: Scales,
}

impl Strut {
    /// Builds a strut. `design_load_n` is the static load the strut carries; with the base spring
    /// it fixes the design ride position from which stop clearances are measured.
    pub fn from_spec(file: &Path, key: &str, spec: &StrutSpec, design_load_n: f64) -> Result<Self> {
        let spring = Spring::from_spec(file, &format!("{key}.spring"), &spec.spring)?;
        let damper = Damper::from_spec(file, &format!("{key}.damper"), &spec.damper)?;
        let x_design = spring.compression_for_force_m(design_load_n);
        let mut bump = None;
        if let Some(s) = &spec.bump_stop {
            check_stop(file, &format!("{key}.bump_stop"), s)?;
            bump = Some(Stop {
                contact_compression_m: x_design + s.clearance_m,
                rate_n_per_m: s.rate_n_per_m,
                cubic_n_per_m3: s.cubic_n_per_m3,
            });
        }
        let mut rebound = None;
        if let Some(s) = &spec.rebound_stop {
            check_stop(file, &format!("{key}.rebound_stop"), s)?;
            rebound = Some(Stop {
                contact_compression_m: x_design - s.clearance_m,
                rate_n_per_m: s.rate_n_per_m,
                cubic_n_per_m3: s.cubic_n_per_m3,
            });
        }
        Ok(Strut { spring, damper, bump, rebound, scales: Scales::default() })
    }

    /// The same strut with other scales.
    pub fn with_scales(&self, scales: Scales) -> Strut {
        Strut { scales, ..self.clone() }
    }

    /// Scaled spring force (N) at compression `x_m` (eq 15).
    #[inline(always)]
    pub fn spring_force_n(&self, x_m: f64) -> f64 {
        self.scales.spring * self.spring.force_n(x_m)
    }

    /// Scaled damper force (N, extension positive) at extension velocity `v_m_s` (eq 15).
    #[inline(always)]
    pub fn damper_force_n(&self, v_m_s: f64) -> f64 {
        self.scales.damper * self.damper.force_n(v_m_s)
    }

    /// Stop force (N, pushing apart when positive) at compression `x_m`.
    #[inline(always)]
    pub fn stop_force_n(&self, x_m: f64) -> f64 {
        let mut f = 0.0;
        if let Some(b) = &self.bump {
            f += b.force_n(x_m - b.contact_compression_m);
        }
        if let Some(r) = &self.rebound {
            f -= r.force_n(r.contact_compression_m - x_m);
        }
        f
    }

    /// Total force (N) pushing sprung and unsprung masses apart at compression `x_m` and
    /// compression rate `x_dot_m_s` (damper velocity is `-x_dot`).
    #[inline(always)]
    pub fn force_n(&self, x_m: f64, x_dot_m_s: f64) -> f64 {
        self.spring_force_n(x_m) + self.stop_force_n(x_m) - self.damper_force_n(-x_dot_m_s)
    }

    /// Static compression (m) under `load_n` with the scaled spring and the stops: the root of
    /// `C_k F_spring(x) + F_stops(x) = load`, by bisection (the left side rises monotonically).
    pub fn static_compression_m(&self, load_n: f64) -> f64 {
        let x_spring = self.spring.compression_for_force_m(load_n / self.scales.spring);
        let g = |x: f64| self.spring_force_n(x) + self.stop_force_n(x) - load_n;
        if g(x_spring) == 0.0 {
            return x_spring;
        }
        // Stops only ever push back towards the design position, so the root lies between the
        // spring-only root and the design position's side of it.
        let (mut lo, mut hi) = (x_spring - 1.0, x_spring + 1.0);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if g(mid) < 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    }

    /// Travel (m) from the static position under `load_n` to bump-stop contact (infinite when
    /// there is no bump stop).
    pub fn travel_to_bump_m(&self, load_n: f64) -> f64 {
        self.bump.map_or(f64::INFINITY, |b| b.contact_compression_m - self.static_compression_m(load_n))
    }
}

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
