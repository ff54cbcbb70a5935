//! `ridelab optimise`, `ridelab grid` and `ridelab study`.

use ridelab::Result;
use ridelab::foundation::error::{Error, InFile};
use ridelab::foundation::progress::Progress;
use ridelab::foundation::road::{RoadClass, Spectrum};
use ridelab::foundation::vehicle::AxlePosition;
use ridelab::report::optimise::{grid_json, grid_lines, optimise_lines, optimum_json};
use ridelab::seed::lumped::Integrator;
use ridelab::seed::objective::{Model, Problem};
use std::path::PathBuf;

/// Options shared by `optimise`, `grid` and `study` (defaults: see `Problem::default_for`).
#[derive(Debug, Clone, clap::Args)]
pub struct ProblemArgs {
    #[command(flatten)]
    vehicle: super::VehicleArgs,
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
    /// Simulated time including the transient (s; 1 to 1000) [default: 10].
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
        // An error names the key; the command line turns it into the flag (`super::name_flag`).
        p.validate().on_command_line()?;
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
    /// Largest number of SLSQP iterations (1 to 1000).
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
    /// Grid points per axis (2 to 201).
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
    /// Study file: operating cases, realisations, objective (`studies/seed-2013.toml` is the
    /// seed's single case).
    #[arg(long, default_value = "studies/van.toml")]
    study: PathBuf,
    /// Vehicle file instead of the study file's.
    #[arg(long)]
    vehicle: Option<PathBuf>,
    /// Output directory.
    #[arg(long, default_value = "study")]
    out: PathBuf,
    /// Grid points per axis of the cross-check maps (2 to 201) instead of the study file's.
    #[arg(long)]
    n: Option<usize>,
    /// Road realisations of each rough-road verification manoeuvre (1 to 20).
    #[arg(long, default_value_t = ridelab::verification::procedure::compare::DEFAULT_REALISATIONS)]
    realisations: usize,
    /// ESC on or off in the verification runs, overriding the vehicle file's
    /// `[full_vehicle.esc]` [default: the file's].
    #[arg(long, value_enum)]
    esc: Option<super::EscSwitch>,
    /// Print the summary as JSON.
    #[arg(long)]
    json: bool,
    /// Run even when the study is estimated above its file's `max_estimated_min` (default 60).
    #[arg(long)]
    yes: bool,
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

/// Progress bars on a terminal unless `--json`.
fn progress(json: bool) -> Progress {
    if json { Progress::hidden() } else { Progress::on_terminal() }
}

pub fn run_optimise(a: OptimiseArgs) -> Result<()> {
    let model: Model = a.model.into();
    let problem = a.problem.problem(model, a.axle.map(Into::into))?;
    let o = ridelab::pipeline::optimise::optimise(
        &a.problem.vehicle.vehicle,
        a.problem.vehicle.load_case(),
        problem,
        a.max_iterations,
        &a.out,
        !a.no_recording,
        &progress(a.json),
    )?;
    let opt = &o.optimum;
    if a.json {
        super::print_json(&optimum_json(opt));
    } else {
        super::print_lines(&optimise_lines(&o.vehicle, &o.objective, opt, &a.out));
    }
    Ok(())
}

pub fn run_grid(a: GridArgs) -> Result<()> {
    let model: Model = a.model.into();
    let problem = a.problem.problem(model, a.axle.map(Into::into))?;
    let (objective, map) = ridelab::pipeline::optimise::grid(
        &a.problem.vehicle.vehicle,
        a.problem.vehicle.load_case(),
        problem,
        a.n,
        &a.out,
        !a.no_recording,
        &progress(a.json),
    )?;
    if a.json {
        super::print_json(&grid_json(&map));
    } else {
        super::print_lines(&grid_lines(&objective, &map, &a.out));
    }
    Ok(())
}

pub fn run_study(a: StudyArgs) -> Result<()> {
    let job = ridelab::pipeline::study::StudyJob {
        study: a.study.clone(),
        vehicle: a.vehicle.clone(),
        grid_n: a.n,
        realisations: a.realisations,
        esc: super::EscSwitch::on(a.esc),
        confirmed: a.yes,
    };
    let prepared = job.prepare()?;
    eprintln!("{}", prepared.estimate.line());
    let r = prepared.run(&a.out, &progress(a.json))?;
    if a.json {
        super::print_json(&r.summary);
        return Ok(());
    }
    super::print_lines(&ridelab::report::study::terminal_lines(&r.file, &r.study, &r.transfer));
    if let Some(comparisons) = &r.comparisons {
        super::print_lines(&ridelab::report::verify::terminal_lines(comparisons));
    }
    super::print_lines(&ridelab::report::study::written_lines(&a.out, r.comparisons.is_some()));
    Ok(())
}
