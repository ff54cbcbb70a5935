//! Outputs of the study (`ridelab study`): the per-axle directories (each one axle's
//! optimisation outputs, [`crate::report::optimise`], with its cases and Pareto front), the
//! study's `optimised.toml`, `pareto.csv`, `report.md` and `summary.json`, and its terminal lines.

use crate::foundation::error::Result;
use crate::foundation::io::write_text;
use crate::report::optimise::{describe, optimum_json, write_grid, write_optimisation};
use crate::report::recording::write_history_recording;
use crate::seed::robust::{CaseComparison, Improvement, ParetoFront};
use crate::seed::study::{AxleStudy, Study};
use crate::seed::study_file::Study as StudyFile;
use std::fmt::Write as _;
use std::path::Path;

/// The summary of one axle of a study: its optimum, the grid's best cell and their agreement,
/// the paired improvement (own and held-out roads), the optimum's spread and the Pareto front.
pub fn axle_json(a: &AxleStudy) -> serde_json::Value {
    let mut j = optimum_json(&a.optimum);
    j["grid_best"] = serde_json::json!({ "scales": a.grid.best.scales, "objective": a.grid.best.objective });
    j["agrees_with_grid"] = serde_json::json!(a.agrees_with_grid);
    j["case_realisations"] = serde_json::json!(a.objective.case_count());
    j["improvement"] = improvement_json(&a.improvement);
    if let Some(h) = &a.held_out {
        j["improvement_held_out"] = improvement_json(h);
    }
    if let Some(s) = &a.spread {
        j["optimum_spread"] = serde_json::json!({
            "spring": s.spring, "damper": s.damper,
            "optima": s.optima.iter().map(|e| e.scales).collect::<Vec<_>>(),
        });
    }
    if let Some(p) = &a.pareto {
        j["pareto"] = serde_json::json!({
            "points": p.points.len(),
            "non_dominated": p.front().len(),
            "optimum": { "comfort": p.optimum.0, "road_holding": p.optimum.1 },
        });
    }
    j
}

fn improvement_json(i: &Improvement) -> serde_json::Value {
    serde_json::json!({
        "realisations": i.realisations,
        "objective_reduction": i.objective_reduction,
        "objective_reduction_pct": i.objective_reduction_pct,
        "body_accel_change_pct": i.body_accel_change_pct,
        "road_holding_change_pct": i.road_holding_change_pct,
        "roll_change_pct": i.roll_change_pct,
        "significant": i.significant(),
        "verdict": i.verdict(),
    })
}

/// A CSV text cell, quoted when it holds a comma or a quote.
fn cell(s: &str) -> String {
    if s.contains(',') || s.contains('"') { format!("\"{}\"", s.replace('"', "\"\"")) } else { s.to_string() }
}

/// A number cell: empty when not finite.
fn num(v: f64) -> String {
    if v.is_finite() { format!("{v}") } else { String::new() }
}

/// `cases.csv` of one axle: per operating case, the base design's and the optimum's indices,
/// each as the mean and the half-width of its 95 % interval over the realisations.
fn cases_csv(file: &StudyFile, rows: &[CaseComparison]) -> String {
    let mut s = String::from("case,name,road,speed_kmh,load_case,weight,realisations");
    let indices =
        ["body_accel_wrms_m_s2", "dynamic_load_coefficient", "tyre_force_range_n", "roll_rms_rad", "objective"];
    for design in ["base", "optimum"] {
        for i in indices {
            let _ = write!(s, ",{design}_{i},{design}_{i}_ci95");
        }
    }
    s.push('\n');
    for r in rows {
        let c = &file.cases[r.case];
        let _ = write!(
            s,
            "{},{},{},{},{},{},{}",
            r.case + 1,
            cell(&c.name),
            cell(&file.road_names[c.road]),
            num(c.speed_m_s * 3.6),
            cell(c.load_case.as_deref().unwrap_or("as built")),
            num(c.weight),
            r.base.objective.n
        );
        for d in [&r.base, &r.design] {
            for m in [
                d.indices.body_accel_wrms_m_s2,
                d.indices.dynamic_load_coefficient,
                d.indices.tyre_force_range_n,
                d.indices.roll_rms_rad,
                d.objective,
            ] {
                let _ = write!(s, ",{},{}", num(m.mean), num(m.half_width));
            }
        }
        s.push('\n');
    }
    s
}

/// `pareto.csv`: every weight-sweep point of both axles.
fn pareto_csv(study: &Study) -> String {
    let mut s = String::from(
        "axle,alpha,spring_scale,damper_scale,comfort_rel,road_holding_rel,body_accel_wrms_m_s2,dynamic_load_coefficient,tyre_force_range_n,roll_rms_rad,non_dominated\n",
    );
    for a in &study.axles {
        let Some(p) = &a.pareto else { continue };
        for q in &p.points {
            let e = &q.evaluation;
            let _ = writeln!(
                s,
                "{},{},{},{},{},{},{},{},{},{},{}",
                a.axle().name(),
                num(q.alpha),
                num(e.scales.spring),
                num(e.scales.damper),
                num(q.comfort),
                num(q.road_holding),
                num(e.indices.body_accel_wrms_m_s2),
                num(e.indices.dynamic_load_coefficient),
                num(e.indices.tyre_force_range_n),
                num(e.indices.roll_rms_rad),
                q.non_dominated
            );
        }
    }
    s
}

/// A road-holding index's name in words.
fn road_holding_words(r: crate::seed::objective::RoadHolding) -> &'static str {
    match r {
        crate::seed::objective::RoadHolding::TyreForceRange => "tyre-force range",
        crate::seed::objective::RoadHolding::DynamicLoadCoefficient => "dynamic load coefficient",
    }
}

/// A combination rule in words.
fn combination_words(c: crate::seed::objective::Combination) -> &'static str {
    match c {
        crate::seed::objective::Combination::WeightedMean => "weighted mean",
        crate::seed::objective::Combination::WorstCase => "worst case",
    }
}

/// The road-holding index of an axle's objective in words.
fn holding_words(a: &AxleStudy) -> &'static str {
    road_holding_words(a.objective.problem.road_holding)
}

/// `pareto.svg` of one axle: comfort against road holding, both relative to the base design.
fn write_pareto_figure(dir: &Path, a: &AxleStudy, p: &ParetoFront) -> Result<()> {
    let pts: Vec<(f64, f64)> = p.points.iter().map(|q| (q.comfort, q.road_holding)).collect();
    let mut front: Vec<(f64, f64)> = p.front().iter().map(|q| (q.comfort, q.road_holding)).collect();
    front.sort_by(|x, y| x.0.total_cmp(&y.0));
    crate::report::plot::front_plot(
        &dir.join("pareto.svg"),
        &format!(
            "{} axle: comfort against road holding over {} case-realisations",
            a.axle().name(),
            a.objective.case_count()
        ),
        "Wk-weighted body acceleration / base design",
        &format!("{} / base design", holding_words(a)),
        &pts,
        &front,
        &[("base design", 1.0, 1.0), ("study optimum", p.optimum.0, p.optimum.1)],
    )
}

/// Writes the study's outputs: per axle `out/<axle>/` (`optimised.toml` of the axle,
/// `history.csv`, `grid.csv`, `cases.csv`, figures, `pareto.svg`, `recording.rrd`), and
/// `out/optimised.toml`, `out/pareto.csv` and the study report `out/report.md`.
pub fn write_study(
    out: &Path,
    file: &StudyFile,
    study: &Study,
    transfer: &[crate::verification::procedure::transfer::TransferMap],
) -> Result<()> {
    let vehicle = &file.vehicle;
    for a in &study.axles {
        let dir = out.join(a.axle().name());
        write_optimisation(&dir, vehicle, &a.objective, &a.optimum)?;
        write_grid(&dir, &a.grid, Some(&a.optimum))?;
        write_text(&dir.join("cases.csv"), &cases_csv(file, &a.cases))?;
        if let Some(p) = &a.pareto {
            write_pareto_figure(&dir, a, p)?;
        }
        write_history_recording(
            &dir.join("recording.rrd"),
            "ridelab study",
            a.model(),
            Some(&a.optimum),
            Some(&a.grid),
            a.pareto.as_ref(),
        )?;
    }
    if study.axles.iter().any(|a| a.pareto.is_some()) {
        write_text(&out.join("pareto.csv"), &pareto_csv(study))?;
    }
    let mut report = study_report(file, study);
    if !transfer.is_empty() {
        report += "## The lumped optimum on the full vehicle\n\n";
        report += &crate::report::transfer::transfer_paragraph(transfer);
        report += " (`transfer.csv`, `transfer-front.svg`, `transfer-rear.svg`)\n";
    }
    write_text(&out.join("report.md"), &report)?;
    study.curves.save(&out.join("optimised.toml"))
}

/// The study's `summary.json`: per axle its summary ([`axle_json`]) with the full-vehicle map
/// around its optimum when there is one, and the verification's headline metrics per manoeuvre
/// when it ran ([`crate::report::verify::verification_json`]).
pub fn summary_json(
    study: &Study,
    transfer: &[crate::verification::procedure::transfer::TransferMap],
    comparisons: Option<&[crate::verification::procedure::compare::LoadCaseComparison]>,
) -> serde_json::Value {
    let mut summary = serde_json::Map::new();
    for a in &study.axles {
        let mut j = axle_json(a);
        if let Some(m) = transfer.iter().find(|m| m.axle == a.axle()) {
            j["full_vehicle_transfer"] = crate::report::transfer::map_json(m);
        }
        summary.insert(a.axle().name().to_string(), j);
    }
    if let Some(comparisons) = comparisons {
        summary.insert("verification".to_string(), crate::report::verify::verification_json(comparisons));
    }
    serde_json::Value::Object(summary)
}

/// Writes `summary` as `dir/summary.json`.
pub fn write_summary(dir: &Path, summary: &serde_json::Value) -> Result<()> {
    write_text(&dir.join("summary.json"), &serde_json::to_string_pretty(summary).expect("JSON"))
}

/// A scale's spread in words.
fn spread_text(s: &crate::foundation::statistics::Spread) -> String {
    format!("{:.3} to {:.3} (mean {:.3}, sd {:.3})", s.min, s.max, s.mean, s.std_dev)
}

/// What the terminal shows of a study, per axle: the optimum with its spread, the improvement
/// with its confidence interval, the Pareto front's size.
pub fn terminal_lines(
    file: &StudyFile,
    study: &Study,
    transfer: &[crate::verification::procedure::transfer::TransferMap],
) -> Vec<String> {
    let s = &file.spec;
    let mut out = vec![format!(
        "{}: {} cases x {} road realisations, {} s records, {} of the objectives, road holding by the {}",
        s.name,
        file.cases.len(),
        s.realisations,
        s.duration_s,
        combination_words(s.combine),
        road_holding_words(s.road_holding)
    )];
    for a in &study.axles {
        let (model, opt, map) = (a.model(), &a.optimum, &a.grid);
        out.push(format!(
            "{} axle ({} car), SLSQP {} in {} iterations / {} evaluations",
            a.axle().name(),
            model.name(),
            opt.status,
            opt.iterations,
            opt.evaluations
        ));
        out.push(format!("  base       {}", describe(model, &opt.initial)));
        out.push(format!("  optimised  {}", describe(model, &opt.best)));
        out.push(format!("  grid best  {}  ({} x {})", describe(model, &map.best), map.n, map.n));
        out.push(format!("  {}", cross_check_words(a, " with the grid's best cell")));
        if let Some(sp) = &a.spread {
            out.push(format!(
                "  optimum per realisation ({}): spring {}, damper {}",
                sp.optima.len(),
                spread_text(&sp.spring),
                spread_text(&sp.damper)
            ));
        }
        out.push(format!("  improvement on the study's roads: {}", a.improvement.verdict()));
        if let Some(h) = &a.held_out {
            out.push(format!("  improvement on {} held-out roads: {}", h.realisations.len(), h.verdict()));
        }
        if let Some(p) = &a.pareto {
            out.push(format!(
                "  Pareto front: {} of {} weight-sweep optima non-dominated (comfort against {})",
                p.front().len(),
                p.points.len(),
                holding_words(a)
            ));
        }
        if let Some(m) = transfer.iter().find(|m| m.axle == a.axle()) {
            let (b, g) = (m.best_cell(), m.gap());
            out.push(format!(
                "  full vehicle ({} x {} map, {} cases): best spring {:.3}, damper {:.3} (I {:.4}); the lumped optimum ranks {} of {} (I {:.4}); gap {:+.3} spring, {:+.3} damper",
                m.spring.len(),
                m.damper.len(),
                m.cases.len(),
                b.scales.spring,
                b.scales.damper,
                b.objective,
                m.lumped_rank,
                m.cells.len(),
                m.lumped.objective,
                g.spring,
                g.damper
            ));
        }
    }
    out
}

/// `mean ± half-width` of a percentage.
fn pct(m: &crate::foundation::statistics::MeanInterval) -> String {
    if m.half_width.is_finite() {
        format!("{:+.2} % ± {:.2} %", m.mean, m.half_width)
    } else {
        format!("{:+.2} %", m.mean)
    }
}

/// The study report `report.md`.
pub fn study_report(file: &StudyFile, study: &Study) -> String {
    let s = &file.spec;
    let mut r = String::new();
    let _ = writeln!(r, "# {}\n", s.name);
    if !s.description.is_empty() {
        let _ = writeln!(r, "{}\n", s.description.trim());
    }
    let n_cases = file.cases.len();
    let seeds = if s.realisations == 1 {
        format!("seed {}", s.seed)
    } else {
        format!("seeds {} to {}", s.seed, s.seed + s.realisations as u64 - 1)
    };
    let _ = writeln!(
        r,
        "Study file `{}`, vehicle `{}`. {} operating case{} (roads x speeds x loads), each on {} road realisation{} ({seeds}), {} s records with the first {} s dropped. Every design drives over the same road samples (common random numbers), so the differences between designs below are not road noise. Objective: the {} over the cases of eqs 21-22 with weights {:?} and the {} as the road-holding index, each index divided by the base design's on the same case and road.\n",
        file.path.display(),
        file.vehicle.path.display(),
        n_cases,
        if n_cases == 1 { "" } else { "s" },
        s.realisations,
        if s.realisations == 1 { "" } else { "s" },
        s.duration_s,
        s.transient_s,
        combination_words(s.combine),
        s.weights,
        road_holding_words(s.road_holding)
    );
    for a in &study.axles {
        let name = a.axle().name();
        let (b, o) = (&a.optimum.initial, &a.optimum.best);
        let _ = writeln!(r, "## {} axle ({} car)\n", name, a.model().name());
        let _ = writeln!(
            r,
            "Optimum: spring scale {:.3}, damper scale {:.3}, objective {:.4} (base design {:.4}); SLSQP {} after {} iterations; the {} x {} grid's best cell is spring {:.3}, damper {:.3} ({}).\n",
            o.scales.spring,
            o.scales.damper,
            o.objective,
            b.objective,
            a.optimum.status,
            a.optimum.iterations,
            a.grid.n,
            a.grid.n,
            a.grid.best.scales.spring,
            a.grid.best.scales.damper,
            cross_check_words(a, "")
        );
        if let Some(sp) = &a.spread {
            let _ = writeln!(
                r,
                "**How far the optimum moves with the roads.** Re-optimised on each of the {} realisations alone (all cases), the optimal spring scale spans {} and the damper scale {}.\n",
                sp.optima.len(),
                spread_text(&sp.spring),
                spread_text(&sp.damper)
            );
        }
        let imp = |r: &mut String, label: &str, i: &Improvement| {
            let _ = writeln!(r, "**Improvement {label}.** {}.", i.verdict());
            let _ = writeln!(
                r,
                "Paired changes of the optimum against the base design (mean ± 95 % CI over {} realisations): objective {}, Wk-weighted body acceleration {}, {} {}{}.\n",
                i.realisations.len(),
                pct(&crate::foundation::statistics::MeanInterval {
                    mean: -i.objective_reduction_pct.mean,
                    ..i.objective_reduction_pct
                }),
                pct(&i.body_accel_change_pct),
                holding_words(a),
                pct(&i.road_holding_change_pct),
                if a.model().counts_roll() { format!(", roll RMS {}", pct(&i.roll_change_pct)) } else { String::new() }
            );
        };
        imp(&mut r, "on the study's roads", &a.improvement);
        if let Some(h) = &a.held_out {
            imp(&mut r, &format!("on {} held-out roads the optimisation never saw", h.realisations.len()), h);
        }
        if let Some(p) = &a.pareto {
            let _ = writeln!(
                r,
                "**Trade-off.** A weight sweep over SLSQP ({} points) gives {} non-dominated designs of comfort against {} (`pareto.csv`, `{name}/pareto.svg`); the study optimum sits at comfort {:.3}, road holding {:.3} relative to the base design.\n",
                p.points.len(),
                p.front().len(),
                holding_words(a),
                p.optimum.0,
                p.optimum.1
            );
        }
        let _ = writeln!(r, "Per case (mean ± 95 % CI over the realisations; `{name}/cases.csv`):\n");
        let _ = writeln!(
            r,
            "| case | weight | base a_w (m/s²) | optimum a_w (m/s²) | base DLC | optimum DLC | base range (N) | optimum range (N) |"
        );
        let _ = writeln!(r, "|---|---|---|---|---|---|---|---|");
        for c in &a.cases {
            let oc = &file.cases[c.case];
            let _ = writeln!(
                r,
                "| {} | {:.3} | {} | {} | {} | {} | {} | {} |",
                oc.name,
                oc.weight,
                c.base.indices.body_accel_wrms_m_s2.text(3),
                c.design.indices.body_accel_wrms_m_s2.text(3),
                c.base.indices.dynamic_load_coefficient.text(4),
                c.design.indices.dynamic_load_coefficient.text(4),
                c.base.indices.tyre_force_range_n.text(0),
                c.design.indices.tyre_force_range_n.text(0)
            );
        }
        r.push('\n');
    }
    r
}

/// The terminal's last lines of a study written to `out`: where its outputs are, the
/// verification's report first when it ran (`verified`).
pub fn written_lines(out: &Path, verified: bool) -> Vec<String> {
    let mut lines = Vec::new();
    if verified {
        lines.push(format!("wrote {}", out.join("verify/report.md").display()));
    }
    lines.push(format!(
        "wrote {}, {} and {}",
        out.join("report.md").display(),
        out.join("optimised.toml").display(),
        out.join("summary.json").display()
    ));
    lines
}

/// SLSQP against the grid in words: agrees, disagrees (each followed by `what`), or a grid too
/// coarse to tell.
fn cross_check_words(a: &AxleStudy, what: &str) -> String {
    let min = crate::seed::study::MIN_CROSS_CHECK_GRID_N;
    if a.grid.n < min {
        format!("the {n} x {n} grid is too coarse to cross-check SLSQP (give grid_n >= {min})", n = a.grid.n)
    } else if a.agrees_with_grid {
        format!("SLSQP agrees{what}")
    } else {
        format!("SLSQP DISAGREES{what}")
    }
}
