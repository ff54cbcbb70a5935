//! `ridelab comfort`: ISO 2631-1 metrics of a measured history.

use ridelab::Result;
use ridelab::foundation::error::Error;
use ridelab::foundation::error::InFile;
use ridelab::foundation::io::Table;
use ridelab::foundation::signal::iso2631::{Weighting, assess};
use std::path::PathBuf;

/// Arguments of `ridelab comfort`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// CSV with columns `t_s,a_m_s2`, uniformly sampled.
    accel: PathBuf,
    /// Frequency weighting: wk (vertical), wd (horizontal), wf (motion sickness).
    #[arg(long, default_value = "wk")]
    weighting: String,
    /// Print the result as JSON.
    #[arg(long)]
    json: bool,
}

pub fn run(a: Args) -> Result<()> {
    let weighting: Weighting = a.weighting.parse().map_err(|e| Error::input("--weighting", "weighting", e))?;
    let table = Table::read(&a.accel, &["t_s", "a_m_s2"])?;
    let dt = table.uniform_step("t_s").in_file(&a.accel)?;
    let accel = table.column("a_m_s2");
    if accel.len() < 16 {
        return Err(Error::input(&a.accel, "rows", format!("{} samples are too few (need 16 or more)", accel.len())));
    }
    let fs = 1.0 / dt;
    let need = weighting.min_sample_rate_hz();
    if fs < need {
        let (lo, hi) = weighting.band_hz();
        return Err(Error::input(
            &a.accel,
            "t_s",
            format!(
                "a step of {dt} s samples at {fs} Hz, below the {need} Hz that {} needs: ISO 2631-1 weights {lo} to {hi} Hz, so sample at twice {hi} Hz or faster",
                weighting.name()
            ),
        ));
    }
    let r = assess(weighting, accel, fs);
    if ![r.a_w, r.a_rms, r.vdv, r.crest_factor].iter().all(|x| x.is_finite()) {
        let peak = accel.iter().fold(0.0_f64, |m, a| m.max(a.abs()));
        return Err(Error::input(
            &a.accel,
            "a_m_s2",
            format!("accelerations up to {peak:e} m/s^2 overflow the weighting (give them in m/s^2)"),
        ));
    }
    if a.json {
        super::print_json(&serde_json::to_value(&r).expect("report serialises"));
    } else {
        println!(
            "{}: {} samples at {:.1} Hz, weighting {}",
            a.accel.display(),
            accel.len(),
            1.0 / dt,
            weighting.name()
        );
        println!("weighted RMS a_w   {:.4} m/s^2", r.a_w);
        println!("unweighted RMS     {:.4} m/s^2", r.a_rms);
        println!("VDV                {:.4} m/s^1.75", r.vdv);
        println!("crest factor       {:.2}", r.crest_factor);
        println!("comfort (Annex C)  {}", r.band);
    }
    Ok(())
}
