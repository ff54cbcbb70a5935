//! Aerodynamic drag, `F = -1/2 rho C_d A |v| v`, at the CoG.

use super::Simulation;

impl Simulation {
    /// Applies the drag of the chassis's present velocity.
    pub(super) fn aerodynamic_drag(&mut self) {
        let d = &self.driveline;
        let v = self.world.bodies[self.bodies.chassis].linvel();
        let drag = -v * (0.5 * d.air_density_kg_m3 * d.drag_area_m2 * v.length());
        self.world.bodies[self.bodies.chassis].add_force(drag, false);
    }
}
