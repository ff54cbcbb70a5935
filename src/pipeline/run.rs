//! `ridelab run`: a manoeuvre file's plan with the full vehicle, every run written as it
//! finishes ([`RunWriter`]), then the plan's `summary.json`; all of it staged and moved into the
//! output directory only when complete.

use crate::foundation::error::Result;
use crate::foundation::io::StagedDir;
use crate::report::run::{RunWriter, default_out};
use crate::verification::full_vehicle::FullVehicle;
use crate::verification::manoeuvre::Manoeuvre;
use crate::verification::procedure::{Outcome, execute};
use std::path::PathBuf;

/// What `ridelab run` was asked.
#[derive(Debug, Clone)]
pub struct RunRequest {
    /// Manoeuvre file.
    pub manoeuvre: PathBuf,
    /// Vehicle file.
    pub vehicle: PathBuf,
    /// Optimised curves to apply.
    pub curves: Option<PathBuf>,
    /// Load case of the vehicle file to apply (`[[load_case]]` name).
    pub load_case: Option<String>,
    /// ESC on or off (`--esc`), overriding the vehicle file; `None`: as the file says.
    pub esc: Option<bool>,
    /// Output directory; `runs/<manoeuvre stem>` when absent.
    pub out: Option<PathBuf>,
    /// Sample rate of `telemetry.csv` (Hz).
    pub telemetry_rate_hz: f64,
    /// Write `recording.rrd`.
    pub record: bool,
}

/// What a run gave.
pub struct RunReport {
    /// The manoeuvre.
    pub manoeuvre: Manoeuvre,
    /// Its outcome.
    pub outcome: Outcome,
    /// Where the outputs are.
    pub out: PathBuf,
}

/// Runs `req`'s manoeuvre and writes its outputs.
pub fn run(req: &RunRequest) -> Result<RunReport> {
    let started = std::time::Instant::now();
    let m = Manoeuvre::load(&req.manoeuvre)?;
    let vehicle = super::loaded_vehicle(&req.vehicle, req.load_case.as_deref(), req.curves.as_deref())?;
    let vehicle = super::with_esc(vehicle, req.esc)?;
    let out = req.out.clone().unwrap_or_else(|| default_out(&req.manoeuvre));
    let mut inputs = serde_json::json!({
        "manoeuvre": req.manoeuvre, "vehicle": req.vehicle, "curves": req.curves, "spec": m.spec,
    });
    if let Some(name) = &req.load_case {
        inputs["load_case"] = serde_json::json!(name);
    }
    if let Some(on) = req.esc {
        inputs["esc"] = serde_json::json!(if on { "on" } else { "off" });
    }
    let staged = StagedDir::new(&out)?;
    let outcome = staged.fill(|dir| {
        let mut writer = RunWriter::new(&m, &vehicle, dir, req.telemetry_rate_hz, req.record, inputs)?;
        let full = FullVehicle::load(&vehicle)?;
        let outcome = execute(&m, &full, &mut writer)?;
        writer.finish(&outcome, started.elapsed().as_secs_f64())?;
        Ok(outcome)
    })?;
    staged.commit()?;
    Ok(RunReport { manoeuvre: m, outcome, out })
}
