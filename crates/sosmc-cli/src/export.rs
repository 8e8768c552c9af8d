//! `sosmc export`: the gains and parameters a firmware needs, from a preset,
//! poles or a scenario file, as C (`SosmcFwConfig` for `sosmc_fw.h`), Rust
//! (`sosmc_fw::Config<f32>`) or JSON, naming the scenario it came from; with
//! `--vectors FILE` also the test vectors the f64 core writes for it.
//!
//! An unstable design or one whose scenario diverges is refused (exit 2)
//! unless `--force`, which flags the file.

use crate::args::{DesignArgs, ScenarioArgs};
use crate::exit::{BadInput, Status, emit, warn};
use crate::{firmware, overrides, study};
use clap::Args;
use sosmc_export::Format;
use std::path::PathBuf;

#[derive(Debug, Args)]
pub struct ExportArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    #[command(flatten)]
    pub design: DesignArgs,
    /// c (a SosmcFwConfig initialiser for sosmc_fw.h), rust (a sosmc_fw::Config<f32>) or json.
    #[arg(long, value_name = "c|rust|json", value_parser = Format::from_name)]
    pub format: Format,
    /// Export an unstable or diverging design anyway (the file says so).
    #[arg(long)]
    pub force: bool,
    /// Write to this file instead of stdout.
    #[arg(long, value_name = "PATH")]
    pub out: Option<PathBuf>,
    /// Also write test vectors (state, reference, time → u, ω²) of the f64 core for this design.
    #[arg(long, value_name = "PATH")]
    pub vectors: Option<PathBuf>,
    /// Vectors near the scenario's run and as many at its extremes.
    #[arg(long, value_name = "N", default_value_t = 500, value_parser = clap::value_parser!(u32).range(1..=100_000))]
    pub rows: u32,
    /// Seed of the vectors' draws.
    #[arg(long, value_name = "S", default_value_t = 1)]
    pub seed: u64,
}

/// How the design was chosen, for the file's provenance line.
fn source(a: &ExportArgs) -> String {
    let mut parts = Vec::new();
    if let Some(p) = &a.scenario.scenario {
        parts.push(format!("scenario file {}", p.display()));
    }
    if let Some(p) = a.design.preset {
        parts.push(format!("preset {}", p.name()));
    }
    if let Some(p) = &a.design.poles {
        parts.push(format!("poles {}", p.text));
    }
    if let Some(p) = &a.design.poles_y {
        parts.push(format!("y-phi poles {}", p.text));
    }
    if parts.is_empty() {
        parts.push("the paper's scenario (the default)".into());
    }
    if let Some(dt) = a.scenario.dt {
        parts.push(format!("dt {dt} s"));
    }
    if let Some(phi) = a.scenario.phi {
        parts.push(format!("boundary layer {phi}"));
    }
    parts.join(", ")
}

pub fn export(a: &ExportArgs) -> Result<Status, BadInput> {
    if firmware::chosen(&a.design) {
        return Err(firmware::refuse("export"));
    }
    let sc = overrides::scenario(&a.scenario, &a.design, None)?;
    let src = source(a);
    let e = sosmc_export::export(&sc, &src, a.force).map_err(BadInput::new)?;
    if e.forced {
        warn(&format!(
            "sosmc: exported anyway (--force): {}",
            e.verdict.refusal().unwrap_or_default()
        ));
    }
    let text = e.render(a.format);
    match &a.out {
        Some(p) => study::write_whole(p, &text)?,
        None => emit(&text),
    }
    if let Some(p) = &a.vectors {
        let n = a.rows as usize;
        let v = sosmc_export::vectors::generate(&sc, &src, n, n, a.seed).map_err(BadInput::new)?;
        study::write_whole(p, &v)?;
    }
    Ok(Status::Ok)
}
