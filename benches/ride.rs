//! Speed of the optimisation step (issue targets in brackets): one quarter-car objective
//! evaluation (<= 0.5 ms), a whole SLSQP run (<= 100 ms), a 41 x 41 grid (<= 2 s on 2 cores),
//! the half car (within 2x the quarter car). Run with `cargo bench --bench ride`.
//!
//! A plain harness: each figure is the median of repeated timings.

use ridelab::foundation::characteristic::Scales;
use ridelab::foundation::signal::iso2631::{FrequencyWeighter, Weighting};
use ridelab::foundation::vehicle::Vehicle;
use ridelab::seed::lumped::Integrator;
use ridelab::seed::objective::{Model, Objective, Problem};
use ridelab::seed::optimise::{grid, optimise};
use std::hint::black_box;
use std::path::Path;
use std::time::Instant;

fn median_s(mut f: impl FnMut(), repeats: usize) -> f64 {
    f();
    let mut t: Vec<f64> = (0..repeats)
        .map(|_| {
            let s = Instant::now();
            f();
            s.elapsed().as_secs_f64()
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[t.len() / 2]
}

fn main() {
    let vehicle = Vehicle::load(Path::new("vehicles/van.toml")).expect("van loads");
    println!(
        "machine: {} logical cores (rayon threads: {})",
        std::thread::available_parallelism().map_or(0, |n| n.get()),
        rayon::current_num_threads()
    );
    let mut eval_ms = [0.0; 2];
    for (k, model) in [Model::Quarter, Model::Half].into_iter().enumerate() {
        let obj = Objective::new(&vehicle, Problem::default_for(model)).expect("objective builds");
        let mut ws = obj.workspace();
        let scales = Scales { spring: 1.1, damper: 0.9 };
        let t_sim = median_s(
            || {
                black_box(obj.response(black_box(scales)));
            },
            200,
        );
        let t_eval = median_s(
            || {
                black_box(obj.evaluate(black_box(scales), &mut ws));
            },
            200,
        );
        let four = [
            scales,
            Scales { spring: 0.9, damper: 1.1 },
            Scales { spring: 1.2, damper: 0.7 },
            Scales { spring: 0.8, damper: 1.3 },
        ];
        let t_batch = median_s(
            || {
                black_box(obj.evaluate_many(black_box(&four), &mut ws));
            },
            100,
        ) / 4.0;
        eval_ms[k] = t_eval * 1e3;
        let t_opt = median_s(
            || {
                black_box(optimise(&obj, 100, &|_| {}).expect("runs"));
            },
            10,
        );
        let t_grid = median_s(
            || {
                black_box(grid(&obj, 41, &|| {}).expect("runs"));
            },
            3,
        );
        // The cross-check integrator on the same problem.
        let mut rk4 = Problem::default_for(model);
        rk4.integrator = Integrator::RungeKutta4;
        let obj_rk4 = Objective::new(&vehicle, rk4).expect("objective builds");
        let t_eval_rk4 = median_s(
            || {
                black_box(obj_rk4.evaluate(black_box(scales), &mut ws));
            },
            100,
        );
        println!(
            "{:>7} car: simulation {:.3} ms, objective evaluation (10 s at 1 kHz + Wk weighting) {:.3} ms single ({:.3} ms with RK4), {:.3} ms per design in a batch of 4 (evaluate_many), SLSQP run {:.1} ms, 41 x 41 grid {:.3} s",
            model.name(),
            t_sim * 1e3,
            t_eval * 1e3,
            t_eval_rk4 * 1e3,
            t_batch * 1e3,
            t_opt * 1e3,
            t_grid
        );
    }
    println!("half car / quarter car evaluation time: {:.2}", eval_ms[1] / eval_ms[0]);
    // The ISO 2631-1 Wk weighting of one objective's record (9 000 samples at 1 kHz).
    let n = 9_000;
    let mut weighter = FrequencyWeighter::new(Weighting::Wk, n, 1000.0);
    let x: Vec<f64> = (0..n).map(|i| (0.37 * i as f64).sin() + 0.5 * (2.1 * i as f64).cos()).collect();
    let mut y = vec![0.0; n];
    let t_apply = median_s(|| weighter.apply(black_box(&x), &mut y), 200);
    let t_rms = median_s(
        || {
            black_box(weighter.weighted_rms(black_box(&x)));
        },
        200,
    );
    println!(
        "Wk weighting of 9000 samples: {:.1} us weighted record (FFT, inverse FFT), {:.1} us weighted RMS (Parseval)",
        t_apply * 1e6,
        t_rms * 1e6
    );
}
