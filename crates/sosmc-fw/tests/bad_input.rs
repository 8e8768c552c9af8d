//! Non-finite inputs hold the last safe output with a status; unusable
//! configurations are refused with the field named; nothing panics.

use sosmc_fw::{Config, Controller, Input, Law, Reference, status};

fn hover_ref() -> Reference<f32> {
    Reference {
        pos: [0.6, 0.6, 0.5, 0.5],
        vel: [0.0; 4],
        acc: [0.0; 4],
    }
}

#[test]
fn a_nan_or_infinite_input_holds_the_last_safe_output() {
    for law in [Law::Sosmc, Law::Pid] {
        let mut cfg = Config::<f32>::paper();
        cfg.law = law;
        let mut c = Controller::new(cfg).expect("valid");
        // Before any good step the held output is zeros (motors off).
        let mut x = [0.0f32; 12];
        x[6] = f32::NAN;
        let first = c.step(&Input { x, r: hover_ref() });
        assert_eq!(first.status, status::INPUT_NOT_FINITE);
        assert_eq!(first.u, [0.0; 4]);
        assert_eq!(first.rotor, [0.0; 4]);
        let good = c.step(&Input {
            x: [0.0; 12],
            r: hover_ref(),
        });
        assert_eq!(good.status & status::HELD, 0, "{law:?}");
        assert!(good.u[0] > 5.0, "{law:?}: {:?}", good.u);
        for bad in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
            for i in 0..12 {
                let mut x = [0.0f32; 12];
                x[i] = bad;
                let o = c.step(&Input { x, r: hover_ref() });
                assert_eq!(o.status, status::INPUT_NOT_FINITE, "x[{i}] = {bad}");
                assert_eq!(o.u, good.u);
                assert_eq!(o.rotor, good.rotor);
            }
            let mut r = hover_ref();
            r.acc[3] = bad;
            let o = c.step(&Input { x: [0.0; 12], r });
            assert_eq!(o.status, status::INPUT_NOT_FINITE);
            assert_eq!(o.u, good.u);
        }
    }
}

#[test]
fn finite_inputs_that_overflow_hold_too() {
    let mut c = Controller::new(Config::<f32>::paper()).expect("valid");
    let good = c.step(&Input {
        x: [0.0; 12],
        r: hover_ref(),
    });
    let mut x = [0.0f32; 12];
    x[1] = 3.0e38;
    x[3] = 3.0e38;
    x[5] = 3.0e38;
    let o = c.step(&Input { x, r: hover_ref() });
    assert_eq!(o.status, status::OUTPUT_NOT_FINITE);
    assert_eq!(o.u, good.u);
}

#[test]
fn extreme_but_finite_states_give_finite_clamped_rotors() {
    let mut c = Controller::new(Config::<f32>::paper()).expect("valid");
    // cos φ below 0.1, or negative (past 90°): the tilt guard is on.
    for tilt in [1.5f32, 1.5707964, 2.0, -3.0] {
        let mut x = [0.0f32; 12];
        x[0] = tilt;
        x[7] = 50.0;
        let o = c.step(&Input { x, r: hover_ref() });
        assert_eq!(o.status & status::HELD, 0);
        assert_ne!(o.status & status::TILT_GUARD, 0, "tilt {tilt}");
        assert!(
            o.rotor.iter().all(|w| (0.0..=10.0).contains(w)),
            "{:?}",
            o.rotor
        );
    }
}

/// One change to a configuration.
type Edit = fn(&mut Config<f32>);

#[test]
fn unusable_configurations_are_refused_by_name() {
    let base = Config::<f32>::paper();
    let cases: [(&str, Edit); 6] = [
        ("model.m", |c| c.model.m = 0.0),
        ("model.jz", |c| c.model.jz = f32::NAN),
        ("sosmc.eps", |c| c.sosmc.gains.eps[2] = f32::INFINITY),
        ("sosmc.boundary_layer", |c| {
            c.sosmc.gains.boundary_layer = -0.1
        }),
        ("pid.max_tilt", |c| c.pid.max_tilt = 2.0),
        ("dt", |c| c.dt = 0.0),
    ];
    for (field, edit) in cases {
        let mut cfg = base;
        edit(&mut cfg);
        let e = Controller::new(cfg).expect_err(field);
        assert_eq!(e.field.to_str(), Ok(field));
        assert!(e.code > 0);
    }
    assert!(Controller::new(base).is_ok());
}
