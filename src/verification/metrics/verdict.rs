//! Pass criteria: the verdict of each criterion of a manoeuvre file on a run's metrics.

use super::Metrics;
use super::TWO_WHEEL_LIFT_M;
use crate::verification::manoeuvre::Criteria;
use serde::Serialize;

/// The verdict of a run that did not go through what its manoeuvre measures (the cones, the
/// steer and the time after it): failing, whatever else passed.
pub const COURSE_COMPLETED: &str = "course completed";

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
    if let Some(done) = m.course_completed {
        v.push(Verdict {
            criterion: COURSE_COMPLETED.into(),
            value: f64::from(u8::from(done)),
            limit: 1.0,
            pass: done,
        });
    }
    v.push(Verdict {
        criterion: "no rollover".into(),
        value: f64::from(u8::from(m.rollover)),
        limit: 0.0,
        pass: !m.rollover,
    });
    v
}
