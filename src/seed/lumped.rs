//! Lumped ride models of the seed paper: the quarter car (eqs 1-2) for an independent corner and
//! the half car with antiroll bar (eqs 3-8) for a solid axle, driven at constant speed over a
//! road profile, integrated at a fixed step by the four-step Adams-Bashforth method (one model
//! evaluation a step; [`Integrator`]), with classical Runge-Kutta (RK4) as the cross-check.
//!
//! Coordinates are vertical displacements (m, up positive) and roll angles (rad, ISO 8855:
//! positive right side down, so a point at lateral offset +y (left) rises by `phi y`), measured
//! from the static equilibrium on a level road. Gravity and spring preloads are kept explicitly,
//! so nonlinear springs act about their true operating point. Tyres are linear springs with
//! dampers that lift off (`F_z >= 0`).
//!
//! The half car's roll equations follow from the force geometry (the printed eq 6 pairs the
//! sprung and unsprung forces of opposite sides, a typo): with strut forces `F_L`, `F_R` at
//! `+-s/2`, tyre forces `T_L`, `T_R` at `+-t/2` and bar torque `K (phi_s - phi_u)`,
//! `I_xx phi_s'' = (F_L - F_R) s/2 - K (phi_s - phi_u)` and
//! `I_uxx phi_u'' = -(F_L - F_R) s/2 + (T_L - T_R) t/2 + K (phi_s - phi_u)`.

use crate::foundation::characteristic::{Scales, Strut};
use crate::foundation::road::{Profile, Track};
use crate::foundation::vehicle::{AxlePosition, GRAVITY_M_S2, Vehicle};
use serde::{Deserialize, Serialize};

/// Vertical tyre: linear spring and damper that cannot pull (`F_z >= 0`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VerticalTyre {
    /// Stiffness k_u (N/m).
    pub stiffness_n_per_m: f64,
    /// Damping b_u (N s/m).
    pub damping_n_s_per_m: f64,
}

impl VerticalTyre {
    /// The tyre of `vehicle` (its vertical stiffness and damping).
    pub fn of(vehicle: &Vehicle) -> VerticalTyre {
        VerticalTyre {
            stiffness_n_per_m: vehicle.spec.tyre.vertical_stiffness_n_per_m,
            damping_n_s_per_m: vehicle.spec.tyre.vertical_damping_n_s_per_m,
        }
    }

    /// Tyre load (N) at compression `deflection_m` and compression rate `rate_m_s`; zero once the
    /// wheel leaves the road.
    #[inline]
    pub fn force_n(&self, deflection_m: f64, rate_m_s: f64) -> f64 {
        if deflection_m <= 0.0 {
            0.0
        } else {
            (self.stiffness_n_per_m * deflection_m + self.damping_n_s_per_m * rate_m_s).max(0.0)
        }
    }
}

/// Road heights (m) and vertical velocities (m/s) of both tracks at one instant.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RoadSample {
    /// Left-track height (m).
    pub z_left_m: f64,
    /// Left-track vertical velocity (m/s).
    pub zdot_left_m_s: f64,
    /// Right-track height (m).
    pub z_right_m: f64,
    /// Right-track vertical velocity (m/s).
    pub zdot_right_m_s: f64,
}

/// Road input sampled for a fixed-step run at constant speed: both tracks at every half step
/// (RK4 evaluates the model at mid-steps). Built once and reused across design evaluations.
#[derive(Debug, Clone, PartialEq)]
pub struct RoadInput {
    /// Time step (s).
    pub dt_s: f64,
    /// Number of full steps.
    pub steps: usize,
    /// The road at t = j dt/2, j = 0..=2 steps.
    pub samples: Vec<RoadSample>,
}

impl RoadInput {
    /// Samples `profile` for a run at `speed_m_s` lasting `duration_s` with step `dt_s`,
    /// starting at distance `x0_m`. Vertical road velocity is `V dz/dx` (the profile's slope).
    pub fn new(profile: &Profile, speed_m_s: f64, dt_s: f64, duration_s: f64, x0_m: f64) -> RoadInput {
        let steps = (duration_s / dt_s).round() as usize;
        let samples = (0..=2 * steps)
            .map(|j| {
                let x = x0_m + speed_m_s * 0.5 * dt_s * j as f64;
                RoadSample {
                    z_left_m: profile.height_m(Track::Left, x),
                    zdot_left_m_s: speed_m_s * profile.slope(Track::Left, x),
                    z_right_m: profile.height_m(Track::Right, x),
                    zdot_right_m_s: speed_m_s * profile.slope(Track::Right, x),
                }
            })
            .collect();
        RoadInput { dt_s, steps, samples }
    }

    /// A road input given directly as functions of time, `z(t) -> (height m, velocity m/s)`, the
    /// same on both tracks (used for analytic checks).
    pub fn from_fn(dt_s: f64, duration_s: f64, z: impl Fn(f64) -> (f64, f64)) -> RoadInput {
        let steps = (duration_s / dt_s).round() as usize;
        let samples = (0..=2 * steps)
            .map(|j| {
                let (h, v) = z(0.5 * dt_s * j as f64);
                RoadSample { z_left_m: h, zdot_left_m_s: v, z_right_m: h, zdot_right_m_s: v }
            })
            .collect();
        RoadInput { dt_s, steps, samples }
    }
}

/// Time histories of a ride run, one sample per full step from t = 0.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RideResponse {
    /// Sample interval (s).
    pub dt_s: f64,
    /// Sprung-mass vertical acceleration at its centre of gravity (m/s^2), gravity excluded.
    pub body_accel_m_s2: Vec<f64>,
    /// Tyre loads (N): one column for the quarter car, left and right for the half car.
    pub tyre_force_n: Vec<Vec<f64>>,
    /// Suspension travel from static, compression positive (m), per strut.
    pub travel_m: Vec<Vec<f64>>,
    /// Sprung-mass roll angle (rad); empty for the quarter car.
    pub roll_rad: Vec<f64>,
}

/// The outputs of a ride run at one instant: `W` wheels (1 for the quarter car, 2 for the half
/// car, left then right).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RideSample<const W: usize> {
    /// Sprung-mass vertical acceleration at its centre of gravity (m/s^2), gravity excluded.
    pub body_accel_m_s2: f64,
    /// Tyre loads (N).
    pub tyre_force_n: [f64; W],
    /// Suspension travel from static, compression positive (m), per strut.
    pub travel_m: [f64; W],
    /// Sprung-mass roll angle (rad); 0 for the quarter car.
    pub roll_rad: f64,
}

impl RideResponse {
    /// An empty response with room for `n` samples of `W` wheels.
    fn with_capacity<const W: usize>(dt_s: f64, n: usize) -> RideResponse {
        RideResponse {
            dt_s,
            body_accel_m_s2: Vec::with_capacity(n),
            tyre_force_n: vec![Vec::with_capacity(n); W],
            travel_m: vec![Vec::with_capacity(n); W],
            roll_rad: if W > 1 { Vec::with_capacity(n) } else { Vec::new() },
        }
    }

    /// Appends one sample.
    fn push<const W: usize>(&mut self, s: &RideSample<W>) {
        self.body_accel_m_s2.push(s.body_accel_m_s2);
        for w in 0..W {
            self.tyre_force_n[w].push(s.tyre_force_n[w]);
            self.travel_m[w].push(s.travel_m[w]);
        }
        if W > 1 {
            self.roll_rad.push(s.roll_rad);
        }
    }
}

/// Per-run constants of a model: static strut compression and tyre deflection (m), inverse
/// masses (1/kg) and inverse roll inertias (1/(kg m^2)).
#[derive(Debug, Clone, Copy)]
struct Consts {
    x0: f64,
    d0: f64,
    inv_sprung: f64,
    inv_unsprung: f64,
    inv_sprung_roll: f64,
    inv_unsprung_roll: f64,
}

impl Consts {
    /// From static deflections (m), masses (kg) and roll inertias (kg m^2; infinite when the
    /// model has no roll).
    fn new((x0, d0): (f64, f64), sprung_kg: f64, unsprung_kg: f64, sprung_roll: f64, unsprung_roll: f64) -> Self {
        Consts {
            x0,
            d0,
            inv_sprung: 1.0 / sprung_kg,
            inv_unsprung: 1.0 / unsprung_kg,
            inv_sprung_roll: 1.0 / sprung_roll,
            inv_unsprung_roll: 1.0 / unsprung_roll,
        }
    }
}

/// A batch of `B` independent systems of `N` states driven by the road input: the right-hand
/// side `y' = f(j, y)` where `j` indexes half steps of the road input. `O` is what each system
/// reports besides its derivative (tyre loads).
trait Batch<const N: usize, const B: usize, O> {
    /// Derivatives and outputs of every system at half step `j`.
    fn derivative(&self, j: usize, y: &[[f64; N]; B]) -> ([[f64; N]; B], [O; B]);
}

/// Fixed-step time integrator of the lumped models.
///
/// Both are fourth order. Classical Runge-Kutta evaluates the model four times a step;
/// Adams-Bashforth reuses the derivatives of the three previous steps and evaluates once, so a
/// run costs about a quarter as much. At the 1 kHz default the modes of a vehicle (body about
/// 1-2 Hz, wheel hop about 12 Hz, `|lambda dt| < 0.1`) sit deep inside both methods' stability
/// regions (Adams-Bashforth 4: about 0.3 on the negative real axis, 0.43 on the imaginary axis).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Integrator {
    /// Classical fourth-order Runge-Kutta (RK4), four model evaluations a step.
    RungeKutta4,
    /// Four-step Adams-Bashforth, one model evaluation a step (Hairer, Norsett and Wanner,
    /// Solving ODEs I, section III.1): `y+ = y + dt/24 (55 f0 - 59 f1 + 37 f2 - 9 f3)`, started
    /// with three RK4 steps.
    #[default]
    AdamsBashforth4,
}

/// Classical RK4 step of a [`Batch`] stepped in lockstep (the systems' dependency chains overlap
/// in the processor, which is what makes a batch cheaper than `B` single runs). `k1 = f(j, y)` was
/// already evaluated (it is also the output sample).
#[inline(always)]
fn rk4_step<const N: usize, const B: usize, O, S: Batch<N, B, O>>(
    y: &mut [[f64; N]; B],
    k1: &[[f64; N]; B],
    j: usize,
    dt: f64,
    sys: &S,
) {
    let stage = |y: &[[f64; N]; B], k: &[[f64; N]; B], h: f64| -> [[f64; N]; B] {
        std::array::from_fn(|b| std::array::from_fn(|i| y[b][i] + h * k[b][i]))
    };
    let (k2, _) = sys.derivative(j + 1, &stage(y, k1, 0.5 * dt));
    let (k3, _) = sys.derivative(j + 1, &stage(y, &k2, 0.5 * dt));
    let (k4, _) = sys.derivative(j + 2, &stage(y, &k3, dt));
    for b in 0..B {
        for i in 0..N {
            y[b][i] += dt / 6.0 * (k1[b][i] + 2.0 * k2[b][i] + 2.0 * k3[b][i] + k4[b][i]);
        }
    }
}

/// Integrates `sys` from `y` over `steps` full steps of `dt`; before each step `sample` sees the
/// state, its derivative and the outputs at that instant (step index `i`, time `i dt`).
#[inline(always)]
fn integrate<const N: usize, const B: usize, O, S: Batch<N, B, O>>(
    sys: &S,
    y: &mut [[f64; N]; B],
    steps: usize,
    dt: f64,
    integrator: Integrator,
    mut sample: impl FnMut(usize, &[[f64; N]; B], &[[f64; N]; B], &[O; B]),
) {
    match integrator {
        Integrator::RungeKutta4 => {
            for i in 0..steps {
                let (dy, o) = sys.derivative(2 * i, y);
                sample(i, y, &dy, &o);
                rk4_step(y, &dy, 2 * i, dt, sys);
            }
        }
        Integrator::AdamsBashforth4 => {
            // Derivatives of the three previous steps, newest first; the first three steps by
            // RK4 build that history.
            let mut f = [[[0.0; N]; B]; 3];
            let start = steps.min(3);
            for i in 0..start {
                let (f0, o) = sys.derivative(2 * i, y);
                sample(i, y, &f0, &o);
                rk4_step(y, &f0, 2 * i, dt, sys);
                f = [f0, f[0], f[1]];
            }
            let h = dt / 24.0;
            for i in start..steps {
                let (f0, o) = sys.derivative(2 * i, y);
                sample(i, y, &f0, &o);
                for b in 0..B {
                    for k in 0..N {
                        y[b][k] += h * (55.0 * f0[b][k] - 59.0 * f[0][b][k] + 37.0 * f[1][b][k] - 9.0 * f[2][b][k]);
                    }
                }
                f = [f0, f[0], f[1]];
            }
        }
    }
}

/// A lumped ride model with `W` wheels (the quarter car 1, the half car 2): what the objective
/// and the tests need of either, so the run, the batching and the output handling exist once.
pub trait LumpedModel<const W: usize>: Sized {
    /// The model of `axle` of `vehicle` with its base curves.
    fn from_vehicle(vehicle: &Vehicle, axle: AxlePosition) -> Self;

    /// The same model with other scales (eq 15).
    fn with_scales(&self, scales: Scales) -> Self;

    /// Static load on each tyre on a level road (N): the weight it carries, `k_t d_0`.
    fn static_tyre_load_n(&self) -> f64;

    /// Runs `B` models over the same road in lockstep from static equilibrium, handing `sink`
    /// the samples of every step (step index, then one sample per model) instead of storing
    /// them; each model's samples equal its single run's bit for bit.
    fn run_batch<const B: usize>(
        models: [&Self; B],
        road: &RoadInput,
        integrator: Integrator,
        sink: impl FnMut(usize, &[RideSample<W>; B]),
    );

    /// Runs `B` models over the same road in lockstep and keeps every output history.
    fn simulate_batch<const B: usize>(
        models: [&Self; B],
        road: &RoadInput,
        integrator: Integrator,
    ) -> [RideResponse; B] {
        let mut out: [RideResponse; B] =
            std::array::from_fn(|_| RideResponse::with_capacity::<W>(road.dt_s, road.steps));
        Self::run_batch(models, road, integrator, |_, s| {
            for b in 0..B {
                out[b].push(&s[b]);
            }
        });
        out
    }

    /// Runs the model over `road` (the quarter car on the left track, the half car on both).
    fn simulate(&self, road: &RoadInput, integrator: Integrator) -> RideResponse {
        let [r] = Self::simulate_batch([self], road, integrator);
        r
    }
}

/// Quarter cars over one road, as a [`Batch`].
struct QuarterBatch<'a, const B: usize> {
    cars: [&'a QuarterCar; B],
    consts: [Consts; B],
    road: &'a RoadInput,
}

impl<const B: usize> Batch<4, B, f64> for QuarterBatch<'_, B> {
    #[inline(always)]
    fn derivative(&self, j: usize, y: &[[f64; 4]; B]) -> ([[f64; 4]; B], [f64; B]) {
        let RoadSample { z_left_m: zr, zdot_left_m_s: zr_dot, .. } = self.road.samples[j];
        let mut dy = [[0.0; 4]; B];
        let mut ft = [0.0; B];
        for b in 0..B {
            (dy[b], ft[b]) = self.cars[b].derivative(&self.consts[b], &y[b], zr, zr_dot);
        }
        (dy, ft)
    }
}

/// Half cars over one road, as a [`Batch`].
struct HalfBatch<'a, const B: usize> {
    cars: [&'a HalfCar; B],
    consts: [Consts; B],
    road: &'a RoadInput,
}

impl<const B: usize> Batch<8, B, [f64; 2]> for HalfBatch<'_, B> {
    #[inline(always)]
    fn derivative(&self, j: usize, y: &[[f64; 8]; B]) -> ([[f64; 8]; B], [[f64; 2]; B]) {
        let RoadSample { z_left_m: zl, zdot_left_m_s: zl_dot, z_right_m: zr, zdot_right_m_s: zr_dot } =
            self.road.samples[j];
        let mut dy = [[0.0; 8]; B];
        let mut ft = [[0.0; 2]; B];
        for b in 0..B {
            let (d, tl, tr) = self.cars[b].derivative(&self.consts[b], &y[b], zl, zl_dot, zr, zr_dot);
            dy[b] = d;
            ft[b] = [tl, tr];
        }
        (dy, ft)
    }
}

/// Quarter-car model (seed eqs 1-2): sprung mass on a strut over an unsprung mass on a tyre.
#[derive(Debug, Clone, PartialEq)]
pub struct QuarterCar {
    /// Sprung mass m_s (kg).
    pub sprung_mass_kg: f64,
    /// Unsprung mass m_u (kg).
    pub unsprung_mass_kg: f64,
    /// Spring, damper and stops.
    pub strut: Strut,
    /// Tyre.
    pub tyre: VerticalTyre,
}

impl LumpedModel<1> for QuarterCar {
    /// One corner of `axle` of `vehicle`: half the axle's sprung and unsprung mass.
    fn from_vehicle(vehicle: &Vehicle, axle: AxlePosition) -> QuarterCar {
        let a = vehicle.axle(axle);
        QuarterCar {
            sprung_mass_kg: 0.5 * a.sprung_mass_kg,
            unsprung_mass_kg: 0.5 * a.unsprung_mass_kg,
            strut: a.strut.clone(),
            tyre: VerticalTyre::of(vehicle),
        }
    }

    fn with_scales(&self, scales: Scales) -> QuarterCar {
        QuarterCar { strut: self.strut.with_scales(scales), ..self.clone() }
    }

    fn static_tyre_load_n(&self) -> f64 {
        self.tyre.stiffness_n_per_m * self.static_deflections_m().1
    }

    #[inline]
    fn run_batch<const B: usize>(
        cars: [&QuarterCar; B],
        road: &RoadInput,
        integrator: Integrator,
        mut sink: impl FnMut(usize, &[RideSample<1>; B]),
    ) {
        let c: [Consts; B] = std::array::from_fn(|b| cars[b].consts());
        let z_start = road.samples[0].z_left_m;
        let mut y = [[z_start, 0.0, z_start, 0.0]; B];
        let sys = QuarterBatch { cars, consts: c, road };
        integrate(&sys, &mut y, road.steps, road.dt_s, integrator, |i, y, dy, f_tyre| {
            let s = std::array::from_fn(|b| RideSample {
                body_accel_m_s2: dy[b][1],
                tyre_force_n: [f_tyre[b]],
                travel_m: [y[b][2] - y[b][0]],
                roll_rad: 0.0,
            });
            sink(i, &s);
        });
    }
}

impl QuarterCar {
    /// Static strut compression (m) and tyre deflection (m) on a level road.
    pub fn static_deflections_m(&self) -> (f64, f64) {
        let x0 = self.strut.static_compression_m(self.sprung_mass_kg * GRAVITY_M_S2);
        let d0 = (self.sprung_mass_kg + self.unsprung_mass_kg) * GRAVITY_M_S2 / self.tyre.stiffness_n_per_m;
        (x0, d0)
    }

    /// State derivative for y = [z_s, z_s', z_u, z_u'] and road (z_r, z_r').
    #[inline(always)]
    fn derivative(&self, c: &Consts, y: &[f64; 4], zr: f64, zr_dot: f64) -> ([f64; 4], f64) {
        let Consts { x0, d0, inv_sprung, inv_unsprung, .. } = *c;
        let [zs, vs, zu, vu] = *y;
        let f_strut = self.strut.force_n(x0 + zu - zs, vu - vs);
        let f_tyre = self.tyre.force_n(d0 + zr - zu, zr_dot - vu);
        let a_s = f_strut * inv_sprung - GRAVITY_M_S2;
        let a_u = (f_tyre - f_strut) * inv_unsprung - GRAVITY_M_S2;
        ([vs, a_s, vu, a_u], f_tyre)
    }

    fn consts(&self) -> Consts {
        let statics = self.static_deflections_m();
        Consts::new(statics, self.sprung_mass_kg, self.unsprung_mass_kg, f64::INFINITY, f64::INFINITY)
    }

    /// State history `[z_s, z_s', z_u, z_u']` (m, m/s; from static equilibrium on a level road)
    /// starting from `y0`, over `road`: free vibration and checks of the integrator.
    pub fn trajectory(&self, y0: [f64; 4], road: &RoadInput, integrator: Integrator) -> Vec<[f64; 4]> {
        let sys = QuarterBatch { cars: [self], consts: [self.consts()], road };
        let mut y = [y0];
        let mut out = Vec::with_capacity(road.steps + 1);
        integrate(&sys, &mut y, road.steps, road.dt_s, integrator, |_, y, _, _| out.push(y[0]));
        out.push(y[0]);
        out
    }
}

/// Half-car model of a solid axle with antiroll bar (seed eqs 3-8): body bounce and roll over
/// axle bounce and roll; four degrees of freedom.
#[derive(Debug, Clone, PartialEq)]
pub struct HalfCar {
    /// Sprung mass carried by the axle, m_s (kg).
    pub sprung_mass_kg: f64,
    /// Share of the body roll inertia, I_xx (kg m^2).
    pub sprung_roll_kg_m2: f64,
    /// Axle mass m_u (kg).
    pub unsprung_mass_kg: f64,
    /// Axle roll inertia I_uxx (kg m^2).
    pub unsprung_roll_kg_m2: f64,
    /// Strut per side (left = right, as in the seed).
    pub strut: Strut,
    /// Antiroll bar roll stiffness K_phi (N m/rad), eq 8.
    pub antiroll_n_m_per_rad: f64,
    /// Wheel track t (m).
    pub track_m: f64,
    /// Spring spacing s (m).
    pub spring_track_m: f64,
    /// Tyre (each side).
    pub tyre: VerticalTyre,
}

impl LumpedModel<2> for HalfCar {
    /// The half car of `axle`: the axle's share of the sprung mass, and of the body roll inertia
    /// in the same proportion (the rest of the body is carried by the other axle).
    fn from_vehicle(vehicle: &Vehicle, axle: AxlePosition) -> HalfCar {
        let a = vehicle.axle(axle);
        let share = a.sprung_mass_kg / vehicle.spec.mass.sprung_kg;
        HalfCar {
            sprung_mass_kg: a.sprung_mass_kg,
            sprung_roll_kg_m2: share * vehicle.spec.inertia.sprung_roll_kg_m2,
            unsprung_mass_kg: a.unsprung_mass_kg,
            unsprung_roll_kg_m2: a.unsprung_roll_kg_m2,
            strut: a.strut.clone(),
            antiroll_n_m_per_rad: a.antiroll_n_m_per_rad,
            track_m: a.track_m,
            spring_track_m: a.spring_track_m,
            tyre: VerticalTyre::of(vehicle),
        }
    }

    fn with_scales(&self, scales: Scales) -> HalfCar {
        HalfCar { strut: self.strut.with_scales(scales), ..self.clone() }
    }

    fn static_tyre_load_n(&self) -> f64 {
        self.tyre.stiffness_n_per_m * self.static_deflections_m().1
    }

    #[inline]
    fn run_batch<const B: usize>(
        cars: [&HalfCar; B],
        road: &RoadInput,
        integrator: Integrator,
        mut sink: impl FnMut(usize, &[RideSample<2>; B]),
    ) {
        let c: [Consts; B] = std::array::from_fn(|b| cars[b].consts());
        let (zl0, zr0) = (road.samples[0].z_left_m, road.samples[0].z_right_m);
        let z0 = 0.5 * (zl0 + zr0);
        let mut y: [[f64; 8]; B] = std::array::from_fn(|b| {
            let p0 = (zl0 - zr0) / cars[b].track_m;
            [z0, p0, z0, p0, 0.0, 0.0, 0.0, 0.0]
        });
        let sys = HalfBatch { cars, consts: c, road };
        integrate(&sys, &mut y, road.steps, road.dt_s, integrator, |i, y, dy, ft| {
            let s = std::array::from_fn(|b| {
                let hs = 0.5 * cars[b].spring_track_m;
                let [zs, ps, zu, pu, ..] = y[b];
                RideSample {
                    body_accel_m_s2: dy[b][4],
                    tyre_force_n: ft[b],
                    travel_m: [(zu + pu * hs) - (zs + ps * hs), (zu - pu * hs) - (zs - ps * hs)],
                    roll_rad: ps,
                }
            });
            sink(i, &s);
        });
    }
}

impl HalfCar {
    /// Static strut compression (m) and tyre deflection (m) per side on a level road.
    pub fn static_deflections_m(&self) -> (f64, f64) {
        let x0 = self.strut.static_compression_m(0.5 * self.sprung_mass_kg * GRAVITY_M_S2);
        let d0 = 0.5 * (self.sprung_mass_kg + self.unsprung_mass_kg) * GRAVITY_M_S2 / self.tyre.stiffness_n_per_m;
        (x0, d0)
    }

    fn consts(&self) -> Consts {
        let (m_s, m_u, i_s, i_u) =
            (self.sprung_mass_kg, self.unsprung_mass_kg, self.sprung_roll_kg_m2, self.unsprung_roll_kg_m2);
        Consts::new(self.static_deflections_m(), m_s, m_u, i_s, i_u)
    }

    /// Derivative of y = [z_s, phi_s, z_u, phi_u, z_s', phi_s', z_u', phi_u'] and the tyre loads.
    #[inline(always)]
    fn derivative(&self, c: &Consts, y: &[f64; 8], zl: f64, zl_dot: f64, zr: f64, zr_dot: f64) -> ([f64; 8], f64, f64) {
        let Consts { x0, d0, inv_sprung, inv_unsprung, inv_sprung_roll, inv_unsprung_roll } = *c;
        let [zs, ps, zu, pu, vs, ws, vu, wu] = *y;
        let hs = 0.5 * self.spring_track_m;
        let ht = 0.5 * self.track_m;
        // Strut compressions: axle point minus body point, left at +s/2, right at -s/2.
        let f_l = self.strut.force_n(x0 + (zu + pu * hs) - (zs + ps * hs), (vu + wu * hs) - (vs + ws * hs));
        let f_r = self.strut.force_n(x0 + (zu - pu * hs) - (zs - ps * hs), (vu - wu * hs) - (vs - ws * hs));
        let t_l = self.tyre.force_n(d0 + zl - (zu + pu * ht), zl_dot - (vu + wu * ht));
        let t_r = self.tyre.force_n(d0 + zr - (zu - pu * ht), zr_dot - (vu - wu * ht));
        let bar = self.antiroll_n_m_per_rad * (ps - pu);
        let a_s = (f_l + f_r) * inv_sprung - GRAVITY_M_S2;
        let al_s = ((f_l - f_r) * hs - bar) * inv_sprung_roll;
        let a_u = (t_l + t_r - f_l - f_r) * inv_unsprung - GRAVITY_M_S2;
        let al_u = (-(f_l - f_r) * hs + (t_l - t_r) * ht + bar) * inv_unsprung_roll;
        ([vs, ws, vu, wu, a_s, al_s, a_u, al_u], t_l, t_r)
    }
}
