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

/// Objective evaluations a study's SLSQP run from the base design is assumed to take, for the
/// work estimate ([`lumped_work`]): measured 171 (front, quarter car) and 377 (rear, half car)
/// on `studies/van.toml`; an optimisation stops after [`STUDY_MAX_ITERATIONS`] iterations.
pub const SLSQP_EVALUATIONS_ESTIMATE: u64 = 400;

/// Objective evaluations assumed per Pareto point (SLSQP at the sweep's coarser tolerance, from
/// the previous point's optimum).
pub const SWEEP_EVALUATIONS_ESTIMATE: u64 = 100;

/// The lumped-model work of a study, estimated before it runs.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct LumpedWork {
    /// Runs: one case on one road realisation, `duration_s` simulated.
    pub runs: u64,
    /// Their simulated time (s).
    pub simulated_s: f64,
    /// Their CPU time (s) at the rates measured on this machine.
    pub cpu_s: f64,
}

/// The lumped-model work of the study `file`: per axle, SLSQP ([`SLSQP_EVALUATIONS_ESTIMATE`]
/// evaluations) and the `grid_n`² grid over every case and realisation, the case table and
/// improvement, the held-out realisations, the re-optimisation per realisation and the Pareto
/// points ([`SWEEP_EVALUATIONS_ESTIMATE`] each) as the file asks; its CPU time from each model's
/// speed measured here: a batch of [`super::objective::BATCH`] designs (as the grid and the
/// sweeps evaluate them) over the first 4 cases on their first road realisation with records of
/// at most 4 s after the transient, timed on one thread after one warm-up batch.
pub fn lumped_work(file: &StudyFile) -> Result<LumpedWork> {
    use crate::foundation::characteristic::Scales;
    let s = &file.spec;
    let cases = file.cases.len() as u64;
    let r = s.realisations as u64;
    let per_evaluation = cases * r;
    let mut runs = (SLSQP_EVALUATIONS_ESTIMATE + (s.grid_n * s.grid_n) as u64 + 4) * per_evaluation;
    if let Some(u) = &s.uncertainty {
        runs += 2 * cases * u.held_out_realisations as u64;
        if u.reoptimise && r > 1 {
            runs += r * SLSQP_EVALUATIONS_ESTIMATE * cases;
        }
    }
    if let Some(p) = &s.pareto {
        runs += p.points as u64 * SWEEP_EVALUATIONS_ESTIMATE * per_evaluation;
    }
    // The probe: at most the first 4 cases, records of at most 4 s after the transient, on the
    // first realisation, so that the estimate of a study of hours takes a moment.
    let mut probe = file.clone();
    probe.cases.truncate(4);
    probe.spec.duration_s = s.duration_s.min(s.transient_s + 4.0);
    let probe_cases = probe.cases.len() as u64;
    let profiles = probe.profiles(0..1);
    let designs: Vec<Scales> = (0..super::objective::BATCH)
        .map(|i| Scales { spring: 0.8 + 0.1 * i as f64, damper: 1.2 - 0.1 * i as f64 })
        .collect();
    // Timed on one thread: rayon's idle workers spin, which a process CPU clock would count.
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .map_err(|e| crate::foundation::error::Error::numerical("work estimate", e))?;
    let mut cpu_s = 0.0;
    for model in [Model::Quarter, Model::Half] {
        let objective = probe.objective(model, 0..1, &profiles)?;
        let batch_s = one.install(|| {
            let mut ws = objective.workspace();
            objective.evaluate_many(&designs, &mut ws);
            let start = std::time::Instant::now();
            objective.evaluate_many(&designs, &mut ws);
            start.elapsed().as_secs_f64().max(1e-6)
        });
        let per_simulated_s = batch_s / ((designs.len() as u64 * probe_cases) as f64 * probe.spec.duration_s);
        cpu_s += runs as f64 * s.duration_s * per_simulated_s;
    }
    Ok(LumpedWork { runs: 2 * runs, simulated_s: 2.0 * runs as f64 * s.duration_s, cpu_s })
}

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

/// Fewest grid points per axis that cross-check SLSQP: on a coarser grid "within one cell" is a
/// quarter of the bounds or more (3 x 3: a whole half), which any optimum meets.
pub const MIN_CROSS_CHECK_GRID_N: usize = 9;

/// Whether SLSQP's optimum agrees with the grid's best cell: a grid of at least
/// [`MIN_CROSS_CHECK_GRID_N`] points per axis, the optimum within one cell in each scale and no
/// worse than the cell to 0.1 %.
pub fn agrees_with_grid(objective: &Objective, opt: &Optimum, map: &GridMap) -> bool {
    let n = map.n;
    if n < MIN_CROSS_CHECK_GRID_N {
        return false;
    }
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
