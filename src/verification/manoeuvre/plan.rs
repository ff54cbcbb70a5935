//! A checked manoeuvre file and the plan it asks for, decided once at load time: one
//! closed-loop run, an FMVSS 126 amplitude series, or a speed search (the ISO 3888 entry-speed
//! search, the NHTSA fishhook's tip-up series).
//! Amplitudes given as multiples of delta_0.3g keep their SIS file, resolved against the
//! manoeuvre file's folder; they are measured by `verification::procedure::sis` before any run.

use super::course::Course;
use super::driver::SteeringRobot;
use super::run::RunSetup;
use super::spec::{AmplitudeSeries, ManoeuvreSpec, RoadSource, SpeedSearch, SteeringSpec};
use super::test_driver::TestDriver;
use crate::foundation::error::{Error, InFile, Result};
use crate::foundation::road::{Profile, Terrain};
use crate::foundation::vehicle::Vehicle;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// What a manoeuvre file asks for.
#[derive(Debug, Clone, PartialEq)]
pub enum Plan {
    /// One closed-loop run at `target_kmh`.
    Single {
        /// Entry and target speed (km/h).
        target_kmh: f64,
    },
    /// The FMVSS 126 amplitude series (S7.9): one run per amplitude and steering direction.
    Series {
        /// Entry speed of every run (km/h).
        target_kmh: f64,
        /// The multiples of delta_0.3g and the directions.
        series: AmplitudeSeries,
        /// The SIS manoeuvre that measures delta_0.3g.
        sis_file: PathBuf,
        /// Largest amplitude (deg).
        cap_deg: Option<f64>,
    },
    /// A speed search: one run per entry speed, ascending, looking for what `goal` says.
    Search {
        /// The speeds.
        search: SpeedSearch,
        /// What the search looks for.
        goal: SearchGoal,
    },
}

/// What a speed search looks for, by the manoeuvre it runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SearchGoal {
    /// ISO 3888 lane change: the highest entry speed below the first that fails a criterion
    /// (ISO 3888-2: without a cone hit); that first failure ends the search.
    HighestPassingEntry,
    /// NHTSA fishhook: the lowest entry speed that tips the vehicle up (both wheels of one side
    /// lifted 50.8 mm or more at once, or a rollover); that first tip-up ends the series.
    LowestTipUp,
}

/// Where an open-loop amplitude comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum AmplitudeSource {
    /// Given in degrees of handwheel.
    Degrees(f64),
    /// A multiple of delta_0.3g, measured by running the SIS manoeuvre `sis_file`.
    SisMultiple {
        /// The multiple.
        multiple: f64,
        /// The SIS manoeuvre, resolved against the manoeuvre file's folder.
        sis_file: PathBuf,
    },
}

/// The open-loop amplitude of a single run, before delta_0.3g is known.
#[derive(Debug, Clone, PartialEq)]
pub struct SteeringAmplitude {
    /// Degrees, or a multiple of delta_0.3g.
    pub source: AmplitudeSource,
    /// Largest amplitude (deg).
    pub cap_deg: Option<f64>,
}

/// A manoeuvre file, checked, with its plan.
#[derive(Debug, Clone, PartialEq)]
pub struct Manoeuvre {
    /// The file it was read from (named in errors; SIS and measured-road files are relative to
    /// it); `None` for a manoeuvre built in code ([`Manoeuvre::built`]), whose errors name the key
    /// only.
    pub file: Option<PathBuf>,
    /// Its contents.
    pub spec: ManoeuvreSpec,
    /// What it asks for.
    pub plan: Plan,
    /// The open-loop amplitude of a single run's step, sine or fishhook; `None` for a ramp, a
    /// series (whose plan sets the amplitudes) or closed-loop steering.
    pub amplitude: Option<SteeringAmplitude>,
    /// The measured road profile of `road.source`, read once; `None`: the road is synthesised.
    pub measured_road: Option<Arc<Profile>>,
}

impl Manoeuvre {
    /// Reads, checks and plans the manoeuvre file `file`.
    pub fn load(file: &Path) -> Result<Manoeuvre> {
        Manoeuvre::new(file, ManoeuvreSpec::load(file)?)
    }

    /// Checks and plans `spec`, read from `file` (named in errors; the SIS and road files it
    /// names are resolved against its folder).
    pub fn new(file: &Path, spec: ManoeuvreSpec) -> Result<Manoeuvre> {
        Manoeuvre::plan(Some(file), spec).in_file(file)
    }

    /// Checks and plans `spec`, built in code rather than read from a file (the straight ride):
    /// an error names the key only, and a file it names is taken as given.
    pub fn built(spec: ManoeuvreSpec) -> Result<Manoeuvre> {
        Manoeuvre::plan(None, spec)
    }

    /// `spec` (another realisation of this manoeuvre) checked and planned as coming from the same
    /// file as this one.
    pub fn with_spec(&self, spec: ManoeuvreSpec) -> Result<Manoeuvre> {
        match &self.file {
            Some(f) => Manoeuvre::new(f, spec),
            None => Manoeuvre::built(spec),
        }
    }

    /// The error `key: reason` about this manoeuvre, naming its file when it has one.
    pub fn error(&self, key: impl std::fmt::Display, reason: impl std::fmt::Display) -> Error {
        self.located(Error::invalid(key, reason))
    }

    /// `e` with this manoeuvre's file as the origin of an [`Error::Invalid`] (none for one built
    /// in code).
    pub fn located(&self, e: Error) -> Error {
        match &self.file {
            Some(f) => e.in_file(f),
            None => e,
        }
    }

    /// The file as shown in reports; the name of a manoeuvre built in code.
    pub fn label(&self) -> String {
        self.file.as_ref().map_or_else(|| self.spec.name.clone(), |f| f.display().to_string())
    }

    /// The plan of `spec` read from `file` (`None`: built in code); errors without the file.
    fn plan(file: Option<&Path>, spec: ManoeuvreSpec) -> Result<Manoeuvre> {
        spec.validate()?;
        let relative = |sis: &Path| match file.and_then(Path::parent) {
            Some(d) => d.join(sis),
            None => sis.to_path_buf(),
        };
        let series = match &spec.steering {
            Some(SteeringSpec::SineWithDwell { amplitude, series: Some(series), .. }) => {
                let sis = amplitude.sis_file.as_deref().expect("validate: a series has its sis_file");
                Some((series.clone(), relative(sis), amplitude.max_deg))
            }
            _ => None,
        };
        let plan = match (&spec.speed.search, series) {
            (Some(search), _) => {
                let goal = match spec.steering {
                    Some(SteeringSpec::Fishhook { .. }) => SearchGoal::LowestTipUp,
                    _ => SearchGoal::HighestPassingEntry,
                };
                Plan::Search { search: search.clone(), goal }
            }
            (None, Some((series, sis_file, cap_deg))) => {
                Plan::Series { target_kmh: target_kmh(&spec)?, series, sis_file, cap_deg }
            }
            (None, None) => Plan::Single { target_kmh: target_kmh(&spec)? },
        };
        let amplitude = match (&spec.steering, &plan) {
            (_, Plan::Series { .. }) => None,
            (
                Some(
                    SteeringSpec::Step { amplitude: a, .. }
                    | SteeringSpec::SineWithDwell { amplitude: a, .. }
                    | SteeringSpec::Fishhook { amplitude: a, .. },
                ),
                _,
            ) => {
                let source = match (a.deg, a.sis_multiple, &a.sis_file) {
                    (Some(d), None, None) => AmplitudeSource::Degrees(d),
                    (None, Some(k), Some(sis)) => AmplitudeSource::SisMultiple { multiple: k, sis_file: relative(sis) },
                    _ => {
                        return Err(Error::invalid(
                            "steering.amplitude",
                            "give either `deg`, or `sis_multiple` with `sis_file`",
                        ));
                    }
                };
                Some(SteeringAmplitude { source, cap_deg: a.max_deg })
            }
            _ => None,
        };
        let measured_road = match &spec.road.source {
            Some(RoadSource::Csv(csv)) => Some(Arc::new(measured_profile(&relative(csv), spec.road.length_m)?)),
            None => None,
        };
        Ok(Manoeuvre { file: file.map(Path::to_path_buf), spec, plan, amplitude, measured_road })
    }

    /// The road for a vehicle of mean track `track_m`: the file's profile (synthesised, or the
    /// measured one of `road.source`) as a height field.
    pub fn terrain(&self, track_m: f64) -> Arc<dyn Terrain> {
        Arc::new(self.spec.road_surface(self.measured_road.as_deref(), track_m))
    }

    /// The driver of one run of this manoeuvre with `vehicle` on `course`, as `setup` says.
    pub fn driver<'a>(&'a self, setup: &RunSetup, vehicle: &Vehicle, course: &'a Course) -> Result<TestDriver<'a>> {
        TestDriver::new(self, setup, vehicle, course)
    }

    /// Its display name.
    pub fn name(&self) -> &str {
        &self.spec.name
    }

    /// The file's stem (`iso3888-1`): the root of its recording's entity tree.
    pub fn stem(&self) -> String {
        self.file
            .as_deref()
            .and_then(Path::file_stem)
            .map(|s| s.to_string_lossy().to_string())
            .unwrap_or_else(|| "run".into())
    }

    /// The open-loop steering robot for a handwheel amplitude `amplitude_rad` (signed; unused by
    /// a ramp); `None` when the driver steers along the course.
    pub fn robot(&self, amplitude_rad: f64) -> Option<SteeringRobot> {
        Some(match self.spec.steering.as_ref()? {
            SteeringSpec::Ramp { start_s, rate_deg_s } => {
                SteeringRobot::Ramp { start_s: *start_s, rate_rad_s: rate_deg_s.to_radians() }
            }
            SteeringSpec::Step { start_s, rate_deg_s, .. } => {
                SteeringRobot::Step { start_s: *start_s, angle_rad: amplitude_rad, rate_rad_s: rate_deg_s.to_radians() }
            }
            SteeringSpec::SineWithDwell { start_s, frequency_hz, dwell_s, .. } => SteeringRobot::SineWithDwell {
                start_s: *start_s,
                amplitude_rad,
                frequency_hz: *frequency_hz,
                dwell_s: *dwell_s,
            },
            SteeringSpec::Fishhook { start_s, rate_deg_s, dwell_roll_rate_deg_s, hold_s, .. } => {
                SteeringRobot::Fishhook {
                    start_s: *start_s,
                    amplitude_rad,
                    rate_rad_s: rate_deg_s.to_radians(),
                    dwell_roll_rate_rad_s: dwell_roll_rate_deg_s.to_radians(),
                    hold_s: *hold_s,
                }
            }
        })
    }
}

/// The measured profile `csv` of a manoeuvre's `road.source`: a two-track CSV
/// (`Profile::read_csv`, whose errors name it) at least `length_m` long (an error at the
/// manoeuvre's key otherwise).
fn measured_profile(csv: &Path, length_m: f64) -> Result<Profile> {
    let p = Profile::read_csv(csv)?;
    if p.length_m() < length_m {
        return Err(Error::invalid(
            "road.source.csv",
            format!("{} is {} m long, shorter than road.length_m = {length_m} m", csv.display(), p.length_m()),
        ));
    }
    Ok(p)
}

/// The target speed of a file without a search.
fn target_kmh(spec: &ManoeuvreSpec) -> Result<f64> {
    spec.speed.target_kmh.ok_or_else(|| Error::invalid("speed.target_kmh", "missing (needed for one run)"))
}
