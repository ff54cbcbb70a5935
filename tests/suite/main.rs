//! ridelab's integration tests, one test binary (one link of rapier and rerun instead of twenty).
//! Each module checks one subject against something independent of the code under test (an
//! analytic solution, a standard's formula, a conservation law, a hand computation, a byte
//! manifest). Run one module with `cargo test --release --test suite MODULE::`, e.g.
//! `cargo test --release --test suite tyre::`.
//!
//! Where a new test goes:
//!
//! | subject | module |
//! |---|---|
//! | layering, import rules, file sizes, flags outside the CLI | [`architecture`] |
//! | force laws, curve tables, eq 15-16 scaling | [`characteristic`] |
//! | ISO 2631-1 weightings and comfort | [`comfort`] |
//! | road synthesis (ISO 8608, Robson), PSDs, road files and terrains | [`road`] |
//! | lumped quarter and half car (eqs 1-8) | [`lumped`] |
//! | objective, SLSQP against the grid | [`optimise`] |
//! | study files, statistics, Pareto fronts | [`study`] |
//! | the seed-2013 study byte for byte | [`study_outputs`] |
//! | lumped optimum on the full vehicle (maps, one objective for both halves) | [`transfer`] |
//! | Magic Formula and other tyre models | [`tyre`] |
//! | the tyre test rig (`ridelab tyre`): sweeps, peaks, stiffnesses | [`tyre_rig`] |
//! | the seams: a second tyre model, a measured road, the driver value | [`seams`] |
//! | electronic stability control, FMVSS 126 with ESC | [`esc`] |
//! | the rapier full vehicle against statics, linear models, conservation | [`full_vehicle`] |
//! | vehicle load cases | [`load_case`] |
//! | brakes, ABS, EBD, standstill | [`brakes`] |
//! | driver inputs (sine with dwell, fishhook, pure pursuit) | [`driver`] |
//! | manoeuvre runs, courses, metrics | [`manoeuvre`] |
//! | Rerun recordings decoded | [`recording`] |
//! | the binary end to end, each command's happy path and bad flags | [`cli`] |
//! | `verify` in load cases, paired verdicts, the rollover headline | [`verify`] |
//! | hostile input found by hand | [`hostile`] |
//! | the mutation fuzzer over every parser | [`fuzz`] |
//!
//! Shared helpers (running the binary, scratch directories, the one-line error contract) are in
//! [`common`].

mod common;

mod architecture;
mod brakes;
mod characteristic;
mod cli;
mod comfort;
mod driver;
mod esc;
mod full_vehicle;
mod fuzz;
mod hostile;
mod load_case;
mod lumped;
mod manoeuvre;
mod optimise;
mod recording;
mod road;
mod seams;
mod study;
mod study_outputs;
mod transfer;
mod tyre;
mod tyre_rig;
mod verify;
