//! The reference editor: waypoints (a table, with the shape between them), a
//! circle, a figure-eight, or a time series imported from CSV.
//!
//! Like the other scenario editors it edits the draft reference in place and
//! returns whether it changed; the lab validates the draft and re-runs. Edits
//! the core would refuse are refused here first, at the cell, with a hint, so
//! a refused edit never reaches the draft.
//!
//! A CSV file reaches the editor through a mailbox in egui's memory
//! ([`offer_csv`]): the native dialog, the browser upload (which finishes on a
//! later frame) and the tests all post the file's text there, and the editor
//! imports it on its next frame with [`import_csv`].

use super::field::NumRow;
use super::{fmt_num, warn_color};
use egui::{Context, Id, RichText, Ui};
use sosmc::path::{Orbit, Path, PathSample, YawMode, parse_csv};
use sosmc::{ReferenceConfig, Shape, Waypoint};

/// What kind of reference the editor shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Waypoints,
    Circle,
    FigureEight,
    Csv,
}

impl Kind {
    pub const ALL: [Kind; 4] = [Kind::Waypoints, Kind::Circle, Kind::FigureEight, Kind::Csv];

    /// The kind picker's label (also its accessible name).
    pub fn name(self) -> &'static str {
        match self {
            Kind::Waypoints => "waypoints",
            Kind::Circle => "circle",
            Kind::FigureEight => "figure-eight",
            Kind::Csv => "CSV",
        }
    }
}

/// What the editor keeps between frames.
#[derive(Clone, Debug, Default)]
struct EditorState {
    /// The orbit and samples last left by switching kind, so switching back
    /// restores them instead of the defaults.
    orbit: Option<Orbit>,
    samples: Option<Vec<PathSample>>,
    /// CSV was picked but no file is loaded yet: the run keeps its reference
    /// until one is, and the editor shows the import button meanwhile.
    csv_chosen: bool,
    /// Why the last waypoint cell edit was refused.
    hint: Option<String>,
    /// Why the last import was refused.
    csv_message: Option<String>,
    /// The typed-path prompt shown when no native file dialog opens (the
    /// browser never answers `NoDialog`: it has no dialog to fail).
    typed_path: Option<String>,
}

fn state_id() -> Id {
    Id::unique("sosmc_reference_editor")
}

fn mailbox_id() -> Id {
    Id::unique("sosmc_reference_csv_mailbox")
}

fn request_id() -> Id {
    Id::unique("sosmc_reference_csv_request")
}

/// What the editor asks the app for: it opens no dialog and reads no file
/// itself (the platform does, after the frame), and gets the answer through
/// [`offer_csv`] / [`offer_reply`] on a later frame.
#[derive(Clone, Debug, PartialEq)]
pub enum CsvRequest {
    /// Choose a CSV file (natively a dialog, in the browser the file picker).
    Pick,
    /// Natively: read the file at this typed path.
    Read(std::path::PathBuf),
}

/// The answer to a [`CsvRequest`].
#[derive(Clone, Debug, PartialEq)]
pub enum CsvReply {
    /// The file's text, to import (or refuse, saying why).
    Text(String),
    /// The file could not be read (the reason names the path).
    Failed(String),
    /// No dialog opened, or it was cancelled: ask for a typed path.
    NoDialog,
}

/// What the editor asked for this frame, taken (the app turns it into an
/// action after the layout).
pub fn take_request(ctx: &Context) -> Option<CsvRequest> {
    ctx.data_mut(|d| d.remove_temp::<Option<CsvRequest>>(request_id()))
        .flatten()
}

fn ask(ui: &Ui, r: CsvRequest) {
    ui.data_mut(|d| d.insert_temp(request_id(), Some(r)));
}

/// Posts a CSV file's text for the reference editor, which imports it (or
/// refuses it, saying why) on its next frame.
pub fn offer_csv(ctx: &Context, text: String) {
    offer_reply(ctx, CsvReply::Text(text));
}

/// Posts the answer to the editor's request, shown on its next frame.
pub fn offer_reply(ctx: &Context, reply: CsvReply) {
    ctx.data_mut(|d| d.insert_temp(mailbox_id(), Some(reply)));
    ctx.request_repaint();
}

/// "240 samples, t 0 … 47.9 s".
pub fn samples_summary(samples: &[PathSample]) -> String {
    match (samples.first(), samples.last()) {
        (Some(a), Some(b)) => format!(
            "{} samples, t {} … {} s",
            samples.len(),
            fmt_num(a.t, 3),
            fmt_num(b.t, 3)
        ),
        _ => "no samples".into(),
    }
}

/// Reads a reference CSV into `r` (the path replaces the waypoints) and says
/// what was loaded. A file the core cannot read leaves `r` as it was and
/// returns the core's message, which names the line.
pub fn import_csv(r: &mut ReferenceConfig, text: &str) -> Result<String, String> {
    let samples = parse_csv(text).map_err(|e| e.to_string())?;
    let summary = samples_summary(&samples);
    r.path = Some(Path::Samples(samples));
    Ok(summary)
}

/// The kind the reference is now (or CSV while a file is awaited).
fn current_kind(r: &ReferenceConfig, st: &EditorState) -> Kind {
    match &r.path {
        Some(Path::Circle(_)) => Kind::Circle,
        Some(Path::FigureEight(_)) => Kind::FigureEight,
        Some(Path::Samples(_)) => Kind::Csv,
        None if st.csv_chosen => Kind::Csv,
        None => Kind::Waypoints,
    }
}

/// Switches `r` to `kind`, keeping what is left in `st` for a later switch back.
fn switch_kind(r: &mut ReferenceConfig, st: &mut EditorState, kind: Kind) {
    let orbit = match &r.path {
        Some(Path::Circle(o) | Path::FigureEight(o)) => Some(*o),
        _ => st.orbit,
    };
    match r.path.take() {
        Some(Path::Samples(s)) => st.samples = Some(s),
        Some(Path::Circle(o) | Path::FigureEight(o)) => st.orbit = Some(o),
        None => {}
    }
    st.csv_chosen = false;
    r.path = match kind {
        Kind::Waypoints => None,
        Kind::Circle => Some(Path::Circle(orbit.unwrap_or_default())),
        Kind::FigureEight => Some(Path::FigureEight(orbit.unwrap_or_default())),
        Kind::Csv => {
            let s = st.samples.clone();
            st.csv_chosen = s.is_none();
            s.map(Path::Samples)
        }
    };
}

/// The reference editor. `duration` is the run's length, to say when a
/// waypoint starts after the run ends. Returns true when `r` changed.
pub fn reference_ui(ui: &mut Ui, r: &mut ReferenceConfig, duration: f64) -> bool {
    let mut st: EditorState = ui.data(|d| d.get_temp(state_id())).unwrap_or_default();
    let mut changed = false;

    match ui
        .data_mut(|d| d.remove_temp::<Option<CsvReply>>(mailbox_id()))
        .flatten()
    {
        Some(CsvReply::Text(text)) => changed |= take_csv(r, &mut st, &text),
        Some(CsvReply::Failed(e)) => st.csv_message = Some(e),
        Some(CsvReply::NoDialog) => st.typed_path = Some("reference.csv".into()),
        None => {}
    }

    let kind = current_kind(r, &st);
    ui.horizontal(|ui| {
        ui.label("kind");
        for k in Kind::ALL {
            let label = ui.selectable_label(kind == k, k.name());
            if k == Kind::Csv {
                crate::ui::widgets::record(ui, "reference_kind_csv", label.rect);
            }
            if label.clicked() && k != kind {
                let before = r.clone();
                switch_kind(r, &mut st, k);
                changed |= *r != before;
            }
        }
    });

    match current_kind(r, &st) {
        Kind::Waypoints => {
            changed |= waypoints_ui(ui, r, &mut st, duration);
            changed |= shape_ui(ui, r);
        }
        Kind::Circle | Kind::FigureEight => {
            let eight = matches!(r.path, Some(Path::FigureEight(_)));
            if let Some(Path::Circle(o) | Path::FigureEight(o)) = &mut r.path {
                changed |= orbit_ui(ui, o, eight);
            }
        }
        Kind::Csv => csv_ui(ui, r, &mut st),
    }

    ui.data_mut(|d| d.insert_temp(state_id(), st));
    changed
}

/// Imports `text` into `r`, recording the outcome for the editor to show.
fn take_csv(r: &mut ReferenceConfig, st: &mut EditorState, text: &str) -> bool {
    match import_csv(r, text) {
        // The summary under the button says what was loaded.
        Ok(_) => {
            st.csv_chosen = false;
            st.samples = None;
            st.csv_message = None;
            true
        }
        Err(e) => {
            st.csv_message = Some(format!("Refused, nothing changed: {e}"));
            false
        }
    }
}

/// Why a new value of waypoint `i`'s `col` is refused, if it is.
fn refusal(wps: &[Waypoint], i: usize, col: usize, v: f64) -> Option<String> {
    if !v.is_finite() {
        return Some(format!("`{v}` is not a finite number"));
    }
    if col != 0 {
        return None;
    }
    if v < 0.0 {
        return Some("a time must not be negative".into());
    }
    if let Some(p) = i.checked_sub(1).and_then(|j| wps.get(j))
        && v <= p.t
    {
        return Some(format!(
            "times must increase: {} is not after waypoint {}'s {}",
            fmt_num(v, 3),
            i,
            fmt_num(p.t, 3)
        ));
    }
    if let Some(n) = wps.get(i + 1)
        && v >= n.t
    {
        return Some(format!(
            "times must increase: {} is not before waypoint {}'s {}",
            fmt_num(v, 3),
            i + 2,
            fmt_num(n.t, 3)
        ));
    }
    None
}

/// The waypoint table: one row per waypoint (t, x, y, z, ψ), each cell a drag
/// value that can also be typed; a row can be removed (not the last one: the
/// core needs at least one) and one added after the last.
fn waypoints_ui(ui: &mut Ui, r: &mut ReferenceConfig, st: &mut EditorState, duration: f64) -> bool {
    const COLS: [&str; 5] = ["t", "x", "y", "z", "ψ"];
    let mut changed = false;
    let mut remove = None;
    let n = r.waypoints.len();
    egui::Grid::new("reference_waypoints")
        .num_columns(7)
        .spacing([4.0, 2.0])
        .show(ui, |ui| {
            ui.label("");
            for c in COLS {
                ui.label(RichText::new(c).strong());
            }
            ui.end_row();
            for i in 0..n {
                ui.label(format!("{}", i + 1));
                for (col, name) in COLS.iter().enumerate() {
                    let w = r.waypoints[i];
                    let mut v = [w.t, w.x, w.y, w.z, w.psi][col];
                    let speed = if col == 0 { 0.1 } else { 0.01 };
                    let resp = ui
                        .add(
                            egui::DragValue::new(&mut v)
                                .speed(speed)
                                .max_decimals(3)
                                .update_while_editing(false),
                        )
                        .accessible_name(format!("waypoint {} {name}", i + 1));
                    if resp.changed() {
                        if let Some(why) = refusal(&r.waypoints, i, col, v) {
                            st.hint = Some(format!(
                                "refused {name} of waypoint {}: {why} (kept {})",
                                i + 1,
                                fmt_num([w.t, w.x, w.y, w.z, w.psi][col], 3)
                            ));
                        } else {
                            let w = &mut r.waypoints[i];
                            *[&mut w.t, &mut w.x, &mut w.y, &mut w.z, &mut w.psi][col] = v;
                            st.hint = None;
                            changed = true;
                        }
                    }
                }
                let del = ui
                    .add_enabled(n > 1, egui::Button::new("−").small())
                    .on_hover_text("remove this waypoint")
                    .on_disabled_hover_text("the reference needs at least one waypoint")
                    .accessible_name(format!("remove waypoint {}", i + 1));
                if del.clicked() {
                    remove = Some(i);
                }
                ui.end_row();
            }
        });
    if let Some(i) = remove
        && r.waypoints.len() > 1
    {
        r.waypoints.remove(i);
        st.hint = None;
        changed = true;
    }
    if ui
        .button("+ waypoint")
        .on_hover_text("add a waypoint 5 s after the last, at its pose")
        .clicked()
        && let Some(last) = r.waypoints.last().copied()
    {
        r.waypoints.push(Waypoint {
            t: last.t + 5.0,
            ..last
        });
        st.hint = None;
        changed = true;
    }
    if let Some(h) = &st.hint {
        ui.label(RichText::new(h).small().color(warn_color(ui)));
    }
    if let Some(w) = r.waypoints.iter().position(|w| w.t >= duration) {
        ui.label(
            RichText::new(format!(
                "waypoint {} starts after the run ends ({} s): it is never flown",
                w + 1,
                fmt_num(duration, 2)
            ))
            .small()
            .weak(),
        );
    }
    changed
}

/// The shape between waypoints, and how long a smooth shape takes.
fn shape_ui(ui: &mut Ui, r: &mut ReferenceConfig) -> bool {
    let before = r.shape;
    ui.horizontal(|ui| {
        ui.label("shape");
        egui::ComboBox::from_id_salt("reference_shape")
            .selected_text(before.name())
            .show_ui(ui, |ui| {
                for s in Shape::ALL {
                    ui.selectable_value(&mut r.shape, s, s.name());
                }
            })
            .response
            .accessible_name("reference shape");
    });
    let mut changed = r.shape != before;
    if r.shape != Shape::Hold {
        changed |= ui
            .add(
                NumRow::new("transition", &mut r.transition)
                    .range(0.0..=10.0)
                    .accept(0.0..=1000.0)
                    .digits(2)
                    .tip("time a smooth shape takes between waypoints, s"),
            )
            .changed();
    }
    changed
}

/// A circle's or figure-eight's centre, size, period and yaw. Radius and
/// period are typed in ranges above zero, so a value ≤ 0 is refused at the field.
fn orbit_ui(ui: &mut Ui, o: &mut Orbit, eight: bool) -> bool {
    let mut changed = false;
    let [cx, cy, cz] = &mut o.center;
    #[rustfmt::skip]
    let centre = [
        ("orbit centre x", "centre x", cx),
        ("orbit centre y", "centre y", cy),
        ("orbit centre z", "centre z", cz),
    ];
    for (name, label, value) in centre {
        let row = NumRow::new(name, value)
            .label(label)
            .range(-1.0..=2.0)
            .accept(-100.0..=100.0)
            .tip("m");
        changed |= ui.add(row).changed();
    }
    let (label, tip) = if eight {
        (
            "half-width",
            "half the figure-eight's width (its height is half that), m",
        )
    } else {
        ("radius", "m")
    };
    changed |= ui
        .add(
            NumRow::new("orbit radius", &mut o.radius)
                .label(label)
                .range(0.01..=1.0)
                .accept(0.001..=100.0)
                .tip(tip),
        )
        .changed();
    changed |= ui
        .add(
            NumRow::new("orbit period", &mut o.period)
                .label("period")
                .range(2.0..=60.0)
                .accept(0.1..=1e4)
                .digits(2)
                .tip("time for one lap, s"),
        )
        .changed();
    ui.horizontal(|ui| {
        ui.label("yaw");
        changed |= ui.radio_value(&mut o.yaw, YawMode::Hold, "held").changed();
        changed |= ui
            .radio_value(&mut o.yaw, YawMode::Follow, "follows the path")
            .changed();
    });
    if o.yaw == YawMode::Hold {
        changed |= ui
            .add(
                NumRow::new("orbit ψ", &mut o.psi)
                    .label("ψ")
                    .range(-3.2..=3.2)
                    .accept(-100.0..=100.0)
                    .tip("yaw held along the path, rad"),
            )
            .changed();
    }
    changed
}

/// The time-series reference: the import button, what is loaded, the last
/// import's outcome.
fn csv_ui(ui: &mut Ui, r: &mut ReferenceConfig, st: &mut EditorState) {
    ui.horizontal(|ui| {
        let import = ui
            .button("import CSV…")
            .on_hover_text("columns t,x,y,z,psi (optional vx,vy,vz,dpsi and ax,ay,az,ddpsi)");
        crate::ui::widgets::record(ui, "reference_import_csv", import.rect);
        if import.clicked() {
            ask(ui, CsvRequest::Pick);
        }
    });
    typed_path_ui(ui, st);
    match &r.path {
        Some(Path::Samples(s)) => {
            ui.label(samples_summary(s));
        }
        _ => {
            ui.label(
                RichText::new("No file loaded yet: the run still flies the waypoints.").weak(),
            );
        }
    }
    if let Some(msg) = &st.csv_message {
        ui.label(RichText::new(msg).small().color(warn_color(ui)));
    }
    ui.label(
        RichText::new("The link carries every sample: a CSV reference makes the link long.")
            .small()
            .weak(),
    );
}

/// The path typed by hand when no file dialog opened; "load" asks for it.
fn typed_path_ui(ui: &mut Ui, st: &mut EditorState) {
    let Some(mut path) = st.typed_path.take() else {
        return;
    };
    let mut keep = true;
    ui.horizontal(|ui| {
        ui.label("path");
        ui.add(egui::TextEdit::singleline(&mut path).desired_width(150.0))
            .accessible_name("reference CSV path");
        if ui.button("load").clicked() {
            ask(ui, CsvRequest::Read(std::path::PathBuf::from(path.trim())));
            keep = false;
        }
        if ui.button("cancel").clicked() {
            keep = false;
        }
    });
    if keep {
        st.typed_path = Some(path);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_time_between_its_neighbours_is_taken_and_others_refused() {
        let wps = ReferenceConfig::default().waypoints; // t = 0, 10, 20, 30, 40
        assert_eq!(refusal(&wps, 1, 0, 15.0), None);
        assert!(refusal(&wps, 1, 0, 20.0).is_some_and(|e| e.contains("before waypoint 3")));
        assert!(refusal(&wps, 1, 0, 0.0).is_some_and(|e| e.contains("after waypoint 1")));
        assert!(refusal(&wps, 0, 0, -1.0).is_some());
        assert!(refusal(&wps, 1, 1, f64::NAN).is_some());
        assert_eq!(refusal(&wps, 1, 1, -3.0), None);
    }

    #[test]
    fn switching_kinds_and_back_keeps_the_orbit() {
        let mut r = ReferenceConfig::default();
        let mut st = EditorState::default();
        switch_kind(&mut r, &mut st, Kind::Circle);
        if let Some(Path::Circle(o)) = &mut r.path {
            o.radius = 0.3;
        }
        switch_kind(&mut r, &mut st, Kind::Waypoints);
        assert_eq!(r.path, None);
        switch_kind(&mut r, &mut st, Kind::FigureEight);
        assert!(matches!(r.path, Some(Path::FigureEight(o)) if o.radius == 0.3));
        // CSV with nothing loaded keeps the reference as it is flown.
        switch_kind(&mut r, &mut st, Kind::Csv);
        assert_eq!(r.path, None);
        assert_eq!(current_kind(&r, &st), Kind::Csv);
    }
}
