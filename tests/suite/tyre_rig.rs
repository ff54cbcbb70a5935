//! The tyre test rig (`ridelab tyre`, `verification::tyre::rig`) against the Magic Formula's
//! closed forms computed here by hand (Pacejka 2006: peak `D = μ F_z`, eqs 4.E13/4.E23, at the
//! slip where `C atan(B x - E (B x - atan B x)) = π/2`; `K_x`, eq 4.E15; `K_yα`, eq 4.E25), the
//! identity of combined and pure slip when one slip is zero (eqs 4.E50, 4.E58), and the command
//! end to end: files, columns, rows, and bad `--fz` refused on one line with nothing written.

use crate::common::{fails_with, ridelab, ridelab_ok, scratch};
use ridelab::verification::tyre::rig::{
    ALPHA_MAX_DEG, COMBINED_ALPHAS_DEG, COMBINED_KAPPAS, KAPPA_MAX, RigSettings, SWEEP_POINTS, sweep,
};
use ridelab::verification::tyre::{FZ_LIMIT_RATIO, MagicFormula, parse_tir, read_tir};
use std::f64::consts::FRAC_PI_2;
use std::path::Path;

const SHIPPED: [&str; 3] =
    ["vehicles/tyres/van-pacejka2006.tir", "vehicles/tyres/commonroad.tir", "vehicles/tyres/205-60R15.tir"];

/// A PAC2002 file without shifts (PHX*, PVX*, PHY*, PVY* all 0) and without combined-slip terms,
/// with friction and stiffness varying with load: `F_z0` 4000 N, `C_x` 1.65, `μ_x` 1.2 - 0.05
/// df_z, `E_x` 0.3, `K_x / F_z` (20 + 2 df_z) exp(-0.1 df_z); `C_y` 1.3, `μ_y` -(1.0 - 0.08
/// df_z), `E_y` 0, `K_yα` -20 F_z0 sin(2 atan(F_z / (1.8 F_z0))): every peak inside the sweeps
/// (α 11° to 16°).
const NO_SHIFTS: &str = "[UNITS]\nLENGTH = 'meter'\nFORCE = 'newton'\nANGLE = 'radian'\n\
     [MODEL]\nPROPERTY_FILE_FORMAT = 'PAC2002'\n[DIMENSION]\nUNLOADED_RADIUS = 0.3\n\
     [VERTICAL]\nFNOMIN = 4000\n\
     [LONGITUDINAL_COEFFICIENTS]\nPCX1 = 1.65\nPDX1 = 1.2\nPDX2 = -0.05\nPEX1 = 0.3\n\
     PKX1 = 20\nPKX2 = 2\nPKX3 = -0.1\nPTX1 = 2.3\n\
     [LATERAL_COEFFICIENTS]\nPCY1 = 1.3\nPDY1 = -1.0\nPDY2 = 0.08\nPKY1 = -20\nPKY2 = 1.8\n\
     PTY1 = 2.1\nPTY2 = 1.98\n";

/// The slip `x > 0` where `D sin(C atan(B x - E (B x - atan(B x))))` peaks: `t = B x` solves
/// `(1 - E) t + E atan t = tan(π / (2 C))` (bisection; the left side increases for E <= 1).
fn peak_slip(b: f64, c: f64, e: f64) -> f64 {
    let target = (FRAC_PI_2 / c).tan();
    let (mut lo, mut hi) = (0.0_f64, 1e3_f64);
    for _ in 0..200 {
        let t = 0.5 * (lo + hi);
        if (1.0 - e) * t + e * t.atan() < target {
            lo = t;
        } else {
            hi = t;
        }
    }
    0.5 * (lo + hi) / b
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn peaks_and_stiffnesses_are_the_formulas_by_hand_for_a_tyre_without_shifts() {
    let tyre = parse_tir(Path::new("no-shifts.tir"), NO_SHIFTS).unwrap();
    let fz0 = 4000.0_f64;
    let loads = vec![1500.0, 4000.0, 7000.0];
    let s = sweep(&tyre, &RigSettings { loads_n: loads.clone(), camber_rad: 0.0 }).unwrap();
    for (l, &fz) in s.loads.iter().zip(&loads) {
        let m = &l.summary;
        let dfz = (fz - fz0) / fz0;
        // Longitudinal: D_x = μ_x F_z, K_x (4.E15), B_x = K_x / (C_x D_x), E_x = 0.3.
        let mu_x = 1.2 - 0.05 * dfz;
        let k_x = fz * (20.0 + 2.0 * dfz) * (-0.1 * dfz).exp();
        let b_x = k_x / (1.65 * mu_x * fz);
        let kappa_peak = peak_slip(b_x, 1.65, 0.3);
        // Lateral: D_y = μ_y F_z (ISO: μ_y < 0), K_yα (4.E25), E_y = 0.
        let mu_y = 1.0 - 0.08 * dfz;
        let k_y = 20.0 * fz0 * (2.0 * (fz / (1.8 * fz0)).atan()).sin();
        let b_y = k_y / (1.3 * mu_y * fz);
        let alpha_peak = peak_slip(b_y, 1.3, 0.0);
        for (name, got, want) in [
            ("mu_x driving", m.peak_x_driving.mu, mu_x),
            ("mu_x braking", m.peak_x_braking.mu, mu_x),
            ("mu_y alpha > 0", m.peak_y_positive_alpha.mu, mu_y),
            ("mu_y alpha < 0", m.peak_y_negative_alpha.mu, mu_y),
            ("kappa at the peak", m.peak_x_driving.slip, kappa_peak),
            ("-kappa at the braking peak", -m.peak_x_braking.slip, kappa_peak),
            ("alpha at the peak", m.peak_y_positive_alpha.slip, alpha_peak),
            ("-alpha at the other peak", -m.peak_y_negative_alpha.slip, alpha_peak),
            ("C_kappa", m.slip_stiffness_n, k_x),
            ("C_alpha", m.cornering_stiffness_n_per_rad, k_y),
            ("C_kappa formula", m.checks.slip_stiffness_formula_n, k_x),
            ("C_alpha formula", m.checks.cornering_stiffness_formula_n_per_rad, k_y),
            ("mu_x formula", m.checks.mu_x_formula, mu_x),
            ("mu_y formula", m.checks.mu_y_formula, mu_y),
        ] {
            // Peaks refined on the model to 1e-9; slopes by central difference, (B h)^2 / 6 < 1e-5.
            let tol = if name.starts_with("C_") { 1e-5 } else { 1e-6 };
            assert!(rel(got, want) < tol, "F_z {fz} N: {name} {got} vs {want} by hand");
        }
        // The sampled curves agree with the refined peak to the sampling resolution: the largest
        // sample is below it, by less than the curvature over half a step.
        let sampled = l.fx_n.iter().fold(0.0_f64, |a, f| a.max(*f)) / fz;
        assert!(sampled <= mu_x + 1e-12 && mu_x - sampled < 1e-3, "F_z {fz}: sampled {sampled} vs {mu_x}");
        assert!(!m.peak_x_driving.at_sweep_end && !m.peak_y_positive_alpha.at_sweep_end);
        // No shifts: no force at zero slip.
        assert!(m.fy_at_zero_slip_n.abs() < 1e-9 && m.fx_at_zero_slip_n.abs() < 1e-9, "{m:?}");
        // Signs (ISO 8855): F_x with κ, F_y against α.
        assert!(m.peak_x_driving.force_n > 0.0 && m.peak_x_braking.force_n < 0.0);
        assert!(m.peak_y_positive_alpha.force_n < 0.0 && m.peak_y_negative_alpha.force_n > 0.0);
    }
    // With PKY1 = -15 the peak at 7000 N lies beyond 20 deg (B_y = 7.01, tan(π / 2.6) / B_y =
    // 0.375 rad = 21.5 deg): the rig reports the sweep's last sample and says so.
    let soft = parse_tir(Path::new("soft.tir"), &NO_SHIFTS.replace("PKY1 = -20", "PKY1 = -15")).unwrap();
    let s = sweep(&soft, &RigSettings { loads_n: vec![7000.0], camber_rad: 0.0 }).unwrap();
    let p = s.loads[0].summary.peak_y_positive_alpha;
    assert!(p.at_sweep_end && p.slip == ALPHA_MAX_DEG.to_radians() && p.mu < 0.94, "{p:?}");
}

#[test]
fn shipped_tyres_peak_at_mu_plus_minus_the_vertical_shift_and_stiffnesses_match_the_model() {
    for file in SHIPPED {
        let tyre = read_tir(Path::new(file)).unwrap();
        let s = sweep(&tyre, &RigSettings::defaults(&tyre)).unwrap();
        let fz0 = tyre.fz0_n * tyre.lfzo;
        assert_eq!(s.loads.len(), 3);
        for (l, ratio) in s.loads.iter().zip([0.5, 1.0, 1.5]) {
            let m = &l.summary;
            assert_eq!(m.fz_n, ratio * tyre.fz0_n);
            let (fz, dfz) = (m.fz_n, (m.fz_n - fz0) / fz0);
            // A vertical shift S_V lifts one side's peak and lowers the other's: the two peaks are
            // |D| + S_V and |D| - S_V (C > 1: the sine reaches 1 inside the sweep), their mean is
            // |D| / F_z = |PD1 + PD2 df_z| λ_μ (4.E13, 4.E23) at camber 0.
            let mu_x = ((tyre.pdx1 + tyre.pdx2 * dfz) * tyre.lmux).abs();
            let mu_y = ((tyre.pdy1 + tyre.pdy2 * dfz) * tyre.lmuy).abs();
            let mean_x = 0.5 * (m.peak_x_driving.mu + m.peak_x_braking.mu);
            let mean_y = 0.5 * (m.peak_y_positive_alpha.mu + m.peak_y_negative_alpha.mu);
            assert!(rel(mean_x, mu_x) < 1e-6, "{file} F_z {fz}: mean peak mu_x {mean_x} vs {mu_x}");
            assert!(rel(mean_y, mu_y) < 1e-6, "{file} F_z {fz}: mean peak mu_y {mean_y} vs {mu_y}");
            // S_Vy = F_z (PVY1 + PVY2 df_z) λ_Vy λ_μy at camber 0 is half the difference.
            let svy = fz * (tyre.pvy1 + tyre.pvy2 * dfz) * tyre.lvy * tyre.lmuy;
            let half = 0.5 * (m.peak_y_negative_alpha.force_n + m.peak_y_positive_alpha.force_n);
            assert!((half - svy).abs() < 1e-6 * fz, "{file} F_z {fz}: S_Vy {half} vs {svy}");
            // Stiffness at α = 0 against the formula's K at α_y = 0 (α = -S_Hy, a few mrad away):
            // the slope of D sin(C atan(B x - E (B x - atan B x))) at small x is
            // K (1 - (1 + E + C²/2) (B x)² + O((B x)^4)), so at x = S_H the measured stiffness is
            // below K by (1 + E + C²/2) t², t = B S_H (E of the side the shift puts x on).
            let k_y = -tyre.pky1 * fz0 * (2.0 * (fz / (tyre.pky2 * fz0)).atan()).sin() * tyre.lky;
            let k_x = fz * (tyre.pkx1 + tyre.pkx2 * dfz) * (tyre.pkx3 * dfz).exp() * tyre.lkx;
            let shy = (tyre.phy1 + tyre.phy2 * dfz) * tyre.lhy;
            let shx = (tyre.phx1 + tyre.phx2 * dfz) * tyre.lhx;
            let (c_y, c_x) = (tyre.pcy1 * tyre.lcy, tyre.pcx1 * tyre.lcx);
            let e_y = ((tyre.pey1 + tyre.pey2 * dfz) * (1.0 - tyre.pey3 * shy.signum()) * tyre.ley).min(1.0);
            let e_x =
                ((tyre.pex1 + tyre.pex2 * dfz + tyre.pex3 * dfz * dfz) * (1.0 - tyre.pex4 * shx.signum()) * tyre.lex)
                    .min(1.0);
            for (name, measured, k, b, sh, c, e) in [
                ("C_alpha", m.cornering_stiffness_n_per_rad, k_y, k_y / (c_y * mu_y * fz), shy, c_y, e_y),
                ("C_kappa", m.slip_stiffness_n, k_x, k_x / (c_x * mu_x * fz), shx, c_x, e_x),
            ] {
                let predicted = (1.0 + e + c * c / 2.0) * (b * sh).powi(2);
                let dev = 1.0 - measured / k;
                assert!(
                    (dev - predicted).abs() < 0.2 * predicted.abs() + 1e-6,
                    "{file} F_z {fz}: {name} {measured} is below K {k} by {dev}, predicted {predicted}"
                );
            }
            assert!(rel(m.checks.cornering_stiffness_formula_n_per_rad, k_y) < 1e-12);
            assert!(rel(m.checks.slip_stiffness_formula_n, k_x) < 1e-12);
            // Ply-steer and conicity: F_y(0) = D_y sin(C_y atan(B_y S_Hy)) + S_Vy, close to
            // K_y S_Hy + S_Vy for these small shifts.
            let linear = -k_y * shy + svy;
            assert!((m.fy_at_zero_slip_n - linear).abs() < 0.01 * fz, "{file}: F_y(0) {m:?} vs {linear}");
            // The peaks are car-tyre-like: inside the sweeps, F_x at 10-20 % slip.
            for p in [&m.peak_x_driving, &m.peak_x_braking] {
                assert!(!p.at_sweep_end && (0.1..0.2).contains(&p.slip.abs()), "{file}: {p:?}");
            }
            for p in [&m.peak_y_positive_alpha, &m.peak_y_negative_alpha] {
                assert!(!p.at_sweep_end && (4.0..18.0).contains(&p.slip.abs().to_degrees()), "{file}: {p:?}");
            }
        }
    }
}

#[test]
fn combined_slip_with_one_slip_zero_is_pure_slip_and_each_force_stays_within_its_pure_peak() {
    for file in SHIPPED {
        let tyre = read_tir(Path::new(file)).unwrap();
        for camber_deg in [0.0_f64, 4.0] {
            let settings =
                RigSettings { loads_n: RigSettings::defaults(&tyre).loads_n, camber_rad: camber_deg.to_radians() };
            let s = sweep(&tyre, &settings).unwrap();
            assert_eq!(COMBINED_KAPPAS[0], 0.0);
            assert_eq!(COMBINED_ALPHAS_DEG[0], 0.0);
            for l in &s.loads {
                let m = &l.summary;
                // κ = 0 and α = 0 give G = 1 and S_Vyκ = 0 exactly (4.E51, 4.E59, 4.E67).
                assert_eq!(l.combined_fy_n[0], l.fy_n, "{file}");
                assert_eq!(l.combined_fx_n[0], l.fx_n, "{file}");
                assert_eq!(m.checks.combined_minus_pure_n, 0.0);
                // Each combined force is at most its own pure-slip peak, and braking slip takes
                // side force away at 10 deg slip angle.
                let peak_fx = m.peak_x_driving.force_n.abs().max(m.peak_x_braking.force_n.abs());
                let peak_fy = m.peak_y_positive_alpha.force_n.abs().max(m.peak_y_negative_alpha.force_n.abs());
                for c in &l.combined_fy_n {
                    assert!(c.iter().all(|f| f.abs() <= peak_fy * (1.0 + 1e-12)), "{file}");
                }
                for c in &l.combined_fx_n {
                    assert!(c.iter().all(|f| f.abs() <= peak_fx * (1.0 + 1e-12)), "{file}");
                }
                assert!(m.checks.fx_over_pure_peak <= 1.0 + 1e-12 && m.checks.fy_over_pure_peak <= 1.0 + 1e-12);
                // (With camber the κ-induced side force S_Vyκ, RVY3 γ, may add more than G_yκ
                // takes away.)
                let at = |deg: f64| s.alpha_deg.iter().position(|a| *a == deg).unwrap();
                for k in (1..COMBINED_KAPPAS.len()).filter(|_| camber_deg == 0.0) {
                    let (pure, braked) = (l.fy_n[at(10.0)].abs(), l.combined_fy_n[k][at(10.0)].abs());
                    assert!(braked < pure, "{file}: kappa {} at 10 deg: {braked} vs {pure}", COMBINED_KAPPAS[k]);
                }
                // The resultant is not bounded by a friction circle in MF 5.2 (each force is
                // weighted on its own, and the residual side force adds to F_x at α = 0): it
                // exceeds the larger pure peak (by 0.02 to 10 per cent for these files).
                let r = m.checks.resultant_over_pure_peak;
                assert!(r > 1.0, "{file}: resultant {r}");
            }
        }
    }
}

#[test]
fn loads_outside_the_model_are_refused_naming_the_load() {
    let tyre = MagicFormula::pacejka_205_60r15();
    let limit = FZ_LIMIT_RATIO * tyre.fz0_n * tyre.lfzo;
    let err = |loads: Vec<f64>, camber_rad: f64| {
        sweep(&tyre, &RigSettings { loads_n: loads, camber_rad }).unwrap_err().to_string()
    };
    let e = err(vec![2000.0, 0.0], 0.0);
    assert!(e.starts_with("fz[1]: ") && e.contains("> 0"), "{e}");
    assert!(err(vec![-1.0], 0.0).starts_with("fz[0]: "));
    assert!(err(vec![f64::NAN], 0.0).starts_with("fz[0]: "));
    let e = err(vec![limit * 1.001], 0.0);
    assert!(e.starts_with("fz[0]: ") && e.contains("load limit"), "{e}");
    assert!(err(vec![3000.0, 3000.0], 0.0).contains("twice"));
    assert!(err(vec![], 0.0).starts_with("fz: "));
    assert!(err(vec![1.0; 7], 0.0).starts_with("fz: "));
    assert!(err(vec![3000.0], 2.0).starts_with("camber_deg: "));
    // At the limit itself the model evaluates the load as given.
    assert!(sweep(&tyre, &RigSettings { loads_n: vec![limit], camber_rad: 0.0 }).is_ok());
}

/// The lines of a CSV file.
fn csv_lines(path: &Path) -> Vec<String> {
    std::fs::read_to_string(path).unwrap().lines().map(str::to_string).collect()
}

#[test]
fn the_command_writes_every_sweep_and_prints_a_row_per_load() {
    let d = scratch("tyre-rig", "ok");
    for file in SHIPPED {
        let out = d.join(Path::new(file).file_stem().unwrap());
        let o = out.to_str().unwrap();
        let run = ridelab_ok(&["tyre", file, "--fz", "2000,4000,6000", "--out", o]);
        let stdout = String::from_utf8_lossy(&run.stdout);
        for fz in ["2000.0", "4000.0", "6000.0"] {
            assert!(stdout.lines().any(|l| l.trim_start().starts_with(fz)), "{file}: no row for {fz}:\n{stdout}");
        }
        assert!(stdout.contains("C_alpha") && stdout.contains("(N/deg)"), "{stdout}");
        let rows = SWEEP_POINTS + 1;
        let loads = ["2000", "4000", "6000"];
        let header = |x: &str, f: &dyn Fn(&str) -> Vec<String>| {
            let mut h = vec![x.to_string()];
            h.extend(loads.iter().flat_map(|fz| f(fz)));
            h.join(",")
        };
        let expected = [
            ("longitudinal.csv", header("kappa", &|fz| vec![format!("fx_n_fz_{fz}")])),
            ("lateral.csv", header("alpha_deg", &|fz| vec![format!("fy_n_fz_{fz}")])),
            (
                "combined_lateral.csv",
                header("alpha_deg", &|fz| COMBINED_KAPPAS.iter().map(|k| format!("fy_n_fz_{fz}_kappa_{k}")).collect()),
            ),
            (
                "combined_longitudinal.csv",
                header("kappa", &|fz| {
                    COMBINED_ALPHAS_DEG.iter().map(|a| format!("fx_n_fz_{fz}_alpha_deg_{a}")).collect()
                }),
            ),
        ];
        for (name, header) in expected {
            let lines = csv_lines(&out.join(name));
            assert_eq!(lines[0], header, "{file}: {name}");
            assert_eq!(lines.len(), rows, "{file}: {name}");
            let columns = header.split(',').count();
            assert!(lines[1..].iter().all(|l| l.split(',').count() == columns), "{file}: {name}");
            // The slip column runs over the sweep in exact decimal steps, zero slip in the middle.
            let max = if header.starts_with("kappa") { KAPPA_MAX } else { ALPHA_MAX_DEG };
            let first = |l: &str| l.split(',').next().unwrap().parse::<f64>().unwrap();
            assert_eq!(first(&lines[1]), -max);
            assert_eq!(first(&lines[rows - 1]), max);
            assert_eq!(first(&lines[1 + SWEEP_POINTS / 2]), 0.0);
        }
        // The CSV is the model: lateral.csv at 5 deg is F_y0(5 deg) at 4000 N.
        let tyre = read_tir(Path::new(file)).unwrap();
        let lines = csv_lines(&out.join("lateral.csv"));
        let row = lines.iter().find(|l| l.starts_with("5,")).unwrap();
        let fy: f64 = row.split(',').nth(2).unwrap().parse().unwrap();
        assert_eq!(fy, tyre.pure_lateral_n(5f64.to_radians(), 4000.0, 0.0), "{file}");
        let j: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
        let l = &j["loads"][1];
        assert_eq!(l["fz_n"], 4000.0);
        let per_rad = l["cornering_stiffness_n_per_rad"].as_f64().unwrap();
        assert!(rel(l["cornering_stiffness_n_per_deg"].as_f64().unwrap(), per_rad * FRAC_PI_2 / 90.0) < 1e-12);
        for key in ["slip_stiffness_n", "fy_at_zero_slip_n", "checks"] {
            assert!(!l[key].is_null(), "{file}: {key}");
        }
        assert!(l["peak_mu_y"]["positive_alpha"]["alpha_deg"].as_f64().unwrap() > 0.0);
        assert!(l["peak_mu_x"]["braking"]["kappa"].as_f64().unwrap() < 0.0);
        let mut figures = vec!["longitudinal.svg".to_string(), "lateral.svg".to_string()];
        for fz in loads {
            figures.push(format!("combined_lateral_fz_{fz}.svg"));
            figures.push(format!("combined_longitudinal_fz_{fz}.svg"));
        }
        for f in &figures {
            let svg = std::fs::read_to_string(out.join(f)).unwrap();
            assert!(svg.contains("<svg") && svg.contains("(N)"), "{file}: {f}");
        }
        let mut entries: Vec<String> =
            std::fs::read_dir(&out).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().to_string()).collect();
        entries.sort();
        assert_eq!(entries.len(), 4 + 1 + figures.len(), "{entries:?}");
        // The same input gives the same bytes.
        let again = d.join("again");
        ridelab_ok(&["tyre", file, "--fz", "2000,4000,6000", "--out", again.to_str().unwrap()]);
        for f in ["summary.json", "combined_lateral.csv", "lateral.svg"] {
            assert_eq!(std::fs::read(out.join(f)).unwrap(), std::fs::read(again.join(f)).unwrap(), "{file}: {f}");
        }
    }
    // Without --fz: 0.5, 1 and 1.5 x FNOMIN (3600 N for the CommonRoad tyre).
    let out = d.join("default");
    let run = ridelab_ok(&["tyre", "vehicles/tyres/commonroad.tir", "--out", out.to_str().unwrap(), "--json"]);
    let j: serde_json::Value = serde_json::from_slice(&run.stdout).unwrap();
    assert_eq!(j["inputs"]["fz_n"], serde_json::json!([1800.0, 3600.0, 5400.0]));
    assert_eq!(csv_lines(&out.join("lateral.csv"))[0], "alpha_deg,fy_n_fz_1800,fy_n_fz_3600,fy_n_fz_5400");
}

#[test]
fn a_bad_load_or_camber_is_one_line_naming_the_flag_and_nothing_is_written() {
    let d = scratch("tyre-rig", "bad");
    let tir = "vehicles/tyres/van-pacejka2006.tir";
    let out = d.join("out");
    let o = out.to_str().unwrap();
    // A directory that exists keeps what it had.
    let kept = d.join("kept");
    std::fs::create_dir_all(&kept).unwrap();
    std::fs::write(kept.join("mine.txt"), "mine").unwrap();
    for (fz, needle) in [
        ("0", "> 0"),
        ("-2000", "> 0"),
        ("2000,nan", "fz[1]"),
        ("inf", "> 0"),
        ("16000.5", "load limit"),
        ("3000,3000", "twice"),
        ("1,2,3,4,5,6,7", "1 to 6"),
    ] {
        for target in [o, kept.to_str().unwrap()] {
            let r = ridelab(&["tyre", tir, "--fz", fz, "--out", target]);
            fails_with(&r, &["--fz", needle]);
            assert_eq!(r.status.code(), Some(1), "--fz {fz}");
        }
        assert!(!out.exists(), "--fz {fz} wrote {}", out.display());
        let left: Vec<_> = std::fs::read_dir(&d).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert_eq!(left, vec![std::ffi::OsString::from("kept")], "--fz {fz} left {left:?}");
        let inside: Vec<_> = std::fs::read_dir(&kept).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert_eq!(inside, vec![std::ffi::OsString::from("mine.txt")], "--fz {fz}");
    }
    let r = ridelab(&["tyre", tir, "--camber-deg", "120", "--out", o]);
    fails_with(&r, &["--camber-deg", "90"]);
    assert_eq!(r.status.code(), Some(1));
    // Not a number: the argument parser's usage error, exit 2.
    let r = ridelab(&["tyre", tir, "--fz", "heavy", "--out", o]);
    fails_with(&r, &["--fz", "heavy"]);
    assert_eq!(r.status.code(), Some(2));
    // A .tir the reader refuses names the file and the key.
    let bad =
        crate::common::edited_copy(&d, tir, "positive-ky.tir", "PKY1                      = -14.95", "PKY1 = 14.95");
    let r = ridelab(&["tyre", bad.to_str().unwrap(), "--out", o]);
    fails_with(&r, &["positive-ky.tir", "PKY1"]);
    assert_eq!(r.status.code(), Some(1));
    assert!(!out.exists());
}
