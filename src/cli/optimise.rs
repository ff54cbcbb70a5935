//! `ridelab optimise`, `ridelab grid` and `ridelab study`.

use ridelab::Result;
use ridelab::curves::CurvesFile;
use ridelab::error::Error;
use ridelab::lumped::Integrator;
use ridelab::optimise::{Model, Objective, Optimum, Problem, grid, optimise};
use ridelab::recording::write_history_recording;
use ridelab::road::{RoadClass, Spectrum};
use ridelab::study::{axle_curves, describe, write_grid, write_optimisation};
use ridelab::vehicle::{AxlePosition, Vehicle};
use std::path::{Path, PathBuf};

/// Options shared by `optimise`, `grid` and `study` (defaults: see `Problem::default_for`).
#[derive(Debug, Clone, clap::Args)]
pub struct ProblemArgs {
    /// Vehicle file.
    #[arg(long, default_value = "vehicles/van.toml")]
    vehicle: PathBuf,
    /// Constant speed (km/h) [default: 72].
    #[arg(long)]
    speed_kmh: Option<f64>,
    /// Road as an ISO 8608 class A-H instead of the Robson spectrum.
    #[arg(long, conflicts_with = "robson_c")]
    road_class: Option<String>,
    /// Robson coefficient C (m^0.5 cycle^1.5) [default: 250e-8].
    #[arg(long)]
    robson_c: Option<f64>,
    /// Robson waviness w [default: 2.5].
    #[arg(long)]
    waviness: Option<f64>,
    /// Road seed [default: 7].
    #[arg(long)]
    seed: Option<u64>,
    /// Simulated time including the transient (s) [default: 10].
    #[arg(long)]
    duration_s: Option<f64>,
    /// Initial transient dropped from the indices (s) [default: 1].
    #[arg(long)]
    transient_s: Option<f64>,
    /// Integration step (s) [default: 0.001].
    #[arg(long)]
    dt_s: Option<f64>,
    /// Time integrator: adams-bashforth-4 (one model evaluation a step) or runge-kutta-4 (four;
    /// the cross-check) [default: adams-bashforth-4].
    #[arg(long, value_enum)]
    integrator: Option<IntegratorArg>,
    /// Weights w1,w2[,w3] of eqs 21-22 [default: 1,1,1].
    #[arg(long, value_delimiter = ',')]
    weights: Option<Vec<f64>>,
    /// Use the raw indices (SI units) instead of dividing by the base design's.
    #[arg(long)]
    raw: bool,
    /// Spring-scale bounds lo,hi [default: 0.5,2].
    #[arg(long, value_delimiter = ',')]
    spring_bounds: Option<Vec<f64>>,
    /// Damper-scale bounds lo,hi [default: 0.3,3].
    #[arg(long, value_delimiter = ',')]
    damper_bounds: Option<Vec<f64>>,
    /// Constraint: least travel from static to bump-stop contact (m).
    #[arg(long)]
    min_travel_to_bump_m: Option<f64>,
    /// Constraint: damper force at 1 m/s extension within lo,hi (N).
    #[arg(long, value_delimiter = ',')]
    damper_force_1ms_n: Option<Vec<f64>>,
}

impl ProblemArgs {
    fn problem(&self, model: Model, axle: Option<AxlePosition>) -> Result<Problem> {
        let cl = Path::new("command line");
        let mut p = Problem::default_for(model);
        if let Some(a) = axle {
            p.axle = a;
        }
        if let Some(v) = self.speed_kmh {
            p.speed_m_s = v / 3.6;
        }
        if let Some(c) = &self.road_class {
            let class: RoadClass = c.parse().map_err(|e| Error::input("--road-class", "road_class", e))?;
            p.road.spectrum = Spectrum::Iso8608 { class };
        } else if self.robson_c.is_some() || self.waviness.is_some() {
            let (c0, w0) = match p.road.spectrum {
                Spectrum::Robson { c, waviness } => (c, waviness),
                _ => (250e-8, 2.5),
            };
            p.road.spectrum =
                Spectrum::Robson { c: self.robson_c.unwrap_or(c0), waviness: self.waviness.unwrap_or(w0) };
        }
        if let Some(s) = self.seed {
            p.road.seed = s;
        }
        if let Some(d) = self.duration_s {
            p.duration_s = d;
        }
        if let Some(t) = self.transient_s {
            p.transient_s = t;
        }
        if let Some(dt) = self.dt_s {
            p.dt_s = dt;
        }
        if let Some(i) = self.integrator {
            p.integrator = i.into();
        }
        // The road is long enough for the run with a margin.
        p.road.length_m = p.road.length_m.max(p.speed_m_s * p.duration_s * 1.1 + 10.0);
        if let Some(w) = &self.weights {
            if w.len() < 2 || w.len() > 3 {
                return Err(Error::input("--weights", "weights", format!("give 2 or 3 weights, got {}", w.len())));
            }
            for (i, v) in w.iter().enumerate() {
                p.weights[i] = *v;
            }
        }
        p.normalise = !self.raw;
        let pair = |name: &str, v: &Option<Vec<f64>>, default: (f64, f64)| -> Result<(f64, f64)> {
            match v {
                None => Ok(default),
                Some(v) if v.len() == 2 && v[0] < v[1] => Ok((v[0], v[1])),
                Some(v) => Err(Error::input(format!("--{name}"), name, format!("give lo,hi with lo < hi, got {v:?}"))),
            }
        };
        p.spring_bounds = pair("spring-bounds", &self.spring_bounds, p.spring_bounds)?;
        p.damper_bounds = pair("damper-bounds", &self.damper_bounds, p.damper_bounds)?;
        p.constraints.min_travel_to_bump_m = self.min_travel_to_bump_m;
        if let Some(v) = &self.damper_force_1ms_n {
            let (lo, hi) = pair("damper-force-1ms-n", &Some(v.clone()), (0.0, 0.0))?;
            p.constraints.min_damper_force_1ms_n = Some(lo);
            p.constraints.max_damper_force_1ms_n = Some(hi);
        }
        p.validate(cl)?;
        Ok(p)
    }
}

/// Arguments of `ridelab optimise`.
#[derive(Debug, clap::Args)]
pub struct OptimiseArgs {
    /// Lumped model: `quarter` (front corner, eq 21) or `half` (rear axle, eq 22).
    #[arg(value_enum)]
    model: ModelArg,
    /// Axle to optimise [default: front for quarter, rear for half].
    #[arg(long, value_enum)]
    axle: Option<AxleArg>,
    /// Output directory.
    #[arg(long)]
    out: PathBuf,
    /// Print the result as JSON.
    #[arg(long)]
    json: bool,
    /// Largest number of SLSQP iterations.
    #[arg(long, default_value_t = 100)]
    max_iterations: usize,
    /// Skip the Rerun recording (recording.rrd).
    #[arg(long)]
    no_recording: bool,
    #[command(flatten)]
    problem: ProblemArgs,
}

/// Arguments of `ridelab grid`.
#[derive(Debug, clap::Args)]
pub struct GridArgs {
    /// Lumped model: `quarter` or `half`.
    #[arg(value_enum)]
    model: ModelArg,
    /// Axle [default: front for quarter, rear for half].
    #[arg(long, value_enum)]
    axle: Option<AxleArg>,
    /// Grid points per axis.
    #[arg(long, default_value_t = 41)]
    n: usize,
    /// Output directory.
    #[arg(long)]
    out: PathBuf,
    /// Print the result as JSON.
    #[arg(long)]
    json: bool,
    /// Skip the Rerun recording (recording.rrd).
    #[arg(long)]
    no_recording: bool,
    #[command(flatten)]
    problem: ProblemArgs,
}

/// Arguments of `ridelab study`.
#[derive(Debug, clap::Args)]
pub struct StudyArgs {
    /// Output directory.
    #[arg(long, default_value = "study")]
    out: PathBuf,
    /// Grid points per axis of the cross-check maps.
    #[arg(long, default_value_t = 41)]
    n: usize,
    /// Print the summary as JSON.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    problem: ProblemArgs,
}

#[derive(Debug, Clone, Copy, clap::ValueEnum)]
enum ModelArg {
    Quarter,
    Half,
}

#[derive(Debug, Clone, Copy, clap::ValueEnum)]
enum IntegratorArg {
    #[value(name = "adams-bashforth-4")]
    AdamsBashforth4,
    #[value(name = "runge-kutta-4")]
    RungeKutta4,
}

impl From<IntegratorArg> for Integrator {
    fn from(i: IntegratorArg) -> Integrator {
        match i {
            IntegratorArg::AdamsBashforth4 => Integrator::AdamsBashforth4,
            IntegratorArg::RungeKutta4 => Integrator::RungeKutta4,
        }
    }
}

#[derive(Debug, Clone, Copy, clap::ValueEnum)]
enum AxleArg {
    Front,
    Rear,
}

impl From<ModelArg> for Model {
    fn from(m: ModelArg) -> Model {
        match m {
            ModelArg::Quarter => Model::Quarter,
            ModelArg::Half => Model::Half,
        }
    }
}

impl From<AxleArg> for AxlePosition {
    fn from(a: AxleArg) -> AxlePosition {
        match a {
            AxleArg::Front => AxlePosition::Front,
            AxleArg::Rear => AxlePosition::Rear,
        }
    }
}

fn run_slsqp(objective: &Objective, max_iterations: usize, label: &str) -> Result<Optimum> {
    let bar = super::progress_bar(max_iterations as u64, label);
    let opt = optimise(objective, max_iterations, &|row| {
        bar.set_position(row.iteration as u64);
        bar.set_message(format!("I = {:.5}", row.eval.objective));
    })?;
    bar.finish_and_clear();
    Ok(opt)
}

fn run_map(objective: &Objective, n: usize, label: &str) -> Result<ridelab::optimise::GridMap> {
    let bar = super::progress_bar((n * n) as u64, label);
    let map = grid(objective, n, &|| bar.inc(1))?;
    bar.finish_and_clear();
    Ok(map)
}

fn optimum_json(o: &Optimum) -> serde_json::Value {
    serde_json::json!({
        "objective_initial": o.initial.objective,
        "objective_final": o.best.objective,
        "scales": o.best.scales,
        "indices": o.best.indices,
        "indices_initial": o.initial.indices,
        "iterations": o.iterations,
        "evaluations": o.evaluations,
        "status": o.status,
    })
}

pub fn run_optimise(a: OptimiseArgs) -> Result<()> {
    let model: Model = a.model.into();
    let problem = a.problem.problem(model, a.axle.map(Into::into))?;
    let vehicle = Vehicle::load(&a.problem.vehicle)?;
    let objective = Objective::new(&vehicle, problem)?;
    let opt = run_slsqp(&objective, a.max_iterations, "SLSQP")?;
    write_optimisation(&a.out, &vehicle, &objective, &opt)?;
    if !a.no_recording {
        write_history_recording(&a.out.join("recording.rrd"), "ridelab optimise", model, Some(&opt), None)?;
    }
    if a.json {
        super::print_json(&optimum_json(&opt));
    } else {
        println!(
            "{} car, {} axle of {}: SLSQP {} after {} iterations, {} evaluations",
            model.name(),
            objective.problem.axle.name(),
            vehicle.path.display(),
            opt.status,
            opt.iterations,
            opt.evaluations
        );
        println!("base       {}", describe(model, &opt.initial));
        println!("optimised  {}", describe(model, &opt.best));
        println!("wrote {}", a.out.join("optimised.toml").display());
    }
    Ok(())
}

pub fn run_grid(a: GridArgs) -> Result<()> {
    let model: Model = a.model.into();
    let problem = a.problem.problem(model, a.axle.map(Into::into))?;
    let vehicle = Vehicle::load(&a.problem.vehicle)?;
    let objective = Objective::new(&vehicle, problem)?;
    let map = run_map(&objective, a.n, "grid")?;
    write_grid(&a.out, &map, None)?;
    if !a.no_recording {
        write_history_recording(&a.out.join("recording.rrd"), "ridelab grid", model, None, Some(&map))?;
    }
    if a.json {
        super::print_json(&serde_json::json!({
            "n": a.n,
            "best": { "scales": map.best.scales, "objective": map.best.objective, "indices": map.best.indices },
        }));
    } else {
        println!("{} car, {} axle: {} x {} grid", model.name(), objective.problem.axle.name(), a.n, a.n);
        println!("best cell  {}", describe(model, &map.best));
        println!("wrote {}", a.out.join("grid.csv").display());
    }
    Ok(())
}

pub fn run_study(a: StudyArgs) -> Result<()> {
    let vehicle = Vehicle::load(&a.problem.vehicle)?;
    let mut curves = CurvesFile { vehicle: vehicle.path.display().to_string(), ..Default::default() };
    let mut summary = serde_json::Map::new();
    for model in [Model::Quarter, Model::Half] {
        let problem = a.problem.problem(model, None)?;
        let axle = problem.axle;
        let dir = a.out.join(axle.name());
        let objective = Objective::new(&vehicle, problem)?;
        let opt = run_slsqp(&objective, 100, &format!("{} SLSQP", axle.name()))?;
        let map = run_map(&objective, a.n, &format!("{} grid", axle.name()))?;
        write_optimisation(&dir, &vehicle, &objective, &opt)?;
        write_grid(&dir, &map, Some(&opt))?;
        write_history_recording(&dir.join("recording.rrd"), "ridelab study", model, Some(&opt), Some(&map))?;
        curves.set(axle, axle_curves(&vehicle, &objective, &opt));
        let step_s = (objective.problem.spring_bounds.1 - objective.problem.spring_bounds.0) / (a.n - 1) as f64;
        let step_d = (objective.problem.damper_bounds.1 - objective.problem.damper_bounds.0) / (a.n - 1) as f64;
        let within_cell = (opt.best.scales.spring - map.best.scales.spring).abs() <= step_s * 1.0001
            && (opt.best.scales.damper - map.best.scales.damper).abs() <= step_d * 1.0001;
        let mut j = optimum_json(&opt);
        j["grid_best"] = serde_json::json!({ "scales": map.best.scales, "objective": map.best.objective });
        j["agrees_with_grid"] =
            serde_json::json!(within_cell && opt.best.objective <= map.best.objective * (1.0 + 1e-3));
        if !a.json {
            println!(
                "{} axle ({} car), SLSQP {} in {} iterations / {} evaluations",
                axle.name(),
                model.name(),
                opt.status,
                opt.iterations,
                opt.evaluations
            );
            println!("  base       {}", describe(model, &opt.initial));
            println!("  optimised  {}", describe(model, &opt.best));
            println!("  grid best  {}  ({} x {})", describe(model, &map.best), a.n, a.n);
            println!(
                "  SLSQP {} the grid's best cell",
                if j["agrees_with_grid"] == true { "agrees with" } else { "DISAGREES with" }
            );
        }
        summary.insert(axle.name().to_string(), j);
    }
    let curves_path = a.out.join("optimised.toml");
    curves.save(&curves_path)?;
    // Verification in the full vehicle (seed section 5.3), when the vehicle file describes one.
    if vehicle.spec.full_vehicle.is_some() {
        let comparisons = super::verify::compare_and_write(
            &a.out.join("verify"),
            (&a.problem.vehicle, &vehicle),
            (&curves_path, &curves),
            &super::verify::default_manoeuvres(),
        )?;
        if !a.json {
            super::verify::print_summary(&comparisons);
            println!("wrote {}", a.out.join("verify/report.md").display());
        }
        let mut v = serde_json::Map::new();
        for c in &comparisons {
            v.insert(
                c.file.display().to_string(),
                serde_json::json!({ "default": c.default.2.headline(), "optimised": c.optimised.2.headline() }),
            );
        }
        summary.insert("verification".to_string(), serde_json::Value::Object(v));
    }
    ridelab::io::write_text(
        &a.out.join("summary.json"),
        &serde_json::to_string_pretty(&serde_json::Value::Object(summary.clone())).expect("JSON"),
    )?;
    if a.json {
        super::print_json(&serde_json::Value::Object(summary));
    } else {
        println!("wrote {} and {}", a.out.join("optimised.toml").display(), a.out.join("summary.json").display());
    }
    Ok(())
}
