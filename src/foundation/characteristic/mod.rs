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

//!
//! Tabulated curves interpolate by monotone PCHIP ([`table`]); the exponential damper law of seed
//! eq 16 and its least-squares fit to measured data are in [`damper_fit`].

pub mod damper_fit;
pub mod table;

pub use damper_fit::{ExponentialFit, fit_exponential_damper};
pub use table::MonotoneTable;

use crate::foundation::error::{Error, Result, check_positive};
use serde::{Deserialize, Serialize};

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
    pub fn from_spec(key: &str, spec: &SpringSpec) -> Result<Self> {
        match spec {
            SpringSpec::Linear { rate_n_per_m } => {
                Ok(Spring::Linear(check_positive(&format!("{key}.rate_n_per_m"), *rate_n_per_m)?))
            }
            SpringSpec::Table { compression_m, force_n } => {
                let t = MonotoneTable::new(&format!("{key}.force_n"), compression_m, force_n)?;
                if t.y()[t.y().len() - 1] <= t.y()[0] {
                    return Err(Error::invalid(format!("{key}.force_n"), "spring table has zero stiffness"));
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
    pub fn from_spec(key: &str, spec: &DamperSpec) -> Result<Self> {
        let d = match spec {
            DamperSpec::Linear { coefficient_n_s_per_m } => {
                Damper::Linear(check_positive(&format!("{key}.coefficient_n_s_per_m"), *coefficient_n_s_per_m)?)
            }
            DamperSpec::Exponential { a_n, k_s_per_m, b_n, q_s_per_m } => {
                for (name, v) in [("a_n", a_n), ("k_s_per_m", k_s_per_m), ("b_n", b_n), ("q_s_per_m", q_s_per_m)] {
                    if !v.is_finite() {
                        return Err(Error::invalid(format!("{key}.{name}"), "must be finite"));
                    }
                }
                Damper::Exponential { a: *a_n, k: *k_s_per_m, b: *b_n, q: *q_s_per_m }
            }
            DamperSpec::Table { velocity_m_s, force_n } => {
                let t = MonotoneTable::new(&format!("{key}.force_n"), velocity_m_s, force_n)?;
                if t.y()[t.y().len() - 1] <= t.y()[0] {
                    return Err(Error::invalid(format!("{key}.force_n"), "damper table has zero damping"));
                }
                Damper::Table(t)
            }
        };
        // A damper must dissipate: force and velocity share their sign.
        for v in [-2.0, -1.0, -0.5, -0.1, 0.1, 0.5, 1.0, 2.0] {
            let f = d.force_n(v) - d.force_n(0.0);
            if f * v <= 0.0 {
                return Err(Error::invalid(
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

fn check_stop(key: &str, s: &StopSpec) -> Result<()> {
    check_positive(&format!("{key}.clearance_m"), s.clearance_m)?;
    check_positive(&format!("{key}.rate_n_per_m"), s.rate_n_per_m)?;
    if !s.cubic_n_per_m3.is_finite() || s.cubic_n_per_m3 < 0.0 {
        return Err(Error::invalid(format!("{key}.cubic_n_per_m3"), "must be finite and >= 0"));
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
    pub fn from_spec(key: &str, spec: &StrutSpec, design_load_n: f64) -> Result<Self> {
        let spring = Spring::from_spec(&format!("{key}.spring"), &spec.spring)?;
        let damper = Damper::from_spec(&format!("{key}.damper"), &spec.damper)?;
        let x_design = spring.compression_for_force_m(design_load_n);
        let mut bump = None;
        if let Some(s) = &spec.bump_stop {
            check_stop(&format!("{key}.bump_stop"), s)?;
            bump = Some(Stop {
                contact_compression_m: x_design + s.clearance_m,
                rate_n_per_m: s.rate_n_per_m,
                cubic_n_per_m3: s.cubic_n_per_m3,
            });
        }
        let mut rebound = None;
        if let Some(s) = &spec.rebound_stop {
            check_stop(&format!("{key}.rebound_stop"), s)?;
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
