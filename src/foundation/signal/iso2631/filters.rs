//! The two realisations of an ISO 2631-1 weighting: in the frequency domain by FFT (exact for
//! periodic records) and in the time domain by a causal cascade of bilinear-transformed biquads.

use super::{Weighting, omega, response, rms};
use rustfft::num_complex::Complex;
use rustfft::{Fft, FftPlanner};
use std::f64::consts::{PI, SQRT_2};
use std::fmt;
use std::sync::Arc;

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
pub(super) struct AnalogBiquad {
    pub(super) b: [f64; 3],
    pub(super) a: [f64; 3],
    /// Characteristic frequency (Hz) at which the bilinear transform is pre-warped; `None`
    /// for a unity stage.
    f0_hz: Option<f64>,
}

impl AnalogBiquad {
    const UNITY: AnalogBiquad = AnalogBiquad { b: [1.0, 0.0, 0.0], a: [1.0, 0.0, 0.0], f0_hz: None };

    /// The four stages of ISO 2631-1:1997 eqs. A.1 to A.4 in polynomial form.
    pub(super) fn stages(weighting: Weighting) -> [AnalogBiquad; 4] {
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
