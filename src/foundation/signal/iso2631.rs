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

use rustfft::num_complex::Complex;
use rustfft::{Fft, FftPlanner};
use std::f64::consts::{PI, SQRT_2};
use std::fmt;
use std::str::FromStr;
use std::sync::Arc;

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

/// Frequency-domain weighting of a record of fixed length (the method of the seed paper):
/// FFT, multiplication of bin `k` by `H(j 2 pi k fs / N)` from [`response`], inverse FFT.
///
/// The record is treated as one period of a periodic signal, so a sine with an integer
/// number of cycles in the record is weighted exactly by `|H(f)|` and `arg H(f)`. The
/// spectrum of the real input is Hermitian and the weighting keeps it so (bin `N - k` is
/// multiplied by `conj(H(f_k))`); the DC bin is set to 0 (as `H(0) = 0`); the Nyquist bin of
/// an even-length record, a real sequence `(-1)^n`, is multiplied by `Re H(fs/2)`, which is
/// exactly what a continuous sinusoid at `fs/2` delivers at the sample instants.
///
/// Built once for a length and sample rate (gain table and FFT plans precomputed), then
/// [`apply`](Self::apply) reuses its buffers and does not allocate. Even lengths use one
/// complex FFT of length `N/2` (the standard packing of a real sequence into a complex one);
/// odd lengths use a complex FFT of length `N`. Any length works.
#[derive(Clone)]
pub struct FrequencyWeighter {
    weighting: Weighting,
    len: usize,
    sample_rate_hz: f64,
    plan: Plan,
}

/// The FFT machinery for one record length.
#[derive(Clone)]
enum Plan {
    /// `N = 0` or `N = 1`: the output is all zeros (only a DC bin exists).
    Trivial,
    /// `N = 2M`: the record packed into `M` complex samples; see [`weight_even`].
    Even {
        /// `P[k]`, `k = 0..M`, with the inverse-FFT scale `1/M` folded in.
        p: Vec<Complex<f64>>,
        /// `Q[k]`, `k = 0..M`, with `1/M` folded in.
        q: Vec<Complex<f64>>,
        forward: Arc<dyn Fft<f64>>,
        inverse: Arc<dyn Fft<f64>>,
        /// `z[n] = x[2n] + j x[2n+1]` and then `Z = FFT_M(z)`, length `M`.
        packed: Vec<Complex<f64>>,
        /// `Z'[k]` and then `z' = IFFT_M(Z')`, length `M`.
        weighted: Vec<Complex<f64>>,
        scratch: Vec<Complex<f64>>,
    },
    /// `N` odd: complex FFT of length `N`.
    Odd {
        /// `G[k] = H(k fs / N)` for `k = 0..=(N-1)/2`, `G[0] = 0`.
        gain: Vec<Complex<f64>>,
        forward: Arc<dyn Fft<f64>>,
        inverse: Arc<dyn Fft<f64>>,
        buffer: Vec<Complex<f64>>,
        scratch: Vec<Complex<f64>>,
    },
}

impl fmt::Debug for FrequencyWeighter {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("FrequencyWeighter")
            .field("weighting", &self.weighting)
            .field("len", &self.len)
            .field("sample_rate_hz", &self.sample_rate_hz)
            .finish_non_exhaustive()
    }
}

impl FrequencyWeighter {
    /// Prepares the weighting of records of `len` samples taken at `sample_rate_hz`.
    ///
    /// # Panics
    /// If `sample_rate_hz` is not finite and positive.
    pub fn new(weighting: Weighting, len: usize, sample_rate_hz: f64) -> Self {
        assert!(
            sample_rate_hz.is_finite() && sample_rate_hz > 0.0,
            "FrequencyWeighter: sample rate must be finite and > 0, got {sample_rate_hz}"
        );
        let bin_hz = sample_rate_hz / len as f64;
        let mut planner = FftPlanner::<f64>::new();
        let zero = Complex::new(0.0, 0.0);
        // Gain of bin `k` of an `N`-point spectrum of a real record: 0 at DC, `Re H` at the
        // Nyquist bin, `H(f_k)` below it and `conj H(f_(N-k))` above it.
        let bin_gain = |k: usize| {
            if k == 0 {
                zero
            } else if 2 * k == len {
                Complex::new(response(weighting, k as f64 * bin_hz).re, 0.0)
            } else if 2 * k < len {
                response(weighting, k as f64 * bin_hz)
            } else {
                response(weighting, (len - k) as f64 * bin_hz).conj()
            }
        };
        let plan = if len < 2 {
            Plan::Trivial
        } else if len.is_multiple_of(2) {
            let m = len / 2;
            let scale = 1.0 / m as f64;
            let (mut p, mut q) = (Vec::with_capacity(m), Vec::with_capacity(m));
            for k in 0..m {
                let (g_k, g_km) = (bin_gain(k), bin_gain(k + m));
                let (sum, difference) = (0.5 * (g_k + g_km), 0.5 * (g_k - g_km));
                let (sin, cos) = (2.0 * PI * k as f64 / len as f64).sin_cos();
                p.push(scale * (sum - difference * sin));
                q.push(scale * Complex::new(0.0, cos) * difference);
            }
            let forward = planner.plan_fft_forward(m);
            let inverse = planner.plan_fft_inverse(m);
            let scratch_len = forward.get_inplace_scratch_len().max(inverse.get_inplace_scratch_len());
            Plan::Even {
                p,
                q,
                forward,
                inverse,
                packed: vec![zero; m],
                weighted: vec![zero; m],
                scratch: vec![zero; scratch_len],
            }
        } else {
            let gain = (0..=len / 2).map(bin_gain).collect();
            let forward = planner.plan_fft_forward(len);
            let inverse = planner.plan_fft_inverse(len);
            let scratch_len = forward.get_inplace_scratch_len().max(inverse.get_inplace_scratch_len());
            Plan::Odd { gain, forward, inverse, buffer: vec![zero; len], scratch: vec![zero; scratch_len] }
        };
        FrequencyWeighter { weighting, len, sample_rate_hz, plan }
    }

    /// The weighting applied.
    pub fn weighting(&self) -> Weighting {
        self.weighting
    }

    /// The record length this weighter was built for.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether the record length is 0.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The sample rate (Hz) this weighter was built for.
    pub fn sample_rate_hz(&self) -> f64 {
        self.sample_rate_hz
    }

    /// Writes the weighted record of `input` into `output`. Does not allocate.
    ///
    /// # Panics
    /// If `input.len()` or `output.len()` differs from the length given to [`new`](Self::new).
    pub fn apply(&mut self, input: &[f64], output: &mut [f64]) {
        assert_eq!(input.len(), self.len, "FrequencyWeighter::apply: input length");
        assert_eq!(output.len(), self.len, "FrequencyWeighter::apply: output length");
        match &mut self.plan {
            Plan::Trivial => output.fill(0.0),
            Plan::Even { p, q, forward, inverse, packed, weighted, scratch } => {
                weight_even(input, output, p, q, &**forward, &**inverse, packed, weighted, scratch)
            }
            Plan::Odd { gain, forward, inverse, buffer, scratch } => {
                weight_odd(input, output, gain, &**forward, &**inverse, buffer, scratch)
            }
        }
    }

    /// RMS of the weighted record, `a_w` (ISO 2631-1 eq 1), without forming it: by Parseval's
    /// theorem the packed output `z' = IFFT_M(Z')` (1/M folded into `Z'`) has
    /// `sum |z'_n|^2 = M sum |Z'_k|^2`, so `a_w^2 = (M / N) sum |Z'_k|^2 = sum |Z'_k|^2 / 2`.
    /// Equals `rms` of [`FrequencyWeighter::apply`]'s output to rounding, at half the cost.
    pub fn weighted_rms(&mut self, input: &[f64]) -> f64 {
        assert_eq!(input.len(), self.len, "FrequencyWeighter::weighted_rms: input length");
        match &mut self.plan {
            Plan::Trivial => 0.0,
            Plan::Even { p, q, forward, packed, weighted, scratch, .. } => {
                packed_weighted_spectrum(input, p, q, &**forward, packed, weighted, scratch);
                (0.5 * weighted.iter().map(|z| z.norm_sqr()).sum::<f64>()).sqrt()
            }
            Plan::Odd { .. } => {
                let mut output = vec![0.0; self.len];
                self.apply(input, &mut output);
                rms(&output)
            }
        }
    }
}

/// Even length `N = 2M`, by the standard packing of a real record into half as many complex
/// samples. With `z[n] = x[2n] + j x[2n+1]`, `Z = FFT_M(z)`, `W = exp(-j 2 pi / N)` and
/// `theta_k = 2 pi k / N`, the transforms of the even and odd samples are
/// `E[k] = (Z[k] + conj Z[M-k]) / 2` and `O[k] = (Z[k] - conj Z[M-k]) / 2j` (`Z` periodic in
/// `M`), and the spectrum of `x` is the butterfly `X[k] = E[k] + W^k O[k]`,
/// `X[k+M] = E[k] - W^k O[k]`. Weighting, `Y = G X`, and inverting the butterfly,
/// `E'[k] = (Y[k] + Y[k+M]) / 2`, `O'[k] = W^-k (Y[k] - Y[k+M]) / 2`, give the packed transform
/// of the output `Z'[k] = E'[k] + j O'[k]` as a two-term linear map of `Z`:
///
/// `Z'[k] = P[k] Z[k] + Q[k] conj Z[M-k]`, `P = S - D sin(theta_k)`, `Q = j D cos(theta_k)`,
/// with `S = (G[k] + G[k+M]) / 2` and `D = (G[k] - G[k+M]) / 2`.
///
/// `IFFT_M(Z') / M` then holds `y[2n] + j y[2n+1]`.
#[allow(clippy::too_many_arguments)]
fn weight_even(
    input: &[f64],
    output: &mut [f64],
    p: &[Complex<f64>],
    q: &[Complex<f64>],
    forward: &dyn Fft<f64>,
    inverse: &dyn Fft<f64>,
    packed: &mut [Complex<f64>],
    weighted: &mut [Complex<f64>],
    scratch: &mut [Complex<f64>],
) {
    packed_weighted_spectrum(input, p, q, forward, packed, weighted, scratch);
    inverse.process_with_scratch(weighted, scratch);

    for (pair, z) in output.chunks_exact_mut(2).zip(weighted.iter()) {
        pair[0] = z.re;
        pair[1] = z.im;
    }
}

/// The packed transform `Z'` of the weighted record (see [`weight_even`]), into `weighted`.
fn packed_weighted_spectrum(
    input: &[f64],
    p: &[Complex<f64>],
    q: &[Complex<f64>],
    forward: &dyn Fft<f64>,
    packed: &mut [Complex<f64>],
    weighted: &mut [Complex<f64>],
    scratch: &mut [Complex<f64>],
) {
    for (z, pair) in packed.iter_mut().zip(input.chunks_exact(2)) {
        *z = Complex::new(pair[0], pair[1]);
    }
    forward.process_with_scratch(packed, scratch);
    // Z'[k] = P[k] Z[k] + Q[k] conj Z[M-k], with Z[M] = Z[0].
    let m = packed.len();
    weighted[0] = p[0] * packed[0] + q[0] * packed[0].conj();
    for k in 1..m {
        weighted[k] = p[k] * packed[k] + q[k] * packed[m - k].conj();
    }
}

/// Odd length `N`: full complex FFT; bin `k` times `G[k]`, bin `N - k` times `conj G[k]`.
fn weight_odd(
    input: &[f64],
    output: &mut [f64],
    gain: &[Complex<f64>],
    forward: &dyn Fft<f64>,
    inverse: &dyn Fft<f64>,
    buffer: &mut [Complex<f64>],
    scratch: &mut [Complex<f64>],
) {
    let n = buffer.len();
    for (b, &x) in buffer.iter_mut().zip(input) {
        *b = Complex::new(x, 0.0);
    }
    forward.process_with_scratch(buffer, scratch);
    buffer[0] = Complex::new(0.0, 0.0);
    for (k, &g) in gain.iter().enumerate().skip(1) {
        buffer[k] *= g;
        buffer[n - k] *= g.conj();
    }
    inverse.process_with_scratch(buffer, scratch);
    let scale = 1.0 / n as f64;
    for (y, b) in output.iter_mut().zip(buffer.iter()) {
        *y = b.re * scale;
    }
}

/// Frequency-domain weighting of one record; see [`FrequencyWeighter`] (build that once when
/// weighting many records of the same length).
pub fn weight_frequency_domain(weighting: Weighting, signal: &[f64], sample_rate_hz: f64) -> Vec<f64> {
    let mut output = vec![0.0; signal.len()];
    FrequencyWeighter::new(weighting, signal.len(), sample_rate_hz).apply(signal, &mut output);
    output
}

/// One analogue stage as a ratio of quadratics in `s`, coefficients in ascending powers:
/// `(b0 + b1 s + b2 s^2) / (a0 + a1 s + a2 s^2)`.
#[derive(Debug, Clone, Copy)]
struct AnalogBiquad {
    b: [f64; 3],
    a: [f64; 3],
    /// Characteristic frequency (Hz) at which the bilinear transform is pre-warped; `None`
    /// for a unity stage.
    f0_hz: Option<f64>,
}

impl AnalogBiquad {
    const UNITY: AnalogBiquad = AnalogBiquad { b: [1.0, 0.0, 0.0], a: [1.0, 0.0, 0.0], f0_hz: None };

    /// The four stages of ISO 2631-1:1997 eqs. A.1 to A.4 in polynomial form.
    fn stages(weighting: Weighting) -> [AnalogBiquad; 4] {
        let p = weighting.parameters();
        let (w1, w2, w3, w4) = (omega(p.f1), omega(p.f2), omega(p.f3), omega(p.f4));
        let high_pass = AnalogBiquad { b: [0.0, 0.0, 1.0], a: [w1 * w1, SQRT_2 * w1, 1.0], f0_hz: Some(p.f1) };
        let low_pass = AnalogBiquad { b: [w2 * w2, 0.0, 0.0], a: [w2 * w2, SQRT_2 * w2, 1.0], f0_hz: Some(p.f2) };
        let transition =
            AnalogBiquad { b: [1.0, 1.0 / w3, 0.0], a: [1.0, 1.0 / (p.q4 * w4), 1.0 / (w4 * w4)], f0_hz: Some(p.f4) };
        let step = match p.step {
            Some(st) => {
                let (w5, w6) = (omega(st.f5), omega(st.f6));
                let g = (w5 / w6) * (w5 / w6);
                AnalogBiquad {
                    b: [g, g / (st.q5 * w5), g / (w5 * w5)],
                    a: [1.0, 1.0 / (st.q6 * w6), 1.0 / (w6 * w6)],
                    f0_hz: Some((st.f5 * st.f6).sqrt()),
                }
            }
            None => AnalogBiquad::UNITY,
        };
        [high_pass, low_pass, transition, step]
    }

    /// The digital biquad given by the bilinear transform `s = K (1 - z^-1) / (1 + z^-1)`,
    /// pre-warped so that the analogue and digital responses agree at `f0`:
    /// `K = w0 / tan(w0 T / 2)`. A stage with `f0` at or above the Nyquist frequency, or
    /// without `f0`, uses the plain transform `K = 2 / T`.
    fn bilinear(&self, sample_rate_hz: f64) -> Biquad {
        let k = match self.f0_hz {
            Some(f0) if f0 < 0.5 * sample_rate_hz => {
                let w0 = omega(f0);
                w0 / (w0 / (2.0 * sample_rate_hz)).tan()
            }
            _ => 2.0 * sample_rate_hz,
        };
        let [b0, b1, b2] = self.b;
        let [a0, a1, a2] = self.a;
        let k2 = k * k;
        let norm = a0 + a1 * k + a2 * k2;
        Biquad {
            b: [(b0 + b1 * k + b2 * k2) / norm, 2.0 * (b0 - b2 * k2) / norm, (b0 - b1 * k + b2 * k2) / norm],
            a: [2.0 * (a0 - a2 * k2) / norm, (a0 - a1 * k + a2 * k2) / norm],
            state: [0.0; 2],
        }
    }
}

/// A digital biquad `(b0 + b1 z^-1 + b2 z^-2) / (1 + a1 z^-1 + a2 z^-2)` in transposed
/// direct form II.
#[derive(Debug, Clone, Copy)]
struct Biquad {
    b: [f64; 3],
    /// `[a1, a2]`.
    a: [f64; 2],
    state: [f64; 2],
}

impl Biquad {
    fn step(&mut self, x: f64) -> f64 {
        let y = self.b[0] * x + self.state[0];
        self.state[0] = self.b[1] * x - self.a[0] * y + self.state[1];
        self.state[1] = self.b[2] * x - self.a[1] * y;
        y
    }
}

/// Causal time-domain realisation of a weighting (ISO 2631-1:1997 Annex A permits analogue or
/// digital filters): the cascade of the four stages, each mapped to a digital biquad by the
/// bilinear transform pre-warped at the stage's characteristic frequency (`f1`, `f2`, `f4`,
/// and `sqrt(f5 f6)` for the upward step).
///
/// Accuracy limit: the bilinear transform compresses the frequency axis away from the
/// pre-warp frequencies, so the response matches [`response`] only for frequencies well below
/// the Nyquist frequency; for `Wk` and `Wd` the sample rate must lie well above
/// `2 f2 = 200 Hz`. At 1000 Hz the gain error from 0.5 Hz to 25 Hz is below 0.2 % (largest at
/// 25 Hz, growing as `(f/fs)^2`; below 10 Hz it is under 0.01 %). A
/// stage whose characteristic frequency is at or above the Nyquist frequency cannot be
/// pre-warped and uses the plain transform. Unlike [`FrequencyWeighter`] the output has a
/// start-up transient (the `Wk` high-pass settles in a few seconds).
#[derive(Debug, Clone)]
pub struct TimeDomainFilter {
    weighting: Weighting,
    sections: [Biquad; 4],
}

impl TimeDomainFilter {
    /// Designs the filter for `sample_rate_hz`, with zero initial state.
    ///
    /// # Panics
    /// If `sample_rate_hz` is not finite and positive.
    pub fn new(weighting: Weighting, sample_rate_hz: f64) -> Self {
        assert!(
            sample_rate_hz.is_finite() && sample_rate_hz > 0.0,
            "TimeDomainFilter: sample rate must be finite and > 0, got {sample_rate_hz}"
        );
        let sections = AnalogBiquad::stages(weighting).map(|stage| stage.bilinear(sample_rate_hz));
        TimeDomainFilter { weighting, sections }
    }

    /// The weighting realised.
    pub fn weighting(&self) -> Weighting {
        self.weighting
    }

    /// Returns the filter to zero initial state.
    pub fn reset(&mut self) {
        for section in &mut self.sections {
            section.state = [0.0; 2];
        }
    }

    /// Filters one sample.
    pub fn step(&mut self, x: f64) -> f64 {
        self.sections.iter_mut().fold(x, |v, section| section.step(v))
    }

    /// Filters a signal sample by sample, continuing from the current state.
    pub fn process(&mut self, signal: &[f64]) -> Vec<f64> {
        signal.iter().map(|&x| self.step(x)).collect()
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
