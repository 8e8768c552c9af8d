//! The Robustness tab: A and B flown on the same plants drawn around nominal,
//! their distributions side by side, and every run one click from the 3D view.
//!
//! The panel only reads the study and returns [`Action`]s (the app's
//! [`crate::ui::action::StudyAction`]); the app applies
//! them (a run, a cancel, loading a run into the lab), the same path the
//! browser hook takes.

use crate::model::lab::{Lab, Side, preset_of};
use crate::study::stats::{KEY_METRICS, cell_text, metric_label};
use crate::study::{CentreTab, GROUPS, MAX_DRAWS, MAX_WIND, Robustness, Settings};
use crate::ui::panels::{good_color, law_title, side_color, warn_color};
use egui::{Color32, RichText, ScrollArea, Ui};
use egui_plot::{BoxElem, BoxPlot, BoxSpread, MarkerShape, Plot, PlotPoint, PlotPoints, Points};
use sosmc::batch::{Cell, Status, metric_keys};
use sosmc::montecarlo::PARAM_COLUMNS;

use crate::ui::action::StudyAction as Action;

/// The parameter columns offered as the per-run view's x axis (not the draw
/// number or the noise seed), with their labels.
const PARAM_CHOICES: [(usize, &str); 12] = [
    (1, "mass m (kg)"),
    (2, "Jx"),
    (3, "Jy"),
    (4, "Jz"),
    (5, "drag K1"),
    (6, "drag K2"),
    (7, "drag K3"),
    (8, "drag K4"),
    (9, "drag K5"),
    (10, "drag K6"),
    (11, "wind x (N)"),
    (12, "wind y (N)"),
];

/// How close (screen px) a click must be to a run's point to load it.
const PICK_RADIUS: f32 = 14.0;

fn param_label(col: usize) -> &'static str {
    PARAM_CHOICES
        .iter()
        .find(|(c, _)| *c == col)
        .map_or("?", |(_, l)| l)
}

/// The preset or law a side flew in the study, for titles ("A reference").
fn flew(study: &Robustness, lab: &Lab, side: Side) -> String {
    let sc = study.ran.as_ref().map(|r| &r.scenarios[side.index()]);
    match sc.and_then(preset_of) {
        Some(p) => format!("{} ({})", law_title(lab, side), p.name()),
        None => law_title(lab, side),
    }
}

/// The Robustness tab.
pub fn robustness_ui(ui: &mut Ui, study: &mut Robustness, lab: &Lab) -> Vec<Action> {
    let mut actions = Vec::new();
    ScrollArea::vertical()
        .id_salt("robustness_scroll")
        .show(ui, |ui| {
            ui.label(
                RichText::new(
                    "A and B flown on the same plants: mass, inertias and drag each drawn \
                     uniformly within ± spread of nominal, the controllers keeping their \
                     nominal model.",
                )
                .weak(),
            );
            if Side::BOTH.iter().any(|s| lab.firmware(*s)) {
                ui.label(
                    RichText::new(
                        "The study flies each side's law in the core (f64): the firmware's \
                         f32 build flies the nominal run only.",
                    )
                    .weak(),
                );
            }
            settings_ui(ui, &mut study.settings);
            progress_ui(ui, study, lab, &mut actions);
            if study.ran.is_none() {
                ui.add_space(12.0);
                ui.label("Press Run to fly A and B on the drawn plants.");
                return;
            }
            counts_ui(ui, study, lab);
            ui.separator();
            boxes_ui(ui, study, lab);
            ui.separator();
            table_ui(ui, study, lab);
            ui.separator();
            per_run_ui(ui, study, lab, &mut actions);
        });
    actions
}

fn settings_ui(ui: &mut Ui, s: &mut Settings) {
    egui::Grid::new("study_settings")
        .num_columns(4)
        .spacing([10.0, 4.0])
        .show(ui, |ui| {
            let l = ui.label("spread ± %");
            ui.add(egui::DragValue::new(&mut s.spread_pct).range(0.0..=90.0).speed(0.5))
                .labelled_by(l.id)
                .on_hover_text("each of m, Jx, Jy, Jz and the six drag coefficients is scaled by a factor drawn uniformly in [1 − s, 1 + s]");
            let l = ui.label("N draws");
            ui.add(egui::DragValue::new(&mut s.draws).range(1..=MAX_DRAWS).speed(1.0))
                .labelled_by(l.id)
                .on_hover_text("plants drawn; A and B each fly every one (2 × N runs)");
            ui.end_row();
            let l = ui.label("seed");
            ui.add(egui::DragValue::new(&mut s.seed).speed(1.0))
                .labelled_by(l.id)
                .on_hover_text("master seed: the same seed draws the same plants");
            let l = ui.label("wind (N)");
            ui.add(egui::DragValue::new(&mut s.wind).range(0.0..=MAX_WIND).speed(0.05))
                .labelled_by(l.id)
                .on_hover_text("largest constant horizontal wind force drawn (uniform over the disc); 0: none");
            ui.end_row();
        });
}

fn progress_ui(ui: &mut Ui, study: &Robustness, lab: &Lab, actions: &mut Vec<Action>) {
    let running = study.running();
    ui.horizontal(|ui| {
        let r = ui
            .button(RichText::new("Run").strong())
            .on_hover_text("fly A and B on the drawn plants (restarts a study under way)");
        crate::ui::widgets::record(ui, "study_run", r.rect);
        if r.clicked() {
            actions.push(Action::Run);
        }
        let r = ui.add_enabled(running, egui::Button::new("Cancel"));
        crate::ui::widgets::record(ui, "study_cancel", r.rect);
        if r.clicked() {
            actions.push(Action::Cancel);
        }
        let (done, total) = (study.runner.done(), study.runner.total());
        let elapsed = study.runner.elapsed();
        let rate = if elapsed > 0.0 {
            done as f64 / elapsed
        } else {
            0.0
        };
        let backend = study.runner.backend_label();
        let text = if study.ran.is_none() {
            "not run yet".to_string()
        } else {
            format!("{done} / {total} runs · {rate:.0} runs/s · {elapsed:.1} s · {backend}")
        };
        super::progress::progress_bar(ui, &study.runner, text, "study_progress");
    });
    if let Some(note) = study.runner.note() {
        ui.label(RichText::new(note).weak());
    }
    let Some(ran) = &study.ran else {
        return;
    };
    if study.runner.cancelled() && !running {
        ui.label(
            RichText::new(format!(
                "Cancelled: {} of {} runs kept.",
                study.runner.rows().len(),
                study.runner.total()
            ))
            .color(warn_color(ui)),
        );
    }
    if study.stale(lab) {
        ui.label(
            RichText::new("A or B changed since this study ran: Run again to update it.")
                .strong()
                .color(warn_color(ui)),
        );
    }
    if ran.settings != study.settings {
        let s = ran.settings;
        ui.label(
            RichText::new(format!(
                "Shown: {} draws, ± {} %, seed {}, wind {} N (the settings above differ: Run to apply them).",
                s.draws,
                crate::ui::panels::fmt_num(s.spread_pct, 2),
                s.seed,
                crate::ui::panels::fmt_num(s.wind, 3)
            ))
            .weak(),
        );
    }
}

fn counts_ui(ui: &mut Ui, study: &Robustness, lab: &Lab) {
    ui.horizontal_wrapped(|ui| {
        for side in Side::BOTH {
            let Some(g) = study.group(side) else {
                continue;
            };
            ui.label(
                RichText::new(flew(study, lab, side))
                    .strong()
                    .color(side_color(side)),
            );
            ui.label(format!("{} ok", g.ok));
            let div = RichText::new(format!("{} diverged", g.diverged));
            ui.label(if g.diverged > 0 {
                div.color(warn_color(ui))
            } else {
                div
            });
            if g.invalid > 0 {
                ui.label(format!("{} invalid", g.invalid));
            }
            ui.add_space(16.0);
        }
    });
}

fn boxes_ui(ui: &mut Ui, study: &Robustness, lab: &Lab) {
    ui.label(RichText::new("Distributions of the runs that flew the whole duration").strong())
        .on_hover_text("box p25–p75, line p50, whiskers p5 and p95; diverged runs are counted above, not drawn");
    let cols = ((ui.available_width() / 155.0).floor() as usize).clamp(1, 4);
    let w = (ui.available_width() - 8.0 * (cols as f32 - 1.0)) / cols as f32;
    for (chunk_i, chunk) in KEY_METRICS.chunks(cols).enumerate() {
        ui.horizontal(|ui| {
            for (j, key) in chunk.iter().enumerate() {
                let i = chunk_i * cols + j;
                ui.vertical(|ui| {
                    ui.set_width(w);
                    let boxes = study.boxes.get(i).copied().unwrap_or([None, None]);
                    // From the summary: a side whose runs all never settled has no box.
                    let never: usize = Side::BOTH
                        .iter()
                        .filter_map(|s| study.group(*s).and_then(|g| g.stat(key)))
                        .map(|st| st.never)
                        .sum();
                    let mut title = RichText::new(metric_label(key)).small();
                    if never > 0 {
                        title =
                            RichText::new(format!("{} · {never} never settled", metric_label(key)))
                                .small();
                    }
                    ui.label(title);
                    box_plot(ui, key, &boxes, w, lab);
                });
            }
        });
    }
}

fn box_plot(
    ui: &mut Ui,
    key: &str,
    boxes: &[Option<crate::study::stats::BoxStats>; 2],
    w: f32,
    lab: &Lab,
) {
    let names: [String; 2] = [law_title(lab, Side::A), law_title(lab, Side::B)];
    let names_fmt = names.clone();
    Plot::new(("study_box", key))
        .width(w)
        .height(112.0)
        .allow_drag(false)
        .allow_zoom(false)
        .allow_scroll(false)
        .allow_boxed_zoom(false)
        .show_x(false)
        .include_x(-0.6)
        .include_x(1.6)
        .y_axis_min_width(36.0)
        .y_grid_spacer(few_marks)
        .y_axis_formatter(|m, _| {
            // As many decimals as the step needs (0.005 → 3; the default rounds it to 2).
            let d = (-m.step_size.log10()).ceil().max(0.0) as usize;
            format!("{:.*}", d, m.value)
        })
        .x_grid_spacer(|_| {
            vec![
                egui_plot::GridMark {
                    value: 0.0,
                    step_size: 1.0,
                },
                egui_plot::GridMark {
                    value: 1.0,
                    step_size: 1.0,
                },
            ]
        })
        // The boxes stand at x = 0 (A) and 1 (B); no other mark is labelled.
        // The default label spacing (60 px) would hide them on a narrow plot.
        .custom_x_axes(vec![
            egui_plot::AxisHints::new_x()
                .label_spacing(16.0..=24.0)
                .formatter(move |m, _| {
                    let i = m.value.round();
                    if (m.value - i).abs() > 1e-9 || !(0.0..=1.0).contains(&i) {
                        return String::new();
                    }
                    names_fmt[i as usize].clone()
                }),
        ])
        .show(ui, |pui| {
            for side in Side::BOTH {
                let Some(b) = boxes[side.index()] else {
                    continue;
                };
                let c = side_color(side);
                let elem = BoxElem::new(
                    side.index() as f64,
                    BoxSpread::new(b.p5, b.p25, b.p50, b.p75, b.p95),
                )
                .name(format!("{} (n = {})", names[side.index()], b.n))
                .fill(c.gamma_multiply(0.35))
                .stroke(egui::Stroke::new(1.5, c))
                .box_width(0.5)
                .whisker_width(0.3);
                pui.box_plot(BoxPlot::new(names[side.index()].clone(), vec![elem]).color(c));
            }
        });
}

/// Width of a column of the per-metric table: every metric's grid uses it, so
/// their columns line up (a number with four significant digits fits).
const TABLE_COL_W: f32 = 64.0;

/// Two to four marks at a 1-2-5 step over the visible range, so that they are
/// far enough apart (egui_plot labels a y mark only ~20 px from the next) on a
/// short box plot: the default spacer's powers of ten leave one whose values
/// span less than a decade (0.12 to 0.17) with no labelled mark at all.
fn few_marks(input: egui_plot::GridInput) -> Vec<egui_plot::GridMark> {
    let (lo, hi) = input.bounds;
    let range = hi - lo;
    if !(range.is_finite() && range > 0.0) {
        return Vec::new();
    }
    let base = 10f64.powf((range / 4.0).log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * base)
        .find(|st| range / st <= 3.0)
        .unwrap_or(10.0 * base);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last)
        .take(12)
        .map(|i| egui_plot::GridMark {
            value: i as f64 * step,
            step_size: step,
        })
        .collect()
}

fn table_ui(ui: &mut Ui, study: &Robustness, lab: &Lab) {
    ui.label(RichText::new("Per metric (runs that flew the whole duration)").strong())
        .on_hover_text("lower is better everywhere; the lower p50 of A and B is marked; 'never': a step that did not settle counts as worse than any time");
    let grid = |id: (&str, &str)| {
        egui::Grid::new(id)
            .striped(true)
            .num_columns(6)
            .min_col_width(TABLE_COL_W)
            .spacing([6.0, 1.0])
    };
    grid(("study_table", "head")).show(ui, |ui| {
        for h in ["", "mean", "p5", "p50", "p95", "worst"] {
            ui.label(RichText::new(h).strong());
        }
        ui.end_row();
    });
    for key in KEY_METRICS {
        ui.label(RichText::new(metric_label(key)).small().strong());
        let stats = Side::BOTH.map(|s| study.group(s).and_then(|g| g.stat(key)));
        let p50 = stats.map(|s| s.and_then(|s| s.p50.score()));
        let marks = sosmc::table::best(&p50);
        grid(("study_table", key)).show(ui, |ui| {
            for side in Side::BOTH {
                ui.label(RichText::new(law_title(lab, side)).color(side_color(side)));
                let Some(st) = stats[side.index()] else {
                    ui.end_row();
                    continue;
                };
                for (k, c) in [st.mean, st.p5, st.p50, st.p95, st.worst]
                    .into_iter()
                    .enumerate()
                {
                    let t = RichText::new(cell_text(c)).monospace();
                    ui.label(if k == 2 && marks[side.index()] {
                        t.color(good_color(ui)).strong()
                    } else {
                        t
                    });
                }
                ui.end_row();
            }
        });
    }
}

fn per_run_ui(ui: &mut Ui, study: &mut Robustness, lab: &Lab, actions: &mut Vec<Action>) {
    ui.label(RichText::new("Runs").strong());
    let keys = metric_keys();
    pickers_ui(ui, study, &keys);
    ui.label(
        RichText::new("Click a point or a run's 'view' to load it into the 3D view and plots.")
            .weak(),
    );
    let Some(col) = keys.iter().position(|k| *k == study.metric) else {
        return;
    };
    let pts = scatter_points(study, col);
    let param = study.param;
    let viewing = study.viewing_run();
    let names = [law_title(lab, Side::A), law_title(lab, Side::B)];
    let resp = Plot::new("study_scatter")
        .height(220.0)
        .x_axis_label(param_label(param))
        .y_axis_label(metric_label(&study.metric))
        .allow_drag(false)
        .allow_zoom(false)
        .allow_scroll(false)
        .allow_boxed_zoom(false)
        .legend(egui_plot::Legend::default())
        .show(ui, |pui| {
            for side in Side::BOTH {
                let p: Vec<[f64; 2]> = pts[side.index()].iter().map(|(_, x, y)| [*x, *y]).collect();
                pui.points(
                    Points::new(names[side.index()].clone(), PlotPoints::from(p))
                        .color(side_color(side))
                        .shape(MarkerShape::Circle)
                        .radius(2.5)
                        .filled(true),
                );
            }
            let shown = pts
                .iter()
                .flatten()
                .find(|(run, _, _)| Some(*run) == viewing);
            if let Some((_, x, y)) = shown {
                pui.points(
                    Points::new("shown", PlotPoints::from(vec![[*x, *y]]))
                        .color(Color32::from_gray(128))
                        .shape(MarkerShape::Circle)
                        .radius(6.0)
                        .filled(false),
                );
            }
        });
    crate::ui::widgets::record(ui, "study_scatter", resp.response.rect);
    if resp.response.clicked()
        && let Some(pos) = resp.response.interact_pointer_pos()
        && let Some(run) = nearest_run(&pts, &resp.transform, pos)
    {
        actions.push(Action::Load(run));
    }
    runs_list_ui(ui, study, col, actions);
}

/// The metric and the parameter the scatter plots against each other.
fn pickers_ui(ui: &mut Ui, study: &mut Robustness, keys: &[String]) {
    ui.horizontal(|ui| {
        // The visible labels name the pickers (tests and screen readers find them by it).
        let label = ui.label("metric");
        egui::ComboBox::from_id_salt("study_metric")
            .selected_text(metric_label(&study.metric))
            .show_ui(ui, |ui| {
                for k in keys {
                    ui.selectable_value(&mut study.metric, k.clone(), metric_label(k));
                }
            })
            .response
            .labelled_by(label.id);
        let label = ui.label("against");
        egui::ComboBox::from_id_salt("study_param")
            .selected_text(param_label(study.param))
            .show_ui(ui, |ui| {
                for (c, l) in PARAM_CHOICES {
                    ui.selectable_value(&mut study.param, c, l);
                }
            })
            .response
            .labelled_by(label.id);
    });
}

/// (run, parameter, metric `col`) of the runs that flew, per side.
type ScatterPoints = [Vec<(usize, f64, f64)>; 2];

fn scatter_points(study: &Robustness, col: usize) -> ScatterPoints {
    let rows = study.runner.rows();
    let param = study.param;
    GROUPS.map(|g| {
        rows.iter()
            .filter(|r| r.group == g && r.status == Status::Ok)
            .filter_map(|r| match (r.params.get(param), r.metrics.get(col)) {
                (Some(x), Some(Cell::Value(y))) if x.is_finite() && y.is_finite() => {
                    Some((r.run, *x, *y))
                }
                _ => None,
            })
            .collect()
    })
}

/// The run whose point is nearest the click at `pos`, within [`PICK_RADIUS`].
fn nearest_run(
    pts: &ScatterPoints,
    t: &egui_plot::PlotTransform,
    pos: egui::Pos2,
) -> Option<usize> {
    let (run, d) = pts
        .iter()
        .flatten()
        .map(|(run, x, y)| {
            let s = t.position_from_point(&PlotPoint::new(*x, *y));
            (*run, s.distance(pos))
        })
        .min_by(|a, b| a.1.total_cmp(&b.1))?;
    (d <= PICK_RADIUS).then_some(run)
}

/// Runs per page of the per-run list.
pub const LIST_PAGE: usize = 10;

fn runs_list_ui(ui: &mut Ui, study: &mut Robustness, col: usize, actions: &mut Vec<Action>) {
    let order = study.order(col);
    let pages = order.len().div_ceil(LIST_PAGE).max(1);
    study.list_page = study.list_page.min(pages - 1);
    let page = study.list_page;
    ui.label(format!(
        "{} runs, worst {} first (diverged ones before all)",
        order.len(),
        metric_label(&study.metric)
    ));
    ui.horizontal(|ui| {
        if ui
            .add_enabled(page > 0, egui::Button::new("previous").small())
            .clicked()
        {
            study.list_page -= 1;
        }
        ui.label(format!("page {} of {pages}", page + 1));
        if ui
            .add_enabled(page + 1 < pages, egui::Button::new("next").small())
            .clicked()
        {
            study.list_page += 1;
        }
    });
    let rows = study.runner.rows();
    let viewing = study.viewing_run();
    let from = page * LIST_PAGE;
    let shown = order
        .get(from..(from + LIST_PAGE).min(order.len()))
        .unwrap_or(&[]);
    egui::Grid::new("study_runs_grid")
        .num_columns(6)
        .spacing([12.0, 2.0])
        .striped(true)
        .show(ui, |ui| {
            for &i in shown {
                let Some(r) = rows.get(i) else { continue };
                let side = if r.group == GROUPS[0] {
                    Side::A
                } else {
                    Side::B
                };
                let b = ui.small_button(if viewing == Some(r.run) {
                    "shown"
                } else {
                    "view"
                });
                if b.clicked() {
                    actions.push(Action::Load(r.run));
                }
                ui.label(RichText::new(format!("run {}", r.run)).monospace());
                ui.label(RichText::new(&r.group).color(side_color(side)));
                let m = r
                    .params
                    .get(1)
                    .map_or(String::new(), |m| format!("m {m:.3} kg"));
                ui.label(RichText::new(m).monospace());
                let v = r.metrics.get(col).copied().unwrap_or(Cell::Absent);
                ui.label(RichText::new(cell_text(v)).monospace());
                match r.status {
                    Status::Ok => ui.label(""),
                    Status::Diverged => ui.label(
                        RichText::new(format!(
                            "diverged at {:.2} s",
                            r.stopped_at.unwrap_or(f64::NAN)
                        ))
                        .color(warn_color(ui)),
                    ),
                    Status::Invalid => ui.label(RichText::new("invalid").color(warn_color(ui))),
                    Status::Unstable => {
                        ui.label(RichText::new("not Hurwitz").color(warn_color(ui)))
                    }
                }
                .on_hover_text(&r.reason);
                ui.end_row();
            }
        });
}

/// The banner over the 3D view while a study's run is loaded.
pub fn viewing_banner_ui(ui: &mut Ui, study: &Robustness, lab: &Lab) -> Vec<Action> {
    let mut actions = Vec::new();
    let Some(v) = &study.viewing else {
        return actions;
    };
    let params = &v.params;
    let p = |name: &str| {
        PARAM_COLUMNS
            .iter()
            .position(|c| *c == name)
            .and_then(|i| params.get(i).copied())
            .unwrap_or(f64::NAN)
    };
    let mut plant = format!(
        "m = {:.3} kg, Jx = {:.3}, Jy = {:.3}, Jz = {:.3}",
        p("m"),
        p("jx"),
        p("jy"),
        p("jz")
    );
    let (wx, wy) = (p("wind_x"), p("wind_y"));
    if wx != 0.0 || wy != 0.0 {
        plant.push_str(&format!(", wind ({wx:.2}, {wy:.2}) N"));
    }
    egui::Frame::group(ui.style())
        .fill(Color32::from_rgb(120, 120, 200).gamma_multiply(0.15))
        .show(ui, |ui| {
            ui.set_width(ui.available_width());
            ui.horizontal_wrapped(|ui| {
                let of = if study.viewing_run().is_some() {
                    "the Robustness study"
                } else {
                    "an earlier Robustness study"
                };
                ui.label(RichText::new(format!("Viewing run {} of {of}", v.run)).strong());
                ui.label(format!(
                    "({} on draw {}; both sides fly that draw: {plant})",
                    v.side.name(),
                    v.draw
                ));
                let r = ui.button("back to nominal");
                crate::ui::widgets::record(ui, "study_back", r.rect);
                if r.clicked() {
                    actions.push(Action::Back);
                }
                if ui.button("Robustness tab").clicked() {
                    actions.push(Action::Tab(CentreTab::Robustness));
                }
            });
            if study.edited_since_load(lab) {
                ui.label(
                    RichText::new(
                        "Edited since it was loaded: 'back to nominal' drops those edits.",
                    )
                    .color(warn_color(ui)),
                );
            }
        });
    actions
}
