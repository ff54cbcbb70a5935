//! Procedures made of closed-loop runs, and the one entry that runs any manoeuvre's [`Plan`]:
//! delta_0.3g by slowly increasing steer ([`sis`]), the FMVSS 126 amplitude series
//! ([`series`]), the speed searches ([`search`]: ISO 3888 entry speed, NHTSA fishhook tip-up)
//! and the default-against-optimised comparison of seed section 5.3 ([`compare`]).
//!
//! Each run's result is a value ([`RunResult`]: the run, its metrics and verdicts) handed to a
//! [`RunSink`] as it finishes; the procedures never write or print (the way ripgrep's searcher
//! hands matches to a sink).

pub mod compare;
pub mod ride;
pub mod search;
pub mod series;
pub mod sis;
pub mod transfer;

pub use search::{
    EntrySpeedFinding, SEARCH_CRITERION, SearchFinding, SpeedRun, SpeedSearchResult, TIP_UP_CRITERION, TipUpFinding,
    run_speed_search,
};
pub use series::{SeriesOutcome, SeriesPlan, SeriesResult, SeriesRun, run_series, series_plan};

use crate::foundation::error::Result;
use crate::foundation::vehicle::Vehicle;
use crate::verification::full_vehicle::FullVehicle;
use crate::verification::manoeuvre::driver::SteeringRobot;
use crate::verification::manoeuvre::{
    AmplitudeSource, Manoeuvre, Plan, Run, RunSetup, SearchSpeed, SeriesAmplitude, closed_loop,
};
use crate::verification::metrics::{Metrics, Verdict, compute, verdicts};

/// Which run of a plan a result is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RunLabel {
    /// The one run of a single-run plan.
    Single,
    /// One amplitude and direction of an FMVSS 126 series.
    Amplitude(SeriesAmplitude),
    /// One entry speed of a speed search.
    Speed(SearchSpeed),
}

/// One run with its metrics and the verdicts of the file's criteria.
#[derive(Debug, Clone)]
pub struct RunResult {
    /// Course, road and telemetry.
    pub run: Run,
    /// Its metrics.
    pub metrics: Metrics,
    /// The verdicts of the manoeuvre's criteria.
    pub verdicts: Vec<Verdict>,
}

impl RunResult {
    /// The metrics and verdicts of `run` under the criteria of `m`.
    pub fn judge(m: &Manoeuvre, vehicle: &Vehicle, run: Run) -> RunResult {
        let metrics = compute(vehicle, &run.course, &run.telemetry);
        let verdicts = verdicts(&m.spec.criteria, &metrics);
        RunResult { run, metrics, verdicts }
    }
}

/// Where the runs of a plan go as they finish: files, a recording, nowhere.
pub trait RunSink {
    /// Takes one finished run.
    fn run(&mut self, label: &RunLabel, result: &RunResult) -> Result<()>;
}

/// A sink that keeps nothing (`ridelab check`).
pub struct Discard;

impl RunSink for Discard {
    fn run(&mut self, _: &RunLabel, _: &RunResult) -> Result<()> {
        Ok(())
    }
}

/// What a plan gave.
#[derive(Debug, Clone)]
pub enum Outcome {
    /// The one run.
    Single(Box<RunResult>),
    /// The amplitude series.
    Series(SeriesResult),
    /// The speed search (ISO 3888 entry speed, NHTSA fishhook tip-up).
    Search(SpeedSearchResult),
}

/// What one manoeuvre file gave `ridelab check`: the file, its plan's outcome, the wall time.
#[derive(Debug, Clone)]
pub struct FileOutcome {
    /// The manoeuvre file as given.
    pub file: String,
    /// What its plan gave.
    pub outcome: Outcome,
    /// Wall time of its runs (s).
    pub wall_s: f64,
}

/// Runs manoeuvre `m`'s plan with `vehicle`, handing every run to `sink`.
pub fn execute(m: &Manoeuvre, vehicle: &FullVehicle, sink: &mut dyn RunSink) -> Result<Outcome> {
    match &m.plan {
        Plan::Single { .. } => {
            let result = RunResult::judge(m, vehicle, run_single(m, vehicle)?);
            sink.run(&RunLabel::Single, &result)?;
            Ok(Outcome::Single(Box::new(result)))
        }
        Plan::Series { .. } => {
            let mut runs = Vec::new();
            let outcome = run_series(m, vehicle, |a, run| {
                let result = RunResult::judge(m, vehicle, run);
                sink.run(&RunLabel::Amplitude(*a), &result)?;
                runs.push(SeriesRun::new(a, &result.metrics, result.verdicts));
                Ok(())
            })?;
            Ok(Outcome::Series(SeriesResult::new(&outcome, runs)))
        }
        Plan::Search { .. } => {
            let result = run_speed_search(m, vehicle, |speed, run| {
                let result = RunResult::judge(m, vehicle, run);
                sink.run(&RunLabel::Speed(*speed), &result)?;
                Ok(SpeedRun::new(speed, &result.metrics, result.verdicts))
            })?;
            Ok(Outcome::Search(result))
        }
    }
}

/// The set-up of a single-run plan: its target speed and its steering. A series or a search is
/// an error here: they are many runs ([`execute`]).
pub fn single_setup(m: &Manoeuvre, vehicle: &FullVehicle) -> Result<RunSetup> {
    let target_kmh = match m.plan {
        Plan::Single { target_kmh } => target_kmh,
        Plan::Series { .. } => {
            return Err(m.error(
                "steering.series",
                "an amplitude series is one run per amplitude: it runs with `ridelab run` or `ridelab check`",
            ));
        }
        Plan::Search { .. } => {
            return Err(m.error(
                "speed.search",
                "a speed search is one run per speed: it runs with `ridelab run` or `ridelab check`",
            ));
        }
    };
    let (robot, amplitude_multiple) = steering(m, vehicle)?;
    Ok(RunSetup { target_kmh, robot, amplitude_multiple })
}

/// The open-loop steering robot of `m` with its amplitude resolved (an amplitude given as a
/// multiple of delta_0.3g is measured first by the SIS file), and that multiple; no robot when
/// the driver follows the course. A series sets its amplitudes itself ([`series`]).
pub fn steering(m: &Manoeuvre, vehicle: &FullVehicle) -> Result<(Option<SteeringRobot>, Option<f64>)> {
    let Some(a) = &m.amplitude else {
        return Ok((m.robot(0.0), None));
    };
    let (deg, multiple) = match &a.source {
        AmplitudeSource::Degrees(d) => (*d, None),
        AmplitudeSource::SisMultiple { multiple, sis_file } => {
            (multiple * sis::delta_0_3g_deg(sis_file, vehicle)?, Some(*multiple))
        }
    };
    let rad = a.cap_deg.map_or(deg, |cap| deg.min(cap)).to_radians();
    Ok((m.robot(rad), multiple))
}

/// The one run of a single-run plan.
pub fn run_single(m: &Manoeuvre, vehicle: &FullVehicle) -> Result<Run> {
    closed_loop(m, &single_setup(m, vehicle)?, vehicle)
}
