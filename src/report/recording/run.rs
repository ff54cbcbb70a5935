//! Recordings of full-vehicle runs (`ridelab run`, the series and searches, `verify`): the
//! entity trees of one run under its prefix and the blueprint that lays them out.

use super::{Recording, f32x3, rr_error};
use crate::foundation::error::Result;
use crate::foundation::signal::Psd;
use crate::foundation::vehicle::Vehicle;
use crate::verification::metrics::Metrics;
use crate::verification::procedure::RunResult;
use crate::verification::sim::VehicleState;

const CORNERS: [&str; 4] = ["fl", "fr", "rl", "rr"];

/// Timeline of a run's scene and time series: simulation time (s).
pub const SIM_TIME_TIMELINE: &str = "sim_time";
/// The 3D scene of a run recording is logged every this many 1 kHz samples (100 Hz).
pub const SCENE_EVERY: usize = 10;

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
    spectra: fn(&Metrics) -> &[Psd],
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

impl Recording {
    /// Logs one run (its course, road, telemetry and metrics) under `prefix`; the 3D scene every
    /// `scene_every`-th sample.
    pub fn log_run(&self, prefix: &str, vehicle: &Vehicle, result: &RunResult, scene_every: usize) -> Result<()> {
        let (course, road, t, m) = (&result.run.course, &result.run.road, &result.run.telemetry, &result.metrics);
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
        let frames: Vec<&crate::verification::sim::VehicleState> =
            t.states.iter().step_by(scene_every.max(1)).collect();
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
                    p.frequency.iter().map(|f| (f * 1e3).round() as i64),
                );
                let db = p.density.iter().map(|d| 10.0 * d.max(1e-30).log10());
                let cols = rerun::Scalars::new(db).columns_of_unit_batches().map_err(|x| rr_error(&self.path, x))?;
                rec.send_columns(entity, [freq], cols).map_err(|x| rr_error(&self.path, x))?;
            }
        }
        Ok(())
    }
}
