//! Lumped models (seed eqs 1-8) against independent references: the analytic transfer function
//! of the linear quarter car, static equilibrium, energy dissipation, and symmetry.

use ridelab::foundation::characteristic::Strut;
use ridelab::foundation::characteristic::{DamperSpec, SpringSpec, StrutSpec};
use ridelab::foundation::vehicle::{AxlePosition, GRAVITY_M_S2, Vehicle};
use ridelab::seed::lumped::{HalfCar, Integrator, LumpedModel, QuarterCar, RoadInput, RoadSample, VerticalTyre};
use std::f64::consts::PI;
use std::path::Path;

/// Both integrators: every check below must hold for each.
const INTEGRATORS: [Integrator; 2] = [Integrator::RungeKutta4, Integrator::AdamsBashforth4];

fn van() -> Vehicle {
    Vehicle::load(Path::new("vehicles/van.toml")).expect("the shipped van loads")
}

/// A linear quarter car: m_s 300 kg, m_u 40 kg, k_s 20 kN/m, c_s 1500 N s/m, k_t 200 kN/m,
/// c_t 100 N s/m, no stops.
fn linear_quarter_car() -> QuarterCar {
    let spec = StrutSpec {
        spring: SpringSpec::Linear { rate_n_per_m: 20_000.0 },
        damper: DamperSpec::Linear { coefficient_n_s_per_m: 1500.0 },
        bump_stop: None,
        rebound_stop: None,
    };
    QuarterCar {
        sprung_mass_kg: 300.0,
        unsprung_mass_kg: 40.0,
        strut: Strut::from_spec("strut", &spec, 300.0 * GRAVITY_M_S2).unwrap(),
        tyre: VerticalTyre { stiffness_n_per_m: 200_000.0, damping_n_s_per_m: 100.0 },
    }
}

/// Mechanical energy (J) about equilibrium of [`linear_quarter_car`] in state
/// `[z_s, z_s', z_u, z_u']`: `m_s v_s^2/2 + m_u v_u^2/2 + k_s (z_s - z_u)^2/2 + k_t z_u^2/2`.
fn linear_quarter_car_energy_j(y: &[f64; 4]) -> f64 {
    0.5 * 300.0 * y[1] * y[1]
        + 0.5 * 40.0 * y[3] * y[3]
        + 0.5 * 20_000.0 * (y[0] - y[2]).powi(2)
        + 0.5 * 200_000.0 * y[2] * y[2]
}

/// |s^2 Z_s / Z_r| of the linear quarter car, derived by hand from eqs 1-2:
/// Z_s/Z_r = A T / ((m_s s^2 + A)(m_u s^2 + A + T) - A^2), A = k_s + c_s s, T = k_t + c_t s.
fn analytic_body_accel_gain(f_hz: f64) -> f64 {
    let w = 2.0 * PI * f_hz;
    // Complex numbers as (re, im).
    let mul = |a: (f64, f64), b: (f64, f64)| (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0);
    let a = (20_000.0, 1500.0 * w);
    let t = (200_000.0, 100.0 * w);
    let ms = (-300.0 * w * w, 0.0);
    let mu = (-40.0 * w * w, 0.0);
    let num = mul(a, t);
    let d1 = (ms.0 + a.0, ms.1 + a.1);
    let d2 = (mu.0 + a.0 + t.0, mu.1 + a.1 + t.1);
    let p = mul(d1, d2);
    let a2 = mul(a, a);
    let den = (p.0 - a2.0, p.1 - a2.1);
    let h = ((num.0 * num.0 + num.1 * num.1) / (den.0 * den.0 + den.1 * den.1)).sqrt();
    w * w * h
}

#[test]
fn linear_quarter_car_matches_analytic_transfer_function_within_1_percent() {
    let qc = linear_quarter_car();
    let amplitude = 0.002;
    for integrator in INTEGRATORS {
        for f_hz in [0.5, 0.8, 1.0, 1.5, 2.0, 3.0, 5.0, 8.0, 10.0, 12.0, 15.0, 20.0, 25.0] {
            let w = 2.0 * PI * f_hz;
            // Settle for 8 s, then measure over a whole number of periods.
            let periods = (4.0 * f_hz).ceil();
            let measure_s = periods / f_hz;
            let duration = 8.0 + measure_s;
            let road =
                RoadInput::from_fn(1e-3, duration, |t| (amplitude * (w * t).sin(), amplitude * w * (w * t).cos()));
            let r = qc.simulate(&road, integrator);
            let start = r.body_accel_m_s2.len() - (measure_s / 1e-3).round() as usize;
            // Fourier coefficient at f of the steady-state part (rectangle rule over whole periods).
            let (mut s, mut c) = (0.0, 0.0);
            for (i, a) in r.body_accel_m_s2[start..].iter().enumerate() {
                let t = (start + i) as f64 * 1e-3;
                s += a * (w * t).sin();
                c += a * (w * t).cos();
            }
            let n = (r.body_accel_m_s2.len() - start) as f64;
            let gain = 2.0 * (s * s + c * c).sqrt() / n / amplitude;
            let expected = analytic_body_accel_gain(f_hz);
            let err = (gain / expected - 1.0).abs();
            assert!(
                err < 0.01,
                "{integrator:?}, {f_hz} Hz: simulated {gain:.4} vs analytic {expected:.4} (1/s^2), error {:.3} %",
                err * 100.0
            );
        }
    }
}

#[test]
fn rest_state_stays_at_rest_on_a_level_road() {
    // Static equilibrium: with preloads from the weight, nothing moves (quarter and half car of
    // the shipped van, nonlinear leaf spring and stops included).
    let v = van();
    let road = RoadInput::from_fn(1e-3, 5.0, |_| (0.0, 0.0));
    for integrator in INTEGRATORS {
        let qc = QuarterCar::from_vehicle(&v, AxlePosition::Front).simulate(&road, integrator);
        let hc = HalfCar::from_vehicle(&v, AxlePosition::Rear).simulate(&road, integrator);
        for r in [&qc, &hc] {
            let max_acc = r.body_accel_m_s2.iter().fold(0.0f64, |m, a| m.max(a.abs()));
            assert!(max_acc < 1e-9, "body acceleration at rest {max_acc}");
            for travel in &r.travel_m {
                assert!(travel.iter().all(|x| x.abs() < 1e-12));
            }
        }
        // Tyre loads carry the corner weight exactly (statics).
        let a = v.axle(AxlePosition::Rear);
        let w = 0.5 * (a.sprung_mass_kg + a.unsprung_mass_kg) * GRAVITY_M_S2;
        assert!((hc.tyre_force_n[0][100] - w).abs() < 1e-6 * w);
        assert!((hc.tyre_force_n[1][100] - w).abs() < 1e-6 * w);
        assert!(hc.roll_rad.iter().all(|p| p.abs() < 1e-12));
    }
}

#[test]
fn damped_free_decay_loses_energy_monotonically() {
    // Mechanical energy about equilibrium of the linear quarter car,
    // E = m_s v_s^2/2 + m_u v_u^2/2 + k_s (z_s - z_u)^2/2 + k_t z_u^2/2, can only fall:
    // dE/dt = -c_s (v_s - v_u)^2 - c_t v_u^2 <= 0.
    let qc = linear_quarter_car();
    let road = RoadInput::from_fn(1e-3, 5.0, |_| (0.0, 0.0));
    for integrator in INTEGRATORS {
        let traj = qc.trajectory([0.05, 0.0, 0.0, 0.0], &road, integrator);
        let e: Vec<f64> = traj.iter().map(linear_quarter_car_energy_j).collect();
        for i in 1..e.len() {
            assert!(
                e[i] <= e[i - 1] * (1.0 + 1e-12),
                "{integrator:?}: energy rose at step {i}: {} -> {}",
                e[i - 1],
                e[i]
            );
        }
        assert!(e[e.len() - 1] < 1e-3 * e[0], "energy decays: {} of {}", e[e.len() - 1], e[0]);
    }
}

#[test]
fn undamped_linear_quarter_car_conserves_energy() {
    // With no damping the same energy is a constant of motion; RK4 at 1 kHz keeps it to 1e-6.
    let mut qc = linear_quarter_car();
    qc.strut = Strut::from_spec(
        "strut",
        &StrutSpec {
            spring: SpringSpec::Linear { rate_n_per_m: 20_000.0 },
            damper: DamperSpec::Linear { coefficient_n_s_per_m: 1e-9 },
            bump_stop: None,
            rebound_stop: None,
        },
        300.0 * GRAVITY_M_S2,
    )
    .unwrap();
    qc.tyre.damping_n_s_per_m = 0.0;
    let road = RoadInput::from_fn(1e-3, 5.0, |_| (0.0, 0.0));
    for integrator in INTEGRATORS {
        let traj = qc.trajectory([0.02, 0.0, 0.0, 0.0], &road, integrator);
        let e0 = linear_quarter_car_energy_j(&traj[0]);
        let worst = traj.iter().map(|y| (linear_quarter_car_energy_j(y) / e0 - 1.0).abs()).fold(0.0, f64::max);
        match integrator {
            // RK4 loses (w h)^6 / 144 of the amplitude per step: ~1e-6 of the energy over 5 s for
            // the 12 Hz wheel hop.
            Integrator::RungeKutta4 => assert!(worst < 3e-6, "RK4: relative energy drift {worst:e}"),
            // Adams-Bashforth 4 is also sixth order in amplitude on an undamped mode, with a
            // larger constant. Its numerical dissipation as an equivalent damping ratio,
            // zeta = drift / (2 w t) with the 12.4 Hz hop over 5 s, must stay far below any real
            // suspension's (the van's hop damping ratio is about 0.3).
            Integrator::AdamsBashforth4 => {
                let zeta = worst / (2.0 * 2.0 * PI * 12.4 * 5.0);
                assert!(zeta < 1e-6, "AB4: relative energy drift {worst:e}, equivalent damping ratio {zeta:e}");
            }
        }
    }
}

#[test]
fn half_car_on_identical_tracks_does_not_roll() {
    // Symmetry: equal left and right inputs excite bounce only.
    let v = van();
    let road = RoadInput::from_fn(1e-3, 3.0, |t| {
        (0.01 * (2.0 * PI * 1.5 * t).sin(), 0.01 * 2.0 * PI * 1.5 * (2.0 * PI * 1.5 * t).cos())
    });
    for integrator in INTEGRATORS {
        let r = HalfCar::from_vehicle(&v, AxlePosition::Rear).simulate(&road, integrator);
        assert!(r.roll_rad.iter().all(|p| p.abs() < 1e-12));
        assert!(r.body_accel_m_s2.iter().any(|a| a.abs() > 0.1));
        for i in 0..r.tyre_force_n[0].len() {
            assert!((r.tyre_force_n[0][i] - r.tyre_force_n[1][i]).abs() < 1e-6);
        }
    }
}

#[test]
fn half_car_roll_mode_matches_its_linear_frequency() {
    // Body roll on an axle held level by stiff tyres: for small motion the body-roll natural
    // frequency of the linearised model is sqrt(K_roll / I_xx) / 2 pi with
    // K_roll = k s^2 / 2 + K_bar (springs at +-s/2); the axle's own roll mode is far above it.
    let v = van();
    let hc = HalfCar::from_vehicle(&v, AxlePosition::Rear);
    let (x0, _) = hc.static_deflections_m();
    let k = hc.strut.spring.rate_n_per_m(x0);
    let k_roll = k * hc.spring_track_m.powi(2) / 2.0 + hc.antiroll_n_m_per_rad;
    // Coupled two-mass roll system (body on springs+bar, axle on springs+bar+tyres).
    let k_t = hc.tyre.stiffness_n_per_m * hc.track_m.powi(2) / 2.0;
    let (i_s, i_u) = (hc.sprung_roll_kg_m2, hc.unsprung_roll_kg_m2);
    let tr = k_roll / i_s + (k_roll + k_t) / i_u;
    let det = k_roll * k_t / (i_s * i_u);
    let w2 = (tr - (tr * tr - 4.0 * det).sqrt()) / 2.0;
    let f_expected = w2.sqrt() / (2.0 * PI);
    // Free roll decay without damping: count zero crossings of the roll angle.
    let mut undamped = hc.clone();
    undamped.strut.scales.damper = 1e-9;
    undamped.tyre.damping_n_s_per_m = 0.0;
    // Excite by a short antisymmetric road pulse.
    let mut road = RoadInput::from_fn(1e-3, 10.0, |_| (0.0, 0.0));
    for (j, sample) in road.samples.iter_mut().enumerate() {
        let t = j as f64 * 0.5e-3;
        let (z, zd) =
            if t < 0.1 { (0.002 * (PI * t / 0.1).sin(), 0.002 * PI / 0.1 * (PI * t / 0.1).cos()) } else { (0.0, 0.0) };
        *sample = RoadSample { z_left_m: z, zdot_left_m_s: zd, z_right_m: -z, zdot_right_m_s: -zd };
    }
    for integrator in INTEGRATORS {
        let r = undamped.simulate(&road, integrator);
        let roll = &r.roll_rad[1000..];
        let crossings: Vec<usize> = (1..roll.len()).filter(|&i| roll[i - 1] < 0.0 && roll[i] >= 0.0).collect();
        let f_measured = (crossings.len() - 1) as f64 / ((crossings[crossings.len() - 1] - crossings[0]) as f64 * 1e-3);
        assert!(
            (f_measured / f_expected - 1.0).abs() < 0.03,
            "{integrator:?}: roll frequency {f_measured:.3} Hz vs linear {f_expected:.3} Hz"
        );
    }
}
