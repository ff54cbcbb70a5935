//! The tyre seam of the full vehicle: [`TyreModel`], the force law alone (slips, load and camber
//! in, longitudinal and lateral force out, with the model's own slip relaxation and low-speed
//! damping), and [`load`], the one place where a model name of the vehicle file
//! (`[full_vehicle.tyre] model = ".."`) becomes a model. The contact kinematics (where the tyre
//! touches the road, its contact frame, the slip velocities, the wheel spin and the brake
//! sensors) belong to the simulation (`verification::sim::tyres`), which sees only this trait.
//!
//! Models:
//! - `magic_formula`: [`MagicFormula`], Pacejka's MF 5.2 / PAC2002 from an ADAMS `.tir` file
//!   (module [`super`]);
//! - `linear`: [`linear::LinearTyre`], a linear tyre saturating at `μ F_z`, a test model that
//!   proves the seam against the linear single-track model (not a tyre to draw conclusions from).
//!
//! A new model is its own file (here under `model/`) and one arm of the match in [`load`].

pub mod linear;

use super::{MagicFormula, SlipState, TyreForces, read_tir};
use crate::foundation::error::{Error, Result};
use std::path::Path;
use std::sync::Arc;

/// A tyre's force law in the ISO 8855 wheel axes of the module [`super`]: `κ`, `α`, `F_z`, `γ`
/// of a left-hand tyre in, `F_x`, `F_y` out. The simulation mirrors it for right-hand tyres.
pub trait TyreModel: std::fmt::Debug + Send + Sync {
    /// Free (unloaded) radius R_0 (m).
    fn unloaded_radius_m(&self) -> f64;

    /// The key of the free radius in the model's parameter file, for errors that name it.
    fn unloaded_radius_key(&self) -> &'static str;

    /// Peak friction coefficient at the nominal load: the friction guard's scale.
    fn peak_friction(&self) -> f64;

    /// Cornering stiffness `-∂F_y/∂α` at `α = 0`, camber 0 (N/rad) at load `fz_n`: the linear
    /// single-track model's tyre.
    fn cornering_stiffness_n_per_rad(&self, fz_n: f64) -> f64;

    /// Advances the relaxed slips `slip` over `dt_s` (s) from the wheel-centre forward speed
    /// `v_x_m_s`, the longitudinal slip velocity `v_sx_m_s = v_x - Ω R_e` and the lateral
    /// contact-point velocity `v_sy_m_s` (m/s).
    fn relax(&self, slip: &mut SlipState, v_x_m_s: f64, v_sx_m_s: f64, v_sy_m_s: f64, dt_s: f64);

    /// Steady-state forces (N) at slip ratio `kappa`, slip angle `alpha_rad`, load `fz_n` and
    /// camber `camber_rad`; zero for `F_z <= 0`.
    fn combined(&self, kappa: f64, alpha_rad: f64, fz_n: f64, camber_rad: f64) -> TyreForces;

    /// `f` with the model's low-speed damping of the contact patch added (at speed `v_x_m_s`,
    /// slip velocities `v_sx_m_s`, `v_sy_m_s`); a model without one returns `f`.
    fn with_low_speed_damping(
        &self,
        f: TyreForces,
        fz_n: f64,
        v_x_m_s: f64,
        v_sx_m_s: f64,
        v_sy_m_s: f64,
    ) -> TyreForces {
        let _ = (fz_n, v_x_m_s, v_sx_m_s, v_sy_m_s);
        f
    }
}

/// The Magic Formula's own equations (module [`super`]; [`MagicFormula::relax`],
/// [`MagicFormula::combined`], [`MagicFormula::with_low_speed_damping`]).
impl TyreModel for MagicFormula {
    fn unloaded_radius_m(&self) -> f64 {
        self.unloaded_radius_m
    }

    fn unloaded_radius_key(&self) -> &'static str {
        "DIMENSION.UNLOADED_RADIUS"
    }

    fn peak_friction(&self) -> f64 {
        MagicFormula::peak_friction(self)
    }

    fn cornering_stiffness_n_per_rad(&self, fz_n: f64) -> f64 {
        MagicFormula::cornering_stiffness_n_per_rad(self, fz_n)
    }

    fn relax(&self, slip: &mut SlipState, v_x_m_s: f64, v_sx_m_s: f64, v_sy_m_s: f64, dt_s: f64) {
        MagicFormula::relax(self, slip, v_x_m_s, v_sx_m_s, v_sy_m_s, dt_s)
    }

    fn combined(&self, kappa: f64, alpha_rad: f64, fz_n: f64, camber_rad: f64) -> TyreForces {
        MagicFormula::combined(self, kappa, alpha_rad, fz_n, camber_rad)
    }

    fn with_low_speed_damping(
        &self,
        f: TyreForces,
        fz_n: f64,
        v_x_m_s: f64,
        v_sx_m_s: f64,
        v_sy_m_s: f64,
    ) -> TyreForces {
        MagicFormula::with_low_speed_damping(self, f, fz_n, v_x_m_s, v_sx_m_s, v_sy_m_s)
    }
}

/// The model names [`load`] knows.
pub const MODELS: [&str; 2] = ["magic_formula", "linear"];

/// The tyre model `model` with its parameters read from `file`: the registration of every model.
/// An unknown name is an error at `key` ([`Error::Invalid`]: the caller names the vehicle file that
/// gave the name).
pub fn load(model: &str, file: &Path, key: &str) -> Result<Arc<dyn TyreModel>> {
    Ok(match model {
        "magic_formula" => Arc::new(read_tir(file)?),
        "linear" => Arc::new(linear::LinearTyre::load(file)?),
        _ => {
            return Err(Error::invalid(key, format!("unknown tyre model `{model}` (known: {})", MODELS.join(", "))));
        }
    })
}
