//! A window showing only the 3D view, on the paper's run (controller A, the reference study)
//! and the `s33` preset (controller B), played back in a loop.
//!
//! ```text
//! cargo run --release -p sosmc-app --example view3d_demo -- [--t SECONDS] [--dark] [--speed X]
//! ```
//! `--t` freezes playback at that time (for screenshots). The top line shows the view's own CPU
//! cost per frame; with `--print-cost` the averages are also printed every 120 frames.

#[cfg(not(target_arch = "wasm32"))]
mod native {
    use glam::Vec3;
    use sosmc::{Preset, Scenario, SimResult};
    use sosmc_app::model::playback::index_at;
    use sosmc_app::view3d::scene;
    use sosmc_app::view3d::{QuadPose, Scene, View3d};

    struct Run {
        result: SimResult,
        path: Vec<Vec3>,
        /// Hover ω² = m·g/(4b): the app's scale for rotor colours.
        hover_omega_sq: f64,
    }

    impl Run {
        fn new(sc: &Scenario) -> Result<Self, String> {
            let result = sosmc::run(sc).map_err(|e| e.to_string())?;
            let path = result.samples.iter().map(scene::position).collect();
            let p = &sc.plant;
            Ok(Self {
                result,
                path,
                hover_omega_sq: p.m * p.g / (4.0 * p.b),
            })
        }

        fn index_at(&self, t: f64) -> usize {
            let s = &self.result.samples;
            index_at(|i| s[i].t, s.len(), t)
        }

        fn pose(&self, i: usize) -> Option<QuadPose> {
            scene::pose(&self.result, i, self.hover_omega_sq)
        }
    }

    struct Demo {
        view: View3d,
        runs: [Run; 2],
        reference: Vec<Vec3>,
        waypoints: Vec<Vec3>,
        duration: f64,
        freeze_at: Option<f64>,
        speed: f64,
        dark: bool,
        print_cost: bool,
        cost_sum: [f64; 3],
        frames: u32,
        last_frame: Option<f64>,
    }

    impl eframe::App for Demo {
        fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
            let now = ui.input(|i| i.time);
            let frame_ms = self.last_frame.map_or(0.0, |t| (now - t) * 1e3);
            self.last_frame = Some(now);
            let t = self
                .freeze_at
                .unwrap_or_else(|| (now * self.speed) % self.duration);
            let now_idx = [self.runs[0].index_at(t), self.runs[1].index_at(t)];
            let scene = Scene {
                version: 1,
                reference: &self.reference,
                waypoints: &self.waypoints,
                paths: [&self.runs[0].path, &self.runs[1].path],
                now: now_idx,
                quads: [self.runs[0].pose(now_idx[0]), self.runs[1].pose(now_idx[1])],
                dark: self.dark,
            };
            let cost = self.view.frame_cost();
            egui::Panel::top("status").show(ui, |ui| {
                ui.horizontal(|ui| {
                    ui.label(format!(
                        "t = {t:5.2} s · A reference (blue) · B s33 (red) · view ui {} µs · prepare {} µs · frame {frame_ms:.1} ms",
                        cost.ui_us, cost.prepare_us
                    ));
                    if ui.button("reset view").clicked() {
                        self.view.reset_view();
                    }
                });
            });
            egui::CentralPanel::default()
                .frame(egui::Frame::NONE)
                .show(ui, |ui| {
                    self.view.ui(ui, &scene);
                });
            if self.print_cost {
                self.cost_sum[0] += f64::from(cost.ui_us);
                self.cost_sum[1] += f64::from(cost.prepare_us);
                self.cost_sum[2] += frame_ms;
                self.frames += 1;
                if self.frames == 120 {
                    let n = f64::from(self.frames);
                    println!(
                        "view3d cost over {n} frames: ui {:.0} µs, prepare {:.0} µs, frame interval {:.2} ms",
                        self.cost_sum[0] / n,
                        self.cost_sum[1] / n,
                        self.cost_sum[2] / n
                    );
                    self.cost_sum = [0.0; 3];
                    self.frames = 0;
                }
            }
            if self.freeze_at.is_none() || self.print_cost {
                ui.ctx().request_repaint();
            }
        }
    }

    fn arg_value(args: &[String], name: &str) -> Result<Option<f64>, String> {
        match args.iter().position(|a| a == name) {
            None => Ok(None),
            Some(i) => {
                let v = args
                    .get(i + 1)
                    .ok_or_else(|| format!("{name} needs a value"))?;
                v.parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .map(Some)
                    .ok_or_else(|| format!("{name}: not a number: {v}"))
            }
        }
    }

    pub fn main() -> Result<(), String> {
        env_logger::init();
        let args: Vec<String> = std::env::args().skip(1).collect();
        let freeze_at = arg_value(&args, "--t")?;
        let speed = arg_value(&args, "--speed")?.unwrap_or(1.0);
        let dark = args.iter().any(|a| a == "--dark");
        let print_cost = args.iter().any(|a| a == "--print-cost");

        let a = Scenario::default();
        let b = Scenario::default().with_preset(Preset::from_name("s33")?);
        let runs = [Run::new(&a)?, Run::new(&b)?];
        let reference = runs[0]
            .result
            .samples
            .iter()
            .map(|s| Vec3::new(s.r[0] as f32, s.r[1] as f32, s.r[2] as f32))
            .collect();
        let waypoints = a
            .reference
            .waypoints
            .iter()
            .map(|w| Vec3::new(w.x as f32, w.y as f32, w.z as f32))
            .collect();

        let options = eframe::NativeOptions {
            viewport: egui::ViewportBuilder::default().with_inner_size([1200.0, 760.0]),
            ..Default::default()
        };
        eframe::run_native(
            "sosmc view3d demo",
            options,
            Box::new(move |cc| {
                cc.egui_ctx.set_theme(if dark {
                    egui::Theme::Dark
                } else {
                    egui::Theme::Light
                });
                Ok(Box::new(Demo {
                    view: View3d::new(cc),
                    runs,
                    reference,
                    waypoints,
                    duration: a.duration,
                    freeze_at,
                    speed,
                    dark,
                    print_cost,
                    cost_sum: [0.0; 3],
                    frames: 0,
                    last_frame: None,
                }))
            }),
        )
        .map_err(|e| e.to_string())
    }
}

#[cfg(not(target_arch = "wasm32"))]
fn main() -> Result<(), String> {
    native::main()
}

/// A native window only: on the web the app itself shows the view.
#[cfg(target_arch = "wasm32")]
fn main() {}
