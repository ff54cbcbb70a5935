//! The run's guard: a body whose position or velocity is no longer finite, or runs away (speed
//! above 150 m/s, angular rate above 200 rad/s), or a wheel spinning beyond 1e4 rad/s, ends the
//! run with a numerical error naming the body and the time.

use super::{CORNERS, Simulation};
use crate::foundation::error::{Error, Result};
use rapier3d_f64::prelude::*;

impl Simulation {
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
