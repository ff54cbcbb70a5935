//! Shared by both halves.
pub mod characteristic;
pub mod curves;
pub mod error;
pub mod io;
pub mod objective;
pub mod progress;
pub mod road;
pub mod signal;
pub mod statistics;
pub mod vehicle;
