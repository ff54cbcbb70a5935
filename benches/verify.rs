//! Speed of `ridelab verify` as it runs by default (issue target: 30 s on the 2-core machine):
//! the ride test, the ISO 3888-1 lane change, the NHTSA fishhook's tip-up series and the FMVSS 126
//! sine-with-dwell series (their delta_0.3g from SIS runs) with default and optimised curves, in
//! two load cases (`kerb + driver` and `full payload`), the rough-road manoeuvres on 5 road
//! realisations each, the fishhook and FMVSS 126 with ESC on and again with ESC off; then one
//! load case on one realisation, and writing the Rerun recording of the two load cases (target:
//! no more than 20 % of the runs). Run with `cargo bench --bench verify`.

use ridelab::foundation::characteristic::Scales;
use ridelab::foundation::curves::{AxleCurves, CurvesFile};
use ridelab::foundation::vehicle::Vehicle;
use ridelab::verification::procedure::compare::{
    DEFAULT_REALISATIONS, compare_load_cases, default_load_cases, default_manoeuvres, load_case_vehicles,
};
use std::path::Path;
use std::time::Instant;

/// CPU time of this process so far, user + system, over all threads (s).
fn cpu_s() -> f64 {
    // SAFETY: getrusage writes one plain struct the call owns.
    let mut u: libc::rusage = unsafe { std::mem::zeroed() };
    unsafe { libc::getrusage(libc::RUSAGE_SELF, &mut u) };
    let tv = |t: libc::timeval| t.tv_sec as f64 + 1e-6 * t.tv_usec as f64;
    tv(u.ru_utime) + tv(u.ru_stime)
}

/// Median of `n` wall-clock timings of `f` and the median CPU time (all threads) of the same
/// calls (s): on a machine shared with other work the wall time includes waiting for a core; the
/// CPU time over the cores is what an idle machine needs at least.
fn median(n: usize, mut f: impl FnMut()) -> (f64, f64) {
    let (mut wall, mut cpu): (Vec<f64>, Vec<f64>) = (0..n)
        .map(|_| {
            let (t, c) = (Instant::now(), cpu_s());
            f();
            (t.elapsed().as_secs_f64(), cpu_s() - c)
        })
        .unzip();
    wall.sort_by(f64::total_cmp);
    cpu.sort_by(f64::total_cmp);
    (wall[n / 2], cpu[n / 2])
}

fn main() {
    let v = Vehicle::load(Path::new("vehicles/van.toml")).expect("van loads");
    let mut curves = CurvesFile { vehicle: "vehicles/van.toml".into(), ..Default::default() };
    curves.front = Some(AxleCurves::new("quarter", &v.spec.front, Scales { spring: 0.834, damper: 0.595 }, 2.0, 1.84));
    curves.rear = Some(AxleCurves::new("half", &v.spec.rear, Scales { spring: 0.643, damper: 0.672 }, 3.0, 2.89));
    let files = default_manoeuvres();
    let names = default_load_cases(&v);
    assert_eq!(names, ["kerb + driver", "full payload"]);
    let cases = load_case_vehicles(&v, &names).expect("load cases");
    let model = ridelab::verification::full_vehicle::FullVehicle::load(&v).expect("URDF and tyre load");
    let runs = 3;
    let (full, full_cpu) = median(runs, || {
        let c = compare_load_cases(&model, &cases, &curves, &files, DEFAULT_REALISATIONS).expect("runs");
        std::hint::black_box(c);
    });
    println!(
        "verify in {} load cases ({}), {DEFAULT_REALISATIONS} road realisations of the two rough-road manoeuvres, the fishhook and FMVSS 126 series with ESC on and off (both designs, with their SIS runs): median {full:.3} s of {runs}, CPU {full_cpu:.3} s over all threads",
        names.len(),
        names.join(", ")
    );
    let (one, one_cpu) = median(runs, || {
        let c = compare_load_cases(&model, &cases[..1], &curves, &files, 1).expect("runs");
        std::hint::black_box(c);
    });
    println!(
        "verify in one load case ({}), one realisation: median {one:.3} s of {runs}, CPU {one_cpu:.3} s",
        names[0]
    );
    let c = compare_load_cases(&model, &cases, &curves, &files, 1).expect("runs");
    let dir = std::env::temp_dir().join("ridelab-bench-verify");
    let (rec, _) = median(runs, || {
        ridelab::report::verify::write_case_recording(&dir, &curves, &c).expect("records");
    });
    let size = std::fs::metadata(dir.join("recording.rrd")).map_or(0, |m| m.len());
    println!(
        "writing recording.rrd of the two load cases: median {rec:.3} s of {runs} ({:.0} % of the runs), {:.1} MB",
        100.0 * rec / full,
        size as f64 / 1e6
    );
}
