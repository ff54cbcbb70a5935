//! `ridelab verify`: default against optimised curves through the verification manoeuvres.

use ridelab::Result;
use std::path::PathBuf;

/// Arguments of `ridelab verify`.
#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    vehicle: super::LoadCasesArgs,
    /// Optimised curves (`optimised.toml`).
    #[arg(long)]
    curves: PathBuf,
    /// Output directory.
    #[arg(long, default_value = "verify")]
    out: PathBuf,
    /// Manoeuvres to run [default: the ride test, the ISO 3888-1 lane change and the fishhook].
    #[arg(long, num_args = 1..)]
    manoeuvres: Vec<PathBuf>,
    /// Road realisations of each rough-road manoeuvre (1 to 20): seeds seed, seed + 1, ...
    #[arg(long, default_value_t = ridelab::verification::procedure::compare::DEFAULT_REALISATIONS)]
    realisations: usize,
    /// ESC on or off in every run, overriding the vehicle file's `[full_vehicle.esc]`
    /// [default: the file's].
    #[arg(long, value_enum)]
    esc: Option<super::EscSwitch>,
}

pub fn run(a: Args) -> Result<()> {
    let v = a.vehicle;
    let job = ridelab::pipeline::verify::VerifyJob {
        vehicle: v.vehicle,
        curves: a.curves,
        manoeuvres: a.manoeuvres,
        realisations: a.realisations,
        load_cases: v.load_cases,
        esc: super::EscSwitch::on(a.esc),
    };
    let cases = super::with_spinner("verify", || ridelab::pipeline::verify::verify(&job, &a.out))?;
    super::print_lines(&ridelab::report::verify::terminal_lines(&cases));
    println!("wrote {}", a.out.join("report.md").display());
    Ok(())
}
