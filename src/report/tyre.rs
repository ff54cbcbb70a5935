//! Outputs of the tyre test rig ([`crate::verification::tyre::rig`], `ridelab tyre`): the sweeps
//! as CSV (`longitudinal.csv`, `lateral.csv`, `combined_lateral.csv`,
//! `combined_longitudinal.csv`), the measurements per load as `summary.json`, one SVG figure per
//! sweep (the combined sweeps one per load), and the terminal table.

use crate::foundation::error::Result;
use crate::foundation::io::{StagedDir, csv_string, write_text};
use crate::report::plot::{Axes, Series, line_plot, tick_label};
use crate::verification::tyre::FZ_LIMIT_RATIO;
use crate::verification::tyre::MagicFormula;
use crate::verification::tyre::rig::{
    ALPHA_MAX_DEG, COMBINED_ALPHAS_DEG, COMBINED_KAPPAS, KAPPA_MAX, LoadSummary, Peak, SWEEP_POINTS, Sweeps,
};
use std::path::Path;

/// The CSV files, in the order they are written.
pub const CSV_FILES: [&str; 4] =
    ["longitudinal.csv", "lateral.csv", "combined_lateral.csv", "combined_longitudinal.csv"];

/// A load as it appears in column and file names: `2000`, `1850.5` (N); shortest round-trip form,
/// with an exponent below 1e-3 N or from 1e9 N (`5e-324`), so that a name stays short.
fn load_name(fz_n: f64) -> String {
    if fz_n != 0.0 && (fz_n.abs() < 1e-3 || fz_n.abs() >= 1e9) { format!("{fz_n:e}") } else { format!("{fz_n}") }
}

/// `longitudinal.csv`'s header: `kappa`, then `fx_n_fz_<F_z>` per load (F_x in N at F_z in N).
pub fn longitudinal_header(s: &Sweeps) -> Vec<String> {
    let mut h = vec!["kappa".to_string()];
    h.extend(s.loads.iter().map(|l| format!("fx_n_fz_{}", load_name(l.summary.fz_n))));
    h
}

/// `lateral.csv`'s header: `alpha_deg`, then `fy_n_fz_<F_z>` per load.
pub fn lateral_header(s: &Sweeps) -> Vec<String> {
    let mut h = vec!["alpha_deg".to_string()];
    h.extend(s.loads.iter().map(|l| format!("fy_n_fz_{}", load_name(l.summary.fz_n))));
    h
}

/// `combined_lateral.csv`'s header: `alpha_deg`, then `fy_n_fz_<F_z>_kappa_<κ>` per load and
/// slip ratio of [`COMBINED_KAPPAS`].
pub fn combined_lateral_header(s: &Sweeps) -> Vec<String> {
    let mut h = vec!["alpha_deg".to_string()];
    for l in &s.loads {
        h.extend(COMBINED_KAPPAS.iter().map(|k| format!("fy_n_fz_{}_kappa_{k}", load_name(l.summary.fz_n))));
    }
    h
}

/// `combined_longitudinal.csv`'s header: `kappa`, then `fx_n_fz_<F_z>_alpha_deg_<α>` per load and
/// slip angle of [`COMBINED_ALPHAS_DEG`].
pub fn combined_longitudinal_header(s: &Sweeps) -> Vec<String> {
    let mut h = vec!["kappa".to_string()];
    for l in &s.loads {
        h.extend(COMBINED_ALPHAS_DEG.iter().map(|a| format!("fx_n_fz_{}_alpha_deg_{a}", load_name(l.summary.fz_n))));
    }
    h
}

/// A CSV of `x` and `columns` under `header`.
fn csv(header: &[String], x: &[f64], columns: Vec<&Vec<f64>>) -> String {
    let names: Vec<&str> = header.iter().map(String::as_str).collect();
    let mut cols: Vec<&[f64]> = vec![x];
    cols.extend(columns.into_iter().map(Vec::as_slice));
    csv_string(&names, &cols)
}

/// A peak as JSON; `alpha` says the slip is a slip angle (given in rad and deg).
fn peak_json(p: &Peak, alpha: bool) -> serde_json::Value {
    let mut v = serde_json::json!({ "mu": p.mu, "force_n": p.force_n, "at_sweep_end": p.at_sweep_end });
    if alpha {
        v["alpha_rad"] = serde_json::json!(p.slip);
        v["alpha_deg"] = serde_json::json!(p.slip.to_degrees());
    } else {
        v["kappa"] = serde_json::json!(p.slip);
    }
    v
}

/// One load's measurements as JSON.
fn load_json(l: &LoadSummary) -> serde_json::Value {
    serde_json::json!({
        "fz_n": l.fz_n,
        "peak_mu_x": {
            "driving": peak_json(&l.peak_x_driving, false),
            "braking": peak_json(&l.peak_x_braking, false),
        },
        "peak_mu_y": {
            "positive_alpha": peak_json(&l.peak_y_positive_alpha, true),
            "negative_alpha": peak_json(&l.peak_y_negative_alpha, true),
        },
        "cornering_stiffness_n_per_rad": l.cornering_stiffness_n_per_rad,
        "cornering_stiffness_n_per_deg": l.cornering_stiffness_n_per_rad.to_radians(),
        "slip_stiffness_n": l.slip_stiffness_n,
        "fy_at_zero_slip_n": l.fy_at_zero_slip_n,
        "fx_at_zero_slip_n": l.fx_at_zero_slip_n,
        "checks": serde_json::to_value(l.checks).expect("checks serialise"),
    })
}

/// `summary.json`: the inputs, the tyre's nominal load and load limit, the sweeps' ranges and
/// every load's measurements (SI; slip angles also in deg, stiffness also in N/deg).
pub fn summary_json(tir: &Path, tyre: &MagicFormula, s: &Sweeps) -> serde_json::Value {
    serde_json::json!({
        "inputs": {
            "tir": tir,
            "fz_n": s.loads.iter().map(|l| l.summary.fz_n).collect::<Vec<_>>(),
            "camber_rad": s.camber_rad,
            "camber_deg": s.camber_rad.to_degrees(),
        },
        "versions": { "ridelab": env!("CARGO_PKG_VERSION") },
        "tyre": {
            "fnomin_n": tyre.fz0_n,
            "lfzo": tyre.lfzo,
            "load_limit_n": FZ_LIMIT_RATIO * tyre.fz0_n * tyre.lfzo,
        },
        "sweeps": {
            "points": SWEEP_POINTS,
            "kappa": [-KAPPA_MAX, KAPPA_MAX],
            "alpha_deg": [-ALPHA_MAX_DEG, ALPHA_MAX_DEG],
            "combined_lateral_kappa": COMBINED_KAPPAS,
            "combined_longitudinal_alpha_deg": COMBINED_ALPHAS_DEG,
        },
        "loads": s.loads.iter().map(|l| load_json(&l.summary)).collect::<Vec<_>>(),
    })
}

/// The file names of the figures of `s`, in the order they are written.
pub fn figure_files(s: &Sweeps) -> Vec<String> {
    let mut f = vec!["longitudinal.svg".to_string(), "lateral.svg".to_string()];
    for l in &s.loads {
        f.push(format!("combined_lateral_fz_{}.svg", load_name(l.summary.fz_n)));
    }
    for l in &s.loads {
        f.push(format!("combined_longitudinal_fz_{}.svg", load_name(l.summary.fz_n)));
    }
    f
}

/// Writes every output of `s` (the rig run of `tyre`, read from `tir`) into `dir`.
pub fn write_into(dir: &Path, tir: &Path, tyre: &MagicFormula, s: &Sweeps) -> Result<()> {
    let name = tir.file_name().map_or_else(|| tir.display().to_string(), |n| n.to_string_lossy().to_string());
    let camber = tick_label(s.camber_rad.to_degrees());
    let fx: Vec<&Vec<f64>> = s.loads.iter().map(|l| &l.fx_n).collect();
    let fy: Vec<&Vec<f64>> = s.loads.iter().map(|l| &l.fy_n).collect();
    let cfy: Vec<&Vec<f64>> = s.loads.iter().flat_map(|l| &l.combined_fy_n).collect();
    let cfx: Vec<&Vec<f64>> = s.loads.iter().flat_map(|l| &l.combined_fx_n).collect();
    write_text(&dir.join(CSV_FILES[0]), &csv(&longitudinal_header(s), &s.kappa, fx))?;
    write_text(&dir.join(CSV_FILES[1]), &csv(&lateral_header(s), &s.alpha_deg, fy))?;
    write_text(&dir.join(CSV_FILES[2]), &csv(&combined_lateral_header(s), &s.alpha_deg, cfy))?;
    write_text(&dir.join(CSV_FILES[3]), &csv(&combined_longitudinal_header(s), &s.kappa, cfx))?;
    let json = serde_json::to_string_pretty(&summary_json(tir, tyre, s)).expect("JSON");
    write_text(&dir.join("summary.json"), &json)?;

    let files = figure_files(s);
    let labels: Vec<String> = s.loads.iter().map(|l| format!("F_z = {} N", load_name(l.summary.fz_n))).collect();
    // The figures give κ in per cent (the CSVs in unit slip): on a ±1.1 axis plotters puts a
    // tick at -2.2e-16 instead of 0.
    let kappa_label = "slip ratio kappa (%)";
    let kappa_pct: Vec<f64> = s.kappa.iter().map(|k| 100.0 * k).collect();
    let alpha_label = "slip angle alpha (deg)";
    let pure_x: Vec<Series> =
        s.loads.iter().zip(&labels).map(|(l, label)| Series { label, x: &kappa_pct, y: &l.fx_n }).collect();
    let title = format!("{name}: pure longitudinal slip, camber {camber} deg");
    line_plot(&dir.join(&files[0]), &title, kappa_label, "F_x (N)", Axes::Linear, &pure_x)?;
    let pure_y: Vec<Series> =
        s.loads.iter().zip(&labels).map(|(l, label)| Series { label, x: &s.alpha_deg, y: &l.fy_n }).collect();
    let title = format!("{name}: pure lateral slip, camber {camber} deg");
    line_plot(&dir.join(&files[1]), &title, alpha_label, "F_y (N)", Axes::Linear, &pure_y)?;

    let n = s.loads.len();
    let kappa_labels: Vec<String> = COMBINED_KAPPAS.iter().map(|k| format!("kappa = {k}")).collect();
    let alpha_labels: Vec<String> = COMBINED_ALPHAS_DEG.iter().map(|a| format!("alpha = {a} deg")).collect();
    for (j, l) in s.loads.iter().enumerate() {
        let fz = load_name(l.summary.fz_n);
        let curves: Vec<Series> =
            l.combined_fy_n.iter().zip(&kappa_labels).map(|(y, label)| Series { label, x: &s.alpha_deg, y }).collect();
        let title = format!("{name}: F_y in combined slip, F_z = {fz} N, camber {camber} deg");
        line_plot(&dir.join(&files[2 + j]), &title, alpha_label, "F_y (N)", Axes::Linear, &curves)?;
        let curves: Vec<Series> =
            l.combined_fx_n.iter().zip(&alpha_labels).map(|(y, label)| Series { label, x: &kappa_pct, y }).collect();
        let title = format!("{name}: F_x in combined slip, F_z = {fz} N, camber {camber} deg");
        line_plot(&dir.join(&files[2 + n + j]), &title, kappa_label, "F_x (N)", Axes::Linear, &curves)?;
    }
    Ok(())
}

/// Writes every output of `s` into the directory `out`, staged: `out` holds all of them or, after
/// a failure, is as it was ([`StagedDir`]).
pub fn write(out: &Path, tir: &Path, tyre: &MagicFormula, s: &Sweeps) -> Result<()> {
    let staged = StagedDir::new(out)?;
    staged.fill(|dir| write_into(dir, tir, tyre, s))?;
    staged.commit()
}

/// What the terminal shows of the rig run `s` of `tyre` (read from `tir`), written to `out`: the
/// tyre's nominal load and load limit, then per load F_z, the larger peak μ_x and the κ where it
/// occurs, the larger peak μ_y and its α, C_α (N/deg), C_κ (N per unit slip) and F_y at zero slip
/// (ply-steer and conicity); a peak at the end of its sweep is marked, and a failed self-check
/// is named.
pub fn terminal_lines(tir: &Path, tyre: &MagicFormula, s: &Sweeps, out: &Path) -> Vec<String> {
    let mut lines = vec![format!(
        "{}: FNOMIN {} N (load limit {} N), camber {} deg; {SWEEP_POINTS}-point sweeps, kappa -{KAPPA_MAX}..{KAPPA_MAX}, alpha -{ALPHA_MAX_DEG}..{ALPHA_MAX_DEG} deg",
        tir.display(),
        tyre.fz0_n,
        FZ_LIMIT_RATIO * tyre.fz0_n * tyre.lfzo,
        tick_label(s.camber_rad.to_degrees())
    )];
    lines.push(format!(
        "{:>9}  {:>9} {:>9}  {:>9} {:>10}  {:>12}  {:>12}  {:>10}",
        "F_z (N)", "peak mu_x", "at kappa", "peak mu_y", "at alpha", "C_alpha", "C_kappa", "F_y(0) (N)"
    ));
    lines.push(format!(
        "{:>9}  {:>9} {:>9}  {:>9} {:>10}  {:>12}  {:>12}  {:>10}",
        "", "", "", "", "(deg)", "(N/deg)", "(N/1)", ""
    ));
    let mut end = false;
    let mut notes = Vec::new();
    for l in s.loads.iter().map(|l| &l.summary) {
        let (px, py) = (l.peak_x(), l.peak_y());
        let mark = |p: &Peak| if p.at_sweep_end { "*" } else { " " };
        end |= px.at_sweep_end || py.at_sweep_end;
        lines.push(format!(
            "{:>9.1}  {:>9.4} {:>8.3}{}  {:>9.4} {:>9.2}{}  {:>12.1}  {:>12.0}  {:>10.1}",
            l.fz_n,
            px.mu,
            px.slip,
            mark(px),
            py.mu,
            py.slip.to_degrees(),
            mark(py),
            l.cornering_stiffness_n_per_rad.to_radians(),
            l.slip_stiffness_n,
            l.fy_at_zero_slip_n
        ));
        let c = &l.checks;
        if c.combined_minus_pure_n > 1e-9 * l.fz_n {
            notes.push(format!(
                "check: at F_z = {} N combined slip with one slip zero differs from pure slip by {:.3e} N",
                l.fz_n, c.combined_minus_pure_n
            ));
        }
        for (force, r) in [("F_x", c.fx_over_pure_peak), ("F_y", c.fy_over_pure_peak)] {
            if r > 1.0 + 1e-9 {
                notes.push(format!(
                    "check: at F_z = {} N combined slip lifts |{force}| to {r:.4} x its pure-slip peak",
                    l.fz_n
                ));
            }
        }
    }
    if end {
        lines.push("* at the end of the sweep: the force still grows there (no peak inside the sweep)".to_string());
    }
    lines.extend(notes);
    let files = CSV_FILES.len() + 1 + figure_files(s).len();
    lines.push(format!("wrote {} ({files} files: 4 CSV, summary.json, figures)", out.display()));
    lines
}
