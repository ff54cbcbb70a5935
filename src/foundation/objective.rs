//! The choices the lumped and the full-vehicle objectives share (eqs 21-22 over a study's
//! cases): which road-holding index the second weight counts, and how the cases' objectives
//! combine into one. Both halves compute the indices themselves (`seed::objective` from the
//! lumped models, `verification::procedure::transfer` from the rapier vehicle); these types and
//! the combination rule are defined once, here.

use serde::{Deserialize, Serialize};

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

/// How the cases' objectives combine into one (study-file key `combine`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Combination {
    /// Weighted mean over every case and realisation.
    #[default]
    WeightedMean,
    /// The worst case: the largest of the cases' objectives, each a mean over its realisations.
    WorstCase,
}

impl Combination {
    /// Combines `(case, weight, objective)` rows (a case may have several rows, one per road
    /// realisation): `sum w j / sum w`, or the largest over the cases of each case's mean.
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
                for (case, _, j) in rows {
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
