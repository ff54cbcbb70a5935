//! `ridelab verify`: default against optimised curves through the verification manoeuvres.

use ridelab::Result;
use ridelab::curves::CurvesFile;
use ridelab::vehicle::Vehicle;
use std::path::PathBuf;

/// Arguments of `ridelab verify`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Vehicle file.
    #[arg(long, default_value = "vehicles/van.toml")]
    vehicle: PathBuf,
    /// Optimised curves (`optimised.toml`).
    #[arg(long)]
    curves: PathBuf,
    /// Output directory.
    #[arg(long, default_value = "verify")]
    out: PathBuf,
    /// Manoeuvres to run [default: the ride test, the ISO 3888-1 lane change and the fishhook].
    #[arg(long, num_args = 1..)]
    manoeuvres: Vec<PathBuf>,
}

/// The verification manoeuvres of the seed paper shipped with ridelab.
pub fn default_manoeuvres() -> Vec<PathBuf> {
    vec![
        PathBuf::from("manoeuvres/ride.toml"),
        PathBuf::from("manoeuvres/iso3888-1.toml"),
        PathBuf::from("manoeuvres/fishhook.toml"),
    ]
}

pub fn run(a: Args) -> Result<()> {
    let vehicle = Vehicle::load(&a.vehicle)?;
    let curves = CurvesFile::load(&a.curves)?;
    let manoeuvres = if a.manoeuvres.is_empty() { default_manoeuvres() } else { a.manoeuvres.clone() };
    let comparisons = compare_and_write(&a.out, (&a.vehicle, &vehicle), (&a.curves, &curves), &manoeuvres)?;
    print_summary(&comparisons);
    println!("wrote {}", a.out.join("report.md").display());
    Ok(())
}

/// Prints the headline comparison of each manoeuvre.
/// Runs `manoeuvres` with the default and the optimised curves and writes `report.md`, its
/// figures and `recording.rrd` to `out` (`ridelab verify`, and the end of `ridelab study`).
pub fn compare_and_write(
    out: &std::path::Path,
    (vehicle_path, vehicle): (&std::path::Path, &Vehicle),
    (curves_path, curves): (&std::path::Path, &CurvesFile),
    manoeuvres: &[PathBuf],
) -> Result<Vec<ridelab::verify::Comparison>> {
    let comparisons = ridelab::verify::compare(vehicle, curves, manoeuvres)?;
    ridelab::verify::write_report(out, vehicle_path, curves_path, &comparisons)?;
    ridelab::verify::write_recording(out, vehicle, curves, &comparisons)?;
    Ok(comparisons)
}

pub fn print_summary(comparisons: &[ridelab::verify::Comparison]) {
    for c in comparisons {
        let (d, o) = (&c.default.2, &c.optimised.2);
        println!("{}:", c.name);
        println!("  max |roll|        {:8.3} -> {:8.3} deg", d.max_abs_roll_deg, o.max_abs_roll_deg);
        println!("  max |roll rate|   {:8.3} -> {:8.3} deg/s", d.max_abs_roll_rate_deg_s, o.max_abs_roll_rate_deg_s);
        println!("  peak yaw rate     {:8.3} -> {:8.3} deg/s", d.peak_yaw_rate_deg_s, o.peak_yaw_rate_deg_s);
        println!(
            "  seat a_w (Wk)     {:8.3} -> {:8.3} m/s^2",
            d.body_accel_wk_rms_m_s2[4], o.body_accel_wk_rms_m_s2[4]
        );
        println!("  cone hits         {:8} -> {:8}", d.cone_hits.len(), o.cone_hits.len());
    }
}
