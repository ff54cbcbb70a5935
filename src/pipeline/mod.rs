//! One function per command: it reads the inputs, runs the seed half or the verification half
//! (or both, for the study) and hands the results to the report writers, returning what the
//! command line prints. The binary calls one of these and prints; it decides nothing.

pub mod check;
pub mod optimise;
pub mod run;
pub mod study;
pub mod verify;

use crate::foundation::curves::CurvesFile;
use crate::foundation::error::{InFile, Result};
use crate::foundation::vehicle::Vehicle;
use std::path::Path;

/// The vehicle file `vehicle` with the load case `load_case` applied when given
/// ([`Vehicle::with_load_case`]), then the optimised curves `curves` when given (checked against
/// the vehicle first: [`CurvesFile::check_against`]).
pub fn loaded_vehicle(vehicle: &Path, load_case: Option<&str>, curves: Option<&Path>) -> Result<Vehicle> {
    let v = Vehicle::load(vehicle)?;
    let v = match load_case {
        Some(name) => v.with_load_case(name)?,
        None => v,
    };
    Ok(match curves {
        Some(c) => {
            let curves = CurvesFile::load(c)?;
            curves.check_against(&v).in_file(c)?;
            curves.apply(&v)
        }
        None => v,
    })
}

/// `vehicle` with its ESC switched on (`Some(true)`) or off (`Some(false)`) as `--esc` asks, or
/// as its file says (`None`). Off on a vehicle without `[full_vehicle.esc]` changes nothing; on
/// is an error there.
pub fn with_esc(vehicle: Vehicle, esc: Option<bool>) -> Result<Vehicle> {
    match esc {
        Some(on) => vehicle.with_esc_switched(on),
        None => Ok(vehicle),
    }
}
