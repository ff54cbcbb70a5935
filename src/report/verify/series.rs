//! An FMVSS 126 amplitude series compared: a row per amplitude either design ran, with the
//! standard's measures (S5.2.1 yaw-rate ratios at 1.00 s and 1.75 s after completion of steer,
//! S5.2.3 lateral displacement at 1.07 s after the beginning of steer) and the ESC's
//! intervention, and each design's verdict.

use crate::verification::metrics::EscIntervention;
use crate::verification::procedure::SeriesResult;
use crate::verification::procedure::compare::SeriesComparison;
use std::fmt::Write as _;

/// One amplitude of a series compared.
#[derive(Debug, Clone, serde::Serialize)]
pub struct SeriesRow {
    /// `left 3.5 x`: direction and multiple of delta_0.3g (each design has its own delta_0.3g).
    pub amplitude: String,
    /// With the default curves.
    pub default: Option<SeriesRowRun>,
    /// With the optimised curves.
    pub optimised: Option<SeriesRowRun>,
}

/// One design's run at one amplitude.
#[derive(Debug, Clone, serde::Serialize)]
pub struct SeriesRowRun {
    /// Handwheel amplitude (deg).
    pub amplitude_deg: f64,
    /// Yaw rate 1.00 s after completion of steer over its first peak (limit 0.35).
    pub yaw_rate_ratio_1_00_s: Option<f64>,
    /// Yaw rate 1.75 s after completion of steer over its first peak (limit 0.20).
    pub yaw_rate_ratio_1_75_s: Option<f64>,
    /// Lateral displacement 1.07 s after the beginning of steer (m; at least 1.83 m from
    /// 5 x delta_0.3g).
    pub lateral_displacement_1_07_s_m: Option<f64>,
    /// Largest two-wheel lift (mm).
    pub max_two_wheel_lift_mm: f64,
    /// The run ended in a rollover.
    pub rollover: bool,
    /// What the ESC did.
    pub esc: Option<EscIntervention>,
    /// Every criterion passed.
    pub pass: bool,
}

/// The rows of a series comparison, one per direction and multiple either design ran.
pub fn series_rows(sc: &SeriesComparison) -> Vec<SeriesRow> {
    let one = |s: &SeriesResult, direction, index| {
        s.runs.iter().find(|r| (r.amplitude.direction, r.amplitude.index) == (direction, index)).map(|r| {
            let f = r.fmvss126.as_ref();
            SeriesRowRun {
                amplitude_deg: r.amplitude.amplitude_deg,
                yaw_rate_ratio_1_00_s: f.map(|f| f.yaw_rate_ratio_1_00_s),
                yaw_rate_ratio_1_75_s: f.map(|f| f.yaw_rate_ratio_1_75_s),
                lateral_displacement_1_07_s_m: f.map(|f| f.lateral_displacement_1_07_s_m),
                max_two_wheel_lift_mm: 1000.0 * r.max_two_wheel_lift_m,
                rollover: r.rollover,
                esc: r.esc,
                pass: r.pass,
            }
        })
    };
    let mut keys: Vec<_> = sc.default.planned.iter().map(|a| (a.direction, a.index, a.sis_multiple)).collect();
    for a in &sc.optimised.planned {
        if !keys.iter().any(|k| k.0 == a.direction && k.1 == a.index) {
            keys.push((a.direction, a.index, a.sis_multiple));
        }
    }
    keys.into_iter()
        .map(|(direction, index, k)| SeriesRow {
            amplitude: format!("{} {k} x", direction.name()),
            default: one(&sc.default, direction, index),
            optimised: one(&sc.optimised, direction, index),
        })
        .filter(|r| r.default.is_some() || r.optimised.is_some())
        .collect()
}

/// `pass`, or `FAIL from left 3.5 x` (the first amplitude of each direction that failed).
pub fn series_verdict(s: &SeriesResult) -> String {
    if s.pass {
        return "pass".to_string();
    }
    let mut first: Vec<String> = Vec::new();
    for r in s.runs.iter().filter(|r| !r.pass) {
        let name = r.amplitude.direction.name();
        if !first.iter().any(|f| f.starts_with(name)) {
            let k = r.amplitude.sis_multiple;
            first.push(format!("{name} {k} x{}", if r.rollover { " (rollover)" } else { "" }));
        }
    }
    format!("FAIL from {}", first.join(", "))
}

/// The report's section on a series compared.
pub(super) fn series_section(sc: &SeriesComparison) -> String {
    let mut md = format!(
        "FMVSS 126 amplitude series (S7.9), each design with its own delta_0.3g ({:.2} deg default, {:.2} deg optimised): default {}, optimised {}. The metric table and the figures below are of the runs at {} x, the largest amplitude of the first direction both designs ran and passed (the first both ran if none).\n\n",
        sc.default.delta_0_3g_deg,
        sc.optimised.delta_0_3g_deg,
        series_verdict(&sc.default),
        series_verdict(&sc.optimised),
        sc.shown.sis_multiple
    );
    md.push_str("| amplitude | design | handwheel (deg) | yaw ratio 1.00 s | yaw ratio 1.75 s | lateral 1.07 s (m) | two-wheel lift (mm) | ESC | result |\n|---|---|---|---|---|---|---|---|---|\n");
    let num = |x: Option<f64>| x.map_or_else(|| "-".to_string(), |x| format!("{x:.3}"));
    for row in series_rows(sc) {
        for (design, run) in [("default", &row.default), ("optimised", &row.optimised)] {
            let _ = match run {
                Some(r) => writeln!(
                    md,
                    "| {} | {design} | {:.1} | {} | {} | {} | {:.1} | {} | {} |",
                    row.amplitude,
                    r.amplitude_deg,
                    num(r.yaw_rate_ratio_1_00_s),
                    num(r.yaw_rate_ratio_1_75_s),
                    num(r.lateral_displacement_1_07_s_m),
                    r.max_two_wheel_lift_mm,
                    r.esc.map_or_else(|| "-".to_string(), |e| e.text()),
                    match (r.pass, r.rollover) {
                        (true, _) => "pass",
                        (false, true) => "FAIL (rollover)",
                        (false, false) => "FAIL",
                    }
                ),
                None => writeln!(md, "| {} | {design} | not run | | | | | | |", row.amplitude),
            };
        }
    }
    md.push('\n');
    md
}
