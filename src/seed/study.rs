//! The seed's study chain (sections 4-5): the front axle optimised on the quarter car (eq 21), the
//! rear on the half car with its antiroll bar (eq 22), each by SLSQP from the base design and
//! cross-checked against the brute-force grid (seed Figs 16 and 24); the optimised curves go
//! into one [`CurvesFile`], the hand-off to the full-vehicle verification.

use super::objective::{Model, Objective, Problem};
use super::optimise::{GridMap, Optimum, grid, optimise};
use crate::foundation::curves::{AxleCurves, CurvesFile};
use crate::foundation::error::Result;
use crate::foundation::progress::Progress;
use crate::foundation::vehicle::{AxlePosition, Vehicle};

/// Most SLSQP iterations of a study's optimisation.
pub const STUDY_MAX_ITERATIONS: usize = 100;

/// One axle's optimisation and its grid cross-check.
pub struct AxleStudy {
    /// The objective (problem and base design).
    pub objective: Objective,
    /// The SLSQP optimum.
    pub optimum: Optimum,
    /// The grid map.
    pub grid: GridMap,
    /// SLSQP's optimum lies within one grid cell of the grid's best cell and is no worse than it
    /// (to 0.1 %).
    pub agrees_with_grid: bool,
}

impl AxleStudy {
    /// The lumped model.
    pub fn model(&self) -> Model {
        self.objective.problem.model
    }

    /// The axle.
    pub fn axle(&self) -> AxlePosition {
        self.objective.problem.axle
    }
}

/// The study: both axles and the optimised curves.
pub struct Study {
    /// Front (quarter car), then rear (half car).
    pub axles: Vec<AxleStudy>,
    /// The optimised curves of both axles.
    pub curves: CurvesFile,
}

/// SLSQP from the base design, at most `max_iterations`, with a progress bar labelled `label`.
pub fn slsqp(objective: &Objective, max_iterations: usize, label: &str, progress: &Progress) -> Result<Optimum> {
    let bar = progress.bar(max_iterations as u64, label);
    let opt = optimise(objective, max_iterations, &|row| {
        bar.set_position(row.iteration as u64);
        bar.set_message(format!("I = {:.5}", row.eval.objective));
    })?;
    bar.finish_and_clear();
    Ok(opt)
}

/// The `n` x `n` grid map, with a progress bar labelled `label`.
pub fn grid_map(objective: &Objective, n: usize, label: &str, progress: &Progress) -> Result<GridMap> {
    let bar = progress.bar((n * n) as u64, label);
    let map = grid(objective, n, &|| bar.inc(1))?;
    bar.finish_and_clear();
    Ok(map)
}

/// The optimised curves of one axle, ready for `optimised.toml`.
pub fn axle_curves(vehicle: &Vehicle, objective: &Objective, opt: &Optimum) -> AxleCurves {
    let spec = match objective.problem.axle {
        AxlePosition::Front => &vehicle.spec.front,
        AxlePosition::Rear => &vehicle.spec.rear,
    };
    AxleCurves::new(objective.problem.model.name(), spec, opt.best.scales, opt.initial.objective, opt.best.objective)
}

/// Whether SLSQP's optimum agrees with the grid's best cell: within one cell in each scale and
/// no worse than it to 0.1 %.
pub fn agrees_with_grid(objective: &Objective, opt: &Optimum, map: &GridMap) -> bool {
    let n = map.n;
    let p = &objective.problem;
    let step_s = (p.spring_bounds.1 - p.spring_bounds.0) / (n - 1) as f64;
    let step_d = (p.damper_bounds.1 - p.damper_bounds.0) / (n - 1) as f64;
    let within_cell = (opt.best.scales.spring - map.best.scales.spring).abs() <= step_s * 1.0001
        && (opt.best.scales.damper - map.best.scales.damper).abs() <= step_d * 1.0001;
    within_cell && opt.best.objective <= map.best.objective * (1.0 + 1e-3)
}

/// Runs the chain on `vehicle`: `problems` (the quarter car's, then the half car's), each by
/// SLSQP and on an `n` x `n` grid.
pub fn run(vehicle: &Vehicle, problems: [Problem; 2], n: usize, progress: &Progress) -> Result<Study> {
    super::optimise::check_grid_n(n)?;
    let mut curves = CurvesFile { vehicle: vehicle.path.display().to_string(), ..Default::default() };
    let mut axles = Vec::new();
    for problem in problems {
        let axle = problem.axle;
        let objective = Objective::new(vehicle, problem)?;
        let optimum = slsqp(&objective, STUDY_MAX_ITERATIONS, &format!("{} SLSQP", axle.name()), progress)?;
        let grid = grid_map(&objective, n, &format!("{} grid", axle.name()), progress)?;
        curves.set(axle, axle_curves(vehicle, &objective, &optimum));
        let agrees_with_grid = agrees_with_grid(&objective, &optimum, &grid);
        axles.push(AxleStudy { objective, optimum, grid, agrees_with_grid });
    }
    Ok(Study { axles, curves })
}
