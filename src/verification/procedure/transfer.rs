//! Does the lumped optimum hold on the full vehicle? The seed's objective (eqs 21-22) computed
//! from a full-vehicle straight ride ([`super::ride`]), and the map of it over one axle's two
//! scales: the indices of a record, their normalisation and combination over cases, the best
//! cell, the lumped optimum's rank on the map and the gap in scales. The runs themselves are
//! composed by `pipeline::transfer`.
//!
//! The indices of one axle, as the lumped models define them:
//! - I1, the ISO 2631-1 Wk-weighted RMS of the body's vertical acceleration: for the front (the
//!   quarter car's axle, whose body is one corner on one track) the mean of the two front
//!   corners' a_w; for the rear (the half car's, whose body acceleration is at its CoG over the
//!   axle's centre) a_w at the body point over the rear axle's centre;
//! - road holding, the mean over the axle's two wheels of either the tyre-load range max - min
//!   (the seed's I2) or the dynamic load coefficient DLC = std(F_z) / static F_z (Cebon,
//!   *Handbook of Vehicle-Road Interaction*, 1999), with the lever-rule static load;
//! - I3, the RMS body roll angle (counted for the rear only, as the half car's eq 22).

use super::ride::RideRecord;
use crate::foundation::characteristic::Scales;
pub use crate::foundation::objective::{Combination, RoadHolding};
use crate::foundation::signal::iso2631::{FrequencyWeighter, Weighting};
use crate::foundation::statistics::dynamic_load_coefficient;
use crate::foundation::vehicle::AxlePosition;
use serde::Serialize;

/// The objective's settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TransferSettings {
    /// Weights (w1, w2, w3) of I1, road holding and I3; w3 counts for the rear only.
    pub weights: [f64; 3],
    /// The road-holding index.
    pub road_holding: RoadHolding,
    /// How cases combine.
    pub combine: Combination,
    /// Spring-scale bounds the map is clipped into.
    pub spring_bounds: (f64, f64),
    /// Damper-scale bounds the map is clipped into.
    pub damper_bounds: (f64, f64),
}

impl Default for TransferSettings {
    /// Unit weights, the tyre-load range, the mean over cases, the seed problem's bounds
    /// (spring [0.5, 2], damper [0.3, 3]).
    fn default() -> Self {
        TransferSettings {
            weights: [1.0; 3],
            road_holding: RoadHolding::TyreForceRange,
            combine: Combination::WeightedMean,
            spring_bounds: (0.5, 2.0),
            damper_bounds: (0.3, 3.0),
        }
    }
}

/// The indices of one axle from one full-vehicle ride.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RideIndices {
    /// I1: Wk-weighted RMS body vertical acceleration (m/s^2).
    pub body_accel_wrms_m_s2: f64,
    /// Road holding: tyre-load range (N) or DLC (1), mean of the axle's two wheels.
    pub road_holding: f64,
    /// I3: RMS body roll angle (rad).
    pub roll_rms_rad: f64,
}

impl RideIndices {
    /// All three finite.
    pub fn is_finite(&self) -> bool {
        self.body_accel_wrms_m_s2.is_finite() && self.road_holding.is_finite() && self.roll_rms_rad.is_finite()
    }
}

fn rms(x: &[f64]) -> f64 {
    (x.iter().map(|v| v * v).sum::<f64>() / x.len().max(1) as f64).sqrt()
}

/// The indices of `axle` from `record` (see the module docs).
pub fn ride_indices(record: &RideRecord, axle: AxlePosition, road_holding: RoadHolding) -> RideIndices {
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
    let holding = |i: usize| {
        let f = &record.tyre_load_n[i];
        match road_holding {
            RoadHolding::TyreForceRange => {
                let (lo, hi) = f.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| (lo.min(v), hi.max(v)));
                hi - lo
            }
            RoadHolding::DynamicLoadCoefficient => dynamic_load_coefficient(f, record.static_tyre_load_n[i]),
        }
    };
    RideIndices {
        body_accel_wrms_m_s2: body,
        road_holding: 0.5 * (holding(wheels[0]) + holding(wheels[1])),
        roll_rms_rad: rms(&record.roll_rad),
    }
}

/// One case's objective: `w1 I1 / I1_0 + w2 RH / RH_0` (+ `w3 I3 / I3_0` for the rear), the
/// base design's indices `base` in the denominators. The base design itself gives exactly the
/// sum of the weights counted.
pub fn case_objective(i: &RideIndices, base: &RideIndices, axle: AxlePosition, weights: [f64; 3]) -> f64 {
    let mut j = weights[0] * (i.body_accel_wrms_m_s2 / base.body_accel_wrms_m_s2)
        + weights[1] * (i.road_holding / base.road_holding);
    if axle == AxlePosition::Rear {
        j += weights[2] * (i.roll_rms_rad / base.roll_rms_rad);
    }
    j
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
    pub indices: Vec<RideIndices>,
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
    pub base: Vec<RideIndices>,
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
        base: Vec<RideIndices>,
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
