//! The Sweep tab: the pole-grid's controls, progress, and its heatmap with a
//! colour bar, the presets and the optimiser's path on it; then the
//! optimiser's section ([`super::optimise_ui`]).
//!
//! Like the Robustness tab, the panel only reads the state (and edits the
//! controls) and returns [`SweepAction`]s; the app applies them, the same
//! path the browser hook takes.

use super::weights_ui::weights_ui;
use crate::model::lab::{Lab, Side};
use crate::study::optimise::Optimiser;
use crate::study::stats::{cell_text, metric_label};
use crate::study::sweep::{CellState, METRICS, Measure, SweepStudy};
use crate::ui::action::SweepAction;
use crate::ui::panels::{COLOR_B, fmt_num, warn_color};
use egui::{Color32, RichText, ScrollArea, Stroke, Ui};
use egui_plot::{Heatmap, MarkerShape, Plot, PlotBounds, PlotPoint, Points, Text};
use sosmc::Preset;
use sosmc::batch::{Status, metric_keys};
use sosmc::sweep::{Axis, Coords, Family, MAX_COUNT, Param, Sweep};

/// Colours of the states that have no value (the legend's order).
const PENDING: Color32 = Color32::from_rgba_premultiplied(40, 40, 40, 40);
const UNSTABLE: Color32 = Color32::from_rgb(120, 120, 120);
const DIVERGED: Color32 = Color32::from_rgb(15, 15, 15);
const NO_PAIR: Color32 = Color32::from_rgb(225, 225, 225);
const NEVER: Color32 = Color32::from_rgb(200, 40, 160);
const ABSENT: Color32 = Color32::from_rgb(175, 175, 175);

/// Codes the heatmap's values carry for the states without a value (a value
/// is its place on the colour bar, 0…1).
fn code(c: CellState, scale: &Scale) -> f64 {
    match c {
        CellState::Value(v) => scale.place(v),
        CellState::Pending => -1.0,
        CellState::Unstable => -2.0,
        CellState::Diverged => -3.0,
        CellState::NoPair => -4.0,
        CellState::Never => -5.0,
        CellState::Absent => -6.0,
    }
}

fn colour_of_code(v: f64) -> Color32 {
    if v >= 0.0 {
        return palette(v);
    }
    match v as i64 {
        -1 => PENDING,
        -2 => UNSTABLE,
        -3 => DIVERGED,
        -4 => NO_PAIR,
        -5 => NEVER,
        _ => ABSENT,
    }
}

/// A perceptually ordered dark-to-light ramp (dark: low, the better end).
pub fn palette(t: f64) -> Color32 {
    const STOPS: [[f32; 3]; 5] = [
        [68.0, 1.0, 84.0],
        [59.0, 82.0, 139.0],
        [33.0, 145.0, 140.0],
        [94.0, 201.0, 98.0],
        [253.0, 231.0, 37.0],
    ];
    let t = t.clamp(0.0, 1.0) as f32 * (STOPS.len() - 1) as f32;
    let i = (t.floor() as usize).min(STOPS.len() - 2);
    let f = t - i as f32;
    let c = |j: usize| STOPS[i][j] + (STOPS[i + 1][j] - STOPS[i][j]) * f;
    Color32::from_rgb(c(0) as u8, c(1) as u8, c(2) as u8)
}

/// How values map onto the colour bar: linear, or logarithmic when the
/// values span more than a decade (RMSE over a grid easily spans several,
/// and a linear bar would show one bright cell and the rest dark).
#[derive(Clone, Copy, Debug)]
pub struct Scale {
    pub lo: f64,
    pub hi: f64,
    pub log: bool,
}

impl Scale {
    pub fn of(range: Option<(f64, f64)>) -> Scale {
        let (lo, hi) = range.unwrap_or((0.0, 1.0));
        Scale {
            lo,
            hi,
            log: lo > 0.0 && hi / lo > 10.0,
        }
    }

    pub fn place(&self, v: f64) -> f64 {
        let (a, b, x) = if self.log {
            (self.lo.ln(), self.hi.ln(), v.max(self.lo).ln())
        } else {
            (self.lo, self.hi, v)
        };
        if b > a { (x - a) / (b - a) } else { 0.5 }
    }

    pub fn value_at(&self, t: f64) -> f64 {
        if self.log {
            (self.lo.ln() + (self.hi.ln() - self.lo.ln()) * t).exp()
        } else {
            self.lo + (self.hi - self.lo) * t
        }
    }
}

/// The lowest edge of an axis's cells and a cell's width (cells centred on
/// the axis's values; one cell gets a width of its own).
pub fn extent(a: &Axis) -> (f64, f64) {
    if a.count <= 1 {
        let w = (a.from.abs() * 0.2).max(0.2);
        return (a.from - 0.5 * w, w);
    }
    let step = (a.to - a.from).abs() / (a.count - 1) as f64;
    (a.from.min(a.to) - 0.5 * step, step)
}

/// The index along an axis of the i-th cell from its low end.
fn along(a: &Axis, i: usize) -> usize {
    if a.from <= a.to { i } else { a.count - 1 - i }
}

/// The cell under a plot point, if any.
pub fn cell_at(sw: &Sweep, p: PlotPoint) -> Option<usize> {
    let pick = |a: &Axis, v: f64| {
        let (lo, w) = extent(a);
        let i = ((v - lo) / w).floor();
        (i >= 0.0 && (i as usize) < a.count).then(|| along(a, i as usize))
    };
    let ix = pick(&sw.x, p.x)?;
    let iy = pick(&sw.y, p.y)?;
    Some(iy * sw.x.count + ix)
}

fn param_label(p: Param) -> &'static str {
    match p {
        Param::Real => "real pole r",
        Param::Re => "pair's Re (−ζωn)",
        Param::Im => "pair's Im",
        Param::Zeta => "pair's ζ",
        Param::Wn => "pair's ωn",
        Param::Omega0 => "speed ω0",
        Param::A2 => "shape's a2",
        Param::A1 => "shape's a1",
        Param::ControlRate => "control rate, Hz",
        Param::Delay => "computation delay, s",
        Param::MotorTau => "motor τ, s",
        Param::FixLatency => "fix latency, s",
        Param::ImuNoise => "IMU noise, × BMI088",
    }
}

fn measure_label(m: &Measure) -> String {
    match m {
        Measure::Metric(k) => metric_label(k),
        Measure::Cost => "weighted cost".into(),
    }
}

/// The Sweep tab.
pub fn sweep_ui(
    ui: &mut Ui,
    study: &mut SweepStudy,
    opt: &mut Optimiser,
    questions: &mut crate::study::questions::Questions,
    lab: &Lab,
) -> Vec<SweepAction> {
    let mut actions = Vec::new();
    ScrollArea::vertical()
        .id_salt("sweep_scroll")
        .show(ui, |ui| {
            ui.label(
                RichText::new(
                    "B's x–θ polynomial (r)(λ² + 2ζωn λ + ωn²) over a grid of two of its \
                 parameters (y–φ linked), or B's loop (control rate, delay, motor τ) \
                 around its own design, one full run of B's scenario per cell. \
                 Click a cell to give B its poles (or its loop).",
                )
                .weak(),
            );
            settings_ui(ui, study, lab);
            let refusal = study.settings.build(lab.scenario(Side::B)).err();
            progress_ui(ui, study, refusal.as_deref(), &mut actions);
            if study.stale(lab) {
                ui.label(
                    RichText::new(
                        "B's scenario changed since this grid ran: Run again to update it.",
                    )
                    .color(warn_color(ui)),
                );
            }
            if study.ran.is_some() {
                counts_ui(ui, study);
                heatmap_ui(ui, study, opt, lab, &mut actions);
            } else {
                ui.add_space(8.0);
                ui.label("Press Run to fly the grid.");
            }
            ui.separator();
            super::optimise_ui::optimise_ui(ui, opt, lab, &mut actions);
            ui.separator();
            super::questions_ui::questions_ui(ui, questions, opt, lab, &mut actions);
        });
    actions
}

fn axis_row(ui: &mut Ui, name: &str, a: &mut Axis, id: &str) {
    ui.horizontal(|ui| {
        let l = ui.label(name);
        egui::ComboBox::from_id_salt(id)
            .width(64.0)
            .selected_text(a.param.name())
            .show_ui(ui, |ui| {
                for p in Param::ALL {
                    ui.selectable_value(&mut a.param, p, param_label(p));
                }
            })
            .response
            .labelled_by(l.id)
            .on_hover_text(param_label(a.param));
        let l = ui.label("from");
        ui.add(
            egui::DragValue::new(&mut a.from)
                .speed(0.05)
                .max_decimals(4),
        )
        .labelled_by(l.id);
        let l = ui.label("to");
        ui.add(egui::DragValue::new(&mut a.to).speed(0.05).max_decimals(4))
            .labelled_by(l.id);
        let l = ui.label("cells");
        // The range is wider than the core's so a count out of range shows its refusal.
        ui.add(
            egui::DragValue::new(&mut a.count)
                .range(0..=1000)
                .speed(0.2),
        )
        .labelled_by(l.id)
        .on_hover_text(format!("1…{MAX_COUNT} cells along this axis"));
    });
}

fn settings_ui(ui: &mut Ui, study: &mut SweepStudy, lab: &Lab) {
    let s = &mut study.settings;
    axis_row(ui, "x axis", &mut s.x, "sweep_x_param");
    axis_row(ui, "y axis", &mut s.y, "sweep_y_param");
    ui.horizontal(|ui| {
        let held_label = ui.label("held");
        let held = s.hold.map(|(p, _)| p);
        let mut pick = held;
        egui::ComboBox::from_id_salt("sweep_hold")
            .width(64.0)
            .selected_text(pick.map_or("nothing", Param::name))
            .show_ui(ui, |ui| {
                ui.selectable_value(&mut pick, None, "nothing more");
                for p in Param::ALL {
                    ui.selectable_value(&mut pick, Some(p), param_label(p));
                }
            })
            .response
            .labelled_by(held_label.id)
            .on_hover_text(
                "a third parameter held at a value; what the axes and the hold leave \
                 open comes from B's design (its Im first)",
            );
        if pick != held {
            s.hold = pick.map(|p| (p, None));
        }
        if let Some((p, v)) = &mut s.hold {
            let b = Sweep::base_value(lab.scenario(Side::B), *p);
            let mut value = v.unwrap_or(b);
            let l = ui.label("at");
            if ui
                .add(egui::DragValue::new(&mut value).speed(0.02).max_decimals(4))
                .labelled_by(l.id)
                .changed()
            {
                *v = Some(value);
            }
            if ui
                .add_enabled(v.is_some(), egui::Button::new("B's"))
                .on_hover_text(format!("follow B's design: {}", fmt_num(b, 4)))
                .clicked()
            {
                *v = None;
            }
            if v.is_none() {
                ui.label(RichText::new("(B's)").weak());
            }
        }
    });
    ui.horizontal(|ui| {
        let l = ui.label("colour by");
        egui::ComboBox::from_id_salt("sweep_metric")
            .selected_text(measure_label(&s.measure))
            .show_ui(ui, |ui| {
                for k in METRICS {
                    ui.selectable_value(&mut s.measure, Measure::Metric(k.into()), metric_label(k));
                }
                ui.selectable_value(&mut s.measure, Measure::Cost, "weighted cost");
            })
            .response
            .labelled_by(l.id);
    });
    if s.measure == Measure::Cost {
        weights_ui(ui, &mut s.weights, "sweep_weights");
    }
    // A new measure (or new weights) recolours the grid shown: the rows hold
    // every metric, so nothing is flown again.
    let wanted = match study.settings.measure {
        Measure::Cost => study.settings.weights.cost().ok().map(Some),
        Measure::Metric(_) => Some(None),
    };
    if let (Some(ran), Some(cost)) = (&mut study.ran, wanted)
        && (ran.measure != study.settings.measure || ran.cost != cost)
    {
        ran.measure = study.settings.measure.clone();
        ran.cost = cost;
        study.recompute();
    }
}

fn progress_ui(
    ui: &mut Ui,
    study: &SweepStudy,
    refusal: Option<&str>,
    actions: &mut Vec<SweepAction>,
) {
    let running = study.running();
    ui.horizontal(|ui| {
        let r = ui
            .add_enabled(
                refusal.is_none(),
                egui::Button::new(RichText::new("Run").strong()),
            )
            .on_hover_text("fly every cell (restarts a sweep under way)");
        crate::ui::widgets::record(ui, "sweep_run", r.rect);
        if r.clicked() {
            actions.push(SweepAction::Run);
        }
        let r = ui.add_enabled(running, egui::Button::new("Cancel"));
        crate::ui::widgets::record(ui, "sweep_cancel", r.rect);
        if r.clicked() {
            actions.push(SweepAction::Cancel);
        }
        let (done, total) = (study.runner.done(), study.runner.total());
        let elapsed = study.runner.elapsed();
        let backend = study.runner.backend_label();
        let text = if study.ran.is_none() {
            "not run yet".to_string()
        } else {
            format!("{done} / {total} cells · {elapsed:.2} s · {backend}")
        };
        super::progress::progress_bar(ui, &study.runner, text, "sweep_progress");
    });
    if let Some(why) = refusal {
        ui.label(
            RichText::new(format!("Refused: {why}"))
                .strong()
                .color(warn_color(ui)),
        );
    }
    if let Some(note) = study.runner.note() {
        ui.label(RichText::new(note).weak());
    }
    if study.runner.cancelled() && !running && study.ran.is_some() {
        ui.label(
            RichText::new(format!(
                "Cancelled: {} of {} cells kept.",
                study.runner.rows().len(),
                study.runner.total()
            ))
            .color(warn_color(ui)),
        );
    }
}

fn counts_ui(ui: &mut Ui, study: &SweepStudy) {
    let s = &study.summary;
    let Some(ran) = &study.ran else {
        return;
    };
    let mut text = format!(
        "{} flew · {} not Hurwitz · {} diverged",
        s.ok, s.unstable, s.diverged
    );
    if s.no_pair > 0 {
        text.push_str(&format!(" · {} name no pair", s.no_pair));
    }
    if s.pending > 0 {
        text.push_str(&format!(" · {} to run", s.pending));
    }
    ui.label(text);
    if let Some((k, v)) = s.best {
        let c = ran.sweep.cell(k).coords;
        ui.label(
            RichText::new(format!(
                "best {} = {} at r = {}, pair {} ± {}j (ζ {}, ωn {}); ω0 {}, shape a2 {}, a1 {}",
                measure_label(&ran.measure),
                sosmc::table::number(v),
                fmt_num(c.real, 3),
                fmt_num(c.re, 3),
                fmt_num(c.im, 3),
                fmt_num(c.zeta, 3),
                fmt_num(c.wn, 3),
                fmt_num(c.omega0, 3),
                fmt_num(c.a2, 3),
                fmt_num(c.a1, 3)
            ))
            .strong(),
        );
    }
}

/// The heatmap's extent in plot coordinates (the cells' outer edges) and the
/// two parameters it is drawn over.
struct Extent {
    x0: f64,
    y0: f64,
    x1: f64,
    y1: f64,
    px: Param,
    py: Param,
}

impl Extent {
    fn of(sw: &Sweep) -> Extent {
        let (x0, dx) = extent(&sw.x);
        let (y0, dy) = extent(&sw.y);
        Extent {
            x0,
            y0,
            x1: x0 + dx * sw.x.count as f64,
            y1: y0 + dy * sw.y.count as f64,
            px: sw.x.param,
            py: sw.y.param,
        }
    }

    /// Where a design's coordinates fall on the plot.
    fn at(&self, c: &Coords) -> [f64; 2] {
        [c.get(self.px), c.get(self.py)]
    }

    fn inside(&self, p: &[f64; 2]) -> bool {
        p[0] >= self.x0 && p[0] <= self.x1 && p[1] >= self.y0 && p[1] <= self.y1
    }
}

/// The cells' codes row by row from the bottom, as the heatmap takes them.
fn cell_codes(study: &SweepStudy, sw: &Sweep, scale: &Scale) -> Vec<f64> {
    let (nx, ny) = (sw.x.count, sw.y.count);
    let mut values = Vec::with_capacity(nx * ny);
    for r in 0..ny {
        let iy = along(&sw.y, r);
        for c in 0..nx {
            let ix = along(&sw.x, c);
            values.push(code(study.cells[iy * nx + ix], scale));
        }
    }
    values
}

/// The grid as a heatmap, with the presets, B's design, the best cell and
/// the optimiser's path over it; hover for a cell's numbers, click to pick.
fn heatmap_ui(
    ui: &mut Ui,
    study: &SweepStudy,
    opt: &Optimiser,
    lab: &Lab,
    actions: &mut Vec<SweepAction>,
) {
    let Some(ran) = &study.ran else {
        return;
    };
    let sw = &ran.sweep;
    let nx = sw.x.count;
    if study.cells.len() != nx * sw.y.count {
        return;
    }
    let scale = Scale::of(study.summary.range);
    let values = cell_codes(study, sw, &scale);
    let e = Extent::of(sw);
    let (dx, dy) = (extent(&sw.x).1, extent(&sw.y).1);
    let text_color = ui.visuals().strong_text_color();
    let h = (ui.available_width() * 0.62).clamp(220.0, 420.0);
    let out = Plot::new("sweep_heatmap")
        .height(h)
        .allow_drag(false)
        .allow_zoom(false)
        .allow_scroll(false)
        .allow_boxed_zoom(false)
        .allow_double_click_reset(false)
        .show_x(false)
        .show_y(false)
        .x_axis_label(param_label(sw.x.param))
        .y_axis_label(param_label(sw.y.param))
        .show(ui, |pui| {
            pui.set_plot_bounds(PlotBounds::from_min_max([e.x0, e.y0], [e.x1, e.y1]));
            pui.add(
                Heatmap::new(values, nx)
                    .custom_mapping(Box::new(colour_of_code))
                    .show_labels(false)
                    .at(PlotPoint::new(e.x0, e.y0))
                    .tile_size(dx as f32, dy as f32)
                    .name("grid"),
            );
            preset_marks(pui, &e);
            b_mark(pui, &e, lab);
            best_cell_mark(pui, &e, study, sw);
            optimiser_marks(pui, &e, opt, text_color);
            pui.pointer_coordinate()
        });
    crate::ui::widgets::record(ui, "sweep_heatmap", out.response.rect);
    hatch(ui, study, sw, &out.transform, out.response.rect);
    let hovered = out.inner.and_then(|p| cell_at(sw, p));
    if out.response.clicked()
        && let Some(k) = hovered
    {
        actions.push(SweepAction::Pick(k));
    }
    if out.response.hovered()
        && let Some(k) = hovered
    {
        out.response
            .on_hover_ui_at_pointer(|ui| cell_tooltip(ui, study, k));
    }
    colour_bar_ui(ui, &scale, &ran.measure, study.summary.range.is_some());
}

/// Each preset inside the grid: a white diamond and its name.
fn preset_marks(pui: &mut egui_plot::PlotUi<'_>, e: &Extent) {
    for p in Preset::ALL {
        let pt = e.at(&Coords::of(&p.design()));
        if !e.inside(&pt) {
            continue;
        }
        pui.points(
            Points::new(p.name(), vec![pt])
                .shape(MarkerShape::Diamond)
                .radius(5.0)
                .filled(true)
                .color(Color32::WHITE),
        );
        // Names near the right edge go left of their mark, so they stay in the plot.
        let right = pt[0] > e.x0 + 0.7 * (e.x1 - e.x0);
        let (name, anchor) = if right {
            (format!("{}  ", p.name()), egui::Align2::RIGHT_CENTER)
        } else {
            (format!("  {}", p.name()), egui::Align2::LEFT_CENTER)
        };
        pui.text(
            Text::new(
                p.name(),
                PlotPoint::new(pt[0], pt[1]),
                RichText::new(name).small().color(Color32::WHITE),
            )
            .anchor(anchor),
        );
    }
}

/// B's design now, a ring in B's colour, when it is inside the grid.
fn b_mark(pui: &mut egui_plot::PlotUi<'_>, e: &Extent, lab: &Lab) {
    let bs = lab.scenario(Side::B);
    let b = [Sweep::base_value(bs, e.px), Sweep::base_value(bs, e.py)];
    if e.inside(&b) {
        pui.points(
            Points::new("B now", vec![b])
                .shape(MarkerShape::Circle)
                .radius(6.0)
                .filled(false)
                .color(COLOR_B),
        );
    }
}

/// The best cell so far, a red asterisk.
fn best_cell_mark(pui: &mut egui_plot::PlotUi<'_>, e: &Extent, study: &SweepStudy, sw: &Sweep) {
    if let Some((k, _)) = study.summary.best {
        let c = sw.cell(k);
        let pt = match sw.family() {
            Family::Loop => [sw.x.value(c.ix), sw.y.value(c.iy)],
            _ => e.at(&c.coords),
        };
        pui.points(
            Points::new("best cell", vec![pt])
                .shape(MarkerShape::Asterisk)
                .radius(8.0)
                .color(Color32::from_rgb(255, 60, 60)),
        );
    }
}

/// The optimiser's evaluations inside the grid and its best, a red square.
fn optimiser_marks(pui: &mut egui_plot::PlotUi<'_>, e: &Extent, opt: &Optimiser, color: Color32) {
    if opt.path.is_empty() {
        return;
    }
    // Points, not a line: the search jumps in and out of the grid,
    // and a line's long clipped segments read as shapes.
    let pts: Vec<[f64; 2]> = opt
        .path
        .iter()
        .filter(|ev| ev.start.is_some())
        .map(|ev| e.at(&Coords::of(&ev.design)))
        .filter(|p| e.inside(p))
        .collect();
    pui.points(Points::new("optimiser path", pts).radius(2.0).color(color));
    if let Some(best) = opt.best() {
        pui.points(
            Points::new("optimiser best", vec![e.at(&Coords::of(&best.design))])
                .shape(MarkerShape::Square)
                .radius(5.0)
                .color(Color32::from_rgb(255, 60, 60)),
        );
    }
}

/// Diagonal hatching over the cells that were not flown because they are
/// not Hurwitz (or name no pair), so they read apart from any colour.
fn hatch(ui: &Ui, study: &SweepStudy, sw: &Sweep, t: &egui_plot::PlotTransform, clip: egui::Rect) {
    let stroke = Stroke::new(1.0, Color32::from_gray(30));
    for (k, c) in study.cells.iter().enumerate() {
        if !matches!(c, CellState::Unstable | CellState::NoPair) {
            continue;
        }
        let cell = sw.cell(k);
        let (x0, dx) = extent(&sw.x);
        let (y0, dy) = extent(&sw.y);
        // `along` maps a cell's index to its place from the low end and back.
        let (cx, cy) = (along(&sw.x, cell.ix), along(&sw.y, cell.iy));
        let r = t.rect_from_values(
            &PlotPoint::new(x0 + dx * cx as f64, y0 + dy * cy as f64),
            &PlotPoint::new(x0 + dx * (cx + 1) as f64, y0 + dy * (cy + 1) as f64),
        );
        if r.width() < 3.0 {
            continue;
        }
        let p = ui.painter().with_clip_rect(r.intersect(clip));
        let mut s = -r.height();
        while s < r.width() {
            p.line_segment(
                [
                    egui::pos2(r.left() + s, r.bottom()),
                    egui::pos2(r.left() + s + r.height(), r.top()),
                ],
                stroke,
            );
            s += 6.0;
        }
    }
}

fn swatch(ui: &mut Ui, c: Color32, hatched: bool, label: &str) {
    let (r, _) = ui.allocate_exact_size(egui::vec2(14.0, 12.0), egui::Sense::hover());
    ui.painter().rect_filled(r, 1.0, c);
    if hatched {
        let p = ui.painter().with_clip_rect(r);
        for i in 0..4 {
            let x = r.left() - r.height() + 6.0 * i as f32;
            p.line_segment(
                [
                    egui::pos2(x, r.bottom()),
                    egui::pos2(x + r.height(), r.top()),
                ],
                Stroke::new(1.0, Color32::from_gray(30)),
            );
        }
    }
    ui.label(RichText::new(label).small());
}

fn colour_bar_ui(ui: &mut Ui, scale: &Scale, measure: &Measure, any: bool) {
    ui.horizontal_wrapped(|ui| {
        if any {
            ui.label(RichText::new(sosmc::table::number(scale.lo)).small());
            let (r, _) = ui.allocate_exact_size(egui::vec2(180.0, 12.0), egui::Sense::hover());
            let n = 60;
            for i in 0..n {
                let t0 = i as f32 / n as f32;
                let seg = egui::Rect::from_min_max(
                    egui::pos2(r.left() + r.width() * t0, r.top()),
                    egui::pos2(
                        r.left() + r.width() * (t0 + 1.0 / n as f32) + 0.5,
                        r.bottom(),
                    ),
                );
                ui.painter().rect_filled(seg, 0.0, palette(f64::from(t0)));
            }
            let r = ui.label(RichText::new(sosmc::table::number(scale.hi)).small());
            r.on_hover_text(format!(
                "middle of the bar: {}",
                sosmc::table::number(scale.value_at(0.5))
            ));
            ui.label(
                RichText::new(format!(
                    "{}{}",
                    measure_label(measure),
                    if scale.log { " (log scale)" } else { "" }
                ))
                .small(),
            );
        }
        ui.add_space(8.0);
        swatch(ui, UNSTABLE, true, "not Hurwitz");
        swatch(ui, DIVERGED, false, "diverged");
        swatch(ui, NEVER, false, "never settled");
        swatch(ui, NO_PAIR, true, "no pair");
        swatch(ui, PENDING, false, "to run");
        ui.label(
            RichText::new(
                "diamonds: presets · ring: B · star: best cell · dots: optimiser's path, square: its best",
            )
            .small(),
        );
    });
}

fn cell_tooltip(ui: &mut Ui, study: &SweepStudy, k: usize) {
    let Some(ran) = &study.ran else {
        return;
    };
    let cell = ran.sweep.cell(k);
    let c = cell.coords;
    ui.label(RichText::new(format!("cell {k} ({}, {})", cell.ix, cell.iy)).strong());
    ui.label(format!(
        "r = {}, pair {} ± {}j, ζ = {}, ωn = {}",
        fmt_num(c.real, 4),
        fmt_num(c.re, 4),
        fmt_num(c.im, 4),
        fmt_num(c.zeta, 4),
        fmt_num(c.wn, 4)
    ));
    ui.label(format!(
        "ω0 = {}, shape μ³ + {}μ² + {}μ + 1",
        fmt_num(c.omega0, 4),
        fmt_num(c.a2, 4),
        fmt_num(c.a1, 4)
    ));
    let state = study.cells.get(k).copied().unwrap_or(CellState::Pending);
    let Some(row) = study.row(k) else {
        ui.label("not run yet");
        return;
    };
    match row.status {
        Status::Ok => {
            if let CellState::Value(v) = state {
                ui.label(format!(
                    "{}: {}",
                    measure_label(&ran.measure),
                    sosmc::table::number(v)
                ));
            }
            let keys = metric_keys();
            for key in [
                "rmse.x",
                "rmse.y",
                "settling_time.x",
                "peak_tilt.theta",
                "chattering.u2",
            ] {
                if let Some(cell) = keys
                    .iter()
                    .position(|x| x == key)
                    .and_then(|i| row.metrics.get(i))
                {
                    ui.label(
                        RichText::new(format!("{}: {}", metric_label(key), cell_text(*cell)))
                            .small(),
                    );
                }
            }
        }
        _ => {
            let what = match row.status {
                Status::Unstable => "not Hurwitz: not flown".to_string(),
                Status::Diverged => format!(
                    "diverged{}",
                    row.stopped_at
                        .map_or(String::new(), |t| format!(" at t = {t:.2} s"))
                ),
                _ => "names no pole pair".to_string(),
            };
            ui.label(RichText::new(what).color(warn_color(ui)));
            if !row.reason.is_empty() {
                ui.label(RichText::new(&row.reason).small());
            }
        }
    }
    if cell.design.is_some() {
        ui.label(RichText::new("click: give B these poles").weak());
    }
}
