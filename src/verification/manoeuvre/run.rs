//! One closed-loop run of the full vehicle through a manoeuvre: a [`Driver`] (the manoeuvre's
//! [`super::test_driver::TestDriver`]: pure pursuit or the steering robot, PI speed control, the
//! speed programme's coasting and stop) closes the loop around [`Simulation`], one 1 kHz step at
//! a time, until the time limit, a rollover or a standstill after the stop ([`drive`], the same
//! loop for every manoeuvre). The run knows nothing of SIS files: its amplitude comes resolved
//! in [`RunSetup`].

use super::course::Course;
use super::driver::SteeringRobot;
use super::plan::Manoeuvre;
use super::test_driver::Driver;
use crate::foundation::error::Result;
use crate::foundation::road::Terrain;
use crate::verification::full_vehicle::FullVehicle;
use crate::verification::sim::{SimOptions, Simulation, StartPose, VehicleState};
use serde::Serialize;
use std::sync::Arc;

pub use super::test_driver::STOP_STEER_HOLD_M_S;

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Ending {
    /// It reached the manoeuvre's `max_time_s`.
    #[serde(rename = "time limit")]
    TimeLimit,
    /// It stood still for [`STANDSTILL_S`] after the speed programme's stop.
    #[serde(rename = "stopped")]
    Stopped,
    /// |roll| passed [`ROLLOVER_ROLL_DEG`].
    #[serde(rename = "rollover")]
    Rollover,
    /// The vehicle came within [`OFF_ROAD_MARGIN_M`] of a side edge of the road surface (it slid
    /// off the test pad sideways, as a spinning vehicle does): the run ends there, its measures as
    /// far as they got. Running off the road's end stays an error: the road is too short for the
    /// manoeuvre, an input fault.
    #[serde(rename = "off road")]
    OffRoad,
}

impl Ending {
    /// `time limit`, `stopped` or `rollover`.
    pub fn as_str(self) -> &'static str {
        match self {
            Ending::TimeLimit => "time limit",
            Ending::Stopped => "stopped",
            Ending::Rollover => "rollover",
            Ending::OffRoad => "off road",
        }
    }
}

impl std::fmt::Display for Ending {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.pad(self.as_str())
    }
}

/// A roll angle beyond this ends the run as a rollover (deg).
pub const ROLLOVER_ROLL_DEG: f64 = 60.0;

/// Distance from the CoG (m) within which the road surface must extend to either side: more than
/// half the van's length, so every wheel is on the surface while the run goes on.
pub const OFF_ROAD_MARGIN_M: f64 = 3.0;

/// Below this forward speed after the stop the vehicle counts as standing (m/s).
pub const STANDSTILL_M_S: f64 = 0.02;

/// Time at standstill that ends a run after the stop (s): long enough to see that it holds for
/// 3 s from the full stop (the speed first falls below [`STANDSTILL_M_S`] a little earlier).
pub const STANDSTILL_S: f64 = 3.5;

/// Everything recorded of a run, one sample per step.
#[derive(Debug, Clone)]
pub struct Telemetry {
    /// The vehicle's state at each step.
    pub states: Vec<VehicleState>,
    /// Driver demands (drive, brake) at each step.
    pub demands: Vec<[f64; 2]>,
    /// Lateral deviation from the reference path (m), CoG.
    pub path_error_m: Vec<f64>,
    /// Step (s).
    pub dt_s: f64,
    /// How the run ended.
    pub ending: Ending,
    /// Open-loop steering: beginning and completion of steer (s), and the amplitude used (rad).
    pub steer_window_s: Option<(f64, Option<f64>)>,
    /// Handwheel amplitude of an open-loop input (rad).
    pub amplitude_rad: Option<f64>,
    /// The amplitude as a multiple of delta_0.3g, when given so.
    pub amplitude_multiple: Option<f64>,
    /// The open-loop steering robot, if one steered.
    pub robot: Option<SteeringRobot>,
}

impl Telemetry {
    /// An empty record of steps `dt_s`, ending at the time limit until told otherwise.
    pub fn new(dt_s: f64) -> Telemetry {
        Telemetry {
            states: Vec::new(),
            demands: Vec::new(),
            path_error_m: Vec::new(),
            dt_s,
            ending: Ending::TimeLimit,
            steer_window_s: None,
            amplitude_rad: None,
            amplitude_multiple: None,
            robot: None,
        }
    }
}

/// What one run of a plan needs beyond the file: its entry speed and its steering, resolved.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunSetup {
    /// Entry and target speed (km/h).
    pub target_kmh: f64,
    /// The open-loop steering robot, amplitude resolved; `None`: the driver follows the path.
    pub robot: Option<SteeringRobot>,
    /// The amplitude as a multiple of delta_0.3g, when given so (reported, not used).
    pub amplitude_multiple: Option<f64>,
}

/// A finished run: the course and road it ran on and what was recorded.
#[derive(Debug, Clone)]
pub struct Run {
    /// The course built for the vehicle.
    pub course: Course,
    /// The road surface.
    pub road: Arc<dyn Terrain>,
    /// The record.
    pub telemetry: Telemetry,
}

/// Runs `vehicle` (scales applied) through manoeuvre `m` as `setup` says.
pub fn closed_loop(m: &Manoeuvre, setup: &RunSetup, vehicle: &FullVehicle) -> Result<Run> {
    closed_loop_on(m, setup, vehicle, m.terrain(vehicle.mean_track_m()))
}

/// [`closed_loop`] on a road given by the caller instead of the one the file describes (the
/// ride of `verification::procedure::ride` on a synthesised two-track profile); the course is
/// still the file's.
pub fn closed_loop_on(m: &Manoeuvre, setup: &RunSetup, vehicle: &FullVehicle, road: Arc<dyn Terrain>) -> Result<Run> {
    let course = m.spec.course(vehicle.spec.geometry.width_m).map_err(|e| m.located(e))?;
    let [x_start, y_start] = course.start_m;
    let start = StartPose { x_m: x_start, y_m: y_start, yaw_rad: 0.0, speed_m_s: setup.target_kmh / 3.6 };
    let options = SimOptions::default();
    let mut sim = Simulation::new(vehicle, road, start, options)?;
    let mut driver = m.driver(setup, vehicle, &course)?;
    let n = (m.spec.max_time_s / options.dt_s) as usize;
    let mut t = drive(&mut sim, &mut driver, &course, n, options.dt_s)?;
    t.robot = setup.robot;
    if let Some(r) = &setup.robot {
        t.amplitude_rad = r.amplitude_rad();
        t.amplitude_multiple = setup.amplitude_multiple;
    }
    t.steer_window_s = driver.steer_window_s();
    Ok(Run { course, road: sim.into_road(), telemetry: t })
}

/// The run loop: `driver` drives `sim` (time step `dt_s`) for at most `steps` steps, recording every step's state,
/// demands and deviation from `course`'s path; a roll beyond [`ROLLOVER_ROLL_DEG`] ends it as a
/// rollover, the CoG within [`OFF_ROAD_MARGIN_M`] of the surface's side edge as off road,
/// [`STANDSTILL_S`] at standstill while the driver stops as stopped.
pub fn drive(
    sim: &mut Simulation,
    driver: &mut dyn Driver,
    course: &Course,
    steps: usize,
    dt: f64,
) -> Result<Telemetry> {
    let mut t = Telemetry::new(dt);
    let mut stopped_for = 0usize;
    for _ in 0..steps {
        let inputs = driver.inputs(sim.state(), dt);
        sim.step(&inputs)?;
        let s = *sim.state();
        t.path_error_m.push(course.path.deviation_m([s.position_m[0], s.position_m[1]]));
        t.states.push(s);
        t.demands.push([inputs.drive, inputs.brake]);
        if s.roll_pitch_yaw_rad[0].abs() > ROLLOVER_ROLL_DEG.to_radians() {
            t.ending = Ending::Rollover;
            break;
        }
        let [x, y, z] = s.position_m;
        let m = OFF_ROAD_MARGIN_M;
        if [[x, y + m, z], [x, y - m, z]].iter().any(|p| sim.road().contact_below(*p).is_none()) {
            t.ending = Ending::OffRoad;
            break;
        }
        if !(driver.stopping() && s.velocity_body_m_s[0].abs() < STANDSTILL_M_S) {
            stopped_for = 0;
        } else {
            stopped_for += 1;
            if stopped_for as f64 * dt >= STANDSTILL_S {
                t.ending = Ending::Stopped;
                break;
            }
        }
    }
    Ok(t)
}
