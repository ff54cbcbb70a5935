//! `ridelab verify`: default against optimised curves through the verification manoeuvres.

use crate::foundation::curves::CurvesFile;
use crate::foundation::error::{InFile, Result};
use crate::verification::procedure::compare::{Comparison, compare, default_manoeuvres};
use std::path::{Path, PathBuf};

/// Runs `manoeuvres` (the seed's three when empty) with the vehicle file's default curves and
/// with `curves_path` applied, both with the load case `load_case` when given, on `realisations`
/// road realisations; writes `report.md`, its figures and `recording.rrd` into `out`.
pub fn verify(
    vehicle_path: &Path,
    load_case: Option<&str>,
    curves_path: &Path,
    manoeuvres: &[PathBuf],
    realisations: usize,
    out: &Path,
) -> Result<Vec<Comparison>> {
    let vehicle = super::without_esc(&super::loaded_vehicle(vehicle_path, load_case, None)?);
    let curves = CurvesFile::load(curves_path)?;
    curves.check_against(&vehicle).in_file(curves_path)?;
    let manoeuvres = if manoeuvres.is_empty() { default_manoeuvres() } else { manoeuvres.to_vec() };
    let comparisons = compare(&vehicle, &curves, &manoeuvres, realisations)?;
    let staged = crate::foundation::io::StagedDir::new(out)?;
    crate::report::verify::write_all(staged.path(), (vehicle_path, &vehicle), (curves_path, &curves), &comparisons)?;
    staged.commit()?;
    Ok(comparisons)
}
