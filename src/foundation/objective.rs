//! The seed's objective (eqs 21-22), defined once for both halves: the performance indices as
//! one set keyed by [`Index`], which lumped model counts which index ([`Model::counts`]), the
//! weighted, normalised sum of one operating case ([`ObjectiveRule::case_objective`]), the
//! road-holding choice, the combination over a study's cases and the default design bounds.
//! `seed::objective` computes the indices from the lumped models, `verification::procedure::
//! transfer` from the rapier vehicle; both score them here, so the lumped optimum and its
//! full-vehicle check are scored by the same rule.
//!
//! A new index is one [`Index`] variant, one field of [`IndexSet`] and its definition where the
//! indices are computed (and a column where they are written).

use crate::foundation::vehicle::AxlePosition;
use serde::{Deserialize, Serialize};

/// Bounds of the spring scale C_k (seed eq 15) that the optimisers and maps stay in, unless a
/// problem or study file sets its own: the seed problem's [0.5, 2].
pub const DEFAULT_SPRING_BOUNDS: (f64, f64) = (0.5, 2.0);

/// Bounds of the damper scale C_c (seed eq 15): the seed problem's [0.3, 3].
pub const DEFAULT_DAMPER_BOUNDS: (f64, f64) = (0.3, 3.0);

/// Which lumped model scores an axle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Model {
    /// Quarter car (eqs 1-2), indices I1, I2 (eq 21).
    Quarter,
    /// Half car (eqs 3-8), indices I1, I2, I3 (eq 22).
    Half,
}

impl Model {
    /// `quarter` or `half`.
    pub fn name(self) -> &'static str {
        match self {
            Model::Quarter => "quarter",
            Model::Half => "half",
        }
    }

    /// The axle the seed optimises with this model: front (independent) for the quarter car,
    /// rear (solid axle) for the half car.
    pub fn default_axle(self) -> AxlePosition {
        match self {
            Model::Quarter => AxlePosition::Front,
            Model::Half => AxlePosition::Rear,
        }
    }

    /// Whether this model's objective counts `index`: the body acceleration and the road holding
    /// always; the roll angle only on the half car, the only lumped model that can roll (eq 22
    /// against eq 21). This is the one place that says so: the lumped objective, the full-vehicle
    /// map and the reports all ask it.
    pub fn counts(self, index: Index) -> bool {
        match index {
            Index::BodyAccelWrms | Index::TyreForceRange | Index::DynamicLoadCoefficient => true,
            Index::RollRms => self == Model::Half,
        }
    }

    /// Whether the roll index counts ([`Model::counts`] of [`Index::RollRms`]).
    pub fn counts_roll(self) -> bool {
        self.counts(Index::RollRms)
    }
}

/// One performance index.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Index {
    /// I1: RMS of the ISO 2631-1 Wk-weighted body vertical acceleration a_w (m/s^2).
    BodyAccelWrms,
    /// I2: tyre-force range max - min (N) (eq 21), the mean of the axle's wheels.
    TyreForceRange,
    /// I3: RMS body roll angle (rad) (eq 22).
    RollRms,
    /// Dynamic load coefficient std(F_z) / F_z,static (-) (Cebon 1999), the mean of the axle's
    /// wheels: the road-holding index that does not grow with the record length.
    DynamicLoadCoefficient,
}

impl Index {
    /// Every index, in the order of [`IndexSet`]'s fields.
    pub const ALL: [Index; 4] =
        [Index::BodyAccelWrms, Index::TyreForceRange, Index::RollRms, Index::DynamicLoadCoefficient];

    /// The index's key in files (the [`IndexSet`] field name, with its unit).
    pub fn key(self) -> &'static str {
        match self {
            Index::BodyAccelWrms => "body_accel_wrms_m_s2",
            Index::TyreForceRange => "tyre_force_range_n",
            Index::RollRms => "roll_rms_rad",
            Index::DynamicLoadCoefficient => "dynamic_load_coefficient",
        }
    }
}

/// A value per [`Index`]: the indices themselves ([`Indices`]), or per index a statistic of them.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct IndexSet<T> {
    /// I1: Wk-weighted RMS body vertical acceleration (m/s^2).
    pub body_accel_wrms_m_s2: T,
    /// I2: tyre-force range max - min (N) (eq 21); for an axle the mean of its two wheels.
    pub tyre_force_range_n: T,
    /// I3: RMS body roll angle (rad) (eq 22); 0 where the model cannot roll (quarter car).
    pub roll_rms_rad: T,
    /// Dynamic load coefficient (-) (Cebon 1999); for an axle the mean of its two wheels.
    pub dynamic_load_coefficient: T,
}

/// The performance indices of one design on one ride.
pub type Indices = IndexSet<f64>;

impl<T: Copy> IndexSet<T> {
    /// The set with `f(index)` for every index.
    pub fn from_fn(mut f: impl FnMut(Index) -> T) -> IndexSet<T> {
        IndexSet {
            body_accel_wrms_m_s2: f(Index::BodyAccelWrms),
            tyre_force_range_n: f(Index::TyreForceRange),
            roll_rms_rad: f(Index::RollRms),
            dynamic_load_coefficient: f(Index::DynamicLoadCoefficient),
        }
    }

    /// The value of `index`.
    pub fn get(&self, index: Index) -> T {
        match index {
            Index::BodyAccelWrms => self.body_accel_wrms_m_s2,
            Index::TyreForceRange => self.tyre_force_range_n,
            Index::RollRms => self.roll_rms_rad,
            Index::DynamicLoadCoefficient => self.dynamic_load_coefficient,
        }
    }

    /// `f` applied to every value.
    pub fn map<U: Copy>(&self, mut f: impl FnMut(T) -> U) -> IndexSet<U> {
        IndexSet::from_fn(|i| f(self.get(i)))
    }

    /// `f` applied to the values of `self` and `other` index by index.
    pub fn zip<U: Copy, V: Copy>(&self, other: &IndexSet<U>, mut f: impl FnMut(T, U) -> V) -> IndexSet<V> {
        IndexSet::from_fn(|i| f(self.get(i), other.get(i)))
    }
}

impl Indices {
    /// Every index 1 (the placeholder normalisation before the base design is known).
    pub const UNIT: Indices = IndexSet {
        body_accel_wrms_m_s2: 1.0,
        tyre_force_range_n: 1.0,
        roll_rms_rad: 1.0,
        dynamic_load_coefficient: 1.0,
    };
    /// Every index 0.
    pub const ZERO: Indices = IndexSet {
        body_accel_wrms_m_s2: 0.0,
        tyre_force_range_n: 0.0,
        roll_rms_rad: 0.0,
        dynamic_load_coefficient: 0.0,
    };
    /// Every index NaN (a design that could not be evaluated).
    pub const NAN: Indices = IndexSet {
        body_accel_wrms_m_s2: f64::NAN,
        tyre_force_range_n: f64::NAN,
        roll_rms_rad: f64::NAN,
        dynamic_load_coefficient: f64::NAN,
    };

    /// Every index finite.
    pub fn is_finite(&self) -> bool {
        Index::ALL.iter().all(|&i| self.get(i).is_finite())
    }

    /// The road-holding index `choice` names.
    pub fn road_holding(&self, choice: RoadHolding) -> f64 {
        self.get(choice.index())
    }
}

/// The road-holding index of the objective (study-file key `road_holding`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RoadHolding {
    /// The seed's I2, the tyre-force range max - min (eq 21): an extreme value, it grows with the
    /// record length.
    #[default]
    TyreForceRange,
    /// The dynamic load coefficient std(F_z) / F_z,static (Cebon 1999), which does not grow
    /// with the record length.
    DynamicLoadCoefficient,
}

impl RoadHolding {
    /// The index this choice weights by w2.
    pub fn index(self) -> Index {
        match self {
            RoadHolding::TyreForceRange => Index::TyreForceRange,
            RoadHolding::DynamicLoadCoefficient => Index::DynamicLoadCoefficient,
        }
    }
}

/// The rule that turns one case's indices into its objective (eqs 21-22): which model scores
/// (and so which indices count), the weights, the road-holding index and the normalisation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ObjectiveRule {
    /// The lumped model whose eq (21 or 22) applies.
    pub model: Model,
    /// Weights (w1, w2, w3) of I1, road holding and I3; w3 counts only where the model counts
    /// roll.
    pub weights: [f64; 3],
    /// The road-holding index weighted by w2.
    pub road_holding: RoadHolding,
    /// Divide each index by the base design's (scales 1, 1) on the same case.
    pub normalise: bool,
}

impl ObjectiveRule {
    /// The indices this rule counts, each with its weight: (I1, w1), (road holding, w2) and,
    /// where the model counts roll, (I3, w3).
    pub fn terms(&self) -> impl Iterator<Item = (Index, f64)> + '_ {
        [
            (Index::BodyAccelWrms, self.weights[0]),
            (self.road_holding.index(), self.weights[1]),
            (Index::RollRms, self.weights[2]),
        ]
        .into_iter()
        .filter(|(i, _)| self.model.counts(*i))
    }

    /// One case's objective `sum w_i I_i / I_i,0` over the indices counted (eq 21: I1 and road
    /// holding; eq 22: and I3), `I_i,0` the base design's `base` when normalising (else 1). The
    /// base design itself scores exactly the sum of the weights counted.
    pub fn case_objective(&self, indices: &Indices, base: &Indices) -> f64 {
        self.terms().map(|(index, w)| w * indices.get(index) / if self.normalise { base.get(index) } else { 1.0 }).sum()
    }
}

/// How the cases' objectives combine into one (study-file key `combine`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Combination {
    /// Weighted mean over every case and realisation.
    #[default]
    WeightedMean,
    /// The worst case: the largest of the cases' objectives, each a mean over its realisations,
    /// over the cases of non-zero weight.
    WorstCase,
}

impl Combination {
    /// Combines `(case, weight, objective)` rows (a case may have several rows, one per road
    /// realisation): `sum w j / sum w`, or the largest over the cases of weight > 0 of each case's
    /// mean.
    pub fn combine(self, rows: impl IntoIterator<Item = (usize, f64, f64)>) -> f64 {
        match self {
            Combination::WeightedMean => {
                let (mut sum, mut weight) = (0.0, 0.0);
                for (_, w, j) in rows {
                    sum += w * j;
                    weight += w;
                }
                sum / weight
            }
            Combination::WorstCase => {
                let mut per_case: Vec<(f64, usize)> = Vec::new();
                // A case of weight 0 is in the study to be reported, not to decide the optimum.
                for (case, _, j) in rows.into_iter().filter(|(_, w, _)| *w != 0.0) {
                    if per_case.len() <= case {
                        per_case.resize(case + 1, (0.0, 0));
                    }
                    per_case[case].0 += j;
                    per_case[case].1 += 1;
                }
                per_case.iter().filter(|(_, k)| *k > 0).map(|(s, k)| s / *k as f64).fold(f64::NEG_INFINITY, f64::max)
            }
        }
    }
}
