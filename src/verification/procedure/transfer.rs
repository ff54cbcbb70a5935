//! Does the lumped optimum hold on the full vehicle? The seed's objective (eqs 21-22) computed
//! from a full-vehicle straight ride ([`super::ride`]), and the map of it over one axle's two
//! scales: the indices of a record, their normalisation and combination over cases, the best
//! cell, the lumped optimum's rank on the map and the gap in scales. The runs themselves are
//! run by [`transfer_map`].
//!
//! The indices of one axle, as the lumped models define them:
//! - I1, the ISO 2631-1 Wk-weighted RMS of the body's vertical acceleration: for the front (the
//!   quarter car's axle, whose body is one corner on one track) the mean of the two front
//!   corners' a_w; for the rear (the half car's, whose body acceleration is at its CoG over the
//!   axle's centre) a_w at the body point over the rear axle's centre;
//! - the tyre-load range max - min (the seed's I2) and the dynamic load coefficient
//!   DLC = std(F_z) / static F_z (Cebon, *Handbook of Vehicle-Road Interaction*, 1999, with the
//!   lever-rule static load), each the mean over the axle's two wheels;
//! - I3, the RMS body roll angle.
//!
//! Which of them count, and how, is the lumped objective's own rule
//! ([`crate::foundation::objective::ObjectiveRule`]): the map of an axle is scored with the model
//! that optimised it, so roll counts on the full vehicle exactly where it counted on the lumped
//! model.

use super::ride::{RideRecord, RideRoad, straight_ride_on};
use crate::foundation::characteristic::Scales;
use crate::foundation::curves::Design;
use crate::foundation::error::{Error, Result};
pub use crate::foundation::objective::{
    Combination, DEFAULT_DAMPER_BOUNDS, DEFAULT_SPRING_BOUNDS, Indices, Model, ObjectiveRule, RoadHolding,
};
use crate::foundation::progress::Progress;
use crate::foundation::road::RoadSpec;
use crate::foundation::signal::iso2631::{FrequencyWeighter, Weighting};
use crate::foundation::signal::rms;
use crate::foundation::statistics::dynamic_load_coefficient;
use crate::foundation::vehicle::AxlePosition;
use crate::foundation::vehicle::Vehicle;
use crate::verification::full_vehicle::FullVehicle;
use serde::Serialize;

/// The objective's settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TransferSettings {
    /// The rule that scores each case (model, weights, road-holding index); always normalised by
    /// the full vehicle's base design on the case.
    pub rule: ObjectiveRule,
    /// How cases combine.
    pub combine: Combination,
    /// Spring-scale bounds the map is clipped into.
    pub spring_bounds: (f64, f64),
    /// Damper-scale bounds the map is clipped into.
    pub damper_bounds: (f64, f64),
}

impl TransferSettings {
    /// The settings of a map scored by `model`'s objective: unit weights, the tyre-load range,
    /// the mean over cases, the default bounds ([`DEFAULT_SPRING_BOUNDS`],
    /// [`DEFAULT_DAMPER_BOUNDS`]).
    pub fn for_model(model: Model) -> Self {
        TransferSettings {
            rule: ObjectiveRule {
                model,
                weights: [1.0; 3],
                road_holding: RoadHolding::TyreForceRange,
                normalise: true,
            },
            combine: Combination::WeightedMean,
            spring_bounds: DEFAULT_SPRING_BOUNDS,
            damper_bounds: DEFAULT_DAMPER_BOUNDS,
        }
    }
}

/// The indices of `axle` from `record` (see the module docs).
pub fn ride_indices(record: &RideRecord, axle: AxlePosition) -> Indices {
    let n = record.len();
    let fs = 1.0 / record.dt_s;
    let mut w = FrequencyWeighter::new(Weighting::Wk, n, fs);
    let wheels = match axle {
        AxlePosition::Front => [0, 1],
        AxlePosition::Rear => [2, 3],
    };
    let body = match axle {
        AxlePosition::Front => {
            0.5 * (w.weighted_rms(&record.corner_accel_m_s2[0]) + w.weighted_rms(&record.corner_accel_m_s2[1]))
        }
        AxlePosition::Rear => w.weighted_rms(&record.axle_accel_m_s2[1]),
    };
    let range = |i: usize| {
        let f = &record.tyre_load_n[i];
        let (lo, hi) = f.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| (lo.min(v), hi.max(v)));
        hi - lo
    };
    let dlc = |i: usize| dynamic_load_coefficient(&record.tyre_load_n[i], record.static_tyre_load_n[i]);
    Indices {
        body_accel_wrms_m_s2: body,
        tyre_force_range_n: 0.5 * (range(wheels[0]) + range(wheels[1])),
        roll_rms_rad: rms(&record.roll_rad),
        dynamic_load_coefficient: 0.5 * (dlc(wheels[0]) + dlc(wheels[1])),
    }
}

/// The per-case objectives `j` combined by `how` with the case `weights` (each its own case).
pub fn combine(j: &[f64], weights: &[f64], how: Combination) -> f64 {
    how.combine(j.iter().zip(weights).enumerate().map(|(c, (j, w))| (c, *w, *j)))
}

/// `n` values of one scale: `centre +- half_span` evenly, the window shifted (not squashed)
/// into `bounds` when it sticks out, and squashed to `bounds` only when wider than they are.
/// With `n` odd and no clipping the centre is the middle value exactly.
pub fn map_axis(centre: f64, half_span: f64, n: usize, bounds: (f64, f64)) -> Vec<f64> {
    if n == 1 {
        return vec![centre.clamp(bounds.0, bounds.1)];
    }
    let (mut lo, mut hi) = (centre - half_span, centre + half_span);
    if hi - lo >= bounds.1 - bounds.0 {
        (lo, hi) = bounds;
    } else if lo < bounds.0 {
        (lo, hi) = (bounds.0, bounds.0 + 2.0 * half_span);
    } else if hi > bounds.1 {
        (lo, hi) = (bounds.1 - 2.0 * half_span, bounds.1);
    }
    let mid = (n - 1) / 2;
    (0..n)
        .map(|k| {
            if n % 2 == 1 && k == mid && lo == centre - half_span {
                centre
            } else {
                lo + (hi - lo) * k as f64 / (n - 1) as f64
            }
        })
        .collect()
}

/// One design on the map.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TransferCell {
    /// The axle's scales.
    pub scales: Scales,
    /// The combined objective; infinite when a case could not be run.
    pub objective: f64,
    /// The indices on each case (NaN where it failed).
    pub indices: Vec<Indices>,
    /// Why a case could not be run, when one could not.
    pub failure: Option<String>,
}

/// The full-vehicle objective over one axle's two scales around the lumped optimum.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TransferMap {
    /// The axle mapped.
    pub axle: AxlePosition,
    /// The objective's settings.
    pub settings: TransferSettings,
    /// The cases' names.
    pub cases: Vec<String>,
    /// Spring-scale axis (columns).
    pub spring: Vec<f64>,
    /// Damper-scale axis (rows).
    pub damper: Vec<f64>,
    /// The cells, `cells[row * spring.len() + column]` (row: damper, column: spring).
    pub cells: Vec<TransferCell>,
    /// The base design's indices on each case (this axle at scales 1, 1, the other at its
    /// optimum): the normalisation.
    pub base: Vec<Indices>,
    /// The lumped optimum evaluated on the full vehicle (a cell's copy when it lies on the grid).
    pub lumped: TransferCell,
    /// The lumped optimum's cell when it lies on the grid.
    pub lumped_cell: Option<usize>,
    /// The best cell: the full vehicle's optimum on the map.
    pub best: usize,
    /// The lumped optimum's rank among the cells (1 = best: no cell's objective is lower).
    pub lumped_rank: usize,
}

impl TransferMap {
    /// The map of `cells` (laid out as [`TransferMap::cells`]) with its best cell and the
    /// lumped optimum's rank. A map whose every cell failed has best cell 0.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        axle: AxlePosition,
        settings: TransferSettings,
        cases: Vec<String>,
        spring: Vec<f64>,
        damper: Vec<f64>,
        cells: Vec<TransferCell>,
        base: Vec<Indices>,
        lumped: TransferCell,
    ) -> TransferMap {
        assert_eq!(cells.len(), spring.len() * damper.len(), "TransferMap::new: cells do not fill the axes");
        let best = cells
            .iter()
            .enumerate()
            .filter(|(_, c)| c.objective.is_finite())
            .min_by(|a, b| a.1.objective.total_cmp(&b.1.objective))
            .map_or(0, |(i, _)| i);
        let lumped_cell = cells.iter().position(|c| c.scales == lumped.scales);
        let lumped_rank = rank_of(&cells, lumped.objective);
        TransferMap { axle, settings, cases, spring, damper, cells, base, lumped, lumped_cell, best, lumped_rank }
    }

    /// The best cell.
    pub fn best_cell(&self) -> &TransferCell {
        &self.cells[self.best]
    }

    /// The gap in scales, full-vehicle best minus lumped optimum.
    pub fn gap(&self) -> Scales {
        let (b, l) = (self.best_cell().scales, self.lumped.scales);
        Scales { spring: b.spring - l.spring, damper: b.damper - l.damper }
    }

    /// Each cell's rank (1 = best; equal objectives share a rank; a failed cell ranks after
    /// every cell that ran).
    pub fn ranks(&self) -> Vec<usize> {
        self.cells.iter().map(|c| rank_of(&self.cells, c.objective)).collect()
    }
}

/// 1 + the number of cells whose objective is below `objective` (a non-finite objective ranks
/// after every finite one).
fn rank_of(cells: &[TransferCell], objective: f64) -> usize {
    let finite = |x: f64| x.is_finite();
    1 + cells.iter().filter(|c| finite(c.objective) && (!finite(objective) || c.objective < objective)).count()
}

/// One case of the map: a loaded vehicle on a road at a speed.
#[derive(Debug, Clone)]
pub struct TransferCase {
    /// Its name (reports).
    pub name: String,
    /// The vehicle with its load case applied (base curves; the map sets the scales).
    pub vehicle: Vehicle,
    /// The road.
    pub road: RoadSpec,
    /// Constant speed (m/s).
    pub speed_m_s: f64,
    /// Simulated time including the transient (s).
    pub duration_s: f64,
    /// Initial transient dropped (s).
    pub transient_s: f64,
    /// Weight in the mean over cases.
    pub weight: f64,
}

/// What to map: an `n` x `n` grid of one axle's scales, `centre +- half_span` (spring,
/// damper; [`map_axis`], clipped into the settings' bounds), scored by `settings`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MapSpec {
    /// The axle whose scales the map varies.
    pub axle: AxlePosition,
    /// The grid's centre.
    pub centre: Scales,
    /// Half the grid's extent in (spring, damper) scale.
    pub half_span: (f64, f64),
    /// Values per scale (1 to 25).
    pub n: usize,
    /// How the cells are scored.
    pub settings: TransferSettings,
}

/// The rides of [`transfer_map`] for an `n` x `n` map over `cases` cases: every cell, the lumped
/// optimum and the base design, on every case.
pub fn map_rides(n: usize, cases: usize) -> u64 {
    ((n * n + 2) * cases) as u64
}

/// The full vehicle's measured speed (simulated seconds per CPU second, one core, set-up
/// included): a 1 s straight ride of the base design of `vehicle` (a load case of `full`'s) on
/// `road` at `speed_m_s`, timed by the process's CPU clock.
pub fn ride_rate(full: &FullVehicle, vehicle: &Vehicle, road: &RoadSpec, speed_m_s: f64) -> Result<f64> {
    let start = crate::foundation::progress::process_cpu_s();
    let loaded = full.with_vehicle(vehicle.clone())?;
    let duration_s = 1.0;
    // The probe's road: what 1 s needs, from the same spectrum.
    let mut road = road.clone();
    road.length_m = road.length_m.min(1.05 * speed_m_s * duration_s + 50.0);
    let road = RideRoad::new(vehicle, &road)?;
    straight_ride_on(&loaded, &Design::default(), &road, speed_m_s, duration_s, 0.0)?;
    let cpu_s = (crate::foundation::progress::process_cpu_s() - start).max(1e-6);
    Ok(duration_s / cpu_s)
}

/// The full-vehicle map `spec` on `cases` around the lumped optimum `optimum` (both axles'
/// scales; the other axle stays at its optimum): every (design, case) ride in parallel (rayon),
/// normalised by the full vehicle's base design on the same case (the mapped axle at scales 1, 1,
/// the other at its optimum), combined over the cases. The lumped optimum is ranked on the map
/// (evaluated as a cell when on the grid, separately otherwise). A design whose ride fails on
/// some case gets an infinite objective and the reason; the base design failing is an error.
/// `progress` counts the rides. `full` is the vehicle file's full-vehicle model (URDF, tyre),
/// loaded once by the caller; each case's vehicle shares it.
pub fn transfer_map(
    full: &FullVehicle,
    cases: &[TransferCase],
    optimum: &Design,
    spec: &MapSpec,
    progress: &Progress,
) -> Result<TransferMap> {
    let (axle, settings) = (spec.axle, &spec.settings);
    if cases.is_empty() {
        return Err(Error::invalid("cases", "no cases to map"));
    }
    if !(1..=25).contains(&spec.n) {
        return Err(Error::invalid("n", format!("give 1 to 25 values per scale, got {}", spec.n)));
    }
    if cases.iter().any(|c| !(c.weight.is_finite() && c.weight >= 0.0)) || cases.iter().all(|c| c.weight == 0.0) {
        return Err(Error::invalid("weight", "case weights must be finite, >= 0 and not all 0"));
    }
    let lumped = optimum.get(axle);
    let spring = map_axis(spec.centre.spring, spec.half_span.0, spec.n, settings.spring_bounds);
    let damper = map_axis(spec.centre.damper, spec.half_span.1, spec.n, settings.damper_bounds);
    let mut designs: Vec<Scales> =
        damper.iter().flat_map(|&d| spring.iter().map(move |&s| Scales { spring: s, damper: d })).collect();
    let cells = designs.len();
    for extra in [lumped, Scales::default()] {
        if !designs.contains(&extra) {
            designs.push(extra);
        }
    }
    let find = |s: Scales| designs.iter().position(|d| *d == s).expect("added above");
    let (lumped_at, base_at) = (find(lumped), find(Scales::default()));
    let roads: Vec<RideRoad> = cases.iter().map(|c| RideRoad::new(&c.vehicle, &c.road)).collect::<Result<_>>()?;
    let vehicles: Vec<FullVehicle> =
        cases.iter().map(|c| full.with_vehicle(c.vehicle.clone())).collect::<Result<_>>()?;
    let bar = progress.bar((designs.len() * cases.len()) as u64, &format!("{} map", axle.name()));
    let jobs: Vec<(usize, usize)> = (0..designs.len()).flat_map(|d| (0..cases.len()).map(move |c| (d, c))).collect();
    use rayon::prelude::*;
    let rides: Vec<std::result::Result<Indices, String>> = jobs
        .par_iter()
        .map(|&(d, c)| {
            let case = &cases[c];
            let design = optimum.with(axle, designs[d]);
            let r =
                straight_ride_on(&vehicles[c], &design, &roads[c], case.speed_m_s, case.duration_s, case.transient_s)
                    .map(|rec| ride_indices(&rec, axle))
                    .map_err(|e| format!("{}: {e}", case.name));
            bar.inc(1);
            r
        })
        .collect();
    bar.finish_and_clear();
    let ride = |d: usize, c: usize| &rides[d * cases.len() + c];
    let rule = settings.rule;
    let base: Vec<Indices> = (0..cases.len())
        .map(|c| match ride(base_at, c) {
            Ok(i) if i.is_finite() && rule.terms().filter(|(_, w)| *w != 0.0).all(|(index, _)| i.get(index) > 0.0) => {
                Ok(*i)
            }
            Ok(i) => Err(Error::numerical("base design", format!("{}: indices {i:?} cannot normalise", cases[c].name))),
            Err(e) => Err(Error::numerical("base design", e.clone())),
        })
        .collect::<Result<_>>()?;
    let weights: Vec<f64> = cases.iter().map(|c| c.weight).collect();
    let cell = |d: usize| -> TransferCell {
        let indices: Vec<Indices> = (0..cases.len()).map(|c| *ride(d, c).as_ref().unwrap_or(&Indices::NAN)).collect();
        let failure = (0..cases.len()).find_map(|c| ride(d, c).as_ref().err().cloned());
        let objective = if failure.is_some() {
            f64::INFINITY
        } else {
            let j: Vec<f64> = indices.iter().zip(&base).map(|(i, b)| rule.case_objective(i, b)).collect();
            let v = combine(&j, &weights, settings.combine);
            if v.is_finite() { v } else { f64::INFINITY }
        };
        TransferCell { scales: designs[d], objective, indices, failure }
    };
    let grid: Vec<TransferCell> = (0..cells).map(cell).collect();
    let names = cases.iter().map(|c| c.name.clone()).collect();
    let lumped_cell = cell(lumped_at);
    Ok(TransferMap::new(axle, *settings, names, spring, damper, grid, base, lumped_cell))
}
