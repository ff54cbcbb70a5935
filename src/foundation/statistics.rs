//! Sample statistics for results over road realisations: the mean with its two-sided 95 %
//! confidence interval from Student's t distribution (the realisations are independent draws of
//! the road), and paired differences of two designs on the same realisations (common random
//! numbers, Law & Kelton, *Simulation Modeling and Analysis*, ch. 10-11).

use serde::Serialize;

/// Two-sided 97.5 % quantiles `t_{0.975, nu}` of Student's t distribution for `nu` = 1 to 30
/// degrees of freedom (any statistics table, e.g. NIST/SEMATECH e-Handbook 1.3.6.7.2).
const T_975: [f64; 30] = [
    12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160, 2.145, 2.131, 2.120,
    2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042,
];

/// `t_{0.975, nu}`: from the table up to 30 degrees of freedom, above it the large-sample
/// expansion `z + (z^3 + z) / (4 nu)` with `z = 1.95996` (within 0.1 % of the exact value).
pub fn t_975(nu: usize) -> f64 {
    match nu {
        0 => f64::INFINITY,
        1..=30 => T_975[nu - 1],
        _ => {
            let z = 1.959_964;
            z + (z * z * z + z) / (4.0 * nu as f64)
        }
    }
}

/// A sample mean with its 95 % confidence interval `mean +- t_{0.975, n-1} s / sqrt(n)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MeanInterval {
    /// Sample mean.
    pub mean: f64,
    /// Half-width of the 95 % confidence interval; NaN for a single value (no interval).
    pub half_width: f64,
    /// Sample standard deviation (n - 1 in the denominator); NaN for a single value.
    pub std_dev: f64,
    /// Number of values.
    pub n: usize,
}

impl MeanInterval {
    /// The mean and 95 % interval of `values` (at least one).
    pub fn of(values: &[f64]) -> MeanInterval {
        let n = values.len();
        let mean = values.iter().sum::<f64>() / n as f64;
        if n < 2 {
            return MeanInterval { mean, half_width: f64::NAN, std_dev: f64::NAN, n };
        }
        let var = values.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / (n - 1) as f64;
        let std_dev = var.sqrt();
        MeanInterval { mean, half_width: t_975(n - 1) * std_dev / (n as f64).sqrt(), std_dev, n }
    }

    /// Lower end of the interval.
    pub fn low(&self) -> f64 {
        self.mean - self.half_width
    }

    /// Upper end of the interval.
    pub fn high(&self) -> f64 {
        self.mean + self.half_width
    }

    /// The interval lies wholly above zero (a significant positive difference at the 5 % level).
    pub fn above_zero(&self) -> bool {
        self.half_width.is_finite() && self.low() > 0.0
    }

    /// The interval lies wholly below zero.
    pub fn below_zero(&self) -> bool {
        self.half_width.is_finite() && self.high() < 0.0
    }

    /// `mean +- half_width` formatted with `digits` decimals (`mean (n = 1)` without interval).
    pub fn text(&self, digits: usize) -> String {
        if self.half_width.is_finite() {
            format!("{:.d$} ± {:.d$}", self.mean, self.half_width, d = digits)
        } else {
            format!("{:.d$} (one realisation, no interval)", self.mean, d = digits)
        }
    }
}

/// The paired differences `a_i - b_i` of two designs on the same realisations, with their mean
/// and 95 % interval: the road's own variation cancels in each difference.
pub fn paired_difference(a: &[f64], b: &[f64]) -> MeanInterval {
    assert_eq!(a.len(), b.len(), "paired samples of equal length");
    let d: Vec<f64> = a.iter().zip(b).map(|(x, y)| x - y).collect();
    MeanInterval::of(&d)
}

/// What a paired change of two designs amounts to at the 5 % level, given a practical threshold
/// `h` (the largest change of no practical consequence, >= 0): *negligible* when the whole 95 %
/// interval lies within `[-h, h]` (the change may be real, but it is too small to matter: an
/// equivalence test in the manner of Schuirmann's two one-sided tests, J. Pharmacokin.
/// Biopharm. 15, 1987); otherwise *significant* when the interval excludes zero, *not
/// significant* when it holds zero.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ChangeVerdict {
    /// The whole interval lies within the practical threshold.
    Negligible,
    /// The interval excludes zero and reaches beyond the threshold.
    Significant,
    /// The interval holds zero and reaches beyond the threshold.
    NotSignificant,
}

impl ChangeVerdict {
    /// The verdict on the paired difference `d` against the threshold `h`; `None` without an
    /// interval (a single realisation).
    pub fn of(d: &MeanInterval, h: f64) -> Option<ChangeVerdict> {
        if !d.half_width.is_finite() {
            return None;
        }
        Some(if d.low() >= -h && d.high() <= h {
            ChangeVerdict::Negligible
        } else if d.above_zero() || d.below_zero() {
            ChangeVerdict::Significant
        } else {
            ChangeVerdict::NotSignificant
        })
    }

    /// The verdict in words: `significant`, `not significant`, `negligible`.
    pub fn word(self) -> &'static str {
        match self {
            ChangeVerdict::Negligible => "negligible",
            ChangeVerdict::Significant => "significant",
            ChangeVerdict::NotSignificant => "not significant",
        }
    }
}

/// Smallest, largest, mean and sample standard deviation of `values`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Spread {
    /// Smallest value.
    pub min: f64,
    /// Largest value.
    pub max: f64,
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation (NaN for one value).
    pub std_dev: f64,
}

impl Spread {
    /// The spread of `values` (at least one).
    pub fn of(values: &[f64]) -> Spread {
        let m = MeanInterval::of(values);
        Spread {
            min: values.iter().copied().fold(f64::INFINITY, f64::min),
            max: values.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            mean: m.mean,
            std_dev: m.std_dev,
        }
    }

    /// `max - min`.
    pub fn range(&self) -> f64 {
        self.max - self.min
    }
}

/// The dynamic load coefficient of a tyre-load record (Cebon, *Handbook of Vehicle-Road
/// Interaction*, 1999), `DLC = sigma(F_z) / F_z,static`, sigma the standard deviation of the load
/// about its record mean, accumulated sample by sample: the sums of the departures
/// `d = F_z - F_z,static` and of their squares give `sigma^2 = E[d^2] - E[d]^2` (the departures
/// from the static load are small beside it, so the difference loses no precision that matters).
/// The one DLC of both halves: the lumped models stream their loads into it, the full vehicle
/// feeds its recorded loads through [`dynamic_load_coefficient`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DynamicLoad {
    static_load_n: f64,
    count: usize,
    sum_n: f64,
    sq_sum_n2: f64,
}

impl DynamicLoad {
    /// An empty record about `static_load_n` (N).
    pub fn new(static_load_n: f64) -> DynamicLoad {
        DynamicLoad { static_load_n, count: 0, sum_n: 0.0, sq_sum_n2: 0.0 }
    }

    /// Adds one tyre-load sample (N).
    #[inline(always)]
    pub fn add(&mut self, load_n: f64) {
        let d = load_n - self.static_load_n;
        self.sum_n += d;
        self.sq_sum_n2 += d * d;
        self.count += 1;
    }

    /// The DLC of the samples added (NaN for none).
    pub fn value(&self) -> f64 {
        if self.count == 0 {
            return f64::NAN;
        }
        let n = self.count as f64;
        let mean = self.sum_n / n;
        let variance = (self.sq_sum_n2 / n - mean * mean).max(0.0);
        variance.sqrt() / self.static_load_n
    }
}

/// The dynamic load coefficient of a recorded tyre load about `static_load_n` ([`DynamicLoad`]).
pub fn dynamic_load_coefficient(loads_n: &[f64], static_load_n: f64) -> f64 {
    let mut d = DynamicLoad::new(static_load_n);
    for &f in loads_n {
        d.add(f);
    }
    d.value()
}
