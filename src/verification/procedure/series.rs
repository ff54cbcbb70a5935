//! The FMVSS 126 amplitude series (S7.9.3-S7.9.4): sine-with-dwell runs from 1.5 delta_0.3g in
//! steps of 0.5 delta_0.3g up to the larger of 6.5 delta_0.3g and 270 deg, once per steering
//! direction; a rollover ends its direction's series.

use super::sis::delta_0_3g_deg;
use crate::foundation::error::Result;
use crate::verification::full_vehicle::FullVehicle;
use crate::verification::manoeuvre::{
    Ending, MAX_SERIES_RUNS, Manoeuvre, Plan, Run, RunSetup, SeriesAmplitude, SteerDirection, closed_loop,
};
use crate::verification::metrics::{Fmvss126, Metrics, Verdict};
use serde::Serialize;

/// The plan of an amplitude series: delta_0.3g and the amplitudes in run order.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SeriesPlan {
    /// delta_0.3g of the vehicle (deg), from the SIS file.
    pub delta_0_3g_deg: f64,
    /// Amplitudes in run order.
    pub amplitudes: Vec<SeriesAmplitude>,
}

/// The amplitudes of `m`'s series for `vehicle` (runs the SIS once); an error without a series.
pub fn series_plan(m: &Manoeuvre, vehicle: &FullVehicle) -> Result<SeriesPlan> {
    let Plan::Series { series, sis_file, cap_deg, .. } = &m.plan else {
        return Err(m.error("steering.series", "missing: not an amplitude series"));
    };
    let delta = delta_0_3g_deg(sis_file, vehicle)?;
    let amplitudes = series.amplitudes(delta, *cap_deg);
    if amplitudes.len() > MAX_SERIES_RUNS * series.directions.len() {
        return Err(m.error(
            "steering.series",
            format!("asks for more than {MAX_SERIES_RUNS} runs with delta_0.3g = {delta:.2} deg"),
        ));
    }
    Ok(SeriesPlan { delta_0_3g_deg: delta, amplitudes })
}

/// One run of `m`'s series at amplitude `a`: negated (the mirrored input) for a right-first run.
pub fn run_amplitude(m: &Manoeuvre, vehicle: &FullVehicle, a: &SeriesAmplitude) -> Result<Run> {
    let Plan::Series { target_kmh, .. } = m.plan else {
        return Err(m.error("steering.series", "missing: not an amplitude series"));
    };
    let setup =
        RunSetup { target_kmh, robot: m.robot(a.signed_deg().to_radians()), amplitude_multiple: Some(a.sis_multiple) };
    closed_loop(m, &setup, vehicle)
}

/// How a series went: the plan and the amplitudes run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SeriesOutcome {
    /// The plan.
    pub plan: SeriesPlan,
    /// How many of the planned amplitudes were run.
    pub runs: usize,
    /// The amplitudes whose runs ended in a rollover, which stopped their direction's series (at
    /// most one per direction).
    pub stopped_by_rollover: Vec<SeriesAmplitude>,
}

/// Runs `m`'s amplitude series in order, one direction after the other, handing each run to
/// `each`; a rollover ends that direction's series (the runs above it are not made, as on a test
/// track), and the next direction's series still runs. Errors without a series.
pub fn run_series(
    m: &Manoeuvre,
    vehicle: &FullVehicle,
    mut each: impl FnMut(&SeriesAmplitude, Run) -> Result<()>,
) -> Result<SeriesOutcome> {
    let plan = series_plan(m, vehicle)?;
    let mut outcome = SeriesOutcome { plan: plan.clone(), runs: 0, stopped_by_rollover: Vec::new() };
    for a in &plan.amplitudes {
        if outcome.stopped_by_rollover.iter().any(|r| r.direction == a.direction) {
            continue;
        }
        let run = run_amplitude(m, vehicle, a)?;
        let rolled = run.telemetry.ending == Ending::Rollover;
        outcome.runs += 1;
        each(a, run)?;
        if rolled {
            outcome.stopped_by_rollover.push(*a);
        }
    }
    Ok(outcome)
}

/// `3 speeds not run (66.0 km/h to 70.0 km/h)`, `1 speed not run (70.0 km/h)`.
pub(super) fn not_run(n: usize, what: &str, first: String, last: String) -> String {
    if n == 1 { format!("1 {what} not run ({first})") } else { format!("{n} {what}s not run ({first} to {last})") }
}

/// One amplitude of an FMVSS 126 series: its measures and verdicts.
#[derive(Debug, Clone, Serialize)]
pub struct SeriesRun {
    /// The amplitude.
    #[serde(flatten)]
    pub amplitude: SeriesAmplitude,
    /// How the run ended.
    pub ending: Ending,
    /// The run ended in a rollover.
    pub rollover: bool,
    /// Two wheels of one side lifted 50.8 mm or more.
    pub two_wheel_lift: bool,
    /// Largest two-wheel lift (m).
    pub max_two_wheel_lift_m: f64,
    /// Largest |roll angle| (deg).
    pub max_abs_roll_deg: f64,
    /// FMVSS 126 measures (`None` when the run ended before they could be taken).
    pub fmvss126: Option<Fmvss126>,
    /// What the ESC did (`None`: no ESC, or ESC off).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub esc: Option<crate::verification::metrics::EscIntervention>,
    /// The criteria at this amplitude.
    pub verdicts: Vec<Verdict>,
    /// Every criterion passed.
    pub pass: bool,
}

impl SeriesRun {
    /// The run at amplitude `a` with metrics `m` and their `verdicts`.
    pub fn new(a: &SeriesAmplitude, m: &Metrics, verdicts: Vec<Verdict>) -> SeriesRun {
        SeriesRun {
            amplitude: *a,
            ending: m.ending,
            rollover: m.rollover,
            two_wheel_lift: m.two_wheel_lift,
            max_two_wheel_lift_m: m.max_two_wheel_lift_m,
            max_abs_roll_deg: m.max_abs_roll_deg,
            fmvss126: m.fmvss126,
            esc: m.esc,
            pass: verdicts.iter().all(|v| v.pass),
            verdicts,
        }
    }
}

/// An FMVSS 126 amplitude series in one or both steering directions: every run made, in order,
/// and the verdict over all of them.
#[derive(Debug, Clone, Serialize)]
pub struct SeriesResult {
    /// delta_0.3g (deg).
    pub delta_0_3g_deg: f64,
    /// Every planned amplitude.
    pub planned: Vec<SeriesAmplitude>,
    /// The runs made.
    pub runs: Vec<SeriesRun>,
    /// Why a direction's series stopped before its last amplitude, if one did.
    pub stopped_early: Option<String>,
    /// The conjunction of every run's verdicts, over both directions.
    pub pass: bool,
}

impl SeriesResult {
    /// The result of `outcome` with its `runs`.
    pub fn new(outcome: &SeriesOutcome, runs: Vec<SeriesRun>) -> SeriesResult {
        let planned = &outcome.plan.amplitudes;
        let reasons: Vec<String> = outcome
            .stopped_by_rollover
            .iter()
            .filter_map(|a| {
                let rest: Vec<&SeriesAmplitude> =
                    planned.iter().filter(|p| p.direction == a.direction && p.index > a.index).collect();
                let (first, last) = (rest.first()?, rest.last()?);
                Some(format!(
                    "rollover at {}: {}",
                    a.label(),
                    not_run(rest.len(), "amplitude", first.label(), last.label())
                ))
            })
            .collect();
        SeriesResult {
            delta_0_3g_deg: outcome.plan.delta_0_3g_deg,
            planned: planned.clone(),
            pass: runs.iter().all(|r| r.pass),
            runs,
            stopped_early: (!reasons.is_empty()).then(|| reasons.join("; ")),
        }
    }

    /// The planned amplitudes that were not run (above a rollover in their direction).
    pub fn not_run(&self) -> Vec<SeriesAmplitude> {
        let ran = |p: &SeriesAmplitude| self.runs.iter().any(|r| r.amplitude.same_as(p));
        self.planned.iter().filter(|p| !ran(p)).copied().collect()
    }

    /// The verdict of each direction's series run, in run order: the conjunction of its runs.
    pub fn pass_by_direction(&self) -> Vec<(SteerDirection, bool)> {
        let mut out: Vec<(SteerDirection, bool)> = Vec::new();
        for r in &self.runs {
            match out.iter_mut().find(|(d, _)| *d == r.amplitude.direction) {
                Some((_, pass)) => *pass &= r.pass,
                None => out.push((r.amplitude.direction, r.pass)),
            }
        }
        out
    }

    /// Every verdict of the series, each criterion prefixed with its amplitude.
    pub fn verdicts(&self) -> Vec<Verdict> {
        self.runs
            .iter()
            .flat_map(|r| {
                r.verdicts
                    .iter()
                    .map(|v| Verdict { criterion: format!("{}: {}", r.amplitude.label(), v.criterion), ..v.clone() })
            })
            .collect()
    }
}
