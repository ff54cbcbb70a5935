//! Verification (seed section 5.3): the full vehicle through the ride test and the handling
//! manoeuvres with the default and the optimised curves, run side by side.

use super::{RunResult, run_single};
use crate::foundation::curves::CurvesFile;
use crate::foundation::error::{Error, Result};
use crate::foundation::vehicle::Vehicle;
use crate::verification::manoeuvre::Manoeuvre;
use crate::verification::metrics::Metrics;
use rayon::prelude::*;
use std::path::PathBuf;

/// The verification manoeuvres of the seed paper shipped with ridelab: the ride test, the
/// ISO 3888-1 lane change and the fishhook.
pub fn default_manoeuvres() -> Vec<PathBuf> {
    ["manoeuvres/ride.toml", "manoeuvres/iso3888-1.toml", "manoeuvres/fishhook.toml"].map(PathBuf::from).to_vec()
}

/// Road realisations a rough-road manoeuvre runs on in `verify` and `study` by default.
pub const DEFAULT_REALISATIONS: usize = 3;

/// Most realisations one comparison may ask for.
pub const MAX_REALISATIONS: usize = 20;

/// One manoeuvre run with both sets of curves, on every road realisation.
#[derive(Debug, Clone)]
pub struct Comparison {
    /// The manoeuvre.
    pub manoeuvre: Manoeuvre,
    /// With the default curves, on the file's own road (the figures and the recording).
    pub default: RunResult,
    /// With the optimised curves, on the file's own road.
    pub optimised: RunResult,
    /// The metrics (default, optimised) on every realisation of the rough section, the file's own
    /// first; both designs on the same road (common random numbers), so a difference is not road
    /// noise. One entry for a manoeuvre without a rough section.
    pub realisations: Vec<(Metrics, Metrics)>,
    /// The rough section's seed of each realisation (empty without one).
    pub seeds: Vec<u64>,
}

impl Comparison {
    /// The manoeuvre's display name.
    pub fn name(&self) -> &str {
        self.manoeuvre.name()
    }
}

/// Runs every manoeuvre (one run each: a series or search is an error) with `vehicle` as given
/// and with `curves` applied: on the file's road and, for a manoeuvre with a rough section, on
/// `realisations - 1` more realisations of it (seeds `seed + 1`, `seed + 2`, ...), in parallel.
pub fn compare(
    vehicle: &Vehicle,
    curves: &CurvesFile,
    manoeuvres: &[PathBuf],
    realisations: usize,
) -> Result<Vec<Comparison>> {
    if !(1..=MAX_REALISATIONS).contains(&realisations) {
        return Err(Error::input(
            "--realisations",
            "realisations",
            format!("give 1 to {MAX_REALISATIONS} road realisations, got {realisations}"),
        ));
    }
    let optimised = curves.apply(vehicle);
    manoeuvres
        .iter()
        .map(|file| {
            let m = Manoeuvre::load(file)?;
            let default = RunResult::judge(&m, vehicle, run_single(&m, vehicle)?);
            let opt = RunResult::judge(&m, &optimised, run_single(&m, &optimised)?);
            let seeds: Vec<u64> = match &m.spec.road.rough {
                Some(r) => (0..realisations as u64).map(|i| r.seed.wrapping_add(i)).collect(),
                None => Vec::new(),
            };
            let extra: Vec<(Metrics, Metrics)> = seeds
                .iter()
                .skip(1)
                .collect::<Vec<_>>()
                .par_iter()
                .map(|&&seed| {
                    let mut spec = m.spec.clone();
                    if let Some(r) = &mut spec.road.rough {
                        r.seed = seed;
                    }
                    let other = Manoeuvre::new(&m.file, spec)?;
                    let d = RunResult::judge(&other, vehicle, run_single(&other, vehicle)?).metrics;
                    let o = RunResult::judge(&other, &optimised, run_single(&other, &optimised)?).metrics;
                    Ok((d, o))
                })
                .collect::<Result<_>>()?;
            let mut all = vec![(default.metrics.clone(), opt.metrics.clone())];
            all.extend(extra);
            Ok(Comparison { manoeuvre: m, default, optimised: opt, realisations: all, seeds })
        })
        .collect()
}
