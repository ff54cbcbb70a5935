//! The rapier3d full vehicle against independent references: statics (sum of tyre loads = m g,
//! axle split from the CoG position), the linearised ride model, and rest states.

use crate::common;

use ridelab::foundation::road::RoadSurface;
use ridelab::foundation::vehicle::{GRAVITY_M_S2, Vehicle};
use ridelab::verification::full_vehicle::FullVehicle;
use ridelab::verification::sim::{Inputs, SimOptions, Simulation, StartPose};
use std::path::Path;
use std::sync::Arc;

fn van() -> Vehicle {
    Vehicle::load(Path::new("vehicles/van.toml")).expect("van loads")
}

fn at_rest(v: &Vehicle) -> Simulation {
    let start = StartPose { x_m: 20.0, y_m: 0.0, yaw_rad: 0.0, speed_m_s: 0.0 };
    let full = FullVehicle::load(v).unwrap();
    Simulation::new(&full, Arc::new(RoadSurface::flat(100.0, 10.0)), start, SimOptions::default()).expect("builds")
}

#[test]
fn statics_sum_of_tyre_loads_is_the_weight_and_the_split_follows_the_cog() {
    let v = van();
    let mut sim = at_rest(&v);
    let z0 = sim.state().position_m[2];
    // Static equilibrium start: chassis vertical acceleration below 0.05 m/s^2 over the first step.
    sim.step(&Inputs::default()).unwrap();
    let a0 = sim.state().acceleration_body_m_s2;
    assert!(a0[2].abs() < 0.05, "initial vertical acceleration {a0:?}");
    for _ in 0..2000 {
        sim.step(&Inputs::default()).unwrap();
    }
    let s = sim.state();
    let fz: Vec<f64> = s.corners.iter().map(|c| c.tyre_force_n[2]).collect();
    let total: f64 = fz.iter().sum();
    let m = v.spec.mass.total_kg;
    let w =
        (v.spec.mass.sprung_kg + v.spec.mass.unsprung_front_axle_kg + v.spec.mass.unsprung_rear_axle_kg) * GRAVITY_M_S2;
    assert!((total / w - 1.0).abs() < 0.005, "sum F_z {total} vs m g {w} (m = {m})");
    // Axle split by moments about the axles: front = sprung b/L + unsprung front.
    let g = &v.spec.geometry;
    let l = g.cg_to_front_axle_m + g.cg_to_rear_axle_m;
    let front = (v.spec.mass.sprung_kg * g.cg_to_rear_axle_m / l + v.spec.mass.unsprung_front_axle_kg) * GRAVITY_M_S2;
    assert!(((fz[0] + fz[1]) / front - 1.0).abs() < 0.005, "front axle {} vs statics {front}", fz[0] + fz[1]);
    assert!((fz[0] - fz[1]).abs() < 1e-3 * fz[0], "left/right symmetric");
    // Nothing drops or settles.
    assert!((s.position_m[2] - z0).abs() < 1e-3, "chassis settled by {} m", s.position_m[2] - z0);
}

#[test]
fn bounce_pitch_and_wheel_hop_frequencies_match_the_linearised_model_within_3_percent() {
    // Free vibration of the rapier model (dampers off) against the undamped linear 7-DOF model
    // built independently from the same rates and masses (ridelab::verification::linear).
    let v = van();
    let r = ridelab::verification::inspect::inspect(&v).unwrap();
    for (name, measured) in [
        ("bounce", r.measured.bounce_hz),
        ("pitch", r.measured.pitch_hz),
        ("front_hop_1", r.measured.front_hop_hz),
        ("axle_heave", r.measured.rear_hop_hz),
    ] {
        let linear = r.ride.frequency_hz(name).unwrap();
        assert!((measured / linear - 1.0).abs() < 0.03, "{name}: rapier {measured:.4} Hz vs linear {linear:.4} Hz");
    }
    // Statics in the simulation equal statics by moments (0.5 %).
    for k in 0..4 {
        let (sim, st) = (r.wheel_loads_simulation_n[k], r.wheel_loads_statics_n[k]);
        assert!((sim / st - 1.0).abs() < 0.005, "corner {k}: {sim} vs {st}");
    }
}

#[test]
fn steady_cornering_yaw_rate_gain_matches_the_single_track_model_within_5_percent() {
    // Constant steer at rising speed, lateral acceleration below 0.2 g: yaw-rate gain r / delta
    // against the linear single-track model v / (L + K v^2) from the same axle loads and tyre
    // cornering stiffnesses (Gillespie eq 6-21).
    let v = van();
    let st = common::single_track(&v);
    let full = FullVehicle::load(&v).unwrap();
    let ratio = v.full().unwrap().steering_ratio;
    let handwheel = 20f64.to_radians();
    let delta = handwheel / ratio;
    let l = v.wheelbase_m();
    for speed in [6.0, 10.0, 14.0] {
        let turn = ridelab::verification::inspect::steady_turn(&full, speed, handwheel, 12.0).unwrap();
        let (r, ay, roll) = (turn.yaw_rate_rad_s, turn.lateral_accel_m_s2, turn.roll_rad);
        assert!(ay.abs() < 0.2 * GRAVITY_M_S2, "a_y {ay} above 0.2 g at {speed} m/s");
        let gain = r / delta;
        let expected = st.yaw_rate_gain_per_s(speed);
        // Reported: understeer gradient from delta = L / R + K a_y with R = v / r, and the roll
        // gradient. The rapier model understeers a little more than the single track, chiefly
        // through camber with body roll on the front sliding pillars.
        let k_deg_per_g = ((delta - l * r / speed) / ay * GRAVITY_M_S2).to_degrees();
        let roll_deg_per_g = (roll / ay * GRAVITY_M_S2).to_degrees();
        eprintln!(
            "{speed} m/s: a_y {ay:.3} m/s^2, yaw-rate gain {gain:.4} 1/s (single track {expected:.4}), \
             understeer gradient {k_deg_per_g:.2} deg/g, roll gradient {roll_deg_per_g:.2} deg/g"
        );
        assert!((gain / expected - 1.0).abs() < 0.05, "{speed} m/s: gain {gain:.4} vs single track {expected:.4}");
    }
}

#[test]
fn straight_running_does_not_drift_and_braking_stops_without_jitter() {
    let v = van();
    let start = StartPose { x_m: 5.0, y_m: 0.0, yaw_rad: 0.0, speed_m_s: 20.0 };
    let full = FullVehicle::load(&v).unwrap();
    let mut sim =
        Simulation::new(&full, Arc::new(RoadSurface::flat(400.0, 10.0)), start, SimOptions::default()).unwrap();
    // 5 s coasting straight: the mirrored left/right tyres give no net side force.
    for _ in 0..5000 {
        sim.step(&Inputs::default()).unwrap();
    }
    let s = *sim.state();
    assert!(s.position_m[1].abs() < 0.01, "lateral drift {} m", s.position_m[1]);
    assert!(s.roll_pitch_yaw_rad[2].abs() < 1e-3, "heading drift {} rad", s.roll_pitch_yaw_rad[2]);
    // Full braking to a stop, then held on the brake.
    let mut t_stop = None;
    for i in 0..8000 {
        sim.step(&Inputs { handwheel_rad: 0.0, drive: 0.0, brake: 0.6 }).unwrap();
        if t_stop.is_none() && sim.state().velocity_body_m_s[0] < 0.01 {
            t_stop = Some(i);
        }
    }
    assert!(t_stop.is_some(), "the van stops");
    let mut max_speed: f64 = 0.0;
    let x0 = sim.state().position_m[0];
    for _ in 0..2000 {
        sim.step(&Inputs { handwheel_rad: 0.0, drive: 0.0, brake: 0.6 }).unwrap();
        let v = sim.state().velocity_body_m_s;
        max_speed = max_speed.max((v[0] * v[0] + v[1] * v[1]).sqrt());
    }
    assert!(max_speed < 1e-3, "jitter at standstill: {max_speed} m/s");
    assert!((sim.state().position_m[0] - x0).abs() < 1e-3, "creep at standstill");
    assert!(sim.state().position_m[1].abs() < 0.02, "braking pulled sideways");
}

/// A copy of the van (TOML, URDF, tyre file) in a scratch directory with one replacement made in
/// `file` ("toml" or "urdf").
fn broken_copy(name: &str, file: &str, from: &str, to: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("ridelab-fv-{}-{name}", std::process::id()));
    std::fs::create_dir_all(d.join("tyres")).unwrap();
    for f in ["van.toml", "van.urdf"] {
        let mut text = std::fs::read_to_string(Path::new("vehicles").join(f)).unwrap();
        if f.ends_with(file) {
            assert!(text.contains(from), "{from} not in {f}");
            text = text.replacen(from, to, 1);
        }
        std::fs::write(d.join(f), text).unwrap();
    }
    std::fs::copy("vehicles/tyres/van-pacejka2006.tir", d.join("tyres/van-pacejka2006.tir")).unwrap();
    d.join("van.toml")
}

fn inspect_fails_with(toml: &Path, needles: &[&str]) {
    common::fails_with(&common::ridelab(&["inspect", "--vehicle", toml.to_str().unwrap()]), needles);
}

#[test]
fn bad_full_vehicle_input_gives_clear_errors() {
    // Broken URDF.
    inspect_fails_with(
        &broken_copy("xml", "urdf", "<robot name=\"van\">", "<robot name=\"van\""),
        &["van.urdf", "URDF"],
    );
    // Missing link.
    inspect_fails_with(
        &broken_copy("link", "urdf", "<link name=\"rear_axle\">", "<link name=\"rear_beam\">"),
        &["van.urdf", "rear_axle"],
    );
    // Masses that disagree with the TOML.
    inspect_fails_with(
        &broken_copy("mass", "urdf", "<mass value=\"1316.6000\"/>", "<mass value=\"1500.0\"/>"),
        &["van.urdf", "chassis", "mass.sprung_kg"],
    );
    // Axis that disagrees with the roll-centre height.
    inspect_fails_with(
        &broken_copy("rc", "toml", "front_roll_centre_height_m = 0.10", "front_roll_centre_height_m = 0.30"),
        &["van.urdf", "front_left_suspension", "front_roll_centre_height_m"],
    );
    // Zero stiffness.
    inspect_fails_with(
        &broken_copy("k", "toml", "rate_n_per_m = 33577.0", "rate_n_per_m = 0.0"),
        &["van.toml", "front.spring.rate_n_per_m"],
    );
    // Missing tyre file.
    inspect_fails_with(
        &broken_copy("tir", "toml", "tyres/van-pacejka2006.tir", "tyres/none.tir"),
        &["none.tir", "cannot read"],
    );
    // A lumped-only vehicle file.
    let text = std::fs::read_to_string("vehicles/van.toml").unwrap();
    let cut = &text[..text.find("[full_vehicle]").unwrap()];
    let p = std::env::temp_dir().join(format!("ridelab-fv-{}-lumped.toml", std::process::id()));
    std::fs::write(&p, cut).unwrap();
    inspect_fails_with(&p, &["lumped.toml", "full_vehicle", "missing"]);
}

#[test]
fn the_friction_guard_limit_is_twice_mu_g_and_hard_braking_stays_under_mu_g() {
    // Coulomb's bound: no horizontal acceleration beyond mu_peak g can come from the tyres (drag
    // adds a little at 20 m/s). Full braking from 20 m/s on a flat road must stay under it, and
    // so far under the guard's limit of 2 mu_peak g (mu_peak = PDX1 LMUX = 1.21 for the van's tyre).
    let v = van();
    let start = StartPose { x_m: 5.0, y_m: 0.0, yaw_rad: 0.0, speed_m_s: 20.0 };
    let full = FullVehicle::load(&v).unwrap();
    let mut sim =
        Simulation::new(&full, Arc::new(RoadSurface::flat(400.0, 10.0)), start, SimOptions::default()).unwrap();
    for _ in 0..5000 {
        sim.step(&Inputs { handwheel_rad: 0.0, drive: 0.0, brake: 1.0 }).unwrap();
    }
    let [peak, limit] = sim.friction_guard_m_s2();
    let mu_g = 1.21 * GRAVITY_M_S2;
    assert!((limit - 2.0 * mu_g).abs() < 1e-9, "limit {limit}");
    assert!(peak > 0.5 * GRAVITY_M_S2 && peak <= 1.05 * mu_g, "filtered braking deceleration {peak} m/s^2");
}

#[test]
fn the_van_understeers_through_a_load_degressive_tyre_and_front_compliance_steer() {
    // Issue 9 item 4. The van's tyre (Pacejka 2006 Table A3.1 with LKY 1.88, R0 0.344 m) has a
    // cornering stiffness per unit load that falls with load, and at the static front wheel load
    // it equals the CommonRoad tyre's (the adaptation's aim, within 0.5 %). The single-track
    // understeer gradient is, by hand, K = m_f / C'_f - m_r / C_r with C'_f = 2 C_w / (1 + c C_w)
    // (c: compliance steer per wheel): at least the 1.5 deg/g light commercial vans show.
    let v = van();
    let tyre_file = v.full().unwrap().tyre_spec().unwrap().0.file;
    let tyre = ridelab::verification::tyre::read_tir(&v.resolve(&tyre_file)).unwrap();
    let per_load = |fz: f64| tyre.cornering_stiffness_n_per_rad(fz) / fz;
    let loads = [2000.0, 3000.0, 4000.0, 5000.0, 6000.0];
    assert!(loads.windows(2).all(|w| per_load(w[0]) > per_load(w[1])), "K_y / F_z must fall with load");
    let cr = ridelab::verification::tyre::read_tir(Path::new("vehicles/tyres/commonroad.tir")).unwrap();
    let st = common::single_track(&v);
    let l = v.wheelbase_m();
    let (m, a, b) = (st.mass_kg, st.a_m, st.b_m);
    let (fzf, fzr) = (0.5 * m * b / l * GRAVITY_M_S2, 0.5 * m * a / l * GRAVITY_M_S2);
    let ratio = tyre.cornering_stiffness_n_per_rad(fzf) / cr.cornering_stiffness_n_per_rad(fzf);
    assert!((ratio - 1.0).abs() < 0.005, "front cornering stiffness {ratio} x CommonRoad's");
    let c = 0.40f64.to_radians() / 1000.0;
    let cw = tyre.cornering_stiffness_n_per_rad(fzf);
    let c_front = 2.0 * cw / (1.0 + c * cw);
    let c_rear = 2.0 * tyre.cornering_stiffness_n_per_rad(fzr);
    let by_hand = ((m * b / l) / c_front - (m * a / l) / c_rear) * GRAVITY_M_S2;
    let k = st.understeer_gradient_deg_per_g();
    assert!((k - by_hand.to_degrees()).abs() < 1e-9, "{k} vs {} deg/g", by_hand.to_degrees());
    assert!(k >= 1.5, "linear understeer gradient {k} deg/g");
    // Without the compliance the tyre alone leaves the van nearly neutral (0.10 deg/g).
    let tyre_only = ((m * b / l) / (2.0 * cw) - (m * a / l) / c_rear) * GRAVITY_M_S2;
    assert!(tyre_only.to_degrees() > 0.0 && tyre_only.to_degrees() < 0.3, "{}", tyre_only.to_degrees());
}
