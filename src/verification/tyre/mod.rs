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
//!   ADAMS handbook), which the shipped van uses. CommonRoad keeps the reduced form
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
//!   in the table and are 0.

use crate::foundation::error::{Error, Result, check_positive};
use crate::foundation::io::{read_text, write_text};
use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use std::f64::consts::FRAC_PI_2;
use std::fmt::Write as _;
use std::path::Path;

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

/// The load quantities every formula uses: `F_z` (limited), `F'_z0`, `df_z`.
struct Load {
    fz: f64,
    fz0: f64,
    dfz: f64,
}

/// sgn with sgn(0) = 0.
fn sgn(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// `x` pushed away from zero to at least [`TINY`], keeping its sign.
fn nonzero(x: f64) -> f64 {
    if x.abs() < TINY { TINY.copysign(x) } else { x }
}

/// The Magic Formula's angle `C atan(B x - E (B x - atan(B x)))`, with `B x` limited to ±1e12.
fn mf_angle(b: f64, c: f64, e: f64, x: f64) -> f64 {
    let bx = (b * x).clamp(-HUGE, HUGE);
    c * (bx - e * (bx - bx.atan())).atan()
}

/// Combined-slip weight `G = cos(mf_angle(x)) / cos(mf_angle(x0))`, kept >= 0.
fn weight(b: f64, c: f64, e: f64, x: f64, x0: f64) -> f64 {
    let g0 = mf_angle(b, c, e, x0).cos().max(TINY);
    (mf_angle(b, c, e, x).cos() / g0).max(0.0)
}

impl MagicFormula {
    /// Parameter set A: the CommonRoad vehicle-model tyre (ADAMS handbook), in PAC2002 form with
    /// ridelab's F_z0 = 3600 N (see the module doc for the reduced `K_y = p_Ky1 F_z` and the
    /// sources of R_0 and the relaxation lengths).
    pub fn commonroad() -> Self {
        let r0 = 0.344;
        // ADAMS handbook tyre (CommonRoad MATLAB parameters) at its own nominal load: df_z = 0.
        let sigma_x = 2.3657 * r0;
        let sigma_y = 2.1439 * (2.0 * (1.0_f64 / 1.9829).atan()).sin() * r0;
        // Reduced K_y = p_Ky1 F_z: PKY1 F_z0 sin(2 atan(F_z / (PKY2 F_z0))) -> 2 PKY1 F_z / PKY2.
        let (p_ky1, pky2) = (-21.92, 100.0);
        MagicFormula {
            pcx1: 1.6411,
            pdx1: 1.1739,
            pdx3: 0.0,
            pex1: 0.46403,
            pkx1: 22.303,
            phx1: 0.0012297,
            pvx1: -8.8098e-06,
            rbx1: 13.276,
            rbx2: -13.778,
            rcx1: 1.2568,
            rex1: 0.65225,
            rhx1: 0.0050722,
            pcy1: 1.3507,
            pdy1: 1.0489,
            pdy3: -2.8821,
            pey1: -0.0074722,
            pky1: p_ky1 * pky2 / 2.0,
            pky2,
            phy1: 0.0026747,
            phy3: 0.031415,
            pvy1: 0.037318,
            pvy3: -0.32931,
            rby1: 7.1433,
            rby2: 9.1916,
            rby3: -0.027856,
            rcy1: 1.0719,
            rey1: -0.27572,
            rhy1: 5.7448e-06,
            rvy1: -0.027825,
            rvy3: -0.27568,
            rvy4: 12.12,
            rvy5: 1.9,
            rvy6: -10.704,
            ..Self::with_defaults(3600.0, r0, sigma_x, sigma_y)
        }
    }

    /// Parameter set B: Pacejka (2006) Table A3.1, 205/60R15, F_z0 = 4000 N, R_0 = 0.313 m
    /// (relaxation lengths: the module doc).
    pub fn pacejka_205_60r15() -> Self {
        let r0 = 0.313;
        let sigma_x = 2.3657 * r0;
        let sigma_y = 2.1439 * (2.0 * (1.0_f64 / 1.9829).atan()).sin() * r0;
        MagicFormula {
            pcx1: 1.685,
            pdx1: 1.210,
            pdx2: -0.037,
            pex1: 0.344,
            pex2: 0.095,
            pex3: -0.020,
            pkx1: 21.51,
            pkx2: -0.163,
            pkx3: 0.245,
            phx1: -0.002,
            phx2: 0.002,
            rbx1: 12.35,
            rbx2: -10.77,
            rcx1: 1.092,
            rhx1: 0.007,
            pcy1: 1.193,
            pdy1: -0.990,
            pdy2: 0.145,
            pdy3: -11.23,
            pey1: -1.003,
            pey2: -0.537,
            pey3: -0.083,
            pey4: -4.787,
            pky1: -14.95,
            pky2: 2.130,
            pky3: -0.028,
            pky4: 2.0,
            phy1: 0.003,
            phy2: -0.001,
            pvy1: 0.045,
            pvy2: -0.024,
            pvy3: -0.532,
            pvy4: 0.039,
            rby1: 6.461,
            rby2: 4.196,
            rby3: -0.015,
            rcy1: 1.081,
            rhy1: 0.009,
            rvy1: 0.053,
            rvy2: -0.073,
            rvy3: 0.517,
            rvy4: 35.44,
            rvy5: 1.9,
            rvy6: -10.71,
            ..Self::with_defaults(4000.0, r0, sigma_x, sigma_y)
        }
    }

    /// Load quantities, or `None` when the wheel is off the ground (`F_z <= 0` or NaN).
    fn load(&self, fz_n: f64) -> Option<Load> {
        if fz_n.is_nan() || fz_n <= 0.0 {
            return None;
        }
        let fz0 = self.fz0_n * self.lfzo;
        let fz = fz_n.min(FZ_LIMIT_RATIO * fz0);
        Some(Load { fz, fz0, dfz: (fz - fz0) / fz0 })
    }

    /// `K_x = F_z (PKX1 + PKX2 df_z) exp(PKX3 df_z) λ_Kx`.
    fn kx(&self, l: &Load) -> f64 {
        l.fz * (self.pkx1 + self.pkx2 * l.dfz) * (self.pkx3 * l.dfz).exp() * self.lkx
    }

    /// `K_yα = PKY1 F'_z0 sin(PKY4 atan(F_z / (PKY2 F'_z0))) (1 - PKY3 |γ_y|) λ_Ky` (ISO: < 0).
    fn ky(&self, l: &Load, gamma_y: f64) -> f64 {
        self.pky1
            * l.fz0
            * (self.pky4 * (l.fz / (self.pky2 * l.fz0)).atan()).sin()
            * (1.0 - self.pky3 * gamma_y.abs())
            * self.lky
    }

    /// Pure-slip F_x0 (N).
    fn fx0(&self, kappa: f64, l: &Load, gamma: f64) -> f64 {
        let gamma_x = gamma * self.lgax;
        let shx = (self.phx1 + self.phx2 * l.dfz) * self.lhx;
        let kappa_x = kappa + shx;
        let cx = self.pcx1 * self.lcx;
        let mux = (self.pdx1 + self.pdx2 * l.dfz) * (1.0 - self.pdx3 * gamma_x * gamma_x) * self.lmux;
        let dx = mux * l.fz;
        let ex =
            ((self.pex1 + self.pex2 * l.dfz + self.pex3 * l.dfz * l.dfz) * (1.0 - self.pex4 * sgn(kappa_x)) * self.lex)
                .min(1.0);
        let bx = self.kx(l) / nonzero(cx * dx);
        let svx = l.fz * (self.pvx1 + self.pvx2 * l.dfz) * self.lvx * self.lmux;
        dx * mf_angle(bx, cx, ex, kappa_x).sin() + svx
    }

    /// Pure-slip F_y0 (N) and the friction coefficient μ_y (signed, as the coefficients give it).
    fn fy0(&self, alpha_rad: f64, l: &Load, gamma: f64) -> (f64, f64) {
        let gamma_y = gamma * self.lgay;
        let shy = (self.phy1 + self.phy2 * l.dfz) * self.lhy + self.phy3 * gamma_y;
        let alpha_y = alpha_rad + shy;
        let cy = self.pcy1 * self.lcy;
        let muy = (self.pdy1 + self.pdy2 * l.dfz) * (1.0 - self.pdy3 * gamma_y * gamma_y) * self.lmuy;
        let dy = muy * l.fz;
        let ey =
            ((self.pey1 + self.pey2 * l.dfz) * (1.0 - (self.pey3 + self.pey4 * gamma_y) * sgn(alpha_y)) * self.ley)
                .min(1.0);
        let by = self.ky(l, gamma_y) / nonzero(cy * dy);
        let svy =
            l.fz * ((self.pvy1 + self.pvy2 * l.dfz) * self.lvy + (self.pvy3 + self.pvy4 * l.dfz) * gamma_y) * self.lmuy;
        (dy * mf_angle(by, cy, ey, alpha_y).sin() + svy, muy)
    }

    /// Pure longitudinal force F_x0 (N) at slip ratio `kappa`, load `fz_n`, camber `camber_rad`
    /// (PAC2002): `F_x0 = D_x sin(C_x atan(B_x κ_x - E_x (B_x κ_x - atan(B_x κ_x)))) + S_Vx` with
    /// `κ_x = κ + S_Hx`, `S_Hx = (PHX1 + PHX2 df_z) λ_Hx`, `C_x = PCX1 λ_Cx`,
    /// `D_x = (PDX1 + PDX2 df_z)(1 - PDX3 γ_x²) λ_μx F_z`, `γ_x = γ λ_γx`,
    /// `E_x = (PEX1 + PEX2 df_z + PEX3 df_z²)(1 - PEX4 sgn κ_x) λ_Ex <= 1`, `B_x = K_x / (C_x D_x)`,
    /// `K_x` of [`MagicFormula::slip_stiffness_n`], `S_Vx = F_z (PVX1 + PVX2 df_z) λ_Vx λ_μx`.
    pub fn pure_longitudinal_n(&self, kappa: f64, fz_n: f64, camber_rad: f64) -> f64 {
        match self.load(fz_n) {
            Some(l) => self.fx0(kappa, &l, camber_rad.clamp(-FRAC_PI_2, FRAC_PI_2)),
            None => 0.0,
        }
    }

    /// Pure lateral force F_y0 (N) at slip angle `alpha_rad` (PAC2002):
    /// `F_y0 = D_y sin(C_y atan(B_y α_y - E_y (B_y α_y - atan(B_y α_y)))) + S_Vy` with
    /// `α_y = α + S_Hy`, `γ_y = γ λ_γy`, `S_Hy = (PHY1 + PHY2 df_z) λ_Hy + PHY3 γ_y`,
    /// `C_y = PCY1 λ_Cy`, `μ_y = (PDY1 + PDY2 df_z)(1 - PDY3 γ_y²) λ_μy`, `D_y = μ_y F_z`,
    /// `E_y = (PEY1 + PEY2 df_z)(1 - (PEY3 + PEY4 γ_y) sgn α_y) λ_Ey <= 1`, `B_y = K_yα / (C_y D_y)`,
    /// `K_yα = PKY1 F'_z0 sin(PKY4 atan(F_z / (PKY2 F'_z0))) (1 - PKY3 |γ_y|) λ_Ky`,
    /// `S_Vy = F_z ((PVY1 + PVY2 df_z) λ_Vy + (PVY3 + PVY4 df_z) γ_y) λ_μy`.
    pub fn pure_lateral_n(&self, alpha_rad: f64, fz_n: f64, camber_rad: f64) -> f64 {
        match self.load(fz_n) {
            Some(l) => self.fy0(alpha_rad, &l, camber_rad.clamp(-FRAC_PI_2, FRAC_PI_2)).0,
            None => 0.0,
        }
    }

    /// Combined-slip forces (PAC2002): `F_x = G_xα F_x0`, `F_y = G_yκ F_y0 + S_Vyκ`, with
    /// `G_xα = cos(C_xα atan(B_xα α_S - E_xα (B_xα α_S - atan(B_xα α_S)))) / G_xα0`,
    /// `α_S = α + RHX1`, `G_xα0` the same at `α_S = RHX1`, `B_xα = RBX1 cos(atan(RBX2 κ)) λ_xα`,
    /// `C_xα = RCX1`, `E_xα = REX1 + REX2 df_z <= 1`;
    /// `G_yκ = cos(C_yκ atan(B_yκ κ_S - E_yκ (B_yκ κ_S - atan(B_yκ κ_S)))) / G_yκ0`,
    /// `κ_S = κ + S_Hyκ`, `S_Hyκ = RHY1 + RHY2 df_z`, `B_yκ = RBY1 cos(atan(RBY2 (α - RBY3))) λ_yκ`,
    /// `C_yκ = RCY1`, `E_yκ = REY1 + REY2 df_z <= 1`;
    /// `S_Vyκ = D_Vyκ sin(RVY5 atan(RVY6 κ)) λ_Vyκ`,
    /// `D_Vyκ = μ_y F_z (RVY1 + RVY2 df_z + RVY3 γ_y) cos(atan(RVY4 α))`. The weights are kept
    /// >= 0. With one slip zero this is exactly the pure-slip force of the other.
    pub fn combined(&self, kappa: f64, alpha_rad: f64, fz_n: f64, camber_rad: f64) -> TyreForces {
        let Some(l) = self.load(fz_n) else {
            return TyreForces { fx_n: 0.0, fy_n: 0.0 };
        };
        let gamma = camber_rad.clamp(-FRAC_PI_2, FRAC_PI_2);
        let fx0 = self.fx0(kappa, &l, gamma);
        let (fy0, muy) = self.fy0(alpha_rad, &l, gamma);

        let shxa = self.rhx1;
        let bxa = self.rbx1 * (self.rbx2 * kappa).atan().cos() * self.lxal;
        let exa = (self.rex1 + self.rex2 * l.dfz).min(1.0);
        let gxa = weight(bxa, self.rcx1, exa, alpha_rad + shxa, shxa);

        let shyk = self.rhy1 + self.rhy2 * l.dfz;
        let byk = self.rby1 * (self.rby2 * (alpha_rad - self.rby3)).atan().cos() * self.lyka;
        let eyk = (self.rey1 + self.rey2 * l.dfz).min(1.0);
        let gyk = weight(byk, self.rcy1, eyk, kappa + shyk, shyk);
        let dvyk = muy
            * l.fz
            * (self.rvy1 + self.rvy2 * l.dfz + self.rvy3 * gamma * self.lgay)
            * (self.rvy4 * alpha_rad).atan().cos();
        let svyk = dvyk * (self.rvy5 * (self.rvy6 * kappa).atan()).sin() * self.lvyka;

        TyreForces { fx_n: gxa * fx0, fy_n: gyk * fy0 + svyk }
    }

    /// [`MagicFormula::combined`] at the relaxed slips of `state`.
    pub fn forces(&self, state: &SlipState, fz_n: f64, camber_rad: f64) -> TyreForces {
        self.combined(state.kappa, state.alpha_rad, fz_n, camber_rad)
    }

    /// Cornering stiffness (N/rad) at camber 0: `-K_yα`, the slope `-∂F_y/∂α` at `α_y = 0`
    /// (α = -S_Hy), positive for ISO coefficients; 0 off the ground.
    pub fn cornering_stiffness_n_per_rad(&self, fz_n: f64) -> f64 {
        self.load(fz_n).map_or(0.0, |l| -self.ky(&l, 0.0))
    }

    /// Longitudinal slip stiffness K_x (N per unit slip), the slope `∂F_x/∂κ` at `κ_x = 0`:
    /// `K_x = F_z (PKX1 + PKX2 df_z) exp(PKX3 df_z) λ_Kx`; 0 off the ground.
    pub fn slip_stiffness_n(&self, fz_n: f64) -> f64 {
        self.load(fz_n).map_or(0.0, |l| self.kx(&l))
    }

    /// Advances the relaxed slips over `dt_s` (s). Inputs: wheel-centre forward speed `v_x_m_s`,
    /// longitudinal slip velocity `v_sx_m_s = v_x - Ω R_e` and lateral contact-point velocity
    /// `v_sy_m_s` (m/s, ISO axes of the module doc).
    ///
    /// Each slip lags its steady state over the distance rolled,
    /// `dκ/dt = (v / σ_κ)(κ_ss - κ)`, `dα/dt = (v / σ_α)(α_ss - α)`, with `v = max(|v_x|, v_min)`,
    /// `κ_ss = -v_sx / v` and `α_ss = atan(v_sy / v)`. v_min is `vx_low_m_s` (`.tir`: VXLOW,
    /// 1 m/s by default). For κ this is the slip-velocity form
    /// `σ_κ dκ/dt = -v_sx - max(|v_x|, v_min) κ`, and the same holds for α at small angles. Above
    /// v_min the time constant is `σ / |v_x|`. At standstill the slip integrates the
    /// contact-patch displacement `u = σ κ` (a tyre spring of stiffness `K / σ`) and leaks away
    /// with time constant `σ / v_min`, so it stays finite.
    ///
    /// That leak needs a slip velocity to hold a slip: a braked wheel at rest would creep at
    /// `v_min |κ|` under the formula's own offset force `F_x(κ = 0) = K_x S_Hx + S_Vx` (set A:
    /// 0.027 F_z per wheel, creep 1.2 mm/s). So below v_min the longitudinal steady state is
    /// shifted to the zero-force slip, `κ_ss = -v_sx / v + (1 - |v_x| / v_min) κ_0`
    /// ([`MagicFormula::zero_force_slip`]). That is Pacejka's low-speed fade of S_Vx applied to
    /// both offsets. It makes no difference from v_min up, and a tyre at rest carries no offset
    /// force. External loads (a slope) still creep at `v_min ΔF / K_x`. The lateral offsets are
    /// not shifted: a vehicle model that mirrors right-hand tyres cancels them across the axle
    /// instead.
    ///
    /// The step solves the equation exactly for inputs held over dt (exponential decay,
    /// `x += (x_ss - x)(1 - exp(-v dt / σ))`). So it is stable for any dt, and α stays inside
    /// (-π/2, π/2). A `dt_s <= 0` leaves the state unchanged.
    ///
    /// The deflection friction can hold is also bounded. A slip is cut back to
    /// `max(|x_ss|, x_sat)`, where `x_sat = |D / K|` at F_z0 and camber 0 is the slip at which
    /// the linearised force reaches its peak (set A: κ 0.053, α 0.048 rad). The linear lag alone
    /// would keep κ ≈ -0.8 from a locked-wheel stop, a 0.6 m tread deflection that throws the
    /// vehicle back at metres per second. With the bound, the slip left after a stop is
    /// `x_sat`, the real deflection of a few centimetres. The bound never acts while the
    /// kinematic slip is larger, so steady states and small-slip transients are unchanged. What
    /// remains after a stop is the tyre-spring mode of that deflection (2.6 Hz and at most
    /// 0.7 m/s for a quarter of the van), damped only by the leak, `ζ = v_min / (2 σ ω) ≈ 0.04`.
    /// A vehicle model that needs a quiet standstill adds its own low-speed damping (as ADAMS
    /// does with VXLOW) or holds the wheel.
    pub fn relax(&self, state: &mut SlipState, v_x_m_s: f64, v_sx_m_s: f64, v_sy_m_s: f64, dt_s: f64) {
        if dt_s.is_nan() || dt_s <= 0.0 {
            return;
        }
        let v = v_x_m_s.abs().max(self.vx_low_m_s).max(SPEED_FLOOR_M_S);
        let rest = 1.0 - (v_x_m_s.abs() / self.vx_low_m_s).min(1.0);
        let kappa_ss = -v_sx_m_s / v + rest * self.zero_force_slip();
        let alpha_ss = (v_sy_m_s / v).atan();
        let fraction = |sigma_m: f64| -(-v * dt_s / sigma_m).exp_m1();
        let (kappa_sat, alpha_sat) = self.saturation_slips();
        let bounded = |x: f64, bound: f64| {
            if x > bound {
                bound
            } else if x < -bound {
                -bound
            } else {
                x
            }
        };
        let kappa = state.kappa + (kappa_ss - state.kappa) * fraction(self.relaxation_length_x_m);
        let alpha = state.alpha_rad + (alpha_ss - state.alpha_rad) * fraction(self.relaxation_length_y_m);
        state.kappa = bounded(kappa, kappa_ss.abs().max(kappa_sat));
        state.alpha_rad = bounded(alpha, alpha_ss.abs().max(alpha_sat));
    }

    /// Slip ratio κ_0 at which the pure-slip F_x vanishes at F'_z0, camber 0: the offsets of the
    /// formula, `κ_0 ≈ -S_Hx - S_Vx / K_x` (set A: -0.0012). 0 if undefined.
    pub fn zero_force_slip(&self) -> f64 {
        let Some(l) = self.load(self.fz0_n * self.lfzo) else {
            return 0.0;
        };
        let k = self.kx(&l);
        if k.is_nan() || k == 0.0 {
            return 0.0;
        }
        let mut kappa = 0.0;
        for _ in 0..4 {
            kappa -= self.fx0(kappa, &l, 0.0) / k;
        }
        if kappa.abs() < 0.1 { kappa } else { 0.0 }
    }

    /// Slips `(κ_sat, α_sat) = (|D_x / K_x|, |D_y / K_yα|)` at F'_z0, camber 0: where the
    /// linearised forces reach their peaks (infinite if undefined).
    pub fn saturation_slips(&self) -> (f64, f64) {
        let Some(l) = self.load(self.fz0_n * self.lfzo) else {
            return (f64::INFINITY, f64::INFINITY);
        };
        let dx = (self.pdx1 + self.pdx2 * l.dfz) * self.lmux * l.fz;
        let dy = (self.pdy1 + self.pdy2 * l.dfz) * self.lmuy * l.fz;
        let ratio = |d: f64, k: f64| if k != 0.0 { (d / k).abs() } else { f64::INFINITY };
        (ratio(dx, self.kx(&l)), ratio(dy, self.ky(&l, 0.0)))
    }

    /// Checks the parameters: positive F_z0, R_0, relaxation lengths, VXLOW, LFZO, PCX1, PCY1 and
    /// PKY2, finite coefficients, and ISO signs: `K_x(F_z0) > 0`, `K_yα(F_z0) < 0`. Keys are the
    /// `.tir` names; `file` names the source.
    pub fn validate(&self, file: &Path) -> Result<()> {
        check_positive(file, "VERTICAL.FNOMIN", self.fz0_n)?;
        check_positive(file, "DIMENSION.UNLOADED_RADIUS", self.unloaded_radius_m)?;
        check_positive(file, "MODEL.VXLOW", self.vx_low_m_s)?;
        check_positive(file, "LONGITUDINAL_COEFFICIENTS.PTX1 (relaxation length)", self.relaxation_length_x_m)?;
        check_positive(file, "LATERAL_COEFFICIENTS.PTY1 (relaxation length)", self.relaxation_length_y_m)?;
        for (section, key, value, _) in self.coefficients() {
            if !value.is_finite() {
                return Err(Error::input(file, format!("{section}.{key}"), format!("must be finite, got {value}")));
            }
        }
        check_positive(file, "SCALING_COEFFICIENTS.LFZO", self.lfzo)?;
        check_positive(file, "LONGITUDINAL_COEFFICIENTS.PCX1", self.pcx1)?;
        check_positive(file, "LATERAL_COEFFICIENTS.PCY1", self.pcy1)?;
        check_positive(file, "LATERAL_COEFFICIENTS.PKY2", self.pky2)?;
        let fz0 = self.fz0_n * self.lfzo;
        let kx = self.slip_stiffness_n(fz0);
        if kx.is_nan() || kx <= 0.0 {
            return Err(Error::input(
                file,
                "LONGITUDINAL_COEFFICIENTS.PKX1",
                format!(
                    "slip stiffness K_x at FNOMIN is {kx} N; ISO 8855 needs it positive (driving slip pushes forward)"
                ),
            ));
        }
        let ky = -self.cornering_stiffness_n_per_rad(fz0);
        if ky.is_nan() || ky >= 0.0 {
            return Err(Error::input(
                file,
                "LATERAL_COEFFICIENTS.PKY1",
                format!(
                    "K_y = dF_y/dalpha at FNOMIN is {ky} N/rad; ISO 8855 (TYDEX W-axis) needs it negative, \
                     so this file seems to use another sign convention"
                ),
            ));
        }
        Ok(())
    }

    /// The parameters as an ADAMS PAC2002 property file (SI units, ISO signs), with every
    /// coefficient. [`read_tir`] reads it back identically. The relaxation lengths are written as
    /// load-independent PAC2002 terms: `PTX1 = σ_κ / R_0`, `PTX2 = PTX3 = 0`,
    /// `PTY1 = σ_α / (R_0 LFZO)`, `PTY2 = 1`, so other PAC2002 tools get the same lengths at
    /// F_z0, and load dependence from the PAC2002 structure.
    pub fn to_tir(&self) -> String {
        let r0 = self.unloaded_radius_m;
        let ptx1 = invert_exactly(self.relaxation_length_x_m, self.relaxation_length_x_m / r0, |p| sigma_x(p, r0, 1.0));
        let pty1 = invert_exactly(self.relaxation_length_y_m, self.relaxation_length_y_m / (r0 * self.lfzo), |p| {
            sigma_y(p, 1.0, r0, self.lfzo, 1.0)
        });
        let mut s = String::new();
        let section = |s: &mut String, name: &str| {
            let _ = writeln!(s, "${:-<70}{}", "", name.to_ascii_lowercase());
            let _ = writeln!(s, "[{name}]");
        };
        let line = |s: &mut String, key: &str, value: &str, comment: &str| {
            if comment.is_empty() {
                let _ = writeln!(s, "{key:<26}= {value}");
            } else {
                let _ = writeln!(s, "{key:<26}= {value:<24}$ {comment}");
            }
        };
        s.push_str("[MDI_HEADER]\n");
        line(&mut s, "FILE_TYPE", "'tir'", "tyre property file");
        line(&mut s, "FILE_VERSION", "3.0", "ADAMS property file version");
        line(&mut s, "FILE_FORMAT", "'ASCII'", "plain text");
        s.push_str("! : TIRE_VERSION :  PAC2002\n");
        s.push_str("! : COMMENT :       Magic Formula tyre written by ridelab (src/tyre.rs)\n");
        s.push_str("! : COMMENT :       ISO 8855 / TYDEX W-axis signs, SI units\n");
        s.push_str("! : COMMENT :       ridelab uses the relaxation lengths PTX1 R0 and PTY1 R0 at every load\n");
        section(&mut s, "UNITS");
        line(&mut s, "LENGTH", "'meter'", "");
        line(&mut s, "FORCE", "'newton'", "");
        line(&mut s, "ANGLE", "'radian'", "");
        line(&mut s, "MASS", "'kg'", "");
        line(&mut s, "TIME", "'second'", "");
        section(&mut s, "MODEL");
        line(&mut s, "PROPERTY_FILE_FORMAT", "'PAC2002'", "MF 5.2 equations");
        line(&mut s, "USE_MODE", "14", "combined slip with relaxation");
        line(&mut s, "VXLOW", &number(self.vx_low_m_s), "Lower speed bound of slip calculation (m/s)");
        section(&mut s, "DIMENSION");
        line(&mut s, "UNLOADED_RADIUS", &number(r0), "Free tyre radius R0 (m)");
        section(&mut s, "VERTICAL");
        line(&mut s, "FNOMIN", &number(self.fz0_n), "Nominal wheel load Fz0 (N)");
        let coefficients = self.coefficients();
        for name in SECTIONS {
            section(&mut s, name);
            for (_, key, value, doc) in coefficients.iter().filter(|c| c.0 == name) {
                line(&mut s, key, &number(*value), doc.trim());
            }
            match name {
                "SCALING_COEFFICIENTS" => {
                    line(&mut s, "LSGKP", "1", "Scale factor of the longitudinal relaxation length");
                    line(&mut s, "LSGAL", "1", "Scale factor of the lateral relaxation length");
                }
                "LONGITUDINAL_COEFFICIENTS" => {
                    line(&mut s, "PTX1", &number(ptx1), "Longitudinal relaxation length sigma_kappa/R0 at Fz0");
                    line(&mut s, "PTX2", "0", "Variation of sigma_kappa/R0 with load");
                    line(&mut s, "PTX3", "0", "Exponent of sigma_kappa/R0 with load");
                }
                _ => {
                    line(&mut s, "PTY1", &number(pty1), "Peak lateral relaxation length sigma_alpha/R0");
                    line(&mut s, "PTY2", "1", "Load Fz/Fz0 at which sigma_alpha peaks");
                }
            }
        }
        s
    }

    /// Writes [`MagicFormula::to_tir`] to `path`.
    pub fn write_tir(&self, path: &Path) -> Result<()> {
        write_text(path, &self.to_tir())
    }
}

/// The coefficient sections, in file order.
const SECTIONS: [&str; 3] = ["SCALING_COEFFICIENTS", "LONGITUDINAL_COEFFICIENTS", "LATERAL_COEFFICIENTS"];

/// Sections whose lines are parsed (`KEY = value`); all others are skipped whole.
const KNOWN_SECTIONS: [&str; 7] = [
    "MODEL",
    "UNITS",
    "DIMENSION",
    "VERTICAL",
    "SCALING_COEFFICIENTS",
    "LONGITUDINAL_COEFFICIENTS",
    "LATERAL_COEFFICIENTS",
];

/// PAC2002 σ_κ at F'_z0: `PTX1 R_0 λ_σκ`.
fn sigma_x(ptx1: f64, r0: f64, lsgkp: f64) -> f64 {
    ptx1 * r0 * lsgkp
}

/// PAC2002 σ_α at F'_z0, camber 0: `PTY1 sin(2 atan(1 / PTY2)) R_0 λ_Fz0 λ_σα`.
fn sigma_y(pty1: f64, pty2: f64, r0: f64, lfzo: f64, lsgal: f64) -> f64 {
    pty1 * (2.0 * (1.0 / pty2).atan()).sin() * r0 * lfzo * lsgal
}

/// The number within 8 ulps of a positive `guess` for which `f` gives exactly `target`, else
/// `guess`. It makes relaxation lengths survive `to_tir` -> `read_tir` bit for bit.
fn invert_exactly(target: f64, guess: f64, f: impl Fn(f64) -> f64) -> f64 {
    if !(guess.is_finite() && guess > 0.0) {
        return guess;
    }
    let bits = guess.to_bits();
    for d in 0..=8u64 {
        for b in [bits.saturating_add(d), bits.saturating_sub(d)] {
            let p = f64::from_bits(b);
            if p.is_finite() && f(p) == target {
                return p;
            }
        }
    }
    guess
}

/// A number in `.tir` text: shortest round-trip form, exponent notation for tiny or huge values.
fn number(v: f64) -> String {
    if v != 0.0 && (v.abs() < 1e-3 || v.abs() >= 1e9) { format!("{v:e}") } else { format!("{v}") }
}

/// The line without its comment: `$` or `!` outside single quotes starts one.
fn strip_comment(line: &str) -> &str {
    let mut quoted = false;
    for (i, ch) in line.char_indices() {
        match ch {
            '\'' => quoted = !quoted,
            '$' | '!' if !quoted => return &line[..i],
            _ => {}
        }
    }
    line
}

/// The `KEY = value` entries of the known sections of a `.tir` text, by (SECTION, KEY).
struct TirEntries<'a> {
    path: &'a Path,
    values: HashMap<(String, String), (usize, String)>,
}

impl<'a> TirEntries<'a> {
    fn parse(path: &'a Path, text: &str) -> Result<Self> {
        let mut values = HashMap::new();
        let mut section: Option<String> = None;
        for (i, raw) in text.lines().enumerate() {
            let n = i + 1;
            let line = strip_comment(raw).trim();
            if line.is_empty() {
                continue;
            }
            if let Some(rest) = line.strip_prefix('[') {
                let name = rest.strip_suffix(']').map(str::trim).filter(|s| !s.is_empty()).ok_or_else(|| {
                    Error::input(path, format!("line {n}"), format!("malformed section header `{line}`"))
                })?;
                section = Some(name.to_ascii_uppercase());
                continue;
            }
            let Some(current) = &section else {
                return Err(Error::input(
                    path,
                    format!("line {n}"),
                    format!("`{line}` comes before any [SECTION] header"),
                ));
            };
            if !KNOWN_SECTIONS.contains(&current.as_str()) {
                continue;
            }
            let (key, value) = line.split_once('=').ok_or_else(|| {
                Error::input(
                    path,
                    format!("line {n}"),
                    format!("expected `KEY = value` in [{current}], found `{line}`"),
                )
            })?;
            let key = key.trim().to_ascii_uppercase();
            let value = value.trim();
            if key.is_empty() || key.contains(char::is_whitespace) {
                return Err(Error::input(path, format!("line {n}"), format!("malformed key `{}`", key.trim())));
            }
            if value.is_empty() {
                return Err(Error::input(path, format!("line {n}: {key}"), "no value after `=`"));
            }
            if values.insert((current.clone(), key.clone()), (n, value.to_string())).is_some() {
                return Err(Error::input(path, format!("line {n}: {key}"), format!("given twice in [{current}]")));
            }
        }
        Ok(TirEntries { path, values })
    }

    /// The number at `[section] key`, if present.
    fn number(&self, section: &str, key: &str) -> Result<Option<f64>> {
        let Some((n, text)) = self.values.get(&(section.to_string(), key.to_string())) else {
            return Ok(None);
        };
        let parsed = text.parse::<f64>().ok().or_else(|| text.replace(['d', 'D'], "e").parse::<f64>().ok());
        match parsed {
            Some(v) if v.is_finite() => Ok(Some(v)),
            Some(_) => Err(Error::input(self.path, format!("line {n}: {key}"), format!("`{text}` is not finite"))),
            None => Err(Error::input(self.path, format!("line {n}: {key}"), format!("`{text}` is not a number"))),
        }
    }

    /// The number at `[section] key`, or an error naming the key.
    fn required(&self, section: &str, key: &str, what: &str) -> Result<f64> {
        self.number(section, key)?
            .ok_or_else(|| Error::input(self.path, format!("{section}.{key}"), format!("missing ({what})")))
    }

    /// The string at `[section] key` without its quotes, with its line, if present.
    fn string(&self, section: &str, key: &str) -> Option<(usize, String)> {
        self.values.get(&(section.to_string(), key.to_string())).map(|(n, text)| {
            let t = text.trim();
            let unquoted = t.strip_prefix('\'').and_then(|t| t.strip_suffix('\'')).unwrap_or(t);
            (*n, unquoted.trim().to_string())
        })
    }
}

/// Reads an ADAMS PAC2002 `.tir` property file; see [`parse_tir`].
pub fn read_tir(path: &Path) -> Result<MagicFormula> {
    let text = read_text(path)?;
    parse_tir(path, &text)
}

/// Parses `.tir` text (`path` names it in errors). Format: `[SECTION]` headers, `KEY = value`
/// lines, comments from `$` or `!` (outside single quotes) to the end of the line, strings in
/// single quotes. Read: `[UNITS]` (must be SI: meter, newton, radian, second),
/// `[MODEL] PROPERTY_FILE_FORMAT` (PAC2002 or MF_05 when given; FITTYP 6x, i.e. MF 6.x, is
/// refused because its camber equations differ), `VXLOW` (default 1 m/s),
/// `[DIMENSION] UNLOADED_RADIUS`, `[VERTICAL] FNOMIN` (or `[MODEL] FNOMIN` in older files), and
/// every coefficient of [`MagicFormula`] in `[SCALING_COEFFICIENTS]`,
/// `[LONGITUDINAL_COEFFICIENTS]` and `[LATERAL_COEFFICIENTS]`. The relaxation lengths are the
/// PAC2002 values at F'_z0, `PTX1 R_0 LSGKP` and `PTY1 sin(2 atan(1/PTY2)) R_0 LFZO LSGAL`.
/// PTX2 and PTX3 vanish there, and the load dependence is not modelled. FNOMIN,
/// UNLOADED_RADIUS, PTX1, PTY1 and PTY2 are required; other absent coefficients take their
/// defaults. Unknown keys and sections are ignored. A malformed line, a non-numeric value or a
/// duplicated key is an error naming the line and key. The result is checked by
/// [`MagicFormula::validate`].
pub fn parse_tir(path: &Path, text: &str) -> Result<MagicFormula> {
    let tir = TirEntries::parse(path, text)?;

    let units: [(&str, &[&str]); 4] = [
        ("LENGTH", &["meter", "meters", "metre", "metres", "m"]),
        ("FORCE", &["newton", "newtons", "n"]),
        ("ANGLE", &["radian", "radians", "rad"]),
        ("TIME", &["second", "seconds", "sec", "s"]),
    ];
    for (key, accepted) in units {
        if let Some((n, unit)) = tir.string("UNITS", key)
            && !accepted.contains(&unit.to_ascii_lowercase().as_str())
        {
            return Err(Error::input(
                path,
                format!("line {n}: {key}"),
                format!("unit `{unit}` is not supported; ridelab reads SI .tir files (`{}`)", accepted[0]),
            ));
        }
    }
    if let Some((n, format)) = tir.string("MODEL", "PROPERTY_FILE_FORMAT")
        && !["PAC2002", "MF_05"].contains(&format.to_ascii_uppercase().as_str())
    {
        return Err(Error::input(
            path,
            format!("line {n}: PROPERTY_FILE_FORMAT"),
            format!("`{format}` is not supported; ridelab evaluates PAC2002 (MF 5.2) equations"),
        ));
    }
    if let Some(fittyp) = tir.number("MODEL", "FITTYP")?
        && fittyp >= 60.0
    {
        return Err(Error::input(
            path,
            "MODEL.FITTYP",
            format!("{fittyp} (MF 6.x) is not supported; ridelab evaluates PAC2002 (MF 5.2) equations"),
        ));
    }

    let fz0 = match (tir.number("VERTICAL", "FNOMIN")?, tir.number("MODEL", "FNOMIN")?) {
        (Some(v), Some(m)) if v != m => {
            return Err(Error::input(path, "VERTICAL.FNOMIN", format!("{v} differs from [MODEL] FNOMIN {m}")));
        }
        (Some(v), _) | (None, Some(v)) => v,
        (None, None) => {
            return Err(Error::input(path, "VERTICAL.FNOMIN", "missing (nominal wheel load F_z0, N)"));
        }
    };
    let r0 = tir.required("DIMENSION", "UNLOADED_RADIUS", "free tyre radius R_0, m")?;
    let mut tyre = MagicFormula::with_defaults(fz0, r0, 0.0, 0.0);
    if let Some(v) = tir.number("MODEL", "VXLOW")? {
        tyre.vx_low_m_s = v;
    }
    let keys: Vec<(&str, &str)> = tyre.coefficients().iter().map(|c| (c.0, c.1)).collect();
    for (section, key) in keys {
        if let Some(v) = tir.number(section, key)? {
            *tyre.coefficient_mut(section, key).expect("key from the coefficient table") = v;
        }
    }
    let lsgkp = tir.number("SCALING_COEFFICIENTS", "LSGKP")?.unwrap_or(1.0);
    let lsgal = tir.number("SCALING_COEFFICIENTS", "LSGAL")?.unwrap_or(1.0);
    let ptx1 = tir.required("LONGITUDINAL_COEFFICIENTS", "PTX1", "longitudinal relaxation length / R_0")?;
    let pty1 = tir.required("LATERAL_COEFFICIENTS", "PTY1", "lateral relaxation length / R_0")?;
    let pty2 = tir.required("LATERAL_COEFFICIENTS", "PTY2", "load of the peak lateral relaxation length / F_z0")?;
    check_positive(path, "LATERAL_COEFFICIENTS.PTY2", pty2)?;
    tyre.relaxation_length_x_m = sigma_x(ptx1, r0, lsgkp);
    tyre.relaxation_length_y_m = sigma_y(pty1, pty2, r0, tyre.lfzo, lsgal);
    tyre.validate(path)?;
    Ok(tyre)
}
