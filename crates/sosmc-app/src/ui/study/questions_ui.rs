//! The Sweep tab's two questions of "optimum", under the optimiser: the
//! optimum shape at a fixed ω0 and the fastest design within the bounds,
//! one button each, the constraints they share, the progress, the answer
//! (flagged when infeasible) with Apply to A / B, and every prototype and
//! preset shape at that ω0 or at its own fastest.

use crate::model::lab::{Lab, Side};
use crate::study::optimise::Optimiser;
use crate::study::questions::{MAX_EVALS, Question, Questions};
use crate::ui::action::SweepAction;
use crate::ui::panels::{fmt_num, good_color, warn_color};
use egui::{RichText, Ui};

/// The section. What is asked for goes into `actions`.
pub fn questions_ui(
    ui: &mut Ui,
    q: &mut Questions,
    opt: &Optimiser,
    lab: &Lab,
    actions: &mut Vec<SweepAction>,
) {
    ui.label(RichText::new("Two questions of \"optimum\"").strong());
    ui.label(
        RichText::new(
            "On B's scenario, as sosmc optimize --omega0 W and --fastest ask them: \
             the best shape μ³ + a2μ² + a1μ + 1 at a fixed speed ω0 (priced by the cost \
             above), and the largest ω0 of every shape within the bounds. The constraints \
             are hard: a design that breaks one is never the answer while one that meets \
             them was seen; with none met, the least-violating design is shown, flagged.",
        )
        .weak(),
    );
    settings_ui(ui, q);
    let cost = opt.settings.weights.cost();
    let refusals = [Question::AtSpeed, Question::Fastest]
        .map(|k| q.settings.job(k, lab.scenario(Side::B), cost.clone()).err());
    buttons_ui(ui, q, &refusals, actions);
    for why in refusals.iter().flatten() {
        ui.label(
            RichText::new(format!("Refused: {why}"))
                .strong()
                .color(warn_color(ui)),
        );
    }
    if q.stale(lab) {
        ui.label(
            RichText::new("B's scenario changed since this answer: ask again to update it.")
                .color(warn_color(ui)),
        );
    }
    if let Some(note) = &q.note {
        ui.label(RichText::new(note).weak());
    }
    answer_ui(ui, q, lab, actions);
}

/// ω0, the budget and the constraints.
fn settings_ui(ui: &mut Ui, q: &mut Questions) {
    let s = &mut q.settings;
    egui::Grid::new("q_settings")
        .num_columns(4)
        .spacing([6.0, 4.0])
        .show(ui, |ui| {
            let l = ui.label("ω0 (rad/s)");
            ui.add(
                egui::DragValue::new(&mut s.omega0)
                    .range(1e-3..=1e3)
                    .speed(0.01)
                    .max_decimals(3),
            )
            .labelled_by(l.id)
            .on_hover_text("the fixed speed of the first question (the reference's is 2)");
            let l = ui.label("shape evaluations");
            ui.add(
                egui::DragValue::new(&mut s.max_evals)
                    .range(1..=MAX_EVALS)
                    .speed(1.0),
            )
            .labelled_by(l.id)
            .on_hover_text("flights of the shape search, every prototype and preset's included");
            ui.end_row();
            let l = ui.label("max tilt (rad)");
            ui.add(
                egui::DragValue::new(&mut s.max_tilt)
                    .range(1e-6..=1.5)
                    .speed(0.001)
                    .max_decimals(6),
            )
            .labelled_by(l.id)
            .on_hover_text("largest peak |φ|, |θ|: always a bound of the fastest design");
            ui.checkbox(&mut s.tilt_bound, "bound the tilt at ω0 too");
            ui.end_row();
            ui.checkbox(&mut s.realisable, "no ω² < 0")
                .on_hover_text("no step may ask a rotor for a negative squared speed");
            ui.checkbox(&mut s.settled, "settled within the step")
                .on_hover_text("every x and y step settles to 2 % before the next one");
            ui.end_row();
        });
}

/// The two questions' buttons, Stop and the flights' progress.
fn buttons_ui(
    ui: &mut Ui,
    q: &Questions,
    refusals: &[Option<String>; 2],
    actions: &mut Vec<SweepAction>,
) {
    let running = q.running();
    ui.horizontal_wrapped(|ui| {
        let r = ui.add_enabled(
            refusals[0].is_none(),
            egui::Button::new(
                RichText::new(format!(
                    "Optimum shape at ω0 = {}",
                    fmt_num(q.settings.omega0, 3)
                ))
                .strong(),
            ),
        );
        crate::ui::widgets::record(ui, "q_at_speed", r.rect);
        if r.clicked() {
            actions.push(SweepAction::Ask(Question::AtSpeed));
        }
        let r = ui.add_enabled(
            refusals[1].is_none(),
            egui::Button::new(RichText::new("Fastest within bounds").strong()),
        );
        crate::ui::widgets::record(ui, "q_fastest", r.rect);
        if r.clicked() {
            actions.push(SweepAction::Ask(Question::Fastest));
        }
        let r = ui.add_enabled(running, egui::Button::new("Stop question"));
        crate::ui::widgets::record(ui, "q_stop", r.rect);
        if r.clicked() {
            actions.push(SweepAction::StopQuestion);
        }
    });
    let (n, max) = q.progress();
    let text = match &q.asked {
        None => "not asked yet".to_string(),
        Some(_) => format!(
            "{n} / at most {max} flights · {:.2} s · {}",
            q.elapsed(),
            q.backend().key()
        ),
    };
    let frac = if max > 0 { n as f32 / max as f32 } else { 0.0 };
    ui.add(
        egui::ProgressBar::new(frac.min(1.0))
            .text(text)
            .desired_width(ui.available_width().max(120.0)),
    );
}

/// The answer, Apply to A / B, and the table of every shape.
fn answer_ui(ui: &mut Ui, q: &Questions, lab: &Lab, actions: &mut Vec<SweepAction>) {
    let (Some(answer), Some(job)) = (&q.answer, &q.asked) else {
        return;
    };
    let fastest = job.question() == Question::Fastest;
    let value_name = if fastest { "RMSE x + y (m)" } else { "cost" };
    if let Some(o) = answer.optimum() {
        let head = if fastest && o.infeasible {
            format!(
                "no shape is within the bounds even at ω0 = {}: the least violating is {} \
                 (a2 {}, a1 {})",
                fmt_num(o.omega0, 4),
                o.name,
                fmt_num(o.a2, 4),
                fmt_num(o.a1, 4),
            )
        } else if fastest {
            format!(
                "fastest within the bounds: {} (a2 {}, a1 {}) at ω0 = {}, {value_name} {}",
                o.name,
                fmt_num(o.a2, 4),
                fmt_num(o.a1, 4),
                fmt_num(o.omega0, 4),
                o.value.map_or("–".into(), sosmc::table::number)
            )
        } else {
            format!(
                "optimum shape at ω0 = {}: {} (a2 {}, a1 {}), cost {}",
                fmt_num(o.omega0, 4),
                o.name,
                fmt_num(o.a2, 4),
                fmt_num(o.a1, 4),
                o.value.map_or("–".into(), sosmc::table::number)
            )
        };
        let r = ui.label(RichText::new(head).strong());
        crate::ui::widgets::record(ui, "q_optimum", r.rect);
        let asked = match answer {
            crate::study::questions::Answer::AtSpeed(f) => f.constraints,
            crate::study::questions::Answer::Fastest(_) => {
                job.bounds().map(|b| b.constraints()).unwrap_or_default()
            }
        };
        ui.label(RichText::new(format!("constraints: {}", asked.text())).weak());
        if o.infeasible {
            ui.label(
                RichText::new(format!(
                    "INFEASIBLE: no design seen meets the constraints; this is the least \
                     violating ({})",
                    o.breaks
                ))
                .strong()
                .color(warn_color(ui)),
            );
        }
        ui.horizontal(|ui| {
            for side in [Side::A, Side::B] {
                let flies = lab.scenario(side).controller.placement.x_theta == o.design;
                let r = ui
                    .button(format!("Apply to {}", side.name()))
                    .on_hover_text("give this side the answer's design (y–φ linked) and re-run it");
                crate::ui::widgets::record(
                    ui,
                    if side == Side::A {
                        "q_apply_a"
                    } else {
                        "q_apply_b"
                    },
                    r.rect,
                );
                if r.clicked() {
                    actions.push(SweepAction::ApplyAnswer(side));
                }
                if flies {
                    ui.label(
                        RichText::new(format!("{} flies it", side.name())).color(good_color(ui)),
                    );
                }
            }
        });
    }
    // The breaches can be wider than the centre: scroll them sideways.
    egui::ScrollArea::horizontal()
        .id_salt("q_lines_scroll")
        .show(ui, |ui| lines_ui(ui, answer, fastest, value_name));
}

/// Every prototype and preset shape at the answer's speed or at its own fastest.
fn lines_ui(
    ui: &mut Ui,
    answer: &crate::study::questions::Answer,
    fastest: bool,
    value_name: &str,
) {
    egui::Grid::new("q_lines")
        .num_columns(6)
        .striped(true)
        .show(ui, |ui| {
            for h in [
                "shape",
                "a2",
                "a1",
                if fastest { "fastest ω0" } else { "ω0" },
                value_name,
                "constraints",
            ] {
                ui.label(RichText::new(h).strong());
            }
            ui.end_row();
            for l in answer.lines() {
                ui.label(&l.name);
                ui.label(fmt_num(l.a2, 3));
                ui.label(fmt_num(l.a1, 3));
                ui.label(l.omega0.map_or("none".into(), |w| fmt_num(w, 3)));
                ui.label(l.value.map_or("–".into(), sosmc::table::number));
                let c = RichText::new(compact(&l.constraints));
                let r = ui.label(if l.feasible {
                    c.weak()
                } else {
                    c.color(warn_color(ui))
                });
                if !l.feasible {
                    r.on_hover_text(&l.constraints);
                }
                ui.end_row();
            }
        });
}

/// A breach as short as the table's last column allows (the whole text
/// on hover): `phi 0.0010 > 1.0e-5 rad`.
fn compact(text: &str) -> String {
    text.replace("peak_tilt.", "")
        .replace(" rad above ", " > ")
        .replace(" never settled to 2 % before the next", " unsettled")
}
