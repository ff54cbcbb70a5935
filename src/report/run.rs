//! Outputs of full-vehicle runs: `summary.json`, `telemetry.csv` and SVG figures of one run,
//! and [`RunWriter`], the sink that writes every run of a plan (with its recording) as it
//! finishes.

use crate::foundation::error::{Error, Result};
use crate::foundation::io::write_text;
use crate::foundation::vehicle::Vehicle;
use crate::report::plot::{Axes, Series, line_plot, line_plot_marked, psd_band};
use crate::report::recording::{Overlay, Recording, SCENE_EVERY, run_blueprint_with_esc};
use crate::verification::manoeuvre::{Course, Manoeuvre, Plan, SearchGoal, Telemetry};
use crate::verification::metrics::SPIN_OUT_SIDESLIP_DEG;
use crate::verification::metrics::{Metrics, StepResponse, Verdict};
use crate::verification::procedure::{Outcome, RunLabel, RunResult, RunSink, SeriesResult, SpeedSearchResult};
use crate::verification::sim::{CORNERS, VehicleState};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The ESC's columns of `telemetry.csv`, after the corners', written only for a run with an ESC
/// on: the reference yaw rate, the yaw moment requested, the mode (0 idle, 1 oversteer, 2
/// understeer), roll-over mitigation (0, 1), and each wheel's ESC brake torque (before the
/// brakes' rates and ABS; the applied torque is `<corner>_brake_n_m`).
pub const ESC_COLUMNS: [&str; 8] = [
    "yaw_rate_ref_rad_s",
    "esc_yaw_moment_n_m",
    "esc_mode",
    "esc_rom",
    "fl_esc_brake_n_m",
    "fr_esc_brake_n_m",
    "rl_esc_brake_n_m",
    "rr_esc_brake_n_m",
];

/// Telemetry columns with their units (SI), in file order (without the ESC's
/// [`ESC_COLUMNS`]).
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
            "brake_n_m",
        ] {
            h.push(format!("{c}_{q}"));
        }
    }
    h
}

/// Writes `telemetry.csv`: every `every`-th sample, every channel.
pub fn write_telemetry(path: &Path, t: &Telemetry, every: usize) -> Result<()> {
    let esc = t.states.iter().any(|s| s.esc.is_some());
    let mut s = telemetry_header().join(",");
    if esc {
        s = [s, ESC_COLUMNS.join(",")].join(",");
    }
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
            row.push(c.brake_torque_n_m);
        }
        if esc {
            let e = st.esc.unwrap_or_default();
            row.extend([
                e.yaw_rate_ref_rad_s,
                e.yaw_moment_request_n_m,
                f64::from(e.mode.code()),
                f64::from(u8::from(e.rom)),
            ]);
            row.extend(e.torque_n_m);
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
    let ch = |f: &dyn Fn(&VehicleState) -> f64| -> Vec<f64> { t.states.iter().map(f).collect() };
    for (file, title, label, values) in [
        ("roll.svg", "Roll angle", "roll angle (deg)", ch(&|s| s.roll_pitch_yaw_rad[0].to_degrees())),
        ("roll_rate.svg", "Roll rate", "roll rate (deg/s)", ch(&|s| s.angular_velocity_body_rad_s[0].to_degrees())),
        ("yaw_rate.svg", "Yaw rate", "yaw rate (deg/s)", ch(&|s| s.angular_velocity_body_rad_s[2].to_degrees())),
    ] {
        let series = [Series { label, x: &time, y: &values }];
        let window = Some((m.window.from_s, m.window.to_s));
        line_plot_marked(&dir.join(file), title, "time (s)", label, Axes::Linear, &series, window)?;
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
            .map(|(p, c)| {
                let (x, y) = psd_band(&p.frequency, &p.density);
                Series { label: c, x, y }
            })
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

/// Writes the `summary.json` of a speed search: the file's verdict (`pass`, and `verdicts`: the
/// result), the result (a lane change's `max_passing_entry_kmh`, `first_failure_kmh`,
/// `passing_above_failure_kmh`, `required_entry_kmh`; a fishhook's `lowest_tip_up_kmh`,
/// `lowest_tip_up_mph`, `highest_planned_kmh`), the planned speeds, why the search stopped early
/// (if it did) and `speed_search`, one entry per run with its sub-directory (`dir`), where that
/// run's own `summary.json`, telemetry and figures are.
pub fn write_search_summary(path: &Path, inputs: serde_json::Value, s: &SpeedSearchResult, wall_s: f64) -> Result<()> {
    let mut fields = serde_json::json!({
        "planned": s.planned,
        "stopped_early": s.stopped_early,
        "speed_search": runs_with_dirs(&s.runs, |r| r.speed.dir_name()),
    });
    if let (Some(fields), serde_json::Value::Object(finding)) =
        (fields.as_object_mut(), serde_json::to_value(&s.finding).expect("finding serialises"))
    {
        fields.extend(finding);
    }
    write_summary_json(path, inputs, wall_s, s.pass, serde_json::json!([&s.verdict]), fields)
}

/// Where a manoeuvre file's outputs go by default: `runs/<file stem>`.
pub fn default_out(file: &Path) -> PathBuf {
    PathBuf::from("runs").join(file.file_stem().unwrap_or_default())
}

/// The sink of `ridelab run`: each run's `telemetry.csv` and figures as it finishes, in `out`
/// for a single run, in `out/<dir>/` with its own `summary.json` for each run of a series
/// (`<direction>_NN_<amplitude>deg`) or search (`NN_<speed>kmh`); every run in the one
/// `recording.rrd` under `<stem>` or `<stem>/<dir>`. A single run's recording carries its
/// blueprint from the start; a series' or search's gets its blueprint (a tab overlaying all
/// runs, then one per run) at [`RunWriter::finish`], once the runs are known.
pub struct RunWriter<'a> {
    vehicle: &'a Vehicle,
    out: PathBuf,
    name: String,
    telemetry_rate_hz: f64,
    rec: Option<Recording>,
    tabs: Vec<Overlay>,
    inputs: serde_json::Value,
}

impl<'a> RunWriter<'a> {
    /// A writer of `m`'s runs with `vehicle` into `out`: telemetry at `telemetry_rate_hz` (in
    /// (0, 1000]), a recording unless `record` is false, `inputs` recorded in each summary.
    pub fn new(
        m: &Manoeuvre,
        vehicle: &'a Vehicle,
        out: &Path,
        telemetry_rate_hz: f64,
        record: bool,
        inputs: serde_json::Value,
    ) -> Result<RunWriter<'a>> {
        if !(telemetry_rate_hz > 0.0 && telemetry_rate_hz <= 1000.0) {
            return Err(Error::argument("telemetry_rate_hz", "must lie in (0, 1000]"));
        }
        let name = m.stem();
        let overlay = match m.plan {
            Plan::Single { .. } => name.clone(),
            Plan::Series { .. } => "all amplitudes".into(),
            Plan::Search { .. } => "all speeds".into(),
        };
        let path = out.join("recording.rrd");
        let esc = vehicle.esc_enabled();
        let rec = match (record, &m.plan) {
            (false, _) => None,
            (true, Plan::Single { .. }) => {
                let tab = Overlay { name: name.clone(), prefixes: vec![name.clone()] };
                Some(Recording::create_with_blueprint(&path, "ridelab run", run_blueprint_with_esc(&[tab], esc))?)
            }
            (true, _) => Some(Recording::create(&path, "ridelab run")?),
        };
        let tabs = vec![Overlay { name: overlay, prefixes: Vec::new() }];
        Ok(RunWriter { vehicle, out: out.to_path_buf(), name, telemetry_rate_hz, rec, tabs, inputs })
    }

    /// Writes `telemetry.csv` and the figures of one run into `dir`.
    fn write_outputs(&self, dir: &Path, result: &RunResult) -> Result<()> {
        let t = &result.run.telemetry;
        let every = (1.0 / (self.telemetry_rate_hz * t.dt_s)).round().max(1.0) as usize;
        write_telemetry(&dir.join("telemetry.csv"), t, every)?;
        write_figures(dir, &result.run.course, t, &result.metrics)
    }

    /// Closes the recording (a series' or search's with its blueprint) and writes the top
    /// `summary.json` of `outcome`, `wall_s` after the start.
    pub fn finish(self, outcome: &Outcome, wall_s: f64) -> Result<()> {
        if let Some(rec) = self.rec {
            if !matches!(outcome, Outcome::Single(_)) {
                rec.send_blueprint(&run_blueprint_with_esc(&self.tabs, self.vehicle.esc_enabled()))?;
            }
            rec.finish()?;
        }
        let path = self.out.join("summary.json");
        match outcome {
            Outcome::Single(r) => write_summary(&path, self.inputs, &r.metrics, &r.verdicts, wall_s),
            Outcome::Series(s) => write_series_summary(&path, self.inputs, s, wall_s),
            Outcome::Search(s) => write_search_summary(&path, self.inputs, s, wall_s),
        }
    }
}

impl RunSink for RunWriter<'_> {
    fn run(&mut self, label: &RunLabel, result: &RunResult) -> Result<()> {
        let started = std::time::Instant::now();
        let (dir, tab, key, value) = match label {
            RunLabel::Single => {
                self.write_outputs(&self.out, result)?;
                if let Some(rec) = &self.rec {
                    rec.log_run(&self.name, self.vehicle, result, SCENE_EVERY)?;
                }
                return Ok(());
            }
            RunLabel::Amplitude(a) => (a.dir_name(), a.label(), "amplitude", serde_json::json!(a)),
            RunLabel::Speed(s) => (s.dir_name(), s.label(), "entry_speed", serde_json::json!(s)),
        };
        let path = self.out.join(&dir);
        self.write_outputs(&path, result)?;
        if let Some(rec) = &self.rec {
            let prefix = format!("{}/{dir}", self.name);
            rec.log_run(&prefix, self.vehicle, result, SCENE_EVERY)?;
            self.tabs[0].prefixes.push(prefix.clone());
            self.tabs.push(Overlay { name: tab, prefixes: vec![prefix] });
        }
        let mut inputs = self.inputs.clone();
        inputs[key] = value;
        let wall = started.elapsed().as_secs_f64();
        write_summary(&path.join("summary.json"), inputs, &result.metrics, &result.verdicts, wall)
    }
}

/// What the terminal shows of a run of the manoeuvre `m` (from `file`): its ending and headline
/// metrics, the ISO 7401 measures, the verdicts, a series' or a speed search's table, and where
/// the outputs are (`out_dir`).
pub fn terminal_lines(m: &Manoeuvre, file: &Path, outcome: &Outcome, out_dir: &Path) -> Vec<String> {
    let mut out = Vec::new();
    let (name, file) = (m.name(), file.display());
    match outcome {
        Outcome::Single(result) => {
            let metrics = &result.metrics;
            out.push(format!("{name} ({file}): {} after {:.2} s", metrics.ending, metrics.duration_s));
            push_headline(&mut out, metrics);
            if let Some(s) = &metrics.step_response {
                push_step_response(&mut out, s);
            }
            push_verdicts(&mut out, &result.verdicts);
            out.push(format!("wrote {}", out_dir.display()));
        }
        Outcome::Series(series) => {
            let directions: Vec<&str> =
                m.spec.series().map_or_else(Vec::new, |s| s.directions.iter().map(|d| d.name()).collect());
            let per_direction = series.planned.len() / directions.len().max(1);
            out.push(format!(
                "{name} ({file}): series of {per_direction} amplitudes {} first ({} runs planned), delta_0.3g = {:.2} deg",
                directions.join(" first and "),
                series.planned.len(),
                series.delta_0_3g_deg
            ));
            push_series(&mut out, series);
            out.push(format!("wrote {} (one sub-directory per amplitude)", out_dir.display()));
        }
        Outcome::Search(search) => {
            out.push(format!(
                "{name} ({file}): {}, {} speeds planned ({} to {})",
                match search.goal {
                    SearchGoal::HighestPassingEntry => "entry-speed search",
                    SearchGoal::LowestTipUp => "tip-up speed series",
                },
                search.planned.len(),
                search.planned[0].label(),
                search.planned[search.planned.len() - 1].label()
            ));
            push_search(&mut out, search);
            out.push(format!("wrote {} (one sub-directory per speed)", out_dir.display()));
        }
    }
    out
}

fn push_headline(out: &mut Vec<String>, metrics: &Metrics) {
    out.push(format!(
        "max |roll| {:.2} deg, max |roll rate| {:.2} deg/s, peak yaw rate {:.2} deg/s, peak a_y {:.2} m/s^2, max path deviation {:.3} m",
        metrics.max_abs_roll_deg,
        metrics.max_abs_roll_rate_deg_s,
        metrics.peak_yaw_rate_deg_s,
        metrics.peak_lateral_accel_m_s2,
        metrics.max_path_deviation_m
    ));
}

/// The ISO 7401 measures, times from t0.
fn push_step_response(out: &mut Vec<String>, s: &StepResponse) {
    let time = |t: Option<f64>| t.map_or_else(|| "-".to_string(), |t| format!("{t:.3} s"));
    out.push(format!(
        "ISO 7401 step: t0 {:.3} s (50 % of {:.2} deg handwheel); steady yaw rate {:.2} deg/s, a_y {:.2} m/s^2, \
         sideslip {:.2} deg, roll {:.2} deg at {:.2} m/s",
        s.t0_s,
        s.handwheel_steady_deg,
        s.yaw_rate_steady_deg_s,
        s.lateral_accel_steady_m_s2,
        s.sideslip_steady_deg,
        s.roll_steady_deg,
        s.speed_steady_m_s
    ));
    out.push(format!(
        "  response time yaw rate {}, a_y {}; yaw-rate peak {} at {} (overshoot {:.1} %); gains r/delta_H {:.4} 1/s, \
         a_y/delta_H {:.4} m/s^2/deg",
        time(s.yaw_rate_response_time_s),
        time(s.lateral_accel_response_time_s),
        s.yaw_rate_peak_deg_s.map_or_else(|| "-".to_string(), |p| format!("{p:.2} deg/s")),
        time(s.yaw_rate_peak_response_time_s),
        100.0 * s.yaw_rate_overshoot,
        s.yaw_rate_gain_per_s,
        s.lateral_accel_gain_m_s2_per_deg
    ));
}

fn push_verdicts(out: &mut Vec<String>, verdicts: &[Verdict]) {
    for v in verdicts {
        out.push(format!(
            "  {:<28} {:>10.4} (limit {:>8.4})  {}",
            v.criterion,
            v.value,
            v.limit,
            if v.pass { "pass" } else { "FAIL" }
        ));
    }
}

/// One row per speed: measured entry speed, ending, two-wheel lift, the verdict and the cones
/// hit; then the result against the required speed.
fn push_search(out: &mut Vec<String>, s: &SpeedSearchResult) {
    let esc = s.runs.iter().any(|r| r.esc.is_some());
    out.push(format!(
        "  {:<11} {:>12} {:<11} {:>9} {:>8} {:>12}{}  result",
        "entry speed",
        "measured",
        "ending",
        "lift (m)",
        "roll",
        "sideslip",
        if esc { format!("  {:<37}", "ESC") } else { String::new() }
    ));
    for r in &s.runs {
        let measured =
            r.measured_entry_kmh.or(r.speed_at_steer_kmh).map_or_else(|| "-".to_string(), |v| format!("{v:.1} km/h"));
        let mut result = if r.pass { "pass".to_string() } else { format!("fail ({})", r.failed().join(", ")) };
        if !r.cone_hits.is_empty() {
            let cones: Vec<String> = r.cone_hits.iter().map(|h| h.cone.label()).collect();
            result += &format!("; cones hit: {}", cones.join(", "));
        }
        if r.spun_out() {
            result += &format!("; SPIN-OUT (sideslip over {SPIN_OUT_SIDESLIP_DEG:.0} deg)");
        }
        out.push(format!(
            "  {:<11} {:>12} {:<11} {:>9.4} {:>4.1} deg {:>8.1} deg{}  {}",
            r.speed.label(),
            measured,
            r.ending,
            r.max_two_wheel_lift_m,
            r.max_abs_roll_deg,
            r.max_abs_sideslip_deg,
            if esc { format!("  {:<37}", r.esc.map_or_else(|| "-".to_string(), |e| e.text())) } else { String::new() },
            result
        ));
    }
    if let Some(why) = &s.stopped_early {
        out.push(format!("search stopped: {why}"));
    }
    if let Some(e) = s.entry() {
        if !e.passing_above_failure_kmh.is_empty() {
            let above: Vec<String> = e.passing_above_failure_kmh.iter().map(|v| format!("{v:.1}")).collect();
            out.push(format!("passed again above the first failure at {} km/h (not counted)", above.join(", ")));
        }
        if e.first_failure_kmh.is_none() {
            out.push("every speed passed: the limit lies above the search's last speed".to_string());
        }
    }
    out.push(format!("{}: {}", s.result_text(), if s.pass { "pass" } else { "FAIL" }));
}

/// One row per amplitude and direction: ending, the FMVSS 126 measures, two-wheel lift, and the
/// verdict with the criteria that failed; then the verdict per direction and over both.
fn push_series(out: &mut Vec<String>, s: &SeriesResult) {
    let esc = s.runs.iter().any(|r| r.esc.is_some());
    out.push(format!(
        "  {:<26} {:<11} {:>10} {:>10} {:>13} {:>10}{}  result",
        "amplitude",
        "ending",
        "ratio 1.00",
        "ratio 1.75",
        "lat. 1.07 (m)",
        "lift (m)",
        if esc { format!("  {:<37}", "ESC") } else { String::new() }
    ));
    for r in &s.runs {
        let f = r.fmvss126.as_ref();
        let num = |x: Option<f64>| x.map_or_else(|| "-".to_string(), |x| format!("{x:.3}"));
        let failed: Vec<&str> = r.verdicts.iter().filter(|v| !v.pass).map(|v| v.criterion.as_str()).collect();
        out.push(format!(
            "  {:<26} {:<11} {:>10} {:>10} {:>13} {:>10.4}{}  {}",
            r.amplitude.label(),
            r.ending,
            num(f.map(|f| f.yaw_rate_ratio_1_00_s)),
            num(f.map(|f| f.yaw_rate_ratio_1_75_s)),
            num(f.map(|f| f.lateral_displacement_1_07_s_m)),
            r.max_two_wheel_lift_m,
            if esc { format!("  {:<37}", r.esc.map_or_else(|| "-".to_string(), |e| e.text())) } else { String::new() },
            if r.pass { "pass".to_string() } else { format!("FAIL ({})", failed.join(", ")) }
        ));
    }
    if let Some(why) = &s.stopped_early {
        out.push(format!("series stopped early: {why}"));
    }
    let verdict = |pass: bool| if pass { "pass" } else { "FAIL" };
    let each: Vec<String> =
        s.pass_by_direction().iter().map(|(d, p)| format!("{} {}", d.name(), verdict(*p))).collect();
    out.push(format!("series {} ({})", verdict(s.pass), each.join(", ")));
}
