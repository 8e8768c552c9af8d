//! The stability margins under the s-plane: for each side, each channel's
//! gain range, phase margin and delay margin of the loop linearised at hover
//! on the last waypoint and broken at that channel's actuator input (what
//! `sosmc margins` prints).
//!
//! Collapsed by default: the margins are computed the first time the
//! section is open for a run ([`Lab::margins`]), not on every re-run.

use super::{side_color, side_title, warn_color};
use crate::model::lab::{Lab, Side};
use egui::{RichText, Ui};
use sosmc::margins::{ChannelMargins, Margins};

/// The section's id (its open state is egui's).
pub const ID: &str = "sosmc_margins";

/// Height the open section takes, points (what the panel above leaves it).
pub const OPEN_HEIGHT: f32 = 172.0;

/// Whether the section was open in the last frame (for the panel's layout
/// before it is drawn; the header's own state lives in a child scope).
pub fn is_open(ui: &Ui) -> bool {
    ui.data(|d| d.get_temp::<bool>(egui::Id::unique(ID)))
        .unwrap_or(false)
}

fn ms(v: Option<f64>) -> String {
    v.map_or("none".into(), |d| {
        format!("{} ms", sosmc::table::number(1e3 * d))
    })
}

fn gain_range(c: &ChannelMargins) -> String {
    format!(
        "{} … {}",
        sosmc::table::number(c.gain_down),
        c.gain_up.map_or("∞".into(), sosmc::table::number)
    )
}

/// The rows of one side.
fn side_rows(ui: &mut Ui, lab: &Lab, side: Side) {
    let title = side_title(lab, side);
    match lab.margins(side) {
        None => {
            ui.label(RichText::new(format!("{title}: no run")).small());
            ui.end_row();
        }
        Some(Err(e)) => {
            ui.label(
                RichText::new(format!("{title}: no margins: {e}"))
                    .small()
                    .color(warn_color(ui)),
            );
            ui.end_row();
        }
        Some(Ok(Margins::Unstable { rightmost })) => {
            ui.label(
                RichText::new(format!(
                    "{title}: unstable (pole at {}): no margin means anything",
                    sosmc::table::pole(*rightmost)
                ))
                .small()
                .color(warn_color(ui)),
            );
            ui.end_row();
        }
        Some(Ok(Margins::Stable { channels })) => {
            for c in ["x-theta", "y-phi"]
                .iter()
                .filter_map(|n| channels.iter().find(|c| c.channel == *n))
            {
                let cell = |t: String| RichText::new(t).small().color(side_color(side));
                ui.label(cell(format!("{} {}", side.name(), c.channel)));
                ui.label(cell(gain_range(c)));
                ui.label(cell(c.phase_deg.map_or("none".into(), |p| {
                    format!("{}°", sosmc::table::number(p))
                })));
                ui.label(cell(ms(c.delay)));
                ui.end_row();
            }
        }
    }
}

/// The collapsing section.
pub fn margins_ui(ui: &mut Ui, lab: &Lab) {
    let r = egui::CollapsingHeader::new(RichText::new("Stability margins").strong())
        .id_salt(ID)
        .default_open(false)
        .show(ui, |ui| {
            ui.label(
                RichText::new(
                    "the loop linearised at hover on the last waypoint, broken at each channel's \
                     actuator input (as `sosmc margins`); higher is safer",
                )
                .small()
                .weak(),
            )
            .on_hover_text(
                "gain range: the factors on the channel's actuator that keep the loop stable; \
                 phase margin at the gain crossover; delay margin: the smallest input delay that \
                 destabilises it. The switching term counts as linear with slope ε/Φ (dropped at \
                 Φ = 0); a firmware side is linearised as the f64 law.",
            );
            egui::Grid::new("sosmc_margins_grid")
                .striped(true)
                .show(ui, |ui| {
                    for h in ["channel", "gain range", "phase", "delay"] {
                        ui.label(RichText::new(h).small().strong());
                    }
                    ui.end_row();
                    for side in Side::BOTH {
                        side_rows(ui, lab, side);
                    }
                });
        });
    let open = r.body_returned.is_some();
    ui.data_mut(|d| d.insert_temp(egui::Id::unique(ID), open));
}
