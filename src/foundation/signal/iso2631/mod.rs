//! Whole-body vibration: frequency weighting and comfort metrics of ISO 2631-1:1997,
//! *Mechanical vibration and shock — Evaluation of human exposure to whole-body vibration —
//! Part 1: General requirements*.
//!
//! * Frequency weightings (ISO 2631-1:1997 Annex A, Table A.2): [`Weighting::Wk`] for vertical
//!   (z-axis) seat vibration, [`Weighting::Wd`] for horizontal (x, y) vibration and
//!   [`Weighting::Wf`] for motion sickness. Each is the product of four analogue stages
//!   `H(s) = Hh(s) Hl(s) Ht(s) Hs(s)`, evaluated by [`response`].
//! * Two realisations of the weighting: [`FrequencyWeighter`] (FFT, multiply by `H(j 2 pi f_k)`,
//!   inverse FFT — exact for periodic records) and [`TimeDomainFilter`] (causal IIR cascade of
//!   bilinear-transformed biquads).
//! * Metrics: weighted r.m.s. acceleration `a_w` (clause 6.1, eq. 1, [`rms`]), fourth-power
//!   vibration dose value (clause 6.3.2, eq. 5, [`vdv`]), crest factor (clause 6.2.1,
//!   [`crest_factor`]) and the comfort reaction scale of Annex C (clause C.2.3, [`comfort_band`]).
//!
//! Units are SI throughout: acceleration in m/s^2, frequency in Hz, VDV in m/s^1.75.
//!
//! The two realisations of the weighting are in [`filters`].

pub mod filters;

pub use filters::{FrequencyWeighter, TimeDomainFilter, weight_frequency_domain};

use rustfft::num_complex::Complex;
use std::f64::consts::{PI, SQRT_2};
use std::str::FromStr;

/// A frequency weighting of ISO 2631-1:1997 (Annex A, Table A.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Weighting {
    /// `Wk`: vertical (z-axis) acceleration at the seat, for health, comfort and perception.
    Wk,
    /// `Wd`: horizontal (x- and y-axis) acceleration at the seat.
    Wd,
    /// `Wf`: vertical acceleration, for the incidence of motion sickness (clause 9).
    Wf,
}

impl Weighting {
    /// All weightings, in the order of ISO 2631-1:1997 Table A.2 used here.
    pub const ALL: [Weighting; 3] = [Weighting::Wk, Weighting::Wd, Weighting::Wf];

    /// The lower-case name (`"wk"`, `"wd"`, `"wf"`), as accepted by [`FromStr`] and used by serde.
    pub fn name(&self) -> &'static str {
        match self {
            Weighting::Wk => "wk",
            Weighting::Wd => "wd",
            Weighting::Wf => "wf",
        }
    }

    /// The frequency range the weighting evaluates (Hz): 0.5 to 80 Hz for health, comfort and
    /// perception (`Wk`, `Wd`), 0.1 to 0.5 Hz for motion sickness (`Wf`) (ISO 2631-1:1997
    /// clauses 7 and 8 for health and comfort, clause 9 for motion sickness).
    pub fn band_hz(&self) -> (f64, f64) {
        match self {
            Weighting::Wk | Weighting::Wd => (0.5, 80.0),
            Weighting::Wf => (0.1, 0.5),
        }
    }

    /// The least sample rate (Hz) that resolves the whole band: twice its top (Nyquist), 160 Hz
    /// for `Wk` and `Wd`, 1 Hz for `Wf`. Below it the weighting sees only part of the band.
    pub fn min_sample_rate_hz(&self) -> f64 {
        2.0 * self.band_hz().1
    }

    /// The stage parameters of ISO 2631-1:1997 Table A.2.
    fn parameters(self) -> Parameters {
        match self {
            Weighting::Wk => Parameters {
                f1: 0.4,
                f2: 100.0,
                f3: 12.5,
                f4: 12.5,
                q4: 0.63,
                step: Some(Step { f5: 2.37, q5: 0.91, f6: 3.35, q6: 0.91 }),
            },
            Weighting::Wd => Parameters { f1: 0.4, f2: 100.0, f3: 2.0, f4: 2.0, q4: 0.63, step: None },
            Weighting::Wf => Parameters {
                f1: 0.08,
                f2: 0.63,
                f3: f64::INFINITY,
                f4: 0.25,
                q4: 0.86,
                step: Some(Step { f5: 0.0625, q5: 0.80, f6: 0.1, q6: 0.80 }),
            },
        }
    }
}

impl FromStr for Weighting {
    type Err = String;

    /// Parses `wk`, `wd` or `wf`, ignoring case.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Weighting::ALL
            .into_iter()
            .find(|w| w.name().eq_ignore_ascii_case(s.trim()))
            .ok_or_else(|| format!("unknown frequency weighting `{s}`; expected one of wk, wd, wf"))
    }
}

/// Corner frequencies (Hz) and quality factors of one weighting (ISO 2631-1:1997 Table A.2).
/// `f3 = inf` means the a-v transition has no numerator zero.
#[derive(Debug, Clone, Copy)]
struct Parameters {
    f1: f64,
    f2: f64,
    f3: f64,
    f4: f64,
    q4: f64,
    /// The upward step; absent (unity) for `Wd`.
    step: Option<Step>,
}

/// Parameters of the upward-step stage.
#[derive(Debug, Clone, Copy)]
struct Step {
    f5: f64,
    q5: f64,
    f6: f64,
    q6: f64,
}

/// Angular frequency `w = 2 pi f` (rad/s) of a frequency in Hz.
fn omega(f_hz: f64) -> f64 {
    2.0 * PI * f_hz
}

/// Band-limiting high-pass (ISO 2631-1:1997 eq. A.1): `Hh = s^2 / (s^2 + sqrt(2) w1 s + w1^2)`.
fn band_limit_high_pass(s: Complex<f64>, w1: f64) -> Complex<f64> {
    s * s / (s * s + SQRT_2 * w1 * s + w1 * w1)
}

/// Band-limiting low-pass (eq. A.2): `Hl = w2^2 / (s^2 + sqrt(2) w2 s + w2^2)`.
fn band_limit_low_pass(s: Complex<f64>, w2: f64) -> Complex<f64> {
    w2 * w2 / (s * s + SQRT_2 * w2 * s + w2 * w2)
}

/// Acceleration-velocity transition (eq. A.3):
/// `Ht = (1 + s/w3) / (1 + s/(Q4 w4) + s^2/w4^2)`.
fn transition(s: Complex<f64>, w3: f64, w4: f64, q4: f64) -> Complex<f64> {
    (1.0 + s / w3) / (1.0 + s / (q4 * w4) + s * s / (w4 * w4))
}

/// Upward step (eq. A.4):
/// `Hs = (w5/w6)^2 (1 + s/(Q5 w5) + s^2/w5^2) / (1 + s/(Q6 w6) + s^2/w6^2)`.
fn upward_step(s: Complex<f64>, w5: f64, q5: f64, w6: f64, q6: f64) -> Complex<f64> {
    let gain = (w5 / w6) * (w5 / w6);
    gain * (1.0 + s / (q5 * w5) + s * s / (w5 * w5)) / (1.0 + s / (q6 * w6) + s * s / (w6 * w6))
}

/// The complex frequency response `H(j 2 pi f)` of a weighting, the product of the four
/// stages of ISO 2631-1:1997 Annex A (eqs. A.1 to A.4) with the parameters of Table A.2.
///
/// `f_hz = 0` gives 0 (the band-limiting high-pass blocks DC); `H(-f) = conj(H(f))`.
pub fn response(weighting: Weighting, f_hz: f64) -> Complex<f64> {
    if f_hz == 0.0 {
        return Complex::new(0.0, 0.0);
    }
    let p = weighting.parameters();
    let s = Complex::new(0.0, omega(f_hz));
    let h = band_limit_high_pass(s, omega(p.f1))
        * band_limit_low_pass(s, omega(p.f2))
        * transition(s, omega(p.f3), omega(p.f4), p.q4);
    match p.step {
        Some(st) => h * upward_step(s, omega(st.f5), st.q5, omega(st.f6), st.q6),
        None => h,
    }
}

/// Root-mean-square value `sqrt(mean(x^2))` (ISO 2631-1:1997 clause 6.1, eq. 1: applied to a
/// weighted signal it is the weighted r.m.s. acceleration `a_w`): the one of [`crate::foundation::signal`].
pub use super::rms;

/// Fourth-power vibration dose value `VDV = (integral a_w^4 dt)^(1/4)` in m/s^1.75
/// (ISO 2631-1:1997 clause 6.3.2, eq. 5), the integral by the rectangle rule
/// `sum a_w[i]^4 / fs` over the whole record.
pub fn vdv(a_w: &[f64], sample_rate_hz: f64) -> f64 {
    let dt = 1.0 / sample_rate_hz;
    (a_w.iter().map(|v| (v * v) * (v * v)).sum::<f64>() * dt).powf(0.25)
}

/// Crest factor `max|a_w| / a_w` (ISO 2631-1:1997 clause 6.2.1): the peak of the weighted
/// signal over its r.m.s. value. 0 for an empty or all-zero signal.
pub fn crest_factor(a_w: &[f64]) -> f64 {
    let r = rms(a_w);
    if r == 0.0 {
        return 0.0;
    }
    a_w.iter().fold(0.0_f64, |m, v| m.max(v.abs())) / r
}

/// Comfort reaction bands of ISO 2631-1:1997 Annex C (clause C.2.3), in m/s^2; the bands
/// overlap and only consecutive bands do.
const COMFORT_BANDS: [(f64, f64, &str); 6] = [
    (f64::NEG_INFINITY, 0.315, "not uncomfortable"),
    (0.315, 0.63, "a little uncomfortable"),
    (0.5, 1.0, "fairly uncomfortable"),
    (0.8, 1.6, "uncomfortable"),
    (1.25, 2.5, "very uncomfortable"),
    (2.0, f64::INFINITY, "extremely uncomfortable"),
];

/// Labels of the overlaps of bands `i` and `i + 1` of [`COMFORT_BANDS`] (the first two bands
/// only touch, so entry 0 is never returned; it keeps the indices aligned).
const COMFORT_OVERLAPS: [&str; 5] = [
    "not uncomfortable / a little uncomfortable",
    "a little uncomfortable / fairly uncomfortable",
    "fairly uncomfortable / uncomfortable",
    "uncomfortable / very uncomfortable",
    "very uncomfortable / extremely uncomfortable",
];

/// The likely comfort reaction to a weighted r.m.s. acceleration (ISO 2631-1:1997 Annex C,
/// clause C.2.3): "less than 0.315 m/s^2 not uncomfortable; 0.315 to 0.63 a little
/// uncomfortable; 0.5 to 1 fairly uncomfortable; 0.8 to 1.6 uncomfortable; 1.25 to 2.5 very
/// uncomfortable; greater than 2 extremely uncomfortable". Bounds are inclusive except the
/// open ends `< 0.315` and `> 2`. In an overlap both labels are returned, joined by ` / `
/// (e.g. `"a little uncomfortable / fairly uncomfortable"` for 0.55). `NaN` gives
/// `"undefined"`.
pub fn comfort_band(a_w_m_s2: f64) -> &'static str {
    let a = a_w_m_s2;
    let contains = |i: usize| {
        let (lo, hi, _) = COMFORT_BANDS[i];
        let above_lo = if i == COMFORT_BANDS.len() - 1 { a > lo } else { a >= lo };
        let below_hi = if i == 0 { a < hi } else { a <= hi };
        above_lo && below_hi
    };
    match (0..COMFORT_BANDS.len()).find(|&i| contains(i)) {
        None => "undefined",
        Some(i) if i + 1 < COMFORT_BANDS.len() && contains(i + 1) => COMFORT_OVERLAPS[i],
        Some(i) => COMFORT_BANDS[i].2,
    }
}

/// Comfort evaluation of one acceleration record (ISO 2631-1:1997 clauses 6 and 8, Annex C).
#[derive(Debug, Clone, serde::Serialize)]
pub struct ComfortReport {
    /// The frequency weighting applied.
    pub weighting: Weighting,
    /// Weighted r.m.s. acceleration `a_w` (m/s^2), clause 6.1.
    pub a_w: f64,
    /// Unweighted r.m.s. of the raw record (m/s^2), mean not removed.
    pub a_rms: f64,
    /// Vibration dose value of the weighted record (m/s^1.75), clause 6.3.2.
    pub vdv: f64,
    /// Crest factor of the weighted record, clause 6.2.1.
    pub crest_factor: f64,
    /// Comfort reaction label(s) of Annex C for `a_w`, see [`comfort_band`].
    pub band: String,
}

/// Weights `accel_m_s2` (sampled at `sample_rate_hz`) in the frequency domain
/// ([`weight_frequency_domain`]) and evaluates `a_w`, VDV, crest factor and comfort band; the
/// unweighted r.m.s. is that of the raw record.
pub fn assess(weighting: Weighting, accel_m_s2: &[f64], sample_rate_hz: f64) -> ComfortReport {
    let weighted = weight_frequency_domain(weighting, accel_m_s2, sample_rate_hz);
    let a_w = rms(&weighted);
    ComfortReport {
        weighting,
        a_w,
        a_rms: rms(accel_m_s2),
        vdv: vdv(&weighted, sample_rate_hz),
        crest_factor: crest_factor(&weighted),
        band: comfort_band(a_w).to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::filters::AnalogBiquad;
    use super::*;

    /// The polynomial stages used by the time-domain filter multiply to [`response`].
    #[test]
    fn analog_stages_match_response() {
        for w in Weighting::ALL {
            for i in 0..200 {
                let f = 0.01 * 1.05_f64.powi(i);
                let s = Complex::new(0.0, omega(f));
                let h: Complex<f64> = AnalogBiquad::stages(w)
                    .iter()
                    .map(|st| {
                        let [b0, b1, b2] = st.b;
                        let [a0, a1, a2] = st.a;
                        (b0 + b1 * s + b2 * s * s) / (a0 + a1 * s + a2 * s * s)
                    })
                    .product();
                let r = response(w, f);
                assert!((h - r).norm() <= 1e-12 * r.norm(), "{w:?} {f} Hz: {h} vs {r}");
            }
        }
    }
}
