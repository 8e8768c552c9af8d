//! Entry point. Natively: a 1280×800 window on the paper's scenario. On the web
//! the library's `#[wasm_bindgen(start)]` (see `web.rs`) starts the app, so this is empty.

#[cfg(not(target_arch = "wasm32"))]
fn main() -> eframe::Result {
    env_logger::init();
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("SOSMC lab")
            .with_inner_size([1280.0, 800.0])
            .with_min_inner_size([960.0, 600.0]),
        renderer: eframe::Renderer::Wgpu,
        ..Default::default()
    };
    eframe::run_native(
        "SOSMC lab",
        options,
        Box::new(|cc| Ok(Box::new(sosmc_app::SosmcApp::new(cc)))),
    )
}

#[cfg(target_arch = "wasm32")]
fn main() {}
