//! `ridelab run`: one manoeuvre with the full vehicle, every amplitude of an FMVSS 126 series, or
//! every entry speed of an ISO 3888 speed search.

use ridelab::Result;
use ridelab::pipeline::run::RunRequest;
use std::path::PathBuf;

/// Arguments of `ridelab run`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Manoeuvre file (`manoeuvres/*.toml`).
    manoeuvre: PathBuf,
    #[command(flatten)]
    design: super::DesignArgs,
    /// Output directory [default: runs/<manoeuvre name>].
    #[arg(long)]
    out: Option<PathBuf>,
    /// Sample rate of telemetry.csv (Hz); the simulation and the metrics run at 1 kHz.
    #[arg(long, default_value_t = 200.0)]
    telemetry_rate_hz: f64,
    /// Skip the Rerun recording (recording.rrd).
    #[arg(long)]
    no_recording: bool,
    /// ESC on or off, overriding the vehicle file's `[full_vehicle.esc]` [default: the file's].
    #[arg(long, value_enum)]
    esc: Option<super::EscSwitch>,
}

pub fn run(a: Args) -> Result<()> {
    let req = RunRequest {
        manoeuvre: a.manoeuvre,
        vehicle: a.design.vehicle.vehicle,
        curves: a.design.curves,
        load_case: a.design.vehicle.load_case,
        esc: super::EscSwitch::on(a.esc),
        out: a.out,
        telemetry_rate_hz: a.telemetry_rate_hz,
        record: !a.no_recording,
    };
    let r = super::with_spinner("run", || ridelab::pipeline::run::run(&req))?;
    super::print_lines(&ridelab::report::run::terminal_lines(&r.manoeuvre, &req.manoeuvre, &r.outcome, &r.out));
    Ok(())
}
