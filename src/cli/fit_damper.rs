//! `ridelab fit-damper`: fit seed eq 16 to measured damper data.

use ridelab::Result;
use ridelab::foundation::characteristic::fit_exponential_damper;
use ridelab::foundation::error::InFile;
use ridelab::foundation::io::Table;
use std::path::PathBuf;

/// Arguments of `ridelab fit-damper`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// CSV with columns `v_m_s,f_n` (extension velocity and force positive).
    data: PathBuf,
    /// Output TOML holding a `[damper]` table ready to paste into a vehicle file.
    #[arg(long)]
    out: PathBuf,
    /// Print the fit as JSON.
    #[arg(long)]
    json: bool,
}

#[derive(serde::Serialize)]
struct FitFile<'a> {
    damper: ridelab::foundation::characteristic::DamperSpec,
    fit: &'a ridelab::foundation::characteristic::ExponentialFit,
}

pub fn run(a: Args) -> Result<()> {
    if std::fs::canonicalize(&a.data).ok().is_some_and(|d| std::fs::canonicalize(&a.out).ok() == Some(d)) {
        return Err(ridelab::Error::input(
            &a.out,
            "out",
            "is the input data file: the fit would overwrite its own data",
        ));
    }
    let table = Table::read(&a.data, &["v_m_s", "f_n"])?;
    let fit = fit_exponential_damper(table.column("v_m_s"), table.column("f_n")).in_file(&a.data)?;
    let doc = FitFile { damper: fit.spec(), fit: &fit };
    let body = toml::to_string(&doc).map_err(|e| ridelab::Error::input(&a.out, "document", e))?;
    let text = format!(
        "# Seed eq 16, F(v) = A e^(-k v) + B e^(q v), fitted to {} by Levenberg-Marquardt.\n{body}",
        a.data.display()
    );
    ridelab::foundation::io::write_text(&a.out, &text)?;
    for w in fit.warnings() {
        eprintln!("warning: {}: {w}", a.data.display());
    }
    if a.json {
        super::print_json(&serde_json::to_value(&fit).expect("fit serialises"));
    } else {
        println!("F(v) = A e^(-k v) + B e^(q v)   (seed eq 16)");
        println!(
            "A = {:.6e} N, k = {:.6} s/m, B = {:.6e} N, q = {:.6} s/m",
            fit.a_n, fit.k_s_per_m, fit.b_n, fit.q_s_per_m
        );
        println!(
            "R^2 = {:.5}, max |error| = {:.1} N, RMS error = {:.1} N, conditioning max(|A|, |B|) / max |F| = {:.1}",
            fit.r_squared, fit.max_abs_error_n, fit.rms_error_n, fit.cancellation
        );
        println!("wrote {}", a.out.display());
    }
    Ok(())
}
