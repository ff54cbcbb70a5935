//! The verification report (seed section 5.3): `report.md` comparing default and optimised
//! curves per load case and manoeuvre, its figures (seed Figs 26-30), `summary.json`, the
//! two-tree `recording.rrd` and the terminal lines.

mod change;
mod search;
mod series;
mod terminal;

pub use change::{ChangeRow, PRACTICAL_THRESHOLDS, PracticalThreshold, Quantity, Threshold, change_rows, threshold};
pub use search::{SPIN_OUT_SIDESLIP_DEG, SearchRow, SearchRowRun, search_rows};
pub use series::{SeriesRow, SeriesRowRun, series_rows, series_verdict};
pub use terminal::terminal_lines;

use crate::foundation::curves::CurvesFile;
use crate::foundation::error::Result;
use crate::foundation::io::write_text;
use crate::foundation::vehicle::Vehicle;
use crate::report::plot::{Axes, Series, line_plot, line_plot_marked, psd_band};
use crate::report::recording::{Overlay, Recording, SCENE_EVERY, run_blueprint_with_esc};
use crate::verification::manoeuvre::{SearchGoal, Telemetry};
use crate::verification::procedure::compare::{Comparison, LoadCaseComparison, SearchComparison};
use crate::verification::sim::CORNERS;
use search::search_section;
use series::series_section;
use std::fmt::Write as _;
use std::path::Path;

/// The sub-directory of a load case's figures and the prefix of its recording entities: the
/// case's name in lower case, runs of other characters as one `-` (`kerb + driver` ->
/// `kerb-driver`); empty for the vehicle as built (figures at the top, as before load cases).
pub fn case_slug(case: &LoadCaseComparison) -> String {
    let Some(name) = &case.load_case else { return String::new() };
    let mut slug = String::new();
    for ch in name.chars() {
        if ch.is_ascii_alphanumeric() {
            slug.push(ch.to_ascii_lowercase());
        } else if !slug.is_empty() && !slug.ends_with('-') {
            slug.push('-');
        }
    }
    slug.trim_end_matches('-').to_string()
}

/// `slug/name`, or `name` without a slug.
fn under(slug: &str, name: &str) -> String {
    if slug.is_empty() { name.to_string() } else { format!("{slug}/{name}") }
}

/// Writes `recording.rrd` with every comparison: entity trees `default/<manoeuvre>/...` and
/// `optimised/<manoeuvre>/...`, so the two overlay in the viewer; its default blueprint has a tab
/// per manoeuvre overlaying both runs.
pub fn write_recording(dir: &Path, vehicle: &Vehicle, curves: &CurvesFile, comparisons: &[Comparison]) -> Result<()> {
    record(dir, curves, &[("", vehicle, comparisons)])
}

/// [`write_recording`] of every load case: entity trees `default/<case>/<manoeuvre>/...` and
/// `optimised/<case>/<manoeuvre>/...` (`<case>` as [`case_slug`]; none for the vehicle as
/// built), a tab per case and manoeuvre.
pub fn write_case_recording(dir: &Path, curves: &CurvesFile, cases: &[LoadCaseComparison]) -> Result<()> {
    let slugs: Vec<String> = cases.iter().map(case_slug).collect();
    let all: Vec<(&str, &Vehicle, &[Comparison])> =
        cases.iter().zip(&slugs).map(|(c, s)| (s.as_str(), &c.vehicle, c.comparisons.as_slice())).collect();
    record(dir, curves, &all)
}

fn record(dir: &Path, curves: &CurvesFile, cases: &[(&str, &Vehicle, &[Comparison])]) -> Result<()> {
    let mut tabs: Vec<Overlay> = Vec::new();
    for (slug, _, comparisons) in cases {
        for c in comparisons.iter() {
            let stem = under(slug, &c.manoeuvre.stem());
            tabs.push(Overlay { prefixes: vec![format!("default/{stem}"), format!("optimised/{stem}")], name: stem });
        }
    }
    let esc = cases.iter().any(|(_, v, _)| v.esc_enabled());
    let rec = Recording::create_with_blueprint(
        &dir.join("recording.rrd"),
        "ridelab verify",
        run_blueprint_with_esc(&tabs, esc),
    )?;
    let mut tab = tabs.iter();
    for (_, vehicle, comparisons) in cases {
        let optimised = curves.apply(vehicle);
        for c in comparisons.iter() {
            let t = tab.next().expect("a tab per comparison");
            rec.log_run(&t.prefixes[0], vehicle, &c.default, SCENE_EVERY)?;
            rec.log_run(&t.prefixes[1], &optimised, &c.optimised, SCENE_EVERY)?;
        }
    }
    rec.finish()
}

/// The rollover case of a verification: the NHTSA fishhook's tip-up series in the heaviest load
/// case verified (the van at its gross vehicle mass), default against optimised.
#[derive(Debug, Clone, serde::Serialize)]
pub struct RolloverCase {
    /// The load case's name (`as built` without load cases).
    pub load_case: String,
    /// The vehicle's mass in it (kg).
    pub mass_kg: f64,
    /// The vehicle's ESC was on.
    pub esc_on: bool,
    /// The manoeuvre file.
    pub manoeuvre: String,
    /// With the default curves.
    pub default: TipUp,
    /// With the optimised curves.
    pub optimised: TipUp,
    /// The speeds both designs ran without either spinning out: the only runs that rank the
    /// designs; the largest lift and |roll| of each design over them.
    pub ranked: Option<RankedSpeeds>,
}

/// One design's result in the tip-up series.
#[derive(Debug, Clone, serde::Serialize)]
pub struct TipUp {
    /// `lowest tip-up speed 40.0 mph (64.4 km/h)` or `no tip-up up to 50.0 mph`.
    pub result: String,
    /// The lowest tip-up speed (km/h); `None`: no tip-up in the series.
    pub tip_up_kmh: Option<f64>,
    /// Largest two-wheel lift (mm) of the run at the tip-up speed, or of the whole series
    /// without a tip-up.
    pub lift_mm: f64,
    /// The run at the tip-up speed rolled over.
    pub rollover: bool,
    /// Largest |sideslip| of the series (deg).
    pub max_abs_sideslip_deg: f64,
    /// The speeds whose run spun out (sideslip beyond [`SPIN_OUT_SIDESLIP_DEG`]).
    pub spin_outs: Vec<String>,
}

/// The runs that rank the designs: the speeds both ran and neither spun out.
#[derive(Debug, Clone, serde::Serialize)]
pub struct RankedSpeeds {
    /// The speeds, lowest first.
    pub speeds: Vec<String>,
    /// Largest two-wheel lift over them (mm), default and optimised.
    pub lift_mm: [f64; 2],
    /// Largest |roll| over them (deg), default and optimised.
    pub max_abs_roll_deg: [f64; 2],
}

impl TipUp {
    fn of(s: &crate::verification::procedure::SpeedSearchResult) -> TipUp {
        let at = s.ended_at.and_then(|e| s.runs.iter().find(|r| r.speed.index == e.index));
        let lift_m = match at {
            Some(r) => r.max_two_wheel_lift_m,
            None => s.runs.iter().map(|r| r.max_two_wheel_lift_m).fold(0.0, f64::max),
        };
        TipUp {
            result: s.result_text(),
            tip_up_kmh: at.map(|r| r.speed.entry_kmh),
            lift_mm: 1000.0 * lift_m,
            rollover: at.is_some_and(|r| r.rollover),
            max_abs_sideslip_deg: s.runs.iter().map(|r| r.max_abs_sideslip_deg).fold(0.0, f64::max),
            spin_outs: s.runs.iter().filter(|r| r.spun_out()).map(|r| r.speed.label()).collect(),
        }
    }

    fn text(&self) -> String {
        let mut t = match self.tip_up_kmh {
            Some(_) if self.rollover => format!("{}, two-wheel lift {:.0} mm, rolls over", self.result, self.lift_mm),
            Some(_) => format!("{}, two-wheel lift {:.0} mm", self.result, self.lift_mm),
            None => format!("{} (largest two-wheel lift {:.0} mm)", self.result, self.lift_mm),
        };
        let _ = write!(t, ", largest |sideslip| {:.1} deg", self.max_abs_sideslip_deg);
        if !self.spin_outs.is_empty() {
            let _ = write!(t, ", SPINS OUT at {}", self.spin_outs.join(", "));
        }
        t
    }
}

/// The speeds of `sc` both designs ran without spinning out, with each design's largest lift
/// and |roll| over them; `None` when there is none.
fn ranked_speeds(sc: &SearchComparison) -> Option<RankedSpeeds> {
    let rows: Vec<SearchRow> = search_rows(sc)
        .into_iter()
        .filter(|r| matches!((&r.default, &r.optimised), (Some(d), Some(o)) if !d.spun_out && !o.spun_out))
        .collect();
    if rows.is_empty() {
        return None;
    }
    let max = |f: fn(&SearchRowRun) -> f64, optimised: bool| {
        rows.iter()
            .filter_map(|r| if optimised { r.optimised.as_ref() } else { r.default.as_ref() })
            .map(f)
            .fold(0.0, f64::max)
    };
    Some(RankedSpeeds {
        speeds: rows.iter().map(|r| r.speed.clone()).collect(),
        lift_mm: [max(|r| r.max_two_wheel_lift_mm, false), max(|r| r.max_two_wheel_lift_mm, true)],
        max_abs_roll_deg: [max(|r| r.max_abs_roll_deg, false), max(|r| r.max_abs_roll_deg, true)],
    })
}

/// The rollover case of `cases`: the tip-up search (NHTSA fishhook) in the heaviest load case
/// that ran one; `None` when no case did.
pub fn rollover_case(cases: &[LoadCaseComparison]) -> Option<RolloverCase> {
    let mut best: Option<(&LoadCaseComparison, &Comparison, &SearchComparison)> = None;
    for case in cases {
        for c in &case.comparisons {
            let Some(sc) = &c.search else { continue };
            if sc.default.goal != SearchGoal::LowestTipUp {
                continue;
            }
            if best.is_none_or(|(b, _, _)| case.mass_kg() > b.mass_kg()) {
                best = Some((case, c, sc));
            }
        }
    }
    let (case, c, sc) = best?;
    Some(RolloverCase {
        load_case: case.name().to_string(),
        mass_kg: case.mass_kg(),
        esc_on: case.vehicle.esc_enabled(),
        manoeuvre: c.manoeuvre.label(),
        default: TipUp::of(&sc.default),
        optimised: TipUp::of(&sc.optimised),
        ranked: ranked_speeds(sc),
    })
}

/// The verification's headline: the rollover case in one paragraph, or that none was run.
pub fn headline(cases: &[LoadCaseComparison]) -> String {
    let Some(r) = rollover_case(cases) else {
        return "Rollover: no tip-up series (NHTSA fishhook) among the manoeuvres verified.".to_string();
    };
    let mut s = format!(
        "Rollover, NHTSA fishhook at {} ({:.0} kg, ESC {}): default {}; optimised {}.",
        r.load_case,
        r.mass_kg,
        if r.esc_on { "on" } else { "off" },
        r.default.text(),
        r.optimised.text()
    );
    if !(r.default.spin_outs.is_empty() && r.optimised.spin_outs.is_empty()) {
        let _ = write!(
            s,
            " A run beyond {SPIN_OUT_SIDESLIP_DEG:.0} deg of sideslip is a spin-out: it measures a slide, not the design's roll, and ranks no design."
        );
        match &r.ranked {
            Some(k) => {
                let _ = write!(
                    s,
                    " Over the speeds neither design spun out ({} to {}): largest two-wheel lift {:.0} -> {:.0} mm, largest |roll| {:.1} -> {:.1} deg.",
                    k.speeds[0],
                    k.speeds[k.speeds.len() - 1],
                    k.lift_mm[0],
                    k.lift_mm[1],
                    k.max_abs_roll_deg[0],
                    k.max_abs_roll_deg[1]
                );
            }
            None => {
                s.push_str(" No speed was run by both designs without a spin-out: the fishhook ranks nothing here.")
            }
        }
    }
    s
}

/// One line per load case and open-loop test with ESC on and off: the FMVSS 126 verdicts and the
/// fishhook's results, default against optimised (`FMVSS 126 at kerb + driver: ESC on default
/// pass, optimised pass; ESC off default FAIL from left 3.5 x (rollover), optimised ...`).
pub fn esc_lines(cases: &[LoadCaseComparison]) -> Vec<String> {
    let mut out = Vec::new();
    for case in cases {
        let find = |cs: &[Comparison], series: bool| {
            cs.iter().find(|c| if series { c.series.is_some() } else { c.search.is_some() }).cloned()
        };
        let on = if case.vehicle.esc_enabled() { "ESC on" } else { "ESC off" };
        if let Some(c) = find(&case.comparisons, true) {
            let sc = c.series.as_ref().expect("a series");
            let mut line = format!(
                "FMVSS 126 at {}: {on} default {}, optimised {}",
                case.name(),
                series_verdict(&sc.default),
                series_verdict(&sc.optimised)
            );
            if let Some(off) = find(&case.esc_off, true).and_then(|c| c.series) {
                let _ = write!(
                    line,
                    "; ESC off default {}, optimised {}",
                    series_verdict(&off.default),
                    series_verdict(&off.optimised)
                );
            }
            out.push(format!("{line}."));
        }
        if let Some(off) = find(&case.esc_off, false).and_then(|c| c.search) {
            let (d, o) = (TipUp::of(&off.default), TipUp::of(&off.optimised));
            out.push(format!("Fishhook at {}, ESC off: default {}; optimised {}.", case.name(), d.text(), o.text()));
        }
    }
    out
}

/// The report's paragraph on reading a table of paired changes.
const HOW_TO_READ: &str = "Each metric's *change* is the paired change, optimised minus default on each road realisation (both designs on the same roads), as its mean ± the half-width of its Student-t 95 % interval. It is *negligible* when the whole interval lies within the metric's practical threshold (column *threshold*; docs/commands.md gives each with its reason), else *significant* when the interval excludes zero and *not significant* when it holds zero. A speed search (the fishhook) runs one road per speed and an amplitude series (FMVSS 126) one run per amplitude: their rows have no interval, and their tables say what the series found. With ESC on (as the van has it) the fishhook and FMVSS 126 are run again with ESC off: what the suspension does without the ESC's help.";

/// One manoeuvre's section of the report, headed at `level` (`##` or `###`) with `suffix`
/// after its name, its figures under `slug` in `dir`; `esc`: the vehicle's ESC was on.
fn manoeuvre_section(
    dir: &Path,
    (slug, suffix, esc): (&str, &str, bool),
    c: &Comparison,
    level: &str,
    md: &mut String,
) -> Result<()> {
    let stem = c.manoeuvre.stem();
    let _ = write!(md, "\n{level} {}{suffix} (`{}`)\n\n", c.name(), c.manoeuvre.label());
    if let Some(sc) = &c.series {
        md.push_str(&series_section(sc));
    }
    if let Some(sc) = &c.search {
        md.push_str(&search_section(sc));
        let (bd, bo) =
            (c.default.metrics.whole_run.max_abs_sideslip_deg, c.optimised.metrics.whole_run.max_abs_sideslip_deg);
        if c.default.metrics.spun_out() || c.optimised.metrics.spun_out() {
            let _ = writeln!(
                md,
                "At {} the van spins out (max |sideslip| {bd:.1} deg with the default curves, {bo:.1} deg with the optimised; above {SPIN_OUT_SIDESLIP_DEG:.0} deg counts as a spin-out here; ESC {}): a wheel lift there comes from the van sliding sideways, not from an on-road roll, and does not rank the designs.\n",
                sc.shown.label(),
                if esc { "on" } else { "off" }
            );
        }
    }
    let (wd, wo) = (&c.default.metrics.window, &c.optimised.metrics.window);
    let _ = writeln!(
        md,
        "Over the {}: t = {:.2} to {:.2} s (default), {:.2} to {:.2} s (optimised); cone hits and two-wheel lift over the whole run, whose extremes (approach and stop included) are the rows `whole run`. Sideslip only above 5 m/s. The dynamic load coefficient is the tyre load's standard deviation over the test section divided by the static wheel load.\n",
        wd.what, wd.from_s, wd.to_s, wo.from_s, wo.to_s
    );
    let n = c.realisations.len();
    if let Some(sc) = &c.search {
        let _ = writeln!(
            md,
            "The table is of one run per design at {}: a speed search has no road realisations, so no change here has an interval or a verdict.\n",
            sc.shown.label()
        );
    } else if let Some(sc) = &c.series {
        let _ = writeln!(
            md,
            "The table is of one run per design at {}: an amplitude series has no road realisations, so no change here has an interval or a verdict.\n",
            sc.shown.label()
        );
    } else if n > 1 {
        let _ = writeln!(
            md,
            "Means over {n} realisations of the rough section (seeds {:?}), both designs on the same roads; the change is paired, with its 95 % interval (Student t, {} degrees of freedom).\n",
            c.seeds,
            n - 1
        );
    } else {
        md.push_str("One run per design (the course has no rough section to draw road realisations of, or `--realisations 1`): no interval to judge a change by. On a smooth road the runs are deterministic and a change is the design's alone.\n\n");
    }
    md.push_str(
        "| metric | default | optimised | change | change (%) | threshold | verdict |\n|---|---|---|---|---|---|---|\n",
    );
    for row in change_rows(c) {
        let (a, b) = (row.default_mean, row.optimised_mean);
        let pct = if a.abs() > 1e-12 { format!("{:+.1} %", 100.0 * (b - a) / a.abs()) } else { "-".into() };
        let change = if row.change.half_width.is_finite() {
            format!("{:+.4} ± {:.4}", row.change.mean, row.change.half_width)
        } else {
            format!("{:+.4}", row.change.mean)
        };
        let label = row.label.replace('|', "\\|");
        let _ = writeln!(
            md,
            "| {label} | {a:.4} | {b:.4} | {change} | {pct} | {:.4} | {} |",
            row.threshold, row.verdict_text
        );
    }
    let time = |t: &Telemetry| -> Vec<f64> { t.states.iter().map(|s| s.t_s).collect() };
    let (t0, t1) = (time(&c.default.run.telemetry), time(&c.optimised.run.telemetry));
    let fig_dir = dir.join(slug);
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
            &fig_dir.join(&name),
            &format!("{title}: {}", c.name()),
            "time (s)",
            label,
            Axes::Linear,
            &[Series { label: "default", x: &t0, y: &y0 }, Series { label: "optimised", x: &t1, y: &y1 }],
            Some((w.from_s, w.to_s)),
        )?;
        let _ = writeln!(md, "\n![{title}]({})", under(slug, &name));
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
                &fig_dir.join(&name),
                &format!("{corner} {kind} vertical acceleration PSD: {}", c.name()),
                "frequency (Hz)",
                "PSD ((m/s^2)^2/Hz)",
                Axes::LogLog,
                &[Series { label: "default", x: dx, y: dy }, Series { label: "optimised", x: ox, y: oy }],
            )?;
            let _ = writeln!(md, "\n![{corner} {kind} PSD]({})", under(slug, &name));
        }
    }
    Ok(())
}

/// Writes `report.md` and the comparison figures (seed Figs 26-30) into `dir`: the rollover
/// headline, then a section per load case (its figures in the sub-directory [`case_slug`]),
/// a sub-section per manoeuvre.
pub fn write_report(dir: &Path, vehicle: &Path, curves: &Path, cases: &[LoadCaseComparison]) -> Result<()> {
    let mut md = format!(
        "# Verification: default against optimised curves\n\nVehicle `{}`, curves `{}`, ridelab {}.\n\n**{}**\n\n",
        vehicle.display(),
        curves.display(),
        env!("CARGO_PKG_VERSION"),
        headline(cases)
    );
    for line in esc_lines(cases) {
        let _ = writeln!(md, "- {line}");
    }
    let _ = writeln!(md, "\n{HOW_TO_READ}");
    for case in cases {
        match &case.load_case {
            Some(name) => {
                let _ = write!(md, "\n## Load case: {name} ({:.1} kg)\n", case.mass_kg());
            }
            None => {
                let _ = write!(md, "\n## The vehicle as built ({:.1} kg, no load case)\n", case.mass_kg());
            }
        }
        let slug = case_slug(case);
        let esc = case.vehicle.esc_enabled();
        for c in &case.comparisons {
            manoeuvre_section(dir, (&slug, if esc { ", ESC on" } else { "" }, esc), c, "###", &mut md)?;
        }
        let off = under(&slug, "esc-off");
        for c in &case.esc_off {
            manoeuvre_section(dir, (&off, ", ESC off", false), c, "###", &mut md)?;
        }
    }
    write_text(&dir.join("report.md"), &md)
}

/// One manoeuvre compared, as JSON: both designs' headline metrics, the seeds, the paired
/// changes and a speed search's series.
pub fn comparison_json(c: &Comparison) -> serde_json::Value {
    let mut entry = serde_json::json!({
        "default": c.default.metrics.headline(),
        "optimised": c.optimised.metrics.headline(),
        "seeds": c.seeds,
        "changes": change_rows(c),
    });
    if let Some(sc) = &c.search {
        entry["speed_search"] = serde_json::json!({
            "default": sc.default.result_text(),
            "optimised": sc.optimised.result_text(),
            "shown": sc.shown,
            "speeds": search_rows(sc),
        });
    }
    if let Some(sc) = &c.series {
        entry["amplitude_series"] = serde_json::json!({
            "default": series_verdict(&sc.default),
            "optimised": series_verdict(&sc.optimised),
            "delta_0_3g_deg": [sc.default.delta_0_3g_deg, sc.optimised.delta_0_3g_deg],
            "shown": sc.shown,
            "amplitudes": series_rows(sc),
        });
    }
    entry
}

/// The verification as JSON (`verify`'s `summary.json`, the study's `summary.json` under
/// `verification`): the headline, the rollover case, the practical thresholds and per load case
/// every manoeuvre by file.
pub fn verification_json(cases: &[LoadCaseComparison]) -> serde_json::Value {
    let per_case: Vec<serde_json::Value> = cases
        .iter()
        .map(|case| {
            let by_file = |cs: &[Comparison]| {
                let mut m = serde_json::Map::new();
                for c in cs {
                    m.insert(c.manoeuvre.label(), comparison_json(c));
                }
                serde_json::Value::Object(m)
            };
            serde_json::json!({
                "load_case": case.load_case,
                "mass_kg": case.mass_kg(),
                "esc_on": case.vehicle.esc_enabled(),
                "manoeuvres": by_file(&case.comparisons),
                "esc_off": by_file(&case.esc_off),
            })
        })
        .collect();
    serde_json::json!({
        "headline": headline(cases),
        "esc": esc_lines(cases),
        "rollover": rollover_case(cases),
        "practical_thresholds": PRACTICAL_THRESHOLDS,
        "load_cases": per_case,
    })
}

/// Writes `report.md`, its figures, `summary.json` and `recording.rrd` of `cases` into `out`.
pub fn write_all(
    out: &Path,
    vehicle_path: &Path,
    (curves_path, curves): (&Path, &CurvesFile),
    cases: &[LoadCaseComparison],
) -> Result<()> {
    write_report(out, vehicle_path, curves_path, cases)?;
    let mut summary = verification_json(cases);
    summary["vehicle"] = serde_json::json!(vehicle_path.display().to_string());
    summary["curves"] = serde_json::json!(curves_path.display().to_string());
    write_text(&out.join("summary.json"), &serde_json::to_string_pretty(&summary).expect("JSON"))?;
    write_case_recording(out, curves, cases)
}
