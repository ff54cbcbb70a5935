//! Pacejka Magic Formula tyre in the MF 5.2 / PAC2002 form of MSC ADAMS: steady-state
//! longitudinal and lateral force in pure and combined slip, first-order slip relaxation, and the
//! ADAMS `.tir` property file. The equations are those of Pacejka, *Tire and Vehicle Dynamics*
//! (2nd ed. 2006, section 4.3.2) without turn slip and speed dependence (all ζ_i = 1,
//! λ'_μ = λ_μ), with camber entering as in PAC2002 (PHY3, `1 - PKY3 |γ|`, `1 - PDY3 γ²`).
//!
//! Every force is the Magic Formula of its slip `x + S_H`,
//! `F = D sin(C atan(B x - E (B x - atan(B x)))) + S_V` with `B = K / (C D)`, whose coefficients
//! depend on the load through `df_z = (F_z - F'_z0) / F'_z0`, `F'_z0 = λ_Fz0 F_z0`, and on camber.
//! Combined slip weights the pure-slip forces, `F_x = G_xα F_x0` and `F_y = G_yκ F_y0 + S_Vyκ`.
//! The equations are written out on [`MagicFormula::pure_longitudinal_n`],
//! [`MagicFormula::pure_lateral_n`] and [`MagicFormula::combined`].
//!
//! # Axes and signs: ISO 8855 (the TYDEX W-axis system of ADAMS)
//!
//! x points forward along the wheel heading, y to the left, z up, at the contact point.
//! - `v_x`: forward speed of the wheel centre along x; `v_sx = v_x - Ω R_e`: longitudinal slip
//!   velocity of the contact point (positive when the patch slides forward, i.e. braking);
//!   `v_sy`: lateral velocity of the contact point (positive to the left).
//! - Slip ratio `κ = -v_sx / |v_x|`: positive driving, negative braking, `-1` for a locked wheel.
//! - Slip angle `α = atan(v_sy / |v_x|)`: the angle from the heading to the contact point's
//!   velocity, positive when the patch moves to the left of the heading.
//! - Camber (inclination) `γ`: right-handed about x, so positive when the wheel top leans to the
//!   right (-y).
//! - Forces act on the tyre from the road in these axes. `F_x` has the sign of κ (driving pushes
//!   forward). `F_y` has the sign opposite to α, `F_y ≈ -K_y α`: a patch sliding to the left is
//!   pushed to the right. A front wheel steered left by δ on a car running straight sees
//!   `α = -δ` and `F_y > 0`, toward the turn centre. Camber thrust points to where the wheel top
//!   leans (`γ > 0` gives `F_y < 0`). Using `|v_x|` keeps both forces opposing the sliding when
//!   the wheel rolls backwards.
//!
//! These are the signs of ADAMS PAC2002 files, so coefficients are used exactly as written:
//! `K_y = B C D < 0` and `K_x > 0`. Parameter set B has `D_y < 0` and set A has `D_y > 0`;
//! `D sin(C atan(B x ...))` does not change when B and D both change sign, so both give the
//! same ISO behaviour (tests check it). [`read_tir`] rejects a file whose `K_y(F_z0)` is positive
//! or whose `K_x(F_z0)` is negative (another sign convention). The coefficients are the same on
//! every wheel; ridelab does not mirror left-hand and right-hand tyres (ADAMS `TYRESIDE`).
//!
//! # Guards
//!
//! - `F_z <= 0` (wheel off the ground) gives zero force. Loads above [`FZ_LIMIT_RATIO`] `F'_z0`
//!   are evaluated at that limit, because the fitted polynomials in df_z are not fit to be
//!   extrapolated (set B's μ_y would change sign at df_z = 6.8).
//! - Camber is clamped to ±π/2, and `B x` to ±1e12, where atan is ±π/2 to double precision.
//!   So every finite input gives a finite force.
//! - Relaxed slips are bounded by the deflection friction can hold ([`MagicFormula::relax`]).
//! - `E <= 1` (Pacejka), and the combined-slip weights are kept `>= 0`. With `C_xα > 1` the raw
//!   cosine turns negative at large slip angle (set A: beyond α = 26° at κ = 0, 44° at κ = 0.1),
//!   which would reverse F_x.
//!
//! # Parameter sets
//!
//! - [`MagicFormula::commonroad`], set A: the tyre of the CommonRoad vehicle models (from the
//!   ADAMS handbook), which `vehicles/van-commonroad.toml` uses. CommonRoad keeps the reduced form
//!   `K_y = p_Ky1 F_z`; ridelab writes it in PAC2002 form with `PKY2 = 100`,
//!   `PKY1 = 50 p_Ky1`, so that `PKY1 F_z0 sin(2 atan(F_z / (PKY2 F_z0))) = p_Ky1 F_z / (1 + x²)`,
//!   `x = F_z / (100 F_z0)`. That is within 0.16 % of the reduced form up to the load limit.
//!   CommonRoad multiplies the shifts S_Hy and S_Vy by sign(γ), so it has no ply-steer or
//!   conicity force at zero camber. ridelab applies PAC2002 as written, which leaves a residual
//!   `F_y(0, 0) ≈ -0.021 F_z`; for γ > 0 the two agree. F_z0 = 3600 N, the van's static wheel
//!   load (front 3876 N, rear 3376 N), is ridelab's choice. It affects nothing but the load
//!   limit, because the set has no df_z terms. R_0 = 0.344 m is CommonRoad's R_w. The
//!   relaxation lengths are those of the same ADAMS handbook tyre as listed in CommonRoad's
//!   MATLAB vehicle-model code (PTX1 2.3657, PTY1 2.1439, PTY2 1.9829), evaluated at that tyre's
//!   nominal load (σ_κ = PTX1 R_0 = 0.814 m, σ_α = 0.593 m). The full handbook set (also in
//!   OpenTire's PAC2002 defaults) has FNOMIN 4850 N, PKY2 2.0012 and load terms. ridelab keeps
//!   CommonRoad's subset so that the van matches CommonRoad's models.
//! - [`MagicFormula::pacejka_205_60r15`], set B: Pacejka (2006) Table A3.1, 205/60R15,
//!   F_z0 = 4000 N, R_0 = 0.313 m. The table was fitted with the book's extended model. At zero
//!   camber that model is identical to PAC2002 (with PKY4 = 2). With camber it is not: the
//!   book's camber stiffness p_Ky6, p_Ky7 has no PAC2002 counterpart, and PDY3 and PKY3 enter
//!   differently. So in PAC2002 this set's camber thrust comes from PVY3 and PVY4 alone. The
//!   table gives no relaxation lengths, so ridelab scales the ADAMS handbook tyre's σ/R_0 to
//!   this R_0: σ_κ = 2.3657 R_0 = 0.740 m and σ_α = 1.724 R_0 = 0.540 m. REX1 and REY1 are not
//!   in the table and are 0. The shipped van's `van-pacejka2006.tir` is this set with
//!   UNLOADED_RADIUS 0.344 m and LKY 1.88 (docs/formats.md, "Tyres").

pub mod forces;
pub mod model;
pub mod parameter_sets;
pub mod rig;
pub mod tir;

pub use model::TyreModel;
pub use tir::{parse_tir, read_tir};

use serde::{Deserialize, Serialize};

/// Loads above `FZ_LIMIT_RATIO` `F'_z0` are evaluated at that load.
pub const FZ_LIMIT_RATIO: f64 = 4.0;

/// Guard against division by zero in `B = K / (C D)` and in the G normalisation.
const TINY: f64 = 1e-12;
/// Limit of `|B x|`: beyond it atan(B x) is ±π/2 to double precision.
const HUGE: f64 = 1e12;
/// Least speed in [`MagicFormula::relax`] should `vx_low_m_s` be set to zero.
const SPEED_FLOOR_M_S: f64 = 1e-6;

fn zero() -> f64 {
    0.0
}

fn one() -> f64 {
    1.0
}

fn two() -> f64 {
    2.0
}

macro_rules! default_value {
    ("zero") => {
        0.0
    };
    ("one") => {
        1.0
    };
    ("two") => {
        2.0
    };
}

/// Defines [`MagicFormula`] from one table of coefficients: field, `.tir` section and key, serde
/// default (0, or 1 for scaling factors, 2 for PKY4) and description. The same table drives
/// [`read_tir`] and [`MagicFormula::to_tir`], so the three cannot disagree.
macro_rules! magic_formula {
    ($($section:literal => { $($(#[doc = $doc:literal])+ $field:ident $key:literal $default:tt,)+ })+) => {
        /// MF 5.2 / PAC2002 tyre parameters, named as in a `.tir` file (lower case). The
        /// coefficients are dimensionless unless their description gives a unit. A coefficient
        /// missing from a serde document or `.tir` file is 0; scaling factors λ default to 1,
        /// and PKY4 to 2 (the PAC2002 constant).
        #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
        #[serde(deny_unknown_fields)]
        pub struct MagicFormula {
            /// Nominal load F_z0 (N), `[VERTICAL] FNOMIN`.
            pub fz0_n: f64,
            /// Unloaded radius R_0 (m), `[DIMENSION] UNLOADED_RADIUS`.
            pub unloaded_radius_m: f64,
            /// Longitudinal relaxation length σ_κ (m), independent of load; in `.tir` files
            /// `PTX1 R_0 LSGKP`, the PAC2002 σ_κ at F'_z0.
            pub relaxation_length_x_m: f64,
            /// Lateral relaxation length σ_α (m), independent of load; in `.tir` files
            /// `PTY1 sin(2 atan(1 / PTY2)) R_0 LFZO LSGAL`, the PAC2002 σ_α at F'_z0, camber 0.
            pub relaxation_length_y_m: f64,
            /// Low-speed floor v_min (m/s) of [`MagicFormula::relax`], `[MODEL] VXLOW`
            /// (default 1).
            #[serde(default = "one")]
            pub vx_low_m_s: f64,
            $($(
                $(#[doc = $doc])+
                #[serde(default = $default)]
                pub $field: f64,
            )+)+
        }

        impl MagicFormula {
            /// Parameters with every coefficient at its default.
            fn with_defaults(
                fz0_n: f64,
                unloaded_radius_m: f64,
                relaxation_length_x_m: f64,
                relaxation_length_y_m: f64,
            ) -> Self {
                MagicFormula {
                    fz0_n,
                    unloaded_radius_m,
                    relaxation_length_x_m,
                    relaxation_length_y_m,
                    vx_low_m_s: 1.0,
                    $($($field: default_value!($default),)+)+
                }
            }

            /// Every coefficient as (section, key, value, description), in file order.
            fn coefficients(&self) -> Vec<(&'static str, &'static str, f64, &'static str)> {
                vec![$($(($section, $key, self.$field, concat!($($doc),+)),)+)+]
            }

            /// The coefficient stored under `[section] key`.
            fn coefficient_mut(&mut self, section: &str, key: &str) -> Option<&mut f64> {
                match (section, key) {
                    $($(($section, $key) => Some(&mut self.$field),)+)+
                    _ => None,
                }
            }
        }
    };
}

magic_formula! {
    "SCALING_COEFFICIENTS" => {
        /// Scale factor of the nominal load (lambda_Fz0).
        lfzo "LFZO" "one",
        /// Scale factor of the F_x shape factor (lambda_Cx).
        lcx "LCX" "one",
        /// Scale factor of the F_x peak friction coefficient, road friction (lambda_mux).
        lmux "LMUX" "one",
        /// Scale factor of the F_x curvature factor (lambda_Ex).
        lex "LEX" "one",
        /// Scale factor of the slip stiffness (lambda_Kx).
        lkx "LKX" "one",
        /// Scale factor of the F_x horizontal shift (lambda_Hx).
        lhx "LHX" "one",
        /// Scale factor of the F_x vertical shift (lambda_Vx).
        lvx "LVX" "one",
        /// Scale factor of camber for F_x (lambda_gammax).
        lgax "LGAX" "one",
        /// Scale factor of the F_y shape factor (lambda_Cy).
        lcy "LCY" "one",
        /// Scale factor of the F_y peak friction coefficient, road friction (lambda_muy).
        lmuy "LMUY" "one",
        /// Scale factor of the F_y curvature factor (lambda_Ey).
        ley "LEY" "one",
        /// Scale factor of the cornering stiffness (lambda_Ky).
        lky "LKY" "one",
        /// Scale factor of the F_y horizontal shift (lambda_Hy).
        lhy "LHY" "one",
        /// Scale factor of the F_y vertical shift (lambda_Vy).
        lvy "LVY" "one",
        /// Scale factor of camber for F_y (lambda_gammay).
        lgay "LGAY" "one",
        /// Scale factor of alpha influence on F_x (lambda_xalpha).
        lxal "LXAL" "one",
        /// Scale factor of kappa influence on F_y (lambda_ykappa).
        lyka "LYKA" "one",
        /// Scale factor of the kappa-induced side force (lambda_Vykappa).
        lvyka "LVYKA" "one",
    }
    "LONGITUDINAL_COEFFICIENTS" => {
        /// Shape factor C_x.
        pcx1 "PCX1" "zero",
        /// Longitudinal friction mu_x at F_z0.
        pdx1 "PDX1" "zero",
        /// Variation of mu_x with load.
        pdx2 "PDX2" "zero",
        /// Variation of mu_x with camber squared (1/rad^2).
        pdx3 "PDX3" "zero",
        /// Curvature E_x at F_z0.
        pex1 "PEX1" "zero",
        /// Variation of E_x with load.
        pex2 "PEX2" "zero",
        /// Variation of E_x with load squared.
        pex3 "PEX3" "zero",
        /// Factor in E_x while driving.
        pex4 "PEX4" "zero",
        /// Slip stiffness K_x/F_z at F_z0.
        pkx1 "PKX1" "zero",
        /// Variation of K_x/F_z with load.
        pkx2 "PKX2" "zero",
        /// Exponent in K_x/F_z with load.
        pkx3 "PKX3" "zero",
        /// Horizontal shift S_Hx at F_z0.
        phx1 "PHX1" "zero",
        /// Variation of S_Hx with load.
        phx2 "PHX2" "zero",
        /// Vertical shift S_Vx/F_z at F_z0.
        pvx1 "PVX1" "zero",
        /// Variation of S_Vx/F_z with load.
        pvx2 "PVX2" "zero",
        /// Slope factor B_xa of the combined-slip F_x reduction.
        rbx1 "RBX1" "zero",
        /// Variation of B_xa with kappa.
        rbx2 "RBX2" "zero",
        /// Shape factor C_xa of the combined-slip F_x reduction.
        rcx1 "RCX1" "zero",
        /// Curvature E_xa of the combined-slip F_x reduction.
        rex1 "REX1" "zero",
        /// Variation of E_xa with load.
        rex2 "REX2" "zero",
        /// Shift S_Hxa of the combined-slip F_x reduction (rad).
        rhx1 "RHX1" "zero",
    }
    "LATERAL_COEFFICIENTS" => {
        /// Shape factor C_y.
        pcy1 "PCY1" "zero",
        /// Lateral friction mu_y at F_z0.
        pdy1 "PDY1" "zero",
        /// Variation of mu_y with load.
        pdy2 "PDY2" "zero",
        /// Variation of mu_y with camber squared (1/rad^2).
        pdy3 "PDY3" "zero",
        /// Curvature E_y at F_z0.
        pey1 "PEY1" "zero",
        /// Variation of E_y with load.
        pey2 "PEY2" "zero",
        /// Zero-order camber dependence of E_y.
        pey3 "PEY3" "zero",
        /// Variation of E_y with camber (1/rad).
        pey4 "PEY4" "zero",
        /// Maximum of K_y/F_z0 (ISO: negative).
        pky1 "PKY1" "zero",
        /// Load F_z/F_z0 at which K_y peaks (with PKY4 = 2).
        pky2 "PKY2" "zero",
        /// Variation of K_y/F_z0 with camber (1/rad).
        pky3 "PKY3" "zero",
        /// Curvature of K_y against load, 2 in PAC2002 (Pacejka 2006 p_Ky4).
        pky4 "PKY4" "two",
        /// Horizontal shift S_Hy at F_z0 (rad).
        phy1 "PHY1" "zero",
        /// Variation of S_Hy with load (rad).
        phy2 "PHY2" "zero",
        /// Variation of S_Hy with camber.
        phy3 "PHY3" "zero",
        /// Vertical shift S_Vy/F_z at F_z0.
        pvy1 "PVY1" "zero",
        /// Variation of S_Vy/F_z with load.
        pvy2 "PVY2" "zero",
        /// Variation of S_Vy/F_z with camber (1/rad).
        pvy3 "PVY3" "zero",
        /// Variation of S_Vy/F_z with camber and load (1/rad).
        pvy4 "PVY4" "zero",
        /// Slope factor B_yk of the combined-slip F_y reduction.
        rby1 "RBY1" "zero",
        /// Variation of B_yk with alpha (1/rad).
        rby2 "RBY2" "zero",
        /// Alpha shift in B_yk (rad).
        rby3 "RBY3" "zero",
        /// Shape factor C_yk of the combined-slip F_y reduction.
        rcy1 "RCY1" "zero",
        /// Curvature E_yk of the combined-slip F_y reduction.
        rey1 "REY1" "zero",
        /// Variation of E_yk with load.
        rey2 "REY2" "zero",
        /// Shift S_Hyk of the combined-slip F_y reduction.
        rhy1 "RHY1" "zero",
        /// Variation of S_Hyk with load.
        rhy2 "RHY2" "zero",
        /// Kappa-induced side force S_Vyk/(mu_y F_z) at F_z0.
        rvy1 "RVY1" "zero",
        /// Variation of S_Vyk/(mu_y F_z) with load.
        rvy2 "RVY2" "zero",
        /// Variation of S_Vyk/(mu_y F_z) with camber (1/rad).
        rvy3 "RVY3" "zero",
        /// Variation of S_Vyk/(mu_y F_z) with alpha (1/rad).
        rvy4 "RVY4" "zero",
        /// Variation of S_Vyk/(mu_y F_z) with kappa.
        rvy5 "RVY5" "zero",
        /// Variation of S_Vyk/(mu_y F_z) with atan(kappa).
        rvy6 "RVY6" "zero",
    }
}

/// Longitudinal and lateral tyre force (N), ISO 8855 wheel axes (see the module doc).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TyreForces {
    /// Longitudinal force, positive forward (driving).
    pub fx_n: f64,
    /// Lateral force, positive to the left.
    pub fy_n: f64,
}

/// Relaxed (transient) slips, the state of [`MagicFormula::relax`]: feed them to
/// [`MagicFormula::combined`] instead of the kinematic slips.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SlipState {
    /// Slip ratio κ' (-).
    pub kappa: f64,
    /// Slip angle α' (rad).
    pub alpha_rad: f64,
}
