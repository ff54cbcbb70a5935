//! `ridelab verify` in load cases with paired statistics (issue 17 items 4 and 5): the paired
//! change's Student-t interval against a hand computation, the verdict words at their
//! boundaries, a report section per load case, the rollover headline, and bad `--load-case`s.

use crate::common;
use ridelab::foundation::characteristic::Scales;
use ridelab::foundation::curves::{AxleCurves, CurvesFile};
use ridelab::foundation::statistics::{ChangeVerdict, MeanInterval, paired_difference, t_975};
use ridelab::foundation::vehicle::Vehicle;
use ridelab::verification::procedure::compare::default_load_cases;
use std::path::{Path, PathBuf};

/// The figure directory of a load case's ESC-off runs.
fn slug_off(slug: &str) -> String {
    format!("{slug}/esc-off")
}

/// Softer front and rear curves (near the study's optimum) saved as `dir/optimised.toml`.
fn softer_curves(dir: &Path) -> PathBuf {
    let v = Vehicle::load(Path::new("vehicles/van.toml")).unwrap();
    let mut curves = CurvesFile { vehicle: "vehicles/van.toml".into(), ..Default::default() };
    curves.front = Some(AxleCurves::new("quarter", &v.spec.front, Scales { spring: 0.83, damper: 0.6 }, 2.0, 1.84));
    curves.rear = Some(AxleCurves::new("half", &v.spec.rear, Scales { spring: 0.64, damper: 0.67 }, 3.0, 2.89));
    let path = dir.join("optimised.toml");
    curves.save(&path).unwrap();
    path
}

#[test]
fn the_paired_change_of_five_realisations_has_a_student_t_interval_on_four_degrees_of_freedom() {
    // Optimised minus default on five roads: d = 0.1, 0.2, 0.0, 0.3, 0.1 (the default values
    // differ road to road by far more than d, which the pairing cancels).
    let default = [1.0, 1.5, 0.7, 1.2, 2.0];
    let optimised = [1.1, 1.7, 0.7, 1.5, 2.1];
    let d = paired_difference(&optimised, &default);
    // By hand: mean 0.7 / 5 = 0.14; squared deviations 0.0016 + 0.0036 + 0.0196 + 0.0256 +
    // 0.0016 = 0.052, s^2 = 0.052 / 4 = 0.013, s = 0.114018; t_{0.975, 4} = 2.776 (any table);
    // half-width 2.776 x 0.114018 / sqrt(5) = 0.141548.
    assert_eq!(t_975(4), 2.776);
    assert_eq!(d.n, 5);
    assert!((d.mean - 0.14).abs() < 1e-12, "{d:?}");
    assert!((d.std_dev - 0.114_017_5).abs() < 1e-6, "{d:?}");
    assert!((d.half_width - 0.141_548).abs() < 1e-6, "{d:?}");
    // The interval [-0.0015, 0.2815] holds zero: not significant at 5 %, and beyond a 0.1
    // threshold, so not negligible either.
    assert_eq!(ChangeVerdict::of(&d, 0.1), Some(ChangeVerdict::NotSignificant));
    assert_eq!(ChangeVerdict::of(&d, 0.3), Some(ChangeVerdict::Negligible));
    // One realisation: no interval, no verdict.
    assert_eq!(ChangeVerdict::of(&paired_difference(&[1.0], &[2.0]), 0.1), None);
}

#[test]
fn the_verdict_words_hold_at_their_boundaries() {
    let at = |mean: f64, half_width: f64| MeanInterval { mean, half_width, std_dev: f64::NAN, n: 5 };
    let word = |d: MeanInterval, h: f64| ChangeVerdict::of(&d, h).map(ChangeVerdict::word);
    // The whole interval within the threshold, its ends on it: negligible (also when it excludes
    // zero, a real but immaterial change).
    assert_eq!(word(at(0.25, 0.25), 0.5), Some("negligible"));
    assert_eq!(word(at(-0.25, 0.25), 0.5), Some("negligible"));
    assert_eq!(word(at(0.3, 0.1), 0.5), Some("negligible"));
    // One end past the threshold: the zero test decides. Low end on zero: not significant.
    assert_eq!(word(at(0.25, 0.25), 0.4999), Some("not significant"));
    assert_eq!(word(at(0.3, 0.29), 0.5), Some("significant"));
    assert_eq!(word(at(-0.3, 0.29), 0.5), Some("significant"));
    assert_eq!(word(at(0.0, 1.0), 0.5), Some("not significant"));
    // All realisations change by the same amount: a zero-width interval, significant beyond
    // the threshold and negligible within it; no change at all is negligible even at a zero
    // threshold (the cone hits).
    assert_eq!(word(at(0.6, 0.0), 0.5), Some("significant"));
    assert_eq!(word(at(0.0, 0.0), 0.0), Some("negligible"));
    assert_eq!(word(at(1.0, 0.0), 0.0), Some("significant"));
    assert_eq!(word(at(1.0, f64::NAN), 0.5), None);
}

#[test]
fn verify_runs_by_default_in_the_lightest_and_heaviest_load_cases_and_the_study_in_its_own() {
    let mut v = Vehicle::load(Path::new("vehicles/van.toml")).unwrap();
    assert_eq!(default_load_cases(&v), ["kerb + driver", "full payload"]);
    v.spec.load_case.clear();
    assert!(default_load_cases(&v).is_empty(), "no load cases: the vehicle as built");
    let study = ridelab::seed::study_file::Study::load(Path::new("studies/van.toml"), None).unwrap();
    assert_eq!(study.load_cases(), ["kerb + driver", "half payload", "full payload"]);
    let seed = ridelab::seed::study_file::Study::load(Path::new("studies/seed-2013.toml"), None).unwrap();
    assert!(seed.load_cases().is_empty());
}

#[test]
fn verify_writes_a_section_per_load_case_with_paired_verdicts_and_heads_with_the_rollover_case() {
    let dir = common::scratch("verify", "load-cases");
    let curves = softer_curves(&dir);
    let out = dir.join("out");
    let o = common::ridelab_ok(&[
        "verify",
        "--curves",
        curves.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--manoeuvres",
        "manoeuvres/iso3888-1.toml",
        "manoeuvres/fishhook.toml",
        "--load-case",
        "kerb + driver",
        "--load-case",
        "full payload",
    ]);
    let stdout = String::from_utf8_lossy(&o.stdout);
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    let json = std::fs::read_to_string(out.join("summary.json")).unwrap();
    // The headline, first on the terminal and at the top of the report: the fishhook at full
    // payload, the heavier case.
    let first = stdout.lines().next().unwrap();
    assert!(first.starts_with("Rollover, NHTSA fishhook at full payload (2365 kg, ESC on): default "), "{first}");
    assert!(md.lines().take(6).any(|l| l.starts_with("**Rollover, NHTSA fishhook at full payload")), "{md}");
    // One section per load case, each with both manoeuvres, the figures apart.
    for (case, slug) in [("kerb + driver", "kerb-driver"), ("full payload", "full-payload")] {
        assert_eq!(md.matches(&format!("\n## Load case: {case} (")).count(), 1, "{case}");
        assert!(out.join(slug).join("iso3888-1_roll.svg").exists(), "{slug}");
        assert!(out.join(slug).join("fishhook_yaw_rate.svg").exists(), "{slug}");
    }
    assert_eq!(md.matches("\n### ISO 3888-1").count(), 2);
    // The fishhook with ESC on (as the van has it) and again with ESC off, in each load case.
    assert_eq!(md.matches("\n### NHTSA fishhook, tip-up speed series 35 to 50 mph, ESC on (").count(), 2);
    assert_eq!(md.matches("\n### NHTSA fishhook, tip-up speed series 35 to 50 mph, ESC off (").count(), 2);
    assert!(out.join(slug_off("full-payload")).join("fishhook_yaw_rate.svg").exists());
    // No range rule left anywhere.
    for (what, text) in [("report.md", &md), ("summary.json", &json), ("stdout", &stdout.to_string())] {
        assert!(!text.to_lowercase().contains("scatter"), "{what} mentions scatter");
    }
    // summary.json: per load case, every metric's paired change with its interval and word,
    // computed here by hand from the per-realisation values (5 roads: t = 2.776).
    let s: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(s["rollover"]["load_case"], "full payload");
    let cases = s["load_cases"].as_array().unwrap();
    assert_eq!(cases.len(), 2);
    assert_eq!(cases[0]["load_case"], "kerb + driver");
    assert_eq!(cases[1]["load_case"], "full payload");
    for case in cases {
        let iso = &case["manoeuvres"]["manoeuvres/iso3888-1.toml"];
        assert_eq!(iso["seeds"].as_array().unwrap().len(), 5);
        for row in iso["changes"].as_array().unwrap() {
            let vals =
                |k: &str| -> Vec<f64> { row[k].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect() };
            let d: Vec<f64> = vals("optimised_values").iter().zip(vals("default_values")).map(|(o, d)| o - d).collect();
            let mean = d.iter().sum::<f64>() / 5.0;
            let s = (d.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / 4.0).sqrt();
            let hw = 2.776 * s / 5f64.sqrt();
            let got = (row["change"]["mean"].as_f64().unwrap(), row["change"]["half_width"].as_f64().unwrap());
            assert!((got.0 - mean).abs() <= 1e-9 * (1.0 + mean.abs()), "{}: {got:?}", row["label"]);
            assert!((got.1 - hw).abs() <= 1e-9 * (1.0 + hw), "{}: {got:?} vs {hw}", row["label"]);
            let h = row["threshold"].as_f64().unwrap();
            let word = if mean - hw >= -h && mean + hw <= h {
                "negligible"
            } else if mean - hw > 0.0 || mean + hw < 0.0 {
                "significant"
            } else {
                "not significant"
            };
            assert_eq!(row["verdict"].as_str().unwrap().replace('_', " "), word, "{}", row["label"]);
        }
        // The fishhook, a speed search: no realisations, no verdict, said in its rows.
        let fish = &case["manoeuvres"]["manoeuvres/fishhook.toml"];
        for row in fish["changes"].as_array().unwrap() {
            assert!(row["verdict"].is_null());
            assert!(row["verdict_text"].as_str().unwrap().starts_with("speed search, one run at "), "{row}");
        }
    }
    // The rollover headline ranks only the speeds both designs ran and neither spun out: recomputed
    // here from the per-speed rows of summary.json (sideslip against the 20 deg bound).
    let fish = &cases[1]["manoeuvres"]["manoeuvres/fishhook.toml"]["speed_search"]["speeds"];
    let clean: Vec<String> = fish
        .as_array()
        .unwrap()
        .iter()
        .filter(|r| {
            ["default", "optimised"]
                .iter()
                .all(|d| r[d].is_object() && r[d]["max_abs_sideslip_deg"].as_f64().unwrap() <= 20.0)
        })
        .map(|r| r["speed"].as_str().unwrap().to_string())
        .collect();
    let ranked: Vec<String> = s["rollover"]["ranked"]["speeds"]
        .as_array()
        .map(|a| a.iter().map(|x| x.as_str().unwrap().to_string()).collect())
        .unwrap_or_default();
    assert_eq!(ranked, clean);
    let spun =
        fish.as_array().unwrap().iter().any(|r| ["default", "optimised"].iter().any(|d| r[d]["spun_out"] == true));
    assert_eq!(first.contains("SPINS OUT"), spun, "{first}");
    // The ride section's DLC rows, beside the tyre-load range.
    assert!(md.contains("| dynamic load coefficient FL |") && md.contains("| tyre-load range FL (N) |"));
}

#[test]
fn a_load_case_the_vehicle_lacks_fails_on_one_line_and_writes_nothing() {
    let dir = common::scratch("verify", "bad-load-case");
    let curves = softer_curves(&dir);
    let out = dir.join("out");
    let o = common::ridelab(&[
        "verify",
        "--curves",
        curves.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--load-case",
        "kerb + driver",
        "--load-case",
        "roof rack",
    ]);
    assert_eq!(o.status.code(), Some(1));
    common::fails_with(
        &o,
        &[
            "vehicles/van.toml: load_case: ",
            "no load case \"roof rack\"; the file has \"kerb + driver\", \"half payload\", \"full payload\"",
        ],
    );
    assert!(!out.exists(), "nothing written");
    assert!(String::from_utf8_lossy(&o.stdout).is_empty());
    // The same case twice would run it twice into one figure directory: refused.
    let o = common::ridelab(&[
        "verify",
        "--curves",
        curves.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--load-case",
        "full payload",
        "--load-case",
        "full payload",
    ]);
    assert_eq!(o.status.code(), Some(1));
    common::fails_with(&o, &["--load-case: load_case[1]: ", "\"full payload\" is given twice"]);
    assert!(!out.exists(), "nothing written");
}

#[test]
fn verify_runs_fmvss_126_with_esc_on_and_again_with_esc_off_and_names_where_each_design_fails() {
    let dir = common::scratch("verify", "fmvss126");
    let curves = softer_curves(&dir);
    let out = dir.join("out");
    let o = common::ridelab_ok(&[
        "verify",
        "--curves",
        curves.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--manoeuvres",
        "manoeuvres/sine-with-dwell.toml",
        "--load-case",
        "kerb + driver",
    ]);
    let stdout = String::from_utf8_lossy(&o.stdout);
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let case = &s["load_cases"][0];
    assert_eq!(case["esc_on"], true);
    let on = &case["manoeuvres"]["manoeuvres/sine-with-dwell.toml"]["amplitude_series"];
    let off = &case["esc_off"]["manoeuvres/sine-with-dwell.toml"]["amplitude_series"];
    // The verdict words against the per-amplitude rows: `pass`, or the first failed multiple of
    // each direction (FMVSS 126 S5.2: every run of the series must pass).
    for (what, series) in [("ESC on", on), ("ESC off", off)] {
        for design in ["default", "optimised"] {
            let mut first: Vec<String> = Vec::new();
            for row in series["amplitudes"].as_array().unwrap() {
                let r = &row[design];
                if r.is_object() && r["pass"] == false {
                    let direction = row["amplitude"].as_str().unwrap().split(' ').next().unwrap().to_string();
                    if !first.iter().any(|f| f.starts_with(&direction)) {
                        let rolled = if r["rollover"] == true { " (rollover)" } else { "" };
                        first.push(format!("{}{rolled}", row["amplitude"].as_str().unwrap()));
                    }
                }
            }
            let word = if first.is_empty() { "pass".to_string() } else { format!("FAIL from {}", first.join(", ")) };
            assert_eq!(series[design].as_str().unwrap(), word, "{what} {design}");
        }
    }
    // With ESC on the van (kerb + driver) passes with both designs; with it off it fails.
    assert_eq!((on["default"].as_str().unwrap(), on["optimised"].as_str().unwrap()), ("pass", "pass"));
    assert!(off["default"].as_str().unwrap().starts_with("FAIL from "), "{off}");
    // Every ESC-on run reports the ESC's intervention; no ESC-off run does.
    let esc_of = |series: &serde_json::Value| -> Vec<bool> {
        series["amplitudes"].as_array().unwrap().iter().map(|r| r["default"]["esc"].is_object()).collect()
    };
    assert!(esc_of(on).iter().all(|&e| e) && esc_of(off).iter().all(|&e| !e));
    // The terminal's second line says both, as the report's list does.
    let line = stdout.lines().nth(1).unwrap();
    assert!(
        line.starts_with("FMVSS 126 at kerb + driver: ESC on default pass, optimised pass; ESC off default FAIL"),
        "{line}"
    );
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(md.contains(&format!("- {line}")), "report.md lists it");
    assert_eq!(md.matches("\n### FMVSS 126 sine with dwell at 80 km/h, ESC on (").count(), 1);
    assert_eq!(md.matches("\n### FMVSS 126 sine with dwell at 80 km/h, ESC off (").count(), 1);
}
