//! Signal processing: RMS, Welch power spectral density and octave-band averaging.
//!
//! Densities are one-sided: a signal's variance equals the integral of its PSD over
//! `[0, sample_rate / 2]`. The frequency unit is whatever the sample rate is in: Hz for time
//! series (`sample_rate` in samples/s), cycle/m for road profiles (`sample_rate = 1 / dx_m`).

use rustfft::FftPlanner;
use rustfft::num_complex::Complex;

/// Root mean square, `sqrt(mean(x^2))` (no mean removal); 0 for an empty slice.
pub fn rms(x: &[f64]) -> f64 {
    if x.is_empty() {
        return 0.0;
    }
    (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt()
}

/// A one-sided power spectral density.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Psd {
    /// Bin frequencies, `k * sample_rate / segment_len` for `k = 0 ..= segment_len / 2` (Hz or
    /// cycle/m).
    pub frequency: Vec<f64>,
    /// Density in units^2 per frequency unit (m^2/Hz, m^3/cycle ...), one-sided.
    pub density: Vec<f64>,
}

impl Psd {
    /// Bin spacing (0 for fewer than two bins).
    pub fn resolution(&self) -> f64 {
        if self.frequency.len() < 2 { 0.0 } else { self.frequency[1] - self.frequency[0] }
    }

    /// Integral of the density by the rectangle rule (`sum density * resolution`): the variance
    /// of the signal, by Parseval.
    pub fn integral(&self) -> f64 {
        self.density.iter().sum::<f64>() * self.resolution()
    }
}

/// Welch's averaged-periodogram PSD of `x` sampled at `sample_rate`.
///
/// Segments of `segment_len` samples overlap by 50 % (hop `segment_len / 2`; a tail shorter
/// than a hop is left out); each has its mean removed and is weighted by a periodic (DFT-even)
/// Hann window `w_i = (1 - cos(2 pi i / L)) / 2`. The averaged `|X_k|^2` is divided by
/// `sample_rate * sum(w^2)` and doubled in every bin except DC and (for even `L`) Nyquist, so
/// the integral of the returned density equals the variance of `x` (Parseval) up to the
/// windowing of non-stationary content. Any segment length works (rustfft plans arbitrary
/// sizes).
///
/// If `x` is shorter than `segment_len`, one segment of `x.len()` samples is used. A segment
/// length below 2 is raised to 2; `x` with fewer than 2 samples gives an empty `Psd`.
/// `sample_rate` must be positive.
pub fn welch_psd(x: &[f64], sample_rate: f64, segment_len: usize) -> Psd {
    let len = segment_len.max(2).min(x.len());
    if len < 2 {
        return Psd { frequency: Vec::new(), density: Vec::new() };
    }
    let hop = (len / 2).max(1);
    let window: Vec<f64> =
        (0..len).map(|i| 0.5 * (1.0 - (2.0 * std::f64::consts::PI * i as f64 / len as f64).cos())).collect();
    let window_power: f64 = window.iter().map(|w| w * w).sum();
    let fft = FftPlanner::<f64>::new().plan_fft_forward(len);
    let bins = len / 2 + 1;
    let mut acc = vec![0.0; bins];
    let mut buf = vec![Complex::new(0.0, 0.0); len];
    let mut scratch = vec![Complex::new(0.0, 0.0); fft.get_inplace_scratch_len()];
    let mut segments = 0usize;
    let mut start = 0usize;
    while start + len <= x.len() {
        let seg = &x[start..start + len];
        let mean = seg.iter().sum::<f64>() / len as f64;
        for ((b, v), w) in buf.iter_mut().zip(seg).zip(&window) {
            *b = Complex::new((v - mean) * w, 0.0);
        }
        fft.process_with_scratch(&mut buf, &mut scratch);
        for (a, b) in acc.iter_mut().zip(&buf) {
            *a += b.norm_sqr();
        }
        segments += 1;
        start += hop;
    }
    let scale = 1.0 / (segments as f64 * sample_rate * window_power);
    let density = acc
        .iter()
        .enumerate()
        .map(|(k, a)| {
            let one_sided = if k == 0 || (len.is_multiple_of(2) && k == len / 2) { 1.0 } else { 2.0 };
            a * scale * one_sided
        })
        .collect();
    let frequency = (0..bins).map(|k| k as f64 * sample_rate / len as f64).collect();
    Psd { frequency, density }
}

/// Octave-band averages of a PSD, for comparing it with a target in dB.
///
/// Bands are `[f, 2f)` for `f = f_lo, 2 f_lo, 4 f_lo, ...`, keeping only whole octaves that end
/// at or below `f_hi`. Each entry is `(geometric band centre f * sqrt(2), arithmetic mean of the
/// densities of the bins with frequency in [f, 2f))`; bands holding no bin are omitted.
/// Averaging the target PSD sampled at the same bins the same way (build a [`Psd`] with the
/// target's densities at `psd.frequency`) gives the like-for-like reference, so the ratio is
/// free of the slope of the spectrum inside the band. `f_lo` must be positive.
pub fn octave_band_means(psd: &Psd, f_lo: f64, f_hi: f64) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    if f_lo.is_nan() || f_lo <= 0.0 || !f_hi.is_finite() {
        return out;
    }
    let mut f = f_lo;
    while 2.0 * f <= f_hi * (1.0 + 1e-12) {
        let (sum, count) = psd
            .frequency
            .iter()
            .zip(&psd.density)
            .filter(|(fr, _)| **fr >= f && **fr < 2.0 * f)
            .fold((0.0, 0usize), |(s, c), (_, d)| (s + d, c + 1));
        if count > 0 {
            out.push((f * std::f64::consts::SQRT_2, sum / count as f64));
        }
        f *= 2.0;
    }
    out
}

/// `10 log10(measured / reference)`, the level difference in dB between two densities.
pub fn db_ratio(measured: f64, reference: f64) -> f64 {
    10.0 * (measured / reference).log10()
}
pub mod iso2631;
