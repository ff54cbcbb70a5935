//! Mass ratings (`[ratings]`) and load cases (`[[load_case]]`): a payload added to the vehicle
//! as written, which is the reference load, and the checks of both.

use super::mass::{Combination, sprung_axle_shares_kg};
use super::{Vehicle, VehicleSpec};
use crate::foundation::characteristic::Spring;
use crate::foundation::error::{Error, InFile, Result, check_positive};
use serde::{Deserialize, Serialize};

/// Mass ratings (`[ratings]`, kg): the gross vehicle mass (GVM, GVWR in US usage) and the gross
/// axle weight ratings (GAWR). An axle's load is its share of the sprung mass plus its unsprung
/// mass.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RatingsSpec {
    /// Gross vehicle mass, the largest permitted total mass (kg).
    pub gross_vehicle_mass_kg: f64,
    /// Gross axle weight rating of the front axle (kg).
    pub front_axle_kg: f64,
    /// Gross axle weight rating of the rear axle (kg).
    pub rear_axle_kg: f64,
    /// Where the ratings come from.
    #[serde(default)]
    pub source: String,
}

/// One load case (`[[load_case]]`): a payload added to the sprung mass of the vehicle as written.
///
/// Datum: `payload_x_m` is measured from the front axle line, positive rearwards (the rear axle
/// is at the wheelbase); `payload_y_m` positive to the left; `payload_cg_height_m` above the
/// road with the body at the design ride position of the reference load (the file's own).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LoadCaseSpec {
    /// Name, as `--load-case NAME` gives it.
    pub name: String,
    /// What the payload is and where its mass and position come from.
    #[serde(default)]
    pub source: String,
    /// Payload mass (kg), > 0.
    pub payload_kg: f64,
    /// Payload centre of gravity behind the front axle line (m), inside the body's footprint:
    /// `geometry.length_m` centred between the axles.
    pub payload_x_m: f64,
    /// Payload centre of gravity left of the centre line (m); only 0 is accepted (the lumped
    /// models and the full vehicle's statics are left-right symmetric).
    #[serde(default)]
    pub payload_y_m: f64,
    /// Payload centre of gravity height above the road (m), in (0, 2 x sprung CoG height].
    pub payload_cg_height_m: f64,
    /// Payload inertia about its own centre of gravity, [Ixx, Iyy, Izz] (kg m^2); absent: a point
    /// mass.
    #[serde(default, deserialize_with = "crate::foundation::io::exact_array_opt")]
    pub payload_inertia_kg_m2: Option<[f64; 3]>,
}

/// A load case applied to a vehicle: what the full vehicle needs to place the payload on the
/// rigid-body structure, which describes the reference (file's own) load.
#[derive(Debug, Clone, PartialEq)]
pub struct AppliedLoadCase {
    /// The case's name.
    pub name: String,
    /// Its index in the file's `[[load_case]]` list.
    pub index: usize,
    /// The vehicle file as written: the reference load.
    pub reference: Box<VehicleSpec>,
    /// Payload mass (kg).
    pub payload_kg: f64,
    /// Payload centre of gravity in the reference chassis frame (m): origin at the reference
    /// sprung centre of gravity, x forward, y left, z up.
    pub payload_position_m: [f64; 3],
    /// Payload inertia about its own centre of gravity (kg m^2).
    pub payload_inertia_kg_m2: [f64; 3],
    /// The loaded sprung centre of gravity in the reference chassis frame (m).
    pub cg_shift_m: [f64; 3],
}

impl Vehicle {
    /// `[ratings]` positive and the reference load within them; load-case names present and
    /// unique. A case's payload is checked when it is applied ([`Vehicle::with_load_case`]), so a
    /// file whose springs cannot carry a case still serves every other use.
    pub(super) fn check_ratings_and_cases(&self) -> Result<()> {
        if let Some(r) = &self.spec.ratings {
            check_positive("ratings.gross_vehicle_mass_kg", r.gross_vehicle_mass_kg)?;
            check_positive("ratings.front_axle_kg", r.front_axle_kg)?;
            check_positive("ratings.rear_axle_kg", r.rear_axle_kg)?;
            self.check_within_ratings("mass.total_kg", "the vehicle as written")?;
        }
        for (i, case) in self.spec.load_case.iter().enumerate() {
            if case.name.trim().is_empty() {
                return Err(Error::invalid(format!("load_case[{i}].name"), "must not be empty"));
            }
            if self.spec.load_case[..i].iter().any(|c| c.name == case.name) {
                return Err(Error::invalid(
                    format!("load_case[{i}].name"),
                    format!("case \"{}\" is named twice", case.name),
                ));
            }
            // Numbers finite on load; where the payload sits and what it does is checked when
            // the case is applied.
            let key = |k: &str| format!("load_case[{i}].{k}");
            check_positive(&key("payload_kg"), case.payload_kg)?;
            for (k, v) in [
                ("payload_x_m", case.payload_x_m),
                ("payload_y_m", case.payload_y_m),
                ("payload_cg_height_m", case.payload_cg_height_m),
            ] {
                if !v.is_finite() {
                    return Err(Error::invalid(key(k), format!("case \"{}\": must be finite, got {v}", case.name)));
                }
            }
            if case.payload_inertia_kg_m2.is_some_and(|i| i.iter().any(|x| !x.is_finite() || *x < 0.0)) {
                return Err(Error::invalid(
                    key("payload_inertia_kg_m2"),
                    format!("case \"{}\": each inertia must be finite and >= 0", case.name),
                ));
            }
        }
        Ok(())
    }

    /// Total mass and axle loads within `[ratings]` (1 g slack for rounding); errors at `key`.
    fn check_within_ratings(&self, key: &str, what: &str) -> Result<()> {
        let Some(r) = &self.spec.ratings else { return Ok(()) };
        let slack = 1e-3;
        let total = self.spec.mass.total_kg;
        if total > r.gross_vehicle_mass_kg + slack {
            return Err(Error::invalid(
                key,
                format!(
                    "{what}: total mass {total:.1} kg exceeds ratings.gross_vehicle_mass_kg = {} kg",
                    r.gross_vehicle_mass_kg
                ),
            ));
        }
        for ((name, load), rating) in
            ["front", "rear"].iter().zip(self.axle_loads_kg()).zip([r.front_axle_kg, r.rear_axle_kg])
        {
            if load > rating + slack {
                return Err(Error::invalid(
                    key,
                    format!("{what}: {name} axle load {load:.1} kg exceeds ratings.{name}_axle_kg = {rating} kg"),
                ));
            }
        }
        Ok(())
    }

    /// The names of the file's load cases, in file order.
    pub fn load_case_names(&self) -> Vec<String> {
        self.spec.load_case.iter().map(|c| c.name.clone()).collect()
    }

    /// The vehicle as written (the reference load, no load case), with the same strut scales.
    pub fn unloaded(&self) -> Vehicle {
        let Some(l) = &self.load_case else { return self.clone() };
        let spec = (*l.reference).clone();
        let mut front = self.front.clone();
        let mut rear = self.rear.clone();
        [front.sprung_mass_kg, rear.sprung_mass_kg] = sprung_axle_shares_kg(&spec);
        Vehicle { path: self.path.clone(), spec, front, rear, load_case: None }
    }

    /// The vehicle file as written (the reference load), also when a load case is applied.
    pub fn reference_spec(&self) -> &VehicleSpec {
        self.load_case.as_ref().map_or(&self.spec, |l| &l.reference)
    }

    /// The vehicle with the load case `name` applied to the vehicle as written: its payload
    /// added to the sprung mass, the sprung centre of gravity and inertias combined (parallel-axis
    /// theorem), each axle's sprung mass from the new centre of gravity. The struts keep their
    /// stops where the reference load put them, so the static compression grows and the travel
    /// left to the bump stop shrinks by as much. Scales already applied are kept. An unknown name
    /// is an error at key `load_case` listing the known ones.
    pub fn with_load_case(&self, name: &str) -> Result<Vehicle> {
        let cases = &self.reference_spec().load_case;
        match cases.iter().position(|c| c.name == name) {
            Some(i) => self.apply_load_case(i).in_file(&self.path),
            None => {
                let known: Vec<String> = cases.iter().map(|c| format!("\"{}\"", c.name)).collect();
                Err(Error::input(
                    &self.path,
                    "load_case",
                    if known.is_empty() {
                        format!("no load case \"{name}\": the file has none")
                    } else {
                        format!("no load case \"{name}\"; the file has {}", known.join(", "))
                    },
                ))
            }
        }
    }

    /// [`Vehicle::with_load_case`] of the case at `index`, with its checks (errors without the
    /// file: the caller names it).
    fn apply_load_case(&self, index: usize) -> Result<Vehicle> {
        let reference = self.reference_spec().clone();
        let case = &reference.load_case[index];
        let key = |k: &str| format!("load_case[{index}].{k}");
        let why = |reason: String| format!("case \"{}\": {reason}", case.name);
        let m_p = case.payload_kg;
        if !m_p.is_finite() || m_p <= 0.0 {
            return Err(Error::invalid(key("payload_kg"), why(format!("must be a positive mass, got {m_p}"))));
        }
        let g = &reference.geometry;
        let wheelbase = g.cg_to_front_axle_m + g.cg_to_rear_axle_m;
        // The body's footprint: length_m centred between the axles (as the cone check has it).
        let (x_lo, x_hi) = (0.5 * (wheelbase - g.length_m), 0.5 * (wheelbase + g.length_m));
        let x_p = case.payload_x_m;
        if !x_p.is_finite() || x_p < x_lo || x_p > x_hi {
            return Err(Error::invalid(
                key("payload_x_m"),
                why(format!(
                    "{x_p} m behind the front axle lies outside the vehicle (its {} m length spans [{x_lo:.3}, {x_hi:.3}] m)",
                    g.length_m
                )),
            ));
        }
        if case.payload_y_m != 0.0 {
            return Err(Error::invalid(
                key("payload_y_m"),
                why(format!(
                    "{} m: only 0 is accepted (the lumped models and the full vehicle's statics are left-right symmetric)",
                    case.payload_y_m
                )),
            ));
        }
        let h_p = case.payload_cg_height_m;
        let h_max = 2.0 * g.sprung_cg_height_m;
        if !h_p.is_finite() || h_p <= 0.0 || h_p > h_max {
            return Err(Error::invalid(
                key("payload_cg_height_m"),
                why(format!(
                    "{h_p} m lies outside the vehicle: it must be above the road and at most twice the sprung centre of gravity height ({h_max} m)"
                )),
            ));
        }
        let inertia_p = case.payload_inertia_kg_m2.unwrap_or([0.0; 3]);
        if inertia_p.iter().any(|i| !i.is_finite() || *i < 0.0) {
            return Err(Error::invalid(
                key("payload_inertia_kg_m2"),
                why("each inertia must be finite and >= 0".into()),
            ));
        }
        // A physical bound: every mass element of the payload lies inside the body, within
        // d = sqrt(L^2 + W^2 + (2 h_cg)^2) (the body's length and width, and the height bound
        // of payload_cg_height_m) of any axis through the payload's centre of gravity, so each
        // moment is at most m_p d^2. And the moments about three orthogonal axes obey the
        // triangle inequality, I_xx + I_yy - I_zz = 2 sum(m z^2) >= 0 (and its permutations).
        let d2 = g.length_m.powi(2) + g.width_m.powi(2) + (2.0 * g.sprung_cg_height_m).powi(2);
        let i_max = m_p * d2;
        if let Some((axis, v)) = ["Ixx", "Iyy", "Izz"].iter().zip(inertia_p).find(|(_, v)| *v > i_max) {
            return Err(Error::invalid(
                key("payload_inertia_kg_m2"),
                why(format!(
                    "{axis} = {v} kg m^2 exceeds what a {m_p} kg payload inside the body can have: m d^2 = {i_max:.1} kg m^2 (d = {:.3} m, the diagonal of length_m, width_m and twice sprung_cg_height_m)",
                    d2.sqrt()
                )),
            ));
        }
        let [ixx, iyy, izz] = inertia_p;
        let tolerance = 1e-9 * (ixx + iyy + izz);
        if ixx + iyy < izz - tolerance || iyy + izz < ixx - tolerance || izz + ixx < iyy - tolerance {
            return Err(Error::invalid(
                key("payload_inertia_kg_m2"),
                why(format!(
                    "[{ixx}, {iyy}, {izz}] kg m^2: no body has these moments, each must be at most the sum of the other two (I_xx + I_yy - I_zz = 2 sum m z^2 >= 0)"
                )),
            ));
        }
        // Combined sprung mass, centre of gravity and inertias (reference chassis frame: origin
        // at the reference sprung CoG, x forward, z up).
        let p = [g.cg_to_front_axle_m - x_p, case.payload_y_m, h_p - g.sprung_cg_height_m];
        let combined = Combination::new(reference.mass.sprung_kg, m_p, p);
        let c = combined.cg_m;
        let i = &reference.inertia;
        let mut spec = reference.clone();
        spec.mass.sprung_kg = combined.mass_kg;
        spec.mass.total_kg = reference.mass.total_kg + m_p;
        spec.geometry.cg_to_front_axle_m = g.cg_to_front_axle_m - c[0];
        spec.geometry.cg_to_rear_axle_m = wheelbase - spec.geometry.cg_to_front_axle_m;
        spec.geometry.sprung_cg_height_m = g.sprung_cg_height_m + c[2];
        [spec.inertia.sprung_roll_kg_m2, spec.inertia.sprung_pitch_kg_m2, spec.inertia.sprung_yaw_kg_m2] =
            combined.moments_kg_m2([i.sprung_roll_kg_m2, i.sprung_pitch_kg_m2, i.sprung_yaw_kg_m2], inertia_p);
        spec.inertia.sprung_xz_kg_m2 = i.sprung_xz_kg_m2 + combined.product_xz_transfer_kg_m2();
        let mut front = self.front.clone();
        let mut rear = self.rear.clone();
        [front.sprung_mass_kg, rear.sprung_mass_kg] = sprung_axle_shares_kg(&spec);
        let applied = AppliedLoadCase {
            name: case.name.clone(),
            index,
            reference: Box::new(reference.clone()),
            payload_kg: m_p,
            payload_position_m: p,
            payload_inertia_kg_m2: inertia_p,
            cg_shift_m: c,
        };
        let loaded = Vehicle { path: self.path.clone(), spec, front, rear, load_case: Some(applied) };
        loaded.check_within_ratings(&key("payload_kg"), &format!("case \"{}\"", case.name))?;
        // Statics (moment balance about the axles): a payload far enough beyond one axle lifts
        // the other off the road; every later number (compressions, frequencies, cornering
        // stiffness) would be negative, infinite or NaN.
        for ((name, other), share) in
            [("front", "rear"), ("rear", "front")].iter().zip([loaded.front.sprung_mass_kg, loaded.rear.sprung_mass_kg])
        {
            if !(share.is_finite() && share > 0.0) {
                return Err(Error::invalid(
                    key("payload_x_m"),
                    why(format!(
                        "{m_p} kg at {x_p} m behind the front axle leaves the {name} axle a sprung load of {share:.1} kg: the vehicle tips about its {other} axle"
                    )),
                ));
            }
        }
        for (name, axle) in [("front", &loaded.front), ("rear", &loaded.rear)] {
            let load = axle.corner_sprung_load_n();
            let x = axle.strut.spring.compression_for_force_m(load);
            if let Some(b) = &axle.strut.bump
                && x >= b.contact_compression_m
            {
                return Err(Error::invalid(
                    key("payload_kg"),
                    why(format!(
                        "bottoms the {name} spring at rest: {load:.0} N a corner compresses it {:.1} mm, onto its bump stop (contact at {:.1} mm)",
                        1e3 * x,
                        1e3 * b.contact_compression_m
                    )),
                ));
            }
            if !x.is_finite() {
                return Err(Error::invalid(
                    key("payload_kg"),
                    why(format!("the {name} spring's static compression under {load:.0} N a corner is {x} m")),
                ));
            }
            if let Spring::Table(t) = &axle.strut.spring
                && x > t.x()[t.x().len() - 1]
            {
                return Err(Error::invalid(
                    key("payload_kg"),
                    why(format!(
                        "the {name} spring cannot carry it: {load:.0} N a corner lies beyond its table's last force ({} N)",
                        t.y()[t.y().len() - 1]
                    )),
                ));
            }
        }
        Ok(loaded)
    }
}
