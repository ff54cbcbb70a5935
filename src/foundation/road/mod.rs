//! Road profiles: ISO 8608 and Robson spectra, random synthesis, discrete disturbances, CSV.
//!
//! # Spectra
//!
//! **ISO 8608** gives the one-sided displacement PSD
//! `G_d(n) = G_d(n0) (n / n0)^-w` with `n0 = 0.1` cycle/m and `w = 2`. The class geometric
//! means of `G_d(n0)`, in 1e-6 m^3, are A 16, B 64, C 256, D 1024, E 4096, F 16384, G 65536,
//! H 262144; each class spans from half to twice its mean (so class boundaries lie at the
//! geometric mid-points between neighbouring means).
//!
//! **Robson** (Kamash-Robson form, seed eq 17): `G(n) = C n^-w`, `G` in m^3/cycle, `n` in
//! cycle/m, `C` in m^0.5 cycle^1.5 for the default `w = 2.5`. Seed Table 1: motorway
//! `C = 3-50e-8`, principal road `3-800e-8`, minor road `50-3000e-8`; the seed paper used
//! `C = 250e-8`.
//!
//! # Synthesis (seed eqs 18-20)
//!
//! A track of `N` samples at spacing `dx` is
//! `z(x_r) = Re sum_k A_k exp(i (theta_k + 2 pi k r / N))`, `r = 0 .. N-1`, evaluated by one
//! inverse FFT, with `A_k = sqrt(2 G(n_k) dn)`, `n_k = k dn`, `dn = 1 / (N dx)`, and `theta_k`
//! uniform on `[0, 2 pi)`. Only lines with `n_min <= n_k <= n_max` are set (`n_max` clipped to
//! the Nyquist frequency `1 / (2 dx)`; the DC and exact-Nyquist lines are never set); the rest
//! are zero. Because the record is exactly one period of every line, the profile has zero mean
//! and variance exactly `sum A_k^2 / 2`, which approaches the analytic integral of `G` over the
//! band as `1 / (n_min L)` becomes small (e.g. `G_d(n0) n0^2 (1/n1 - 1/n2)` for `w = 2`).
//!
//! Left and right tracks get independent phases drawn from one ChaCha8 stream seeded with
//! `seed`: all of the left track's phases (ascending `k`), then all of the right's. A seed
//! therefore reproduces a profile bit for bit.
//!
//! [`spectrum`] holds the spectra (eqs 17, ISO 8608 classes), [`profile`] the synthesis, the
//! discrete disturbances and the CSV form, [`surface`] the parry3d height field the full vehicle
//! drives on, [`terrain`] the ground as the full vehicle sees it (the trait the height field and
//! later OpenCRG implement).

pub mod profile;
pub mod spectrum;
pub mod surface;
pub mod terrain;

/// Longest road a full-vehicle course lays down (m): 20 km, a height field of at most 1e6 cells
/// along at the coarsest spacing is what one run's memory allows.
pub const MAX_COURSE_ROAD_M: f64 = 20_000.0;

pub use profile::{CSV_COLUMNS, Disturbance, MAX_SAMPLES, Profile, RoadSpec, Track};
pub use spectrum::{ISO_FIT_BAND_CYCLE_PER_M, N0_CYCLE_PER_M, RoadClass, Spectrum, classify};
pub use surface::{RoadSurface, SurfaceContact};
pub use terrain::Terrain;

/// The key `name` under `prefix` (`road.rough.spectrum.c`), or `name` alone.
fn key(prefix: &str, name: &str) -> String {
    if prefix.is_empty() { name.to_string() } else { format!("{prefix}.{name}") }
}
