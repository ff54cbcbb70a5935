//! Subcommands, one file each.

mod check;
mod comfort;
mod fit_damper;
mod inspect;
mod optimise;
mod road;
mod run;
mod tyre;
mod verify;

use clap::{Parser, Subcommand};
use ridelab::Result;
use ridelab::foundation::error::{COMMAND_LINE, Error};
use std::path::{Path, PathBuf};

/// Optimise nonlinear suspension characteristics on lumped quarter- and half-car models.
#[derive(Debug, Parser)]
#[command(name = "ridelab", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Synthesise a two-track road profile (ISO 8608 class or Robson spectrum) to CSV.
    Road(road::Args),
    /// ISO 2631-1 comfort metrics of a measured acceleration history (CSV `t_s,a_m_s2`).
    Comfort(comfort::Args),
    /// Fit seed eq 16, F(v) = A e^(-kv) + B e^(qv), to damper data (CSV `v_m_s,f_n`).
    FitDamper(fit_damper::Args),
    /// Optimise the spring and damper scales of one axle by SLSQP.
    Optimise(optimise::OptimiseArgs),
    /// Map the objective on an n x n grid of the two scales (cross-check of `optimise`).
    Grid(optimise::GridArgs),
    /// Statics, ride frequencies, roll stiffness and understeer of a vehicle (full-vehicle model).
    Inspect(inspect::Args),
    /// Run one manoeuvre with the full vehicle: summary.json, telemetry.csv, figures.
    Run(run::Args),
    /// Check the pass criteria of manoeuvre files for a vehicle (exit code 1 on any failure).
    Check(check::Args),
    /// Verify optimised curves: default and optimised through the verification manoeuvres.
    Verify(verify::Args),
    /// The whole study on a vehicle: optimise front (quarter car) and rear (half car), grid checks.
    Study(optimise::StudyArgs),
    /// Tyre test rig: F_x(kappa), F_y(alpha) and combined slip of a .tir file per load, to CSV and SVG.
    Tyre(tyre::Args),
}

/// `work` with a spinner and its elapsed time on stderr while it runs (when stderr is a terminal):
/// the full-vehicle commands take seconds to minutes.
fn with_spinner<T>(what: &str, work: impl FnOnce() -> Result<T>) -> Result<T> {
    let bar = ridelab::foundation::progress::Progress::on_terminal().spinner(what);
    let result = work();
    bar.finish_and_clear();
    result
}

/// Runs the parsed command; an error about a command-line value names its flag ([`name_flag`]).
pub fn run(cli: Cli) -> Result<()> {
    let result = match cli.command {
        Command::Road(a) => road::run(a),
        Command::Comfort(a) => comfort::run(a),
        Command::FitDamper(a) => fit_damper::run(a),
        Command::Optimise(a) => optimise::run_optimise(a),
        Command::Grid(a) => optimise::run_grid(a),
        Command::Study(a) => optimise::run_study(a),
        Command::Inspect(a) => inspect::run(a),
        Command::Run(a) => run::run(a),
        Command::Check(a) => check::run(a),
        Command::Verify(a) => verify::run(a),
        Command::Tyre(a) => tyre::run(a),
    };
    result.map_err(name_flag)
}

/// The flag that sets each command-line key the library may name in an error
/// ([`Error::argument`]): the one place where keys become flags. A key with an index
/// (`weights[1]`) is looked up without it.
const FLAGS: &[(&str, &str)] = &[
    ("n", "--n"),
    ("max_iterations", "--max-iterations"),
    ("realisations", "--realisations"),
    ("telemetry_rate_hz", "--telemetry-rate-hz"),
    // The lumped problem's keys (`Problem::validate`); `road.*` keys have no flag of their own.
    ("duration_s", "--duration-s"),
    ("speed_m_s", "--speed-kmh"),
    ("dt_s", "--dt-s"),
    ("transient_s", "--transient-s"),
    ("weights", "--weights"),
    ("spring_bounds", "--spring-bounds"),
    ("damper_bounds", "--damper-bounds"),
    ("esc", "--esc"),
    // The manufacturability limits (`Objective::check_feasible`).
    ("constraints.min_travel_to_bump_m", "--min-travel-to-bump-m"),
    ("constraints.min_damper_force_1ms_n", "--damper-force-1ms-n"),
    ("constraints.max_damper_force_1ms_n", "--damper-force-1ms-n"),
    ("load_case", "--load-case"),
    // `ridelab tyre`'s rig settings (`RigSettings::validate`).
    ("fz", "--fz"),
    ("camber_deg", "--camber-deg"),
];

/// `e` with the flag in place of [`COMMAND_LINE`] when it is about a command-line value whose key
/// has a flag ([`FLAGS`]): `--n: n: give 2 to 201 points per axis, got 1`. Every other error is
/// left as it is.
fn name_flag(e: Error) -> Error {
    match e {
        Error::Input { file, key, reason } if file == Path::new(COMMAND_LINE) => {
            let bare = key.split('[').next().unwrap_or_default();
            match FLAGS.iter().find(|(k, _)| *k == bare) {
                Some((_, flag)) => Error::Input { file: PathBuf::from(flag), key, reason },
                None => Error::Input { file, key, reason },
            }
        }
        other => other,
    }
}

/// The vehicle arguments of every command that drives a vehicle (`optimise`, `grid`, `inspect`,
/// `run`, `check`, `verify`): the vehicle file and the load case to apply to it. `study` takes
/// neither: its study file names the vehicle and the load cases of its operating cases.
#[derive(Debug, Clone, clap::Args)]
pub struct VehicleArgs {
    /// Vehicle file.
    #[arg(long, default_value = "vehicles/van.toml")]
    vehicle: PathBuf,
    /// Load case of the vehicle file (`[[load_case]]` name) [default: the vehicle as written].
    #[arg(long, value_name = "NAME")]
    load_case: Option<String>,
}

impl VehicleArgs {
    /// The load case, when given.
    fn load_case(&self) -> Option<&str> {
        self.load_case.as_deref()
    }
}

/// The vehicle arguments of a command that runs several load cases (`verify`): the vehicle file
/// and the load cases to run it in.
#[derive(Debug, Clone, clap::Args)]
pub struct LoadCasesArgs {
    /// Vehicle file.
    #[arg(long, default_value = "vehicles/van.toml")]
    vehicle: PathBuf,
    /// Load case of the vehicle file (`[[load_case]]` name) to run in; repeat for more
    /// [default: the file's lightest and heaviest, on the van "kerb + driver" and "full payload";
    /// the vehicle as written when it has none].
    #[arg(long = "load-case", value_name = "NAME")]
    load_cases: Vec<String>,
}

/// [`VehicleArgs`] and the optimised curves to apply, when given (`inspect`, `run`, `check`).
#[derive(Debug, Clone, clap::Args)]
pub struct DesignArgs {
    #[command(flatten)]
    vehicle: VehicleArgs,
    /// Optimised curves to apply (`optimised.toml`).
    #[arg(long)]
    curves: Option<PathBuf>,
}

/// `--esc on|off`: the vehicle's ESC switched on or off, overriding its file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum EscSwitch {
    /// ESC on (the vehicle file must have a `[full_vehicle.esc]` table).
    On,
    /// ESC off.
    Off,
}

impl EscSwitch {
    /// `Some(true)` for on, `Some(false)` for off, `None` without the flag.
    pub fn on(switch: Option<EscSwitch>) -> Option<bool> {
        switch.map(|s| s == EscSwitch::On)
    }
}

/// Prints `value` as pretty JSON on stdout.
pub fn print_json(value: &serde_json::Value) {
    println!("{}", serde_json::to_string_pretty(value).expect("JSON values always serialise"));
}

/// Prints `lines` on stdout, one a line.
pub fn print_lines(lines: &[String]) {
    for line in lines {
        println!("{line}");
    }
}
