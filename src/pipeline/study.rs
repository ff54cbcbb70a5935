//! `ridelab study`: the seed's chain over a study file's cases (front on the quarter car, rear on
//! the half car, each by SLSQP with its grid cross-check, the optimum's uncertainty and the
//! Pareto fronts), its outputs, and the verification of the optimised curves in the full vehicle
//! (seed section 5.3) when the vehicle file describes one.

use crate::foundation::error::Result;
use crate::foundation::io::StagedDir;
use crate::foundation::progress::Progress;
use crate::report::study::{summary_json, write_study, write_summary};
use crate::seed::study::Study;
use crate::seed::study_file::Study as StudyFile;
use crate::verification::full_vehicle::FullVehicle;
use crate::verification::procedure::compare::{
    LoadCaseComparison, compare_load_cases, default_manoeuvres, load_case_vehicles,
};
use crate::verification::procedure::transfer::{MapSpec, TransferCase, TransferMap, TransferSettings, transfer_map};
use std::path::Path;

/// What the study gave.
pub struct StudyReport {
    /// The study file.
    pub file: StudyFile,
    /// Both axles and the curves.
    pub study: Study,
    /// The full-vehicle maps of both axles around the lumped optimum, when the study asks and the
    /// vehicle has full-vehicle data.
    pub transfer: Vec<TransferMap>,
    /// The verification in each load case of the study file, when the vehicle has full-vehicle
    /// data.
    pub comparisons: Option<Vec<LoadCaseComparison>>,
    /// The study's `summary.json`.
    pub summary: serde_json::Value,
}

/// Runs the study file `study_path` (its vehicle replaced by `vehicle_override`, its grid by
/// `grid_n`, when given), with the verification manoeuvres on `realisations` road realisations
/// in every load case its operating cases use, ESC as `esc` asks ([`super::with_esc`]), writing everything into `out` (staged: complete or not at all).
pub fn study(
    study_path: &Path,
    vehicle_override: Option<&Path>,
    grid_n: Option<usize>,
    realisations: usize,
    esc: Option<bool>,
    out: &Path,
    progress: &Progress,
) -> Result<StudyReport> {
    if let Some(n) = grid_n {
        crate::seed::optimise::check_grid_n(n)?;
    }
    crate::verification::procedure::compare::check_realisations(realisations)?;
    let mut file = StudyFile::load(study_path, vehicle_override)?;
    if let Some(n) = grid_n {
        file.spec.grid_n = n;
    }
    // `--esc on` on a vehicle without ESC fails before the lumped study runs.
    let vehicle = super::with_esc(file.vehicle.clone(), esc)?;
    let vehicle_path = vehicle.path.clone();
    let vehicle_path = vehicle_path.as_path();
    // The URDF and the tyre file read once, before the lumped study, for every full-vehicle run.
    let full = match vehicle.spec.full_vehicle {
        Some(_) => Some(FullVehicle::load(&vehicle)?),
        None => None,
    };
    let study = crate::seed::study::run(&file, progress)?;
    let transfer = match &full {
        Some(full) => transfer_maps(full, &file, &study, progress)?,
        None => Vec::new(),
    };
    let staged = StagedDir::new(out)?;
    let (comparisons, summary) = staged.fill(|dir| {
        write_study(dir, &file, &study, &transfer)?;
        if !transfer.is_empty() {
            crate::report::transfer::write_transfer(dir, &transfer)?;
        }
        let curves_path = out.join("optimised.toml");
        let comparisons = if let Some(full) = &full {
            let cases = load_case_vehicles(&vehicle, &file.load_cases())?;
            let cases = super::verify::esc_cases(cases, esc)?;
            let cases = compare_load_cases(full, &cases, &study.curves, &default_manoeuvres(), realisations)?;
            crate::report::verify::write_all(&dir.join("verify"), vehicle_path, (&curves_path, &study.curves), &cases)?;
            Some(cases)
        } else {
            None
        };
        let summary = summary_json(&study, &transfer, comparisons.as_deref());
        write_summary(dir, &summary)?;
        Ok((comparisons, summary))
    })?;
    staged.commit()?;
    Ok(StudyReport { file, study, transfer, comparisons, summary })
}

/// The full-vehicle check of the lumped optimum: per axle, the study file's
/// `[full_vehicle]` map around the lumped optimum (the other axle at its optimum) over every
/// operating case on its first `realisations` road realisations, the same roads, speeds and
/// loads the lumped models drove; empty when the file or the vehicle has no full-vehicle part.
fn transfer_maps(full: &FullVehicle, file: &StudyFile, study: &Study, progress: &Progress) -> Result<Vec<TransferMap>> {
    let (Some(t), Some(_)) = (&file.spec.full_vehicle, &file.vehicle.spec.full_vehicle) else {
        return Ok(Vec::new());
    };
    let s = &file.spec;
    let mut cases = Vec::new();
    for c in &file.cases {
        for k in 0..t.realisations {
            cases.push(TransferCase {
                name: if t.realisations > 1 { format!("{}, road {}", c.name, k + 1) } else { c.name.clone() },
                vehicle: c.vehicle.clone(),
                road: file.road_spec(c.road, k),
                speed_m_s: c.speed_m_s,
                duration_s: s.duration_s,
                transient_s: s.transient_s,
                weight: c.weight,
            });
        }
    }
    let design = study.curves.design();
    study
        .axles
        .iter()
        .map(|a| {
            let centre = a.optimum.best.scales;
            let spec = MapSpec {
                axle: a.axle(),
                centre,
                half_span: (t.half_span * centre.spring, t.half_span * centre.damper),
                n: t.n,
                settings: TransferSettings {
                    rule: a.objective.problem.rule(),
                    combine: s.combine,
                    spring_bounds: s.spring_bounds,
                    damper_bounds: s.damper_bounds,
                },
            };
            transfer_map(full, &cases, &design, &spec, progress)
        })
        .collect()
}
