//! The "Reproduce the paper" button (in the menu bar) and its window: the
//! build's stage on the studies' progress bar, Cancel, the overwrite question
//! for a folder with something in it, a typed folder when no dialog opens,
//! and where the report went with the verdicts.

use super::progress::fraction_bar;
use crate::study::reproduce::{Built, Outcome, Reproduce};
use egui::{Color32, RichText, Ui};

use crate::ui::action::ReportAction as Action;

/// The menu bar's button.
pub fn button(ui: &mut Ui, r: &Reproduce) -> Option<Action> {
    let label = if r.running() {
        format!("Reproducing the paper… {:.0} %", 100.0 * r.fraction)
    } else {
        "Reproduce the paper…".to_string()
    };
    let hover = if cfg!(target_arch = "wasm32") {
        "Build the paper's report (what `sosmc reproduce` writes) in a web worker and download report.html"
    } else {
        "Build the paper's report (what `sosmc reproduce` writes) into a folder: report.html, report.md and the figures"
    };
    let resp = ui.button(label).on_hover_text(hover);
    crate::ui::widgets::record(ui, "reproduce_button", resp.rect);
    // While a build runs the button only shows its window again (it may have been closed).
    resp.clicked().then_some(if r.running() {
        Action::Show
    } else {
        Action::Start
    })
}

/// The report's window, while open. Returns what was asked for.
pub fn window(ctx: &egui::Context, r: &mut Reproduce) -> Vec<Action> {
    let mut actions = Vec::new();
    if !r.open {
        return actions;
    }
    let mut open = true;
    egui::Window::new("Reproduce the paper")
        .open(&mut open)
        .collapsible(false)
        .resizable(false)
        .default_width(460.0)
        .anchor(egui::Align2::CENTER_TOP, [0.0, 80.0])
        .show(ctx, |ui| body(ui, r, &mut actions));
    if !open {
        // Closing the window does not stop a build: the button's label keeps its progress.
        r.open = false;
    }
    actions
}

/// The window's text, then what the build's state asks for: its progress,
/// the overwrite question, a typed folder, or its outcome.
fn body(ui: &mut Ui, r: &mut Reproduce, actions: &mut Vec<Action>) {
    ui.set_max_width(460.0);
    let what = if cfg!(target_arch = "wasm32") {
        "The report `sosmc reproduce` writes, built here in the browser (in web workers) and \
         offered as a download (one HTML page with its figures inline)."
    } else {
        "The report `sosmc reproduce` writes, built on every core into a folder you choose \
         (report.html with its figures inline, report.md and the SVG figures)."
    };
    ui.label(what);
    ui.label(
        RichText::new(
            "Every preset on the paper's scenario, the lab's options, the PID baseline, the \
             optimiser and a Monte Carlo robustness set, with a verdict on each claim.",
        )
        .weak(),
    );
    ui.separator();
    if let Some(note) = &r.note {
        ui.label(RichText::new(note).color(ui.visuals().warn_fg_color));
    }
    if r.running() {
        running_ui(ui, r, actions);
    } else if let Some(dir) = r.confirm.clone() {
        confirm_ui(ui, r, dir, actions);
    } else if let Some(path) = r.typed.take() {
        typed_ui(ui, r, path, actions);
    } else {
        outcome_ui(ui, r, actions);
    }
}

/// The stage on the progress bar, the runs flown, Cancel.
fn running_ui(ui: &mut Ui, r: &Reproduce, actions: &mut Vec<Action>) {
    let text = format!("{:.0} % · {}", 100.0 * r.fraction, r.stage);
    fraction_bar(ui, r.fraction as f32, text, "reproduce_progress");
    ui.label(
        RichText::new(format!(
            "{} runs flown · {:.1} s · on {}",
            r.runs,
            r.elapsed(),
            r.backend().label()
        ))
        .weak(),
    );
    let c = ui.button("Cancel");
    crate::ui::widgets::record(ui, "reproduce_cancel", c.rect);
    if c.clicked() {
        actions.push(Action::Cancel);
    }
}

/// A folder with something in it: replace its contents, choose another, or cancel.
fn confirm_ui(ui: &mut Ui, r: &mut Reproduce, dir: std::path::PathBuf, actions: &mut Vec<Action>) {
    ui.label(
        RichText::new(format!(
            "{} is not empty. Replace its contents with the report?",
            dir.display()
        ))
        .color(ui.visuals().warn_fg_color),
    );
    ui.horizontal(|ui| {
        if ui.button("Replace its contents").clicked() {
            actions.push(Action::StartIn(dir.clone(), true));
        }
        if ui.button("Choose another folder…").clicked() {
            r.confirm = None;
            actions.push(Action::Start);
        }
        if ui.button("Cancel").clicked() {
            r.confirm = None;
        }
    });
}

/// No folder dialog opened: the folder typed by hand (kept in `r` until used or cancelled).
fn typed_ui(ui: &mut Ui, r: &mut Reproduce, mut path: String, actions: &mut Vec<Action>) {
    ui.label("No folder dialog could open (or it was cancelled): type a folder.");
    let resp = ui.add(egui::TextEdit::singleline(&mut path).desired_width(420.0));
    let enter = resp.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
    let mut keep = true;
    ui.horizontal(|ui| {
        if ui.button("Build the report there").clicked() || enter {
            actions.push(Action::StartIn(
                std::path::PathBuf::from(path.trim()),
                false,
            ));
            keep = false;
        }
        if ui.button("Cancel").clicked() {
            keep = false;
        }
    });
    if keep {
        r.typed = Some(path);
    }
}

/// Where the last build went with the claims' verdicts, or why there is none.
fn outcome_ui(ui: &mut Ui, r: &Reproduce, actions: &mut Vec<Action>) {
    match &r.outcome {
        Some(Outcome::Built(b)) => {
            built_ui(ui, r, b, actions);
        }
        Some(Outcome::Failed(e)) => {
            ui.label(
                RichText::new(format!("Not built: {e}")).color(Color32::from_rgb(220, 60, 60)),
            );
            start_button(ui, actions);
        }
        Some(Outcome::Cancelled) => {
            ui.label("Cancelled: nothing was written.");
            start_button(ui, actions);
        }
        None => start_button(ui, actions),
    }
}

/// A built report: where it went, the claims, download or build again.
fn built_ui(ui: &mut Ui, r: &Reproduce, b: &Built, actions: &mut Vec<Action>) {
    let done = if cfg!(target_arch = "wasm32") {
        format!(
            "Built in {:.1} s and offered as a download: {} ({:.1} MB, {} figures inline).",
            b.seconds,
            b.place,
            b.html_bytes as f64 / 1e6,
            b.figures
        )
    } else {
        format!(
            "Built in {:.1} s and written to {}: report.html, report.md and {} figures.",
            b.seconds, b.place, b.figures
        )
    };
    ui.label(RichText::new(done).strong());
    ui.label(RichText::new("The paper's claims:").strong());
    for c in &b.claims {
        ui.label(format!("• {c}"));
    }
    ui.horizontal(|ui| {
        if cfg!(target_arch = "wasm32") && r.has_html() && ui.button("Download again").clicked() {
            actions.push(Action::DownloadAgain);
        }
        if ui.button("Build again…").clicked() {
            actions.push(Action::Start);
        }
    });
}

fn start_button(ui: &mut Ui, actions: &mut Vec<Action>) {
    let label = if cfg!(target_arch = "wasm32") {
        "Build and download"
    } else {
        "Choose a folder and build…"
    };
    let b = ui.button(label);
    crate::ui::widgets::record(ui, "reproduce_start", b.rect);
    if b.clicked() {
        actions.push(Action::Start);
    }
}
