//! Manoeuvre files (`manoeuvres/*.toml`): the course (ISO 3888-1 double lane change or a straight
//! ride track), the road under it, the speed programme, the driver and the pass criteria; and the
//! closed-loop run of the full vehicle through it, recorded as telemetry. A file may ask for a
//! set of independent runs: the FMVSS 126 amplitude series in both steering directions
//! ([`run_series`]) or the ISO 3888 entry-speed search ([`run_speed_search`]).
//!
//! ISO 3888-1 geometry (REFERENCE section 4), vehicle width b: section 1, 15 m long,
//! 1.1 b + 0.25 wide; section 2, a 30 m gap; section 3, 25 m long, 1.2 b + 0.25 wide, its centre
//! line offset 3.5 m to the left of section 1's (ridelab's convention: the standard's text on
//! where the 3.5 m is measured could not be confirmed); section 4, a 25 m gap; section 5, 15 m
//! long, 1.3 b + 0.25 wide, aligned with section 1; then a 15 m exit. Cones stand on both lane
//! edges at the start, middle and end of sections 1, 3 and 5.

use crate::driver::{CirclePath, LateralPath, Path, PurePursuit, RobotState, SpeedController, SteeringRobot};
use crate::error::{Error, Result, check_positive, check_range};
use crate::road::{Disturbance, Profile, RoadSurface, Spectrum};
use crate::sim::{Inputs, SimOptions, Simulation, StartPose, VehicleState};
use crate::vehicle::Vehicle;
use serde::{Deserialize, Serialize};
use std::path::{Path as FsPath, PathBuf};

/// The course.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum CourseSpec {
    /// ISO 3888-1 double lane change; section 1 starts at `entry_x_m`.
    Iso3888_1 {
        /// Distance of section 1's start from the road's origin (m).
        entry_x_m: f64,
    },
    /// ISO 3888-2 obstacle avoidance; section 1 starts at `entry_x_m`.
    Iso3888_2 {
        /// Distance of section 1's start from the road's origin (m).
        entry_x_m: f64,
    },
    /// A straight run along y = 0 (ride tests).
    Straight,
    /// ISO 4138 constant radius: a left-hand circle of `radius_m` centred on the road's middle;
    /// the run starts on it, heading +x.
    ConstantRadius {
        /// Path radius (m).
        radius_m: f64,
    },
}

/// A rough section of the road.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RoughSpec {
    /// Spectrum (ISO 8608 class or Robson).
    pub spectrum: Spectrum,
    /// Start of the rough section (m).
    pub from_m: f64,
    /// End of the rough section (m).
    pub to_m: f64,
    /// Random seed.
    pub seed: u64,
}

/// The road of a manoeuvre: smooth except for an optional rough section and disturbances.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ManoeuvreRoad {
    /// Length (m).
    pub length_m: f64,
    /// Width (m), centred on y = 0 (the course's lateral offsets must fit in it).
    pub width_m: f64,
    /// Longitudinal sample spacing (m).
    #[serde(default = "default_dx")]
    pub dx_m: f64,
    /// Rough section.
    pub rough: Option<RoughSpec>,
    /// Discrete disturbances.
    #[serde(default)]
    pub disturbances: Vec<Disturbance>,
}

fn default_dx() -> f64 {
    0.05
}

/// Speed programme.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpeedSpec {
    /// Entry and target speed (km/h); absent with a `search`, which sets it run by run.
    pub target_kmh: Option<f64>,
    /// The ISO 3888 entry-speed search: one run per entry speed.
    pub search: Option<SpeedSearch>,
    /// Brake to a stop once the CoG passes this distance (m); absent: keep the speed.
    pub stop_after_m: Option<f64>,
    /// Release the throttle (coast) from the start of an open-loop steering input.
    #[serde(default)]
    pub release_throttle_at_steer: bool,
    /// Release the throttle (coast) once the CoG passes this distance (m), e.g. the entry of
    /// ISO 3888-2.
    pub coast_from_m: Option<f64>,
    /// Raise the target speed from `target_kmh` at this rate (km/h per s), e.g. for the ISO 4138
    /// constant-radius test; absent: constant.
    pub ramp_kmh_per_s: Option<f64>,
    /// Highest target of the ramp (km/h).
    pub ramp_to_kmh: Option<f64>,
}

impl SpeedSpec {
    /// Target speed (m/s) at time `t_s` for the entry speed `target_kmh` (the ramp starts there).
    pub fn target_m_s(&self, target_kmh: f64, t_s: f64) -> f64 {
        let kmh = match (self.ramp_kmh_per_s, self.ramp_to_kmh) {
            (Some(rate), top) => (target_kmh + rate * t_s).min(top.unwrap_or(f64::INFINITY)),
            (None, _) => target_kmh,
        };
        kmh / 3.6
    }
}

/// The entry-speed search of ISO 3888-1 and ISO 3888-2 (ISO 3888-2 asks for the highest entry
/// speed at which the vehicle passes the course without a cone hit): independent runs at the
/// entry speeds `from_kmh`, `from_kmh + step_kmh`, ... up to `to_kmh`, in ascending order. The
/// first speed that fails a criterion ends the search, unless `continue_after_failure`; either
/// way the result is the highest speed below the first failure.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpeedSearch {
    /// Lowest entry speed (km/h).
    pub from_kmh: f64,
    /// Increment (km/h).
    pub step_kmh: f64,
    /// Highest entry speed (km/h); the last run is the last whole step not above it.
    pub to_kmh: f64,
    /// Run the speeds above the first failure too (for a map; they do not change the result).
    #[serde(default)]
    pub continue_after_failure: bool,
}

/// One entry speed of a search.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SearchSpeed {
    /// Position in the search, from 1.
    pub index: usize,
    /// Entry speed (km/h).
    pub entry_kmh: f64,
}

impl SearchSpeed {
    /// A label for tables: `62.0 km/h`.
    pub fn label(&self) -> String {
        format!("{:.1} km/h", self.entry_kmh)
    }

    /// The run's output sub-directory: `12_62.0kmh`.
    pub fn dir_name(&self) -> String {
        format!("{:02}_{:.1}kmh", self.index, self.entry_kmh)
    }
}

impl SpeedSearch {
    /// The entry speeds in run order: `from + i step` for `i = 0, 1, ...` while not above `to`
    /// (to 1e-9 km/h, so that a whole number of steps reaches `to` exactly).
    pub fn speeds(&self) -> Vec<SearchSpeed> {
        let n = ((self.to_kmh - self.from_kmh) / self.step_kmh + 1e-9).floor().max(0.0) as usize + 1;
        (0..n.min(MAX_SERIES_RUNS + 1))
            .map(|i| {
                let kmh = self.from_kmh + i as f64 * self.step_kmh;
                SearchSpeed { index: i + 1, entry_kmh: (kmh * 1e9).round() / 1e9 }
            })
            .collect()
    }
}

/// An open-loop steering input (angles in degrees of handwheel).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum SteeringSpec {
    /// Slowly increasing steer (SIS): gives delta_0.3g.
    Ramp {
        /// Start (s).
        start_s: f64,
        /// Handwheel rate (deg/s).
        rate_deg_s: f64,
    },
    /// ISO 7401 step steer.
    Step {
        /// Start (s).
        start_s: f64,
        /// Final handwheel angle.
        amplitude: Amplitude,
        /// Handwheel rate (deg/s).
        rate_deg_s: f64,
    },
    /// FMVSS 126 sine with dwell.
    SineWithDwell {
        /// Start of steer (s).
        start_s: f64,
        /// Amplitude; with a `series`, only its `sis_file` and `max_deg` (the cap).
        amplitude: Amplitude,
        /// Frequency (Hz).
        frequency_hz: f64,
        /// Dwell (s).
        dwell_s: f64,
        /// The FMVSS 126 amplitude series (S7.9.3, S7.9.4): one run per amplitude and direction.
        series: Option<AmplitudeSeries>,
    },
    /// NHTSA fishhook with roll-rate dwell.
    Fishhook {
        /// Start (s).
        start_s: f64,
        /// Amplitude.
        amplitude: Amplitude,
        /// Handwheel rate (deg/s).
        rate_deg_s: f64,
        /// Roll rate that ends the dwell (deg/s).
        dwell_roll_rate_deg_s: f64,
        /// Hold at the countersteer (s).
        hold_s: f64,
    },
}

/// A handwheel amplitude: in degrees, or a multiple of delta_0.3g found by running an SIS file
/// (relative to this manoeuvre file) with the same vehicle; optionally capped.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Amplitude {
    /// Amplitude (deg).
    pub deg: Option<f64>,
    /// Multiple of delta_0.3g.
    pub sis_multiple: Option<f64>,
    /// The SIS manoeuvre that finds delta_0.3g.
    pub sis_file: Option<PathBuf>,
    /// Largest amplitude (deg).
    pub max_deg: Option<f64>,
}

/// Direction of a sine with dwell's first half-wave (FMVSS 126 S7.9: one series steering
/// counter-clockwise, to the left, first and one clockwise, to the right, first).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SteerDirection {
    /// Counter-clockwise first: positive handwheel angle (ISO 8855).
    Left,
    /// Clockwise first: the mirrored input, negative handwheel angle.
    Right,
}

impl SteerDirection {
    /// Sign of the first half-wave's handwheel angle: +1 left, -1 right.
    pub fn sign(self) -> f64 {
        match self {
            SteerDirection::Left => 1.0,
            SteerDirection::Right => -1.0,
        }
    }

    /// `left` or `right`.
    pub fn name(self) -> &'static str {
        match self {
            SteerDirection::Left => "left",
            SteerDirection::Right => "right",
        }
    }
}

fn both_directions() -> Vec<SteerDirection> {
    vec![SteerDirection::Left, SteerDirection::Right]
}

/// An amplitude series in multiples of delta_0.3g (FMVSS 126 S7.9.3-S7.9.4): from
/// `from_sis_multiple` in steps of `step_sis_multiple` up to the final amplitude, the larger of
/// `to_sis_multiple` delta_0.3g and `min_last_deg`, capped at the amplitude's `max_deg`; once
/// per steering direction, in the order given (S7.9: both, left first, by default).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AmplitudeSeries {
    /// First amplitude (multiple of delta_0.3g; the standard's 1.5).
    pub from_sis_multiple: f64,
    /// Increment (multiple of delta_0.3g; the standard's 0.5).
    pub step_sis_multiple: f64,
    /// Last amplitude (multiple of delta_0.3g; the standard's 6.5).
    pub to_sis_multiple: f64,
    /// The last amplitude is at least this (deg; the standard's 270).
    #[serde(default)]
    pub min_last_deg: f64,
    /// The directions of the first half-wave, one series each, run in this order.
    #[serde(default = "both_directions")]
    pub directions: Vec<SteerDirection>,
}

/// Most runs one series may ask for.
pub const MAX_SERIES_RUNS: usize = 100;

/// One amplitude of a series in one steering direction.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SeriesAmplitude {
    /// Direction of the first half-wave.
    pub direction: SteerDirection,
    /// Position in the direction's series, from 1.
    pub index: usize,
    /// Amplitude as a multiple of delta_0.3g.
    pub sis_multiple: f64,
    /// Handwheel amplitude (deg), its magnitude; the handwheel's first half-wave has the
    /// direction's sign.
    pub amplitude_deg: f64,
}

impl SeriesAmplitude {
    /// A label for tables: `left 1.5 x (31.0 deg)`, `right 6.25 x (300.0 deg)`.
    pub fn label(&self) -> String {
        let k = self.sis_multiple;
        let k = if ((k * 10.0).round() - k * 10.0).abs() < 1e-6 { format!("{k:.1}") } else { format!("{k:.2}") };
        format!("{} {k} x ({:.1} deg)", self.direction.name(), self.amplitude_deg)
    }

    /// The run's output sub-directory: `left_01_31.0deg`.
    pub fn dir_name(&self) -> String {
        format!("{}_{:02}_{:.1}deg", self.direction.name(), self.index, self.amplitude_deg)
    }

    /// The signed handwheel amplitude (deg): positive left first, negative right first.
    pub fn signed_deg(&self) -> f64 {
        self.direction.sign() * self.amplitude_deg
    }
}

impl AmplitudeSeries {
    /// The amplitudes of the series for `delta_0_3g_deg`, in the order they are run, capped at
    /// `cap_deg`: for each direction, `k_i = from + i step` while `k_i delta` lies below the
    /// final amplitude `min(max(to delta, min_last_deg), cap)`, then the final amplitude itself
    /// (S7.9.4: the last run is that amplitude even when it is not a whole step).
    pub fn amplitudes(&self, delta_0_3g_deg: f64, cap_deg: Option<f64>) -> Vec<SeriesAmplitude> {
        let last = (self.to_sis_multiple * delta_0_3g_deg).max(self.min_last_deg).min(cap_deg.unwrap_or(f64::INFINITY));
        let tol = 1e-9 * last.abs().max(1.0);
        let mut one = Vec::new();
        for i in 0.. {
            let k = self.from_sis_multiple + i as f64 * self.step_sis_multiple;
            let deg = k * delta_0_3g_deg;
            if deg >= last - tol || one.len() > MAX_SERIES_RUNS {
                break;
            }
            one.push((k, deg));
        }
        one.push((last / delta_0_3g_deg, last));
        self.directions
            .iter()
            .flat_map(|&direction| {
                one.iter().enumerate().map(move |(i, &(sis_multiple, amplitude_deg))| SeriesAmplitude {
                    direction,
                    index: i + 1,
                    sis_multiple,
                    amplitude_deg,
                })
            })
            .collect()
    }
}

/// Driver settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DriverSpec {
    /// Shortest look-ahead (m).
    pub min_look_ahead_m: f64,
    /// Preview time (s).
    pub preview_s: f64,
    /// Weight of the predicted yaw (yaw rate over half the preview) in the course angle the
    /// follower steers from; 0 is classic pure pursuit.
    #[serde(default)]
    pub yaw_damping: f64,
    /// Curvature feed-forward time (s); 0 turns it off.
    #[serde(default)]
    pub feedforward_s: f64,
    /// Speed controller proportional gain (demand per m/s).
    #[serde(default = "default_kp")]
    pub speed_kp_per_m_s: f64,
    /// Speed controller integral gain (demand per m).
    #[serde(default = "default_ki")]
    pub speed_ki_per_m: f64,
}

fn default_kp() -> f64 {
    0.5
}

fn default_ki() -> f64 {
    0.1
}

/// Pass criteria; each absent one is not checked.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Criteria {
    /// No cone may be hit.
    #[serde(default)]
    pub no_cone_hit: bool,
    /// No two wheels of one side may lift 50.8 mm or more.
    #[serde(default)]
    pub no_two_wheel_lift: bool,
    /// Largest |roll angle| (deg).
    pub max_roll_deg: Option<f64>,
    /// FMVSS 126 lateral stability and responsiveness (sine with dwell only).
    #[serde(default)]
    pub fmvss126: bool,
    /// ISO 7401 (step steer only): longest yaw-rate response time (s).
    pub max_yaw_rate_response_time_s: Option<f64>,
    /// ISO 7401: longest lateral-acceleration response time (s).
    pub max_lateral_accel_response_time_s: Option<f64>,
    /// ISO 7401: longest yaw-rate peak response time (s).
    pub max_yaw_rate_peak_response_time_s: Option<f64>,
    /// ISO 7401: largest yaw-rate overshoot, peak / steady - 1.
    pub max_yaw_rate_overshoot: Option<f64>,
    /// ISO 4138 (constant radius only): least understeer gradient (deg/g).
    pub min_understeer_gradient_deg_per_g: Option<f64>,
    /// ISO 4138: largest understeer gradient (deg/g).
    pub max_understeer_gradient_deg_per_g: Option<f64>,
    /// ISO 4138: largest roll gradient (deg/g).
    pub max_roll_gradient_deg_per_g: Option<f64>,
    /// Entry-speed search only: least highest passing entry speed (km/h); absent, the search
    /// passes when its lowest speed passes.
    pub min_passing_entry_kmh: Option<f64>,
}

impl Criteria {
    /// The ISO 7401 step-steer criteria given, by key.
    pub fn step_response_limits(&self) -> [(&'static str, Option<f64>); 4] {
        [
            ("max_yaw_rate_response_time_s", self.max_yaw_rate_response_time_s),
            ("max_lateral_accel_response_time_s", self.max_lateral_accel_response_time_s),
            ("max_yaw_rate_peak_response_time_s", self.max_yaw_rate_peak_response_time_s),
            ("max_yaw_rate_overshoot", self.max_yaw_rate_overshoot),
        ]
    }
}

/// A manoeuvre file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ManoeuvreSpec {
    /// Display name.
    pub name: String,
    /// Course.
    pub course: CourseSpec,
    /// Road.
    pub road: ManoeuvreRoad,
    /// Speed programme.
    pub speed: SpeedSpec,
    /// Driver.
    pub driver: DriverSpec,
    /// Longest run (s).
    pub max_time_s: f64,
    /// Open-loop steering; absent: the driver follows the course's path.
    pub steering: Option<SteeringSpec>,
    /// Pass criteria.
    #[serde(default)]
    pub criteria: Criteria,
}

/// The lane edge a cone marks, seen in the direction of travel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ConeEdge {
    /// Left edge (larger y).
    Left,
    /// Right edge.
    Right,
}

/// Where along its section a cone stands.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ConeStation {
    /// The section's beginning.
    Start,
    /// Its middle.
    Middle,
    /// Its end.
    End,
}

/// A cone of the course.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Cone {
    /// Position (m).
    pub x_m: f64,
    /// Lateral position (m).
    pub y_m: f64,
    /// Section of the course it marks (1, 3 or 5).
    pub section: u8,
    /// Lane edge it marks.
    pub edge: ConeEdge,
    /// Where along the section it stands.
    pub station: ConeStation,
}

impl Cone {
    /// A label: `s3 left start`.
    pub fn label(&self) -> String {
        let edge = match self.edge {
            ConeEdge::Left => "left",
            ConeEdge::Right => "right",
        };
        let station = match self.station {
            ConeStation::Start => "start",
            ConeStation::Middle => "middle",
            ConeStation::End => "end",
        };
        format!("s{} {edge} {station}", self.section)
    }
}

/// The cones of lane sections `(start, end, centre line y, width, section)`: at the start,
/// middle and end of each, on both edges.
fn lane_cones(sections: &[(f64, f64, f64, f64, u8)]) -> Vec<Cone> {
    let mut cones = Vec::new();
    for &(a, e, yc, w, section) in sections {
        for (x_m, station) in [(a, ConeStation::Start), (0.5 * (a + e), ConeStation::Middle), (e, ConeStation::End)] {
            for (y_m, edge) in [(yc + w / 2.0, ConeEdge::Left), (yc - w / 2.0, ConeEdge::Right)] {
                cones.push(Cone { x_m, y_m, section, edge, station });
            }
        }
    }
    cones
}

/// The half-cosine step from 0 to 1 as `u` goes from 0 to 1 (held outside), `(1 - cos(pi u)) / 2`:
/// the lane transitions of the reference paths and the tapers of rough sections.
fn half_cosine(u: f64) -> f64 {
    0.5 - 0.5 * (std::f64::consts::PI * u.clamp(0.0, 1.0)).cos()
}

/// The half-cosine step from `a` to `e` at `x`.
fn blend(x: f64, a: f64, e: f64) -> f64 {
    half_cosine((x - a) / (e - a))
}

/// Start of the lane-change and straight courses: CoG at x = 8 m on y = 0.
const START_M: [f64; 2] = [8.0, 0.0];

/// The course built for one vehicle: path, cones and start.
#[derive(Debug, Clone, PartialEq)]
pub struct Course {
    /// Reference path for the driver.
    pub path: Path,
    /// Cones.
    pub cones: Vec<Cone>,
    /// Where the run starts: CoG position (m), heading +x.
    pub start_m: [f64; 2],
    /// Where a lane-change course begins (m): its entry speed is measured there.
    pub entry_x_m: Option<f64>,
}

impl ManoeuvreSpec {
    /// Reads and checks a manoeuvre file.
    pub fn load(path: &FsPath) -> Result<ManoeuvreSpec> {
        let m: ManoeuvreSpec = crate::io::read_toml(path)?;
        m.validate(path)?;
        Ok(m)
    }

    /// Checks the values.
    pub fn validate(&self, f: &FsPath) -> Result<()> {
        check_range(f, "road.length_m", self.road.length_m, 20.0, 20_000.0)?;
        check_range(f, "road.width_m", self.road.width_m, 3.0, 1000.0)?;
        check_range(f, "road.dx_m", self.road.dx_m, 0.005, 1.0)?;
        match (self.speed.target_kmh, &self.speed.search) {
            (Some(v), None) => {
                check_range(f, "speed.target_kmh", v, 1.0, 250.0)?;
            }
            (None, Some(search)) => self.validate_search(f, search)?,
            (Some(_), Some(_)) => {
                return Err(Error::input(
                    f,
                    "speed.target_kmh",
                    "give either `target_kmh` or `search` (the search sets the entry speed), not both",
                ));
            }
            (None, None) => {
                return Err(Error::input(f, "speed.target_kmh", "missing (or give an entry-speed `search`)"));
            }
        }
        check_positive(f, "driver.min_look_ahead_m", self.driver.min_look_ahead_m)?;
        check_range(f, "driver.preview_s", self.driver.preview_s, 0.0, 10.0)?;
        check_range(f, "max_time_s", self.max_time_s, 0.1, 3600.0)?;
        if let Some(r) = &self.road.rough {
            r.spectrum.validate(f, "road.rough.spectrum")?;
            if !(r.from_m >= 0.0 && r.to_m > r.from_m && r.to_m <= self.road.length_m) {
                return Err(Error::input(f, "road.rough", "needs 0 <= from_m < to_m <= road.length_m"));
            }
        }
        for (i, d) in self.road.disturbances.iter().enumerate() {
            d.validate(f, &format!("road.disturbances[{i}]"), self.road.length_m, self.road.dx_m)?;
        }
        match self.course {
            CourseSpec::Iso3888_1 { entry_x_m } => {
                check_range(f, "course.entry_x_m", entry_x_m, 10.0, self.road.length_m - 130.0)?;
            }
            CourseSpec::Iso3888_2 { entry_x_m } => {
                check_range(f, "course.entry_x_m", entry_x_m, 10.0, self.road.length_m - 70.0)?;
            }
            CourseSpec::Straight => {}
            CourseSpec::ConstantRadius { radius_m } => {
                check_range(f, "course.radius_m", radius_m, 10.0, 1000.0)?;
                let need = 2.0 * radius_m + 20.0;
                for (key, v) in [("road.length_m", self.road.length_m), ("road.width_m", self.road.width_m)] {
                    if v < need {
                        return Err(Error::input(
                            f,
                            key,
                            format!("{v} m cannot hold the {radius_m} m circle with 10 m to spare (need {need} m)"),
                        ));
                    }
                }
            }
        }
        if let Some(rate) = self.speed.ramp_kmh_per_s {
            check_range(f, "speed.ramp_kmh_per_s", rate, 0.0, 36.0)?;
            if self.speed.search.is_some() {
                return Err(Error::input(f, "speed.ramp_kmh_per_s", "a ramp needs `target_kmh`, not a `search`"));
            }
        }
        if let Some(top) = self.speed.ramp_to_kmh {
            check_range(f, "speed.ramp_to_kmh", top, self.speed.target_kmh.unwrap_or(1.0), 250.0)?;
            if self.speed.ramp_kmh_per_s.is_none() {
                return Err(Error::input(f, "speed.ramp_to_kmh", "needs `ramp_kmh_per_s`"));
            }
        }
        let is_circle = matches!(self.course, CourseSpec::ConstantRadius { .. });
        for (key, limit) in [
            ("min_understeer_gradient_deg_per_g", self.criteria.min_understeer_gradient_deg_per_g),
            ("max_understeer_gradient_deg_per_g", self.criteria.max_understeer_gradient_deg_per_g),
            ("max_roll_gradient_deg_per_g", self.criteria.max_roll_gradient_deg_per_g),
        ] {
            if let Some(limit) = limit {
                let key = format!("criteria.{key}");
                check_range(f, &key, limit, -100.0, 100.0)?;
                if !is_circle {
                    return Err(Error::input(
                        f,
                        key,
                        "an ISO 4138 criterion needs `course.type = \"constant_radius\"`",
                    ));
                }
            }
        }
        let is_step = matches!(self.steering, Some(SteeringSpec::Step { .. }));
        for (key, limit) in self.criteria.step_response_limits() {
            if let Some(limit) = limit {
                let key = format!("criteria.{key}");
                check_range(f, &key, limit, 0.0, 100.0)?;
                if !is_step {
                    return Err(Error::input(f, key, "an ISO 7401 criterion needs `steering.type = \"step\"`"));
                }
            }
        }
        if let Some(min) = self.criteria.min_passing_entry_kmh {
            let key = "criteria.min_passing_entry_kmh";
            let Some(search) = &self.speed.search else {
                return Err(Error::input(f, key, "needs an entry-speed search (`speed.search`)"));
            };
            check_range(f, key, min, 1.0, search.to_kmh)?;
        }
        if let Some(SteeringSpec::SineWithDwell { amplitude, series: Some(series), .. }) = &self.steering {
            let key = "steering.series";
            check_positive(f, &format!("{key}.from_sis_multiple"), series.from_sis_multiple)?;
            check_positive(f, &format!("{key}.step_sis_multiple"), series.step_sis_multiple)?;
            check_positive(f, &format!("{key}.to_sis_multiple"), series.to_sis_multiple)?;
            check_range(f, &format!("{key}.min_last_deg"), series.min_last_deg, 0.0, 3600.0)?;
            if series.to_sis_multiple < series.from_sis_multiple {
                return Err(Error::input(
                    f,
                    format!("{key}.to_sis_multiple"),
                    format!(
                        "must be >= from_sis_multiple ({}), got {}",
                        series.from_sis_multiple, series.to_sis_multiple
                    ),
                ));
            }
            let n = (series.to_sis_multiple - series.from_sis_multiple) / series.step_sis_multiple;
            if n > MAX_SERIES_RUNS as f64 {
                return Err(Error::input(f, key, format!("asks for more than {MAX_SERIES_RUNS} runs")));
            }
            if amplitude.deg.is_some() || amplitude.sis_multiple.is_some() || amplitude.sis_file.is_none() {
                return Err(Error::input(
                    f,
                    "steering.amplitude",
                    "with a series give only `sis_file` (and `max_deg`): the series sets the multiples",
                ));
            }
            if let Some(cap) = amplitude.max_deg {
                check_positive(f, "steering.amplitude.max_deg", cap)?;
            }
            let d = &series.directions;
            let each_once = d.iter().enumerate().all(|(i, x)| !d[..i].contains(x));
            if d.is_empty() || !each_once {
                return Err(Error::input(
                    f,
                    format!("{key}.directions"),
                    "give \"left\", \"right\" or both, each once (FMVSS 126 S7.9 runs both)",
                ));
            }
        }
        Ok(())
    }

    /// Checks an entry-speed search: speeds within 1..250 km/h, `step_kmh > 0`,
    /// `to_kmh >= from_kmh`, at most [`MAX_SERIES_RUNS`] runs, an ISO 3888 course, no amplitude
    /// series besides.
    fn validate_search(&self, f: &FsPath, search: &SpeedSearch) -> Result<()> {
        let key = "speed.search";
        check_range(f, &format!("{key}.from_kmh"), search.from_kmh, 1.0, 250.0)?;
        check_range(f, &format!("{key}.to_kmh"), search.to_kmh, 1.0, 250.0)?;
        check_positive(f, &format!("{key}.step_kmh"), search.step_kmh)?;
        if search.to_kmh < search.from_kmh {
            return Err(Error::input(
                f,
                format!("{key}.to_kmh"),
                format!("must be >= from_kmh ({}), got {}", search.from_kmh, search.to_kmh),
            ));
        }
        if (search.to_kmh - search.from_kmh) / search.step_kmh >= MAX_SERIES_RUNS as f64 {
            return Err(Error::input(f, key, format!("asks for more than {MAX_SERIES_RUNS} runs")));
        }
        if !matches!(self.course, CourseSpec::Iso3888_1 { .. } | CourseSpec::Iso3888_2 { .. }) {
            return Err(Error::input(
                f,
                key,
                "an entry-speed search needs `course.type = \"iso3888_1\"` or `\"iso3888_2\"`",
            ));
        }
        if self.series().is_some() {
            return Err(Error::input(f, key, "one series per file: not with `steering.series`"));
        }
        Ok(())
    }

    /// The amplitude series of the steering input, if it has one.
    pub fn series(&self) -> Option<&AmplitudeSeries> {
        match &self.steering {
            Some(SteeringSpec::SineWithDwell { series, .. }) => series.as_ref(),
            _ => None,
        }
    }

    /// The course for a vehicle of width `width_m`; errors when a lane is narrower than it.
    pub fn course(&self, file: &FsPath, width_m: f64) -> Result<Course> {
        let dx = 0.25;
        let n = (self.road.length_m / dx) as usize + 1;
        match self.course {
            CourseSpec::Straight => Ok(Course {
                path: Path::Lateral(LateralPath { x0_m: 0.0, dx_m: dx, y_m: vec![0.0; n] }),
                cones: vec![],
                start_m: START_M,
                entry_x_m: None,
            }),
            CourseSpec::ConstantRadius { radius_m } => {
                let centre_m = [0.5 * self.road.length_m, 0.0];
                Ok(Course {
                    path: Path::Circle(CirclePath { centre_m, radius_m }),
                    cones: vec![],
                    start_m: [centre_m[0], -radius_m],
                    entry_x_m: None,
                })
            }
            CourseSpec::Iso3888_2 { entry_x_m: x0 } => {
                // ISO 3888-2: 12 m at 1.1 b + 0.25; 13.5 m gap; 11 m at b + 1, its right edge 1 m
                // left of section 1's left edge; 12.5 m gap; 12 m exit 3 m wide whose right edge
                // is aligned with section 1's right edge (ridelab's reading of the layout).
                let b = width_m;
                let w1 = 1.1 * b + 0.25;
                let w3 = b + 1.0;
                let w5 = 3.0;
                let y3 = 0.5 * w1 + 1.0 + 0.5 * w3;
                let y5 = -0.5 * w1 + 0.5 * w5;
                if y3 + 0.5 * w3 + 1.0 > self.road.width_m / 2.0 {
                    return Err(Error::input(
                        file,
                        "road.width_m",
                        format!("{} m is too narrow for the avoidance lane", self.road.width_m),
                    ));
                }
                let sections = [
                    (x0, x0 + 12.0, 0.0, w1, 1u8),
                    (x0 + 25.5, x0 + 36.5, y3, w3, 3),
                    (x0 + 49.0, x0 + 61.0, y5, w5, 5),
                ];
                let cones = lane_cones(&sections);
                let y = (0..n)
                    .map(|i| {
                        let x = i as f64 * dx;
                        y3 * blend(x, x0 + 10.0, x0 + 27.0) + (y5 - y3) * blend(x, x0 + 34.0, x0 + 51.0)
                    })
                    .collect();
                Ok(Course {
                    path: Path::Lateral(LateralPath { x0_m: 0.0, dx_m: dx, y_m: y }),
                    cones,
                    start_m: START_M,
                    entry_x_m: Some(x0),
                })
            }
            CourseSpec::Iso3888_1 { entry_x_m: x0 } => {
                let b = width_m;
                let widths = [1.1 * b + 0.25, 1.2 * b + 0.25, 1.3 * b + 0.25];
                for (w, s) in widths.iter().zip([1, 3, 5]) {
                    if *w <= b {
                        return Err(Error::input(
                            file,
                            "course",
                            format!("lane of section {s} ({w:.2} m) is not wider than the vehicle ({b:.2} m)"),
                        ));
                    }
                }
                let offset = 3.5;
                if offset + widths[1] / 2.0 + 1.0 > self.road.width_m / 2.0 {
                    return Err(Error::input(
                        file,
                        "road.width_m",
                        format!("{} m is too narrow for the 3.5 m lane offset", self.road.width_m),
                    ));
                }
                let sections = [
                    (x0, x0 + 15.0, 0.0, widths[0], 1u8),
                    (x0 + 45.0, x0 + 70.0, offset, widths[1], 3),
                    (x0 + 95.0, x0 + 110.0, 0.0, widths[2], 5),
                ];
                let cones = lane_cones(&sections);
                // Reference path: lane centres joined by half-cosine transitions that begin 5 m before a
                // section ends and finish 5 m into the next, using the lanes' slack (within 0.2 m of
                // the lane centre at the cones) to lower the lateral acceleration asked for.
                let y = (0..n)
                    .map(|i| {
                        let x = i as f64 * dx;
                        offset * (blend(x, x0 + 10.0, x0 + 50.0) - blend(x, x0 + 65.0, x0 + 100.0))
                    })
                    .collect();
                Ok(Course {
                    path: Path::Lateral(LateralPath { x0_m: 0.0, dx_m: dx, y_m: y }),
                    cones,
                    start_m: START_M,
                    entry_x_m: Some(x0),
                })
            }
        }
    }

    /// The road surface: smooth, with the rough section (half-cosine tapers of 5 m at its ends)
    /// and the disturbances.
    pub fn road_surface(&self, track_m: f64) -> RoadSurface {
        let r = &self.road;
        let mut profile = Profile::flat(r.length_m, r.dx_m);
        if let Some(rough) = &r.rough {
            let mut spec = crate::road::RoadSpec::new(rough.spectrum.clone(), r.length_m, r.dx_m, rough.seed);
            spec.n_min_cycle_per_m = 0.05;
            let z = Profile::synthesize(&spec);
            for i in 0..profile.len() {
                let x = i as f64 * r.dx_m;
                let w = half_cosine((x - rough.from_m) / 5.0).min(half_cosine((rough.to_m - x) / 5.0));
                profile.z_left_m[i] = w * z.z_left_m[i];
                profile.z_right_m[i] = w * z.z_right_m[i];
            }
        }
        for d in &r.disturbances {
            profile.add(d);
        }
        RoadSurface::new(profile, track_m, r.width_m, 0.0, 0.25)
    }
}

/// Everything recorded of a run, one sample per step.
#[derive(Debug, Clone, Default)]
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
    pub ending: String,
    /// Open-loop steering: beginning and completion of steer (s), and the amplitude used (rad).
    pub steer_window_s: Option<(f64, Option<f64>)>,
    /// Handwheel amplitude of an open-loop input (rad).
    pub amplitude_rad: Option<f64>,
    /// The amplitude as a multiple of delta_0.3g, when given so.
    pub amplitude_multiple: Option<f64>,
    /// The open-loop steering robot, if one steered.
    pub robot: Option<SteeringRobot>,
}

/// Runs `vehicle` (scales applied) through the manoeuvre `spec` read from `file`.
///
/// A spec with an amplitude series or an entry-speed search is an error here: [`run_series`]
/// and [`run_speed_search`] run them.
pub fn run(spec: &ManoeuvreSpec, file: &FsPath, vehicle: &Vehicle) -> Result<(Course, Telemetry)> {
    if spec.series().is_some() {
        return Err(Error::input(
            file,
            "steering.series",
            "an amplitude series is one run per amplitude: it runs with `ridelab run` or `ridelab check`",
        ));
    }
    if spec.speed.search.is_some() {
        return Err(Error::input(
            file,
            "speed.search",
            "an entry-speed search is one run per speed: it runs with `ridelab run` or `ridelab check`",
        ));
    }
    let target_kmh =
        spec.speed.target_kmh.ok_or_else(|| Error::input(file, "speed.target_kmh", "missing (needed for one run)"))?;
    let course = spec.course(file, vehicle.spec.geometry.width_m)?;
    let road = spec.road_surface(vehicle.mean_track_m());
    let v_target = target_kmh / 3.6;
    let [x_start, y_start] = course.start_m;
    let start = StartPose { x_m: x_start, y_m: y_start, yaw_rad: 0.0, speed_m_s: v_target };
    let options = SimOptions::default();
    let mut sim = Simulation::new(vehicle, road, start, options)?;
    let ratio = vehicle.full()?.steering_ratio;
    let b = vehicle.spec.geometry.cg_to_rear_axle_m;
    let follower = PurePursuit {
        min_look_ahead_m: spec.driver.min_look_ahead_m,
        preview_s: spec.driver.preview_s,
        wheelbase_m: vehicle.wheelbase_m(),
        feedforward_s: spec.driver.feedforward_s,
    };
    let mut speed = SpeedController::new(spec.driver.speed_kp_per_m_s, spec.driver.speed_ki_per_m);
    let n = (spec.max_time_s / options.dt_s) as usize;
    let mut t = Telemetry { dt_s: options.dt_s, ending: "time limit".into(), ..Default::default() };
    let mut stopped_for = 0usize;
    let robot = match &spec.steering {
        None => None,
        Some(st) => Some(robot_for(st, file, vehicle)?),
    };
    let mut robot_state = RobotState::default();
    t.robot = robot;
    if let Some(r) = &robot {
        t.amplitude_rad = amplitude_of(r);
        t.amplitude_multiple = match &spec.steering {
            Some(SteeringSpec::Step { amplitude, .. })
            | Some(SteeringSpec::SineWithDwell { amplitude, .. })
            | Some(SteeringSpec::Fishhook { amplitude, .. }) => amplitude.sis_multiple,
            _ => None,
        };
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
        let coasting = (spec.speed.release_throttle_at_steer && robot.as_ref().is_some_and(|r| s.t_s >= start_of(r)))
            || spec.speed.coast_from_m.is_some_and(|x| s.position_m[0] >= x);
        let (drive, brake) = if stopping {
            (0.0, 1.0)
        } else if coasting {
            (0.0, 0.0)
        } else {
            speed.update(spec.speed.target_m_s(target_kmh, s.t_s), v, options.dt_s)
        };
        let handwheel = match &robot {
            Some(r) => r.handwheel_rad(s.t_s, s.angular_velocity_body_rad_s[0], &mut robot_state),
            None if stopping && v < 1.0 => s.handwheel_rad,
            None => delta * ratio,
        };
        sim.step(&Inputs { handwheel_rad: handwheel, drive, brake })?;
        let s = *sim.state();
        t.path_error_m.push(course.path.deviation_m([s.position_m[0], s.position_m[1]]));
        t.states.push(s);
        t.demands.push([drive, brake]);
        if s.roll_pitch_yaw_rad[0].abs() > 60f64.to_radians() {
            t.ending = "rollover".into();
            break;
        }
        if stopping && s.velocity_body_m_s[0].abs() < 0.01 {
            stopped_for += 1;
            if stopped_for > 500 {
                t.ending = "stopped".into();
                break;
            }
        }
    }
    if let Some(r) = &robot {
        t.steer_window_s = Some((start_of(r), r.completion_s(&robot_state)));
    }
    Ok((course, t))
}

fn start_of(r: &SteeringRobot) -> f64 {
    match *r {
        SteeringRobot::Ramp { start_s, .. }
        | SteeringRobot::Step { start_s, .. }
        | SteeringRobot::SineWithDwell { start_s, .. }
        | SteeringRobot::Fishhook { start_s, .. } => start_s,
    }
}

fn amplitude_of(r: &SteeringRobot) -> Option<f64> {
    match *r {
        SteeringRobot::Ramp { .. } => None,
        SteeringRobot::Step { angle_rad, .. } => Some(angle_rad),
        SteeringRobot::SineWithDwell { amplitude_rad, .. } | SteeringRobot::Fishhook { amplitude_rad, .. } => {
            Some(amplitude_rad)
        }
    }
}

/// delta_0.3g (deg) of `vehicle`: runs the SIS manoeuvre `sis` (relative to `file`) in both
/// directions and averages the magnitudes (FMVSS 126 S7.6).
pub fn delta_0_3g_deg(sis: &FsPath, file: &FsPath, vehicle: &Vehicle) -> Result<f64> {
    let sis_path = file.parent().map_or_else(|| sis.to_path_buf(), |d| d.join(sis));
    let sis_spec = ManoeuvreSpec::load(&sis_path)?;
    let (first, mirrored) = sis_handwheel_at_0_3g_deg(&sis_spec, &sis_path, vehicle)?;
    Ok(match mirrored {
        Some(m) => 0.5 * (first.abs() + m.abs()),
        None => first.abs(),
    })
}

/// The handwheel angle (deg, signed) at 0.3 g of the SIS `spec` as written and, when its steering
/// is a ramp, of its mirror image (the other direction): FMVSS 126 S7.6 averages
/// delta_0.3g over runs in both directions, which matters for a vehicle that is not symmetric.
pub fn sis_handwheel_at_0_3g_deg(spec: &ManoeuvreSpec, file: &FsPath, vehicle: &Vehicle) -> Result<(f64, Option<f64>)> {
    let at_0_3g = |spec: &ManoeuvreSpec| -> Result<f64> {
        let (_, t) = run(spec, file, vehicle)?;
        crate::metrics::handwheel_at_0_3g(&t)
            .ok_or_else(|| Error::numerical(file.display(), "the SIS run never reached 0.3 g: no delta_0.3g"))
    };
    let first = at_0_3g(spec)?;
    let mirrored = match spec.steering {
        Some(SteeringSpec::Ramp { start_s, rate_deg_s }) => {
            let mut other = spec.clone();
            other.steering = Some(SteeringSpec::Ramp { start_s, rate_deg_s: -rate_deg_s });
            Some(at_0_3g(&other)?)
        }
        _ => None,
    };
    Ok((first, mirrored))
}

/// The handwheel amplitude (rad) of `a`, running the SIS when it is given as a multiple of
/// delta_0.3g.
fn resolve_amplitude(a: &Amplitude, file: &FsPath, key: &str, vehicle: &Vehicle) -> Result<f64> {
    let deg = match (a.deg, a.sis_multiple, &a.sis_file) {
        (Some(d), None, None) => d,
        (None, Some(k), Some(sis)) => k * delta_0_3g_deg(sis, file, vehicle)?,
        _ => {
            return Err(Error::input(file, key, "give either `deg`, or `sis_multiple` with `sis_file`"));
        }
    };
    Ok(a.max_deg.map_or(deg, |m| deg.min(m)).to_radians())
}

fn robot_for(spec: &SteeringSpec, file: &FsPath, vehicle: &Vehicle) -> Result<SteeringRobot> {
    let key = "steering.amplitude";
    Ok(match spec {
        SteeringSpec::Ramp { start_s, rate_deg_s } => {
            SteeringRobot::Ramp { start_s: *start_s, rate_rad_s: rate_deg_s.to_radians() }
        }
        SteeringSpec::Step { start_s, amplitude, rate_deg_s } => SteeringRobot::Step {
            start_s: *start_s,
            angle_rad: resolve_amplitude(amplitude, file, key, vehicle)?,
            rate_rad_s: rate_deg_s.to_radians(),
        },
        SteeringSpec::SineWithDwell { start_s, amplitude, frequency_hz, dwell_s, .. } => SteeringRobot::SineWithDwell {
            start_s: *start_s,
            amplitude_rad: resolve_amplitude(amplitude, file, key, vehicle)?,
            frequency_hz: *frequency_hz,
            dwell_s: *dwell_s,
        },
        SteeringSpec::Fishhook { start_s, amplitude, rate_deg_s, dwell_roll_rate_deg_s, hold_s } => {
            SteeringRobot::Fishhook {
                start_s: *start_s,
                amplitude_rad: resolve_amplitude(amplitude, file, key, vehicle)?,
                rate_rad_s: rate_deg_s.to_radians(),
                dwell_roll_rate_rad_s: dwell_roll_rate_deg_s.to_radians(),
                hold_s: *hold_s,
            }
        }
    })
}

/// The plan of an amplitude series: delta_0.3g and the amplitudes in run order.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SeriesPlan {
    /// delta_0.3g of the vehicle (deg), from the SIS file.
    pub delta_0_3g_deg: f64,
    /// Amplitudes in run order.
    pub amplitudes: Vec<SeriesAmplitude>,
}

/// The plan of `spec`'s amplitude series for `vehicle` (runs the SIS once); `None` without a
/// series.
pub fn series_plan(spec: &ManoeuvreSpec, file: &FsPath, vehicle: &Vehicle) -> Result<Option<SeriesPlan>> {
    let Some(SteeringSpec::SineWithDwell { amplitude, series: Some(series), .. }) = &spec.steering else {
        return Ok(None);
    };
    let sis =
        amplitude.sis_file.as_ref().ok_or_else(|| Error::input(file, "steering.amplitude", "needs `sis_file`"))?;
    let delta = delta_0_3g_deg(sis, file, vehicle)?;
    let amplitudes = series.amplitudes(delta, amplitude.max_deg);
    if amplitudes.len() > MAX_SERIES_RUNS * series.directions.len() {
        return Err(Error::input(
            file,
            "steering.series",
            format!("asks for more than {MAX_SERIES_RUNS} runs with delta_0.3g = {delta:.2} deg"),
        ));
    }
    Ok(Some(SeriesPlan { delta_0_3g_deg: delta, amplitudes }))
}

/// One run of a series at amplitude `a`: the spec with `a` as its fixed amplitude, negated (the
/// mirrored input) for a right-first run.
pub fn run_amplitude(
    spec: &ManoeuvreSpec,
    file: &FsPath,
    vehicle: &Vehicle,
    a: &SeriesAmplitude,
) -> Result<(Course, Telemetry)> {
    let mut one = spec.clone();
    if let Some(SteeringSpec::SineWithDwell { amplitude, series, .. }) = &mut one.steering {
        *amplitude = Amplitude { deg: Some(a.signed_deg()), sis_multiple: None, sis_file: None, max_deg: None };
        *series = None;
    }
    let (course, mut t) = run(&one, file, vehicle)?;
    t.amplitude_multiple = Some(a.sis_multiple);
    Ok((course, t))
}

/// How a series went: the plan and the amplitudes run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SeriesOutcome {
    /// The plan.
    pub plan: SeriesPlan,
    /// How many of the planned amplitudes were run.
    pub runs: usize,
    /// The amplitudes whose runs ended in a rollover, which stopped their direction's series (at
    /// most one per direction).
    pub stopped_by_rollover: Vec<SeriesAmplitude>,
}

/// Runs `spec`'s amplitude series in order, one direction after the other, handing each run to
/// `each`; a rollover ends that direction's series (the runs above it are not made, as on a test
/// track), and the next direction's series still runs. Errors without a series.
pub fn run_series(
    spec: &ManoeuvreSpec,
    file: &FsPath,
    vehicle: &Vehicle,
    mut each: impl FnMut(&SeriesAmplitude, Course, Telemetry) -> Result<()>,
) -> Result<SeriesOutcome> {
    let plan = series_plan(spec, file, vehicle)?
        .ok_or_else(|| Error::input(file, "steering.series", "missing: not an amplitude series"))?;
    let mut outcome = SeriesOutcome { plan: plan.clone(), runs: 0, stopped_by_rollover: Vec::new() };
    for a in &plan.amplitudes {
        if outcome.stopped_by_rollover.iter().any(|r| r.direction == a.direction) {
            continue;
        }
        let (course, t) = run_amplitude(spec, file, vehicle, a)?;
        let rolled = t.ending == "rollover";
        outcome.runs += 1;
        each(a, course, t)?;
        if rolled {
            outcome.stopped_by_rollover.push(*a);
        }
    }
    Ok(outcome)
}

/// One run of an entry-speed search at `speed`: the spec with that entry speed and no search.
pub fn run_speed(
    spec: &ManoeuvreSpec,
    file: &FsPath,
    vehicle: &Vehicle,
    speed: &SearchSpeed,
) -> Result<(Course, Telemetry)> {
    let mut one = spec.clone();
    one.speed.target_kmh = Some(speed.entry_kmh);
    one.speed.search = None;
    run(&one, file, vehicle)
}

/// How an entry-speed search went: the speeds planned, how many were run, and the first that
/// failed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SearchOutcome {
    /// Every planned speed, ascending.
    pub planned: Vec<SearchSpeed>,
    /// How many of them were run.
    pub runs: usize,
    /// The lowest speed that failed a criterion.
    pub first_failure: Option<SearchSpeed>,
}

/// Runs `spec`'s entry-speed search in ascending order, handing each run to `judge`, which
/// returns whether the run passed every criterion. The first failure ends the search unless the
/// search asks to continue. Errors without a search.
pub fn run_speed_search(
    spec: &ManoeuvreSpec,
    file: &FsPath,
    vehicle: &Vehicle,
    mut judge: impl FnMut(&SearchSpeed, Course, Telemetry) -> Result<bool>,
) -> Result<SearchOutcome> {
    let search = spec
        .speed
        .search
        .as_ref()
        .ok_or_else(|| Error::input(file, "speed.search", "missing: not an entry-speed search"))?;
    let mut outcome = SearchOutcome { planned: search.speeds(), runs: 0, first_failure: None };
    for speed in outcome.planned.clone() {
        let (course, t) = run_speed(spec, file, vehicle, &speed)?;
        outcome.runs += 1;
        if !judge(&speed, course, t)? && outcome.first_failure.is_none() {
            outcome.first_failure = Some(speed);
            if !search.continue_after_failure {
                break;
            }
        }
    }
    Ok(outcome)
}

/// Where a manoeuvre file's outputs go.
pub fn default_out(file: &FsPath) -> PathBuf {
    PathBuf::from("runs").join(file.file_stem().unwrap_or_default())
}
