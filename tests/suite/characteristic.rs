//! Force laws (seed eqs 15-16, tables, stops) against hand-computed values.

use ridelab::foundation::characteristic::*;
#[test]
fn monotone_table_passes_through_knots_and_stays_monotone() {
    // The REFERENCE section 5 front damper: PCHIP reproduces every knot and never overshoots
    // (Fritsch-Carlson guarantee: monotone data give a monotone interpolant).
    let v = [-1.0, -0.5, -0.25, -0.1, 0.0, 0.1, 0.25, 0.5, 1.0, 1.5, 2.0];
    let f = [-1000.0, -700.0, -450.0, -220.0, 0.0, 350.0, 750.0, 1300.0, 2200.0, 2900.0, 3500.0];
    let t = MonotoneTable::new("damper.force_n", &v, &f).unwrap();
    for (x, y) in v.iter().zip(&f) {
        assert!((t.eval(*x) - y).abs() < 1e-9, "knot {x}");
    }
    let mut last = f64::NEG_INFINITY;
    for i in 0..=3000 {
        let x = -1.0 + 3.0 * i as f64 / 3000.0;
        let y = t.eval(x);
        assert!(y >= last - 1e-9, "not monotone at {x}");
        last = y;
    }
    // Linear extrapolation with the end tangent (= end secant for PCHIP end points).
    let end_slope = (3500.0 - 2900.0) / 0.5;
    assert!((t.eval(2.5) - (3500.0 + 0.5 * end_slope)).abs() < 1e-9);
    let start_slope = (-700.0 - -1000.0) / 0.5;
    assert!((t.eval(-1.2) - (-1000.0 - 0.2 * start_slope)).abs() < 1e-9);
}

#[test]
fn table_of_a_straight_line_is_that_line() {
    // PCHIP is exact on linear data: tangents equal the common secant.
    let t = MonotoneTable::new("k", &[0.0, 0.03, 0.1, 0.2], &[0.0, 900.0, 3000.0, 6000.0]).unwrap();
    for i in 0..100 {
        let x = -0.05 + 0.3 * i as f64 / 100.0;
        assert!((t.eval(x) - 30_000.0 * x).abs() < 1e-8);
        assert!((t.slope(x) - 30_000.0).abs() < 1e-6);
    }
}

#[test]
fn non_monotone_or_bad_tables_are_rejected_with_the_key() {
    let e = MonotoneTable::new("rear.spring.force_n", &[0.0, 0.1, 0.2], &[0.0, 500.0, 400.0]).unwrap_err();
    assert!(e.to_string().contains("rear.spring.force_n[2]") && e.to_string().contains("monotone"), "{e}");
    let e = MonotoneTable::new("k", &[0.0, 0.1, 0.1], &[0.0, 1.0, 2.0]).unwrap_err();
    assert!(e.to_string().contains("increase"), "{e}");
    let e = MonotoneTable::new("k", &[0.0, f64::NAN], &[0.0, 1.0]).unwrap_err();
    assert!(e.to_string().contains("finite"), "{e}");
    let e = MonotoneTable::new("k", &[0.0, 0.1], &[0.0]).unwrap_err();
    assert!(e.to_string().contains("length"), "{e}");
}

#[test]
fn exponential_damper_is_eq_16() {
    // F(v) = A e^(-k v) + B e^(q v), evaluated by hand at v = 0.3 m/s.
    let d =
        Damper::from_spec("d", &DamperSpec::Exponential { a_n: -800.0, k_s_per_m: 1.5, b_n: 800.0, q_s_per_m: 0.9 })
            .unwrap();
    let expected = -800.0 * (-1.5f64 * 0.3).exp() + 800.0 * (0.9f64 * 0.3).exp();
    assert!((d.force_n(0.3) - expected).abs() < 1e-9);
}

#[test]
fn a_damper_that_pushes_the_wrong_way_is_rejected() {
    let e = Damper::from_spec(
        "front.damper",
        &DamperSpec::Exponential { a_n: 800.0, k_s_per_m: 1.5, b_n: -800.0, q_s_per_m: 0.9 },
    )
    .unwrap_err();
    assert!(e.to_string().contains("front.damper") && e.to_string().contains("oppose"), "{e}");
}

#[test]
fn scaling_multiplies_spring_and_damper_not_stops() {
    // Eq 15: F_opt(x) = C F(x); the stops belong to the body geometry and are not scaled.
    let spec = StrutSpec {
        spring: SpringSpec::Linear { rate_n_per_m: 30_000.0 },
        damper: DamperSpec::Linear { coefficient_n_s_per_m: 2000.0 },
        bump_stop: Some(StopSpec { clearance_m: 0.05, rate_n_per_m: 50_000.0, cubic_n_per_m3: 1e7 }),
        rebound_stop: Some(StopSpec { clearance_m: 0.06, rate_n_per_m: 100_000.0, cubic_n_per_m3: 0.0 }),
    };
    let load = 3000.0;
    let base = Strut::from_spec("s", &spec, load).unwrap();
    let s = base.with_scales(Scales { spring: 1.3, damper: 0.7 });
    let x_design = load / 30_000.0; // 0.1 m
    assert!((s.spring_force_n(0.08) - 1.3 * 30_000.0 * 0.08).abs() < 1e-9);
    assert!((s.damper_force_n(0.4) - 0.7 * 2000.0 * 0.4).abs() < 1e-9);
    // Bump stop 0.02 m beyond contact at x_design + 0.05: k p + k3 p^3.
    let pen: f64 = 0.02;
    assert!((s.stop_force_n(x_design + 0.05 + pen) - (50_000.0 * pen + 1e7 * pen.powi(3))).abs() < 1e-6);
    // Rebound stop 0.01 m past contact at x_design - 0.06: pulls together.
    assert!((s.stop_force_n(x_design - 0.07) + 100_000.0 * 0.01).abs() < 1e-6);
    // Total strut force: spring + stops - damper(-xdot); compressing at 0.5 m/s adds damping.
    assert!((s.force_n(0.1, 0.5) - (1.3 * 3000.0 + 0.7 * 2000.0 * 0.5)).abs() < 1e-9);
    // A softer spring sags more and has less travel to the bump stop.
    assert!((s.static_compression_m(load) - load / (1.3 * 30_000.0)).abs() < 1e-12);
    assert!((base.travel_to_bump_m(load) - 0.05).abs() < 1e-12);
}

#[test]
fn leaf_spring_static_ride_is_near_77_mm() {
    // REFERENCE section 5: the unladen van's rear leaf sits near 77 mm; by hand, 3008 N on the
    // 39.1 N/mm first stage gives 76.9 mm.
    let s = Spring::from_spec(
        "rear.spring",
        &SpringSpec::Table {
            compression_m: vec![0.0, 0.05, 0.1, 0.15, 0.2],
            force_n: vec![0.0, 1955.0, 3910.0, 6660.0, 10660.0],
        },
    )
    .unwrap();
    let load = 0.5 * 1316.6 * 1.1508 / (1.1508 + 1.3211) * 9.80665;
    let x = s.compression_for_force_m(load);
    assert!((x - 0.077).abs() < 0.002, "static compression {x}");
    assert!((s.force_n(x) - load).abs() < 1e-6);
}

#[test]
fn levenberg_marquardt_recovers_eq_16_parameters_from_exact_data() {
    // Data generated from known (A, k, B, q): the fit must return them (R^2 = 1).
    let (a, k, b, q) = (-600.0, 2.0, 650.0, 0.8);
    let v: Vec<f64> = (0..31).map(|i| -1.0 + 0.1 * i as f64).collect();
    let f: Vec<f64> = v.iter().map(|&x| a * (-k * x).exp() + b * (q * x).exp()).collect();
    let fit = fit_exponential_damper(&v, &f).unwrap();
    assert!(fit.r_squared > 1.0 - 1e-10, "R^2 {}", fit.r_squared);
    assert!(fit.max_abs_error_n < 1e-3, "max error {}", fit.max_abs_error_n);
    for (x, y) in v.iter().zip(&f) {
        assert!((fit.force_n(*x) - y).abs() < 1e-3);
    }
}

#[test]
fn eq_16_fit_of_the_reference_damper_reports_its_quality() {
    // The REFERENCE front damper is digressive on both sides, a shape two exponentials follow
    // only roughly: the fit is still the least-squares optimum and says how good it is.
    let v = [-1.0, -0.5, -0.25, -0.1, 0.0, 0.1, 0.25, 0.5, 1.0, 1.5, 2.0];
    let f = [-1000.0, -700.0, -450.0, -220.0, 0.0, 350.0, 750.0, 1300.0, 2200.0, 2900.0, 3500.0];
    let fit = fit_exponential_damper(&v, &f).unwrap();
    let sse: f64 = v.iter().zip(&f).map(|(x, y)| (fit.force_n(*x) - y).powi(2)).sum();
    assert!((fit.rms_error_n - (sse / 11.0).sqrt()).abs() < 1e-9);
    assert!(fit.r_squared > 0.95 && fit.r_squared <= 1.0, "R^2 {}", fit.r_squared);
    // No small perturbation of the parameters fits better (a local least-squares minimum).
    for (da, dk, db, dq) in [(1.0, 0.0, 0.0, 0.0), (0.0, 1e-3, 0.0, 0.0), (0.0, 0.0, 1.0, 0.0), (0.0, 0.0, 0.0, 1e-3)] {
        for sgn in [-1.0, 1.0] {
            let g = ExponentialFit {
                a_n: fit.a_n + sgn * da,
                k_s_per_m: fit.k_s_per_m + sgn * dk,
                b_n: fit.b_n + sgn * db,
                q_s_per_m: fit.q_s_per_m + sgn * dq,
                ..fit.clone()
            };
            let s2: f64 = v.iter().zip(&f).map(|(x, y)| (g.force_n(*x) - y).powi(2)).sum();
            assert!(s2 >= sse * (1.0 - 1e-9), "perturbation improves the fit: {s2} < {sse}");
        }
    }
}
