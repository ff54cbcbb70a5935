//! Manoeuvres (`manoeuvres/*.toml`): the file's schema ([`spec`]) and its checks ([`validate`]),
//! the [`Plan`] a checked file asks for ([`plan`]), the course and road built for a vehicle
//! ([`course`]), the driver's parts ([`driver`]), the driver as one value ([`test_driver`]) and
//! one closed-loop run ([`run`]). Procedures made of
//! several runs (SIS, FMVSS 126 series, ISO 3888 entry-speed search, NHTSA fishhook tip-up series) live in
//! `verification::procedure`.

pub mod course;
pub mod driver;
pub mod plan;
pub mod run;
pub mod spec;
pub mod test_driver;
pub mod validate;

pub use course::{Cone, ConeEdge, ConeStation, Course};
pub use plan::{AmplitudeSource, Manoeuvre, Plan, SearchGoal, SteeringAmplitude};
pub use run::{Ending, OFF_ROAD_MARGIN_M, Run, RunSetup, Telemetry, closed_loop, closed_loop_on, drive};
pub use spec::*;
pub use test_driver::{Driver, TestDriver};
