//! The full-vehicle section of the vehicle file (`[full_vehicle]`): what the full-vehicle model
//! needs beyond the lumped models, with the brake controllers (`[full_vehicle.brake_control]`),
//! and its checks.

use super::Vehicle;
use super::esc::EscSpec;
use crate::foundation::error::{Error, Result, check_positive, check_range};
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// Full-vehicle data: the rigid-body structure (URDF), the tyre property file, suspension
/// geometry, steering, driveline, brakes and aerodynamics. Paths are relative to the vehicle file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FullVehicleSpec {
    /// URDF file of the rigid-body structure.
    pub urdf: PathBuf,
    /// The tyre model on all four wheels and its parameter file (`[full_vehicle.tyre]`).
    #[serde(default)]
    pub tyre: Option<TyreModelSpec>,
    /// Short for `[full_vehicle.tyre] model = "magic_formula", file = ..`: a PAC2002 `.tir` file.
    #[serde(default)]
    pub tyre_file: Option<PathBuf>,
    /// Front roll-centre height above the road (m); sets the inclination of the front
    /// suspension axes (checked against the URDF).
    pub front_roll_centre_height_m: f64,
    /// Handwheel angle / mean road-wheel angle.
    pub steering_ratio: f64,
    /// Largest handwheel rate (deg/s).
    pub max_handwheel_rate_deg_s: f64,
    /// Largest road-wheel angle (rad).
    pub max_road_wheel_angle_rad: f64,
    /// Share of Ackermann geometry in the left/right steer split (0 parallel, 1 full Ackermann).
    pub ackermann_fraction: f64,
    /// Lateral-force compliance steer of each front wheel (deg of road-wheel steer per kN of
    /// its tyre's lateral force, out of the turn: positive understeers), the steering
    /// linkage's and bushings' give under the cornering force at the contact patch, as a
    /// kinematics-and-compliance rig measures it; default 0.
    #[serde(default)]
    pub lateral_force_compliance_steer_deg_per_kn: f64,
    /// Share of brake torque on the front axle.
    pub brake_front_share: f64,
    /// Largest total brake torque at the wheels (N m).
    pub max_brake_torque_n_m: f64,
    /// Largest total drive torque at the rear wheels (N m), through an open differential.
    pub max_drive_torque_n_m: f64,
    /// Largest drive power at the wheels (W).
    pub max_drive_power_w: f64,
    /// Rolling-resistance coefficient (rolling-resistance force / vertical load).
    pub rolling_resistance_coefficient: f64,
    /// Drag coefficient times frontal area, C_d A (m^2).
    pub drag_area_m2: f64,
    /// Air density (kg/m^3).
    pub air_density_kg_m3: f64,
    /// Brake torque rates, ABS and EBD; absent: the brake torque follows the demand at once,
    /// with neither controller.
    #[serde(default)]
    pub brake_control: Option<BrakeControlSpec>,
    /// Electronic stability control (`[full_vehicle.esc]`); absent: none. Needs `brake_control`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub esc: Option<EscSpec>,
}

/// The tyre model of the full vehicle (`[full_vehicle.tyre]`): its name, as
/// `verification::tyre::model::load` registers it (`magic_formula`), and its parameter file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TyreModelSpec {
    /// Model name.
    pub model: String,
    /// Parameter file, relative to the vehicle file.
    pub file: PathBuf,
}

impl FullVehicleSpec {
    /// The tyre model and its file: `[full_vehicle.tyre]`, or `tyre_file` read as the Magic
    /// Formula; with the vehicle-file key that gave it. An error unless exactly one of the two is
    /// given.
    pub fn tyre_spec(&self) -> Result<(TyreModelSpec, &'static str)> {
        match (&self.tyre, &self.tyre_file) {
            (Some(t), None) => Ok((t.clone(), "full_vehicle.tyre.model")),
            (None, Some(f)) => {
                Ok((TyreModelSpec { model: "magic_formula".into(), file: f.clone() }, "full_vehicle.tyre_file"))
            }
            (Some(_), Some(_)) => {
                Err(Error::invalid("full_vehicle.tyre", "give either [full_vehicle.tyre] or tyre_file, not both"))
            }
            (None, None) => Err(Error::invalid(
                "full_vehicle.tyre",
                "missing: give [full_vehicle.tyre] with model and file (or tyre_file)",
            )),
        }
    }
}

/// The brake hydraulics' rates and the brake controllers (`[full_vehicle.brake_control]`), per
/// wheel: see `verification::sim::brakes` for the control laws and their sources.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BrakeControlSpec {
    /// Rate at which a wheel's brake torque builds (N m/s).
    pub torque_rate_n_m_s: f64,
    /// Rate at which it is released (N m/s).
    pub release_rate_n_m_s: f64,
    /// Anti-lock braking on.
    pub abs: bool,
    /// ABS target band of braking slip `[low, high]`, `0 < low < high < 1`: released above
    /// `high`, held between, built below `low`.
    #[serde(deserialize_with = "crate::foundation::io::exact_array")]
    pub abs_slip_band: [f64; 2],
    /// Wheel speed below which ABS stands aside (m/s).
    pub abs_min_speed_m_s: f64,
    /// Electronic brake-force distribution on.
    pub ebd: bool,
    /// EBD: braking slip by which a rear wheel may exceed the front before its torque is held.
    pub ebd_slip_margin: f64,
}

impl Vehicle {
    /// Front lateral-force compliance steer (rad of road-wheel steer per N of lateral force, per
    /// wheel); 0 without a full-vehicle section.
    pub fn compliance_steer_rad_per_n(&self) -> f64 {
        self.spec
            .full_vehicle
            .as_ref()
            .map_or(0.0, |f| f.lateral_force_compliance_steer_deg_per_kn.to_radians() / 1000.0)
    }

    /// The full-vehicle section, or an error naming the key when the file has none.
    pub fn full(&self) -> Result<&FullVehicleSpec> {
        self.spec.full_vehicle.as_ref().ok_or_else(|| {
            Error::input(&self.path, "full_vehicle", "missing: this vehicle file only describes the lumped models")
        })
    }
}

/// Checks `[full_vehicle]`: each number in its range, and `[full_vehicle.brake_control]` when
/// given ([`check_brake_control`]).
pub(super) fn check_full_vehicle(fv: &FullVehicleSpec) -> Result<()> {
    check_range("full_vehicle.front_roll_centre_height_m", fv.front_roll_centre_height_m, -0.5, 1.0)?;
    check_range("full_vehicle.steering_ratio", fv.steering_ratio, 1.0, 100.0)?;
    check_positive("full_vehicle.max_handwheel_rate_deg_s", fv.max_handwheel_rate_deg_s)?;
    check_range("full_vehicle.max_road_wheel_angle_rad", fv.max_road_wheel_angle_rad, 0.01, 1.5)?;
    check_range("full_vehicle.ackermann_fraction", fv.ackermann_fraction, 0.0, 1.5)?;
    check_range(
        "full_vehicle.lateral_force_compliance_steer_deg_per_kn",
        fv.lateral_force_compliance_steer_deg_per_kn,
        0.0,
        2.0,
    )?;
    check_range("full_vehicle.brake_front_share", fv.brake_front_share, 0.0, 1.0)?;
    check_positive("full_vehicle.max_brake_torque_n_m", fv.max_brake_torque_n_m)?;
    check_positive("full_vehicle.max_drive_torque_n_m", fv.max_drive_torque_n_m)?;
    check_positive("full_vehicle.max_drive_power_w", fv.max_drive_power_w)?;
    check_range("full_vehicle.rolling_resistance_coefficient", fv.rolling_resistance_coefficient, 0.0, 0.2)?;
    check_range("full_vehicle.drag_area_m2", fv.drag_area_m2, 0.0, 50.0)?;
    check_range("full_vehicle.air_density_kg_m3", fv.air_density_kg_m3, 0.0, 5.0)?;
    if let Some(b) = &fv.brake_control {
        check_brake_control(b)?;
    }
    if let Some(e) = &fv.esc {
        e.check(fv.brake_control.is_some())?;
    }
    fv.tyre_spec()?;
    Ok(())
}

/// Checks `[full_vehicle.brake_control]`: positive rates, the ABS slip band inside (0, 1) and
/// ascending, a non-negative ABS speed, an EBD margin in (0, 0.5).
fn check_brake_control(b: &BrakeControlSpec) -> Result<()> {
    let key = |k: &str| format!("full_vehicle.brake_control.{k}");
    check_positive(&key("torque_rate_n_m_s"), b.torque_rate_n_m_s)?;
    check_positive(&key("release_rate_n_m_s"), b.release_rate_n_m_s)?;
    let [low, high] = b.abs_slip_band;
    for s in [low, high] {
        if !s.is_finite() || s <= 0.0 || s >= 1.0 {
            return Err(Error::invalid(key("abs_slip_band"), format!("each slip must lie in (0, 1), got {s}")));
        }
    }
    if low >= high {
        return Err(Error::invalid(
            key("abs_slip_band"),
            format!("must be [low, high] with low < high, got [{low}, {high}]"),
        ));
    }
    check_range(&key("abs_min_speed_m_s"), b.abs_min_speed_m_s, 0.0, 10.0)?;
    if !(b.ebd_slip_margin.is_finite() && b.ebd_slip_margin > 0.0 && b.ebd_slip_margin < 0.5) {
        return Err(Error::invalid(key("ebd_slip_margin"), format!("must lie in (0, 0.5), got {}", b.ebd_slip_margin)));
    }
    Ok(())
}
