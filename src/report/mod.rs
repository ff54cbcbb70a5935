//! Writers and sinks: everything ridelab writes goes through here. Run outputs and the run
//! sink ([`run`]), one axle's optimisation ([`optimise`]), the study ([`study`]), the full-vehicle
//! map of the lumped optimum ([`transfer`]), the verification report ([`verify`]), `check`'s
//! table and JUnit ([`check`]), `inspect`'s text ([`inspect`]), the tyre test rig's CSV, summary
//! and figures ([`tyre`]), SVG figures ([`plot`]) and Rerun recordings ([`recording`]); and every
//! result's text for the terminal, which the command line prints. Nothing below imports this
//! module.

pub mod check;
pub mod inspect;
pub mod optimise;
pub mod plot;
pub mod recording;
pub mod run;
pub mod study;
pub mod transfer;
pub mod tyre;
pub mod verify;
