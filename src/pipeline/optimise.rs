//! `ridelab optimise` and `ridelab grid`: one axle of the seed's method, by SLSQP or on a grid,
//! with its outputs.

use crate::foundation::error::{InFile, Result};
use crate::foundation::io::StagedDir;
use crate::foundation::progress::Progress;
use crate::foundation::vehicle::Vehicle;
use crate::report::optimise::{write_grid, write_optimisation};
use crate::report::recording::write_history_recording;
use crate::seed::objective::{Objective, Problem};
use crate::seed::optimise::{GridMap, Optimum};
use crate::seed::study::{grid_map, slsqp};
use std::path::Path;

/// One axle's optimisation and where its vehicle came from.
pub struct Optimisation {
    /// The vehicle.
    pub vehicle: Vehicle,
    /// The objective.
    pub objective: Objective,
    /// The optimum.
    pub optimum: Optimum,
}

/// Optimises `problem` on the vehicle file `vehicle_path` (with its load case `load_case` when
/// given) by SLSQP (at most `max_iterations`),
/// writing `optimised.toml`, `history.csv`, figures and (when `record`) `recording.rrd` to `out`.
pub fn optimise(
    vehicle_path: &Path,
    load_case: Option<&str>,
    problem: Problem,
    max_iterations: usize,
    out: &Path,
    record: bool,
    progress: &Progress,
) -> Result<Optimisation> {
    let vehicle = super::loaded_vehicle(vehicle_path, load_case, None)?;
    // A constraint no design meets names its key; the command line names its flag.
    let objective = Objective::new(&vehicle, problem).on_command_line()?;
    let optimum = slsqp(&objective, max_iterations, "SLSQP", progress)?;
    let staged = StagedDir::new(out)?;
    staged.fill(|dir| {
        write_optimisation(dir, &vehicle, &objective, &optimum)?;
        if record {
            let model = objective.problem.model;
            write_history_recording(&dir.join("recording.rrd"), "ridelab optimise", model, Some(&optimum), None, None)?;
        }
        Ok(())
    })?;
    staged.commit()?;
    Ok(Optimisation { vehicle, objective, optimum })
}

/// Maps `problem`'s objective on the vehicle file `vehicle_path` (with its load case `load_case`
/// when given) on an `n` x `n` grid, writing `grid.csv`, its figure and (when
/// `record`) `recording.rrd` to `out`.
pub fn grid(
    vehicle_path: &Path,
    load_case: Option<&str>,
    problem: Problem,
    n: usize,
    out: &Path,
    record: bool,
    progress: &Progress,
) -> Result<(Objective, GridMap)> {
    let vehicle = super::loaded_vehicle(vehicle_path, load_case, None)?;
    // A constraint no design meets names its key; the command line names its flag.
    let objective = Objective::new(&vehicle, problem).on_command_line()?;
    let map = grid_map(&objective, n, "grid", progress)?;
    let staged = StagedDir::new(out)?;
    staged.fill(|dir| {
        write_grid(dir, &map, None)?;
        if record {
            let model = objective.problem.model;
            write_history_recording(&dir.join("recording.rrd"), "ridelab grid", model, None, Some(&map), None)?;
        }
        Ok(())
    })?;
    staged.commit()?;
    Ok((objective, map))
}
