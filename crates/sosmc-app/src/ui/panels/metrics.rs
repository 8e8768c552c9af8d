//! The metrics table: A beside B, the better (smaller) value of each row marked.

use super::{good_color, side_color};
use crate::model::lab::{Lab, Side};
use egui::{Grid, RichText, Ui};
use sosmc::table::{MetricRow, best, metric_rows};

/// Which side holds the better value of one row, by the core's rule
/// ([`sosmc::table::best`]): lower wins, values that read the same tie, a
/// diverged run (whose metrics cover only part of the run) takes no part.
pub fn better(a: Option<f64>, b: Option<f64>) -> Option<Side> {
    match best(&[a, b])[..] {
        [true, false] => Some(Side::A),
        [false, true] => Some(Side::B),
        _ => None,
    }
}

fn cell(ui: &mut Ui, row: Option<&MetricRow>, is_best: bool, diverged: bool) {
    let text = row.map_or_else(|| "-".to_string(), MetricRow::shown);
    let mut t = RichText::new(text).monospace();
    if is_best {
        t = t.strong().color(good_color(ui));
    }
    if diverged {
        t = t.italics();
    }
    let r = ui.label(t);
    if is_best {
        r.on_hover_text("better of A and B");
    }
}

/// The table. Metrics of a diverged run cover the run up to the divergence (shown in italics).
pub fn metrics_ui(ui: &mut Ui, lab: &Lab) -> egui::Response {
    let m = [lab.result(Side::A), lab.result(Side::B)];
    let div = m.map(|r| r.is_some_and(|r| r.outcome.is_diverged()));
    let rows = m.map(|r| r.map(|r| metric_rows(&r.metrics)));
    let n = rows.iter().flatten().map(Vec::len).max().unwrap_or(0);
    ui.scope(|ui| {
        Grid::new("metrics_grid")
            .striped(true)
            .num_columns(4)
            .spacing([10.0, 2.0])
            .show(ui, |ui| {
                ui.label("");
                // Each column says which law it is: the rows are the same
                // for any law, but "A beats B" means little without it.
                for side in Side::BOTH {
                    let title = format!("{} {}", side.name(), lab.flight_label(side));
                    ui.label(RichText::new(title).strong().color(side_color(side)));
                }
                ui.label("");
                ui.end_row();
                let mut group = "";
                for i in 0..n {
                    let ra = rows[0].as_ref().and_then(|v| v.get(i));
                    let rb = rows[1].as_ref().and_then(|v| v.get(i));
                    let Some(any) = ra.or(rb) else { continue };
                    if any.group != group {
                        group = any.group;
                        ui.label(RichText::new(group).strong());
                        ui.end_row();
                    }
                    ui.label(format!("  {}", any.name));
                    let score = |r: Option<&MetricRow>, d: bool| {
                        r.and_then(MetricRow::score).filter(|_| !d)
                    };
                    let winner = better(score(ra, div[0]), score(rb, div[1]));
                    cell(ui, ra, winner == Some(Side::A), div[0]);
                    cell(ui, rb, winner == Some(Side::B), div[1]);
                    ui.label(RichText::new(any.unit).small().weak());
                    ui.end_row();
                }
            });
    })
    .response
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn smaller_wins_and_never_loses() {
        assert_eq!(better(Some(1.0), Some(2.0)), Some(Side::A));
        assert_eq!(better(Some(3.0), Some(2.0)), Some(Side::B));
        assert_eq!(better(Some(2.0), Some(2.0)), None);
        // 9.396e-6 against 9.397e-6 reads the same in the table: no winner.
        assert_eq!(better(Some(9.396e-6), Some(9.397e-6)), None);
        // A value against none is no comparison (a diverged side passes none).
        assert_eq!(better(None, Some(2.0)), None);
        assert_eq!(better(None, None), None);
    }
}
