//! `ridelab inspect`: statics, ride frequencies, roll stiffness and understeer of a vehicle.

use ridelab::Result;
use ridelab::verification::sim::CORNERS;
use std::path::PathBuf;

/// Arguments of `ridelab inspect`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Vehicle file.
    #[arg(long, default_value = "vehicles/van.toml")]
    vehicle: PathBuf,
    /// Optimised curves to apply (`optimised.toml`).
    #[arg(long)]
    curves: Option<PathBuf>,
    /// Load case of the vehicle file (`[[load_case]]` name) [default: the vehicle as written].
    #[arg(long, value_name = "NAME")]
    load_case: Option<String>,
    /// Print the result as JSON.
    #[arg(long)]
    json: bool,
}

pub fn run(a: Args) -> Result<()> {
    let vehicle = ridelab::pipeline::loaded_vehicle(&a.vehicle, a.load_case.as_deref(), a.curves.as_deref())?;
    let r = ridelab::verification::inspect::inspect(&vehicle)?;
    if a.json {
        super::print_json(&serde_json::to_value(&r).expect("inspection serialises"));
        return Ok(());
    }
    println!("{}", r.vehicle);
    if let Some(l) = &r.load_case {
        let mm = |x: [f64; 2]| format!("front {:.1} mm, rear {:.1} mm", 1e3 * x[0], 1e3 * x[1]);
        println!(
            "load case \"{}\": payload {:.1} kg, total {:.1} kg, axle loads front {:.1} kg, rear {:.1} kg",
            l.name, l.payload_kg, l.total_mass_kg, l.axle_loads_kg[0], l.axle_loads_kg[1]
        );
        println!(
            "  static spring compression {} (as written: {})",
            mm(l.static_compression_m),
            mm(l.reference_static_compression_m)
        );
        println!(
            "  travel to bump stop       {} (as written: {})",
            mm(l.travel_to_bump_m),
            mm(l.reference_travel_to_bump_m)
        );
    }
    println!("static wheel loads (N)      {}", CORNERS.join("       "));
    let row = |x: &[f64; 4]| x.iter().map(|v| format!("{v:8.1}")).collect::<Vec<_>>().join(" ");
    println!("  statics                   {}", row(&r.wheel_loads_statics_n));
    println!("  rapier model at rest      {}", row(&r.wheel_loads_simulation_n));
    println!("ride modes (linear 7-DOF, undamped):");
    for m in &r.ride.modes {
        println!("  {:<12} {:7.3} Hz", m.name, m.frequency_hz);
    }
    println!(
        "measured on the rapier model (free vibration, dampers off, vertical tyre forces only):\n  bounce {:.3} Hz, pitch {:.3} Hz, roll {:.3} Hz, front wheel hop {:.3} Hz, rear axle hop {:.3} Hz",
        r.measured.bounce_hz, r.measured.pitch_hz, r.measured.roll_hz, r.measured.front_hop_hz, r.measured.rear_hop_hz
    );
    println!(
        "roll stiffness (springs + bar): front {:.0} N m/rad, rear {:.0} N m/rad",
        r.ride.roll_stiffness_n_m_per_rad[0], r.ride.roll_stiffness_n_m_per_rad[1]
    );
    let st = &r.single_track;
    println!(
        "axle cornering stiffness: front {:.0} N/rad ({:.0} with compliance steer), rear {:.0} N/rad; \
         understeer gradient {:.2} deg/g (single-track model at the static loads)",
        st.cornering_stiffness_n_per_rad[0],
        st.effective_cornering_stiffness_n_per_rad[0],
        st.cornering_stiffness_n_per_rad[1],
        r.understeer_gradient_deg_per_g
    );
    let ss = &r.steady_state;
    println!("steady-state cornering on the rapier model ({}):", ss.method);
    for t in &ss.turns {
        println!(
            "  {:5.2} m/s  a_y {:5.3} g  yaw rate {:6.3} rad/s  roll {:5.2} deg",
            t.speed_m_s,
            t.lateral_accel_m_s2 / ridelab::foundation::vehicle::GRAVITY_M_S2,
            t.yaw_rate_rad_s,
            t.roll_rad.to_degrees()
        );
    }
    println!(
        "  understeer gradient {:.3} deg/g, roll gradient {:.2} deg/g",
        ss.understeer_gradient_deg_per_g, ss.roll_gradient_deg_per_g
    );
    Ok(())
}
