//! Course geometry: the ISO 3888-1 double lane change, the ISO 3888-2 obstacle avoidance, a
//! straight ride track and the ISO 4138 circle, with their cones and the driver's reference path;
//! and the road under them (smooth, a tapered rough section, discrete disturbances).
//!
//! ISO 3888-1 geometry (REFERENCE section 4), vehicle width b: section 1, 15 m long,
//! 1.1 b + 0.25 wide; section 2, a 30 m gap; section 3, 25 m long, 1.2 b + 0.25 wide, its centre
//! line offset 3.5 m to the left of section 1's (ridelab's convention: the standard's text on
//! where the 3.5 m is measured could not be confirmed); section 4, a 25 m gap; section 5, 15 m
//! long, 1.3 b + 0.25 wide, aligned with section 1; then a 15 m exit. Cones stand on both lane
//! edges at the start, middle and end of sections 1, 3 and 5.

use super::driver::{CirclePath, LateralPath, Path};
use super::spec::{CourseSpec, ManoeuvreSpec};
use crate::foundation::error::{Error, Result};
use crate::foundation::road::{Profile, RoadSpec, RoadSurface};
use serde::Serialize;

/// The lane edge a cone marks, seen in the direction of travel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ConeEdge {
    /// Left edge (larger y).
    Left,
    /// Right edge.
    Right,
}

/// Where along its section a cone stands.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ConeStation {
    /// The section's beginning.
    Start,
    /// Its middle.
    Middle,
    /// Its end.
    End,
}

/// A cone of the course.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Cone {
    /// Position (m).
    pub x_m: f64,
    /// Lateral position (m).
    pub y_m: f64,
    /// Section of the course it marks (1, 3 or 5).
    pub section: u8,
    /// Lane edge it marks.
    pub edge: ConeEdge,
    /// Where along the section it stands.
    pub station: ConeStation,
}

impl Cone {
    /// A label: `s3 left start`.
    pub fn label(&self) -> String {
        let edge = match self.edge {
            ConeEdge::Left => "left",
            ConeEdge::Right => "right",
        };
        let station = match self.station {
            ConeStation::Start => "start",
            ConeStation::Middle => "middle",
            ConeStation::End => "end",
        };
        format!("s{} {edge} {station}", self.section)
    }
}

/// The cones of lane sections `(start, end, centre line y, width, section)`: at the start,
/// middle and end of each, on both edges.
fn lane_cones(sections: &[(f64, f64, f64, f64, u8)]) -> Vec<Cone> {
    let mut cones = Vec::new();
    for &(a, e, yc, w, section) in sections {
        for (x_m, station) in [(a, ConeStation::Start), (0.5 * (a + e), ConeStation::Middle), (e, ConeStation::End)] {
            for (y_m, edge) in [(yc + w / 2.0, ConeEdge::Left), (yc - w / 2.0, ConeEdge::Right)] {
                cones.push(Cone { x_m, y_m, section, edge, station });
            }
        }
    }
    cones
}

/// The half-cosine step from 0 to 1 as `u` goes from 0 to 1 (held outside), `(1 - cos(pi u)) / 2`:
/// the lane transitions of the reference paths and the tapers of rough sections.
fn half_cosine(u: f64) -> f64 {
    0.5 - 0.5 * (std::f64::consts::PI * u.clamp(0.0, 1.0)).cos()
}

/// The half-cosine step from `a` to `e` at `x`.
fn blend(x: f64, a: f64, e: f64) -> f64 {
    half_cosine((x - a) / (e - a))
}

/// Start of the lane-change and straight courses: CoG at x = 8 m on y = 0.
const START_M: [f64; 2] = [8.0, 0.0];

/// The course built for one vehicle: path, cones and start.
#[derive(Debug, Clone, PartialEq)]
pub struct Course {
    /// Reference path for the driver.
    pub path: Path,
    /// Cones.
    pub cones: Vec<Cone>,
    /// Where the run starts: CoG position (m), heading +x.
    pub start_m: [f64; 2],
    /// Where a lane-change course begins (m): its entry speed is measured there.
    pub entry_x_m: Option<f64>,
    /// Where a lane-change course ends (m), the end of its last lane: a run that does not get
    /// there has not completed the course.
    pub end_x_m: Option<f64>,
    /// The test section (m, CoG x) over which the headline metrics are taken: a lane change
    /// from its entry gate to the end of its exit lane, a straight course its rough section;
    /// `None`: the open-loop steer or the whole run sets it (`verification::metrics`).
    pub window_x_m: Option<(f64, f64)>,
}

/// A lane-change course on `path` with `cones`, entered at `x0` (m) and `length_m` long to the
/// end of its exit lane: that span is its test section.
fn lane_change(path: Path, cones: Vec<Cone>, x0: f64, length_m: f64) -> Course {
    let end = x0 + length_m;
    Course { path, cones, start_m: START_M, entry_x_m: Some(x0), end_x_m: Some(end), window_x_m: Some((x0, end)) }
}

/// Spacing of the reference path's samples (m).
const PATH_DX_M: f64 = 0.25;

impl ManoeuvreSpec {
    /// The course for a vehicle of width `width_m`; errors (at the key, [`Error::Invalid`]) when a
    /// lane is narrower than the vehicle or the road too narrow for the course.
    pub fn course(&self, width_m: f64) -> Result<Course> {
        let n = (self.road.length_m / PATH_DX_M) as usize + 1;
        let lateral = |y_m: Vec<f64>| Path::Lateral(LateralPath { x0_m: 0.0, dx_m: PATH_DX_M, y_m });
        match self.course {
            CourseSpec::Straight => Ok(Course {
                path: lateral(vec![0.0; n]),
                cones: vec![],
                start_m: START_M,
                entry_x_m: None,
                end_x_m: None,
                window_x_m: self.road.rough.as_ref().map(|r| (r.from_m, r.to_m)),
            }),
            CourseSpec::ConstantRadius { radius_m } => {
                let centre_m = [0.5 * self.road.length_m, 0.0];
                Ok(Course {
                    path: Path::Circle(CirclePath { centre_m, radius_m }),
                    cones: vec![],
                    start_m: [centre_m[0], -radius_m],
                    entry_x_m: None,
                    end_x_m: None,
                    window_x_m: None,
                })
            }
            CourseSpec::Iso3888_2 { entry_x_m: x0 } => {
                let (cones, y) = self.iso3888_2(width_m, x0, n)?;
                Ok(lane_change(lateral(y), cones, x0, 61.0))
            }
            CourseSpec::Iso3888_1 { entry_x_m: x0 } => {
                let (cones, y) = self.iso3888_1(width_m, x0, n)?;
                Ok(lane_change(lateral(y), cones, x0, 110.0))
            }
        }
    }

    /// ISO 3888-2 cones and reference path (`n` samples) for width `b` from entry `x0`: 12 m at
    /// 1.1 b + 0.25; 13.5 m gap; 11 m at b + 1, its right edge 1 m left of section 1's left
    /// edge; 12.5 m gap; 12 m exit 3 m wide whose right edge is aligned with section 1's right
    /// edge (ridelab's reading of the layout).
    fn iso3888_2(&self, b: f64, x0: f64, n: usize) -> Result<(Vec<Cone>, Vec<f64>)> {
        let w1 = 1.1 * b + 0.25;
        let w3 = b + 1.0;
        let w5 = 3.0;
        let y3 = 0.5 * w1 + 1.0 + 0.5 * w3;
        let y5 = -0.5 * w1 + 0.5 * w5;
        if y3 + 0.5 * w3 + 1.0 > self.road.width_m / 2.0 {
            return Err(Error::invalid(
                "road.width_m",
                format!("{} m is too narrow for the avoidance lane", self.road.width_m),
            ));
        }
        let sections =
            [(x0, x0 + 12.0, 0.0, w1, 1u8), (x0 + 25.5, x0 + 36.5, y3, w3, 3), (x0 + 49.0, x0 + 61.0, y5, w5, 5)];
        let y = (0..n)
            .map(|i| {
                let x = i as f64 * PATH_DX_M;
                y3 * blend(x, x0 + 10.0, x0 + 27.0) + (y5 - y3) * blend(x, x0 + 34.0, x0 + 51.0)
            })
            .collect();
        Ok((lane_cones(&sections), y))
    }

    /// ISO 3888-1 cones and reference path (`n` samples) for width `b` from entry `x0`. The path
    /// joins the lane centres by half-cosine transitions that begin 5 m before a section ends and
    /// finish 5 m into the next, using the lanes' slack (within 0.2 m of the lane centre at the
    /// cones) to lower the lateral acceleration asked for.
    fn iso3888_1(&self, b: f64, x0: f64, n: usize) -> Result<(Vec<Cone>, Vec<f64>)> {
        let widths = [1.1 * b + 0.25, 1.2 * b + 0.25, 1.3 * b + 0.25];
        for (w, s) in widths.iter().zip([1, 3, 5]) {
            if *w <= b {
                return Err(Error::invalid(
                    "course",
                    format!("lane of section {s} ({w:.2} m) is not wider than the vehicle ({b:.2} m)"),
                ));
            }
        }
        let offset = 3.5;
        if offset + widths[1] / 2.0 + 1.0 > self.road.width_m / 2.0 {
            return Err(Error::invalid(
                "road.width_m",
                format!("{} m is too narrow for the 3.5 m lane offset", self.road.width_m),
            ));
        }
        let sections = [
            (x0, x0 + 15.0, 0.0, widths[0], 1u8),
            (x0 + 45.0, x0 + 70.0, offset, widths[1], 3),
            (x0 + 95.0, x0 + 110.0, 0.0, widths[2], 5),
        ];
        let y = (0..n)
            .map(|i| {
                let x = i as f64 * PATH_DX_M;
                offset * (blend(x, x0 + 10.0, x0 + 50.0) - blend(x, x0 + 65.0, x0 + 100.0))
            })
            .collect();
        Ok((lane_cones(&sections), y))
    }

    /// The road surface for a vehicle of mean track `track_m`: the `measured` profile, or a
    /// smooth one with the rough section (half-cosine tapers of 5 m at its ends); then the
    /// disturbances.
    pub fn road_surface(&self, measured: Option<&Profile>, track_m: f64) -> RoadSurface {
        let r = &self.road;
        let mut profile = measured.cloned().unwrap_or_else(|| Profile::flat(r.length_m, r.dx_m));
        if let Some(rough) = &r.rough {
            let mut spec = RoadSpec::new(rough.spectrum.clone(), r.length_m, r.dx_m, rough.seed);
            spec.n_min_cycle_per_m = 0.05;
            let z = Profile::synthesize(&spec);
            for i in 0..profile.len() {
                let x = i as f64 * r.dx_m;
                let w = half_cosine((x - rough.from_m) / 5.0).min(half_cosine((rough.to_m - x) / 5.0));
                profile.z_left_m[i] = w * z.z_left_m[i];
                profile.z_right_m[i] = w * z.z_right_m[i];
            }
        }
        for d in &r.disturbances {
            profile.add(d);
        }
        RoadSurface::new(profile, track_m, r.width_m, 0.0, 0.25)
    }
}
