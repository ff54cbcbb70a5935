//! Published parameter sets: the CommonRoad tyre (set A) and Pacejka (2006) Table A3.1,
//! 205/60R15 (set B); sources in the module doc of [`super`].

use super::MagicFormula;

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
}
