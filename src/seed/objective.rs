//! The seed's performance indices and objective (eqs 21-22): for a design (spring and damper
//! scales of one axle), the lumped model's ride over the road gives the Wk-weighted body
//! acceleration a_w (ISO 2631-1), the tyre-force range and (half car) the roll RMS, normalised by
//! the base design's and weighted into one objective, with the stroke and tyre-contact
//! constraints.

use crate::foundation::characteristic::Scales;
use crate::foundation::error::{Error, Result};
use crate::foundation::road::{Profile, RoadSpec, Spectrum};
use crate::foundation::signal::iso2631::{FrequencyWeighter, Weighting};
use crate::foundation::vehicle::{AxlePosition, GRAVITY_M_S2, Vehicle};
use crate::seed::lumped::{HalfCar, Integrator, LumpedModel, QuarterCar, RideResponse, RideSample, RoadInput};
use serde::{Deserialize, Serialize};

/// Longest simulated record of one objective evaluation (s).
pub const MAX_DURATION_S: f64 = 1000.0;

/// Which lumped model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Model {
    /// Quarter car (eqs 1-2), indices I1, I2 (eq 21).
    Quarter,
    /// Half car (eqs 3-8), indices I1, I2, I3 (eq 22).
    Half,
}

impl Model {
    /// `quarter` or `half`.
    pub fn name(self) -> &'static str {
        match self {
            Model::Quarter => "quarter",
            Model::Half => "half",
        }
    }

    /// The axle the seed optimises with this model: front (independent) for the quarter car,
    /// rear (solid axle) for the half car.
    pub fn default_axle(self) -> AxlePosition {
        match self {
            Model::Quarter => AxlePosition::Front,
            Model::Half => AxlePosition::Rear,
        }
    }
}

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
            normalise: true,
            spring_bounds: (0.5, 2.0),
            damper_bounds: (0.3, 3.0),
            constraints: Constraints::default(),
        }
    }

    /// Checks the problem; `origin` names where it came from (a file or `command line`).
    pub fn validate(&self, origin: &std::path::Path) -> Result<()> {
        use crate::foundation::error::check_range;
        check_range(origin, "duration_s", self.duration_s, 1.0, MAX_DURATION_S)?;
        check_range(origin, "speed_m_s", self.speed_m_s, 0.1, 100.0)?;
        check_range(origin, "dt_s", self.dt_s, 1e-5, 2e-3)?;
        self.road.validate(origin, "road")?;
        check_range(origin, "transient_s", self.transient_s, 0.0, self.duration_s * 0.9)?;
        for (i, w) in self.weights.iter().enumerate() {
            check_range(origin, &format!("weights[{i}]"), *w, 0.0, 1e9)?;
        }
        if self.weights.iter().all(|w| *w == 0.0) {
            return Err(Error::input(origin, "weights", "are all 0: every design would have the objective 0"));
        }
        for (key, (lo, hi)) in [("spring_bounds", self.spring_bounds), ("damper_bounds", self.damper_bounds)] {
            check_range(origin, key, lo, 1e-3, 100.0)?;
            check_range(origin, key, hi, 1e-3, 100.0)?;
            if lo >= 1.0 || hi <= 1.0 {
                return Err(Error::input(origin, key, format!("[{lo}, {hi}] must contain the base design 1.0")));
            }
        }
        let road_needed = self.speed_m_s * self.duration_s;
        if road_needed > self.road.length_m {
            return Err(Error::input(
                origin,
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

/// Performance indices of one design.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Indices {
    /// I1: RMS of the ISO 2631-1 Wk-weighted body acceleration (m/s^2).
    pub body_accel_wrms_m_s2: f64,
    /// I2: tyre-force range max - min (N) (eq 21); for the half car the mean of the two wheels.
    pub tyre_force_range_n: f64,
    /// I3: RMS body roll angle (rad) (eq 22); 0 for the quarter car.
    pub roll_rms_rad: f64,
}

/// One objective evaluation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Evaluation {
    /// The design.
    pub scales: Scales,
    /// Its indices.
    pub indices: Indices,
    /// Objective I = sum w_i I_i (normalised if asked).
    pub objective: f64,
    /// Constraint values g_i (feasible when all <= 0).
    pub constraint_violation: f64,
    /// Why the design could not be evaluated; `None` when it was. A failed design is infeasible,
    /// its indices are NaN and its objective [`FAILED_OBJECTIVE`], so SLSQP steers away.
    pub failure: Option<Failure>,
}

/// Why a design could not be evaluated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Failure {
    /// The lumped model's state left finite values.
    NotSimulable,
}

impl Failure {
    /// The reason in words, with its likely causes.
    pub fn reason(self) -> &'static str {
        match self {
            Failure::NotSimulable => {
                "not simulable: the model's state became non-finite (a spring too soft for its load, or a time step too large for the tyre stiffness)"
            }
        }
    }
}

/// The objective reported to SLSQP for a design that could not be evaluated: far above any
/// normalised objective (the base design's is the sum of the weights).
pub const FAILED_OBJECTIVE: f64 = 1e6;

impl Evaluation {
    /// Meets every constraint (to 1e-9) and could be evaluated.
    pub fn is_feasible(&self) -> bool {
        self.failure.is_none() && self.constraint_violation <= 1e-9
    }
}

/// Per-thread scratch space: the frequency weighter.
pub struct Workspace {
    weighter: FrequencyWeighter,
}

/// The objective of a [`Problem`] on one vehicle, with the road sampled once.
pub struct Objective {
    /// The problem.
    pub problem: Problem,
    vehicle: Vehicle,
    road: RoadInput,
    skip: usize,
    /// Indices of the base design, used for normalisation.
    pub base: Indices,
}

impl Objective {
    /// Builds the objective: synthesises the road and evaluates the base design.
    pub fn new(vehicle: &Vehicle, problem: Problem) -> Result<Objective> {
        problem.validate(std::path::Path::new("problem"))?;
        let profile = Profile::synthesize(&problem.road);
        Self::with_profile(vehicle, problem, &profile)
    }

    /// Builds the objective on a given road profile.
    pub fn with_profile(vehicle: &Vehicle, problem: Problem, profile: &Profile) -> Result<Objective> {
        let road = RoadInput::new(profile, problem.speed_m_s, problem.dt_s, problem.duration_s, 0.0);
        let skip = (problem.transient_s / problem.dt_s).round() as usize;
        let mut obj = Objective {
            problem,
            vehicle: vehicle.clone(),
            road,
            skip,
            base: Indices { body_accel_wrms_m_s2: 1.0, tyre_force_range_n: 1.0, roll_rms_rad: 1.0 },
        };
        let mut ws = obj.workspace();
        let base = obj.indices(Scales::default(), &mut ws);
        for (name, v) in
            [("body acceleration", base.body_accel_wrms_m_s2), ("tyre force range", base.tyre_force_range_n)]
        {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::numerical(
                    "base design",
                    format!(
                        "{name} index is {v}: the model cannot run the vehicle's own curves; check the spring (its static compression under the corner load) and dt_s ({} s) against the tyre's wheel-hop frequency",
                        obj.problem.dt_s
                    ),
                ));
            }
        }
        if obj.problem.model == Model::Half && base.roll_rms_rad.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater)
        {
            return Err(Error::numerical("base design", "roll index is zero: identical left and right tracks?"));
        }
        obj.base = base;
        Ok(obj)
    }

    /// Fresh scratch space for one thread.
    pub fn workspace(&self) -> Workspace {
        let n = self.road.steps - self.skip;
        Workspace { weighter: FrequencyWeighter::new(Weighting::Wk, n, 1.0 / self.problem.dt_s) }
    }

    /// Runs the lumped model for `scales`, keeping every output history.
    pub fn response(&self, scales: Scales) -> RideResponse {
        let (axle, integrator) = (self.problem.axle, self.problem.integrator);
        match self.problem.model {
            Model::Quarter => {
                QuarterCar::from_vehicle(&self.vehicle, axle).with_scales(scales).simulate(&self.road, integrator)
            }
            Model::Half => {
                HalfCar::from_vehicle(&self.vehicle, axle).with_scales(scales).simulate(&self.road, integrator)
            }
        }
    }

    /// The indices of `scales` (seed section 4: time-domain run, transient dropped, Wk weighting
    /// in the frequency domain).
    pub fn indices(&self, scales: Scales, ws: &mut Workspace) -> Indices {
        let [i] = self.indices_batch([scales], ws);
        i
    }

    /// The indices of `B` designs run in lockstep.
    fn indices_batch<const B: usize>(&self, scales: [Scales; B], ws: &mut Workspace) -> [Indices; B] {
        match self.problem.model {
            Model::Quarter => self.streamed_indices::<QuarterCar, 1, B>(scales, ws),
            Model::Half => self.streamed_indices::<HalfCar, 2, B>(scales, ws),
        }
    }

    /// The indices of `B` designs of model `M`: the run streams into [`IndexAccumulator`]s, so
    /// nothing but the body acceleration (needed whole for the weighting) is stored.
    fn streamed_indices<M: LumpedModel<W>, const W: usize, const B: usize>(
        &self,
        scales: [Scales; B],
        ws: &mut Workspace,
    ) -> [Indices; B] {
        let skip = self.skip;
        let base = M::from_vehicle(&self.vehicle, self.problem.axle);
        let models: [M; B] = std::array::from_fn(|b| base.with_scales(scales[b]));
        let mut acc: [IndexAccumulator<W>; B] = std::array::from_fn(|_| IndexAccumulator::new(self.road.steps - skip));
        M::run_batch::<B>(std::array::from_fn(|b| &models[b]), &self.road, self.problem.integrator, |i, s| {
            if i >= skip {
                for b in 0..B {
                    acc[b].add(&s[b]);
                }
            }
        });
        acc.map(|a| a.indices(ws))
    }

    /// Objective value of indices: eq 21 (quarter) or eq 22 (half), normalised if asked.
    pub fn combine(&self, i: &Indices) -> f64 {
        let w = self.problem.weights;
        let (n1, n2, n3) = if self.problem.normalise {
            (self.base.body_accel_wrms_m_s2, self.base.tyre_force_range_n, self.base.roll_rms_rad)
        } else {
            (1.0, 1.0, 1.0)
        };
        let mut obj = w[0] * i.body_accel_wrms_m_s2 / n1 + w[1] * i.tyre_force_range_n / n2;
        if self.problem.model == Model::Half {
            obj += w[2] * i.roll_rms_rad / n3;
        }
        obj
    }

    /// Constraint functions g(scales) <= 0 of the manufacturability limits.
    pub fn constraints(&self, scales: Scales) -> Vec<f64> {
        let c = &self.problem.constraints;
        let axle = self.vehicle.axle(self.problem.axle);
        let strut = axle.strut.with_scales(scales);
        let mut g = Vec::new();
        if let Some(min) = c.min_travel_to_bump_m {
            let load = 0.5 * axle.sprung_mass_kg * GRAVITY_M_S2;
            g.push(min - strut.travel_to_bump_m(load));
        }
        if let Some(min) = c.min_damper_force_1ms_n {
            g.push((min - strut.damper_force_n(1.0)) / min.abs().max(1.0));
        }
        if let Some(max) = c.max_damper_force_1ms_n {
            g.push((strut.damper_force_n(1.0) - max) / max.abs().max(1.0));
        }
        g
    }

    /// Evaluates one design.
    pub fn evaluate(&self, scales: Scales, ws: &mut Workspace) -> Evaluation {
        self.evaluate_many(&[scales], ws)[0]
    }

    /// Evaluates designs in lockstep batches of up to [`BATCH`]; results equal single
    /// evaluations bit for bit.
    pub fn evaluate_many(&self, designs: &[Scales], ws: &mut Workspace) -> Vec<Evaluation> {
        let mut out = Vec::with_capacity(designs.len());
        for chunk in designs.chunks(BATCH) {
            macro_rules! run {
                ($b:literal) => {{
                    let batch: [Scales; $b] = std::array::from_fn(|b| chunk[b]);
                    for (&scales, indices) in batch.iter().zip(self.indices_batch(batch, ws)) {
                        let violation = self.constraints(scales).into_iter().fold(0.0f64, f64::max);
                        let i = &indices;
                        let finite = [i.body_accel_wrms_m_s2, i.tyre_force_range_n, i.roll_rms_rad]
                            .iter()
                            .all(|x| x.is_finite());
                        let (objective, failure) = if finite {
                            (self.combine(&indices), None)
                        } else {
                            let nan = Indices {
                                body_accel_wrms_m_s2: f64::NAN,
                                tyre_force_range_n: f64::NAN,
                                roll_rms_rad: f64::NAN,
                            };
                            out.push(Evaluation {
                                scales,
                                indices: nan,
                                objective: FAILED_OBJECTIVE,
                                constraint_violation: violation,
                                failure: Some(Failure::NotSimulable),
                            });
                            continue;
                        };
                        out.push(Evaluation { scales, indices, objective, constraint_violation: violation, failure });
                    }
                }};
            }
            match chunk.len() {
                1 => run!(1),
                2 => run!(2),
                3 => run!(3),
                4 => run!(4),
                5 => run!(5),
                _ => unreachable!("chunks of at most BATCH = 5 designs"),
            }
        }
        out
    }
}

/// The indices of one design accumulated step by step after the transient: the body
/// acceleration record (weighted at the end), tyre-load extremes per wheel (eq 21) and the sum
/// of squared roll angles (eq 22).
struct IndexAccumulator<const W: usize> {
    body_accel_m_s2: Vec<f64>,
    tyre_min_n: [f64; W],
    tyre_max_n: [f64; W],
    roll_sq_sum: f64,
}

impl<const W: usize> IndexAccumulator<W> {
    fn new(n: usize) -> Self {
        IndexAccumulator {
            body_accel_m_s2: Vec::with_capacity(n),
            tyre_min_n: [f64::INFINITY; W],
            tyre_max_n: [f64::NEG_INFINITY; W],
            roll_sq_sum: 0.0,
        }
    }

    #[inline(always)]
    fn add(&mut self, s: &RideSample<W>) {
        self.body_accel_m_s2.push(s.body_accel_m_s2);
        for w in 0..W {
            // Plain comparisons (not f64::min/max, whose NaN rules cost a dozen instructions in
            // this hot loop); a NaN load shows up in the weighted RMS instead.
            let f = s.tyre_force_n[w];
            if f < self.tyre_min_n[w] {
                self.tyre_min_n[w] = f;
            }
            if f > self.tyre_max_n[w] {
                self.tyre_max_n[w] = f;
            }
        }
        if W > 1 {
            self.roll_sq_sum += s.roll_rad * s.roll_rad;
        }
    }

    fn indices(self, ws: &mut Workspace) -> Indices {
        let n = self.body_accel_m_s2.len();
        let range_sum: f64 = (0..W).map(|w| self.tyre_max_n[w] - self.tyre_min_n[w]).sum();
        Indices {
            body_accel_wrms_m_s2: ws.weighter.weighted_rms(&self.body_accel_m_s2),
            tyre_force_range_n: range_sum / W as f64,
            roll_rms_rad: if W > 1 && n > 0 { (self.roll_sq_sum / n as f64).sqrt() } else { 0.0 },
        }
    }
}

/// Most designs simulated together in lockstep: a point and its four central-difference probes.
pub const BATCH: usize = 5;
