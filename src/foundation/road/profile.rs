//! Two-track road profiles: random synthesis by seed eqs 18-20, discrete disturbances, the ISO
//! 8608 class estimate of a measured profile, and the CSV form.

use super::key;
use super::spectrum::{ISO_FIT_BAND_CYCLE_PER_M, N0_CYCLE_PER_M, RoadClass, Spectrum, classify};
use crate::foundation::error::{Error, InFile, Result};
use crate::foundation::io::{Table, csv_string};
use crate::foundation::signal::{Psd, octave_band_means, rms, welch_psd};
use rand::{RngExt, SeedableRng};
use rustfft::FftPlanner;
use rustfft::num_complex::Complex;
use std::path::Path;

/// Columns of a road-profile CSV file.
pub const CSV_COLUMNS: [&str; 3] = ["x_m", "z_left_m", "z_right_m"];

/// Largest number of samples per track a [`RoadSpec`] may ask for.
pub const MAX_SAMPLES: f64 = 2e7;

/// Largest height of a bump or step and depth of a pothole (m): half a metre is already beyond
/// any kerb or pothole a van drives over.
pub const MAX_DISTURBANCE_M: f64 = 0.5;

/// Which wheel track a disturbance is on, or which track a query reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Track {
    /// Left wheel track.
    Left,
    /// Right wheel track.
    Right,
    /// Both tracks: disturbances go on both; queries return the mean of the two.
    #[default]
    Both,
}

/// A discrete road feature added on top of the random profile. `track` defaults to `both`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum Disturbance {
    /// A raised-cosine (haversine) bump starting at `x_m` and `length_m` long:
    /// `dz = height_m (1 - cos(2 pi (x - x_m) / length_m)) / 2` on `[x_m, x_m + length_m]`,
    /// peaking at `height_m` at `x_m + length_m / 2`, zero elsewhere.
    Bump {
        /// Start of the bump, m.
        x_m: f64,
        /// Length along the road, m.
        length_m: f64,
        /// Peak height (> 0), m.
        height_m: f64,
        /// Track(s) it lies on.
        #[serde(default)]
        track: Track,
    },
    /// A raised-cosine pothole: the bump shape with `-depth_m`, deepest at `x_m + length_m / 2`.
    Pothole {
        /// Start of the pothole, m.
        x_m: f64,
        /// Length along the road, m.
        length_m: f64,
        /// Depth (> 0), m.
        depth_m: f64,
        /// Track(s) it lies on.
        #[serde(default)]
        track: Track,
    },
    /// A step of `height_m` (negative for a step down) that persists to the end of the road,
    /// reached over a half-cosine ramp `dz = height_m (1 - cos(pi (x - x_m) / ramp_m)) / 2` on
    /// `[x_m, x_m + ramp_m]` (zero slope at both ends). `ramp_m = 0` is a sharp step: samples
    /// at `x >= x_m` are raised by `height_m`.
    Step {
        /// Start of the step (or ramp), m.
        x_m: f64,
        /// Height change, m.
        height_m: f64,
        /// Ramp length (>= 0), m.
        ramp_m: f64,
        /// Track(s) it lies on.
        #[serde(default)]
        track: Track,
    },
}

impl Disturbance {
    /// The track(s) it lies on.
    pub fn track(&self) -> Track {
        match self {
            Disturbance::Bump { track, .. } | Disturbance::Pothole { track, .. } | Disturbance::Step { track, .. } => {
                *track
            }
        }
    }

    /// Height added at `x_m` (m), before sampling.
    pub fn dz_m(&self, x: f64) -> f64 {
        let haversine = |x0: f64, len: f64, amp: f64| {
            if x >= x0 && x <= x0 + len {
                amp * 0.5 * (1.0 - (2.0 * std::f64::consts::PI * (x - x0) / len).cos())
            } else {
                0.0
            }
        };
        match *self {
            Disturbance::Bump { x_m, length_m, height_m, .. } => haversine(x_m, length_m, height_m),
            Disturbance::Pothole { x_m, length_m, depth_m, .. } => haversine(x_m, length_m, -depth_m),
            Disturbance::Step { x_m, height_m, ramp_m, .. } => {
                if x < x_m {
                    0.0
                } else if ramp_m <= 0.0 || x >= x_m + ramp_m {
                    height_m
                } else {
                    height_m * 0.5 * (1.0 - (std::f64::consts::PI * (x - x_m) / ramp_m).cos())
                }
            }
        }
    }

    /// `[start, end]` of the x range it changes (`end` infinite for a step).
    fn extent_m(&self) -> (f64, f64) {
        match *self {
            Disturbance::Bump { x_m, length_m, .. } | Disturbance::Pothole { x_m, length_m, .. } => {
                (x_m, x_m + length_m)
            }
            Disturbance::Step { x_m, .. } => (x_m, f64::INFINITY),
        }
    }

    /// Checks it against a road of `road_length_m` sampled at `dx_m`; keys are
    /// `{key_prefix}.length_m` etc.
    pub fn validate(&self, key_prefix: &str, road_length_m: f64, dx_m: f64) -> Result<()> {
        let err = |name: &str, reason: String| Err(Error::invalid(key(key_prefix, name), reason));
        let (x_m, extent) = match *self {
            Disturbance::Bump { x_m, length_m, height_m, .. } => {
                if !(height_m.is_finite() && height_m > 0.0 && height_m <= MAX_DISTURBANCE_M) {
                    return err("height_m", format!("must lie in (0, {MAX_DISTURBANCE_M}] m, got {height_m}"));
                }
                (x_m, Some(length_m))
            }
            Disturbance::Pothole { x_m, length_m, depth_m, .. } => {
                if !(depth_m.is_finite() && depth_m > 0.0 && depth_m <= MAX_DISTURBANCE_M) {
                    return err("depth_m", format!("must lie in (0, {MAX_DISTURBANCE_M}] m, got {depth_m}"));
                }
                (x_m, Some(length_m))
            }
            Disturbance::Step { x_m, height_m, ramp_m, .. } => {
                if !(height_m.is_finite() && height_m.abs() <= MAX_DISTURBANCE_M) {
                    return err(
                        "height_m",
                        format!("must lie in [-{MAX_DISTURBANCE_M}, {MAX_DISTURBANCE_M}] m, got {height_m}"),
                    );
                }
                if !(ramp_m.is_finite() && ramp_m >= 0.0) {
                    return err("ramp_m", format!("must be a finite number >= 0, got {ramp_m}"));
                }
                (x_m, None)
            }
        };
        if !(x_m.is_finite() && (0.0..=road_length_m).contains(&x_m)) {
            return err("x_m", format!("must lie on the road, in [0, {road_length_m}], got {x_m}"));
        }
        if let Some(length_m) = extent
            && !(length_m.is_finite() && length_m >= 2.0 * dx_m)
        {
            return err(
                "length_m",
                format!("must be finite and at least two samples (2 dx_m = {}), got {length_m}", 2.0 * dx_m),
            );
        }
        Ok(())
    }
}

fn default_n_min() -> f64 {
    0.01
}

fn default_n_max() -> f64 {
    10.0
}

/// How to generate a two-track road.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RoadSpec {
    /// Target displacement PSD.
    pub spectrum: Spectrum,
    /// Road length, m; the profile has `round(length_m / dx_m) + 1` samples per track.
    pub length_m: f64,
    /// Sample spacing, m.
    pub dx_m: f64,
    /// Seed of the ChaCha8 phase stream.
    pub seed: u64,
    /// Lowest generated spatial frequency, cycle/m (default 0.01).
    #[serde(default = "default_n_min")]
    pub n_min_cycle_per_m: f64,
    /// Highest generated spatial frequency, cycle/m (default 10; clipped to the Nyquist
    /// frequency `1 / (2 dx_m)`).
    #[serde(default = "default_n_max")]
    pub n_max_cycle_per_m: f64,
    /// Discrete features added after synthesis.
    #[serde(default)]
    pub disturbances: Vec<Disturbance>,
}

impl RoadSpec {
    /// A spec with the default band and no disturbances.
    pub fn new(spectrum: Spectrum, length_m: f64, dx_m: f64, seed: u64) -> RoadSpec {
        RoadSpec {
            spectrum,
            length_m,
            dx_m,
            seed,
            n_min_cycle_per_m: default_n_min(),
            n_max_cycle_per_m: default_n_max(),
            disturbances: Vec::new(),
        }
    }

    /// Samples per track, `round(length_m / dx_m) + 1`.
    pub fn samples(&self) -> usize {
        (self.length_m / self.dx_m).round() as usize + 1
    }

    /// Upper band edge actually generated: `min(n_max, 1 / (2 dx))`, cycle/m.
    pub fn n_max_effective(&self) -> f64 {
        self.n_max_cycle_per_m.min(0.5 / self.dx_m)
    }

    /// Line spacing `dn = 1 / (N dx)`, cycle/m.
    pub fn line_spacing_cycle_per_m(&self) -> f64 {
        1.0 / (self.samples() as f64 * self.dx_m)
    }

    /// Indices `k` of the spectral lines that are set: `n_min <= k dn <= n_max_effective`,
    /// `1 <= k < N / 2`. Empty when the band holds no line.
    pub fn lines(&self) -> std::ops::RangeInclusive<usize> {
        let n = self.samples();
        let dn = self.line_spacing_cycle_per_m();
        let hi_limit = (n - 1) / 2; // strictly below Nyquist
        let (lo_f, hi_f) = (self.n_min_cycle_per_m, self.n_max_effective());
        let mut lo = ((lo_f / dn).ceil().max(1.0) as usize).max(1);
        while lo > 1 && (lo - 1) as f64 * dn >= lo_f {
            lo -= 1;
        }
        while (lo as f64) * dn < lo_f {
            lo += 1;
        }
        let mut hi = ((hi_f / dn).floor().max(0.0) as usize).min(hi_limit);
        while hi < hi_limit && (hi + 1) as f64 * dn <= hi_f {
            hi += 1;
        }
        while hi > 0 && hi as f64 * dn > hi_f {
            hi -= 1;
        }
        if lo > hi {
            #[allow(clippy::reversed_empty_ranges)]
            return 1..=0;
        }
        lo..=hi
    }

    /// Expected variance of each track, `sum_k A_k^2 / 2 = sum_k G(n_k) dn`, m^2 (exact for
    /// the synthesised profile before disturbances).
    pub fn line_variance_m2(&self) -> f64 {
        let dn = self.line_spacing_cycle_per_m();
        self.lines().map(|k| self.spectrum.psd_m3(k as f64 * dn) * dn).sum()
    }

    /// Checks every field; keys are `{key_prefix}.length_m`, `{key_prefix}.spectrum.c`,
    /// `{key_prefix}.disturbances[2].x_m` ...
    pub fn validate(&self, key_prefix: &str) -> Result<()> {
        let k = |name: &str| key(key_prefix, name);
        self.spectrum.validate(&k("spectrum"))?;
        let positive = |name: &str, v: f64| -> Result<()> {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(Error::invalid(k(name), format!("must be a finite number > 0, got {v}")))
            }
        };
        positive("length_m", self.length_m)?;
        positive("dx_m", self.dx_m)?;
        if self.dx_m >= self.length_m / 4.0 {
            return Err(Error::invalid(
                k("dx_m"),
                format!("must be below length_m / 4 = {}, got {}", self.length_m / 4.0, self.dx_m),
            ));
        }
        if self.length_m / self.dx_m + 1.0 > MAX_SAMPLES {
            return Err(Error::invalid(
                k("dx_m"),
                format!(
                    "{} m at {} m spacing is {:.0} samples, above the limit of {MAX_SAMPLES:.0}; use a coarser dx_m or a shorter road",
                    self.length_m,
                    self.dx_m,
                    (self.length_m / self.dx_m).floor() + 1.0
                ),
            ));
        }
        self.validate_band(key_prefix)?;
        let length = (self.samples() - 1) as f64 * self.dx_m;
        for (i, d) in self.disturbances.iter().enumerate() {
            d.validate(&k(&format!("disturbances[{i}]")), length, self.dx_m)?;
        }
        Ok(())
    }

    /// Checks the spectral band: `0 < n_min < n_max`, `n_min` below the Nyquist frequency, at
    /// least one spectral line in it.
    fn validate_band(&self, key_prefix: &str) -> Result<()> {
        let k = |name: &str| key(key_prefix, name);
        for (name, v) in [("n_min_cycle_per_m", self.n_min_cycle_per_m), ("n_max_cycle_per_m", self.n_max_cycle_per_m)]
        {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::invalid(k(name), format!("must be a finite number > 0, got {v}")));
            }
        }
        if self.n_min_cycle_per_m >= self.n_max_cycle_per_m {
            return Err(Error::invalid(
                k("n_min_cycle_per_m"),
                format!("must be below n_max_cycle_per_m = {}, got {}", self.n_max_cycle_per_m, self.n_min_cycle_per_m),
            ));
        }
        let nyquist = 0.5 / self.dx_m;
        if self.n_min_cycle_per_m >= nyquist {
            return Err(Error::invalid(
                k("n_min_cycle_per_m"),
                format!("must be below the Nyquist frequency 1 / (2 dx_m) = {nyquist}, got {}", self.n_min_cycle_per_m),
            ));
        }
        if self.lines().is_empty() {
            return Err(Error::invalid(
                k("n_min_cycle_per_m"),
                format!(
                    "band [{}, {}] cycle/m holds no spectral line at spacing 1 / (N dx_m) = {}; lengthen the road or widen the band",
                    self.n_min_cycle_per_m,
                    self.n_max_effective(),
                    self.line_spacing_cycle_per_m()
                ),
            ));
        }
        Ok(())
    }
}

/// A sampled two-track road profile; sample `i` is at `x = i dx_m`.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    /// Sample spacing, m.
    pub dx_m: f64,
    /// Left-track heights, m.
    pub z_left_m: Vec<f64>,
    /// Right-track heights, m (same length as `z_left_m`).
    pub z_right_m: Vec<f64>,
}

impl Profile {
    /// Synthesises the random profile of `spec` (see the module docs) and adds its
    /// disturbances in order.
    ///
    /// # Panics
    /// If `spec` fails [`RoadSpec::validate`]; validate user input first to get a proper error.
    pub fn synthesize(spec: &RoadSpec) -> Profile {
        if let Err(e) = spec.validate("road") {
            panic!("Profile::synthesize: invalid spec: {e}");
        }
        let n = spec.samples();
        let dn = spec.line_spacing_cycle_per_m();
        let lines = spec.lines();
        let amplitudes: Vec<f64> =
            lines.clone().map(|k| (2.0 * spec.spectrum.psd_m3(k as f64 * dn) * dn).sqrt()).collect();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(spec.seed);
        let ifft = FftPlanner::<f64>::new().plan_fft_inverse(n);
        let mut track = || {
            let mut buf = vec![Complex::new(0.0, 0.0); n];
            for (k, a) in lines.clone().zip(&amplitudes) {
                let theta = 2.0 * std::f64::consts::PI * rng.random::<f64>();
                buf[k] = Complex::from_polar(*a, theta);
            }
            ifft.process(&mut buf);
            buf.iter().map(|c| c.re).collect::<Vec<f64>>()
        };
        let z_left_m = track();
        let z_right_m = track();
        let mut profile = Profile { dx_m: spec.dx_m, z_left_m, z_right_m };
        for d in &spec.disturbances {
            profile.add(d);
        }
        profile
    }

    /// A level profile of `round(length_m / dx_m) + 1` zero samples per track.
    pub fn flat(length_m: f64, dx_m: f64) -> Profile {
        let n = (length_m / dx_m).round() as usize + 1;
        Profile { dx_m, z_left_m: vec![0.0; n], z_right_m: vec![0.0; n] }
    }

    /// Adds `d` to the samples of its track(s) (the shape is evaluated at each `x = i dx`).
    pub fn add(&mut self, d: &Disturbance) {
        let n = self.len();
        let (x0, x1) = d.extent_m();
        let lo = ((x0 / self.dx_m).floor() - 1.0).clamp(0.0, n as f64) as usize;
        let hi = if x1.is_finite() { ((x1 / self.dx_m).ceil() + 2.0).clamp(0.0, n as f64) as usize } else { n };
        let dx = self.dx_m;
        let apply = |z: &mut Vec<f64>| {
            for (i, zi) in z.iter_mut().enumerate().take(hi).skip(lo) {
                *zi += d.dz_m(i as f64 * dx);
            }
        };
        match d.track() {
            Track::Left => apply(&mut self.z_left_m),
            Track::Right => apply(&mut self.z_right_m),
            Track::Both => {
                apply(&mut self.z_left_m);
                apply(&mut self.z_right_m);
            }
        }
    }

    /// Samples per track.
    pub fn len(&self) -> usize {
        self.z_left_m.len()
    }

    /// True when there are no samples.
    pub fn is_empty(&self) -> bool {
        self.z_left_m.is_empty()
    }

    /// Length covered, `(len - 1) dx`, m.
    pub fn length_m(&self) -> f64 {
        self.len().saturating_sub(1) as f64 * self.dx_m
    }

    /// Position of sample `i`, `i dx`, m.
    pub fn x_m(&self, i: usize) -> f64 {
        i as f64 * self.dx_m
    }

    /// Samples of one track; `Both` gives the mean of the two tracks.
    pub fn track_m(&self, track: Track) -> std::borrow::Cow<'_, [f64]> {
        match track {
            Track::Left => self.z_left_m.as_slice().into(),
            Track::Right => self.z_right_m.as_slice().into(),
            Track::Both => {
                self.z_left_m.iter().zip(&self.z_right_m).map(|(l, r)| 0.5 * (l + r)).collect::<Vec<f64>>().into()
            }
        }
    }

    /// Segment index and fraction for `x`, or `None` (hold an end value) outside the samples.
    fn locate(&self, x: f64) -> Option<(usize, f64)> {
        let n = self.len();
        if n < 2 || x.is_nan() || x < 0.0 || x > self.length_m() {
            return None;
        }
        let s = x / self.dx_m;
        let i = (s.floor() as usize).min(n - 2);
        Some((i, s - i as f64))
    }

    fn height_of(&self, z: &[f64], x: f64) -> f64 {
        match self.locate(x) {
            Some((i, t)) => z[i] + t * (z[i + 1] - z[i]),
            None if z.is_empty() => 0.0,
            None if x > 0.0 => z[z.len() - 1],
            None => z[0],
        }
    }

    fn slope_of(&self, z: &[f64], x: f64) -> f64 {
        match self.locate(x) {
            Some((i, _)) => (z[i + 1] - z[i]) / self.dx_m,
            None => 0.0,
        }
    }

    /// Height at `x_m` by linear interpolation between samples, m. Outside `[0, length_m]` the
    /// end value is held (first sample before the start, last after the end); NaN reads as the
    /// start. `Track::Both` gives the mean of the two tracks. An empty profile reads 0.
    pub fn height_m(&self, track: Track, x_m: f64) -> f64 {
        match track {
            Track::Left => self.height_of(&self.z_left_m, x_m),
            Track::Right => self.height_of(&self.z_right_m, x_m),
            Track::Both => 0.5 * (self.height_of(&self.z_left_m, x_m) + self.height_of(&self.z_right_m, x_m)),
        }
    }

    /// Slope `dz/dx` of the interpolant of [`Profile::height_m`] at `x_m` (so the road
    /// velocity under a wheel at speed `V` is `V * slope`). At a sample the segment to its
    /// right is used (the last segment at `x = length_m`); outside `[0, length_m]`, where the
    /// height is held, the slope is 0. `Track::Both` gives the mean of the two slopes.
    pub fn slope(&self, track: Track, x_m: f64) -> f64 {
        match track {
            Track::Left => self.slope_of(&self.z_left_m, x_m),
            Track::Right => self.slope_of(&self.z_right_m, x_m),
            Track::Both => 0.5 * (self.slope_of(&self.z_left_m, x_m) + self.slope_of(&self.z_right_m, x_m)),
        }
    }

    /// Reads a CSV with exactly the columns `x_m,z_left_m,z_right_m`. `x_m` must start at 0
    /// (within 1e-9 dx) and be uniformly spaced (checked by [`Table::uniform_step`]); nothing is
    /// shifted. `dx_m` is the mean step, except that when the first step `x_1 - x_0` agrees
    /// with it to 1e-12 (relative) the first step is used, so a file written by
    /// [`Profile::to_csv`] reads back bit for bit.
    pub fn read_csv(path: &Path) -> Result<Profile> {
        let table = Table::read(path, &CSV_COLUMNS)?;
        let step = table.uniform_step("x_m").in_file(path)?;
        let x = table.column("x_m");
        if x[0].abs() > 1e-9 * step {
            return Err(Error::input(path, "x_m", format!("must start at 0, starts at {}", x[0])));
        }
        let first = x[1] - x[0];
        let dx_m = if (first - step).abs() <= 1e-12 * step { first } else { step };
        Ok(Profile { dx_m, z_left_m: table.column("z_left_m").to_vec(), z_right_m: table.column("z_right_m").to_vec() })
    }

    /// CSV text with the columns `x_m,z_left_m,z_right_m` (`x_m = i dx`), numbers in shortest
    /// round-trip form.
    pub fn to_csv(&self) -> String {
        let x: Vec<f64> = (0..self.len()).map(|i| self.x_m(i)).collect();
        csv_string(&CSV_COLUMNS, &[&x, &self.z_left_m, &self.z_right_m])
    }

    /// RMS height of a track, m (no mean removal); `Both` is the RMS of the mean of the two
    /// tracks, consistent with [`Profile::height_m`].
    pub fn rms_m(&self, track: Track) -> f64 {
        rms(&self.track_m(track))
    }

    /// Welch PSD (cycle/m, m^3/cycle) averaged over the left and right tracks, with segments
    /// of `segment_len` samples (see [`welch_psd`]).
    pub fn psd_both_tracks(&self, segment_len: usize) -> Psd {
        let fs = 1.0 / self.dx_m;
        let mut psd = welch_psd(&self.z_left_m, fs, segment_len);
        let right = welch_psd(&self.z_right_m, fs, segment_len);
        for (a, b) in psd.density.iter_mut().zip(&right.density) {
            *a = 0.5 * (*a + b);
        }
        psd
    }

    /// Estimates ISO 8608 `G_d(n0)` (m^3) with `w = 2` fixed.
    ///
    /// Method: Welch PSD averaged over both tracks ([`Profile::psd_both_tracks`]) with
    /// segments of `min(len, ceil(4 / (0.011 dx)))` samples (about 364 m, so the ISO band's
    /// lower edge 0.011 cycle/m lies 4 bins up). Each bin is normalised to
    /// `G(n) (n / n0)^2`; these are averaged (arithmetically) over whole octaves from `n_lo`
    /// and the fit is the least-squares constant in log, i.e. the geometric mean of the octave
    /// means (each octave weighted equally, as in a log-log fit; averaging before the log keeps
    /// the estimate free of the log-of-periodogram bias). The band is the ISO 8608 band
    /// `[0.011, 2.83]` cycle/m clipped to what the profile resolves:
    /// `n_lo = max(0.011, 4 / (segment length in m))`, `n_hi = min(2.83, 1 / (4 dx))` (half the
    /// Nyquist frequency). If that leaves no whole octave, the mean over `[n_lo, n_hi]` is used,
    /// and failing that over all non-DC bins. NaN for fewer than 4 samples.
    pub fn estimate_gd_n0_m3(&self) -> f64 {
        let n = self.len();
        if n < 4 || self.z_right_m.len() != n {
            return f64::NAN;
        }
        let dx = self.dx_m;
        let (band_lo, band_hi) = ISO_FIT_BAND_CYCLE_PER_M;
        let seg = ((4.0 / (band_lo * dx)).ceil() as usize).min(n);
        let psd = self.psd_both_tracks(seg);
        let df = psd.resolution();
        let n_lo = band_lo.max(4.0 * df);
        let n_hi = band_hi.min(0.25 / dx);
        let normalised = Psd {
            frequency: psd.frequency.clone(),
            density: psd.frequency.iter().zip(&psd.density).map(|(f, d)| d * (f / N0_CYCLE_PER_M).powi(2)).collect(),
        };
        let bands = octave_band_means(&normalised, n_lo, n_hi);
        if !bands.is_empty() {
            let mean_log = bands.iter().map(|(_, m)| m.ln()).sum::<f64>() / bands.len() as f64;
            return mean_log.exp();
        }
        let mean_in = |lo: f64, hi: f64| {
            let (s, c) = normalised
                .frequency
                .iter()
                .zip(&normalised.density)
                .filter(|(f, _)| **f > 0.0 && **f >= lo && **f <= hi)
                .fold((0.0, 0usize), |(s, c), (_, d)| (s + d, c + 1));
            (c > 0).then(|| s / c as f64)
        };
        mean_in(n_lo, n_hi).or_else(|| mean_in(0.0, f64::INFINITY)).unwrap_or(f64::NAN)
    }

    /// ISO 8608 class of [`Profile::estimate_gd_n0_m3`] (see [`classify`]; a profile too short
    /// to estimate gives A).
    pub fn classify(&self) -> RoadClass {
        classify(self.estimate_gd_n0_m3())
    }
}
