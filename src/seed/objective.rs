//! The seed's performance indices and objective (eqs 21-22): for a design (spring and damper
//! scales of one axle), the lumped model's ride over the road gives the Wk-weighted body
//! acceleration a_w (ISO 2631-1), the tyre-force range and (half car) the roll RMS, normalised by
//! the base design's and weighted into one objective, with the stroke and tyre-contact
//! constraints.

pub use super::problem::{Constraints, MAX_DURATION_S, Problem};
use crate::foundation::characteristic::Scales;
use crate::foundation::error::{Error, Result};
pub use crate::foundation::objective::{
    Combination, DEFAULT_DAMPER_BOUNDS, DEFAULT_SPRING_BOUNDS, Index, Indices, Model, ObjectiveRule, RoadHolding,
};
use crate::foundation::road::Profile;
use crate::foundation::signal::iso2631::{FrequencyWeighter, Weighting};
use crate::foundation::statistics::DynamicLoad;
use crate::foundation::vehicle::{GRAVITY_M_S2, Vehicle};
use crate::seed::lumped::{HalfCar, LumpedModel, QuarterCar, RideResponse, RideSample, RoadInput};
use serde::Serialize;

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
        problem.validate()?;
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
        obj.check_feasible()?;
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
            if obj.problem.model.counts_roll()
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

    /// The weighted mean of per-case indices (in case order), index by index.
    fn mean_indices(&self, per_case: &[Indices]) -> Indices {
        let weight: f64 = self.cases.iter().map(|c| c.weight).sum();
        Indices::from_fn(|index| {
            let mut sum = 0.0;
            for (c, i) in self.cases.iter().zip(per_case) {
                sum += c.weight * i.get(index);
            }
            sum / weight
        })
    }

    /// Objective value of one case's indices: eq 21 (quarter) or eq 22 (half) with the problem's
    /// road-holding index, normalised by `base` if asked ([`ObjectiveRule::case_objective`]).
    pub fn combine_case(&self, i: &Indices, base: &Indices) -> f64 {
        self.problem.rule().case_objective(i, base)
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

    /// The keys of the manufacturability limits given, in the order of [`Objective::constraints`].
    fn constraint_keys(&self) -> Vec<&'static str> {
        let c = &self.problem.constraints;
        [
            (c.min_travel_to_bump_m.is_some(), "constraints.min_travel_to_bump_m"),
            (c.min_damper_force_1ms_n.is_some(), "constraints.min_damper_force_1ms_n"),
            (c.max_damper_force_1ms_n.is_some(), "constraints.max_damper_force_1ms_n"),
        ]
        .into_iter()
        .filter_map(|(given, key)| given.then_some(key))
        .collect()
    }

    /// Each manufacturability limit is met by some design within the bounds, or the limit's key
    /// is named ([`Error::Invalid`]). The limits are monotone in the scales (the damper force at
    /// 1 m/s grows with the damper scale, the static travel to the bump stop with the spring
    /// scale), so one broken at every corner of the bounds is broken everywhere in them: SLSQP
    /// would search in vain ("found no design meeting the constraints", naming none).
    fn check_feasible(&self) -> Result<()> {
        let p = &self.problem;
        let (s, d) = (p.spring_bounds, p.damper_bounds);
        let corners = [(s.0, d.0), (s.0, d.1), (s.1, d.0), (s.1, d.1)];
        let g: Vec<Vec<f64>> =
            corners.iter().map(|&(spring, damper)| self.constraints(Scales { spring, damper })).collect();
        for (k, key) in self.constraint_keys().into_iter().enumerate() {
            let least = g.iter().map(|g| g[k]).fold(f64::INFINITY, f64::min);
            if least.is_nan() || least > 1e-12 {
                return Err(Error::invalid(
                    key,
                    format!(
                        "no design within the bounds (spring scale {:?}, damper scale {:?}) meets it in every load case; widen the bounds or relax the limit",
                        s, d
                    ),
                ));
            }
        }
        Ok(())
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
            let finite = case_indices.iter().all(Indices::is_finite);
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
/// acceleration record (weighted at the end), tyre-load extremes per wheel (eq 21), each wheel's
/// [`DynamicLoad`] and the sum of squared roll angles (eq 22).
struct IndexAccumulator<const W: usize> {
    body_accel_m_s2: Vec<f64>,
    tyre_min_n: [f64; W],
    tyre_max_n: [f64; W],
    dynamic_load: [DynamicLoad; W],
    roll_sq_sum: f64,
}

impl<const W: usize> IndexAccumulator<W> {
    fn new(n: usize, static_load_n: f64) -> Self {
        IndexAccumulator {
            body_accel_m_s2: Vec::with_capacity(n),
            tyre_min_n: [f64::INFINITY; W],
            tyre_max_n: [f64::NEG_INFINITY; W],
            dynamic_load: [DynamicLoad::new(static_load_n); W],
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
            self.dynamic_load[w].add(f);
        }
        if W > 1 {
            self.roll_sq_sum += s.roll_rad * s.roll_rad;
        }
    }

    fn indices(self, ws: &mut Workspace) -> Indices {
        let n = self.body_accel_m_s2.len();
        let range_sum: f64 = (0..W).map(|w| self.tyre_max_n[w] - self.tyre_min_n[w]).sum();
        let dlc_sum: f64 = self.dynamic_load.iter().map(DynamicLoad::value).sum();
        Indices {
            body_accel_wrms_m_s2: ws.weighter.weighted_rms(&self.body_accel_m_s2),
            tyre_force_range_n: range_sum / W as f64,
            roll_rms_rad: if W > 1 && n > 0 { (self.roll_sq_sum / n as f64).sqrt() } else { 0.0 },
            dynamic_load_coefficient: dlc_sum / W as f64,
        }
    }
}

/// Most designs simulated together in lockstep: a point and its four central-difference probes.
pub const BATCH: usize = 5;
