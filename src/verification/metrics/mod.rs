//! Metrics of one full-vehicle run (seed section 5.3: roll, roll rate, yaw rate, body and wheel
//! acceleration PSDs, ISO 2631-1 Wk-weighted body acceleration), with the measures of the
//! standards a manoeuvre may run: ISO 7401 step steer ([`iso7401`]), FMVSS 126 sine with dwell
//! ([`fmvss126`]), ISO 4138 constant radius ([`iso4138`]); and the verdicts of a file's pass
//! criteria on them ([`verdict`]).

pub mod fmvss126;
pub mod iso4138;
pub mod iso7401;
pub mod verdict;

pub use fmvss126::{Fmvss126, handwheel_at_0_3g};
pub use iso4138::{SteadyStateHandling, SteadyTurn, slope};
pub use iso7401::{STEADY_WINDOW_S, StepResponse, step_response};
pub use verdict::{Verdict, verdicts};

use crate::foundation::signal::iso2631::{Weighting, weight_frequency_domain};
use crate::foundation::signal::{Psd, rms, welch_psd};
use crate::foundation::vehicle::Vehicle;
use crate::verification::manoeuvre::driver::SteeringRobot;
use crate::verification::manoeuvre::{Cone, Course, Ending, Telemetry};
use crate::verification::sim::VehicleState;
use serde::Serialize;

/// Two-wheel lift threshold, NHTSA: 2 in (m).
pub const TWO_WHEEL_LIFT_M: f64 = 0.0508;

/// Sideslip beyond which a run counts as a spin-out (deg): far past the 5-10 deg of a vehicle at
/// its handling limit; issue 17 asks that no fishhook run with ESC on exceeds it. A run that spun
/// out measures a slide, not the design's roll, and ranks no design.
pub const SPIN_OUT_SIDESLIP_DEG: f64 = 20.0;

/// A cone that the vehicle's footprint touched.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ConeHit {
    /// The cone.
    pub cone: Cone,
    /// First time of contact (s).
    pub t_s: f64,
}

/// The metrics of a run.
#[derive(Debug, Clone, Serialize)]
pub struct Metrics {
    /// How the run ended (`stopped`, `time limit`, `rollover`).
    pub ending: Ending,
    /// Duration (s).
    pub duration_s: f64,
    /// Where the headline metrics below were taken (the test section); cone hits, two-wheel
    /// lift, rollover and the standards' measures cover the whole run.
    pub window: MeasurementWindow,
    /// The same extremes over the whole run, the approach and the stop included.
    pub whole_run: RunExtremes,
    /// Largest |roll angle| (deg).
    pub max_abs_roll_deg: f64,
    /// Largest |roll rate| (deg/s).
    pub max_abs_roll_rate_deg_s: f64,
    /// Largest |yaw rate| (deg/s).
    pub peak_yaw_rate_deg_s: f64,
    /// RMS yaw rate (deg/s).
    pub rms_yaw_rate_deg_s: f64,
    /// Largest |lateral acceleration| (m/s^2).
    pub peak_lateral_accel_m_s2: f64,
    /// Largest |sideslip| at the CoG (deg), over samples faster than
    /// [`SIDESLIP_MIN_SPEED_M_S`].
    pub max_abs_sideslip_deg: f64,
    /// Largest |lateral deviation| of the CoG from the reference path (m).
    pub max_path_deviation_m: f64,
    /// Speed when the CoG passed the entry of a lane-change course (m/s).
    pub entry_speed_m_s: Option<f64>,
    /// Speed when an open-loop steer began (m/s): the entry speed of a fishhook or step steer.
    pub speed_at_steer_m_s: Option<f64>,
    /// Whether the run went through what its manoeuvre measures (see [`course_completed`]);
    /// `None` where nothing bounds it (a straight or circular course steered by the driver, a
    /// ramp steer).
    pub course_completed: Option<bool>,
    /// Cones touched.
    pub cone_hits: Vec<ConeHit>,
    /// Largest simultaneous lift of the two wheels of one side (m).
    pub max_two_wheel_lift_m: f64,
    /// Two wheels of one side lifted 50.8 mm or more at once.
    pub two_wheel_lift: bool,
    /// The run ended in a rollover.
    pub rollover: bool,
    /// Tyre-load range max - min per corner FL, FR, RL, RR (N).
    pub tyre_load_range_n: [f64; 4],
    /// Dynamic load coefficient per corner FL, FR, RL, RR over the test section: the standard
    /// deviation of the tyre load over the static wheel load (Cebon 1999; see
    /// [`crate::foundation::statistics::dynamic_load_coefficient`]).
    pub dynamic_load_coefficient: [f64; 4],
    /// ISO 2631-1 Wk-weighted RMS of body vertical acceleration at FL, FR, RL, RR and the
    /// driver's seat point (m/s^2).
    pub body_accel_wk_rms_m_s2: [f64; 5],
    /// Welch PSDs (Hann, 50 % overlap) of body vertical acceleration above FL, FR, RL, RR.
    #[serde(serialize_with = "psds_in_hz")]
    pub body_accel_psd: Vec<Psd>,
    /// Welch PSDs of wheel-centre vertical acceleration FL, FR, RL, RR.
    #[serde(serialize_with = "psds_in_hz")]
    pub wheel_accel_psd: Vec<Psd>,
    /// Handwheel angle (deg) when the lateral acceleration (0.5 s moving average) first reached
    /// 0.3 g: delta_0.3g of a slowly-increasing-steer run.
    pub handwheel_at_0_3g_deg: Option<f64>,
    /// Handwheel amplitude of an open-loop input (deg).
    pub steering_amplitude_deg: Option<f64>,
    /// FMVSS 126 measures of a sine-with-dwell run.
    pub fmvss126: Option<Fmvss126>,
    /// What the ESC did over the whole run; `None` without an ESC (or with it off).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub esc: Option<EscIntervention>,
    /// ISO 7401 measures of a step-steer run.
    pub step_response: Option<StepResponse>,
    /// ISO 4138 understeer and roll gradients of a constant-radius run.
    pub constant_radius: Option<SteadyStateHandling>,
}

/// The ESC's intervention over a run (FMVSS 126 S5.2 asks for the ESC's activity; the issue's
/// report asks for its peak brake torque and its time active).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct EscIntervention {
    /// Largest ESC brake torque on any wheel, after the actuator (N m).
    pub peak_brake_torque_n_m: f64,
    /// Time the ESC braked a wheel, requested a yaw moment or mitigated a roll-over (s).
    pub active_s: f64,
    /// Time the roll-over mitigation braked (s).
    pub rom_s: f64,
    /// First time the ESC acted (s from the start of the run); `None`: it never did.
    pub first_active_s: Option<f64>,
}

impl EscIntervention {
    /// The intervention over the samples of `t`, each sample standing for one telemetry step;
    /// `None` when no sample carries an ESC read-out.
    pub fn of(t: &Telemetry) -> Option<EscIntervention> {
        let readouts: Vec<(f64, crate::verification::sim::esc::EscReadout)> =
            t.states.iter().filter_map(|st| st.esc.map(|r| (st.t_s, r))).collect();
        if readouts.is_empty() {
            return None;
        }
        let count = |f: fn(&crate::verification::sim::esc::EscReadout) -> bool| {
            readouts.iter().filter(|(_, r)| f(r)).count() as f64 * t.dt_s
        };
        Some(EscIntervention {
            peak_brake_torque_n_m: readouts.iter().flat_map(|(_, r)| r.torque_n_m).fold(0.0, f64::max),
            active_s: count(|r| r.active()),
            rom_s: count(|r| r.rom),
            first_active_s: readouts.iter().find(|(_, r)| r.active()).map(|(t_s, _)| *t_s),
        })
    }

    /// `peak 2560 N m, active 3.90 s, ROM 2.10 s` (ROM: roll-over mitigation), or `idle`.
    pub fn text(&self) -> String {
        if self.first_active_s.is_none() {
            return "idle".to_string();
        }
        let rom = if self.rom_s > 0.0 { format!(", ROM {:.2} s", self.rom_s) } else { String::new() };
        format!("peak {:.0} N m, active {:.2} s{rom}", self.peak_brake_torque_n_m, self.active_s)
    }
}

/// Every gate of a lane-change course (a left and a right cone at the same station) was passed
/// between its cones: where the CoG first reaches the gate's x, its y lies between the two cones.
/// A vehicle that drives past a lane (beside the offset lane of ISO 3888, touching no cone) has
/// not driven the course, though it reached its end (issue 18 item 3).
pub fn gates_passed(course: &Course, t: &Telemetry) -> bool {
    use crate::verification::manoeuvre::ConeEdge;
    course.cones.iter().filter(|c| c.edge == ConeEdge::Left).all(|left| {
        let Some(right) = course
            .cones
            .iter()
            .find(|c| c.edge == ConeEdge::Right && c.section == left.section && (c.x_m - left.x_m).abs() < 1e-9)
        else {
            return true;
        };
        match t.states.iter().find(|s| s.position_m[0] >= left.x_m) {
            Some(s) => (right.y_m..=left.y_m).contains(&s.position_m[1]),
            None => false,
        }
    })
}

/// Whether the run went through what its manoeuvre measures: a lane-change course, when the
/// CoG passed the end of its last lane and between the cones of every gate ([`gates_passed`]); a step steer, when the run lasted to the end of the step
/// plus the steady window; a sine with dwell, to 1.75 s after completion of steer (FMVSS 126's
/// last measure); a fishhook, to its completion. `None` for other runs.
pub fn course_completed(course: &Course, t: &Telemetry) -> Option<bool> {
    if let Some(x_end) = course.end_x_m {
        return Some(t.states.iter().any(|s| s.position_m[0] >= x_end) && gates_passed(course, t));
    }
    let end_s = t.states.last().map_or(0.0, |s| s.t_s);
    let completion = t.steer_window_s.and_then(|(_, c)| c);
    match (t.robot?, completion) {
        (SteeringRobot::Ramp { .. }, _) => None,
        (SteeringRobot::Step { start_s, angle_rad, rate_rad_s }, _) => {
            Some(end_s >= start_s + angle_rad.abs() / rate_rad_s + STEADY_WINDOW_S)
        }
        (SteeringRobot::SineWithDwell { .. }, Some(c)) => Some(end_s >= c + 1.75),
        (SteeringRobot::Fishhook { .. }, Some(c)) => Some(end_s >= c),
        (_, None) => Some(false),
    }
}

fn max_abs(x: impl Iterator<Item = f64>) -> f64 {
    x.fold(0.0, |m, v| m.max(v.abs()))
}

/// Body vertical acceleration (m/s^2) at the point (x, y) of the chassis frame for every sample:
/// `a_z + alpha_x y - alpha_y x` (small angles), with the angular accelerations by central
/// differences of the body rates.
pub fn body_point_accel_m_s2(t: &Telemetry, point: [f64; 2]) -> Vec<f64> {
    let n = t.states.len();
    (0..n)
        .map(|i| {
            let (a, b) = (i.saturating_sub(1), (i + 1).min(n - 1));
            let span = (b - a).max(1) as f64 * t.dt_s;
            let w0 = t.states[a].angular_velocity_body_rad_s;
            let w1 = t.states[b].angular_velocity_body_rad_s;
            let (ax, ay) = ((w1[0] - w0[0]) / span, (w1[1] - w0[1]) / span);
            t.states[i].acceleration_body_m_s2[2] + ax * point[1] - ay * point[0]
        })
        .collect()
}

/// Welch segment length of the run PSDs (s): 10.24 s resolves 0.098 Hz, so the body modes at
/// 1.4-1.6 Hz fall on a dozen bins. The ride test's 60 s rough section gives 11 averages (50 %
/// overlap); a record shorter than a segment is one segment of its own length.
pub const PSD_SEGMENT_S: f64 = 10.24;

/// Highest frequency the run PSDs keep (Hz): the upper end of the ISO 2631-1 weightings.
pub const PSD_MAX_HZ: f64 = 80.0;

fn psd(x: &[f64], fs: f64) -> Psd {
    let mut p = welch_psd(x, fs, (PSD_SEGMENT_S * fs).round() as usize);
    let keep = p.frequency.iter().take_while(|&&f| f <= PSD_MAX_HZ).count();
    p.frequency.truncate(keep);
    p.density.truncate(keep);
    p
}

/// The PSDs as `summary.json` writes them: `{ "frequency_hz": [...], "density": [...] }`.
fn psds_in_hz<S: serde::Serializer>(psds: &[Psd], s: S) -> Result<S::Ok, S::Error> {
    use serde::ser::{SerializeSeq, SerializeStruct};
    struct InHz<'a>(&'a Psd);
    impl Serialize for InHz<'_> {
        fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
            let mut st = s.serialize_struct("Psd", 2)?;
            st.serialize_field("frequency_hz", &self.0.frequency)?;
            st.serialize_field("density", &self.0.density)?;
            st.end()
        }
    }
    let mut seq = s.serialize_seq(Some(psds.len()))?;
    for p in psds {
        seq.serialize_element(&InHz(p))?;
    }
    seq.end()
}

/// The test section of a run in time: the samples `from..to` and what they are.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MeasurementWindow {
    /// What the window is: `test section`, `run from the steer start`, `whole run`.
    pub what: &'static str,
    /// First sample's time (s).
    pub from_s: f64,
    /// Last sample's time (s).
    pub to_s: f64,
    /// Samples `from..to` of the telemetry.
    #[serde(skip)]
    pub samples: (usize, usize),
}

/// Extremes of a run's motion (deg, deg/s, m/s^2).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RunExtremes {
    /// Largest |roll angle| (deg).
    pub max_abs_roll_deg: f64,
    /// Largest |roll rate| (deg/s).
    pub max_abs_roll_rate_deg_s: f64,
    /// Largest |yaw rate| (deg/s).
    pub peak_yaw_rate_deg_s: f64,
    /// Largest |lateral acceleration| (m/s^2).
    pub peak_lateral_accel_m_s2: f64,
    /// Largest |sideslip| above [`SIDESLIP_MIN_SPEED_M_S`] (deg).
    pub max_abs_sideslip_deg: f64,
}

/// Sideslip is taken only above this speed (m/s): near standstill `atan(v_y / v_x)` swings to
/// +-180 deg as the van rocks on its springs (it read 179.9 deg after the ISO 3888-1 stop).
pub const SIDESLIP_MIN_SPEED_M_S: f64 = 5.0;

/// Fewest samples a window needs (0.1 s at 1 kHz); a shorter one (a course never reached) falls
/// back to the whole run.
const MIN_WINDOW_SAMPLES: usize = 100;

/// The test section of run `t` on `course`: the samples whose CoG lies in the course's window
/// (a lane change from its entry gate to the end of its exit lane, a straight course's rough
/// section); for an open-loop steer, from the steer start to the end of the record; else the
/// whole run.
pub fn measurement_window(course: &Course, t: &Telemetry) -> MeasurementWindow {
    let s = &t.states;
    let (what, from, to) = if let Some((a, b)) = course.window_x_m {
        let from = s.iter().position(|x| x.position_m[0] >= a).unwrap_or(s.len());
        let to = s[from..].iter().position(|x| x.position_m[0] > b).map_or(s.len(), |i| from + i);
        ("test section", from, to)
    } else if let Some((start, _)) = t.steer_window_s {
        ("run from the steer start", s.iter().position(|x| x.t_s >= start).unwrap_or(s.len()), s.len())
    } else {
        ("whole run", 0, s.len())
    };
    let (what, from, to) =
        if to.saturating_sub(from) < MIN_WINDOW_SAMPLES { ("whole run", 0, s.len()) } else { (what, from, to) };
    let time = |i: usize| s.get(i).map_or(0.0, |x| x.t_s);
    MeasurementWindow { what, from_s: time(from), to_s: time(to.saturating_sub(1)), samples: (from, to) }
}

/// The extremes of `states`.
fn extremes(states: &[VehicleState]) -> RunExtremes {
    let deg = f64::to_degrees;
    let fast = |x: &&VehicleState| x.velocity_body_m_s[0].hypot(x.velocity_body_m_s[1]) > SIDESLIP_MIN_SPEED_M_S;
    RunExtremes {
        max_abs_roll_deg: deg(max_abs(states.iter().map(|x| x.roll_pitch_yaw_rad[0]))),
        max_abs_roll_rate_deg_s: deg(max_abs(states.iter().map(|x| x.angular_velocity_body_rad_s[0]))),
        peak_yaw_rate_deg_s: deg(max_abs(states.iter().map(|x| x.angular_velocity_body_rad_s[2]))),
        peak_lateral_accel_m_s2: max_abs(states.iter().map(|x| x.acceleration_body_m_s2[1])),
        max_abs_sideslip_deg: deg(max_abs(states.iter().filter(fast).map(|x| x.sideslip_rad))),
    }
}

/// Computes the metrics of a run.
pub fn compute(vehicle: &Vehicle, course: &Course, t: &Telemetry) -> Metrics {
    let window = measurement_window(course, t);
    let (i0, i1) = window.samples;
    let whole = &t.states;
    let s = &t.states[i0..i1];
    let g = &vehicle.spec.geometry;
    let fs = 1.0 / t.dt_s;
    // Cone hits: a cone inside the body's footprint (length x width, centred between the axles).
    let half = [0.5 * g.length_m, 0.5 * g.width_m];
    let centre_offset = 0.5 * (g.cg_to_front_axle_m - g.cg_to_rear_axle_m);
    let mut cone_hits: Vec<ConeHit> = Vec::new();
    for st in whole {
        let yaw = st.roll_pitch_yaw_rad[2];
        let (c, sn) = (yaw.cos(), yaw.sin());
        let cx = st.position_m[0] + centre_offset * c;
        let cy = st.position_m[1] + centre_offset * sn;
        for cone in &course.cones {
            let (dx, dy) = (cone.x_m - cx, cone.y_m - cy);
            let (lx, ly) = (c * dx + sn * dy, -sn * dx + c * dy);
            if lx.abs() <= half[0] && ly.abs() <= half[1] && !cone_hits.iter().any(|h| h.cone == *cone) {
                cone_hits.push(ConeHit { cone: *cone, t_s: st.t_s });
            }
        }
    }
    let lift = whole
        .iter()
        .map(|st| st.corners[0].lift_m.min(st.corners[2].lift_m).max(st.corners[1].lift_m.min(st.corners[3].lift_m)));
    let max_two_wheel_lift_m = lift.fold(0.0, f64::max);
    let tyre_load_range_n = std::array::from_fn(|k| {
        let (lo, hi) = s
            .iter()
            .map(|st| st.corners[k].tyre_force_n[2])
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)));
        hi - lo
    });
    let static_n = vehicle.static_wheel_loads_n();
    let dynamic_load_coefficient = std::array::from_fn(|k| {
        let loads: Vec<f64> = s.iter().map(|st| st.corners[k].tyre_force_n[2]).collect();
        crate::foundation::statistics::dynamic_load_coefficient(&loads, static_n[k])
    });
    let points = [
        [g.cg_to_front_axle_m, 0.5 * vehicle.front.track_m],
        [g.cg_to_front_axle_m, -0.5 * vehicle.front.track_m],
        [-g.cg_to_rear_axle_m, 0.5 * vehicle.rear.track_m],
        [-g.cg_to_rear_axle_m, -0.5 * vehicle.rear.track_m],
        vehicle.seat_point_m(),
    ];
    let body: Vec<Vec<f64>> = points.iter().map(|p| body_point_accel_m_s2(t, *p)[i0..i1].to_vec()).collect();
    let body_accel_wk_rms_m_s2 = std::array::from_fn(|i| rms(&weight_frequency_domain(Weighting::Wk, &body[i], fs)));
    let wheel: Vec<Vec<f64>> = (0..4).map(|k| s.iter().map(|st| st.corners[k].wheel_accel_z_m_s2).collect()).collect();
    let deg = f64::to_degrees;
    let e = extremes(s);
    Metrics {
        ending: t.ending,
        duration_s: whole.last().map_or(0.0, |x| x.t_s),
        window,
        whole_run: extremes(whole),
        max_abs_roll_deg: e.max_abs_roll_deg,
        max_abs_roll_rate_deg_s: e.max_abs_roll_rate_deg_s,
        peak_yaw_rate_deg_s: e.peak_yaw_rate_deg_s,
        rms_yaw_rate_deg_s: deg(rms(&s.iter().map(|x| x.angular_velocity_body_rad_s[2]).collect::<Vec<_>>())),
        peak_lateral_accel_m_s2: e.peak_lateral_accel_m_s2,
        max_abs_sideslip_deg: e.max_abs_sideslip_deg,
        max_path_deviation_m: max_abs(t.path_error_m.get(i0..i1).unwrap_or_default().iter().copied()),
        entry_speed_m_s: course
            .entry_x_m
            .and_then(|x| whole.iter().find(|st| st.position_m[0] >= x))
            .map(|st| st.velocity_body_m_s[0].hypot(st.velocity_body_m_s[1])),
        speed_at_steer_m_s: t
            .steer_window_s
            .and_then(|(start, _)| whole.iter().find(|st| st.t_s >= start))
            .map(|st| st.velocity_body_m_s[0].hypot(st.velocity_body_m_s[1])),
        course_completed: course_completed(course, t),
        cone_hits,
        max_two_wheel_lift_m,
        two_wheel_lift: max_two_wheel_lift_m >= TWO_WHEEL_LIFT_M,
        rollover: t.ending == Ending::Rollover,
        tyre_load_range_n,
        dynamic_load_coefficient,
        body_accel_wk_rms_m_s2,
        body_accel_psd: body[..4].iter().map(|x| psd(x, fs)).collect(),
        wheel_accel_psd: wheel.iter().map(|x| psd(x, fs)).collect(),
        handwheel_at_0_3g_deg: handwheel_at_0_3g(t),
        steering_amplitude_deg: t.amplitude_rad.map(f64::to_degrees),
        fmvss126: fmvss126::measure(t),
        esc: EscIntervention::of(t),
        step_response: step_response(t),
        constant_radius: iso4138::constant_radius(vehicle, course, t),
    }
}

impl Metrics {
    /// The vehicle spun out: its largest |sideslip| over the whole run (above 5 m/s) exceeded
    /// [`SPIN_OUT_SIDESLIP_DEG`].
    pub fn spun_out(&self) -> bool {
        self.whole_run.max_abs_sideslip_deg > SPIN_OUT_SIDESLIP_DEG
    }

    /// The scalar metrics as a JSON object (no PSD arrays).
    pub fn headline(&self) -> serde_json::Value {
        serde_json::json!({
            "window": self.window,
            "whole_run": self.whole_run,
            "max_abs_roll_deg": self.max_abs_roll_deg,
            "max_abs_roll_rate_deg_s": self.max_abs_roll_rate_deg_s,
            "peak_yaw_rate_deg_s": self.peak_yaw_rate_deg_s,
            "rms_yaw_rate_deg_s": self.rms_yaw_rate_deg_s,
            "peak_lateral_accel_m_s2": self.peak_lateral_accel_m_s2,
            "cone_hits": self.cone_hits.len(),
            "max_two_wheel_lift_m": self.max_two_wheel_lift_m,
            "body_accel_wk_rms_m_s2": self.body_accel_wk_rms_m_s2,
        })
    }
}
