//! The lumped-to-full-vehicle transfer check: the full vehicle's straight
//! ride over a synthesised road, the seed's objective computed from it, the map's ranks and gap.

use ridelab::foundation::characteristic::Scales;
use ridelab::foundation::curves::Design;
use ridelab::foundation::objective::{Indices, Model, ObjectiveRule};
use ridelab::foundation::progress::Progress;
use ridelab::foundation::road::{RoadClass, RoadSpec, Spectrum};
use ridelab::foundation::vehicle::{AxlePosition, GRAVITY_M_S2, Vehicle};
use ridelab::report::transfer::transfer_csv;
use ridelab::seed::objective::{Objective, Problem};
use ridelab::verification::full_vehicle::FullVehicle;
use ridelab::verification::procedure::ride::straight_ride;
use ridelab::verification::procedure::transfer::{
    MapSpec, RoadHolding, TransferCase, TransferCell, TransferMap, TransferSettings, map_axis, transfer_map,
};
use std::path::Path;

fn van() -> Vehicle {
    Vehicle::load(Path::new("vehicles/van.toml")).expect("van loads")
}

fn full(v: &Vehicle) -> FullVehicle {
    FullVehicle::load(v).expect("the full vehicle loads")
}

fn class_c(seed: u64) -> RoadSpec {
    RoadSpec::new(Spectrum::Iso8608 { class: RoadClass::C }, 120.0, 0.02, seed)
}

/// Both axles at `front` and `rear` scales.
fn design(front: Scales, rear: Scales) -> Design {
    Design { front, rear }
}

#[test]
fn straight_ride_carries_the_lever_rule_statics_at_constant_speed() {
    let v = van();
    let r = straight_ride(&full(&v), &Design::default(), &class_c(3), 20.0, 5.0, 1.0).expect("rides");
    assert_eq!(r.len(), 4000);
    // Statics by hand: the sprung mass split by the CoG position, plus the unsprung mass.
    let s = &v.spec;
    let l = s.geometry.cg_to_front_axle_m + s.geometry.cg_to_rear_axle_m;
    let front =
        0.5 * (s.mass.sprung_kg * s.geometry.cg_to_rear_axle_m / l + s.mass.unsprung_front_axle_kg) * GRAVITY_M_S2;
    let rear =
        0.5 * (s.mass.sprung_kg * s.geometry.cg_to_front_axle_m / l + s.mass.unsprung_rear_axle_kg) * GRAVITY_M_S2;
    for (k, want) in [front, front, rear, rear].into_iter().enumerate() {
        assert!((r.static_tyre_load_n[k] - want).abs() < 1e-9 * want, "static {k}");
    }
    // Over the rough road the mean loads stay at the statics (drag and drive shift a little from
    // front to rear); their sum is the weight.
    let mean = r.mean_tyre_load_n();
    for (k, (m, s)) in mean.iter().zip(&r.static_tyre_load_n).enumerate() {
        assert!((m / s - 1.0).abs() < 0.03, "corner {k}: mean {m:.1} N against static {s:.1} N");
    }
    let weight = s.mass.total_kg * GRAVITY_M_S2;
    let sum: f64 = mean.iter().sum();
    assert!((sum / weight - 1.0).abs() < 0.005, "mean loads {sum:.1} N against the weight {weight:.1} N");
    // The speed is held: within 1 % of 20 m/s throughout.
    for (i, &u) in r.speed_m_s.iter().enumerate() {
        assert!((u - 20.0).abs() < 0.2, "speed {u} m/s at sample {i}");
    }
    // The van rides: the body moves, the wheels stay on the road and the roll stays small.
    for a in &r.axle_accel_m_s2 {
        let rms = (a.iter().map(|x| x * x).sum::<f64>() / a.len() as f64).sqrt();
        assert!(rms > 0.1 && rms < 3.0, "body acceleration RMS {rms} m/s^2");
    }
    assert!(r.tyre_load_n.iter().flatten().all(|&f| f > 0.0), "a wheel lifted on a class C road at 72 km/h");
    assert!(r.roll_rad.iter().all(|x| x.abs() < 2f64.to_radians()));
}

fn one_case(seed: u64, duration_s: f64) -> TransferCase {
    TransferCase {
        name: format!("C-72-s{seed}"),
        vehicle: van(),
        road: class_c(seed),
        speed_m_s: 20.0,
        duration_s,
        transient_s: 1.0,
        weight: 1.0,
    }
}

#[test]
fn base_design_normalises_to_the_weights_and_the_map_repeats_byte_for_byte() {
    let optimum = design(Scales { spring: 0.9, damper: 0.8 }, Scales::default());
    let cases = [one_case(5, 3.0)];
    let mut settings = TransferSettings::for_model(Model::Half);
    settings.rule.road_holding = RoadHolding::DynamicLoadCoefficient;
    let spec = MapSpec { axle: AxlePosition::Rear, centre: Scales::default(), half_span: (0.2, 0.4), n: 3, settings };
    let full = ridelab::verification::full_vehicle::FullVehicle::load(&cases[0].vehicle).unwrap();
    let run = || transfer_map(&full, &cases, &optimum, &spec, &Progress::hidden()).expect("maps");
    let a = run();
    // The grid is centred on the lumped optimum (the rear's 1, 1), which is the base design:
    // its objective is the sum of the three weights, exactly.
    assert_eq!(a.lumped_cell, Some(4));
    assert_eq!(a.lumped.objective, 3.0);
    assert_eq!(a.cells[4].objective, 3.0);
    assert_eq!(a.spring, vec![0.8, 1.0, 1.2]);
    assert!(a.cells.iter().all(|c| c.objective.is_finite() && c.failure.is_none()));
    // The map is smooth enough to have a spread, and the rank agrees with the cells.
    let below = a.cells.iter().filter(|c| c.objective < 3.0).count();
    assert_eq!(a.lumped_rank, below + 1);
    let b = run();
    assert_eq!(transfer_csv(&[a]), transfer_csv(&[b]));
}

fn cell(spring: f64, damper: f64, objective: f64) -> TransferCell {
    let i = Indices { body_accel_wrms_m_s2: objective, tyre_force_range_n: 1.0, ..Indices::ZERO };
    TransferCell { scales: Scales { spring, damper }, objective, indices: vec![i], failure: None }
}

#[test]
fn rank_and_gap_on_a_hand_made_map() {
    // A 3 x 3 map, rows damper 0.5, 1, 1.5, columns spring 0.8, 1, 1.2; the lumped optimum is the
    // centre (objective 2.0), three cells are better, the best at spring 1.2, damper 0.5.
    let values = [[2.5, 1.9, 1.5], [2.2, 2.0, 1.8], [3.0, 2.0, 2.6]];
    let (spring, damper) = (vec![0.8, 1.0, 1.2], vec![0.5, 1.0, 1.5]);
    let mut cells: Vec<TransferCell> = Vec::new();
    for (r, d) in damper.iter().enumerate() {
        for (c, s) in spring.iter().enumerate() {
            cells.push(cell(*s, *d, values[r][c]));
        }
    }
    cells[8].objective = f64::INFINITY;
    cells[8].failure = Some("guard".into());
    let lumped = cells[4].clone();
    let base = vec![Indices::UNIT];
    let m = TransferMap::new(
        AxlePosition::Front,
        TransferSettings::for_model(Model::Quarter),
        vec!["hand".into()],
        spring,
        damper,
        cells,
        base,
        lumped,
    );
    assert_eq!(m.best, 2);
    assert_eq!(m.lumped_cell, Some(4));
    assert_eq!(m.lumped_rank, 4);
    let gap = m.gap();
    assert!((gap.spring - 0.2).abs() < 1e-12 && (gap.damper + 0.5).abs() < 1e-12, "{gap:?}");
    // Ties share a rank; the failed cell ranks last.
    assert_eq!(m.ranks(), vec![7, 3, 1, 6, 4, 2, 8, 4, 9]);
    let csv = transfer_csv(&[m]);
    assert!(csv.lines().nth(3).expect("row").ends_with(",1,0,1,"), "{csv}");
    assert!(csv.lines().nth(9).expect("row").ends_with(",9,0,0,guard"), "{csv}");
}

#[test]
fn map_axes_stay_in_the_bounds_and_keep_the_centre() {
    assert_eq!(map_axis(1.0, 0.3, 7, (0.5, 2.0))[3], 1.0);
    let low = map_axis(0.6, 0.3, 7, (0.5, 2.0));
    assert!((low[0] - 0.5).abs() < 1e-12 && (low[6] - 1.1).abs() < 1e-12, "{low:?}");
    let wide = map_axis(1.0, 5.0, 3, (0.3, 3.0));
    assert!(wide.iter().zip([0.3, 1.65, 3.0]).all(|(a, b)| (a - b).abs() < 1e-12), "{wide:?}");
}

#[test]
#[ignore = "timing probe"]
fn probe_ride_time() {
    let v = van();
    let c = Design::default();
    for dx in [0.02, 0.05] {
        let mut road = class_c(1);
        road.length_m = 250.0;
        road.dx_m = dx;
        let t = std::time::Instant::now();
        let r = straight_ride(&full(&v), &c, &road, 20.0, 11.0, 1.0).expect("rides");
        println!("dx {dx}: {:.3} s for {} samples", t.elapsed().as_secs_f64(), r.len());
    }
    let m = ridelab::verification::manoeuvre::Manoeuvre::load(Path::new("manoeuvres/ride.toml")).unwrap();
    let t = std::time::Instant::now();
    let _ = ridelab::verification::procedure::run_single(&m, &full(&v)).unwrap();
    println!("ride.toml 61 s: {:.3} s", t.elapsed().as_secs_f64());
}

#[test]
fn the_lumped_and_full_vehicle_objectives_score_the_same_indices_alike() {
    // One set of indices and a base, scored by the lumped objective (`Objective::combine_case`)
    // and by the full-vehicle map's rule (`TransferSettings::rule`, as the study builds it from
    // the lumped problem), for both models on both axles (the half car on the front axle is
    // `optimise half --axle front`, where the two halves once disagreed about roll). The
    // reference is eqs 21-22 by hand: w1 a/a0 + w2 R/R0 (+ w3 r/r0 on the half car only).
    let v = van();
    let i = Indices {
        body_accel_wrms_m_s2: 1.2,
        tyre_force_range_n: 900.0,
        roll_rms_rad: 0.004,
        dynamic_load_coefficient: 0.11,
    };
    let base = Indices {
        body_accel_wrms_m_s2: 1.5,
        tyre_force_range_n: 1000.0,
        roll_rms_rad: 0.005,
        dynamic_load_coefficient: 0.1,
    };
    let weights = [1.0, 2.0, 0.5];
    for model in [Model::Quarter, Model::Half] {
        for axle in [AxlePosition::Front, AxlePosition::Rear] {
            for holding in [RoadHolding::TyreForceRange, RoadHolding::DynamicLoadCoefficient] {
                let mut p = Problem::default_for(model);
                p.axle = axle;
                p.weights = weights;
                p.road_holding = holding;
                p.duration_s = 3.0;
                let lumped = Objective::new(&v, p.clone()).expect("objective builds");
                let full = TransferSettings { rule: p.rule(), ..TransferSettings::for_model(model) };
                let (rh, rh0) = match holding {
                    RoadHolding::TyreForceRange => (900.0, 1000.0),
                    RoadHolding::DynamicLoadCoefficient => (0.11, 0.1),
                };
                let mut by_hand = 1.0 * 1.2 / 1.5 + 2.0 * rh / rh0;
                if model == Model::Half {
                    by_hand += 0.5 * 0.004 / 0.005;
                }
                let (a, b) = (lumped.combine_case(&i, &base), full.rule.case_objective(&i, &base));
                assert_eq!(a, b, "{model:?} on the {axle:?} axle, {holding:?}: lumped {a} against full vehicle {b}");
                assert!(
                    (a - by_hand).abs() < 1e-12,
                    "{model:?} {axle:?} {holding:?}: {a} against eqs 21-22 by hand {by_hand}"
                );
                assert_eq!(full.rule.case_objective(&base, &base), if model == Model::Half { 3.5 } else { 3.0 });
            }
        }
    }
    // The rule is the problem's: roll counts by model, never by axle.
    let rule = |model| ObjectiveRule { model, weights, road_holding: RoadHolding::TyreForceRange, normalise: true };
    assert_eq!(rule(Model::Half).terms().count(), 3);
    assert_eq!(rule(Model::Quarter).terms().count(), 2);
}
