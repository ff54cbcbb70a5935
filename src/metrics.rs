//! Metrics of one full-vehicle run (seed section 5.3: roll, roll rate, yaw rate, body and wheel
//! acceleration PSDs; ISO 7401 step-steer response; FMVSS 126 sine-with-dwell measures) and the
//! pass criteria of the manoeuvre file, for one run, an FMVSS 126 amplitude series or an ISO 3888
//! entry-speed search.

use crate::comfort::{Weighting, rms, weight_frequency_domain};
use crate::driver::{Path, SteeringRobot};
use crate::manoeuvre::{
    Cone, Course, Criteria, SearchOutcome, SearchSpeed, SeriesAmplitude, SeriesOutcome, SteerDirection, Telemetry,
};
use crate::signal::welch_psd;
use crate::sim::VehicleState;
use crate::vehicle::{GRAVITY_M_S2, Vehicle};
use serde::Serialize;

/// Two-wheel lift threshold, NHTSA: 2 in (m).
pub const TWO_WHEEL_LIFT_M: f64 = 0.0508;

/// The driver's seat point in the chassis frame (m): above the front axle, on the left, as in
/// a forward-control van (ridelab's choice).
pub fn seat_point_m(v: &Vehicle) -> [f64; 2] {
    [v.spec.geometry.cg_to_front_axle_m - 0.2, 0.45]
}

/// A cone that the vehicle's footprint touched.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ConeHit {
    /// The cone.
    pub cone: Cone,
    /// First time of contact (s).
    pub t_s: f64,
}

/// A one-sided PSD.
#[derive(Debug, Clone, Serialize)]
pub struct Spectrum {
    /// Frequency (Hz).
    pub frequency_hz: Vec<f64>,
    /// Density ((m/s^2)^2 / Hz).
    pub density: Vec<f64>,
}

/// One criterion's verdict.
#[derive(Debug, Clone, Serialize)]
pub struct Verdict {
    /// Criterion name.
    pub criterion: String,
    /// Measured value.
    pub value: f64,
    /// Limit.
    pub limit: f64,
    /// Passed.
    pub pass: bool,
}

/// The metrics of a run.
#[derive(Debug, Clone, Serialize)]
pub struct Metrics {
    /// How the run ended (`stopped`, `time limit`, `rollover`).
    pub ending: String,
    /// Duration (s).
    pub duration_s: f64,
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
    /// Largest |sideslip| at the CoG (deg).
    pub max_abs_sideslip_deg: f64,
    /// Largest |lateral deviation| of the CoG from the reference path (m).
    pub max_path_deviation_m: f64,
    /// Speed when the CoG passed the entry of a lane-change course (m/s).
    pub entry_speed_m_s: Option<f64>,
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
    /// ISO 2631-1 Wk-weighted RMS of body vertical acceleration at FL, FR, RL, RR and the
    /// driver's seat point (m/s^2).
    pub body_accel_wk_rms_m_s2: [f64; 5],
    /// Welch PSDs (Hann, 50 % overlap) of body vertical acceleration above FL, FR, RL, RR.
    pub body_accel_psd: Vec<Spectrum>,
    /// Welch PSDs of wheel-centre vertical acceleration FL, FR, RL, RR.
    pub wheel_accel_psd: Vec<Spectrum>,
    /// Handwheel angle (deg) when the lateral acceleration (0.5 s moving average) first reached
    /// 0.3 g: delta_0.3g of a slowly-increasing-steer run.
    pub handwheel_at_0_3g_deg: Option<f64>,
    /// Handwheel amplitude of an open-loop input (deg).
    pub steering_amplitude_deg: Option<f64>,
    /// FMVSS 126 measures of a sine-with-dwell run.
    pub fmvss126: Option<Fmvss126>,
    /// ISO 7401 measures of a step-steer run.
    pub step_response: Option<StepResponse>,
    /// ISO 4138 understeer and roll gradients of a constant-radius run.
    pub constant_radius: Option<SteadyStateHandling>,
}

/// Steady-state window of a step-steer run: its last second (s).
pub const STEADY_WINDOW_S: f64 = 1.0;

/// ISO 7401 step-steer response. The time reference t0 is the instant the handwheel angle passes
/// 50 % of its steady value; steady values are means over the run's last [`STEADY_WINDOW_S`].
/// Response time: t0 until the response first reaches 90 % of its steady value. Peak response
/// time: t0 until the first peak. Overshoot: peak / steady - 1.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct StepResponse {
    /// t0, run time (s).
    pub t0_s: f64,
    /// Steady handwheel angle (deg).
    pub handwheel_steady_deg: f64,
    /// Steady speed (m/s).
    pub speed_steady_m_s: f64,
    /// Steady yaw rate (deg/s).
    pub yaw_rate_steady_deg_s: f64,
    /// Steady lateral acceleration (m/s^2).
    pub lateral_accel_steady_m_s2: f64,
    /// Steady sideslip at the CoG (deg).
    pub sideslip_steady_deg: f64,
    /// Steady roll angle (deg).
    pub roll_steady_deg: f64,
    /// Yaw-rate response time (s).
    pub yaw_rate_response_time_s: Option<f64>,
    /// Lateral-acceleration response time (s).
    pub lateral_accel_response_time_s: Option<f64>,
    /// Yaw-rate peak response time (s); `None` when the yaw rate has no peak before the window.
    pub yaw_rate_peak_response_time_s: Option<f64>,
    /// First yaw-rate peak (deg/s).
    pub yaw_rate_peak_deg_s: Option<f64>,
    /// Yaw-rate overshoot, peak / steady - 1 (0 without a peak).
    pub yaw_rate_overshoot: f64,
    /// Steady yaw-rate gain r / delta_H (1/s).
    pub yaw_rate_gain_per_s: f64,
    /// Steady lateral-acceleration gain a_y / delta_H ((m/s^2)/deg).
    pub lateral_accel_gain_m_s2_per_deg: f64,
}

/// First time (s) from sample `from` at which `y` reaches `level`, interpolated linearly.
fn first_reach_s(time: &[f64], y: &[f64], from: usize, level: f64) -> Option<f64> {
    let k = (from..y.len()).find(|&k| y[k] >= level)?;
    if k == from {
        return Some(time[k]);
    }
    let f = (level - y[k - 1]) / (y[k] - y[k - 1]);
    Some(time[k - 1] + f * (time[k] - time[k - 1]))
}

/// The first local maximum of `y` in samples `from..to`, one not exceeded within `half` samples
/// either side, refined by a parabola through it and its neighbours: (time, value).
fn first_peak(time: &[f64], y: &[f64], from: usize, to: usize, half: usize) -> Option<(f64, f64)> {
    let i = (from.max(half)..to.min(y.len().saturating_sub(half)))
        .find(|&i| y[i - half..=i + half].iter().all(|&v| v <= y[i]))?;
    let (a, b, c) = (y[i - 1], y[i], y[i + 1]);
    let curvature = a - 2.0 * b + c;
    let p = if curvature < 0.0 { (0.5 * (a - c) / curvature).clamp(-1.0, 1.0) } else { 0.0 };
    let dt = time[i + 1] - time[i];
    Some((time[i] + p * dt, b - 0.25 * (a - c) * p))
}

/// The ISO 7401 measures of a step-steer run; `None` for any other steering, a rollover, or a
/// run whose steady window starts less than 1 s after t0.
pub fn step_response(t: &Telemetry) -> Option<StepResponse> {
    if !matches!(t.robot, Some(SteeringRobot::Step { .. })) || t.ending == "rollover" {
        return None;
    }
    let s = &t.states;
    let time: Vec<f64> = s.iter().map(|x| x.t_s).collect();
    let end = *time.last()?;
    let w0 = time.iter().position(|&x| x > end - STEADY_WINDOW_S)?;
    let steady = |f: fn(&VehicleState) -> f64| s[w0..].iter().map(f).sum::<f64>() / (s.len() - w0) as f64;
    let handwheel = steady(|x| x.handwheel_rad);
    if handwheel.abs() < 1e-6 {
        return None;
    }
    // Each response normalised by its steady value: 0 before the step, 1 in the window.
    let normalised = |f: fn(&VehicleState) -> f64, ss: f64| -> Vec<f64> { s.iter().map(|x| f(x) / ss).collect() };
    let t0 = first_reach_s(&time, &normalised(|x| x.handwheel_rad, handwheel), 0, 0.5)?;
    if time[w0] < t0 + 1.0 {
        return None;
    }
    let i0 = time.iter().position(|&x| x >= t0)?;
    let yaw_rate = steady(|x| x.angular_velocity_body_rad_s[2]);
    let lateral = steady(|x| x.acceleration_body_m_s2[1]);
    let r = normalised(|x| x.angular_velocity_body_rad_s[2], yaw_rate);
    let ay = normalised(|x| x.acceleration_body_m_s2[1], lateral);
    let r_90 = first_reach_s(&time, &r, i0, 0.9);
    let ay_90 = first_reach_s(&time, &ay, i0, 0.9);
    // The first peak after the 90 % crossing, not exceeded within 50 ms either side.
    let from = r_90.and_then(|t90| time.iter().position(|&x| x >= t90)).unwrap_or(w0);
    let peak = first_peak(&time, &r, from, w0, (0.05 / t.dt_s).round().max(1.0) as usize);
    let deg = f64::to_degrees;
    Some(StepResponse {
        t0_s: t0,
        handwheel_steady_deg: deg(handwheel),
        speed_steady_m_s: steady(|x| x.velocity_body_m_s[0]),
        yaw_rate_steady_deg_s: deg(yaw_rate),
        lateral_accel_steady_m_s2: lateral,
        sideslip_steady_deg: deg(steady(|x| x.sideslip_rad)),
        roll_steady_deg: deg(steady(|x| x.roll_pitch_yaw_rad[0])),
        yaw_rate_response_time_s: r_90.map(|x| x - t0),
        lateral_accel_response_time_s: ay_90.map(|x| x - t0),
        yaw_rate_peak_response_time_s: peak.map(|(tp, _)| tp - t0),
        yaw_rate_peak_deg_s: peak.map(|(_, p)| deg(p * yaw_rate)),
        yaw_rate_overshoot: peak.map_or(0.0, |(_, p)| p - 1.0),
        yaw_rate_gain_per_s: yaw_rate / handwheel,
        lateral_accel_gain_m_s2_per_deg: lateral / deg(handwheel),
    })
}

/// FMVSS 126 (S5.2) measures: yaw rate 1.00 s and 1.75 s after completion of steer as a share
/// of the peak yaw rate after the steering reversal, and lateral displacement of the CoG 1.07 s
/// after the beginning of steer. Every measure is taken in the direction of the first steer, so
/// a right-first (mirrored) run gives the same values as a left-first one.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Fmvss126 {
    /// Peak yaw rate after the reversal (deg/s).
    pub peak_yaw_rate_deg_s: f64,
    /// Yaw-rate ratio 1.00 s after completion of steer (limit 0.35).
    pub yaw_rate_ratio_1_00_s: f64,
    /// Yaw-rate ratio 1.75 s after completion of steer (limit 0.20).
    pub yaw_rate_ratio_1_75_s: f64,
    /// Lateral displacement 1.07 s after beginning of steer, in the direction of the first steer
    /// (m, limit >= 1.83 for <= 3500 kg; negative when the vehicle moved the other way).
    pub lateral_displacement_1_07_s_m: f64,
    /// The responsiveness limit applies to amplitudes of 5 delta_0.3g and more.
    pub responsiveness_applies: bool,
}

fn fmvss126(t: &Telemetry) -> Option<Fmvss126> {
    let (bos, cos) = t.steer_window_s?;
    let cos = cos?;
    let at = |time: f64| t.states.iter().find(|s| s.t_s >= time);
    let s0 = at(bos)?;
    let r = |s: &crate::sim::VehicleState| s.angular_velocity_body_rad_s[2];
    // The direction of the first steer: the sign of the input's amplitude (+1 left, -1 right);
    // without one, the sign of the first clear yaw rate.
    let first_sign = match t.amplitude_rad.filter(|a| *a != 0.0) {
        Some(a) => a.signum(),
        None => t.states.iter().filter(|s| s.t_s > bos).map(r).find(|v| v.abs() > 1e-3)?.signum(),
    };
    // Peak after the reversal: the largest yaw rate of the reversed sign between the first
    // steering peak and 1 s after completion.
    let peak =
        t.states.iter().filter(|s| s.t_s > bos && s.t_s <= cos + 1.0).map(|s| -first_sign * r(s)).fold(0.0, f64::max);
    if peak <= 0.0 {
        return None;
    }
    let ratio = |dt: f64| at(cos + dt).map(|s| (-first_sign * r(s)) / peak);
    let s1 = at(bos + 1.07)?;
    let yaw0 = s0.roll_pitch_yaw_rad[2];
    let (dx, dy) = (s1.position_m[0] - s0.position_m[0], s1.position_m[1] - s0.position_m[1]);
    // To the left of the initial heading, then in the direction of the first steer.
    let lateral = -yaw0.sin() * dx + yaw0.cos() * dy;
    Some(Fmvss126 {
        peak_yaw_rate_deg_s: peak.to_degrees(),
        yaw_rate_ratio_1_00_s: ratio(1.0)?,
        yaw_rate_ratio_1_75_s: ratio(1.75)?,
        lateral_displacement_1_07_s_m: first_sign * lateral,
        responsiveness_applies: t.amplitude_multiple.is_some_and(|k| k >= 5.0),
    })
}

/// First handwheel angle (deg) at which the 0.5 s moving average of |a_y| reaches 0.3 g.
pub fn handwheel_at_0_3g(t: &Telemetry) -> Option<f64> {
    let w = (0.5 / t.dt_s) as usize;
    let mut sum = 0.0;
    for (i, s) in t.states.iter().enumerate() {
        sum += s.acceleration_body_m_s2[1];
        if i >= w {
            sum -= t.states[i - w].acceleration_body_m_s2[1];
            if (sum / w as f64).abs() >= 0.3 * crate::vehicle::GRAVITY_M_S2 {
                return Some(t.states[i - w / 2].handwheel_rad.to_degrees());
            }
        }
    }
    None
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

fn psd(x: &[f64], fs: f64) -> Spectrum {
    let p = welch_psd(x, fs, 2048);
    Spectrum { frequency_hz: p.frequency, density: p.density }
}

/// Computes the metrics of a run.
pub fn compute(vehicle: &Vehicle, course: &Course, t: &Telemetry) -> Metrics {
    let s = &t.states;
    let g = &vehicle.spec.geometry;
    let fs = 1.0 / t.dt_s;
    // Cone hits: a cone inside the body's footprint (length x width, centred between the axles).
    let half = [0.5 * g.length_m, 0.5 * g.width_m];
    let centre_offset = 0.5 * (g.cg_to_front_axle_m - g.cg_to_rear_axle_m);
    let mut cone_hits: Vec<ConeHit> = Vec::new();
    for st in s {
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
    let lift = s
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
    let points = [
        [g.cg_to_front_axle_m, 0.5 * vehicle.front.track_m],
        [g.cg_to_front_axle_m, -0.5 * vehicle.front.track_m],
        [-g.cg_to_rear_axle_m, 0.5 * vehicle.rear.track_m],
        [-g.cg_to_rear_axle_m, -0.5 * vehicle.rear.track_m],
        seat_point_m(vehicle),
    ];
    let body: Vec<Vec<f64>> = points.iter().map(|p| body_point_accel_m_s2(t, *p)).collect();
    let body_accel_wk_rms_m_s2 = std::array::from_fn(|i| rms(&weight_frequency_domain(Weighting::Wk, &body[i], fs)));
    let wheel: Vec<Vec<f64>> = (0..4).map(|k| s.iter().map(|st| st.corners[k].wheel_accel_z_m_s2).collect()).collect();
    let deg = f64::to_degrees;
    Metrics {
        ending: t.ending.clone(),
        duration_s: s.last().map_or(0.0, |x| x.t_s),
        max_abs_roll_deg: deg(max_abs(s.iter().map(|x| x.roll_pitch_yaw_rad[0]))),
        max_abs_roll_rate_deg_s: deg(max_abs(s.iter().map(|x| x.angular_velocity_body_rad_s[0]))),
        peak_yaw_rate_deg_s: deg(max_abs(s.iter().map(|x| x.angular_velocity_body_rad_s[2]))),
        rms_yaw_rate_deg_s: deg(rms(&s.iter().map(|x| x.angular_velocity_body_rad_s[2]).collect::<Vec<_>>())),
        peak_lateral_accel_m_s2: max_abs(s.iter().map(|x| x.acceleration_body_m_s2[1])),
        max_abs_sideslip_deg: deg(max_abs(s.iter().map(|x| x.sideslip_rad))),
        max_path_deviation_m: max_abs(t.path_error_m.iter().copied()),
        entry_speed_m_s: course
            .entry_x_m
            .and_then(|x| s.iter().find(|st| st.position_m[0] >= x))
            .map(|st| st.velocity_body_m_s[0].hypot(st.velocity_body_m_s[1])),
        cone_hits,
        max_two_wheel_lift_m,
        two_wheel_lift: max_two_wheel_lift_m >= TWO_WHEEL_LIFT_M,
        rollover: t.ending == "rollover",
        tyre_load_range_n,
        body_accel_wk_rms_m_s2,
        body_accel_psd: body[..4].iter().map(|x| psd(x, fs)).collect(),
        wheel_accel_psd: wheel.iter().map(|x| psd(x, fs)).collect(),
        handwheel_at_0_3g_deg: handwheel_at_0_3g(t),
        steering_amplitude_deg: t.amplitude_rad.map(f64::to_degrees),
        fmvss126: fmvss126(t),
        step_response: step_response(t),
        constant_radius: constant_radius(vehicle, course, t),
    }
}

impl Metrics {
    /// The scalar metrics as a JSON object (no PSD arrays).
    pub fn headline(&self) -> serde_json::Value {
        serde_json::json!({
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

/// The verdicts of the manoeuvre's criteria.
pub fn verdicts(criteria: &Criteria, m: &Metrics) -> Vec<Verdict> {
    let mut v = Vec::new();
    if criteria.no_cone_hit {
        let n = m.cone_hits.len() as f64;
        v.push(Verdict { criterion: "cone hits".into(), value: n, limit: 0.0, pass: n == 0.0 });
    }
    if criteria.no_two_wheel_lift {
        v.push(Verdict {
            criterion: "two-wheel lift (m)".into(),
            value: m.max_two_wheel_lift_m,
            limit: TWO_WHEEL_LIFT_M,
            pass: !m.two_wheel_lift,
        });
    }
    if let Some(limit) = criteria.max_roll_deg {
        v.push(Verdict {
            criterion: "max |roll| (deg)".into(),
            value: m.max_abs_roll_deg,
            limit,
            pass: m.max_abs_roll_deg <= limit,
        });
    }
    if criteria.fmvss126 {
        match &m.fmvss126 {
            Some(f) => {
                v.push(Verdict {
                    criterion: "FMVSS 126 yaw ratio 1.00 s".into(),
                    value: f.yaw_rate_ratio_1_00_s,
                    limit: 0.35,
                    pass: f.yaw_rate_ratio_1_00_s <= 0.35,
                });
                v.push(Verdict {
                    criterion: "FMVSS 126 yaw ratio 1.75 s".into(),
                    value: f.yaw_rate_ratio_1_75_s,
                    limit: 0.20,
                    pass: f.yaw_rate_ratio_1_75_s <= 0.20,
                });
                if f.responsiveness_applies {
                    v.push(Verdict {
                        criterion: "FMVSS 126 lateral disp. (m)".into(),
                        value: f.lateral_displacement_1_07_s_m,
                        limit: 1.83,
                        pass: f.lateral_displacement_1_07_s_m >= 1.83,
                    });
                }
            }
            None => {
                v.push(Verdict { criterion: "FMVSS 126 measures".into(), value: f64::NAN, limit: 0.0, pass: false })
            }
        }
    }
    let step = m.step_response.as_ref();
    let c = criteria;
    for (limit, criterion, value) in [
        (c.max_yaw_rate_response_time_s, "yaw rate response time (s)", step.and_then(|x| x.yaw_rate_response_time_s)),
        (
            c.max_lateral_accel_response_time_s,
            "a_y response time (s)",
            step.and_then(|x| x.lateral_accel_response_time_s),
        ),
        (
            c.max_yaw_rate_peak_response_time_s,
            "yaw rate peak time (s)",
            step.and_then(|x| x.yaw_rate_peak_response_time_s),
        ),
        (c.max_yaw_rate_overshoot, "yaw rate overshoot", step.map(|x| x.yaw_rate_overshoot)),
    ] {
        if let Some(limit) = limit {
            // A measure that could not be taken (no step response, no peak) fails.
            let value = value.unwrap_or(f64::NAN);
            v.push(Verdict { criterion: criterion.into(), value, limit, pass: value <= limit });
        }
    }
    for (bound, criterion, is_min) in [
        (c.min_understeer_gradient_deg_per_g, "understeer gradient (deg/g) min", true),
        (c.max_understeer_gradient_deg_per_g, "understeer gradient (deg/g) max", false),
    ] {
        if let Some(limit) = bound {
            // No constant-radius measurement fails.
            let value = m.constant_radius.as_ref().map_or(f64::NAN, |h| h.understeer_gradient_deg_per_g);
            let pass = if is_min { value >= limit } else { value <= limit };
            v.push(Verdict { criterion: criterion.into(), value, limit, pass });
        }
    }
    if let Some(limit) = c.max_roll_gradient_deg_per_g {
        let value = m.constant_radius.as_ref().map_or(f64::NAN, |h| h.roll_gradient_deg_per_g);
        v.push(Verdict { criterion: "roll gradient (deg/g)".into(), value, limit, pass: value <= limit });
    }
    v.push(Verdict {
        criterion: "no rollover".into(),
        value: f64::from(u8::from(m.rollover)),
        limit: 0.0,
        pass: !m.rollover,
    });
    v
}

/// `3 speeds not run (66.0 km/h to 70.0 km/h)`, `1 speed not run (70.0 km/h)`.
fn not_run(n: usize, what: &str, first: String, last: String) -> String {
    if n == 1 { format!("1 {what} not run ({first})") } else { format!("{n} {what}s not run ({first} to {last})") }
}

/// One amplitude of an FMVSS 126 series: its measures and verdicts.
#[derive(Debug, Clone, Serialize)]
pub struct SeriesRun {
    /// The amplitude.
    #[serde(flatten)]
    pub amplitude: SeriesAmplitude,
    /// How the run ended.
    pub ending: String,
    /// The run ended in a rollover.
    pub rollover: bool,
    /// Two wheels of one side lifted 50.8 mm or more.
    pub two_wheel_lift: bool,
    /// Largest two-wheel lift (m).
    pub max_two_wheel_lift_m: f64,
    /// Largest |roll angle| (deg).
    pub max_abs_roll_deg: f64,
    /// FMVSS 126 measures (`None` when the run ended before they could be taken).
    pub fmvss126: Option<Fmvss126>,
    /// The criteria at this amplitude.
    pub verdicts: Vec<Verdict>,
    /// Every criterion passed.
    pub pass: bool,
}

impl SeriesRun {
    /// The run at amplitude `a` with metrics `m` and their `verdicts`.
    pub fn new(a: &SeriesAmplitude, m: &Metrics, verdicts: Vec<Verdict>) -> SeriesRun {
        SeriesRun {
            amplitude: *a,
            ending: m.ending.clone(),
            rollover: m.rollover,
            two_wheel_lift: m.two_wheel_lift,
            max_two_wheel_lift_m: m.max_two_wheel_lift_m,
            max_abs_roll_deg: m.max_abs_roll_deg,
            fmvss126: m.fmvss126,
            pass: verdicts.iter().all(|v| v.pass),
            verdicts,
        }
    }
}

/// An FMVSS 126 amplitude series in one or both steering directions: every run made, in order,
/// and the verdict over all of them.
#[derive(Debug, Clone, Serialize)]
pub struct SeriesResult {
    /// delta_0.3g (deg).
    pub delta_0_3g_deg: f64,
    /// Every planned amplitude.
    pub planned: Vec<SeriesAmplitude>,
    /// The runs made.
    pub runs: Vec<SeriesRun>,
    /// Why a direction's series stopped before its last amplitude, if one did.
    pub stopped_early: Option<String>,
    /// The conjunction of every run's verdicts, over both directions.
    pub pass: bool,
}

impl SeriesResult {
    /// The result of `outcome` with its `runs`.
    pub fn new(outcome: &SeriesOutcome, runs: Vec<SeriesRun>) -> SeriesResult {
        let planned = &outcome.plan.amplitudes;
        let reasons: Vec<String> = outcome
            .stopped_by_rollover
            .iter()
            .filter_map(|a| {
                let rest: Vec<&SeriesAmplitude> =
                    planned.iter().filter(|p| p.direction == a.direction && p.index > a.index).collect();
                let (first, last) = (rest.first()?, rest.last()?);
                Some(format!(
                    "rollover at {}: {}",
                    a.label(),
                    not_run(rest.len(), "amplitude", first.label(), last.label())
                ))
            })
            .collect();
        SeriesResult {
            delta_0_3g_deg: outcome.plan.delta_0_3g_deg,
            planned: planned.clone(),
            pass: runs.iter().all(|r| r.pass),
            runs,
            stopped_early: (!reasons.is_empty()).then(|| reasons.join("; ")),
        }
    }

    /// The planned amplitudes that were not run (above a rollover in their direction).
    pub fn not_run(&self) -> Vec<SeriesAmplitude> {
        let ran = |p: &SeriesAmplitude| {
            self.runs.iter().any(|r| r.amplitude.direction == p.direction && r.amplitude.index == p.index)
        };
        self.planned.iter().filter(|p| !ran(p)).copied().collect()
    }

    /// The verdict of each direction's series run, in run order: the conjunction of its runs.
    pub fn pass_by_direction(&self) -> Vec<(SteerDirection, bool)> {
        let mut out: Vec<(SteerDirection, bool)> = Vec::new();
        for r in &self.runs {
            match out.iter_mut().find(|(d, _)| *d == r.amplitude.direction) {
                Some((_, pass)) => *pass &= r.pass,
                None => out.push((r.amplitude.direction, r.pass)),
            }
        }
        out
    }

    /// Every verdict of the series, each criterion prefixed with its amplitude.
    pub fn verdicts(&self) -> Vec<Verdict> {
        self.runs
            .iter()
            .flat_map(|r| {
                r.verdicts
                    .iter()
                    .map(|v| Verdict { criterion: format!("{}: {}", r.amplitude.label(), v.criterion), ..v.clone() })
            })
            .collect()
    }
}

/// One entry speed of an ISO 3888 entry-speed search: how the run went and its verdicts.
#[derive(Debug, Clone, Serialize)]
pub struct SpeedRun {
    /// The entry speed asked for.
    #[serde(flatten)]
    pub speed: SearchSpeed,
    /// Speed measured when the CoG passed the course's entry (km/h).
    pub measured_entry_kmh: Option<f64>,
    /// How the run ended.
    pub ending: String,
    /// Cones touched, in order.
    pub cone_hits: Vec<ConeHit>,
    /// Two wheels of one side lifted 50.8 mm or more.
    pub two_wheel_lift: bool,
    /// Largest two-wheel lift (m).
    pub max_two_wheel_lift_m: f64,
    /// The run ended in a rollover.
    pub rollover: bool,
    /// Largest |roll angle| (deg).
    pub max_abs_roll_deg: f64,
    /// The criteria at this speed.
    pub verdicts: Vec<Verdict>,
    /// Every criterion passed.
    pub pass: bool,
}

impl SpeedRun {
    /// The run at `speed` with metrics `m` and their `verdicts`.
    pub fn new(speed: &SearchSpeed, m: &Metrics, verdicts: Vec<Verdict>) -> SpeedRun {
        SpeedRun {
            speed: *speed,
            measured_entry_kmh: m.entry_speed_m_s.map(|v| 3.6 * v),
            ending: m.ending.clone(),
            cone_hits: m.cone_hits.clone(),
            two_wheel_lift: m.two_wheel_lift,
            max_two_wheel_lift_m: m.max_two_wheel_lift_m,
            rollover: m.rollover,
            max_abs_roll_deg: m.max_abs_roll_deg,
            pass: verdicts.iter().all(|v| v.pass),
            verdicts,
        }
    }

    /// The criteria that failed, by name.
    pub fn failed(&self) -> Vec<&str> {
        self.verdicts.iter().filter(|v| !v.pass).map(|v| v.criterion.as_str()).collect()
    }
}

/// Name of the result criterion of an entry-speed search.
pub const SEARCH_CRITERION: &str = "max passing entry speed (km/h)";

/// An ISO 3888 entry-speed search: every run made, ascending, and its result, the highest entry
/// speed below the first failure. A speed that passes above a failure does not count.
#[derive(Debug, Clone, Serialize)]
pub struct SpeedSearchResult {
    /// Every planned speed.
    pub planned: Vec<SearchSpeed>,
    /// The runs made.
    pub runs: Vec<SpeedRun>,
    /// The result (km/h): the highest speed below the first failure; `None` when the lowest fails.
    pub max_passing_entry_kmh: Option<f64>,
    /// The lowest speed that failed (km/h).
    pub first_failure_kmh: Option<f64>,
    /// Speeds above the first failure that passed (km/h; run only with `continue_after_failure`).
    pub passing_above_failure_kmh: Vec<f64>,
    /// The entry speed the result must reach (km/h): `criteria.min_passing_entry_kmh`, else the
    /// lowest speed of the search.
    pub required_entry_kmh: f64,
    /// Why the search stopped before its last speed, if it did.
    pub stopped_early: Option<String>,
    /// The verdict on the result, [`SEARCH_CRITERION`] against `required_entry_kmh`.
    pub verdict: Verdict,
    /// The verdict of the file: the result reaches the required speed.
    pub pass: bool,
}

impl SpeedSearchResult {
    /// The result of `outcome` with its `runs` and the required speed `min_passing_entry_kmh`.
    pub fn new(outcome: &SearchOutcome, runs: Vec<SpeedRun>, min_passing_entry_kmh: Option<f64>) -> SpeedSearchResult {
        let first_fail = runs.iter().position(|r| !r.pass);
        let below = &runs[..first_fail.unwrap_or(runs.len())];
        let max_passing_entry_kmh = below.last().map(|r| r.speed.entry_kmh);
        let first_failure_kmh = first_fail.map(|i| runs[i].speed.entry_kmh);
        let passing_above_failure_kmh = first_fail
            .map_or_else(Vec::new, |i| runs[i..].iter().filter(|r| r.pass).map(|r| r.speed.entry_kmh).collect());
        let lowest = outcome.planned.first().map_or(f64::NAN, |s| s.entry_kmh);
        let required_entry_kmh = min_passing_entry_kmh.unwrap_or(lowest);
        let value = max_passing_entry_kmh.unwrap_or(f64::NAN);
        let verdict = Verdict {
            criterion: SEARCH_CRITERION.into(),
            value,
            limit: required_entry_kmh,
            pass: value >= required_entry_kmh,
        };
        let planned = &outcome.planned;
        let stopped_early = first_fail.filter(|_| runs.len() < planned.len()).map(|i| {
            let rest = &planned[runs.len()..];
            let what = not_run(rest.len(), "speed", rest[0].label(), rest[rest.len() - 1].label());
            format!("first failure at {} ({}): {what}", runs[i].speed.label(), runs[i].failed().join(", "))
        });
        SpeedSearchResult {
            planned: planned.clone(),
            pass: verdict.pass,
            runs,
            max_passing_entry_kmh,
            first_failure_kmh,
            passing_above_failure_kmh,
            required_entry_kmh,
            stopped_early,
            verdict,
        }
    }

    /// Every verdict of every speed, each criterion prefixed with its speed (for reading; the
    /// file's verdict is [`SpeedSearchResult::verdict`]).
    pub fn speed_verdicts(&self) -> Vec<Verdict> {
        self.runs
            .iter()
            .flat_map(|r| {
                r.verdicts
                    .iter()
                    .map(|v| Verdict { criterion: format!("{}: {}", r.speed.label(), v.criterion), ..v.clone() })
            })
            .collect()
    }
}

/// One steady (or quasi-steady) turn: means over a settled window.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct SteadyTurn {
    /// Speed (m/s).
    pub speed_m_s: f64,
    /// Lateral acceleration `V r` (m/s^2), horizontal.
    pub lateral_accel_m_s2: f64,
    /// Yaw rate (rad/s).
    pub yaw_rate_rad_s: f64,
    /// Roll angle (rad).
    pub roll_rad: f64,
    /// Mean road-wheel steer angle, handwheel / steering ratio (rad).
    pub steer_rad: f64,
}

/// Understeer and roll gradients from steady turns (ISO 4138): least-squares slopes of
/// `delta - L / R` (with `1 / R = r / V`, the path curvature actually driven) and of the roll angle
/// against lateral acceleration.
#[derive(Debug, Clone, Serialize)]
pub struct SteadyStateHandling {
    /// How the turns were run.
    pub method: String,
    /// The turns.
    pub turns: Vec<SteadyTurn>,
    /// Understeer gradient (deg of road-wheel steer per g).
    pub understeer_gradient_deg_per_g: f64,
    /// Roll gradient (deg per g).
    pub roll_gradient_deg_per_g: f64,
}

/// Least-squares slope of `y` on `x`.
pub fn slope(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx) * (a - mx)).sum();
    sxy / sxx
}

impl SteadyStateHandling {
    /// The gradients of `turns` (at least two, at different lateral accelerations).
    pub fn from_turns(method: String, wheelbase_m: f64, turns: Vec<SteadyTurn>) -> SteadyStateHandling {
        let ay: Vec<f64> = turns.iter().map(|t| t.lateral_accel_m_s2 / GRAVITY_M_S2).collect();
        let excess: Vec<f64> =
            turns.iter().map(|t| (t.steer_rad - wheelbase_m * t.yaw_rate_rad_s / t.speed_m_s).to_degrees()).collect();
        let roll: Vec<f64> = turns.iter().map(|t| t.roll_rad.to_degrees()).collect();
        SteadyStateHandling {
            method,
            understeer_gradient_deg_per_g: slope(&ay, &excess),
            roll_gradient_deg_per_g: slope(&ay, &roll),
            turns,
        }
    }
}

/// ISO 4138 constant radius: the quasi-steady samples of a run on a circle with slowly rising
/// speed, as 0.5 s means, and their gradients over lateral accelerations from 0.05 g to the
/// lesser of 0.35 g and the highest reached (the linear range). `None` for other courses or
/// when fewer than three windows fall in that range.
fn constant_radius(vehicle: &Vehicle, course: &Course, t: &Telemetry) -> Option<SteadyStateHandling> {
    let Path::Circle(circle) = course.path else { return None };
    let ratio = vehicle.full().ok()?.steering_ratio;
    let per = ((0.5 / t.dt_s).round() as usize).max(1);
    let windows: Vec<SteadyTurn> = t
        .states
        .chunks_exact(per)
        .map(|w| {
            let n = w.len() as f64;
            let mean = |f: &dyn Fn(&VehicleState) -> f64| w.iter().map(f).sum::<f64>() / n;
            let speed = mean(&|s| s.velocity_body_m_s[0].hypot(s.velocity_body_m_s[1]));
            let r = mean(&|s| s.angular_velocity_body_rad_s[2]);
            SteadyTurn {
                speed_m_s: speed,
                lateral_accel_m_s2: mean(&|s| {
                    s.velocity_body_m_s[0].hypot(s.velocity_body_m_s[1]) * s.angular_velocity_body_rad_s[2]
                }),
                yaw_rate_rad_s: r,
                roll_rad: mean(&|s| s.roll_pitch_yaw_rad[0]),
                steer_rad: mean(&|s| s.handwheel_rad) / ratio,
            }
        })
        .collect();
    let g = GRAVITY_M_S2;
    let top = windows.iter().map(|w| w.lateral_accel_m_s2).fold(0.0, f64::max).min(0.35 * g);
    let turns: Vec<SteadyTurn> =
        windows.into_iter().filter(|w| w.lateral_accel_m_s2 >= 0.05 * g && w.lateral_accel_m_s2 <= top).collect();
    if turns.len() < 3 {
        return None;
    }
    let method = format!(
        "ISO 4138 constant radius {:.0} m, speed rising slowly, 0.5 s means from 0.05 to {:.2} g",
        circle.radius_m,
        top / g
    );
    Some(SteadyStateHandling::from_turns(method, vehicle.wheelbase_m(), turns))
}
