//! FMVSS 126 electronic stability control, sine with dwell (S5.2): the yaw-rate ratios after
//! completion of steer and the lateral displacement 1.07 s after the beginning of steer; and
//! delta_0.3g from a slowly-increasing-steer run (S7.6).

use crate::foundation::vehicle::GRAVITY_M_S2;
use crate::verification::manoeuvre::Telemetry;
use crate::verification::sim::VehicleState;
use serde::Serialize;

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

/// The FMVSS 126 measures of a sine-with-dwell run; `None` for other steering or a run that
/// ended before they could be taken.
pub fn measure(t: &Telemetry) -> Option<Fmvss126> {
    let (bos, cos) = t.steer_window_s?;
    let cos = cos?;
    let at = |time: f64| t.states.iter().find(|s| s.t_s >= time);
    let s0 = at(bos)?;
    let r = |s: &VehicleState| s.angular_velocity_body_rad_s[2];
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
            if (sum / w as f64).abs() >= 0.3 * GRAVITY_M_S2 {
                return Some(t.states[i - w / 2].handwheel_rad.to_degrees());
            }
        }
    }
    None
}
