//! `sosmc optimize`: the poles of the x–θ channel (y–φ linked) that minimise a
//! weighted cost, by Nelder–Mead from the presets, optionally over a Monte
//! Carlo set of plants; the best design with every metric, against each preset.

use crate::args::OptimizeArgs;
use crate::exit::{BadInput, emit, warn};
use crate::overrides;
use crate::table::Table;
use sosmc::Design;
use sosmc::optimize::{Settings, optimize};
use std::time::Instant;

pub fn run(a: &OptimizeArgs) -> Result<u8, BadInput> {
    let base = overrides::checked(overrides::apply_common(
        overrides::load(&a.scenario)?,
        &a.scenario,
    )?)?;
    let p = Settings {
        cost: a.cost.clone(),
        weights: a.weights.clone(),
        start: a.start.clone(),
        starts: a.starts,
        robust: a.robust,
        spread_pct: a.spread,
        seed: a.seed,
        max_evals: a.max_evals,
        form: a.form,
        max_pole: a.max_pole,
        min_zeta: a.min_zeta,
        min_decay: a.min_decay,
    }
    .problem(base)
    .map_err(|(flag, msg)| BadInput::new(format!("--{flag}: {msg}")))?;
    if let Some(w) = a.omega0 {
        return shape_at(a, p.base.clone(), p.cost.clone(), w);
    }
    if a.fastest {
        return fastest_of(a, p.base.clone());
    }
    crate::study::install_ctrl_c();
    let progress = sosmc_batch::Progress::new();
    let runner = sosmc_batch::runner(a.threads, &progress);
    let t0 = Instant::now();
    let verbose = !a.json;
    let mut best = f64::INFINITY;
    let mut n = 0usize;
    let found = optimize(&p, &runner, &mut |e| {
        n += 1;
        // The best so far as the result counts it: inside the region.
        if e.cost < best && p.admits(&e.design) {
            best = e.cost;
            if verbose {
                warn(&format!(
                    "eval {n}: cost {} at {}",
                    sosmc::table::number(e.cost),
                    poles_text(&e.design)
                ));
            }
        }
        !crate::study::interrupted()
    });
    let seconds = t0.elapsed().as_secs_f64();
    let best_sc = p.scenario(found.best.design);
    let result = sosmc::run(&best_sc).map_err(|e| BadInput::new(e.to_string()))?;
    let g = best_sc.controller.model.g;
    let cubic = found.best.design.cubic();
    let c = sosmc::control::placement::channel_coefficients(&cubic, g, 0.0);
    let limits = p.limits_at(&found.best.design);
    if a.json {
        let v = sosmc::optimize::summary_json(&p, &found, &result, seconds);
        emit(&(serde_json::to_string_pretty(&v).unwrap_or_default() + "\n"));
    } else {
        let mut s = format!(
            "optimum of cost = {}{} over the x–θ poles (y–φ linked), \
             in the region |p| ≤ {}, Re p ≤ −{}, ζ ≥ {}\n\n",
            p.cost,
            match p.robust {
                Some(r) => format!(
                    ", averaged over {} plants within ±{} % (seed {})",
                    r.draws, r.spread_pct, r.seed
                ),
                None => String::new(),
            },
            p.max_pole,
            p.min_decay,
            p.min_zeta
        );
        s.push_str(&format!(
            "best poles   {}\n",
            poles_text(&found.best.design)
        ));
        s.push_str(&format!(
            "polynomial   λ³ + {:.6} λ² + {:.6} λ + {:.6}\n",
            cubic.p2, cubic.p1, cubic.p0
        ));
        s.push_str(&format!(
            "surface      c1 = {:.6}, c2 = {:.6}, c3 = {:.6}, c4 = {:.6} (at hover, g = {g})\n",
            c[0], c[1], c[2], c[3]
        ));
        s.push_str(&format!(
            "cost         {}\n",
            sosmc::table::number(found.best.cost)
        ));
        for l in &limits {
            s.push_str(&format!(
                "on a limit   {}: the region, not the cost alone, sets this optimum\n",
                l.text()
            ));
        }
        s.push_str(&format!(
            "searched     {} evaluations, {} runs, {:.2} s{}\n\n",
            found.path.len(),
            found.runs,
            seconds,
            if found.stopped { " (interrupted)" } else { "" }
        ));
        let mut t = Table::with_header(["start", "poles", "cost", "vs best"]);
        for (pr, cost) in &found.presets {
            let outside = if p.admits(&pr.design()) {
                ""
            } else {
                " (outside the region)"
            };
            t.row([
                format!("{}{outside}", pr.name()),
                poles_text(&pr.design()),
                sosmc::table::number(*cost),
                if cost.is_finite() && found.best.cost > 0.0 {
                    format!("{:.3}×", cost / found.best.cost)
                } else {
                    "-".into()
                },
            ]);
        }
        s.push_str(&t.render());
        s.push_str("\nthe best design's run (nominal plant):\n");
        let mut m = Table::new();
        for r in sosmc::table::metric_rows(&result.metrics) {
            m.row([r.label(), r.shown()]);
        }
        s.push_str(&m.render());
        emit(&s);
    }
    Ok(if found.stopped {
        crate::study::INTERRUPTED
    } else {
        0
    })
}

/// `-0.5, -2.2 ± 2.2j`.
pub fn poles_text(d: &Design) -> String {
    let p = d.poles();
    let mut parts = Vec::new();
    for z in p.iter() {
        if z.im < 0.0 {
            continue;
        }
        if z.im > 0.0 {
            parts.push(format!("{:.4} ± {:.4}j", z.re, z.im));
        } else {
            parts.push(format!("{:.4}", z.re));
        }
    }
    parts.join(", ")
}

/// `--omega0 W`: the optimum shape at that speed, against every prototype
/// and preset shape at the same ω0.
fn shape_at(
    a: &OptimizeArgs,
    base: sosmc::Scenario,
    cost: sosmc::cost::Cost,
    w: f64,
) -> Result<u8, BadInput> {
    use sosmc::shape_search::{ShapeSearch, optimum_shape};
    crate::study::install_ctrl_c();
    let progress = sosmc_batch::Progress::new();
    let runner = sosmc_batch::runner(a.threads, &progress);
    let constraints = constraints_of(a)?;
    let s = ShapeSearch {
        base,
        omega0: w,
        cost: cost.clone(),
        max_evals: a.max_evals,
        constraints,
    };
    let found = optimum_shape(&s, &runner).map_err(|e| BadInput::new(format!("--omega0: {e}")))?;
    if a.json {
        let v = sosmc::shape_search::summary_json(&s, &found)
            .map_err(|e| BadInput::new(format!("--omega0: {e}")))?;
        emit(&(serde_json::to_string_pretty(&v).unwrap_or_default() + "\n"));
        return Ok(0);
    }
    let best_design = s
        .scenario(found.best.a2, found.best.a1)
        .map_err(|e| BadInput::new(format!("--omega0: {e}")))?
        .controller
        .placement
        .x_theta;
    let cubic = best_design.cubic();
    let mut out = format!(
        "optimum shape at ω0 = {} rad/s, cost {} ({} flights)\n\nbest: {} μ³ + {}μ² + {}μ + 1 = {} (poles {}), cost {}\n\n",
        crate::table::num(w),
        cost,
        found.evals,
        found.best.name,
        crate::table::num(found.best.a2),
        crate::table::num(found.best.a1),
        crate::table::polynomial(&cubic),
        poles_text(&best_design),
        sosmc::table::number(found.best.cost)
    );
    if !constraints.none() {
        out.push_str(&format!(
            "constraints: {}
",
            constraints.text()
        ));
        if found.infeasible {
            out.push_str(&format!(
                "INFEASIBLE: no design seen meets them; the best shown is the least violating: {}
",
                breach_text(&found.best.breaches)
            ));
        }
        out.push('\n');
    }
    let mut header = vec!["shape at this ω0", "a2", "a1", "cost"];
    if !constraints.none() {
        header.push("constraints");
    }
    let mut t = Table::with_header(header);
    for c in &found.candidates {
        let mut row = vec![
            c.name.clone(),
            crate::table::num(c.a2),
            crate::table::num(c.a1),
            sosmc::table::number(c.cost),
        ];
        if !constraints.none() {
            row.push(if c.feasible() {
                "met".into()
            } else {
                breach_text(&c.breaches)
            });
        }
        t.row(row);
    }
    out.push_str(&t.render());
    emit(&out);
    Ok(0)
}

/// The hard constraints `--max-tilt`, `--realisable`, `--settled` give
/// (--omega0's: none unless asked), checked.
fn constraints_of(a: &OptimizeArgs) -> Result<sosmc::fastest::Constraints, BadInput> {
    let c = sosmc::fastest::Constraints {
        max_tilt: a.max_tilt,
        realisable: a.realisable,
        settled: a.settled,
    };
    c.validate()
        .map_err(|(k, m)| BadInput::new(format!("--{k}: {m}")))?;
    Ok(c)
}

/// `peak_tilt.phi 0.12 rad above 0.1 rad; 3 steps need ω² < 0`.
fn breach_text(b: &[sosmc::fastest::Breach]) -> String {
    b.iter()
        .map(|b| b.text.as_str())
        .collect::<Vec<_>>()
        .join("; ")
}

/// `--fastest`: the fastest speed of every prototype and preset shape within
/// the tilt (and, with --realisable, rotor) bounds.
fn fastest_of(a: &OptimizeArgs, base: sosmc::Scenario) -> Result<u8, BadInput> {
    use sosmc::fastest::{Bounds, Range, fastest};
    crate::study::install_ctrl_c();
    let progress = sosmc_batch::Progress::new();
    let runner = sosmc_batch::runner(a.threads, &progress);
    let c = constraints_of(a)?;
    let b = Bounds::of(&c);
    let r = Range::default();
    let shapes = sosmc::fastest::all_shapes();
    let found = fastest(&base, &shapes, &b, &r, &runner).map_err(BadInput::new)?;
    // The answer: the fastest shape, or (not even the slowest speed of any
    // shape meets the bounds) the least-violating one, flagged.
    let answer = sosmc::fastest::fastest_of(&found);
    let infeasible = answer.is_some_and(|(_, inf)| inf);
    if a.json {
        let v = sosmc::fastest::summary_json(&b, &r, &found);
        emit(&(serde_json::to_string_pretty(&v).unwrap_or_default() + "\n"));
        return Ok(0);
    }
    let mut out = format!(
        "the fastest speed ω0 of each shape with {} (bisection over {}…{} rad/s, {} steps)\n\n",
        b.constraints().text(),
        crate::table::num(r.lo),
        crate::table::num(r.hi),
        r.steps
    );
    let mut t = Table::with_header([
        "shape",
        "a2",
        "a1",
        "fastest ω0 inside",
        "RMSE x, y there (m)",
        "first outside",
        "what broke there",
    ]);
    for f in &found {
        t.row([
            f.name.clone(),
            crate::table::num(f.a2),
            crate::table::num(f.a1),
            f.omega0
                .map_or("none (not even the slowest)".into(), crate::table::num),
            f.rmse.map_or("-".into(), |[x, y]| {
                format!("{}, {}", sosmc::table::number(x), sosmc::table::number(y))
            }),
            f.outside
                .map_or("(inside up to the fastest)".into(), crate::table::num),
            f.why.clone(),
        ]);
    }
    out.push_str(&t.render());
    match (answer, infeasible) {
        (Some((i, false)), _) => out.push_str(&format!(
            "\nthe fastest within the bounds: {} at ω0 = {} rad/s\n",
            found[i].name,
            found[i].omega0.map_or("-".into(), crate::table::num)
        )),
        (Some((i, true)), _) => out.push_str(&format!(
            "\nINFEASIBLE: no shape meets the bounds even at the slowest speed, ω0 = {} rad/s; \
             the least violating there is {} ({})\n",
            crate::table::num(r.lo),
            found[i].name,
            found[i].why
        )),
        (None, _) => {}
    }
    emit(&out);
    Ok(0)
}
