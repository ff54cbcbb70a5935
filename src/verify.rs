//! Verification (seed section 5.3): the full vehicle through the ride test and the handling
//! manoeuvres with the default and the optimised curves, compared side by side.

use crate::curves::CurvesFile;
use crate::error::Result;
use crate::io::write_text;
use crate::manoeuvre::{Course, ManoeuvreSpec, Telemetry};
use crate::metrics::{Metrics, compute};
use crate::plot::{Axes, Series, line_plot};
use crate::sim::CORNERS;
use crate::vehicle::Vehicle;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// One manoeuvre run with both sets of curves.
pub struct Comparison {
    /// Manoeuvre file.
    pub file: PathBuf,
    /// Its name.
    pub name: String,
    /// Default curves: course, telemetry, metrics.
    pub default: (Course, Telemetry, Metrics),
    /// Optimised curves.
    pub optimised: (Course, Telemetry, Metrics),
}

/// Runs every manoeuvre with `vehicle` as given and with `curves` applied.
pub fn compare(vehicle: &Vehicle, curves: &CurvesFile, manoeuvres: &[PathBuf]) -> Result<Vec<Comparison>> {
    let optimised = curves.apply(vehicle);
    manoeuvres
        .iter()
        .map(|file| {
            let spec = ManoeuvreSpec::load(file)?;
            let (c0, t0) = crate::manoeuvre::run(&spec, file, vehicle)?;
            let m0 = compute(vehicle, &c0, &t0);
            let (c1, t1) = crate::manoeuvre::run(&spec, file, &optimised)?;
            let m1 = compute(&optimised, &c1, &t1);
            Ok(Comparison { file: file.clone(), name: spec.name, default: (c0, t0, m0), optimised: (c1, t1, m1) })
        })
        .collect()
}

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
    r
}

/// The 3D scene of a recording is logged every this many 1 kHz samples (100 Hz).
pub const SCENE_EVERY: usize = 10;

/// Writes `recording.rrd` with every comparison: entity trees `default/<manoeuvre>/...` and
/// `optimised/<manoeuvre>/...`, so the two overlay in the viewer; its default blueprint has a tab
/// per manoeuvre overlaying both runs.
pub fn write_recording(dir: &Path, vehicle: &Vehicle, curves: &CurvesFile, comparisons: &[Comparison]) -> Result<()> {
    use crate::recording::{Overlay, Recording, run_blueprint};
    let tabs: Vec<Overlay> = comparisons
        .iter()
        .map(|c| {
            let stem = c.file.file_stem().map(|s| s.to_string_lossy().to_string()).unwrap_or_default();
            Overlay { prefixes: vec![format!("default/{stem}"), format!("optimised/{stem}")], name: stem }
        })
        .collect();
    let rec = Recording::create_with_blueprint(&dir.join("recording.rrd"), "ridelab verify", run_blueprint(&tabs))?;
    let optimised = curves.apply(vehicle);
    for (c, tab) in comparisons.iter().zip(&tabs) {
        let spec = ManoeuvreSpec::load(&c.file)?;
        let road = spec.road_surface(vehicle.mean_track_m());
        let (c0, t0, m0) = &c.default;
        rec.log_run(&tab.prefixes[0], vehicle, &road, (c0, t0, m0), SCENE_EVERY)?;
        let (c1, t1, m1) = &c.optimised;
        rec.log_run(&tab.prefixes[1], &optimised, &road, (c1, t1, m1), SCENE_EVERY)?;
    }
    rec.finish()
}

/// Writes `report.md` and the comparison figures (seed Figs 26-30) into `dir`.
pub fn write_report(dir: &Path, vehicle: &Path, curves: &Path, comparisons: &[Comparison]) -> Result<()> {
    let mut md = format!(
        "# Verification: default against optimised curves\n\nVehicle `{}`, curves `{}`, ridelab {}.\n",
        vehicle.display(),
        curves.display(),
        env!("CARGO_PKG_VERSION")
    );
    for c in comparisons {
        let stem = c.file.file_stem().map(|s| s.to_string_lossy().to_string()).unwrap_or_default();
        let _ = write!(
            md,
            "\n## {} (`{}`)\n\n| metric | default | optimised | change |\n|---|---|---|---|\n",
            c.name,
            c.file.display()
        );
        for ((label, a), (_, b)) in rows(&c.default.2).into_iter().zip(rows(&c.optimised.2)) {
            let change = if a.abs() > 1e-12 { format!("{:+.1} %", 100.0 * (b - a) / a.abs()) } else { "-".into() };
            let _ = writeln!(md, "| {} | {a:.4} | {b:.4} | {change} |", label.replace('|', "\\|"));
        }
        let time = |t: &Telemetry| -> Vec<f64> { t.states.iter().map(|s| s.t_s).collect() };
        let (t0, t1) = (time(&c.default.1), time(&c.optimised.1));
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
            let (y0, y1) = (pick(&c.default.1), pick(&c.optimised.1));
            let name = format!("{stem}_{file}.svg");
            line_plot(
                &dir.join(&name),
                &format!("{title}: {}", c.name),
                "time (s)",
                label,
                Axes::Linear,
                &[Series { label: "default", x: &t0, y: &y0 }, Series { label: "optimised", x: &t1, y: &y1 }],
            )?;
            let _ = writeln!(md, "\n![{title}]({name})");
        }
        for (kind, d, o) in [
            ("body", &c.default.2.body_accel_psd, &c.optimised.2.body_accel_psd),
            ("wheel", &c.default.2.wheel_accel_psd, &c.optimised.2.wheel_accel_psd),
        ] {
            for (k, corner) in CORNERS.iter().enumerate() {
                let name = format!("{stem}_psd_{kind}_{}.svg", corner.to_lowercase());
                line_plot(
                    &dir.join(&name),
                    &format!("{corner} {kind} vertical acceleration PSD: {}", c.name),
                    "frequency (Hz)",
                    "PSD ((m/s^2)^2/Hz)",
                    Axes::LogLog,
                    &[
                        Series { label: "default", x: &d[k].frequency_hz[1..], y: &d[k].density[1..] },
                        Series { label: "optimised", x: &o[k].frequency_hz[1..], y: &o[k].density[1..] },
                    ],
                )?;
                let _ = writeln!(md, "\n![{corner} {kind} PSD]({name})");
            }
        }
    }
    write_text(&dir.join("report.md"), &md)
}
