//! Writers and sinks: everything ridelab writes goes through here. Run outputs and the run
//! sink ([`run`]), the seed half's outputs ([`study`]), the verification report ([`verify`]),
//! `check`'s table and JUnit ([`check`]), SVG figures ([`plot`]) and Rerun recordings
//! ([`recording`]). Nothing below imports this module.

pub mod check;
pub mod plot;
pub mod recording;
pub mod run;
pub mod study;
pub mod transfer;
pub mod verify;
