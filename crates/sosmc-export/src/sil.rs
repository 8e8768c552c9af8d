//! Software in the loop: the lab's plant flown by the firmware law in f32, once
//! per control period at the scenario's `dt` (or held between steps at a lower
//! firmware rate).
//!
//! The law is called through one of two doors, both [`FirmwareLaw`]s:
//! [`FirmwareController`] (feature `c-abi`) through its C ABI (`sosmc_fw_init` /
//! `sosmc_fw_step`, the functions a C flight stack links: what `sosmc run
//! --controller firmware` flies), and [`RustFirmwareController`], `sosmc_fw`
//! called directly (what the lab flies, in the browser too, where there is no C
//! ABI). Both hand the law the same f32 numbers, so their runs are the same.
//!
//! The plant, mixer, noise, disturbances, integrator, divergence checks and
//! metrics are the lab's (`sosmc::run_with_controller`); only the law is the firmware's.

use sosmc::table::{Reading, metric_rows};
use sosmc::{
    ControlInput, ControlOutput, ControlUpdate, Controller, RunOptions, Scenario, SimResult,
};

use crate::fw_config;

/// A firmware build of the scenario's law, flown as a lab [`Controller`].
pub trait FirmwareLaw: Controller + Sized {
    /// The firmware configured with `sc`'s controller (in f32); refused with
    /// the field when the firmware refuses the configuration.
    fn configured(sc: &Scenario) -> Result<Self, String>;
    /// Status bits of every step since the last reset, or-ed together.
    fn status_seen(&self) -> u32;
}

/// The lab's control input as the firmware's f32 one.
fn fw_input(inp: &ControlInput) -> sosmc_fw::Input<f32> {
    let f = |v: &[f64; 4]| v.map(|x| x as f32);
    sosmc_fw::Input {
        x: inp.x.map(|x| x as f32),
        r: sosmc_fw::Reference {
            pos: f(&inp.r.pos),
            vel: f(&inp.r.vel),
            acc: f(&inp.r.acc),
        },
    }
}

/// The firmware's u and s as the lab's output (the law's own, before any
/// saturation: the lab's mixer applies the scenario's limits itself).
fn lab_output(u: [f32; 4], s: [f32; 4]) -> ControlOutput {
    ControlOutput {
        u: u.map(f64::from),
        s: s.map(f64::from),
        c: [0.0; 8],
    }
}

/// The firmware law called directly (no C ABI): pure Rust, `no_std` underneath,
/// so it runs wherever the lab does, wasm32 included.
pub struct RustFirmwareController {
    ctl: sosmc_fw::Controller<f32>,
    /// Status bits of every step, or-ed together (what the run met).
    pub status_seen: u32,
}

impl FirmwareLaw for RustFirmwareController {
    fn configured(sc: &Scenario) -> Result<Self, String> {
        let ctl = sosmc_fw::Controller::new(fw_config::<f32>(sc)).map_err(|e| {
            format!(
                "the firmware refuses the configuration: {} {} (code {})",
                e.field.to_string_lossy(),
                e.problem,
                e.code
            )
        })?;
        Ok(Self {
            ctl,
            status_seen: 0,
        })
    }

    fn status_seen(&self) -> u32 {
        self.status_seen
    }
}

impl Controller for RustFirmwareController {
    fn compute(&mut self, inp: &ControlInput) -> ControlOutput {
        let o = self.ctl.step(&fw_input(inp));
        self.status_seen |= o.status;
        lab_output(o.u, o.s)
    }

    fn reset(&mut self) {
        self.ctl.reset();
        self.status_seen = 0;
    }
}

#[cfg(feature = "c-abi")]
pub use c_abi::FirmwareController;

#[cfg(feature = "c-abi")]
mod c_abi {
    use super::{FirmwareLaw, fw_input, lab_output};
    use crate::{c_config, fw_config};
    use sosmc::{ControlInput, ControlOutput, Controller, Scenario};
    use sosmc_fw_c::{SosmcFwController, SosmcFwInput, SosmcFwOutput};

    /// The firmware law through its C ABI, as a lab [`Controller`].
    pub struct FirmwareController {
        ctl: Box<SosmcFwController>,
        /// Status bits of every step, or-ed together (what the run met).
        pub status_seen: u32,
    }

    impl FirmwareController {
        /// The firmware configured with `sc`'s controller (in f32). Refused with the
        /// field when the firmware refuses the configuration.
        pub fn new(sc: &Scenario) -> Result<Self, String> {
            let cfg = c_config(&fw_config::<f32>(sc));
            let mut ctl = Box::new(SosmcFwController { opaque: [0; 96] });
            // SAFETY: both pointers are valid for the call.
            let code = unsafe { sosmc_fw_c::sosmc_fw_init(&mut *ctl, &cfg) };
            if code != 0 {
                // SAFETY: `ctl` was just initialised.
                let field =
                    unsafe { core::ffi::CStr::from_ptr(sosmc_fw_c::sosmc_fw_error_field(&*ctl)) };
                return Err(format!(
                    "the firmware refuses the configuration: {} (code {code})",
                    field.to_string_lossy()
                ));
            }
            Ok(Self {
                ctl,
                status_seen: 0,
            })
        }
    }

    impl FirmwareLaw for FirmwareController {
        fn configured(sc: &Scenario) -> Result<Self, String> {
            Self::new(sc)
        }

        fn status_seen(&self) -> u32 {
            self.status_seen
        }
    }

    impl Controller for FirmwareController {
        fn compute(&mut self, inp: &ControlInput) -> ControlOutput {
            let fi = fw_input(inp);
            let i = SosmcFwInput {
                state: fi.x,
                pos: fi.r.pos,
                vel: fi.r.vel,
                acc: fi.r.acc,
            };
            let mut o = SosmcFwOutput::default();
            // SAFETY: valid pointers to live values; `ctl` was initialised in `new`.
            let st = unsafe { sosmc_fw_c::sosmc_fw_step(&mut *self.ctl, &i, &mut o) };
            self.status_seen |= st;
            lab_output(o.u, o.s)
        }

        fn reset(&mut self) {
            // SAFETY: `ctl` was initialised in `new`.
            unsafe { sosmc_fw_c::sosmc_fw_reset(&mut *self.ctl) };
            self.status_seen = 0;
        }
    }
}

/// A law run every `every` plant steps, its output held in between (zero-order
/// hold): a flight controller's control rate below the simulation's.
pub struct Held<C> {
    pub inner: C,
    every: u64,
    calls: u64,
    last: ControlOutput,
}

impl<C: Controller> Held<C> {
    pub fn new(inner: C, every: u64) -> Self {
        Self {
            inner,
            every: every.max(1),
            calls: 0,
            last: ControlOutput::default(),
        }
    }
}

impl<C: Controller> Controller for Held<C> {
    fn compute(&mut self, inp: &ControlInput) -> ControlOutput {
        if self.calls.is_multiple_of(self.every) {
            // The law's own period is `every` plant steps (the PID's integrals advance by it).
            let at_rate = ControlInput {
                dt: inp.dt * self.every as f64,
                ..*inp
            };
            self.last = self.inner.compute(&at_rate);
        }
        self.calls += 1;
        self.last
    }

    fn reset(&mut self) {
        self.inner.reset();
        self.calls = 0;
        self.last = ControlOutput::default();
    }
}

/// Plant steps per control period for a control rate of `hz` at the scenario's dt:
/// refused unless 1/dt is a whole multiple of it.
pub fn steps_per_period(sc: &Scenario, hz: f64) -> Result<u64, String> {
    let ratio = 1.0 / (sc.dt * hz);
    let n = ratio.round();
    if !(hz.is_finite() && hz > 0.0) || n < 1.0 || (ratio - n).abs() > 1e-9 * ratio.max(1.0) {
        return Err(format!(
            "--fw-rate: {hz} Hz is not the simulation's rate {} Hz divided by a whole number",
            1.0 / sc.dt
        ));
    }
    Ok(n as u64)
}

/// Why a scenario cannot be flown by the firmware at all: per-stage control
/// (a firmware computes once per control period, and its PID integrals would
/// advance at each stage), or a law the firmware does not have
/// ([`crate::firmware_lacks`]).
pub fn refusal(sc: &Scenario) -> Option<String> {
    if sc.control_update == ControlUpdate::Stage {
        return Some("control_update: the firmware computes once per control period; \"stage\" is for the lab's laws".to_string());
    }
    crate::firmware_lacks(sc)
}

/// Flies `sc` with the firmware law `L`: every plant step (`hz` None), or at
/// `hz` (its configuration's dt the period), held between its steps, on the
/// lab's plant at the scenario's dt. Returns the run and the status bits seen.
pub fn fly<L: FirmwareLaw>(
    sc: &Scenario,
    hz: Option<f64>,
    opts: RunOptions,
) -> Result<(SimResult, u32), String> {
    let every = hz.map(|hz| steps_per_period(sc, hz)).transpose()?;
    if let Some(why) = refusal(sc) {
        return Err(why);
    }
    let err = |e: sosmc::ScenarioError| e.to_string();
    match every {
        None => {
            let mut fw = L::configured(sc)?;
            let r = sosmc::run_with_controller(sc, &mut fw, opts).map_err(err)?;
            Ok((r, fw.status_seen()))
        }
        Some(every) => {
            let mut at_rate = sc.clone();
            at_rate.dt = sc.dt * every as f64;
            let mut held = Held::new(L::configured(&at_rate)?, every);
            let r = sosmc::run_with_controller(sc, &mut held, opts).map_err(err)?;
            Ok((r, held.inner.status_seen()))
        }
    }
}

/// The firmware law through its C ABI at `hz`, held between its steps.
#[cfg(feature = "c-abi")]
pub fn run_firmware_at(
    sc: &Scenario,
    hz: f64,
    opts: RunOptions,
) -> Result<(SimResult, u32), String> {
    fly::<FirmwareController>(sc, Some(hz), opts)
}

/// Runs `sc` with the firmware law through its C ABI, every plant step.
/// Per-stage control is refused ([`refusal`]).
#[cfg(feature = "c-abi")]
pub fn run_firmware(sc: &Scenario, opts: RunOptions) -> Result<(SimResult, u32), String> {
    fly::<FirmwareController>(sc, None, opts)
}

/// Runs `sc` with the firmware law called directly (no C ABI), every plant
/// step: the lab's "firmware f32" controller.
pub fn run_firmware_rust(sc: &Scenario, opts: RunOptions) -> Result<(SimResult, u32), String> {
    fly::<RustFirmwareController>(sc, None, opts)
}

/// One metric of the f32 firmware run against the f64 core's.
#[derive(Clone, Debug, PartialEq)]
pub struct Difference {
    pub key: String,
    pub label: String,
    pub core: Option<f64>,
    pub firmware: Option<f64>,
}

impl Difference {
    /// |firmware − core| (0 when both are absent or both never settle).
    pub fn abs(&self) -> f64 {
        match (self.core, self.firmware) {
            (Some(a), Some(b)) if a.is_finite() && b.is_finite() => (a - b).abs(),
            (a, b) if a == b => 0.0,
            _ => f64::INFINITY,
        }
    }
    /// |Δ| relative to |core| (|Δ| itself when the core's value is below 1e-9).
    pub fn rel(&self) -> f64 {
        let a = self.abs();
        match self.core {
            Some(c) if c.abs() > 1e-9 && a.is_finite() => a / c.abs(),
            _ => a,
        }
    }
}

/// Every metric of two runs, side by side.
pub fn differences(core: &SimResult, fw: &SimResult) -> Vec<Difference> {
    let val = |r: &sosmc::table::MetricRow| match r.reading {
        Reading::Value(v) => Some(v),
        Reading::Never => Some(f64::INFINITY),
        Reading::Absent => None,
    };
    let a = metric_rows(&core.metrics);
    let b = metric_rows(&fw.metrics);
    a.iter()
        .zip(&b)
        .map(|(x, y)| Difference {
            key: x.key.clone(),
            label: x.label(),
            core: val(x),
            firmware: val(y),
        })
        .collect()
}
