//! Verification (seed section 5.3): the full vehicle through the ride test and the handling
//! manoeuvres with the default and the optimised curves, run side by side.

use super::{RunResult, run_single};
use crate::foundation::curves::CurvesFile;
use crate::foundation::error::Result;
use crate::foundation::vehicle::Vehicle;
use crate::verification::manoeuvre::Manoeuvre;
use std::path::PathBuf;

/// The verification manoeuvres of the seed paper shipped with ridelab: the ride test, the
/// ISO 3888-1 lane change and the fishhook.
pub fn default_manoeuvres() -> Vec<PathBuf> {
    ["manoeuvres/ride.toml", "manoeuvres/iso3888-1.toml", "manoeuvres/fishhook.toml"].map(PathBuf::from).to_vec()
}

/// One manoeuvre run with both sets of curves.
#[derive(Debug, Clone)]
pub struct Comparison {
    /// The manoeuvre.
    pub manoeuvre: Manoeuvre,
    /// With the default curves.
    pub default: RunResult,
    /// With the optimised curves.
    pub optimised: RunResult,
}

impl Comparison {
    /// The manoeuvre's display name.
    pub fn name(&self) -> &str {
        self.manoeuvre.name()
    }
}

/// Runs every manoeuvre (one run each: a series or search is an error) with `vehicle` as given
/// and with `curves` applied.
pub fn compare(vehicle: &Vehicle, curves: &CurvesFile, manoeuvres: &[PathBuf]) -> Result<Vec<Comparison>> {
    let optimised = curves.apply(vehicle);
    manoeuvres
        .iter()
        .map(|file| {
            let m = Manoeuvre::load(file)?;
            let default = RunResult::judge(&m, vehicle, run_single(&m, vehicle)?);
            let opt = RunResult::judge(&m, &optimised, run_single(&m, &optimised)?);
            Ok(Comparison { manoeuvre: m, default, optimised: opt })
        })
        .collect()
}
