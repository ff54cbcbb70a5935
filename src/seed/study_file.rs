//! The study file (`studies/*.toml`): the operating cases a design must serve (roads, speeds,
//! load cases, each level with a weight; every combination is a case, weighted by the product),
//! the road realisations per case and the record length, how the cases combine (weighted mean or
//! worst case), the index weights of eqs 21-22 and the road-holding index, and the optional
//! steps that follow the optimum: its uncertainty, the Pareto fronts and the full-vehicle check.
//!
//! Road realisation `k` of every case is synthesised with the seed `seed + k` from one road of
//! the study's longest run: every speed, load and design drives over the same road samples
//! (common random numbers), so differences between designs are not road noise.

use super::objective::{CaseInput, Combination, Constraints, Model, Objective, Problem, RoadHolding};
use crate::foundation::error::{Error, InFile, Result, check_positive, check_range};
use crate::foundation::road::{MAX_SAMPLES, Profile, RoadSpec, Spectrum};
use crate::foundation::vehicle::{AxlePosition, Vehicle};
use crate::seed::lumped::Integrator;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Most road realisations per case.
pub const MAX_REALISATIONS: usize = 50;
/// Most operating cases of one study.
pub const MAX_CASES: usize = 200;

/// One road of the study (`[[road]]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RoadLevel {
    /// Name in reports; defaults to the spectrum's description.
    #[serde(default)]
    pub name: Option<String>,
    /// Displacement PSD: an ISO 8608 class or a Robson spectrum (seed eq 17).
    pub spectrum: Spectrum,
    /// Weight of the level (>= 0; default 1).
    #[serde(default = "one")]
    pub weight: f64,
    /// Road length (m); default: the longest run of the study plus 10 % and 10 m.
    #[serde(default)]
    pub length_m: Option<f64>,
    /// Sample spacing (m; default 0.02).
    #[serde(default = "default_dx")]
    pub dx_m: f64,
}

/// One speed of the study (`[[speed]]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpeedLevel {
    /// Constant speed (km/h).
    pub kmh: f64,
    /// Weight of the level (>= 0; default 1).
    #[serde(default = "one")]
    pub weight: f64,
}

/// One load of the study (`[[load]]`): a load case of the vehicle file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LoadLevel {
    /// Name of a `[[load_case]]` in the vehicle file.
    pub case: String,
    /// Weight of the level (>= 0; default 1).
    #[serde(default = "one")]
    pub weight: f64,
}

/// The optimum's uncertainty (`[uncertainty]`): re-optimisation per realisation and the paired
/// test of the improvement.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UncertaintySpec {
    /// Re-optimise on each realisation alone (all cases) to measure how far the optimum moves.
    #[serde(default = "yes")]
    pub reoptimise: bool,
    /// Fresh road realisations (seeds after the study's) on which the optimum is compared with
    /// the base design, paired; 0 compares on the study's own realisations only.
    #[serde(default)]
    pub held_out_realisations: usize,
}

/// The comfort / road-holding Pareto fronts (`[pareto]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParetoSpec {
    /// Points of the weight sweep (3 to 41): comfort weight `alpha = i / (points - 1)`.
    pub points: usize,
}

/// The full-vehicle check of the lumped optimum (`[full_vehicle]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TransferSpec {
    /// Points per axis of each axle's map (3 to 15, odd: the lumped optimum is the centre).
    pub n: usize,
    /// Half-width of the map in each scale, as a fraction of the optimum's scale (0 to 1).
    pub half_span: f64,
    /// Road realisations per case run on the full vehicle (1 to the study's).
    pub realisations: usize,
}

/// A study file as written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudySpec {
    /// Display name.
    pub name: String,
    /// What the study is for and where its cases come from.
    #[serde(default)]
    pub description: String,
    /// Vehicle file, relative to the study file.
    pub vehicle: PathBuf,
    /// Roads (`[[road]]`).
    pub road: Vec<RoadLevel>,
    /// Speeds (`[[speed]]`).
    pub speed: Vec<SpeedLevel>,
    /// Load cases (`[[load]]`); absent: the vehicle as its file gives it.
    #[serde(default)]
    pub load: Option<Vec<LoadLevel>>,
    /// Road realisations per case (1 to 50).
    pub realisations: usize,
    /// Seed of the first realisation; realisation `k` uses `seed + k`.
    pub seed: u64,
    /// Simulated time of each run including the transient (s).
    pub duration_s: f64,
    /// Initial transient dropped from every index (s).
    pub transient_s: f64,
    /// Integration step (s; default 0.001).
    #[serde(default = "default_dt")]
    pub dt_s: f64,
    /// Time integrator (default Adams-Bashforth 4).
    #[serde(default)]
    pub integrator: Integrator,
    /// How the cases combine (default `weighted_mean`).
    #[serde(default)]
    pub combine: Combination,
    /// Weights (w1, w2, w3) of eqs 21-22 (default 1, 1, 1).
    #[serde(default = "default_weights", deserialize_with = "crate::foundation::io::exact_array")]
    pub weights: [f64; 3],
    /// Road-holding index weighted by w2 (default the seed's `tyre_force_range`).
    #[serde(default)]
    pub road_holding: RoadHolding,
    /// Spring-scale bounds (default [0.5, 2]).
    #[serde(default = "default_spring_bounds", deserialize_with = "crate::foundation::io::exact_pair")]
    pub spring_bounds: (f64, f64),
    /// Damper-scale bounds (default [0.3, 3]).
    #[serde(default = "default_damper_bounds", deserialize_with = "crate::foundation::io::exact_pair")]
    pub damper_bounds: (f64, f64),
    /// Manufacturability constraints.
    #[serde(default)]
    pub constraints: Constraints,
    /// Points per axis of the grid cross-check (2 to 201; default 41).
    #[serde(default = "default_grid_n")]
    pub grid_n: usize,
    /// The optimum's uncertainty; absent: not measured.
    #[serde(default)]
    pub uncertainty: Option<UncertaintySpec>,
    /// The Pareto fronts; absent: not computed.
    #[serde(default)]
    pub pareto: Option<ParetoSpec>,
    /// The full-vehicle check; absent: not run.
    #[serde(default)]
    pub full_vehicle: Option<TransferSpec>,
    /// Longest estimated wall time (min) the study runs without `--yes` (default
    /// [`DEFAULT_MAX_ESTIMATED_MIN`]; 0.01 to 1e6): a study estimated above it is refused before it
    /// starts.
    #[serde(default = "default_max_estimated_min")]
    pub max_estimated_min: f64,
}

/// Course laid before a full-vehicle ride's profile (m): the start and the run-up lead (an upper
/// bound of `verification::procedure::ride`'s `START_X_M + a + LEAD_M`).
const FULL_VEHICLE_LEAD_M: f64 = 100.0;

/// The default of a study's `max_estimated_min`: an hour.
pub const DEFAULT_MAX_ESTIMATED_MIN: f64 = 60.0;

fn default_max_estimated_min() -> f64 {
    DEFAULT_MAX_ESTIMATED_MIN
}

fn one() -> f64 {
    1.0
}
fn yes() -> bool {
    true
}
fn default_dx() -> f64 {
    0.02
}
fn default_dt() -> f64 {
    1e-3
}
fn default_weights() -> [f64; 3] {
    [1.0, 1.0, 1.0]
}
fn default_spring_bounds() -> (f64, f64) {
    crate::foundation::objective::DEFAULT_SPRING_BOUNDS
}
fn default_damper_bounds() -> (f64, f64) {
    crate::foundation::objective::DEFAULT_DAMPER_BOUNDS
}
fn default_grid_n() -> usize {
    41
}

/// One operating case: a road, a speed and a load.
#[derive(Debug, Clone, PartialEq)]
pub struct OperatingCase {
    /// `road, speed, load` in words.
    pub name: String,
    /// Index into the study's roads.
    pub road: usize,
    /// Constant speed (m/s).
    pub speed_m_s: f64,
    /// The load case's name; `None`: the vehicle as its file gives it.
    pub load_case: Option<String>,
    /// The vehicle in this load.
    pub vehicle: Vehicle,
    /// Weight: the product of the levels' weights, divided by their sum over the cases.
    pub weight: f64,
}

/// A validated study: the file, its vehicle and its cases.
#[derive(Debug, Clone)]
pub struct Study {
    /// The study file.
    pub path: PathBuf,
    /// The file as read.
    pub spec: StudySpec,
    /// The vehicle as its file gives it.
    pub vehicle: Vehicle,
    /// Every combination of road, speed and load, road-major.
    pub cases: Vec<OperatingCase>,
    /// Names of the roads.
    pub road_names: Vec<String>,
}

/// `path` with `.` dropped and each `dir/..` removed, without touching the file system:
/// `studies/../vehicles/van.toml` is `vehicles/van.toml`.
fn lexically_normal(path: &Path) -> PathBuf {
    use std::path::Component;
    let mut out = PathBuf::new();
    for c in path.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir if matches!(out.components().next_back(), Some(Component::Normal(_))) => {
                out.pop();
            }
            other => out.push(other.as_os_str()),
        }
    }
    out
}

/// A description of a spectrum for reports.
pub fn spectrum_name(s: &Spectrum) -> String {
    match s {
        Spectrum::Iso8608 { class } => format!("ISO 8608 class {class}"),
        Spectrum::Iso8608Value { gd_n0_m3, waviness } => format!("ISO 8608 G_d(n0) = {gd_n0_m3:e} m^3, w = {waviness}"),
        Spectrum::Robson { c, waviness } => format!("Robson C = {c:e}, w = {waviness}"),
    }
}

impl Study {
    /// Reads and validates a study file; `vehicle_override` replaces the file's vehicle.
    pub fn load(path: &Path, vehicle_override: Option<&Path>) -> Result<Study> {
        let spec: StudySpec = crate::foundation::io::read_toml(path)?;
        let vehicle_path = match vehicle_override {
            Some(v) => v.to_path_buf(),
            None => lexically_normal(&path.parent().map_or_else(|| spec.vehicle.clone(), |d| d.join(&spec.vehicle))),
        };
        Study::from_spec(path, spec, &vehicle_path)
    }

    /// Validates a spec read from `path` (named in errors) and loads its vehicle `vehicle_path`
    /// (whose errors name it).
    pub fn from_spec(path: &Path, spec: StudySpec, vehicle_path: &Path) -> Result<Study> {
        Study::check_spec(&spec).in_file(path)?;
        let vehicle = Vehicle::load(vehicle_path)?;
        let (cases, road_names) = Study::operating_cases(&spec, &vehicle).in_file(path)?;
        let study = Study { path: path.to_path_buf(), spec, vehicle, cases, road_names };
        study.check_runs().in_file(path)?;
        Ok(study)
    }

    /// The spec's own numbers: levels present, weights, spacings, speeds, durations, grid and
    /// map sizes in range.
    fn check_spec(spec: &StudySpec) -> Result<()> {
        if spec.road.is_empty() {
            return Err(Error::invalid("road", "is empty: give at least one [[road]]"));
        }
        if spec.speed.is_empty() {
            return Err(Error::invalid("speed", "is empty: give at least one [[speed]]"));
        }
        if spec.load.as_ref().is_some_and(|l| l.is_empty()) {
            return Err(Error::invalid(
                "load",
                "is empty: give at least one [[load]], or leave it out for the vehicle as its file gives it",
            ));
        }
        if !(1..=MAX_REALISATIONS).contains(&spec.realisations) {
            return Err(Error::invalid(
                "realisations",
                format!("give 1 to {MAX_REALISATIONS} road realisations per case, got {}", spec.realisations),
            ));
        }
        for (i, r) in spec.road.iter().enumerate() {
            check_range(&format!("road[{i}].weight"), r.weight, 0.0, 1e6)?;
            check_range(&format!("road[{i}].dx_m"), r.dx_m, 1e-3, 1.0)?;
            if let Some(l) = r.length_m {
                check_positive(&format!("road[{i}].length_m"), l)?;
            }
        }
        check_range("max_estimated_min", spec.max_estimated_min, 0.01, 1e6)?;
        for (i, s) in spec.speed.iter().enumerate() {
            check_range(&format!("speed[{i}].kmh"), s.kmh, 1.0, 300.0)?;
            check_range(&format!("speed[{i}].weight"), s.weight, 0.0, 1e6)?;
        }
        for (i, l) in spec.load.iter().flatten().enumerate() {
            check_range(&format!("load[{i}].weight"), l.weight, 0.0, 1e6)?;
        }
        check_range("duration_s", spec.duration_s, 1.0, super::objective::MAX_DURATION_S)?;
        if !(spec.transient_s.is_finite() && spec.transient_s >= 0.0) {
            return Err(Error::invalid(
                "transient_s",
                format!("must be a finite number >= 0, got {}", spec.transient_s),
            ));
        }
        if spec.duration_s - spec.transient_s < 1.0 {
            return Err(Error::invalid(
                "duration_s",
                format!(
                    "{} s leaves {} s after the {} s transient: the record must be at least 1 s longer than the transient",
                    spec.duration_s,
                    spec.duration_s - spec.transient_s,
                    spec.transient_s
                ),
            ));
        }
        super::optimise::check_grid_n(spec.grid_n).map_err(|_| {
            Error::invalid(
                "grid_n",
                format!("give 2 to {} points per axis, got {}", super::optimise::MAX_GRID_N, spec.grid_n),
            )
        })?;
        if let Some(u) = &spec.uncertainty
            && u.held_out_realisations > MAX_REALISATIONS
        {
            return Err(Error::invalid(
                "uncertainty.held_out_realisations",
                format!("give 0 to {MAX_REALISATIONS}, got {}", u.held_out_realisations),
            ));
        }
        if let Some(p) = &spec.pareto
            && !(3..=41).contains(&p.points)
        {
            return Err(Error::invalid("pareto.points", format!("give 3 to 41 points, got {}", p.points)));
        }
        if let Some(t) = &spec.full_vehicle {
            if !(3..=15).contains(&t.n) || t.n % 2 == 0 {
                return Err(Error::invalid(
                    "full_vehicle.n",
                    format!("give an odd number of points from 3 to 15 (the optimum is the centre), got {}", t.n),
                ));
            }
            if !(t.half_span.is_finite() && t.half_span > 0.0 && t.half_span < 1.0) {
                return Err(Error::invalid(
                    "full_vehicle.half_span",
                    format!("must lie in (0, 1), got {}", t.half_span),
                ));
            }
            if !(1..=spec.realisations).contains(&t.realisations) {
                return Err(Error::invalid(
                    "full_vehicle.realisations",
                    format!("give 1 to the study's {} realisations, got {}", spec.realisations, t.realisations),
                ));
            }
        }
        Ok(())
    }

    /// The operating cases (every road x speed x load, weights normalised) of `spec` on `vehicle`,
    /// and the road names.
    fn operating_cases(spec: &StudySpec, vehicle: &Vehicle) -> Result<(Vec<OperatingCase>, Vec<String>)> {
        let loads: Vec<(Option<String>, f64, Vehicle)> = match &spec.load {
            None => vec![(None, 1.0, vehicle.clone())],
            Some(levels) => {
                let mut out = Vec::new();
                for (i, l) in levels.iter().enumerate() {
                    let v = vehicle.with_load_case(&l.case).map_err(|e| match e {
                        Error::Input { reason, .. } if !vehicle.load_case_names().contains(&l.case) => {
                            Error::invalid(format!("load[{i}].case"), reason)
                        }
                        other => other,
                    })?;
                    out.push((Some(l.case.clone()), l.weight, v));
                }
                out
            }
        };
        let road_names: Vec<String> =
            spec.road.iter().map(|r| r.name.clone().unwrap_or_else(|| spectrum_name(&r.spectrum))).collect();
        // Each level once: two of the same name made two cases of one name in every table.
        let first_twice = |names: &[String]| {
            names
                .iter()
                .enumerate()
                .find_map(|(i, n)| names[..i].iter().position(|m| m == n).map(|j| (i, j, n.clone())))
        };
        if let Some((i, j, name)) = first_twice(&road_names) {
            return Err(Error::invalid(
                format!("road[{i}].name"),
                format!("\"{name}\" is also road[{j}]'s name: give each road its own `name`"),
            ));
        }
        let load_names: Vec<String> = loads.iter().filter_map(|(l, _, _)| l.clone()).collect();
        if let Some((i, j, name)) = first_twice(&load_names) {
            return Err(Error::invalid(
                format!("load[{i}].case"),
                format!("\"{name}\" is given twice (also load[{j}])"),
            ));
        }
        let speed_names: Vec<String> = spec.speed.iter().map(|s| format!("{} km/h", s.kmh)).collect();
        if let Some((i, j, name)) = first_twice(&speed_names) {
            return Err(Error::invalid(format!("speed[{i}].kmh"), format!("{name} is given twice (also speed[{j}])")));
        }
        let mut cases = Vec::new();
        for (ri, r) in spec.road.iter().enumerate() {
            for s in &spec.speed {
                for (load, w, v) in &loads {
                    let load_name = load.clone().unwrap_or_else(|| "as built".to_string());
                    cases.push(OperatingCase {
                        name: format!("{}, {} km/h, {load_name}", road_names[ri], s.kmh),
                        road: ri,
                        speed_m_s: s.kmh / 3.6,
                        load_case: load.clone(),
                        vehicle: v.clone(),
                        weight: r.weight * s.weight * w,
                    });
                }
            }
        }
        if cases.len() > MAX_CASES {
            return Err(Error::invalid(
                "road",
                format!("{} cases (roads x speeds x loads) exceed {MAX_CASES}", cases.len()),
            ));
        }
        let total: f64 = cases.iter().map(|c| c.weight).sum();
        if total <= 0.0 {
            return Err(Error::invalid("weight", "every case has the weight 0: give some level a weight > 0"));
        }
        for c in &mut cases {
            c.weight /= total;
        }
        Ok((cases, road_names))
    }

    /// Every road long enough for the longest run, and each model's problem valid.
    fn check_runs(&self) -> Result<()> {
        for (ri, r) in self.spec.road.iter().enumerate() {
            let need = self.needed_road_m();
            if let Some(l) = r.length_m
                && l < need
            {
                return Err(Error::invalid(
                    format!("road[{ri}].length_m"),
                    format!("{l} m is shorter than the {need} m driven in the longest run"),
                ));
            }
        }
        // Every road as it will be synthesised, each under its own index: the problems below
        // see only the first case's road, and a bad later one would reach
        // `Profile::synthesize` unchecked.
        for ri in 0..self.spec.road.len() {
            let spec = self.road_spec(ri, 0);
            let prefix = format!("road[{ri}]");
            let samples = spec.length_m / spec.dx_m + 1.0;
            if self.spec.road[ri].length_m.is_some() && samples > MAX_SAMPLES {
                // The file set the length (dx_m may be its default): name the key it wrote.
                return Err(Error::invalid(
                    format!("{prefix}.length_m"),
                    format!(
                        "{} m at {} m spacing (dx_m) is {:.0} samples, above the limit of {MAX_SAMPLES:.0}; the longest run drives {} m: give a shorter road",
                        spec.length_m,
                        spec.dx_m,
                        samples.floor(),
                        self.needed_road_m()
                    ),
                ));
            }
            spec.validate(&prefix)?;
        }
        // The full-vehicle map drives the same records on the full vehicle's course roads.
        if self.spec.full_vehicle.is_some() {
            let need = self.needed_road_m() * 1.1 + 10.0 + FULL_VEHICLE_LEAD_M;
            let max = crate::foundation::road::MAX_COURSE_ROAD_M;
            if need > max {
                return Err(Error::invalid(
                    "duration_s",
                    format!(
                        "the full-vehicle map drives {:.0} m in a {} s record at the top speed, above the full vehicle's road of at most {max} m: shorten duration_s or drop [full_vehicle]",
                        need, self.spec.duration_s
                    ),
                ));
            }
        }
        for model in [Model::Quarter, Model::Half] {
            self.problem(model).validate()?;
        }
        Ok(())
    }

    /// Road length the longest run needs (m): the fastest speed times the duration.
    fn needed_road_m(&self) -> f64 {
        let v = self.spec.speed.iter().map(|s| s.kmh / 3.6).fold(0.0, f64::max);
        v * self.spec.duration_s
    }

    /// The load cases the study's operating cases use, each once, in the file's order; empty
    /// when it has none (the vehicle as its file gives it).
    pub fn load_cases(&self) -> Vec<String> {
        let mut names: Vec<String> = Vec::new();
        for c in &self.cases {
            if let Some(l) = &c.load_case
                && !names.contains(l)
            {
                names.push(l.clone());
            }
        }
        names
    }

    /// The road spec of `road` for realisation `k` (seed `seed + k`).
    pub fn road_spec(&self, road: usize, k: usize) -> RoadSpec {
        let r = &self.spec.road[road];
        let length = r.length_m.unwrap_or(self.needed_road_m() * 1.1 + 10.0);
        RoadSpec::new(r.spectrum.clone(), length, r.dx_m, self.spec.seed.wrapping_add(k as u64))
    }

    /// The problem of `model` (its axle, the study's integration, weights, bounds and
    /// constraints), with the first case's road, speed and load.
    pub fn problem(&self, model: Model) -> Problem {
        let s = &self.spec;
        let first = &self.cases[0];
        Problem {
            model,
            axle: model.default_axle(),
            road: self.road_spec(first.road, 0),
            speed_m_s: first.speed_m_s,
            dt_s: s.dt_s,
            integrator: s.integrator,
            duration_s: s.duration_s,
            transient_s: s.transient_s,
            weights: s.weights,
            road_holding: s.road_holding,
            normalise: true,
            spring_bounds: s.spring_bounds,
            damper_bounds: s.damper_bounds,
            constraints: s.constraints.clone(),
        }
    }

    /// The profiles of realisations `realisations` of every road: `[road][k]`.
    pub fn profiles(&self, realisations: std::ops::Range<usize>) -> Vec<Vec<Profile>> {
        use rayon::prelude::*;
        (0..self.spec.road.len())
            .map(|r| realisations.clone().into_par_iter().map(|k| Profile::synthesize(&self.road_spec(r, k))).collect())
            .collect()
    }

    /// The objective of `model` over every case on realisations `realisations` (their
    /// `profiles`, as [`Study::profiles`] gives them for that range).
    pub fn objective(
        &self,
        model: Model,
        realisations: std::ops::Range<usize>,
        profiles: &[Vec<Profile>],
    ) -> Result<Objective> {
        let mut inputs = Vec::new();
        for (ci, c) in self.cases.iter().enumerate() {
            for (j, k) in realisations.clone().enumerate() {
                inputs.push(CaseInput {
                    case: ci,
                    realisation: k,
                    weight: c.weight,
                    vehicle: c.vehicle.clone(),
                    profile: &profiles[c.road][j],
                    speed_m_s: c.speed_m_s,
                });
            }
        }
        Objective::from_cases(self.problem(model), inputs, self.spec.combine).in_file(&self.path)
    }

    /// The axle `model` optimises.
    pub fn axle(model: Model) -> AxlePosition {
        model.default_axle()
    }
}
