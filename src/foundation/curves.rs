//! The optimised-characteristics file (`optimised.toml`) written by `ridelab optimise` and
//! `ridelab study`, read back by the full-vehicle runs: per axle, the two scaling coefficients
//! (eq 15) and the resulting curves in the vehicle-file format.

use crate::foundation::characteristic::{DamperSpec, Scales, SpringSpec};
use crate::foundation::error::{Error, InFile, Result, check_range};
use crate::foundation::vehicle::{AxlePosition, AxleSpec, Vehicle};
use serde::{Deserialize, Serialize};
use std::path::Path;

impl SpringSpec {
    /// The spring with its force scaled by `c` (eq 15), written exactly.
    pub fn scaled(&self, c: f64) -> SpringSpec {
        match self {
            SpringSpec::Linear { rate_n_per_m } => SpringSpec::Linear { rate_n_per_m: c * rate_n_per_m },
            SpringSpec::Table { compression_m, force_n } => SpringSpec::Table {
                compression_m: compression_m.clone(),
                force_n: force_n.iter().map(|f| c * f).collect(),
            },
        }
    }
}

impl DamperSpec {
    /// The damper with its force scaled by `c` (eq 15), written exactly.
    pub fn scaled(&self, c: f64) -> DamperSpec {
        match self {
            DamperSpec::Linear { coefficient_n_s_per_m } => {
                DamperSpec::Linear { coefficient_n_s_per_m: c * coefficient_n_s_per_m }
            }
            DamperSpec::Exponential { a_n, k_s_per_m, b_n, q_s_per_m } => {
                DamperSpec::Exponential { a_n: c * a_n, k_s_per_m: *k_s_per_m, b_n: c * b_n, q_s_per_m: *q_s_per_m }
            }
            DamperSpec::Table { velocity_m_s, force_n } => DamperSpec::Table {
                velocity_m_s: velocity_m_s.clone(),
                force_n: force_n.iter().map(|f| c * f).collect(),
            },
        }
    }
}

/// Optimised curves of one axle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxleCurves {
    /// Lumped model that chose them (`quarter` or `half`).
    pub model: String,
    /// Spring scale C_k.
    pub spring_scale: f64,
    /// Damper scale C_c.
    pub damper_scale: f64,
    /// Objective of the base design.
    pub objective_initial: f64,
    /// Objective of the optimised design.
    pub objective_final: f64,
    /// The scaled spring (informative: the scales are what is applied).
    pub spring: SpringSpec,
    /// The scaled damper (informative).
    pub damper: DamperSpec,
}

impl AxleCurves {
    /// The curves of `axle` scaled by `scales`.
    pub fn new(model: &str, axle: &AxleSpec, scales: Scales, objective_initial: f64, objective_final: f64) -> Self {
        AxleCurves {
            model: model.to_string(),
            spring_scale: scales.spring,
            damper_scale: scales.damper,
            objective_initial,
            objective_final,
            spring: axle.spring.scaled(scales.spring),
            damper: axle.damper.scaled(scales.damper),
        }
    }

    /// The scales.
    pub fn scales(&self) -> Scales {
        Scales { spring: self.spring_scale, damper: self.damper_scale }
    }
}

/// A design: the spring and damper scales (seed eq 15) of both axles, the value a ride or a
/// map cell is run with. `CurvesFile::design` reads one from `optimised.toml`; an axle the file
/// does not hold stays at the base curves (scales 1, 1).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Design {
    /// Front axle's scales.
    pub front: Scales,
    /// Rear axle's scales.
    pub rear: Scales,
}

impl Design {
    /// The scales of `axle`.
    pub fn get(&self, axle: AxlePosition) -> Scales {
        match axle {
            AxlePosition::Front => self.front,
            AxlePosition::Rear => self.rear,
        }
    }

    /// This design with `axle` at `scales`.
    pub fn with(mut self, axle: AxlePosition, scales: Scales) -> Design {
        match axle {
            AxlePosition::Front => self.front = scales,
            AxlePosition::Rear => self.rear = scales,
        }
        self
    }

    /// `vehicle` with this design's scales on both axles.
    pub fn apply(&self, vehicle: &Vehicle) -> Vehicle {
        vehicle.with_scales(AxlePosition::Front, self.front).with_scales(AxlePosition::Rear, self.rear)
    }
}

/// An `optimised.toml` file.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CurvesFile {
    /// Vehicle file the base curves came from.
    pub vehicle: String,
    /// Front axle, if optimised.
    pub front: Option<AxleCurves>,
    /// Rear axle, if optimised.
    pub rear: Option<AxleCurves>,
}

impl CurvesFile {
    /// Reads and checks a curves file.
    pub fn load(path: &Path) -> Result<CurvesFile> {
        let f: CurvesFile = crate::foundation::io::read_toml(path)?;
        f.check().in_file(path)?;
        Ok(f)
    }

    /// Each axle's scales in range, and at least one axle.
    fn check(&self) -> Result<()> {
        let f = self;
        for (name, axle) in [("front", &f.front), ("rear", &f.rear)] {
            if let Some(a) = axle {
                check_range(&format!("{name}.spring_scale"), a.spring_scale, 1e-3, 100.0)?;
                check_range(&format!("{name}.damper_scale"), a.damper_scale, 1e-3, 100.0)?;
            }
        }
        if f.front.is_none() && f.rear.is_none() {
            return Err(Error::invalid("front", "the file holds neither [front] nor [rear] curves"));
        }
        Ok(())
    }

    /// Writes the file.
    pub fn save(&self, path: &Path) -> Result<()> {
        let body = toml::to_string(self).map_err(|e| Error::input(path, "document", e))?;
        let text = format!(
            "# Optimised suspension characteristics written by ridelab {}.\n\
             # The scales (seed eq 15) are applied to the vehicle's base curves; the curves below\n\
             # are those base curves already scaled, for reference and plotting.\n{body}",
            env!("CARGO_PKG_VERSION")
        );
        crate::foundation::io::write_text(path, &text)
    }

    /// Sets one axle.
    pub fn set(&mut self, position: AxlePosition, curves: AxleCurves) {
        match position {
            AxlePosition::Front => self.front = Some(curves),
            AxlePosition::Rear => self.rear = Some(curves),
        }
    }

    /// Checks that this file belongs to `vehicle`: each axle's `model` is
    /// `quarter` or `half` (the lumped model that chose its scales), and its curves are
    /// `vehicle`'s base curves scaled by its scales (to 1e-9 relative), so a file written for
    /// another vehicle, a swapped axle or an edited curve is refused; the file's `vehicle`, when it
    /// names a file that exists, is the same file. The scales are what is applied. The caller that read the file names it
    /// ([`crate::foundation::error::InFile::in_file`]).
    pub fn check_against(&self, vehicle: &Vehicle) -> Result<()> {
        if let (Ok(a), Ok(b)) = (Path::new(&self.vehicle).canonicalize(), vehicle.path.canonicalize())
            && a != b
        {
            return Err(Error::invalid(
                "vehicle",
                format!("written for {}, not for {}", self.vehicle, vehicle.path.display()),
            ));
        }
        for (name, axle, base) in
            [("front", &self.front, &vehicle.spec.front), ("rear", &self.rear, &vehicle.spec.rear)]
        {
            let Some(a) = axle else { continue };
            if a.model != "quarter" && a.model != "half" {
                return Err(Error::invalid(
                    format!("{name}.model"),
                    format!(
                        "must be \"quarter\" or \"half\" (the lumped model that chose the scales), got {:?}",
                        a.model
                    ),
                ));
            }
            let scaled = AxleCurves::new(&a.model, base, a.scales(), a.objective_initial, a.objective_final);
            for (part, got, want, scale) in [
                ("spring", to_json(&a.spring), to_json(&scaled.spring), a.spring_scale),
                ("damper", to_json(&a.damper), to_json(&scaled.damper), a.damper_scale),
            ] {
                if !nearly_equal(&got, &want) {
                    return Err(Error::invalid(
                        format!("{name}.{part}"),
                        format!(
                            "is not the {name} {part} of {} scaled by {scale} (an edited curve, a swapped axle or another vehicle's file)",
                            vehicle.path.display()
                        ),
                    ));
                }
            }
        }
        Ok(())
    }

    /// The design this file holds (an axle it lacks at scales 1, 1).
    pub fn design(&self) -> Design {
        Design {
            front: self.front.as_ref().map_or(Scales::default(), AxleCurves::scales),
            rear: self.rear.as_ref().map_or(Scales::default(), AxleCurves::scales),
        }
    }

    /// `vehicle` with the scales of every axle in this file applied.
    pub fn apply(&self, vehicle: &Vehicle) -> Vehicle {
        let mut v = vehicle.clone();
        if let Some(f) = &self.front {
            v = v.with_scales(AxlePosition::Front, f.scales());
        }
        if let Some(r) = &self.rear {
            v = v.with_scales(AxlePosition::Rear, r.scales());
        }
        v
    }
}

fn to_json<T: Serialize>(v: &T) -> serde_json::Value {
    serde_json::to_value(v).expect("curves serialise")
}

/// Equal structure, equal strings, numbers equal to 1e-9 relative.
fn nearly_equal(a: &serde_json::Value, b: &serde_json::Value) -> bool {
    use serde_json::Value;
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (x.as_f64().unwrap_or(f64::NAN), y.as_f64().unwrap_or(f64::NAN));
            (x - y).abs() <= 1e-9 * x.abs().max(y.abs()).max(1e-12)
        }
        (Value::Array(x), Value::Array(y)) => x.len() == y.len() && x.iter().zip(y).all(|(x, y)| nearly_equal(x, y)),
        (Value::Object(x), Value::Object(y)) => {
            x.len() == y.len() && x.iter().all(|(k, v)| y.get(k).is_some_and(|w| nearly_equal(v, w)))
        }
        _ => a == b,
    }
}
