//! `ridelab check`: the manoeuvre files' pass criteria for a vehicle, for users and CI.

use ridelab::Result;
use ridelab::curves::CurvesFile;
use ridelab::error::Error;
use ridelab::manoeuvre::ManoeuvreSpec;
use ridelab::metrics::{SeriesResult, SeriesRun, Verdict};
use ridelab::vehicle::Vehicle;
use std::path::PathBuf;

/// Arguments of `ridelab check`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Manoeuvre files.
    #[arg(required = true)]
    manoeuvres: Vec<PathBuf>,
    /// Vehicle file.
    #[arg(long, default_value = "vehicles/van.toml")]
    vehicle: PathBuf,
    /// Optimised curves to apply.
    #[arg(long)]
    curves: Option<PathBuf>,
    /// Write a JUnit XML report here.
    #[arg(long)]
    junit: Option<PathBuf>,
}

/// What one manoeuvre file gave: the verdicts of its run, or the result of its amplitude series.
enum Outcome {
    Single(Vec<Verdict>),
    Series(SeriesResult),
}

impl Outcome {
    /// Every verdict; a series' prefixed with their amplitude.
    fn verdicts(&self) -> Vec<Verdict> {
        match self {
            Outcome::Single(v) => v.clone(),
            Outcome::Series(s) => s.verdicts(),
        }
    }
}

/// A JUnit testcase: its name, and the failure or skip message.
struct TestCase {
    name: String,
    failure: Option<String>,
    skipped: Option<String>,
}

/// The JUnit testcases of a file: one per criterion of a single run; one per amplitude of a
/// series (failing with the criteria that failed there), and a skipped one per amplitude a
/// rollover kept from being run.
fn test_cases(outcome: &Outcome) -> Vec<TestCase> {
    let message = |v: &Verdict| format!("{} = {} (limit {})", v.criterion, v.value, v.limit);
    match outcome {
        Outcome::Single(verdicts) => verdicts
            .iter()
            .map(|v| TestCase { name: v.criterion.clone(), failure: (!v.pass).then(|| message(v)), skipped: None })
            .collect(),
        Outcome::Series(s) => {
            let mut cases: Vec<TestCase> = s
                .runs
                .iter()
                .map(|r| {
                    let failed: Vec<String> = r.verdicts.iter().filter(|v| !v.pass).map(message).collect();
                    TestCase {
                        name: format!("amplitude {}", r.amplitude.label()),
                        failure: (!failed.is_empty()).then(|| failed.join("; ")),
                        skipped: None,
                    }
                })
                .collect();
            let why = match s.runs.last() {
                Some(r) if r.rollover => {
                    format!("not run: the series stopped at the rollover at {}", r.amplitude.label())
                }
                _ => "not run: the series stopped early".to_string(),
            };
            for a in &s.planned[s.runs.len()..] {
                cases.push(TestCase {
                    name: format!("amplitude {}", a.label()),
                    failure: None,
                    skipped: Some(why.clone()),
                });
            }
            cases
        }
    }
}

fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

pub fn run(a: Args) -> Result<()> {
    let mut vehicle = Vehicle::load(&a.vehicle)?;
    if let Some(c) = &a.curves {
        vehicle = CurvesFile::load(c)?.apply(&vehicle);
    }
    let mut results: Vec<(String, Outcome, f64)> = Vec::new();
    for file in &a.manoeuvres {
        let started = std::time::Instant::now();
        let spec = ManoeuvreSpec::load(file)?;
        let outcome = if spec.series().is_some() {
            let mut runs = Vec::new();
            let series = ridelab::manoeuvre::run_series(&spec, file, &vehicle, |amp, course, telemetry| {
                let metrics = ridelab::metrics::compute(&vehicle, &course, &telemetry);
                let verdicts = ridelab::metrics::verdicts(&spec.criteria, &metrics);
                runs.push(SeriesRun::new(amp, &metrics, verdicts));
                Ok(())
            })?;
            Outcome::Series(SeriesResult::new(&series, runs))
        } else {
            let (course, telemetry) = ridelab::manoeuvre::run(&spec, file, &vehicle)?;
            let metrics = ridelab::metrics::compute(&vehicle, &course, &telemetry);
            Outcome::Single(ridelab::metrics::verdicts(&spec.criteria, &metrics))
        };
        results.push((file.display().to_string(), outcome, started.elapsed().as_secs_f64()));
    }
    let width = results.iter().flat_map(|(_, o, _)| o.verdicts()).map(|v| v.criterion.len()).max().unwrap_or(0).max(28);
    println!("{:<34} {:<width$} {:>12} {:>12}  result", "manoeuvre", "criterion", "value", "limit");
    let mut failures = 0;
    let mut total = 0;
    for (file, outcome, _) in &results {
        for v in outcome.verdicts() {
            total += 1;
            failures += usize::from(!v.pass);
            println!(
                "{file:<34} {:<width$} {:>12.4} {:>12.4}  {}",
                v.criterion,
                v.value,
                v.limit,
                if v.pass { "pass" } else { "FAIL" }
            );
        }
        if let Outcome::Series(s) = outcome
            && let Some(why) = &s.stopped_early
        {
            println!("{file:<34} series stopped early: {why}");
        }
    }
    if let Some(path) = &a.junit {
        let suites: Vec<(&str, Vec<TestCase>, f64)> =
            results.iter().map(|(file, outcome, wall)| (file.as_str(), test_cases(outcome), *wall)).collect();
        let count = |f: fn(&TestCase) -> bool| suites.iter().flat_map(|(_, c, _)| c).filter(|c| f(c)).count();
        let mut x = format!(
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites tests=\"{}\" failures=\"{}\" skipped=\"{}\">\n",
            count(|_| true),
            count(|c| c.failure.is_some()),
            count(|c| c.skipped.is_some())
        );
        for (file, cases, wall) in &suites {
            let f = cases.iter().filter(|c| c.failure.is_some()).count();
            let s = cases.iter().filter(|c| c.skipped.is_some()).count();
            x += &format!(
                "  <testsuite name=\"{}\" tests=\"{}\" failures=\"{f}\" skipped=\"{s}\" time=\"{wall:.3}\">\n",
                xml_escape(file),
                cases.len()
            );
            for c in cases {
                x += &format!("    <testcase classname=\"{}\" name=\"{}\">", xml_escape(file), xml_escape(&c.name));
                if let Some(m) = &c.failure {
                    x += &format!("<failure message=\"{}\"/>", xml_escape(m));
                }
                if let Some(m) = &c.skipped {
                    x += &format!("<skipped message=\"{}\"/>", xml_escape(m));
                }
                x += "</testcase>\n";
            }
            x += "  </testsuite>\n";
        }
        x += "</testsuites>\n";
        ridelab::io::write_text(path, &x)?;
    }
    if failures > 0 {
        return Err(Error::numerical("check", format!("{failures} of {total} criteria failed")));
    }
    println!("all {total} criteria pass");
    Ok(())
}
