//! `ridelab road`: synthesise a road profile.

use ridelab::Result;
use ridelab::foundation::error::{Error, InFile};
use ridelab::foundation::road::{Profile, RoadClass, RoadSpec, Spectrum, Track};
use std::path::PathBuf;

/// Arguments of `ridelab road`.
#[derive(Debug, clap::Args)]
#[command(group(clap::ArgGroup::new("spectrum").required(true).args(["class", "robson_c"])))]
pub struct Args {
    /// ISO 8608 class A-H (w = 2).
    #[arg(long)]
    class: Option<String>,
    /// Robson coefficient C (m^0.5 cycle^1.5), e.g. 250e-8.
    #[arg(long)]
    robson_c: Option<f64>,
    /// Robson waviness w.
    #[arg(long, default_value_t = 2.5, requires = "robson_c")]
    waviness: f64,
    /// Profile length (m; at most 2e7 samples of --dx).
    #[arg(long, default_value_t = 2000.0)]
    length: f64,
    /// Sample spacing (m).
    #[arg(long, default_value_t = 0.05)]
    dx: f64,
    /// Random seed (same seed, same profile bit for bit).
    #[arg(long, default_value_t = 7)]
    seed: u64,
    /// Lowest spatial frequency generated (cycle/m).
    #[arg(long, default_value_t = 0.01)]
    n_min: f64,
    /// Highest spatial frequency generated (cycle/m), clipped to Nyquist.
    #[arg(long, default_value_t = 10.0)]
    n_max: f64,
    /// Output CSV (`x_m,z_left_m,z_right_m`).
    #[arg(long)]
    out: PathBuf,
    /// Print the summary as JSON.
    #[arg(long)]
    json: bool,
}

pub fn run(a: Args) -> Result<()> {
    let spectrum = match (&a.class, a.robson_c) {
        (Some(c), None) => {
            Spectrum::Iso8608 { class: c.parse::<RoadClass>().map_err(|e| Error::input("--class", "class", e))? }
        }
        (None, Some(c)) => Spectrum::Robson { c, waviness: a.waviness },
        _ => unreachable!("clap enforces exactly one spectrum"),
    };
    let spec = RoadSpec {
        spectrum,
        length_m: a.length,
        dx_m: a.dx,
        seed: a.seed,
        n_min_cycle_per_m: a.n_min,
        n_max_cycle_per_m: a.n_max,
        disturbances: Vec::new(),
    };
    let samples = (a.length / a.dx).floor() + 1.0;
    if a.length.is_finite() && a.dx > 0.0 && samples > ridelab::foundation::road::MAX_SAMPLES {
        return Err(Error::input(
            "--length",
            "length",
            format!(
                "{} m at --dx {} m is {samples:.0} samples, above the limit of {:.0}",
                a.length,
                a.dx,
                ridelab::foundation::road::MAX_SAMPLES
            ),
        ));
    }
    spec.validate("road").on_command_line()?;
    let profile = Profile::synthesize(&spec);
    ridelab::foundation::io::write_text(&a.out, &profile.to_csv())?;
    let gd = profile.estimate_gd_n0_m3();
    let class = profile.classify();
    let (rl, rr) = (profile.rms_m(Track::Left), profile.rms_m(Track::Right));
    if a.json {
        super::print_json(&serde_json::json!({
            "out": a.out, "samples": profile.len(), "length_m": profile.length_m(),
            "rms_left_m": rl, "rms_right_m": rr, "gd_n0_m3": gd, "iso_class": class.to_string(),
        }));
    } else {
        println!("wrote {} ({} samples, {:.1} m)", a.out.display(), profile.len(), profile.length_m());
        println!("RMS left {:.2} mm, right {:.2} mm", rl * 1e3, rr * 1e3);
        println!("G_d(n0 = 0.1 cycle/m) = {:.1}e-6 m^3: ISO 8608 class {class}", gd * 1e6);
    }
    Ok(())
}
