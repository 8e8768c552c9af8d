//! The s-plane: each SOSMC's designed poles per channel, and every side's
//! realised poles (the whole loop linearised at hover on the last waypoint);
//! the edited controller's designed poles can be dragged (a pair moves as a
//! conjugate pair).
//!
//! While (and after) the optimiser searches, the poles of every design it
//! evaluated are drawn faded and the best so far's poles highlighted, so
//! the search can be watched where the poles live.
//!
//! A PID side has no designed polynomial: only its realised poles are shown,
//! labelled as the PID's. Realised poles are eigenvalues of the loop
//! linearised at an operating point, which describe the loop only if that
//! point is an equilibrium; when the core says it is not (a model mass error,
//! wind), the poles are drawn faded and the line under the plot says so
//! instead of giving their numbers.

use super::poles::{Channel, move_pole};
use super::{side_color, side_title, warn_color};
use crate::model::lab::{Lab, Side};
use egui::{Id, RichText, TextStyle, TextWrapMode, Ui, WidgetText};
use egui_plot::{HLine, MarkerShape, Plot, PlotPoint, Points, VLine};
use sosmc::{ControllerKind, Design, Placement, RealisedPoles};

/// Realised poles left of this are listed as text, not drawn (they would squash the plot).
const REALISED_SHOWN: f64 = -8.0;

/// Grab radius around a pole, points.
const GRAB: f32 = 14.0;

fn channels(pl: &Placement) -> Vec<(Channel, Design)> {
    let mut v = vec![(Channel::XTheta, pl.x_theta)];
    if let Some(y) = pl.y_phi {
        v.push((Channel::YPhi, y));
    }
    v
}

/// The smallest height of the plot itself, points: the lines under it take
/// what they need first, but never all of it.
const MIN_PLOT_H: f32 = 100.0;

/// Colour of the optimiser's path and of its best design.
const SEARCH_COLOR: egui::Color32 = egui::Color32::from_rgb(150, 90, 200);
const SEARCH_BEST: egui::Color32 = egui::Color32::from_rgb(230, 40, 60);

/// The optimiser's evaluated designs' poles (faded) and the best one's.
fn search_ui(pui: &mut egui_plot::PlotUi<'_>, path: &[sosmc::optimize::Eval]) {
    let pts: Vec<[f64; 2]> = path
        .iter()
        .flat_map(|e| e.design.poles())
        .map(|p| [p.re, p.im])
        .collect();
    pui.points(
        Points::new("optimiser path", pts)
            .shape(MarkerShape::Circle)
            .radius(1.5)
            .color(SEARCH_COLOR.gamma_multiply(0.6)),
    );
    let best = path
        .iter()
        .filter(|e| e.cost.is_finite())
        .min_by(|a, b| a.cost.total_cmp(&b.cost));
    if let Some(b) = best {
        let pts: Vec<[f64; 2]> = b.design.poles().iter().map(|p| [p.re, p.im]).collect();
        pui.points(
            Points::new("optimiser best", pts)
                .shape(MarkerShape::Diamond)
                .radius(6.0)
                .filled(true)
                .color(SEARCH_BEST),
        );
    }
}

/// Shows the s-plane and the realised-pole lines under it in `height` points;
/// a dragged pole is written into `draft`. `search`: the optimiser's path to
/// draw, if any. Returns true when a pole moved.
pub fn splane_ui(
    ui: &mut Ui,
    lab: &Lab,
    editing: Side,
    draft: &mut Placement,
    height: f32,
    search: Option<&[sosmc::optimize::Eval]>,
) -> bool {
    let grab_id = Id::unique("sosmc_splane_grab");
    let grabbed: Option<Pole> = ui.data(|d| d.get_temp(grab_id)).flatten();
    // Only a SOSMC's designed poles exist to be dragged.
    let edit_channels = if lab.kind(editing) == ControllerKind::Sosmc {
        channels(draft)
    } else {
        Vec::new()
    };
    let warn = warn_color(ui);
    // The lines under the plot are laid out first, so the plot leaves them room.
    let lines = realised_lines(ui, lab);
    let gap = ui.spacing().item_spacing.y;
    let text_h: f32 = lines.iter().map(|(g, _)| g.size().y + gap).sum();
    let out = Plot::new("sosmc_splane")
        .height((height - text_h - gap).max(MIN_PLOT_H))
        .data_aspect(1.0)
        .allow_drag(false)
        .allow_boxed_zoom(false)
        .include_x(-6.0)
        .include_x(1.0)
        .include_y(-3.5)
        .include_y(3.5)
        .x_axis_label("Re")
        .y_axis_label("Im")
        .show(ui, |pui| {
            pui.vline(VLine::new("jω axis", 0.0).color(warn).width(1.0));
            pui.hline(
                HLine::new("real axis", 0.0)
                    .color(egui::Color32::GRAY)
                    .width(0.5),
            );
            if let Some(path) = search {
                search_ui(pui, path);
            }
            designed_marks(pui, lab, editing, draft);
            realised_marks(pui, lab);
            drag(pui, grabbed, &edit_channels)
        });
    let (grab, moved) = out.inner;
    for (galley, hover) in lines {
        ui.label(galley).on_hover_text(hover);
    }
    ui.data_mut(|d| d.insert_temp(grab_id, grab));
    crate::ui::widgets::record(ui, "splane", out.response.rect);
    moved.is_some_and(|(at, p)| move_to(draft, at, p))
}

/// Each SOSMC side's designed poles per channel (the edited side's from
/// `draft`, larger and filled).
fn designed_marks(pui: &mut egui_plot::PlotUi<'_>, lab: &Lab, editing: Side, draft: &Placement) {
    for side in Side::BOTH {
        if lab.kind(side) != ControllerKind::Sosmc {
            continue;
        }
        let pl = if side == editing {
            *draft
        } else {
            lab.scenario(side).controller.placement
        };
        for (ch, d) in channels(&pl) {
            let pts: Vec<[f64; 2]> = d.poles().iter().map(|p| [p.re, p.im]).collect();
            let shape = match ch {
                Channel::XTheta => MarkerShape::Circle,
                Channel::YPhi => MarkerShape::Square,
            };
            pui.points(
                Points::new(format!("{} {}", side.name(), ch.title()), pts)
                    .shape(shape)
                    .radius(if side == editing { 6.0 } else { 4.5 })
                    .filled(side == editing)
                    .color(side_color(side)),
            );
        }
    }
}

/// Realised poles of the linearised loop (slow ones; the surface poles near
/// −(ε/Φ + n) are listed under the plot instead), faded away from an
/// equilibrium.
fn realised_marks(pui: &mut egui_plot::PlotUi<'_>, lab: &Lab) {
    for side in Side::BOTH {
        if let Some(rp) = lab.run(side).and_then(|r| r.realised.as_ref()) {
            let pts: Vec<[f64; 2]> = rp
                .poles
                .iter()
                .filter(|p| p.re > REALISED_SHOWN)
                .map(|p| [p.re, p.im])
                .collect();
            let (name, color) = if rp.at_equilibrium {
                (
                    format!("{} realised", side_title(lab, side)),
                    side_color(side),
                )
            } else {
                (
                    format!("{} realised (not an equilibrium)", side_title(lab, side)),
                    side_color(side).gamma_multiply(0.35),
                )
            };
            pui.points(
                Points::new(name, pts)
                    .shape(MarkerShape::Cross)
                    .radius(5.0)
                    .color(color),
            );
        }
    }
}

/// A designed pole: its channel and index.
type Pole = (Channel, usize);

/// The pole grabbed within [`GRAB`] points when a drag starts, kept while it
/// lasts: returns the grab to remember and, while dragging, where the pointer is.
fn drag(
    pui: &mut egui_plot::PlotUi<'_>,
    grabbed: Option<Pole>,
    edit_channels: &[(Channel, Design)],
) -> (Option<Pole>, Option<(Pole, PlotPoint)>) {
    let r = pui.response().clone();
    let mut grab = grabbed;
    if r.drag_started()
        && let Some(pos) = r.interact_pointer_pos()
    {
        grab = None;
        let mut best = GRAB;
        for (ch, d) in edit_channels {
            for (i, p) in d.poles().iter().enumerate() {
                let s = pui.screen_from_plot(PlotPoint::new(p.re, p.im));
                let dist = s.distance(pos);
                if dist < best {
                    best = dist;
                    grab = Some((*ch, i));
                }
            }
        }
    }
    let moved = if r.dragged() {
        grab.zip(pui.pointer_coordinate())
    } else {
        None
    };
    if r.drag_stopped() {
        grab = None;
    }
    (grab, moved)
}

/// Moves pole `i` of channel `ch` in `draft` to `p` (a pair as a conjugate
/// pair). Returns true when the design changed.
fn move_to(draft: &mut Placement, (ch, i): Pole, p: PlotPoint) -> bool {
    let target = match ch {
        Channel::XTheta => &mut draft.x_theta,
        Channel::YPhi => match draft.y_phi.as_mut() {
            Some(y) => y,
            None => return false,
        },
    };
    let new = move_pole(*target, i, p.x, p.y);
    if new != *target {
        *target = new;
        return true;
    }
    false
}

/// What one side's realised poles say, in words: the slowest pole and the
/// fast ones not drawn, or, away from an equilibrium, that they say nothing.
pub fn realised_text(lab: &Lab, side: Side, rp: &RealisedPoles) -> String {
    let title = side_title(lab, side);
    if !rp.at_equilibrium {
        return format!(
            "{title} realised (×): not an equilibrium: residual {} — the poles do not describe the loop",
            sosmc::table::number(rp.residual)
        );
    }
    let slowest = rp
        .poles
        .iter()
        .map(|p| p.re)
        .fold(f64::NEG_INFINITY, f64::max);
    let mut fast: Vec<f64> = rp
        .poles
        .iter()
        .filter(|p| p.re <= REALISED_SHOWN)
        .map(|p| p.re)
        .collect();
    fast.sort_by(f64::total_cmp);
    fast.dedup_by(|a, b| (*a - *b).abs() < 0.05);
    let fast: Vec<String> = fast.iter().map(|v| format!("{v:.1}")).collect();
    format!(
        "{title} realised (×): slowest {slowest:.3}{}{}",
        if fast.is_empty() {
            String::new()
        } else {
            format!(", fast {}", fast.join(", "))
        },
        if rp.switching_included {
            ""
        } else {
            " (Φ = 0: without the switching term)"
        },
    )
}

/// One wrapped line (or more) per side with realised poles, laid out for the
/// current width, and its hover text.
fn realised_lines(ui: &Ui, lab: &Lab) -> Vec<(std::sync::Arc<egui::Galley>, String)> {
    let width = ui.available_width();
    let mut lines = Vec::new();
    for side in Side::BOTH {
        let Some(rp) = lab.run(side).and_then(|r| r.realised.as_ref()) else {
            continue;
        };
        let color = if rp.at_equilibrium && rp.stable() {
            side_color(side)
        } else {
            warn_color(ui)
        };
        let text = RichText::new(realised_text(lab, side, rp))
            .small()
            .color(color);
        let galley = WidgetText::from(text).into_galley(
            ui,
            Some(TextWrapMode::Wrap),
            width,
            TextStyle::Small,
        );
        let states = match lab.kind(side) {
            ControllerKind::Sosmc | ControllerKind::SuperTwisting => {
                format!("its {} states", rp.poles.len())
            }
            ControllerKind::Pid => format!(
                "the plant's 12 states and the PID's {} integrals",
                rp.poles.len().saturating_sub(12)
            ),
        };
        let mut hover = format!(
            "eigenvalues of the whole loop ({states}) linearised at hover on the last waypoint"
        );
        if !rp.at_equilibrium {
            hover.push_str(
                "; that hover is not an equilibrium of this loop (largest derivative there: the \
                 residual), so a linearisation there does not describe how the loop behaves",
            );
        }
        lines.push((galley, hover));
    }
    lines
}
