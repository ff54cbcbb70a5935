//! ridelab: optimisation of nonlinear suspension characteristics on lumped quarter- and half-car
//! models (Özcan, Sönmez, Güvenç 2013, "the seed") and their verification in a full-vehicle
//! simulation on rapier3d.
//!
//! # Crate map
//!
//! | module | holds |
//! |---|---|
//! | [`foundation`] | what both halves share |
//! | [`foundation::characteristic`] | spring, damper and stop force laws; seed eq 15 (scaling), eq 16 (exponential damper) |
//! | [`foundation::curves`] | `optimised.toml` and the [`foundation::curves::Design`] value (scales per axle): the hand-off from the seed half to the verification |
//! | [`foundation::objective`] | the seed's objective for both halves: the index set, which model counts which index, eqs 21-22, the default bounds |
//! | [`foundation::statistics`] | Student-t intervals, paired differences, spreads, the dynamic load coefficient (Cebon 1999) |
//! | [`foundation::road`] | ISO 8608 and Robson spectra (eq 17), synthesis (eqs 18-20); the [`foundation::road::Terrain`] seam and its height-field surface |
//! | [`foundation::signal`] | Welch PSD; [`foundation::signal::iso2631`]: ISO 2631-1 weightings and comfort |
//! | [`foundation::vehicle`] | the vehicle file: schema, load cases, full-vehicle section, ESC; [`foundation::vehicle::mass`]: the lever rule and the parallel-axis theorem |
//! | [`foundation::error`], [`foundation::io`], [`foundation::progress`] | one-line errors, TOML/CSV, staged outputs, progress bars |
//! | [`seed`] | the seed's lumped method |
//! | [`seed::lumped`] | quarter car (eqs 1-2), half car with antiroll bar (eqs 3-8) |
//! | [`seed::problem`], [`seed::objective`] | the optimisation problem; the indices from the lumped models over operating cases and road realisations |
//! | [`seed::optimise`], [`seed::study`] | SLSQP, the brute-force grid, the front + rear chain |
//! | [`seed::study_file`], [`seed::robust`] | study files (roads x speeds x loads, common random roads); intervals, paired improvements, Pareto fronts |
//! | [`verification`] | the full vehicle (seed section 5.3) |
//! | [`verification::full_vehicle`] | the vehicle, its URDF structure and tyre model loaded once and shared by every run |
//! | [`verification::sim`] | the rapier3d multibody, its step as subsystem phases (suspension, brakes with ABS/EBD, ESC, driveline, tyres' contact kinematics, aero) |
//! | [`verification::tyre`] | the [`verification::tyre::TyreModel`] seam; Magic Formula PAC2002, `.tir` files |
//! | [`verification::manoeuvre`] | manoeuvre files -> validated [`verification::manoeuvre::Plan`]; ISO 3888-1/-2 courses; the `Driver` seam; the closed-loop run |
//! | [`verification::metrics`] | run metrics; ISO 7401, FMVSS 126, ISO 4138; verdicts |
//! | [`verification::procedure`] | SIS (delta_0.3g), FMVSS 126 series, ISO 3888 and fishhook speed searches, default-vs-optimised comparison, straight rides and the full-vehicle map of the lumped optimum |
//! | [`verification::structure`], [`verification::linear`], [`verification::inspect`] | the URDF structure; the 7-DOF ride and single-track models; statics and ride modes |
//! | [`report`] | every writer and sink: CSV, SVG, TOML, JSON, `report.md`, JUnit, Rerun recordings, the terminal's text |
//! | [`pipeline`] | one function per command, composing the halves and the report |
//!
//! docs/architecture.md has the same map with a "where to add X" table.
//!
//! # Rules
//!
//! - Data flows one way: vehicle + road + manoeuvre -> simulation -> telemetry -> metrics ->
//!   outputs. Imports follow it: `foundation <- {seed, verification} <- report <- pipeline <-
//!   cli` (the binary). No import circles.
//! - The seed half and the verification half never import each other: they meet in
//!   [`foundation`]: the curves and design ([`foundation::curves`]), the objective both score
//!   with ([`foundation::objective`]), the vehicle file, the roads and statistics.
//! - The full vehicle meets its subsystems at three seams, as Chrono::Vehicle does: the road
//!   ([`foundation::road::Terrain`]), the tyre's force law ([`verification::tyre::TyreModel`]) and
//!   the driver ([`verification::manoeuvre::Driver`]); the simulation step names no concrete
//!   tyre or road.
//! - A manoeuvre file becomes a validated `Plan` (single run, amplitude series, speed search) once,
//!   at load time; amplitudes that depend on an SIS run are resolved before the run starts, so one
//!   closed-loop run knows nothing of SIS files.
//! - A run's result is a value (course, road, telemetry, metrics, ending as an enum) handed to
//!   sinks ([`verification::procedure::RunSink`]) that write or record it; procedures never write
//!   or print.
//! - SI units inside; conversions only at the edges (files, plots, reports).
//! - A validator names the key, never the file ([`foundation::error::Error::Invalid`]); the
//!   function that read the file adds it once ([`foundation::error::InFile::in_file`]).
//! - The library names a command-line value by its key, never by its flag
//!   ([`foundation::error::Error::argument`]); the binary maps keys to flags in one place.
//!
//! `tests/suite/architecture.rs` holds these rules (imports, flags, file sizes, seams).

#![warn(missing_docs)]

pub mod foundation;
pub mod pipeline;
pub mod report;
pub mod seed;
pub mod verification;

pub use foundation::error::{Error, Result};
