//! `ridelab study`: the seed's chain over a study file's cases (front on the quarter car, rear on
//! the half car, each by SLSQP with its grid cross-check, the optimum's uncertainty and the
//! Pareto fronts), its outputs, and the verification of the optimised curves in the full vehicle
//! (seed section 5.3) when the vehicle file describes one.

use crate::foundation::error::{Error, Result};
use crate::foundation::io::StagedDir;
use crate::foundation::progress::Progress;
use crate::foundation::vehicle::Vehicle;
use crate::report::study::{summary_json, write_study, write_summary};
use crate::seed::study::Study;
use crate::seed::study_file::Study as StudyFile;
use crate::verification::full_vehicle::FullVehicle;
use crate::verification::procedure::compare::{
    LoadCaseComparison, compare_load_cases, default_manoeuvres, load_case_vehicles, verification_work,
};
use crate::verification::procedure::transfer::{
    MapSpec, TransferCase, TransferMap, TransferSettings, map_rides, ride_rate, transfer_map,
};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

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

/// One study, as a value: what `ridelab study` runs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StudyJob {
    /// The study file.
    pub study: PathBuf,
    /// A vehicle file in place of the study file's.
    pub vehicle: Option<PathBuf>,
    /// Grid points per axis in place of the study file's `grid_n`.
    pub grid_n: Option<usize>,
    /// Road realisations of each rough-road verification manoeuvre.
    pub realisations: usize,
    /// ESC on (`Some(true)`) or off (`Some(false)`) in the verification, overriding the vehicle
    /// file; `None`: as the file says.
    pub esc: Option<bool>,
    /// Run even when the work estimate is above the study file's `max_estimated_min`.
    pub confirmed: bool,
}

/// The work a study will do, estimated before it starts (runs x simulated time, at rates measured
/// on this machine at start-up).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct WorkEstimate {
    /// The lumped models' runs ([`crate::seed::study::lumped_work`]).
    pub lumped: crate::seed::study::LumpedWork,
    /// Full-vehicle runs: the maps and the verification.
    pub full_vehicle_runs: u64,
    /// Their simulated time at most (s).
    pub full_vehicle_simulated_s: f64,
    /// Full vehicle's measured speed (simulated s per CPU s, set-up included); 0 without runs.
    pub full_vehicle_x_real_time: f64,
    /// Threads the study runs on.
    pub threads: usize,
}

impl WorkEstimate {
    /// Estimated CPU time (s).
    pub fn cpu_s(&self) -> f64 {
        let full = if self.full_vehicle_runs > 0 {
            self.full_vehicle_simulated_s / self.full_vehicle_x_real_time
        } else {
            0.0
        };
        self.lumped.cpu_s + full
    }

    /// Estimated wall time (s): the CPU time shared by the threads.
    pub fn wall_s(&self) -> f64 {
        self.cpu_s() / self.threads.max(1) as f64
    }

    /// The estimate in one line.
    pub fn line(&self) -> String {
        let full = if self.full_vehicle_runs > 0 {
            format!(
                " and {} full-vehicle runs ({} simulated at most, {:.0} x real time)",
                self.full_vehicle_runs,
                duration(self.full_vehicle_simulated_s),
                self.full_vehicle_x_real_time
            )
        } else {
            String::new()
        };
        format!(
            "estimated work: {} lumped runs ({} simulated, {:.0} x real time){full}: about {} on {} threads",
            self.lumped.runs,
            duration(self.lumped.simulated_s),
            self.lumped.simulated_s / self.lumped.cpu_s.max(1e-9),
            duration(self.wall_s()),
            self.threads
        )
    }
}

/// `s` seconds in the largest unit that keeps it readable.
fn duration(s: f64) -> String {
    if s < 120.0 {
        format!("{s:.0} s")
    } else if s < 7200.0 {
        format!("{:.1} min", s / 60.0)
    } else {
        format!("{:.1} h", s / 3600.0)
    }
}

/// A study loaded and estimated, ready to run.
pub struct PreparedStudy {
    job: StudyJob,
    file: StudyFile,
    vehicle: Vehicle,
    full: Option<FullVehicle>,
    /// The work it will do.
    pub estimate: WorkEstimate,
}

impl StudyJob {
    /// Loads the study file and its vehicle (the URDF and tyre file once, for every full-vehicle
    /// run), measures the lumped and full-vehicle rates and estimates the work; a study estimated
    /// above its `max_estimated_min` is refused unless the job is `confirmed`.
    pub fn prepare(&self) -> Result<PreparedStudy> {
        if let Some(n) = self.grid_n {
            crate::seed::optimise::check_grid_n(n)?;
        }
        crate::verification::procedure::compare::check_realisations(self.realisations)?;
        let mut file = StudyFile::load(&self.study, self.vehicle.as_deref())?;
        if let Some(n) = self.grid_n {
            file.spec.grid_n = n;
        }
        // `--esc on` on a vehicle without ESC fails before the lumped study runs.
        let vehicle = super::with_esc(file.vehicle.clone(), self.esc)?;
        let full = match vehicle.spec.full_vehicle {
            Some(_) => Some(FullVehicle::load(&vehicle)?),
            None => None,
        };
        let estimate = estimate(&file, &vehicle, full.as_ref(), self.realisations)?;
        let limit = file.spec.max_estimated_min;
        if !self.confirmed && estimate.wall_s() > 60.0 * limit {
            return Err(Error::input(
                &self.study,
                "max_estimated_min",
                format!(
                    "the study is estimated at {} on {} threads, above its limit of {limit} min ({}); confirm it (study --yes) or raise max_estimated_min",
                    duration(estimate.wall_s()),
                    estimate.threads,
                    estimate.line()
                ),
            ));
        }
        Ok(PreparedStudy { job: self.clone(), file, vehicle, full, estimate })
    }
}

/// The study's work ([`WorkEstimate`]): the lumped runs, the maps' rides and the verification's
/// runs in every load case, at the rates measured here.
fn estimate(
    file: &StudyFile,
    vehicle: &Vehicle,
    full: Option<&FullVehicle>,
    realisations: usize,
) -> Result<WorkEstimate> {
    let mut estimate = WorkEstimate {
        lumped: crate::seed::study::lumped_work(file)?,
        full_vehicle_runs: 0,
        full_vehicle_simulated_s: 0.0,
        full_vehicle_x_real_time: 0.0,
        threads: rayon::current_num_threads(),
    };
    let Some(full) = full else { return Ok(estimate) };
    if let (Some(t), Some(_)) = (&file.spec.full_vehicle, &file.vehicle.spec.full_vehicle) {
        // The map rides every operating case on each of its realisations (`transfer_cases`).
        let rides = 2 * map_rides(t.n, file.cases.len() * t.realisations);
        estimate.full_vehicle_runs += rides;
        estimate.full_vehicle_simulated_s += rides as f64 * file.spec.duration_s;
    }
    let load_cases = file.load_cases().len().max(1) as u64;
    let (runs, simulated_s) = verification_work(&default_manoeuvres(), realisations, vehicle.esc_enabled())?;
    estimate.full_vehicle_runs += load_cases * runs;
    estimate.full_vehicle_simulated_s += load_cases as f64 * simulated_s;
    // The rate on the first operating case's road, speed and load.
    let first = &file.cases[0];
    estimate.full_vehicle_x_real_time =
        ride_rate(full, &first.vehicle, &file.road_spec(first.road, 0), first.speed_m_s)?;
    Ok(estimate)
}

impl PreparedStudy {
    /// Runs the study: the lumped chain, the full-vehicle maps, the verification manoeuvres on
    /// the job's road realisations in every load case the study file's operating cases use, ESC
    /// as the job asks ([`super::with_esc`]), writing everything into `out` (staged: complete or
    /// not at all).
    pub fn run(self, out: &Path, progress: &Progress) -> Result<StudyReport> {
        let PreparedStudy { job, file, vehicle, full, .. } = self;
        let vehicle_path = vehicle.path.clone();
        let vehicle_path = vehicle_path.as_path();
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
                let cases = super::verify::esc_cases(cases, job.esc)?;
                let bar = progress.spinner("verification");
                let cases = compare_load_cases(full, &cases, &study.curves, &default_manoeuvres(), job.realisations)?;
                bar.finish_and_clear();
                crate::report::verify::write_all(
                    &dir.join("verify"),
                    vehicle_path,
                    (&curves_path, &study.curves),
                    &cases,
                )?;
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
}

/// The operating cases of `file` on the first `realisations` roads of its `[full_vehicle]` map,
/// as the maps ride them; empty without a map.
fn transfer_cases(file: &StudyFile) -> Vec<TransferCase> {
    let Some(t) = &file.spec.full_vehicle else { return Vec::new() };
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
    cases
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
    let cases = transfer_cases(file);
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
