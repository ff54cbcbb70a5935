//! The electronic stability control's section of the vehicle file (`[full_vehicle.esc]`) and its
//! checks; the control law is `verification::sim::esc`.

use crate::foundation::error::{Error, Result, check_range};
use serde::{Deserialize, Serialize};

/// Electronic stability control (`[full_vehicle.esc]`): yaw-rate and sideslip control by
/// differential braking through the brake system, engine torque reduction and roll-over
/// mitigation; see `verification::sim::esc` for the control law and its sources.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EscSpec {
    /// ESC switched on (`--esc on|off` overrides it).
    pub enabled: bool,
    /// Forward speed below which the ESC stands aside (m/s).
    pub min_speed_m_s: f64,
    /// Road friction coefficient the reference assumes (the ESC's estimate of mu).
    pub friction_coefficient: f64,
    /// Share of `mu g / v` to which the reference yaw rate is limited.
    pub yaw_rate_limit_factor: f64,
    /// Sideslip bound `atan(k mu g)`: the factor k (s^2/m).
    pub sideslip_bound_s2_per_m: f64,
    /// Yaw-rate error below which no yaw moment is requested (deg/s).
    pub yaw_rate_dead_band_deg_s: f64,
    /// Yaw moment per yaw-rate error beyond the dead band (N m per rad/s).
    pub yaw_rate_gain_n_m_s: f64,
    /// Yaw moment per sideslip beyond its bound (N m/rad).
    pub sideslip_gain_n_m: f64,
    /// Largest ESC brake torque on a wheel (N m).
    pub max_wheel_torque_n_m: f64,
    /// Time constant of the first-order lag between request and wheel (s).
    pub actuator_lag_s: f64,
    /// Rate at which the ESC's active pressure build raises a wheel's torque (N m/s).
    pub build_rate_n_m_s: f64,
    /// Share of the drive torque removed while the ESC brakes a wheel (0..1).
    pub engine_torque_reduction: f64,
    /// Roll-over mitigation: lateral acceleration from which a tip-up counts as imminent (m/s^2).
    pub rom_lateral_accel_m_s2: f64,
    /// Roll-over mitigation: roll rate (outwards) that must accompany it (deg/s).
    pub rom_roll_rate_deg_s: f64,
    /// Roll-over mitigation: brake torque on the outer front wheel (N m).
    pub rom_wheel_torque_n_m: f64,
    /// Roll-over mitigation: how long it holds after the last trigger (s).
    pub rom_hold_s: f64,
}

impl EscSpec {
    /// Each key finite and within its stated range; the ESC needs the brake system's
    /// `[full_vehicle.brake_control]` (`has_brake_control`), through which it brakes.
    pub fn check(&self, has_brake_control: bool) -> Result<()> {
        if !has_brake_control {
            return Err(Error::invalid(
                "full_vehicle.esc",
                "needs [full_vehicle.brake_control]: the ESC brakes through ABS and EBD",
            ));
        }
        let key = |k: &str| format!("full_vehicle.esc.{k}");
        for (k, v, lo, hi) in [
            ("min_speed_m_s", self.min_speed_m_s, 0.0, 15.0),
            ("friction_coefficient", self.friction_coefficient, 0.1, 1.5),
            ("yaw_rate_limit_factor", self.yaw_rate_limit_factor, 0.5, 1.0),
            ("sideslip_bound_s2_per_m", self.sideslip_bound_s2_per_m, 0.005, 0.05),
            ("yaw_rate_dead_band_deg_s", self.yaw_rate_dead_band_deg_s, 0.0, 20.0),
            ("yaw_rate_gain_n_m_s", self.yaw_rate_gain_n_m_s, 0.0, 1e6),
            ("sideslip_gain_n_m", self.sideslip_gain_n_m, 0.0, 1e6),
            ("max_wheel_torque_n_m", self.max_wheel_torque_n_m, 0.0, 2e4),
            ("actuator_lag_s", self.actuator_lag_s, 0.0, 0.5),
            ("build_rate_n_m_s", self.build_rate_n_m_s, 1.0, 1e6),
            ("engine_torque_reduction", self.engine_torque_reduction, 0.0, 1.0),
            ("rom_lateral_accel_m_s2", self.rom_lateral_accel_m_s2, 1.0, 20.0),
            ("rom_roll_rate_deg_s", self.rom_roll_rate_deg_s, 0.0, 100.0),
            ("rom_wheel_torque_n_m", self.rom_wheel_torque_n_m, 0.0, 2e4),
            ("rom_hold_s", self.rom_hold_s, 0.0, 5.0),
        ] {
            check_range(&key(k), v, lo, hi)?;
        }
        Ok(())
    }
}

impl super::Vehicle {
    /// The vehicle has an ESC and it is switched on.
    pub fn esc_enabled(&self) -> bool {
        self.spec.full_vehicle.as_ref().and_then(|f| f.esc).is_some_and(|e| e.enabled)
    }

    /// The vehicle with its ESC switched on (`true`) or off; an error at the key `esc` when asked
    /// on and the file has no `[full_vehicle.esc]` table (off changes nothing there).
    pub fn with_esc_switched(&self, on: bool) -> Result<super::Vehicle> {
        let mut v = self.clone();
        match v.spec.full_vehicle.as_mut().and_then(|f| f.esc.as_mut()) {
            Some(e) => e.enabled = on,
            None if on => {
                return Err(Error::argument(
                    "esc",
                    format!("on, but {} has no [full_vehicle.esc] table", v.path.display()),
                ));
            }
            None => {}
        }
        Ok(v)
    }
}
