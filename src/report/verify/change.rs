//! Paired changes of the verification metrics (issue: verify with the study's statistics): per
//! metric the change optimised minus default on each road realisation, its Student-t 95 %
//! interval, and a verdict against the metric's practical threshold.

use crate::foundation::statistics::{ChangeVerdict, MeanInterval, paired_difference};
use crate::verification::metrics::Metrics;
use crate::verification::procedure::compare::Comparison;
use crate::verification::sim::CORNERS;

/// What a metric measures, for its practical threshold (see [`PRACTICAL_THRESHOLDS`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Quantity {
    /// Roll angle.
    Roll,
    /// Roll rate.
    RollRate,
    /// Yaw rate (peak and RMS).
    YawRate,
    /// Lateral acceleration.
    LateralAcceleration,
    /// Sideslip at the centre of gravity.
    Sideslip,
    /// Lateral deviation from the reference path.
    PathDeviation,
    /// Cones touched.
    ConeHits,
    /// Two-wheel lift.
    WheelLift,
    /// Tyre-load range (max - min).
    TyreLoadRange,
    /// Dynamic load coefficient.
    DynamicLoadCoefficient,
    /// ISO 2631-1 Wk-weighted RMS body acceleration.
    RideComfort,
}

/// A practical threshold: the largest change of a metric that does not matter, relative to the
/// default design's mean or absolute (in the metric's unit).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Threshold {
    /// A fraction of |the default design's mean|.
    Relative(f64),
    /// A value in the metric's unit.
    Absolute(f64),
}

impl Threshold {
    /// The threshold in the metric's unit for a default design whose mean is `default_mean`.
    pub fn value(self, default_mean: f64) -> f64 {
        match self {
            Threshold::Relative(f) => f * default_mean.abs(),
            Threshold::Absolute(h) => h,
        }
    }
}

/// One row of [`PRACTICAL_THRESHOLDS`].
#[derive(Debug, Clone, Copy, serde::Serialize)]
pub struct PracticalThreshold {
    /// The quantity.
    pub quantity: Quantity,
    /// Its threshold.
    pub threshold: Threshold,
    /// Why (docs/commands.md, "Reading the paired verdicts", gives the sources).
    pub reason: &'static str,
}

/// The practical threshold of every quantity `verify` compares: a paired change whose whole
/// 95 % interval lies within it is *negligible*. ridelab's choices; the reasons are in
/// docs/commands.md.
pub const PRACTICAL_THRESHOLDS: [PracticalThreshold; 11] = [
    PracticalThreshold {
        quantity: Quantity::Roll,
        threshold: Threshold::Relative(0.02),
        reason: "2 % of the default's roll: below what repeat test-track runs resolve",
    },
    PracticalThreshold {
        quantity: Quantity::RollRate,
        threshold: Threshold::Relative(0.02),
        reason: "2 % of the default's roll rate, as for roll",
    },
    PracticalThreshold {
        quantity: Quantity::YawRate,
        threshold: Threshold::Relative(0.02),
        reason: "2 % of the default's yaw rate (issue 17's example)",
    },
    PracticalThreshold {
        quantity: Quantity::LateralAcceleration,
        threshold: Threshold::Relative(0.02),
        reason: "2 % of the default's lateral acceleration, as for yaw rate",
    },
    PracticalThreshold {
        quantity: Quantity::Sideslip,
        threshold: Threshold::Relative(0.02),
        reason: "2 % of the default's sideslip, as for yaw rate",
    },
    PracticalThreshold {
        quantity: Quantity::PathDeviation,
        threshold: Threshold::Absolute(0.02),
        reason: "0.02 m: a tenth of the 0.2 m or so the ISO 3888-1 lanes leave each side of the van",
    },
    PracticalThreshold {
        quantity: Quantity::ConeHits,
        threshold: Threshold::Absolute(0.0),
        reason: "none: one cone fails the test",
    },
    PracticalThreshold {
        quantity: Quantity::WheelLift,
        threshold: Threshold::Absolute(0.005),
        reason: "5 mm: a tenth of NHTSA's 50.8 mm (2 in) tip-up criterion",
    },
    PracticalThreshold {
        quantity: Quantity::TyreLoadRange,
        threshold: Threshold::Relative(0.02),
        reason: "2 % of the default's range, as for the handling metrics",
    },
    PracticalThreshold {
        quantity: Quantity::DynamicLoadCoefficient,
        threshold: Threshold::Relative(0.02),
        reason: "2 % of the default's DLC, as for the handling metrics",
    },
    PracticalThreshold {
        quantity: Quantity::RideComfort,
        threshold: Threshold::Relative(0.05),
        reason: "5 %: just under the 5.2 to 6.5 % difference thresholds of seated occupants for vertical vibration magnitude",
    },
];

/// The threshold of `q` from [`PRACTICAL_THRESHOLDS`].
pub fn threshold(q: Quantity) -> Threshold {
    PRACTICAL_THRESHOLDS.iter().find(|t| t.quantity == q).map(|t| t.threshold).expect("every quantity has a threshold")
}

/// The scalar metrics compared in the report, with their labels and quantities.
fn rows(m: &Metrics) -> Vec<(String, f64, Quantity)> {
    use Quantity as Q;
    let mut r = vec![
        ("max |roll| (deg)".to_string(), m.max_abs_roll_deg, Q::Roll),
        ("max |roll rate| (deg/s)".into(), m.max_abs_roll_rate_deg_s, Q::RollRate),
        ("peak yaw rate (deg/s)".into(), m.peak_yaw_rate_deg_s, Q::YawRate),
        ("RMS yaw rate (deg/s)".into(), m.rms_yaw_rate_deg_s, Q::YawRate),
        ("peak lateral acceleration (m/s^2)".into(), m.peak_lateral_accel_m_s2, Q::LateralAcceleration),
        ("max |sideslip| (deg)".into(), m.max_abs_sideslip_deg, Q::Sideslip),
        ("max path deviation (m)".into(), m.max_path_deviation_m, Q::PathDeviation),
        ("cone hits".into(), m.cone_hits.len() as f64, Q::ConeHits),
        ("max two-wheel lift (m)".into(), m.max_two_wheel_lift_m, Q::WheelLift),
    ];
    for (k, c) in CORNERS.iter().enumerate() {
        r.push((format!("tyre-load range {c} (N)"), m.tyre_load_range_n[k], Q::TyreLoadRange));
    }
    for (k, c) in CORNERS.iter().enumerate() {
        r.push((format!("dynamic load coefficient {c}"), m.dynamic_load_coefficient[k], Q::DynamicLoadCoefficient));
    }
    for (k, c) in CORNERS.iter().chain(["seat"].iter()).enumerate() {
        r.push((format!("Wk-weighted body acceleration RMS {c} (m/s^2)"), m.body_accel_wk_rms_m_s2[k], Q::RideComfort));
    }
    let w = &m.whole_run;
    r.extend([
        ("whole run: max |roll| (deg)".to_string(), w.max_abs_roll_deg, Q::Roll),
        ("whole run: max |roll rate| (deg/s)".into(), w.max_abs_roll_rate_deg_s, Q::RollRate),
        ("whole run: peak yaw rate (deg/s)".into(), w.peak_yaw_rate_deg_s, Q::YawRate),
        ("whole run: peak lateral acceleration (m/s^2)".into(), w.peak_lateral_accel_m_s2, Q::LateralAcceleration),
        ("whole run: max |sideslip| (deg)".into(), w.max_abs_sideslip_deg, Q::Sideslip),
    ]);
    r
}

/// One metric of a comparison over its realisations: both designs' means and the paired change.
#[derive(Debug, Clone, serde::Serialize)]
pub struct ChangeRow {
    /// The metric, as the report labels it.
    pub label: String,
    /// What it measures.
    pub quantity: Quantity,
    /// Mean with the default curves.
    pub default_mean: f64,
    /// Mean with the optimised curves.
    pub optimised_mean: f64,
    /// The value with the default curves on each realisation, the file's own road first.
    pub default_values: Vec<f64>,
    /// The value with the optimised curves on each realisation.
    pub optimised_values: Vec<f64>,
    /// The paired change, optimised minus default on each realisation: its mean and 95 %
    /// Student-t interval (half-width NaN, in JSON null, for one realisation).
    pub change: MeanInterval,
    /// The practical threshold in the metric's unit (from [`PRACTICAL_THRESHOLDS`] and the
    /// default's mean).
    pub threshold: f64,
    /// `significant`, `not significant` or `negligible`; `None` without an interval.
    pub verdict: Option<ChangeVerdict>,
    /// The verdict in words, or why there is none (one realisation, a speed search).
    pub verdict_text: String,
}

/// Why a comparison's rows have no interval, if they have none.
fn no_interval(c: &Comparison) -> Option<String> {
    if let Some(sc) = &c.search {
        return Some(format!("speed search, one run at {}: no realisations, no interval", sc.shown.label()));
    }
    if let Some(sc) = &c.series {
        return Some(format!("amplitude series, one run at {}: no realisations, no interval", sc.shown.label()));
    }
    (c.realisations.len() < 2).then(|| "one realisation: no interval".to_string())
}

/// Every report row of `c`: the paired change of each metric over its realisations.
pub fn change_rows(c: &Comparison) -> Vec<ChangeRow> {
    type Rows = Vec<(String, f64, Quantity)>;
    let per: Vec<(Rows, Rows)> = c.realisations.iter().map(|(d, o)| (rows(d), rows(o))).collect();
    let none = no_interval(c);
    (0..per[0].0.len())
        .map(|k| {
            let d: Vec<f64> = per.iter().map(|(d, _)| d[k].1).collect();
            let o: Vec<f64> = per.iter().map(|(_, o)| o[k].1).collect();
            let (label, _, quantity) = per[0].0[k].clone();
            let change = paired_difference(&o, &d);
            let default_mean = MeanInterval::of(&d).mean;
            let threshold = threshold(quantity).value(default_mean);
            let verdict = if none.is_some() { None } else { ChangeVerdict::of(&change, threshold) };
            let verdict_text = match (&none, verdict) {
                (None, Some(v)) => v.word().to_string(),
                (Some(why), _) => why.clone(),
                (None, None) => "no interval".to_string(),
            };
            ChangeRow {
                label,
                quantity,
                default_mean,
                optimised_mean: MeanInterval::of(&o).mean,
                default_values: d,
                optimised_values: o,
                change,
                threshold,
                verdict,
                verdict_text,
            }
        })
        .collect()
}
