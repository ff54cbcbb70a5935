//! The manoeuvre file's schema (`manoeuvres/*.toml`), as serde reads it: course, road, speed
//! programme, open-loop steering, driver and pass criteria. [`super::validate`] checks the values
//! and [`super::plan`] turns a checked file into the [`super::Plan`] it asks for.

use crate::foundation::road::{Disturbance, Spectrum};
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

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

/// Where a manoeuvre's road profile comes from when it is not synthesised.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RoadSource {
    /// A measured two-track profile, `source = { csv = "file.csv" }`: CSV `x_m,z_left_m,z_right_m`
    /// from x = 0 at uniform spacing, relative to the manoeuvre file.
    Csv(PathBuf),
}

/// The road of a manoeuvre: smooth (or a measured profile) except for an optional rough section
/// and disturbances.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ManoeuvreRoad {
    /// The measured profile under the course; absent: a smooth road with the rough section.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub source: Option<RoadSource>,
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
    /// Deceleration the stop asks of the brakes (m/s^2); the tyres' friction and ABS may give
    /// less. Default [`DEFAULT_STOP_DECEL_M_S2`].
    pub stop_decel_m_s2: Option<f64>,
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

/// Deceleration demand of a stop when the file gives none (m/s^2): a full stop on dry asphalt
/// short of the friction limit, as in brake tests of light commercial vehicles (about 0.8 g).
pub const DEFAULT_STOP_DECEL_M_S2: f64 = 8.0;

impl SpeedSpec {
    /// The stop's deceleration demand (m/s^2).
    pub fn stop_decel_m_s2(&self) -> f64 {
        self.stop_decel_m_s2.unwrap_or(DEFAULT_STOP_DECEL_M_S2)
    }

    /// Target speed (m/s) at time `t_s` for the entry speed `target_kmh` (the ramp starts there).
    pub fn target_m_s(&self, target_kmh: f64, t_s: f64) -> f64 {
        let kmh = match (self.ramp_kmh_per_s, self.ramp_to_kmh) {
            (Some(rate), top) => (target_kmh + rate * t_s).min(top.unwrap_or(f64::INFINITY)),
            (None, _) => target_kmh,
        };
        kmh / 3.6
    }
}

/// A speed search: independent runs at ascending entry speeds, each entry speed reached before
/// the test (a run starts at it). Two forms: evenly spaced, `from_kmh`, `from_kmh + step_kmh`,
/// ... up to `to_kmh` (the ISO 3888 entry-speed search), or a list, `speeds_mph` (the NHTSA
/// fishhook's 35, 40, 45, 47.5, 50 mph). What the search looks for is the manoeuvre's: a lane
/// change the highest entry speed below the first failure (ISO 3888-2), a fishhook the lowest
/// speed that tips the vehicle up (NHTSA); see `super::plan::SearchGoal`. The first failure or
/// tip-up ends the search, unless `continue_after_failure`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpeedSearch {
    /// Lowest entry speed (km/h) of the evenly spaced form.
    pub from_kmh: Option<f64>,
    /// Increment (km/h) of the evenly spaced form.
    pub step_kmh: Option<f64>,
    /// Highest entry speed (km/h) of the evenly spaced form; the last run is the last whole step
    /// not above it.
    pub to_kmh: Option<f64>,
    /// The entry speeds (mph), strictly ascending: the list form.
    pub speeds_mph: Option<Vec<f64>>,
    /// Run the speeds above the first failure too (for a map; they do not change the result).
    #[serde(default)]
    pub continue_after_failure: bool,
}

/// km/h in one mph (international mile).
pub const KMH_PER_MPH: f64 = 1.609344;

/// One entry speed of a search.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SearchSpeed {
    /// Position in the search, from 1.
    pub index: usize,
    /// Entry speed (km/h).
    pub entry_kmh: f64,
    /// The entry speed as the file gave it in mph (the list form).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub entry_mph: Option<f64>,
}

impl SearchSpeed {
    /// A label for tables: `62.0 km/h`, or `47.5 mph` for a speed given in mph.
    pub fn label(&self) -> String {
        match self.entry_mph {
            Some(mph) => format!("{mph:.1} mph"),
            None => format!("{:.1} km/h", self.entry_kmh),
        }
    }

    /// The run's output sub-directory: `12_62.0kmh`, `04_47.5mph`.
    pub fn dir_name(&self) -> String {
        match self.entry_mph {
            Some(mph) => format!("{:02}_{mph:.1}mph", self.index),
            None => format!("{:02}_{:.1}kmh", self.index, self.entry_kmh),
        }
    }

    /// Entry speed (m/s).
    pub fn entry_m_s(&self) -> f64 {
        self.entry_kmh / 3.6
    }
}

impl SpeedSearch {
    /// The evenly spaced search from `from_kmh` in steps of `step_kmh` up to `to_kmh`.
    pub fn stepped(from_kmh: f64, step_kmh: f64, to_kmh: f64) -> SpeedSearch {
        SpeedSearch {
            from_kmh: Some(from_kmh),
            step_kmh: Some(step_kmh),
            to_kmh: Some(to_kmh),
            speeds_mph: None,
            continue_after_failure: false,
        }
    }

    /// The search over the listed speeds (mph).
    pub fn listed_mph(speeds_mph: &[f64]) -> SpeedSearch {
        SpeedSearch {
            from_kmh: None,
            step_kmh: None,
            to_kmh: None,
            speeds_mph: Some(speeds_mph.to_vec()),
            continue_after_failure: false,
        }
    }

    /// The entry speeds in run order: the list, converted to km/h; or `from + i step` for
    /// `i = 0, 1, ...` while not above `to` (to 1e-9 km/h, so that a whole number of steps reaches
    /// `to` exactly). Speeds rounded to 1e-9 km/h.
    pub fn speeds(&self) -> Vec<SearchSpeed> {
        let round = |kmh: f64| (kmh * 1e9).round() / 1e9;
        if let Some(list) = &self.speeds_mph {
            return list
                .iter()
                .take(MAX_SERIES_RUNS + 1)
                .enumerate()
                .map(|(i, &mph)| SearchSpeed {
                    index: i + 1,
                    entry_kmh: round(mph * KMH_PER_MPH),
                    entry_mph: Some(mph),
                })
                .collect();
        }
        let (Some(from), Some(step), Some(to)) = (self.from_kmh, self.step_kmh, self.to_kmh) else {
            return Vec::new();
        };
        let n = ((to - from) / step + 1e-9).floor().max(0.0) as usize + 1;
        (0..n.min(MAX_SERIES_RUNS + 1))
            .map(|i| SearchSpeed { index: i + 1, entry_kmh: round(from + i as f64 * step), entry_mph: None })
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

    /// The same place in the series as `other` (direction and position; the degrees differ between
    /// designs, each with its own delta_0.3g).
    pub fn same_as(&self, other: &SeriesAmplitude) -> bool {
        self.direction == other.direction && self.index == other.index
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
    /// Lane-change entry-speed search only: least highest passing entry speed (km/h); absent, the
    /// search passes when its lowest speed passes.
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
