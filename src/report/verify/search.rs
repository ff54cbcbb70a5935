//! A speed search compared (the NHTSA fishhook's tip-up series): a row per speed either design
//! ran, and the report's table of them.

use crate::verification::manoeuvre::SearchGoal;
use crate::verification::metrics::EscIntervention;
use crate::verification::procedure::SpeedRun;
use crate::verification::procedure::compare::SearchComparison;
use std::fmt::Write as _;

pub use crate::verification::metrics::SPIN_OUT_SIDESLIP_DEG;

/// One speed of a search compared: the run of each design there (`None`: not run, the design's
/// search had ended below it).
#[derive(Debug, Clone, serde::Serialize)]
pub struct SearchRow {
    /// The speed's label (`45.0 mph`).
    pub speed: String,
    /// Entry speed (km/h).
    pub entry_kmh: f64,
    /// With the default curves.
    pub default: Option<SearchRowRun>,
    /// With the optimised curves.
    pub optimised: Option<SearchRowRun>,
}

/// One design's run at one speed of a search.
#[derive(Debug, Clone, serde::Serialize)]
pub struct SearchRowRun {
    /// Largest two-wheel lift (mm).
    pub max_two_wheel_lift_mm: f64,
    /// Largest |roll| (deg).
    pub max_abs_roll_deg: f64,
    /// Largest |sideslip| over the whole run, above 5 m/s (deg).
    pub max_abs_sideslip_deg: f64,
    /// The run spun out (sideslip beyond [`SPIN_OUT_SIDESLIP_DEG`]): it ranks no design.
    pub spun_out: bool,
    /// What the ESC did (`None`: no ESC, or ESC off).
    pub esc: Option<EscIntervention>,
    /// This run ended the search (a tip-up, a failure).
    pub ended_search: bool,
    /// What happened: `pass`, `tip-up`, `tip-up (rollover)`, `fail (cone hits)`, each with
    /// `, spin-out` when the run spun out.
    pub result: String,
}

impl SearchRowRun {
    /// The ESC's intervention in words, `-` without an ESC.
    pub fn esc_text(&self) -> String {
        self.esc.map_or_else(|| "-".to_string(), |e| e.text())
    }
}

/// The rows of a search comparison, one per speed either design ran.
pub fn search_rows(sc: &SearchComparison) -> Vec<SearchRow> {
    let goal = sc.default.goal;
    let one = |runs: &[SpeedRun], index: usize| {
        runs.iter().find(|r| r.speed.index == index).map(|r| {
            let ended_search = r.ends_search(goal);
            let result = match (goal, ended_search) {
                (_, false) if r.pass => "pass".to_string(),
                (SearchGoal::LowestTipUp, false) => {
                    format!("no tip-up (fails {})", r.failed().join(", "))
                }
                (SearchGoal::LowestTipUp, true) if r.rollover => "tip-up (rollover)".to_string(),
                (SearchGoal::LowestTipUp, true) => "tip-up".to_string(),
                (_, _) => format!("fail ({})", r.failed().join(", ")),
            };
            let spun_out = r.spun_out();
            SearchRowRun {
                max_two_wheel_lift_mm: 1000.0 * r.max_two_wheel_lift_m,
                max_abs_roll_deg: r.max_abs_roll_deg,
                max_abs_sideslip_deg: r.max_abs_sideslip_deg,
                spun_out,
                esc: r.esc,
                ended_search,
                result: if spun_out { format!("{result}, spin-out") } else { result },
            }
        })
    };
    let n = sc.default.runs.len().max(sc.optimised.runs.len());
    sc.default.planned[..n]
        .iter()
        .map(|s| SearchRow {
            speed: s.label(),
            entry_kmh: s.entry_kmh,
            default: one(&sc.default.runs, s.index),
            optimised: one(&sc.optimised.runs, s.index),
        })
        .collect()
}

/// The report's section on a search compared: each design's result, then per speed run the
/// largest two-wheel lift and |roll| of both.
pub(super) fn search_section(sc: &SearchComparison) -> String {
    let mut md = format!(
        "Speed series, each speed an independent run: {} with the default curves, {} with the optimised. The metric table and the figures below are of the runs at {}, the highest speed both designs ran.\n\n",
        sc.default.result_text(),
        sc.optimised.result_text(),
        sc.shown.label()
    );
    md.push_str("| entry speed | design | max two-wheel lift (mm) | max \\|roll\\| (deg) | max \\|sideslip\\| (deg) | ESC | result |\n|---|---|---|---|---|---|---|\n");
    for row in search_rows(sc) {
        let speed = if row.speed.ends_with("mph") {
            format!("{} ({:.1} km/h)", row.speed, row.entry_kmh)
        } else {
            row.speed.clone()
        };
        for (design, run) in [("default", &row.default), ("optimised", &row.optimised)] {
            let _ = match run {
                Some(r) => writeln!(
                    md,
                    "| {speed} | {design} | {:.1} | {:.1} | {:.1} | {} | {} |",
                    r.max_two_wheel_lift_mm,
                    r.max_abs_roll_deg,
                    r.max_abs_sideslip_deg,
                    r.esc_text(),
                    r.result
                ),
                None => writeln!(md, "| {speed} | {design} | not run | | | | |"),
            };
        }
    }
    md.push('\n');
    md
}
