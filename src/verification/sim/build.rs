//! Building the full vehicle: the rapier bodies and joints from the URDF structure, placed in
//! static equilibrium on the road (corner loads from the CoG position, spring compressions from
//! the struts' force laws, tyre deflections from the vertical stiffness), and the initial
//! conditions of a free-vibration run. The structure and the tyre model come read once, in the
//! [`FullVehicle`].

use super::brakes::Brakes;
use super::driveline::Driveline;
use super::suspension::Suspension;
use super::tyres::{Tyres, Wheel};
use super::{
    Bodies, FRICTION_GUARD_MARGIN, FrictionGuard, Inputs, JointKind, Previous, SimOptions, Simulation, StartPose,
    Steering, VehicleState, v3,
};
use crate::foundation::error::{Error, Result};
use crate::foundation::road::Terrain;
use crate::foundation::vehicle::mass::sprung_axle_shares_summing_kg;
use crate::foundation::vehicle::{GRAVITY_M_S2, VehicleSpec};
use crate::verification::full_vehicle::FullVehicle;
use crate::verification::tyre::SlipState;
use rapier3d_f64::prelude::*;
use std::sync::Arc;

/// Fewest time steps per period of a wheel's hop on its tyre spring: below it the explicit
/// contact force is not integrated faithfully (a 1e8 N/m tyre at 1 kHz chatters through a lane
/// change at 3.7 g). The van's hops near 10 Hz: 100 steps per period.
pub const MIN_STEPS_PER_HOP: f64 = 12.0;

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

fn body(mass: &crate::verification::structure::MassData, pose: Pose, linvel: Vector) -> RigidBodyBuilder {
    RigidBodyBuilder::dynamic()
        .pose(pose)
        .linvel(linvel)
        .additional_mass_properties(MassProperties::new(Vector::ZERO, mass.mass_kg, v3(mass.inertia_kg_m2)))
        .can_sleep(false)
}

/// Strut loads (N), front and rear: half of each axle's share of the sprung weight, from the
/// centre of gravity position of `s` (the lever rule, [`sprung_axle_shares_summing_kg`]).
fn strut_loads_n(s: &VehicleSpec) -> [f64; 2] {
    let [sprung_front, sprung_rear] = sprung_axle_shares_summing_kg(s);
    [0.5 * sprung_front * GRAVITY_M_S2, 0.5 * sprung_rear * GRAVITY_M_S2]
}

impl Simulation {
    /// Builds the simulation of `full` (its vehicle's scales and load case applied) on `road`, in
    /// static equilibrium at `start`. The ground under the four wheels should be plane there (a
    /// flat lead-in), for the equilibrium is solved on the plane through the road heights below
    /// them.
    pub fn new(
        full: &FullVehicle,
        road: Arc<dyn Terrain>,
        start: StartPose,
        options: SimOptions,
    ) -> Result<Simulation> {
        let vehicle = &full.vehicle;
        let structure = full.structure();
        let tyre = Arc::clone(full.tyre());
        let full = vehicle.full()?.clone();
        let g = GRAVITY_M_S2;
        let s = &vehicle.spec;
        let wheelbase = vehicle.wheelbase_m();
        // Statics: corner loads from the CoG position. The joints' zero (the URDF's wheel
        // positions) is the design position: the base springs under the reference load, the
        // vehicle file as written; a load case's payload compresses them further.
        let [front_strut_load, rear_strut_load] = strut_loads_n(s);
        let reference = strut_loads_n(vehicle.reference_spec());
        let struts = [vehicle.front.strut.clone(), vehicle.rear.strut.clone()];
        let design = [
            vehicle.front.strut.with_scales(Default::default()).static_compression_m(reference[0]),
            vehicle.rear.strut.with_scales(Default::default()).static_compression_m(reference[1]),
        ];
        let k_t = s.tyre.vertical_stiffness_n_per_m;
        // The tyre spring must be resolved by the step: at least MIN_STEPS_PER_HOP steps per
        // period of the lightest wheel's hop on it.
        let lightest = structure.front[0].carrier.mass_kg.min(0.5 * structure.rear.body.mass_kg);
        let hop_hz = (k_t / lightest).sqrt() / (2.0 * std::f64::consts::PI);
        if options.dt_s * hop_hz * MIN_STEPS_PER_HOP > 1.0 {
            return Err(Error::input(
                &vehicle.path,
                "tyre.vertical_stiffness_n_per_m",
                format!(
                    "{k_t} N/m on a {lightest:.1} kg wheel hops at {hop_hz:.0} Hz, which the {} s step resolves with {:.1} steps per period (at least {MIN_STEPS_PER_HOP} needed)",
                    options.dt_s,
                    1.0 / (options.dt_s * hop_hz)
                ),
            ));
        }
        let wheel_loads = [
            front_strut_load + structure.front[0].carrier.mass_kg * g,
            rear_strut_load + 0.5 * structure.rear.body.mass_kg * g,
        ];
        let r0 = tyre.unloaded_radius_m();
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
        let mut chassis_body = body(&structure.chassis, chassis_pose, v0);
        if structure.chassis_product_xz_kg_m2 != 0.0 {
            let [ixx, iyy, izz] = structure.chassis.inertia_kg_m2;
            let ixz = structure.chassis_product_xz_kg_m2;
            let tensor =
                Matrix::from_cols(Vector::new(ixx, 0.0, -ixz), Vector::new(0.0, iyy, 0.0), Vector::new(-ixz, 0.0, izz));
            chassis_body = chassis_body.additional_mass_properties(MassProperties::with_inertia_matrix(
                Vector::ZERO,
                structure.chassis.mass_kg,
                tensor,
            ));
        }
        let chassis = world.insert_body(chassis_body);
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

        let peak_friction = tyre.peak_friction();
        let r_e = r0 - wheel_loads[0] / k_t / 3.0;
        let omega0 = start.speed_m_s / r_e;
        let mut sim = Simulation {
            world,
            bodies: Bodies { chassis, carriers, axle },
            structure,
            steering: Steering {
                ratio: full.steering_ratio,
                max_road_wheel_angle_rad: full.max_road_wheel_angle_rad,
                ackermann_fraction: full.ackermann_fraction,
                max_handwheel_rate_deg_s: full.max_handwheel_rate_deg_s,
                wheelbase_m: wheelbase,
                front_track_m: vehicle.front.track_m,
                compliance_rad_per_n: vehicle.compliance_steer_rad_per_n(),
                handwheel_rad: 0.0,
            },
            suspension: Suspension {
                struts,
                design_compression_m: design,
                front_bar_n_m_per_rad: vehicle.front.antiroll_n_m_per_rad,
                rear_bar_n_m_per_rad: vehicle.rear.antiroll_n_m_per_rad,
                rear_spring_half_track_m: 0.5 * vehicle.rear.spring_track_m,
                front_track_m: vehicle.front.track_m,
            },
            brakes: Brakes::new(full.brake_front_share, full.max_brake_torque_n_m, full.brake_control),
            esc: super::esc::Esc::for_vehicle(vehicle, &full, tyre.as_ref()),
            driveline: Driveline::of(&full),
            tyres: Tyres {
                model: tyre,
                k_n_per_m: k_t,
                c_n_s_per_m: s.tyre.vertical_damping_n_s_per_m,
                horizontal_forces: options.horizontal_tyre_forces,
                wheels: [Wheel { omega_rad_s: omega0, slip: SlipState::default(), sensor: Default::default() }; 4],
            },
            road,
            t_s: 0.0,
            last: VehicleState::default(),
            previous: Previous { velocity: [v0, Vector::ZERO], wheel_vz: [0.0; 4] },
            friction_guard: FrictionGuard {
                limit_m_s2: FRICTION_GUARD_MARGIN * peak_friction * g,
                filtered_m_s2: [0.0; 2],
                peak_m_s2: 0.0,
            },
            timing_s: [0.0; 2],
        };
        sim.previous.velocity[1] = sim.world.bodies[sim.bodies.chassis].angvel();
        sim.apply_forces(&Inputs::default())?;
        Ok(sim)
    }

    /// Sets the velocities of a linear ride mode (coordinates of `linear::RIDE_COORDINATES`:
    /// bounce, pitch, roll, front wheel heaves, axle heave and roll) on top of the present state:
    /// the initial condition of a free-vibration run. Wheel heaves act along the suspension axes.
    pub fn kick_mode(&mut self, velocity: &[f64; 7]) {
        let pose = *self.world.bodies[self.bodies.chassis].position();
        let r = pose.rotation;
        let (v, w) = {
            let b = &mut self.world.bodies[self.bodies.chassis];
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
            let body = &mut self.world.bodies[self.bodies.carriers[i]];
            body.set_linvel(rigid(c.anchor_m) + r * v3(c.axis) * (rel / c.axis[2]), true);
            body.set_angvel(w, true);
        }
        let ra = self.structure.rear.anchor_m;
        let rel = velocity[5] - rigid(ra).z;
        let axle = &mut self.world.bodies[self.bodies.axle];
        axle.set_linvel(rigid(ra) + r * Vector::new(0.0, 0.0, rel), true);
        axle.set_angvel(r * Vector::new(velocity[6], w.y, w.z), true);
    }
}
