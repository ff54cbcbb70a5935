//! `ridelab run`: one manoeuvre with the full vehicle, every amplitude of an FMVSS 126 series, or
//! every entry speed of an ISO 3888 speed search.

use ridelab::Result;
use ridelab::curves::CurvesFile;
use ridelab::manoeuvre::{Course, ManoeuvreSpec, Telemetry};
use ridelab::metrics::{Metrics, SeriesResult, SeriesRun, SpeedRun, SpeedSearchResult, StepResponse, Verdict};
use ridelab::recording::{Overlay, Recording, run_blueprint};
use ridelab::road::RoadSurface;
use ridelab::vehicle::Vehicle;
use std::path::{Path, PathBuf};

/// Arguments of `ridelab run`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Manoeuvre file (`manoeuvres/*.toml`).
    manoeuvre: PathBuf,
    /// Vehicle file.
    #[arg(long, default_value = "vehicles/van.toml")]
    vehicle: PathBuf,
    /// Optimised curves to apply (`optimised.toml`).
    #[arg(long)]
    curves: Option<PathBuf>,
    /// Output directory [default: runs/<manoeuvre name>].
    #[arg(long)]
    out: Option<PathBuf>,
    /// Sample rate of telemetry.csv (Hz); the simulation and the metrics run at 1 kHz.
    #[arg(long, default_value_t = 200.0)]
    telemetry_rate_hz: f64,
    /// Skip the Rerun recording (recording.rrd).
    #[arg(long)]
    no_recording: bool,
}

pub fn run(a: Args) -> Result<()> {
    let started = std::time::Instant::now();
    let spec = ManoeuvreSpec::load(&a.manoeuvre)?;
    let mut vehicle = Vehicle::load(&a.vehicle)?;
    if let Some(c) = &a.curves {
        vehicle = CurvesFile::load(c)?.apply(&vehicle);
    }
    if !(a.telemetry_rate_hz > 0.0 && a.telemetry_rate_hz <= 1000.0) {
        return Err(ridelab::Error::input("--telemetry-rate-hz", "telemetry_rate_hz", "must lie in (0, 1000]"));
    }
    let out = a.out.clone().unwrap_or_else(|| ridelab::manoeuvre::default_out(&a.manoeuvre));
    if spec.series().is_some() {
        return run_series(&a, &spec, &vehicle, &out, started);
    }
    if spec.speed.search.is_some() {
        return run_search(&a, &spec, &vehicle, &out, started);
    }
    let (course, telemetry) = ridelab::manoeuvre::run(&spec, &a.manoeuvre, &vehicle)?;
    let metrics = ridelab::metrics::compute(&vehicle, &course, &telemetry);
    let verdicts = ridelab::metrics::verdicts(&spec.criteria, &metrics);
    let every = (1.0 / (a.telemetry_rate_hz * telemetry.dt_s)).round().max(1.0) as usize;
    ridelab::output::write_telemetry(&out.join("telemetry.csv"), &telemetry, every)?;
    ridelab::output::write_figures(&out, &course, &telemetry, &metrics)?;
    if !a.no_recording {
        let road = spec.road_surface(0.5 * (vehicle.front.track_m + vehicle.rear.track_m));
        let name = a.manoeuvre.file_stem().map(|s| s.to_string_lossy().to_string()).unwrap_or_else(|| "run".into());
        let tab = Overlay { name: name.clone(), prefixes: vec![name.clone()] };
        let rec = Recording::create_with_blueprint(&out.join("recording.rrd"), "ridelab run", run_blueprint(&[tab]))?;
        rec.log_run(&name, &vehicle, &road, (&course, &telemetry, &metrics), ridelab::verify::SCENE_EVERY)?;
        rec.finish()?;
    }
    let inputs = serde_json::json!({
        "manoeuvre": a.manoeuvre, "vehicle": a.vehicle, "curves": a.curves, "spec": spec,
    });
    ridelab::output::write_summary(
        &out.join("summary.json"),
        inputs,
        &metrics,
        &verdicts,
        started.elapsed().as_secs_f64(),
    )?;
    println!("{} ({}): {} after {:.2} s", spec.name, a.manoeuvre.display(), metrics.ending, metrics.duration_s);
    print_headline(&metrics);
    if let Some(s) = &metrics.step_response {
        print_step_response(s);
    }
    print_verdicts(&verdicts);
    println!("wrote {}", out.display());
    Ok(())
}

fn print_headline(metrics: &Metrics) {
    println!(
        "max |roll| {:.2} deg, max |roll rate| {:.2} deg/s, peak yaw rate {:.2} deg/s, peak a_y {:.2} m/s^2, max path deviation {:.3} m",
        metrics.max_abs_roll_deg,
        metrics.max_abs_roll_rate_deg_s,
        metrics.peak_yaw_rate_deg_s,
        metrics.peak_lateral_accel_m_s2,
        metrics.max_path_deviation_m
    );
}

/// The ISO 7401 measures, times from t0.
fn print_step_response(s: &StepResponse) {
    let time = |t: Option<f64>| t.map_or_else(|| "-".to_string(), |t| format!("{t:.3} s"));
    println!(
        "ISO 7401 step: t0 {:.3} s (50 % of {:.2} deg handwheel); steady yaw rate {:.2} deg/s, a_y {:.2} m/s^2, \
         sideslip {:.2} deg, roll {:.2} deg at {:.2} m/s",
        s.t0_s,
        s.handwheel_steady_deg,
        s.yaw_rate_steady_deg_s,
        s.lateral_accel_steady_m_s2,
        s.sideslip_steady_deg,
        s.roll_steady_deg,
        s.speed_steady_m_s
    );
    println!(
        "  response time yaw rate {}, a_y {}; yaw-rate peak {} at {} (overshoot {:.1} %); gains r/delta_H {:.4} 1/s, \
         a_y/delta_H {:.4} m/s^2/deg",
        time(s.yaw_rate_response_time_s),
        time(s.lateral_accel_response_time_s),
        s.yaw_rate_peak_deg_s.map_or_else(|| "-".to_string(), |p| format!("{p:.2} deg/s")),
        time(s.yaw_rate_peak_response_time_s),
        100.0 * s.yaw_rate_overshoot,
        s.yaw_rate_gain_per_s,
        s.lateral_accel_gain_m_s2_per_deg
    );
}

fn print_verdicts(verdicts: &[Verdict]) {
    for v in verdicts {
        println!(
            "  {:<28} {:>10.4} (limit {:>8.4})  {}",
            v.criterion,
            v.value,
            v.limit,
            if v.pass { "pass" } else { "FAIL" }
        );
    }
}

/// An FMVSS 126 amplitude series: every amplitude in order, in each direction, each run's outputs
/// (summary.json, telemetry.csv, figures) in its sub-directory `<direction>_NN_<amplitude>deg/`,
/// every run in the one recording.rrd under `<manoeuvre>/<direction>_NN_<amplitude>deg/`, and the
/// series' summary.json on top.
fn run_series(
    a: &Args,
    spec: &ManoeuvreSpec,
    vehicle: &Vehicle,
    out: &Path,
    started: std::time::Instant,
) -> Result<()> {
    let name = a.manoeuvre.file_stem().map(|s| s.to_string_lossy().to_string()).unwrap_or_else(|| "run".into());
    let road = spec.road_surface(0.5 * (vehicle.front.track_m + vehicle.rear.track_m));
    let rec = if a.no_recording { None } else { Some(Recording::create(&out.join("recording.rrd"), "ridelab run")?) };
    // The blueprint's tabs: every amplitude overlaid, then one per amplitude; sent once the series
    // is over, as it may stop at a rollover.
    let mut tabs = vec![Overlay { name: "all amplitudes".into(), prefixes: Vec::new() }];
    let inputs = serde_json::json!({
        "manoeuvre": a.manoeuvre, "vehicle": a.vehicle, "curves": a.curves, "spec": spec,
    });
    let mut runs = Vec::new();
    let outcome = ridelab::manoeuvre::run_series(spec, &a.manoeuvre, vehicle, |amp, course, telemetry| {
        let mut one = inputs.clone();
        one["amplitude"] = serde_json::json!(amp);
        let dir = amp.dir_name();
        let sub = Sub {
            dir: &dir,
            label: amp.label(),
            name: &name,
            road: &road,
            rec: rec.as_ref(),
            tabs: &mut tabs,
            inputs: one,
        };
        let (metrics, verdicts) = write_run(a, spec, vehicle, out, sub, &course, &telemetry)?;
        runs.push(SeriesRun::new(amp, &metrics, verdicts));
        Ok(())
    })?;
    if let Some(rec) = rec {
        rec.send_blueprint(&run_blueprint(&tabs))?;
        rec.finish()?;
    }
    let series = SeriesResult::new(&outcome, runs);
    let wall = started.elapsed().as_secs_f64();
    ridelab::output::write_series_summary(&out.join("summary.json"), inputs, &series, wall)?;
    let directions: Vec<&str> =
        spec.series().map_or_else(Vec::new, |s| s.directions.iter().map(|d| d.name()).collect());
    let per_direction = series.planned.len() / directions.len().max(1);
    println!(
        "{} ({}): series of {per_direction} amplitudes {} first ({} runs planned), delta_0.3g = {:.2} deg",
        spec.name,
        a.manoeuvre.display(),
        directions.join(" first and "),
        series.planned.len(),
        series.delta_0_3g_deg
    );
    print_series(&series);
    println!("wrote {} (one sub-directory per amplitude)", out.display());
    Ok(())
}

/// Where one run of a series or search goes: its sub-directory, the manoeuvre's name, road and
/// recording, and the inputs for its `summary.json`.
struct Sub<'a> {
    dir: &'a str,
    /// The run's label (amplitude or speed), its blueprint tab's name.
    label: String,
    name: &'a str,
    road: &'a RoadSurface,
    rec: Option<&'a Recording>,
    /// The blueprint's tabs: the first overlays every run, then one tab per run.
    tabs: &'a mut Vec<Overlay>,
    inputs: serde_json::Value,
}

/// One run of a series or search: its metrics and verdicts, and its outputs (summary.json,
/// telemetry.csv, figures) in `out/<sub.dir>/`, its recording under `<name>/<sub.dir>/`.
fn write_run(
    a: &Args,
    spec: &ManoeuvreSpec,
    vehicle: &Vehicle,
    out: &Path,
    sub: Sub,
    course: &Course,
    telemetry: &Telemetry,
) -> Result<(Metrics, Vec<Verdict>)> {
    let started = std::time::Instant::now();
    let dir = out.join(sub.dir);
    let metrics = ridelab::metrics::compute(vehicle, course, telemetry);
    let verdicts = ridelab::metrics::verdicts(&spec.criteria, &metrics);
    let every = (1.0 / (a.telemetry_rate_hz * telemetry.dt_s)).round().max(1.0) as usize;
    ridelab::output::write_telemetry(&dir.join("telemetry.csv"), telemetry, every)?;
    ridelab::output::write_figures(&dir, course, telemetry, &metrics)?;
    if let Some(rec) = sub.rec {
        let prefix = format!("{}/{}", sub.name, sub.dir);
        rec.log_run(&prefix, vehicle, sub.road, (course, telemetry, &metrics), ridelab::verify::SCENE_EVERY)?;
        sub.tabs[0].prefixes.push(prefix.clone());
        sub.tabs.push(Overlay { name: sub.label, prefixes: vec![prefix] });
    }
    let wall = started.elapsed().as_secs_f64();
    ridelab::output::write_summary(&dir.join("summary.json"), sub.inputs, &metrics, &verdicts, wall)?;
    Ok((metrics, verdicts))
}

/// An ISO 3888 entry-speed search: the speeds in ascending order until the first failure (or
/// all of them with `continue_after_failure`), each run's outputs in its sub-directory
/// `NN_<speed>kmh/`, every run in the one recording.rrd under `<manoeuvre>/NN_<speed>kmh/`, and
/// the search's summary.json on top.
fn run_search(
    a: &Args,
    spec: &ManoeuvreSpec,
    vehicle: &Vehicle,
    out: &Path,
    started: std::time::Instant,
) -> Result<()> {
    let name = a.manoeuvre.file_stem().map(|s| s.to_string_lossy().to_string()).unwrap_or_else(|| "run".into());
    let road = spec.road_surface(0.5 * (vehicle.front.track_m + vehicle.rear.track_m));
    let rec = if a.no_recording { None } else { Some(Recording::create(&out.join("recording.rrd"), "ridelab run")?) };
    let inputs = serde_json::json!({
        "manoeuvre": a.manoeuvre, "vehicle": a.vehicle, "curves": a.curves, "spec": spec,
    });
    // The blueprint's tabs: every speed overlaid, then one per speed; sent once the search is
    // over, as it stops at the first failure.
    let mut tabs = vec![Overlay { name: "all speeds".into(), prefixes: Vec::new() }];
    let mut runs = Vec::new();
    let outcome = ridelab::manoeuvre::run_speed_search(spec, &a.manoeuvre, vehicle, |speed, course, telemetry| {
        let mut one = inputs.clone();
        one["entry_speed"] = serde_json::json!(speed);
        let dir = speed.dir_name();
        let sub = Sub {
            dir: &dir,
            label: speed.label(),
            name: &name,
            road: &road,
            rec: rec.as_ref(),
            tabs: &mut tabs,
            inputs: one,
        };
        let (metrics, verdicts) = write_run(a, spec, vehicle, out, sub, &course, &telemetry)?;
        let run = SpeedRun::new(speed, &metrics, verdicts);
        let pass = run.pass;
        runs.push(run);
        Ok(pass)
    })?;
    if let Some(rec) = rec {
        rec.send_blueprint(&run_blueprint(&tabs))?;
        rec.finish()?;
    }
    let search = SpeedSearchResult::new(&outcome, runs, spec.criteria.min_passing_entry_kmh);
    let wall = started.elapsed().as_secs_f64();
    ridelab::output::write_search_summary(&out.join("summary.json"), inputs, &search, wall)?;
    println!(
        "{} ({}): entry-speed search, {} speeds planned ({} to {})",
        spec.name,
        a.manoeuvre.display(),
        search.planned.len(),
        search.planned[0].label(),
        search.planned[search.planned.len() - 1].label()
    );
    print_search(&search);
    println!("wrote {} (one sub-directory per speed)", out.display());
    Ok(())
}

/// One row per speed: measured entry speed, ending, two-wheel lift, the verdict and the cones
/// hit; then the result against the required speed.
fn print_search(s: &SpeedSearchResult) {
    println!("  {:<11} {:>12} {:<11} {:>9} {:>8}  result", "entry speed", "measured", "ending", "lift (m)", "roll");
    for r in &s.runs {
        let measured = r.measured_entry_kmh.map_or_else(|| "-".to_string(), |v| format!("{v:.1} km/h"));
        let mut result = if r.pass { "pass".to_string() } else { format!("fail ({})", r.failed().join(", ")) };
        if !r.cone_hits.is_empty() {
            let cones: Vec<String> = r.cone_hits.iter().map(|h| h.cone.label()).collect();
            result += &format!("; cones hit: {}", cones.join(", "));
        }
        println!(
            "  {:<11} {:>12} {:<11} {:>9.4} {:>4.1} deg  {}",
            r.speed.label(),
            measured,
            r.ending,
            r.max_two_wheel_lift_m,
            r.max_abs_roll_deg,
            result
        );
    }
    if let Some(why) = &s.stopped_early {
        println!("search stopped: {why}");
    }
    if !s.passing_above_failure_kmh.is_empty() {
        let above: Vec<String> = s.passing_above_failure_kmh.iter().map(|v| format!("{v:.1}")).collect();
        println!("passed again above the first failure at {} km/h (not counted)", above.join(", "));
    }
    if s.first_failure_kmh.is_none() {
        println!("every speed passed: the limit lies above the search's last speed");
    }
    let result = s.max_passing_entry_kmh.map_or_else(|| "none".to_string(), |v| format!("{v:.1} km/h"));
    println!(
        "max passing entry speed {result} (required {:.1} km/h): {}",
        s.required_entry_kmh,
        if s.pass { "pass" } else { "FAIL" }
    );
}

/// One row per amplitude and direction: ending, the FMVSS 126 measures, two-wheel lift, and the
/// verdict with the criteria that failed; then the verdict per direction and over both.
fn print_series(s: &SeriesResult) {
    println!(
        "  {:<26} {:<11} {:>10} {:>10} {:>13} {:>10}  result",
        "amplitude", "ending", "ratio 1.00", "ratio 1.75", "lat. 1.07 (m)", "lift (m)"
    );
    for r in &s.runs {
        let f = r.fmvss126.as_ref();
        let num = |x: Option<f64>| x.map_or_else(|| "-".to_string(), |x| format!("{x:.3}"));
        let failed: Vec<&str> = r.verdicts.iter().filter(|v| !v.pass).map(|v| v.criterion.as_str()).collect();
        println!(
            "  {:<26} {:<11} {:>10} {:>10} {:>13} {:>10.4}  {}",
            r.amplitude.label(),
            r.ending,
            num(f.map(|f| f.yaw_rate_ratio_1_00_s)),
            num(f.map(|f| f.yaw_rate_ratio_1_75_s)),
            num(f.map(|f| f.lateral_displacement_1_07_s_m)),
            r.max_two_wheel_lift_m,
            if r.pass { "pass".to_string() } else { format!("FAIL ({})", failed.join(", ")) }
        );
    }
    if let Some(why) = &s.stopped_early {
        println!("series stopped early: {why}");
    }
    let verdict = |pass: bool| if pass { "pass" } else { "FAIL" };
    let each: Vec<String> =
        s.pass_by_direction().iter().map(|(d, p)| format!("{} {}", d.name(), verdict(*p))).collect();
    println!("series {} ({})", verdict(s.pass), each.join(", "));
}
