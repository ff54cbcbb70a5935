//! One closed-loop run of the full vehicle through a manoeuvre: the driver (pure pursuit or the
//! steering robot, PI speed control, the speed programme's coasting and stop) closes the loop
//! around [`Simulation`], one 1 kHz step at a time, until the time limit, a rollover or a
//! standstill after the stop. The run knows nothing of SIS files: its amplitude comes resolved
//! in [`RunSetup`].

use super::course::Course;
use super::driver::{PurePursuit, RobotState, SpeedController, SteeringRobot, StopController};
use super::plan::Manoeuvre;
use crate::foundation::error::Result;
use crate::foundation::road::RoadSurface;
use crate::foundation::vehicle::Vehicle;
use crate::verification::sim::driveline::Driveline;
use crate::verification::sim::{Inputs, SimOptions, Simulation, StartPose, VehicleState};
use serde::Serialize;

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
}

impl Ending {
    /// `time limit`, `stopped` or `rollover`.
    pub fn as_str(self) -> &'static str {
        match self {
            Ending::TimeLimit => "time limit",
            Ending::Stopped => "stopped",
            Ending::Rollover => "rollover",
        }
    }
}

impl std::fmt::Display for Ending {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.pad(self.as_str())
    }
}

/// Below this speed in the stop the driver holds the handwheel where it is (m/s): the stop is
/// on a straight, and a path follower at walking pace only winds the wheel up.
pub const STOP_STEER_HOLD_M_S: f64 = 5.0;

/// A roll angle beyond this ends the run as a rollover (deg).
pub const ROLLOVER_ROLL_DEG: f64 = 60.0;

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
    pub road: RoadSurface,
    /// The record.
    pub telemetry: Telemetry,
}

/// Runs `vehicle` (scales applied) through manoeuvre `m` as `setup` says.
pub fn closed_loop(m: &Manoeuvre, setup: &RunSetup, vehicle: &Vehicle) -> Result<Run> {
    closed_loop_on(m, setup, vehicle, m.spec.road_surface(vehicle.mean_track_m()))
}

/// [`closed_loop`] on a road surface given by the caller instead of the one the file describes
/// (the ride of `verification::procedure::ride` on a synthesised two-track profile); the course
/// is still the file's.
pub fn closed_loop_on(m: &Manoeuvre, setup: &RunSetup, vehicle: &Vehicle, road: RoadSurface) -> Result<Run> {
    let spec = &m.spec;
    let course = spec.course(&m.file, vehicle.spec.geometry.width_m)?;
    let [x_start, y_start] = course.start_m;
    let start = StartPose { x_m: x_start, y_m: y_start, yaw_rad: 0.0, speed_m_s: setup.target_kmh / 3.6 };
    let options = SimOptions::default();
    let mut sim = Simulation::new(vehicle, road, start, options)?;
    let full = vehicle.full()?;
    let ratio = full.steering_ratio;
    let b = vehicle.spec.geometry.cg_to_rear_axle_m;
    let follower = PurePursuit {
        min_look_ahead_m: spec.driver.min_look_ahead_m,
        preview_s: spec.driver.preview_s,
        wheelbase_m: vehicle.wheelbase_m(),
        feedforward_s: spec.driver.feedforward_s,
    };
    // The speed controller starts at the road load of the entry speed.
    let road_load = Driveline::of(full).road_load_demand(
        vehicle.spec.mass.total_kg,
        start.speed_m_s,
        vehicle.spec.tyre.rolling_radius_m,
    );
    let mut speed = SpeedController::new(spec.driver.speed_kp_per_m_s, spec.driver.speed_ki_per_m).preset(road_load);
    let mut stop = StopController::new(
        spec.speed.stop_decel_m_s2(),
        vehicle.spec.mass.total_kg * vehicle.spec.tyre.rolling_radius_m / full.max_brake_torque_n_m,
        spec.driver.speed_kp_per_m_s,
        spec.driver.speed_ki_per_m,
    );
    let n = (spec.max_time_s / options.dt_s) as usize;
    let mut t = Telemetry::new(options.dt_s);
    let mut stopped_for = 0usize;
    let robot = setup.robot;
    let mut robot_state = RobotState::default();
    t.robot = robot;
    if let Some(r) = &robot {
        t.amplitude_rad = r.amplitude_rad();
        t.amplitude_multiple = setup.amplitude_multiple;
    }
    for _ in 0..n {
        let s = *sim.state();
        let yaw = s.roll_pitch_yaw_rad[2];
        let rear = [s.position_m[0] - b * yaw.cos(), s.position_m[1] - b * yaw.sin()];
        let v = s.velocity_body_m_s[0];
        let course_angle = yaw
            + s.sideslip_rad
            + spec.driver.yaw_damping * s.angular_velocity_body_rad_s[2] * 0.5 * spec.driver.preview_s;
        let delta = follower.steer_rad(&course.path, rear, course_angle, v.max(1.0));
        let stopping = spec.speed.stop_after_m.is_some_and(|x| s.position_m[0] > x);
        let coasting = (spec.speed.release_throttle_at_steer && robot.as_ref().is_some_and(|r| s.t_s >= r.start_s()))
            || spec.speed.coast_from_m.is_some_and(|x| s.position_m[0] >= x);
        let (drive, brake) = if stopping {
            (0.0, stop.brake_demand(v, options.dt_s))
        } else if coasting {
            (0.0, 0.0)
        } else {
            speed.update(spec.speed.target_m_s(setup.target_kmh, s.t_s), v, options.dt_s)
        };
        let handwheel = match &robot {
            Some(r) => r.handwheel_rad(s.t_s, s.angular_velocity_body_rad_s[0], &mut robot_state),
            None if stopping && v < STOP_STEER_HOLD_M_S => s.handwheel_rad,
            None => delta * ratio,
        };
        sim.step(&Inputs { handwheel_rad: handwheel, drive, brake })?;
        let s = *sim.state();
        t.path_error_m.push(course.path.deviation_m([s.position_m[0], s.position_m[1]]));
        t.states.push(s);
        t.demands.push([drive, brake]);
        if s.roll_pitch_yaw_rad[0].abs() > ROLLOVER_ROLL_DEG.to_radians() {
            t.ending = Ending::Rollover;
            break;
        }
        if !(stopping && s.velocity_body_m_s[0].abs() < STANDSTILL_M_S) {
            stopped_for = 0;
        } else {
            stopped_for += 1;
            if stopped_for as f64 * options.dt_s >= STANDSTILL_S {
                t.ending = Ending::Stopped;
                break;
            }
        }
    }
    if let Some(r) = &robot {
        t.steer_window_s = Some((r.start_s(), r.completion_s(&robot_state)));
    }
    Ok(Run { course, road: sim.into_road(), telemetry: t })
}
