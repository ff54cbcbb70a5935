//! The full vehicle's straight ride at constant speed over a synthesised two-track road: the
//! full-vehicle counterpart of the lumped models' ride run (seed section 4), so the seed's
//! indices can be computed from the rapier vehicle on the same road, speed and load.
//!
//! The run is an ordinary closed-loop manoeuvre run ([`closed_loop_on`]): the straight course,
//! the pure-pursuit driver and the PI speed controller started at the road load of the target
//! speed, on a road surface built from the [`RoadSpec`]'s profile ([`Profile::synthesize`]). The
//! profile is placed [`LEAD_M`] ahead of the front axle's start on a level lead-in, into which it
//! blends over the last [`BLEND_M`] (half cosine from 0 to each track's first height), so the
//! vehicle starts in equilibrium on the plane and the profile itself is driven unchanged. The
//! lumped models see the profile from x = 0 at t = 0; here the front axle reaches it after
//! `LEAD_M / speed`, the rear axle a wheelbase later: the same road and statistics, not the same
//! instants (both drop the first `transient_s`).

use crate::foundation::curves::Design;
use crate::foundation::error::{Error, Result};
use crate::foundation::road::{Profile, RoadSpec, RoadSurface, Terrain};
use crate::foundation::vehicle::{GRAVITY_M_S2, Vehicle};
use crate::verification::full_vehicle::FullVehicle;
use crate::verification::manoeuvre::{
    CourseSpec, Criteria, DriverSpec, Ending, Manoeuvre, ManoeuvreRoad, ManoeuvreSpec, RunSetup, SpeedSpec,
    closed_loop_on,
};
use crate::verification::metrics::body_point_accel_m_s2;
use std::sync::Arc;

/// Distance of the profile's start ahead of the front axle at the start (m).
pub const LEAD_M: f64 = 6.0;

/// Length of the lead-in's blend into the profile (m), ending where the profile starts.
pub const BLEND_M: f64 = 5.0;

/// Width of the ride road (m), centred on the course.
pub const ROAD_WIDTH_M: f64 = 8.0;

/// The CoG's start on a straight course (m): `verification::manoeuvre::course`'s start point.
const START_X_M: f64 = 8.0;

/// What a straight ride recorded after its transient, one sample per step.
#[derive(Debug, Clone, PartialEq)]
pub struct RideRecord {
    /// Sample interval (s).
    pub dt_s: f64,
    /// Body vertical acceleration (m/s^2, gravity excluded) at the point of the body over each
    /// axle's centre, front then rear (the half car's body CoG is the rear's).
    pub axle_accel_m_s2: [Vec<f64>; 2],
    /// Body vertical acceleration (m/s^2) over the four wheel centres FL, FR, RL, RR (a quarter
    /// car's body is one corner).
    pub corner_accel_m_s2: [Vec<f64>; 4],
    /// Tyre vertical loads FL, FR, RL, RR (N).
    pub tyre_load_n: [Vec<f64>; 4],
    /// Static tyre loads FL, FR, RL, RR (N) by the lever rule: half of each axle's sprung weight
    /// (sprung mass split by the CoG position) plus half its unsprung weight.
    pub static_tyre_load_n: [f64; 4],
    /// Body roll angle (rad).
    pub roll_rad: Vec<f64>,
    /// Forward speed (m/s).
    pub speed_m_s: Vec<f64>,
    /// Where the profile's x = 0 lies on the road the vehicle drove (m).
    pub profile_offset_m: f64,
}

impl RideRecord {
    /// Samples in the record.
    pub fn len(&self) -> usize {
        self.roll_rad.len()
    }

    /// Whether the record holds no sample.
    pub fn is_empty(&self) -> bool {
        self.roll_rad.is_empty()
    }

    /// Mean of each tyre load over the record (N).
    pub fn mean_tyre_load_n(&self) -> [f64; 4] {
        std::array::from_fn(|i| mean(&self.tyre_load_n[i]))
    }
}

fn mean(x: &[f64]) -> f64 {
    if x.is_empty() { f64::NAN } else { x.iter().sum::<f64>() / x.len() as f64 }
}

/// Static tyre loads FL, FR, RL, RR of `vehicle` by the lever rule (N).
pub fn static_tyre_loads_n(vehicle: &Vehicle) -> [f64; 4] {
    let wheel =
        |axle: &crate::foundation::vehicle::Axle| 0.5 * (axle.sprung_mass_kg + axle.unsprung_mass_kg) * GRAVITY_M_S2;
    let (f, r) = (wheel(&vehicle.front), wheel(&vehicle.rear));
    [f, f, r, r]
}

/// The road surface of a straight ride: `road`'s profile behind a level lead-in of
/// `offset_m`, blended in over its last [`BLEND_M`].
fn ride_surface(road: &RoadSpec, offset_m: f64, track_m: f64) -> RoadSurface {
    let z = Profile::synthesize(road);
    let dx = road.dx_m;
    let lead = (offset_m / dx).round() as usize;
    let mut p = Profile::flat(lead as f64 * dx + z.length_m(), dx);
    let start = lead as f64 * dx;
    for i in 0..p.len() {
        let x = i as f64 * dx;
        if i >= lead {
            p.z_left_m[i] = z.z_left_m[i - lead];
            p.z_right_m[i] = z.z_right_m[i - lead];
        } else {
            let u = ((x - (start - BLEND_M)) / BLEND_M).clamp(0.0, 1.0);
            let w = 0.5 - 0.5 * (std::f64::consts::PI * u).cos();
            p.z_left_m[i] = w * z.z_left_m[0];
            p.z_right_m[i] = w * z.z_right_m[0];
        }
    }
    RoadSurface::new(p, track_m, ROAD_WIDTH_M, 0.0, 0.25)
}

/// The straight-ride manoeuvre: the straight course on a smooth road of `length_m` (the
/// caller supplies the rough surface), `speed_m_s` held for `duration_s`.
fn ride_manoeuvre(length_m: f64, dx_m: f64, speed_m_s: f64, duration_s: f64) -> Result<Manoeuvre> {
    let spec = ManoeuvreSpec {
        name: format!("straight ride at {:.1} km/h", speed_m_s * 3.6),
        course: CourseSpec::Straight,
        road: ManoeuvreRoad {
            source: None,
            length_m,
            width_m: ROAD_WIDTH_M,
            dx_m,
            rough: None,
            disturbances: Vec::new(),
        },
        speed: SpeedSpec {
            target_kmh: Some(speed_m_s * 3.6),
            search: None,
            stop_after_m: None,
            stop_decel_m_s2: None,
            release_throttle_at_steer: false,
            coast_from_m: None,
            ramp_kmh_per_s: None,
            ramp_to_kmh: None,
        },
        // manoeuvres/ride.toml's driver.
        driver: DriverSpec {
            min_look_ahead_m: 6.0,
            preview_s: 0.8,
            yaw_damping: 0.0,
            feedforward_s: 0.0,
            speed_kp_per_m_s: 0.5,
            speed_ki_per_m: 0.1,
        },
        max_time_s: duration_s,
        steering: None,
        criteria: Criteria::default(),
    };
    Manoeuvre::built(spec)
}

/// A ride road built once for many rides: the surface of a [`RoadSpec`]'s profile behind the
/// level lead-in, for a vehicle of the given geometry (the lead depends on the CoG-to-front-axle
/// distance and the tracks). Building it (synthesis and height field) costs about as much as a
/// third of an 11 s ride at 2 cm spacing, so a map builds it once per case.
#[derive(Debug, Clone)]
pub struct RideRoad {
    surface: Arc<dyn Terrain>,
    spec: RoadSpec,
    offset_m: f64,
    cg_to_front_axle_m: f64,
}

impl RideRoad {
    /// The ride road of `road` for `vehicle`.
    pub fn new(vehicle: &Vehicle, road: &RoadSpec) -> Result<RideRoad> {
        road.validate("road")?;
        let a = vehicle.spec.geometry.cg_to_front_axle_m;
        let offset_m = START_X_M + a + LEAD_M;
        let surface: Arc<dyn Terrain> = Arc::new(ride_surface(road, offset_m, vehicle.mean_track_m()));
        Ok(RideRoad { surface, spec: road.clone(), offset_m, cg_to_front_axle_m: a })
    }
}

/// Drives `vehicle` with `design`'s scales applied straight at `speed_m_s` over `road` for `duration_s`
/// (1 kHz steps) and returns what it recorded after the first `transient_s`. Deterministic: the
/// same arguments give the same record bit for bit.
///
/// Errors when the road is too short for the run, when the run does not reach its time limit
/// (a rollover), or when the full vehicle fails (the guard).
pub fn straight_ride(
    vehicle: &FullVehicle,
    design: &Design,
    road: &RoadSpec,
    speed_m_s: f64,
    duration_s: f64,
    transient_s: f64,
) -> Result<RideRecord> {
    straight_ride_on(vehicle, design, &RideRoad::new(vehicle, road)?, speed_m_s, duration_s, transient_s)
}

/// [`straight_ride`] on a road built beforehand (for the same vehicle geometry).
pub fn straight_ride_on(
    vehicle: &FullVehicle,
    design: &Design,
    road: &RideRoad,
    speed_m_s: f64,
    duration_s: f64,
    transient_s: f64,
) -> Result<RideRecord> {
    if !(transient_s >= 0.0 && transient_s < duration_s) {
        return Err(Error::invalid(
            "transient_s",
            format!("must lie in [0, duration_s = {duration_s}), got {transient_s}"),
        ));
    }
    let v = vehicle.with_vehicle(design.apply(vehicle))?;
    let g = &v.spec.geometry;
    if g.cg_to_front_axle_m != road.cg_to_front_axle_m {
        return Err(Error::invalid("road", "was built for a vehicle of another CoG position"));
    }
    let offset = road.offset_m;
    let length = offset + road.spec.length_m;
    let needed = START_X_M + g.cg_to_front_axle_m + 1.05 * speed_m_s * duration_s + 2.0;
    if needed > length {
        return Err(Error::invalid(
            "road.length_m",
            format!(
                "{} m of profile is too short for {duration_s} s at {speed_m_s} m/s behind a {LEAD_M} m lead (need {:.0} m)",
                road.spec.length_m,
                needed - offset
            ),
        ));
    }
    let m = ride_manoeuvre(length, road.spec.dx_m, speed_m_s, duration_s)?;
    let setup = RunSetup { target_kmh: speed_m_s * 3.6, robot: None, amplitude_multiple: None };
    let run = closed_loop_on(&m, &setup, &v, Arc::clone(&road.surface))?;
    let t = &run.telemetry;
    if t.ending != Ending::TimeLimit {
        return Err(Error::numerical("straight ride", format!("ended in a {} before {duration_s} s", t.ending)));
    }
    let skip = (transient_s / t.dt_s).round() as usize;
    let (a, b) = (g.cg_to_front_axle_m, g.cg_to_rear_axle_m);
    let (tf, tr) = (0.5 * v.front.track_m, 0.5 * v.rear.track_m);
    let accel = |p: [f64; 2]| body_point_accel_m_s2(t, p).split_off(skip);
    let states = &t.states[skip..];
    Ok(RideRecord {
        dt_s: t.dt_s,
        axle_accel_m_s2: [accel([a, 0.0]), accel([-b, 0.0])],
        corner_accel_m_s2: [accel([a, tf]), accel([a, -tf]), accel([-b, tr]), accel([-b, -tr])],
        tyre_load_n: std::array::from_fn(|i| states.iter().map(|s| s.corners[i].tyre_force_n[2]).collect()),
        static_tyre_load_n: static_tyre_loads_n(&v),
        roll_rad: states.iter().map(|s| s.roll_pitch_yaw_rad[0]).collect(),
        speed_m_s: states.iter().map(|s| s.velocity_body_m_s[0]).collect(),
        profile_offset_m: offset,
    })
}
