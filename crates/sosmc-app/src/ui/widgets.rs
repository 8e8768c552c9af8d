//! Screen rectangles of named widgets, recorded every frame.
//!
//! egui draws everything into one canvas, so a browser test cannot find a
//! slider in the DOM: the app publishes where its key widgets are instead
//! (egui points, which are CSS pixels at devicePixelRatio 1).

use egui::{Context, Id, Rect};
use std::collections::BTreeMap;

/// Name → rectangle of the widgets drawn this frame.
#[derive(Clone, Debug, Default)]
pub struct WidgetRects(pub BTreeMap<&'static str, Rect>);

fn key() -> Id {
    Id::unique("sosmc_widget_rects")
}

/// Records `rect` (clipped to what is visible in `ui`) under `name`.
pub fn record(ui: &egui::Ui, name: &'static str, rect: Rect) {
    let visible = rect.intersect(ui.clip_rect());
    if visible.is_positive() {
        ui.ctx().data_mut(|d| {
            d.get_temp_mut_or_default::<WidgetRects>(key())
                .0
                .insert(name, visible);
        });
    }
}

/// Takes this frame's rectangles, leaving the map empty for the next frame.
pub fn take(ctx: &Context) -> WidgetRects {
    ctx.data_mut(|d| d.remove_temp::<WidgetRects>(key()))
        .unwrap_or_default()
}
