//! `ridelab inspect`'s terminal text: the statics, ride modes, roll stiffness, cornering
//! stiffness and steady-state cornering of a vehicle ([`Inspection`]).

use crate::foundation::vehicle::GRAVITY_M_S2;
use crate::verification::inspect::Inspection;
use crate::verification::sim::CORNERS;

/// What the terminal shows of `r`.
pub fn terminal_lines(r: &Inspection) -> Vec<String> {
    let mut out = Vec::new();
    out.push(r.vehicle.to_string());
    if let Some(l) = &r.load_case {
        let mm = |x: [f64; 2]| format!("front {:.1} mm, rear {:.1} mm", 1e3 * x[0], 1e3 * x[1]);
        out.push(format!(
            "load case \"{}\": payload {:.1} kg, total {:.1} kg, axle loads front {:.1} kg, rear {:.1} kg",
            l.name, l.payload_kg, l.total_mass_kg, l.axle_loads_kg[0], l.axle_loads_kg[1]
        ));
        out.push(format!(
            "  static spring compression {} (as written: {})",
            mm(l.static_compression_m),
            mm(l.reference_static_compression_m)
        ));
        // A strut without a bump stop has no travel to one (infinite): say so, not "inf mm".
        let travel = |x: [f64; 2]| {
            let one = |v: f64| if v.is_finite() { format!("{:.1} mm", 1e3 * v) } else { "none (no bump stop)".into() };
            format!("front {}, rear {}", one(x[0]), one(x[1]))
        };
        out.push(format!(
            "  travel to bump stop       {} (as written: {})",
            travel(l.travel_to_bump_m),
            travel(l.reference_travel_to_bump_m)
        ));
    }
    out.push(format!("static wheel loads (N)      {}", CORNERS.join("       ")));
    let row = |x: &[f64; 4]| x.iter().map(|v| format!("{v:8.1}")).collect::<Vec<_>>().join(" ");
    out.push(format!("  statics                   {}", row(&r.wheel_loads_statics_n)));
    out.push(format!("  rapier model at rest      {}", row(&r.wheel_loads_simulation_n)));
    out.push("ride modes (linear 7-DOF, undamped):".to_string());
    for m in &r.ride.modes {
        out.push(format!("  {:<12} {:7.3} Hz", m.name, m.frequency_hz));
    }
    out.push(format!(
        "measured on the rapier model (free vibration, dampers off, vertical tyre forces only):\n  bounce {:.3} Hz, pitch {:.3} Hz, roll {:.3} Hz, front wheel hop {:.3} Hz, rear axle hop {:.3} Hz",
        r.measured.bounce_hz, r.measured.pitch_hz, r.measured.roll_hz, r.measured.front_hop_hz, r.measured.rear_hop_hz
    ));
    out.push(format!(
        "roll stiffness (springs + bar): front {:.0} N m/rad, rear {:.0} N m/rad",
        r.ride.roll_stiffness_n_m_per_rad[0], r.ride.roll_stiffness_n_m_per_rad[1]
    ));
    let st = &r.single_track;
    out.push(format!(
        "axle cornering stiffness: front {:.0} N/rad ({:.0} with compliance steer), rear {:.0} N/rad; \
         understeer gradient {:.2} deg/g (single-track model at the static loads)",
        st.cornering_stiffness_n_per_rad[0],
        st.effective_cornering_stiffness_n_per_rad[0],
        st.cornering_stiffness_n_per_rad[1],
        r.understeer_gradient_deg_per_g
    ));
    let ss = &r.steady_state;
    out.push(format!("steady-state cornering on the rapier model ({}):", ss.method));
    for t in &ss.turns {
        out.push(format!(
            "  {:5.2} m/s  a_y {:5.3} g  yaw rate {:6.3} rad/s  roll {:5.2} deg",
            t.speed_m_s,
            t.lateral_accel_m_s2 / GRAVITY_M_S2,
            t.yaw_rate_rad_s,
            t.roll_rad.to_degrees()
        ));
    }
    out.push(format!(
        "  understeer gradient {:.3} deg/g, roll gradient {:.2} deg/g",
        ss.understeer_gradient_deg_per_g, ss.roll_gradient_deg_per_g
    ));
    out
}
