//! Suspension forces: the front struts along their inclined axes with the front antiroll bar
//! from the left/right travel difference, the rear leaf springs at `+-s/2` along chassis z with
//! the rear bar as a torque on the axle's roll relative to the chassis (seed eq 8). Each force is
//! applied equal and opposite to the two bodies it joins.

use super::{CornerState, Simulation, push, v3};
use crate::foundation::characteristic::Strut;
use rapier3d_f64::prelude::*;

/// The springs, dampers and bars, with the design (base-curve) static compressions that are the
/// zero of the joint coordinates.
#[derive(Debug, Clone)]
pub struct Suspension {
    /// Front and rear strut (spring, damper, stops), scales applied.
    pub struts: [Strut; 2],
    /// Design static compressions, front and rear (m).
    pub design_compression_m: [f64; 2],
    /// Front antiroll bar (N m/rad).
    pub front_bar_n_m_per_rad: f64,
    /// Rear antiroll bar (N m/rad).
    pub rear_bar_n_m_per_rad: f64,
    /// Half the lateral spacing of the rear springs (m).
    pub rear_spring_half_track_m: f64,
    /// Front track (m): the bar's lever.
    pub front_track_m: f64,
}

impl Simulation {
    /// Front struts and antiroll bar: forces on the carriers and the chassis; travel and strut
    /// force into `corners[0..2]`.
    pub(super) fn front_suspension(&mut self, corners: &mut [CornerState; 4]) {
        let chassis_pose = *self.world.bodies[self.bodies.chassis].position();
        let rc = chassis_pose.rotation;
        let s = &self.suspension;
        let mut travel = [0.0; 2];
        let mut rate = [0.0; 2];
        for i in 0..2 {
            let c = &self.structure.front[i];
            let anchor = chassis_pose.transform_point(v3(c.anchor_m));
            let axis = rc * v3(c.axis);
            let carrier = &self.world.bodies[self.bodies.carriers[i]];
            travel[i] = (carrier.translation() - anchor).dot(axis);
            rate[i] = (carrier.linvel() - self.world.bodies[self.bodies.chassis].velocity_at_point(anchor)).dot(axis);
        }
        let bar_force = s.front_bar_n_m_per_rad / (s.front_track_m * s.front_track_m) * (travel[0] - travel[1]);
        for i in 0..2 {
            let c = &self.structure.front[i];
            let anchor = chassis_pose.transform_point(v3(c.anchor_m));
            let axis = rc * v3(c.axis);
            let strut = s.struts[0].force_n(s.design_compression_m[0] + travel[i], rate[i]);
            let total = strut + if i == 0 { bar_force } else { -bar_force };
            corners[i].travel_m = travel[i];
            corners[i].strut_force_n = strut;
            let carrier = self.bodies.carriers[i];
            let centre = self.world.bodies[carrier].translation();
            push(&mut self.world.bodies[carrier], -axis * total, centre);
            push(&mut self.world.bodies[self.bodies.chassis], axis * total, anchor);
        }
    }

    /// Rear leaf springs and antiroll bar: forces and torques on the axle and the chassis; travel
    /// and spring force into `corners[2..4]`.
    pub(super) fn rear_suspension(&mut self, corners: &mut [CornerState; 4]) {
        let (chassis, axle) = (self.bodies.chassis, self.bodies.axle);
        let chassis_pose = *self.world.bodies[chassis].position();
        let rc = chassis_pose.rotation;
        let axle_pose = *self.world.bodies[axle].position();
        let s = &self.suspension;
        let zc = rc * Vector::Z;
        let xc = rc * Vector::X;
        for (j, sign) in [(2usize, 1.0), (3, -1.0)] {
            let local = Vector::new(0.0, sign * s.rear_spring_half_track_m, 0.0);
            let on_chassis = chassis_pose.transform_point(v3(self.structure.rear.anchor_m) + local);
            let on_axle = axle_pose.transform_point(local);
            let x = (on_axle - on_chassis).dot(zc);
            let v = (self.world.bodies[axle].velocity_at_point(on_axle)
                - self.world.bodies[chassis].velocity_at_point(on_chassis))
            .dot(zc);
            let f = s.struts[1].force_n(s.design_compression_m[1] + x, v);
            corners[j].travel_m = x;
            corners[j].strut_force_n = f;
            push(&mut self.world.bodies[axle], -zc * f, on_axle);
            push(&mut self.world.bodies[chassis], zc * f, on_chassis);
        }
        let ya = axle_pose.rotation * Vector::Y;
        let rel_roll = (ya.dot(zc)).atan2(ya.dot(rc * Vector::Y));
        let bar_torque = xc * (s.rear_bar_n_m_per_rad * rel_roll);
        self.world.bodies[axle].add_torque(-bar_torque, false);
        self.world.bodies[chassis].add_torque(bar_torque, false);
    }
}
