//! Speed searches: independent runs at ascending entry speeds. The ISO 3888 entry-speed search's
//! result is the highest speed below the first failure (ISO 3888-2 asks for the highest entry
//! speed at which the vehicle passes without a cone hit); the NHTSA fishhook's is the lowest
//! speed that tips the vehicle up (both wheels of one side lifted 2 in or more), or none.

use super::series::not_run;
use crate::foundation::error::Result;
use crate::verification::full_vehicle::FullVehicle;
use crate::verification::manoeuvre::{Ending, Manoeuvre, Plan, Run, RunSetup, SearchGoal, SearchSpeed, closed_loop};
use crate::verification::metrics::{ConeHit, Metrics, Verdict};
use serde::Serialize;

/// Runs `m`'s speed search in ascending order, handing each run to `judge`, which gives its
/// [`SpeedRun`]. The first run that ends the search by its goal (a failed criterion for a lane
/// change, a tip-up for a fishhook) stops it unless the search asks to continue. Errors without
/// a search.
pub fn run_speed_search(
    m: &Manoeuvre,
    vehicle: &FullVehicle,
    mut judge: impl FnMut(&SearchSpeed, Run) -> Result<SpeedRun>,
) -> Result<SpeedSearchResult> {
    let Plan::Search { search, goal } = &m.plan else {
        return Err(m.error("speed.search", "missing: not a speed search"));
    };
    // The open-loop steering, if any, is the same at every speed: its SIS runs are made once.
    let (robot, amplitude_multiple) = super::steering(m, vehicle)?;
    let planned = search.speeds();
    let mut runs = Vec::new();
    for speed in &planned {
        let setup = RunSetup { target_kmh: speed.entry_kmh, robot, amplitude_multiple };
        let run = judge(speed, closed_loop(m, &setup, vehicle)?)?;
        let ends = run.ends_search(*goal);
        runs.push(run);
        if ends && !search.continue_after_failure {
            break;
        }
    }
    Ok(SpeedSearchResult::new(*goal, planned, runs, m.spec.criteria.min_passing_entry_kmh))
}

/// One entry speed of a speed search: how the run went and its verdicts.
#[derive(Debug, Clone, Serialize)]
pub struct SpeedRun {
    /// The entry speed asked for.
    #[serde(flatten)]
    pub speed: SearchSpeed,
    /// Speed measured when the CoG passed the course's entry (km/h).
    pub measured_entry_kmh: Option<f64>,
    /// Speed measured when the open-loop steer began (km/h).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub speed_at_steer_kmh: Option<f64>,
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
    /// Largest |sideslip| at the CoG over the whole run, above 5 m/s (deg): a run beyond
    /// [`SPIN_OUT_SIDESLIP_DEG`] spun out.
    pub max_abs_sideslip_deg: f64,
    /// What the ESC did (`None`: no ESC, or ESC off).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub esc: Option<crate::verification::metrics::EscIntervention>,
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
            speed_at_steer_kmh: m.speed_at_steer_m_s.map(|v| 3.6 * v),
            ending: m.ending,
            cone_hits: m.cone_hits.clone(),
            two_wheel_lift: m.two_wheel_lift,
            max_two_wheel_lift_m: m.max_two_wheel_lift_m,
            rollover: m.rollover,
            max_abs_roll_deg: m.max_abs_roll_deg,
            max_abs_sideslip_deg: m.whole_run.max_abs_sideslip_deg,
            esc: m.esc,
            pass: verdicts.iter().all(|v| v.pass),
            verdicts,
        }
    }

    /// The criteria that failed, by name.
    pub fn failed(&self) -> Vec<&str> {
        self.verdicts.iter().filter(|v| !v.pass).map(|v| v.criterion.as_str()).collect()
    }

    /// The vehicle tipped up (NHTSA): two wheels of one side lifted 50.8 mm or more, or it
    /// rolled over.
    pub fn tips_up(&self) -> bool {
        self.two_wheel_lift || self.rollover
    }

    /// The run spun out: its sideslip passed [`crate::verification::metrics::SPIN_OUT_SIDESLIP_DEG`]
    /// (the rule of [`Metrics::spun_out`]).
    pub fn spun_out(&self) -> bool {
        self.max_abs_sideslip_deg > crate::verification::metrics::SPIN_OUT_SIDESLIP_DEG
    }

    /// Whether this run is what the search with `goal` looks for, ending it.
    pub fn ends_search(&self, goal: SearchGoal) -> bool {
        match goal {
            SearchGoal::HighestPassingEntry => !self.pass,
            SearchGoal::LowestTipUp => self.tips_up(),
        }
    }

    /// What ended the search here, in words: the failed criteria, or the tip-up.
    fn why(&self, goal: SearchGoal) -> String {
        match goal {
            SearchGoal::HighestPassingEntry => self.failed().join(", "),
            SearchGoal::LowestTipUp if self.rollover => "rollover".to_string(),
            SearchGoal::LowestTipUp => format!("two-wheel lift {:.1} mm", 1000.0 * self.max_two_wheel_lift_m),
        }
    }
}

/// Name of the result criterion of a lane change's entry-speed search.
pub const SEARCH_CRITERION: &str = "max passing entry speed (km/h)";

/// Name of the result criterion of a fishhook's tip-up series.
pub const TIP_UP_CRITERION: &str = "lowest tip-up speed (km/h)";

/// What a speed search found, by its goal.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum SearchFinding {
    /// ISO 3888: the highest entry speed below the first failure.
    HighestPassingEntry(EntrySpeedFinding),
    /// NHTSA fishhook: the lowest tip-up speed, or none.
    LowestTipUp(TipUpFinding),
}

/// The ISO 3888 result: the highest entry speed below the first failure.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EntrySpeedFinding {
    /// The result (km/h): the highest speed below the first failure; `None` when the lowest fails.
    pub max_passing_entry_kmh: Option<f64>,
    /// The lowest speed that failed (km/h).
    pub first_failure_kmh: Option<f64>,
    /// Speeds above the first failure that passed (km/h; run only with `continue_after_failure`).
    pub passing_above_failure_kmh: Vec<f64>,
    /// The entry speed the result must reach (km/h): `criteria.min_passing_entry_kmh`, else the
    /// lowest speed of the search.
    pub required_entry_kmh: f64,
}

/// The NHTSA fishhook result: the lowest speed that tipped the vehicle up, or none up to the
/// series' last speed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TipUpFinding {
    /// The lowest tip-up speed (km/h); `None`: no tip-up at any speed run.
    pub lowest_tip_up_kmh: Option<f64>,
    /// The same in mph, for a series given in mph.
    pub lowest_tip_up_mph: Option<f64>,
    /// The highest speed of the series (km/h).
    pub highest_planned_kmh: f64,
}

/// A speed search: every run made, ascending, and its result, by goal.
#[derive(Debug, Clone, Serialize)]
pub struct SpeedSearchResult {
    /// What the search looked for.
    #[serde(skip)]
    pub goal: SearchGoal,
    /// Every planned speed.
    pub planned: Vec<SearchSpeed>,
    /// The runs made.
    pub runs: Vec<SpeedRun>,
    /// The result.
    #[serde(flatten)]
    pub finding: SearchFinding,
    /// The speed whose run ended the search (its first failure, its first tip-up), if one did.
    pub ended_at: Option<SearchSpeed>,
    /// Why the search stopped before its last speed, if it did.
    pub stopped_early: Option<String>,
    /// The verdict on the result: [`SEARCH_CRITERION`] against the required speed, or
    /// [`TIP_UP_CRITERION`] (NaN: none), passing only without a tip-up up to the last speed.
    pub verdict: Verdict,
    /// The verdict of the file.
    pub pass: bool,
}

impl SpeedSearchResult {
    /// The result of the `runs` made of the `planned` speeds of a search with `goal`, a lane
    /// change's with the required speed `min_passing_entry_kmh`. A speed that passes above a
    /// failure, or a tip-up above the first, does not count.
    pub fn new(
        goal: SearchGoal,
        planned: Vec<SearchSpeed>,
        runs: Vec<SpeedRun>,
        min_passing_entry_kmh: Option<f64>,
    ) -> SpeedSearchResult {
        let first = runs.iter().position(|r| r.ends_search(goal));
        let (finding, verdict) = match goal {
            SearchGoal::HighestPassingEntry => {
                let below = &runs[..first.unwrap_or(runs.len())];
                let max_passing_entry_kmh = below.last().map(|r| r.speed.entry_kmh);
                let passing_above_failure_kmh = first.map_or_else(Vec::new, |i| {
                    runs[i..].iter().filter(|r| r.pass).map(|r| r.speed.entry_kmh).collect()
                });
                let lowest = planned.first().map_or(f64::NAN, |s| s.entry_kmh);
                let required_entry_kmh = min_passing_entry_kmh.unwrap_or(lowest);
                let value = max_passing_entry_kmh.unwrap_or(f64::NAN);
                let verdict = Verdict {
                    criterion: SEARCH_CRITERION.into(),
                    value,
                    limit: required_entry_kmh,
                    pass: value >= required_entry_kmh,
                };
                let finding = EntrySpeedFinding {
                    max_passing_entry_kmh,
                    first_failure_kmh: first.map(|i| runs[i].speed.entry_kmh),
                    passing_above_failure_kmh,
                    required_entry_kmh,
                };
                (SearchFinding::HighestPassingEntry(finding), verdict)
            }
            SearchGoal::LowestTipUp => {
                let tip_up = first.map(|i| runs[i].speed);
                let highest_planned_kmh = planned.last().map_or(f64::NAN, |s| s.entry_kmh);
                let value = tip_up.map_or(f64::NAN, |s| s.entry_kmh);
                let verdict = Verdict {
                    criterion: TIP_UP_CRITERION.into(),
                    value,
                    limit: highest_planned_kmh,
                    pass: tip_up.is_none(),
                };
                let finding = TipUpFinding {
                    lowest_tip_up_kmh: tip_up.map(|s| s.entry_kmh),
                    lowest_tip_up_mph: tip_up.and_then(|s| s.entry_mph),
                    highest_planned_kmh,
                };
                (SearchFinding::LowestTipUp(finding), verdict)
            }
        };
        let what = match goal {
            SearchGoal::HighestPassingEntry => "first failure",
            SearchGoal::LowestTipUp => "first tip-up",
        };
        let stopped_early = first.filter(|_| runs.len() < planned.len()).map(|i| {
            let rest = &planned[runs.len()..];
            let not = not_run(rest.len(), "speed", rest[0].label(), rest[rest.len() - 1].label());
            format!("{what} at {} ({}): {not}", runs[i].speed.label(), runs[i].why(goal))
        });
        SpeedSearchResult {
            goal,
            planned,
            pass: verdict.pass,
            ended_at: first.map(|i| runs[i].speed),
            runs,
            finding,
            stopped_early,
            verdict,
        }
    }

    /// The lane change's result, for a lane change's search.
    pub fn entry(&self) -> Option<&EntrySpeedFinding> {
        match &self.finding {
            SearchFinding::HighestPassingEntry(e) => Some(e),
            SearchFinding::LowestTipUp(_) => None,
        }
    }

    /// The fishhook's result, for a tip-up series.
    pub fn tip_up(&self) -> Option<&TipUpFinding> {
        match &self.finding {
            SearchFinding::LowestTipUp(t) => Some(t),
            SearchFinding::HighestPassingEntry(_) => None,
        }
    }

    /// The result in words: `max passing entry speed 62.0 km/h (required 50.0 km/h)`,
    /// `lowest tip-up speed 45.0 mph (72.4 km/h)`, `no tip-up up to 50.0 mph`.
    pub fn result_text(&self) -> String {
        match &self.finding {
            SearchFinding::HighestPassingEntry(e) => format!(
                "max passing entry speed {} (required {:.1} km/h)",
                e.max_passing_entry_kmh.map_or_else(|| "none".to_string(), |v| format!("{v:.1} km/h")),
                e.required_entry_kmh
            ),
            SearchFinding::LowestTipUp(_) => match (self.ended_at, self.planned.last()) {
                (Some(s), _) if s.entry_mph.is_some() => {
                    format!("lowest tip-up speed {} ({:.1} km/h)", s.label(), s.entry_kmh)
                }
                (Some(s), _) => format!("lowest tip-up speed {}", s.label()),
                (None, Some(last)) => format!("no tip-up up to {}", last.label()),
                (None, None) => "no speeds".to_string(),
            },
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
