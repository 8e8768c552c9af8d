//! The s-plane: each channel's designed poles, A and B; the edited
//! controller's poles can be dragged (a pair moves as a conjugate pair).

use super::poles::{Channel, move_pole};
use super::{side_color, warn_color};
use crate::lab::{Lab, Side};
use egui::{Id, Ui};
use egui_plot::{HLine, MarkerShape, Plot, PlotPoint, Points, VLine};
use sosmc::{Design, Placement};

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

/// Shows the s-plane; a dragged pole is written into `draft`. Returns true when it moved.
pub fn splane_ui(
    ui: &mut Ui,
    lab: &Lab,
    editing: Side,
    draft: &mut Placement,
    height: f32,
) -> bool {
    let grab_id = Id::unique("sosmc_splane_grab");
    let grabbed: Option<(Channel, usize)> = ui.data(|d| d.get_temp(grab_id)).flatten();
    let edit_channels = channels(draft);
    let warn = warn_color(ui);
    let out = Plot::new("sosmc_splane")
        .height(height)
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
            for side in Side::BOTH {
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
            // Realised poles of the linearised loop (slow ones; the surface
            // poles near −(ε/Φ + n) are listed under the plot instead).
            for side in Side::BOTH {
                if let Some(rp) = lab.run(side).and_then(|r| r.realised.as_ref()) {
                    let pts: Vec<[f64; 2]> = rp
                        .poles
                        .iter()
                        .filter(|p| p.re > REALISED_SHOWN)
                        .map(|p| [p.re, p.im])
                        .collect();
                    pui.points(
                        Points::new(format!("{} realised", side.name()), pts)
                            .shape(MarkerShape::Cross)
                            .radius(5.0)
                            .color(side_color(side)),
                    );
                }
            }
            let r = pui.response().clone();
            let mut grab = grabbed;
            if r.drag_started()
                && let Some(pos) = r.interact_pointer_pos()
            {
                grab = None;
                let mut best = GRAB;
                for (ch, d) in &edit_channels {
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
        });
    let (grab, moved) = out.inner;
    realised_summary_ui(ui, lab);
    ui.data_mut(|d| d.insert_temp(grab_id, grab));
    crate::widgets::record(ui, "splane", out.response.rect);
    if let Some(((ch, i), p)) = moved {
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
    }
    false
}

/// One line per side: the slowest realised pole and the fast ones not drawn.
fn realised_summary_ui(ui: &mut Ui, lab: &Lab) {
    for side in Side::BOTH {
        let Some(rp) = lab.run(side).and_then(|r| r.realised.as_ref()) else {
            continue;
        };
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
        let text = format!(
            "{} realised (×): slowest {slowest:.3}{}{}",
            side.name(),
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
        );
        let color = if rp.stable() {
            side_color(side)
        } else {
            warn_color(ui)
        };
        ui.label(egui::RichText::new(text).small().color(color))
            .on_hover_text(
                "eigenvalues of the whole 12-state loop linearised at hover on the last waypoint",
            );
    }
}
