//! ISO 4138 steady-state circular driving: understeer and roll gradients from steady turns, by
//! the constant-radius method on a run (here) or the constant-steering-wheel-angle method
//! (`verification::inspect`).

use crate::foundation::vehicle::{GRAVITY_M_S2, Vehicle};
use crate::verification::manoeuvre::driver::Path;
use crate::verification::manoeuvre::{Course, Telemetry};
use crate::verification::sim::VehicleState;
use serde::Serialize;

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
pub fn constant_radius(vehicle: &Vehicle, course: &Course, t: &Telemetry) -> Option<SteadyStateHandling> {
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
