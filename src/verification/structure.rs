//! The vehicle's rigid-body structure, read from URDF (urdf-rs): chassis, front wheel carriers on
//! prismatic joints, a solid rear axle with heave and roll, and four wheels on continuous joints.
//! Force laws and tyres are not URDF's business: they live in the vehicle TOML, and the two files
//! are cross-checked here (masses, inertias, track, axle positions, suspension axes).
//!
//! Expected names (ISO 8855 frames, chassis frame at the sprung centre of gravity):
//! links `chassis`, `front_{left,right}_carrier`, `front_{left,right}_wheel`, `rear_axle_heave`
//! (massless), `rear_axle`, `rear_{left,right}_wheel`; joints `front_{left,right}_suspension`
//! (prismatic, axis positive in compression), `rear_axle_bounce` (prismatic, chassis ->
//! rear_axle_heave), `rear_axle_roll` (revolute about x, rear_axle_heave -> rear_axle) and
//! `*_wheel_spin` (continuous about y).

use crate::foundation::error::{Error, InFile, Result};
use crate::foundation::vehicle::mass::Combination;
use crate::foundation::vehicle::{AppliedLoadCase, Vehicle};
use std::path::{Path, PathBuf};

/// Mass properties of one rigid body (principal axes aligned with its frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassData {
    /// Mass (kg).
    pub mass_kg: f64,
    /// Principal inertias about x, y, z through the centre of mass (kg m^2).
    pub inertia_kg_m2: [f64; 3],
}

/// One front corner.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrontCorner {
    /// Wheel carrier plus wheel, lumped into the body that slides on the joint.
    pub carrier: MassData,
    /// Joint origin in the chassis frame (m): the wheel centre at the design position.
    pub anchor_m: [f64; 3],
    /// Unit joint axis in the chassis frame, positive in compression.
    pub axis: [f64; 3],
    /// Hard travel limits (m) along the axis (negative = rebound).
    pub limits_m: [f64; 2],
    /// Wheel spin inertia (kg m^2).
    pub spin_inertia_kg_m2: f64,
}

/// The solid rear axle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RearAxle {
    /// Axle plus both wheels; inertia about the axle centre.
    pub body: MassData,
    /// Axle centre (joint origin) in the chassis frame at the design position (m).
    pub anchor_m: [f64; 3],
    /// Heave limits (m).
    pub heave_limits_m: [f64; 2],
    /// Roll limits (rad).
    pub roll_limits_rad: [f64; 2],
    /// Lateral offsets of the left and right wheel centres from the axle centre (m).
    pub wheel_y_m: [f64; 2],
    /// Wheel spin inertia (kg m^2).
    pub spin_inertia_kg_m2: f64,
}

/// The structure of a vehicle.
#[derive(Debug, Clone, PartialEq)]
pub struct Structure {
    /// The URDF file.
    pub path: PathBuf,
    /// Sprung body (with a load case: chassis and payload combined, inertias about the combined
    /// centre of gravity in the chassis axes).
    pub chassis: MassData,
    /// Product of inertia of the sprung body, integral of x z dm about its centre of gravity
    /// (kg m^2): 0 from the URDF, which has principal axes along the link frame; a payload above or
    /// below and ahead of or behind the centre of gravity adds to it.
    pub chassis_product_xz_kg_m2: f64,
    /// Chassis visual box (m): full lengths, and its centre in the chassis frame.
    pub chassis_box_m: ([f64; 3], [f64; 3]),
    /// Front left, front right.
    pub front: [FrontCorner; 2],
    /// Rear axle.
    pub rear: RearAxle,
    /// Wheel radius of the visuals (m).
    pub wheel_visual_radius_m: f64,
}

/// Checks the URDF's tree before its parts are read: link and joint names unique, every joint
/// joining links that exist, and every link but the root `chassis` the child of exactly one
/// joint (a link joined to nothing would be silently left out of the model).
fn check_tree(robot: &urdf_rs::Robot) -> Result<()> {
    for (i, l) in robot.links.iter().enumerate() {
        if robot.links[..i].iter().any(|o| o.name == l.name) {
            return Err(Error::invalid(format!("link {}", l.name), "defined twice"));
        }
    }
    for (i, j) in robot.joints.iter().enumerate() {
        if robot.joints[..i].iter().any(|o| o.name == j.name) {
            return Err(Error::invalid(format!("joint {}", j.name), "defined twice"));
        }
        let mut numbers: Vec<f64> =
            j.origin.xyz.0.iter().chain(j.origin.rpy.0.iter()).chain(j.axis.xyz.0.iter()).copied().collect();
        numbers.extend([j.limit.lower, j.limit.upper, j.limit.effort, j.limit.velocity]);
        if let Some(x) = numbers.iter().find(|x| !x.is_finite()) {
            return Err(Error::invalid(format!("joint {}", j.name), format!("holds the non-finite number {x}")));
        }
        for end in [&j.parent.link, &j.child.link] {
            if !robot.links.iter().any(|l| &l.name == end) {
                return Err(Error::invalid(
                    format!("joint {}", j.name),
                    format!("joins link {end}, which is not defined"),
                ));
            }
        }
    }
    for l in &robot.links {
        check_link_numbers(l)?;
        let parents = robot.joints.iter().filter(|j| j.child.link == l.name).count();
        match (l.name == "chassis", parents) {
            (true, 0) | (false, 1) => {}
            (true, _) => return Err(Error::invalid("link chassis", "is the root: no joint may have it as child")),
            (false, 0) => {
                return Err(Error::invalid(format!("link {}", l.name), "joined to nothing (no joint has it as child)"));
            }
            (false, n) => return Err(Error::invalid(format!("link {}", l.name), format!("child of {n} joints"))),
        }
    }
    Ok(())
}

/// Every number of a link finite (mass, inertia, origins, visual sizes) and its visual box and
/// cylinder sizes positive.
fn check_link_numbers(l: &urdf_rs::Link) -> Result<()> {
    let mut numbers: Vec<f64> = vec![l.inertial.mass.value];
    numbers.extend(l.inertial.origin.xyz.0.iter().chain(l.inertial.origin.rpy.0.iter()));
    let i = &l.inertial.inertia;
    numbers.extend([i.ixx, i.ixy, i.ixz, i.iyy, i.iyz, i.izz]);
    for v in &l.visual {
        numbers.extend(v.origin.xyz.0.iter().chain(v.origin.rpy.0.iter()));
        match &v.geometry {
            urdf_rs::Geometry::Box { size } if size.0.iter().any(|x| x.is_nan() || *x <= 0.0) => {
                return Err(Error::invalid(format!("link {}: visual box", l.name), "sizes must be > 0"));
            }
            urdf_rs::Geometry::Cylinder { radius, length }
                if radius.is_nan() || length.is_nan() || *radius <= 0.0 || *length <= 0.0 =>
            {
                return Err(Error::invalid(
                    format!("link {}: visual cylinder", l.name),
                    "radius and length must be > 0",
                ));
            }
            urdf_rs::Geometry::Box { size } => numbers.extend(size.0),
            urdf_rs::Geometry::Cylinder { radius, length } => numbers.extend([*radius, *length]),
            _ => {}
        }
    }
    if let Some(x) = numbers.iter().find(|x| !x.is_finite()) {
        return Err(Error::invalid(format!("link {}", l.name), format!("holds the non-finite number {x}")));
    }
    Ok(())
}

fn link<'a>(robot: &'a urdf_rs::Robot, name: &str) -> Result<&'a urdf_rs::Link> {
    robot.links.iter().find(|l| l.name == name).ok_or_else(|| Error::invalid(format!("link {name}"), "missing"))
}

fn joint<'a>(
    robot: &'a urdf_rs::Robot,
    name: &str,
    kind: urdf_rs::JointType,
    parent: &str,
    child: &str,
) -> Result<&'a urdf_rs::Joint> {
    let j = robot
        .joints
        .iter()
        .find(|j| j.name == name)
        .ok_or_else(|| Error::invalid(format!("joint {name}"), "missing"))?;
    if j.joint_type != kind {
        return Err(Error::invalid(format!("joint {name}"), format!("must be {kind:?}, is {:?}", j.joint_type)));
    }
    if j.parent.link != parent || j.child.link != child {
        return Err(Error::invalid(
            format!("joint {name}"),
            format!("must join {parent} -> {child}, joins {} -> {}", j.parent.link, j.child.link),
        ));
    }
    if j.origin.rpy.0.iter().any(|r| r.abs() > 1e-12) {
        return Err(Error::invalid(
            format!("joint {name}"),
            "origin rpy must be zero (frames parallel to the chassis)",
        ));
    }
    Ok(j)
}

fn mass_data(l: &urdf_rs::Link) -> Result<MassData> {
    let i = &l.inertial.inertia;
    let key = format!("link {}: inertial", l.name);
    for (n, v) in [("mass", l.inertial.mass.value), ("ixx", i.ixx), ("iyy", i.iyy), ("izz", i.izz)] {
        if !v.is_finite() || v <= 0.0 {
            return Err(Error::invalid(&key, format!("{n} must be a finite number > 0, got {v}")));
        }
    }
    if [i.ixy, i.ixz, i.iyz].iter().any(|v| v.abs() > 1e-9) {
        return Err(Error::invalid(&key, "products of inertia must be zero (principal axes along the link frame)"));
    }
    if l.inertial.origin.xyz.0.iter().any(|v| v.abs() > 1e-9) {
        return Err(Error::invalid(&key, "the centre of mass must sit at the link origin"));
    }
    Ok(MassData { mass_kg: l.inertial.mass.value, inertia_kg_m2: [i.ixx, i.iyy, i.izz] })
}

fn unit(name: &str, v: [f64; 3]) -> Result<[f64; 3]> {
    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    if !(n.is_finite() && n > 1e-9) {
        return Err(Error::invalid(format!("joint {name}: axis"), "must be a non-zero vector"));
    }
    Ok([v[0] / n, v[1] / n, v[2] / n])
}

fn limits(name: &str, j: &urdf_rs::Joint) -> Result<[f64; 2]> {
    let (lo, hi) = (j.limit.lower, j.limit.upper);
    if !(lo.is_finite() && hi.is_finite() && lo < 0.0 && hi > 0.0) {
        return Err(Error::invalid(
            format!("joint {name}: limit"),
            format!("needs finite lower < 0 < upper, got [{lo}, {hi}]"),
        ));
    }
    Ok([lo, hi])
}

impl Structure {
    /// Reads a URDF file and extracts the structure.
    pub fn load(path: &Path) -> Result<Structure> {
        let text = crate::foundation::io::read_text(path)?;
        let robot = urdf_rs::read_from_string(&text)
            .map_err(|e| Error::input(path, "document", format!("not valid URDF: {e}")))?;
        Structure::from_robot(path, &robot).in_file(path)
    }

    /// The structure of `robot`, read from `path` (kept in [`Structure::path`]); errors name the
    /// URDF item ([`Error::Invalid`]: [`Structure::load`] names the file).
    fn from_robot(path: &Path, robot: &urdf_rs::Robot) -> Result<Structure> {
        use urdf_rs::JointType::{Continuous, Prismatic, Revolute};
        check_tree(robot)?;
        let chassis_link = link(robot, "chassis")?;
        let chassis = mass_data(chassis_link)?;
        let chassis_box_m = chassis_link
            .visual
            .iter()
            .find_map(|v| match &v.geometry {
                urdf_rs::Geometry::Box { size } => Some((size.0, v.origin.xyz.0)),
                _ => None,
            })
            .unwrap_or(([4.0, 1.8, 1.4], [0.0; 3]));
        let mut wheel_radius = 0.3;
        let mut wheel = |side: &str, axle: &str, parent: &str| -> Result<(MassData, [f64; 3])> {
            let name = format!("{axle}_{side}_wheel");
            let l = link(robot, &name)?;
            let m = mass_data(l)?;
            if let Some(r) = l.visual.iter().find_map(|v| match &v.geometry {
                urdf_rs::Geometry::Cylinder { radius, .. } => Some(*radius),
                _ => None,
            }) {
                wheel_radius = r;
            }
            let j = joint(robot, &format!("{name}_spin"), Continuous, parent, &name)?;
            let axis = unit(&j.name, j.axis.xyz.0)?;
            if (axis[1] - 1.0).abs() > 1e-9 {
                return Err(Error::invalid(format!("joint {}: axis", j.name), "a wheel spins about y (0 1 0)"));
            }
            Ok((m, j.origin.xyz.0))
        };
        let mut front = Vec::new();
        for side in ["left", "right"] {
            let carrier_name = format!("front_{side}_carrier");
            let carrier = mass_data(link(robot, &carrier_name)?)?;
            let (w, offset) = wheel(side, "front", &carrier_name)?;
            if offset.iter().any(|v| v.abs() > 1e-9) {
                return Err(Error::invalid(
                    format!("joint front_{side}_wheel_spin: origin"),
                    "the front wheel centre must be the carrier origin",
                ));
            }
            let name = format!("front_{side}_suspension");
            let j = joint(robot, &name, Prismatic, "chassis", &carrier_name)?;
            front.push(FrontCorner {
                carrier: MassData {
                    mass_kg: carrier.mass_kg + w.mass_kg,
                    inertia_kg_m2: [
                        carrier.inertia_kg_m2[0] + w.inertia_kg_m2[0],
                        carrier.inertia_kg_m2[1] + w.inertia_kg_m2[1],
                        carrier.inertia_kg_m2[2] + w.inertia_kg_m2[2],
                    ],
                },
                anchor_m: j.origin.xyz.0,
                axis: unit(&name, j.axis.xyz.0)?,
                limits_m: limits(&name, j)?,
                spin_inertia_kg_m2: w.inertia_kg_m2[1],
            });
        }
        let heave_link = link(robot, "rear_axle_heave")?;
        if heave_link.inertial.mass.value != 0.0 {
            return Err(Error::invalid(
                "link rear_axle_heave: inertial",
                "must be massless (it only joins heave and roll)",
            ));
        }
        let bounce = joint(robot, "rear_axle_bounce", Prismatic, "chassis", "rear_axle_heave")?;
        if unit("rear_axle_bounce", bounce.axis.xyz.0)? != [0.0, 0.0, 1.0] {
            return Err(Error::invalid("joint rear_axle_bounce: axis", "must be 0 0 1 (heave along chassis z)"));
        }
        let roll = joint(robot, "rear_axle_roll", Revolute, "rear_axle_heave", "rear_axle")?;
        if unit("rear_axle_roll", roll.axis.xyz.0)? != [1.0, 0.0, 0.0] || roll.origin.xyz.0 != [0.0; 3] {
            return Err(Error::invalid("joint rear_axle_roll", "must roll about x (1 0 0) at the heave link origin"));
        }
        let axle = mass_data(link(robot, "rear_axle")?)?;
        let (wl, ol) = wheel("left", "rear", "rear_axle")?;
        let (wr, or) = wheel("right", "rear", "rear_axle")?;
        for (o, side) in [(ol, "left"), (or, "right")] {
            if o[0].abs() > 1e-9 || o[2].abs() > 1e-9 {
                return Err(Error::invalid(
                    format!("joint rear_{side}_wheel_spin: origin"),
                    "rear wheels sit on the axle line (x = z = 0)",
                ));
            }
        }
        let wheels_roll =
            wl.mass_kg * ol[1] * ol[1] + wr.mass_kg * or[1] * or[1] + wl.inertia_kg_m2[0] + wr.inertia_kg_m2[0];
        let wheels_yaw =
            wl.mass_kg * ol[1] * ol[1] + wr.mass_kg * or[1] * or[1] + wl.inertia_kg_m2[2] + wr.inertia_kg_m2[2];
        let rear = RearAxle {
            body: MassData {
                mass_kg: axle.mass_kg + wl.mass_kg + wr.mass_kg,
                inertia_kg_m2: [
                    axle.inertia_kg_m2[0] + wheels_roll,
                    axle.inertia_kg_m2[1] + wl.inertia_kg_m2[1] + wr.inertia_kg_m2[1],
                    axle.inertia_kg_m2[2] + wheels_yaw,
                ],
            },
            anchor_m: bounce.origin.xyz.0,
            heave_limits_m: limits("rear_axle_bounce", bounce)?,
            roll_limits_rad: limits("rear_axle_roll", roll)?,
            wheel_y_m: [ol[1], or[1]],
            spin_inertia_kg_m2: wl.inertia_kg_m2[1],
        };
        Ok(Structure {
            path: path.to_path_buf(),
            chassis,
            chassis_product_xz_kg_m2: 0.0,
            chassis_box_m,
            front: [front[0], front[1]],
            rear,
            wheel_visual_radius_m: wheel_radius,
        })
    }

    /// The URDF that `vehicle`'s `[full_vehicle]` names, cross-checked against the vehicle file
    /// ([`Structure::check_against`]), at the URDF's own (reference) load.
    pub fn load_checked(vehicle: &Vehicle) -> Result<Structure> {
        let full = vehicle.full()?;
        let s = Structure::load(&vehicle.resolve(&full.urdf))?;
        s.check_against(vehicle, full.front_roll_centre_height_m)?;
        Ok(s)
    }

    /// The structure of `vehicle`: its URDF, cross-checked against the vehicle file as written
    /// ([`Structure::check_against`]), then carrying the load case's payload when one is applied
    /// ([`Structure::carry`]).
    pub fn for_vehicle(vehicle: &Vehicle) -> Result<Structure> {
        let mut s = Structure::load_checked(vehicle)?;
        if let Some(l) = &vehicle.load_case {
            s.carry(l);
        }
        Ok(s)
    }

    /// Checks that `vehicle`'s load case stays off this (reference) structure's hard travel
    /// limits: a static compression grown past a joint's upper limit (measured from the design
    /// position of the vehicle as written) would rest the body on it. An error at the case's
    /// `payload_kg`; nothing to check without a load case.
    pub fn check_load_case(&self, vehicle: &Vehicle) -> Result<()> {
        let Some(l) = &vehicle.load_case else { return Ok(()) };
        let reference = vehicle.unloaded();
        for (name, joint, extra, limit) in [
            (
                "front",
                "front_left_suspension",
                vehicle.front.static_compression_m() - reference.front.static_compression_m(),
                self.front[0].limits_m[1],
            ),
            (
                "rear",
                "rear_axle_bounce",
                vehicle.rear.static_compression_m() - reference.rear.static_compression_m(),
                self.rear.heave_limits_m[1],
            ),
        ] {
            if extra.is_nan() || extra >= limit {
                return Err(Error::input(
                    &vehicle.path,
                    format!("load_case[{}].payload_kg", l.index),
                    format!(
                        "case \"{}\": compresses the {name} springs {:.1} mm further than the vehicle as written, onto the URDF's hard travel limit (joint {joint}: upper = {:.0} mm)",
                        l.name,
                        1e3 * extra,
                        1e3 * limit
                    ),
                ));
            }
        }
        Ok(())
    }

    /// Adds a load case's payload to the chassis: the chassis frame moves to the combined centre
    /// of gravity (every anchor and the visual box shift by the opposite amount, so the body
    /// stays where it was) and the chassis takes the combined mass and inertias (parallel-axis
    /// theorem, with the URDF's own chassis mass).
    pub fn carry(&mut self, load: &AppliedLoadCase) {
        let combined = Combination::new(self.chassis.mass_kg, load.payload_kg, load.payload_position_m);
        let c = combined.cg_m;
        self.chassis = MassData {
            mass_kg: combined.mass_kg,
            inertia_kg_m2: combined.moments_kg_m2(self.chassis.inertia_kg_m2, load.payload_inertia_kg_m2),
        };
        self.chassis_product_xz_kg_m2 += combined.product_xz_transfer_kg_m2();
        let shift = |a: &mut [f64; 3]| {
            for (x, d) in a.iter_mut().zip(c) {
                *x -= d;
            }
        };
        for corner in &mut self.front {
            shift(&mut corner.anchor_m);
        }
        shift(&mut self.rear.anchor_m);
        shift(&mut self.chassis_box_m.1);
    }

    /// Cross-checks the structure against the vehicle TOML: every disagreement is an error naming
    /// the URDF item, the TOML key and both values.
    pub fn check_against(&self, v: &Vehicle, front_roll_centre_height_m: f64) -> Result<()> {
        let rel = |a: f64, b: f64| (a - b).abs() / b.abs().max(1e-12);
        for (what, urdf, key, toml, tol) in self.checks(v) {
            if rel(urdf, toml).is_nan() || rel(urdf, toml) > tol {
                return Err(Error::input(
                    &self.path,
                    what,
                    format!(
                        "{urdf} disagrees with {key} = {toml} in {} (tolerance {} %)",
                        v.path.display(),
                        tol * 100.0
                    ),
                ));
            }
        }
        self.check_front_axes(v.reference_spec().geometry.track_front_m, front_roll_centre_height_m)
    }

    /// The quantities the URDF and the TOML both give: (URDF item, URDF value, TOML key, TOML
    /// value, relative tolerance).
    fn checks(&self, v: &Vehicle) -> Vec<(String, f64, &'static str, f64, f64)> {
        let s = v.reference_spec();
        let mut checks: Vec<(String, f64, &'static str, f64, f64)> = vec![
            ("link chassis: mass".into(), self.chassis.mass_kg, "mass.sprung_kg", s.mass.sprung_kg, 0.005),
            (
                "front carriers + wheels: mass".into(),
                self.front[0].carrier.mass_kg + self.front[1].carrier.mass_kg,
                "mass.unsprung_front_axle_kg",
                s.mass.unsprung_front_axle_kg,
                0.01,
            ),
            (
                "rear axle + wheels: mass".into(),
                self.rear.body.mass_kg,
                "mass.unsprung_rear_axle_kg",
                s.mass.unsprung_rear_axle_kg,
                0.01,
            ),
            (
                "link chassis: ixx".into(),
                self.chassis.inertia_kg_m2[0],
                "inertia.sprung_roll_kg_m2",
                s.inertia.sprung_roll_kg_m2,
                0.01,
            ),
            (
                "link chassis: iyy".into(),
                self.chassis.inertia_kg_m2[1],
                "inertia.sprung_pitch_kg_m2",
                s.inertia.sprung_pitch_kg_m2,
                0.01,
            ),
            (
                "link chassis: izz".into(),
                self.chassis.inertia_kg_m2[2],
                "inertia.sprung_yaw_kg_m2",
                s.inertia.sprung_yaw_kg_m2,
                0.01,
            ),
            (
                "rear axle + wheels: roll inertia".into(),
                self.rear.body.inertia_kg_m2[0],
                "inertia.unsprung_roll_rear_kg_m2",
                s.inertia.unsprung_roll_rear_kg_m2,
                0.05,
            ),
            (
                "wheel spin inertia (iyy)".into(),
                self.rear.spin_inertia_kg_m2,
                "tyre.spin_inertia_kg_m2",
                s.tyre.spin_inertia_kg_m2,
                0.01,
            ),
        ];
        for (i, side) in ["left", "right"].iter().enumerate() {
            checks.push((
                format!("joint front_{side}_suspension: origin x"),
                self.front[i].anchor_m[0],
                "geometry.cg_to_front_axle_m",
                s.geometry.cg_to_front_axle_m,
                0.001,
            ));
        }
        checks.push((
            "joint rear_axle_bounce: origin x".into(),
            self.rear.anchor_m[0],
            "-geometry.cg_to_rear_axle_m",
            -s.geometry.cg_to_rear_axle_m,
            0.001,
        ));
        checks.push((
            "front wheel centres: track".into(),
            self.front[0].anchor_m[1] - self.front[1].anchor_m[1],
            "geometry.track_front_m",
            s.geometry.track_front_m,
            0.001,
        ));
        checks.push((
            "rear wheel centres: track".into(),
            self.rear.wheel_y_m[0] - self.rear.wheel_y_m[1],
            "geometry.track_rear_m",
            s.geometry.track_rear_m,
            0.001,
        ));
        checks
    }

    /// The front suspension axes lean so that the roll centre sits at the given height:
    /// `tan(theta) = 2 h_rc / t` (contact-patch path normal through the centre line), within
    /// 0.5 deg.
    fn check_front_axes(&self, t: f64, front_roll_centre_height_m: f64) -> Result<()> {
        let p = &self.path;
        let theta = (2.0 * front_roll_centre_height_m / t).atan();
        for (i, side) in ["left", "right"].iter().enumerate() {
            let a = self.front[i].axis;
            let sign = if i == 0 { 1.0 } else { -1.0 };
            let expected = [0.0, sign * theta.sin(), theta.cos()];
            let dot = a[0] * expected[0] + a[1] * expected[1] + a[2] * expected[2];
            if dot.clamp(-1.0, 1.0).acos() > 0.5f64.to_radians() {
                return Err(Error::input(
                    p,
                    format!("joint front_{side}_suspension: axis"),
                    format!(
                        "{a:?} does not give full_vehicle.front_roll_centre_height_m = {front_roll_centre_height_m} m (expected {expected:.6?})"
                    ),
                ));
            }
        }
        Ok(())
    }
}
