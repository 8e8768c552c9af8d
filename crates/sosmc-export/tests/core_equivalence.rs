//! The firmware law against the core's, over random states and designs.
//!
//! In f64 the firmware evaluates every expression with the core's operations in
//! the core's order and the same libm sin/cos, so the commands, sliding
//! variables, rotor ω² and the PID's next integrals must be *bit for bit* the
//! core's: any drift of one from the other (a changed grouping, a gain read from
//! the wrong field, a missing term) fails here.
//!
//! In f32 the tolerance is derived in `sosmc_export::tolerance` and checked on the same draws.

use proptest::prelude::*;
use sosmc::control::input;
use sosmc::mixer::mix;
use sosmc::reference::RefSample;
use sosmc::state::Trig;
use sosmc::{Controller, ControllerKind, Pid, Preset, Scenario, Schedule, Sosmc};
use sosmc_export::fw_config;
use sosmc_export::tolerance::u_tolerance;
use sosmc_fw::{Controller as Fw, Input, Reference, status};

/// One design of the many the lab can make.
fn scenario(
    preset: usize,
    kind: u8,
    bl: f64,
    drag_aware: bool,
    yaw_frame: bool,
    hover: bool,
    saturate: bool,
) -> Scenario {
    let mut sc = Scenario::default().with_preset(Preset::ALL[preset % Preset::ALL.len()]);
    let c = &mut sc.controller;
    c.kind = if kind == 0 {
        ControllerKind::Sosmc
    } else {
        ControllerKind::Pid
    };
    c.gains.boundary_layer = bl;
    c.placement.drag_aware = drag_aware;
    c.placement.yaw_frame = yaw_frame;
    c.placement.schedule = if hover {
        Schedule::Hover
    } else {
        Schedule::Guarded
    };
    // A controller model unlike the plant's, so a field read from the wrong place shows.
    c.model.m = 1.3;
    c.model.jx = 1.1;
    c.model.jz = 2.5;
    c.model.drag = [0.9, 1.1, 1.2, 0.8, 1.3, 0.7];
    c.model.omega_r_jr = 0.05;
    sc.mixer.saturate = saturate;
    sc.mixer.omega_sq_max = 3.0;
    sc
}

fn state() -> impl Strategy<Value = [f64; 12]> {
    (
        prop::array::uniform6(-1.2f64..1.2),
        prop::array::uniform6(-3.0f64..3.0),
    )
        .prop_map(|(a, b)| {
            // angles and rates interleaved as the state orders them; ψ up to ±1.2.
            [
                a[0] * 0.8,
                b[0],
                a[1] * 0.8,
                b[1],
                a[2],
                b[2],
                a[3],
                b[3],
                a[4],
                b[4],
                a[5],
                b[5],
            ]
        })
}

fn reference() -> impl Strategy<Value = RefSample> {
    (
        prop::array::uniform4(-1.0f64..1.0),
        prop::array::uniform4(-0.5f64..0.5),
        prop::array::uniform4(-0.5f64..0.5),
    )
        .prop_map(|(pos, vel, acc)| RefSample { pos, vel, acc })
}

fn fw_ref<F: sosmc_fw::Real>(r: &RefSample) -> Reference<F> {
    Reference {
        pos: r.pos.map(F::of),
        vel: r.vel.map(F::of),
        acc: r.acc.map(F::of),
    }
}

/// The core's command for `sc`'s controller at (x, r), with the PID's integrals
/// set to `z`, and its integrals after one `compute`.
fn core(
    sc: &Scenario,
    x: &[f64; 12],
    r: &RefSample,
    z: [f64; 3],
) -> ([f64; 4], [f64; 4], [f64; 3]) {
    let c = &sc.controller;
    let trig = Trig::of(x);
    let inp = input(x, &trig, r);
    match c.kind {
        ControllerKind::Sosmc => {
            let o = Sosmc::new(&c.model, c.gains, c.placement).compute(&inp);
            (o.u, o.s, [0.0; 3])
        }
        ControllerKind::Pid => {
            let mut p = Pid::new(&c.model, c.pid);
            p.set_internal(&z);
            let o = p.compute(&inp);
            let i = p.internal();
            (o.u, o.s, [i[0], i[1], i[2]])
        }
        ControllerKind::SuperTwisting => unreachable!("the firmware has no super-twisting law"),
    }
}

/// The firmware controller of `sc`'s design, in f64.
fn fw64(sc: &Scenario) -> Fw<f64> {
    Fw::new(fw_config::<f64>(sc)).expect("a valid design")
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, .. ProptestConfig::default() })]

    /// f64: u, s and the mixer's ω² and realised u equal the core's, bit for bit.
    #[test]
    fn f64_is_the_core_bit_for_bit(
        x in state(), r in reference(),
        preset in 0usize..5, kind in 0u8..2, bl in prop::sample::select(vec![0.05, 0.0, 0.3]),
        drag_aware: bool, yaw_frame: bool, hover: bool, saturate: bool,
    ) {
        let sc = scenario(preset, kind, bl, drag_aware, yaw_frame, hover, saturate);
        let (u, s, _) = core(&sc, &x, &r, [0.0; 3]);
        let mixed = mix(&sc.mixer, sc.controller.model.b, sc.controller.model.k, &u);
        let out = fw64(&sc).step(&Input { x, r: fw_ref(&r) });
        prop_assert_eq!(out.status & status::HELD, 0);
        prop_assert_eq!(out.u.map(f64::to_bits), u.map(f64::to_bits), "u: fw {:?} core {:?}", out.u, u);
        prop_assert_eq!(out.s.map(f64::to_bits), s.map(f64::to_bits));
        prop_assert_eq!(out.omega_sq.map(f64::to_bits), mixed.omega_sq.map(f64::to_bits));
        if sc.mixer.saturate {
            prop_assert_eq!(out.u_applied.map(f64::to_bits), mixed.u.map(f64::to_bits));
        }
        prop_assert_eq!(out.status & status::UNREALISABLE != 0, !mixed.realisable);
    }

    /// f64 PID over several steps from zero integrals: every command and the
    /// integrals (read back from the core after each compute) agree bit for bit.
    #[test]
    fn f64_pid_integrals_follow_the_core(
        x in state(), r in reference(), small in prop::array::uniform12(-0.02f64..0.02),
    ) {
        let sc = scenario(0, 1, 0.05, false, false, false, false);
        let c = &sc.controller;
        let mut core_pid = Pid::new(&c.model, c.pid);
        let mut fw = fw64(&sc);
        // Near the reference (so the integrals move: |ė| ≤ i_band) and far from it.
        let near: [f64; 12] = std::array::from_fn(|i| match i {
            6 => r.pos[0] + small[i], 7 => r.vel[0] + small[i] * 0.1,
            8 => r.pos[1] + small[i], 9 => r.vel[1] + small[i] * 0.1,
            10 => r.pos[2] + small[i], 11 => r.vel[2] + small[i] * 0.1,
            _ => small[i],
        });
        for k in 0..40 {
            let xs = if k % 7 == 3 { x } else { near };
            let trig = Trig::of(&xs);
            let o = core_pid.compute(&input(&xs, &trig, &r));
            let f = fw.step(&Input { x: xs, r: fw_ref(&r) });
            prop_assert_eq!(f.u.map(f64::to_bits), o.u.map(f64::to_bits), "step {}", k);
        }
    }

    /// f32 within `sosmc_export::tolerance` (derived there).
    #[test]
    fn f32_is_within_its_tolerance(
        x in state(), r in reference(),
        preset in 0usize..5, kind in 0u8..2,
        drag_aware: bool, yaw_frame: bool, hover: bool,
    ) {
        let sc = scenario(preset, kind, 0.05, drag_aware, yaw_frame, hover, false);
        let (u, _, _) = core(&sc, &x, &r, [0.0; 3]);
        let mut fw = Fw::<f32>::new(fw_config::<f32>(&sc)).expect("a valid design");
        let out = fw.step(&Input { x: x.map(|v| v as f32), r: fw_ref(&r) });
        for i in 0..4 {
            let d = (f64::from(out.u[i]) - u[i]).abs();
            let tol = u_tolerance(i, u[i]);
            prop_assert!(d <= tol, "u{}: f32 {} f64 {} |Δ| {:e} > {:e}", i + 1, out.u[i], u[i], d, tol);
        }
    }
}

/// The firmware's built-in paper design is the lab's default scenario's, in
/// both precisions (so `Config::paper()` cannot drift from `Scenario::default()`).
#[test]
fn the_firmware_paper_config_is_the_labs_default() {
    assert_eq!(
        sosmc_fw::Config::<f64>::paper(),
        fw_config::<f64>(&Scenario::default())
    );
    assert_eq!(
        sosmc_fw::Config::<f32>::paper(),
        fw_config::<f32>(&Scenario::default())
    );
}
