//! Verification (seed section 5.3): the full vehicle through the ride test and the handling
//! manoeuvres with the default and the optimised curves, run side by side.

use super::{
    RunResult, SeriesResult, SeriesRun, SpeedRun, SpeedSearchResult, run_series, run_single, run_speed_search,
};
use crate::foundation::curves::CurvesFile;
use crate::foundation::error::{Error, Result};
use crate::foundation::vehicle::Vehicle;
use crate::verification::full_vehicle::FullVehicle;
use crate::verification::manoeuvre::{Manoeuvre, Plan, SearchSpeed, SeriesAmplitude};
use crate::verification::metrics::Metrics;
use rayon::prelude::*;
use std::path::PathBuf;

/// The verification manoeuvres shipped with ridelab: the seed paper's ride test, ISO 3888-1 lane
/// change and NHTSA fishhook, and the FMVSS 126 sine-with-dwell series (the ESC standard).
pub fn default_manoeuvres() -> Vec<PathBuf> {
    ["manoeuvres/ride.toml", "manoeuvres/iso3888-1.toml", "manoeuvres/fishhook.toml", "manoeuvres/sine-with-dwell.toml"]
        .map(PathBuf::from)
        .to_vec()
}

/// Road realisations a rough-road manoeuvre runs on in `verify` and `study` by default: five
/// give the paired change a Student-t interval on 4 degrees of freedom (t = 2.776; with three,
/// t = 4.303 widens it by half again).
pub const DEFAULT_REALISATIONS: usize = 5;

/// Most realisations one comparison may ask for.
pub const MAX_REALISATIONS: usize = 20;

/// One manoeuvre run with both sets of curves, on every road realisation.
#[derive(Debug, Clone)]
pub struct Comparison {
    /// The manoeuvre.
    pub manoeuvre: Manoeuvre,
    /// With the default curves, on the file's own road (the figures and the recording).
    pub default: RunResult,
    /// With the optimised curves, on the file's own road.
    pub optimised: RunResult,
    /// The metrics (default, optimised) on every realisation of the rough section, the file's own
    /// first; both designs on the same road (common random numbers), so a difference is not road
    /// noise. One entry for a manoeuvre without a rough section.
    pub realisations: Vec<(Metrics, Metrics)>,
    /// The rough section's seed of each realisation (empty without one, and for a search).
    pub seeds: Vec<u64>,
    /// A speed search's results with both designs (the NHTSA fishhook's tip-up series); then
    /// `default` and `optimised` are the runs at [`SearchComparison::shown`].
    pub search: Option<SearchComparison>,
    /// An amplitude series' results with both designs (FMVSS 126); then `default` and
    /// `optimised` are the runs at [`SeriesComparison::shown`].
    pub series: Option<SeriesComparison>,
}

/// An FMVSS 126 amplitude series run with both sets of curves (each design's own delta_0.3g).
#[derive(Debug, Clone)]
pub struct SeriesComparison {
    /// With the default curves.
    pub default: SeriesResult,
    /// With the optimised curves.
    pub optimised: SeriesResult,
    /// The amplitude of the runs the report's table and figures show: the largest multiple of
    /// the first direction both designs ran and passed (else the first both ran).
    pub shown: SeriesAmplitude,
}

impl Comparison {
    /// The comparison is of one run per design (a speed search or an amplitude series), not of
    /// road realisations: it has no interval.
    pub fn single_runs(&self) -> bool {
        self.search.is_some() || self.series.is_some()
    }
}

/// A speed search run with both sets of curves.
#[derive(Debug, Clone)]
pub struct SearchComparison {
    /// With the default curves.
    pub default: SpeedSearchResult,
    /// With the optimised curves.
    pub optimised: SpeedSearchResult,
    /// The speed of the runs the report's table and figures show: the highest speed both designs
    /// ran (the lower of the two speeds that ended their searches, if both ended early).
    pub shown: SearchSpeed,
}

impl Comparison {
    /// The manoeuvre's display name.
    pub fn name(&self) -> &str {
        self.manoeuvre.name()
    }
}

/// The verification in one load case: every manoeuvre compared with the vehicle in that load.
#[derive(Debug, Clone)]
pub struct LoadCaseComparison {
    /// The load case (`[[load_case]]` name); `None`: the vehicle as its file gives it.
    pub load_case: Option<String>,
    /// The vehicle in this load with its default curves.
    pub vehicle: Vehicle,
    /// Every manoeuvre compared, in the order given.
    pub comparisons: Vec<Comparison>,
    /// The speed searches and amplitude series (fishhook, FMVSS 126) again with the ESC off, when
    /// the vehicle has one switched on: what the suspension does without the ESC's help.
    pub esc_off: Vec<Comparison>,
}

impl LoadCaseComparison {
    /// The load case's name, or `as built` for the vehicle as its file gives it.
    pub fn name(&self) -> &str {
        self.load_case.as_deref().unwrap_or("as built")
    }

    /// Total mass of the vehicle in this load (kg).
    pub fn mass_kg(&self) -> f64 {
        self.vehicle.spec.mass.total_kg
    }
}

/// The load cases `verify` runs by default: the vehicle file's lightest and heaviest
/// `[[load_case]]` by payload (on the shipped van `kerb + driver` and `full payload`: the
/// empty van and the van at its gross vehicle mass), in the file's order; one when the file has
/// one; none (the vehicle as built) when it has none.
pub fn default_load_cases(vehicle: &Vehicle) -> Vec<String> {
    let cases = &vehicle.reference_spec().load_case;
    let by_payload = |pick: fn(f64, f64) -> bool| {
        cases.iter().enumerate().reduce(|a, b| if pick(b.1.payload_kg, a.1.payload_kg) { b } else { a }).map(|c| c.0)
    };
    let (Some(light), Some(heavy)) = (by_payload(|b, a| b < a), by_payload(|b, a| b > a)) else {
        return Vec::new();
    };
    let mut picked = vec![light.min(heavy), light.max(heavy)];
    picked.dedup();
    picked.into_iter().map(|i| cases[i].name.clone()).collect()
}

/// The vehicle in each load case of `names` (the vehicle as given when empty), all checked
/// before any run: an unknown name is the vehicle file's `load_case` error listing its cases.
pub fn load_case_vehicles(vehicle: &Vehicle, names: &[String]) -> Result<Vec<(Option<String>, Vehicle)>> {
    if names.is_empty() {
        return Ok(vec![(None, vehicle.clone())]);
    }
    if let Some((i, name)) = names.iter().enumerate().find(|(i, n)| names[..*i].contains(n)) {
        return Err(Error::argument(format!("load_case[{i}]"), format!("\"{name}\" is given twice")));
    }
    names.iter().map(|name| Ok((Some(name.clone()), vehicle.with_load_case(name)?))).collect()
}

/// [`compare`] in each load case of `cases` (from [`load_case_vehicles`], ESC set as the run
/// asks), the optimised curves applied to the vehicle in that load, all sharing `full` (the
/// URDF and the tyre file, read once by the caller); the cases in parallel.
pub fn compare_load_cases(
    full: &FullVehicle,
    cases: &[(Option<String>, Vehicle)],
    curves: &CurvesFile,
    manoeuvres: &[PathBuf],
    realisations: usize,
) -> Result<Vec<LoadCaseComparison>> {
    check_realisations(realisations)?;
    cases
        .par_iter()
        .map(|(load_case, v)| {
            let loaded = full.with_vehicle(v.clone())?;
            let comparisons = compare_full(&loaded, curves, manoeuvres, realisations)?;
            let esc_off = if v.esc_enabled() {
                let open_loop: Vec<PathBuf> =
                    comparisons.iter().filter(|c| c.single_runs()).filter_map(|c| c.manoeuvre.file.clone()).collect();
                let off = full.with_vehicle(v.with_esc_switched(false)?)?;
                compare_full(&off, curves, &open_loop, realisations)?
            } else {
                Vec::new()
            };
            Ok(LoadCaseComparison { load_case: load_case.clone(), vehicle: v.clone(), comparisons, esc_off })
        })
        .collect()
}

/// The full-vehicle runs [`compare_load_cases`] will make (both designs; a rough-road manoeuvre on
/// each of `realisations` roads, a speed search at every speed, an amplitude series at every
/// amplitude plus its SIS run; the speed searches and series again ESC off when `esc_on`) and
/// their simulated time at most (s, every run to the file's `max_time_s`), per load case.
/// The amplitude series is counted at its multiples of delta_0.3g only: a vehicle whose 0.3 g
/// steer angle is so small that the series runs on to its `min_last_deg` floor runs more.
pub fn verification_work(manoeuvres: &[PathBuf], realisations: usize, esc_on: bool) -> Result<(u64, f64)> {
    let (mut runs, mut simulated_s) = (0u64, 0.0);
    for file in manoeuvres {
        let m = Manoeuvre::load(file)?;
        let (n, again) = match &m.plan {
            Plan::Single { .. } => (if m.spec.road.rough.is_some() { realisations } else { 1 }, false),
            Plan::Search { search, .. } => (search.speeds().len(), true),
            Plan::Series { series, .. } => {
                let delta_deg =
                    if series.min_last_deg > 0.0 { series.min_last_deg / series.to_sis_multiple } else { 1.0 };
                (series.amplitudes(delta_deg, None).len() + 1, true)
            }
        };
        let n = 2 * n as u64 * if again && esc_on { 2 } else { 1 };
        runs += n;
        simulated_s += n as f64 * m.spec.max_time_s;
    }
    Ok((runs, simulated_s))
}

/// Checks a comparison's road realisations: 1 to [`MAX_REALISATIONS`]; the error is at the
/// command-line key `realisations` ([`Error::argument`]).
pub fn check_realisations(realisations: usize) -> Result<()> {
    if !(1..=MAX_REALISATIONS).contains(&realisations) {
        return Err(Error::argument(
            "realisations",
            format!("give 1 to {MAX_REALISATIONS} road realisations, got {realisations}"),
        ));
    }
    Ok(())
}

/// Runs every manoeuvre with `vehicle` as given and with `curves` applied: one run each on the
/// file's road and, for a manoeuvre with a rough section,
/// on `realisations - 1` more realisations of it (seeds `seed + 1`, `seed + 2`, ...), in
/// parallel; a speed search (the fishhook's tip-up series) and an amplitude series (FMVSS 126)
/// run whole with each design.
pub fn compare(
    vehicle: &Vehicle,
    curves: &CurvesFile,
    manoeuvres: &[PathBuf],
    realisations: usize,
) -> Result<Vec<Comparison>> {
    check_realisations(realisations)?;
    // The URDF and the tyre file read once for every run of both designs.
    compare_full(&FullVehicle::load(vehicle)?, curves, manoeuvres, realisations)
}

/// [`compare`] of a loaded full vehicle.
fn compare_full(
    vehicle: &FullVehicle,
    curves: &CurvesFile,
    manoeuvres: &[PathBuf],
    realisations: usize,
) -> Result<Vec<Comparison>> {
    let optimised = vehicle.with_vehicle(curves.apply(vehicle))?;
    manoeuvres
        .iter()
        .map(|file| {
            let m = Manoeuvre::load(file)?;
            match m.plan {
                Plan::Search { .. } => return compare_search(m, vehicle, &optimised),
                Plan::Series { .. } => return compare_series(m, vehicle, &optimised),
                Plan::Single { .. } => {}
            }
            let default = RunResult::judge(&m, vehicle, run_single(&m, vehicle)?);
            let opt = RunResult::judge(&m, &optimised, run_single(&m, &optimised)?);
            let seeds: Vec<u64> = match &m.spec.road.rough {
                Some(r) => (0..realisations as u64).map(|i| r.seed.wrapping_add(i)).collect(),
                None => Vec::new(),
            };
            let extra: Vec<(Metrics, Metrics)> = seeds
                .iter()
                .skip(1)
                .collect::<Vec<_>>()
                .par_iter()
                .map(|&&seed| {
                    let mut spec = m.spec.clone();
                    if let Some(r) = &mut spec.road.rough {
                        r.seed = seed;
                    }
                    let other = m.with_spec(spec)?;
                    let d = RunResult::judge(&other, vehicle, run_single(&other, vehicle)?).metrics;
                    let o = RunResult::judge(&other, &optimised, run_single(&other, &optimised)?).metrics;
                    Ok((d, o))
                })
                .collect::<Result<_>>()?;
            let mut all = vec![(default.metrics.clone(), opt.metrics.clone())];
            all.extend(extra);
            Ok(Comparison {
                manoeuvre: m,
                default,
                optimised: opt,
                realisations: all,
                seeds,
                search: None,
                series: None,
            })
        })
        .collect()
}

/// A speed search (one run per speed) with the default `vehicle` and the `optimised` one, the
/// two designs in parallel, on the file's road only (no further realisations).
fn compare_search(m: Manoeuvre, vehicle: &FullVehicle, optimised: &FullVehicle) -> Result<Comparison> {
    let search = |v: &FullVehicle| -> Result<(SpeedSearchResult, Vec<RunResult>)> {
        let mut results = Vec::new();
        let s = run_speed_search(&m, v, |speed, run| {
            let r = RunResult::judge(&m, v, run);
            let one = SpeedRun::new(speed, &r.metrics, r.verdicts.clone());
            results.push(r);
            Ok(one)
        })?;
        Ok((s, results))
    };
    let (d, o) = rayon::join(|| search(vehicle), || search(optimised));
    let ((d, mut d_runs), (o, mut o_runs)) = (d?, o?);
    let k = d_runs.len().min(o_runs.len());
    let Some(shown) = d.runs.get(k.wrapping_sub(1)).map(|r| r.speed) else {
        return Err(m.error("speed.search", "no speeds to compare"));
    };
    let (default, opt) = (d_runs.swap_remove(k - 1), o_runs.swap_remove(k - 1));
    Ok(Comparison { search: Some(SearchComparison { default: d, optimised: o, shown }), ..one_run(m, default, opt) })
}

/// A comparison of one run per design (the run a search or a series shows): its metrics the only
/// realisation, no road seeds; the caller sets its search or series.
fn one_run(m: Manoeuvre, default: RunResult, optimised: RunResult) -> Comparison {
    let realisations = vec![(default.metrics.clone(), optimised.metrics.clone())];
    Comparison { manoeuvre: m, default, optimised, realisations, seeds: Vec::new(), search: None, series: None }
}

/// An amplitude series (FMVSS 126) with the default `vehicle` and the `optimised` one, the two
/// designs in parallel; of their runs' telemetry only the shown amplitude's is kept in the
/// comparison (all of them are held until the series ends, as for a speed search).
fn compare_series(m: Manoeuvre, vehicle: &FullVehicle, optimised: &FullVehicle) -> Result<Comparison> {
    let series = |v: &FullVehicle| -> Result<(SeriesResult, Vec<(SeriesAmplitude, RunResult)>)> {
        let mut runs = Vec::new();
        let mut results = Vec::new();
        let outcome = run_series(&m, v, |a, run| {
            let r = RunResult::judge(&m, v, run);
            runs.push(SeriesRun::new(a, &r.metrics, r.verdicts.clone()));
            results.push((*a, r));
            Ok(())
        })?;
        Ok((SeriesResult::new(&outcome, runs), results))
    };
    let (d, o) = rayon::join(|| series(vehicle), || series(optimised));
    let ((d, mut d_runs), (o, mut o_runs)) = (d?, o?);
    let first = d.planned.first().map(|a| a.direction);
    let both = |a: &SeriesAmplitude| o_runs.iter().any(|(b, _)| b.same_as(a));
    // The largest amplitude of the first direction that both designs ran and passed (the most
    // severe run both handle), else the first both ran.
    let passed = |runs: &[SeriesRun], a: &SeriesAmplitude| runs.iter().any(|r| r.amplitude.same_as(a) && r.pass);
    let ran = |a: &SeriesAmplitude| Some(a.direction) == first && both(a);
    let clean = d_runs.iter().rposition(|(a, _)| ran(a) && passed(&d.runs, a) && passed(&o.runs, a));
    let Some(k) = clean.or_else(|| d_runs.iter().position(|(a, _)| ran(a))) else {
        return Err(m.error("steering.series", "no amplitude run by both designs"));
    };
    let (shown, default) = d_runs.swap_remove(k);
    let j = o_runs.iter().position(|(b, _)| b.same_as(&shown)).expect("both ran it");
    let (_, opt) = o_runs.swap_remove(j);
    Ok(Comparison { series: Some(SeriesComparison { default: d, optimised: o, shown }), ..one_run(m, default, opt) })
}
