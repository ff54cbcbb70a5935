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
    let (metrics, verdicts) = write_outputs(&a, &spec, &vehicle, &out, &course, &telemetry)?;
    if !a.no_recording {
        let road = road_of(&spec, &vehicle);
        let name = manoeuvre_name(&a);
        let tab = Overlay { name: name.clone(), prefixes: vec![name.clone()] };
        let rec = Recording::create_with_blueprint(&out.join("recording.rrd"), "ridelab run", run_blueprint(&[tab]))?;
        rec.log_run(&name, &vehicle, &road, (&course, &telemetry, &metrics), ridelab::verify::SCENE_EVERY)?;
        rec.finish()?;
    }
    let wall = started.elapsed().as_secs_f64();
    ridelab::output::write_summary(&out.join("summary.json"), inputs_of(&a, &spec), &metrics, &verdicts, wall)?;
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
    // A series may stop at a rollover: its blueprint is sent once the runs are known.
    let mut set = RunSet::new(a, spec, vehicle, out, "all amplitudes")?;
    let mut runs = Vec::new();
    let outcome = ridelab::manoeuvre::run_series(spec, &a.manoeuvre, vehicle, |amp, course, telemetry| {
        let sub = (amp.dir_name(), amp.label(), ("amplitude", serde_json::json!(amp)));
        let (metrics, verdicts) = set.write(sub, &course, &telemetry)?;
        runs.push(SeriesRun::new(amp, &metrics, verdicts));
        Ok(())
    })?;
    let inputs = set.finish()?;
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

/// The manoeuvre's name: its file stem, the root of its recording's entity tree.
fn manoeuvre_name(a: &Args) -> String {
    a.manoeuvre.file_stem().map(|s| s.to_string_lossy().to_string()).unwrap_or_else(|| "run".into())
}

/// The road of `spec` under `vehicle` (the mean track sets the wheel paths).
fn road_of(spec: &ManoeuvreSpec, vehicle: &Vehicle) -> RoadSurface {
    spec.road_surface(vehicle.mean_track_m())
}

/// The inputs recorded in `summary.json`.
fn inputs_of(a: &Args, spec: &ManoeuvreSpec) -> serde_json::Value {
    serde_json::json!({ "manoeuvre": a.manoeuvre, "vehicle": a.vehicle, "curves": a.curves, "spec": spec })
}

/// The metrics and verdicts of one run, with its telemetry.csv and figures written to `dir`.
fn write_outputs(
    a: &Args,
    spec: &ManoeuvreSpec,
    vehicle: &Vehicle,
    dir: &Path,
    course: &Course,
    telemetry: &Telemetry,
) -> Result<(Metrics, Vec<Verdict>)> {
    let metrics = ridelab::metrics::compute(vehicle, course, telemetry);
    let verdicts = ridelab::metrics::verdicts(&spec.criteria, &metrics);
    let every = (1.0 / (a.telemetry_rate_hz * telemetry.dt_s)).round().max(1.0) as usize;
    ridelab::output::write_telemetry(&dir.join("telemetry.csv"), telemetry, every)?;
    ridelab::output::write_figures(dir, course, telemetry, &metrics)?;
    Ok((metrics, verdicts))
}

/// The runs of a series or search, written one by one: each run's outputs (summary.json,
/// telemetry.csv, figures) in `out/<dir>/`, every run in the one recording under
/// `<manoeuvre>/<dir>/`, whose blueprint gets a tab overlaying all runs and one tab per run.
struct RunSet<'a> {
    a: &'a Args,
    spec: &'a ManoeuvreSpec,
    vehicle: &'a Vehicle,
    out: &'a Path,
    name: String,
    road: RoadSurface,
    rec: Option<Recording>,
    tabs: Vec<Overlay>,
    inputs: serde_json::Value,
}

impl<'a> RunSet<'a> {
    /// An empty set; `overlay_tab` names the blueprint tab that overlays every run.
    fn new(
        a: &'a Args,
        spec: &'a ManoeuvreSpec,
        vehicle: &'a Vehicle,
        out: &'a Path,
        overlay_tab: &str,
    ) -> Result<Self> {
        let rec =
            if a.no_recording { None } else { Some(Recording::create(&out.join("recording.rrd"), "ridelab run")?) };
        Ok(RunSet {
            a,
            spec,
            vehicle,
            out,
            name: manoeuvre_name(a),
            road: road_of(spec, vehicle),
            rec,
            tabs: vec![Overlay { name: overlay_tab.into(), prefixes: Vec::new() }],
            inputs: inputs_of(a, spec),
        })
    }

    /// Writes one run: `(dir, label, (key, value))` are its sub-directory, its blueprint tab and
    /// what its summary's inputs add (the amplitude or entry speed). Returns its metrics and
    /// verdicts.
    fn write(
        &mut self,
        (dir, label, (key, value)): (String, String, (&str, serde_json::Value)),
        course: &Course,
        telemetry: &Telemetry,
    ) -> Result<(Metrics, Vec<Verdict>)> {
        let started = std::time::Instant::now();
        let path = self.out.join(&dir);
        let (metrics, verdicts) = write_outputs(self.a, self.spec, self.vehicle, &path, course, telemetry)?;
        if let Some(rec) = &self.rec {
            let prefix = format!("{}/{dir}", self.name);
            rec.log_run(
                &prefix,
                self.vehicle,
                &self.road,
                (course, telemetry, &metrics),
                ridelab::verify::SCENE_EVERY,
            )?;
            self.tabs[0].prefixes.push(prefix.clone());
            self.tabs.push(Overlay { name: label, prefixes: vec![prefix] });
        }
        let mut inputs = self.inputs.clone();
        inputs[key] = value;
        let wall = started.elapsed().as_secs_f64();
        ridelab::output::write_summary(&path.join("summary.json"), inputs, &metrics, &verdicts, wall)?;
        Ok((metrics, verdicts))
    }

    /// Sends the blueprint and closes the recording; returns the inputs for the set's summary.
    fn finish(self) -> Result<serde_json::Value> {
        if let Some(rec) = self.rec {
            rec.send_blueprint(&run_blueprint(&self.tabs))?;
            rec.finish()?;
        }
        Ok(self.inputs)
    }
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
    // A search stops at its first failure: its blueprint is sent once the runs are known.
    let mut set = RunSet::new(a, spec, vehicle, out, "all speeds")?;
    let mut runs = Vec::new();
    let outcome = ridelab::manoeuvre::run_speed_search(spec, &a.manoeuvre, vehicle, |speed, course, telemetry| {
        let sub = (speed.dir_name(), speed.label(), ("entry_speed", serde_json::json!(speed)));
        let (metrics, verdicts) = set.write(sub, &course, &telemetry)?;
        let run = SpeedRun::new(speed, &metrics, verdicts);
        let pass = run.pass;
        runs.push(run);
        Ok(pass)
    })?;
    let inputs = set.finish()?;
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
