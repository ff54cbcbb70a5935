//! Rerun recordings decode with rerun's own decoder (re_log_encoding) and hold the documented
//! entities (README "Recording layout"): a short run's, and those of `ridelab optimise` (one row
//! per `history.csv` row) and `ridelab grid` (the map equal to `grid.csv`).

use re_chunk::Chunk;
use ridelab::manoeuvre::{ManoeuvreSpec, run};
use ridelab::metrics::compute;
use ridelab::recording::Recording;
use ridelab::vehicle::Vehicle;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::Command;

#[test]
fn recording_decodes_and_holds_the_documented_entities() {
    let file = Path::new("manoeuvres/ride.toml");
    let mut spec = ManoeuvreSpec::load(file).unwrap();
    spec.max_time_s = 1.0;
    let v = Vehicle::load(Path::new("vehicles/van.toml")).unwrap();
    let (course, t) = run(&spec, file, &v).unwrap();
    let m = compute(&v, &course, &t);
    let road = spec.road_surface(1.56);
    let path = std::env::temp_dir().join(format!("ridelab-rec-{}.rrd", std::process::id()));
    let rec = Recording::create(&path, "ridelab test").unwrap();
    rec.log_run("default/ride", &v, &road, (&course, &t, &m), 10).unwrap();
    rec.finish().unwrap();

    let reader = std::io::BufReader::new(std::fs::File::open(&path).unwrap());
    let mut entities = BTreeSet::new();
    let mut rows = 0usize;
    for msg in re_log_encoding::DecoderApp::decode_eager(reader).expect("an rrd file") {
        if let re_log_types::LogMsg::ArrowMsg(_, arrow) = msg.expect("decodes") {
            let chunk = re_chunk::Chunk::from_arrow_msg(&arrow).expect("a chunk");
            entities.insert(chunk.entity_path().to_string());
            if chunk.entity_path().to_string() == "/default/ride/series/roll_deg" {
                rows += chunk.num_rows();
            }
        }
    }
    for e in [
        "/",
        "/default/ride/world/road",
        "/default/ride/world/path",
        "/default/ride/world/chassis",
        "/default/ride/world/chassis/body",
        "/default/ride/world/wheels/fl",
        "/default/ride/world/tyre_forces",
        "/default/ride/series/roll_deg",
        "/default/ride/series/yaw_rate_deg_s",
        "/default/ride/series/tyre_fz_n/rr",
        "/default/ride/series/travel_mm/fl",
        "/default/ride/psd/body_db/fl",
        "/default/ride/psd/wheel_db/rr",
    ] {
        assert!(entities.contains(e), "{e} missing; found {entities:?}");
    }
    // Every 1 kHz sample of the time series is there.
    assert_eq!(rows, t.states.len());
}

// Recordings of `ridelab optimise` and `ridelab grid` (README "Recording layout").

fn ridelab(args: &[&str]) {
    let out = Command::new(env!("CARGO_BIN_EXE_ridelab")).args(args).output().expect("binary runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("ridelab-rec-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The recording's data chunks (the blueprint's left out) and whether it carries a default
/// blueprint.
fn decode(path: &Path) -> (Vec<Chunk>, bool) {
    let reader = std::io::BufReader::new(std::fs::File::open(path).unwrap());
    let (mut chunks, mut blueprint) = (Vec::new(), false);
    for msg in re_log_encoding::DecoderApp::decode_eager(reader).expect("an rrd file") {
        match msg.expect("decodes") {
            re_log_types::LogMsg::ArrowMsg(store, arrow) if store.kind() == re_log_types::StoreKind::Recording => {
                chunks.push(Chunk::from_arrow_msg(&arrow).expect("a chunk"));
            }
            re_log_types::LogMsg::BlueprintActivationCommand(c) => blueprint |= c.make_default,
            _ => {}
        }
    }
    (chunks, blueprint)
}

fn of<'a>(chunks: &'a [Chunk], entity: &str) -> Vec<&'a Chunk> {
    chunks.iter().filter(|c| c.entity_path().to_string() == entity).collect()
}

/// A CSV file's header and rows of numbers.
fn csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(str::to_string).collect();
    (header, lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect())
}

/// The scalars of an entity, in order, with their `timeline` values.
fn scalars(chunks: &[Chunk], entity: &str, timeline: &'static str) -> Vec<(i64, f64)> {
    let component = rerun::Scalars::descriptor_scalars().component;
    let mut v = Vec::new();
    for c in of(chunks, entity) {
        let Some(times) = c.timelines().get(&re_log_types::TimelineName::from(timeline)) else { continue };
        let values: Vec<f64> = c.iter_component::<rerun::components::Scalar>(component).map(|s| s[0].0.0).collect();
        assert_eq!(values.len(), c.num_rows(), "{entity}: one scalar a row");
        v.extend(times.times_raw().iter().copied().zip(values));
    }
    v
}

#[test]
fn optimise_recording_holds_one_row_per_history_row() {
    let d = scratch("optimise");
    ridelab(&["optimise", "quarter", "--vehicle", "vehicles/van.toml", "--out", d.to_str().unwrap()]);
    let (header, rows) = csv(&d.join("history.csv"));
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let iterates: Vec<&Vec<f64>> = rows.iter().filter(|r| r[col("iteration")] > 0.0).collect();
    let trials: Vec<&Vec<f64>> = rows.iter().filter(|r| r[col("iteration")] == 0.0).collect();
    assert!(iterates.len() >= 3 && !trials.is_empty(), "{} iterates, {} trials", iterates.len(), trials.len());

    let (chunks, blueprint) = decode(&d.join("recording.rrd"));
    assert!(blueprint, "a default blueprint");
    let names = [
        "objective",
        "body_accel_wrms_m_s2",
        "tyre_force_range_n",
        "spring_scale",
        "damper_scale",
        "constraint_violation",
    ];
    for name in names {
        // Iterates on both timelines, line-search trials on `evaluation` only, values as in history.csv.
        let it = scalars(&chunks, &format!("/optimise/iterates/{name}"), "evaluation");
        let expected: Vec<(i64, f64)> = iterates.iter().map(|r| (r[col("evaluation")] as i64, r[col(name)])).collect();
        assert_eq!(it, expected, "{name}");
        let by_iteration = scalars(&chunks, &format!("/optimise/iterates/{name}"), "iteration");
        let expected: Vec<(i64, f64)> = iterates.iter().map(|r| (r[col("iteration")] as i64, r[col(name)])).collect();
        assert_eq!(by_iteration, expected, "{name}");
        let tr = scalars(&chunks, &format!("/optimise/trials/{name}"), "evaluation");
        let expected: Vec<(i64, f64)> = trials.iter().map(|r| (r[col("evaluation")] as i64, r[col(name)])).collect();
        assert_eq!(tr, expected, "{name}");
        assert!(scalars(&chunks, &format!("/optimise/trials/{name}"), "iteration").is_empty());
        assert_eq!(it.len() + tr.len(), rows.len());
    }
    // The quarter car has no roll index.
    assert!(of(&chunks, "/optimise/iterates/roll_rms_rad").is_empty());
    // The design over time: one row per history row.
    let current: usize = of(&chunks, "/optimise/current")
        .iter()
        .filter(|c| c.timelines().contains_key(&re_log_types::TimelineName::from("evaluation")))
        .map(|c| c.num_rows())
        .sum();
    assert_eq!(current, rows.len());
    // The path through the iterates and the trials in the (spring scale, damper scale) plane.
    let positions = |entity: &str| -> Vec<[f32; 2]> {
        let component = rerun::Points2D::descriptor_positions().component;
        of(&chunks, entity)
            .iter()
            .flat_map(|c| c.iter_component::<rerun::components::Position2D>(component))
            .flat_map(|s| s.iter().map(|p| [p.x(), p.y()]).collect::<Vec<_>>())
            .collect()
    };
    let plane = |r: &Vec<f64>| [r[col("spring_scale")] as f32, r[col("damper_scale")] as f32];
    assert_eq!(positions("/optimise/path"), iterates.iter().map(|r| plane(r)).collect::<Vec<_>>());
    assert_eq!(positions("/optimise/trial_points"), trials.iter().map(|r| plane(r)).collect::<Vec<_>>());
    for e in ["/optimise/base", "/optimise/best", "/optimise/summary"] {
        assert!(!of(&chunks, e).is_empty(), "{e} missing");
    }

    // Same inputs, same contents (up to rerun's own ids and start time).
    let d2 = scratch("optimise-again");
    ridelab(&["optimise", "quarter", "--vehicle", "vehicles/van.toml", "--out", d2.to_str().unwrap()]);
    let (again, _) = decode(&d2.join("recording.rrd"));
    assert_eq!(chunks.len(), again.len());
    for (a, b) in chunks.iter().zip(&again) {
        if let Err(e) = Chunk::ensure_similar(a, b) {
            panic!("{} differs: {e:#}", a.entity_path());
        }
    }
    // `--no-recording` writes none.
    std::fs::remove_file(d2.join("recording.rrd")).unwrap();
    ridelab(&["optimise", "quarter", "--out", d2.to_str().unwrap(), "--no-recording", "--max-iterations", "2"]);
    assert!(!d2.join("recording.rrd").exists());
}

#[test]
fn grid_recording_holds_the_map() {
    let d = scratch("grid");
    let n = 5;
    ridelab(&["grid", "half", "--n", &n.to_string(), "--out", d.to_str().unwrap()]);
    let (header, rows) = csv(&d.join("grid.csv"));
    assert_eq!(rows.len(), n * n);
    let (chunks, blueprint) = decode(&d.join("recording.rrd"));
    assert!(blueprint, "a default blueprint");
    for name in ["objective", "body_accel_wrms_m_s2", "tyre_force_range_n", "roll_rms_rad", "constraint_violation"] {
        let col = header.iter().position(|h| h == name).unwrap();
        let component = rerun::Tensor::descriptor_data().component;
        let tensors: Vec<rerun::datatypes::TensorData> = of(&chunks, &format!("/grid/{name}"))
            .iter()
            .flat_map(|c| c.iter_component::<rerun::components::TensorData>(component))
            .flat_map(|s| s.iter().map(|t| t.0.clone()).collect::<Vec<_>>())
            .collect();
        assert_eq!(tensors.len(), 1, "{name}");
        let t = &tensors[0];
        assert_eq!(t.shape.to_vec(), vec![n as u64, n as u64]);
        let dims: Vec<String> = t.names.iter().flatten().map(|s| s.to_string()).collect();
        assert_eq!(dims, ["damper_scale", "spring_scale"]);
        let rerun::datatypes::TensorBuffer::F64(values) = &t.buffer else { panic!("{name}: f64 tensor") };
        // Row-major like grid.csv: row i_damper, column i_spring; the same numbers bit for bit.
        assert_eq!(values.to_vec(), rows.iter().map(|r| r[col]).collect::<Vec<_>>(), "{name}");
    }
    // The cells in the (spring scale, damper scale) plane and the best cell.
    let component = rerun::Points2D::descriptor_positions().component;
    let cells: usize = of(&chunks, "/grid/cells")
        .iter()
        .flat_map(|c| c.iter_component::<rerun::components::Position2D>(component))
        .map(|s| s.len())
        .sum();
    assert_eq!(cells, n * n);
    assert!(!of(&chunks, "/grid/best").is_empty());
    assert!(of(&chunks, "/optimise/path").is_empty(), "no history in a grid recording");
}
