//! `ridelab tyre`: the tyre test rig on a `.tir` file.

use ridelab::Result;
use ridelab::foundation::error::InFile;
use ridelab::verification::tyre::read_tir;
use ridelab::verification::tyre::rig::{RigSettings, sweep};
use std::path::PathBuf;

/// Arguments of `ridelab tyre`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Tyre property file (ADAMS PAC2002 `.tir`, e.g. `vehicles/tyres/van-pacejka2006.tir`).
    tir: PathBuf,
    /// Wheel loads F_z (N), comma-separated, 1 to 6, each at most 4 x FNOMIN
    /// [default: 0.5, 1 and 1.5 x the file's FNOMIN].
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true, value_name = "N,N,...")]
    fz: Option<Vec<f64>>,
    /// Camber (deg, ISO 8855: positive with the wheel top leaning to the right).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    camber_deg: f64,
    /// Output directory [default: tyre-rig/<file stem>].
    #[arg(long)]
    out: Option<PathBuf>,
    /// Print summary.json on stdout instead of the table.
    #[arg(long)]
    json: bool,
}

pub fn run(a: Args) -> Result<()> {
    let tyre = read_tir(&a.tir)?;
    let mut settings = RigSettings::defaults(&tyre);
    if let Some(fz) = a.fz {
        settings.loads_n = fz;
    }
    settings.camber_rad = a.camber_deg.to_radians();
    let sweeps = sweep(&tyre, &settings).on_command_line()?;
    let out = a.out.unwrap_or_else(|| {
        let stem = a.tir.file_stem().map_or_else(|| "tyre".into(), |s| s.to_string_lossy().to_string());
        PathBuf::from("tyre-rig").join(stem)
    });
    ridelab::report::tyre::write(&out, &a.tir, &tyre, &sweeps)?;
    if a.json {
        super::print_json(&ridelab::report::tyre::summary_json(&a.tir, &tyre, &sweeps));
    } else {
        super::print_lines(&ridelab::report::tyre::terminal_lines(&a.tir, &tyre, &sweeps, &out));
    }
    Ok(())
}
