//! Hostile but realistic input: every case that used to abort, hang, pass falsely,
//! write NaN or nonsense, mislead or leave half-written outputs now gives a one-line error (or
//! a failing verdict), exit 1, and writes nothing it should not.

use crate::common::{edited_copy, fails_with, ridelab, ridelab_ok, scratch};
use std::path::{Path, PathBuf};

/// A copy of `vehicles/` (vehicle, URDF, tyres) in `dir`, so that edits resolve relative paths.
fn vehicles_in(dir: &Path) -> PathBuf {
    let v = dir.join("vehicles");
    std::fs::create_dir_all(v.join("tyres")).unwrap();
    for f in ["van.toml", "van.urdf", "tyres/commonroad.tir", "tyres/205-60R15.tir", "tyres/van-pacejka2006.tir"] {
        std::fs::copy(Path::new("vehicles").join(f), v.join(f)).unwrap();
    }
    v
}

/// A copy of `manoeuvres/` in `dir`.
fn manoeuvres_in(dir: &Path) -> PathBuf {
    let m = dir.join("manoeuvres");
    std::fs::create_dir_all(&m).unwrap();
    for e in std::fs::read_dir("manoeuvres").unwrap() {
        let p = e.unwrap().path();
        std::fs::copy(&p, m.join(p.file_name().unwrap())).unwrap();
    }
    m
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn an_sis_file_that_names_itself_or_its_caller_is_an_error_not_a_stack_overflow() {
    let dir = scratch("hostile", "sis");
    let m = manoeuvres_in(&dir);
    // The fishhook's amplitude comes from an SIS file: point it at the fishhook itself.
    let own =
        edited_copy(&m, "manoeuvres/fishhook.toml", "self.toml", "sis_file = \"sis.toml\"", "sis_file = \"self.toml\"");
    fails_with(
        &ridelab(&["run", s(&own), "--no-recording", "--out", s(&dir.join("o"))]),
        &["self.toml", "steering.type", "ramp"],
    );
    // Two files naming each other.
    edited_copy(&m, "manoeuvres/fishhook.toml", "a.toml", "sis_file = \"sis.toml\"", "sis_file = \"b.toml\"");
    let b = edited_copy(&m, "manoeuvres/fishhook.toml", "b.toml", "sis_file = \"sis.toml\"", "sis_file = \"a.toml\"");
    fails_with(&ridelab(&["check", s(&b)]), &["a.toml", "steering.type"]);
}

#[test]
fn grid_sizes_iterations_durations_and_sample_counts_have_stated_caps() {
    let out = scratch("hostile", "caps").join("o");
    let o = s(&out);
    fails_with(&ridelab(&["study", "--n", "100000", "--out", o]), &["--n", "2 to 201"]);
    fails_with(&ridelab(&["grid", "quarter", "--n", "3000", "--out", o]), &["--n", "2 to 201"]);
    fails_with(&ridelab(&["optimise", "quarter", "--max-iterations", "0", "--out", o]), &["--max-iterations"]);
    // The library names the key; the command line names the flag (`cli::name_flag`).
    fails_with(&ridelab(&["study", "--realisations", "0", "--out", o]), &["--realisations: realisations:", "1 to 20"]);
    fails_with(
        &ridelab(&["run", "manoeuvres/ride.toml", "--telemetry-rate-hz", "0", "--no-recording", "--out", o]),
        &["--telemetry-rate-hz: telemetry_rate_hz:", "(0, 1000]"],
    );
    fails_with(
        &ridelab(&["optimise", "quarter", "--weights", "0,0,0", "--out", o]),
        &["--weights", "are 0 on every index"],
    );
    // The quarter car counts no roll (eq 21): a weight on roll alone leaves nothing to minimise.
    fails_with(
        &ridelab(&["optimise", "quarter", "--weights", "0,0,1", "--out", o]),
        &["--weights", "are 0 on every index the quarter car counts"],
    );
    // The flag the user gave, not a key they never wrote (it said `road.dx_m`).
    let e = ridelab(&["optimise", "quarter", "--duration-s", "1e9", "--out", o]);
    fails_with(&e, &["--duration-s", "[1, 1000]"]);
    assert!(!String::from_utf8_lossy(&e.stderr).contains("dx_m"));
    // 1e6 m at 0.05 m is 20 000 001 samples, one above the limit: said as such.
    let r = ridelab(&["road", "--class", "C", "--length", "1000000", "--dx", "0.05", "--out", s(&out.join("r.csv"))]);
    fails_with(&r, &["--length", "20000001 samples", "limit of 20000000"]);
    assert!(!out.exists(), "nothing written");
    // The caps are in --help.
    let help = String::from_utf8_lossy(&ridelab_ok(&["grid", "--help"]).stdout).to_string();
    assert!(help.contains("2 to 201"), "{help}");
}

#[test]
fn a_manoeuvre_that_does_not_complete_its_course_fails() {
    let dir = scratch("hostile", "incomplete");
    let m = manoeuvres_in(&dir);
    // Stopping before the cones, or a time limit of 2 s: the van never reaches them.
    for (name, from, to) in [
        ("early-stop.toml", "stop_after_m = 330.0", "stop_after_m = 150.0"),
        ("short.toml", "max_time_s = 40.0", "max_time_s = 2.0"),
    ] {
        let p = edited_copy(&m, "manoeuvres/iso3888-1.toml", name, from, to);
        let junit = dir.join(format!("{name}.xml"));
        let o = ridelab(&["check", s(&p), "--junit", s(&junit)]);
        assert_eq!(o.status.code(), Some(1), "{name}: check must fail");
        let table = String::from_utf8_lossy(&o.stdout);
        assert!(table.lines().any(|l| l.contains("course completed") && l.ends_with("FAIL")), "{table}");
        let xml = std::fs::read_to_string(&junit).unwrap();
        assert!(xml.contains("failure message=\"course completed = 0 (limit 1)\""), "{xml}");
        let out = dir.join(format!("{name}.out"));
        ridelab_ok(&["run", s(&p), "--no-recording", "--out", s(&out)]);
        let summary: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
        assert_eq!(summary["pass"], false);
        assert_eq!(summary["metrics"]["course_completed"], false);
    }
}

#[test]
fn fit_damper_refuses_flat_and_backwards_data_and_says_when_eq_16_does_not_fit() {
    let dir = scratch("hostile", "fit");
    let v = [-1.0, -0.5, -0.25, -0.1, 0.0, 0.1, 0.25, 0.5, 1.0, 1.5, 2.0];
    let f = [-1000.0, -700.0, -450.0, -220.0, 0.0, 350.0, 750.0, 1300.0, 2200.0, 2900.0, 3500.0];
    let write = |name: &str, rows: &dyn Fn(f64, f64) -> String| {
        let p = dir.join(name);
        let body: String = v.iter().zip(f).map(|(v, f)| rows(*v, f)).collect();
        std::fs::write(&p, format!("v_m_s,f_n\n{body}")).unwrap();
        p
    };
    let zero = write("zero.csv", &|v, _| format!("{v},0\n"));
    fails_with(&ridelab(&["fit-damper", s(&zero), "--out", s(&dir.join("z.toml"))]), &["zero.csv", "f_n", "all equal"]);
    let back = write("back.csv", &|v, f| format!("{v},{}\n", -f));
    fails_with(
        &ridelab(&["fit-damper", s(&back), "--out", s(&dir.join("b.toml"))]),
        &["back.csv", "f_n", "oppose motion"],
    );
    assert!(!dir.join("z.toml").exists() && !dir.join("b.toml").exists());
    // The van's own digressive front damper: eq 16 with k, q >= 0 cannot bend that way. The fit is
    // written, with a warning, and its exponents keep the signs the form assumes.
    let van = write("van.csv", &|v, f| format!("{v},{f}\n"));
    let o = ridelab_ok(&["fit-damper", s(&van), "--out", s(&dir.join("v.toml")), "--json"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("warning") && err.contains("R^2"), "{err}");
    let fit: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(fit["k_s_per_m"].as_f64().unwrap() >= 0.0 && fit["q_s_per_m"].as_f64().unwrap() >= 0.0, "{fit}");
    assert!(fit["cancellation"].as_f64().unwrap().is_finite());
}

#[test]
fn comfort_and_steering_inputs_out_of_range_are_errors_not_inf_or_nan() {
    let dir = scratch("hostile", "ranges");
    let csv = dir.join("huge.csv");
    let rows: String =
        (0..64).map(|i| format!("{},{}\n", i as f64 * 0.001, if i % 2 == 0 { 1e160 } else { -1e160 })).collect();
    std::fs::write(&csv, format!("t_s,a_m_s2\n{rows}")).unwrap();
    fails_with(&ridelab(&["comfort", s(&csv), "--weighting", "wk"]), &["huge.csv", "a_m_s2", "overflow"]);
    let m = manoeuvres_in(&dir);
    for (name, src, from, to, key) in [
        (
            "step.toml",
            "manoeuvres/step-steer.toml",
            "amplitude = { sis_multiple = 1.33, sis_file = \"sis.toml\" }",
            "amplitude = { deg = 1e6 }",
            "steering.amplitude.deg",
        ),
        (
            "f0.toml",
            "manoeuvres/sine-with-dwell.toml",
            "frequency_hz = 0.7",
            "frequency_hz = 0.0",
            "steering.frequency_hz",
        ),
        (
            "f1e6.toml",
            "manoeuvres/sine-with-dwell.toml",
            "frequency_hz = 0.7",
            "frequency_hz = 1e6",
            "steering.frequency_hz",
        ),
        ("dwell.toml", "manoeuvres/sine-with-dwell.toml", "dwell_s = 0.5", "dwell_s = -0.5", "steering.dwell_s"),
        ("bump.toml", "manoeuvres/iso3888-1.toml", "height_m = 0.04", "height_m = 100.0", "height_m"),
    ] {
        let p = edited_copy(&m, src, name, from, to);
        fails_with(&ridelab(&["check", s(&p)]), &[name, key]);
    }
}

#[test]
fn designs_that_cannot_be_simulated_are_infeasible_with_a_reason_not_nan() {
    let dir = scratch("hostile", "soft");
    let v = vehicles_in(&dir);
    // A 100 N/m front spring: the scaled designs leave finite values.
    let soft = edited_copy(&v, "vehicles/van.toml", "soft.toml", "rate_n_per_m = 33577.0", "rate_n_per_m = 100.0");
    let out = dir.join("g");
    ridelab_ok(&["grid", "quarter", "--n", "9", "--vehicle", s(&soft), "--out", s(&out), "--no-recording"]);
    let grid = std::fs::read_to_string(out.join("grid.csv")).unwrap();
    assert!(!grid.contains("NaN"), "{grid}");
    assert!(grid.lines().next().unwrap().ends_with(",reason"));
    assert!(grid.lines().skip(1).any(|l| l.contains("not simulable")), "{grid}");
    let opt = dir.join("o");
    ridelab_ok(&["optimise", "quarter", "--vehicle", s(&soft), "--out", s(&opt), "--no-recording"]);
    let history = std::fs::read_to_string(opt.join("history.csv")).unwrap();
    assert!(!history.contains("NaN"), "{history}");
    // A base design the lumped model cannot run: an error that suggests the cause.
    let stiff = edited_copy(
        &v,
        "vehicles/van.toml",
        "stiff.toml",
        "vertical_stiffness_n_per_m = 212642.0",
        "vertical_stiffness_n_per_m = 1e12",
    );
    fails_with(
        &ridelab(&["optimise", "quarter", "--vehicle", s(&stiff), "--out", s(&dir.join("x"))]),
        &["base design", "dt_s"],
    );
}

#[test]
fn a_tir_file_without_a_coefficient_the_magic_formula_needs_names_it() {
    let text = std::fs::read_to_string("vehicles/tyres/commonroad.tir").unwrap();
    let without: String = text.lines().filter(|l| !l.starts_with("PDY1")).map(|l| format!("{l}\n")).collect();
    let e = ridelab::verification::tyre::parse_tir(Path::new("no-pdy1.tir"), &without).unwrap_err().to_string();
    assert!(e.contains("no-pdy1.tir") && e.contains("PDY1") && !e.contains('\n'), "{e}");
}

#[test]
fn curves_for_another_vehicle_swapped_edited_or_of_the_wrong_model_are_refused() {
    let dir = scratch("hostile", "curves");
    let study = dir.join("o");
    ridelab_ok(&["optimise", "quarter", "--out", s(&study), "--no-recording"]);
    let good = study.join("optimised.toml");
    ridelab_ok(&["inspect", "--curves", s(&good), "--json"]);
    let text = std::fs::read_to_string(&good).unwrap();
    let write = |name: &str, t: String| {
        let p = dir.join(name);
        std::fs::write(&p, t).unwrap();
        p
    };
    let rear = write("rear.toml", text.replace("[front", "[rear"));
    fails_with(&ridelab(&["inspect", "--curves", s(&rear)]), &["rear.toml", "rear.spring"]);
    let full = write("full.toml", text.replacen("model = \"quarter\"", "model = \"full\"", 1));
    fails_with(&ridelab(&["inspect", "--curves", s(&full)]), &["full.toml", "front.model"]);
    let edited = write("edited.toml", text.replacen("rate_n_per_m = ", "rate_n_per_m = -", 1));
    fails_with(&ridelab(&["inspect", "--curves", s(&edited)]), &["edited.toml", "front.spring"]);
    let other = write("other.toml", text.replace("vehicle = \"vehicles/van.toml\"", "vehicle = \"Cargo.toml\""));
    fails_with(&ridelab(&["check", "manoeuvres/ride.toml", "--curves", s(&other)]), &["other.toml", "vehicle"]);
}

#[test]
fn a_bom_in_a_csv_header_is_not_part_of_the_column_name() {
    let dir = scratch("hostile", "bom");
    let csv = dir.join("bom.csv");
    let rows: String = (0..64).map(|i| format!("{},{}\n", i as f64 * 0.001, (i as f64 * 0.6).sin())).collect();
    std::fs::write(&csv, format!("\u{feff}t_s,a_m_s2\n{rows}")).unwrap();
    ridelab_ok(&["comfort", s(&csv), "--weighting", "wk"]);
}

#[test]
fn urdf_faults_are_named_as_they_are() {
    let dir = scratch("hostile", "urdf");
    let v = vehicles_in(&dir);
    let vehicle = s(&v.join("van.toml")).to_string();
    let urdf = std::fs::read_to_string("vehicles/van.urdf").unwrap();
    let inspect_with = |text: String| {
        std::fs::write(v.join("van.urdf"), text).unwrap();
        ridelab(&["inspect", "--vehicle", &vehicle])
    };
    // A link joined to nothing.
    let lonely = urdf.replacen("</robot>", "  <link name=\"spare_wheel\"/>\n</robot>", 1);
    fails_with(&inspect_with(lonely), &["van.urdf", "link spare_wheel", "joined to nothing"]);
    // A link defined twice.
    let twice = urdf.replacen("</robot>", "  <link name=\"rear_axle_heave\"/>\n</robot>", 1);
    fails_with(&inspect_with(twice), &["van.urdf", "link rear_axle_heave", "defined twice"]);
    // The rear axle ahead of the CoG: the value as written, with its sign.
    let ahead = urdf.replacen("xyz=\"-1.3211 0 -0.47650\"", "xyz=\"1.3211 0 -0.47650\"", 1);
    fails_with(&inspect_with(ahead), &["van.urdf", "rear_axle_bounce: origin x", "1.3211 disagrees", "-1.3211"]);
    std::fs::write(v.join("van.urdf"), &urdf).unwrap();
    // A tyre file for another tyre size.
    let tir = std::fs::read_to_string("vehicles/tyres/van-pacejka2006.tir").unwrap();
    let big = tir.replacen("UNLOADED_RADIUS           = 0.344", "UNLOADED_RADIUS           = 0.50", 1);
    assert_ne!(big, tir);
    std::fs::write(v.join("tyres/van-pacejka2006.tir"), big).unwrap();
    fails_with(
        &ridelab(&["inspect", "--vehicle", &vehicle]),
        &["van-pacejka2006.tir", "UNLOADED_RADIUS", "rolling_radius_m"],
    );
}

#[test]
fn a_command_that_fails_midway_leaves_no_output_behind() {
    // The fishhook's speed series on an 80 m road: the slower speeds stop on it, a faster one
    // runs off its end (an input fault, an error; sliding off its side ends a run as `off road`).
    // c9fb417 left the first run's sub-directory (and six files) behind; now nothing is written.
    let dir = scratch("hostile", "midway");
    let m = manoeuvres_in(&dir);
    let narrow = edited_copy(&m, "manoeuvres/fishhook.toml", "short.toml", "length_m = 240.0", "length_m = 80.0");
    let out = dir.join("out");
    fails_with(&ridelab(&["run", s(&narrow), "--out", s(&out)]), &["reached the end of the 80 m road"]);
    assert!(!out.exists(), "a failed run leaves no output directory");
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().contains("partial"))
        .collect();
    assert!(leftovers.is_empty(), "staging left behind: {leftovers:?}");
    // A successful run into an existing directory replaces what it writes, leaves the rest.
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join("notes.txt"), "mine").unwrap();
    std::fs::write(out.join("summary.json"), "stale").unwrap();
    ridelab_ok(&["run", "manoeuvres/ride.toml", "--out", s(&out), "--no-recording"]);
    assert_eq!(std::fs::read_to_string(out.join("notes.txt")).unwrap(), "mine");
    assert!(std::fs::read_to_string(out.join("summary.json")).unwrap().contains("\"pass\""));
}

#[test]
fn a_tyre_too_stiff_for_the_time_step_is_refused_before_it_can_fake_a_result() {
    // A 1e8 N/m tyre hops at 250 Hz: four steps a period at 1 kHz. It used to complete ISO 3888-1
    // with a peak lateral acceleration of 3.7 g.
    let dir = scratch("hostile", "stiff");
    let v = vehicles_in(&dir);
    let stiff = edited_copy(
        &v,
        "vehicles/van.toml",
        "stiff.toml",
        "vertical_stiffness_n_per_m = 212642.0",
        "vertical_stiffness_n_per_m = 1e8",
    );
    fails_with(
        &ridelab(&["run", "manoeuvres/iso3888-1.toml", "--vehicle", s(&stiff), "--out", s(&dir.join("o"))]),
        &["stiff.toml", "tyre.vertical_stiffness_n_per_m", "250 Hz"],
    );
}

#[test]
fn usage_errors_exit_2_as_the_readme_says() {
    let o = ridelab(&["run", "--no-such-flag"]);
    assert_eq!(o.status.code(), Some(2));
    // On one line, as every other error: clap's text without its usage block and `--help` hint.
    for args in [
        &["run", "--no-such-flag"][..],
        &["verify", "--curves", "x.toml", "--esc", "maybe"],
        &["study", "--esc", "maybe"],
    ] {
        let o = ridelab(args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!((o.status.code(), err.trim_end().lines().count()), (Some(2), 1), "{args:?}: {err}");
        assert!(err.starts_with("error: ") && !err.contains("For more information"), "{err}");
    }
    let err = String::from_utf8_lossy(&ridelab(&["study", "--esc", "maybe"]).stderr).to_string();
    assert!(err.contains("'maybe'") && err.contains("--esc") && err.contains("on, off"), "{err}");
    let readme = std::fs::read_to_string("README.md").unwrap();
    assert!(readme.contains("| 2 |"), "the README's exit-code table names 2");
}

#[test]
fn a_fifo_or_a_device_given_as_a_file_is_refused_at_once() {
    // A FIFO would block the reader for ever and /dev/zero never ends: both are refused before
    // they are opened, as one line naming the file (a measured road's CSV here, and the vehicle).
    let dir = scratch("hostile", "fifo");
    let fifo = dir.join("road.csv");
    let c = std::ffi::CString::new(fifo.to_str().unwrap()).unwrap();
    // SAFETY: mkfifo on a NUL-terminated path in a scratch directory of this test.
    assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o644) }, 0, "mkfifo");
    let text = std::fs::read_to_string("manoeuvres/sis.toml").unwrap().replacen(
        "[road]\n",
        &format!("[road]\nsource = {{ csv = {:?} }}\n", fifo.display().to_string()),
        1,
    );
    let m = dir.join("m.toml");
    std::fs::write(&m, text).unwrap();
    let out = dir.join("o");
    let o = ridelab_within(&["run", m.to_str().unwrap(), "--no-recording", "--out", out.to_str().unwrap()], 30);
    fails_with(&o, &["road.csv", "not a regular file"]);
    assert!(!out.exists(), "nothing written");
    fails_with(&ridelab(&["inspect", "--vehicle", "/dev/zero"]), &["/dev/zero", "not a regular file"]);
}

#[test]
fn a_validator_names_the_key_and_the_loader_names_the_file_once() {
    use ridelab::foundation::error::{Error, InFile, check_range};
    // The validator: key and reason, no file; one line.
    let e = check_range("road.dx_m", 2.0, 0.005, 1.0).unwrap_err();
    assert_eq!(e.to_string(), "road.dx_m: must lie in [0.005, 1], got 2");
    // The loader adds the file once; a second file does not replace it.
    let e = check_range("road.dx_m", 2.0, 0.005, 1.0).in_file("a.toml").in_file("b.toml").unwrap_err();
    assert_eq!(e.to_string(), "a.toml: road.dx_m: must lie in [0.005, 1], got 2");
    // A command-line value: the origin the command line maps to a flag.
    let e = check_range("n", 0.0, 2.0, 201.0).on_command_line().unwrap_err();
    assert_eq!(e.to_string(), "command line: n: must lie in [2, 201], got 0");
    // Errors that already say where they are stay as they are.
    let io = Error::read("x.csv", std::io::Error::from(std::io::ErrorKind::NotFound)).in_file("y.toml");
    assert!(io.to_string().starts_with("x.csv: cannot read"), "{io}");
    // Through a loader: a vehicle with a bad value names the file exactly once.
    let dir = scratch("hostile", "in-file");
    let v = vehicles_in(&dir);
    let bad =
        edited_copy(&v, "vehicles/van.toml", "bad.toml", "cg_to_front_axle_m = 1.1508", "cg_to_front_axle_m = -1.0");
    let e = ridelab::foundation::vehicle::Vehicle::load(&bad).unwrap_err().to_string();
    assert_eq!(e.matches("bad.toml").count(), 1, "{e}");
    assert!(e.ends_with("bad.toml: geometry.cg_to_front_axle_m: must lie in [0.05, 10], got -1"), "{e}");
}

#[test]
fn a_van_sliding_off_the_side_of_the_pad_ends_its_run_as_off_road() {
    // The FMVSS 126 series on a 20 m wide pad with ESC off: the van spins from 3.5 x and slides
    // sideways; the run ends `off road` when its CoG comes within OFF_ROAD_MARGIN_M of the side
    // edge (it used to abort the whole series with "left the road surface"). A run that gets there
    // after FMVSS 126's last measure (1.75 s after completion of steer) is judged on its measures;
    // one that slides off before fails.
    let dir = scratch("hostile", "off-road");
    let m = manoeuvres_in(&dir);
    let narrow = edited_copy(&m, "manoeuvres/sine-with-dwell.toml", "narrow.toml", "width_m = 100.0", "width_m = 20.0");
    let out = dir.join("out");
    ridelab_ok(&["run", s(&narrow), "--esc", "off", "--out", s(&out), "--no-recording"]);
    let j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let off: Vec<&serde_json::Value> =
        j["series"].as_array().unwrap().iter().filter(|r| r["ending"] == "off road").collect();
    assert!(!off.is_empty(), "some run slid off the 20 m pad: {}", j["series"]);
    let half_width = 10.0 - ridelab::verification::manoeuvre::OFF_ROAD_MARGIN_M;
    assert!(off.iter().any(|r| r["pass"] == false), "a spinning run fails");
    for r in off {
        // Its last telemetry sample is at the margin, no further.
        let csv = std::fs::read_to_string(out.join(r["dir"].as_str().unwrap()).join("telemetry.csv")).unwrap();
        let last: Vec<f64> = csv.lines().last().unwrap().split(',').map(|x| x.parse().unwrap()).collect();
        assert!((last[2].abs() - half_width).abs() < 0.1, "y = {} m at the end", last[2]);
    }
}

/// The pid of a process that has ended (and been reaped): no process runs under it now.
fn dead_pid() -> u32 {
    let mut c = std::process::Command::new(env!("CARGO_BIN_EXE_ridelab"))
        .arg("--version")
        .stdout(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let pid = c.id();
    c.wait().unwrap();
    pid
}

#[test]
fn a_staging_directory_of_a_dead_process_is_removed_by_the_next_run() {
    // Issue 18 item 6: SIGKILL (or a power cut) leaves `.<out>.partial-<pid>` beside `--out`, or
    // `<out>/.partial-<pid>` inside it; the next run that stages there removes it.
    let dir = scratch("hostile", "stale");
    let pid = dead_pid();
    let (out, fresh) = (dir.join("out"), dir.join("fresh"));
    std::fs::create_dir_all(&out).unwrap();
    let inside = out.join(format!(".partial-{pid}"));
    let beside = dir.join(format!(".fresh.partial-{pid}"));
    for d in [&inside, &beside] {
        std::fs::create_dir_all(d).unwrap();
        std::fs::write(d.join("summary.json"), "half").unwrap();
    }
    for o in [&out, &fresh] {
        ridelab_ok(&["run", "manoeuvres/step-steer.toml", "--out", s(o), "--no-recording"]);
    }
    assert!(!inside.exists() && !beside.exists(), "stale staging removed");
    assert!(out.join("summary.json").exists() && fresh.join("summary.json").exists());
}

#[test]
fn sigterm_while_writing_leaves_no_staging_directory_behind() {
    // Issue 18 item 6, with a real signal: SIGTERM as soon as the staging directory appears.
    let dir = scratch("hostile", "sigterm");
    let out = dir.join("out");
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_ridelab"))
        .args(["run", "manoeuvres/sine-with-dwell.toml", "--out", s(&out)])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let staging = dir.join(format!(".out.partial-{}", child.id()));
    let start = std::time::Instant::now();
    while !staging.exists() {
        assert!(start.elapsed().as_secs() < 120, "no staging directory appeared");
        assert!(child.try_wait().unwrap().is_none(), "the run ended before it staged");
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
    // SAFETY: sends SIGTERM to the child we spawned.
    assert_eq!(unsafe { libc::kill(child.id() as i32, libc::SIGTERM) }, 0);
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(128 + libc::SIGTERM), "{o:?}");
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("interrupted by signal 15"), "{err}");
    assert!(!staging.exists() && !out.exists(), "nothing left behind, nothing half-written");
}

#[test]
fn an_output_directory_that_is_a_mount_point_is_written() {
    // Issue 18 item 8: `--out` a mount point of another file system (a tmpfs mounted there, as
    // a container or CI volume is): the staging directory is inside it, so the commit renames on
    // one file system (it failed with "Invalid cross-device link"). Needs root, as CI has.
    let dir = scratch("hostile", "mount");
    let out = dir.join("out");
    std::fs::create_dir_all(&out).unwrap();
    let mount = std::process::Command::new("mount").args(["-t", "tmpfs", "-o", "size=64m", "tmpfs", s(&out)]).status();
    assert!(mount.is_ok_and(|m| m.success()), "mounting a tmpfs needs root (CI runs as root)");
    let o = ridelab(&["run", "manoeuvres/step-steer.toml", "--out", s(&out), "--no-recording"]);
    let written = out.join("summary.json").exists();
    let leftovers: Vec<_> = std::fs::read_dir(&out)
        .unwrap()
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().contains("partial"))
        .collect();
    let _ = std::process::Command::new("umount").arg(s(&out)).status();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(written && leftovers.is_empty(), "{leftovers:?}");
}

/// Runs ridelab with `args` to its end, or kills it after `limit_s` seconds: a hang is a failure
/// of the test, not of the suite.
fn ridelab_within(args: &[&str], limit_s: u64) -> std::process::Output {
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_ridelab"))
        .args(args)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let start = std::time::Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed().as_secs() > limit_s {
            let _ = child.kill();
            let _ = child.wait();
            panic!("ridelab {args:?} still running after {limit_s} s: hung");
        }
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    child.wait_with_output().unwrap()
}

#[test]
fn a_full_disk_while_a_recording_is_written_is_an_error_not_a_hang() {
    // Issue 18 item 2: `--out` on a file system that fills up while `recording.rrd` is written.
    // Rerun's file sink stopped its writer thread on the write error and its flush then waited
    // for ever: `optimise` and `study` hung at 0 % CPU with the staging directory left. Real
    // small tmpfs file systems (root, as CI is): one that holds optimise's CSV and figures
    // (~80 kB) but not its recording (~180 kB), one that holds the small study's lumped part
    // (~1 MB) but not its verification recording (~45 MB).
    let dir = scratch("hostile", "disk-full");
    let study = small_study(&dir, "S.toml", "", GOOD_ROAD);
    for (name, size, args) in [
        ("opt", "128k", vec!["optimise", "quarter"]),
        ("study", "4m", vec!["study", "--study", s(&study), "--realisations", "1", "--esc", "off"]),
    ] {
        let disk = dir.join(name);
        std::fs::create_dir_all(&disk).unwrap();
        let size = format!("size={size}");
        let mount = std::process::Command::new("mount").args(["-t", "tmpfs", "-o", &size, "tmpfs", s(&disk)]).status();
        assert!(mount.is_ok_and(|m| m.success()), "mounting a tmpfs needs root (CI runs as root)");
        let out = disk.join("o");
        let mut args = args.clone();
        args.extend(["--out", s(&out)]);
        let o = ridelab_within(&args, 600);
        let left: Vec<_> = std::fs::read_dir(&disk).unwrap().flatten().map(|e| e.file_name()).collect();
        let _ = std::process::Command::new("umount").arg(s(&disk)).status();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{name}: {err}");
        // The study says first what it estimated; the error is one line after it.
        let errors: Vec<&str> = err.lines().filter(|l| !l.starts_with("estimated work: ")).collect();
        assert_eq!(errors.len(), 1, "{name}: one line: {err}");
        // The error names the file where the user asked for it, not the hidden staging directory.
        assert!(err.contains(&format!("{}/", out.display())) && !err.contains("partial"), "{name}: {err}");
        assert!(err.contains("recording.rrd") && err.contains("No space left on device"), "{name}: {err}");
        assert!(left.is_empty(), "{name}: nothing left behind: {left:?}");
    }
}

#[test]
fn a_study_says_how_long_it_will_take_and_one_of_hours_needs_yes() {
    // Issue 18 item 9: 200 cases x 50 realisations x 1000 s records with a 41 x 41 grid was
    // accepted and ran silently for hours. Now the work is estimated before anything runs (runs x
    // simulated time at rates measured at start-up), printed, and a study above its
    // `max_estimated_min` (default 60) is refused unless `--yes`.
    let dir = scratch("hostile", "estimate");
    let van = std::fs::canonicalize("vehicles/van.toml").unwrap();
    let roads: String = (0..10)
        .map(|i| {
            format!(
                "[[road]]\nname = \"r{i}\"\nspectrum = {{ type = \"iso8608\", class = \"{}\" }}\n",
                &"ABCDE"[i % 5..i % 5 + 1]
            )
        })
        .collect();
    let speeds: String = (0..10).map(|i| format!("[[speed]]\nkmh = {}\n", 30 + 7 * i)).collect();
    let loads = "[[load]]\ncase = \"kerb + driver\"\n[[load]]\ncase = \"full payload\"\n";
    let header = |extra: &str| {
        format!(
            "name = \"big\"\nvehicle = {:?}\nrealisations = 50\nseed = 1\nduration_s = 1000.0\ntransient_s = 1.0\ngrid_n = 41\n{extra}\n",
            van.display().to_string()
        )
    };
    let big = dir.join("big.toml");
    std::fs::write(&big, format!("{}{roads}{speeds}{loads}", header(""))).unwrap();
    let out = dir.join("out");
    let o = ridelab_within(&["study", "--study", s(&big), "--out", s(&out)], 120);
    fails_with(
        &o,
        &["big.toml", "max_estimated_min", "h on", "above its limit of 60 min", "--yes", "41700000 lumped runs"],
    );
    assert!(!out.exists(), "nothing written");
    // Its full-vehicle map would drive 30 km records on the full vehicle's course roads (at most
    // 20 km), which failed in the map after the lumped part: refused when the file is read.
    let mapped = dir.join("mapped.toml");
    std::fs::write(
        &mapped,
        format!("{}{roads}{speeds}{loads}", header("[full_vehicle]\nn = 3\nhalf_span = 0.3\nrealisations = 1")),
    )
    .unwrap();
    fails_with(
        &ridelab(&["study", "--study", s(&mapped), "--out", s(&out)]),
        &["mapped.toml", "duration_s", "20000 m"],
    );
    // The small study S (seconds) under a limit of 0.6 s: refused; with --yes it runs and says
    // first what it estimated.
    let small = small_study(&dir, "S.toml", "max_estimated_min = 0.01", GOOD_ROAD);
    let args = ["study", "--study", s(&small), "--realisations", "1", "--esc", "off", "--out", s(&out)];
    fails_with(&ridelab(&args), &["S.toml", "max_estimated_min", "above its limit of 0.01 min"]);
    assert!(!out.exists(), "nothing written");
    let o = ridelab(&[&args[..], &["--yes"]].concat());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(
        err.starts_with("estimated work: ") && err.contains(" lumped runs (") && err.contains(" full-vehicle runs ("),
        "{err}"
    );
    assert!(out.join("summary.json").exists());
    // Issue 18, minor: "SLSQP agrees with the grid's best cell" was claimed on S's 3 x 3 grid,
    // whose cells are half the bounds wide.
    let said = String::from_utf8_lossy(&o.stdout);
    assert!(said.contains("the 3 x 3 grid is too coarse to cross-check SLSQP (give grid_n >= 9)"), "{said}");
    assert!(!said.contains("SLSQP agrees"), "{said}");
}

#[test]
fn the_minor_list_of_issue_18() {
    let dir = scratch("hostile", "minor");
    let out = dir.join("o");
    // Two roads of one name (two unnamed class B roads), a load case or a speed given twice:
    // cases of one name in every table.
    let twice = small_study(&dir, "roads.toml", "", &format!("{GOOD_ROAD}\n{GOOD_ROAD}"));
    fails_with(
        &ridelab(&["study", "--study", s(&twice), "--out", s(&out)]),
        &["roads.toml", "road[1].name", "\"ISO 8608 class B\" is also road[0]'s name"],
    );
    let loads = small_study(
        &dir,
        "loads.toml",
        "",
        &format!("{GOOD_ROAD}\n[[load]]\ncase = \"full payload\"\n[[load]]\ncase = \"full payload\"\n"),
    );
    fails_with(
        &ridelab(&["study", "--study", s(&loads), "--out", s(&out)]),
        &["loads.toml", "load[1].case", "given twice"],
    );
    // Under worst_case a case of weight 0 decided the optimum.
    use ridelab::foundation::objective::Combination;
    assert_eq!(Combination::WorstCase.combine([(0, 1.0, 1.0), (1, 0.0, 5.0), (1, 0.0, 7.0)]), 1.0);
    assert_eq!(Combination::WorstCase.combine([(0, 1.0, 1.0), (1, 2.0, 5.0), (1, 2.0, 7.0)]), 6.0);
    // Constraints no design within the bounds meets: SLSQP searched and said "found no design
    // meeting the constraints", naming neither the file nor the key.
    let strict = small_study(&dir, "strict.toml", "[constraints]\nmax_damper_force_1ms_n = 1.0", GOOD_ROAD);
    fails_with(
        &ridelab(&["study", "--study", s(&strict), "--out", s(&out)]),
        &["strict.toml", "constraints.max_damper_force_1ms_n", "no design within the bounds"],
    );
    fails_with(
        &ridelab(&["optimise", "quarter", "--min-travel-to-bump-m", "0.5", "--out", s(&out)]),
        &["--min-travel-to-bump-m: constraints.min_travel_to_bump_m: no design within the bounds"],
    );
    // A dangling symlink as --out said "File exists".
    let dangling = dir.join("dangling");
    std::os::unix::fs::symlink(dir.join("nowhere"), &dangling).unwrap();
    fails_with(
        &ridelab(&["optimise", "quarter", "--no-recording", "--out", s(&dangling)]),
        &["dangling", "out", "symbolic link to nothing"],
    );
    // `fit-damper D.csv --out D.csv` overwrote its input; a NUL byte in a CSV was invisible.
    let csv = dir.join("d.csv");
    let data = "v_m_s,f_n\n-0.5,-900\n-0.1,-200\n0.1,250\n0.5,1100\n1.0,2500\n";
    std::fs::write(&csv, data).unwrap();
    fails_with(&ridelab(&["fit-damper", s(&csv), "--out", s(&csv)]), &["d.csv", "out", "is the input data file"]);
    assert_eq!(std::fs::read_to_string(&csv).unwrap(), data, "the input is untouched");
    std::fs::write(&csv, "v_m_s,f_n\n0.1,2\x005\n").unwrap();
    fails_with(
        &ridelab(&["fit-damper", s(&csv), "--out", s(&dir.join("f.toml"))]),
        &["d.csv", "line 2: f_n", "\"2\\05\" is not a number"],
    );
}

#[test]
fn a_speed_programme_longer_than_its_road_says_so() {
    // Issue 18 item 12: a stop at 0.01 m/s^2 (inside the documented range) and a fishhook at 150
    // mph ended with "left the road surface at x = <road end>", naming no cause. The stop is now
    // checked against the road when the file is read (v^2 / 2a after `stop_after_m`); a run that
    // reaches the road's end says so, at what speed, and what to look at.
    let dir = scratch("hostile", "road-end");
    let m = manoeuvres_in(&dir);
    let slow = edited_copy(
        &m,
        "manoeuvres/iso3888-1.toml",
        "slow.toml",
        "stop_after_m = 330.0",
        "stop_after_m = 330.0\nstop_decel_m_s2 = 0.01",
    );
    fails_with(
        &ridelab(&["check", s(&slow)]),
        &["slow.toml", "speed.stop_decel_m_s2", "needs 25031 m of road", "the road is 420 m (road.length_m)"],
    );
    let fast = edited_copy(
        &m,
        "manoeuvres/fishhook.toml",
        "fast.toml",
        "speeds_mph = [35.0, 40.0, 45.0, 47.5, 50.0]",
        "speeds_mph = [150.0]",
    );
    fails_with(
        &ridelab(&["run", s(&fast), "--no-recording", "--out", s(&dir.join("o"))]),
        &["reached the end of the 240 m road still at", "road.length_m"],
    );
}

/// The small study S of issue 18 (one speed, `realisations = 1`, `duration_s = 3`, `grid_n = 3`)
/// in `dir/name`, on the shipped van, with `top` among its top-level keys and `roads` as its
/// `[[road]]` tables.
fn small_study(dir: &Path, name: &str, top: &str, roads: &str) -> PathBuf {
    let van = std::fs::canonicalize("vehicles/van.toml").unwrap();
    let text = format!(
        "name = \"S\"\nvehicle = {:?}\nrealisations = 1\nseed = 1\nduration_s = 3.0\ntransient_s = 1.0\ngrid_n = 3\n{top}\n{roads}\n[[speed]]\nkmh = 50.0\n",
        van.display().to_string()
    );
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

const GOOD_ROAD: &str = "[[road]]\nspectrum = { type = \"iso8608\", class = \"B\" }\n";

#[test]
fn every_road_of_a_study_is_checked_under_its_own_index() {
    // Only the first case's road used to be validated: a bad second one panicked in
    // Profile::synthesize (exit 101); a length of 1e12 m was blamed on `road.dx_m`.
    let dir = scratch("hostile", "roads");
    let out = dir.join("out");
    let cases: &[(&str, &str, &[&str])] = &[
        ("c.toml", "spectrum = { type = \"robson\", c = nan, waviness = 2.5 }", &["road[1].spectrum.c", "finite"]),
        (
            "gd.toml",
            "spectrum = { type = \"iso8608_value\", gd_n0_m3 = 0.0, waviness = 2.0 }",
            &["road[1].spectrum.gd_n0_m3", "> 0"],
        ),
        (
            "w.toml",
            "spectrum = { type = \"robson\", c = 250e-8, waviness = inf }",
            &["road[1].spectrum.waviness", "(0, 10]"],
        ),
        (
            "long.toml",
            "spectrum = { type = \"iso8608\", class = \"C\" }\nlength_m = 1e12",
            &["road[1].length_m", "limit of 20000000", "shorter road"],
        ),
        (
            "3e6.toml",
            "spectrum = { type = \"iso8608\", class = \"C\" }\nlength_m = 3e6",
            &["road[1].length_m", "150000001 samples"],
        ),
    ];
    for (name, road, needles) in cases {
        let f = small_study(&dir, name, "", &format!("{GOOD_ROAD}\n[[road]]\n{road}\n"));
        let r = ridelab(&["study", "--study", s(&f), "--out", s(&out)]);
        let mut needles = needles.to_vec();
        needles.push(name);
        fails_with(&r, &needles);
        assert!(!String::from_utf8_lossy(&r.stderr).contains("dx_m:"), "{name}: names a key the file does not set");
        assert!(!out.exists(), "{name}: nothing may be written");
    }
    // The first road under its index too, not as the problem's `road`.
    let f = small_study(&dir, "first.toml", "", &format!("{GOOD_ROAD}length_m = 1e12\n"));
    let r = ridelab(&["study", "--study", s(&f), "--out", s(&out)]);
    fails_with(&r, &["first.toml", "road[0].length_m"]);
    assert!(!out.exists());
}

#[test]
fn arrays_of_the_wrong_length_are_refused_not_cut() {
    // serde reads [f64; N] and (f64, f64) from the first N values and the TOML reader drops the
    // rest: `weights = [1, 1, 1, 5]` ran as [1, 1, 1].
    let dir = scratch("hostile", "arrays");
    let out = dir.join("out");
    for (name, top, key, reason) in [
        ("w4.toml", "weights = [1.0, 1.0, 1.0, 5.0]", "weights", "give 3 values, got 4"),
        ("w2.toml", "weights = [1.0, 1.0]", "weights", "give 3 values, got 2"),
        ("sb3.toml", "spring_bounds = [0.5, 2.0, 3.0]", "spring_bounds", "give 2 values, got 3"),
        ("db1.toml", "damper_bounds = [0.3]", "damper_bounds", "give 2 values, got 1"),
    ] {
        let f = small_study(&dir, name, top, GOOD_ROAD);
        fails_with(&ridelab(&["study", "--study", s(&f), "--out", s(&out)]), &[name, key, reason]);
        assert!(!out.exists(), "{name}: nothing may be written");
    }
    // The arrays that are right still read.
    let ok = small_study(&dir, "ok.toml", "weights = [1.0, 1.0, 0.0]\nspring_bounds = [0.5, 2.0]", GOOD_ROAD);
    let study = ridelab::seed::study_file::Study::load(&ok, None).unwrap();
    assert_eq!((study.spec.weights, study.spec.spring_bounds), ([1.0, 1.0, 0.0], (0.5, 2.0)));
    let v = vehicles_in(&dir);
    for (name, from, to, key, reason) in [
        (
            "abs3.toml",
            "abs_slip_band = [0.08, 0.18]",
            "abs_slip_band = [0.08, 0.18, 0.5]",
            "full_vehicle.brake_control.abs_slip_band",
            "give 2 values, got 3",
        ),
        (
            "inertia4.toml",
            "payload_inertia_kg_m2 = [85.1, 199.4, 266.3]",
            "payload_inertia_kg_m2 = [85.1, 199.4, 266.3, 1e9]",
            "load_case[1].payload_inertia_kg_m2",
            "give 3 values, got 4",
        ),
    ] {
        let p = edited_copy(&v, "vehicles/van.toml", name, from, to);
        fails_with(&ridelab(&["inspect", "--vehicle", s(&p)]), &[name, key, reason]);
    }
}

#[test]
fn a_payload_the_statics_cannot_carry_is_refused_naming_its_key() {
    let dir = scratch("hostile", "payload");
    let v = vehicles_in(&dir);
    // An inertia no payload inside the body can have (it printed "pitch NaN Hz").
    let huge = edited_copy(
        &v,
        "vehicles/van.toml",
        "huge.toml",
        "payload_inertia_kg_m2 = [85.1, 199.4, 266.3]",
        "payload_inertia_kg_m2 = [85.1, 1e30, 266.3]",
    );
    fails_with(
        &ridelab(&["inspect", "--vehicle", s(&huge), "--load-case", "half payload"]),
        &["huge.toml", "load_case[1].payload_inertia_kg_m2", "Iyy = 1000000000000000000000000000000", "m d^2"],
    );
    // The bound by hand: 480.55 kg, d^2 = 4.569^2 + 1.844^2 + (2 x 0.8045)^2 = 26.851... m^2.
    let d2: f64 = 4.569f64.powi(2) + 1.844f64.powi(2) + (2.0 * 0.8045f64).powi(2);
    let bound = format!("{:.1} kg m^2", 480.55 * d2);
    let over = edited_copy(
        &v,
        "vehicles/van.toml",
        "over.toml",
        "payload_inertia_kg_m2 = [85.1, 199.4, 266.3]",
        &format!("payload_inertia_kg_m2 = [85.1, {}, {}]", 480.55 * d2 * 1.01, 480.55 * d2),
    );
    fails_with(&ridelab(&["inspect", "--vehicle", s(&over), "--load-case", "half payload"]), &["over.toml", &bound]);
    // Moments no body has: I_zz above I_xx + I_yy.
    let triangle = edited_copy(
        &v,
        "vehicles/van.toml",
        "triangle.toml",
        "payload_inertia_kg_m2 = [85.1, 199.4, 266.3]",
        "payload_inertia_kg_m2 = [10.0, 10.0, 30.0]",
    );
    fails_with(
        &ridelab(&["inspect", "--vehicle", s(&triangle), "--load-case", "half payload"]),
        &["triangle.toml", "load_case[1].payload_inertia_kg_m2", "sum of the other two"],
    );
    // 5 t on a van without ratings or bump stops, with linear springs: behind the rear axle it
    // lifts the front axle (it printed negative loads, "inf mm" and "NaN Hz" with exit 0).
    let text = std::fs::read_to_string("vehicles/van.toml").unwrap();
    let cut = |t: &str, from: &str, to: &str| {
        let (a, b) = (t.find(from).unwrap(), t.find(to).unwrap());
        format!("{}{}", &t[..a], &t[b..])
    };
    let mut t = cut(&text, "[ratings]", "# Load cases");
    t = cut(&t, "[front.bump_stop]", "[front.rebound_stop]");
    t = cut(&t, "[rear.bump_stop]", "[rear.rebound_stop]");
    let t = t
        .replace(
            "type = \"table\"\ncompression_m = [0.0, 0.05, 0.10, 0.15, 0.20]\nforce_n = [0.0, 1955.0, 3910.0, 6660.0, 10660.0]",
            "type = \"linear\"\nrate_n_per_m = 39100.0",
        )
        .replace("payload_kg = 886.1", "payload_kg = 5000.0");
    assert!(!t.contains("bump_stop]") && !t.contains("[ratings]") && t.contains("payload_kg = 5000.0"));
    let tipped = v.join("tipped.toml");
    std::fs::write(&tipped, t.replace("payload_x_m = 1.4815", "payload_x_m = 3.5")).unwrap();
    fails_with(
        &ridelab(&["inspect", "--vehicle", s(&tipped), "--load-case", "full payload"]),
        &["tipped.toml", "load_case[2].payload_x_m", "leaves the front axle a sprung load of -", "tips"],
    );
    // Between the axles it stands on its springs, 292 mm below the design position at the
    // front: on the URDF's hard travel limits (upper 110 mm front, 120 mm rear), where the rapier
    // model's wheel loads had nothing to do with the statics.
    let heavy = v.join("heavy.toml");
    std::fs::write(&heavy, &t).unwrap();
    fails_with(
        &ridelab(&["inspect", "--vehicle", s(&heavy), "--load-case", "full payload"]),
        &["heavy.toml", "load_case[2].payload_kg", "hard travel limit", "front_left_suspension: upper = 110 mm"],
    );
    // 1 t stays within them; a strut without a bump stop says so, not "inf mm".
    let tonne = v.join("tonne.toml");
    std::fs::write(&tonne, t.replace("payload_kg = 5000.0", "payload_kg = 1000.0")).unwrap();
    let o = ridelab_ok(&["inspect", "--vehicle", s(&tonne), "--load-case", "full payload"]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("travel to bump stop       front none (no bump stop)"), "{text}");
    assert!(!text.contains("inf") && !text.contains("NaN"), "{text}");
}

#[test]
fn comfort_below_the_sample_rate_of_the_weighting_band_is_refused() {
    // 1e300 s steps printed a_w 0 and "not uncomfortable".
    let dir = scratch("hostile", "rate");
    let write = |name: &str, dt: f64| {
        let rows: String = (0..64).map(|i| format!("{:e},{}\n", i as f64 * dt, (i as f64 * 0.7).sin())).collect();
        let p = dir.join(name);
        std::fs::write(&p, format!("t_s,a_m_s2\n{rows}")).unwrap();
        p
    };
    let slow = write("slow.csv", 1e300);
    fails_with(&ridelab(&["comfort", s(&slow)]), &["slow.csv", "t_s", "below the 160 Hz", "0.5 to 80 Hz"]);
    // 100 Hz sees only the band up to 50 Hz: refused for Wk and Wd, enough for Wf (0.1-0.5 Hz).
    let hundred = write("hundred.csv", 0.01);
    fails_with(&ridelab(&["comfort", s(&hundred), "--weighting", "wd"]), &["hundred.csv", "t_s", "160 Hz"]);
    ridelab_ok(&["comfort", s(&hundred), "--weighting", "wf"]);
    let half = write("half.csv", 4.0);
    fails_with(&ridelab(&["comfort", s(&half), "--weighting", "wf"]), &["half.csv", "t_s", "below the 1 Hz"]);
    // Exactly twice the top of the band is enough.
    ridelab_ok(&["comfort", s(&write("ok.csv", 1.0 / 160.0)), "--weighting", "wk"]);
}

#[test]
fn absurd_tir_values_are_refused_with_the_file_and_key() {
    let text = std::fs::read_to_string("vehicles/tyres/van-pacejka2006.tir").unwrap();
    let edit = |key: &str, value: &str| -> String {
        text.lines()
            .map(|l| {
                if l.split('=').next().is_some_and(|k| k.trim() == key) {
                    format!("{key} = {value}\n")
                } else {
                    format!("{l}\n")
                }
            })
            .collect()
    };
    for (key, value, needles) in [
        ("LMUY", "1e6", &["SCALING_COEFFICIENTS.LMUY", "[0.001, 1000]"][..]),
        ("LFZO", "1e-9", &["SCALING_COEFFICIENTS.LFZO", "[0.001, 1000]"]),
        ("LKX", "1e-300", &["SCALING_COEFFICIENTS.LKX", "[0.001, 1000]"]),
        ("LHX", "-1", &["SCALING_COEFFICIENTS.LHX", "0 (its term off)"]),
        ("PKY1", "-1e308", &["LATERAL_COEFFICIENTS.PKY1", "[0.1, 1000]"]),
        ("PKY1", "-1e4", &["LATERAL_COEFFICIENTS.PKY1", "[0.1, 1000]"]),
        ("PKX1", "1e5", &["LONGITUDINAL_COEFFICIENTS.PKX1", "[0.1, 1000]"]),
        ("PDX1", "300", &["LONGITUDINAL_COEFFICIENTS.PDX1", "[0.05, 5]"]),
        ("PDY1", "0", &["LATERAL_COEFFICIENTS.PDY1", "[0.05, 5]"]),
        ("PCY1", "3", &["LATERAL_COEFFICIENTS.PCY1", "(0, 2]"]),
    ] {
        let edited = edit(key, value);
        assert_ne!(edited, text, "{key} edited");
        let e = ridelab::verification::tyre::parse_tir(Path::new("absurd.tir"), &edited).unwrap_err().to_string();
        assert!(e.starts_with("absurd.tir: ") && !e.contains('\n'), "{key} = {value}: {e}");
        for n in needles {
            assert!(e.contains(n), "{key} = {value}: `{n}` missing from {e}");
        }
    }
    // Zero still switches a term off, and every shipped file is accepted.
    ridelab::verification::tyre::parse_tir(Path::new("lhx0.tir"), &edit("LHX", "0")).unwrap();
    for f in ["vehicles/tyres/van-pacejka2006.tir", "vehicles/tyres/commonroad.tir", "vehicles/tyres/205-60R15.tir"] {
        ridelab::verification::tyre::read_tir(Path::new(f)).unwrap();
    }
    // End to end: the vehicle's check names the .tir file.
    let dir = scratch("hostile", "tir");
    let v = vehicles_in(&dir);
    std::fs::write(v.join("tyres/van-pacejka2006.tir"), edit("LMUY", "1e6")).unwrap();
    fails_with(
        &ridelab(&["check", "manoeuvres/ride.toml", "--vehicle", s(&v.join("van.toml"))]),
        &["van-pacejka2006.tir", "SCALING_COEFFICIENTS.LMUY"],
    );
}
