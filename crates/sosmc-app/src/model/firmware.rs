//! A side flown by the firmware's build of its law, and a side's design
//! exported for a firmware: both are `sosmc-export`'s, the code behind
//! `sosmc run --controller firmware` and `sosmc export`, so the lab and the
//! command line cannot tell different stories.
//!
//! The lab calls the firmware law directly (`sosmc_fw` in f32, no C ABI: the
//! browser has none); the command line calls it through its C ABI. Both hand
//! the law the same f32 numbers (`sosmc-export`'s `tests/sil.rs` holds the
//! two runs equal bit for bit).
//!
//! May import: the core and `sosmc-export` (pure Rust, no C ABI).

use crate::model::side::Side;
use sosmc::{RunOptions, Scenario, SimResult};
pub use sosmc_export::Format;

/// What the lab shows for the firmware's build of the SOSMC.
pub const SOSMC_FIRMWARE_LABEL: &str = "SOSMC (firmware f32)";

/// The run of `sc` with its law built as the firmware (`sosmc-fw` in f32),
/// called once per plant step, on the lab's plant; and the firmware's status
/// bits seen over the run. Refused (with the field) where the firmware cannot
/// fly the scenario: per-stage control (`control_update: "stage"`), or a
/// configuration the firmware refuses.
pub fn run(sc: &Scenario) -> Result<(SimResult, u32), String> {
    sosmc_export::sil::run_firmware_rust(sc, RunOptions::default())
}

/// Why `sc` cannot be flown by the firmware at all, before trying.
pub fn refusal(sc: &Scenario) -> Option<String> {
    sosmc_export::sil::refusal(sc)
}

/// The provenance line an export from the lab carries (`sosmc export` names
/// its preset, poles or file the same way).
pub fn source(side: Side) -> String {
    format!("the lab's controller {}", side.name())
}

/// The text `sosmc export --format ..` writes for `side`'s scenario: a C
/// initialiser for `sosmc_fw.h`, a Rust `sosmc_fw::Config<f32>` or JSON.
/// An unstable or diverging design is refused with the reason, as `sosmc
/// export` refuses it without `--force` (the lab offers no forcing: a forced
/// file is a deliberate act, left to the command line).
pub fn export_text(sc: &Scenario, side: Side, format: Format) -> Result<String, String> {
    // Asked forced only to hear the verdict in the lab's words: a refused
    // design returns before anything is rendered, so what is rendered is never
    // flagged and is the text `sosmc export` writes.
    let e = sosmc_export::export(sc, &source(side), true)?;
    if let Some(why) = e.verdict.refusal() {
        return Err(format!(
            "refusing to export {}'s design for a firmware: {why} (`sosmc export --force` exports it anyway, flagged in the file)",
            side.name()
        ));
    }
    Ok(e.render(format))
}

/// The file extension of a format.
pub fn extension(format: Format) -> &'static str {
    match format {
        Format::C => "h",
        Format::Rust => "rs",
        Format::Json => "json",
    }
}

/// The format's name in the menu.
pub fn format_label(format: Format) -> &'static str {
    match format {
        Format::C => "C header",
        Format::Rust => "Rust",
        Format::Json => "JSON",
    }
}

/// The MIME type of a download in the format.
pub fn mime(format: Format) -> &'static str {
    match format {
        Format::C => "text/x-c",
        Format::Rust => "text/x-rust",
        Format::Json => "application/json",
    }
}

/// The three formats, in the menu's order.
pub const FORMATS: [Format; 3] = [Format::C, Format::Rust, Format::Json];
