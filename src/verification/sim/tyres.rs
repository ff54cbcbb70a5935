//! The tyres' contact kinematics and the wheel spin, corner by corner. The ground below the
//! wheel centre ([`Terrain::contact_below`](crate::foundation::road::Terrain::contact_below))
//! gives the contact point and normal; the vertical force is a spring and damper on the
//! penetration, zero once the wheel lifts off; the contact frame (heading `e_x = s x n` from the
//! spin axis `s`, `e_y = n x e_x`, camber `asin(s . n)`) gives the slip velocities; the
//! horizontal forces are the tyre model's
//! ([`TyreModel`](crate::verification::tyre::TyreModel)) of the relaxed slips, the right-hand
//! tyres the mirror image of the model's left-hand one. The force acts at the contact point on
//! the carrier or axle. The wheel spin then integrates `I dw/dt = T_drive - T_brake - F_x R_e -
//! T_rr`, brake and rolling resistance acting as friction that stops the wheel rather than
//! reversing it; the brake controllers' sensor reads the ground speed and slip before it.

use super::brakes::WheelSensor;
use super::driveline::WheelTorques;
use super::{CORNERS, CornerState, Simulation, arr, push, v3};
use crate::foundation::error::{Error, Result};
use crate::foundation::road::SurfaceContact;
use crate::verification::tyre::{SlipState, TyreForces, TyreModel};
use rapier3d_f64::prelude::*;
use std::sync::Arc;

/// One wheel's own states: spin and relaxed slips.
#[derive(Debug, Clone, Copy, Default)]
pub struct Wheel {
    /// Spin rate (rad/s).
    pub omega_rad_s: f64,
    /// Relaxed slips.
    pub slip: SlipState,
    /// Ground speed and braking slip at the end of the last step, for the brake controllers.
    pub sensor: WheelSensor,
}

/// The tyres: the force law, the vertical spring and damper, the wheels' states.
#[derive(Debug, Clone)]
pub struct Tyres {
    /// The tyre model (a left-hand tyre), the same on every wheel.
    pub model: Arc<dyn TyreModel>,
    /// Vertical stiffness (N/m).
    pub k_n_per_m: f64,
    /// Vertical damping (N s/m).
    pub c_n_s_per_m: f64,
    /// Forces in the road plane on (off: vertical forces only, as the linear ride model).
    pub horizontal_forces: bool,
    /// FL, FR, RL, RR.
    pub wheels: [Wheel; 4],
}

/// The contact frame of a tyre on the road: heading `e_x = s x n` along the road plane, `e_y =
/// n x e_x`, the normal `n`, and the camber (inclination) `asin(s . n)` of the spin axis `s`.
#[derive(Debug, Clone, Copy)]
struct ContactFrame {
    ex: Vector,
    ey: Vector,
    camber_rad: f64,
}

impl ContactFrame {
    fn new(spin_axis: Vector, n: Vector) -> ContactFrame {
        let ex = spin_axis.cross(n).normalize();
        ContactFrame { ex, ey: n.cross(ex), camber_rad: spin_axis.dot(n).clamp(-1.0, 1.0).asin() }
    }
}

/// The slip velocities of the contact point (m/s, ISO axes of `verification::tyre`).
#[derive(Debug, Clone, Copy)]
struct SlipVelocities {
    /// Wheel-centre speed along the heading.
    vx: f64,
    /// Longitudinal slip velocity `v_x - Ω R_e`.
    v_sx: f64,
    /// Lateral velocity.
    vy: f64,
}

impl SlipVelocities {
    fn new(v_centre: Vector, frame: &ContactFrame, omega_rad_s: f64, r_e: f64) -> SlipVelocities {
        let vx = v_centre.dot(frame.ex);
        SlipVelocities { vx, v_sx: vx - omega_rad_s * r_e, vy: v_centre.dot(frame.ey) }
    }
}

/// The tyre's vertical force (N): spring `k` on the penetration `depth` and damper `c` on its
/// rate, `F_z = max(k d + c d', 0)` (no pull once the tyre unloads).
fn vertical_force_n(k_n_per_m: f64, c_n_s_per_m: f64, depth_m: f64, approach_m_s: f64) -> f64 {
    (k_n_per_m * depth_m + c_n_s_per_m * approach_m_s).max(0.0)
}

/// The model's forces on wheel `k` at slips `slip`: a right-hand tyre (odd `k`) is the mirror
/// image of the model's left-hand one, as ADAMS' TYRESIDE does (ply steer and conicity then
/// cancel across the axle); the model's low-speed damping of the contact patch follows, in the
/// contact frame.
fn horizontal_forces(
    model: &dyn TyreModel,
    k: usize,
    slip: &SlipState,
    fz: f64,
    camber: f64,
    v: &SlipVelocities,
) -> TyreForces {
    let f = if k.is_multiple_of(2) {
        model.combined(slip.kappa, slip.alpha_rad, fz, camber)
    } else {
        let m = model.combined(slip.kappa, -slip.alpha_rad, fz, -camber);
        TyreForces { fx_n: m.fx_n, fy_n: -m.fy_n }
    };
    model.with_low_speed_damping(f, fz, v.vx, v.v_sx, v.vy)
}

/// The wheel spin over `dt`: `I dw/dt = T_drive - F_x R_e` explicitly, then the resisting torque
/// (brake and rolling resistance) as friction, which brings the wheel to rest rather than
/// reversing it.
fn spin_rad_s(omega_rad_s: f64, drive_n_m: f64, fx_n: f64, r_e: f64, t_resist_n_m: f64, inertia: f64, dt: f64) -> f64 {
    let omega = omega_rad_s + dt * (drive_n_m - fx_n * r_e) / inertia;
    let dw = dt * t_resist_n_m / inertia;
    if omega.abs() <= dw { 0.0 } else { omega - dw * omega.signum() }
}

impl Simulation {
    /// The ground below wheel `k`'s centre; an error when the wheel has left the road.
    fn ground_below(&self, k: usize, centre: Vector) -> Result<SurfaceContact> {
        self.road.contact_below(arr(centre)).ok_or_else(|| {
            let at = format!("t = {:.3} s, wheel {}", self.t_s, CORNERS[k]);
            if centre.x >= self.road.length_m() {
                // The end of the road, not its edge: the speed programme drove further than the
                // road is long (a stop that did not stop, a search speed too high for its course).
                let v = self.previous.velocity[0].x;
                return Error::numerical(
                    at,
                    format!(
                        "reached the end of the {:.0} m road still at {:.1} km/h: the speed programme needs a longer road (road.length_m), or the brakes did not slow the vehicle as the stop asks (speed.stop_decel_m_s2, the vehicle's brake torque rate and ABS band)",
                        self.road.length_m(),
                        3.6 * v
                    ),
                );
            }
            Error::numerical(
                at,
                format!(
                    "left the road surface at x = {:.1} m, y = {:.1} m (the road is {:.1} m wide)",
                    centre.x,
                    centre.y,
                    self.road.width_m()
                ),
            )
        })
    }

    /// The tyre of corner `k` (road-wheel steer `steer_rad`) on the road: its forces applied,
    /// its wheel's spin advanced under `torques`, its read-out written into `corner`. An error
    /// when the wheel has left the road surface.
    pub(super) fn tyre_and_spin(
        &mut self,
        k: usize,
        steer_rad: f64,
        torques: WheelTorques,
        corner: &mut CornerState,
    ) -> Result<()> {
        let dt = self.world.integration_parameters.dt;
        let spin_inertia =
            if k < 2 { self.structure.front[k].spin_inertia_kg_m2 } else { self.structure.rear.spin_inertia_kg_m2 };
        let body_rot = self.world.bodies[self.bodies.of_wheel(k)].position().rotation;
        let centre = self.wheel_centre(k);
        let v_centre = self.wheel_centre_velocity(k);
        let spin_axis = body_rot * (Rotation::from_rotation_z(steer_rad) * Vector::Y);
        let r0 = self.tyres.model.unloaded_radius_m();
        let hit = self.ground_below(k, centre)?;
        let (n, p) = (v3(hit.normal), v3(hit.point_m));
        let depth = r0 - (centre - p).dot(n);
        let (mut fz, mut forces, mut contact, mut camber, mut r_e, mut lift) =
            (0.0, [0.0; 3], arr(centre), 0.0, r0, 0.0);
        let ground_speed;
        if depth > 0.0 {
            fz = vertical_force_n(self.tyres.k_n_per_m, self.tyres.c_n_s_per_m, depth, -v_centre.dot(n));
            r_e = r0 - depth / 3.0;
            let frame = ContactFrame::new(spin_axis, n);
            camber = frame.camber_rad;
            let tyres = &mut self.tyres;
            let w = &mut tyres.wheels[k];
            let v = SlipVelocities::new(v_centre, &frame, w.omega_rad_s, r_e);
            tyres.model.relax(&mut w.slip, v.vx, v.v_sx, v.vy, dt);
            let f = if tyres.horizontal_forces {
                horizontal_forces(tyres.model.as_ref(), k, &w.slip, fz, camber, &v)
            } else {
                TyreForces { fx_n: 0.0, fy_n: 0.0 }
            };
            ground_speed = v.vx;
            forces = [f.fx_n, f.fy_n, fz];
            let contact_point = centre - n * (r0 - depth);
            contact = arr(contact_point);
            let force = frame.ex * f.fx_n + frame.ey * f.fy_n + n * fz;
            self.apply_wheel_force(k, force, contact_point);
        } else {
            lift = -depth;
            // The brakes still see an airborne wheel (its ground speed along its heading), so ABS
            // releases a wheel that the brake is stopping in the air.
            ground_speed = v_centre.dot(spin_axis.cross(Vector::Z).normalize_or_zero());
            // Airborne: slips relax towards zero.
            let tyres = &mut self.tyres;
            tyres.model.relax(&mut tyres.wheels[k].slip, 0.0, 0.0, 0.0, dt);
        }
        let w = &mut self.tyres.wheels[k];
        w.sensor = WheelSensor::of(ground_speed, w.omega_rad_s, r_e);
        let t_resist = torques.brake_n_m + self.driveline.rolling_resistance_coefficient * fz * r_e;
        let omega = spin_rad_s(w.omega_rad_s, torques.drive_n_m, forces[0], r_e, t_resist, spin_inertia, dt);
        w.omega_rad_s = omega;
        *corner = CornerState {
            travel_m: corner.travel_m,
            strut_force_n: corner.strut_force_n,
            tyre_force_n: forces,
            brake_torque_n_m: torques.brake_n_m,
            kappa: w.slip.kappa,
            alpha_rad: w.slip.alpha_rad,
            omega_rad_s: omega,
            steer_rad,
            camber_rad: camber,
            contact_m: contact,
            wheel_centre_m: arr(centre),
            wheel_accel_z_m_s2: corner.wheel_accel_z_m_s2,
            lift_m: lift,
        };
        Ok(())
    }
    /// Applies a tyre force at `point` to corner `k`, split exactly between the wheel's body and
    /// the chassis for ideal joints: the wheel's body receives only the components along its free
    /// joint axes (front carrier: translation along the suspension axis; rear axle: heave along
    /// chassis z and roll about chassis x), the chassis the rest. The joints then carry little
    /// more than the wheel masses' inertia, so few solver iterations keep them tight.
    fn apply_wheel_force(&mut self, k: usize, force: Vector, point: Vector) {
        let chassis = self.bodies.chassis;
        let pose = *self.world.bodies[chassis].position();
        if k < 2 {
            let carrier = self.bodies.carriers[k];
            let centre = self.world.bodies[carrier].translation();
            let axis = pose.rotation * v3(self.structure.front[k].axis);
            let along = axis * force.dot(axis);
            self.world.bodies[carrier].add_force(along, false);
            let chassis = &mut self.world.bodies[chassis];
            push(chassis, force - along, centre);
            chassis.add_torque((point - centre).cross(force), false);
        } else {
            let axle = self.bodies.axle;
            let centre = self.world.bodies[axle].translation();
            let (zc, xc) = (pose.rotation * Vector::Z, pose.rotation * Vector::X);
            let moment = (point - centre).cross(force);
            let heave = zc * force.dot(zc);
            let roll = xc * moment.dot(xc);
            let axle = &mut self.world.bodies[axle];
            axle.add_force(heave, false);
            axle.add_torque(roll, false);
            let chassis = &mut self.world.bodies[chassis];
            push(chassis, force - heave, centre);
            chassis.add_torque(moment - roll, false);
        }
    }
}
