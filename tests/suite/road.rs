//! Road-profile synthesis and signal processing against independent references: the ISO 8608
//! and Robson target spectra, analytic variance integrals, Parseval's theorem, hand-computed
//! interpolation, and the class table of ISO 8608.

use rand::{RngExt, SeedableRng};
use ridelab::foundation::error::InFile;
use ridelab::foundation::road::*;
use ridelab::foundation::signal::*;
use std::path::{Path, PathBuf};

const L_M: f64 = 2000.0;
const DX_M: f64 = 0.05;

fn iso(class: RoadClass) -> Spectrum {
    Spectrum::Iso8608 { class }
}

fn robson() -> Spectrum {
    Spectrum::Robson { c: 250e-8, waviness: 2.5 }
}

fn variance(x: &[f64]) -> f64 {
    let m = x.iter().sum::<f64>() / x.len() as f64;
    x.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / x.len() as f64
}

fn correlation(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len() as f64;
    let (ma, mb) = (a.iter().sum::<f64>() / n, b.iter().sum::<f64>() / n);
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        sab += (x - ma) * (y - mb);
        saa += (x - ma) * (x - ma);
        sbb += (y - mb) * (y - mb);
    }
    sab / (saa * sbb).sqrt()
}

fn diff(x: &[f64]) -> Vec<f64> {
    x.windows(2).map(|w| w[1] - w[0]).collect()
}

/// Worst octave-band level error (dB) of the Welch PSD of both tracks against the target PSD
/// averaged over the same bins.
fn worst_octave_db(spectrum: &Spectrum, seed: u64) -> f64 {
    let spec = RoadSpec::new(spectrum.clone(), L_M, DX_M, seed);
    let profile = Profile::synthesize(&spec);
    // 8192 samples = 409.6 m: df = 2.44e-3 cycle/m, 8 half-overlapping segments per track.
    let segment = 8192;
    let psd = profile.psd_both_tracks(segment);
    let df = psd.resolution();
    let (n_min, n_max) = (spec.n_min_cycle_per_m, spec.n_max_effective());
    // First octave starts at 0.02 cycle/m >= n_min + 4 df = 0.0198: well clear of the band's
    // lower edge, where the Hann main lobe (+-2 bins) would mix in the empty region below n_min.
    let f_lo = 0.02;
    assert!(f_lo >= n_min + 4.0 * df);
    let target = Psd {
        frequency: psd.frequency.clone(),
        density: psd
            .frequency
            .iter()
            .map(|&f| if f >= n_min && f <= n_max { spectrum.psd_m3(f) } else { 0.0 })
            .collect(),
    };
    let measured = octave_band_means(&psd, f_lo, n_max);
    let reference = octave_band_means(&target, f_lo, n_max);
    assert_eq!(measured.len(), 8, "octaves 0.02 .. 5.12 cycle/m");
    let mut worst: f64 = 0.0;
    for ((fc, m), (_, r)) in measured.iter().zip(&reference) {
        let db = db_ratio(*m, *r);
        eprintln!("{spectrum:?} seed {seed}: octave centre {fc:.4} cycle/m: {db:+.3} dB");
        worst = worst.max(db.abs());
    }
    worst
}

/// Test 1. Reference: the target PSDs themselves (ISO 8608 class C mean, Robson C = 250e-8,
/// w = 2.5), averaged over the same Welch bins per octave. Measured worst errors (seed 1,
/// octaves 0.02-5.12 cycle/m): ISO C 0.44 dB, Robson 0.45 dB (both in the 0.04-0.08 octave;
/// same seed, so same phases). Over seeds 0-99 the ISO C worst-octave error has median
/// 0.25 dB and maximum 0.64 dB: what remains is Welch estimator variance in the low octaves
/// (few bins x 8 segments x 2 tracks), not synthesis error.
#[test]
fn welch_psd_of_generated_profiles_matches_target_per_octave() {
    let iso_db = worst_octave_db(&iso(RoadClass::C), 1);
    let robson_db = worst_octave_db(&robson(), 1);
    eprintln!("worst octave error: ISO C {iso_db:.3} dB, Robson {robson_db:.3} dB");
    assert!(iso_db < 1.0, "ISO C worst octave error {iso_db} dB");
    assert!(robson_db < 1.0, "Robson worst octave error {robson_db} dB");
}

/// Test 2. Reference: analytic integral of the target PSD, `G_d(n0) n0^2 (1/n1 - 1/n2)` for ISO
/// (w = 2) and `C (n1^(1-w) - n2^(1-w)) / (w - 1)` for Robson, computed here independently of
/// `Spectrum::variance_m2` too.
///
/// The synthesised variance is exactly the line sum `sum G(n_k) dn` (checked to 1e-9); that
/// sum is a Riemann sum at spacing `dn = 1/L`, so it matches the integral over `[n_min, n_max]`
/// only to about `(w - 1) dn / n_min` (first line anywhere in `[n_min, n_min + dn)`): 5 % for
/// L = 2 km, n_min = 0.01, so the 2 % check uses L = 10 km (bound 1 % for w = 2, 1.5 % for
/// w = 2.5); at L = 2 km it is checked against the integral over the lines' own cells
/// `[(k_lo - 1/2) dn, (k_hi + 1/2) dn]` (midpoint rule, second-order) within 0.5 %.
#[test]
fn profile_variance_matches_analytic_integral() {
    let iso_integral = |g0: f64, n1: f64, n2: f64| g0 * 0.1f64.powi(2) * (1.0 / n1 - 1.0 / n2);
    let robson_integral = |c: f64, w: f64, n1: f64, n2: f64| c * (n1.powf(1.0 - w) - n2.powf(1.0 - w)) / (w - 1.0);
    let g0 = 256e-6;
    assert!((iso(RoadClass::C).variance_m2(0.01, 10.0) / iso_integral(g0, 0.01, 10.0) - 1.0).abs() < 1e-12);
    assert!((robson().variance_m2(0.01, 10.0) / robson_integral(250e-8, 2.5, 0.01, 10.0) - 1.0).abs() < 1e-12);

    // L = 2 km: exact line sum, and midpoint-cell integral.
    for spectrum in [iso(RoadClass::C), robson()] {
        let spec = RoadSpec::new(spectrum.clone(), L_M, DX_M, 7);
        let p = Profile::synthesize(&spec);
        let dn = spec.line_spacing_cycle_per_m();
        let lines = spec.lines();
        let (k_lo, k_hi) = (*lines.start() as f64, *lines.end() as f64);
        let cells = spectrum.variance_m2((k_lo - 0.5) * dn, (k_hi + 0.5) * dn);
        for z in [&p.z_left_m, &p.z_right_m] {
            let v = variance(z);
            assert!((v / spec.line_variance_m2() - 1.0).abs() < 1e-9, "{v} vs line sum");
            let err = v / cells - 1.0;
            eprintln!("{spectrum:?}: L = 2 km variance vs cell integral: {:+.4} %", 100.0 * err);
            assert!(err.abs() < 0.005, "{spectrum:?}: {err}");
        }
    }

    // L = 10 km, dx = 0.1: against the integral over the nominal band [0.01, 5].
    for (spectrum, reference) in
        [(iso(RoadClass::C), iso_integral(g0, 0.01, 5.0)), (robson(), robson_integral(250e-8, 2.5, 0.01, 5.0))]
    {
        let spec = RoadSpec::new(spectrum.clone(), 10_000.0, 0.1, 3);
        assert_eq!(spec.n_max_effective(), 5.0);
        let p = Profile::synthesize(&spec);
        for z in [&p.z_left_m, &p.z_right_m] {
            let err = variance(z) / reference - 1.0;
            eprintln!("{spectrum:?}: L = 10 km variance vs analytic band integral: {:+.3} %", 100.0 * err);
            assert!(err.abs() < 0.02, "{spectrum:?}: {err}");
        }
    }
}

/// Test 3. Reference: determinism of ChaCha8 by seed, and independence of the two tracks' phases
/// (expected correlation 0). The realised correlation of heights is
/// `sum p_k cos(dtheta_k) / sum p_k` with `p_k ~ n_k^-2`, whose standard deviation is
/// `1 / sqrt(2 N_eff)`, `N_eff = (sum p)^2 / sum p^2 ~ 3 n_min L`: 0.09 for the default band at
/// 2 km, too wide for |r| < 0.1 on one realisation. So |r| < 0.1 is checked (a) on heights with
/// n_min = 0.1 cycle/m (sigma_r ~ 0.03) and (b) on slopes of the default profile (slope PSD is
/// flat for w = 2, sigma_r ~ 0.005).
#[test]
fn seeds_reproduce_and_tracks_are_uncorrelated() {
    let spec = RoadSpec::new(iso(RoadClass::C), L_M, DX_M, 42);
    let a = Profile::synthesize(&spec);
    let b = Profile::synthesize(&spec);
    let bits = |p: &Profile| p.z_left_m.iter().chain(&p.z_right_m).map(|v| v.to_bits()).collect::<Vec<u64>>();
    assert_eq!(bits(&a), bits(&b));
    assert_eq!(a.dx_m.to_bits(), b.dx_m.to_bits());
    let other = Profile::synthesize(&RoadSpec { seed: 43, ..spec.clone() });
    assert_eq!(other.len(), a.len());
    assert_ne!(bits(&a), bits(&other));
    assert_ne!(a.z_left_m, a.z_right_m);

    let slope_r = correlation(&diff(&a.z_left_m), &diff(&a.z_right_m));
    let narrow = Profile::synthesize(&RoadSpec { n_min_cycle_per_m: 0.1, ..spec });
    let height_r = correlation(&narrow.z_left_m, &narrow.z_right_m);
    eprintln!("left/right correlation: heights (n >= 0.1) {height_r:+.4}, slopes {slope_r:+.4}");
    assert!(height_r.abs() < 0.1, "{height_r}");
    assert!(slope_r.abs() < 0.1, "{slope_r}");
}

/// Test 4. Reference: the ISO 8608 class table (geometric means 16e-6 * 4^i m^3, ranges half to
/// twice the mean).
#[test]
fn classification_follows_iso_8608() {
    assert_eq!(RoadClass::C.gd_n0_m3(), 256e-6);
    let table = [16.0, 64.0, 256.0, 1024.0, 4096.0, 16384.0, 65536.0, 262144.0];
    for (class, mean) in RoadClass::ALL.iter().zip(table) {
        assert!((class.gd_n0_m3() / (mean * 1e-6) - 1.0).abs() < 1e-12);
        assert_eq!(classify(mean * 1e-6), *class);
        assert_eq!(classify(mean * 1e-6 * 1.99), *class);
        assert_eq!(classify(mean * 1e-6 * 0.51), *class);
        assert_eq!(class.to_string().parse::<RoadClass>(), Ok(*class));
        assert_eq!(class.to_string().to_lowercase().parse::<RoadClass>(), Ok(*class));
    }
    // Boundaries belong to the rougher class.
    assert_eq!(classify(32e-6), RoadClass::B);
    assert_eq!(classify(128e-6), RoadClass::C);
    assert_eq!(classify(512e-6), RoadClass::D);
    // Outside the table.
    assert_eq!(classify(1e-9), RoadClass::A);
    assert_eq!(classify(0.0), RoadClass::A);
    assert_eq!(classify(1.0), RoadClass::H);
    assert!("I".parse::<RoadClass>().is_err());
    assert!("CC".parse::<RoadClass>().is_err());
    assert_eq!(" d ".parse::<RoadClass>(), Ok(RoadClass::D));

    // Measured (L = 1 km, seeds 11-14): B +0.11, C +0.01, D +0.13, E +0.05 dB.
    for (seed, class) in (11..).zip([RoadClass::B, RoadClass::C, RoadClass::D, RoadClass::E]) {
        let p = Profile::synthesize(&RoadSpec::new(iso(class), 1000.0, DX_M, seed));
        let est = p.estimate_gd_n0_m3();
        let db = db_ratio(est, class.gd_n0_m3());
        eprintln!("class {class}: estimated G_d(n0) = {est:.4e} m^3 ({db:+.3} dB)");
        // A class spans +-3 dB about its mean.
        assert!(db.abs() < 1.0, "class {class}: {db} dB");
        assert_eq!(p.classify(), class);
    }
    assert_eq!(Profile::flat(100.0, 0.1).classify(), RoadClass::A);
}

fn gaussian(n: usize, sigma: f64, seed: u64) -> Vec<f64> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| {
            let u1 = 1.0 - rng.random::<f64>();
            let u2 = rng.random::<f64>();
            sigma * (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
        })
        .collect()
}

/// Test 5. Reference: Parseval's theorem (integral of a one-sided PSD = variance) for white noise,
/// and the power `a^2 / 2` of a sine at a known frequency.
#[test]
fn welch_satisfies_parseval() {
    let fs = 200.0;
    let x = gaussian(1 << 16, 2.0, 5);
    let var = variance(&x);
    for segment in [1024, 1000, 999, 257] {
        let psd = welch_psd(&x, fs, segment);
        assert_eq!(psd.frequency.len(), segment / 2 + 1);
        assert!((psd.resolution() - fs / segment as f64).abs() < 1e-12);
        let err = psd.integral() / var - 1.0;
        eprintln!("white noise, segment {segment}: PSD integral / variance - 1 = {err:+.5}");
        assert!(err.abs() < 0.02, "segment {segment}: {err}");
        // White: flat at var / (fs / 2) on average.
        let mid = octave_band_means(&psd, 10.0, 80.0);
        for (_, d) in mid {
            assert!((d / (var / (fs / 2.0)) - 1.0).abs() < 0.1);
        }
    }

    // A sine on a bin, and one between bins riding on an offset (removed per segment).
    let fs = 100.0;
    let a = 1.5;
    for (f, offset) in [(12.5, 0.0), (12.34, 3.0)] {
        let x: Vec<f64> =
            (0..20_000).map(|i| offset + a * (2.0 * std::f64::consts::PI * f * i as f64 / fs).sin()).collect();
        let psd = welch_psd(&x, fs, 1000);
        let (peak, _) = psd.density.iter().enumerate().max_by(|p, q| p.1.total_cmp(q.1)).unwrap();
        assert!((psd.frequency[peak] - f).abs() <= 0.5 * psd.resolution() + 1e-12, "peak at {}", psd.frequency[peak]);
        let err = psd.integral() / (a * a / 2.0) - 1.0;
        eprintln!("sine {f} Hz: PSD integral / (a^2/2) - 1 = {err:+.5}");
        assert!(err.abs() < 0.01, "{f}: {err}");
    }

    // Shorter than the segment: one segment of the input's length.
    let psd = welch_psd(&x[..500], fs, 4096);
    assert_eq!(psd.frequency.len(), 251);
    assert!((psd.integral() / variance(&x[..500]) - 1.0).abs() < 0.1);
    assert!(welch_psd(&[], fs, 64).frequency.is_empty());
    assert_eq!(rms(&[]), 0.0);
    assert!((rms(&[3.0, -4.0]) - 12.5f64.sqrt()).abs() < 1e-15);
}

/// Test 6. Reference: the disturbance definitions evaluated by hand, and linear interpolation of a
/// hand-made ramp.
#[test]
fn disturbances_and_interpolation() {
    let dx = 0.01;
    let mut p = Profile::flat(100.0, dx);
    assert_eq!(p.len(), 10_001);
    assert!((p.length_m() - 100.0).abs() < 1e-12);
    p.add(&Disturbance::Bump { x_m: 10.0, length_m: 0.5, height_m: 0.05, track: Track::Left });
    p.add(&Disturbance::Pothole { x_m: 30.0, length_m: 0.8, depth_m: 0.04, track: Track::Right });
    p.add(&Disturbance::Step { x_m: 50.0, height_m: 0.1, ramp_m: 2.0, track: Track::Both });
    p.add(&Disturbance::Step { x_m: 70.005, height_m: -0.02, ramp_m: 0.0, track: Track::Left });

    // Bump: peak height at its centre, zero outside, on the left only.
    assert!((p.height_m(Track::Left, 10.25) - 0.05).abs() < 1e-12);
    assert!((p.height_m(Track::Left, 10.125) - 0.025).abs() < 1e-9); // quarter point: h/2
    assert_eq!(p.height_m(Track::Left, 9.99), 0.0);
    assert!(p.height_m(Track::Left, 10.51).abs() < 1e-15);
    assert_eq!(p.height_m(Track::Right, 10.25), 0.0);
    assert!((p.height_m(Track::Both, 10.25) - 0.025).abs() < 1e-12);
    let max_left = p.z_left_m[..5000].iter().cloned().fold(f64::MIN, f64::max);
    assert!((max_left - 0.05).abs() < 1e-12);
    // Pothole depth at its centre.
    assert!((p.height_m(Track::Right, 30.4) + 0.04).abs() < 1e-12);
    let min_right = p.z_right_m[..5000].iter().cloned().fold(f64::MAX, f64::min);
    assert!((min_right + 0.04).abs() < 1e-12);
    // Ramped step: half height mid-ramp, full height after, persisting to the end.
    assert!(p.height_m(Track::Right, 49.99).abs() < 1e-15);
    assert!((p.height_m(Track::Right, 51.0) - 0.05).abs() < 1e-9);
    assert!((p.height_m(Track::Right, 60.0) - 0.1).abs() < 1e-15);
    assert!((p.height_m(Track::Right, 100.0) - 0.1).abs() < 1e-15);
    assert!((p.height_m(Track::Right, 1e6) - 0.1).abs() < 1e-15);
    // Sharp step between samples 7000 and 7001.
    assert!((p.height_m(Track::Left, 70.0) - 0.1).abs() < 1e-12);
    assert!((p.height_m(Track::Left, 70.01) - 0.08).abs() < 1e-12);
    assert!((p.slope(Track::Left, 70.005) + 0.02 / dx).abs() < 1e-9);

    // Hand-made ramp: z = 0, 1, 3 at x = 0, 0.5, 1.
    let r = Profile { dx_m: 0.5, z_left_m: vec![0.0, 1.0, 3.0], z_right_m: vec![0.0, 0.0, 1.0] };
    assert_eq!(r.height_m(Track::Left, 0.25), 0.5);
    assert_eq!(r.height_m(Track::Left, 0.75), 2.0);
    assert_eq!(r.height_m(Track::Left, 1.0), 3.0);
    assert_eq!(r.height_m(Track::Left, -1.0), 0.0); // held
    assert_eq!(r.height_m(Track::Left, 5.0), 3.0); // held
    assert_eq!(r.slope(Track::Left, 0.25), 2.0);
    assert_eq!(r.slope(Track::Left, 0.75), 4.0);
    assert_eq!(r.slope(Track::Left, 0.5), 4.0); // right-hand segment at a sample
    assert_eq!(r.slope(Track::Left, 1.0), 4.0); // last segment at the end
    assert_eq!(r.slope(Track::Left, -0.1), 0.0);
    assert_eq!(r.slope(Track::Left, 1.1), 0.0);
    assert_eq!(r.height_m(Track::Both, 0.75), 1.25);
    assert_eq!(r.slope(Track::Both, 0.75), 3.0);
    assert_eq!(r.x_m(2), 1.0);
    assert!((r.rms_m(Track::Left) - (10.0f64 / 3.0).sqrt()).abs() < 1e-15);
    assert!((r.rms_m(Track::Both) - ((0.25 + 4.0) / 3.0f64).sqrt()).abs() < 1e-15);
}

fn temp_file(name: &str, text: &str) -> PathBuf {
    let path = std::env::temp_dir().join(format!("ridelab_road_{}_{name}", std::process::id()));
    std::fs::write(&path, text).unwrap();
    path
}

fn read_err(name: &str, text: &str) -> String {
    let path = temp_file(name, text);
    let e = Profile::read_csv(&path).unwrap_err().to_string();
    std::fs::remove_file(&path).unwrap();
    assert!(e.contains(&path.display().to_string()), "{e}");
    assert!(!e.contains('\n'));
    e
}

/// Test 7. Reference: the profile itself (round trip), and the CSV format's stated rules.
#[test]
fn csv_round_trip_and_errors() {
    let mut spec = RoadSpec::new(iso(RoadClass::D), 100.0, 0.05, 9);
    spec.disturbances.push(Disturbance::Bump { x_m: 20.0, length_m: 0.3, height_m: 0.04, track: Track::Both });
    let p = Profile::synthesize(&spec);
    let path = temp_file("round_trip.csv", &p.to_csv());
    let q = Profile::read_csv(&path).unwrap();
    std::fs::remove_file(&path).unwrap();
    assert_eq!(q.dx_m.to_bits(), p.dx_m.to_bits());
    assert_eq!(q, p);
    assert!(p.to_csv().starts_with("x_m,z_left_m,z_right_m\n0,"));

    let e = read_err("header.csv", "x,z_left_m,z_right_m\n0,0,0\n0.1,0,0\n");
    assert!(e.contains("header"), "{e}");
    let e = read_err("uniform.csv", "x_m,z_left_m,z_right_m\n0,0,0\n0.1,0,0\n0.25,0,0\n0.3,0,0\n");
    assert!(e.contains("x_m") && e.contains("not uniform"), "{e}");
    let e = read_err("number.csv", "x_m,z_left_m,z_right_m\n0,0,0\n0.1,abc,0\n");
    assert!(e.contains("line 3") && e.contains("z_left_m"), "{e}");
    let e = read_err("start.csv", "x_m,z_left_m,z_right_m\n1,0,0\n1.1,0,0\n");
    assert!(e.contains("x_m") && e.contains("start at 0"), "{e}");
}

/// Test 8. Reference: the documented input format and validation keys.
#[test]
fn spec_parses_and_validates() {
    let file = Path::new("vehicle.toml");
    let text = r#"
length_m = 500.0
dx_m = 0.05
seed = 3
spectrum = { type = "robson", c = 250e-8, waviness = 2.5 }
disturbances = [
  { type = "bump", x_m = 100.0, length_m = 0.5, height_m = 0.05, track = "left" },
  { type = "step", x_m = 200.0, height_m = -0.03, ramp_m = 0.0 },
]
"#;
    let spec: RoadSpec = ridelab::foundation::io::parse_toml(file, text).unwrap();
    assert_eq!(spec.n_min_cycle_per_m, 0.01);
    assert_eq!(spec.n_max_cycle_per_m, 10.0);
    assert_eq!(spec.disturbances[1].track(), Track::Both);
    spec.validate("road").unwrap();
    let iso: RoadSpec = ridelab::foundation::io::parse_toml(
        file,
        "length_m = 100.0\ndx_m = 0.1\nseed = 1\nspectrum = { type = \"iso8608\", class = \"C\" }\n",
    )
    .unwrap();
    assert_eq!(iso.spectrum, Spectrum::Iso8608 { class: RoadClass::C });
    assert_eq!(iso.n_max_effective(), 5.0);

    let unknown =
        "length_m = 1.0\ndx_m = 0.1\nseed = 1\nspectrum = { type = \"robson\", c = 1.0, waviness = 2.5, w = 2 }\n";
    assert!(ridelab::foundation::io::parse_toml::<RoadSpec>(file, unknown).is_err());

    let bad = |f: fn(&mut RoadSpec), key: &str| {
        let mut s = spec.clone();
        f(&mut s);
        let e = s.validate("road").in_file(file).unwrap_err().to_string();
        assert!(e.starts_with(&format!("vehicle.toml: {key}: ")), "{e}");
    };
    bad(|s| s.length_m = -1.0, "road.length_m");
    bad(|s| s.dx_m = f64::NAN, "road.dx_m");
    bad(|s| s.dx_m = 200.0, "road.dx_m");
    bad(|s| s.dx_m = 1e-6, "road.dx_m");
    bad(|s| s.n_min_cycle_per_m = 20.0, "road.n_min_cycle_per_m");
    bad(
        |s| {
            s.n_max_cycle_per_m = 30.0;
            s.n_min_cycle_per_m = 12.0; // above Nyquist 10
        },
        "road.n_min_cycle_per_m",
    );
    bad(|s| s.spectrum = Spectrum::Robson { c: 0.0, waviness: 2.5 }, "road.spectrum.c");
    bad(
        |s| s.disturbances[0] = Disturbance::Bump { x_m: 600.0, length_m: 0.5, height_m: 0.05, track: Track::Left },
        "road.disturbances[0].x_m",
    );
    bad(
        |s| s.disturbances[1] = Disturbance::Step { x_m: 1.0, height_m: 0.1, ramp_m: -1.0, track: Track::Left },
        "road.disturbances[1].ramp_m",
    );
}
