//! What `verify` (and the end of `study`) prints: the rollover headline, then per load case the
//! headline metrics of each manoeuvre with their paired change and verdict.

use super::{SearchRowRun, change_rows, esc_lines, headline, search_rows, series_verdict};
use crate::verification::procedure::compare::{Comparison, LoadCaseComparison};

/// The terminal lines of a verification.
pub fn terminal_lines(cases: &[LoadCaseComparison]) -> Vec<String> {
    let mut out = vec![headline(cases)];
    out.extend(esc_lines(cases));
    for case in cases {
        out.push(match &case.load_case {
            Some(name) => format!("Load case {name} ({:.0} kg):", case.mass_kg()),
            None => format!("The vehicle as built ({:.0} kg):", case.mass_kg()),
        });
        for c in &case.comparisons {
            comparison_lines(c, "", &mut out);
        }
        for c in &case.esc_off {
            comparison_lines(c, ", ESC off", &mut out);
        }
    }
    out
}

/// One manoeuvre: the means, the paired change with its 95 % interval, and the verdict.
fn comparison_lines(c: &Comparison, suffix: &str, out: &mut Vec<String>) {
    let n = c.realisations.len();
    let over = if n > 1 {
        format!(" (means over {n} road realisations, paired change with 95 % interval)")
    } else {
        String::new()
    };
    out.push(format!("{}{suffix}{over}:", c.name()));
    if let Some(sc) = &c.series {
        out.push(format!(
            "  default {} ({} runs), optimised {} ({} runs)",
            series_verdict(&sc.default),
            sc.default.runs.len(),
            series_verdict(&sc.optimised),
            sc.optimised.runs.len()
        ));
        out.push(format!("  at {} (one run per design, no interval):", sc.shown.label()));
    }
    if let Some(sc) = &c.search {
        out.push(format!("  {} -> {}", sc.default.result_text(), sc.optimised.result_text()));
        let one = |r: &Option<SearchRowRun>| {
            r.as_ref().map_or_else(
                || "not run".to_string(),
                |r| {
                    format!(
                        "lift {:5.1} mm, |roll| {:4.1} deg, |sideslip| {:4.1} deg{}",
                        r.max_two_wheel_lift_mm,
                        r.max_abs_roll_deg,
                        r.max_abs_sideslip_deg,
                        if r.spun_out { " SPIN-OUT" } else { "" }
                    )
                },
            )
        };
        for row in search_rows(sc) {
            out.push(format!("  {:<9} {} -> {}", row.speed, one(&row.default), one(&row.optimised)));
        }
        out.push(format!(
            "  at {} (the highest speed both ran; a speed search has no road realisations, no interval):",
            sc.shown.label()
        ));
    }
    let rows = change_rows(c);
    for (label, unit, key) in [
        ("max |roll|", "deg", "max |roll| (deg)"),
        ("max |roll rate|", "deg/s", "max |roll rate| (deg/s)"),
        ("peak yaw rate", "deg/s", "peak yaw rate (deg/s)"),
        ("max |sideslip|", "deg", "max |sideslip| (deg)"),
        ("seat a_w (Wk)", "m/s^2", "Wk-weighted body acceleration RMS seat (m/s^2)"),
        ("DLC FL", "", "dynamic load coefficient FL"),
        ("DLC RL", "", "dynamic load coefficient RL"),
        ("cone hits", "", "cone hits"),
    ] {
        let Some(r) = rows.iter().find(|r| r.label == key) else { continue };
        let change = if r.change.half_width.is_finite() {
            format!("{:+.3} ± {:.3}", r.change.mean, r.change.half_width)
        } else {
            format!("{:+.3}", r.change.mean)
        };
        let verdict = if c.single_runs() || n < 2 { String::new() } else { format!("  {}", r.verdict_text) };
        out.push(format!(
            "  {label:<17} {:8.3} -> {:8.3} {unit:<6} change {change}{verdict}",
            r.default_mean, r.optimised_mean
        ));
    }
}
