//! `ridelab verify`: default against optimised curves through the verification manoeuvres, in
//! each load case asked for.

use crate::foundation::curves::CurvesFile;
use crate::foundation::error::{InFile, Result};
use crate::foundation::vehicle::Vehicle;
use crate::verification::procedure::compare::{
    LoadCaseComparison, check_realisations, compare_load_cases, default_load_cases, default_manoeuvres,
    load_case_vehicles,
};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// One verification, as a value: what `ridelab verify` runs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VerifyJob {
    /// The vehicle file (its default curves are the baseline).
    pub vehicle: PathBuf,
    /// The optimised curves (`optimised.toml`).
    pub curves: PathBuf,
    /// Manoeuvre files; empty: [`default_manoeuvres`].
    pub manoeuvres: Vec<PathBuf>,
    /// Road realisations of each rough-road manoeuvre.
    pub realisations: usize,
    /// Load cases (`[[load_case]]` names); empty: [`default_load_cases`] (the vehicle as written
    /// when the file has none).
    pub load_cases: Vec<String>,
    /// ESC on (`Some(true)`) or off (`Some(false)`) overriding the vehicle file; `None`: as the
    /// file says.
    pub esc: Option<bool>,
}

/// Runs `job`: its manoeuvres with the vehicle file's default curves and with the optimised ones,
/// in each of its load cases, on its road realisations; writes `report.md`, its figures,
/// `summary.json` and `recording.rrd` into `out`. A load case the vehicle lacks, or ESC asked on
/// a vehicle without one, fails before anything runs.
pub fn verify(job: &VerifyJob, out: &Path) -> Result<Vec<LoadCaseComparison>> {
    check_realisations(job.realisations)?;
    let vehicle = super::with_esc(Vehicle::load(&job.vehicle)?, job.esc)?;
    let names = if job.load_cases.is_empty() { default_load_cases(&vehicle) } else { job.load_cases.clone() };
    let cases = esc_cases(load_case_vehicles(&vehicle, &names)?, job.esc)?;
    let curves = CurvesFile::load(&job.curves)?;
    curves.check_against(&vehicle).in_file(&job.curves)?;
    let manoeuvres = if job.manoeuvres.is_empty() { default_manoeuvres() } else { job.manoeuvres.clone() };
    let full = crate::verification::full_vehicle::FullVehicle::load(&vehicle)?;
    let cases = compare_load_cases(&full, &cases, &curves, &manoeuvres, job.realisations)?;
    let staged = crate::foundation::io::StagedDir::new(out)?;
    staged.fill(|dir| crate::report::verify::write_all(dir, &job.vehicle, (&job.curves, &curves), &cases))?;
    staged.commit()?;
    Ok(cases)
}

/// Each load case's vehicle with its ESC set as `esc` asks ([`super::with_esc`]: a load case
/// starts from the file as written).
pub fn esc_cases(cases: Vec<(Option<String>, Vehicle)>, esc: Option<bool>) -> Result<Vec<(Option<String>, Vehicle)>> {
    cases.into_iter().map(|(name, v)| Ok((name, super::with_esc(v, esc)?))).collect()
}
