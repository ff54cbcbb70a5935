//! Rerun recordings decode with rerun's own decoder (re_log_encoding) and hold the documented
//! entities (README "Recording layout"): a short run's, and those of `ridelab optimise` (one row
//! per `history.csv` row) and `ridelab grid` (the map equal to `grid.csv`); the blueprints of
//! `ridelab run`, its FMVSS 126 series and `verify` show only entities the recordings hold.

use crate::common;

use re_chunk::Chunk;
use ridelab::foundation::vehicle::Vehicle;
use ridelab::report::recording::{Recording, SCENE_EVERY, SERIES_BUCKET, decimate};
use ridelab::verification::manoeuvre::{Manoeuvre, ManoeuvreSpec};
use ridelab::verification::procedure::{RunResult, run_single};
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

#[test]
fn recording_decodes_and_holds_the_documented_entities() {
    let file = Path::new("manoeuvres/ride.toml");
    let mut spec = ManoeuvreSpec::load(file).unwrap();
    spec.max_time_s = 1.0;
    let v = Vehicle::load(Path::new("vehicles/van.toml")).unwrap();
    let m = Manoeuvre::new(file, spec).unwrap();
    let full = ridelab::verification::full_vehicle::FullVehicle::load(&v).unwrap();
    let result = RunResult::judge(&m, &v, run_single(&m, &full).unwrap());
    let path = std::env::temp_dir().join(format!("ridelab-rec-{}.rrd", std::process::id()));
    let rec = Recording::create(&path, "ridelab test").unwrap();
    rec.log_run("default/ride", &v, &result, SCENE_EVERY).unwrap();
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
            // The PSDs as static 2D plots over the figures' band: x from 0 to 100 (two decades).
            if chunk.entity_path().to_string() == "/default/ride/psd/body_db/fl" {
                let component = rerun::LineStrips2D::descriptor_strips().component;
                let strips: Vec<rerun::components::LineStrip2D> = chunk
                    .iter_component::<rerun::components::LineStrip2D>(component)
                    .flat_map(|s| s.to_vec())
                    .collect();
                assert_eq!(strips.len(), 1);
                assert!(strips[0].0.iter().all(|p| (0.0..=100.0 + 1e-3).contains(&p.x())), "{:?}", strips[0]);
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
        "/default/ride/psd/wheel_db/axes",
    ] {
        assert!(entities.contains(e), "{e} missing; found {entities:?}");
    }
    // The time series min-max decimated, without the metrics window's bracket: about two rows a
    // bucket of 40 samples.
    let states = &result.run.telemetry.states;
    assert!(rows <= 2 * states.len().div_ceil(SERIES_BUCKET) + 2 && rows >= states.len() / SERIES_BUCKET, "{rows}");
    let w = &result.metrics.window;
    let marked = w.from_s > states[0].t_s || w.to_s < states[states.len() - 1].t_s;
    assert_eq!(entities.contains("/default/ride/series/roll_deg/window"), marked, "{w:?}");
}

/// Min-max decimation keeps, of each bucket, its smallest and largest sample at their own
/// times, the first and the last sample, and a bucket with a NaN whole: checked on a hand-made
/// series against the extremes counted by hand.
#[test]
fn decimation_keeps_every_bucket_extreme() {
    // Buckets of 4: [0 1 2 3] [4 5 6 7] [8 9]: a one-sample spike at 5, a dip at 2, a NaN at 9.
    let v = [0.0, 0.1, -3.0, 0.2, 0.3, 9.0, 0.4, 0.5, 0.6, f64::NAN];
    assert_eq!(decimate(&v, 4), vec![0, 2, 3, 4, 5, 8, 9]);
    // A constant stretch is one sample a bucket, the last sample kept.
    assert_eq!(decimate(&[1.0; 10], 4), vec![0, 4, 8, 9]);
    assert_eq!(decimate(&[], 4), Vec::<usize>::new());
    assert_eq!(decimate(&[2.0], 4), vec![0]);
    // A sine of 1.37 Hz at 1 kHz with a 1 ms spike: the extremes over every run of whole buckets
    // are those of the series.
    let mut x: Vec<f64> = (0..10_000).map(|i| (2.0 * std::f64::consts::PI * 1.37e-3 * i as f64).sin()).collect();
    x[7_321] = 4.0;
    let kept = decimate(&x, 40);
    assert!(kept.windows(2).all(|w| w[0] < w[1]) && kept.len() <= 2 * 250 + 2, "{}", kept.len());
    for (from, to) in [(0, 10_000), (40, 400), (7_280, 7_360), (9_960, 10_000)] {
        let max = x[from..to].iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let min = x[from..to].iter().copied().fold(f64::INFINITY, f64::min);
        let kept: Vec<f64> = kept.iter().filter(|&&i| (from..to).contains(&i)).map(|&i| x[i]).collect();
        assert_eq!(kept.iter().copied().fold(f64::NEG_INFINITY, f64::max), max, "{from}..{to}");
        assert_eq!(kept.iter().copied().fold(f64::INFINITY, f64::min), min, "{from}..{to}");
    }
}

/// A run recording's time series keep the extremes of the 1 kHz telemetry (a user reading the
/// peak roll, roll rate or lateral acceleration off the plot reads the simulation's, as the
/// metrics and figures do), at the telemetry's own sample times; the 3D scene is at 25 Hz; a 6 s
/// run's file stays small (3.8 MB at 1 kHz and 100 Hz).
#[test]
fn run_recording_is_decimated_keeping_the_extremes() {
    let file = Path::new("manoeuvres/step-steer.toml");
    let v = Vehicle::load(Path::new("vehicles/van.toml")).unwrap();
    let m = Manoeuvre::new(file, ManoeuvreSpec::load(file).unwrap()).unwrap();
    let full = ridelab::verification::full_vehicle::FullVehicle::load(&v).unwrap();
    let result = RunResult::judge(&m, &v, run_single(&m, &full).unwrap());
    let path = scratch("decimated").join("recording.rrd");
    let rec = Recording::create(&path, "ridelab test").unwrap();
    rec.log_run("step-steer", &v, &result, SCENE_EVERY).unwrap();
    rec.finish().unwrap();
    let bytes = std::fs::metadata(&path).unwrap().len();
    assert!(bytes < 1_000_000, "{bytes} bytes");
    let (chunks, _) = decode(&path);
    let states = &result.run.telemetry.states;
    assert!(states.len() > 5_000, "{} samples", states.len());
    let ns = |s: f64| (s * 1e9).round() as i64;
    let at: std::collections::BTreeMap<i64, usize> = states.iter().enumerate().map(|(i, s)| (ns(s.t_s), i)).collect();
    type Value = fn(&ridelab::verification::sim::VehicleState) -> f64;
    let channels: [(&str, Value); 3] = [
        ("roll_deg", |s| s.roll_pitch_yaw_rad[0].to_degrees()),
        ("roll_rate_deg_s", |s| s.angular_velocity_body_rad_s[0].to_degrees()),
        ("lateral_accel_m_s2", |s| s.acceleration_body_m_s2[1]),
    ];
    for (entity, value) in channels {
        let full: Vec<f64> = states.iter().map(value).collect();
        let kept = scalars(&chunks, &format!("/step-steer/series/{entity}"), "sim_time");
        assert!(kept.len() <= 2 * states.len().div_ceil(SERIES_BUCKET) + 2, "{entity}: {} rows", kept.len());
        // At the telemetry's sample times, with its values bit for bit.
        for (time, v) in &kept {
            let (_, &i) = at.range(time - 500..=time + 500).next().unwrap_or_else(|| panic!("{entity}: {time} ns"));
            assert_eq!(*v, full[i], "{entity} at {time} ns");
        }
        let (lo, hi) = full.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| (l.min(v), h.max(v)));
        let (klo, khi) = kept.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &(_, v)| (l.min(v), h.max(v)));
        assert_eq!((klo, khi), (lo, hi), "{entity}: the extremes of the 1 kHz series");
        assert!(hi - lo > 0.1, "{entity}: a series that moves ({lo} to {hi})");
    }
    // The scene every SCENE_EVERY-th sample: 25 Hz.
    let frames: Vec<i64> = of(&chunks, "/step-steer/world/chassis")
        .iter()
        .filter_map(|c| {
            c.timelines().get(&re_log_types::TimelineName::from("sim_time")).map(|t| t.times_raw().to_vec())
        })
        .flatten()
        .collect();
    assert_eq!(frames.len(), states.len().div_ceil(SCENE_EVERY));
    let steps: BTreeSet<i64> = frames.windows(2).map(|w| (w[1] - w[0] + 500_000) / 1_000_000).collect();
    assert_eq!(steps, BTreeSet::from([40]), "40 ms between frames");
}

// Recordings of `ridelab optimise` and `ridelab grid` (README "Recording layout").

fn ridelab(args: &[&str]) {
    common::ridelab_ok(args);
}

fn scratch(name: &str) -> PathBuf {
    common::scratch("rec", name)
}

/// A decoded recording: its data chunks, its blueprint's chunks, and the blueprint activation
/// commands as (make_active, make_default) with the number of data chunks that came before each.
struct Decoded {
    data: Vec<Chunk>,
    blueprint: Vec<Chunk>,
    activations: Vec<(bool, bool, usize)>,
}

fn decode_all(path: &Path) -> Decoded {
    let reader = std::io::BufReader::new(std::fs::File::open(path).unwrap());
    let mut d = Decoded { data: Vec::new(), blueprint: Vec::new(), activations: Vec::new() };
    for msg in re_log_encoding::DecoderApp::decode_eager(reader).expect("an rrd file") {
        match msg.expect("decodes") {
            re_log_types::LogMsg::ArrowMsg(store, arrow) => {
                let chunk = Chunk::from_arrow_msg(&arrow).expect("a chunk");
                match store.kind() {
                    re_log_types::StoreKind::Recording => d.data.push(chunk),
                    re_log_types::StoreKind::Blueprint => d.blueprint.push(chunk),
                }
            }
            re_log_types::LogMsg::BlueprintActivationCommand(c) => {
                d.activations.push((c.make_active, c.make_default, d.data.len()));
            }
            re_log_types::LogMsg::SetStoreInfo(_) => {}
        }
    }
    d
}

/// The recording's data chunks (the blueprint's left out) and whether it carries a default
/// blueprint.
fn decode(path: &Path) -> (Vec<Chunk>, bool) {
    let d = decode_all(path);
    (d.data, d.activations.iter().any(|a| a.1))
}

/// One view of a blueprint: class, origin and content expressions.
#[derive(Debug)]
struct View {
    class: String,
    name: String,
    origin: String,
    contents: Vec<String>,
}

/// The values of a string-like component of `chunks` at `entity`.
fn strings<C: rerun::Component>(
    chunks: &[Chunk],
    entity: &str,
    component: &'static str,
    f: fn(&C) -> String,
) -> Vec<String> {
    of(chunks, entity)
        .iter()
        .flat_map(|c| c.iter_component::<C>(component.into()))
        .flat_map(|s| s.iter().map(f).collect::<Vec<_>>())
        .collect()
}

/// The views of a blueprint, after checking that each sits in a container of the layout, and the
/// time panel's timeline.
fn blueprint_views(blueprint: &[Chunk]) -> (Vec<View>, Option<String>) {
    use rerun::blueprint::components::{IncludedContent, QueryExpression, TimelineName, ViewClass, ViewOrigin};
    let paths: BTreeSet<String> = blueprint.iter().map(|c| c.entity_path().to_string()).collect();
    let included: BTreeSet<String> = paths
        .iter()
        .filter(|p| p.starts_with("/container/"))
        .flat_map(|p| strings::<IncludedContent>(blueprint, p, "ContainerBlueprint:contents", |c| c.0.to_string()))
        .map(|p| format!("/{}", p.trim_start_matches('/')))
        .collect();
    let mut views = Vec::new();
    for p in paths.iter().filter(|p| p.starts_with("/view/") && p.matches('/').count() == 2) {
        assert!(included.contains(p), "{p} is in no container");
        let class = strings::<ViewClass>(blueprint, p, "ViewBlueprint:class_identifier", |c| c.0.to_string());
        let name = strings::<rerun::components::Name>(blueprint, p, "ViewBlueprint:display_name", |c| c.0.to_string());
        let origin = strings::<ViewOrigin>(blueprint, p, "ViewBlueprint:space_origin", |c| c.0.to_string());
        let contents = strings::<QueryExpression>(blueprint, &format!("{p}/ViewContents"), "ViewContents:query", |c| {
            c.0.to_string()
        });
        assert!(class.len() == 1 && origin.len() == 1 && name.len() == 1, "{p}: {class:?} {origin:?} {name:?}");
        views.push(View { class: class[0].clone(), name: name[0].clone(), origin: origin[0].clone(), contents });
    }
    let timeline =
        strings::<TimelineName>(blueprint, "/time_panel", "TimePanelBlueprint:timeline", |t| t.0.to_string());
    (views, timeline.into_iter().next())
}

/// Checks that every view's origin and every content expression of `blueprint` resolve to entities
/// `data` holds (an expression `<path>/**` to at least one entity at or below `<path>`), and that
/// the time panel's timeline is one of the data's; returns the views.
fn check_blueprint(data: &[Chunk], blueprint: &[Chunk]) -> Vec<View> {
    let entities: BTreeSet<String> = data.iter().map(|c| c.entity_path().to_string()).collect();
    let under = |root: &str| {
        let root = root.trim_end_matches('/');
        entities.iter().any(|e| e == root || root.is_empty() || e.starts_with(&format!("{root}/")))
    };
    let (views, timeline) = blueprint_views(blueprint);
    assert!(!views.is_empty(), "a blueprint with views");
    for v in &views {
        assert!(
            entities.contains(&v.origin) || under(&v.origin),
            "{}: origin {} not in the recording",
            v.name,
            v.origin
        );
        assert!(!v.contents.is_empty(), "{}: no contents", v.name);
        for q in &v.contents {
            let q = q.trim();
            if q.starts_with('-') {
                continue;
            }
            let q = q.trim_start_matches('+').trim().replace("$origin", v.origin.trim_end_matches('/'));
            let resolves = match q.strip_suffix("/**") {
                Some(root) => under(root),
                None => entities.contains(&q),
            };
            assert!(resolves, "{} ({}): {q} resolves to no entity of the recording", v.name, v.class);
        }
    }
    let timelines: BTreeSet<String> =
        data.iter().flat_map(|c| c.timelines().keys().map(|t| t.to_string()).collect::<Vec<_>>()).collect();
    let timeline = timeline.expect("the time panel's timeline");
    assert!(timelines.contains(&timeline), "time panel on {timeline}, not among {timelines:?}");
    views
}

fn of<'a>(chunks: &'a [Chunk], entity: &str) -> Vec<&'a Chunk> {
    chunks.iter().filter(|c| c.entity_path().to_string() == entity).collect()
}

/// A CSV file's header and rows of numbers (the last column, `reason`, is text: left out).
fn csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let mut header: Vec<String> = lines.next().unwrap().split(',').map(str::to_string).collect();
    assert_eq!(header.pop().as_deref(), Some("reason"));
    let n = header.len();
    let rows = lines.map(|l| l.split(',').take(n).map(|v| v.parse().unwrap_or(f64::NAN)).collect()).collect();
    (header, rows)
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
    let active = decode_all(&d.join("recording.rrd")).activations;
    assert!(active.iter().all(|a| a.0 && a.1), "made active: {active:?}");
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

// Blueprints of the run recordings (README "Recording layout").

/// The views of one overlay: the 3D scene, the ten time-series plots (the last two the ESC's:
/// the shipped van has ESC on) and the two PSDs.
const VIEWS_PER_TAB: usize = 13;

/// Whether `view` holds entities of the run under `prefix`.
fn shows(view: &View, prefix: &str) -> bool {
    view.contents.iter().any(|q| q.trim_start_matches('+').trim().starts_with(&format!("/{prefix}/")))
}

#[test]
fn run_recording_has_a_default_blueprint_of_its_entities() {
    let d = scratch("run-blueprint");
    // A single run (the fishhook is a speed series).
    ridelab(&["run", "manoeuvres/step-steer.toml", "--out", d.to_str().unwrap()]);
    let rec = decode_all(&d.join("recording.rrd"));
    // A blueprint made active (the viewer uses it on first open, not its own heuristic layout).
    assert_eq!(rec.activations.len(), 1);
    let (active, default, data_before) = rec.activations[0];
    assert!(default && (active || data_before == 0), "{:?}", rec.activations[0]);
    let views = check_blueprint(&rec.data, &rec.blueprint);
    assert_eq!(views.len(), VIEWS_PER_TAB, "{views:#?}");
    let scene: Vec<&View> = views.iter().filter(|v| v.class == "3D").collect();
    assert_eq!(scene.len(), 1);
    assert_eq!(scene[0].contents, ["/step-steer/world/**"]);
    // Centred on the chassis, so the van is readable rather than lost on the whole road.
    assert_eq!(scene[0].origin, "/step-steer/world/chassis");
    assert_eq!(views.iter().filter(|v| v.class == "TimeSeries").count(), VIEWS_PER_TAB - 3);
    assert_eq!(views.iter().filter(|v| v.class == "2D").count(), 2, "the PSD plots");
    // The z-up view coordinates reach the 3D view from an ancestor of its origin.
    assert!(!of(&rec.data, "/").is_empty(), "view coordinates at the root");
    for (title, entity) in [
        ("roll angle (deg)", "/step-steer/series/roll_deg"),
        ("tyre vertical load (N)", "/step-steer/series/tyre_fz_n/rl"),
        ("suspension travel (mm)", "/step-steer/series/travel_mm/fr"),
        ("handwheel angle (deg)", "/step-steer/series/handwheel_deg"),
    ] {
        // A plot of several traces says in its title how they are coloured (no legends).
        let v = views.iter().find(|v| v.name.starts_with(title)).unwrap_or_else(|| panic!("{title} missing"));
        assert!(covers(v, entity), "{title}: {:?}", v.contents);
        if entity.ends_with("/rl") || entity.ends_with("/fr") {
            assert_eq!(v.name, format!("{title}: fl blue, fr red, rl green, rr orange"));
        }
    }
    assert!(views.iter().any(|v| v.class == "2D" && covers(v, "/step-steer/psd/wheel_db/fl")));
    // Every trace named in the legends: a SeriesLines override per time-series entity.
    let names = override_names(&rec.blueprint);
    for name in ["roll angle", "fl", "rr"] {
        assert!(names.contains(name), "no trace named {name}: {names:?}");
    }
}

/// Whether `entity` is among the contents of `view` (named, or under a `<path>/**`).
fn covers(view: &View, entity: &str) -> bool {
    view.contents.iter().map(|q| q.trim_start_matches('+').trim()).any(|q| match q.strip_suffix("/**") {
        Some(root) => entity == root || entity.starts_with(&format!("{root}/")),
        None => entity == q,
    })
}

/// The series names a blueprint's visualizer overrides give.
fn override_names(blueprint: &[Chunk]) -> BTreeSet<String> {
    let component = rerun::SeriesLines::descriptor_names().component;
    blueprint
        .iter()
        .flat_map(|c| c.iter_component::<rerun::components::Name>(component).collect::<Vec<_>>())
        .flat_map(|s| s.iter().map(|n| n.0.to_string()).collect::<Vec<_>>())
        .collect()
}

#[test]
fn series_recording_has_a_blueprint_of_the_amplitudes_run() {
    check_many_runs_blueprint("sine-with-dwell");
}

#[test]
fn speed_search_recording_has_a_blueprint_of_the_speeds_run() {
    check_many_runs_blueprint("iso3888-2");
}

/// A series or speed search (`manoeuvres/<stem>.toml`) recording: a tab overlaying every run,
/// then one per run made, every view resolving to logged entities.
fn check_many_runs_blueprint(stem: &str) {
    let d = scratch(&format!("{stem}-blueprint"));
    ridelab(&["run", &format!("manoeuvres/{stem}.toml"), "--out", d.to_str().unwrap()]);
    let mut runs: Vec<String> = std::fs::read_dir(&d)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.path().is_dir())
        .map(|e| e.file_name().to_string_lossy().to_string())
        .collect();
    runs.sort();
    assert!(runs.len() >= 2, "{runs:?}");
    let rec = decode_all(&d.join("recording.rrd"));
    // Sent once the runs are over, so activated as well.
    assert_eq!(rec.activations.len(), 1);
    assert!(rec.activations[0].0 && rec.activations[0].1);
    let views = check_blueprint(&rec.data, &rec.blueprint);
    // A tab overlaying every run, then one per run.
    assert_eq!(views.len(), VIEWS_PER_TAB * (runs.len() + 1));
    for run in &runs {
        let prefix = format!("{stem}/{run}");
        assert_eq!(views.iter().filter(|v| shows(v, &prefix)).count(), 2 * VIEWS_PER_TAB, "{prefix}");
    }
}

#[test]
fn verify_recording_has_a_blueprint_overlaying_default_and_optimised() {
    use ridelab::foundation::characteristic::Scales;
    use ridelab::foundation::curves::{AxleCurves, CurvesFile};
    let v = Vehicle::load(Path::new("vehicles/van.toml")).unwrap();
    let mut curves = CurvesFile { vehicle: "vehicles/van.toml".into(), ..Default::default() };
    curves.front = Some(AxleCurves::new("quarter", &v.spec.front, Scales { spring: 0.83, damper: 0.6 }, 2.0, 1.84));
    let files = [PathBuf::from("manoeuvres/fishhook.toml"), PathBuf::from("manoeuvres/step-steer.toml")];
    let c = ridelab::verification::procedure::compare::compare(&v, &curves, &files, 1).unwrap();
    let d = scratch("verify-blueprint");
    ridelab::report::verify::write_recording(&d, &v, &curves, &c).unwrap();
    let rec = decode_all(&d.join("recording.rrd"));
    assert_eq!(rec.activations.len(), 1);
    assert!(rec.activations[0].0 && rec.activations[0].1, "active and default");
    let views = check_blueprint(&rec.data, &rec.blueprint);
    assert_eq!(views.len(), VIEWS_PER_TAB * files.len());
    // Every view of a manoeuvre's tab overlays both runs, and only that manoeuvre's.
    for stem in ["fishhook", "step-steer"] {
        let tab: Vec<&View> = views.iter().filter(|v| shows(v, &format!("default/{stem}"))).collect();
        assert_eq!(tab.len(), VIEWS_PER_TAB, "{stem}");
        for view in tab {
            assert!(shows(view, &format!("optimised/{stem}")), "{}: {:?}", view.name, view.contents);
            assert_eq!(view.contents.len() % 2, 0, "{}: as many default as optimised paths", view.name);
        }
    }
    // The runs named in the legends, corner by corner.
    let names = override_names(&rec.blueprint);
    for name in ["default", "optimised", "default fl", "optimised rr"] {
        assert!(names.contains(name), "no trace named {name}: {names:?}");
    }
}

/// The bytes of a recording by entity: `RIDELAB_RRD=file.rrd cargo test --release --test suite
/// recording::size_breakdown -- --ignored --nocapture` (docs/performance.md). Each message is
/// encoded again as the file holds it (LZ4-compressed protobuf, rerun's own encoder), so the
/// parts add up to the file's size less its header and footer; a run's prefix and the corners
/// are folded away (`default/fishhook/series/tyre_fz_n/fl` counts as `series/tyre_fz_n/*`).
#[test]
#[ignore = "a measurement: set RIDELAB_RRD"]
fn size_breakdown() {
    use rerun::external::re_build_info::CrateVersion;
    use rerun::external::re_log_encoding::{Encoder, EncodingOptions};
    use std::collections::BTreeMap;
    let Ok(path) = std::env::var("RIDELAB_RRD") else { return };
    let reader = std::io::BufReader::new(std::fs::File::open(&path).unwrap());
    let mut by_entity = BTreeMap::<String, (u64, usize)>::new();
    let empty = Encoder::encode_into(
        CrateVersion::LOCAL,
        EncodingOptions::PROTOBUF_COMPRESSED,
        std::iter::empty::<re_chunk::ChunkResult<re_log_types::LogMsg>>(),
        &mut Vec::new(),
    )
    .unwrap();
    let mut total = 0u64;
    for msg in re_log_encoding::DecoderApp::decode_eager(reader).expect("an rrd file") {
        let msg = msg.expect("decodes");
        let bytes = Encoder::encode_into(
            CrateVersion::LOCAL,
            EncodingOptions::PROTOBUF_COMPRESSED,
            [Ok::<_, re_chunk::ChunkError>(&msg)],
            &mut Vec::new(),
        )
        .unwrap()
            - empty;
        total += bytes;
        let (key, rows) = match &msg {
            re_log_types::LogMsg::ArrowMsg(store, arrow) => {
                let chunk = Chunk::from_arrow_msg(arrow).expect("a chunk");
                let entity = chunk.entity_path().to_string();
                let key = if store.kind() == re_log_types::StoreKind::Blueprint {
                    "(blueprint)".to_string()
                } else {
                    let parts: Vec<&str> = entity.split('/').collect();
                    let at = parts.iter().position(|p| ["world", "series", "psd"].contains(p));
                    let folded = at.map_or(entity.clone(), |i| parts[i..].join("/"));
                    match folded.rsplit_once('/') {
                        Some((head, "fl" | "fr" | "rl" | "rr")) => format!("{head}/*"),
                        _ => folded,
                    }
                };
                (key, chunk.num_rows())
            }
            _ => ("(other messages)".to_string(), 0),
        };
        let e = by_entity.entry(key).or_default();
        e.0 += bytes;
        e.1 += rows;
    }
    let file = std::fs::metadata(&path).unwrap().len();
    println!("{path}: {file} bytes, {total} in messages");
    let mut rows: Vec<_> = by_entity.into_iter().collect();
    rows.sort_by(|a, b| b.1.0.cmp(&a.1.0).then(a.0.cmp(&b.0)));
    for (entity, (bytes, n)) in rows {
        println!("| `{entity}` | {bytes} | {:.1} % | {n} |", 100.0 * bytes as f64 / total as f64);
    }
}
