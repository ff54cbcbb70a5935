//! `ridelab run`: one manoeuvre with the full vehicle, or every amplitude of an FMVSS 126 series.

use ridelab::Result;
use ridelab::curves::CurvesFile;
use ridelab::manoeuvre::ManoeuvreSpec;
use ridelab::metrics::{Metrics, SeriesResult, SeriesRun, StepResponse, Verdict};
use ridelab::recording::{Overlay, Recording, run_blueprint};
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

/// An FMVSS 126 amplitude series: every amplitude in order, each run's outputs (summary.json,
/// telemetry.csv, figures) in its sub-directory `NN_<amplitude>deg/`, every run in the one
/// recording.rrd under `<manoeuvre>/NN_<amplitude>deg/`, and the series' summary.json on top.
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
        let run_started = std::time::Instant::now();
        let dir = out.join(amp.dir_name());
        let metrics = ridelab::metrics::compute(vehicle, &course, &telemetry);
        let verdicts = ridelab::metrics::verdicts(&spec.criteria, &metrics);
        let every = (1.0 / (a.telemetry_rate_hz * telemetry.dt_s)).round().max(1.0) as usize;
        ridelab::output::write_telemetry(&dir.join("telemetry.csv"), &telemetry, every)?;
        ridelab::output::write_figures(&dir, &course, &telemetry, &metrics)?;
        if let Some(rec) = &rec {
            let prefix = format!("{name}/{}", amp.dir_name());
            rec.log_run(&prefix, vehicle, &road, (&course, &telemetry, &metrics), ridelab::verify::SCENE_EVERY)?;
            tabs[0].prefixes.push(prefix.clone());
            tabs.push(Overlay { name: amp.label(), prefixes: vec![prefix] });
        }
        let mut one = inputs.clone();
        one["amplitude"] = serde_json::json!(amp);
        let wall = run_started.elapsed().as_secs_f64();
        ridelab::output::write_summary(&dir.join("summary.json"), one, &metrics, &verdicts, wall)?;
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
    println!(
        "{} ({}): series of {} amplitudes, delta_0.3g = {:.2} deg",
        spec.name,
        a.manoeuvre.display(),
        series.planned.len(),
        series.delta_0_3g_deg
    );
    print_series(&series);
    println!("wrote {} (one sub-directory per amplitude)", out.display());
    Ok(())
}

/// One row per amplitude: ending, the FMVSS 126 measures, two-wheel lift, and the verdict with
/// the criteria that failed.
fn print_series(s: &SeriesResult) {
    println!(
        "  {:<20} {:<11} {:>10} {:>10} {:>13} {:>10}  result",
        "amplitude", "ending", "ratio 1.00", "ratio 1.75", "lat. 1.07 (m)", "lift (m)"
    );
    for r in &s.runs {
        let f = r.fmvss126.as_ref();
        let num = |x: Option<f64>| x.map_or_else(|| "-".to_string(), |x| format!("{x:.3}"));
        let failed: Vec<&str> = r.verdicts.iter().filter(|v| !v.pass).map(|v| v.criterion.as_str()).collect();
        println!(
            "  {:<20} {:<11} {:>10} {:>10} {:>13} {:>10.4}  {}",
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
    println!("series {}", if s.pass { "pass" } else { "FAIL" });
}
