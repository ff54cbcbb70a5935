//! The run's guard: a body whose position or velocity is no longer finite, or runs away (speed
//! above 150 m/s, angular rate above 200 rad/s), or a wheel spinning beyond 1e4 rad/s, ends the
//! run with a numerical error naming the body and the time.

use super::{CORNERS, Simulation};
use crate::foundation::error::{Error, Result};
use rapier3d_f64::prelude::*;

impl Simulation {
    /// Filters the chassis's world-horizontal acceleration `a` over the step `dt` and ends the
    /// run when it leaves what the tyres' friction allows (see [`super::FrictionGuard`]).
    pub(super) fn check_friction(&mut self, a: [f64; 2], dt: f64) -> Result<()> {
        let g = &mut self.friction_guard;
        let w = (dt / super::FRICTION_GUARD_TAU_S).min(1.0);
        for (f, x) in g.filtered_m_s2.iter_mut().zip(a) {
            *f += w * (x - *f);
        }
        let magnitude = g.filtered_m_s2[0].hypot(g.filtered_m_s2[1]);
        g.peak_m_s2 = g.peak_m_s2.max(magnitude);
        if magnitude > g.limit_m_s2 {
            return Err(Error::numerical(
                format!("t = {:.3} s, chassis", self.t_s),
                format!(
                    "horizontal acceleration {:.1} m/s^2 ({:.2} g) exceeds {:.1} times what the tyres' peak friction allows; check the tyre stiffness against the time step",
                    magnitude,
                    magnitude / crate::foundation::vehicle::GRAVITY_M_S2,
                    super::FRICTION_GUARD_MARGIN
                ),
            ));
        }
        Ok(())
    }

    /// Checks the state after a step.
    pub(super) fn guard(&self) -> Result<()> {
        for (name, h) in [
            ("chassis", self.bodies.chassis),
            ("front left carrier", self.bodies.carriers[0]),
            ("front right carrier", self.bodies.carriers[1]),
            ("rear axle", self.bodies.axle),
        ] {
            let b = &self.world.bodies[h];
            let p = b.translation();
            let v = b.linvel();
            let w = b.angvel();
            let bad = |x: Vector| !(x.x.is_finite() && x.y.is_finite() && x.z.is_finite());
            if bad(p) || bad(v) || bad(w) {
                return Err(Error::numerical(
                    format!("t = {:.3} s, {name}", self.t_s),
                    "position or velocity became non-finite",
                ));
            }
            if v.length() > 150.0 || w.length() > 200.0 {
                return Err(Error::numerical(
                    format!("t = {:.3} s, {name}", self.t_s),
                    format!("runaway: speed {:.1} m/s, angular rate {:.1} rad/s", v.length(), w.length()),
                ));
            }
        }
        for (k, w) in self.tyres.wheels.iter().enumerate() {
            if !w.omega_rad_s.is_finite() || w.omega_rad_s.abs() > 1e4 {
                return Err(Error::numerical(
                    format!("t = {:.3} s, wheel {}", self.t_s, CORNERS[k]),
                    format!("spin rate {} rad/s", w.omega_rad_s),
                ));
            }
        }
        Ok(())
    }
}
