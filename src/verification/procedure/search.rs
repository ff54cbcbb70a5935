//! The ISO 3888 entry-speed search: independent runs at ascending entry speeds; the result is
//! the highest speed below the first failure (ISO 3888-2 asks for the highest entry speed at
//! which the vehicle passes without a cone hit).

use super::series::not_run;
use crate::foundation::error::{Error, Result};
use crate::foundation::vehicle::Vehicle;
use crate::verification::manoeuvre::{Ending, Manoeuvre, Plan, Run, RunSetup, SearchSpeed, closed_loop};
use crate::verification::metrics::{ConeHit, Metrics, Verdict};
use serde::Serialize;

/// How an entry-speed search went: the speeds planned, how many were run, and the first that
/// failed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SearchOutcome {
    /// Every planned speed, ascending.
    pub planned: Vec<SearchSpeed>,
    /// How many of them were run.
    pub runs: usize,
    /// The lowest speed that failed a criterion.
    pub first_failure: Option<SearchSpeed>,
}

/// Runs `m`'s entry-speed search in ascending order, handing each run to `judge`, which returns
/// whether the run passed every criterion. The first failure ends the search unless the search
/// asks to continue. Errors without a search.
pub fn run_speed_search(
    m: &Manoeuvre,
    vehicle: &Vehicle,
    mut judge: impl FnMut(&SearchSpeed, Run) -> Result<bool>,
) -> Result<SearchOutcome> {
    let Plan::Search(search) = &m.plan else {
        return Err(Error::input(&m.file, "speed.search", "missing: not an entry-speed search"));
    };
    // The open-loop steering, if any, is the same at every speed: its SIS runs are made once.
    let (robot, amplitude_multiple) = super::steering(m, vehicle)?;
    let mut outcome = SearchOutcome { planned: search.speeds(), runs: 0, first_failure: None };
    for speed in outcome.planned.clone() {
        let setup = RunSetup { target_kmh: speed.entry_kmh, robot, amplitude_multiple };
        let run = closed_loop(m, &setup, vehicle)?;
        outcome.runs += 1;
        if !judge(&speed, run)? && outcome.first_failure.is_none() {
            outcome.first_failure = Some(speed);
            if !search.continue_after_failure {
                break;
            }
        }
    }
    Ok(outcome)
}

/// One entry speed of an ISO 3888 entry-speed search: how the run went and its verdicts.
#[derive(Debug, Clone, Serialize)]
pub struct SpeedRun {
    /// The entry speed asked for.
    #[serde(flatten)]
    pub speed: SearchSpeed,
    /// Speed measured when the CoG passed the course's entry (km/h).
    pub measured_entry_kmh: Option<f64>,
    /// How the run ended.
    pub ending: Ending,
    /// Cones touched, in order.
    pub cone_hits: Vec<ConeHit>,
    /// Two wheels of one side lifted 50.8 mm or more.
    pub two_wheel_lift: bool,
    /// Largest two-wheel lift (m).
    pub max_two_wheel_lift_m: f64,
    /// The run ended in a rollover.
    pub rollover: bool,
    /// Largest |roll angle| (deg).
    pub max_abs_roll_deg: f64,
    /// The criteria at this speed.
    pub verdicts: Vec<Verdict>,
    /// Every criterion passed.
    pub pass: bool,
}

impl SpeedRun {
    /// The run at `speed` with metrics `m` and their `verdicts`.
    pub fn new(speed: &SearchSpeed, m: &Metrics, verdicts: Vec<Verdict>) -> SpeedRun {
        SpeedRun {
            speed: *speed,
            measured_entry_kmh: m.entry_speed_m_s.map(|v| 3.6 * v),
            ending: m.ending,
            cone_hits: m.cone_hits.clone(),
            two_wheel_lift: m.two_wheel_lift,
            max_two_wheel_lift_m: m.max_two_wheel_lift_m,
            rollover: m.rollover,
            max_abs_roll_deg: m.max_abs_roll_deg,
            pass: verdicts.iter().all(|v| v.pass),
            verdicts,
        }
    }

    /// The criteria that failed, by name.
    pub fn failed(&self) -> Vec<&str> {
        self.verdicts.iter().filter(|v| !v.pass).map(|v| v.criterion.as_str()).collect()
    }
}

/// Name of the result criterion of an entry-speed search.
pub const SEARCH_CRITERION: &str = "max passing entry speed (km/h)";

/// An ISO 3888 entry-speed search: every run made, ascending, and its result, the highest entry
/// speed below the first failure. A speed that passes above a failure does not count.
#[derive(Debug, Clone, Serialize)]
pub struct SpeedSearchResult {
    /// Every planned speed.
    pub planned: Vec<SearchSpeed>,
    /// The runs made.
    pub runs: Vec<SpeedRun>,
    /// The result (km/h): the highest speed below the first failure; `None` when the lowest fails.
    pub max_passing_entry_kmh: Option<f64>,
    /// The lowest speed that failed (km/h).
    pub first_failure_kmh: Option<f64>,
    /// Speeds above the first failure that passed (km/h; run only with `continue_after_failure`).
    pub passing_above_failure_kmh: Vec<f64>,
    /// The entry speed the result must reach (km/h): `criteria.min_passing_entry_kmh`, else the
    /// lowest speed of the search.
    pub required_entry_kmh: f64,
    /// Why the search stopped before its last speed, if it did.
    pub stopped_early: Option<String>,
    /// The verdict on the result, [`SEARCH_CRITERION`] against `required_entry_kmh`.
    pub verdict: Verdict,
    /// The verdict of the file: the result reaches the required speed.
    pub pass: bool,
}

impl SpeedSearchResult {
    /// The result of `outcome` with its `runs` and the required speed `min_passing_entry_kmh`.
    pub fn new(outcome: &SearchOutcome, runs: Vec<SpeedRun>, min_passing_entry_kmh: Option<f64>) -> SpeedSearchResult {
        let first_fail = runs.iter().position(|r| !r.pass);
        let below = &runs[..first_fail.unwrap_or(runs.len())];
        let max_passing_entry_kmh = below.last().map(|r| r.speed.entry_kmh);
        let first_failure_kmh = first_fail.map(|i| runs[i].speed.entry_kmh);
        let passing_above_failure_kmh = first_fail
            .map_or_else(Vec::new, |i| runs[i..].iter().filter(|r| r.pass).map(|r| r.speed.entry_kmh).collect());
        let lowest = outcome.planned.first().map_or(f64::NAN, |s| s.entry_kmh);
        let required_entry_kmh = min_passing_entry_kmh.unwrap_or(lowest);
        let value = max_passing_entry_kmh.unwrap_or(f64::NAN);
        let verdict = Verdict {
            criterion: SEARCH_CRITERION.into(),
            value,
            limit: required_entry_kmh,
            pass: value >= required_entry_kmh,
        };
        let planned = &outcome.planned;
        let stopped_early = first_fail.filter(|_| runs.len() < planned.len()).map(|i| {
            let rest = &planned[runs.len()..];
            let what = not_run(rest.len(), "speed", rest[0].label(), rest[rest.len() - 1].label());
            format!("first failure at {} ({}): {what}", runs[i].speed.label(), runs[i].failed().join(", "))
        });
        SpeedSearchResult {
            planned: planned.clone(),
            pass: verdict.pass,
            runs,
            max_passing_entry_kmh,
            first_failure_kmh,
            passing_above_failure_kmh,
            required_entry_kmh,
            stopped_early,
            verdict,
        }
    }

    /// Every verdict of every speed, each criterion prefixed with its speed (for reading; the
    /// file's verdict is [`SpeedSearchResult::verdict`]).
    pub fn speed_verdicts(&self) -> Vec<Verdict> {
        self.runs
            .iter()
            .flat_map(|r| {
                r.verdicts
                    .iter()
                    .map(|v| Verdict { criterion: format!("{}: {}", r.speed.label(), v.criterion), ..v.clone() })
            })
            .collect()
    }
}
