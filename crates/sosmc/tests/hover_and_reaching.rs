//! The controller's two defining properties: it holds a hover equilibrium with
//! exactly the hover thrust, and each surface obeys ṡ = −ε·sat(s/Φ) − n·s.

use sosmc::control::placement::Preset;
use sosmc::control::sosmc::sat;
use sosmc::integrate::rk4_step;
use sosmc::plant::Wrench;
use sosmc::reference::RefSample;
use sosmc::state::{Trig, idx};
use sosmc::{Controller, Gains, Placement, QuadParams, Sosmc, State};

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

fn hover_ref(x: f64, y: f64, z: f64, psi: f64) -> RefSample {
    RefSample {
        pos: [x, y, z, psi],
        ..Default::default()
    }
}

#[test]
fn hover_equilibrium_gives_mg_and_zero_torques() {
    let p = QuadParams::default();
    for preset in Preset::ALL {
        let pl = Placement {
            x_theta: preset.design(),
            ..Default::default()
        };
        let mut c = Sosmc::new(&p, Gains::default(), pl);
        let mut x: State = [0.0; 12];
        x[idx::X] = 0.6;
        x[idx::Y] = -0.3;
        x[idx::Z] = 0.5;
        x[idx::PSI] = 0.5;
        let out = c.compute(&x, &Trig::of(&x), &hover_ref(0.6, -0.3, 0.5, 0.5));
        let mg = p.m * p.g;
        assert!(
            (out.u[0] - mg).abs() < 1e-12,
            "u1 = {} vs mg = {mg}",
            out.u[0]
        );
        for i in 1..4 {
            assert!(out.u[i].abs() < 1e-12, "u{} = {}", i + 1, out.u[i]);
        }
        assert!(out.s.iter().all(|s| s.abs() < 1e-12), "{:?}", out.s);
    }
}

/// With the controller's model equal to the plant, ṡ measured by a forward
/// finite difference over a tiny step (coefficients held) matches the law.
#[test]
fn reaching_law_holds_on_every_surface() {
    let p = QuadParams::default();
    let d = p.derived();
    let gains = Gains::default();
    let mut c = Sosmc::new(&p, gains, Placement::default());
    // An off-equilibrium state: errors on every axis, small angles and rates.
    let x: State = [
        0.03, -0.1, -0.02, 0.05, 0.3, 0.08, 0.1, 0.2, 0.4, -0.1, 0.2, 0.3,
    ];
    let r = hover_ref(0.6, 0.6, 0.5, 0.5);
    let trig = Trig::of(&x);
    let out = c.compute(&x, &trig, &r);
    let cf = out.c;
    // Surfaces evaluated with the coefficients fixed at their step-start values.
    let surfaces = |y: &State| -> [f64; 4] {
        let ex = r.pos[0] - y[idx::X];
        let dex = -y[idx::DX];
        let ey = r.pos[1] - y[idx::Y];
        let dey = -y[idx::DY];
        [
            gains.cz * (r.pos[2] - y[idx::Z]) - y[idx::DZ],
            gains.cpsi * (r.pos[3] - y[idx::PSI]) - y[idx::DPSI],
            cf[0] * dex + cf[1] * ex - cf[2] * y[idx::DTHETA] - cf[3] * y[idx::THETA],
            cf[4] * dey + cf[5] * ey - cf[6] * y[idx::DPHI] - cf[7] * y[idx::PHI],
        ]
    };
    let s0 = surfaces(&x);
    for i in 0..4 {
        assert!((s0[i] - out.s[i]).abs() < 1e-12, "surface {i} differs");
    }
    let h = 1e-6;
    let x1 = rk4_step(&d, &x, &trig, &out.u, &Wrench::default(), h);
    let s1 = surfaces(&x1);
    for i in 0..4 {
        let measured = (s1[i] - s0[i]) / h;
        let law = -gains.eps[i] * sat(s0[i], gains.boundary_layer) - gains.n[i] * s0[i];
        assert!(
            (measured - law).abs() < 1e-4 * (1.0 + law.abs()),
            "surface {}: ṡ measured {measured}, law {law}",
            i + 1
        );
    }
}

/// The same check must fail when the model is wrong: it is a real check.
#[test]
fn reaching_law_breaks_with_a_wrong_model() {
    let plant = QuadParams::default();
    let model = QuadParams { m: 1.5, ..plant };
    let gains = Gains::default();
    let mut c = Sosmc::new(&model, gains, Placement::default());
    let x: State = [0.0, 0.0, 0.0, 0.0, 0.5, 0.0, 0.6, 0.0, 0.6, 0.0, 0.2, 0.0];
    let r = hover_ref(0.6, 0.6, 0.5, 0.5);
    let trig = Trig::of(&x);
    let out = c.compute(&x, &trig, &r);
    let h = 1e-6;
    let x1 = rk4_step(&plant.derived(), &x, &trig, &out.u, &Wrench::default(), h);
    let s = |y: &State| gains.cz * (r.pos[2] - y[idx::Z]) - y[idx::DZ];
    let measured = (s(&x1) - s(&x)) / h;
    let law = -gains.eps[0] * sat(s(&x), gains.boundary_layer) - gains.n[0] * s(&x);
    assert!((measured - law).abs() > 0.1, "{measured} vs {law}");
}
