//! The C ABI with bad pointers and bad configurations: a status or a code, never a crash.

use sosmc_fw_c::*;
use std::ffi::CStr;
use std::ptr::{null, null_mut};

fn paper() -> SosmcFwConfig {
    let f = |v: f64| v as f32;
    SosmcFwConfig {
        law: SOSMC_FW_LAW_SOSMC,
        model: SosmcFwModel {
            m: f(1.1),
            l: f(0.21),
            jx: f(1.22),
            jy: f(1.22),
            jz: f(2.2),
            drag: [1.0; 6],
            g: f(9.81),
            b: 5.0,
            k: 2.0,
            omega_r_jr: 0.0,
        },
        sosmc: SosmcFwSosmc {
            cz: 1.0,
            cpsi: 1.0,
            eps: [0.8, 0.8, 0.5, 0.5],
            n: [2.0, 2.0, 5.0, 5.0],
            boundary_layer: 0.05,
            x_theta: [6.0, 12.0, 8.0],
            y_phi: [6.0, 12.0, 8.0],
            drag_aware: 0,
            yaw_frame: 0,
            schedule: SOSMC_FW_SCHEDULE_GUARDED,
        },
        pid: SosmcFwPid {
            max_tilt: 0.35,
            ..SosmcFwPid::default()
        },
        saturate: 0,
        omega_sq_max: 10.0,
        dt: 0.001,
    }
}

fn storage() -> Box<SosmcFwController> {
    Box::new(SosmcFwController { opaque: [0; 96] })
}

fn field(c: &SosmcFwController) -> String {
    // SAFETY: a valid controller; the function returns a static C string.
    unsafe { CStr::from_ptr(sosmc_fw_error_field(c)) }
        .to_string_lossy()
        .into_owned()
}

#[test]
fn null_and_uninitialised_give_not_ready() {
    let inp = SosmcFwInput::default();
    let mut out = SosmcFwOutput {
        status: 7,
        u: [1.0; 4],
        ..Default::default()
    };
    // SAFETY: each pointer is null or valid, as the contract allows.
    unsafe {
        assert_eq!(
            sosmc_fw_step(null_mut(), &inp, &mut out),
            SOSMC_FW_NOT_READY
        );
        assert_eq!(out.u, [0.0; 4]);
        assert_eq!(
            sosmc_fw_step(null_mut(), null(), null_mut()),
            SOSMC_FW_NOT_READY
        );
        let mut zeroed = storage();
        assert_eq!(
            sosmc_fw_step(&mut *zeroed, &inp, &mut out),
            SOSMC_FW_NOT_READY
        );
        sosmc_fw_reset(&mut *zeroed);
        sosmc_fw_reset(null_mut());
        assert_eq!(field(&zeroed), "");
        assert_eq!(sosmc_fw_init(null_mut(), &paper()), SOSMC_FW_ERR_NULL);
        assert_eq!(sosmc_fw_init(&mut *zeroed, null()), SOSMC_FW_ERR_NULL);
        assert_eq!(
            sosmc_fw_step(&mut *zeroed, &inp, &mut out),
            SOSMC_FW_NOT_READY
        );
        // Initialised, but no input.
        assert_eq!(sosmc_fw_init(&mut *zeroed, &paper()), 0);
        assert_eq!(
            sosmc_fw_step(&mut *zeroed, null(), &mut out),
            SOSMC_FW_NOT_READY
        );
        // A good step, with no output pointer: the status still comes back.
        let st = sosmc_fw_step(&mut *zeroed, &inp, null_mut());
        assert_eq!(st & (SOSMC_FW_NOT_READY | SOSMC_FW_INPUT_NOT_FINITE), 0);
    }
}

#[test]
fn a_refused_configuration_names_its_field_and_stays_not_ready() {
    let mut c = storage();
    let mut bad = paper();
    bad.model.jy = -1.0;
    // SAFETY: valid pointers.
    unsafe {
        let code = sosmc_fw_init(&mut *c, &bad);
        assert!(code > 0 && code < SOSMC_FW_ERR_ENUM, "{code}");
        assert_eq!(field(&c), "model.jy");
        let mut out = SosmcFwOutput::default();
        assert_eq!(
            sosmc_fw_step(&mut *c, &SosmcFwInput::default(), &mut out),
            SOSMC_FW_NOT_READY
        );
        let mut bad = paper();
        bad.law = 9;
        assert_eq!(sosmc_fw_init(&mut *c, &bad), SOSMC_FW_ERR_ENUM);
        assert!(field(&c).contains("law"));
        let mut bad = paper();
        bad.sosmc.schedule = 2;
        assert_eq!(sosmc_fw_init(&mut *c, &bad), SOSMC_FW_ERR_ENUM);
        // A good init after a refused one works, and clears the field.
        assert_eq!(sosmc_fw_init(&mut *c, &paper()), 0);
        assert_eq!(field(&c), "");
    }
}

#[test]
fn a_nan_state_holds_the_last_output_through_the_abi() {
    let mut c = storage();
    let r = SosmcFwInput {
        pos: [0.6, 0.6, 0.5, 0.5],
        ..Default::default()
    };
    // SAFETY: valid pointers.
    unsafe {
        assert_eq!(sosmc_fw_init(&mut *c, &paper()), 0);
        let mut good = SosmcFwOutput::default();
        sosmc_fw_step(&mut *c, &r, &mut good);
        let mut nan = r;
        nan.state[3] = f32::NAN;
        let mut out = SosmcFwOutput::default();
        assert_eq!(
            sosmc_fw_step(&mut *c, &nan, &mut out),
            SOSMC_FW_INPUT_NOT_FINITE
        );
        assert_eq!(out.u, good.u);
        assert_eq!(out.rotor, good.rotor);
        assert!(out.rotor.iter().all(|w| (0.0..=10.0).contains(w)));
    }
}
