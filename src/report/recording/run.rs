//! Recordings of full-vehicle runs (`ridelab run`, the series and searches, `verify`): the
//! entity trees of one run under its prefix and the blueprint that lays them out.

use super::decimate::{SERIES_BUCKET, decimate};
use super::{Layout, Recording, ViewProperties, f32x3, rr_error};
use crate::foundation::error::Result;
use crate::foundation::signal::Psd;
use crate::foundation::vehicle::Vehicle;
use crate::report::plot::{PSD_BAND_HZ, palette_rgb, psd_band};
use crate::verification::metrics::Metrics;
use crate::verification::procedure::RunResult;
use crate::verification::sim::VehicleState;

const CORNERS: [&str; 4] = ["fl", "fr", "rl", "rr"];

/// Timeline of a run's scene and time series: simulation time (s).
pub const SIM_TIME_TIMELINE: &str = "sim_time";
/// The 3D scene of a run recording is logged every this many 1 kHz samples (25 Hz, the frame
/// rate of film: the van still moves smoothly when played, at a quarter of the bytes of 100 Hz).
pub const SCENE_EVERY: usize = 40;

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

/// The time series of a run, in the blueprint's order (the ESC's, the last two, are logged only
/// for a run with an ESC on).
const CHANNELS: [Channel; 10] = [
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
    Channel {
        name: "yaw_rate_ref_deg_s",
        title: "ESC reference yaw rate (deg/s)",
        per_corner: false,
        value: |s, _| s.esc.map_or(f64::NAN, |e| e.yaw_rate_ref_rad_s.to_degrees()),
    },
    Channel {
        name: "esc_brake_n_m",
        title: "ESC brake torque request (N m)",
        per_corner: true,
        value: |s, k| s.esc.map_or(f64::NAN, |e| e.torque_n_m[k]),
    },
];

/// The ESC's channels (the last of [`CHANNELS`]).
const ESC_CHANNELS: usize = 2;

/// A PSD of a run: logged per corner under `<p>/psd/<name>/<corner>` as a static line strip of a
/// 2D plot (see [`psd_plot`]), with the plot's axes at `<p>/psd/<name>/axes`.
struct SpectrumKind {
    name: &'static str,
    title: &'static str,
    spectra: fn(&Metrics) -> &[Psd],
}

/// The PSDs of a run.
const SPECTRA: [SpectrumKind; 2] = [
    SpectrumKind {
        name: "body_db",
        title: "body vertical acceleration PSD (dB re 1 (m/s^2)^2/Hz), log frequency",
        spectra: |m| &m.body_accel_psd,
    },
    SpectrumKind {
        name: "wheel_db",
        title: "wheel vertical acceleration PSD (dB re 1 (m/s^2)^2/Hz), log frequency",
        spectra: |m| &m.wheel_accel_psd,
    },
];

/// The sub-tree of a channel's mark of the metrics window: `<p>/series/<name>/window`.
const WINDOW: &str = "window";

/// The colour of the `k`-th line of a figure (`report::plot`).
fn palette(k: usize) -> rerun::Color {
    let [r, g, b] = palette_rgb(k);
    rerun::Color::from_rgb(r, g, b)
}

/// The colour of a trace: for a single run the figures' colour of its corner (or the first);
/// in an overlay the colour of run `run`, lighter for each corner after the front left.
fn trace_colour(run: usize, runs: usize, corner: Option<usize>) -> rerun::Color {
    if runs == 1 {
        return palette(corner.unwrap_or(0));
    }
    let t = [0.0, 0.3, 0.5, 0.7][corner.unwrap_or(0)];
    let [r, g, b] = palette_rgb(run);
    let lighten = |c: u8| (f64::from(c) + t * (255.0 - f64::from(c))).round() as u8;
    rerun::Color::from_rgb(lighten(r), lighten(g), lighten(b))
}

/// The names of an overlay's runs in legends: what tells their prefixes apart (`default` and
/// `optimised` for `default/fishhook` and `optimised/fishhook`, the run directories of a series),
/// empty for a single run.
fn run_names(prefixes: &[String]) -> Vec<String> {
    let parts: Vec<Vec<&str>> = prefixes.iter().map(|p| p.split('/').collect()).collect();
    if parts.len() < 2 {
        return vec![String::new(); parts.len()];
    }
    let shortest = parts.iter().map(Vec::len).min().unwrap_or(0);
    let shared = |at: &dyn Fn(&Vec<&str>, usize) -> String| {
        (0..shortest).take_while(|&i| parts.iter().all(|p| at(p, i) == at(&parts[0], i))).count()
    };
    let lead = shared(&|p, i| p[i].to_string());
    let trail = shared(&|p, i| p[p.len() - 1 - i].to_string()).min(shortest.saturating_sub(lead + 1));
    parts.iter().map(|p| p[lead..p.len() - trail].join("/")).collect()
}

/// A trace's name in a legend: its run (in an overlay), then its corner (if any), else `single`.
fn trace_name(run: &str, corner: Option<&str>, single: &str) -> String {
    match (run.is_empty(), corner) {
        (true, Some(c)) => c.to_string(),
        (true, None) => single.to_string(),
        (false, Some(c)) => format!("{run} {c}"),
        (false, None) => run.to_string(),
    }
}

/// One layout of a run recording's blueprint: the runs logged under `prefixes` overlaid in one
/// 3D view and in every plot.
#[derive(Debug, Clone)]
pub struct Overlay {
    /// Tab name.
    pub name: String,
    /// Prefixes passed to [`Recording::log_run`].
    pub prefixes: Vec<String>,
}

/// An entity path as an absolute path (the prefixes are relative).
fn absolute(path: &str) -> String {
    format!("/{}", path.trim_start_matches('/'))
}

/// The blueprint of one overlay: on the left the 3D scene, centred on the first run's chassis,
/// above the PSDs (as tabs); on the right a grid of the time series. Every trace is named and
/// coloured per view (the run's colour in an overlay, the corner's in a single run).
fn overlay_layout(o: &Overlay, esc: bool, properties: &mut ViewProperties) -> rerun::blueprint::ContainerLike {
    use rerun::blueprint::{Grid, Horizontal, Spatial2DView, Spatial3DView, Tabs, TimeSeriesView, Vertical};
    let names = run_names(&o.prefixes);
    let runs = o.prefixes.len();
    let origin = o.prefixes.first().map_or_else(|| "/".to_string(), |p| absolute(&scene(p, "chassis")));
    let scene: rerun::blueprint::ContainerLike = Spatial3DView::new("scene (follows the chassis)")
        .with_origin(origin)
        .with_contents(o.prefixes.iter().map(|p| absolute(&format!("{p}/{SCENE}/**"))))
        .into();
    // The eye in the chassis frame (x forward, y left, z up): behind, to the left and above.
    properties.set(&scene, "EyeControls3D", &eye());
    let plotted = if esc { CHANNELS.len() } else { CHANNELS.len() - ESC_CHANNELS };
    let plots = CHANNELS[..plotted].iter().map(|ch| {
        // No legends: in these small plots even three entries covered the traces. The title
        // names a single trace and says how several are coloured; hovering a trace names it.
        let traces = runs * if ch.per_corner { CORNERS.len() } else { 1 };
        let title =
            if traces > 1 { format!("{}: {}", ch.title, colour_key(&names, ch.per_corner)) } else { ch.title.into() };
        let trees = o.prefixes.iter().map(|p| absolute(&format!("{p}/{SERIES}/{}/**", ch.name)));
        let mut view = TimeSeriesView::new(title).with_contents(trees);
        for (k, (p, run)) in o.prefixes.iter().zip(&names).enumerate() {
            for (c, entity) in ch.entities(p).iter().enumerate() {
                let corner = ch.per_corner.then_some(c);
                let style = rerun::SeriesLines::new()
                    .with_colors([trace_colour(k, runs, corner)])
                    .with_names([trace_name(run, corner.map(|c| CORNERS[c]), short_title(ch.title))]);
                view = view.with_override(absolute(entity), &style);
            }
        }
        let view = view.into();
        properties.set(&view, "PlotLegend", &legend_hidden());
        view
    });
    let psds = SPECTRA.iter().map(|s| {
        let trees = o.prefixes.iter().map(|p| absolute(&format!("{p}/{PSD}/{}/**", s.name)));
        let mut view = Spatial2DView::new(s.title).with_contents(trees);
        for (k, p) in o.prefixes.iter().enumerate() {
            for (c, entity) in entities(p, PSD, s.name, true).iter().enumerate() {
                let style = rerun::LineStrips2D::update_fields().with_colors([trace_colour(k, runs, Some(c))]);
                view = view.with_override(absolute(entity), &style);
            }
        }
        view.into()
    });
    Horizontal::new([
        Vertical::new([scene, Tabs::new(psds).into()]).with_row_shares([3.0, 2.0]).into(),
        Grid::new(plots).with_grid_columns(2).into(),
    ])
    .with_column_shares([1.0, 1.0])
    .with_name(o.name.as_str())
    .into()
}

/// How the traces of a plot are coloured (the plots have no legend): `fl blue, fr red, rl green,
/// rr orange` for one run's corners; `default blue, optimised red, fl to rr dark to light` for
/// an overlay.
fn colour_key(names: &[String], per_corner: bool) -> String {
    const COLOURS: [&str; 6] = ["blue", "red", "green", "orange", "purple", "brown"];
    if names.len() == 1 {
        return CORNERS
            .iter()
            .zip(COLOURS)
            .map(|(c, k)| format!("{} {k}", c.to_lowercase()))
            .collect::<Vec<_>>()
            .join(", ");
    }
    let mut key: Vec<String> = names.iter().zip(COLOURS.iter().cycle()).map(|(n, c)| format!("{n} {c}")).collect();
    if per_corner {
        key.push("fl to rr dark to light".into());
    }
    key.join(", ")
}

/// A plot title without its unit: `roll angle` of `roll angle (deg)`.
fn short_title(title: &str) -> &str {
    title.split(" (").next().unwrap_or(title)
}

/// The default blueprint of a run recording (`ridelab run`, the FMVSS 126 series, `verify`): one
/// layout per overlay, as tabs when there are several (see docs/recordings.md); the time panel
/// on [`SIM_TIME_TIMELINE`].
pub fn run_blueprint(overlays: &[Overlay]) -> Layout {
    run_blueprint_with_esc(overlays, false)
}

/// [`run_blueprint`], with the ESC's plots when `esc` (runs of a vehicle with ESC on).
pub fn run_blueprint_with_esc(overlays: &[Overlay], esc: bool) -> Layout {
    use rerun::blueprint::components::PanelState;
    use rerun::blueprint::{Blueprint, BlueprintPanel, ContainerLike, SelectionPanel, Tabs, TimePanel};
    let mut properties = ViewProperties::default();
    let root: ContainerLike = match overlays {
        [one] => overlay_layout(one, esc, &mut properties),
        _ => Tabs::new(overlays.iter().map(|o| overlay_layout(o, esc, &mut properties))).into(),
    };
    let blueprint = Blueprint::new(root)
        .with_auto_views(false)
        .with_auto_layout(false)
        .with_time_panel(TimePanel::new().with_timeline(SIM_TIME_TIMELINE).with_state(PanelState::Collapsed))
        .with_blueprint_panel(BlueprintPanel::new().with_state(PanelState::Collapsed))
        .with_selection_panel(SelectionPanel::new().with_state(PanelState::Collapsed));
    Layout::new(blueprint, properties)
}

/// The 3D view's eye, in the chassis frame (x forward, y left, z up): behind the van, to its left
/// and above, looking at the middle of the body.
fn eye() -> rerun::external::re_sdk_types::blueprint::archetypes::EyeControls3D {
    rerun::external::re_sdk_types::blueprint::archetypes::EyeControls3D::new()
        .with_position([-12.0f32, 9.0, 6.0])
        .with_look_target([2.0f32, 0.0, 0.0])
}

/// A plot legend turned off.
pub(super) fn legend_hidden() -> rerun::external::re_sdk_types::blueprint::archetypes::PlotLegend {
    rerun::external::re_sdk_types::blueprint::archetypes::PlotLegend::new().with_visible(false)
}

/// A PSD as a 2D plot, in plot units: x = [`X_PER_DECADE`] per decade from the lower end of
/// [`PSD_BAND_HZ`], y = [`Y_PER_DB`] times minus the level (a 2D view's y axis points down).
mod psd_plot {
    use super::PSD_BAND_HZ;

    /// Plot units per decade of frequency (the band's two decades are 100 units wide) and per dB.
    pub const X_PER_DECADE: f64 = 50.0;
    pub const Y_PER_DB: f64 = 0.6;
    /// Frequencies of the x ticks (Hz).
    pub const X_TICKS_HZ: [f64; 7] = [0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0];
    /// Spacing of the y grid lines (dB), of their labels, and the widest range shown (dB).
    pub const Y_STEP_DB: f64 = 10.0;
    pub const Y_LABEL_STEP_DB: f64 = 20.0;
    pub const Y_RANGE_DB: f64 = 80.0;

    pub fn x(f_hz: f64) -> f32 {
        (X_PER_DECADE * (f_hz / PSD_BAND_HZ.0).log10()) as f32
    }

    pub fn y(db: f64) -> f32 {
        (-db * Y_PER_DB) as f32
    }

    /// The y-axis range (dB) of levels `db`: whole steps around them, at most `Y_RANGE_DB`.
    pub fn range(db: impl Iterator<Item = f64>) -> (f64, f64) {
        let (lo, hi) =
            db.filter(|v| v.is_finite()).fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)));
        if !lo.is_finite() {
            return (-Y_RANGE_DB, 0.0);
        }
        let hi = (hi / Y_STEP_DB).ceil() * Y_STEP_DB;
        let lo = ((lo / Y_STEP_DB).floor() * Y_STEP_DB).max(hi - Y_RANGE_DB).min(hi - Y_STEP_DB);
        (lo, hi)
    }
}

impl Recording {
    /// Logs the frame, grid and tick labels of a PSD plot from `lo` to `hi` dB at `entity`.
    fn log_psd_axes(&self, entity: &str, lo: f64, hi: f64) -> Result<()> {
        use psd_plot::{X_TICKS_HZ, Y_LABEL_STEP_DB, Y_STEP_DB, x, y};
        let (x0, x1) = (x(PSD_BAND_HZ.0), x(PSD_BAND_HZ.1));
        let (y0, y1) = (y(lo), y(hi));
        let levels: Vec<f64> = (0..).map(|i| lo + Y_STEP_DB * f64::from(i)).take_while(|l| *l <= hi + 1e-9).collect();
        let frame = rerun::LineStrips2D::new([[[x0, y0], [x1, y0], [x1, y1], [x0, y1], [x0, y0]]])
            .with_colors([rerun::Color::from_rgb(120, 120, 120)])
            .with_radii([rerun::Radius::new_ui_points(0.75)]);
        let grid = X_TICKS_HZ
            .iter()
            .map(|&f| [[x(f), y0], [x(f), y1]])
            .chain(levels.iter().map(|&l| [[x0, y(l)], [x1, y(l)]]));
        let grid = rerun::LineStrips2D::new(grid)
            .with_colors([rerun::Color::from_rgb(150, 150, 150)])
            .with_radii([rerun::Radius::new_ui_points(0.4)])
            .with_draw_order(-1.0);
        // Tick labels with their units (the labels' boxes are too tall for axis titles as well).
        let mut at: Vec<[f32; 2]> = X_TICKS_HZ.iter().map(|&f| [x(f), y0 + 4.0]).collect();
        let mut labels: Vec<String> = X_TICKS_HZ.iter().map(|f| format!("{f}")).collect();
        if let Some(last) = labels.last_mut() {
            last.push_str(" Hz");
        }
        let labelled = levels.iter().filter(|l| (hi - **l) % Y_LABEL_STEP_DB < 1e-9);
        for &l in labelled {
            at.push([x0 - 9.0, y(l)]);
            labels.push(format!("{l:.0} dB"));
        }
        let ticks = rerun::Points2D::new(at)
            .with_radii([rerun::Radius::new_ui_points(0.0)])
            .with_colors([rerun::Color::from_rgb(70, 70, 70)])
            .with_labels(labels)
            .with_show_labels(true);
        self.rec
            .log_static(entity, &[&frame as &dyn rerun::AsComponents, &ticks])
            .and_then(|()| self.rec.log_static(format!("{entity}/grid"), &grid))
            .map_err(|x| rr_error(&self.path, x))
    }

    /// Logs one run (its course, road, telemetry and metrics) under `prefix`; the 3D scene every
    /// `scene_every`-th sample, the time series min-max decimated ([`decimate`], [`SERIES_BUCKET`]).
    pub fn log_run(&self, prefix: &str, vehicle: &Vehicle, result: &RunResult, scene_every: usize) -> Result<()> {
        let (course, road, t, m) = (&result.run.course, &result.run.road, &result.run.telemetry, &result.metrics);
        let e = |x: rerun::RecordingStreamError| rr_error(&self.path, x);
        let rec = &self.rec;
        // Static scene: road mesh (decimated), cones, path, chassis box.
        let (dx, dy) = (1.0, 0.5);
        let nx = (road.length_m() / dx) as usize + 1;
        let ny = (road.width_m() / dy) as usize + 1;
        let mut vertices = Vec::with_capacity(nx * ny);
        for i in 0..nx {
            for j in 0..ny {
                let (x, y) = (i as f64 * dx, -0.5 * road.width_m() + j as f64 * dy);
                vertices.push([x as f32, y as f32, road.height_m(x, y) as f32]);
            }
        }
        // A cross-section inside a stretch of identical ones (a flat road, its flat approach) adds
        // nothing to the surface: left out, the cells either side of it join, the same plane.
        let strip = |i: usize| &vertices[i * ny..(i + 1) * ny];
        let same = |a: usize, b: usize| strip(a).iter().zip(strip(b)).all(|(p, q)| p[2] == q[2]);
        let kept: Vec<usize> =
            (0..nx).filter(|&i| i == 0 || i == nx - 1 || !same(i - 1, i) || !same(i, i + 1)).collect();
        let vertices: Vec<[f32; 3]> = kept.iter().flat_map(|&i| strip(i).to_vec()).collect();
        let nx = kept.len();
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
        // Time series, min-max decimated (`SERIES_BUCKET`), as columns.
        let esc = t.states.iter().any(|s| s.esc.is_some());
        let logged = if esc { CHANNELS.len() } else { CHANNELS.len() - ESC_CHANNELS };
        for ch in &CHANNELS[..logged] {
            for (k, entity) in ch.entities(prefix).into_iter().enumerate() {
                let values: Vec<f64> = t.states.iter().map(|s| (ch.value)(s, k)).collect();
                let kept = decimate(&values, SERIES_BUCKET);
                let times =
                    rerun::TimeColumn::new_duration_secs(SIM_TIME_TIMELINE, kept.iter().map(|&i| t.states[i].t_s));
                let cols = rerun::Scalars::new(kept.iter().map(|&i| values[i]))
                    .columns_of_unit_batches()
                    .map_err(|x| rr_error(&self.path, x))?;
                rec.send_columns(entity, [times], cols).map_err(|x| rr_error(&self.path, x))?;
            }
        }
        // The metrics window, where it is not the whole run: a bracket over each plot's range.
        let (from, to) = (m.window.from_s, m.window.to_s);
        let (first, last) = (t.states.first().map_or(from, |s| s.t_s), t.states.last().map_or(to, |s| s.t_s));
        if to > from && (from > first || to < last) {
            // Not aggregated: averaged with its neighbours, a bracket's corners would go.
            let style = rerun::SeriesLines::new()
                .with_aggregation_policy(rerun::components::AggregationPolicy::Off)
                .with_colors([rerun::Color::from_rgb(160, 160, 160)])
                .with_names([format!("metrics window {from:.2}-{to:.2} s")]);
            for ch in &CHANNELS[..logged] {
                let corners = if ch.per_corner { 0..CORNERS.len() } else { 0..1 };
                let (lo, hi) = t
                    .states
                    .iter()
                    .flat_map(|s| corners.clone().map(move |k| (ch.value)(s, k)))
                    .filter(|v| v.is_finite())
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)));
                if !lo.is_finite() {
                    continue;
                }
                let entity = format!("{prefix}/{SERIES}/{}/{WINDOW}", ch.name);
                rec.log_static(entity.as_str(), &style).map_err(e)?;
                // 1 ms apart: the viewer does not keep the order of rows at one time.
                let times = rerun::TimeColumn::new_duration_secs(SIM_TIME_TIMELINE, [from, from + 1e-3, to - 1e-3, to]);
                let cols = rerun::Scalars::new([lo, hi, hi, lo])
                    .columns_of_unit_batches()
                    .map_err(|x| rr_error(&self.path, x))?;
                rec.send_columns(entity, [times], cols).map_err(|x| rr_error(&self.path, x))?;
            }
        }
        // PSDs in the band of the figures, as 2D plots of level (dB) against log frequency.
        for kind in &SPECTRA {
            let spectra = (kind.spectra)(m);
            let db = |d: f64| 10.0 * d.max(1e-30).log10();
            let banded: Vec<(&[f64], &[f64])> = spectra.iter().map(|p| psd_band(&p.frequency, &p.density)).collect();
            let (lo, hi) = psd_plot::range(banded.iter().flat_map(|(_, d)| d.iter().map(|&d| db(d))));
            for ((f, d), entity) in banded.iter().zip(entities(prefix, PSD, kind.name, true)) {
                let strip: Vec<[f32; 2]> =
                    f.iter().zip(*d).map(|(&f, &d)| [psd_plot::x(f), psd_plot::y(db(d).max(lo))]).collect();
                let line = rerun::LineStrips2D::new([strip]).with_radii([rerun::Radius::new_ui_points(1.0)]);
                rec.log_static(entity, &line).map_err(e)?;
            }
            self.log_psd_axes(&format!("{prefix}/{PSD}/{}/axes", kind.name), lo, hi)?;
        }
        Ok(())
    }
}
