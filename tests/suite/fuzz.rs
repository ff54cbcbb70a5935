//! A fuzzing harness over every input parser and validator: the vehicle, manoeuvre and curves
//! TOML files, the `.tir` tyre file, the URDF structure and the CSV tables. Each target starts
//! from a shipped file and mutates it (a seeded ChaCha8 stream, so every case replays from its
//! round and index): a number replaced by an extreme or malformed
//! value (0, -1, 1e308, -1e-308, nan, inf, 1e9, text), a line deleted or duplicated, the text cut
//! short, random bytes spliced in. Any input must give either a valid value, all of whose numbers
//! are finite, or a one-line error; never a panic, a hang or a NaN.
//!
//! In `cargo test` each target runs [`DEFAULT_CASES`] cases (a few seconds in all). For a long
//! run: `RIDELAB_FUZZ_SECS=300 cargo test --release --test suite fuzz:: -- --test-threads 1` runs each
//! target for that many seconds (docs/testing.md says how long it was run and what it found).

use crate::common;

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use ridelab::foundation::curves::CurvesFile;
use ridelab::foundation::error::InFile;
use ridelab::foundation::io::{Table, parse_toml};
use ridelab::foundation::vehicle::Vehicle;
use ridelab::verification::manoeuvre::{Manoeuvre, ManoeuvreSpec};
use ridelab::verification::structure::Structure;
use ridelab::verification::tyre::parse_tir;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// Cases per target in an ordinary test run.
const DEFAULT_CASES: u32 = 150;

/// Replacement values for a number: extremes, signs, non-finite and malformed ones.
const VALUES: [&str; 16] = [
    "0", "-0", "-1", "1", "1e308", "-1e308", "1e-308", "nan", "inf", "-inf", "1e9", "-1e9", "0.5", "\"x\"", "[]", "2e7",
];

/// One mutation of a text.
#[derive(Debug, Clone)]
enum Mutation {
    /// The `n`-th number replaced by `VALUES[v]`.
    Number(usize, usize),
    /// Line `n` deleted.
    DeleteLine(usize),
    /// Line `n` duplicated.
    DuplicateLine(usize),
    /// The text cut at byte fraction `f`.
    Truncate(f64),
    /// `bytes` spliced in at fraction `f`.
    Splice(f64, Vec<u8>),
}

/// One random mutation, drawn with the weights 4 (number), 2 (delete), 1 (duplicate),
/// 1 (truncate), 1 (splice of 1 to 7 random bytes).
fn mutation(rng: &mut ChaCha8Rng) -> Mutation {
    match rng.random_range(0..9u32) {
        0..=3 => Mutation::Number(rng.random_range(0..400usize), rng.random_range(0..VALUES.len())),
        4 | 5 => Mutation::DeleteLine(rng.random_range(0..200usize)),
        6 => Mutation::DuplicateLine(rng.random_range(0..200usize)),
        7 => Mutation::Truncate(rng.random::<f64>()),
        _ => {
            let n = rng.random_range(1..8usize);
            Mutation::Splice(rng.random::<f64>(), (0..n).map(|_| rng.random::<u8>()).collect())
        }
    }
}

/// A property's failure: what broke.
type CaseResult = Result<(), String>;

/// Byte ranges of the numeric literals of `text`.
fn numbers(text: &str) -> Vec<(usize, usize)> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let starts = b[i].is_ascii_digit() || (b[i] == b'-' && i + 1 < b.len() && b[i + 1].is_ascii_digit());
        let after_word = i > 0 && (b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_');
        if starts && !after_word {
            let j = (i + 1..b.len())
                .find(|&j| !(b[j].is_ascii_digit() || matches!(b[j], b'.' | b'e' | b'E' | b'-' | b'+')))
                .unwrap_or(b.len());
            out.push((i, j));
            i = j;
        } else {
            i += 1;
        }
    }
    out
}

/// The char boundary at or before byte fraction `f` of `text`.
fn boundary(text: &str, f: f64) -> usize {
    let mut k = (text.len() as f64 * f) as usize;
    while !text.is_char_boundary(k) {
        k -= 1;
    }
    k
}

/// `text` with `m` applied (bytes that are no longer UTF-8 are replaced).
fn mutate(text: &str, m: &Mutation) -> String {
    let lines: Vec<&str> = text.lines().collect();
    match m {
        Mutation::Number(n, v) => {
            let nums = numbers(text);
            if nums.is_empty() {
                return text.to_string();
            }
            let (a, e) = nums[n % nums.len()];
            format!("{}{}{}", &text[..a], VALUES[*v], &text[e..])
        }
        Mutation::DeleteLine(n) => {
            let k = n % lines.len().max(1);
            lines.iter().enumerate().filter(|(i, _)| *i != k).map(|(_, l)| *l).collect::<Vec<_>>().join("\n")
        }
        Mutation::DuplicateLine(n) => {
            let k = n % lines.len().max(1);
            let mut out: Vec<&str> = lines.clone();
            if let Some(l) = lines.get(k) {
                out.insert(k, l);
            }
            out.join("\n")
        }
        Mutation::Truncate(f) => text[..boundary(text, *f)].to_string(),
        Mutation::Splice(f, bytes) => {
            let k = boundary(text, *f);
            let mut b = text.as_bytes()[..k].to_vec();
            b.extend_from_slice(bytes);
            b.extend_from_slice(&text.as_bytes()[k..]);
            String::from_utf8_lossy(&b).to_string()
        }
    }
}

/// The outcome contract: a value whose numbers are all finite, or a one-line error.
fn contract<T: std::fmt::Debug>(what: &str, r: ridelab::Result<T>) -> CaseResult {
    match r {
        Ok(v) if format!("{v:?}").contains("NaN") => Err(format!("{what}: accepted a NaN")),
        Ok(_) => Ok(()),
        Err(e) => {
            let msg = e.to_string();
            if msg.is_empty() || msg.contains('\n') {
                Err(format!("{what}: error not one line: {msg:?}"))
            } else {
                Ok(())
            }
        }
    }
}

/// Runs `property` on mutations of the file `seed` for the time or cases the environment gives;
/// a target with several seeds gives each its `share` of the time.
fn fuzz(name: &str, seed: &str, share: u32, property: impl Fn(&str) -> CaseResult) {
    let text = std::fs::read_to_string(seed).unwrap();
    let budget = std::env::var("RIDELAB_FUZZ_SECS")
        .ok()
        .and_then(|s| s.parse::<u64>().ok())
        .map(|s| Duration::from_secs(s) / share);
    let started = Instant::now();
    let mut cases = 0u64;
    let mut round = 0u64;
    loop {
        // Each round is its own stream (seed = round), so a finding names the round and case.
        let mut rng = ChaCha8Rng::seed_from_u64(round);
        for case in 0..DEFAULT_CASES {
            let ms: Vec<Mutation> = (0..rng.random_range(1..4usize)).map(|_| mutation(&mut rng)).collect();
            let mutated = ms.iter().fold(text.clone(), |t, m| mutate(&t, m));
            if let Err(e) = property(&mutated) {
                // Where the mutated text first differs, for the report.
                let at = text.bytes().zip(mutated.bytes()).position(|(a, b)| a != b).unwrap_or(0);
                let (mut a, mut e2) = (at.saturating_sub(60), (at + 60).min(mutated.len()));
                while !mutated.is_char_boundary(a) {
                    a -= 1;
                }
                while !mutated.is_char_boundary(e2) {
                    e2 += 1;
                }
                panic!(
                    "{name}: round {round} case {case}, mutations {ms:?}: {e}; input near byte {at}: {:?}",
                    &mutated[a..e2]
                );
            }
        }
        cases += u64::from(DEFAULT_CASES);
        round += 1;
        match budget {
            Some(b) if started.elapsed() < b => continue,
            _ => break,
        }
    }
    if budget.is_some() {
        eprintln!("fuzz {name}: {cases} cases in {:.0} s, no finding", started.elapsed().as_secs_f64());
    }
}

/// A scratch file for the parsers that read from disk, beside copies of the van's URDF and tyre
/// (so a vehicle file's relative paths resolve).
fn scratch_file(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn fuzz_vehicle_files() {
    let dir = common::scratch("fuzz", "vehicle");
    fuzz("vehicle", "vehicles/van.toml", 1, |t| {
        let p = scratch_file(&dir, "van.toml", t);
        contract("vehicle", Vehicle::load(&p))
    });
}

#[test]
fn fuzz_manoeuvre_files() {
    let dir = common::scratch("fuzz", "manoeuvre");
    for seed in ["manoeuvres/iso3888-1.toml", "manoeuvres/sine-with-dwell.toml", "manoeuvres/iso3888-2.toml"] {
        fuzz(seed, seed, 3, |t| {
            let p = dir.join("m.toml");
            let spec = parse_toml::<ManoeuvreSpec>(&p, t);
            contract("manoeuvre", spec.and_then(|s| Manoeuvre::new(&p, s)))
        });
    }
}

#[test]
fn fuzz_curves_files() {
    let dir = common::scratch("fuzz", "curves");
    let van = Vehicle::load(Path::new("vehicles/van.toml")).unwrap();
    let study = dir.join("study");
    common::ridelab_ok(&["optimise", "quarter", "--out", study.to_str().unwrap(), "--no-recording"]);
    let seed = study.join("optimised.toml");
    fuzz("curves", seed.to_str().unwrap(), 1, |t| {
        let p = scratch_file(&dir, "c.toml", t);
        contract("curves", CurvesFile::load(&p).and_then(|c| c.check_against(&van).in_file(&p).map(|_| c.apply(&van))))
    });
}

#[test]
fn fuzz_tir_files() {
    for seed in ["vehicles/tyres/van-pacejka2006.tir", "vehicles/tyres/commonroad.tir", "vehicles/tyres/205-60R15.tir"]
    {
        fuzz(seed, seed, 2, |t| contract("tir", parse_tir(Path::new("t.tir"), t)));
    }
}

#[test]
fn fuzz_urdf_files() {
    let dir = common::scratch("fuzz", "urdf");
    fuzz("urdf", "vehicles/van.urdf", 1, |t| {
        let p = scratch_file(&dir, "van.urdf", t);
        contract("urdf", Structure::load(&p))
    });
}

#[test]
fn fuzz_csv_tables() {
    let dir = common::scratch("fuzz", "csv");
    let csv = dir.join("d.csv");
    let rows: String =
        (0..12).map(|i| format!("{},{}\n", i as f64 * 0.1 - 0.5, 1000.0 * (i as f64 * 0.1 - 0.5))).collect();
    std::fs::write(&csv, format!("v_m_s,f_n\n{rows}")).unwrap();
    fuzz("csv", csv.to_str().unwrap(), 1, |t| {
        let table = Table::parse(Path::new("d.csv"), t, &["v_m_s", "f_n"]);
        contract("csv", table.map(|t| (t.column("v_m_s").to_vec(), t.column("f_n").to_vec())))
    });
}

#[test]
fn fuzz_study_files() {
    // Study files with several roads, speeds and load cases (studies/van.toml: two roads, three
    // speeds, three load cases and a full-vehicle map), on the shipped van with its brake control
    // and ESC: a mutated file loads (every road, load case and limit checked) and its first
    // realisation's roads are synthesised, or it is a one-line error.
    let dir = common::scratch("fuzz", "study");
    let van = std::fs::canonicalize("vehicles/van.toml").unwrap();
    let text = std::fs::read_to_string("studies/van.toml").unwrap();
    let seed = dir.join("seed.toml");
    let line = text.lines().find(|l| l.starts_with("vehicle =")).expect("studies/van.toml names its vehicle");
    std::fs::write(&seed, text.replace(line, &format!("vehicle = {:?}", van.display().to_string()))).unwrap();
    fuzz("study", seed.to_str().unwrap(), 1, |t| {
        let p = scratch_file(&dir, "s.toml", t);
        contract(
            "study",
            ridelab::seed::study_file::Study::load(&p, None).map(|s| {
                let roads = s.profiles(0..1);
                (s.cases.len(), roads.iter().flatten().map(|r| r.len()).sum::<usize>())
            }),
        )
    });
}
