//! Outputs of a full-vehicle run: `summary.json`, `telemetry.csv` and SVG figures.

use crate::error::Result;
use crate::io::write_text;
use crate::manoeuvre::{Course, Telemetry};
use crate::metrics::{Metrics, SeriesResult, SpeedSearchResult, Verdict};
use crate::plot::{Axes, Series, line_plot};
use crate::sim::CORNERS;
use std::fmt::Write as _;
use std::path::Path;

/// Telemetry columns with their units (SI), in file order.
pub fn telemetry_header() -> Vec<String> {
    let mut h: Vec<String> = [
        "t_s",
        "x_m",
        "y_m",
        "z_m",
        "roll_rad",
        "pitch_rad",
        "yaw_rad",
        "roll_rate_rad_s",
        "pitch_rate_rad_s",
        "yaw_rate_rad_s",
        "vx_m_s",
        "vy_m_s",
        "vz_m_s",
        "ax_m_s2",
        "ay_m_s2",
        "az_m_s2",
        "sideslip_rad",
        "handwheel_rad",
        "drive",
        "brake",
        "path_error_m",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    for c in CORNERS {
        let c = c.to_lowercase();
        for q in [
            "travel_m",
            "strut_n",
            "fx_n",
            "fy_n",
            "fz_n",
            "kappa",
            "alpha_rad",
            "omega_rad_s",
            "steer_rad",
            "lift_m",
            "wheel_az_m_s2",
        ] {
            h.push(format!("{c}_{q}"));
        }
    }
    h
}

/// Writes `telemetry.csv`: every `every`-th sample, every channel.
pub fn write_telemetry(path: &Path, t: &Telemetry, every: usize) -> Result<()> {
    let mut s = telemetry_header().join(",");
    s.push('\n');
    for (i, st) in t.states.iter().enumerate().step_by(every.max(1)) {
        let mut row: Vec<f64> = vec![st.t_s];
        row.extend(st.position_m);
        row.extend(st.roll_pitch_yaw_rad);
        row.extend(st.angular_velocity_body_rad_s);
        row.extend(st.velocity_body_m_s);
        row.extend(st.acceleration_body_m_s2);
        row.extend([st.sideslip_rad, st.handwheel_rad, t.demands[i][0], t.demands[i][1], t.path_error_m[i]]);
        for c in &st.corners {
            row.extend([c.travel_m, c.strut_force_n, c.tyre_force_n[0], c.tyre_force_n[1], c.tyre_force_n[2]]);
            row.extend([c.kappa, c.alpha_rad, c.omega_rad_s, c.steer_rad, c.lift_m, c.wheel_accel_z_m_s2]);
        }
        for (j, v) in row.iter().enumerate() {
            if j > 0 {
                s.push(',');
            }
            let _ = write!(s, "{v}");
        }
        s.push('\n');
    }
    write_text(path, &s)
}

/// Writes the figures of one run: roll angle, roll rate, yaw rate against time (seed Figs 26-28),
/// the path, and the body and wheel acceleration PSDs (Figs 29-30).
pub fn write_figures(dir: &Path, course: &Course, t: &Telemetry, m: &Metrics) -> Result<()> {
    let time: Vec<f64> = t.states.iter().map(|s| s.t_s).collect();
    let ch = |f: &dyn Fn(&crate::sim::VehicleState) -> f64| -> Vec<f64> { t.states.iter().map(f).collect() };
    for (file, title, label, values) in [
        ("roll.svg", "Roll angle", "roll angle (deg)", ch(&|s| s.roll_pitch_yaw_rad[0].to_degrees())),
        ("roll_rate.svg", "Roll rate", "roll rate (deg/s)", ch(&|s| s.angular_velocity_body_rad_s[0].to_degrees())),
        ("yaw_rate.svg", "Yaw rate", "yaw rate (deg/s)", ch(&|s| s.angular_velocity_body_rad_s[2].to_degrees())),
    ] {
        line_plot(&dir.join(file), title, "time (s)", label, Axes::Linear, &[Series { label, x: &time, y: &values }])?;
    }
    let x = ch(&|s| s.position_m[0]);
    let y = ch(&|s| s.position_m[1]);
    let polyline = course.path.polyline();
    let px: Vec<f64> = polyline.iter().map(|p| p[0]).collect();
    let py: Vec<f64> = polyline.iter().map(|p| p[1]).collect();
    let cx: Vec<f64> = course.cones.iter().map(|c| c.x_m).collect();
    let cy: Vec<f64> = course.cones.iter().map(|c| c.y_m).collect();
    let mut series = vec![Series { label: "CoG", x: &x, y: &y }, Series { label: "reference path", x: &px, y: &py }];
    if !cx.is_empty() {
        series.push(Series { label: "cones", x: &cx, y: &cy });
    }
    line_plot(&dir.join("path.svg"), "Path", "x (m)", "y (m)", Axes::Linear, &series)?;
    for (file, title, spectra) in [
        ("psd_body.svg", "Body vertical acceleration PSD", &m.body_accel_psd),
        ("psd_wheel.svg", "Wheel vertical acceleration PSD", &m.wheel_accel_psd),
    ] {
        let series: Vec<Series> = spectra
            .iter()
            .zip(CORNERS)
            .map(|(p, c)| Series { label: c, x: &p.frequency_hz[1..], y: &p.density[1..] })
            .collect();
        line_plot(&dir.join(file), title, "frequency (Hz)", "PSD ((m/s^2)^2/Hz)", Axes::LogLog, &series)?;
    }
    Ok(())
}

/// Writes a `summary.json`: what every summary holds (the inputs, versions, wall time, the
/// verdict `pass` and the `verdicts`) and the object `fields` beside it.
fn write_summary_json(
    path: &Path,
    inputs: serde_json::Value,
    wall_s: f64,
    pass: bool,
    verdicts: serde_json::Value,
    fields: serde_json::Value,
) -> Result<()> {
    let mut doc = serde_json::json!({
        "inputs": inputs,
        "versions": { "ridelab": env!("CARGO_PKG_VERSION") },
        "wall_time_s": wall_s,
        "pass": pass,
        "verdicts": verdicts,
    });
    if let (Some(doc), serde_json::Value::Object(fields)) = (doc.as_object_mut(), fields) {
        doc.extend(fields);
    }
    write_text(path, &serde_json::to_string_pretty(&doc).expect("JSON"))
}

/// The runs of a series or search as JSON, each with its sub-directory `dir`.
fn runs_with_dirs<R: serde::Serialize>(runs: &[R], dir: impl Fn(&R) -> String) -> serde_json::Value {
    let mut values = serde_json::to_value(runs).expect("runs serialise");
    for (value, run) in values.as_array_mut().into_iter().flatten().zip(runs) {
        value["dir"] = serde_json::json!(dir(run));
    }
    values
}

/// Writes `summary.json`.
pub fn write_summary(
    path: &Path,
    inputs: serde_json::Value,
    m: &Metrics,
    verdicts: &[Verdict],
    wall_s: f64,
) -> Result<()> {
    let pass = verdicts.iter().all(|v| v.pass);
    let mut metrics = serde_json::to_value(m).expect("metrics serialise");
    // The metrics in full, PSD arrays included (long, but complete for tools); the seat point's
    // frame is named beside them.
    metrics["seat_point_m"] = serde_json::json!("chassis frame, see README");
    write_summary_json(
        path,
        inputs,
        wall_s,
        pass,
        serde_json::json!(verdicts),
        serde_json::json!({ "metrics": metrics }),
    )
}

/// Writes the `summary.json` of an amplitude series: the verdict over the whole series, every
/// verdict prefixed with its amplitude, the planned amplitudes, why the series stopped early (if
/// it did) and `series`, one entry per run with its sub-directory (`dir`), where that run's own
/// `summary.json`, telemetry and figures are.
pub fn write_series_summary(path: &Path, inputs: serde_json::Value, s: &SeriesResult, wall_s: f64) -> Result<()> {
    let fields = serde_json::json!({
        "delta_0_3g_deg": s.delta_0_3g_deg,
        "planned": s.planned,
        "stopped_early": s.stopped_early,
        "series": runs_with_dirs(&s.runs, |r| r.amplitude.dir_name()),
    });
    write_summary_json(path, inputs, wall_s, s.pass, serde_json::json!(s.verdicts()), fields)
}

/// Writes the `summary.json` of an entry-speed search: the file's verdict (`pass`, and
/// `verdicts`: the result against the required speed), the result `max_passing_entry_kmh`,
/// `first_failure_kmh`, `passing_above_failure_kmh`, `required_entry_kmh`, the planned speeds,
/// why the search stopped early (if it did) and `speed_search`, one entry per run with its
/// sub-directory (`dir`), where that run's own `summary.json`, telemetry and figures are.
pub fn write_search_summary(path: &Path, inputs: serde_json::Value, s: &SpeedSearchResult, wall_s: f64) -> Result<()> {
    let fields = serde_json::json!({
        "max_passing_entry_kmh": s.max_passing_entry_kmh,
        "first_failure_kmh": s.first_failure_kmh,
        "passing_above_failure_kmh": s.passing_above_failure_kmh,
        "required_entry_kmh": s.required_entry_kmh,
        "planned": s.planned,
        "stopped_early": s.stopped_early,
        "speed_search": runs_with_dirs(&s.runs, |r| r.speed.dir_name()),
    });
    write_summary_json(path, inputs, wall_s, s.pass, serde_json::json!([&s.verdict]), fields)
}
