//! The full vehicle's model data, read once and shared by every run of a study: the vehicle
//! (its scales and load case applied), the rigid-body structure of its URDF (checked against the
//! vehicle file) and its tyre model (`[full_vehicle.tyre]`, built by
//! `verification::tyre::model::load`). `verification::sim::Simulation::new` takes it, so a
//! transfer map or a comparison reads the URDF and the tyre file once, not once per run; other
//! designs and load cases of the same file share the structure and tyre
//! ([`FullVehicle::with_vehicle`]).

use crate::foundation::error::{Error, InFile, Result};
use crate::foundation::vehicle::Vehicle;
use crate::verification::structure::Structure;
use crate::verification::tyre::TyreModel;
use std::sync::Arc;

/// Largest relative difference between the tyre model's free radius and the vehicle file's
/// rolling radius: a rolling radius is a few per cent below the free one, a larger gap means the
/// two files describe different tyres.
pub const RADIUS_TOLERANCE: f64 = 0.05;

/// A vehicle with its full-vehicle model data (module doc). Dereferences to the [`Vehicle`].
#[derive(Debug, Clone)]
pub struct FullVehicle {
    /// The vehicle the runs simulate, scales and load case applied.
    pub vehicle: Vehicle,
    /// The URDF's structure at the vehicle file's own (reference) load.
    structure: Arc<Structure>,
    /// The tyre model, the same on all four wheels.
    tyre: Arc<dyn TyreModel>,
}

impl std::ops::Deref for FullVehicle {
    type Target = Vehicle;

    fn deref(&self) -> &Vehicle {
        &self.vehicle
    }
}

impl FullVehicle {
    /// Reads the URDF and the tyre file that `vehicle`'s `[full_vehicle]` names and checks them
    /// against the vehicle file (the URDF's masses and geometry, the tyre's free radius against
    /// `tyre.rolling_radius_m` within [`RADIUS_TOLERANCE`]).
    pub fn load(vehicle: &Vehicle) -> Result<FullVehicle> {
        let full = vehicle.full()?;
        let structure = Structure::load_checked(vehicle)?;
        let (spec, key) = full.tyre_spec().in_file(&vehicle.path)?;
        let file = vehicle.resolve(&spec.file);
        let tyre = crate::verification::tyre::model::load(&spec.model, &file, key).in_file(&vehicle.path)?;
        let (r0, rolling) = (tyre.unloaded_radius_m(), vehicle.spec.tyre.rolling_radius_m);
        if (r0 - rolling).abs() > RADIUS_TOLERANCE * rolling {
            return Err(Error::input(
                &file,
                tyre.unloaded_radius_key(),
                format!(
                    "{r0} m disagrees with tyre.rolling_radius_m = {rolling} m of {} by more than {:.0} %",
                    vehicle.path.display(),
                    100.0 * RADIUS_TOLERANCE
                ),
            ));
        }
        structure.check_load_case(vehicle)?;
        Ok(FullVehicle { vehicle: vehicle.clone(), structure: Arc::new(structure), tyre })
    }

    /// Another design or load case (`vehicle`) of the same vehicle file, sharing this one's
    /// structure and tyre model; an error when `vehicle` comes from another file.
    pub fn with_vehicle(&self, vehicle: Vehicle) -> Result<FullVehicle> {
        if vehicle.path != self.vehicle.path {
            return Err(Error::input(
                &vehicle.path,
                "full_vehicle",
                format!("the full vehicle was loaded from {}, not from this file", self.vehicle.path.display()),
            ));
        }
        self.structure.check_load_case(&vehicle)?;
        Ok(FullVehicle { vehicle, structure: Arc::clone(&self.structure), tyre: Arc::clone(&self.tyre) })
    }

    /// The rigid-body structure carrying the vehicle's load case (the URDF's own at the
    /// reference load).
    pub fn structure(&self) -> Structure {
        let mut s = (*self.structure).clone();
        if let Some(l) = &self.vehicle.load_case {
            s.carry(l);
        }
        s
    }

    /// The tyre model.
    pub fn tyre(&self) -> &Arc<dyn TyreModel> {
        &self.tyre
    }
}
