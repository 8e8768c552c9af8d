//! The Sweep tab's Optimise section: the cost's weights, the budget and an
//! optional robust set, Optimise / Stop / Apply to B, the best-so-far cost
//! per evaluation, and each preset against the best. The search path itself
//! is drawn on the s-plane (right panel) and on the heatmap.

use super::weights_ui::weights_ui;
use crate::model::lab::{Lab, Side};
use crate::study::optimise::{MAX_EVALS, MAX_ROBUST, OptSettings, Optimiser};
use crate::ui::action::SweepAction;
use crate::ui::panels::{fmt_num, good_color, warn_color};
use egui::{RichText, Ui};
use egui_plot::{Line, Plot, Points};
use sosmc::Design;
use sosmc::optimize::Eval;

/// `-0.5, -2.2 ± 2.2j`.
pub fn poles_text(d: &Design) -> String {
    d.poles()
        .iter()
        .filter(|z| z.im >= 0.0)
        .map(|z| {
            if z.im > 0.0 {
                format!("{} ± {}j", fmt_num(z.re, 4), fmt_num(z.im, 4))
            } else {
                fmt_num(z.re, 4)
            }
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// The Optimise section: what it does, its settings, its buttons and
/// progress, then what the search found. Returns nothing: what is asked for
/// goes into `actions`.
pub fn optimise_ui(ui: &mut Ui, opt: &mut Optimiser, lab: &Lab, actions: &mut Vec<SweepAction>) {
    ui.label(RichText::new("Optimise B's poles").strong());
    ui.label(
        RichText::new(
            "Nelder–Mead (argmin) from the five presets over a real pole and a pair, \
             inside the region below (|p| ≤ 10, every Re p ≤ −α, the pair's ζ ≥ ζmin), \
             minimising the weighted cost; with robust plants, the cost is the mean \
             over that Monte Carlo set.",
        )
        .weak(),
    );
    weights_ui(ui, &mut opt.settings.weights, "opt_weights");
    settings_ui(ui, &mut opt.settings);
    let refusal = opt.settings.problem(lab.scenario(Side::B)).err();
    controls_ui(ui, opt, refusal.is_none(), actions);
    notes_ui(ui, opt, lab, refusal.as_deref());
    if let Some(best) = opt.best().copied() {
        best_ui(ui, opt, lab, best);
    }
}

/// The budget, the robust set and the region's limits.
fn settings_ui(ui: &mut Ui, s: &mut OptSettings) {
    egui::Grid::new("opt_settings")
        .num_columns(4)
        .spacing([6.0, 4.0])
        .show(ui, |ui| {
            let l = ui.label("max evaluations");
            ui.add(
                egui::DragValue::new(&mut s.max_evals)
                    .range(1..=MAX_EVALS)
                    .speed(1.0),
            )
            .labelled_by(l.id);
            let l = ui.label("robust plants");
            ui.add(
                egui::DragValue::new(&mut s.robust)
                    .range(0..=MAX_ROBUST)
                    .speed(0.2),
            )
            .labelled_by(l.id)
            .on_hover_text("0: the nominal plant only; N: the mean cost over N drawn plants");
            ui.end_row();
            let l = ui.label("spread ± %");
            ui.add_enabled(
                s.robust > 0,
                egui::DragValue::new(&mut s.spread_pct)
                    .range(0.0..=90.0)
                    .speed(0.5),
            )
            .labelled_by(l.id);
            let l = ui.label("seed");
            ui.add_enabled(s.robust > 0, egui::DragValue::new(&mut s.seed).speed(1.0))
                .labelled_by(l.id);
            ui.end_row();
            let l = ui.label("min ζ");
            ui.add(
                egui::DragValue::new(&mut s.min_zeta)
                    .speed(0.01)
                    .max_decimals(3),
            )
            .labelled_by(l.id)
            .on_hover_text("the pair's least damping ratio (0 < ζmin < 1)");
            let l = ui.label("min decay α");
            ui.add(
                egui::DragValue::new(&mut s.min_decay)
                    .speed(0.01)
                    .max_decimals(3),
            )
            .labelled_by(l.id)
            .on_hover_text(
                "every pole has Re p ≤ −α (rad/s): the slowest mode settles to 2 % within ln 50/α",
            );
            ui.end_row();
        });
}

/// Optimise, Stop, Apply to B and the evaluations' progress bar.
fn controls_ui(ui: &mut Ui, opt: &Optimiser, can_run: bool, actions: &mut Vec<SweepAction>) {
    let running = opt.running();
    ui.horizontal(|ui| {
        let r = ui.add_enabled(
            can_run,
            egui::Button::new(RichText::new("Optimise").strong()),
        );
        crate::ui::widgets::record(ui, "opt_run", r.rect);
        if r.clicked() {
            actions.push(SweepAction::Optimise);
        }
        let r = ui.add_enabled(running, egui::Button::new("Stop"));
        crate::ui::widgets::record(ui, "opt_stop", r.rect);
        if r.clicked() {
            actions.push(SweepAction::Stop);
        }
        let r = ui
            .add_enabled(opt.check_apply().is_ok(), egui::Button::new("Apply to B"))
            .on_hover_text("give B the best design found (y–φ linked) and re-run it");
        crate::ui::widgets::record(ui, "opt_apply", r.rect);
        if r.clicked() {
            actions.push(SweepAction::Apply);
        }
        let max = opt
            .problem
            .as_ref()
            .map_or(opt.settings.max_evals, |p| p.max_evals);
        let n = opt.path.len();
        let frac = if max > 0 { n as f32 / max as f32 } else { 0.0 };
        let text = if opt.problem.is_none() {
            "not run yet".to_string()
        } else {
            format!(
                "{n} / {max} evaluations · {:.2} s · {}",
                opt.elapsed(),
                opt.backend().key()
            )
        };
        ui.add(
            egui::ProgressBar::new(frac.min(1.0))
                .text(text)
                .desired_width(ui.available_width().max(120.0)),
        );
    });
}

/// Why it cannot run, whether B changed since, and the runner's note.
fn notes_ui(ui: &mut Ui, opt: &Optimiser, lab: &Lab, refusal: Option<&str>) {
    if let Some(why) = refusal {
        ui.label(
            RichText::new(format!("Refused: {why}"))
                .strong()
                .color(warn_color(ui)),
        );
    }
    if opt.stale(lab) {
        ui.label(
            RichText::new(
                "B's scenario changed since this search ran: Optimise again to update it.",
            )
            .color(warn_color(ui)),
        );
    }
    if let Some(note) = &opt.note {
        ui.label(RichText::new(note).weak());
    }
}

/// The best design so far, the limits it sits on, whether B flies it, the
/// cost per evaluation and each preset against it.
fn best_ui(ui: &mut Ui, opt: &Optimiser, lab: &Lab, best: Eval) {
    let done = opt.found.is_some();
    ui.label(
        RichText::new(format!(
            "{} cost {} at {}",
            if done { "best:" } else { "best so far:" },
            sosmc::table::number(best.cost),
            poles_text(&best.design)
        ))
        .strong(),
    );
    if let Some(p) = &opt.problem {
        for l in p.limits_at(&best.design) {
            ui.label(
                RichText::new(format!(
                    "on a limit: {}; the region, not the cost alone, sets this design",
                    limit_text(l, p)
                ))
                .color(warn_color(ui)),
            );
        }
    }
    if let Some(f) = &opt.found {
        let how = if f.stopped { "stopped" } else { "finished" };
        let state = if opt.is_applied(lab) {
            RichText::new(format!("{how}: B flies this design")).color(good_color(ui))
        } else {
            RichText::new(format!("{how}: Apply to B to fly it")).weak()
        };
        ui.label(state);
    }
    cost_plot(ui, opt);
    presets_ui(ui, opt, best.cost);
}

/// A region limit in the lab's words, with its value.
fn limit_text(l: sosmc::optimize::Limit, p: &sosmc::optimize::Problem) -> String {
    use sosmc::optimize::Limit;
    match l {
        Limit::MinDecay => format!("a pole at Re p = −α = −{}", fmt_num(p.min_decay, 3)),
        Limit::MinZeta => format!("the pair at ζ = ζmin = {}", fmt_num(p.min_zeta, 3)),
        Limit::MaxPole => format!("a pole at |p| = R = {}", fmt_num(p.max_pole, 3)),
    }
}

/// Each evaluation's cost and the best so far, against the evaluation number.
fn cost_plot(ui: &mut Ui, opt: &Optimiser) {
    let mut best = f64::INFINITY;
    let mut run = Vec::new();
    let mut each = Vec::new();
    for (i, e) in opt.path.iter().enumerate() {
        if e.cost.is_finite() {
            each.push([i as f64 + 1.0, e.cost]);
            // The best so far as the result counts it: inside the region.
            if opt.problem.as_ref().is_none_or(|p| p.admits(&e.design)) {
                best = best.min(e.cost);
            }
        }
        if best.is_finite() {
            run.push([i as f64 + 1.0, best]);
        }
    }
    Plot::new("opt_costs")
        .height(120.0)
        .allow_drag(false)
        .allow_zoom(false)
        .allow_scroll(false)
        .x_axis_label("evaluation")
        .y_axis_label("cost")
        .show(ui, |pui| {
            pui.points(Points::new("each evaluation", each).radius(2.0));
            pui.line(Line::new("best so far", run).width(2.0));
        });
}

fn presets_ui(ui: &mut Ui, opt: &Optimiser, best: f64) {
    egui::Grid::new("opt_presets")
        .num_columns(3)
        .striped(true)
        .show(ui, |ui| {
            ui.label(RichText::new("start").strong());
            ui.label(RichText::new("cost").strong());
            ui.label(RichText::new("÷ best").strong());
            ui.end_row();
            for (p, c) in opt.preset_costs() {
                ui.label(p.name());
                ui.label(sosmc::table::number(c));
                ui.label(if c.is_finite() && best > 0.0 {
                    format!("{:.3}×", c / best)
                } else {
                    "–".into()
                });
                ui.end_row();
            }
        });
}
