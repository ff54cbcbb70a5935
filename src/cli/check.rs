//! `ridelab check`: the manoeuvre files' pass criteria for a vehicle, for users and CI.

use ridelab::Result;
use ridelab::foundation::error::Error;
use std::path::PathBuf;

/// Arguments of `ridelab check`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Manoeuvre files.
    #[arg(required = true)]
    manoeuvres: Vec<PathBuf>,
    #[command(flatten)]
    design: super::DesignArgs,
    /// Write a JUnit XML report here.
    #[arg(long)]
    junit: Option<PathBuf>,
    /// ESC on or off, overriding the vehicle file's `[full_vehicle.esc]` [default: the file's].
    #[arg(long, value_enum)]
    esc: Option<super::EscSwitch>,
}

pub fn run(a: Args) -> Result<()> {
    let d = &a.design;
    let results = super::with_spinner("check", || {
        ridelab::pipeline::check::check(
            &a.manoeuvres,
            &d.vehicle.vehicle,
            d.vehicle.load_case(),
            d.curves.as_deref(),
            super::EscSwitch::on(a.esc),
            a.junit.as_deref(),
        )
    })?;
    let table = ridelab::report::check::table(&results);
    super::print_lines(&table.lines);
    if table.failures > 0 {
        return Err(Error::numerical("check", format!("{} of {} criteria failed", table.failures, table.total)));
    }
    println!("{}", ridelab::report::check::all_pass_line(table.total));
    Ok(())
}
