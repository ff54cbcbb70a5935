//! Manoeuvre runs of the full vehicle: course geometry from ISO 3888-1 by hand, a straight ride
//! run (Parseval check of the PSDs), rollover handled as a result, bad manoeuvre files; ISO 7401
//! step-response measures against an analytic second-order response and the single-track model;
//! the FMVSS 126 amplitude series against the amplitudes of S7.9 worked by hand, right first
//! against left first on the symmetric van; the ISO 3888 entry-speed search against its speeds
//! worked by hand and single-speed runs.

use crate::common;

use crate::common::run;
use crate::common::{fails_with, ridelab};
use ridelab::foundation::vehicle::Vehicle;
use ridelab::verification::full_vehicle::FullVehicle;
use ridelab::verification::manoeuvre::driver::SteeringRobot;
use ridelab::verification::manoeuvre::{
    AmplitudeSeries, Ending, KMH_PER_MPH, Manoeuvre, ManoeuvreSpec, SearchGoal, SearchSpeed, SpeedSearch,
    SteerDirection, SteeringSpec, Telemetry,
};
use ridelab::verification::metrics::{Verdict, body_point_accel_m_s2, compute, step_response, verdicts};
use ridelab::verification::procedure::{
    SeriesResult, SeriesRun, SpeedRun, SpeedSearchResult, TIP_UP_CRITERION, run_series, run_speed_search,
};
use ridelab::verification::sim::VehicleState;
use std::path::Path;

fn van() -> Vehicle {
    Vehicle::load(Path::new("vehicles/van.toml")).unwrap()
}

/// The shipped van with its ESC off (`--esc off`): the tests of a rollover and of the series'
/// and searches' reports that need the van to roll over or to fail as it does without ESC.
fn van_esc_off() -> Vehicle {
    ridelab::pipeline::with_esc(van(), Some(false)).unwrap()
}

#[test]
fn iso3888_1_cones_follow_the_standard_for_the_van_width() {
    // ISO 3888-1 (REFERENCE section 4) for b = 1.844 m, by hand: lane widths 1.1 b + 0.25 =
    // 2.2784 m, 1.2 b + 0.25 = 2.4628 m, 1.3 b + 0.25 = 2.6472 m; sections start at 0, 45, 95 m
    // from the entry; section 3's centre line 3.5 m to the left.
    let file = Path::new("manoeuvres/iso3888-1.toml");
    let spec = ManoeuvreSpec::load(file).unwrap();
    let course = spec.course(1.844).unwrap();
    let x0 = 200.0;
    let expect = [(x0, 0.0, 2.2784), (x0 + 45.0, 3.5, 2.4628), (x0 + 95.0, 0.0, 2.6472)];
    for (i, (xs, yc, w)) in expect.iter().enumerate() {
        let c = &course.cones[6 * i];
        assert!((c.x_m - xs).abs() < 1e-9 && (c.y_m - (yc + w / 2.0)).abs() < 1e-9, "{c:?}");
        let c = &course.cones[6 * i + 1];
        assert!((c.y_m - (yc - w / 2.0)).abs() < 1e-9, "{c:?}");
    }
    let ridelab::verification::manoeuvre::driver::Path::Lateral(path) = &course.path else {
        panic!("a lane change has a lateral path")
    };
    assert!((path.y_at(x0 + 57.5) - 3.5).abs() < 1e-9);
    assert!(path.y_at(x0 + 7.0).abs() < 1e-9 && path.y_at(x0 + 102.0).abs() < 1e-9);
}

#[test]
fn straight_ride_run_keeps_the_lane_and_its_psds_integrate_to_the_variance() {
    let file = Path::new("manoeuvres/ride.toml");
    let spec = ManoeuvreSpec::load(file).unwrap();
    let v = van();
    let (course, t) = run(&spec, file, &v).unwrap();
    assert_eq!(t.ending, Ending::TimeLimit);
    let m = compute(&v, &course, &t);
    assert!(m.max_path_deviation_m < 0.05, "path deviation {}", m.max_path_deviation_m);
    assert!(m.cone_hits.is_empty() && !m.two_wheel_lift && !m.rollover);
    assert!(m.body_accel_wk_rms_m_s2.iter().all(|a| a.is_finite() && *a > 0.05));
    // Parseval (Welch, Hann, 50 %): the PSD integrates to the variance of the signal.
    let g = &v.spec.geometry;
    let a = body_point_accel_m_s2(&t, [g.cg_to_front_axle_m, 0.5 * v.front.track_m]);
    let mean = a.iter().sum::<f64>() / a.len() as f64;
    let var = a.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / a.len() as f64;
    let p = &m.body_accel_psd[0];
    let df = p.frequency[1] - p.frequency[0];
    let integral: f64 = p.density.iter().sum::<f64>() * df;
    assert!((integral / var - 1.0).abs() < 0.05, "PSD integral {integral} vs variance {var}");
}

#[test]
fn a_rollover_ends_the_run_with_a_rollover_result() {
    // A sine with dwell of 130 deg at 80 km/h (beyond the 116 deg at which the shipped series
    // rolls the van without ESC over) rolls it over: the run ends with that result, no crash.
    let dir = scratch("rollover");
    let text = std::fs::read_to_string("manoeuvres/sine-with-dwell.toml").unwrap();
    let series_line = text.lines().find(|l| l.starts_with("series = ")).unwrap();
    let text = text
        .replace(series_line, "")
        .replace("amplitude = { sis_file = \"sis.toml\", max_deg = 300.0 }", "amplitude = { deg = 130.0 }");
    let file = dir.join("rollover.toml");
    std::fs::write(&file, text).unwrap();
    let spec = ManoeuvreSpec::load(&file).unwrap();
    let v = van_esc_off();
    let (course, t) = run(&spec, &file, &v).unwrap();
    assert_eq!(t.ending, Ending::Rollover);
    let m = compute(&v, &course, &t);
    assert!(m.rollover && m.max_abs_roll_deg >= 60.0);
    let verdicts = ridelab::verification::metrics::verdicts(&spec.criteria, &m);
    assert!(verdicts.iter().any(|v| v.criterion == "no rollover" && !v.pass));
}

#[test]
fn bad_manoeuvre_files_name_the_key() {
    let dir = scratch("bad");
    let out = dir.join("out");
    let src = "manoeuvres/iso3888-1.toml";
    for (name, from, to, needles) in [
        ("unknown.toml", "max_time_s = 40.0", "max_time_s = 40.0\nmax_tme_s = 3.0", vec!["max_tme_s"]),
        ("narrow.toml", "width_m = 16.0", "width_m = 8.0", vec!["road.width_m", "3.5 m"]),
        ("speed.toml", "target_kmh = 80.0", "target_kmh = -80.0", vec!["speed.target_kmh"]),
        ("rough.toml", "to_m = 170.0", "to_m = 900.0", vec!["road.rough"]),
    ] {
        let p = common::edited_copy(&dir, src, name, from, to);
        let o = ridelab(&["run", p.to_str().unwrap(), "--out", out.to_str().unwrap()]);
        fails_with(&o, &[&[name][..], &needles].concat());
    }
    // A missing manoeuvre file.
    fails_with(&ridelab(&["run", "manoeuvres/none.toml"]), &["none.toml", "cannot read"]);
}

#[test]
fn the_default_van_passes_iso3888_1_at_80_kmh_without_a_cone_hit() {
    let file = Path::new("manoeuvres/iso3888-1.toml");
    let spec = ManoeuvreSpec::load(file).unwrap();
    let v = van();
    let (course, t) = run(&spec, file, &v).unwrap();
    let m = compute(&v, &course, &t);
    assert_eq!(t.ending, Ending::Stopped, "the run ends with the stop");
    assert!(m.cone_hits.is_empty(), "cones hit: {:?}", m.cone_hits);
    assert!(!m.two_wheel_lift && !m.rollover);
    // The entry speed is held into the course (80 km/h within 1 km/h at section 1).
    let at_entry = t.states.iter().find(|s| s.position_m[0] >= 200.0).unwrap();
    assert!((at_entry.velocity_body_m_s[0] * 3.6 - 80.0).abs() < 1.0, "{} km/h", at_entry.velocity_body_m_s[0] * 3.6);
    let verdicts = ridelab::verification::metrics::verdicts(&spec.criteria, &m);
    assert!(verdicts.iter().all(|v| v.pass), "{verdicts:?}");
}

#[test]
fn iso3888_1_headline_metrics_come_from_the_lane_change_not_the_stop() {
    // The measurement window is the test section, from the entry gate (200 m) to the end of the
    // exit lane (310 m): its peak yaw rate is the lane change's, by hand from the samples there.
    // The stop after it stays in the whole-run extremes.
    let file = Path::new("manoeuvres/iso3888-1.toml");
    let spec = ManoeuvreSpec::load(file).unwrap();
    let v = van();
    let (course, t) = run(&spec, file, &v).unwrap();
    let m = compute(&v, &course, &t);
    assert_eq!(m.window.what, "test section");
    let by_hand = t
        .states
        .iter()
        .filter(|s| (200.0..=310.0).contains(&s.position_m[0]))
        .map(|s| s.angular_velocity_body_rad_s[2].abs().to_degrees())
        .fold(0.0, f64::max);
    assert_eq!(m.peak_yaw_rate_deg_s, by_hand);
    assert!(m.whole_run.peak_yaw_rate_deg_s >= m.peak_yaw_rate_deg_s);
    let (from, to) = (m.window.from_s, m.window.to_s);
    let at = |x: f64| t.states.iter().find(|s| s.position_m[0] >= x).unwrap().t_s;
    assert!((from - at(200.0)).abs() < 2e-3 && to < at(310.0001), "window {from} to {to} s");
    // Sideslip only above 5 m/s: no +-180 deg from the van rocking at standstill.
    assert!(m.whole_run.max_abs_sideslip_deg < 30.0, "{}", m.whole_run.max_abs_sideslip_deg);
}

#[test]
fn verify_runs_both_designs_on_the_same_road_realisations_and_pairs_their_changes() {
    use ridelab::foundation::characteristic::Scales;
    use ridelab::foundation::curves::{AxleCurves, CurvesFile};
    use ridelab::foundation::statistics::ChangeVerdict;
    use ridelab::report::verify::change_rows;
    use ridelab::verification::procedure::compare::compare;
    let v = van();
    let mut curves = CurvesFile { vehicle: "vehicles/van.toml".into(), ..Default::default() };
    curves.front = Some(AxleCurves::new("quarter", &v.spec.front, Scales { spring: 0.83, damper: 0.6 }, 2.0, 1.84));
    let files = [std::path::PathBuf::from("manoeuvres/ride.toml")];
    let c = &compare(&v, &curves, &files, 3).unwrap()[0];
    // Seeds 11, 12, 13 (the file's own first); the first realisation is the recorded run.
    assert_eq!(c.seeds, vec![11, 12, 13]);
    assert_eq!(c.realisations.len(), 3);
    assert_eq!(c.realisations[0].0.body_accel_wk_rms_m_s2, c.default.metrics.body_accel_wk_rms_m_s2);
    // The roads differ between realisations, so the metrics do.
    assert_ne!(c.realisations[1].0.body_accel_wk_rms_m_s2, c.realisations[2].0.body_accel_wk_rms_m_s2);
    // Common random numbers: both designs see the same road, so the paired difference is the
    // same every time the comparison runs.
    let again = &compare(&v, &curves, &files, 3).unwrap()[0];
    for (a, b) in c.realisations.iter().zip(&again.realisations) {
        assert_eq!(
            a.1.body_accel_wk_rms_m_s2[4] - a.0.body_accel_wk_rms_m_s2[4],
            b.1.body_accel_wk_rms_m_s2[4] - b.0.body_accel_wk_rms_m_s2[4]
        );
    }
    // Softer front curves: the seat's Wk a_w falls, the paired interval wholly below minus 5 %
    // of the default (beyond the practical threshold): significant.
    let seat = change_rows(c).into_iter().find(|r| r.label.contains("RMS seat")).unwrap();
    assert_eq!(seat.verdict, Some(ChangeVerdict::Significant), "{seat:?}");
    assert!(seat.change.high() < -0.05 * seat.default_mean, "{seat:?}");
    // No cone on the ride test, the same zero for both designs: negligible.
    let cones = change_rows(c).into_iter().find(|r| r.label == "cone hits").unwrap();
    assert_eq!((cones.change.mean, cones.verdict), (0.0, Some(ChangeVerdict::Negligible)));
}

#[test]
fn check_exits_non_zero_and_writes_junit_failures() {
    let dir = std::env::temp_dir().join(format!("ridelab-check-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // The ride run rolls about 1 deg: a 0.5 deg limit fails, the lift criterion passes.
    let text = std::fs::read_to_string("manoeuvres/ride.toml").unwrap();
    let strict = dir.join("strict.toml");
    std::fs::write(&strict, text.replace("no_two_wheel_lift = true", "no_two_wheel_lift = true\nmax_roll_deg = 0.5"))
        .unwrap();
    let junit = dir.join("report.xml");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_ridelab"))
        .args(["check", strict.to_str().unwrap(), "manoeuvres/ride.toml", "--junit", junit.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("1 of 5 criteria failed"), "{err}");
    let xml = std::fs::read_to_string(&junit).unwrap();
    assert!(xml.contains("tests=\"5\" failures=\"1\""), "{xml}");
    assert_eq!(xml.matches("<failure").count(), 1);
    assert!(xml.contains("max |roll| (deg)"));
}

#[test]
fn verify_compares_default_and_optimised_curves_and_writes_the_report() {
    use ridelab::foundation::characteristic::Scales;
    use ridelab::foundation::curves::{AxleCurves, CurvesFile};
    let v = van();
    // Softer front springs and dampers (like the study's optimum): the ride run's weighted body
    // acceleration above the front wheels falls, the report holds both runs.
    let mut curves = CurvesFile { vehicle: "vehicles/van.toml".into(), ..Default::default() };
    curves.front = Some(AxleCurves::new("quarter", &v.spec.front, Scales { spring: 0.83, damper: 0.6 }, 2.0, 1.84));
    let files = [std::path::PathBuf::from("manoeuvres/ride.toml")];
    let cases = ridelab::verification::procedure::compare::compare_load_cases(
        &ridelab::verification::full_vehicle::FullVehicle::load(&v).unwrap(),
        &[(None, v.clone())],
        &curves,
        &files,
        1,
    )
    .unwrap();
    let c = &cases[0].comparisons;
    assert_eq!((cases.len(), c.len()), (1, 1));
    let (d, o) = (&c[0].default.metrics, &c[0].optimised.metrics);
    assert!(
        o.body_accel_wk_rms_m_s2[0] < d.body_accel_wk_rms_m_s2[0],
        "{:?} vs {:?}",
        o.body_accel_wk_rms_m_s2,
        d.body_accel_wk_rms_m_s2
    );
    let dir = std::env::temp_dir().join(format!("ridelab-verify-{}", std::process::id()));
    ridelab::report::verify::write_report(&dir, Path::new("vehicles/van.toml"), Path::new("optimised.toml"), &cases)
        .unwrap();
    let md = std::fs::read_to_string(dir.join("report.md")).unwrap();
    assert!(md.contains("| metric | default | optimised | change |") && md.contains("max \\|roll\\| (deg)"));
    // One realisation: the changes have no interval and no verdict, and the rows say so.
    assert!(md.contains("| one realisation: no interval |"), "{md}");
    for f in
        ["ride_roll.svg", "ride_roll_rate.svg", "ride_yaw_rate.svg", "ride_psd_body_fl.svg", "ride_psd_wheel_rr.svg"]
    {
        assert!(dir.join(f).exists(), "{f}");
    }
}

/// The single-track model's steady handwheel angle at 0.3 g and `vx` m/s (deg):
/// `i (L a_y / v^2 + K a_y)`, with the van's K (tyres at the static loads, compliance steer).
fn single_track_delta_0_3g_deg(v: &Vehicle, vx: f64) -> f64 {
    let st = common::single_track(v);
    let a_y = 0.3 * ridelab::foundation::vehicle::GRAVITY_M_S2;
    (19.0 * (v.wheelbase_m() * a_y / (vx * vx) + st.understeer_gradient_rad_s2_per_m * a_y)).to_degrees()
}

#[test]
fn sis_finds_delta_0_3g_near_the_single_track_value() {
    // Steady state of the single-track model: delta_hw = i (L / R + K a_y), R = v^2 / a_y, at
    // a_y = 0.3 g and 80 km/h: 19 x (2.4719 x 2.942 / 493.8) rad = 16.0 deg plus the understeer
    // term 19 K 0.3 g (K of `inspect`'s single-track model, 1.64 deg/g: 9.4 deg). The 13.5
    // deg/s ramp adds the yaw response's lag, so the SIS value lies above it, by less than 35 %.
    let file = Path::new("manoeuvres/sis.toml");
    let spec = ManoeuvreSpec::load(file).unwrap();
    let v = van();
    let (course, t) = run(&spec, file, &v).unwrap();
    let m = compute(&v, &course, &t);
    let d = m.handwheel_at_0_3g_deg.expect("0.3 g reached");
    let g = ridelab::foundation::vehicle::GRAVITY_M_S2;
    let vx: f64 = 80.0 / 3.6;
    let steady = single_track_delta_0_3g_deg(&v, vx);
    assert!(d > steady && d < 1.35 * steady, "delta_0.3g {d:.2} deg vs single track {steady:.2} deg");
    let _ = g;
}

#[test]
fn fishhook_at_50_mph_completes_and_reports_roll_and_wheel_lift() {
    // The shipped series' last speed as one run.
    let file = Path::new("manoeuvres/fishhook.toml");
    let mut spec = ManoeuvreSpec::load(file).unwrap();
    spec.speed.search = None;
    spec.speed.target_kmh = Some(50.0 * KMH_PER_MPH);
    let v = van();
    let (course, t) = run(&spec, file, &v).unwrap();
    assert!(t.ending == Ending::Rollover || t.ending == Ending::TimeLimit, "{}", t.ending);
    let m = compute(&v, &course, &t);
    // 6.5 x delta_0.3g of the SIS run.
    let amp = m.steering_amplitude_deg.unwrap();
    let steady = single_track_delta_0_3g_deg(&v, 80.0 / 3.6);
    assert!(amp > 6.5 * steady && amp < 6.5 * steady * 1.35, "amplitude {amp}");
    assert!(m.max_abs_roll_deg > 3.0 && m.max_two_wheel_lift_m >= 0.0);
    let verdicts = ridelab::verification::metrics::verdicts(&spec.criteria, &m);
    assert!(verdicts.iter().any(|v| v.criterion.starts_with("two-wheel lift")));
}

/// A scratch directory for this test binary.
fn scratch(name: &str) -> std::path::PathBuf {
    common::scratch("man", name)
}

#[test]
fn sine_with_dwell_computes_the_fmvss126_criteria() {
    // A single-amplitude file (the shipped one without its series, at 3.5 x delta_0.3g).
    let dir = scratch("swd-single");
    let sis = std::fs::canonicalize("manoeuvres/sis.toml").unwrap();
    let text = std::fs::read_to_string("manoeuvres/sine-with-dwell.toml").unwrap();
    let series_line = text.lines().find(|l| l.starts_with("series = ")).unwrap();
    let text = text.replace(series_line, "").replace(
        "amplitude = { sis_file = \"sis.toml\", max_deg = 300.0 }",
        &format!("amplitude = {{ sis_multiple = 3.5, sis_file = {:?}, max_deg = 300.0 }}", sis.display().to_string()),
    );
    let file = dir.join("single.toml");
    std::fs::write(&file, text).unwrap();
    let spec = ManoeuvreSpec::load(&file).unwrap();
    assert!(spec.series().is_none());
    let v = van();
    let (course, t) = run(&spec, &file, &v).unwrap();
    let m = compute(&v, &course, &t);
    let f = m.fmvss126.expect("criteria computed");
    assert!(f.peak_yaw_rate_deg_s > 5.0);
    assert!(f.yaw_rate_ratio_1_00_s.is_finite() && f.yaw_rate_ratio_1_75_s.is_finite());
    assert!(f.lateral_displacement_1_07_s_m > 0.5);
    assert!(!f.responsiveness_applies, "3.5 x delta_0.3g is below the 5 x of the responsiveness limit");
    assert!(m.step_response.is_none(), "no step-response measures for a sine with dwell");
    let verdicts = ridelab::verification::metrics::verdicts(&spec.criteria, &m);
    assert!(verdicts.iter().filter(|v| v.criterion.starts_with("FMVSS 126")).count() == 2);
}

#[test]
fn step_steer_settles_to_a_steady_yaw_rate() {
    // ISO 7401: after the step the yaw rate settles (the last second varies by under 2 %).
    let file = Path::new("manoeuvres/step-steer.toml");
    let spec = ManoeuvreSpec::load(file).unwrap();
    let v = van();
    let (_, t) = run(&spec, file, &v).unwrap();
    let last: Vec<f64> = t.states[t.states.len() - 1000..].iter().map(|s| s.angular_velocity_body_rad_s[2]).collect();
    let (lo, hi) = last.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
    assert!(hi > 0.05 && (hi - lo) / hi < 0.02, "yaw rate {lo}..{hi}");
}

#[test]
fn iso3888_2_cones_follow_the_standard_for_the_van_width() {
    // ISO 3888-2 for b = 1.844 m, by hand: entry lane 1.1 b + 0.25 = 2.2784 m wide, avoidance lane
    // b + 1 = 2.844 m wide with its right edge 1 m left of the entry lane's left edge (y = 2.1392),
    // exit lane 3 m wide with its right edge on the entry lane's right edge (y = -1.1392);
    // sections at 0, 25.5 and 49 m from the entry, 61 m in all.
    let file = Path::new("manoeuvres/iso3888-2.toml");
    let spec = ManoeuvreSpec::load(file).unwrap();
    let course = spec.course(1.844).unwrap();
    let x0 = 80.0;
    let c = &course.cones;
    assert!((c[0].x_m - x0).abs() < 1e-9 && (c[0].y_m - 1.1392).abs() < 1e-9 && (c[1].y_m + 1.1392).abs() < 1e-9);
    assert!(
        (c[6].x_m - (x0 + 25.5)).abs() < 1e-9
            && (c[7].y_m - 2.1392).abs() < 1e-9
            && (c[6].y_m - (2.1392 + 2.844)).abs() < 1e-9
    );
    assert!(
        (c[17].x_m - (x0 + 61.0)).abs() < 1e-9
            && (c[13].y_m + 1.1392).abs() < 1e-9
            && (c[12].y_m - 1.8608).abs() < 1e-9
    );
}

/// Unit step response of a second-order system, `1 - e^(-zeta w t) (cos w_d t + zeta / sqrt(1 -
/// zeta^2) sin w_d t)`, `w_d = w sqrt(1 - zeta^2)` (zero before t = 0).
fn second_order(zeta: f64, w_rad_s: f64, t_s: f64) -> f64 {
    if t_s <= 0.0 {
        return 0.0;
    }
    let root = (1.0 - zeta * zeta).sqrt();
    let wd = w_rad_s * root;
    1.0 - (-zeta * w_rad_s * t_s).exp() * ((wd * t_s).cos() + zeta / root * (wd * t_s).sin())
}

#[test]
fn step_response_measures_match_an_analytic_second_order_response() {
    // Handwheel ramp 1.000 -> 1.050 s to 30 deg: t0 (50 %) = 1.025 s. From t0 the yaw rate follows
    // a second-order step (zeta 0.4, 1 Hz natural frequency) to 0.2 rad/s and a_y a first-order
    // lag (T = 0.15 s) to 4 m/s^2; 6 s at 1 kHz, so the last second is steady to 5e-5.
    let (zeta, w) = (0.4, 2.0 * std::f64::consts::PI);
    let (h, r_ss, ay_ss, lag) = (30f64.to_radians(), 0.2, 4.0, 0.15);
    let t0 = 1.025;
    let states = (1..=6000)
        .map(|i| {
            let t = i as f64 * 1e-3;
            let y = second_order(zeta, w, t - t0);
            let first = if t > t0 { 1.0 - (-(t - t0) / lag).exp() } else { 0.0 };
            VehicleState {
                t_s: t,
                handwheel_rad: h * ((t - 1.0) / 0.05).clamp(0.0, 1.0),
                angular_velocity_body_rad_s: [0.0, 0.0, r_ss * y],
                acceleration_body_m_s2: [0.0, ay_ss * first, 0.0],
                velocity_body_m_s: [22.0, 0.0, 0.0],
                sideslip_rad: -0.01 * y,
                roll_pitch_yaw_rad: [0.04 * y, 0.0, 0.0],
                ..Default::default()
            }
        })
        .collect();
    let robot = SteeringRobot::Step { start_s: 1.0, angle_rad: h, rate_rad_s: h / 0.05 };
    let mut t = Telemetry { states, robot: Some(robot), ..Telemetry::new(1e-3) };
    let s = step_response(&t).expect("a step");
    // Analytic references: peak at pi / w_d with overshoot exp(-pi zeta / sqrt(1 - zeta^2)) =
    // exp(-1.3711) = 0.2538; the first-order lag reaches 90 % at T ln 10 = 0.3454 s; the
    // second order's 90 % time by bisection of its closed form.
    let root = (1.0 - zeta * zeta).sqrt();
    let t_peak = std::f64::consts::PI / (w * root);
    let overshoot = (-std::f64::consts::PI * zeta / root).exp();
    let (mut lo, mut hi) = (0.0, t_peak);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if second_order(zeta, w, mid) < 0.9 { lo = mid } else { hi = mid }
    }
    let t90 = 0.5 * (lo + hi);
    assert!((overshoot - 0.2538).abs() < 1e-4 && (t_peak - 0.5455).abs() < 1e-4);
    let close = |a: Option<f64>, b: f64, tol: f64| a.is_some_and(|a| (a - b).abs() < tol);
    assert!((s.t0_s - t0).abs() < 1e-6, "t0 {}", s.t0_s);
    assert!(close(s.yaw_rate_response_time_s, t90, 1e-3), "{:?} vs {t90}", s.yaw_rate_response_time_s);
    assert!(close(s.lateral_accel_response_time_s, lag * 10f64.ln(), 1e-3), "{:?}", s.lateral_accel_response_time_s);
    assert!(close(s.yaw_rate_peak_response_time_s, t_peak, 1e-3), "{:?} vs {t_peak}", s.yaw_rate_peak_response_time_s);
    assert!((s.yaw_rate_overshoot - overshoot).abs() < 5e-4, "{} vs {overshoot}", s.yaw_rate_overshoot);
    assert!(close(s.yaw_rate_peak_deg_s, (r_ss * (1.0 + overshoot)).to_degrees(), 0.01));
    // Steady values and gains.
    assert!((s.yaw_rate_steady_deg_s - r_ss.to_degrees()).abs() < 1e-3);
    assert!((s.lateral_accel_steady_m_s2 - ay_ss).abs() < 1e-6);
    assert!((s.sideslip_steady_deg + 0.01f64.to_degrees()).abs() < 1e-4);
    assert!((s.roll_steady_deg - 0.04f64.to_degrees()).abs() < 1e-4);
    assert!((s.speed_steady_m_s - 22.0).abs() < 1e-12 && (s.handwheel_steady_deg - 30.0).abs() < 1e-9);
    assert!((s.yaw_rate_gain_per_s - r_ss / h).abs() < 1e-4 * r_ss / h);
    assert!((s.lateral_accel_gain_m_s2_per_deg - ay_ss / 30.0).abs() < 1e-9);
    // A critically damped response has no peak: no peak time, no overshoot.
    for st in &mut t.states {
        let tau = st.t_s - t0;
        st.angular_velocity_body_rad_s[2] =
            if tau > 0.0 { r_ss * (1.0 - (1.0 + w * tau) * (-w * tau).exp()) } else { 0.0 };
    }
    let s = step_response(&t).unwrap();
    assert!(s.yaw_rate_peak_response_time_s.is_none() && s.yaw_rate_overshoot == 0.0);
    // Only a step steer has these measures.
    t.robot = Some(SteeringRobot::Ramp { start_s: 1.0, rate_rad_s: 0.2 });
    assert!(step_response(&t).is_none());
}

#[test]
fn step_steer_response_times_are_plausible_and_the_gain_is_near_the_single_track_model() {
    let file = Path::new("manoeuvres/step-steer.toml");
    let spec = ManoeuvreSpec::load(file).unwrap();
    let v = van();
    let (course, t) = run(&spec, file, &v).unwrap();
    let m = compute(&v, &course, &t);
    let s = m.step_response.expect("step-response measures");
    eprintln!("{s:?}");
    for (name, x) in [
        ("yaw rate response time", s.yaw_rate_response_time_s),
        ("a_y response time", s.lateral_accel_response_time_s),
        ("yaw rate peak response time", s.yaw_rate_peak_response_time_s),
    ] {
        assert!(x.is_some_and(|x| x > 0.1 && x < 1.0), "{name}: {x:?}");
    }
    assert!(s.yaw_rate_overshoot >= 0.0 && s.yaw_rate_overshoot < 0.3, "overshoot {}", s.yaw_rate_overshoot);
    // Steady-state yaw-rate gain per handwheel angle against the single-track model,
    // v / (L + K v^2) / i at the steady speed (Gillespie eq 6-21). The CommonRoad tyre's
    // cornering stiffness is proportional to load, so the single track has K = 0; the rapier van
    // understeers (camber with roll; about 0.4 deg/g at this 0.44 g), which at 80 km/h lowers
    // the gain by 12.6 % (measured). Checked: below the neutral-steer gain, by less than 15 %.
    let st = common::single_track(&v);
    let expected = st.yaw_rate_gain_per_s(s.speed_steady_m_s) / v.full().unwrap().steering_ratio;
    let ratio = s.yaw_rate_gain_per_s / expected;
    eprintln!(
        "yaw-rate gain {:.4} 1/s, single track {expected:.4} 1/s ({:+.1} %)",
        s.yaw_rate_gain_per_s,
        100.0 * (ratio - 1.0)
    );
    assert!(ratio > 0.85 && ratio < 1.0, "gain {:.4} vs single track {expected:.4}", s.yaw_rate_gain_per_s);
    // Steady a_y = v r (the turn is steady).
    let vr = s.speed_steady_m_s * s.yaw_rate_steady_deg_s.to_radians();
    assert!((s.lateral_accel_steady_m_s2 / vr - 1.0).abs() < 0.01, "a_y {} vs v r {vr}", s.lateral_accel_steady_m_s2);
    // The file's ISO 7401 criteria are judged.
    let v = verdicts(&spec.criteria, &m);
    for c in ["yaw rate response time (s)", "a_y response time (s)", "yaw rate overshoot"] {
        assert!(v.iter().any(|x| x.criterion == c && x.pass), "{c}: {v:?}");
    }
}

#[test]
fn fmvss126_series_amplitudes_follow_s7_9() {
    // S7.9.3-S7.9.4: from 1.5 A in steps of 0.5 A to the larger of 6.5 A and 270 deg, the last
    // run at that amplitude; 300 deg at most.
    let s = AmplitudeSeries {
        from_sis_multiple: 1.5,
        step_sis_multiple: 0.5,
        to_sis_multiple: 6.5,
        min_last_deg: 270.0,
        directions: vec![SteerDirection::Left],
    };
    let deg = |d: f64| -> Vec<f64> { s.amplitudes(d, Some(300.0)).iter().map(|a| a.amplitude_deg).collect() };
    let same = |a: &[f64], b: &[f64]| a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-9);
    // A = 20 deg: 6.5 A = 130 < 270, steps of 10 deg from 30 reach 270 exactly (13.5 A): 25 runs.
    let by_hand: Vec<f64> = (3..=27).map(|k| 10.0 * k as f64).collect();
    assert!(same(&deg(20.0), &by_hand), "{:?}", deg(20.0));
    // A = 20.5 deg: 13 A = 266.5 deg, then the final 270 deg (not a whole step): 25 runs.
    let mut by_hand: Vec<f64> = (0..24).map(|i| (1.5 + 0.5 * i as f64) * 20.5).collect();
    by_hand.push(270.0);
    assert!(same(&deg(20.5), &by_hand), "{:?}", deg(20.5));
    // A = 48 deg: 6.5 A = 312 deg > 300: 72, 96, ..., 288 (6 A), then 300 deg.
    let mut by_hand: Vec<f64> = (3..=12).map(|k| 24.0 * k as f64).collect();
    by_hand.push(300.0);
    assert!(same(&deg(48.0), &by_hand), "{:?}", deg(48.0));
    let a = s.amplitudes(48.0, Some(300.0));
    assert!((a[10].sis_multiple - 6.25).abs() < 1e-12 && a[10].index == 11);
    // A = 50 deg: 6 A = 300 deg is the cap and the last run, not repeated.
    assert!(same(&deg(50.0), &(3..=12).map(|k| 25.0 * k as f64).collect::<Vec<_>>()), "{:?}", deg(50.0));
    assert_eq!(a[0].label(), "left 1.5 x (72.0 deg)");
    assert_eq!(a[10].label(), "left 6.25 x (300.0 deg)");
    // S7.9: the series once left first, then once right first (the mirrored input), each numbered
    // from 1.
    let both = AmplitudeSeries { directions: vec![SteerDirection::Left, SteerDirection::Right], ..s };
    let b = both.amplitudes(48.0, Some(300.0));
    assert_eq!(b.len(), 2 * a.len());
    for (i, x) in b.iter().enumerate() {
        let (dir, one) =
            if i < a.len() { (SteerDirection::Left, &a[i]) } else { (SteerDirection::Right, &a[i - a.len()]) };
        assert_eq!(
            (x.direction, x.index, x.sis_multiple, x.amplitude_deg),
            (dir, one.index, one.sis_multiple, one.amplitude_deg)
        );
        assert_eq!(x.signed_deg(), dir.sign() * one.amplitude_deg);
    }
    assert_eq!(
        (b[11].label(), b[11].dir_name()),
        ("right 1.5 x (72.0 deg)".to_string(), "right_01_72.0deg".to_string())
    );
}

/// Runs `spec`'s series from the shipped file's directory, judging each run.
fn series_result(spec: &ManoeuvreSpec, v: &Vehicle) -> (SeriesResult, Vec<f64>) {
    let file = Path::new("manoeuvres/sine-with-dwell.toml");
    let mut runs = Vec::new();
    let mut order = Vec::new();
    let m = Manoeuvre::new(file, spec.clone()).unwrap();
    let outcome = run_series(&m, &FullVehicle::load(v).unwrap(), |a, r| {
        let (course, t) = (r.course, r.telemetry);
        assert_eq!(t.amplitude_multiple, Some(a.sis_multiple));
        assert!((t.amplitude_rad.unwrap().to_degrees() - a.signed_deg()).abs() < 1e-9);
        let m = compute(v, &course, &t);
        order.push(a.amplitude_deg);
        runs.push(SeriesRun::new(a, &m, verdicts(&spec.criteria, &m)));
        Ok(())
    })
    .unwrap();
    assert_eq!(outcome.runs, runs.len());
    (SeriesResult::new(&outcome, runs), order)
}

#[test]
fn the_sine_with_dwell_series_runs_the_standards_amplitudes_in_order_and_judges_each() {
    let file = Path::new("manoeuvres/sine-with-dwell.toml");
    let spec = ManoeuvreSpec::load(file).unwrap();
    let v = van();
    let (result, order) = series_result(&spec, &v);
    let d = result.delta_0_3g_deg;
    // By hand: for 28.42 < A < 30.0 deg, 9 A < 270 deg < 9.5 A and 6.5 A < 270 deg, so the
    // series is 1.5 A, 2 A, ..., 9 A, then 270 deg: 17 amplitudes, left first and then right
    // first (S7.9).
    assert!(d > 28.42 && d < 30.0, "delta_0.3g {d}");
    let mut by_hand: Vec<f64> = (0..16).map(|i| (1.5 + 0.5 * i as f64) * d).collect();
    by_hand.push(270.0);
    assert_eq!(result.planned.len(), 34);
    let close = |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-9);
    for (dir, half) in [(SteerDirection::Left, &result.planned[..17]), (SteerDirection::Right, &result.planned[17..])] {
        assert!(half.iter().all(|a| a.direction == dir));
        let planned: Vec<f64> = half.iter().map(|a| a.amplitude_deg).collect();
        assert!(close(&planned, &by_hand), "{dir:?}: {planned:?}");
        // Each direction runs in order, from its first amplitude, and stops only at a rollover.
        let runs: Vec<&SeriesRun> = result.runs.iter().filter(|r| r.amplitude.direction == dir).collect();
        let amplitudes: Vec<f64> = runs.iter().map(|r| r.amplitude.amplitude_deg).collect();
        assert!(!runs.is_empty() && close(&amplitudes, &by_hand), "{dir:?}: {amplitudes:?}");
        let last = runs.last().unwrap();
        assert_eq!(runs.len() < 17, last.rollover, "{dir:?}: the series stops early exactly at a rollover");
        assert!(runs[..runs.len() - 1].iter().all(|r| !r.rollover));
        if last.rollover {
            let why = result.stopped_early.as_deref().unwrap();
            assert!(why.contains(&format!("rollover at {}", last.amplitude.label())), "{why}");
        }
    }
    // Left first, then right first.
    let n_left = result.runs.iter().filter(|r| r.amplitude.direction == SteerDirection::Left).count();
    assert!(result.runs[..n_left].iter().all(|r| r.amplitude.direction == SteerDirection::Left));
    assert_eq!(order.len(), result.runs.len());
    assert_eq!(result.not_run().len(), 34 - result.runs.len());
    for r in &result.runs {
        let f = r.fmvss126;
        eprintln!(
            "{}: {} ratio 1.00 s {:?}, 1.75 s {:?}, lateral {:?} m, lift {:.4} m, pass {}",
            r.amplitude.label(),
            r.ending,
            f.map(|f| f.yaw_rate_ratio_1_00_s),
            f.map(|f| f.yaw_rate_ratio_1_75_s),
            f.map(|f| f.lateral_displacement_1_07_s_m),
            r.max_two_wheel_lift_m,
            r.pass
        );
        assert!(r.verdicts.iter().any(|v| v.criterion == "no rollover"));
        if r.rollover {
            assert!(!r.pass && r.verdicts.iter().any(|v| v.criterion == "no rollover" && !v.pass));
        } else {
            // Every completed run has its FMVSS 126 measures; responsiveness from 5 A; the lateral
            // displacement is in the direction of the first steer, so positive either way.
            let f = r.fmvss126.expect("measures");
            assert_eq!(f.responsiveness_applies, r.amplitude.sis_multiple >= 5.0);
            assert!(f.lateral_displacement_1_07_s_m > 0.5, "{}", r.amplitude.label());
            let n = r.verdicts.iter().filter(|v| v.criterion.starts_with("FMVSS 126")).count();
            assert_eq!(n, if f.responsiveness_applies { 3 } else { 2 });
        }
    }
    // The verdict is the conjunction over the series, in both directions.
    assert_eq!(result.pass, result.runs.iter().all(|r| r.pass));
    assert_eq!(result.pass, result.pass_by_direction().iter().all(|(_, p)| *p));
    assert_eq!(result.verdicts().len(), result.runs.iter().map(|r| r.verdicts.len()).sum::<usize>());
    // A shortened series below the first rollover: every run passes, so does the series.
    let mut short = spec.clone();
    if let Some(SteeringSpec::SineWithDwell { series: Some(s), .. }) = &mut short.steering {
        s.step_sis_multiple = 0.75;
        s.to_sis_multiple = 3.0;
        s.min_last_deg = 0.0;
        s.directions = vec![SteerDirection::Left];
    }
    let (short, order) = series_result(&short, &v);
    assert!(order.len() == 3 && (order[1] - 2.25 * d).abs() < 1e-9 && (order[2] - 3.0 * d).abs() < 1e-9, "{order:?}");
    assert!(short.pass && short.stopped_early.is_none() && short.runs.iter().all(|r| r.pass));
}

#[test]
fn right_first_sine_with_dwell_mirrors_left_first_on_the_symmetric_van() {
    // The van is left/right symmetric (right-hand tyres are the mirrored left-hand tyre), so the
    // mirrored input (negated handwheel) must give the same FMVSS 126 measures: peak yaw rate and
    // lateral displacement within 1e-3 relative, the yaw-rate ratios (already shares of the peak)
    // within 1e-3, the lateral displacement positive both ways (it is taken in the direction of
    // the first steer), and the same roll and wheel lift.
    let file = Path::new("manoeuvres/sine-with-dwell.toml");
    let mut spec = ManoeuvreSpec::load(file).unwrap();
    if let Some(SteeringSpec::SineWithDwell { series: Some(s), .. }) = &mut spec.steering {
        s.step_sis_multiple = 1.0;
        s.to_sis_multiple = 3.5;
        s.min_last_deg = 0.0;
    }
    let v = van();
    let (result, _) = series_result(&spec, &v);
    assert_eq!(result.runs.len(), 6, "1.5, 2.5, 3.5 x each way");
    let (left, right) = result.runs.split_at(3);
    let rel = |a: f64, b: f64| (a - b).abs() / a.abs().max(b.abs());
    for (l, r) in left.iter().zip(right) {
        assert_eq!((l.amplitude.direction, r.amplitude.direction), (SteerDirection::Left, SteerDirection::Right));
        assert_eq!(l.amplitude.amplitude_deg, r.amplitude.amplitude_deg);
        let (fl, fr) = (l.fmvss126.unwrap(), r.fmvss126.unwrap());
        eprintln!("{}: {fl:?}\n{}: {fr:?}", l.amplitude.label(), r.amplitude.label());
        assert!(fl.lateral_displacement_1_07_s_m > 1.0 && fr.lateral_displacement_1_07_s_m > 1.0);
        assert!(rel(fl.lateral_displacement_1_07_s_m, fr.lateral_displacement_1_07_s_m) < 1e-3);
        assert!(rel(fl.peak_yaw_rate_deg_s, fr.peak_yaw_rate_deg_s) < 1e-3);
        assert!((fl.yaw_rate_ratio_1_00_s - fr.yaw_rate_ratio_1_00_s).abs() < 1e-3);
        assert!((fl.yaw_rate_ratio_1_75_s - fr.yaw_rate_ratio_1_75_s).abs() < 1e-3);
        assert!(rel(l.max_abs_roll_deg, r.max_abs_roll_deg) < 1e-3);
        assert!((l.max_two_wheel_lift_m - r.max_two_wheel_lift_m).abs() < 1e-4);
        assert_eq!(l.pass, r.pass);
    }
    let by_direction = result.pass_by_direction();
    assert_eq!(by_direction.len(), 2);
    assert_eq!(by_direction[0].1, by_direction[1].1, "the symmetric van: one verdict either way");
}

#[test]
fn fmvss126_measures_are_taken_in_the_direction_of_the_first_steer() {
    // A left-first run and its exact mirror image (y, yaw, yaw rate, handwheel and the input's
    // amplitude negated) give identical measures; a run that claims a right-first input but
    // moved left has a negative lateral displacement, which fails the responsiveness limit.
    let dir = scratch("swd-mirror");
    let text = std::fs::read_to_string("manoeuvres/sine-with-dwell.toml").unwrap();
    let series_line = text.lines().find(|l| l.starts_with("series = ")).unwrap();
    let text = text
        .replace(series_line, "")
        .replace("amplitude = { sis_file = \"sis.toml\", max_deg = 300.0 }", "amplitude = { deg = 90.0 }");
    let file = dir.join("left.toml");
    std::fs::write(&file, text).unwrap();
    let spec = ManoeuvreSpec::load(&file).unwrap();
    let v = van_esc_off();
    let (course, t) = run(&spec, &file, &v).unwrap();
    let left = compute(&v, &course, &t).fmvss126.unwrap();
    let mut mirror = t.clone();
    for s in &mut mirror.states {
        s.position_m[1] = -s.position_m[1];
        s.roll_pitch_yaw_rad[0] = -s.roll_pitch_yaw_rad[0];
        s.roll_pitch_yaw_rad[2] = -s.roll_pitch_yaw_rad[2];
        s.angular_velocity_body_rad_s[0] = -s.angular_velocity_body_rad_s[0];
        s.angular_velocity_body_rad_s[2] = -s.angular_velocity_body_rad_s[2];
        s.handwheel_rad = -s.handwheel_rad;
    }
    mirror.amplitude_rad = t.amplitude_rad.map(|a| -a);
    let right = compute(&v, &course, &mirror).fmvss126.unwrap();
    assert!(left.lateral_displacement_1_07_s_m > 2.0, "{left:?}");
    assert_eq!(right.lateral_displacement_1_07_s_m, left.lateral_displacement_1_07_s_m);
    assert_eq!(right.peak_yaw_rate_deg_s, left.peak_yaw_rate_deg_s);
    assert_eq!(right.yaw_rate_ratio_1_00_s, left.yaw_rate_ratio_1_00_s);
    assert_eq!(right.yaw_rate_ratio_1_75_s, left.yaw_rate_ratio_1_75_s);
    // Claimed right first, moved left: displacement against the first steer.
    let mut wrong = t.clone();
    wrong.amplitude_rad = t.amplitude_rad.map(|a| -a);
    wrong.amplitude_multiple = Some(5.0);
    let m = compute(&v, &course, &wrong);
    let f = m.fmvss126.unwrap();
    assert_eq!(f.lateral_displacement_1_07_s_m, -left.lateral_displacement_1_07_s_m);
    let vs = verdicts(&spec.criteria, &m);
    assert!(vs.iter().any(|x| x.criterion == "FMVSS 126 lateral disp. (m)" && !x.pass), "{vs:?}");
}

#[test]
fn run_and_check_report_the_series_per_amplitude() {
    let dir = scratch("series-cli");
    let out = dir.join("out");
    // ESC off: the van rolls over at 3.5 x, so the series' early stop is reported too.
    let o = ridelab(&[
        "run",
        "manoeuvres/sine-with-dwell.toml",
        "--out",
        out.to_str().unwrap(),
        "--no-recording",
        "--esc",
        "off",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        stdout.contains("series of 17 amplitudes left first and right first (34 runs planned)")
            && stdout.contains("left 1.5 x (")
            && stdout.contains("right 1.5 x ("),
        "{stdout}"
    );
    let j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let series = j["series"].as_array().unwrap();
    assert!(!series.is_empty() && j["planned"].as_array().unwrap().len() == 34);
    let d = j["delta_0_3g_deg"].as_f64().unwrap();
    let mut seen = Vec::new();
    for r in series {
        let (direction, index) = (r["direction"].as_str().unwrap(), r["index"].as_u64().unwrap());
        assert!(seen.last().is_none_or(|(last, i): &(&str, u64)| (*last == direction && index == i + 1) || index == 1));
        seen.push((direction, index));
        let k = r["sis_multiple"].as_f64().unwrap();
        assert!(
            (k - (1.5 + 0.5 * (index - 1) as f64)).abs() < 1e-9
                && (r["amplitude_deg"].as_f64().unwrap() - k * d).abs() < 1e-9
        );
        assert!(r["rollover"].is_boolean() && r["pass"].is_boolean());
        let sub = out.join(r["dir"].as_str().unwrap());
        assert!(r["dir"].as_str().unwrap().starts_with(&format!("{direction}_{index:02}_")));
        assert!(sub.join("telemetry.csv").exists() && sub.join("summary.json").exists(), "{}", sub.display());
    }
    assert_eq!(seen.first().map(|s| s.0), Some("left"));
    assert!(seen.iter().any(|s| s.0 == "right"), "both directions run");
    let all_pass = series.iter().all(|r| r["pass"] == true);
    assert_eq!(j["pass"], all_pass);
    assert_eq!(j["stopped_early"].is_string(), series.len() < 34);
    // check: one row per amplitude criterion, a JUnit testcase per amplitude and direction
    // (skipped when its direction's series stopped before it).
    let junit = dir.join("report.xml");
    let o = ridelab(&["check", "manoeuvres/sine-with-dwell.toml", "--junit", junit.to_str().unwrap(), "--esc", "off"]);
    assert_eq!(o.status.success(), all_pass);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("left 1.5 x (") && stdout.contains(": FMVSS 126 yaw ratio 1.00 s"), "{stdout}");
    assert!(stdout.contains("right 1.5 x ("), "{stdout}");
    let xml = std::fs::read_to_string(&junit).unwrap();
    assert_eq!(xml.matches("<testcase").count(), 34, "{xml}");
    assert_eq!(xml.matches("<skipped").count(), 34 - series.len());
    assert_eq!(xml.matches("<failure").count(), series.iter().filter(|r| r["pass"] == false).count());
    assert!(xml.contains("name=\"amplitude right 4.5 x") == xml.contains("rollover at right"), "{xml}");
}

#[test]
fn bad_series_and_step_criteria_name_the_file_and_key() {
    let dir = scratch("bad-series");
    common::bad_files_fail(
        &dir,
        &["run", "check"],
        &[
            (
                "step0.toml",
                "manoeuvres/sine-with-dwell.toml",
                "step_sis_multiple = 0.5",
                "step_sis_multiple = 0.0",
                "steering.series.step_sis_multiple",
            ),
            (
                "stepneg.toml",
                "manoeuvres/sine-with-dwell.toml",
                "step_sis_multiple = 0.5",
                "step_sis_multiple = -0.5",
                "steering.series.step_sis_multiple",
            ),
            (
                "backwards.toml",
                "manoeuvres/sine-with-dwell.toml",
                "to_sis_multiple = 6.5",
                "to_sis_multiple = 1.0",
                "steering.series.to_sis_multiple",
            ),
            (
                "both.toml",
                "manoeuvres/sine-with-dwell.toml",
                "{ sis_file",
                "{ sis_multiple = 2.0, sis_file",
                "steering.amplitude",
            ),
            ("unknown.toml", "manoeuvres/sine-with-dwell.toml", "min_last_deg", "min_lst_deg", "min_lst_deg"),
            (
                "nodir.toml",
                "manoeuvres/sine-with-dwell.toml",
                "directions = [\"left\", \"right\"]",
                "directions = []",
                "steering.series.directions",
            ),
            (
                "twice.toml",
                "manoeuvres/sine-with-dwell.toml",
                "directions = [\"left\", \"right\"]",
                "directions = [\"left\", \"left\"]",
                "steering.series.directions",
            ),
            (
                "updir.toml",
                "manoeuvres/sine-with-dwell.toml",
                "directions = [\"left\", \"right\"]",
                "directions = [\"up\"]",
                "steering: unknown variant `up`",
            ),
            (
                "negative.toml",
                "manoeuvres/step-steer.toml",
                "max_yaw_rate_overshoot = 0.25",
                "max_yaw_rate_overshoot = -1.0",
                "criteria.max_yaw_rate_overshoot",
            ),
            (
                "notstep.toml",
                "manoeuvres/ride.toml",
                "no_two_wheel_lift = true",
                "no_two_wheel_lift = true\nmax_yaw_rate_response_time_s = 0.3",
                "criteria.max_yaw_rate_response_time_s",
            ),
        ],
    );
}

#[test]
fn constant_radius_gradients_agree_with_inspect_within_10_percent() {
    // ISO 4138 names two equivalent ways to the steady-state gradients: the constant-radius run
    // (driver on a 40 m circle, speed rising slowly) and `ridelab inspect`'s constant
    // steering-wheel angle turns at stepped speeds. On the same vehicle they must agree.
    let v = van();
    let file = Path::new("manoeuvres/constant-radius.toml");
    let spec = ManoeuvreSpec::load(file).unwrap();
    let (course, t) = run(&spec, file, &v).unwrap();
    let m = compute(&v, &course, &t);
    let cr = m.constant_radius.as_ref().expect("a constant-radius run reports its gradients");
    assert!(cr.turns.len() >= 40, "{} quasi-steady windows", cr.turns.len());
    let inspection = ridelab::verification::inspect::inspect(&v).unwrap();
    let cs = &inspection.steady_state;
    for (name, a, b) in [
        ("understeer gradient", cr.understeer_gradient_deg_per_g, cs.understeer_gradient_deg_per_g),
        ("roll gradient", cr.roll_gradient_deg_per_g, cs.roll_gradient_deg_per_g),
    ] {
        eprintln!("{name}: constant radius {a:.3} deg/g, constant steer (inspect) {b:.3} deg/g");
        assert!((a / b - 1.0).abs() < 0.10, "{name}: constant radius {a:.3} vs inspect {b:.3} deg/g");
    }
    // The van understeers as a light commercial van does (at least 1.5 deg/g: compliance steer
    // 1.53 deg/g, the load-degressive tyre and load transfer the rest) and rolls about 5 deg/g;
    // the shipped criteria pass.
    assert!(cr.understeer_gradient_deg_per_g > 1.5 && cr.understeer_gradient_deg_per_g < 3.0);
    assert!(cr.roll_gradient_deg_per_g > 4.0 && cr.roll_gradient_deg_per_g < 6.5);
    assert!(verdicts(&spec.criteria, &m).iter().all(|v| v.pass));
    // The driver holds the circle once turned in: the radius driven stays within 2.5 % of 40 m.
    for w in &cr.turns {
        let r = w.speed_m_s / w.yaw_rate_rad_s;
        assert!((r / 40.0 - 1.0).abs() < 0.025, "radius driven {r:.2} m at {:.2} m/s", w.speed_m_s);
    }
}

#[test]
fn bad_constant_radius_files_name_the_file_and_key() {
    let dir = scratch("bad-circle");
    common::bad_files_fail(
        &dir,
        &["run"],
        &[
            ("small_road.toml", "manoeuvres/constant-radius.toml", "width_m = 110.0", "width_m = 60.0", "road.width_m"),
            ("radius.toml", "manoeuvres/constant-radius.toml", "radius_m = 40.0", "radius_m = 2.0", "course.radius_m"),
            (
                "ramp.toml",
                "manoeuvres/constant-radius.toml",
                "ramp_kmh_per_s = 0.4",
                "ramp_kmh_per_s = -0.4",
                "speed.ramp_kmh_per_s",
            ),
            (
                "ramp_to.toml",
                "manoeuvres/constant-radius.toml",
                "ramp_to_kmh = 47.0",
                "ramp_to_kmh = 5.0",
                "speed.ramp_to_kmh",
            ),
            (
                "not_circle.toml",
                "manoeuvres/ride.toml",
                "no_two_wheel_lift = true",
                "no_two_wheel_lift = true\nmax_roll_gradient_deg_per_g = 6.0",
                "criteria.max_roll_gradient_deg_per_g",
            ),
        ],
    );
}

#[test]
fn entry_speed_search_speeds_follow_the_spec() {
    let speeds = |from_kmh: f64, step_kmh: f64, to_kmh: f64| -> Vec<f64> {
        SpeedSearch::stepped(from_kmh, step_kmh, to_kmh).speeds().iter().map(|s| s.entry_kmh).collect()
    };
    // By hand: 40, 42, ..., 70 is 16 speeds; 40 to 50 in 3s stops at 49 (the last whole step not
    // above 50); tenths land on tenths; from = to is one run.
    assert_eq!(speeds(40.0, 2.0, 70.0), (0..16).map(|i| 40.0 + 2.0 * i as f64).collect::<Vec<_>>());
    assert_eq!(speeds(40.0, 3.0, 50.0), vec![40.0, 43.0, 46.0, 49.0]);
    assert_eq!(speeds(50.0, 0.1, 50.3), vec![50.0, 50.1, 50.2, 50.3]);
    assert_eq!(speeds(55.0, 5.0, 55.0), vec![55.0]);
    let s = SpeedSearch::stepped(40.0, 2.0, 70.0).speeds();
    assert_eq!((s[11].index, s[11].label(), s[11].dir_name()), (12, "62.0 km/h".to_string(), "12_62.0kmh".to_string()));
    // The list form in mph, converted at 1.609344 km/h per mph: NHTSA's 35 mph is 56.32704 km/h.
    let s = SpeedSearch::listed_mph(&[35.0, 40.0, 45.0, 47.5, 50.0]).speeds();
    let kmh: Vec<f64> = s.iter().map(|s| s.entry_kmh).collect();
    assert_eq!(kmh, vec![56.32704, 64.37376, 72.42048, 76.44384, 80.4672]);
    assert_eq!((s[3].index, s[3].label(), s[3].dir_name()), (4, "47.5 mph".to_string(), "04_47.5mph".to_string()));
}

/// A run at `kmh` (position `index`) that passed or failed, for the search's bookkeeping.
fn speed_run(index: usize, kmh: f64, pass: bool) -> SpeedRun {
    let verdict = Verdict { criterion: "cone hits".into(), value: f64::from(u8::from(!pass)), limit: 0.0, pass };
    SpeedRun {
        speed: SearchSpeed { index, entry_kmh: kmh, entry_mph: None },
        measured_entry_kmh: Some(kmh),
        speed_at_steer_kmh: None,
        ending: Ending::Stopped,
        cone_hits: vec![],
        two_wheel_lift: false,
        max_two_wheel_lift_m: 0.0,
        rollover: false,
        max_abs_roll_deg: 1.0,
        max_abs_sideslip_deg: 1.0,
        esc: None,
        verdicts: vec![verdict],
        pass,
    }
}

#[test]
fn a_speed_passing_above_the_first_failure_does_not_count() {
    let planned = SpeedSearch::stepped(40.0, 5.0, 60.0).speeds();
    let new = |runs, min| SpeedSearchResult::new(SearchGoal::HighestPassingEntry, planned.clone(), runs, min);
    // pass, pass, fail, pass, fail: the result is 45 km/h; 55 km/h passed above the failure.
    let pattern = [true, true, false, true, false];
    let runs: Vec<SpeedRun> = planned.iter().zip(pattern).map(|(s, p)| speed_run(s.index, s.entry_kmh, p)).collect();
    let r = new(runs, Some(45.0));
    let e = r.entry().unwrap();
    assert_eq!((e.max_passing_entry_kmh, e.first_failure_kmh), (Some(45.0), Some(50.0)));
    assert_eq!(e.passing_above_failure_kmh, vec![55.0]);
    assert!(r.pass && r.verdict.pass && r.verdict.value == 45.0 && r.stopped_early.is_none());
    // Required 50 km/h: 45 falls short.
    let runs: Vec<SpeedRun> = planned.iter().zip(pattern).map(|(s, p)| speed_run(s.index, s.entry_kmh, p)).collect();
    assert!(!new(runs, Some(50.0)).pass);
    // Stopped at the first failure, no minimum: passes (the lowest speed passed), and says what
    // was not run.
    let runs: Vec<SpeedRun> =
        planned[..3].iter().zip(pattern).map(|(s, p)| speed_run(s.index, s.entry_kmh, p)).collect();
    let r = new(runs, None);
    let e = r.entry().unwrap();
    assert!(r.pass && e.required_entry_kmh == 40.0 && e.max_passing_entry_kmh == Some(45.0));
    let why = r.stopped_early.as_deref().unwrap();
    assert!(why.contains("first failure at 50.0 km/h") && why.contains("2 speeds not run (55.0 km/h to 60.0 km/h)"));
    // The lowest speed fails: no result, the file fails.
    let r = new(vec![speed_run(1, 40.0, false)], None);
    assert!(r.entry().unwrap().max_passing_entry_kmh.is_none() && !r.pass && r.verdict.value.is_nan());
    assert_eq!(r.speed_verdicts()[0].criterion, "40.0 km/h: cone hits");
}

#[test]
fn the_iso3888_2_search_finds_the_highest_entry_speed_before_the_first_failure() {
    let file = Path::new("manoeuvres/iso3888-2.toml");
    let spec = ManoeuvreSpec::load(file).unwrap();
    let v = van();
    let result =
        run_speed_search(&Manoeuvre::new(file, spec.clone()).unwrap(), &FullVehicle::load(&v).unwrap(), |s, r| {
            let (course, t) = (r.course, r.telemetry);
            let m = compute(&v, &course, &t);
            let run = SpeedRun::new(s, &m, verdicts(&spec.criteria, &m));
            eprintln!(
                "{}: measured {:?} km/h, {}, cones {:?}, lift {:.4} m, pass {}",
                s.label(),
                run.measured_entry_kmh,
                run.ending,
                run.cone_hits.iter().map(|h| h.cone.label()).collect::<Vec<_>>(),
                run.max_two_wheel_lift_m,
                run.pass
            );
            Ok(run)
        })
        .unwrap();
    let runs = &result.runs;
    // Ascending, from the first of the hand-computed 40, 42, ..., 70 km/h, stopping at the first
    // failure.
    let by_hand: Vec<f64> = (0..16).map(|i| 40.0 + 2.0 * i as f64).collect();
    let order: Vec<f64> = runs.iter().map(|r| r.speed.entry_kmh).collect();
    assert_eq!(result.planned.iter().map(|s| s.entry_kmh).collect::<Vec<_>>(), by_hand);
    assert_eq!(order, by_hand[..order.len()], "{order:?}");
    let first_fail = runs.iter().position(|r| !r.pass).expect("the van fails below 70 km/h");
    assert_eq!(first_fail, runs.len() - 1, "the search stops at its first failure");
    assert_eq!(result.ended_at.map(|s| s.entry_kmh), Some(order[first_fail]));
    // The entry speed is held to within 1 km/h at the entry (the throttle is released there).
    assert!(runs.iter().all(|r| r.measured_entry_kmh.is_some_and(|m| (m - r.speed.entry_kmh).abs() < 1.0)));
    let best = result.entry().unwrap().max_passing_entry_kmh.expect("40 km/h passes");
    assert_eq!(best, order[first_fail] - 2.0);
    assert!(result.pass && best >= 50.0 && (50.0..=58.0).contains(&best), "result {best} km/h");
    // Single-speed runs agree: at the result every criterion passes, one step above one fails,
    // and both equal the search's runs (the runs are independent and deterministic).
    for (kmh, pass) in [(best, true), (best + 2.0, false)] {
        let mut one = spec.clone();
        one.speed.search = None;
        one.criteria.min_passing_entry_kmh = None;
        one.speed.target_kmh = Some(kmh);
        let (course, t) = run(&one, file, &v).unwrap();
        let m = compute(&v, &course, &t);
        let vs = verdicts(&one.criteria, &m);
        assert_eq!(vs.iter().all(|v| v.pass), pass, "{kmh} km/h: {vs:?}");
        let r = result.runs.iter().find(|r| r.speed.entry_kmh == kmh).unwrap();
        assert_eq!((m.cone_hits.len(), m.max_two_wheel_lift_m), (r.cone_hits.len(), r.max_two_wheel_lift_m));
    }
}

#[test]
fn run_and_check_report_the_speed_search_per_speed() {
    // The shipped search from 50 km/h on: 50, 52, 54 pass, 56 fails (the run above), 58 to 70 not run.
    let dir = scratch("search-cli");
    let text = std::fs::read_to_string("manoeuvres/iso3888-2.toml").unwrap();
    let file = dir.join("search.toml");
    std::fs::write(&file, text.replace("from_kmh = 40.0", "from_kmh = 50.0")).unwrap();
    let out = dir.join("out");
    // ESC off: the numbers of the van without ESC (with it on the search gives 50 km/h).
    let o = ridelab(&["run", file.to_str().unwrap(), "--out", out.to_str().unwrap(), "--no-recording", "--esc", "off"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("11 speeds planned") && stdout.contains("max passing entry speed 54.0 km/h"), "{stdout}");
    let j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(j["max_passing_entry_kmh"], 54.0);
    assert_eq!(j["first_failure_kmh"], 56.0);
    assert_eq!(j["pass"], true);
    assert_eq!(j["verdicts"][0]["criterion"], "max passing entry speed (km/h)");
    let runs = j["speed_search"].as_array().unwrap();
    assert_eq!(runs.len(), 4);
    for (i, r) in runs.iter().enumerate() {
        assert_eq!(r["entry_kmh"], 50.0 + 2.0 * i as f64);
        assert_eq!(r["pass"], i < 3);
        assert!(r["cone_hits"].is_array() && r["two_wheel_lift"].is_boolean() && r["rollover"].is_boolean());
        let sub = out.join(r["dir"].as_str().unwrap());
        assert!(sub.join("telemetry.csv").exists() && sub.join("summary.json").exists(), "{}", sub.display());
    }
    assert!(j["stopped_early"].as_str().unwrap().contains("7 speeds not run"));
    // check: a row per speed criterion (the failing speed's in lower case: they do not count),
    // the result row; JUnit one testcase per speed (skipped when not run) and one for the result.
    let junit = dir.join("report.xml");
    let o = ridelab(&["check", file.to_str().unwrap(), "--junit", junit.to_str().unwrap(), "--esc", "off"]);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{stdout}");
    assert!(stdout.contains("56.0 km/h: cone hits") && stdout.contains("all 1 criteria pass"), "{stdout}");
    let row = stdout.lines().find(|l| l.contains("max passing entry speed (km/h)")).unwrap();
    assert!(row.contains("54.0000") && row.contains("50.0000") && row.ends_with("pass"), "{row}");
    let xml = std::fs::read_to_string(&junit).unwrap();
    assert_eq!(xml.matches("<testcase").count(), 12, "{xml}");
    assert_eq!(xml.matches("<skipped").count(), 7);
    assert_eq!(xml.matches("<failure").count(), 0);
    assert!(xml.contains("name=\"entry 56.0 km/h\"><system-out>56.0 km/h: failed cone hits"), "{xml}");
    // A required 56 km/h is not reached: the file fails on its result alone.
    let strict = dir.join("strict.toml");
    let text = std::fs::read_to_string(&file).unwrap();
    std::fs::write(&strict, text.replace("min_passing_entry_kmh = 50.0", "min_passing_entry_kmh = 56.0")).unwrap();
    let o = ridelab(&["check", strict.to_str().unwrap(), "--junit", junit.to_str().unwrap(), "--esc", "off"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("1 of 1 criteria failed"));
    let xml = std::fs::read_to_string(&junit).unwrap();
    assert!(xml.matches("<failure").count() == 1 && xml.contains("max passing entry speed (km/h) = 54"), "{xml}");
}

#[test]
fn bad_speed_searches_name_the_file_and_key() {
    let dir = scratch("bad-search");
    let search = "search = { from_kmh = 40.0, step_kmh = 2.0, to_kmh = 70.0 }";
    common::bad_files_fail(
        &dir,
        &["run", "check"],
        &[
            ("step0.toml", "manoeuvres/iso3888-2.toml", "step_kmh = 2.0", "step_kmh = 0.0", "speed.search.step_kmh"),
            ("stepneg.toml", "manoeuvres/iso3888-2.toml", "step_kmh = 2.0", "step_kmh = -2.0", "speed.search.step_kmh"),
            ("backwards.toml", "manoeuvres/iso3888-2.toml", "to_kmh = 70.0", "to_kmh = 30.0", "speed.search.to_kmh"),
            ("slow.toml", "manoeuvres/iso3888-2.toml", "from_kmh = 40.0", "from_kmh = 0.5", "speed.search.from_kmh"),
            ("fast.toml", "manoeuvres/iso3888-2.toml", "to_kmh = 70.0", "to_kmh = 300.0", "speed.search.to_kmh"),
            ("many.toml", "manoeuvres/iso3888-2.toml", "step_kmh = 2.0", "step_kmh = 0.1", "speed.search"),
            ("unknown.toml", "manoeuvres/iso3888-2.toml", "step_kmh", "stp_kmh", "stp_kmh"),
            (
                "both.toml",
                "manoeuvres/iso3888-2.toml",
                search,
                &format!("{search}\ntarget_kmh = 50.0"),
                "speed.target_kmh",
            ),
            ("neither.toml", "manoeuvres/iso3888-2.toml", search, "", "speed.target_kmh"),
            (
                "min.toml",
                "manoeuvres/iso3888-2.toml",
                "min_passing_entry_kmh = 50.0",
                "min_passing_entry_kmh = 80.0",
                "criteria.min_passing_entry_kmh",
            ),
            (
                "straight.toml",
                "manoeuvres/ride.toml",
                "target_kmh = 72.0",
                "search = { from_kmh = 60.0, step_kmh = 2.0, to_kmh = 70.0 }",
                "speed.search",
            ),
            (
                "nosearch.toml",
                "manoeuvres/ride.toml",
                "no_two_wheel_lift = true",
                "no_two_wheel_lift = true\nmin_passing_entry_kmh = 50.0",
                "criteria.min_passing_entry_kmh",
            ),
        ],
    );
    // The fishhook's list of speeds: empty, not ascending, repeated, beyond 250 km/h, mixed with
    // the evenly spaced form; a required entry speed is a lane change's.
    let list = "speeds_mph = [35.0, 40.0, 45.0, 47.5, 50.0]";
    let fishhook = "manoeuvres/fishhook.toml";
    let key = "speed.search.speeds_mph";
    common::bad_files_fail(
        &dir,
        &["run", "check"],
        &[
            ("empty.toml", fishhook, list, "speeds_mph = []", key),
            ("descending.toml", fishhook, list, "speeds_mph = [35.0, 45.0, 40.0, 47.5, 50.0]", "speeds_mph[2]"),
            ("repeated.toml", fishhook, list, "speeds_mph = [35.0, 40.0, 40.0]", "speeds_mph[2]"),
            ("toofast.toml", fishhook, list, "speeds_mph = [35.0, 200.0]", "speeds_mph[1]"),
            ("zero.toml", fishhook, list, "speeds_mph = [0.0, 40.0]", "speeds_mph[0]"),
            ("mixed.toml", fishhook, list, "speeds_mph = [35.0], from_kmh = 40.0", "speed.search"),
            (
                "fishmin.toml",
                fishhook,
                "no_two_wheel_lift = true",
                "no_two_wheel_lift = true\nmin_passing_entry_kmh = 50.0",
                "criteria.min_passing_entry_kmh",
            ),
        ],
    );
    let o = ridelab(&["check", dir.join("descending.toml").to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("strictly ascending") && o.status.code() == Some(1), "{err}");
    let o = ridelab(&["check", dir.join("empty.toml").to_str().unwrap()]);
    assert!(String::from_utf8_lossy(&o.stderr).contains("no speeds"));
    // A search is one run per speed: `run()` of the library refuses it, naming the key.
    let file = Path::new("manoeuvres/iso3888-2.toml");
    let spec = ManoeuvreSpec::load(file).unwrap();
    let err = run(&spec, file, &van()).unwrap_err().to_string();
    assert!(err.contains("iso3888-2.toml") && err.contains("speed.search"), "{err}");
}

#[test]
fn sis_runs_both_directions_and_the_symmetric_van_gives_the_same_delta_0_3g() {
    // FMVSS 126 S7.6 averages delta_0.3g over counter-clockwise and clockwise SIS runs. The van
    // is left-right symmetric (mirrored tyres, equal corners), so the two must agree in size and
    // differ in sign.
    let v = van();
    let file = Path::new("manoeuvres/sis.toml");
    let spec = ManoeuvreSpec::load(file).unwrap();
    let sis = Manoeuvre::new(file, spec).unwrap();
    let full = FullVehicle::load(&v).unwrap();
    let (left, right) = ridelab::verification::procedure::sis::handwheel_at_0_3g_both_ways(&sis, &full).unwrap();
    assert!(left > 0.0 && right < 0.0, "left {left}, right {right}");
    assert!((left + right).abs() < 1e-3 * left, "left {left} vs right {right} deg");
    let mean = ridelab::verification::procedure::sis::delta_0_3g_deg(file, &full).unwrap();
    assert!((mean - 0.5 * (left - right)).abs() < 1e-12);
}

#[test]
fn fmvss126_measures_match_a_synthetic_run_worked_by_hand() {
    // FMVSS 126 S5.2 on a yaw rate and path given in closed form: beginning of steer 1.0 s,
    // completion 3.0 s; first lobe left (0.2 sin), the reversed lobe -P sin(pi (t - 1.5) / 1.5)
    // with its peak P = 0.5 rad/s at 2.25 s, then -P/2 e^(-(t - 3)/0.5). By hand: ratio at
    // completion + 1.00 s = 0.5 e^-2 = 0.067668, at + 1.75 s = 0.5 e^-3.5 = 0.015099; the CoG
    // moves y = 1.5 (t - 1)^2 to the left, so at 1.07 s after the beginning of steer it is
    // 1.5 * 1.07^2 = 1.71735 m over.
    use ridelab::verification::manoeuvre::Course;
    use ridelab::verification::manoeuvre::driver::{LateralPath, Path as RefPath};
    let p = 0.5;
    let yaw_rate = |t: f64| {
        if t < 1.0 {
            0.0
        } else if t < 1.5 {
            0.2 * (std::f64::consts::PI * (t - 1.0) / 0.5).sin()
        } else if t < 3.0 {
            -p * (std::f64::consts::PI * (t - 1.5) / 1.5).sin()
        } else {
            -0.5 * p * (-(t - 3.0) / 0.5).exp()
        }
    };
    let states = (0..=6000)
        .map(|i| {
            let t = i as f64 * 1e-3;
            VehicleState {
                t_s: t,
                position_m: [20.0 * t, if t > 1.0 { 1.5 * (t - 1.0).powi(2) } else { 0.0 }, 0.8],
                angular_velocity_body_rad_s: [0.0, 0.0, yaw_rate(t)],
                velocity_body_m_s: [20.0, 0.0, 0.0],
                ..Default::default()
            }
        })
        .collect();
    let t =
        Telemetry { states, steer_window_s: Some((1.0, Some(3.0))), amplitude_rad: Some(1.0), ..Telemetry::new(1e-3) };
    let course = Course {
        path: RefPath::Lateral(LateralPath { x0_m: 0.0, dx_m: 1.0, y_m: vec![0.0; 200] }),
        cones: vec![],
        start_m: [0.0, 0.0],
        entry_x_m: None,
        end_x_m: None,
        window_x_m: None,
    };
    let f = compute(&van(), &course, &t).fmvss126.expect("the measures are taken");
    let rel = |a: f64, b: f64| (a / b - 1.0).abs();
    assert!(rel(f.peak_yaw_rate_deg_s, p.to_degrees()) < 1e-9, "peak {}", f.peak_yaw_rate_deg_s);
    // Samples at or just after the instants: 1 ms of a 0.5 s decay is 0.2 %.
    assert!(rel(f.yaw_rate_ratio_1_00_s, 0.5 * (-2.0f64).exp()) < 3e-3, "{}", f.yaw_rate_ratio_1_00_s);
    assert!(rel(f.yaw_rate_ratio_1_75_s, 0.5 * (-3.5f64).exp()) < 3e-3, "{}", f.yaw_rate_ratio_1_75_s);
    assert!(rel(f.lateral_displacement_1_07_s_m, 1.5 * 1.07f64.powi(2)) < 3e-3, "{}", f.lateral_displacement_1_07_s_m);
}

#[test]
fn cone_hits_follow_the_body_footprint_placed_by_hand() {
    // The footprint is the body's length x width (4.569 m x 1.844 m) centred 0.5 (a - b) =
    // -0.08515 m ahead of the CoG along the heading. With the van at (10, 5) heading 30 deg,
    // cones placed in body axes 5 mm inside or outside each edge, then turned into world axes by
    // hand, must be hit exactly when inside.
    use ridelab::verification::manoeuvre::driver::{LateralPath, Path as RefPath};
    use ridelab::verification::manoeuvre::{Cone, ConeEdge, ConeStation, Course};
    let v = van();
    let g = &v.spec.geometry;
    let centre = 0.5 * (g.cg_to_front_axle_m - g.cg_to_rear_axle_m);
    let (hl, hw) = (0.5 * g.length_m, 0.5 * g.width_m);
    let yaw = 30f64.to_radians();
    let body = [
        (centre + hl - 0.005, hw - 0.005, true),
        (centre + hl + 0.005, 0.0, false),
        (centre, -(hw + 0.005), false),
        (centre - hl + 0.005, -(hw - 0.005), true),
        (centre - hl - 0.005, 0.0, false),
    ];
    let cones: Vec<Cone> = body
        .iter()
        .map(|&(lx, ly, _)| Cone {
            x_m: 10.0 + lx * yaw.cos() - ly * yaw.sin(),
            y_m: 5.0 + lx * yaw.sin() + ly * yaw.cos(),
            section: 1,
            edge: ConeEdge::Left,
            station: ConeStation::Start,
        })
        .collect();
    let state = VehicleState {
        t_s: 0.5,
        position_m: [10.0, 5.0, 0.8],
        roll_pitch_yaw_rad: [0.0, 0.0, yaw],
        ..Default::default()
    };
    let t = Telemetry { states: vec![state; 8], ..Telemetry::new(1e-3) };
    let course = Course {
        path: RefPath::Lateral(LateralPath { x0_m: 0.0, dx_m: 1.0, y_m: vec![0.0; 50] }),
        cones: cones.clone(),
        start_m: [0.0, 0.0],
        entry_x_m: None,
        end_x_m: None,
        window_x_m: None,
    };
    let hits = compute(&v, &course, &t).cone_hits;
    for (cone, &(_, _, inside)) in cones.iter().zip(&body) {
        assert_eq!(hits.iter().any(|h| h.cone == *cone), inside, "{cone:?}");
    }
    assert_eq!(hits.len(), 2, "each cone is counted once");
}

#[test]
fn delta_0_3g_is_the_handwheel_at_the_centre_of_the_first_0_5_s_window_reaching_0_3_g() {
    // A linear ramp, a_y = k t and handwheel = c t: the trailing 0.5 s mean of a_y is
    // k (t - 0.25), which reaches 0.3 g at t* = 0.3 g / k + 0.25; the handwheel at the window's
    // centre t* - 0.25 is c 0.3 g / k exactly (the mean of a linear signal is its centre value).
    let (k, c) = (0.5, 2f64.to_radians());
    let g = ridelab::foundation::vehicle::GRAVITY_M_S2;
    let states = (0..20_000)
        .map(|i| {
            let t = i as f64 * 1e-3;
            VehicleState {
                t_s: t,
                acceleration_body_m_s2: [0.0, k * t, 0.0],
                handwheel_rad: c * t,
                ..Default::default()
            }
        })
        .collect();
    let t = Telemetry { states, ..Telemetry::new(1e-3) };
    let d = ridelab::verification::metrics::handwheel_at_0_3g(&t).expect("0.3 g is reached");
    let expected = (c * 0.3 * g / k).to_degrees();
    // One sample of the ramp is c dt = 0.002 deg.
    assert!((d - expected).abs() <= 2.0 * (c * 1e-3).to_degrees(), "{d} vs {expected} deg");
}

#[test]
fn the_tip_up_series_reports_the_lowest_tip_up_not_a_later_one() {
    // Goal LowestTipUp over 35, 40, 45, 47.5, 50 mph, continued after its first tip-up: lifts
    // 10, 60 (tip-up), 20, rollover, 80 mm. The result is 40 mph, not 47.5; without continuing
    // the series stops at 40 mph with three speeds not run.
    let planned = SpeedSearch::listed_mph(&[35.0, 40.0, 45.0, 47.5, 50.0]).speeds();
    let lifted = |i: usize, lift_m: f64, rollover: bool| {
        let s = planned[i];
        let mut r = speed_run(s.index, s.entry_kmh, lift_m < 0.0508 && !rollover);
        r.speed = s;
        r.max_two_wheel_lift_m = lift_m;
        r.two_wheel_lift = lift_m >= 0.0508;
        r.rollover = rollover;
        r
    };
    let runs = vec![
        lifted(0, 0.010, false),
        lifted(1, 0.060, false),
        lifted(2, 0.020, false),
        lifted(3, 0.030, true),
        lifted(4, 0.080, false),
    ];
    let r = SpeedSearchResult::new(SearchGoal::LowestTipUp, planned.clone(), runs.clone(), None);
    let t = r.tip_up().unwrap();
    assert_eq!((t.lowest_tip_up_kmh, t.lowest_tip_up_mph), (Some(planned[1].entry_kmh), Some(40.0)));
    assert!(r.entry().is_none() && !r.pass && r.verdict.criterion == TIP_UP_CRITERION);
    assert_eq!(r.verdict.value, planned[1].entry_kmh);
    assert_eq!(r.result_text(), "lowest tip-up speed 40.0 mph (64.4 km/h)");
    let r = SpeedSearchResult::new(SearchGoal::LowestTipUp, planned.clone(), runs[..2].to_vec(), None);
    let why = r.stopped_early.as_deref().unwrap();
    assert!(
        why.contains("first tip-up at 40.0 mph (two-wheel lift 60.0 mm): 3 speeds not run (45.0 mph to 50.0 mph)"),
        "{why}"
    );
    // No tip-up: no result, the file passes.
    let calm: Vec<SpeedRun> = (0..5).map(|i| lifted(i, 0.02, false)).collect();
    let r = SpeedSearchResult::new(SearchGoal::LowestTipUp, planned.clone(), calm, None);
    assert!(r.pass && r.tip_up().unwrap().lowest_tip_up_kmh.is_none() && r.stopped_early.is_none());
    assert_eq!(r.result_text(), "no tip-up up to 50.0 mph");
}

#[test]
fn the_fishhook_series_stops_at_the_first_tip_up_and_reports_its_speed() {
    let file = Path::new("manoeuvres/fishhook.toml");
    let m = Manoeuvre::load(file).unwrap();
    assert!(matches!(m.plan, ridelab::verification::manoeuvre::Plan::Search { goal: SearchGoal::LowestTipUp, .. }));
    let v = van();
    let mut at_steer = Vec::new();
    let result = run_speed_search(&m, &FullVehicle::load(&v).unwrap(), |s, r| {
        let (course, t) = (r.course, r.telemetry);
        // The entry speed is reached before the steer: the speed at its start, from the telemetry.
        let (start, _) = t.steer_window_s.expect("an open-loop steer");
        let st = t.states.iter().find(|x| x.t_s >= start).unwrap();
        at_steer.push(3.6 * st.velocity_body_m_s[0].hypot(st.velocity_body_m_s[1]));
        let metrics = compute(&v, &course, &t);
        let run = SpeedRun::new(s, &metrics, verdicts(&m.spec.criteria, &metrics));
        eprintln!(
            "{}: at steer {:.2} km/h, {}, lift {:.1} mm, roll {:.1} deg",
            s.label(),
            at_steer.last().unwrap(),
            run.ending,
            1000.0 * run.max_two_wheel_lift_m,
            run.max_abs_roll_deg
        );
        Ok(run)
    })
    .unwrap();
    let mph: Vec<f64> = result.planned.iter().map(|s| s.entry_mph.unwrap()).collect();
    assert_eq!(mph, vec![35.0, 40.0, 45.0, 47.5, 50.0]);
    let runs = &result.runs;
    for (r, v) in runs.iter().zip(&at_steer) {
        // Within 0.1 km/h: the PI speed controller starts with its integral at the road load
        // (rolling resistance and drag at the entry speed), so the speed holds until the steer.
        // (Started from zero it sagged 0.4 to 0.8 km/h.)
        assert!((v - r.speed.entry_kmh).abs() < 0.1, "{}: {v:.2} km/h at the steer", r.speed.label());
        assert!((r.speed_at_steer_kmh.unwrap() - v).abs() < 1e-9);
    }
    // The first run that lifted two wheels 50.8 mm or more (or rolled over) is the last run, and
    // its speed is the result; every run below it stayed under 50.8 mm.
    let first = runs.iter().position(|r| r.max_two_wheel_lift_m >= 0.0508 || r.ending == Ending::Rollover);
    let t = result.tip_up().unwrap();
    match first {
        Some(i) => {
            assert_eq!(i, runs.len() - 1, "the series stops at its first tip-up");
            assert_eq!(t.lowest_tip_up_kmh, Some(runs[i].speed.entry_kmh));
            assert_eq!(result.ended_at, Some(runs[i].speed));
            assert!(!result.pass && result.verdict.value == runs[i].speed.entry_kmh);
        }
        None => {
            assert_eq!(runs.len(), result.planned.len());
            assert!(t.lowest_tip_up_kmh.is_none() && result.pass);
        }
    }
    assert!(runs[..first.unwrap_or(runs.len())].iter().all(|r| r.max_two_wheel_lift_m < 0.0508 && !r.rollover));
}

#[test]
fn check_reports_the_fishhook_series_per_speed() {
    let dir = scratch("fishhook-check");
    let junit = dir.join("report.xml");
    let o = ridelab(&["check", "manoeuvres/fishhook.toml", "--junit", junit.to_str().unwrap()]);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("35.0 mph: two-wheel lift (m)"), "{stdout}");
    let line = stdout.lines().find(|l| l.contains("speed search:")).unwrap();
    assert!(line.contains("tip-up"), "{line}");
    let row = stdout.lines().find(|l| l.contains(TIP_UP_CRITERION)).unwrap();
    let xml = std::fs::read_to_string(&junit).unwrap();
    // One testcase per planned speed (skipped when not run) and one for the result, which alone
    // can fail (when a speed tipped the van up).
    assert_eq!(xml.matches("<testcase").count(), 6, "{xml}");
    let ran = xml.matches("<system-out>").count();
    assert_eq!(xml.matches("<skipped").count(), 5 - ran);
    let tipped = row.ends_with("FAIL");
    assert_eq!(xml.matches("<failure").count(), usize::from(tipped), "{xml}");
    assert_eq!(o.status.success(), !tipped);
    if tipped {
        assert!(xml.contains("the series stopped at its first tip-up") || ran == 5, "{xml}");
    }
}

#[test]
fn a_run_that_drives_past_a_lane_has_not_completed_the_course() {
    // Issue 18 item 3: a van that drove straight through ISO 3888-1 at y = 0 (a tyre without
    // grip) touched no cone and reached the course's end: "course completed" passed. Every gate
    // (a left and a right cone at one station) must be passed between its cones. Two synthetic
    // runs at 1 kHz over the course: on the reference path (between every gate) and straight on.
    use ridelab::verification::manoeuvre::Telemetry;
    use ridelab::verification::metrics::{course_completed, gates_passed};
    let spec = ManoeuvreSpec::load(Path::new("manoeuvres/iso3888-1.toml")).unwrap();
    let course = spec.course(1.844).unwrap();
    let ridelab::verification::manoeuvre::driver::Path::Lateral(path) = &course.path else {
        panic!("a lane change has a lateral path")
    };
    let end = course.end_x_m.unwrap();
    let run = |y: &dyn Fn(f64) -> f64| {
        let mut t = Telemetry::new(0.001);
        let mut x = course.start_m[0];
        while x <= end + 5.0 {
            t.states
                .push(ridelab::verification::sim::VehicleState { position_m: [x, y(x), 0.5], ..Default::default() });
            x += 0.02;
        }
        t
    };
    let on_path = run(&|x| path.y_at(x));
    let straight = run(&|_| 0.0);
    assert!(gates_passed(&course, &on_path) && course_completed(&course, &on_path) == Some(true));
    assert!(!gates_passed(&course, &straight) && course_completed(&course, &straight) == Some(false));
    // The straight run is beside section 3's lane (3.5 m to the left) and touches none of its
    // cones: only the gate check can tell.
    assert!(course.cones.iter().filter(|c| c.section == 3).all(|c| c.y_m.abs() > 1.844 / 2.0));
}
