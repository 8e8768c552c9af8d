//! The eframe app: the lab, playback and view state, and the frame layout.
//!
//! Every frame: draw the panels, apply what the user edited (re-running the
//! controller it touches, synchronously), and time the frame for the status
//! line. Changes from outside the frame (the browser hook, uploads) are applied
//! between frames through the same methods ([`SosmcApp::apply_change`],
//! [`SosmcApp::import_text`]).
//!
//! The actions it applies are defined beside the UI that returns them
//! ([`crate::ui::action`]), so that the UI never imports the app.

mod hook_change;

use crate::model::files::FileAction;
use crate::model::lab::{Lab, Side};
use crate::model::playback::Playback;
use crate::study::optimise::Optimiser;
use crate::study::reproduce::Reproduce;
use crate::study::sweep::SweepStudy;
use crate::study::{CentreTab, Robustness, Study};
use crate::ui::action::{Action, Edit, ReportAction, StudyAction, SweepAction};
use crate::ui::panels::banner::{self, UnreadLink};
use crate::ui::panels::controls::controls_ui;
use crate::ui::panels::plots::{PlotTab, plots_ui};
use crate::ui::panels::{metrics::metrics_ui, splane::splane_ui, timeline::timeline_ui};
use crate::ui::study::reproduce_ui;
use crate::ui::study::robustness::{robustness_ui, viewing_banner_ui};
use crate::ui::study::sweep_ui::sweep_ui;
use crate::view3d::View3d;
use crate::view3d::scene::SceneCache;
use egui::{Align, Layout, RichText, ScrollArea, Ui};
use serde_json::{Value, json};
use sosmc::Scenario;
use web_time::Instant;

/// The longest wall-time step playback takes in one frame, s.
const MAX_PLAYBACK_STEP: f64 = 1.0;

/// A path typed by hand when no file dialog is available.
#[derive(Clone, Debug)]
pub struct PathPrompt {
    pub action: FileAction,
    pub path: String,
}

pub struct SosmcApp {
    pub lab: Lab,
    /// The controller the pole and gain editors act on.
    pub editing: Side,
    pub playback: Playback,
    pub plot_tab: PlotTab,
    /// What the centre shows: the 3D view and plots, or a study.
    pub centre_tab: CentreTab,
    /// The Robustness study (it keeps running whatever tab is shown).
    pub study: Robustness,
    /// The Sweep tab's pole grid (it keeps running whatever tab is shown).
    pub sweep: SweepStudy,
    /// The optimiser of B's poles (its path shows on the s-plane).
    pub optimiser: Optimiser,
    /// The two questions of "optimum" (the Sweep tab, under the optimiser).
    pub questions: crate::study::questions::Questions,
    /// "Reproduce the paper" (the menu bar's button and its window).
    pub reproduce: Reproduce,
    pub dark: bool,
    /// A message for the user, and whether it reports an error.
    pub notice: Option<(String, bool)>,
    /// What of the link the lab was opened with could not be read, until dismissed.
    pub unread_link: Option<UnreadLink>,
    pub prompt: Option<PathPrompt>,
    view3d: View3d,
    scene: SceneCache,
    /// Time to build the previous frame (including any re-run), ms.
    pub frame_ms: f64,
    /// Wall time between the last two frames, ms (slow renderers show here, not in `frame_ms`).
    pub frame_interval_ms: f64,
    /// Frames per second over the recent frames (from a moving average of the intervals).
    pub fps: f64,
    /// When the last frame started: playback advances by wall time, not by egui's dt.
    last_frame: Option<Instant>,
    /// Wall seconds since the previous frame.
    wall_dt: f64,
    /// Whether playback was running in the previous frame (the idle gap before
    /// the first frame of a play is not played through).
    playing_last_frame: bool,
    pub frames: u64,
    /// Where the named widgets were drawn in the last frame (the browser hook publishes these).
    pub widgets: crate::ui::widgets::WidgetRects,
}

impl SosmcApp {
    /// The paper's comparison (or, on the web, the experiment in the URL hash).
    pub fn new(cc: &eframe::CreationContext<'_>) -> Self {
        let dark = cc.egui_ctx.theme() == egui::Theme::Dark;
        #[allow(unused_mut)]
        let mut app = Self {
            lab: Lab::default(),
            editing: Side::B,
            playback: Playback::default(),
            plot_tab: PlotTab::default(),
            centre_tab: CentreTab::default(),
            study: Robustness::default(),
            sweep: SweepStudy::default(),
            optimiser: Optimiser::default(),
            questions: Default::default(),
            reproduce: Reproduce::default(),
            dark,
            notice: None,
            unread_link: None,
            prompt: None,
            view3d: View3d::new(cc),
            scene: SceneCache::default(),
            frame_ms: 0.0,
            frame_interval_ms: 0.0,
            fps: 0.0,
            last_frame: None,
            wall_dt: 0.0,
            playing_last_frame: false,
            frames: 0,
            widgets: Default::default(),
        };
        // Natively there is no address bar: its hash is "", which changes nothing.
        app.restore_from_hash(&crate::platform::location_hash());
        app
    }

    /// Opens the experiment of a link's hash (with or without `#`): whatever of
    /// it can be read, the defaults for the rest, and a banner naming what
    /// could not be read. An unreadable link leaves the lab as it is.
    pub fn restore_from_hash(&mut self, hash: &str) {
        if hash.trim_start_matches('#').is_empty() {
            return;
        }
        match crate::model::hash::decode(hash) {
            Ok(r) => {
                // The link's scenarios are the new nominal ones.
                self.study.viewing = None;
                let [a, b] = r.scenarios;
                self.lab = Lab::with_firmware(a, b, r.firmware);
                self.unread_link = (!r.problems.is_empty()).then_some(UnreadLink {
                    partly_read: true,
                    problems: r.problems,
                });
            }
            Err(e) => {
                self.unread_link = Some(UnreadLink {
                    partly_read: false,
                    problems: vec![e],
                });
            }
        }
    }

    /// Applies one edit from the panels. An invalid scenario changes nothing.
    pub fn apply_edit(&mut self, e: Edit) {
        match e {
            Edit::Preset(side, p) => {
                self.lab.set_preset(side, p);
            }
            Edit::Kind(side, kind) => {
                self.lab.set_kind(side, kind);
            }
            Edit::FirmwareSosmc(side) => {
                if let Err(err) = self.lab.set_firmware_sosmc(side) {
                    self.notice = Some((format!("Refused: {err}"), true));
                }
            }
            Edit::Set(side, sc) => {
                if let Err(err) = self.lab.set(side, *sc) {
                    self.notice = Some((format!("Refused: {err}"), true));
                }
            }
        }
    }

    /// Applies a `{"a"|"b"|"both": merge patch}` change (the browser hook's
    /// `set`): parsed once, checked whole, then stored and re-run. Returns the
    /// sides re-run; a refused change changes nothing and says why.
    pub fn apply_change(&mut self, change: &str) -> Result<Vec<Side>, String> {
        let pair = crate::model::patch::propose_on(
            self.lab.scenario(Side::A),
            self.lab.scenario(Side::B),
            change,
        )?;
        Ok(self.lab.commit(pair))
    }

    /// The browser hook's `set(json)` answer: `{"ok": true, "rerun": ["b"]}`
    /// or `{"ok": false, "error": "…"}`. A `"study"` member beside (or instead
    /// of) `a`/`b`/`both` is a study command ([`crate::study::hook::Command`]),
    /// applied after the scenario change; a refused part changes nothing.
    pub fn hook_set(&mut self, change: &str) -> Value {
        match self.hook_change(change) {
            Ok(v) => v,
            Err(e) => json!({"ok": false, "error": e}),
        }
    }

    /// Applies what the Sweep tab asked for.
    pub fn sweep_action(&mut self, a: SweepAction) {
        let r = match a {
            SweepAction::Run => self.sweep.start(&self.lab).map(|_| ()),
            SweepAction::Cancel => {
                self.sweep.cancel();
                Ok(())
            }
            SweepAction::Pick(k) => self.sweep.pick(&mut self.lab, k),
            SweepAction::Optimise => self.optimiser.start(&self.lab, false),
            SweepAction::Stop => {
                self.optimiser.stop();
                Ok(())
            }
            SweepAction::Apply => self.optimiser.apply(&mut self.lab),
            SweepAction::Ask(q) => {
                let cost = self.optimiser.settings.weights.cost();
                self.questions.start(q, &self.lab, cost, false)
            }
            SweepAction::StopQuestion => {
                self.questions.stop();
                Ok(())
            }
            SweepAction::ApplyAnswer(side) => self.questions.apply(&mut self.lab, side),
        };
        if let Err(e) = r {
            self.notice = Some((format!("Refused: {e}"), true));
        }
    }

    /// Applies what the report's button or window asked for.
    pub fn reproduce_action(&mut self, a: ReportAction) {
        match a {
            ReportAction::Start => {
                if let Err(e) = self.reproduce.start_here() {
                    self.notice = Some((format!("The report cannot start: {e}"), true));
                }
            }
            // The browser has no folders: its window never asks for one.
            ReportAction::StartIn(dir, force) => self.reproduce.start_or_report(&dir, force),
            ReportAction::Cancel => self.reproduce.cancel(),
            ReportAction::Show => self.reproduce.open = true,
            // Natively the report is a folder: its window offers no download.
            ReportAction::DownloadAgain => {
                if let Err(e) = self.reproduce.download_again() {
                    self.notice = Some((format!("Download failed: {e}"), true));
                }
            }
        }
    }

    /// Applies what the Robustness view or its banner asked for.
    pub fn study_action(&mut self, a: StudyAction) {
        match a {
            StudyAction::Run => {
                if let Err(e) = self.study.start(&self.lab) {
                    self.notice = Some((format!("The study cannot run: {e}"), true));
                }
            }
            StudyAction::Cancel => self.study.cancel(),
            StudyAction::Load(k) => match self.study.load(&mut self.lab, k) {
                Ok(()) => self.centre_tab = CentreTab::View3d,
                Err(e) => self.notice = Some((format!("Run {k} cannot be shown: {e}"), true)),
            },
            StudyAction::Back => self.study.back_to_nominal(&mut self.lab),
            StudyAction::Tab(t) => self.centre_tab = t,
        }
    }

    /// The browser hook's `state()` answer: the last frame's figures and widget
    /// rectangles (moved by `offset`, the canvas's position in the page, CSS
    /// px), and both runs with their parameters and the URL hash.
    pub fn hook_state(&self, offset: (f64, f64)) -> Value {
        let lab = &self.lab;
        let widgets: serde_json::Map<String, Value> = self
            .widgets
            .0
            .iter()
            .map(|(name, r)| {
                let (x, y) = (f64::from(r.min.x) + offset.0, f64::from(r.min.y) + offset.1);
                let (w, h) = (f64::from(r.width()), f64::from(r.height()));
                // {x, y, w, h} is the documented form; `rect` ([x0, y0, x1, y1], the
                // form first asked for) is kept for one release.
                let rect = json!({"x": x, "y": y, "w": w, "h": h, "rect": [x, y, x + w, y + h]});
                ((*name).to_string(), rect)
            })
            .collect();
        let per_side = |f: &dyn Fn(Side) -> Value| json!({"a": f(Side::A), "b": f(Side::B)});
        json!({
            "ready": self.frames > 0,
            "frames": self.frames,
            "frame_ms": self.frame_ms,
            "frame_interval_ms": self.frame_interval_ms,
            "fps": self.fps,
            "editing": self.editing.key(),
            "playback": {"t": self.playback.t, "playing": self.playback.playing},
            "widgets": widgets,
            "sim_ms": lab.last_sim_ms,
            "sim_ms_a": lab.run(Side::A).map_or(0.0, |r| r.sim_ms),
            "sim_ms_b": lab.run(Side::B).map_or(0.0, |r| r.sim_ms),
            "diverged": per_side(&|s| json!(lab.result(s).is_none_or(|r| r.outcome.is_diverged()))),
            "outcome": per_side(&|s| json!(lab.result(s).map(|r| &r.outcome))),
            "metrics": per_side(&|s| json!(lab.result(s).map(|r| &r.metrics))),
            "params": per_side(&|s| json!(lab.scenario(s))),
            "presets": per_side(&|s| json!(lab.preset(s).map(|p| p.name()))),
            "firmware": per_side(&|s| json!(lab.firmware(s))),
            "unread_link": self.unread_link.as_ref().map(|u| json!({
                "partly_read": u.partly_read,
                "problems": u.problems,
            })),
            "hash": crate::model::hash::encode(lab),
            // The status line's message (an import's outcome, "Link copied."):
            // what the user was told, for the browser tests to read.
            "notice": self.notice.as_ref().map(|(text, error)| json!({"text": text, "error": error})),
            "version": lab.version,
            "study": crate::study::hook::state(&self.study, &self.sweep, &self.optimiser, &self.questions, &self.reproduce, self.centre_tab, lab),
        })
    }

    /// Imports a scenario file's text into a side. A file that does not parse
    /// shows the core's error (field and line) and changes nothing.
    pub fn import_text(&mut self, side: Side, text: &str) {
        match Scenario::from_json(text) {
            Ok(sc) => match self.lab.set(side, sc) {
                Ok(_) => {
                    self.notice =
                        Some((format!("Imported a scenario into {}.", side.name()), false))
                }
                Err(e) => self.notice = Some((format!("Import refused: {e}"), true)),
            },
            Err(e) => self.notice = Some((format!("Import failed, nothing changed: {e}"), true)),
        }
    }

    /// The text a file action writes, or why there is none (a side without a
    /// result, a design a firmware export refuses).
    pub fn export_text(&self, action: FileAction) -> Result<String, String> {
        match action {
            FileAction::ExportScenario(s) => Ok(self.lab.scenario(s).to_json_pretty()),
            FileAction::ExportCsv(s) => self
                .lab
                .result(s)
                .map(crate::model::csv::trajectory_csv)
                .ok_or_else(|| "Nothing to export: that run has no result.".to_string()),
            FileAction::ExportFirmware(s, f) => {
                crate::model::firmware::export_text(self.lab.scenario(s), s, f)
                    .map_err(|e| format!("Export for firmware refused: {e}"))
            }
            FileAction::Import(_) => Err("an import writes nothing".into()),
        }
    }

    /// Starts a file action: native dialog (or the typed-path prompt), browser
    /// download/upload. An export that cannot be written says why before any
    /// dialog opens.
    fn file_action(&mut self, ctx: &egui::Context, action: FileAction) {
        let text = if action.is_import() {
            None
        } else {
            match self.export_text(action) {
                Ok(t) => Some(t),
                Err(e) => {
                    self.notice = Some((e, true));
                    return;
                }
            }
        };
        if crate::platform::PATHS {
            // Natively the dialog, or a typed path when none opens; the
            // text is made again for the path chosen.
            match crate::platform::dialog_path(action) {
                Some(path) => self.file_action_at(action, &path),
                None => {
                    self.prompt = Some(PathPrompt {
                        action,
                        path: action.default_name(),
                    });
                }
            }
            return;
        }
        match (action, text) {
            (FileAction::Import(side), _) => crate::platform::upload(
                ctx,
                ".json,application/json",
                crate::platform::Upload::Scenario(side),
            ),
            (_, Some(text)) => {
                let name = action.default_name();
                match crate::platform::download(&name, action.mime(), &text) {
                    Ok(()) => {
                        if matches!(action, FileAction::ExportFirmware(..)) {
                            self.notice = Some((format!("Downloaded {name}."), false));
                        }
                    }
                    Err(e) => self.notice = Some((format!("Download failed: {e}"), true)),
                }
            }
            (_, None) => {}
        }
    }

    /// Performs a file action on a path (natively: the browser has none).
    pub fn file_action_at(&mut self, action: FileAction, path: &std::path::Path) {
        if let FileAction::Import(side) = action {
            match crate::platform::read_text(path) {
                Ok(text) => self.import_text(side, &text),
                Err(e) => self.notice = Some((e, true)),
            }
            return;
        }
        let text = match self.export_text(action) {
            Ok(t) => t,
            Err(e) => {
                self.notice = Some((e, true));
                return;
            }
        };
        self.notice = Some(match crate::platform::write_text(path, &text) {
            Ok(()) => (format!("Wrote {}.", path.display()), false),
            Err(e) => (e, true),
        });
    }

    /// The typed-path prompt (natively, when no file dialog opened); OK asks
    /// for the file action at that path.
    fn prompt_ui(&mut self, ctx: &egui::Context, actions: &mut Vec<Action>) {
        let Some(mut p) = self.prompt.take() else {
            return;
        };
        let mut keep = true;
        let mut go = false;
        egui::Window::new(p.action.title())
            .collapsible(false)
            .resizable(false)
            .anchor(egui::Align2::CENTER_CENTER, [0.0, 0.0])
            .show(ctx, |ui| {
                ui.label("No file dialog could open (or it was cancelled): type a path.");
                let r = ui.add(egui::TextEdit::singleline(&mut p.path).desired_width(320.0));
                let enter = r.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
                ui.horizontal(|ui| {
                    go = ui.button("OK").clicked() || enter;
                    if ui.button("Cancel").clicked() {
                        keep = false;
                    }
                });
            });
        if go {
            actions.push(Action::FileAt(
                p.action,
                std::path::PathBuf::from(p.path.trim()),
            ));
            keep = false;
        }
        if keep {
            self.prompt = Some(p);
        }
    }

    /// The menu bar: the File menu, theme, 3D view reset, the report's
    /// button and the timing line. It reads the app and returns actions.
    fn menu_ui(&self, ui: &mut Ui, actions: &mut Vec<Action>) {
        egui::MenuBar::new().ui(ui, |ui| {
            let file = ui.menu_button("File", |ui| {
                if let Some(a) = file_menu_ui(ui) {
                    ui.close();
                    actions.push(a);
                }
            });
            crate::ui::widgets::record(ui, "menu_file", file.response.rect);
            let theme = if self.dark { "light theme" } else { "dark theme" };
            if ui.button(theme).on_hover_text("switch theme").clicked() {
                actions.push(Action::ToggleTheme);
            }
            if ui.button("reset 3D view").clicked() {
                actions.push(Action::ResetView);
            }
            if let Some(a) = reproduce_ui::button(ui, &self.reproduce) {
                actions.push(Action::Report(a));
            }
            ui.label(RichText::new("SOSMC lab: A vs B on the same quadrotor").weak());
            ui.with_layout(Layout::right_to_left(Align::Center), |ui| {
                let ms = |s: Side| self.lab.run(s).map_or(f64::NAN, |r| r.sim_ms);
                ui.label(
                    RichText::new(format!(
                        "sim {:.1} ms · frame {:.1} ms · {:.0} fps",
                        self.lab.last_sim_ms, self.frame_ms, self.fps
                    ))
                    .monospace(),
                )
                .on_hover_text(format!(
                    "last simulation run {:.2} ms (A {:.2} ms, B {:.2} ms); time to build the previous frame {:.2} ms; wall time between the last two frames {:.1} ms",
                    self.lab.last_sim_ms,
                    ms(Side::A),
                    ms(Side::B),
                    self.frame_ms,
                    self.frame_interval_ms
                ));
            });
        });
    }

    /// The frame's logic step, before any layout: playback advances by wall
    /// time, and every study (they run whatever tab is shown) takes what its
    /// background work did, asking for the next frame while it runs.
    pub fn logic(&mut self, ctx: &egui::Context) {
        let duration = self.lab.scenario(Side::A).duration;
        // Wall time since the last frame, so ×1 is real time however slow the
        // renderer; a gap over MAX_PLAYBACK_STEP (a hidden tab, a stall) is not
        // played through, nor is the idle time before the first frame of a play.
        let dt = if self.playing_last_frame {
            self.wall_dt.min(MAX_PLAYBACK_STEP)
        } else {
            0.0
        };
        self.playback.advance(dt, duration);
        self.playing_last_frame = self.playback.playing;
        if self.playback.playing {
            ctx.request_repaint();
        }
        // Files read in the browser since the last frame.
        for (what, text) in crate::platform::take_uploads() {
            match what {
                crate::platform::Upload::Scenario(side) => self.import_text(side, &text),
                crate::platform::Upload::ReferenceCsv => {
                    crate::ui::panels::reference::offer_csv(ctx, text);
                }
            }
        }
        let studies: [&mut dyn Study; 5] = [
            &mut self.study,
            &mut self.sweep,
            &mut self.optimiser,
            &mut self.questions,
            &mut self.reproduce,
        ];
        for s in studies {
            if s.tick() {
                match s.repaint_after() {
                    Some(d) => ctx.request_repaint_after(d),
                    None => ctx.request_repaint(),
                }
            }
        }
    }

    /// The whole UI, one frame: the panels read the lab and return actions,
    /// applied after the layout ([`SosmcApp::apply`]).
    pub fn lab_ui(&mut self, ui: &mut Ui) {
        let ctx = ui.ctx().clone();
        ctx.set_theme(if self.dark {
            egui::Theme::Dark
        } else {
            egui::Theme::Light
        });
        let duration = self.lab.scenario(Side::A).duration;
        let mut actions = Vec::new();
        egui::Panel::top("sosmc_menu").show(ui, |ui| self.menu_ui(ui, &mut actions));
        egui::Panel::bottom("sosmc_timeline").show(ui, |ui| {
            timeline_ui(ui, &mut self.playback, duration);
        });
        egui::Panel::left("sosmc_controls")
            .resizable(true)
            .default_size(370.0)
            .min_size(300.0)
            .show(ui, |ui| {
                ScrollArea::vertical().show(ui, |ui| {
                    let edits = controls_ui(ui, &self.lab, &mut self.editing);
                    actions.extend(edits.into_iter().map(Action::Edit));
                });
            });
        egui::Panel::right("sosmc_results")
            .resizable(true)
            .default_size(310.0)
            .min_size(260.0)
            .show(ui, |ui| self.results_ui(ui, &mut actions));
        egui::CentralPanel::default().show(ui, |ui| self.centre_ui(ui, &mut actions));
        self.prompt_ui(&ctx, &mut actions);
        if let Some(r) = crate::ui::panels::reference::take_request(&ctx) {
            actions.push(Action::ReferenceCsv(r));
        }
        actions.extend(
            reproduce_ui::window(&ctx, &mut self.reproduce)
                .into_iter()
                .map(Action::Report),
        );
        if !actions.is_empty() {
            // What they change shows in the next frame.
            ctx.request_repaint();
        }
        for a in actions {
            self.apply(&ctx, a);
        }
    }

    /// The right panel: the metrics table and the s-plane of the edited side
    /// (dragging a pole is an edit).
    fn results_ui(&self, ui: &mut Ui, actions: &mut Vec<Action>) {
        let splane_h = (ui.available_height() * 0.36).clamp(170.0, 320.0);
        let margins_h = if crate::ui::panels::margins::is_open(ui) {
            crate::ui::panels::margins::OPEN_HEIGHT
        } else {
            24.0
        };
        ui.label(RichText::new("Metrics").strong());
        let r = ScrollArea::vertical()
            .id_salt("metrics_scroll")
            // Room below for the s-plane, its lines of realised poles and the margins.
            .max_height(ui.available_height() - splane_h - margins_h - 30.0)
            .show(ui, |ui| metrics_ui(ui, &self.lab));
        crate::ui::widgets::record(ui, "metrics", r.inner_rect);
        ui.separator();
        let side = self.editing;
        let title = match self.lab.kind(side) {
            sosmc::ControllerKind::Sosmc => {
                format!("s-plane (drag {}'s poles)", side.name())
            }
            kind => format!(
                "s-plane ({} flies the {}: realised poles only)",
                side.name(),
                crate::model::lab::kind_label(kind)
            ),
        };
        ui.label(RichText::new(title).strong());
        let mut pl = self.lab.scenario(side).controller.placement;
        let search = (!self.optimiser.path.is_empty()).then_some(&self.optimiser.path[..]);
        if splane_ui(ui, &self.lab, side, &mut pl, splane_h, search) {
            let mut sc = self.lab.scenario(side).clone();
            sc.controller.placement = pl;
            actions.push(Action::Edit(Edit::Set(side, Box::new(sc))));
        }
        crate::ui::panels::margins::margins_ui(ui, &self.lab);
    }

    /// The centre: the tabs, the banners, then the tab shown (the 3D view
    /// with its plots, or a study's view).
    fn centre_ui(&mut self, ui: &mut Ui, actions: &mut Vec<Action>) {
        self.tabs_ui(ui);
        banner::unread_link_ui(ui, &mut self.unread_link);
        banner::notice_ui(ui, &mut self.notice);
        match self.centre_tab {
            CentreTab::Robustness => {
                let asked = robustness_ui(ui, &mut self.study, &self.lab);
                actions.extend(asked.into_iter().map(Action::Study));
            }
            CentreTab::Sweep => {
                let asked = sweep_ui(
                    ui,
                    &mut self.sweep,
                    &mut self.optimiser,
                    &mut self.questions,
                    &self.lab,
                );
                actions.extend(asked.into_iter().map(Action::Sweep));
            }
            CentreTab::View3d => {
                let asked = viewing_banner_ui(ui, &self.study, &self.lab);
                actions.extend(asked.into_iter().map(Action::Study));
                self.view3d_ui(ui);
            }
        }
    }

    /// The 3D view and, below it, the time plots.
    fn view3d_ui(&mut self, ui: &mut Ui) {
        banner::banner_ui(ui, &self.lab);
        let h = (ui.available_height() * 0.45).max(120.0);
        let t = self.playback.t;
        let scene = self.scene.scene(&self.lab, t, self.dark);
        let r = ui
            .allocate_ui(egui::vec2(ui.available_width(), h), |ui| {
                self.view3d.ui(ui, &scene)
            })
            .inner;
        crate::ui::widgets::record(ui, "canvas3d", r.rect);
        let r = plots_ui(ui, &self.lab, t, &mut self.plot_tab);
        crate::ui::widgets::record(ui, "plots", r.rect);
    }

    /// Does what the reference editor asked for: natively the dialog and the
    /// read, in the browser the file picker (a typed path never shows
    /// there); the answer goes back to the editor (a file's text on a later
    /// frame in the browser).
    fn reference_csv(&mut self, ctx: &egui::Context, r: crate::ui::panels::reference::CsvRequest) {
        use crate::ui::panels::reference::{CsvReply, CsvRequest, offer_reply};
        if !crate::platform::PATHS {
            if r == CsvRequest::Pick {
                crate::platform::upload(
                    ctx,
                    ".csv,text/csv,text/plain",
                    crate::platform::Upload::ReferenceCsv,
                );
            }
            return;
        }
        let path = match r {
            CsvRequest::Pick => {
                crate::platform::open_path("Import reference (CSV t,x,y,z,psi)", "CSV", "csv")
            }
            CsvRequest::Read(p) => Some(p),
        };
        let reply = match path {
            Some(p) => match crate::platform::read_text(&p) {
                Ok(text) => CsvReply::Text(text),
                Err(e) => CsvReply::Failed(e),
            },
            None => CsvReply::NoDialog,
        };
        offer_reply(ctx, reply);
    }

    /// Applies one action: the one place the panels' requests change the lab.
    pub fn apply(&mut self, ctx: &egui::Context, a: Action) {
        match a {
            Action::Edit(e) => self.apply_edit(e),
            Action::Study(a) => self.study_action(a),
            Action::Sweep(a) => self.sweep_action(a),
            Action::Report(a) => self.reproduce_action(a),
            Action::File(a) => self.file_action(ctx, a),
            // The browser has no typed paths: its prompt never shows.
            Action::FileAt(a, path) => self.file_action_at(a, &path),
            Action::ReferenceCsv(r) => self.reference_csv(ctx, r),
            Action::ResetLab => {
                self.lab = Lab::default();
                self.study.viewing = None;
                self.playback = Playback::default();
                self.unread_link = None;
            }
            Action::CopyLink => {
                if crate::platform::ADDRESS_BAR {
                    ctx.copy_text(crate::platform::page_url_with_hash(
                        &crate::model::hash::encode(&self.lab),
                    ));
                }
                self.notice = Some(("Link copied.".into(), false));
            }
            Action::ToggleTheme => self.dark = !self.dark,
            Action::ResetView => self.view3d.reset_view(),
        }
        let _ = ctx;
    }

    /// The tab strip at the top of the centre, with a study's progress
    /// beside its tab while it runs.
    fn tabs_ui(&mut self, ui: &mut Ui) {
        ui.horizontal(|ui| {
            for tab in CentreTab::ALL {
                let r = ui.selectable_value(
                    &mut self.centre_tab,
                    tab,
                    RichText::new(tab.label()).strong(),
                );
                let name = match tab {
                    CentreTab::View3d => "tab_view3d",
                    CentreTab::Robustness => "tab_robustness",
                    CentreTab::Sweep => "tab_sweep",
                };
                crate::ui::widgets::record(ui, name, r.rect);
            }
            if self.reproduce.running() {
                ui.label(
                    RichText::new(format!(
                        "building the report: {:.0} %",
                        100.0 * self.reproduce.fraction
                    ))
                    .weak(),
                );
            } else if self.study.running() {
                let r = &self.study.runner;
                ui.label(
                    RichText::new(format!("study running: {} / {}", r.done(), r.total())).weak(),
                );
            } else if self.sweep.running() {
                let r = &self.sweep.runner;
                ui.label(
                    RichText::new(format!("sweep running: {} / {}", r.done(), r.total())).weak(),
                );
            } else if self.optimiser.running() {
                ui.label(
                    RichText::new(format!(
                        "optimising: {} evaluations",
                        self.optimiser.path.len()
                    ))
                    .weak(),
                );
            } else if self.questions.running() {
                let (n, max) = self.questions.progress();
                ui.label(RichText::new(format!("answering: {n} / at most {max} flights")).weak());
            } else if self.study.viewing.is_some() && self.centre_tab == CentreTab::Robustness {
                ui.label(RichText::new("(a study run is loaded in the 3D view)").weak());
            }
        });
        ui.separator();
    }
}

/// The File menu's items: imports, exports, the firmware's formats, in the
/// browser the link, and the reset. Returns the one clicked.
fn file_menu_ui(ui: &mut Ui) -> Option<Action> {
    let mut act = None;
    for side in Side::BOTH {
        act = act.or(file_item(ui, FileAction::Import(side)));
    }
    ui.separator();
    for side in Side::BOTH {
        act = act.or(file_item(ui, FileAction::ExportScenario(side)));
    }
    for side in Side::BOTH {
        act = act.or(file_item(ui, FileAction::ExportCsv(side)));
    }
    ui.separator();
    ui.menu_button("Export for firmware", |ui| {
        for side in Side::BOTH {
            for f in crate::model::firmware::FORMATS {
                let a = FileAction::ExportFirmware(side, f);
                let r = ui.button(a.title() + "…").on_hover_text(
                    "the gains and parameters a sosmc-fw firmware needs, as `sosmc export` writes them",
                );
                if r.clicked() {
                    act = Some(Action::File(a));
                }
            }
        }
    });
    if crate::platform::ADDRESS_BAR {
        ui.separator();
        let r = ui.button("Copy link to this experiment");
        crate::ui::widgets::record(ui, "file_copy_link", r.rect);
        if r.clicked() {
            act = Some(Action::CopyLink);
        }
    }
    ui.separator();
    if ui.button("Reset to the paper's comparison").clicked() {
        act = Some(Action::ResetLab);
    }
    act
}

/// One import or export of the File menu, recorded for the browser tests
/// (`file_import_a`, `file_export_b`, `file_csv_a`, …).
fn file_item(ui: &mut Ui, a: FileAction) -> Option<Action> {
    let r = ui.button(a.title() + "…");
    let name = match a {
        FileAction::Import(Side::A) => Some("file_import_a"),
        FileAction::Import(Side::B) => Some("file_import_b"),
        FileAction::ExportScenario(Side::A) => Some("file_export_a"),
        FileAction::ExportScenario(Side::B) => Some("file_export_b"),
        FileAction::ExportCsv(Side::A) => Some("file_csv_a"),
        FileAction::ExportCsv(Side::B) => Some("file_csv_b"),
        FileAction::ExportFirmware(..) => None,
    };
    if let Some(name) = name {
        crate::ui::widgets::record(ui, name, r.rect);
    }
    r.clicked().then_some(Action::File(a))
}

impl eframe::App for SosmcApp {
    /// Closing the window mid-report cancels the build and removes its
    /// staging folder (the process does not wait for the build's thread).
    fn on_exit(&mut self) {
        self.reproduce.abandon();
    }

    fn ui(&mut self, ui: &mut Ui, _frame: &mut eframe::Frame) {
        let t0 = Instant::now();
        if let Some(prev) = self.last_frame {
            self.wall_dt = (t0 - prev).as_secs_f64();
            let ms = self.wall_dt * 1e3;
            self.frame_interval_ms = ms;
            // A moving average over ~10 frames; the first interval seeds it.
            let avg = if self.fps > 0.0 {
                0.9 * 1e3 / self.fps + 0.1 * ms
            } else {
                ms
            };
            self.fps = if avg > 0.0 { 1e3 / avg } else { 0.0 };
        }
        self.last_frame = Some(t0);
        self.logic(ui.ctx());
        self.lab_ui(ui);
        self.frame_ms = t0.elapsed().as_secs_f64() * 1e3;
        self.frames += 1;
        self.widgets = crate::ui::widgets::take(ui.ctx());
        crate::platform::after_frame(&self.lab, ui.ctx());
    }

    /// Lets the browser hook reach the running app (`WebRunner::app_mut`).
    #[cfg(target_arch = "wasm32")]
    fn as_any_mut(&mut self) -> Option<&mut dyn std::any::Any> {
        Some(self)
    }
}
