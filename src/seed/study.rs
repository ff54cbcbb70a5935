//! The seed's study chain (sections 4-5): the front axle optimised on the quarter car (eq 21), the
//! rear on the half car with its antiroll bar (eq 22), each by SLSQP from the base design and
//! cross-checked against the brute-force grid (seed Figs 16 and 24), over the operating cases
//! and road realisations of a study file; then, as the file asks, the optimum's uncertainty and
//! the Pareto fronts ([`super::robust`]). The optimised curves go into one [`CurvesFile`], the
//! hand-off to the full-vehicle verification.

use super::objective::{Model, Objective};
use super::optimise::{GridMap, Optimum, grid, optimise};
use super::robust::{CaseComparison, Improvement, OptimumSpread, ParetoFront};
use super::study_file::Study as StudyFile;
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
    /// The base design's and the optimum's indices per operating case, over the realisations.
    pub cases: Vec<CaseComparison>,
    /// The improvement over the base design, paired on the study's own realisations.
    pub improvement: Improvement,
    /// The improvement on fresh realisations the optimisation never saw, when asked.
    pub held_out: Option<Improvement>,
    /// The optimum re-optimised on each realisation alone, when asked.
    pub spread: Option<OptimumSpread>,
    /// The comfort / road-holding front, when asked.
    pub pareto: Option<ParetoFront>,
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

/// Runs the chain of `study` (front on the quarter car, rear on the half car): SLSQP over every
/// case and realisation, the grid cross-check, the per-case table and paired improvement, and the
/// uncertainty and Pareto steps the file asks for.
pub fn run(study: &StudyFile, progress: &Progress) -> Result<Study> {
    let vehicle = &study.vehicle;
    let s = &study.spec;
    let mut curves = CurvesFile { vehicle: vehicle.path.display().to_string(), ..Default::default() };
    let mut axles = Vec::new();
    let profiles = study.profiles(0..s.realisations);
    let held_out_n = s.uncertainty.as_ref().map_or(0, |u| u.held_out_realisations);
    let held_out_range = s.realisations..s.realisations + held_out_n;
    let held_out_profiles = if held_out_n > 0 { study.profiles(held_out_range.clone()) } else { Vec::new() };
    for model in [Model::Quarter, Model::Half] {
        let axle = model.default_axle();
        let name = axle.name();
        let objective = study.objective(model, 0..s.realisations, &profiles)?;
        let optimum = slsqp(&objective, STUDY_MAX_ITERATIONS, &format!("{name} SLSQP"), progress)?;
        let grid = grid_map(&objective, s.grid_n, &format!("{name} grid"), progress)?;
        curves.set(axle, axle_curves(vehicle, &objective, &optimum));
        let agrees_with_grid = agrees_with_grid(&objective, &optimum, &grid);
        let best = optimum.best.scales;
        let cases = super::robust::case_table(&objective, best);
        let improvement = super::robust::improvement(&objective, best);
        let held_out = if held_out_n > 0 {
            let o = study.objective(model, held_out_range.clone(), &held_out_profiles)?;
            Some(super::robust::improvement(&o, best))
        } else {
            None
        };
        let spread = match &s.uncertainty {
            Some(u) if u.reoptimise && s.realisations > 1 => {
                let bar = progress.bar(s.realisations as u64, &format!("{name} optimum per realisation"));
                let per: Vec<Objective> = (0..s.realisations)
                    .map(|k| {
                        let one: Vec<Vec<_>> = profiles.iter().map(|p| vec![p[k].clone()]).collect();
                        study.objective(model, k..k + 1, &one)
                    })
                    .collect::<Result<_>>()?;
                let sp = super::robust::optimum_spread(&per, STUDY_MAX_ITERATIONS, &|| bar.inc(1))?;
                bar.finish_and_clear();
                Some(sp)
            }
            _ => None,
        };
        let pareto = match &s.pareto {
            Some(p) => {
                let bar = progress.bar(p.points as u64, &format!("{name} Pareto front"));
                let front =
                    super::robust::pareto_front(&objective, p.points, best, STUDY_MAX_ITERATIONS, &|| bar.inc(1))?;
                bar.finish_and_clear();
                Some(front)
            }
            None => None,
        };
        axles.push(AxleStudy {
            objective,
            optimum,
            grid,
            agrees_with_grid,
            cases,
            improvement,
            held_out,
            spread,
            pareto,
        });
    }
    Ok(Study { axles, curves })
}
