//! Electronic stability control: the reference yaw rate against the
//! single-track formula by hand, the allocation's sign on the road, ESC off bit-identical to a
//! van without one, bad ESC keys and `--esc` words, and FMVSS 126 passed with ESC on, its
//! yaw-rate ratios recomputed from `telemetry.csv` by the standard's definitions.

use crate::common::{fails_with, ridelab, ridelab_ok, run, scratch};
use ridelab::foundation::vehicle::{GRAVITY_M_S2, Vehicle};
use ridelab::verification::manoeuvre::{ManoeuvreSpec, Telemetry};
use ridelab::verification::sim::esc::{Esc, EscMode};
use std::path::{Path, PathBuf};

fn van() -> Vehicle {
    Vehicle::load(Path::new("vehicles/van.toml")).unwrap()
}

/// The van without its `[full_vehicle.esc]` table.
fn van_without_esc_table() -> Vehicle {
    let mut v = van();
    v.spec.full_vehicle.as_mut().unwrap().esc = None;
    v
}

fn tmp(name: &str) -> PathBuf {
    scratch("esc", name)
}

/// The shipped sine with dwell as one run at `deg` of handwheel (left first).
fn swd_single(dir: &Path, deg: f64) -> PathBuf {
    let text = std::fs::read_to_string("manoeuvres/sine-with-dwell.toml").unwrap();
    let series_line = text.lines().find(|l| l.starts_with("series = ")).unwrap();
    let text = text
        .replace(series_line, "")
        .replace("amplitude = { sis_file = \"sis.toml\", max_deg = 300.0 }", &format!("amplitude = {{ deg = {deg} }}"));
    let file = dir.join(format!("swd-{deg}.toml"));
    std::fs::write(&file, text).unwrap();
    file
}

/// The shipped van's text with its URDF and tyre file named by absolute paths, so a copy
/// elsewhere resolves them.
fn absolute_paths(text: &str) -> String {
    let here = std::fs::canonicalize("vehicles").unwrap();
    let abs = |p: &str| here.join(p).display().to_string();
    text.replacen("urdf = \"van.urdf\"", &format!("urdf = {:?}", abs("van.urdf")), 1).replacen(
        "file = \"tyres/van-pacejka2006.tir\"",
        &format!("file = {:?}", abs("tyres/van-pacejka2006.tir")),
        1,
    )
}

#[test]
fn the_reference_yaw_rate_is_the_single_track_formula_by_hand() {
    let v = van();
    let full = v.full().unwrap();
    let tyre = ridelab::verification::tyre::read_tir(&v.resolve(&full.tyre_spec().unwrap().0.file)).unwrap();
    let esc = Esc::for_vehicle(&v, full, &tyre).expect("the shipped van has ESC on");
    // The van's understeer gradient, 1.64 deg/g (docs/models.md), in rad per m/s^2, and its
    // wheelbase 1.1508 + 1.3211 m.
    let k = 1.64f64.to_radians() / GRAVITY_M_S2;
    let l = 2.4719;
    assert!((esc.vehicle.understeer_gradient_rad_s2_per_m - k).abs() < 0.01 * k, "{:?}", esc.vehicle);
    assert!((esc.vehicle.wheelbase_m - l).abs() < 1e-12);
    // 80 km/h, 1 deg of road-wheel steer: 22.222 x 0.017453 / (2.4719 + 0.0029187 x 493.83)
    // = 0.38785 / 3.9133 = 0.09911 rad/s (5.68 deg/s), below 0.85 x 9.80665 / 22.222 = 0.3751.
    let v80 = 80.0 / 3.6;
    let r = esc.reference_yaw_rate_rad_s(v80, 1f64.to_radians());
    assert!((r - 0.09911).abs() < 0.001, "{r}");
    let by_formula = v80 * 1f64.to_radians() / (l + esc.vehicle.understeer_gradient_rad_s2_per_m * v80 * v80);
    assert!((r - by_formula).abs() < 1e-12);
    // 5 deg right would be 0.4956 rad/s: saturated at -0.85 mu g / v.
    let r = esc.reference_yaw_rate_rad_s(v80, -5f64.to_radians());
    assert!((r + 0.85 * 1.0 * GRAVITY_M_S2 / v80).abs() < 1e-12, "{r}");
}

#[test]
fn esc_off_is_bit_identical_to_a_van_without_esc() {
    let dir = tmp("off");
    let file = swd_single(&dir, 150.0);
    let spec = ManoeuvreSpec::load(&file).unwrap();
    let off = ridelab::pipeline::with_esc(van(), Some(false)).unwrap();
    let (_, a) = run(&spec, &file, &off).unwrap();
    let (_, b) = run(&spec, &file, &van_without_esc_table()).unwrap();
    assert_eq!(a.states.len(), b.states.len());
    assert!(a.states == b.states && a.demands == b.demands, "ESC off differs from no ESC");
    assert!(a.states.iter().all(|s| s.esc.is_none()));
    // The command line: `--esc off` and the file without its table write the same telemetry.
    let text = absolute_paths(&std::fs::read_to_string("vehicles/van.toml").unwrap());
    let at = text.find("[full_vehicle.esc]").unwrap();
    let bare = dir.join("bare.toml");
    std::fs::write(&bare, &text[..at]).unwrap();
    let (o1, o2) = (dir.join("off"), dir.join("bare"));
    let f = file.to_str().unwrap();
    ridelab_ok(&["run", f, "--esc", "off", "--out", o1.to_str().unwrap(), "--no-recording"]);
    let r = ridelab(&["run", f, "--vehicle", bare.to_str().unwrap(), "--out", o2.to_str().unwrap(), "--no-recording"]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let csv = |d: &Path| std::fs::read(d.join("telemetry.csv")).unwrap();
    assert!(csv(&o1) == csv(&o2), "telemetry.csv with --esc off differs from the van without ESC");
    // With ESC on the same run differs and carries the ESC's columns.
    let on = dir.join("on");
    ridelab_ok(&["run", f, "--out", on.to_str().unwrap(), "--no-recording"]);
    let text = String::from_utf8(csv(&on)).unwrap();
    let header = text.lines().next().unwrap();
    assert!(header.ends_with(&ridelab::report::run::ESC_COLUMNS.join(",")), "{header}");
    assert!(!String::from_utf8(csv(&o1)).unwrap().contains("esc_mode"));
}

/// The samples after the steering reversal of a left-first sine with dwell (the second
/// half-wave, to the right), up to 1.75 s after completion of steer.
fn after_reversal(t: &Telemetry) -> impl Iterator<Item = &ridelab::verification::sim::VehicleState> {
    let (bos, cos) = t.steer_window_s.unwrap();
    let reversal = bos + 0.5 / 0.7;
    t.states.iter().filter(move |s| s.t_s > reversal && s.t_s < cos.unwrap() + 1.75)
}

#[test]
fn against_oversteer_the_esc_brakes_the_outer_front_wheel() {
    // Left first, then right: after the reversal the van yaws right too fast, so the outer front
    // wheel of the right turn, the left front, is braked (oversteer); the rear wheels hardly.
    let dir = tmp("sign");
    let file = swd_single(&dir, 200.0);
    let spec = ManoeuvreSpec::load(&file).unwrap();
    let (_, t) = run(&spec, &file, &van()).unwrap();
    let mut impulse = [0.0; 4];
    let mut oversteer = 0;
    for s in after_reversal(&t) {
        let e = s.esc.unwrap();
        for (k, i) in impulse.iter_mut().enumerate() {
            *i += e.torque_n_m[k] * t.dt_s;
        }
        if e.mode == EscMode::Oversteer {
            oversteer += 1;
        }
    }
    // Every oversteer request opposes the yaw rate the ESC saw (the state before its step).
    for w in t.states.windows(2) {
        let e = w[1].esc.unwrap();
        if e.mode == EscMode::Oversteer {
            assert!(e.yaw_moment_request_n_m * w[0].angular_velocity_body_rad_s[2] < 0.0, "t = {}", w[1].t_s);
        }
    }
    eprintln!("ESC torque impulse after the reversal (N m s): {impulse:?}, oversteer {oversteer} ms");
    assert!(oversteer > 100, "the ESC should act against oversteer");
    assert!(impulse[0] > impulse[1] && impulse[0] > 2.0 * (impulse[2] + impulse[3]), "{impulse:?}");
}

#[test]
fn bad_esc_keys_and_words_fail_in_one_line() {
    let dir = tmp("bad");
    let text = std::fs::read_to_string("vehicles/van.toml").unwrap();
    // Edited copies of the shipped van (the keys are checked before its paths are used).
    let cases = [
        ("unknown", "rom_hold_s = 0.5", "rom_hold_s = 0.5\nyaw_gain = 3.0", "unknown field `yaw_gain`"),
        ("negative", "actuator_lag_s = 0.05", "actuator_lag_s = -0.05", "full_vehicle.esc.actuator_lag_s"),
        ("nan", "yaw_rate_gain_n_m_s = 20000.0", "yaw_rate_gain_n_m_s = nan", "full_vehicle.esc.yaw_rate_gain_n_m_s"),
        (
            "range",
            "yaw_rate_limit_factor = 0.85",
            "yaw_rate_limit_factor = 1.5",
            "full_vehicle.esc.yaw_rate_limit_factor",
        ),
        (
            "range2",
            "engine_torque_reduction = 1.0",
            "engine_torque_reduction = 2.0",
            "full_vehicle.esc.engine_torque_reduction",
        ),
    ];
    for (name, from, to, needle) in cases {
        assert!(text.contains(from), "{from}");
        let p = dir.join(format!("{name}.toml"));
        std::fs::write(&p, text.replacen(from, to, 1)).unwrap();
        let out = dir.join(name);
        let o =
            ridelab(&["run", "manoeuvres/sis.toml", "--vehicle", p.to_str().unwrap(), "--out", out.to_str().unwrap()]);
        fails_with(&o, &[p.file_name().unwrap().to_str().unwrap(), needle]);
        assert!(!out.exists(), "{name}: nothing written");
    }
    // ESC on a vehicle without the brake system's control: the ESC table's error.
    let (a, b) = (text.find("[full_vehicle.brake_control]").unwrap(), text.find("ebd_slip_margin").unwrap());
    let p = dir.join("no-brakes.toml");
    std::fs::write(&p, format!("{}{}", &text[..a], &text[b..].split_once('\n').unwrap().1)).unwrap();
    let o = ridelab(&[
        "run",
        "manoeuvres/sis.toml",
        "--vehicle",
        p.to_str().unwrap(),
        "--out",
        dir.join("nb").to_str().unwrap(),
    ]);
    fails_with(&o, &["no-brakes.toml", "full_vehicle.esc", "brake_control"]);
    let mut v = van().spec;
    v.full_vehicle.as_mut().unwrap().brake_control = None;
    let e = Vehicle::from_spec(Path::new("v.toml"), v).unwrap_err().to_string();
    assert!(e.contains("v.toml") && e.contains("full_vehicle.esc") && e.contains("brake_control"), "{e}");
    // `--esc` with another word is clap's error, naming the flag; `--esc on` without a table.
    for cmd in ["run", "check"] {
        let o = ridelab(&[cmd, "manoeuvres/sis.toml", "--esc", "maybe"]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success() && err.contains("--esc") && !err.contains("panicked"), "{err}");
    }
    let o = ridelab(&["check", "manoeuvres/sis.toml", "--vehicle", "vehicles/van-commonroad.toml", "--esc", "on"]);
    fails_with(&o, &["--esc", "[full_vehicle.esc]"]);
}

/// Linear interpolation of column `c` at time `t` in rows of (t, values).
fn at(rows: &[Vec<f64>], c: usize, t: f64) -> f64 {
    let i = rows.iter().position(|r| r[0] >= t).unwrap();
    let (a, b) = (&rows[i - 1], &rows[i]);
    a[c] + (b[c] - a[c]) * (t - a[0]) / (b[0] - a[0])
}

/// FMVSS 126 S7.9 measures from a `telemetry.csv` by the standard's definitions: completion of
/// steer where the handwheel returns to zero after the dwell; the first local peak of yaw rate
/// after the steering reversal (of the reversed sign); its ratios 1.00 s and 1.75 s after COS.
fn ratios_from_csv(path: &Path, first_sign: f64) -> (f64, f64) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    let (hw, r) = (col("handwheel_rad"), col("yaw_rate_rad_s"));
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|x| x.parse().unwrap()).collect()).collect();
    // The reversal: the handwheel crosses zero from the first steer's side.
    let rev = rows.iter().position(|row| row[hw] * first_sign < -1e-9).unwrap();
    // Completion: after the second peak and the dwell, the handwheel is back at zero.
    let cos_i = rev + rows[rev..].iter().position(|row| row[hw] * first_sign > -1e-9).unwrap();
    let cos = rows[cos_i][0];
    // The first local peak of the reversed-sign yaw rate after the reversal.
    let y = |i: usize| -first_sign * rows[i][r];
    let mut i = rev;
    while i + 1 < rows.len() && (y(i + 1) >= y(i) || y(i) <= 0.0) {
        i += 1;
    }
    let peak = y(i);
    (-first_sign * at(&rows, r, cos + 1.0) / peak, -first_sign * at(&rows, r, cos + 1.75) / peak)
}

#[test]
fn with_esc_the_van_passes_fmvss_126_and_the_csv_gives_the_reported_ratios() {
    let dir = tmp("fmvss");
    for (label, load) in [("reference", None), ("kerb-driver", Some("kerb + driver"))] {
        let out = dir.join(label);
        let mut args = vec!["run", "manoeuvres/sine-with-dwell.toml", "--out", out.to_str().unwrap(), "--no-recording"];
        args.extend(["--telemetry-rate-hz", "1000"]);
        if let Some(l) = load {
            args.extend(["--load-case", l]);
        }
        let o = ridelab_ok(&args);
        eprintln!("{label}:\n{}", String::from_utf8_lossy(&o.stdout));
        let j: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
        let series = j["series"].as_array().unwrap();
        assert_eq!(series.len(), j["planned"].as_array().unwrap().len(), "{label}: every amplitude run");
        assert_eq!(j["pass"], true, "{label}: FMVSS 126 with ESC on");
        for r in series {
            let f = &r["fmvss126"];
            let sign = if r["direction"] == "left" { 1.0 } else { -1.0 };
            let (r1, r2) = ratios_from_csv(&out.join(r["dir"].as_str().unwrap()).join("telemetry.csv"), sign);
            let (g1, g2) = (f["yaw_rate_ratio_1_00_s"].as_f64().unwrap(), f["yaw_rate_ratio_1_75_s"].as_f64().unwrap());
            assert!(
                (r1 - g1).abs() < 0.01 && (r2 - g2).abs() < 0.01,
                "{label} {}: csv {r1} {r2}, reported {g1} {g2}",
                r["dir"]
            );
            assert!(g1 <= 0.35 && g2 <= 0.20);
            // The reported ESC intervention against the csv's ESC columns (1 kHz: every step).
            let (peak, active) = esc_from_csv(&out.join(r["dir"].as_str().unwrap()).join("telemetry.csv"));
            let e = &r["esc"];
            assert!((e["peak_brake_torque_n_m"].as_f64().unwrap() - peak).abs() < 1e-6, "{label}: {e} vs {peak}");
            assert!((e["active_s"].as_f64().unwrap() - active).abs() <= 0.0015, "{label}: {e} vs {active} s");
        }
    }
}

/// The ESC's peak brake torque (N m) and time active (s) from a 1 kHz `telemetry.csv`: a row is
/// active when the mode is not idle, roll-over mitigation brakes, or a wheel has ESC torque.
fn esc_from_csv(path: &Path) -> (f64, f64) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    let torques = ["fl_esc_brake_n_m", "fr_esc_brake_n_m", "rl_esc_brake_n_m", "rr_esc_brake_n_m"].map(col);
    let (mode, rom) = (col("esc_mode"), col("esc_rom"));
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|x| x.parse().unwrap()).collect()).collect();
    let dt = rows[1][0] - rows[0][0];
    let peak = rows.iter().flat_map(|r| torques.map(|c| r[c])).fold(0.0, f64::max);
    let active = rows.iter().filter(|r| r[mode] != 0.0 || r[rom] != 0.0 || torques.iter().any(|&c| r[c] > 0.0)).count();
    (peak, active as f64 * dt)
}

#[test]
fn with_esc_the_van_does_not_spin_out_in_the_fishhook_empty_or_at_gross_vehicle_mass() {
    // Issue 17: with ESC on, no fishhook run of the van as delivered exceeds 20 deg of sideslip
    // (SPIN_OUT_SIDESLIP_DEG), at kerb + driver and at full payload, 35 to 50 mph.
    let dir = tmp("fishhook");
    for load in ["kerb + driver", "full payload"] {
        let out = dir.join(load.replace(' ', "-"));
        let o = ridelab_ok(&[
            "run",
            "manoeuvres/fishhook.toml",
            "--load-case",
            load,
            "--out",
            out.to_str().unwrap(),
            "--no-recording",
        ]);
        let stdout = String::from_utf8_lossy(&o.stdout);
        assert!(!stdout.contains("SPIN-OUT"), "{load}:\n{stdout}");
        let j: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
        let runs = j["speed_search"].as_array().unwrap_or_else(|| panic!("{j}"));
        assert_eq!(runs.len(), 5, "{load}: every speed run");
        for r in runs {
            let beta = r["max_abs_sideslip_deg"].as_f64().unwrap();
            assert!(beta < ridelab::verification::metrics::SPIN_OUT_SIDESLIP_DEG, "{load} {}: {beta} deg", r["dir"]);
            assert!(r["esc"]["active_s"].as_f64().unwrap() > 0.0, "{load}: the ESC acts in the fishhook");
        }
    }
}
