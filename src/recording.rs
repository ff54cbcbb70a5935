//! Rerun recordings (`.rrd`, Rerun 0.36) of full-vehicle runs: the 3D scene in ISO 8855 z-up,
//! time series on the `sim_time` timeline and PSDs on a `frequency_mhz` sequence timeline.
//!
//! Entity layout, under a prefix (`default/`, `optimised/`, or the run's name):
//! - `/` (static): `ViewCoordinates` right-handed z-up, where every 3D view finds it whatever its
//!   origin (the viewer looks at the origin and its ancestors, so `world` reached no view of the
//!   `<p>/world` trees);
//! - `<p>/world/road` (static): road surface mesh, 1 m x 0.5 m cells;
//! - `<p>/world/cones` (static): cone points; `<p>/world/path` (static): reference path;
//! - `<p>/world/chassis` (`sim_time`): chassis pose; `<p>/world/chassis/body` (static): box;
//! - `<p>/world/wheels/{fl,fr,rl,rr}` (`sim_time`): wheel-centre transforms with a cylinder;
//! - `<p>/world/tyre_forces` (`sim_time`): tyre force arrows at the contact points (1 kN = 0.25 m);
//! - `<p>/series/{roll_deg, roll_rate_deg_s, yaw_rate_deg_s, lateral_accel_m_s2, handwheel_deg,
//!   speed_m_s}` and `<p>/series/tyre_fz_n/{fl,...}`, `<p>/series/travel_mm/{fl,...}`
//!   (`sim_time`, every 1 kHz sample; `CHANNELS`);
//! - `<p>/psd/body_db/{fl,...}`, `<p>/psd/wheel_db/{fl,...}` (`frequency_mhz`): Welch PSDs of
//!   vertical acceleration in dB re 1 (m/s^2)^2/Hz (`SPECTRA`).
//!
//! [`run_blueprint`] lays these out for the viewer from the same names.

use crate::error::{Error, Result};
use crate::manoeuvre::{Course, Telemetry};
use crate::metrics::{Metrics, Spectrum};
use crate::optimise::{Evaluation, GridMap, HistoryRow, Model, Optimum};
use crate::road::RoadSurface;
use crate::sim::VehicleState;
use crate::vehicle::Vehicle;
use std::path::Path;

const CORNERS: [&str; 4] = ["fl", "fr", "rl", "rr"];

/// Timeline of a run's scene and time series: simulation time (s).
pub const SIM_TIME_TIMELINE: &str = "sim_time";
/// Sequence timeline of a run's PSDs: frequency (mHz).
pub const FREQUENCY_TIMELINE: &str = "frequency_mhz";

/// A run's sub-trees under its prefix: the 3D scene, the time series and the PSDs.
const SCENE: &str = "world";
const SERIES: &str = "series";
const PSD: &str = "psd";

/// The entity `name` of the 3D scene under `prefix`.
fn scene(prefix: &str, name: &str) -> String {
    format!("{prefix}/{SCENE}/{name}")
}

/// Entities `<p>/<tree>/<name>`, or `<p>/<tree>/<name>/<corner>` for each corner.
fn entities(prefix: &str, tree: &str, name: &str, per_corner: bool) -> Vec<String> {
    if per_corner {
        CORNERS.iter().map(|c| format!("{prefix}/{tree}/{name}/{c}")).collect()
    } else {
        vec![format!("{prefix}/{tree}/{name}")]
    }
}

/// A time series of a run: logged at every sample under `<p>/series/<name>` (or
/// `<p>/series/<name>/<corner>`), plotted under `title` in the blueprint.
struct Channel {
    name: &'static str,
    title: &'static str,
    per_corner: bool,
    /// The value of a sample; the corner index for the per-corner channels.
    value: fn(&VehicleState, usize) -> f64,
}

impl Channel {
    fn entities(&self, prefix: &str) -> Vec<String> {
        entities(prefix, SERIES, self.name, self.per_corner)
    }
}

/// The time series of a run, in the blueprint's order.
const CHANNELS: [Channel; 8] = [
    Channel {
        name: "roll_deg",
        title: "roll angle (deg)",
        per_corner: false,
        value: |s, _| s.roll_pitch_yaw_rad[0].to_degrees(),
    },
    Channel {
        name: "roll_rate_deg_s",
        title: "roll rate (deg/s)",
        per_corner: false,
        value: |s, _| s.angular_velocity_body_rad_s[0].to_degrees(),
    },
    Channel {
        name: "yaw_rate_deg_s",
        title: "yaw rate (deg/s)",
        per_corner: false,
        value: |s, _| s.angular_velocity_body_rad_s[2].to_degrees(),
    },
    Channel {
        name: "lateral_accel_m_s2",
        title: "lateral acceleration (m/s^2)",
        per_corner: false,
        value: |s, _| s.acceleration_body_m_s2[1],
    },
    Channel {
        name: "handwheel_deg",
        title: "handwheel angle (deg)",
        per_corner: false,
        value: |s, _| s.handwheel_rad.to_degrees(),
    },
    Channel { name: "speed_m_s", title: "speed (m/s)", per_corner: false, value: |s, _| s.velocity_body_m_s[0] },
    Channel {
        name: "tyre_fz_n",
        title: "tyre vertical load (N)",
        per_corner: true,
        value: |s, k| s.corners[k].tyre_force_n[2],
    },
    Channel {
        name: "travel_mm",
        title: "suspension travel (mm)",
        per_corner: true,
        value: |s, k| s.corners[k].travel_m * 1e3,
    },
];

/// A PSD of a run: logged per corner under `<p>/psd/<name>/<corner>` on [`FREQUENCY_TIMELINE`].
struct SpectrumKind {
    name: &'static str,
    title: &'static str,
    spectra: fn(&Metrics) -> &[Spectrum],
}

impl SpectrumKind {
    fn entities(&self, prefix: &str) -> Vec<String> {
        entities(prefix, PSD, self.name, true)
    }
}

/// The PSDs of a run.
const SPECTRA: [SpectrumKind; 2] = [
    SpectrumKind { name: "body_db", title: "body vertical acceleration PSD (dB)", spectra: |m| &m.body_accel_psd },
    SpectrumKind { name: "wheel_db", title: "wheel vertical acceleration PSD (dB)", spectra: |m| &m.wheel_accel_psd },
];

/// One layout of a run recording's blueprint: the runs logged under `prefixes` overlaid in one
/// 3D view and in every plot.
#[derive(Debug, Clone)]
pub struct Overlay {
    /// Tab name.
    pub name: String,
    /// Prefixes passed to [`Recording::log_run`].
    pub prefixes: Vec<String>,
}

/// The blueprint of one overlay: the 3D scene above the PSDs (as tabs) on the left, a grid of the
/// time series on the right.
fn overlay_layout(o: &Overlay) -> rerun::blueprint::ContainerLike {
    use rerun::blueprint::{Grid, Horizontal, Spatial3DView, Tabs, TimeSeriesView, Vertical};
    // Contents as absolute entity paths (the prefixes are relative).
    let absolute = |path: String| format!("/{}", path.trim_start_matches('/'));
    let scene = Spatial3DView::new("scene")
        .with_origin("/")
        .with_contents(o.prefixes.iter().map(|p| absolute(format!("{p}/{SCENE}/**"))));
    let plots = CHANNELS.iter().map(|ch| {
        TimeSeriesView::new(ch.title).with_contents(o.prefixes.iter().flat_map(|p| ch.entities(p)).map(absolute)).into()
    });
    let psds = SPECTRA.iter().map(|s| {
        TimeSeriesView::new(format!("{}, timeline {FREQUENCY_TIMELINE}", s.title))
            .with_contents(o.prefixes.iter().flat_map(|p| s.entities(p)).map(absolute))
            .into()
    });
    Horizontal::new([
        Vertical::new([scene.into(), Tabs::new(psds).into()]).with_row_shares([3.0, 2.0]).into(),
        Grid::new(plots).with_grid_columns(2).into(),
    ])
    .with_column_shares([1.0, 1.0])
    .with_name(o.name.as_str())
    .into()
}

/// The default blueprint of a run recording (`ridelab run`, the FMVSS 126 series, `verify`): one
/// layout per overlay, as tabs when there are several (see the README's "Recording layout"); the
/// time panel on [`SIM_TIME_TIMELINE`].
pub fn run_blueprint(overlays: &[Overlay]) -> rerun::blueprint::Blueprint {
    use rerun::blueprint::{Blueprint, ContainerLike, Tabs, TimePanel};
    let root: ContainerLike = match overlays {
        [one] => overlay_layout(one),
        _ => Tabs::new(overlays.iter().map(overlay_layout)).into(),
    };
    Blueprint::new(root)
        .with_auto_views(false)
        .with_auto_layout(false)
        .with_time_panel(TimePanel::new().with_timeline(SIM_TIME_TIMELINE))
}

/// An open `.rrd` file.
pub struct Recording {
    rec: rerun::RecordingStream,
    path: std::path::PathBuf,
}

fn rr_error(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::input(path, "recording", e)
}

fn f32x3(a: [f64; 3]) -> [f32; 3] {
    [a[0] as f32, a[1] as f32, a[2] as f32]
}

impl Recording {
    /// Creates `path` (an `.rrd` file) for runs, without a blueprint (the viewer's heuristics lay
    /// it out).
    pub fn create(path: &Path, application_id: &'static str) -> Result<Recording> {
        Self::create_runs(path, rerun::RecordingStreamBuilder::new(application_id))
    }

    /// Creates `path` (an `.rrd` file) for runs with `blueprint` as the default blueprint, sent
    /// ahead of the data, as [`write_history_recording`] does: the viewer uses it unless it already
    /// holds a layout for `application_id`.
    pub fn create_with_blueprint(
        path: &Path,
        application_id: &'static str,
        blueprint: rerun::blueprint::Blueprint,
    ) -> Result<Recording> {
        Self::create_runs(path, rerun::RecordingStreamBuilder::new(application_id).with_default_blueprint(blueprint))
    }

    /// Opens `path` and logs the scene's view coordinates at the root, where every 3D view finds
    /// them whatever its origin (the viewer looks at the origin and its ancestors).
    fn create_runs(path: &Path, builder: rerun::RecordingStreamBuilder) -> Result<Recording> {
        let rec = Self::open(path, builder)?;
        rec.rec.log_static("/", &rerun::ViewCoordinates::RIGHT_HAND_Z_UP()).map_err(|e| rr_error(path, e))?;
        Ok(rec)
    }

    /// Sends `blueprint` after the data, activated as well as made the default: for a recording
    /// whose runs are known only once they are logged (an FMVSS 126 series stops at a rollover). A
    /// default-only blueprint arriving after the data would lose to the layout the viewer builds
    /// from its heuristics while the file loads.
    pub fn send_blueprint(&self, blueprint: &rerun::blueprint::Blueprint) -> Result<()> {
        let activation = rerun::blueprint::BlueprintActivation { make_active: true, make_default: true };
        blueprint.send(&self.rec, activation).map_err(|e| rr_error(&self.path, e))
    }

    /// Creates `path` (an `.rrd` file) from a configured builder.
    fn open(path: &Path, builder: rerun::RecordingStreamBuilder) -> Result<Recording> {
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(|e| Error::write(dir, e))?;
        }
        let rec = builder.save(path).map_err(|e| rr_error(path, e))?;
        Ok(Recording { rec, path: path.to_path_buf() })
    }

    /// Logs one run (its course, telemetry and metrics) under `prefix`; the 3D scene every
    /// `scene_every`-th sample.
    pub fn log_run(
        &self,
        prefix: &str,
        vehicle: &Vehicle,
        road: &RoadSurface,
        (course, t, m): (&Course, &Telemetry, &Metrics),
        scene_every: usize,
    ) -> Result<()> {
        let e = |x: rerun::RecordingStreamError| rr_error(&self.path, x);
        let rec = &self.rec;
        // Static scene: road mesh (decimated), cones, path, chassis box.
        let p = &road.profile;
        let (dx, dy) = (1.0, 0.5);
        let nx = (p.length_m() / dx) as usize + 1;
        let ny = (road.width_m / dy) as usize + 1;
        let mut vertices = Vec::with_capacity(nx * ny);
        for i in 0..nx {
            for j in 0..ny {
                let (x, y) = (i as f64 * dx, -0.5 * road.width_m + j as f64 * dy);
                vertices.push([x as f32, y as f32, road.height_m(x, y) as f32]);
            }
        }
        let mut triangles = Vec::with_capacity(2 * (nx - 1) * (ny - 1));
        for i in 0..nx - 1 {
            for j in 0..ny - 1 {
                let a = (i * ny + j) as u32;
                let (b, c, d) = (a + ny as u32, a + 1, a + ny as u32 + 1);
                triangles.push([a, b, c]);
                triangles.push([c, b, d]);
            }
        }
        rec.log_static(
            scene(prefix, "road"),
            &rerun::Mesh3D::new(vertices)
                .with_triangle_indices(triangles)
                .with_albedo_factor(rerun::Rgba32::from_rgb(110, 110, 110)),
        )
        .map_err(e)?;
        if !course.cones.is_empty() {
            rec.log_static(
                scene(prefix, "cones"),
                &rerun::Points3D::new(course.cones.iter().map(|c| [c.x_m as f32, c.y_m as f32, 0.35]))
                    .with_radii([0.15])
                    .with_colors([rerun::Color::from_rgb(255, 120, 0)]),
            )
            .map_err(e)?;
        }
        let path_pts: Vec<[f32; 3]> =
            course.path.polyline().iter().step_by(4).map(|p| [p[0] as f32, p[1] as f32, 0.02]).collect();
        rec.log_static(scene(prefix, "path"), &rerun::LineStrips3D::new([path_pts])).map_err(e)?;
        let g = &vehicle.spec.geometry;
        let centre_x = 0.5 * (g.cg_to_front_axle_m - g.cg_to_rear_axle_m);
        rec.log_static(
            scene(prefix, "chassis/body"),
            &rerun::Boxes3D::from_centers_and_half_sizes(
                [[centre_x as f32, 0.0, 0.1]],
                [[0.5 * g.length_m as f32, 0.5 * g.width_m as f32, 0.6]],
            ),
        )
        .map_err(e)?;
        for c in CORNERS {
            rec.log_static(
                scene(prefix, &format!("wheels/{c}")),
                &rerun::Cylinders3D::from_lengths_and_radii([0.2f32], [0.34f32]).with_rotation_axis_angles([
                    rerun::RotationAxisAngle::new([1.0, 0.0, 0.0], rerun::Angle::from_degrees(90.0)),
                ]),
            )
            .map_err(e)?;
        }
        // Scene over time, as columns (one chunk per entity).
        let frames: Vec<&crate::sim::VehicleState> = t.states.iter().step_by(scene_every.max(1)).collect();
        let scene_time = rerun::TimeColumn::new_duration_secs(SIM_TIME_TIMELINE, frames.iter().map(|s| s.t_s));
        let send =
            |name: String, cols: rerun::SerializationResult<Vec<rerun::SerializedComponentColumn>>| -> Result<()> {
                let cols = cols.map_err(|x| rr_error(&self.path, x))?;
                rec.send_columns(name, [scene_time.clone()], cols).map_err(|x| rr_error(&self.path, x))
            };
        let chassis = rerun::Transform3D::update_fields()
            .with_many_translation(frames.iter().map(|s| f32x3(s.position_m)))
            .with_many_quaternion(frames.iter().map(|s| {
                let q = s.rotation_xyzw;
                rerun::Quaternion::from_xyzw([q[0] as f32, q[1] as f32, q[2] as f32, q[3] as f32])
            }));
        send(scene(prefix, "chassis"), chassis.columns_of_unit_batches().map(Iterator::collect))?;
        for (k, c) in CORNERS.iter().enumerate() {
            let wheel = rerun::Transform3D::update_fields()
                .with_many_translation(frames.iter().map(|s| f32x3(s.corners[k].wheel_centre_m)))
                .with_many_rotation_axis_angle(frames.iter().map(|s| {
                    let yaw = s.roll_pitch_yaw_rad[2] + s.corners[k].steer_rad;
                    rerun::RotationAxisAngle::new([0.0, 0.0, 1.0], rerun::Angle::from_radians(yaw as f32))
                }));
            send(scene(prefix, &format!("wheels/{c}")), wheel.columns_of_unit_batches().map(Iterator::collect))?;
        }
        let mut vectors = Vec::with_capacity(4 * frames.len());
        let mut origins = Vec::with_capacity(4 * frames.len());
        for st in &frames {
            let yaw = st.roll_pitch_yaw_rad[2];
            let (cy, sy) = (yaw.cos(), yaw.sin());
            for c in &st.corners {
                let [fx, fy, fz] = c.tyre_force_n;
                let s = 0.25e-3;
                vectors.push([((fx * cy - fy * sy) * s) as f32, ((fx * sy + fy * cy) * s) as f32, (fz * s) as f32]);
                origins.push(f32x3(c.contact_m));
            }
        }
        let arrows = rerun::Arrows3D::update_fields().with_vectors(vectors).with_origins(origins);
        send(
            scene(prefix, "tyre_forces"),
            arrows.columns(std::iter::repeat_n(4usize, frames.len())).map(Iterator::collect),
        )?;
        // Time series, every sample, as columns.
        let times = rerun::TimeColumn::new_duration_secs(SIM_TIME_TIMELINE, t.states.iter().map(|s| s.t_s));
        for ch in &CHANNELS {
            for (k, entity) in ch.entities(prefix).into_iter().enumerate() {
                let values = t.states.iter().map(|s| (ch.value)(s, k));
                let cols =
                    rerun::Scalars::new(values).columns_of_unit_batches().map_err(|x| rr_error(&self.path, x))?;
                rec.send_columns(entity, [times.clone()], cols).map_err(|x| rr_error(&self.path, x))?;
            }
        }
        // PSDs in dB on a frequency timeline (millihertz sequence).
        for kind in &SPECTRA {
            for (p, entity) in (kind.spectra)(m).iter().zip(kind.entities(prefix)) {
                let freq = rerun::TimeColumn::new_sequence(
                    FREQUENCY_TIMELINE,
                    p.frequency_hz.iter().map(|f| (f * 1e3).round() as i64),
                );
                let db = p.density.iter().map(|d| 10.0 * d.max(1e-30).log10());
                let cols = rerun::Scalars::new(db).columns_of_unit_batches().map_err(|x| rr_error(&self.path, x))?;
                rec.send_columns(entity, [freq], cols).map_err(|x| rr_error(&self.path, x))?;
            }
        }
        Ok(())
    }

    /// Flushes and closes the file.
    pub fn finish(self) -> Result<()> {
        self.rec.flush_blocking().map_err(|e| rr_error(&self.path, e))
    }
}

// Optimisation histories and grid maps (`ridelab optimise`, `grid`, `study`); layout in the README
// ("Recording layout").

/// Sequence timeline of history recordings: `HistoryRow::evaluation` (as in `history.csv`).
pub const EVALUATION_TIMELINE: &str = "evaluation";
/// Sequence timeline of the SLSQP iterates only: `HistoryRow::iteration`.
pub const ITERATION_TIMELINE: &str = "iteration";

/// Value of one `history.csv` / `grid.csv` column.
type Column = fn(&Evaluation) -> f64;

/// The series of a history recording, named like the `history.csv` columns; the roll index only
/// for the half car (the quarter car has none).
fn history_series(model: Model) -> Vec<(&'static str, Column)> {
    let mut v: Vec<(&'static str, Column)> = vec![
        ("objective", |e| e.objective),
        ("body_accel_wrms_m_s2", |e| e.indices.body_accel_wrms_m_s2),
        ("tyre_force_range_n", |e| e.indices.tyre_force_range_n),
    ];
    if model == Model::Half {
        v.push(("roll_rms_rad", |e| e.indices.roll_rms_rad));
    }
    v.push(("spring_scale", |e| e.scales.spring));
    v.push(("damper_scale", |e| e.scales.damper));
    v.push(("constraint_violation", |e| e.constraint_violation));
    v
}

const ITERATE_COLOUR: [u8; 3] = [255, 255, 255];
const TRIAL_COLOUR: [u8; 3] = [255, 127, 14];
const CURRENT_COLOUR: [u8; 3] = [255, 0, 255];
const OPTIMUM_COLOUR: [u8; 3] = [255, 255, 255];
const GRID_BEST_COLOUR: [u8; 3] = [230, 30, 30];
const BASE_COLOUR: [u8; 3] = [150, 150, 150];

fn colour([r, g, b]: [u8; 3]) -> rerun::Color {
    rerun::Color::from_rgb(r, g, b)
}

/// The colour ramp of `grid.svg` for `t` in [0, 1].
fn ramp(t: f64) -> rerun::Color {
    colour(crate::plot::ramp_rgb(t))
}

fn plane(e: &Evaluation) -> [f32; 2] {
    [e.scales.spring as f32, e.scales.damper as f32]
}

/// The default blueprint of a history recording: time series of the objective, the indices and
/// the scales on the left; the (spring scale, damper scale) plane, the objective map and a
/// summary as tabs on the right.
fn history_blueprint(model: Model, optimum: bool, grid: bool) -> rerun::blueprint::Blueprint {
    use rerun::blueprint::{
        Blueprint, ContainerLike, Horizontal, Spatial2DView, Tabs, TensorView, TextDocumentView, TimePanel,
        TimeSeriesView, Vertical,
    };
    let series = |title: &str, names: &[&str]| -> ContainerLike {
        TimeSeriesView::new(title)
            .with_contents(
                names.iter().flat_map(|n| [format!("/optimise/iterates/{n}"), format!("/optimise/trials/{n}")]),
            )
            .into()
    };
    let mut right: Vec<ContainerLike> = vec![
        Spatial2DView::new("design space: spring scale (x), damper scale (y, down)")
            .with_contents([
                "/grid/cells",
                "/grid/best",
                "/optimise/path",
                "/optimise/trial_points",
                "/optimise/current",
                "/optimise/base",
                "/optimise/best",
            ])
            .into(),
    ];
    if grid {
        right
            .push(TensorView::new("objective map (damper scale x spring scale)").with_origin("/grid/objective").into());
    }
    let mut columns: Vec<ContainerLike> = Vec::new();
    if optimum {
        let mut indices = vec![
            series("body acceleration Wk RMS (m/s^2)", &["body_accel_wrms_m_s2"]),
            series("tyre-force range (N)", &["tyre_force_range_n"]),
        ];
        if model == Model::Half {
            indices.push(series("roll RMS (rad)", &["roll_rms_rad"]));
        }
        indices.push(series("constraint violation", &["constraint_violation"]));
        columns.push(
            Vertical::new([
                series("objective", &["objective"]),
                Tabs::new(indices).into(),
                series("scales", &["spring_scale", "damper_scale"]),
            ])
            .into(),
        );
        right.push(TextDocumentView::new("summary").with_origin("/optimise/summary").into());
    }
    columns.push(Tabs::new(right).into());
    let bp = Blueprint::new(Horizontal::new(columns)).with_auto_views(false).with_auto_layout(false);
    if optimum { bp.with_time_panel(TimePanel::new().with_timeline(EVALUATION_TIMELINE)) } else { bp }
}

/// Writes an optimisation history and/or a grid map to `path` (an `.rrd` file) with a default
/// blueprint (see the README's "Recording layout").
pub fn write_history_recording(
    path: &Path,
    application_id: &'static str,
    model: Model,
    optimum: Option<&Optimum>,
    map: Option<&GridMap>,
) -> Result<()> {
    let builder = rerun::RecordingStreamBuilder::new(application_id).with_default_blueprint(history_blueprint(
        model,
        optimum.is_some(),
        map.is_some(),
    ));
    let rec = Recording::open(path, builder)?;
    if let Some(map) = map {
        rec.log_grid(model, map)?;
    }
    if let Some(opt) = optimum {
        rec.log_optimisation(model, opt)?;
    }
    rec.finish()
}

impl Recording {
    fn fail<E: std::fmt::Display>(&self) -> impl Fn(E) -> Error + '_ {
        move |x| rr_error(&self.path, x)
    }

    /// Logs an SLSQP history under `optimise/`: series of the iterates (on `evaluation` and
    /// `iteration`) and of the line-search trials (on `evaluation`), the path in the (spring scale,
    /// damper scale) plane, the current design over time, the base design, the optimum and a summary.
    pub fn log_optimisation(&self, model: Model, opt: &Optimum) -> Result<()> {
        let rec = &self.rec;
        let (iterates, trials): (Vec<&HistoryRow>, Vec<&HistoryRow>) =
            opt.history.iter().partition(|r| r.iteration > 0);
        let timelines = |rows: &[&HistoryRow], iterates: bool| -> Vec<rerun::TimeColumn> {
            let mut t =
                vec![rerun::TimeColumn::new_sequence(EVALUATION_TIMELINE, rows.iter().map(|r| r.evaluation as i64))];
            if iterates {
                t.push(rerun::TimeColumn::new_sequence(ITERATION_TIMELINE, rows.iter().map(|r| r.iteration as i64)));
            }
            t
        };
        for (kind, rows, is_iterate) in [("iterates", &iterates, true), ("trials", &trials, false)] {
            if rows.is_empty() {
                continue;
            }
            let times = timelines(rows, is_iterate);
            for (name, f) in history_series(model) {
                let entity = format!("optimise/{kind}/{name}");
                if is_iterate {
                    let style = rerun::SeriesLines::new().with_names([format!("{name} (iterates)")]);
                    rec.log_static(entity.as_str(), &style).map_err(self.fail())?;
                } else {
                    let style = rerun::SeriesPoints::new()
                        .with_markers([rerun::components::MarkerShape::Circle])
                        .with_marker_sizes([2.5])
                        .with_colors([colour(TRIAL_COLOUR)])
                        .with_names([format!("{name} (line-search trials)")]);
                    rec.log_static(entity.as_str(), &style).map_err(self.fail())?;
                }
                let cols = rerun::Scalars::new(rows.iter().map(|r| f(&r.eval)))
                    .columns_of_unit_batches()
                    .map_err(self.fail())?;
                rec.send_columns(entity, times.clone(), cols).map_err(self.fail())?;
            }
        }
        // The (spring scale, damper scale) plane.
        let path: Vec<[f32; 2]> = iterates.iter().map(|r| plane(&r.eval)).collect();
        let strip = rerun::LineStrips2D::new([path.clone()])
            .with_colors([colour(ITERATE_COLOUR)])
            .with_radii([rerun::Radius::new_ui_points(1.0)]);
        let points = rerun::Points2D::new(path)
            .with_colors([colour(ITERATE_COLOUR)])
            .with_radii([rerun::Radius::new_ui_points(3.0)])
            .with_labels(iterates.iter().map(|r| format!("iteration {}", r.iteration)))
            .with_show_labels(false);
        rec.log_static("optimise/path", &[&strip as &dyn rerun::AsComponents, &points]).map_err(self.fail())?;
        rec.log_static(
            "optimise/trial_points",
            &rerun::Points2D::new(trials.iter().map(|r| plane(&r.eval)))
                .with_colors([colour(TRIAL_COLOUR)])
                .with_radii([rerun::Radius::new_ui_points(2.0)])
                .with_labels(trials.iter().map(|r| format!("trial, evaluation {}", r.evaluation)))
                .with_show_labels(false),
        )
        .map_err(self.fail())?;
        rec.log_static(
            "optimise/current",
            &rerun::Points2D::update_fields()
                .with_colors([colour(CURRENT_COLOUR)])
                .with_radii([rerun::Radius::new_ui_points(6.0)]),
        )
        .map_err(self.fail())?;
        for (rows, is_iterate) in [(&iterates, true), (&trials, false)] {
            if rows.is_empty() {
                continue;
            }
            let cols = rerun::Points2D::update_fields()
                .with_positions(rows.iter().map(|r| plane(&r.eval)))
                .columns_of_unit_batches()
                .map_err(self.fail())?;
            rec.send_columns("optimise/current", timelines(rows, is_iterate), cols).map_err(self.fail())?;
        }
        for (entity, e, label, c) in [
            ("optimise/base", &opt.initial, "base design", BASE_COLOUR),
            ("optimise/best", &opt.best, "SLSQP optimum", OPTIMUM_COLOUR),
        ] {
            rec.log_static(
                entity,
                &rerun::Points2D::new([plane(e)])
                    .with_colors([colour(c)])
                    .with_radii([rerun::Radius::new_ui_points(5.0)])
                    .with_labels([label]),
            )
            .map_err(self.fail())?;
        }
        let row = |label: &str, e: &Evaluation| {
            let mut s = format!(
                "| {label} | {:.4} | {:.4} | {:.4} | {:.1} |",
                e.scales.spring, e.scales.damper, e.indices.body_accel_wrms_m_s2, e.indices.tyre_force_range_n
            );
            if model == Model::Half {
                s += &format!(" {:.4} |", e.indices.roll_rms_rad.to_degrees());
            }
            s + &format!(" {:.5} |\n", e.objective)
        };
        let (roll_head, roll_rule) = if model == Model::Half { (" roll RMS (deg) |", "---|") } else { ("", "") };
        let text = format!(
            "# SLSQP, {} car\n\n{}: {} iterations, {} evaluations ({} rows: {} iterates, {} line-search \
             trials).\n\n| | spring scale | damper scale | a_w (m/s^2) | tyre-force range (N) |{roll_head} \
             objective |\n|---|---|---|---|---|{roll_rule}---|\n{}{}",
            model.name(),
            opt.status,
            opt.iterations,
            opt.evaluations,
            opt.history.len(),
            iterates.len(),
            trials.len(),
            row("base", &opt.initial),
            row("optimised", &opt.best),
        );
        rec.log_static("optimise/summary", &rerun::TextDocument::from_markdown(text)).map_err(self.fail())
    }

    /// Logs a grid map under `grid/`: every `grid.csv` column but the scales as an n x n tensor
    /// (rows: damper scale, columns: spring scale), the cells as points coloured by objective in the
    /// (spring scale, damper scale) plane, and the best cell.
    pub fn log_grid(&self, model: Model, map: &GridMap) -> Result<()> {
        let rec = &self.rec;
        let shape = vec![map.damper.len() as u64, map.spring.len() as u64];
        for (name, f) in history_series(model) {
            if name.ends_with("_scale") {
                continue;
            }
            let values: Vec<f64> = map.cells.iter().map(f).collect();
            let data = rerun::TensorData::new(shape.clone(), rerun::TensorBuffer::F64(values.into()))
                .with_dim_names(["damper_scale", "spring_scale"]);
            rec.log_static(format!("grid/{name}"), &rerun::Tensor::new(data)).map_err(self.fail())?;
        }
        let feasible = |e: &Evaluation| e.is_feasible() && e.objective.is_finite();
        let (lo, hi) = map
            .cells
            .iter()
            .filter(|e| feasible(e))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), e| (lo.min(e.objective), hi.max(e.objective)));
        let span = if hi > lo { hi - lo } else { 1.0 };
        let step = |a: &[f64]| if a.len() > 1 { (a[1] - a[0]).abs() } else { 1.0 };
        let radius = 0.5 * step(&map.spring).min(step(&map.damper));
        rec.log_static(
            "grid/cells",
            &rerun::Points2D::new(map.cells.iter().map(plane))
                .with_colors(
                    map.cells
                        .iter()
                        .map(|e| if feasible(e) { ramp((e.objective - lo) / span) } else { colour([200, 200, 200]) }),
                )
                .with_radii([rerun::Radius::new_scene_units(radius as f32)])
                .with_labels(map.cells.iter().map(|e| format!("I = {:.5}", e.objective)))
                .with_show_labels(false)
                .with_draw_order(5.0),
        )
        .map_err(self.fail())?;
        rec.log_static(
            "grid/best",
            &rerun::Points2D::new([plane(&map.best)])
                .with_colors([colour(GRID_BEST_COLOUR)])
                .with_radii([rerun::Radius::new_ui_points(5.0)])
                .with_labels([format!("best grid cell, I = {:.5}", map.best.objective)]),
        )
        .map_err(self.fail())
    }
}
