//! Time plots of both runs overlaid, x-axes linked, the playback time marked.

use super::{COLOR_REF, side_color, side_title};
use crate::model::lab::{Lab, Side};
use egui::{Id, Ui};
use egui_plot::{AxisHints, Legend, Line, Plot, PlotPoints, VLine};
use sosmc::Sample;
use sosmc::quantity::{self, Quantity};

/// The groups of plots, one shown at a time.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum PlotTab {
    #[default]
    Position,
    Attitude,
    Velocity,
    Inputs,
    Surfaces,
    Rotors,
    Chattering,
}

impl PlotTab {
    pub const ALL: [PlotTab; 7] = [
        PlotTab::Position,
        PlotTab::Attitude,
        PlotTab::Velocity,
        PlotTab::Inputs,
        PlotTab::Surfaces,
        PlotTab::Rotors,
        PlotTab::Chattering,
    ];
    pub fn name(self) -> &'static str {
        match self {
            PlotTab::Position => "x, y, z, ψ",
            PlotTab::Attitude => "φ, θ",
            PlotTab::Velocity => "velocities",
            PlotTab::Inputs => "u1…u4",
            PlotTab::Surfaces => "s1…s4",
            PlotTab::Rotors => "rotor ω²",
            PlotTab::Chattering => "chattering",
        }
    }
}

/// The quantities of a tab, from the core's catalogue (the report draws the
/// same ones); the velocities tab shows the angular rates too.
fn quantities(tab: PlotTab) -> Vec<&'static Quantity> {
    let groups: &[&[Quantity]] = match tab {
        PlotTab::Position => &[quantity::POSITION],
        PlotTab::Attitude => &[quantity::ATTITUDE],
        PlotTab::Velocity => &[quantity::VELOCITY, quantity::RATES],
        PlotTab::Inputs => &[quantity::INPUTS],
        PlotTab::Surfaces => &[quantity::SURFACES],
        PlotTab::Rotors => &[quantity::ROTORS],
        // Spectra, not time plots: drawn by `chattering_ui`.
        PlotTab::Chattering => &[],
    };
    groups.iter().copied().flatten().collect()
}

fn series(samples: &[Sample], f: impl Fn(&Sample) -> f64) -> PlotPoints<'static> {
    PlotPoints::new(samples.iter().map(|s| [s.t, f(s)]).collect())
}

/// State `i` as the law saw it (the estimate stored beside each sample).
fn estimate_series(samples: &[Sample], est: &[sosmc::State], i: usize) -> PlotPoints<'static> {
    PlotPoints::new(samples.iter().zip(est).map(|(s, e)| [s.t, e[i]]).collect())
}

/// The tab bar and the plots of the chosen tab, filling the available space.
pub fn plots_ui(ui: &mut Ui, lab: &Lab, t_play: f64, tab: &mut PlotTab) -> egui::Response {
    // Wrapped: a narrow centre panel puts the last tabs on a second row
    // instead of pushing the plots out of view.
    ui.horizontal_wrapped(|ui| {
        for t in PlotTab::ALL {
            ui.selectable_value(tab, t, t.name());
        }
    });
    if *tab == PlotTab::Chattering {
        return super::chattering::chattering_ui(ui, lab);
    }
    if *tab == PlotTab::Surfaces {
        for side in Side::BOTH {
            if !lab.kind(side).has_surfaces() {
                ui.label(
                    egui::RichText::new(format!(
                        "{} has no sliding surfaces: only the SOSMC's are plotted",
                        side_title(lab, side)
                    ))
                    .small()
                    .weak(),
                );
            }
        }
    }
    let qs = quantities(*tab);
    let cols = 2usize;
    let rows = qs.len().div_ceil(cols);
    let avail = ui.available_size();
    let gap = ui.spacing().item_spacing;
    let w = ((avail.x - gap.x * (cols as f32 - 1.0)) / cols as f32).max(120.0);
    let h = ((avail.y - gap.y * rows as f32) / rows as f32).max(70.0);
    let group = Id::unique("sosmc_plots_x");
    let longest = Side::BOTH
        .into_iter()
        .filter_map(|s| lab.result(s))
        .max_by_key(|r| r.samples.len());
    let resp = ui.scope(|ui| {
        for row in qs.chunks(cols) {
            ui.horizontal(|ui| {
                for qu in row {
                    Plot::new(("sosmc_plot", qu.label))
                        .width(w)
                        .height(h)
                        .link_axis(group, [true, false])
                        .link_cursor(group, [true, false])
                        .y_axis_label(qu.label)
                        // Time labels every 10 s fit in a narrow plot.
                        .custom_x_axes(vec![AxisHints::new_x().label_spacing(24.0..=36.0)])
                        .y_axis_min_width(36.0)
                        .legend(Legend::default())
                        .show(ui, |pui| {
                            if let (Some(rf), Some(r)) = (qu.setpoint, longest) {
                                pui.line(
                                    Line::new("ref", series(&r.samples, |s| s.r[rf]))
                                        .color(COLOR_REF)
                                        .width(1.0),
                                );
                            }
                            for side in Side::BOTH {
                                // A law without sliding surfaces reports s = 0:
                                // a flat line would read as a perfect surface.
                                let no_surfaces =
                                    *tab == PlotTab::Surfaces && !lab.kind(side).has_surfaces();
                                if no_surfaces {
                                    continue;
                                }
                                if let Some(r) = lab.result(side) {
                                    pui.line(
                                        Line::new(
                                            side_title(lab, side),
                                            series(&r.samples, |s| qu.value(s)),
                                        )
                                        .color(side_color(side))
                                        .width(1.4),
                                    );
                                    if let (Some(i), false) = (qu.state(), r.estimated.is_empty()) {
                                        pui.line(
                                            // One legend entry for both sides' estimates.
                                            Line::new(
                                                "estimate (dashed)",
                                                estimate_series(&r.samples, &r.estimated, i),
                                            )
                                            .color(side_color(side).gamma_multiply(0.6))
                                            .style(egui_plot::LineStyle::dashed_dense())
                                            .width(1.0),
                                        );
                                    }
                                }
                            }
                            pui.vline(VLine::new("", t_play).color(COLOR_REF).width(1.0));
                        });
                }
            });
        }
    });
    resp.response
}
