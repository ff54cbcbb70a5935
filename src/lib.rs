//! ridelab: optimisation of nonlinear suspension characteristics on lumped quarter- and half-car
//! models (Özcan, Sönmez, Güvenç 2013) and their verification in a full-vehicle simulation.
pub mod foundation;
pub mod pipeline;
pub mod report;
pub mod seed;
pub mod verification;

pub use foundation::error::{Error, Result};
