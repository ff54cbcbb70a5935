//! `ridelab check`: the manoeuvre files' pass criteria for a vehicle, for users and CI.

use ridelab::Result;
use ridelab::curves::CurvesFile;
use ridelab::error::Error;
use ridelab::manoeuvre::ManoeuvreSpec;
use ridelab::metrics::{SeriesResult, SeriesRun, SpeedRun, SpeedSearchResult, Verdict};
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

/// What one manoeuvre file gave: the verdicts of its run, the result of its amplitude series, or
/// the result of its entry-speed search.
enum Outcome {
    Single(Vec<Verdict>),
    Series(SeriesResult),
    Search(SpeedSearchResult),
}

/// A row of the table: a verdict, and whether it counts towards the file's verdict. A search's
/// per-speed rows do not (its failing speed is what the search looks for); its result row does.
struct Row {
    verdict: Verdict,
    counts: bool,
}

impl Outcome {
    /// Every row; a series' prefixed with their amplitude, a search's with their speed.
    fn rows(&self) -> Vec<Row> {
        let counted = |v: Vec<Verdict>| v.into_iter().map(|verdict| Row { verdict, counts: true }).collect();
        match self {
            Outcome::Single(v) => counted(v.clone()),
            Outcome::Series(s) => counted(s.verdicts()),
            Outcome::Search(s) => {
                let mut rows: Vec<Row> =
                    s.speed_verdicts().into_iter().map(|verdict| Row { verdict, counts: false }).collect();
                rows.push(Row { verdict: s.verdict.clone(), counts: true });
                rows
            }
        }
    }
}

/// A JUnit testcase: its name, the failure or skip message, and what to show as its output.
struct TestCase {
    name: String,
    failure: Option<String>,
    skipped: Option<String>,
    out: Option<String>,
}

/// How one speed of a search went, in a line: pass, or the criteria that failed and the cones hit.
fn speed_report(r: &SpeedRun, message: impl Fn(&Verdict) -> String) -> String {
    if r.pass {
        return format!("{}: every criterion passed", r.speed.label());
    }
    let failed: Vec<String> = r.verdicts.iter().filter(|v| !v.pass).map(message).collect();
    let cones: Vec<String> = r.cone_hits.iter().map(|h| h.cone.label()).collect();
    let cones = if cones.is_empty() { String::new() } else { format!("; cones hit: {}", cones.join(", ")) };
    format!("{}: failed {}{cones}", r.speed.label(), failed.join("; "))
}

/// The testcase of one criterion, failing with `message` when it failed.
fn criterion_case(v: &Verdict, message: String) -> TestCase {
    TestCase { name: v.criterion.clone(), failure: (!v.pass).then_some(message), skipped: None, out: None }
}

/// The JUnit testcases of a file: one per criterion of a single run; one per amplitude and
/// direction of a series (failing with the criteria that failed there), and a skipped one per
/// amplitude a rollover kept from being run; one per speed of a search (never failing: what
/// failed at a speed is in its `system-out`), a skipped one per speed not run after the first
/// failure, and one for the result, failing when it falls short of the required speed.
fn test_cases(outcome: &Outcome) -> Vec<TestCase> {
    let message = |v: &Verdict| format!("{} = {} (limit {})", v.criterion, v.value, v.limit);
    match outcome {
        Outcome::Single(verdicts) => verdicts.iter().map(|v| criterion_case(v, message(v))).collect(),
        Outcome::Search(s) => {
            let mut cases: Vec<TestCase> = s
                .runs
                .iter()
                .map(|r| TestCase {
                    name: format!("entry {}", r.speed.label()),
                    failure: None,
                    skipped: None,
                    out: Some(speed_report(r, message)),
                })
                .collect();
            let at = s.first_failure_kmh.map_or_else(String::new, |v| format!(" ({v:.1} km/h)"));
            for speed in &s.planned[s.runs.len()..] {
                let why = format!("not run: the search stopped at its first failure{at}");
                cases.push(TestCase {
                    name: format!("entry {}", speed.label()),
                    failure: None,
                    skipped: Some(why),
                    out: None,
                });
            }
            cases.push(criterion_case(&s.verdict, message(&s.verdict)));
            cases
        }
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
                        out: None,
                    }
                })
                .collect();
            for a in s.not_run() {
                let rolled = s.runs.iter().find(|r| r.rollover && r.amplitude.direction == a.direction);
                let why = match rolled {
                    Some(r) => format!("not run: the series stopped at the rollover at {}", r.amplitude.label()),
                    None => "not run: the series stopped early".to_string(),
                };
                cases.push(TestCase {
                    name: format!("amplitude {}", a.label()),
                    failure: None,
                    skipped: Some(why),
                    out: None,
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
        let outcome = if spec.speed.search.is_some() {
            let mut runs = Vec::new();
            let search = ridelab::manoeuvre::run_speed_search(&spec, file, &vehicle, |speed, course, telemetry| {
                let metrics = ridelab::metrics::compute(&vehicle, &course, &telemetry);
                let run = SpeedRun::new(speed, &metrics, ridelab::metrics::verdicts(&spec.criteria, &metrics));
                let pass = run.pass;
                runs.push(run);
                Ok(pass)
            })?;
            Outcome::Search(SpeedSearchResult::new(&search, runs, spec.criteria.min_passing_entry_kmh))
        } else if spec.series().is_some() {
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
    let rows: Vec<Vec<Row>> = results.iter().map(|(_, o, _)| o.rows()).collect();
    let width = rows.iter().flatten().map(|r| r.verdict.criterion.len()).max().unwrap_or(0).max(28);
    println!("{:<34} {:<width$} {:>12} {:>12}  result", "manoeuvre", "criterion", "value", "limit");
    let mut failures = 0;
    let mut total = 0;
    for ((file, outcome, _), file_rows) in results.iter().zip(rows) {
        for Row { verdict: v, counts } in file_rows {
            if counts {
                total += 1;
                failures += usize::from(!v.pass);
            }
            // A search's per-speed rows say how each speed went in lower case: they do not count.
            let result = match (v.pass, counts) {
                (true, _) => "pass",
                (false, true) => "FAIL",
                (false, false) => "fail",
            };
            println!("{file:<34} {:<width$} {:>12.4} {:>12.4}  {result}", v.criterion, v.value, v.limit);
        }
        match outcome {
            Outcome::Series(s) => {
                if let Some(why) = &s.stopped_early {
                    println!("{file:<34} series stopped early: {why}");
                }
            }
            Outcome::Search(s) => {
                let result = s.max_passing_entry_kmh.map_or_else(|| "none".to_string(), |v| format!("{v:.1} km/h"));
                let failure = s.first_failure_kmh.map_or_else(
                    || "every speed passed".to_string(),
                    |v| format!("first failure {v:.1} km/h (per-speed rows do not count)"),
                );
                println!("{file:<34} speed search: max passing entry speed {result}; {failure}");
            }
            Outcome::Single(_) => {}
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
                if let Some(m) = &c.out {
                    x += &format!("<system-out>{}</system-out>", xml_escape(m));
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
