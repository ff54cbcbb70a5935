//! The full-vehicle model: a rapier3d multibody of chassis, two front wheel carriers on prismatic
//! joints and a solid rear axle with heave and roll, driven by ridelab's own force laws.
//!
//! Each step (explicit in the forces, semi-implicit Euler in rapier):
//! 1. steering: handwheel rate limit, ratio, Ackermann split;
//! 2. suspension: strut compression and rate from the body poses, [`Strut::force_n`] (the same
//!    force laws as the lumped models, scaled by an `optimised.toml` when given) applied equal and
//!    opposite at the attachment points; front antiroll bar from the left/right travel difference,
//!    rear bar as a torque on axle roll (seed eq 8);
//! 3. tyres: a vertical ray cast onto the road height field gives the contact point and normal;
//!    vertical spring and damper with lift-off; Magic Formula forces from relaxed slips; forces
//!    applied at the contact point on the carrier or axle;
//! 4. wheel spin: `I dw/dt = T_drive - T_brake - F_x R_e - T_rr` (brakes and rolling resistance
//!    clamp at standstill instead of reversing the wheel), open rear differential;
//! 5. aerodynamic drag on the chassis; rapier step; a guard on non-finite or runaway states.
//!
//! Joints are rapier **impulse** joints with 1 solver iteration (see README "Full-vehicle model"
//! for the accuracy/cost measurements behind that choice). Wheels are not rapier bodies: their
//! mass is lumped into the carrier or axle and their spin is a state of ours.

use crate::foundation::characteristic::Strut;
use crate::foundation::error::{Error, Result};
use crate::foundation::road::RoadSurface;
use crate::foundation::vehicle::{GRAVITY_M_S2, Vehicle};
use crate::verification::structure::Structure;
use crate::verification::tyre::{MagicFormula, SlipState};
use rapier3d_f64::prelude::*;

/// Corner order everywhere: front left, front right, rear left, rear right.
pub const CORNERS: [&str; 4] = ["FL", "FR", "RL", "RR"];

/// How rapier realises the suspension joints.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// Constraints solved iteratively with the bodies (rapier impulse joints).
    Impulse,
    /// Reduced coordinates (rapier multibody joints). Kept for the comparison in
    /// `cargo bench --bench vehicle` only: slower, and with ridelab's per-step forces the run does
    /// not reproduce the impulse-joint result (see README "Full-vehicle model").
    Multibody,
}

fn insert_joint(
    world: &mut PhysicsWorld,
    kind: JointKind,
    parent: RigidBodyHandle,
    child: RigidBodyHandle,
    joint: GenericJoint,
) -> Result<()> {
    match kind {
        JointKind::Impulse => {
            world.impulse_joints.insert(parent, child, joint, true);
            Ok(())
        }
        JointKind::Multibody => world
            .multibody_joints
            .insert(parent, child, joint, true)
            .map(|_| ())
            .ok_or_else(|| Error::numerical("building the multibody", "rapier refused a joint (loop in the tree?)")),
    }
}

/// Solver settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimOptions {
    /// Time step (s).
    pub dt_s: f64,
    /// rapier solver iterations.
    pub solver_iterations: usize,
    /// Impulse or multibody joints.
    pub joints: JointKind,
    /// Tyre forces in the road plane (Magic Formula). Off leaves only the vertical tyre spring
    /// and damper: the configuration of the linear 7-DOF ride model, used to check the
    /// multibody against it.
    pub horizontal_tyre_forces: bool,
}

impl Default for SimOptions {
    fn default() -> Self {
        SimOptions { dt_s: 1e-3, solver_iterations: 1, joints: JointKind::Impulse, horizontal_tyre_forces: true }
    }
}

/// Where and how fast the vehicle starts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StartPose {
    /// CoG position x, y on the road (m).
    pub x_m: f64,
    /// Lateral position (m).
    pub y_m: f64,
    /// Heading (rad, ISO 8855 yaw).
    pub yaw_rad: f64,
    /// Forward speed (m/s).
    pub speed_m_s: f64,
}

/// Driver inputs of one step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Inputs {
    /// Handwheel angle demand (rad, positive = left turn); rate-limited by the steering.
    pub handwheel_rad: f64,
    /// Drive demand 0..1 of the torque and power limits.
    pub drive: f64,
    /// Brake demand 0..1 of the largest brake torque.
    pub brake: f64,
}

/// One corner's read-out.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CornerState {
    /// Suspension compression from the design position (m).
    pub travel_m: f64,
    /// Strut force pushing body and wheel apart (N), antiroll bar excluded.
    pub strut_force_n: f64,
    /// Tyre forces in the contact frame: longitudinal, lateral, vertical (N).
    pub tyre_force_n: [f64; 3],
    /// Longitudinal slip (relaxed).
    pub kappa: f64,
    /// Slip angle (rad, relaxed).
    pub alpha_rad: f64,
    /// Wheel spin rate (rad/s).
    pub omega_rad_s: f64,
    /// Road-wheel steer angle (rad).
    pub steer_rad: f64,
    /// Camber (inclination) angle to the road (rad).
    pub camber_rad: f64,
    /// Contact point, world (m).
    pub contact_m: [f64; 3],
    /// Wheel centre, world (m).
    pub wheel_centre_m: [f64; 3],
    /// Wheel-centre vertical acceleration (m/s^2), from the carrier or axle.
    pub wheel_accel_z_m_s2: f64,
    /// Gap between tyre and road when the wheel is off the ground (m), else 0.
    pub lift_m: f64,
}

/// The vehicle's state as the driver, metrics and recordings see it. Body axes are ISO 8855
/// (x forward, y left, z up) of the chassis; angles in rad.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct VehicleState {
    /// Time (s).
    pub t_s: f64,
    /// CoG position, world (m).
    pub position_m: [f64; 3],
    /// Orientation as a unit quaternion (x, y, z, w).
    pub rotation_xyzw: [f64; 4],
    /// Roll, pitch, yaw (rad): Tait-Bryan z-y-x.
    pub roll_pitch_yaw_rad: [f64; 3],
    /// CoG velocity in body axes (m/s).
    pub velocity_body_m_s: [f64; 3],
    /// Angular velocity in body axes (rad/s): roll rate, pitch rate, yaw rate.
    pub angular_velocity_body_rad_s: [f64; 3],
    /// CoG acceleration in body axes (m/s^2), gravity excluded: the velocity change over the last
    /// step (zero before the first).
    pub acceleration_body_m_s2: [f64; 3],
    /// Sideslip angle at the CoG (rad).
    pub sideslip_rad: f64,
    /// Handwheel angle actually applied (rad).
    pub handwheel_rad: f64,
    /// Corners FL, FR, RL, RR.
    pub corners: [CornerState; 4],
}

/// The scalars of the driveline, brakes and aerodynamics used every step.
#[derive(Debug, Clone, Copy)]
struct Driveline {
    brake_front_share: f64,
    max_brake_torque_n_m: f64,
    max_drive_torque_n_m: f64,
    max_drive_power_w: f64,
    rolling_resistance_coefficient: f64,
    drag_area_m2: f64,
    air_density_kg_m3: f64,
}

#[derive(Debug, Clone, Copy, Default)]
struct Wheel {
    omega_rad_s: f64,
    slip: SlipState,
}

/// The full-vehicle simulation.
pub struct Simulation {
    world: PhysicsWorld,
    chassis: RigidBodyHandle,
    carriers: [RigidBodyHandle; 2],
    axle: RigidBodyHandle,
    structure: Structure,
    struts: [Strut; 2],
    /// Design (base-curve) static compressions, the zero of the joint coordinates (m).
    design_compression_m: [f64; 2],
    front_bar_n_m_per_rad: f64,
    rear_bar_n_m_per_rad: f64,
    rear_spring_half_track_m: f64,
    front_track_m: f64,
    tyre: MagicFormula,
    tyre_k_n_per_m: f64,
    tyre_c_n_s_per_m: f64,
    full: crate::foundation::vehicle::FullVehicleSpec,
    driveline: Driveline,
    horizontal_tyre_forces: bool,
    wheelbase_m: f64,
    road: RoadSurface,
    wheels: [Wheel; 4],
    handwheel_rad: f64,
    t_s: f64,
    last: VehicleState,
    prev_velocity: [Vector; 2],
    prev_wheel_vz: [f64; 4],
    /// Wall time spent in our force computations and in rapier's step (s).
    timing_s: [f64; 2],
}

fn v3(a: [f64; 3]) -> Vector {
    Vector::new(a[0], a[1], a[2])
}

fn arr(v: Vector) -> [f64; 3] {
    [v.x, v.y, v.z]
}

/// Applies `force` at world `point` to a body whose centre of mass is its origin. (rapier's
/// `add_force_at_point` takes the lever from the world centre of mass, which is only updated
/// during a step: wrong for forces applied before the first one.)
fn push(body: &mut RigidBody, force: Vector, point: Vector) {
    let lever = point - body.translation();
    body.add_force(force, false);
    body.add_torque(lever.cross(force), false);
}

fn body(mass: &crate::verification::structure::MassData, pose: Pose, linvel: Vector) -> RigidBodyBuilder {
    RigidBodyBuilder::dynamic()
        .pose(pose)
        .linvel(linvel)
        .additional_mass_properties(MassProperties::new(Vector::ZERO, mass.mass_kg, v3(mass.inertia_kg_m2)))
        .can_sleep(false)
}

impl Simulation {
    /// Builds the simulation of `vehicle` (its scales already applied) on `road`, in static
    /// equilibrium at `start`. The ground under the four wheels should be plane there (a flat
    /// lead-in), for the equilibrium is solved on the plane through the road heights below them.
    pub fn new(vehicle: &Vehicle, road: RoadSurface, start: StartPose, options: SimOptions) -> Result<Simulation> {
        let full = vehicle.full()?.clone();
        let structure = Structure::load(&vehicle.resolve(&full.urdf))?;
        structure.check_against(vehicle, full.front_roll_centre_height_m)?;
        let tyre = crate::verification::tyre::read_tir(&vehicle.resolve(&full.tyre_file))?;
        let g = GRAVITY_M_S2;
        let s = &vehicle.spec;
        let wheelbase = vehicle.wheelbase_m();
        // Statics: corner loads from the CoG position.
        let sprung_front = s.mass.sprung_kg * s.geometry.cg_to_rear_axle_m / wheelbase;
        let sprung_rear = s.mass.sprung_kg - sprung_front;
        let front_strut_load = 0.5 * sprung_front * g;
        let rear_strut_load = 0.5 * sprung_rear * g;
        let struts = [vehicle.front.strut.clone(), vehicle.rear.strut.clone()];
        let design = [
            vehicle.front.strut.with_scales(Default::default()).static_compression_m(front_strut_load),
            vehicle.rear.strut.with_scales(Default::default()).static_compression_m(rear_strut_load),
        ];
        let k_t = s.tyre.vertical_stiffness_n_per_m;
        let wheel_loads = [
            front_strut_load + structure.front[0].carrier.mass_kg * g,
            rear_strut_load + 0.5 * structure.rear.body.mass_kg * g,
        ];
        let r0 = tyre.unloaded_radius_m;
        // Joint coordinates at equilibrium: front springs carry the load component along the
        // inclined axis (the joint takes the rest), rear springs act along chassis z.
        let front_axis_z = structure.front[0].axis[2];
        let s_front = struts[0].static_compression_m(front_strut_load * front_axis_z) - design[0];
        let s_rear = struts[1].static_compression_m(rear_strut_load) - design[1];
        // Wheel-centre heights on the plane under the wheels.
        let (cy, sy) = (start.yaw_rad.cos(), start.yaw_rad.sin());
        let to_world = |p: [f64; 3]| [start.x_m + cy * p[0] - sy * p[1], start.y_m + sy * p[0] + cy * p[1], p[2]];
        let fa = structure.front[0].anchor_m;
        let ra = structure.rear.anchor_m;
        let ground = |p: [f64; 3]| {
            let w = to_world(p);
            road.height_m(w[0], w[1])
        };
        let zf = 0.5 * (ground([fa[0], fa[1], 0.0]) + ground([fa[0], -fa[1], 0.0])) + r0 - wheel_loads[0] / k_t;
        let zr = 0.5
            * (ground([ra[0], structure.rear.wheel_y_m[0], 0.0]) + ground([ra[0], structure.rear.wheel_y_m[1], 0.0]))
            + r0
            - wheel_loads[1] / k_t;
        // Chassis anchors at the front and rear axles (world z), then the chassis pitch and height.
        let a_front_z = zf - s_front * front_axis_z;
        let a_rear_z = zr - s_rear;
        let pitch = -((a_front_z - fa[2]) - (a_rear_z - ra[2])).atan2(fa[0] - ra[0]);
        let rot = Rotation::from_rotation_z(start.yaw_rad) * Rotation::from_rotation_y(pitch);
        let cog_z = a_front_z - (rot * v3(fa)).z;
        let cog = v3([start.x_m, start.y_m, cog_z]);
        let chassis_pose = Pose::from_parts(cog, rot);
        let v0 = rot * Vector::new(start.speed_m_s, 0.0, 0.0);
        let v0 = Vector::new(v0.x, v0.y, 0.0);

        let mut world = PhysicsWorld { gravity: Vector::new(0.0, 0.0, -g), ..Default::default() };
        world.integration_parameters.dt = options.dt_s;
        world.integration_parameters.num_solver_iterations = options.solver_iterations;
        let chassis = world.insert_body(body(&structure.chassis, chassis_pose, v0));
        let mut carriers = [chassis; 2];
        for (i, c) in structure.front.iter().enumerate() {
            let centre = chassis_pose.transform_point(v3(c.anchor_m)) + (rot * v3(c.axis)) * s_front;
            carriers[i] = world.insert_body(body(&c.carrier, Pose::from_parts(centre, rot), v0));
            let joint = PrismaticJointBuilder::new(v3(c.axis))
                .local_anchor1(v3(c.anchor_m))
                .local_anchor2(Vector::ZERO)
                .limits(c.limits_m);
            insert_joint(&mut world, options.joints, chassis, carriers[i], joint.into())?;
        }
        let axle_centre = chassis_pose.transform_point(v3(ra)) + (rot * Vector::Z) * s_rear;
        let axle = world.insert_body(body(&structure.rear.body, Pose::from_parts(axle_centre, rot), v0));
        let axle_joint = GenericJointBuilder::new(
            JointAxesMask::LIN_X | JointAxesMask::LIN_Y | JointAxesMask::ANG_Y | JointAxesMask::ANG_Z,
        )
        .local_anchor1(v3(ra))
        .local_anchor2(Vector::ZERO)
        .limits(JointAxis::LinZ, structure.rear.heave_limits_m)
        .limits(JointAxis::AngX, structure.rear.roll_limits_rad);
        insert_joint(&mut world, options.joints, chassis, axle, axle_joint.into())?;

        let r_e = r0 - wheel_loads[0] / k_t / 3.0;
        let omega0 = start.speed_m_s / r_e;
        let mut sim = Simulation {
            world,
            chassis,
            carriers,
            axle,
            rear_spring_half_track_m: 0.5 * vehicle.rear.spring_track_m,
            front_track_m: vehicle.front.track_m,
            struts,
            design_compression_m: design,
            front_bar_n_m_per_rad: vehicle.front.antiroll_n_m_per_rad,
            rear_bar_n_m_per_rad: vehicle.rear.antiroll_n_m_per_rad,
            structure,
            tyre,
            tyre_k_n_per_m: k_t,
            tyre_c_n_s_per_m: s.tyre.vertical_damping_n_s_per_m,
            driveline: Driveline {
                brake_front_share: full.brake_front_share,
                max_brake_torque_n_m: full.max_brake_torque_n_m,
                max_drive_torque_n_m: full.max_drive_torque_n_m,
                max_drive_power_w: full.max_drive_power_w,
                rolling_resistance_coefficient: full.rolling_resistance_coefficient,
                drag_area_m2: full.drag_area_m2,
                air_density_kg_m3: full.air_density_kg_m3,
            },
            full,
            horizontal_tyre_forces: options.horizontal_tyre_forces,
            wheelbase_m: wheelbase,
            road,
            wheels: [Wheel { omega_rad_s: omega0, slip: SlipState::default() }; 4],
            handwheel_rad: 0.0,
            t_s: 0.0,
            last: VehicleState::default(),
            prev_velocity: [v0, Vector::ZERO],
            prev_wheel_vz: [0.0; 4],
            timing_s: [0.0; 2],
        };
        sim.prev_velocity[1] = sim.world.bodies[sim.chassis].angvel();
        sim.apply_forces(&Inputs::default())?;
        Ok(sim)
    }

    /// Sets the velocities of a linear ride mode (coordinates of `linear::RIDE_COORDINATES`:
    /// bounce, pitch, roll, front wheel heaves, axle heave and roll) on top of the present state:
    /// the initial condition of a free-vibration run. Wheel heaves act along the suspension axes.
    pub fn kick_mode(&mut self, velocity: &[f64; 7]) {
        let pose = *self.world.bodies[self.chassis].position();
        let r = pose.rotation;
        let (v, w) = {
            let b = &mut self.world.bodies[self.chassis];
            let v = b.linvel() + r * Vector::new(0.0, 0.0, velocity[0]);
            let w = b.angvel() + r * Vector::new(velocity[2], velocity[1], 0.0);
            b.set_linvel(v, true);
            b.set_angvel(w, true);
            (v, w)
        };
        let rigid = |p: [f64; 3]| v + w.cross(pose.transform_point(v3(p)) - pose.translation);
        for i in 0..2 {
            let c = self.structure.front[i];
            // The wheel's own heave is relative to the ground; along the axis it is heave / cos.
            let rel = velocity[3 + i] - rigid(c.anchor_m).z;
            let body = &mut self.world.bodies[self.carriers[i]];
            body.set_linvel(rigid(c.anchor_m) + r * v3(c.axis) * (rel / c.axis[2]), true);
            body.set_angvel(w, true);
        }
        let ra = self.structure.rear.anchor_m;
        let rel = velocity[5] - rigid(ra).z;
        let axle = &mut self.world.bodies[self.axle];
        axle.set_linvel(rigid(ra) + r * Vector::new(0.0, 0.0, rel), true);
        axle.set_angvel(r * Vector::new(velocity[6], w.y, w.z), true);
    }

    /// The state after the last step (or at the start).
    pub fn state(&self) -> &VehicleState {
        &self.last
    }

    /// Largest violation (m) of the joint constraints now: the distance of each front wheel
    /// centre from its suspension axis line, and of the axle centre from its heave line.
    pub fn joint_error_m(&self) -> f64 {
        let pose = *self.world.bodies[self.chassis].position();
        let off_line = |centre: Vector, anchor: [f64; 3], axis: Vector| {
            let d = centre - pose.transform_point(v3(anchor));
            let a = pose.rotation * axis;
            (d - a * d.dot(a)).length()
        };
        let mut e = off_line(self.world.bodies[self.axle].translation(), self.structure.rear.anchor_m, Vector::Z);
        for i in 0..2 {
            let c = &self.structure.front[i];
            e = e.max(off_line(self.world.bodies[self.carriers[i]].translation(), c.anchor_m, v3(c.axis)));
        }
        e
    }

    /// Wall time (s) spent so far in ridelab's force computations and in rapier's step.
    pub fn wall_time_split_s(&self) -> [f64; 2] {
        self.timing_s
    }

    /// Simulated time (s).
    pub fn time_s(&self) -> f64 {
        self.t_s
    }

    /// The road.
    pub fn road(&self) -> &RoadSurface {
        &self.road
    }

    /// Ends the simulation, handing back its road.
    pub fn into_road(self) -> RoadSurface {
        self.road
    }

    /// The rigid-body structure in use.
    pub fn structure(&self) -> &Structure {
        &self.structure
    }

    /// Road-wheel angles (rad) of the front left and right wheels for a handwheel angle.
    pub fn road_wheel_angles_rad(&self, handwheel_rad: f64) -> [f64; 2] {
        let max = self.full.max_road_wheel_angle_rad;
        let delta = (handwheel_rad / self.full.steering_ratio).clamp(-max, max);
        if delta.abs() < 1e-9 {
            return [delta, delta];
        }
        // Ackermann: the wheels' normals meet on the rear-axle line; blend with parallel steer.
        let l = self.wheelbase_m;
        let t = self.front_track_m;
        let r = l / delta.tan();
        let left = (l / (r - 0.5 * t)).atan();
        let right = (l / (r + 0.5 * t)).atan();
        let f = self.full.ackermann_fraction;
        [(delta + f * (left - delta)).clamp(-max, max), (delta + f * (right - delta)).clamp(-max, max)]
    }

    /// Advances one step with `inputs`.
    pub fn step(&mut self, inputs: &Inputs) -> Result<()> {
        let dt = self.world.integration_parameters.dt;
        let max_step = self.full.max_handwheel_rate_deg_s.to_radians() * dt;
        self.handwheel_rad += (inputs.handwheel_rad - self.handwheel_rad).clamp(-max_step, max_step);
        let b = &self.world.bodies[self.chassis];
        self.prev_velocity = [b.linvel(), b.angvel()];
        for (k, h) in [self.carriers[0], self.carriers[1], self.axle, self.axle].into_iter().enumerate() {
            self.prev_wheel_vz[k] = self.world.bodies[h].linvel().z;
        }
        let t0 = std::time::Instant::now();
        self.apply_forces(inputs)?;
        let t1 = std::time::Instant::now();
        self.world.step();
        self.timing_s[0] += (t1 - t0).as_secs_f64();
        self.timing_s[1] += t1.elapsed().as_secs_f64();
        self.t_s += dt;
        self.guard()?;
        // Accelerations by finite difference of the velocities over the step.
        let b = &self.world.bodies[self.chassis];
        let a = (b.linvel() - self.prev_velocity[0]) / dt;
        self.last.acceleration_body_m_s2 = arr(b.position().rotation.inverse() * a);
        for k in 0..4 {
            let h = [self.carriers[0], self.carriers[1], self.axle, self.axle][k];
            let vz = if k < 2 { self.world.bodies[h].linvel().z } else { self.wheel_centre_velocity(k).z };
            self.last.corners[k].wheel_accel_z_m_s2 = (vz - self.prev_wheel_vz[k]) / dt;
        }
        self.read_out();
        Ok(())
    }

    fn wheel_centre(&self, k: usize) -> Vector {
        match k {
            0 | 1 => self.world.bodies[self.carriers[k]].translation(),
            _ => self.world.bodies[self.axle].position().transform_point(Vector::new(
                0.0,
                self.structure.rear.wheel_y_m[k - 2],
                0.0,
            )),
        }
    }

    fn wheel_centre_velocity(&self, k: usize) -> Vector {
        match k {
            0 | 1 => self.world.bodies[self.carriers[k]].linvel(),
            _ => self.world.bodies[self.axle].velocity_at_point(self.wheel_centre(k)),
        }
    }

    /// Applies a tyre force at `point` to corner `k`, split exactly between the wheel's body and
    /// the chassis for ideal joints: the wheel's body receives only the components along its free
    /// joint axes (front carrier: translation along the suspension axis; rear axle: heave along
    /// chassis z and roll about chassis x), the chassis the rest. The joints then carry little
    /// more than the wheel masses' inertia, so few solver iterations keep them tight.
    fn apply_wheel_force(&mut self, k: usize, force: Vector, point: Vector) {
        let pose = *self.world.bodies[self.chassis].position();
        if k < 2 {
            let carrier = self.carriers[k];
            let centre = self.world.bodies[carrier].translation();
            let axis = pose.rotation * v3(self.structure.front[k].axis);
            let along = axis * force.dot(axis);
            self.world.bodies[carrier].add_force(along, false);
            let chassis = &mut self.world.bodies[self.chassis];
            push(chassis, force - along, centre);
            chassis.add_torque((point - centre).cross(force), false);
        } else {
            let centre = self.world.bodies[self.axle].translation();
            let (zc, xc) = (pose.rotation * Vector::Z, pose.rotation * Vector::X);
            let moment = (point - centre).cross(force);
            let heave = zc * force.dot(zc);
            let roll = xc * moment.dot(xc);
            let axle = &mut self.world.bodies[self.axle];
            axle.add_force(heave, false);
            axle.add_torque(roll, false);
            let chassis = &mut self.world.bodies[self.chassis];
            push(chassis, force - heave, centre);
            chassis.add_torque(moment - roll, false);
        }
    }

    fn guard(&self) -> Result<()> {
        for (name, h) in [
            ("chassis", self.chassis),
            ("front left carrier", self.carriers[0]),
            ("front right carrier", self.carriers[1]),
            ("rear axle", self.axle),
        ] {
            let b = &self.world.bodies[h];
            let p = b.translation();
            let v = b.linvel();
            let w = b.angvel();
            let bad = |x: Vector| !(x.x.is_finite() && x.y.is_finite() && x.z.is_finite());
            if bad(p) || bad(v) || bad(w) {
                return Err(Error::numerical(
                    format!("t = {:.3} s, {name}", self.t_s),
                    "position or velocity became non-finite",
                ));
            }
            if v.length() > 150.0 || w.length() > 200.0 {
                return Err(Error::numerical(
                    format!("t = {:.3} s, {name}", self.t_s),
                    format!("runaway: speed {:.1} m/s, angular rate {:.1} rad/s", v.length(), w.length()),
                ));
            }
        }
        for (k, w) in self.wheels.iter().enumerate() {
            if !w.omega_rad_s.is_finite() || w.omega_rad_s.abs() > 1e4 {
                return Err(Error::numerical(
                    format!("t = {:.3} s, wheel {}", self.t_s, CORNERS[k]),
                    format!("spin rate {} rad/s", w.omega_rad_s),
                ));
            }
        }
        Ok(())
    }

    /// Computes and applies every force of this step (and integrates the wheel spins).
    fn apply_forces(&mut self, inputs: &Inputs) -> Result<()> {
        let dt = self.world.integration_parameters.dt;
        for h in [self.chassis, self.carriers[0], self.carriers[1], self.axle] {
            let b = &mut self.world.bodies[h];
            b.reset_forces(false);
            b.reset_torques(false);
        }
        let chassis_pose = *self.world.bodies[self.chassis].position();
        let rc = chassis_pose.rotation;
        let steer = self.road_wheel_angles_rad(self.handwheel_rad);
        let mut corners = [CornerState::default(); 4];

        // --- Front suspension: struts along the inclined axes, bar from the travel difference.
        let mut travel = [0.0; 2];
        let mut rate = [0.0; 2];
        for i in 0..2 {
            let c = &self.structure.front[i];
            let anchor = chassis_pose.transform_point(v3(c.anchor_m));
            let axis = rc * v3(c.axis);
            let carrier = &self.world.bodies[self.carriers[i]];
            travel[i] = (carrier.translation() - anchor).dot(axis);
            rate[i] = (carrier.linvel() - self.world.bodies[self.chassis].velocity_at_point(anchor)).dot(axis);
        }
        let bar_force =
            self.front_bar_n_m_per_rad / (self.front_track_m * self.front_track_m) * (travel[0] - travel[1]);
        for i in 0..2 {
            let c = &self.structure.front[i];
            let anchor = chassis_pose.transform_point(v3(c.anchor_m));
            let axis = rc * v3(c.axis);
            let strut = self.struts[0].force_n(self.design_compression_m[0] + travel[i], rate[i]);
            let total = strut + if i == 0 { bar_force } else { -bar_force };
            corners[i].travel_m = travel[i];
            corners[i].strut_force_n = strut;
            let centre = self.world.bodies[self.carriers[i]].translation();
            push(&mut self.world.bodies[self.carriers[i]], -axis * total, centre);
            push(&mut self.world.bodies[self.chassis], axis * total, anchor);
        }

        // --- Rear axle: leaf springs at +-s/2 along chassis z, bar torque on relative roll.
        let axle_pose = *self.world.bodies[self.axle].position();
        let zc = rc * Vector::Z;
        let xc = rc * Vector::X;
        for (j, sign) in [(2usize, 1.0), (3, -1.0)] {
            let local = Vector::new(0.0, sign * self.rear_spring_half_track_m, 0.0);
            let on_chassis = chassis_pose.transform_point(v3(self.structure.rear.anchor_m) + local);
            let on_axle = axle_pose.transform_point(local);
            let x = (on_axle - on_chassis).dot(zc);
            let v = (self.world.bodies[self.axle].velocity_at_point(on_axle)
                - self.world.bodies[self.chassis].velocity_at_point(on_chassis))
            .dot(zc);
            let f = self.struts[1].force_n(self.design_compression_m[1] + x, v);
            corners[j].travel_m = x;
            corners[j].strut_force_n = f;
            push(&mut self.world.bodies[self.axle], -zc * f, on_axle);
            push(&mut self.world.bodies[self.chassis], zc * f, on_chassis);
        }
        let ya = axle_pose.rotation * Vector::Y;
        let rel_roll = (ya.dot(zc)).atan2(ya.dot(rc * Vector::Y));
        let bar_torque = xc * (self.rear_bar_n_m_per_rad * rel_roll);
        self.world.bodies[self.axle].add_torque(-bar_torque, false);
        self.world.bodies[self.chassis].add_torque(bar_torque, false);

        // --- Tyres and wheel spin.
        let full = self.driveline;
        let speed = self.world.bodies[self.chassis].linvel().length();
        let power_torque = full.max_drive_power_w / (speed.max(1.0) / self.tyre.unloaded_radius_m);
        let drive_total = inputs.drive.clamp(0.0, 1.0) * full.max_drive_torque_n_m.min(power_torque);
        let brake_total = inputs.brake.clamp(0.0, 1.0) * full.max_brake_torque_n_m;
        for k in 0..4 {
            let (handle, steer_k, spin_inertia) = match k {
                0 | 1 => (self.carriers[k], steer[k], self.structure.front[k].spin_inertia_kg_m2),
                _ => (self.axle, 0.0, self.structure.rear.spin_inertia_kg_m2),
            };
            let body_rot = self.world.bodies[handle].position().rotation;
            let centre = self.wheel_centre(k);
            let v_centre = self.wheel_centre_velocity(k);
            let spin_axis = body_rot * (Rotation::from_rotation_z(steer_k) * Vector::Y);
            let drive = if k >= 2 { 0.5 * drive_total } else { 0.0 };
            let brake = 0.5 * brake_total * if k < 2 { full.brake_front_share } else { 1.0 - full.brake_front_share };
            let mut fz = 0.0;
            let mut forces = [0.0; 3];
            let mut contact = arr(centre);
            let mut camber = 0.0;
            let mut r_e = self.tyre.unloaded_radius_m;
            let mut lift = 0.0;
            let Some(hit) = self.road.contact_below(arr(centre)) else {
                return Err(Error::numerical(
                    format!("t = {:.3} s, wheel {}", self.t_s, CORNERS[k]),
                    format!(
                        "left the road surface at x = {:.1} m, y = {:.1} m (the road is {:.1} m wide)",
                        centre.x, centre.y, self.road.width_m
                    ),
                ));
            };
            {
                let n = v3(hit.normal);
                let p = v3(hit.point_m);
                let depth = self.tyre.unloaded_radius_m - (centre - p).dot(n);
                if depth > 0.0 {
                    let approach = -v_centre.dot(n);
                    fz = (self.tyre_k_n_per_m * depth + self.tyre_c_n_s_per_m * approach).max(0.0);
                    r_e = self.tyre.unloaded_radius_m - depth / 3.0;
                    let ex = spin_axis.cross(n).normalize();
                    let ey = n.cross(ex);
                    camber = spin_axis.dot(n).clamp(-1.0, 1.0).asin();
                    let vx = v_centre.dot(ex);
                    let vy = v_centre.dot(ey);
                    let w = &mut self.wheels[k];
                    let v_sx = vx - w.omega_rad_s * r_e;
                    self.tyre.relax(&mut w.slip, vx, v_sx, vy, dt);
                    // Right-hand tyres are the mirror image of the file's (left-hand) tyre, as
                    // ADAMS' TYRESIDE does: ply steer and conicity then cancel across the axle.
                    let f = if !self.horizontal_tyre_forces {
                        crate::verification::tyre::TyreForces { fx_n: 0.0, fy_n: 0.0 }
                    } else if k % 2 == 0 {
                        self.tyre.combined(w.slip.kappa, w.slip.alpha_rad, fz, camber)
                    } else {
                        let m = self.tyre.combined(w.slip.kappa, -w.slip.alpha_rad, fz, -camber);
                        crate::verification::tyre::TyreForces { fx_n: m.fx_n, fy_n: -m.fy_n }
                    };
                    forces = [f.fx_n, f.fy_n, fz];
                    let contact_point = centre - n * (self.tyre.unloaded_radius_m - depth);
                    contact = arr(contact_point);
                    let force = ex * f.fx_n + ey * f.fy_n + n * fz;
                    self.apply_wheel_force(k, force, contact_point);
                } else {
                    lift = -depth;
                    // Airborne: slips relax towards zero.
                    let w = &mut self.wheels[k];
                    self.tyre.relax(&mut w.slip, 0.0, 0.0, 0.0, dt);
                }
            }
            // Wheel spin: drive and tyre torque explicit; brake and rolling resistance as
            // friction that stops the wheel rather than reversing it.
            let w = &mut self.wheels[k];
            let t_resist = brake + full.rolling_resistance_coefficient * fz * r_e;
            let mut omega = w.omega_rad_s + dt * (drive - forces[0] * r_e) / spin_inertia;
            let dw = dt * t_resist / spin_inertia;
            omega = if omega.abs() <= dw { 0.0 } else { omega - dw * omega.signum() };
            w.omega_rad_s = omega;
            corners[k].tyre_force_n = forces;
            corners[k].kappa = w.slip.kappa;
            corners[k].alpha_rad = w.slip.alpha_rad;
            corners[k].omega_rad_s = omega;
            corners[k].steer_rad = steer_k;
            corners[k].camber_rad = camber;
            corners[k].contact_m = contact;
            corners[k].wheel_centre_m = arr(centre);
            corners[k].lift_m = lift;
        }

        // --- Aerodynamic drag at the CoG.
        let v = self.world.bodies[self.chassis].linvel();
        let drag = -v * (0.5 * full.air_density_kg_m3 * full.drag_area_m2 * v.length());
        self.world.bodies[self.chassis].add_force(drag, false);

        for (k, c) in corners.iter().enumerate() {
            let keep = self.last.corners[k].wheel_accel_z_m_s2;
            self.last.corners[k] = *c;
            self.last.corners[k].wheel_accel_z_m_s2 = keep;
        }
        self.read_out();
        Ok(())
    }

    fn read_out(&mut self) {
        let b = &self.world.bodies[self.chassis];
        let pose = b.position();
        let r = pose.rotation;
        let inv = r.inverse();
        let v_body = inv * b.linvel();
        let w_body = inv * b.angvel();
        let (yaw, pitch, roll) = r.to_euler(rapier3d_f64::glamx::EulerRot::ZYX);
        self.last.t_s = self.t_s;
        self.last.position_m = arr(pose.translation);
        self.last.rotation_xyzw = [r.x, r.y, r.z, r.w];
        self.last.roll_pitch_yaw_rad = [roll, pitch, yaw];
        self.last.velocity_body_m_s = arr(v_body);
        self.last.angular_velocity_body_rad_s = arr(w_body);
        self.last.sideslip_rad = if v_body.x.abs() > 0.5 { v_body.y.atan2(v_body.x) } else { 0.0 };
        self.last.handwheel_rad = self.handwheel_rad;
    }
}
