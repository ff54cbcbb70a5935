//! Road spectra: ISO 8608 classes and the Robson (Kamash-Robson) form of seed eq 17.

use super::key;
use crate::foundation::error::{Error, Result};
use std::fmt;
use std::str::FromStr;

/// ISO 8608 reference spatial frequency `n0`, cycle/m.
pub const N0_CYCLE_PER_M: f64 = 0.1;

/// ISO 8608 spatial-frequency band `[0.011, 2.83]` cycle/m over which
/// [`Profile::estimate_gd_n0_m3`] fits `G_d(n0)` (eight whole octaves from 0.011).
pub const ISO_FIT_BAND_CYCLE_PER_M: (f64, f64) = (0.011, 2.83);

/// ISO 8608 road class.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum RoadClass {
    /// `G_d(n0) = 16e-6` m^3 (very good).
    #[serde(alias = "a")]
    A,
    /// `G_d(n0) = 64e-6` m^3 (good).
    #[serde(alias = "b")]
    B,
    /// `G_d(n0) = 256e-6` m^3 (average).
    #[serde(alias = "c")]
    C,
    /// `G_d(n0) = 1024e-6` m^3 (poor).
    #[serde(alias = "d")]
    D,
    /// `G_d(n0) = 4096e-6` m^3 (very poor).
    #[serde(alias = "e")]
    E,
    /// `G_d(n0) = 16384e-6` m^3.
    #[serde(alias = "f")]
    F,
    /// `G_d(n0) = 65536e-6` m^3.
    #[serde(alias = "g")]
    G,
    /// `G_d(n0) = 262144e-6` m^3.
    #[serde(alias = "h")]
    H,
}

impl RoadClass {
    /// All classes, best first.
    pub const ALL: [RoadClass; 8] = [
        RoadClass::A,
        RoadClass::B,
        RoadClass::C,
        RoadClass::D,
        RoadClass::E,
        RoadClass::F,
        RoadClass::G,
        RoadClass::H,
    ];

    /// Geometric-mean displacement PSD at `n0 = 0.1` cycle/m, m^3 (= m^2 per cycle/m):
    /// `16e-6 * 4^index`.
    pub fn gd_n0_m3(&self) -> f64 {
        16e-6 * 4f64.powi(*self as i32)
    }

    /// The class letter.
    pub fn letter(&self) -> char {
        (b'A' + *self as u8) as char
    }
}

impl fmt::Display for RoadClass {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.letter())
    }
}

impl FromStr for RoadClass {
    type Err = String;

    /// One letter `A`..`H`, either case, surrounding whitespace ignored.
    fn from_str(s: &str) -> std::result::Result<Self, Self::Err> {
        let t = s.trim();
        let mut chars = t.chars();
        match (chars.next().map(|c| c.to_ascii_uppercase()), chars.next()) {
            (Some(c @ 'A'..='H'), None) => Ok(RoadClass::ALL[(c as u8 - b'A') as usize]),
            _ => Err(format!("`{s}` is not an ISO 8608 road class (one letter A to H)")),
        }
    }
}

/// The ISO 8608 class whose range holds `gd_n0_m3` (m^3). Class `i` (A = 0) covers
/// `[16e-6 4^i / 2, 16e-6 4^i * 2)`, i.e. boundaries at the geometric mid-points `32e-6 4^i`
/// between class means; a value exactly on a boundary belongs to the rougher class. Values
/// below A's range (including 0 and NaN) give A, values above H's give H.
pub fn classify(gd_n0_m3: f64) -> RoadClass {
    for class in &RoadClass::ALL[..7] {
        if gd_n0_m3.is_nan() || gd_n0_m3 < 2.0 * class.gd_n0_m3() {
            return *class;
        }
    }
    RoadClass::H
}

/// A road-displacement spectrum (one-sided, m^3/cycle against cycle/m).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum Spectrum {
    /// ISO 8608 class mean: `G_d(n0) (n / n0)^-2`, `n0 = 0.1` cycle/m.
    Iso8608 {
        /// Road class, whose geometric mean `G_d(n0)` is used.
        class: RoadClass,
    },
    /// ISO 8608 form with a chosen level and waviness: `G_d(n0) (n / n0)^-w`.
    Iso8608Value {
        /// `G_d(n0)` at `n0 = 0.1` cycle/m, m^3.
        gd_n0_m3: f64,
        /// Waviness `w` (2 in ISO 8608).
        waviness: f64,
    },
    /// Robson / Kamash-Robson (seed eq 17): `C n^-w`.
    Robson {
        /// Roughness coefficient `C`, m^0.5 cycle^1.5 for `w = 2.5` (seed: 250e-8).
        c: f64,
        /// Waviness `w` (2.5 in the seed paper).
        waviness: f64,
    },
}

impl Spectrum {
    /// The form `G(n) = coefficient * n^-waviness` as `(coefficient, waviness)`.
    fn power_law(&self) -> (f64, f64) {
        match self {
            Spectrum::Iso8608 { class } => (class.gd_n0_m3() * N0_CYCLE_PER_M.powi(2), 2.0),
            Spectrum::Iso8608Value { gd_n0_m3, waviness } => (gd_n0_m3 * N0_CYCLE_PER_M.powf(*waviness), *waviness),
            Spectrum::Robson { c, waviness } => (*c, *waviness),
        }
    }

    /// Waviness `w`, the (negated) log-log slope.
    pub fn waviness(&self) -> f64 {
        self.power_law().1
    }

    /// Displacement PSD at spatial frequency `n_cycle_per_m` (> 0), m^3/cycle.
    pub fn psd_m3(&self, n_cycle_per_m: f64) -> f64 {
        let (c, w) = self.power_law();
        c * n_cycle_per_m.powf(-w)
    }

    /// Analytic `integral_{n1}^{n2} G(n) dn`, m^2: the variance of a profile band-limited to
    /// `[n1, n2]` (`0 < n1 <= n2`). For `w = 2` ISO this is `G_d(n0) n0^2 (1/n1 - 1/n2)`.
    pub fn variance_m2(&self, n1: f64, n2: f64) -> f64 {
        let (c, w) = self.power_law();
        // integral n^-w = n1^(1-w) ln(n2/n1) expm1(a)/a with a = (1-w) ln(n2/n1); stable at w = 1.
        let ln_ratio = (n2 / n1).ln();
        let a = (1.0 - w) * ln_ratio;
        let factor = if a.abs() < 1e-300 { 1.0 } else { a.exp_m1() / a };
        c * n1.powf(1.0 - w) * ln_ratio * factor
    }

    /// Checks the parameters; keys are `{key_prefix}.c` etc.
    pub fn validate(&self, key_prefix: &str) -> Result<()> {
        let positive = |name: &str, v: f64| -> Result<()> {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(Error::invalid(key(key_prefix, name), format!("must be a finite number > 0, got {v}")))
            }
        };
        let waviness = |v: f64| -> Result<()> {
            if v.is_finite() && v > 0.0 && v <= 10.0 {
                Ok(())
            } else {
                Err(Error::invalid(key(key_prefix, "waviness"), format!("must lie in (0, 10], got {v}")))
            }
        };
        match self {
            Spectrum::Iso8608 { .. } => Ok(()),
            Spectrum::Iso8608Value { gd_n0_m3, waviness: w } => {
                positive("gd_n0_m3", *gd_n0_m3)?;
                waviness(*w)
            }
            Spectrum::Robson { c, waviness: w } => {
                positive("c", *c)?;
                waviness(*w)
            }
        }
    }
}
