//! The optimisation problem of the seed's method (section 4): the lumped model and axle, the
//! road and speed, the integration, the weights of eqs 21-22, the design bounds and the
//! manufacturability constraints, with its checks.

use crate::foundation::error::{Error, Result};
use crate::foundation::objective::{DEFAULT_DAMPER_BOUNDS, DEFAULT_SPRING_BOUNDS, Model, ObjectiveRule, RoadHolding};
use crate::foundation::road::{RoadSpec, Spectrum};
use crate::foundation::vehicle::AxlePosition;
use crate::seed::lumped::Integrator;
use serde::{Deserialize, Serialize};

/// Longest simulated record of one objective evaluation (s).
pub const MAX_DURATION_S: f64 = 1000.0;

/// Manufacturability constraints (optional).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Constraints {
    /// Least travel (m) from the static position to bump-stop contact.
    pub min_travel_to_bump_m: Option<f64>,
    /// Least damper force (N) at 1 m/s extension.
    pub min_damper_force_1ms_n: Option<f64>,
    /// Largest damper force (N) at 1 m/s extension.
    pub max_damper_force_1ms_n: Option<f64>,
}

/// Everything that defines the optimisation problem.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Problem {
    /// Lumped model.
    pub model: Model,
    /// Axle whose curves are scaled.
    pub axle: AxlePosition,
    /// Road the model drives over.
    pub road: RoadSpec,
    /// Constant speed (m/s).
    pub speed_m_s: f64,
    /// Integration step (s).
    pub dt_s: f64,
    /// Time integrator (default Adams-Bashforth 4; `runge_kutta_4` as the cross-check).
    #[serde(default)]
    pub integrator: Integrator,
    /// Simulated time including the transient (s).
    pub duration_s: f64,
    /// Initial transient dropped from every index (s).
    pub transient_s: f64,
    /// Weights (w1, w2, w3) of eqs 21-22; w3 is ignored by the quarter car.
    pub weights: [f64; 3],
    /// The road-holding index weighted by w2: the seed's tyre-force range (default) or the
    /// dynamic load coefficient.
    #[serde(default)]
    pub road_holding: RoadHolding,
    /// Divide each index by its value for the base design (scales 1, 1).
    pub normalise: bool,
    /// Bounds on the spring scale.
    pub spring_bounds: (f64, f64),
    /// Bounds on the damper scale.
    pub damper_bounds: (f64, f64),
    /// Manufacturability constraints.
    #[serde(default)]
    pub constraints: Constraints,
}

impl Problem {
    /// ridelab's defaults for `model`: Robson road C = 250e-8, w = 2.5 (the seed's optimisation
    /// road), 20 m/s, fourth-order Adams-Bashforth at 1 kHz for 10 s with the first 1 s dropped, unit weights on indices
    /// normalised by the base design, spring scale in [0.5, 2] and damper scale in [0.3, 3].
    pub fn default_for(model: Model) -> Problem {
        Problem {
            model,
            axle: model.default_axle(),
            road: RoadSpec {
                spectrum: Spectrum::Robson { c: 250e-8, waviness: 2.5 },
                length_m: 250.0,
                dx_m: 0.02,
                seed: 7,
                n_min_cycle_per_m: 0.01,
                n_max_cycle_per_m: 10.0,
                disturbances: Vec::new(),
            },
            speed_m_s: 20.0,
            dt_s: 1e-3,
            integrator: Integrator::AdamsBashforth4,
            duration_s: 10.0,
            transient_s: 1.0,
            weights: [1.0, 1.0, 1.0],
            road_holding: RoadHolding::TyreForceRange,
            normalise: true,
            spring_bounds: DEFAULT_SPRING_BOUNDS,
            damper_bounds: DEFAULT_DAMPER_BOUNDS,
            constraints: Constraints::default(),
        }
    }

    /// The rule that scores one case (eqs 21-22) for this problem.
    pub fn rule(&self) -> ObjectiveRule {
        ObjectiveRule {
            model: self.model,
            weights: self.weights,
            road_holding: self.road_holding,
            normalise: self.normalise,
        }
    }

    /// Checks the problem; an error names the key ([`Error::Invalid`]): the study file's loader
    /// or the command line says where the value came from.
    pub fn validate(&self) -> Result<()> {
        use crate::foundation::error::check_range;
        check_range("duration_s", self.duration_s, 1.0, MAX_DURATION_S)?;
        check_range("speed_m_s", self.speed_m_s, 0.1, 100.0)?;
        check_range("dt_s", self.dt_s, 1e-5, 2e-3)?;
        self.road.validate("road")?;
        check_range("transient_s", self.transient_s, 0.0, self.duration_s * 0.9)?;
        for (i, w) in self.weights.iter().enumerate() {
            check_range(&format!("weights[{i}]"), *w, 0.0, 1e9)?;
        }
        if self.rule().terms().all(|(_, w)| w == 0.0) {
            return Err(Error::invalid(
                "weights",
                format!(
                    "are 0 on every index the {} car counts ({}): every design would have the objective 0",
                    self.model.name(),
                    self.rule().terms().map(|(i, _)| i.key()).collect::<Vec<_>>().join(", ")
                ),
            ));
        }
        for (key, (lo, hi)) in [("spring_bounds", self.spring_bounds), ("damper_bounds", self.damper_bounds)] {
            check_range(key, lo, 1e-3, 100.0)?;
            check_range(key, hi, 1e-3, 100.0)?;
            if lo >= 1.0 || hi <= 1.0 {
                return Err(Error::invalid(key, format!("[{lo}, {hi}] must contain the base design 1.0")));
            }
        }
        let road_needed = self.speed_m_s * self.duration_s;
        if road_needed > self.road.length_m {
            return Err(Error::invalid(
                "road.length_m",
                format!(
                    "{} m is shorter than the {road_needed} m driven in {} s at {} m/s",
                    self.road.length_m, self.duration_s, self.speed_m_s
                ),
            ));
        }
        Ok(())
    }
}
