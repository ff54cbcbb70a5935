//! delta_0.3g by slowly increasing steer (FMVSS 126 S7.6): the handwheel angle at which the
//! lateral acceleration (0.5 s moving average) reaches 0.3 g, from SIS runs in both directions,
//! their magnitudes averaged.

use crate::foundation::error::{Error, Result};
use crate::verification::full_vehicle::FullVehicle;
use crate::verification::manoeuvre::driver::SteeringRobot;
use crate::verification::manoeuvre::{Manoeuvre, Plan, RunSetup, closed_loop};
use crate::verification::metrics::handwheel_at_0_3g;
use std::path::Path;

/// delta_0.3g (deg) of `vehicle` from the SIS manoeuvre file `sis_file`.
pub fn delta_0_3g_deg(sis_file: &Path, vehicle: &FullVehicle) -> Result<f64> {
    let sis = Manoeuvre::load(sis_file)?;
    let (first, mirrored) = handwheel_at_0_3g_both_ways(&sis, vehicle)?;
    Ok(0.5 * (first.abs() + mirrored.abs()))
}

/// The handwheel angles (deg, signed) at 0.3 g of the SIS manoeuvre `sis` as written and
/// mirrored (the ramp's rate negated). An SIS file must be one run with a ramp steer: so it can
/// never itself depend on an SIS run.
pub fn handwheel_at_0_3g_both_ways(sis: &Manoeuvre, vehicle: &FullVehicle) -> Result<(f64, f64)> {
    let (Plan::Single { target_kmh }, Some(SteeringRobot::Ramp { start_s, rate_rad_s })) = (&sis.plan, sis.robot(0.0))
    else {
        return Err(sis.error(
            "steering.type",
            "an SIS file must be one run with `type = \"ramp\"` steering (it measures delta_0.3g)",
        ));
    };
    let at_0_3g = |rate_rad_s: f64| -> Result<f64> {
        let robot = Some(SteeringRobot::Ramp { start_s, rate_rad_s });
        let run = closed_loop(sis, &RunSetup { target_kmh: *target_kmh, robot, amplitude_multiple: None }, vehicle)?;
        handwheel_at_0_3g(&run.telemetry)
            .ok_or_else(|| Error::numerical(sis.label(), "the SIS run never reached 0.3 g: no delta_0.3g"))
    };
    Ok((at_0_3g(rate_rad_s)?, at_0_3g(-rate_rad_s)?))
}
