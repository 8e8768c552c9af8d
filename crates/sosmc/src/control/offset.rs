//! The static position error a constant horizontal force leaves: what the
//! paper's "small steady-state error" is, once the setpoint is held and a
//! force the thrust does not cancel (a wind, an offset centre of mass) pushes.
//!
//! The force is *unmatched*: it enters ẍ, ÿ (eq. 6 with F/m), not the
//! torque rows, so the tilt has to lean into it and a surface that holds
//! e_x and θ together can only lean by leaving an error. Derivation (derived
//! here from the reading in docs/model.md; small angles, the controller's
//! model equal to the plant, y–φ the same polynomial as x–θ):
//!
//! 1. **Force balance.** At rest ẍ = ÿ = 0. With ẍ ≈ (u1/m)(θ cψ + φ sψ) +
//!    Fx/m and ÿ ≈ (u1/m)(θ sψ − φ cψ) + Fy/m, the matrix [[cψ, sψ], [sψ, −cψ]]
//!    is its own inverse, so θ = −(Fx cψ + Fy sψ)/u1, φ = −(Fx sψ − Fy cψ)/u1.
//! 2. **The surface's rest.** The law computes u3 from the model's ẍ, which
//!    lacks Fx/m, so ṡ3 = −ε3·sat(s3/Φ) − n3·s3 − c1·Fx/m. Inside the boundary
//!    layer sat(s/Φ) = s/Φ, and s3 rests at s3 = −c1·Fx/(m·k3),
//!    k3 = ε3/Φ + n3 (k = ∞ for the pure sign: s3 = 0). Likewise
//!    s4 = −c5·Fy/(m·k4).
//! 3. **The offset.** At rest s3 = c2·e_x − c4·θ, so e_x = (s3 + c4 θ)/c2 with
//!    c4 = p2, c1 = p1/gx, c2 = p0/gx, gx = u1·cψ/m (cφ ≈ 1); the thrust
//!    cancels:
//!
//! ```text
//! e_x = −[p2·cψ·(Fx cψ + Fy sψ) + p1·Fx/k3] / (m·p0)
//! e_y = +[p2·cψ·(Fx sψ − Fy cψ) − p1·Fy/k4] / (m·p0)      (gy = −u1·cψ/m)
//! ```
//!
//! At ψ = 0 both read e = −(F/m)(p2 + p1/k)/p0. The p2/p0 part is the linear
//! on-surface loop's own static gain from an acceleration d = F/m to the
//! error: on s = 0, E(s)/D(s) = −(s + p2)/(s³ + p2 s² + p1 s + p0), which is
//! −p2/p0 at s = 0. The p1/k part is the surface resting off zero inside the
//! boundary layer. Drag does not enter (ẋ = 0 at rest), so the formula holds
//! on the paper's plant with K = 1; the drag-aware placement (c4 = p2 + a9)
//! and the yaw-aligned frame are other loops, not this one.
//!
//! The offset grows with p2/p0 and shrinks as p0 grows: speed (ω0³ = p0)
//! lowers it as 1/ω0², and at a fixed speed it is the shape's a2 that sets it.
//!
//! With the pure sign (Φ = 0) the sampled surface chatters about zero and
//! with it the raw u1 that schedules c1, c2; the flight then rests about 8 %
//! further out than the formula's k = ∞ (the reference at ψ = 0.5 under 0.1 N:
//! 56.7 mm against 52.5 mm), so the formula is for a boundary layer.

use super::placement::Cubic;
use super::sosmc::Gains;

/// The static error (e_x, e_y) = (x_d − x, y_d − y), m, that a constant
/// horizontal world-frame force `force` (N) leaves at yaw `psi` (rad) for a
/// channel polynomial `c` (both channels), mass `m` (kg) and the surfaces'
/// boundary-layer slopes `k` = ε/Φ + n of x–θ and y–φ (+∞ for the pure sign).
/// See the module doc for the derivation.
pub fn static_offset(c: &Cubic, force: [f64; 2], m: f64, psi: f64, k: [f64; 2]) -> [f64; 2] {
    let (s, cs) = (libm::sin(psi), libm::cos(psi));
    let [fx, fy] = force;
    let den = m * c.p0;
    [
        -(c.p2 * cs * (fx * cs + fy * s) + c.p1 * fx / k[0]) / den,
        (c.p2 * cs * (fx * s - fy * cs) - c.p1 * fy / k[1]) / den,
    ]
}

/// The boundary-layer slopes k = ε/Φ + n of the x–θ and y–φ surfaces of
/// the gains `g` (+∞ with the pure sign, Φ = 0, where the surface rests at 0).
pub fn layer_slopes(g: &Gains) -> [f64; 2] {
    if g.boundary_layer > 0.0 {
        [
            g.eps[2] / g.boundary_layer + g.n[2],
            g.eps[3] / g.boundary_layer + g.n[3],
        ]
    } else {
        [f64::INFINITY; 2]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::state::idx;
    use crate::{Preset, Scenario};
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    /// The nonlinear flight's error at the end of a 30 s hold under the force
    /// is the derived offset, signed, to 1 % (x and y, at ψ = 0.5 and 0, a
    /// force along x and one along y, three designs, Φ = 0.05 and 0.1); and
    /// the force matters: without it the error is ~0.
    #[test]
    fn the_flight_rests_at_the_derived_offset() {
        for (p, psi, force, layer) in [
            (Preset::Reference, 0.5, [0.1, 0.0], 0.05),
            (Preset::S33, 0.5, [0.1, 0.0], 0.05),
            (Preset::S33, 0.0, [0.0, -0.08], 0.05),
            (Preset::Eq19Complex, 0.5, [0.05, 0.07], 0.05),
            (Preset::Reference, 0.5, [0.1, 0.0], 0.1),
        ] {
            let mut base = Scenario::default().with_preset(p);
            for w in &mut base.reference.waypoints {
                w.psi = psi;
            }
            base.controller.gains.boundary_layer = layer;
            base.record_every = 1000;
            let sc = base.held_under(force, 30.0);
            let r = crate::run(&sc).expect("flies");
            assert!(!r.outcome.is_diverged(), "{p:?}");
            let end = r.samples.last().expect("a sample");
            let got = [end.r[0] - end.x[idx::X], end.r[1] - end.x[idx::Y]];
            let want = static_offset(
                &p.design().cubic(),
                force,
                sc.plant.m,
                psi,
                layer_slopes(&sc.controller.gains),
            );
            for a in 0..2 {
                let tol = 0.01 * want[0].abs().max(want[1].abs());
                assert!(
                    (got[a] - want[a]).abs() < tol,
                    "{p:?} ψ {psi} F {force:?} Φ {layer}: axis {a} flew {} predicted {}",
                    got[a],
                    want[a]
                );
            }
            // The offset is the force's: the same hold without it stays put.
            let still = crate::run(&base.held_under([0.0, 0.0], 30.0)).expect("flies");
            let e = still.samples.last().expect("a sample");
            assert!((e.r[0] - e.x[idx::X]).abs() < 1e-6, "{p:?}");
        }
    }

    /// The offset is the on-surface loop's static gain plus the layer's part,
    /// and at ψ = 0 it is along the force only.
    #[test]
    fn at_zero_yaw_the_offset_is_p2_over_p0_and_the_layer_part() {
        let c = Preset::Reference.design().cubic();
        let e = static_offset(&c, [0.1, 0.0], 1.1, 0.0, [15.0, 15.0]);
        let want = -(0.1 / 1.1) * (6.0 + 12.0 / 15.0) / 8.0;
        assert!((e[0] - want).abs() < 1e-15, "{e:?}");
        assert_eq!(e[1], 0.0);
        let sign = static_offset(&c, [0.1, 0.0], 1.1, 0.0, [f64::INFINITY; 2]);
        assert!((sign[0] + (0.1 / 1.1) * 6.0 / 8.0).abs() < 1e-15);
    }
}
