//! The tyre test rig: the steady-state Magic Formula of a [`MagicFormula`] swept as a flat-track
//! machine sweeps a tyre, so that a `.tir` file can be checked before a study. Per load: F_x
//! against slip ratio κ, F_y against slip angle α (pure slip, Pacejka 2006 eqs 4.E9-4.E30 as
//! PAC2002 writes them, [`MagicFormula::pure_longitudinal_n`], [`MagicFormula::pure_lateral_n`]),
//! and combined slip (eqs 4.E50-4.E67, [`MagicFormula::combined`]): F_y(α) at braking slips
//! [`COMBINED_KAPPAS`] and F_x(κ) at slip angles [`COMBINED_ALPHAS_DEG`]. No relaxation (steady
//! state) and no second model: every number is the model's own.
//!
//! Measured from the sweeps, as a rig measures them: the peak friction `μ = |F| / F_z` on each
//! side of zero slip and the slip where it occurs (the sampled maximum refined by golden-section
//! search on the model between its neighbours), the cornering stiffness `C_α = -∂F_y/∂α` and the
//! slip stiffness `C_κ = ∂F_x/∂κ` at zero slip (central differences), and the residual forces at
//! zero slip (ply-steer and conicity, `F_y(α = 0) = K_y S_Hy + S_Vy` to first order). Beside them
//! the formula values they should agree with ([`Checks`]): K_x of eq 4.E15, K_yα of eq 4.E25,
//! `|D| = μ F_z` of eqs 4.E13 and 4.E23; the measured stiffness is the slope at zero slip, the
//! formula's at zero *shifted* slip (`κ = -S_Hx`, `α = -S_Hy`), so the two differ by the second
//! order of the shifts.

use super::{FZ_LIMIT_RATIO, MagicFormula};
use crate::foundation::error::{Error, Result};
use serde::Serialize;

/// Samples of each sweep (odd, so that zero slip is a sample).
pub const SWEEP_POINTS: usize = 401;
/// The slip-ratio sweep runs over `[-KAPPA_MAX, KAPPA_MAX]` (locked wheel to spinning at twice
/// the road speed).
pub const KAPPA_MAX: f64 = 1.0;
/// The slip-angle sweep runs over `[-ALPHA_MAX_DEG, ALPHA_MAX_DEG]` (deg).
pub const ALPHA_MAX_DEG: f64 = 20.0;
/// Slip ratios of the combined lateral sweep: free rolling and three braking slips.
pub const COMBINED_KAPPAS: [f64; 4] = [0.0, -0.05, -0.1, -0.2];
/// Slip angles of the combined longitudinal sweep (deg).
pub const COMBINED_ALPHAS_DEG: [f64; 4] = [0.0, 2.0, 5.0, 10.0];
/// Most loads one rig run sweeps (one colour each in a figure).
pub const MAX_LOADS: usize = 6;
/// Largest camber magnitude the rig sets (deg): the model clamps camber to ±90°.
pub const MAX_CAMBER_DEG: f64 = 90.0;
/// Step of the central differences (unit slip, rad). Near zero slip
/// `F ≈ K (x - (1 + E + C²/2) B² x³ / 3)`, so the truncation error is `(1 + E + C²/2)(B h)² / 3`
/// of the slope: below 1e-5 for B up to 20 and `1 + E + C²/2` up to 3; rounding adds below 1e-9.
const DIFF_STEP: f64 = 1e-4;

/// What the rig is asked: the wheel loads and the camber of every sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct RigSettings {
    /// Wheel loads F_z (N), one curve each.
    pub loads_n: Vec<f64>,
    /// Camber γ (rad, ISO 8855), the same in every sweep.
    pub camber_rad: f64,
}

impl RigSettings {
    /// The default rig run of `tyre`: loads 0.5, 1 and 1.5 times the nominal load F_z0 (FNOMIN),
    /// camber 0.
    pub fn defaults(tyre: &MagicFormula) -> RigSettings {
        RigSettings { loads_n: [0.5, 1.0, 1.5].iter().map(|r| r * tyre.fz0_n).collect(), camber_rad: 0.0 }
    }

    /// Checks the settings against `tyre`: 1 to [`MAX_LOADS`] loads, each finite, positive, given
    /// once and at most the load the model evaluates, [`FZ_LIMIT_RATIO`] `F'_z0` (above it the
    /// model holds the load at the limit, so the curve would be the limit's, not the load's);
    /// camber finite, at most [`MAX_CAMBER_DEG`]. Keys `fz[i]` and `camber_deg`
    /// ([`Error::Invalid`]).
    pub fn validate(&self, tyre: &MagicFormula) -> Result<()> {
        let n = self.loads_n.len();
        if n == 0 || n > MAX_LOADS {
            return Err(Error::invalid("fz", format!("give 1 to {MAX_LOADS} wheel loads, got {n}")));
        }
        let limit = FZ_LIMIT_RATIO * tyre.fz0_n * tyre.lfzo;
        for (i, &fz) in self.loads_n.iter().enumerate() {
            let key = format!("fz[{i}]");
            if !(fz.is_finite() && fz > 0.0) {
                return Err(Error::invalid(key, format!("a wheel load must be a finite number > 0 N, got {fz}")));
            }
            if fz > limit {
                return Err(Error::invalid(
                    key,
                    format!(
                        "{fz} N is above the model's load limit {limit} N ({FZ_LIMIT_RATIO} x FNOMIN x LFZO), where the Magic Formula is held at the limit"
                    ),
                ));
            }
            if self.loads_n[..i].contains(&fz) {
                return Err(Error::invalid(key, format!("{fz} N is given twice")));
            }
        }
        let camber_deg = self.camber_rad.to_degrees();
        if !(camber_deg.is_finite() && camber_deg.abs() <= MAX_CAMBER_DEG) {
            return Err(Error::invalid(
                "camber_deg",
                format!("camber must be a finite angle within ±{MAX_CAMBER_DEG} deg, got {camber_deg}"),
            ));
        }
        Ok(())
    }
}

/// A peak of a force curve on one side of zero slip.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Peak {
    /// Friction coefficient `|F| / F_z`.
    pub mu: f64,
    /// The force at the peak (N, ISO signs).
    pub force_n: f64,
    /// The slip where it occurs: κ (unit slip) or α (rad).
    pub slip: f64,
    /// The peak is the sweep's last sample: the force still grows there, the true peak lies
    /// beyond the sweep (or the curve has none).
    pub at_sweep_end: bool,
}

/// The formula values the measurements should agree with, at the load and camber of the sweep.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Checks {
    /// `K_x = F_z (PKX1 + PKX2 df_z) exp(PKX3 df_z) λ_Kx` (eq 4.E15), N per unit slip.
    pub slip_stiffness_formula_n: f64,
    /// `-K_yα = -PKY1 F'_z0 sin(PKY4 atan(F_z / (PKY2 F'_z0))) (1 - PKY3 |γ λ_γy|) λ_Ky`
    /// (eq 4.E25 with PAC2002's camber factor), N/rad.
    pub cornering_stiffness_formula_n_per_rad: f64,
    /// `|D_x| / F_z = |(PDX1 + PDX2 df_z)(1 - PDX3 γ²)| λ_μx` (eq 4.E13).
    pub mu_x_formula: f64,
    /// `|D_y| / F_z = |(PDY1 + PDY2 df_z)(1 - PDY3 γ²)| λ_μy` (eq 4.E23).
    pub mu_y_formula: f64,
    /// Largest `|F_y(κ = 0, α) - F_y0(α)|` and `|F_x(κ, α = 0) - F_x0(κ)|` over the sweeps (N):
    /// combined slip with one slip zero is pure slip (eqs 4.E50, 4.E58), so 0.
    pub combined_minus_pure_n: f64,
    /// Largest `|F_x|` of the combined sweeps over the pure-slip F_x peak of the load: at most 1
    /// when the weight `G_xα` (eq 4.E51) stays at most 1.
    pub fx_over_pure_peak: f64,
    /// Largest `|F_y|` of the combined sweeps over the pure-slip F_y peak of the load: at most 1
    /// when `G_yκ` (eq 4.E59) stays at most 1 and the κ-induced side force `S_Vyκ` (eq 4.E67)
    /// does not lift F_y above the pure peak.
    pub fy_over_pure_peak: f64,
    /// Largest resultant `√(F_x² + F_y²)` of the combined sweeps over the larger pure-slip peak
    /// force of the load. The MF 5.2 weighting functions reduce each force on its own; they do not
    /// bound the resultant by a friction circle: near one slip's peak a little of the other slip
    /// adds its force linearly and takes the first away only quadratically, so this exceeds 1 by a
    /// few per cent for most tyres.
    pub resultant_over_pure_peak: f64,
    /// Slip ratio κ where that resultant occurs.
    pub resultant_kappa: f64,
    /// Slip angle α (rad) where that resultant occurs.
    pub resultant_alpha_rad: f64,
}

/// Everything the rig measured at one load.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LoadSummary {
    /// Wheel load F_z (N).
    pub fz_n: f64,
    /// Peak of F_x / F_z driving (κ > 0).
    pub peak_x_driving: Peak,
    /// Peak of |F_x| / F_z braking (κ < 0).
    pub peak_x_braking: Peak,
    /// Peak of |F_y| / F_z at positive slip angles (F_y < 0 in ISO 8855).
    pub peak_y_positive_alpha: Peak,
    /// Peak of |F_y| / F_z at negative slip angles.
    pub peak_y_negative_alpha: Peak,
    /// Cornering stiffness `C_α = -∂F_y/∂α` at α = 0, κ = 0 (N/rad).
    pub cornering_stiffness_n_per_rad: f64,
    /// Slip stiffness `C_κ = ∂F_x/∂κ` at κ = 0, α = 0 (N per unit slip).
    pub slip_stiffness_n: f64,
    /// F_y at α = 0, κ = 0 (N): ply-steer and conicity, plus camber thrust with camber.
    pub fy_at_zero_slip_n: f64,
    /// F_x at κ = 0, α = 0 (N): the formula's longitudinal offsets `K_x S_Hx + S_Vx`.
    pub fx_at_zero_slip_n: f64,
    /// Formula values to compare with.
    pub checks: Checks,
}

impl LoadSummary {
    /// The larger of the two longitudinal peaks (braking on a tie).
    pub fn peak_x(&self) -> &Peak {
        if self.peak_x_driving.mu > self.peak_x_braking.mu { &self.peak_x_driving } else { &self.peak_x_braking }
    }

    /// The larger of the two lateral peaks (positive α on a tie).
    pub fn peak_y(&self) -> &Peak {
        if self.peak_y_negative_alpha.mu > self.peak_y_positive_alpha.mu {
            &self.peak_y_negative_alpha
        } else {
            &self.peak_y_positive_alpha
        }
    }
}

/// The sweeps at one load: forces over [`Sweeps::kappa`] and [`Sweeps::alpha_rad`].
#[derive(Debug, Clone, PartialEq)]
pub struct LoadSweep {
    /// Pure-slip F_x over κ (N).
    pub fx_n: Vec<f64>,
    /// Pure-slip F_y over α (N).
    pub fy_n: Vec<f64>,
    /// Combined-slip F_y over α, one curve per slip ratio of [`COMBINED_KAPPAS`] (N).
    pub combined_fy_n: Vec<Vec<f64>>,
    /// Combined-slip F_x over κ, one curve per slip angle of [`COMBINED_ALPHAS_DEG`] (N).
    pub combined_fx_n: Vec<Vec<f64>>,
    /// What was measured.
    pub summary: LoadSummary,
}

/// A whole rig run.
#[derive(Debug, Clone, PartialEq)]
pub struct Sweeps {
    /// Camber of every sweep (rad).
    pub camber_rad: f64,
    /// Slip ratios of the longitudinal sweeps.
    pub kappa: Vec<f64>,
    /// Slip angles of the lateral sweeps as set (deg, exact decimal steps).
    pub alpha_deg: Vec<f64>,
    /// The same slip angles (rad).
    pub alpha_rad: Vec<f64>,
    /// One per load, in the order given.
    pub loads: Vec<LoadSweep>,
}

/// `SWEEP_POINTS` values from `-max` to `max`, each `max k / m` for `k = -m..=m`: exact decimal
/// steps, so `0.005` and `0.1` print as such.
fn grid(max: f64) -> Vec<f64> {
    let m = (SWEEP_POINTS / 2) as f64;
    (0..SWEEP_POINTS).map(|i| max * (i as f64 - m) / m).collect()
}

/// The peak of `|f|` over the samples `xs` with `ys = f(xs)` whose index lies in `range`, refined
/// between the neighbouring samples by golden-section search on `f` (60 steps shrink the bracket
/// by 3e-13) unless it is the first or last sample of the sweep.
fn peak(xs: &[f64], ys: &[f64], range: std::ops::Range<usize>, fz: f64, f: impl Fn(f64) -> f64) -> Peak {
    let i = range.clone().fold(range.start, |best, k| if ys[k].abs() > ys[best].abs() { k } else { best });
    let at_sweep_end = i == 0 || i == xs.len() - 1;
    let (mut x, mut force) = (xs[i], ys[i]);
    if !at_sweep_end {
        let g = (5f64.sqrt() - 1.0) / 2.0;
        let (mut a, mut b) = (xs[i - 1], xs[i + 1]);
        for _ in 0..60 {
            let (c, d) = (b - g * (b - a), a + g * (b - a));
            if f(c).abs() > f(d).abs() {
                b = d;
            } else {
                a = c;
            }
        }
        let xm = 0.5 * (a + b);
        let fm = f(xm);
        if fm.abs() > force.abs() {
            (x, force) = (xm, fm);
        }
    }
    Peak { mu: force.abs() / fz, force_n: force, slip: x, at_sweep_end }
}

/// `∂f/∂x` at 0 by central difference.
fn slope_at_zero(f: impl Fn(f64) -> f64) -> f64 {
    (f(DIFF_STEP) - f(-DIFF_STEP)) / (2.0 * DIFF_STEP)
}

/// Runs the rig: every sweep at every load of `settings` (checked with [`RigSettings::validate`]).
pub fn sweep(tyre: &MagicFormula, settings: &RigSettings) -> Result<Sweeps> {
    settings.validate(tyre)?;
    let kappa = grid(KAPPA_MAX);
    let alpha_deg = grid(ALPHA_MAX_DEG);
    let alpha_rad: Vec<f64> = alpha_deg.iter().map(|a| a.to_radians()).collect();
    let loads =
        settings.loads_n.iter().map(|&fz| sweep_load(tyre, fz, settings.camber_rad, &kappa, &alpha_rad)).collect();
    Ok(Sweeps { camber_rad: settings.camber_rad, kappa, alpha_deg, alpha_rad, loads })
}

/// The sweeps and measurements at load `fz` (N), camber `gamma` (rad).
fn sweep_load(tyre: &MagicFormula, fz: f64, gamma: f64, kappa: &[f64], alpha_rad: &[f64]) -> LoadSweep {
    let fx0 = |k: f64| tyre.pure_longitudinal_n(k, fz, gamma);
    let fy0 = |a: f64| tyre.pure_lateral_n(a, fz, gamma);
    let fx_n: Vec<f64> = kappa.iter().map(|&k| fx0(k)).collect();
    let fy_n: Vec<f64> = alpha_rad.iter().map(|&a| fy0(a)).collect();
    let (zero, n) = (SWEEP_POINTS / 2, SWEEP_POINTS);
    let peak_x_driving = peak(kappa, &fx_n, zero + 1..n, fz, fx0);
    let peak_x_braking = peak(kappa, &fx_n, 0..zero, fz, fx0);
    let peak_y_positive_alpha = peak(alpha_rad, &fy_n, zero + 1..n, fz, fy0);
    let peak_y_negative_alpha = peak(alpha_rad, &fy_n, 0..zero, fz, fy0);
    let peak_fx = peak_x_driving.force_n.abs().max(peak_x_braking.force_n.abs());
    let peak_fy = peak_y_positive_alpha.force_n.abs().max(peak_y_negative_alpha.force_n.abs());
    let pure_peak = peak_fx.max(peak_fy);

    let mut combined_minus_pure = 0.0_f64;
    let (mut max_fx, mut max_fy) = (0.0_f64, 0.0_f64);
    let mut resultant = (0.0_f64, 0.0, 0.0);
    let mut combined = |k: f64, a: f64| {
        let f = tyre.combined(k, a, fz, gamma);
        let r = f.fx_n.hypot(f.fy_n);
        if r > resultant.0 {
            resultant = (r, k, a);
        }
        max_fx = max_fx.max(f.fx_n.abs());
        max_fy = max_fy.max(f.fy_n.abs());
        f
    };
    let combined_fy_n: Vec<Vec<f64>> = COMBINED_KAPPAS
        .iter()
        .map(|&k| {
            alpha_rad
                .iter()
                .zip(&fy_n)
                .map(|(&a, &pure)| {
                    let f = combined(k, a);
                    if k == 0.0 {
                        combined_minus_pure = combined_minus_pure.max((f.fy_n - pure).abs());
                    }
                    f.fy_n
                })
                .collect()
        })
        .collect();
    let combined_fx_n: Vec<Vec<f64>> = COMBINED_ALPHAS_DEG
        .iter()
        .map(|&a_deg| {
            let a = f64::to_radians(a_deg);
            kappa
                .iter()
                .zip(&fx_n)
                .map(|(&k, &pure)| {
                    let f = combined(k, a);
                    if a_deg == 0.0 {
                        combined_minus_pure = combined_minus_pure.max((f.fx_n - pure).abs());
                    }
                    f.fx_n
                })
                .collect()
        })
        .collect();

    let ratio = |a: f64, b: f64| if b > 0.0 { a / b } else { 0.0 };
    let fz0 = tyre.fz0_n * tyre.lfzo;
    let dfz = (fz - fz0) / fz0;
    let (gx, gy) = (gamma * tyre.lgax, gamma * tyre.lgay);
    let checks = Checks {
        slip_stiffness_formula_n: tyre.slip_stiffness_n(fz),
        cornering_stiffness_formula_n_per_rad: tyre.cornering_stiffness_n_per_rad(fz) * (1.0 - tyre.pky3 * gy.abs()),
        mu_x_formula: ((tyre.pdx1 + tyre.pdx2 * dfz) * (1.0 - tyre.pdx3 * gx * gx) * tyre.lmux).abs(),
        mu_y_formula: ((tyre.pdy1 + tyre.pdy2 * dfz) * (1.0 - tyre.pdy3 * gy * gy) * tyre.lmuy).abs(),
        combined_minus_pure_n: combined_minus_pure,
        fx_over_pure_peak: ratio(max_fx, peak_fx),
        fy_over_pure_peak: ratio(max_fy, peak_fy),
        resultant_over_pure_peak: ratio(resultant.0, pure_peak),
        resultant_kappa: resultant.1,
        resultant_alpha_rad: resultant.2,
    };
    let summary = LoadSummary {
        fz_n: fz,
        peak_x_driving,
        peak_x_braking,
        peak_y_positive_alpha,
        peak_y_negative_alpha,
        cornering_stiffness_n_per_rad: -slope_at_zero(fy0),
        slip_stiffness_n: slope_at_zero(fx0),
        fy_at_zero_slip_n: fy_n[zero],
        fx_at_zero_slip_n: fx_n[zero],
        checks,
    };
    LoadSweep { fx_n, fy_n, combined_fy_n, combined_fx_n, summary }
}
