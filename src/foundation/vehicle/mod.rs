//! The vehicle file (`vehicles/*.toml`): masses, geometry, inertias, tyres and the base
//! suspension characteristics of each axle, validated on load into a [`Vehicle`] with its derived
//! values.
//!
//! Springs and dampers are given at the wheel (motion ratio 1). Stop clearances are measured from
//! the design ride position: the static compression of the base spring under the corner's share
//! of the sprung weight.
//!
//! - [`spec`]: the file's schema as written (masses, geometry, inertias, tyres, axles);
//! - [`load_case`]: `[ratings]`, `[[load_case]]` and applying a case ([`Vehicle::with_load_case`]);
//! - [`mass`]: the lever rule and the parallel-axis theorem, once;
//! - [`full_vehicle`]: `[full_vehicle]` (structure, tyre file, steering, driveline, brakes and
//!   their controllers), what the full-vehicle model needs beyond the lumped models.

pub mod esc;
pub mod full_vehicle;
pub mod load_case;
pub mod mass;
pub mod spec;

pub use esc::EscSpec;
pub use full_vehicle::{BrakeControlSpec, FullVehicleSpec, TyreModelSpec};
pub use load_case::{AppliedLoadCase, LoadCaseSpec, RatingsSpec};
pub use spec::{AntiRollBarSpec, AxleSpec, GeometrySpec, InertiaSpec, MassSpec, SuspensionKind, TyreSpec, VehicleSpec};

use crate::foundation::characteristic::{Scales, Strut, StrutSpec};
use crate::foundation::error::{Error, InFile, Result, check_positive, check_range};
use full_vehicle::check_full_vehicle;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Standard acceleration of gravity (m/s^2), ISO 80000-3.
pub const GRAVITY_M_S2: f64 = 9.80665;

/// Which axle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum AxlePosition {
    /// Front axle.
    Front,
    /// Rear axle.
    Rear,
}

impl AxlePosition {
    /// `front` or `rear`.
    pub fn name(self) -> &'static str {
        match self {
            AxlePosition::Front => "front",
            AxlePosition::Rear => "rear",
        }
    }
}

/// A validated axle.
#[derive(Debug, Clone, PartialEq)]
pub struct Axle {
    /// Independent or solid.
    pub kind: SuspensionKind,
    /// Strut per side (left = right), base curves.
    pub strut: Strut,
    /// Antiroll bar roll stiffness (N m/rad), 0 when absent.
    pub antiroll_n_m_per_rad: f64,
    /// Wheel track (m).
    pub track_m: f64,
    /// Spring and damper spacing (m).
    pub spring_track_m: f64,
    /// Sprung mass carried by this axle (kg), from the CoG position.
    pub sprung_mass_kg: f64,
    /// Unsprung mass of the axle (kg).
    pub unsprung_mass_kg: f64,
    /// Unsprung roll inertia (kg m^2).
    pub unsprung_roll_kg_m2: f64,
}

impl Axle {
    /// Static load on one strut (N): half the axle's sprung weight.
    pub fn corner_sprung_load_n(&self) -> f64 {
        0.5 * self.sprung_mass_kg * GRAVITY_M_S2
    }

    /// Static compression of one strut from its spring's free length (m), at the wheel, under
    /// [`Axle::corner_sprung_load_n`] with the scaled spring and the stops.
    pub fn static_compression_m(&self) -> f64 {
        self.strut.static_compression_m(self.corner_sprung_load_n())
    }

    /// Travel (m) from the static position to bump-stop contact (infinite without a bump stop).
    pub fn travel_to_bump_m(&self) -> f64 {
        self.strut.travel_to_bump_m(self.corner_sprung_load_n())
    }
}

/// A validated vehicle with derived quantities, SI throughout.
#[derive(Debug, Clone, PartialEq)]
pub struct Vehicle {
    /// The file it came from.
    pub path: PathBuf,
    /// The spec as read.
    pub spec: VehicleSpec,
    /// Front axle.
    pub front: Axle,
    /// Rear axle.
    pub rear: Axle,
    /// The load case applied ([`Vehicle::with_load_case`]); `None`: the vehicle as written.
    pub load_case: Option<AppliedLoadCase>,
}

impl Vehicle {
    /// Reads and validates a vehicle file.
    pub fn load(path: &Path) -> Result<Vehicle> {
        let spec: VehicleSpec = crate::foundation::io::read_toml(path)?;
        Vehicle::from_spec(path, spec)
    }

    /// Validates a spec read from `path` (named in errors; the files the spec names resolve
    /// against it).
    pub fn from_spec(path: &Path, spec: VehicleSpec) -> Result<Vehicle> {
        let [front, rear] = Vehicle::axles(&spec).in_file(path)?;
        let vehicle = Vehicle { path: path.to_path_buf(), spec, front, rear, load_case: None };
        vehicle.check_ratings_and_cases().in_file(path)?;
        Ok(vehicle)
    }

    /// Every value of `spec` checked but the ratings and load cases, and its front and rear axles
    /// (errors at the key, [`Error::Invalid`]).
    fn axles(spec: &VehicleSpec) -> Result<[Axle; 2]> {
        let m = &spec.mass;
        check_positive("mass.total_kg", m.total_kg)?;
        check_positive("mass.sprung_kg", m.sprung_kg)?;
        check_positive("mass.unsprung_front_axle_kg", m.unsprung_front_axle_kg)?;
        check_positive("mass.unsprung_rear_axle_kg", m.unsprung_rear_axle_kg)?;
        let sum = m.sprung_kg + m.unsprung_front_axle_kg + m.unsprung_rear_axle_kg;
        if (sum - m.total_kg).abs() > 0.01 * m.total_kg {
            return Err(Error::invalid(
                "mass.total_kg",
                format!("{} kg disagrees with sprung + unsprung = {sum} kg by more than 1 %", m.total_kg),
            ));
        }
        let g = &spec.geometry;
        check_range("geometry.cg_to_front_axle_m", g.cg_to_front_axle_m, 0.05, 10.0)?;
        check_range("geometry.cg_to_rear_axle_m", g.cg_to_rear_axle_m, 0.05, 10.0)?;
        check_range("geometry.sprung_cg_height_m", g.sprung_cg_height_m, 0.05, 5.0)?;
        check_range("geometry.track_front_m", g.track_front_m, 0.3, 5.0)?;
        check_range("geometry.track_rear_m", g.track_rear_m, 0.3, 5.0)?;
        check_range("geometry.length_m", g.length_m, 0.5, 30.0)?;
        check_range("geometry.width_m", g.width_m, 0.3, 5.0)?;
        let i = &spec.inertia;
        check_positive("inertia.sprung_roll_kg_m2", i.sprung_roll_kg_m2)?;
        check_positive("inertia.sprung_pitch_kg_m2", i.sprung_pitch_kg_m2)?;
        check_positive("inertia.sprung_yaw_kg_m2", i.sprung_yaw_kg_m2)?;
        if !i.sprung_xz_kg_m2.is_finite() {
            return Err(Error::invalid("inertia.sprung_xz_kg_m2", "must be finite"));
        }
        check_positive("inertia.unsprung_roll_front_kg_m2", i.unsprung_roll_front_kg_m2)?;
        check_positive("inertia.unsprung_roll_rear_kg_m2", i.unsprung_roll_rear_kg_m2)?;
        let t = &spec.tyre;
        check_positive("tyre.vertical_stiffness_n_per_m", t.vertical_stiffness_n_per_m)?;
        check_range("tyre.vertical_damping_n_s_per_m", t.vertical_damping_n_s_per_m, 0.0, 1e6)?;
        check_range("tyre.rolling_radius_m", t.rolling_radius_m, 0.1, 2.0)?;
        check_positive("tyre.spin_inertia_kg_m2", t.spin_inertia_kg_m2)?;

        let [sprung_front, sprung_rear] = mass::sprung_axle_shares_kg(spec);
        let front = build_axle(
            "front",
            &spec.front,
            g.track_front_m,
            sprung_front,
            m.unsprung_front_axle_kg,
            i.unsprung_roll_front_kg_m2,
        )?;
        let rear = build_axle(
            "rear",
            &spec.rear,
            g.track_rear_m,
            sprung_rear,
            m.unsprung_rear_axle_kg,
            i.unsprung_roll_rear_kg_m2,
        )?;
        if let Some(fv) = &spec.full_vehicle {
            check_full_vehicle(fv)?;
        }
        Ok([front, rear])
    }

    /// Axle loads (kg): each axle's share of the sprung mass plus its unsprung mass, front and
    /// rear.
    pub fn axle_loads_kg(&self) -> [f64; 2] {
        [self.front.sprung_mass_kg + self.front.unsprung_mass_kg, self.rear.sprung_mass_kg + self.rear.unsprung_mass_kg]
    }

    /// Static wheel loads FL, FR, RL, RR (N) by moments about the axles: half of each axle's
    /// sprung and unsprung weight per wheel.
    pub fn static_wheel_loads_n(&self) -> [f64; 4] {
        let [front_kg, rear_kg] = self.axle_loads_kg();
        let [f, r] = [0.5 * front_kg * GRAVITY_M_S2, 0.5 * rear_kg * GRAVITY_M_S2];
        [f, f, r, r]
    }

    /// One axle.
    pub fn axle(&self, position: AxlePosition) -> &Axle {
        match position {
            AxlePosition::Front => &self.front,
            AxlePosition::Rear => &self.rear,
        }
    }

    /// A path given in the vehicle file, resolved against the file's directory.
    pub fn resolve(&self, relative: &Path) -> PathBuf {
        self.path.parent().map_or_else(|| relative.to_path_buf(), |d| d.join(relative))
    }

    /// Wheelbase a + b (m).
    pub fn wheelbase_m(&self) -> f64 {
        self.spec.geometry.cg_to_front_axle_m + self.spec.geometry.cg_to_rear_axle_m
    }

    /// The driver's seat point in the chassis frame (m): 0.2 m behind the front axle line, 0.45 m
    /// to the left, as in a forward-control van (ridelab's choice).
    pub fn seat_point_m(&self) -> [f64; 2] {
        [self.spec.geometry.cg_to_front_axle_m - 0.2, 0.45]
    }

    /// Mean of the front and rear tracks (m): the wheel paths of a manoeuvre's road.
    pub fn mean_track_m(&self) -> f64 {
        0.5 * (self.front.track_m + self.rear.track_m)
    }

    /// The vehicle with the given axle's spring and damper scaled (eq 15).
    pub fn with_scales(&self, position: AxlePosition, scales: Scales) -> Vehicle {
        let mut v = self.clone();
        match position {
            AxlePosition::Front => v.front.strut.scales = scales,
            AxlePosition::Rear => v.rear.strut.scales = scales,
        }
        v
    }
}

fn build_axle(
    key: &str,
    spec: &AxleSpec,
    track_m: f64,
    sprung_mass_kg: f64,
    unsprung_mass_kg: f64,
    unsprung_roll_kg_m2: f64,
) -> Result<Axle> {
    let strut_spec = StrutSpec {
        spring: spec.spring.clone(),
        damper: spec.damper.clone(),
        bump_stop: spec.bump_stop.clone(),
        rebound_stop: spec.rebound_stop.clone(),
    };
    let corner_load = 0.5 * sprung_mass_kg * GRAVITY_M_S2;
    let strut = Strut::from_spec(key, &strut_spec, corner_load)?;
    let x_static = strut.static_compression_m(corner_load);
    if x_static <= 0.0 {
        return Err(Error::invalid(
            format!("{key}.spring"),
            format!("spring does not carry the static corner load of {corner_load:.0} N in compression"),
        ));
    }
    let antiroll = match &spec.antiroll_bar {
        None => 0.0,
        Some(bar) => antiroll_stiffness(&format!("{key}.antiroll_bar"), bar)?,
    };
    let spring_track_m = match spec.spring_track_m {
        None => track_m,
        Some(s) => check_range(&format!("{key}.spring_track_m"), s, 0.1, track_m)?,
    };
    Ok(Axle {
        kind: spec.suspension,
        strut,
        antiroll_n_m_per_rad: antiroll,
        track_m,
        spring_track_m,
        sprung_mass_kg,
        unsprung_mass_kg,
        unsprung_roll_kg_m2,
    })
}

/// Antiroll bar roll stiffness (N m/rad): given directly, or eq 8, `K = G J / L_b`.
pub fn antiroll_stiffness(key: &str, bar: &AntiRollBarSpec) -> Result<f64> {
    match (bar.roll_stiffness_n_m_per_rad, bar.shear_modulus_pa, bar.polar_moment_m4, bar.length_m) {
        (Some(k), None, None, None) => check_range(&format!("{key}.roll_stiffness_n_m_per_rad"), k, 0.0, 1e8),
        (None, Some(g), Some(j), Some(l)) => {
            let g = check_positive(&format!("{key}.shear_modulus_pa"), g)?;
            let j = check_positive(&format!("{key}.polar_moment_m4"), j)?;
            let l = check_positive(&format!("{key}.length_m"), l)?;
            Ok(g * j / l)
        }
        _ => Err(Error::invalid(
            key,
            "give either roll_stiffness_n_m_per_rad, or all of shear_modulus_pa, polar_moment_m4 and length_m (eq 8)",
        )),
    }
}
