//! # sosmc-fw-c
//!
//! The firmware law ([`sosmc_fw`], in f32) behind a C ABI: `sosmc_fw_init`,
//! `sosmc_fw_step`, `sosmc_fw_reset` and `sosmc_fw_error_field`, with plain
//! `#[repr(C)]` structs; `include/sosmc_fw.h` is generated from this file by
//! cbindgen (the test `header_is_current` regenerates it and compares).
//!
//! The C side owns the memory: a [`SosmcFwController`] is an opaque block of
//! storage (a `static` zero-initialised one in a firmware), so nothing allocates.
//! Every function accepts null pointers and storage that was never initialised:
//! they return [`SOSMC_FW_NOT_READY`] (or an error code) instead of crashing.
//!
//! On a bare-metal target (`target_os = "none"`) the crate is `no_std` and its
//! panic handler calls `sosmc_fw_panic_is_reachable`, a function defined nowhere:
//! a firmware that links (with `--gc-sections`) proves that no panic path is
//! reachable from the functions it calls (`scripts/fw-check` shows both that and
//! the failure with the `panic-probe` feature).

#![cfg_attr(target_os = "none", no_std)]

use core::ffi::{CStr, c_char};
use sosmc_fw::{Config, Controller, Cubic, Design, Gains, Law, Limits, Model, PidGains, Schedule};

/// The law of [`SosmcFwConfig::law`]: the second-order sliding-mode controller.
pub const SOSMC_FW_LAW_SOSMC: u32 = 0;
/// The law of [`SosmcFwConfig::law`]: the cascaded PID baseline.
pub const SOSMC_FW_LAW_PID: u32 = 1;
/// [`SosmcFwSosmc::schedule`]: c1, c2, c5, c6 scheduled on u1 guarded at 0.1·m·g.
pub const SOSMC_FW_SCHEDULE_GUARDED: u32 = 0;
/// [`SosmcFwSosmc::schedule`]: scheduled on the hover thrust m·g.
pub const SOSMC_FW_SCHEDULE_HOVER: u32 = 1;

/// Status bit: a state or setpoint value was NaN or infinite; the last safe output is held.
pub const SOSMC_FW_INPUT_NOT_FINITE: u32 = 1;
/// Status bit: the law gave a non-finite command from finite inputs; the last safe output is held.
pub const SOSMC_FW_OUTPUT_NOT_FINITE: u32 = 2;
/// Status bit: some ω² demand is negative (the command u is not realisable).
pub const SOSMC_FW_UNREALISABLE: u32 = 4;
/// Status bit: some rotor command was clamped to [0, ω²max].
pub const SOSMC_FW_SATURATED: u32 = 8;
/// Status bit: cos φ·cos θ < 0.1, the law runs on its tilt guard.
pub const SOSMC_FW_TILT_GUARD: u32 = 16;
/// Status bit: no valid configuration (never initialised, refused, or a null pointer); outputs are zeros.
pub const SOSMC_FW_NOT_READY: u32 = 32;

// Written as numbers so cbindgen can put them in the header; held to the firmware's here.
const _: () = {
    use sosmc_fw::status as st;
    assert!(SOSMC_FW_INPUT_NOT_FINITE == st::INPUT_NOT_FINITE);
    assert!(SOSMC_FW_OUTPUT_NOT_FINITE == st::OUTPUT_NOT_FINITE);
    assert!(SOSMC_FW_UNREALISABLE == st::UNREALISABLE);
    assert!(SOSMC_FW_SATURATED == st::SATURATED);
    assert!(SOSMC_FW_TILT_GUARD == st::TILT_GUARD);
    assert!(SOSMC_FW_NOT_READY == st::NOT_READY);
};

/// The controller's model of the quadrotor (SI units: kg, m, kg·m², N·s/m, m/s²).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default)]
pub struct SosmcFwModel {
    pub m: f32,
    pub l: f32,
    pub jx: f32,
    pub jy: f32,
    pub jz: f32,
    /// K1…K6: rotational then translational drag.
    pub drag: [f32; 6],
    pub g: f32,
    /// Rotor thrust coefficient b (u1 = b·Σω²).
    pub b: f32,
    /// Rotor drag coefficient k (u4 = k·(−ω1² + ω2² − ω3² + ω4²)).
    pub k: f32,
    pub omega_r_jr: f32,
}

/// The SOSMC's gains and its placed polynomials.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default)]
pub struct SosmcFwSosmc {
    pub cz: f32,
    pub cpsi: f32,
    /// ε1…ε4 of the reaching laws (z, ψ, x–θ, y–φ).
    pub eps: [f32; 4],
    /// n1…n4.
    pub n: [f32; 4],
    /// Φ of sat(s/Φ), ≥ 0 (0: sign).
    pub boundary_layer: f32,
    /// The x–θ channel's cubic λ³ + p2 λ² + p1 λ + p0 as {p2, p1, p0}.
    pub x_theta: [f32; 3],
    /// The y–φ channel's, likewise.
    pub y_phi: [f32; 3],
    /// Nonzero: drag-aware placement.
    pub drag_aware: u32,
    /// Nonzero: position errors in the yaw-aligned frame.
    pub yaw_frame: u32,
    /// `SOSMC_FW_SCHEDULE_GUARDED` or `SOSMC_FW_SCHEDULE_HOVER`.
    pub schedule: u32,
}

/// The cascaded PID's gains.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default)]
pub struct SosmcFwPid {
    pub kp_xy: f32,
    pub ki_xy: f32,
    pub kd_xy: f32,
    pub kp_z: f32,
    pub ki_z: f32,
    pub kd_z: f32,
    pub kp_att: f32,
    pub kd_att: f32,
    pub kp_yaw: f32,
    pub kd_yaw: f32,
    pub max_tilt: f32,
    pub i_limit: f32,
    pub i_band: f32,
}

/// Everything the controller needs (what `sosmc export --format c` writes).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default)]
pub struct SosmcFwConfig {
    /// `SOSMC_FW_LAW_SOSMC` or `SOSMC_FW_LAW_PID`.
    pub law: u32,
    pub model: SosmcFwModel,
    pub sosmc: SosmcFwSosmc,
    pub pid: SosmcFwPid,
    /// Nonzero: the plant receives M·(clamped ω²) (the lab's `mixer.saturate`).
    pub saturate: u32,
    /// Upper bound on each rotor's ω², rad²/s².
    pub omega_sq_max: f32,
    /// Control period, s.
    pub dt: f32,
}

/// One step's inputs: the state estimate and the setpoint with its derivatives.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default)]
pub struct SosmcFwInput {
    /// [φ, φ̇, θ, θ̇, ψ, ψ̇, x, ẋ, y, ẏ, z, ż]: rad, rad/s, m, m/s (world frame).
    pub state: [f32; 12],
    /// Setpoint (x, y, z, ψ), its first and its second derivatives.
    pub pos: [f32; 4],
    pub vel: [f32; 4],
    pub acc: [f32; 4],
}

/// One step's outputs.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default)]
pub struct SosmcFwOutput {
    /// Commanded u1 (thrust, N), u2, u3, u4.
    pub u: [f32; 4],
    /// ω² demand M⁻¹u of rotors 1…4, before any clamp.
    pub omega_sq: [f32; 4],
    /// What to send to the rotors: ω² clamped to [0, ω²max].
    pub rotor: [f32; 4],
    /// The u the plant receives (u, or M·rotor when `saturate`).
    pub u_applied: [f32; 4],
    /// Sliding variables s1…s4 (zeros for the PID).
    pub s: [f32; 4],
    /// `SOSMC_FW_*` status bits (0: a fresh command, nothing to note).
    pub status: u32,
}

/// Storage for one controller, owned by the caller (zero it, or call
/// `sosmc_fw_init`, before use). Its contents are private.
#[repr(C)]
pub struct SosmcFwController {
    pub opaque: [u64; 96],
}

/// What the storage holds once initialised (`repr(C)`: the magic word first,
/// where `slot` looks for it).
#[repr(C)]
struct Slot {
    magic: u32,
    error: &'static CStr,
    ctl: Option<Controller<f32>>,
}

const MAGIC: u32 = 0x534f_4657; // "SOFW"
const _: () = assert!(core::mem::size_of::<Slot>() <= core::mem::size_of::<SosmcFwController>());
const _: () = assert!(core::mem::align_of::<Slot>() <= core::mem::align_of::<SosmcFwController>());

impl SosmcFwConfig {
    /// The firmware's configuration (flags: nonzero is true; an unknown law or
    /// schedule number is refused by [`SosmcFwConfig::config`]'s caller).
    fn config(&self) -> Option<Config<f32>> {
        let m = &self.model;
        let s = &self.sosmc;
        let p = &self.pid;
        let cubic = |c: [f32; 3]| Cubic {
            p2: c[0],
            p1: c[1],
            p0: c[2],
        };
        Some(Config {
            law: match self.law {
                SOSMC_FW_LAW_SOSMC => Law::Sosmc,
                SOSMC_FW_LAW_PID => Law::Pid,
                _ => return None,
            },
            model: Model {
                m: m.m,
                l: m.l,
                jx: m.jx,
                jy: m.jy,
                jz: m.jz,
                drag: m.drag,
                g: m.g,
                b: m.b,
                k: m.k,
                omega_r_jr: m.omega_r_jr,
            },
            sosmc: Design {
                gains: Gains {
                    cz: s.cz,
                    cpsi: s.cpsi,
                    eps: s.eps,
                    n: s.n,
                    boundary_layer: s.boundary_layer,
                },
                x_theta: cubic(s.x_theta),
                y_phi: cubic(s.y_phi),
                drag_aware: s.drag_aware != 0,
                yaw_frame: s.yaw_frame != 0,
                schedule: match s.schedule {
                    SOSMC_FW_SCHEDULE_GUARDED => Schedule::Guarded,
                    SOSMC_FW_SCHEDULE_HOVER => Schedule::Hover,
                    _ => return None,
                },
            },
            pid: PidGains {
                kp_xy: p.kp_xy,
                ki_xy: p.ki_xy,
                kd_xy: p.kd_xy,
                kp_z: p.kp_z,
                ki_z: p.ki_z,
                kd_z: p.kd_z,
                kp_att: p.kp_att,
                kd_att: p.kd_att,
                kp_yaw: p.kp_yaw,
                kd_yaw: p.kd_yaw,
                max_tilt: p.max_tilt,
                i_limit: p.i_limit,
                i_band: p.i_band,
            },
            limits: Limits {
                saturate: self.saturate != 0,
                omega_sq_max: self.omega_sq_max,
            },
            dt: self.dt,
        })
    }
}

/// The error code of an unknown `law` or `schedule` number.
pub const SOSMC_FW_ERR_ENUM: u32 = 100;
/// The error code of a null pointer.
pub const SOSMC_FW_ERR_NULL: u32 = 101;

/// Initialises `ctl` from `cfg`. Returns 0, or a nonzero code of the refused
/// field (`sosmc_fw_error_field(ctl)` names it): `ctl` is then not ready and
/// `sosmc_fw_step` returns `SOSMC_FW_NOT_READY` with zeros.
///
/// # Safety
/// `ctl` and `cfg` are null or valid, aligned pointers to their types.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sosmc_fw_init(
    ctl: *mut SosmcFwController,
    cfg: *const SosmcFwConfig,
) -> u32 {
    if ctl.is_null() {
        return SOSMC_FW_ERR_NULL;
    }
    // SAFETY: the caller passes a valid pointer or null (checked above).
    let cfg = unsafe { cfg.as_ref() };
    let (ctl_value, error, code) = match cfg.map(|c| c.config()) {
        None => (None, c"cfg (null pointer)", SOSMC_FW_ERR_NULL),
        Some(None) => (
            None,
            c"law or sosmc.schedule (unknown number)",
            SOSMC_FW_ERR_ENUM,
        ),
        Some(Some(c)) => match Controller::new(c) {
            Ok(c) => (Some(c), c"", 0),
            Err(e) => (None, e.field, e.code),
        },
    };
    let slot = Slot {
        magic: MAGIC,
        error,
        ctl: ctl_value,
    };
    // SAFETY: the storage is large and aligned enough for a Slot (asserted at
    // compile time); writing does not read what was there.
    unsafe { ctl.cast::<Slot>().write(slot) };
    code
}

/// The initialised slot behind `ctl`, if any.
///
/// # Safety
/// `ctl` is null or points to storage that is zeroed or was initialised.
unsafe fn slot<'a>(ctl: *mut SosmcFwController) -> Option<&'a mut Slot> {
    if ctl.is_null() {
        return None;
    }
    // SAFETY: the first 4 bytes of valid storage are readable; only storage
    // whose first word is the magic that `sosmc_fw_init` writes is taken as a Slot.
    unsafe {
        if ctl.cast::<u32>().read() != MAGIC {
            return None;
        }
        Some(&mut *ctl.cast::<Slot>())
    }
}

/// One control step: reads `inp`, writes `out`, returns the status bits (also in
/// `out->status`). With a null or uninitialised `ctl`, or null `inp`, writes zeros
/// (if `out` is not null) and returns `SOSMC_FW_NOT_READY`.
///
/// # Safety
/// Each pointer is null or valid and aligned; `ctl` as for [`sosmc_fw_init`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sosmc_fw_step(
    ctl: *mut SosmcFwController,
    inp: *const SosmcFwInput,
    out: *mut SosmcFwOutput,
) -> u32 {
    // SAFETY: per this function's contract.
    let (slot, inp) = unsafe { (slot(ctl), inp.as_ref()) };
    let o = match (slot.and_then(|s| s.ctl.as_mut()), inp) {
        (Some(c), Some(i)) => {
            let o = c.step(&sosmc_fw::Input {
                x: i.state,
                r: sosmc_fw::Reference {
                    pos: i.pos,
                    vel: i.vel,
                    acc: i.acc,
                },
            });
            SosmcFwOutput {
                u: o.u,
                omega_sq: o.omega_sq,
                rotor: o.rotor,
                u_applied: o.u_applied,
                s: o.s,
                status: o.status,
            }
        }
        _ => SosmcFwOutput {
            status: SOSMC_FW_NOT_READY,
            ..SosmcFwOutput::default()
        },
    };
    // SAFETY: per this function's contract.
    if let Some(out) = unsafe { out.as_mut() } {
        *out = o;
    }
    o.status
}

/// Integrals to zero and the held output to zeros, keeping the configuration.
///
/// # Safety
/// As for [`sosmc_fw_step`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sosmc_fw_reset(ctl: *mut SosmcFwController) {
    // SAFETY: per this function's contract.
    if let Some(c) = unsafe { slot(ctl) }.and_then(|s| s.ctl.as_mut()) {
        c.reset();
    }
}

/// The field the last `sosmc_fw_init` on `ctl` refused (a NUL-terminated
/// static string such as "model.m"), or "" after a successful one or for
/// storage never initialised.
///
/// # Safety
/// As for [`sosmc_fw_step`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sosmc_fw_error_field(ctl: *const SosmcFwController) -> *const c_char {
    // SAFETY: per this function's contract (read only).
    match unsafe { slot(ctl.cast_mut()) } {
        Some(s) => s.error.as_ptr(),
        None => c"".as_ptr(),
    }
}

/// Only with the `panic-probe` feature: a reachable panic (an index out of
/// bounds when `i >= 4`), so that the firmware link's no-panic check fails.
#[cfg(feature = "panic-probe")]
#[unsafe(no_mangle)]
pub extern "C" fn sosmc_fw_panic_probe(i: usize) -> f32 {
    let a = [1.0f32, 2.0, 3.0, 4.0];
    a[i]
}

#[cfg(target_os = "none")]
#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    unsafe extern "C" {
        /// Defined nowhere: if a panic path is reachable, the link fails naming it.
        fn sosmc_fw_panic_is_reachable() -> !;
    }
    // SAFETY: never runs in a firmware that links (the symbol does not exist).
    unsafe { sosmc_fw_panic_is_reachable() }
}
