//! The verification report (seed section 5.3): `report.md` comparing default and optimised
//! curves manoeuvre by manoeuvre, its figures (seed Figs 26-30) and the two-tree
//! `recording.rrd`.

use crate::foundation::curves::CurvesFile;
use crate::foundation::error::Result;
use crate::foundation::io::write_text;
use crate::foundation::vehicle::Vehicle;
use crate::report::plot::{Axes, Series, line_plot, line_plot_marked, psd_band};
use crate::report::recording::{Overlay, Recording, SCENE_EVERY, run_blueprint_with_esc};
use crate::verification::manoeuvre::{SearchGoal, Telemetry};
use crate::verification::metrics::Metrics;
use crate::verification::procedure::SpeedRun;
use crate::verification::procedure::compare::{Comparison, SearchComparison};
use crate::verification::sim::CORNERS;
use std::fmt::Write as _;
use std::path::Path;

/// The scalar metrics compared in the report, with their labels.
fn rows(m: &Metrics) -> Vec<(String, f64)> {
    let mut r = vec![
        ("max |roll| (deg)".to_string(), m.max_abs_roll_deg),
        ("max |roll rate| (deg/s)".into(), m.max_abs_roll_rate_deg_s),
        ("peak yaw rate (deg/s)".into(), m.peak_yaw_rate_deg_s),
        ("RMS yaw rate (deg/s)".into(), m.rms_yaw_rate_deg_s),
        ("peak lateral acceleration (m/s^2)".into(), m.peak_lateral_accel_m_s2),
        ("max |sideslip| (deg)".into(), m.max_abs_sideslip_deg),
        ("max path deviation (m)".into(), m.max_path_deviation_m),
        ("cone hits".into(), m.cone_hits.len() as f64),
        ("max two-wheel lift (m)".into(), m.max_two_wheel_lift_m),
    ];
    for (k, c) in CORNERS.iter().enumerate() {
        r.push((format!("tyre-load range {c} (N)"), m.tyre_load_range_n[k]));
    }
    for (k, c) in CORNERS.iter().chain(["seat"].iter()).enumerate() {
        r.push((format!("Wk-weighted body acceleration RMS {c} (m/s^2)"), m.body_accel_wk_rms_m_s2[k]));
    }
    let w = &m.whole_run;
    r.extend([
        ("whole run: max |roll| (deg)".to_string(), w.max_abs_roll_deg),
        ("whole run: max |roll rate| (deg/s)".into(), w.max_abs_roll_rate_deg_s),
        ("whole run: peak yaw rate (deg/s)".into(), w.peak_yaw_rate_deg_s),
        ("whole run: peak lateral acceleration (m/s^2)".into(), w.peak_lateral_accel_m_s2),
        ("whole run: max |sideslip| (deg)".into(), w.max_abs_sideslip_deg),
    ]);
    r
}

/// One metric of a comparison over its realisations.
#[derive(Debug, Clone, serde::Serialize)]
pub struct ScatterRow {
    /// The metric, as the report labels it.
    pub label: String,
    /// Mean with the default curves.
    pub default_mean: f64,
    /// Mean with the optimised curves.
    pub optimised_mean: f64,
    /// Smallest and largest value with the default curves.
    pub default_range: [f64; 2],
    /// Smallest and largest value with the optimised curves.
    pub optimised_range: [f64; 2],
    /// The means differ, by no more than the wider of the two ranges (with more than one
    /// realisation): a change that cannot be told from road noise.
    pub within_scatter: bool,
}

/// Every report row of `c` over its realisations.
pub fn scatter_rows(c: &Comparison) -> Vec<ScatterRow> {
    type Rows = Vec<(String, f64)>;
    let per: Vec<(Rows, Rows)> = c.realisations.iter().map(|(d, o)| (rows(d), rows(o))).collect();
    let n = per.len();
    let stats = |v: &[f64]| {
        let mean = v.iter().sum::<f64>() / v.len() as f64;
        let (lo, hi) = v.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| (lo.min(*x), hi.max(*x)));
        (mean, [lo, hi])
    };
    (0..per[0].0.len())
        .map(|k| {
            let d: Vec<f64> = per.iter().map(|(d, _)| d[k].1).collect();
            let o: Vec<f64> = per.iter().map(|(_, o)| o[k].1).collect();
            let ((dm, dr), (om, or)) = (stats(&d), stats(&o));
            let scatter = (dr[1] - dr[0]).max(or[1] - or[0]);
            ScatterRow {
                label: per[0].0[k].0.clone(),
                default_mean: dm,
                optimised_mean: om,
                default_range: dr,
                optimised_range: or,
                within_scatter: n > 1 && om != dm && (om - dm).abs() <= scatter,
            }
        })
        .collect()
}

/// One speed of a search compared: the run of each design there (`None`: not run, the design's
/// search had ended below it).
#[derive(Debug, Clone, serde::Serialize)]
pub struct SearchRow {
    /// The speed's label (`45.0 mph`).
    pub speed: String,
    /// Entry speed (km/h).
    pub entry_kmh: f64,
    /// With the default curves.
    pub default: Option<SearchRowRun>,
    /// With the optimised curves.
    pub optimised: Option<SearchRowRun>,
}

/// One design's run at one speed of a search.
#[derive(Debug, Clone, serde::Serialize)]
pub struct SearchRowRun {
    /// Largest two-wheel lift (mm).
    pub max_two_wheel_lift_mm: f64,
    /// Largest |roll| (deg).
    pub max_abs_roll_deg: f64,
    /// This run ended the search (a tip-up, a failure).
    pub ended_search: bool,
    /// What happened: `-`, `tip-up`, `rollover`, `fail (cone hits)`.
    pub result: String,
}

/// The rows of a search comparison, one per speed either design ran.
pub fn search_rows(sc: &SearchComparison) -> Vec<SearchRow> {
    let goal = sc.default.goal;
    let one = |runs: &[SpeedRun], index: usize| {
        runs.iter().find(|r| r.speed.index == index).map(|r| {
            let ended_search = r.ends_search(goal);
            let result = match (goal, ended_search) {
                (_, false) if r.pass => "pass".to_string(),
                (SearchGoal::LowestTipUp, false) => {
                    format!("no tip-up (fails {})", r.failed().join(", "))
                }
                (SearchGoal::LowestTipUp, true) if r.rollover => "tip-up (rollover)".to_string(),
                (SearchGoal::LowestTipUp, true) => "tip-up".to_string(),
                (_, _) => format!("fail ({})", r.failed().join(", ")),
            };
            SearchRowRun {
                max_two_wheel_lift_mm: 1000.0 * r.max_two_wheel_lift_m,
                max_abs_roll_deg: r.max_abs_roll_deg,
                ended_search,
                result,
            }
        })
    };
    let n = sc.default.runs.len().max(sc.optimised.runs.len());
    sc.default.planned[..n]
        .iter()
        .map(|s| SearchRow {
            speed: s.label(),
            entry_kmh: s.entry_kmh,
            default: one(&sc.default.runs, s.index),
            optimised: one(&sc.optimised.runs, s.index),
        })
        .collect()
}

/// Sideslip beyond which a run counts as a spin-out in the report (deg): far past the 5-10 deg
/// of a vehicle at its handling limit.
pub const SPIN_OUT_SIDESLIP_DEG: f64 = 20.0;

/// The report's section on a search compared: each design's result, then per speed run the
/// largest two-wheel lift and |roll| of both.
fn search_section(sc: &SearchComparison) -> String {
    let mut md = format!(
        "Speed series, each speed an independent run: {} with the default curves, {} with the optimised. The metric table and the figures below are of the runs at {}, the highest speed both designs ran.\n\n",
        sc.default.result_text(),
        sc.optimised.result_text(),
        sc.shown.label()
    );
    md.push_str("| entry speed | default max two-wheel lift (mm) | optimised max two-wheel lift (mm) | default max \\|roll\\| (deg) | optimised max \\|roll\\| (deg) | default | optimised |\n|---|---|---|---|---|---|---|\n");
    for row in search_rows(sc) {
        let num = |r: &Option<SearchRowRun>, f: fn(&SearchRowRun) -> f64| {
            r.as_ref().map_or_else(|| "not run".to_string(), |r| format!("{:.1}", f(r)))
        };
        let res = |r: &Option<SearchRowRun>| r.as_ref().map_or_else(|| "not run".to_string(), |r| r.result.clone());
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} | {} |",
            if row.speed.ends_with("mph") {
                format!("{} ({:.1} km/h)", row.speed, row.entry_kmh)
            } else {
                row.speed.clone()
            },
            num(&row.default, |r| r.max_two_wheel_lift_mm),
            num(&row.optimised, |r| r.max_two_wheel_lift_mm),
            num(&row.default, |r| r.max_abs_roll_deg),
            num(&row.optimised, |r| r.max_abs_roll_deg),
            res(&row.default),
            res(&row.optimised)
        );
    }
    md.push('\n');
    md
}

/// Writes `recording.rrd` with every comparison: entity trees `default/<manoeuvre>/...` and
/// `optimised/<manoeuvre>/...`, so the two overlay in the viewer; its default blueprint has a tab
/// per manoeuvre overlaying both runs.
pub fn write_recording(dir: &Path, vehicle: &Vehicle, curves: &CurvesFile, comparisons: &[Comparison]) -> Result<()> {
    let tabs: Vec<Overlay> = comparisons
        .iter()
        .map(|c| {
            let stem = c.manoeuvre.stem();
            Overlay { prefixes: vec![format!("default/{stem}"), format!("optimised/{stem}")], name: stem }
        })
        .collect();
    let rec = Recording::create_with_blueprint(
        &dir.join("recording.rrd"),
        "ridelab verify",
        run_blueprint_with_esc(&tabs, crate::report::run::esc_on(vehicle)),
    )?;
    let optimised = curves.apply(vehicle);
    for (c, tab) in comparisons.iter().zip(&tabs) {
        rec.log_run(&tab.prefixes[0], vehicle, &c.default, SCENE_EVERY)?;
        rec.log_run(&tab.prefixes[1], &optimised, &c.optimised, SCENE_EVERY)?;
    }
    rec.finish()
}

/// Writes `report.md` and the comparison figures (seed Figs 26-30) into `dir`.
pub fn write_report(dir: &Path, vehicle: &Path, curves: &Path, comparisons: &[Comparison]) -> Result<()> {
    write_report_with_load_case(dir, vehicle, None, curves, comparisons)
}

/// [`write_report`] of a vehicle with the load case `load_case` applied, which the report names.
pub fn write_report_with_load_case(
    dir: &Path,
    vehicle: &Path,
    load_case: Option<&str>,
    curves: &Path,
    comparisons: &[Comparison],
) -> Result<()> {
    let load = load_case.map_or_else(String::new, |name| format!(" with load case \"{name}\""));
    let mut md = format!(
        "# Verification: default against optimised curves\n\nVehicle `{}`{load}, curves `{}`, ridelab {}.\n",
        vehicle.display(),
        curves.display(),
        env!("CARGO_PKG_VERSION")
    );
    for c in comparisons {
        let stem = c.manoeuvre.stem();
        let _ = write!(md, "\n## {} (`{}`)\n\n", c.name(), c.manoeuvre.label());
        if let Some(sc) = &c.search {
            md.push_str(&search_section(sc));
            let (bd, bo) = (c.default.metrics.max_abs_sideslip_deg, c.optimised.metrics.max_abs_sideslip_deg);
            if bd.max(bo) > SPIN_OUT_SIDESLIP_DEG {
                let _ = writeln!(
                    md,
                    "At {} the van spins out (max |sideslip| {bd:.1} deg with the default curves, {bo:.1} deg with the optimised; above {SPIN_OUT_SIDESLIP_DEG:.0} deg counts as a spin-out here, and ESC is not modelled): a wheel lift there comes from the van sliding sideways, not from an on-road roll.\n",
                    sc.shown.label()
                );
            }
        }
        let (wd, wo) = (&c.default.metrics.window, &c.optimised.metrics.window);
        let _ = writeln!(
            md,
            "Over the {}: t = {:.2} to {:.2} s (default), {:.2} to {:.2} s (optimised); cone hits and two-wheel lift over the whole run, whose extremes (approach and stop included) are the rows `whole run`. Sideslip only above 5 m/s.\n",
            wd.what, wd.from_s, wd.to_s, wo.from_s, wo.to_s
        );
        let n = c.realisations.len();
        if n > 1 {
            let _ = writeln!(
                md,
                "Means over {n} realisations of the rough section (seeds {:?}), both designs on the same roads; the ranges are min to max over them. A change no larger than the wider of the two ranges is marked *within scatter*: it cannot be told from road noise.\n",
                c.seeds
            );
            md.push_str("| metric | default | optimised | change | default range | optimised range | |\n|---|---|---|---|---|---|---|\n");
        } else {
            md.push_str("One run per design (the course has no rough section to draw road realisations of, or `--realisations 1`): no scatter to judge a change by. On a smooth road the runs are deterministic and a change is the design's alone.\n\n");
            md.push_str("| metric | default | optimised | change |\n|---|---|---|---|\n");
        }
        for row in scatter_rows(c) {
            let (a, b) = (row.default_mean, row.optimised_mean);
            let change = if a.abs() > 1e-12 { format!("{:+.1} %", 100.0 * (b - a) / a.abs()) } else { "-".into() };
            let label = row.label.replace('|', "\\|");
            if n > 1 {
                let range = |r: [f64; 2]| format!("{:.4} to {:.4}", r[0], r[1]);
                let flag = if row.within_scatter { "within scatter" } else { "" };
                let _ = writeln!(
                    md,
                    "| {label} | {a:.4} | {b:.4} | {change} | {} | {} | {flag} |",
                    range(row.default_range),
                    range(row.optimised_range)
                );
            } else {
                let _ = writeln!(md, "| {label} | {a:.4} | {b:.4} | {change} |");
            }
        }
        let time = |t: &Telemetry| -> Vec<f64> { t.states.iter().map(|s| s.t_s).collect() };
        let (t0, t1) = (time(&c.default.run.telemetry), time(&c.optimised.run.telemetry));
        for (file, title, label, f) in [
            ("roll", "Roll angle", "roll angle (deg)", 0usize),
            ("roll_rate", "Roll rate", "roll rate (deg/s)", 1),
            ("yaw_rate", "Yaw rate", "yaw rate (deg/s)", 2),
        ] {
            let pick = |t: &Telemetry| -> Vec<f64> {
                t.states
                    .iter()
                    .map(|s| match f {
                        0 => s.roll_pitch_yaw_rad[0].to_degrees(),
                        1 => s.angular_velocity_body_rad_s[0].to_degrees(),
                        _ => s.angular_velocity_body_rad_s[2].to_degrees(),
                    })
                    .collect()
            };
            let (y0, y1) = (pick(&c.default.run.telemetry), pick(&c.optimised.run.telemetry));
            let name = format!("{stem}_{file}.svg");
            // The default design's window (the optimised one's differs by a step or two).
            let w = &c.default.metrics.window;
            line_plot_marked(
                &dir.join(&name),
                &format!("{title}: {}", c.name()),
                "time (s)",
                label,
                Axes::Linear,
                &[Series { label: "default", x: &t0, y: &y0 }, Series { label: "optimised", x: &t1, y: &y1 }],
                Some((w.from_s, w.to_s)),
            )?;
            let _ = writeln!(md, "\n![{title}]({name})");
        }
        for (kind, d, o) in [
            ("body", &c.default.metrics.body_accel_psd, &c.optimised.metrics.body_accel_psd),
            ("wheel", &c.default.metrics.wheel_accel_psd, &c.optimised.metrics.wheel_accel_psd),
        ] {
            for (k, corner) in CORNERS.iter().enumerate() {
                let name = format!("{stem}_psd_{kind}_{}.svg", corner.to_lowercase());
                let ((dx, dy), (ox, oy)) =
                    (psd_band(&d[k].frequency, &d[k].density), psd_band(&o[k].frequency, &o[k].density));
                line_plot(
                    &dir.join(&name),
                    &format!("{corner} {kind} vertical acceleration PSD: {}", c.name()),
                    "frequency (Hz)",
                    "PSD ((m/s^2)^2/Hz)",
                    Axes::LogLog,
                    &[Series { label: "default", x: dx, y: dy }, Series { label: "optimised", x: ox, y: oy }],
                )?;
                let _ = writeln!(md, "\n![{corner} {kind} PSD]({name})");
            }
        }
    }
    write_text(&dir.join("report.md"), &md)
}

/// The verification's part of a study's `summary.json`, keyed by manoeuvre file: the default
/// and optimised headline metrics, the road seeds, the per-realisation rows and, for a speed
/// search, its results per speed.
pub fn comparisons_json(comparisons: &[Comparison]) -> serde_json::Value {
    let mut v = serde_json::Map::new();
    for c in comparisons {
        let mut entry = serde_json::json!({
            "default": c.default.metrics.headline(),
            "optimised": c.optimised.metrics.headline(),
            "seeds": c.seeds,
            "realisations": scatter_rows(c),
        });
        if let Some(sc) = &c.search {
            entry["speed_search"] = serde_json::json!({
                "default": sc.default.result_text(),
                "optimised": sc.optimised.result_text(),
                "shown": sc.shown,
                "speeds": search_rows(sc),
            });
        }
        v.insert(c.manoeuvre.label(), entry);
    }
    serde_json::Value::Object(v)
}

/// Writes `report.md`, its figures and `recording.rrd` of `comparisons` into `out`.
pub fn write_all(
    out: &Path,
    (vehicle_path, vehicle): (&Path, &Vehicle),
    (curves_path, curves): (&Path, &CurvesFile),
    comparisons: &[Comparison],
) -> Result<()> {
    let load_case = vehicle.load_case.as_ref().map(|l| l.name.as_str());
    write_report_with_load_case(out, vehicle_path, load_case, curves_path, comparisons)?;
    write_recording(out, vehicle, curves, comparisons)
}

/// The terminal lines of the headline comparison of each manoeuvre (`verify`, the end of `study`).
pub fn terminal_lines(comparisons: &[Comparison]) -> Vec<String> {
    let mut out = Vec::new();
    for c in comparisons {
        let n = c.realisations.len();
        let over = if n > 1 { format!(" (means over {n} road realisations)") } else { String::new() };
        out.push(format!("{}{over}:", c.name()));
        if let Some(sc) = &c.search {
            out.push(format!("  {} -> {}", sc.default.result_text(), sc.optimised.result_text()));
            let mm = |r: &Option<SearchRowRun>| {
                r.as_ref().map_or_else(|| "not run".to_string(), |r| format!("{:.1} mm", r.max_two_wheel_lift_mm))
            };
            let deg = |r: &Option<SearchRowRun>| {
                r.as_ref().map_or_else(|| "not run".to_string(), |r| format!("{:.1} deg", r.max_abs_roll_deg))
            };
            for row in search_rows(sc) {
                out.push(format!(
                    "  {:<9} lift {:>9} -> {:>9}, max |roll| {:>8} -> {:>8}",
                    row.speed,
                    mm(&row.default),
                    mm(&row.optimised),
                    deg(&row.default),
                    deg(&row.optimised)
                ));
            }
            out.push(format!("  at {} (the highest speed both ran):", sc.shown.label()));
        }
        let rows = scatter_rows(c);
        for (label, unit, key) in [
            ("max |roll|", "deg", "max |roll| (deg)"),
            ("max |roll rate|", "deg/s", "max |roll rate| (deg/s)"),
            ("peak yaw rate", "deg/s", "peak yaw rate (deg/s)"),
            ("seat a_w (Wk)", "m/s^2", "Wk-weighted body acceleration RMS seat (m/s^2)"),
            ("cone hits", "", "cone hits"),
        ] {
            let Some(r) = rows.iter().find(|r| r.label == key) else { continue };
            let flag = if r.within_scatter { "  within scatter" } else { "" };
            out.push(format!("  {label:<17} {:8.3} -> {:8.3} {unit}{flag}", r.default_mean, r.optimised_mean));
        }
    }
    out
}
