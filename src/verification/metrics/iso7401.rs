//! ISO 7401 lateral transient response, step steer: t0 at 50 % of the handwheel step, response
//! times to 90 %, the yaw-rate peak and overshoot, steady values and gains.

use crate::verification::manoeuvre::driver::SteeringRobot;
use crate::verification::manoeuvre::{Ending, Telemetry};
use crate::verification::sim::VehicleState;
use serde::Serialize;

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
    if !matches!(t.robot, Some(SteeringRobot::Step { .. })) || t.ending == Ending::Rollover {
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
