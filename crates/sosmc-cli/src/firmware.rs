//! `run --controller firmware`: the scenario's controller flown by the firmware
//! law (`sosmc-fw` in f32, called through its C ABI) on the lab's plant, at the
//! scenario's control period (software in the loop). The output is `run`'s.

use crate::args::{DesignArgs, RunArgs};
use crate::exit::{BadInput, Status, emit, warn};
use crate::{csv, overrides, report, run};
use clap::Args;
use sosmc::{ControllerKind, RunOptions};

/// What `--controller` names: one of the lab's laws, or the firmware's build of
/// the scenario's law.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ControllerChoice {
    Lab(ControllerKind),
    Firmware,
}

impl ControllerChoice {
    pub fn parse(s: &str) -> Result<Self, String> {
        if s == "firmware" {
            return Ok(Self::Firmware);
        }
        ControllerKind::from_name(s).map(Self::Lab).map_err(|_| {
            format!("unknown controller kind `{s}` (one of: sosmc, pid, super-twisting, firmware)")
        })
    }
}

/// `run`'s firmware flags.
#[derive(Debug, Args)]
pub struct FirmwareArgs {
    /// With --controller firmware: the law's rate in Hz (1/dt divided by a whole
    /// number), its output held between steps; default every step (1/dt).
    #[arg(long, value_name = "HZ", value_parser = clap::value_parser!(f64))]
    pub fw_rate: Option<f64>,
}

/// True when the command asks for the firmware law.
pub fn chosen(d: &DesignArgs) -> bool {
    d.controller == Some(ControllerChoice::Firmware)
}

/// `--fw-rate` without the firmware law.
pub fn rate_without_firmware() -> BadInput {
    BadInput::new("--fw-rate: only with --controller firmware")
}

/// `--controller firmware` is `run`'s alone.
pub fn refuse(command: &str) -> BadInput {
    BadInput::new(format!(
        "--controller firmware: only `sosmc run` flies the firmware law, not `sosmc {command}`"
    ))
}

pub fn run(a: &RunArgs) -> Result<Status, BadInput> {
    let sc = overrides::scenario(&a.scenario, &a.design, a.every)?;
    let opts = RunOptions {
        checksum: a.checksum,
    };
    let hz = a.firmware.fw_rate.unwrap_or(1.0 / sc.dt);
    let (r, status) = match a.firmware.fw_rate {
        Some(hz) => sosmc_export::sil::run_firmware_at(&sc, hz, opts),
        None => sosmc_export::sil::run_firmware(&sc, opts),
    }
    .map_err(BadInput::new)?;
    for w in report::stability_warnings(&r, sc.controller.kind) {
        warn(&w);
    }
    if status & sosmc_export::sosmc_fw::status::HELD != 0 {
        warn(
            "sosmc: the firmware held its last output at some step (a non-finite input or command)",
        );
    }
    if let Some(path) = &a.csv {
        csv::write_file(path, &r.samples).map_err(|e| {
            BadInput::new(format!("cannot write CSV file `{}`: {e}", path.display()))
        })?;
    }
    if a.json {
        let mut v = report::json(&sc, &r, None);
        v["firmware"] = serde_json::json!({"precision": "f32", "abi": "C", "rate_hz": hz, "status_seen": status});
        emit(&(serde_json::to_string_pretty(&v).unwrap_or_default() + "\n"));
    } else {
        let mut text = format!(
            "firmware law (sosmc-fw, f32, through its C ABI) at {hz} Hz, the plant at {} Hz\n",
            1.0 / sc.dt
        );
        text.push_str(&run::summary(&sc, &r));
        emit(&text);
    }
    Ok(run::finish(&r))
}
