//! Speed of the lumped-to-full-vehicle transfer map (target: both axles' maps
//! of the robust default study, 18 cases, within 120 s on 2 cores): a 7 x 7 map of each axle on
//! the van over 3 cases (ISO 8608 class C, road seeds 1-3, 72 km/h, 10 s after a 1 s transient),
//! around the lumped optimum of the same road, and the time extrapolated to 18 cases x 2 axles.
//! Run with `cargo bench --bench transfer`; it also prints the maps and writes `transfer.csv` and
//! the figures into `$TMPDIR/ridelab-transfer-bench`.

use ridelab::foundation::curves::Design;
use ridelab::foundation::progress::Progress;
use ridelab::foundation::road::{RoadClass, RoadSpec, Spectrum};
use ridelab::foundation::vehicle::Vehicle;
use ridelab::report::transfer::{transfer_paragraph, write_transfer};
use ridelab::seed::objective::{Model, Objective, Problem};
use ridelab::seed::optimise::optimise;
use ridelab::verification::procedure::transfer::{MapSpec, TransferCase, TransferSettings, transfer_map};
use std::path::Path;
use std::time::Instant;

const CASES: usize = 3;
const N: usize = 7;

fn road(seed: u64) -> RoadSpec {
    RoadSpec::new(Spectrum::Iso8608 { class: RoadClass::C }, 250.0, 0.02, seed)
}

fn main() {
    let vehicle = Vehicle::load(Path::new("vehicles/van.toml")).expect("van loads");
    let threads = rayon::current_num_threads();
    println!(
        "machine: {} logical cores (rayon threads: {threads})",
        std::thread::available_parallelism().map_or(0, |n| n.get())
    );
    let (speed, duration, transient) = (20.0, 11.0, 1.0);
    // The lumped optimum of each axle on case 1's road (the seed's chain: SLSQP from 1, 1).
    let mut optimum = Design::default();
    let mut lumped_base = Vec::new();
    for model in [Model::Quarter, Model::Half] {
        let mut p = Problem::default_for(model);
        p.road = road(1);
        p.speed_m_s = speed;
        p.duration_s = duration;
        p.transient_s = transient;
        let obj = Objective::new(&vehicle, p).expect("objective builds");
        let opt = optimise(&obj, 100, &|_| {}).expect("optimises");
        let axle = model.default_axle();
        optimum = optimum.with(axle, opt.best.scales);
        lumped_base.push((axle, model, obj.base, opt.best));
    }
    let cases: Vec<TransferCase> = (1..=CASES as u64)
        .map(|seed| TransferCase {
            name: format!("C-72-s{seed}"),
            vehicle: vehicle.clone(),
            road: road(seed),
            speed_m_s: speed,
            duration_s: duration,
            transient_s: transient,
            weight: 1.0,
        })
        .collect();
    let progress = Progress::on_terminal();
    let full = ridelab::verification::full_vehicle::FullVehicle::load(&cases[0].vehicle).expect("URDF and tyre load");
    let mut maps = Vec::new();
    let mut total_s = 0.0;
    for (axle, model, base, best) in &lumped_base {
        let centre = best.scales;
        let start = Instant::now();
        let spec =
            MapSpec { axle: *axle, centre, half_span: (0.3, 0.6), n: N, settings: TransferSettings::for_model(*model) };
        let map = transfer_map(&full, &cases, &optimum, &spec, &progress).expect("map runs");
        let wall = start.elapsed().as_secs_f64();
        total_s += wall;
        let rides = (map.cells.len() + usize::from(map.lumped_cell.is_none()) + 1) * CASES;
        println!(
            "{} map {N} x {N} over {CASES} cases: {wall:.1} s ({rides} rides of {duration} s, {:.0} ms a ride per thread)",
            axle.name(),
            wall * threads as f64 / rides as f64 * 1e3
        );
        println!(
            "  lumped base (case 1): a_w {:.4} m/s^2, tyre-load range {:.1} N, roll {:.5} rad; lumped optimum {:?} objective {:.4}",
            base.body_accel_wrms_m_s2, base.tyre_force_range_n, base.roll_rms_rad, best.scales, best.objective
        );
        let b = &map.base[0];
        println!(
            "  full-vehicle base (case 1): a_w {:.4} m/s^2, tyre-load range {:.1} N, roll {:.5} rad",
            b.body_accel_wrms_m_s2, b.tyre_force_range_n, b.roll_rms_rad
        );
        print!("  damper \\ spring");
        for s in &map.spring {
            print!(" {s:>7.3}");
        }
        println!();
        for (r, d) in map.damper.iter().enumerate() {
            print!("  {d:>15.3}");
            for c in 0..map.spring.len() {
                print!(" {:>7.4}", map.cells[r * map.spring.len() + c].objective);
            }
            println!();
        }
        maps.push(map);
    }
    println!("extrapolated to 18 cases x 2 axles: {:.0} s (target 120 s on 2 cores)", total_s / CASES as f64 * 18.0);
    println!("{}", transfer_paragraph(&maps));
    let dir = std::env::temp_dir().join("ridelab-transfer-bench");
    std::fs::create_dir_all(&dir).expect("output folder");
    write_transfer(&dir, &maps).expect("writes");
    println!("wrote {}", dir.display());
}
