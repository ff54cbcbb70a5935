//! Mass properties, once: how a mass on two axles shares out between them (the lever rule) and
//! how a payload combines with a body (centre of gravity and the parallel-axis theorem). The
//! lumped models, the load cases and the full vehicle's structure all use these, so that the
//! statics are written in one place.
//!
//! Each function keeps the floating-point order its callers had, so results are bit for bit what
//! they were when each caller had its own copy.

use super::VehicleSpec;

/// Each axle's share of a mass `mass_kg` whose centre of gravity lies `cg_to_front_m` behind the
/// front axle and `cg_to_rear_m` ahead of the rear, front then rear (kg): the lever rule, from the
/// moments of the weight about each axle's contact line (statics of a beam on two supports),
/// `m_f = m b / l` and `m_r = m a / l` with `l` the wheelbase.
pub fn axle_shares_kg(mass_kg: f64, cg_to_front_m: f64, cg_to_rear_m: f64, wheelbase_m: f64) -> [f64; 2] {
    [mass_kg * cg_to_rear_m / wheelbase_m, mass_kg * cg_to_front_m / wheelbase_m]
}

/// The sprung mass of `spec` shared between its axles by the lever rule ([`axle_shares_kg`]),
/// front then rear (kg), with the wheelbase `a + b` of its geometry.
pub fn sprung_axle_shares_kg(spec: &VehicleSpec) -> [f64; 2] {
    let g = &spec.geometry;
    let wheelbase = g.cg_to_front_axle_m + g.cg_to_rear_axle_m;
    axle_shares_kg(spec.mass.sprung_kg, g.cg_to_front_axle_m, g.cg_to_rear_axle_m, wheelbase)
}

/// [`sprung_axle_shares_kg`] with the rear share taken as what the front share leaves,
/// `m_r = m - m_f`: equal to `m a / l` in exact arithmetic and within an ulp of it in floating
/// point, with the two shares summing to the sprung mass exactly. The full vehicle's strut loads
/// (`verification::sim::build`) have always been computed this way; they keep it so that their
/// results stay bit for bit.
pub fn sprung_axle_shares_summing_kg(spec: &VehicleSpec) -> [f64; 2] {
    let [front, _] = sprung_axle_shares_kg(spec);
    [front, spec.mass.sprung_kg - front]
}

/// A body (mass `m_b`, centre of gravity at the origin) and a payload (mass `m_p`, centre of
/// gravity at `p`) combined into one rigid body: its mass `m = m_b + m_p`, its centre of gravity
/// `c = m_p p / m` and each part's offset from it (`-c` and `p - c`), from which
/// [`Combination::moments_kg_m2`] and [`Combination::product_xz_transfer_kg_m2`] give the
/// combined inertia about `c` by the parallel-axis (Huygens-Steiner) theorem,
/// `I = I_b + I_p + sum m_i (d_i . d_i - d_i d_i^T)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Combination {
    /// The body's mass m_b (kg).
    pub body_kg: f64,
    /// The payload's mass m_p (kg).
    pub payload_kg: f64,
    /// The combined mass m (kg).
    pub mass_kg: f64,
    /// The combined centre of gravity c in the body's frame (m).
    pub cg_m: [f64; 3],
    /// The body's centre of gravity from c, `-c` (m).
    pub body_offset_m: [f64; 3],
    /// The payload's centre of gravity from c, `p - c` (m).
    pub payload_offset_m: [f64; 3],
}

impl Combination {
    /// The body of mass `body_kg` with the payload `payload_kg` at `payload_at_m` (the body's
    /// frame, origin at its centre of gravity).
    pub fn new(body_kg: f64, payload_kg: f64, payload_at_m: [f64; 3]) -> Combination {
        let m = body_kg + payload_kg;
        let p = payload_at_m;
        let c: [f64; 3] = std::array::from_fn(|k| payload_kg * p[k] / m);
        let body_offset_m: [f64; 3] = std::array::from_fn(|k| -c[k]);
        let payload_offset_m: [f64; 3] = std::array::from_fn(|k| p[k] - c[k]);
        Combination { body_kg, payload_kg, mass_kg: m, cg_m: c, body_offset_m, payload_offset_m }
    }

    /// The parallel-axis term of the axis normal to the axes `a` and `b` (0 x, 1 y, 2 z):
    /// `m_b (d_a^2 + d_b^2) + m_p (d_a^2 + d_b^2)`, each with its part's offset.
    fn transfer(&self, a: usize, b: usize) -> f64 {
        let (ds, dp) = (self.body_offset_m, self.payload_offset_m);
        self.body_kg * (ds[a] * ds[a] + ds[b] * ds[b]) + self.payload_kg * (dp[a] * dp[a] + dp[b] * dp[b])
    }

    /// The combined moments of inertia about c, axes x, y, z (kg m^2), from the body's `body` and
    /// the payload's `payload`, each about its own centre of gravity, axes parallel.
    pub fn moments_kg_m2(&self, body: [f64; 3], payload: [f64; 3]) -> [f64; 3] {
        [
            body[0] + payload[0] + self.transfer(1, 2),
            body[1] + payload[1] + self.transfer(0, 2),
            body[2] + payload[2] + self.transfer(0, 1),
        ]
    }

    /// What the parallel-axis theorem adds to the product of inertia `Ixz = integral of x z dm`
    /// (kg m^2): `m_b x_b z_b + m_p x_p z_p` with each part's offset from c (a point mass has no
    /// product of its own about its centre of gravity).
    pub fn product_xz_transfer_kg_m2(&self) -> f64 {
        let (ds, dp) = (self.body_offset_m, self.payload_offset_m);
        self.body_kg * ds[0] * ds[2] + self.payload_kg * dp[0] * dp[2]
    }
}
