//! The seed's performance indices and objective (eqs 21-22): for a design (spring and damper
//! scales of one axle), the lumped model's ride over the road gives the Wk-weighted body
//! acceleration a_w (ISO 2631-1), the tyre-force range and (half car) the roll RMS, normalised by
//! the base design's and weighted into one objective, with the stroke and tyre-contact
//! constraints.

use crate::foundation::characteristic::Scales;
use crate::foundation::error::{Error, Result};
pub use crate::foundation::objective::{Combination, RoadHolding};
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
    /// Dynamic load coefficient (Cebon 1999): the standard deviation of the tyre load over the
    /// static tyre load (dimensionless); for the half car the mean of the two wheels.
    pub dynamic_load_coefficient: f64,
}

impl Indices {
    /// Every index 1 (the placeholder normalisation before the base design is known).
    pub const UNIT: Indices = Indices {
        body_accel_wrms_m_s2: 1.0,
        tyre_force_range_n: 1.0,
        roll_rms_rad: 1.0,
        dynamic_load_coefficient: 1.0,
    };
    /// Every index 0.
    pub const ZERO: Indices = Indices {
        body_accel_wrms_m_s2: 0.0,
        tyre_force_range_n: 0.0,
        roll_rms_rad: 0.0,
        dynamic_load_coefficient: 0.0,
    };
    /// Every index NaN (a design that could not be evaluated).
    pub const NAN: Indices = Indices {
        body_accel_wrms_m_s2: f64::NAN,
        tyre_force_range_n: f64::NAN,
        roll_rms_rad: f64::NAN,
        dynamic_load_coefficient: f64::NAN,
    };

    /// The road-holding index `choice` names.
    pub fn road_holding(&self, choice: RoadHolding) -> f64 {
        match choice {
            RoadHolding::TyreForceRange => self.tyre_force_range_n,
            RoadHolding::DynamicLoadCoefficient => self.dynamic_load_coefficient,
        }
    }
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

/// One operating case on one road realisation, as handed to [`Objective::from_cases`]: the
/// vehicle (with its load case applied), the road profile and the speed.
#[derive(Debug, Clone)]
pub struct CaseInput<'a> {
    /// Which operating case (index into the study's case list).
    pub case: usize,
    /// Which road realisation of it (0-based).
    pub realisation: usize,
    /// The case's weight in the weighted mean (> 0).
    pub weight: f64,
    /// The vehicle in the case's load.
    pub vehicle: Vehicle,
    /// The road realisation.
    pub profile: &'a Profile,
    /// Constant speed (m/s).
    pub speed_m_s: f64,
}

/// One case and realisation as the objective holds it: the model's road input sampled once
/// (common random numbers: every design drives over these same samples) and the base design's
/// indices on it.
struct CaseRoad {
    case: usize,
    realisation: usize,
    weight: f64,
    vehicle: Vehicle,
    road: RoadInput,
    base: Indices,
}

/// One design's indices and objective on one case and realisation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CaseEvaluation {
    /// Operating case.
    pub case: usize,
    /// Road realisation.
    pub realisation: usize,
    /// The case's weight.
    pub weight: f64,
    /// Raw indices.
    pub indices: Indices,
    /// The base design's raw indices on the same case and road.
    pub base: Indices,
    /// The case's objective (eq 21 or 22, normalised by `base` if the problem asks).
    pub objective: f64,
}

/// The objective of a [`Problem`] on one vehicle: the seed's single road, or a study's operating
/// cases each on its road realisations, every road sampled once.
pub struct Objective {
    /// The problem: model, axle, integration, weights, bounds and constraints; its road, speed
    /// and the vehicle's load are those of the first case.
    pub problem: Problem,
    cases: std::sync::Arc<Vec<CaseRoad>>,
    /// One case of each distinct vehicle (load), in case order: the constraints' loads.
    loads: std::sync::Arc<Vec<usize>>,
    combination: Combination,
    skip: usize,
    /// Indices of the base design (scales 1, 1), averaged over the cases with their weights.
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
        let speed_m_s = problem.speed_m_s;
        let case = CaseInput { case: 0, realisation: 0, weight: 1.0, vehicle: vehicle.clone(), profile, speed_m_s };
        Self::from_cases(problem, vec![case], Combination::WeightedMean)
    }

    /// Builds the objective over several cases and road realisations (all run for the problem's
    /// `duration_s` at its `dt_s`), each normalised by the base design on its own road; the base
    /// design is evaluated on every case, in parallel.
    pub fn from_cases(problem: Problem, cases: Vec<CaseInput>, combination: Combination) -> Result<Objective> {
        if cases.is_empty() {
            return Err(Error::numerical("objective", "no cases to evaluate"));
        }
        let skip = (problem.transient_s / problem.dt_s).round() as usize;
        let roads: Vec<CaseRoad> = cases
            .into_iter()
            .map(|c| CaseRoad {
                case: c.case,
                realisation: c.realisation,
                weight: c.weight,
                road: RoadInput::new(c.profile, c.speed_m_s, problem.dt_s, problem.duration_s, 0.0),
                vehicle: c.vehicle,
                base: Indices::UNIT,
            })
            .collect();
        let mut loads: Vec<usize> = Vec::new();
        for (i, c) in roads.iter().enumerate() {
            if !loads.iter().any(|&j| roads[j].vehicle == c.vehicle) {
                loads.push(i);
            }
        }
        let mut obj = Objective {
            problem,
            cases: std::sync::Arc::new(roads),
            loads: std::sync::Arc::new(loads),
            combination,
            skip,
            base: Indices::UNIT,
        };
        let bases = obj.case_indices(&[Scales::default()], None);
        for (c, base) in obj.cases.iter().zip(&bases) {
            let base = base[0];
            let which = if obj.cases.len() > 1 {
                format!(" (case {}, road realisation {})", c.case + 1, c.realisation + 1)
            } else {
                String::new()
            };
            for (name, v) in
                [("body acceleration", base.body_accel_wrms_m_s2), ("tyre force range", base.tyre_force_range_n)]
            {
                if !(v.is_finite() && v > 0.0) {
                    return Err(Error::numerical(
                        "base design",
                        format!(
                            "{name} index is {v}{which}: the model cannot run the vehicle's own curves; check the spring (its static compression under the corner load) and dt_s ({} s) against the tyre's wheel-hop frequency",
                            obj.problem.dt_s
                        ),
                    ));
                }
            }
            if obj.problem.model == Model::Half
                && base.roll_rms_rad.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater)
            {
                return Err(Error::numerical(
                    "base design",
                    format!("roll index is zero{which}: identical left and right tracks?"),
                ));
            }
        }
        let cases = std::sync::Arc::get_mut(&mut obj.cases).expect("not yet shared");
        for (c, base) in cases.iter_mut().zip(&bases) {
            c.base = base[0];
        }
        obj.base = obj.mean_indices(&bases.iter().map(|b| b[0]).collect::<Vec<_>>());
        Ok(obj)
    }

    /// The same objective with other index weights (w1, w2, w3): the roads and base designs are
    /// shared, not recomputed.
    pub fn with_weights(&self, weights: [f64; 3]) -> Objective {
        let mut problem = self.problem.clone();
        problem.weights = weights;
        Objective {
            problem,
            cases: self.cases.clone(),
            loads: self.loads.clone(),
            combination: self.combination,
            skip: self.skip,
            base: self.base,
        }
    }

    /// How the cases combine.
    pub fn combination(&self) -> Combination {
        self.combination
    }

    /// Number of case-realisation pairs.
    pub fn case_count(&self) -> usize {
        self.cases.len()
    }

    /// Fresh scratch space for one thread.
    pub fn workspace(&self) -> Workspace {
        let n = self.cases[0].road.steps - self.skip;
        Workspace { weighter: FrequencyWeighter::new(Weighting::Wk, n, 1.0 / self.problem.dt_s) }
    }

    /// Runs the lumped model for `scales` on the first case, keeping every output history.
    pub fn response(&self, scales: Scales) -> RideResponse {
        let (axle, integrator) = (self.problem.axle, self.problem.integrator);
        let case = &self.cases[0];
        match self.problem.model {
            Model::Quarter => {
                QuarterCar::from_vehicle(&case.vehicle, axle).with_scales(scales).simulate(&case.road, integrator)
            }
            Model::Half => {
                HalfCar::from_vehicle(&case.vehicle, axle).with_scales(scales).simulate(&case.road, integrator)
            }
        }
    }

    /// The indices of `scales` (seed section 4: time-domain run, transient dropped, Wk weighting
    /// in the frequency domain), averaged over the cases with their weights.
    pub fn indices(&self, scales: Scales, ws: &mut Workspace) -> Indices {
        let per_case = self.case_indices(&[scales], Some(ws));
        self.mean_indices(&per_case.iter().map(|c| c[0]).collect::<Vec<_>>())
    }

    /// The indices of every design on every case: `[case][design]`. One case runs on `ws` (or a
    /// fresh workspace); several run in parallel, each thread on its own workspace.
    fn case_indices(&self, designs: &[Scales], ws: Option<&mut Workspace>) -> Vec<Vec<Indices>> {
        let run = |c: &CaseRoad, ws: &mut Workspace| -> Vec<Indices> {
            let mut out = Vec::with_capacity(designs.len());
            for chunk in designs.chunks(BATCH) {
                macro_rules! run {
                    ($b:literal) => {{
                        let batch: [Scales; $b] = std::array::from_fn(|b| chunk[b]);
                        out.extend(self.indices_batch(c, batch, ws));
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
        };
        if self.cases.len() == 1 {
            let c = &self.cases[0];
            return vec![match ws {
                Some(ws) => run(c, ws),
                None => run(c, &mut self.workspace()),
            }];
        }
        use rayon::prelude::*;
        self.cases.par_iter().map(|c| self.with_thread_workspace(|ws| run(c, ws))).collect()
    }

    /// Runs `f` on this thread's workspace for this objective's record length, made once per
    /// thread (a weighter's FFT plan costs about 1.4 ms, as much as three case runs).
    fn with_thread_workspace<R>(&self, f: impl FnOnce(&mut Workspace) -> R) -> R {
        thread_local! {
            static WORKSPACE: std::cell::RefCell<Option<(usize, u64, Workspace)>> =
                const { std::cell::RefCell::new(None) };
        }
        let n = self.cases[0].road.steps - self.skip;
        let dt = self.problem.dt_s.to_bits();
        WORKSPACE.with(|cell| {
            let mut slot = cell.borrow_mut();
            if !matches!(&*slot, Some((sn, sdt, _)) if *sn == n && *sdt == dt) {
                *slot = Some((n, dt, self.workspace()));
            }
            let (_, _, ws) = slot.as_mut().expect("just set");
            f(ws)
        })
    }

    /// The indices of `B` designs run in lockstep on one case.
    fn indices_batch<const B: usize>(&self, case: &CaseRoad, scales: [Scales; B], ws: &mut Workspace) -> [Indices; B] {
        match self.problem.model {
            Model::Quarter => self.streamed_indices::<QuarterCar, 1, B>(case, scales, ws),
            Model::Half => self.streamed_indices::<HalfCar, 2, B>(case, scales, ws),
        }
    }

    /// The indices of `B` designs of model `M`: the run streams into [`IndexAccumulator`]s, so
    /// nothing but the body acceleration (needed whole for the weighting) is stored.
    fn streamed_indices<M: LumpedModel<W>, const W: usize, const B: usize>(
        &self,
        case: &CaseRoad,
        scales: [Scales; B],
        ws: &mut Workspace,
    ) -> [Indices; B] {
        let skip = self.skip;
        let base = M::from_vehicle(&case.vehicle, self.problem.axle);
        let static_load = base.static_tyre_load_n();
        let models: [M; B] = std::array::from_fn(|b| base.with_scales(scales[b]));
        let mut acc: [IndexAccumulator<W>; B] =
            std::array::from_fn(|_| IndexAccumulator::new(case.road.steps - skip, static_load));
        M::run_batch::<B>(std::array::from_fn(|b| &models[b]), &case.road, self.problem.integrator, |i, s| {
            if i >= skip {
                for b in 0..B {
                    acc[b].add(&s[b]);
                }
            }
        });
        acc.map(|a| a.indices(ws))
    }

    /// The weighted mean of per-case indices (in case order).
    fn mean_indices(&self, per_case: &[Indices]) -> Indices {
        let mut sum = Indices::ZERO;
        let mut weight = 0.0;
        for (c, i) in self.cases.iter().zip(per_case) {
            sum.body_accel_wrms_m_s2 += c.weight * i.body_accel_wrms_m_s2;
            sum.tyre_force_range_n += c.weight * i.tyre_force_range_n;
            sum.roll_rms_rad += c.weight * i.roll_rms_rad;
            sum.dynamic_load_coefficient += c.weight * i.dynamic_load_coefficient;
            weight += c.weight;
        }
        Indices {
            body_accel_wrms_m_s2: sum.body_accel_wrms_m_s2 / weight,
            tyre_force_range_n: sum.tyre_force_range_n / weight,
            roll_rms_rad: sum.roll_rms_rad / weight,
            dynamic_load_coefficient: sum.dynamic_load_coefficient / weight,
        }
    }

    /// Objective value of one case's indices: eq 21 (quarter) or eq 22 (half) with the problem's
    /// road-holding index, normalised by `base` if asked.
    pub fn combine_case(&self, i: &Indices, base: &Indices) -> f64 {
        let w = self.problem.weights;
        let (n1, n2, n3) = if self.problem.normalise {
            (base.body_accel_wrms_m_s2, base.road_holding(self.problem.road_holding), base.roll_rms_rad)
        } else {
            (1.0, 1.0, 1.0)
        };
        let mut obj = w[0] * i.body_accel_wrms_m_s2 / n1 + w[1] * i.road_holding(self.problem.road_holding) / n2;
        if self.problem.model == Model::Half {
            obj += w[2] * i.roll_rms_rad / n3;
        }
        obj
    }

    /// The combined objective of per-case objectives (in case order): weighted mean, or worst
    /// case over the operating cases of their realisations' mean.
    fn combine_cases(&self, per_case: &[f64]) -> f64 {
        self.combination.combine(self.cases.iter().zip(per_case).map(|(c, j)| (c.case, c.weight, *j)))
    }

    /// Every case's indices and objective for `scales`.
    pub fn case_evaluations(&self, scales: Scales) -> Vec<CaseEvaluation> {
        let per_case = self.case_indices(&[scales], None);
        self.cases
            .iter()
            .zip(per_case)
            .map(|(c, i)| CaseEvaluation {
                case: c.case,
                realisation: c.realisation,
                weight: c.weight,
                indices: i[0],
                base: c.base,
                objective: self.combine_case(&i[0], &c.base),
            })
            .collect()
    }

    /// Constraint functions g(scales) <= 0 of the manufacturability limits: each the largest
    /// over the cases' loads.
    pub fn constraints(&self, scales: Scales) -> Vec<f64> {
        let mut g: Vec<f64> = Vec::new();
        for &i in self.loads.iter() {
            let gc = self.constraints_of(&self.cases[i].vehicle, scales);
            if g.is_empty() {
                g = gc;
            } else {
                for (a, b) in g.iter_mut().zip(gc) {
                    *a = a.max(b);
                }
            }
        }
        g
    }

    fn constraints_of(&self, vehicle: &Vehicle, scales: Scales) -> Vec<f64> {
        let c = &self.problem.constraints;
        let axle = vehicle.axle(self.problem.axle);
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

    /// Evaluates designs, each on every case (in lockstep batches of up to [`BATCH`] designs per
    /// case, the cases in parallel); results equal single evaluations bit for bit.
    pub fn evaluate_many(&self, designs: &[Scales], ws: &mut Workspace) -> Vec<Evaluation> {
        let per_case = self.case_indices(designs, Some(ws));
        let mut out = Vec::with_capacity(designs.len());
        for (d, &scales) in designs.iter().enumerate() {
            let violation = self.constraints(scales).into_iter().fold(0.0f64, f64::max);
            let case_indices: Vec<Indices> = per_case.iter().map(|c| c[d]).collect();
            let finite = case_indices.iter().all(|i| {
                [i.body_accel_wrms_m_s2, i.tyre_force_range_n, i.roll_rms_rad, i.dynamic_load_coefficient]
                    .iter()
                    .all(|x| x.is_finite())
            });
            if !finite {
                out.push(Evaluation {
                    scales,
                    indices: Indices::NAN,
                    objective: FAILED_OBJECTIVE,
                    constraint_violation: violation,
                    failure: Some(Failure::NotSimulable),
                });
                continue;
            }
            let objectives: Vec<f64> =
                self.cases.iter().zip(&case_indices).map(|(c, i)| self.combine_case(i, &c.base)).collect();
            out.push(Evaluation {
                scales,
                indices: self.mean_indices(&case_indices),
                objective: self.combine_cases(&objectives),
                constraint_violation: violation,
                failure: None,
            });
        }
        out
    }
}

/// The indices of one design accumulated step by step after the transient: the body
/// acceleration record (weighted at the end), tyre-load extremes per wheel (eq 21), the sums of
/// the tyre loads' departures from static and of their squares (the dynamic load coefficient)
/// and the sum of squared roll angles (eq 22).
struct IndexAccumulator<const W: usize> {
    body_accel_m_s2: Vec<f64>,
    tyre_min_n: [f64; W],
    tyre_max_n: [f64; W],
    static_load_n: f64,
    dynamic_sum_n: [f64; W],
    dynamic_sq_sum_n2: [f64; W],
    roll_sq_sum: f64,
}

impl<const W: usize> IndexAccumulator<W> {
    fn new(n: usize, static_load_n: f64) -> Self {
        IndexAccumulator {
            body_accel_m_s2: Vec::with_capacity(n),
            tyre_min_n: [f64::INFINITY; W],
            tyre_max_n: [f64::NEG_INFINITY; W],
            static_load_n,
            dynamic_sum_n: [0.0; W],
            dynamic_sq_sum_n2: [0.0; W],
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
            let d = f - self.static_load_n;
            self.dynamic_sum_n[w] += d;
            self.dynamic_sq_sum_n2[w] += d * d;
        }
        if W > 1 {
            self.roll_sq_sum += s.roll_rad * s.roll_rad;
        }
    }

    fn indices(self, ws: &mut Workspace) -> Indices {
        let n = self.body_accel_m_s2.len();
        let range_sum: f64 = (0..W).map(|w| self.tyre_max_n[w] - self.tyre_min_n[w]).sum();
        let dlc_sum: f64 = (0..W)
            .map(|w| {
                let mean = self.dynamic_sum_n[w] / n as f64;
                let variance = (self.dynamic_sq_sum_n2[w] / n as f64 - mean * mean).max(0.0);
                variance.sqrt() / self.static_load_n
            })
            .sum();
        Indices {
            body_accel_wrms_m_s2: ws.weighter.weighted_rms(&self.body_accel_m_s2),
            tyre_force_range_n: range_sum / W as f64,
            roll_rms_rad: if W > 1 && n > 0 { (self.roll_sq_sum / n as f64).sqrt() } else { 0.0 },
            dynamic_load_coefficient: if n > 0 { dlc_sum / W as f64 } else { f64::NAN },
        }
    }
}

/// Most designs simulated together in lockstep: a point and its four central-difference probes.
pub const BATCH: usize = 5;
