//! `ridelab inspect`: what the vehicle a user described does at rest and in free vibration, from
//! statics, the linearised models (`linear`) and the rapier3d model (`sim`).

use crate::foundation::error::Result;
use crate::foundation::road::RoadSurface;
use crate::foundation::vehicle::{AxlePosition, GRAVITY_M_S2, Vehicle};
use crate::verification::full_vehicle::FullVehicle;
use crate::verification::linear::{RideModel, SingleTrack, ride_model};
use crate::verification::metrics::{SteadyStateHandling, SteadyTurn};
use crate::verification::sim::{Inputs, SimOptions, Simulation, StartPose};
use serde::Serialize;
use std::sync::Arc;

/// Ride frequencies measured on the rapier model.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct MeasuredFrequencies {
    /// Body bounce (Hz).
    pub bounce_hz: f64,
    /// Body pitch (Hz).
    pub pitch_hz: f64,
    /// Body roll (Hz).
    pub roll_hz: f64,
    /// Front wheel hop, in phase (Hz).
    pub front_hop_hz: f64,
    /// Rear axle hop (heave) (Hz).
    pub rear_hop_hz: f64,
}

/// The statics of a load case against the vehicle as written (front, rear; per strut at the
/// wheel for compressions and travels).
#[derive(Debug, Clone, Serialize)]
pub struct LoadCaseStatics {
    /// The case's name.
    pub name: String,
    /// Payload (kg).
    pub payload_kg: f64,
    /// Total mass with the payload (kg).
    pub total_mass_kg: f64,
    /// Axle loads, sprung share plus unsprung (kg).
    pub axle_loads_kg: [f64; 2],
    /// Static spring compression from free length (m).
    pub static_compression_m: [f64; 2],
    /// Static spring compression of the vehicle as written (m).
    pub reference_static_compression_m: [f64; 2],
    /// Travel left from the static position to the bump stop (m).
    pub travel_to_bump_m: [f64; 2],
    /// Travel to the bump stop of the vehicle as written (m).
    pub reference_travel_to_bump_m: [f64; 2],
}

impl LoadCaseStatics {
    /// The statics of `vehicle`'s load case; `None` without one.
    pub fn of(vehicle: &Vehicle) -> Option<LoadCaseStatics> {
        let l = vehicle.load_case.as_ref()?;
        let r = vehicle.unloaded();
        Some(LoadCaseStatics {
            name: l.name.clone(),
            payload_kg: l.payload_kg,
            total_mass_kg: vehicle.spec.mass.total_kg,
            axle_loads_kg: vehicle.axle_loads_kg(),
            static_compression_m: [vehicle.front.static_compression_m(), vehicle.rear.static_compression_m()],
            reference_static_compression_m: [r.front.static_compression_m(), r.rear.static_compression_m()],
            travel_to_bump_m: [vehicle.front.travel_to_bump_m(), vehicle.rear.travel_to_bump_m()],
            reference_travel_to_bump_m: [r.front.travel_to_bump_m(), r.rear.travel_to_bump_m()],
        })
    }
}

/// Everything `inspect` reports.
#[derive(Debug, Clone, Serialize)]
pub struct Inspection {
    /// Vehicle file.
    pub vehicle: String,
    /// The load case applied, with its statics; absent for the vehicle as written.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub load_case: Option<LoadCaseStatics>,
    /// Static wheel loads FL, FR, RL, RR from statics (N).
    pub wheel_loads_statics_n: [f64; 4],
    /// Static wheel loads FL, FR, RL, RR of the rapier model at rest after 1 s (N).
    pub wheel_loads_simulation_n: [f64; 4],
    /// The linearised 7-DOF ride model.
    pub ride: RideModel,
    /// Frequencies from free-vibration runs of the rapier model (dampers off, vertical tyre forces
    /// only).
    pub measured: MeasuredFrequencies,
    /// The linear single-track model.
    pub single_track: SingleTrack,
    /// Understeer gradient of the linear single-track model (deg/g).
    pub understeer_gradient_deg_per_g: f64,
    /// Steady-state cornering measured on the rapier model (ISO 4138 constant steering-wheel
    /// angle method).
    pub steady_state: SteadyStateHandling,
}

/// A steady left turn of the rapier model at `speed_m_s` with the handwheel held at
/// `handwheel_rad`, on a flat 600 m square, for `seconds` (means over the second half).
pub fn steady_turn(v: &FullVehicle, speed_m_s: f64, handwheel_rad: f64, seconds: f64) -> Result<SteadyTurn> {
    // A left-hand circle of radius up to ~150 m from (300, -140) stays on the square.
    let start = StartPose { x_m: 300.0, y_m: -140.0, yaw_rad: 0.0, speed_m_s };
    let mut sim = Simulation::new(v, Arc::new(RoadSurface::flat(600.0, 600.0)), start, SimOptions::default())?;
    let mut speed_ctl = crate::verification::manoeuvre::driver::SpeedController::new(0.5, 0.2);
    let dt = SimOptions::default().dt_s;
    let n = (seconds / dt) as usize;
    let (mut sum, mut count) = ([0.0; 4], 0.0);
    for i in 0..n {
        let (drive, brake) = speed_ctl.update(speed_m_s, sim.state().velocity_body_m_s[0], dt);
        sim.step(&Inputs { handwheel_rad, drive, brake })?;
        if i >= n / 2 {
            let s = sim.state();
            let speed = s.velocity_body_m_s[0].hypot(s.velocity_body_m_s[1]);
            let r = s.angular_velocity_body_rad_s[2];
            for (acc, x) in sum.iter_mut().zip([speed, speed * r, r, s.roll_pitch_yaw_rad[0]]) {
                *acc += x;
            }
            count += 1.0;
        }
    }
    let [speed, ay, r, roll] = sum.map(|x| x / count);
    let ratio = v.full()?.steering_ratio;
    Ok(SteadyTurn {
        speed_m_s: speed,
        lateral_accel_m_s2: ay,
        yaw_rate_rad_s: r,
        roll_rad: roll,
        steer_rad: handwheel_rad / ratio,
    })
}

/// ISO 4138 constant steering-wheel angle method: the handwheel held at the angle that gives
/// 0.3 g at 15 m/s on the linear single-track model, speeds stepped so the lateral acceleration
/// spans about 0.05 to 0.35 g (the linear range), 12 s a speed.
pub fn constant_steer_gradients(v: &FullVehicle, single_track: &SingleTrack) -> Result<SteadyStateHandling> {
    let l = v.wheelbase_m();
    let (v_ref, ay_ref) = (15.0, 0.3 * GRAVITY_M_S2);
    let k = single_track.understeer_gradient_rad_s2_per_m;
    let delta = l * ay_ref / (v_ref * v_ref) + k * ay_ref;
    let handwheel = delta * v.full()?.steering_ratio;
    let turns = [6.0, 8.0, 10.0, 12.0, 14.0, 16.0]
        .iter()
        .map(|&speed| steady_turn(v, speed, handwheel, 12.0))
        .collect::<Result<Vec<_>>>()?;
    let method = format!(
        "ISO 4138 constant steering-wheel angle: handwheel {:.1} deg, 6 to 16 m/s, 12 s each",
        handwheel.to_degrees()
    );
    Ok(SteadyStateHandling::from_turns(method, l, turns))
}

/// Static wheel loads FL, FR, RL, RR (N) by moments about the axles.
pub fn static_wheel_loads_n(v: &Vehicle) -> [f64; 4] {
    v.static_wheel_loads_n()
}

fn at_rest(v: &FullVehicle, options: SimOptions) -> Result<Simulation> {
    let start = StartPose { x_m: 20.0, y_m: 0.0, yaw_rad: 0.0, speed_m_s: 0.0 };
    Simulation::new(v, Arc::new(RoadSurface::flat(60.0, 8.0)), start, options)
}

/// Frequency (Hz) of a free oscillation from its upward zero crossings about the mean.
fn crossing_frequency_hz(x: &[f64], dt: f64) -> f64 {
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    let up: Vec<f64> = (1..x.len())
        .filter(|&i| x[i - 1] < mean && x[i] >= mean)
        .map(|i| (i - 1) as f64 + (mean - x[i - 1]) / (x[i] - x[i - 1]))
        .collect();
    if up.len() < 2 {
        return f64::NAN;
    }
    (up.len() - 1) as f64 / ((up[up.len() - 1] - up[0]) * dt)
}

/// Free vibration of the rapier model with dampers and tyre damping off, started with the
/// velocities of a linear mode shape; returns the frequency seen in `coordinate` (0 bounce,
/// 1 pitch, 2 roll, 3 front-left wheel-centre height, 5 rear axle height).
fn free_vibration_hz(v: &FullVehicle, shape: &[f64; 7], coordinate: usize, duration_s: f64) -> Result<f64> {
    let mut undamped = v.vehicle.clone();
    undamped.spec.tyre.vertical_damping_n_s_per_m = 0.0;
    for axle in [AxlePosition::Front, AxlePosition::Rear] {
        let s = undamped.axle(axle).strut.scales;
        undamped =
            undamped.with_scales(axle, crate::foundation::characteristic::Scales { spring: s.spring, damper: 0.0 });
    }
    // Vertical tyre springs only, like the 7-DOF model: the in-plane tyre forces would add the
    // roll-axis and pitch-centre kinematics that model leaves out.
    let mut sim =
        at_rest(&v.with_vehicle(undamped)?, SimOptions { horizontal_tyre_forces: false, ..SimOptions::default() })?;
    // Scale the shape to 0.05 m/s of largest translational velocity (or 0.05 rad/s).
    let largest = shape.iter().fold(0.0f64, |m, x| m.max(x.abs())).max(1e-12);
    let velocity: [f64; 7] = std::array::from_fn(|i| shape[i] * 0.05 / largest);
    sim.kick_mode(&velocity);
    let dt = SimOptions::default().dt_s;
    let n = (duration_s / dt) as usize;
    let mut x = Vec::with_capacity(n);
    for _ in 0..n {
        sim.step(&Inputs::default())?;
        let s = sim.state();
        x.push(match coordinate {
            0 => s.position_m[2],
            1 => s.roll_pitch_yaw_rad[1],
            2 => s.roll_pitch_yaw_rad[0],
            3 => s.corners[0].wheel_centre_m[2],
            _ => 0.5 * (s.corners[2].wheel_centre_m[2] + s.corners[3].wheel_centre_m[2]),
        });
    }
    Ok(crossing_frequency_hz(&x, dt))
}

/// Inspects `vehicle` (its scales applied).
pub fn inspect(vehicle: &Vehicle) -> Result<Inspection> {
    let full = FullVehicle::load(vehicle)?;
    let ride = ride_model(vehicle, &full.structure());
    let mut sim = at_rest(&full, SimOptions::default())?;
    for _ in 0..1000 {
        sim.step(&Inputs::default())?;
    }
    let loads: [f64; 4] = std::array::from_fn(|k| sim.state().corners[k].tyre_force_n[2]);
    let shape = |name: &str| ride.modes.iter().find(|m| m.name == name).map(|m| m.shape);
    let measure = |name: &str, coordinate: usize, seconds: f64| -> Result<f64> {
        match shape(name) {
            Some(s) => free_vibration_hz(&full, &s, coordinate, seconds),
            None => Ok(f64::NAN),
        }
    };
    // The in-phase front hop is the front mode whose wheel heaves share their sign.
    let front_hop = ride
        .modes
        .iter()
        .find(|m| m.name.starts_with("front_hop") && m.shape[3] * m.shape[4] > 0.0)
        .map(|m| m.name.clone())
        .unwrap_or_default();
    let measured = MeasuredFrequencies {
        bounce_hz: measure("bounce", 0, 8.0)?,
        pitch_hz: measure("pitch", 1, 8.0)?,
        roll_hz: measure("roll", 2, 8.0)?,
        front_hop_hz: measure(&front_hop, 3, 2.0)?,
        rear_hop_hz: measure("axle_heave", 5, 2.0)?,
    };
    let single_track = SingleTrack::new(vehicle, |fz| full.tyre().cornering_stiffness_n_per_rad(fz));
    let steady_state = constant_steer_gradients(&full, &single_track)?;
    Ok(Inspection {
        vehicle: vehicle.path.display().to_string(),
        load_case: LoadCaseStatics::of(vehicle),
        wheel_loads_statics_n: static_wheel_loads_n(vehicle),
        wheel_loads_simulation_n: loads,
        understeer_gradient_deg_per_g: single_track.understeer_gradient_deg_per_g(),
        ride,
        measured,
        single_track,
        steady_state,
    })
}
