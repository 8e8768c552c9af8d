//! Pole placement, checked against the realised closed loop: the eigenvalues of
//! the Jacobian of the whole nonlinear 12-state loop (`sosmc::realised_poles`),
//! not the polynomial the placement formula inverts.
//!
//! What the realised poles should be, derived from eq. 6 and the control law at
//! hover (φ = θ = 0, rates 0, u1 = m·g, position at the reference, yaw ψ0),
//! with the controller's model equal to the plant:
//!
//! - z, ψ: each surface obeys ṡ = −k·s with k = ε/Φ + n (the switching term
//!   sat(s/Φ) has slope 1/Φ at s = 0; with Φ = 0 `realised_poles` leaves it out,
//!   k = n), and on s = 0, ė = −c·e: poles −cz, −k1, −cψ, −k2.
//! - x–θ, y–φ: u3 makes θ̈ satisfy ṡ3 = −k3·s3 exactly (the model's ẍ is the
//!   plant's), likewise u2 for s4, so −k3 and −k4 are poles and the rest is the
//!   loop on s3 = s4 = 0. There, with c = cos ψ0, s = sin ψ0, G = g and drag
//!   a9 = −K4/m, a10 = −K5/m (ë_x = a9·ė_x − ẍ's thrust part, since ė_x = −ẋ):
//!
//!   ```text
//!   ë_x = a9·ė_x − G(c·θ + s·φ)     θ̇ = c1·ė_x + c2·e_x − c4·θ
//!   ë_y = a10·ė_y − G(s·θ − c·φ)    φ̇ = c5·ė_y + c6·e_y − c8·φ
//!   ```
//!
//!   With A = (c1λ + c2)/(λ + c4), B = (c5λ + c6)/(λ + c8), the transforms of
//!   θ and φ are A·E_x and B·E_y; putting them in the first column:
//!
//!   ```text
//!   (λ² − a9λ + G c·A)·E_x + G s·B·E_y = 0
//!   G s·A·E_x + (λ² − a10λ − G c·B)·E_y = 0
//!   ```
//!
//!   Its determinant, times (λ + c4)(λ + c8):
//!
//!   ```text
//!   X(λ)·Y(λ) − G² s²·(c1λ + c2)(c5λ + c6) = 0,
//!   X = (λ² − a9λ)(λ + c4) + G c (c1λ + c2),   Y = (λ² − a10λ)(λ + c8) − G c (c5λ + c6)
//!   ```
//!
//!   The placement aims at G c·c1 = p1, G c·c2 = p0, c4 = p2 (x, gx = G c) and
//!   −G c·c5 = q1, −G c·c6 = q0, c8 = q2 (y, gy = −G c). Without drag X = P and
//!   Y = Q, the designed cubics, and the coupling term is
//!   −G² s²·(p1λ + p0)/(G c)·(q1λ + q0)/(−G c) = +tan²ψ0·(p1λ + p0)(q1λ + q0):
//!
//!   ```text
//!   P(λ)·Q(λ) + tan²ψ0·(p1λ + p0)(q1λ + q0) = 0.
//!   ```
//!
//!   So at ψ0 = 0 the designed poles are realised; at ψ0 ≠ 0 they are not, and
//!   the six roots' product is p0·q0/cos²ψ0. In the yaw frame the errors are
//!   rotated by ψ0 (gx = G, gy = −G) and the coupling vanishes: P·Q at any ψ0.
//!   With drag and the naive placement, X = λ³ + (p2 − a9)λ² + (p1 − a9·p2)λ + p0;
//!   drag-aware placement makes X = P again.
//!
//! The tests compare polynomials, not individual roots: the coefficients of
//! ∏(λ − realised) against the predicted ones, each within a tolerance scaled
//! by the same coefficient of ∏(λ + |realised|). A defective repeated root is
//! found only to ~√ε by any eigen solver, but the coefficients stay accurate.

use sosmc::control::placement::zeta_wn;
use sosmc::{Complex, Design, Gains, Preset, Scenario, realised_poles};

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

/// A real polynomial, coefficients from λ⁰ up.
type Poly = Vec<f64>;

fn mul(a: &[f64], b: &[f64]) -> Poly {
    let mut c = vec![0.0; a.len() + b.len() - 1];
    for (i, x) in a.iter().enumerate() {
        for (j, y) in b.iter().enumerate() {
            c[i + j] += x * y;
        }
    }
    c
}

fn add(a: &[f64], b: &[f64]) -> Poly {
    let mut c = vec![0.0; a.len().max(b.len())];
    for (i, x) in a.iter().enumerate() {
        c[i] += x;
    }
    for (i, y) in b.iter().enumerate() {
        c[i] += y;
    }
    c
}

/// ∏(λ − r_i), complex coefficients from λ⁰ up.
fn from_roots(roots: &[Complex]) -> Vec<Complex> {
    let mut c = vec![Complex::real(1.0)];
    for &r in roots {
        let mut n = vec![Complex::default(); c.len() + 1];
        for (k, &ck) in c.iter().enumerate() {
            n[k + 1] = n[k + 1] + ck;
            n[k] = n[k] - ck * r;
        }
        c = n;
    }
    c
}

/// The designed monic cubic [p0, p1, p2, 1], built here from the poles the
/// design names (or its coefficients, when it gives those).
fn designed(d: &Design) -> Poly {
    let roots = match *d {
        Design::RealPoles(r) => r.map(Complex::real),
        Design::RealAndPair { real, re, im } => [
            Complex::real(real),
            Complex::new(re, im),
            Complex::new(re, -im),
        ],
        Design::Coefficients { p2, p1, p0 } => return vec![p0, p1, p2, 1.0],
    };
    from_roots(&roots).iter().map(|c| c.re).collect()
}

/// The poles of z and ψ and the two surface poles −k3, −k4, as (λ + ·) factors.
fn other_poles(g: &Gains) -> Poly {
    let k = |i: usize| {
        let sw = if g.boundary_layer > 0.0 {
            g.eps[i] / g.boundary_layer
        } else {
            0.0
        };
        sw + g.n[i]
    };
    [g.cz, k(0), g.cpsi, k(1), k(2), k(3)]
        .iter()
        .fold(vec![1.0], |p, r| mul(&p, &[*r, 1.0]))
}

/// Largest coefficient mismatch between ∏(λ − realised) and `want`, each
/// relative to the same coefficient of ∏(λ + |realised|).
fn mismatch(realised: &[Complex], want: &[f64]) -> f64 {
    let got = from_roots(realised);
    let scale = from_roots(
        &realised
            .iter()
            .map(|r| Complex::real(-r.abs()))
            .collect::<Vec<_>>(),
    );
    assert_eq!(got.len(), want.len(), "degree");
    got.iter()
        .zip(want)
        .zip(&scale)
        .map(|((g, w), s)| (g.re - w).abs().max(g.im.abs()) / s.re.max(1e-300))
        .fold(0.0, f64::max)
}

/// A scenario with the two channels' designs, the gains, and drag K4 = K5 = `k`
/// in both the plant and the controller's model.
fn scenario(x: Design, y: Design, gains: Gains, k: f64) -> Scenario {
    let mut s = Scenario::default();
    s.controller.placement.x_theta = x;
    s.controller.placement.y_phi = Some(y);
    s.controller.gains = gains;
    s.plant.drag[3] = k;
    s.plant.drag[4] = k;
    s.controller.model = s.plant;
    s
}

/// The coupled x–y polynomial P·Q + tan²ψ0·(p1λ + p0)(q1λ + q0) (no drag).
fn coupled(p: &[f64], q: &[f64], psi0: f64) -> Poly {
    let t2 = libm::tan(psi0) * libm::tan(psi0);
    let cross = mul(&[p[0], p[1]], &[q[0], q[1]]);
    add(
        &mul(p, q),
        &cross.iter().map(|v| t2 * v).collect::<Vec<_>>(),
    )
}

/// With drag a and the naive placement (c4 = p2, gx·c1 = p1): (λ² − aλ)(λ + p2) + p1λ + p0.
fn naive_drag(p: &[f64], a: f64) -> Poly {
    add(&mul(&[0.0, -a, 1.0], &[p[2], 1.0]), &[p[0], p[1]])
}

/// Tolerance on [`mismatch`]. The Jacobian comes from central differences
/// (h = 1e-6), whose rounding is ~1e-10 of its entries; measured mismatches
/// are ~1e-10, at most 2.6e-9 over the random cases below.
const TOL: f64 = 1e-6;

#[test]
fn presets_are_realised_at_zero_yaw_without_drag() {
    for p in Preset::ALL {
        let d = p.design();
        let s = scenario(d, d, Gains::default(), 0.0);
        let r = realised_poles(&s, [0.6, 0.6, 0.5, 0.0]).expect("valid");
        assert_eq!(r.poles.len(), 12);
        let want = mul(
            &mul(&designed(&d), &designed(&d)),
            &other_poles(&Gains::default()),
        );
        let e = mismatch(&r.poles, &want);
        assert!(e < TOL, "{}: mismatch {e}, poles {:?}", p.name(), r.poles);
    }
}

/// At ψ0 = 0.5 the world-frame law couples the channels: the reference
/// preset's triple −2 is not realised (the product of the six x–y roots is
/// p0·q0/cos²ψ0 = 64/0.770 = 83.1, not 64); the coupled polynomial is. In the
/// yaw frame the designed poles are realised again.
#[test]
fn yaw_couples_the_channels_as_derived_and_the_yaw_frame_undoes_it() {
    let d = Preset::Reference.design();
    let psi0 = 0.5;
    let mut s = scenario(d, d, Gains::default(), 0.0);
    let pose = [0.6, 0.6, 0.5, psi0];
    let p = designed(&d);
    let others = other_poles(&Gains::default());
    let r = realised_poles(&s, pose).expect("valid");
    let e_coupled = mismatch(&r.poles, &mul(&coupled(&p, &p, psi0), &others));
    let e_uncoupled = mismatch(&r.poles, &mul(&mul(&p, &p), &others));
    assert!(e_coupled < TOL, "coupled polynomial: mismatch {e_coupled}");
    // Measured 0.23: the comparison tells the two apart by 9 orders of magnitude.
    assert!(
        e_uncoupled > 1e-3,
        "uncoupled polynomial fits too: {e_uncoupled}"
    );
    // No realised pole is near the designed −2: the nearest is z's and ψ's −1.
    let nearest = r
        .poles
        .iter()
        .map(|z| (*z - Complex::real(-2.0)).abs())
        .fold(f64::INFINITY, f64::min);
    assert!(nearest > 0.5, "−2 realised at ψ0 = {psi0}: {:?}", r.poles);

    s.controller.placement.yaw_frame = true;
    let r = realised_poles(&s, pose).expect("valid");
    let e = mismatch(&r.poles, &mul(&mul(&p, &p), &others));
    assert!(e < TOL, "yaw frame: mismatch {e}, poles {:?}", r.poles);
}

/// With K = 1 (the paper's drag) the naive placement realises
/// (λ² − a9λ)(λ + p2) + p1λ + p0 (eq. 19's complex reading: the designed −0.5
/// moves to −0.334), and the drag-aware one the designed poles.
#[test]
fn drag_aware_placement_puts_the_realised_poles_back() {
    let d = Preset::Eq19Complex.design();
    let a9 = -1.0 / 1.1;
    let p = designed(&d);
    let others = other_poles(&Gains::default());
    let mut s = scenario(d, d, Gains::default(), 1.0);
    let pose = [0.6, 0.6, 0.5, 0.0];
    let slowest = |poles: &[Complex]| poles.iter().map(|z| z.re).fold(f64::MIN, f64::max);

    let r = realised_poles(&s, pose).expect("valid");
    let x = naive_drag(&p, a9);
    assert!(mismatch(&r.poles, &mul(&mul(&x, &x), &others)) < TOL);
    // The designed polynomial does not fit (measured mismatch 0.32).
    assert!(mismatch(&r.poles, &mul(&mul(&p, &p), &others)) > 1e-2);
    let slow = slowest(&r.poles);
    // Measured −0.33361.
    assert!((slow + 0.334).abs() < 0.002, "naive slow pole {slow}");

    s.controller.placement.drag_aware = true;
    let r = realised_poles(&s, pose).expect("valid");
    assert!(mismatch(&r.poles, &mul(&mul(&p, &p), &others)) < TOL);
    let slow = slowest(&r.poles);
    assert!((slow + 0.5).abs() < 1e-6, "drag-aware slow pole {slow}");
}

#[test]
fn complex_pair_has_its_damping() {
    let d = Design::RealAndPair {
        real: -0.5,
        re: -2.2,
        im: 2.2,
    };
    let pair = d.poles()[1];
    let (zeta, wn) = zeta_wn(pair);
    assert!((zeta - std::f64::consts::FRAC_1_SQRT_2).abs() < 1e-12);
    assert!((wn - 2.2 * std::f64::consts::SQRT_2).abs() < 1e-12);
    assert_eq!(pair, Complex::new(-2.2, 2.2));
}

#[cfg(not(target_arch = "wasm32"))]
mod random {
    use super::*;
    use proptest::prelude::*;

    /// Three real poles, a real pole and a pair, or coefficients; stable or not.
    fn design() -> impl Strategy<Value = Design> {
        prop_oneof![
            prop::array::uniform3(-6.0..2.0f64).prop_map(Design::RealPoles),
            (-6.0..2.0f64, -6.0..2.0f64, 0.1..5.0f64)
                .prop_map(|(real, re, im)| Design::RealAndPair { real, re, im }),
            (-5.0..20.0f64, -5.0..40.0f64, -5.0..30.0f64)
                .prop_map(|(p2, p1, p0)| Design::Coefficients { p2, p1, p0 }),
        ]
    }

    fn gains() -> impl Strategy<Value = Gains> {
        (
            0.3..3.0f64,
            0.3..3.0f64,
            prop::array::uniform4(0.0..2.0f64),
            prop::array::uniform4(0.5..8.0f64),
            prop_oneof![Just(0.0), 0.02..0.5f64],
        )
            .prop_map(|(cz, cpsi, eps, n, boundary_layer)| Gains {
                cz,
                cpsi,
                eps,
                n,
                boundary_layer,
                ..Gains::default()
            })
    }

    proptest! {
        #![proptest_config(ProptestConfig {
            cases: 256,
            failure_persistence: None,
            ..ProptestConfig::default()
        })]

        /// ψ0 = 0, no drag: the 12 realised poles are the two designed cubics'
        /// roots, the surface poles and z's and ψ's.
        #[test]
        fn random_designs_are_realised_at_zero_yaw(x in design(), y in design(), g in gains(),
                                                    px in -2.0..2.0f64, pz in 0.1..3.0f64) {
            let s = scenario(x, y, g, 0.0);
            let r = realised_poles(&s, [px, -px, pz, 0.0]).expect("valid");
            let want = mul(&mul(&designed(&x), &designed(&y)), &other_poles(&g));
            let e = mismatch(&r.poles, &want);
            prop_assert!(e < TOL, "mismatch {} for {:?} / {:?}: {:?}", e, x, y, r.poles);
        }

        /// ψ0 ≠ 0, no drag: the coupled polynomial in the world frame, the
        /// designed one in the yaw frame.
        #[test]
        fn random_designs_couple_at_yaw_as_derived(x in design(), y in design(), g in gains(),
                                                   psi0 in prop_oneof![-1.3..-0.05f64, 0.05..1.3f64]) {
            let mut s = scenario(x, y, g, 0.0);
            let pose = [0.6, 0.6, 0.5, psi0];
            let (p, q) = (designed(&x), designed(&y));
            let others = other_poles(&g);
            let r = realised_poles(&s, pose).expect("valid");
            let e = mismatch(&r.poles, &mul(&coupled(&p, &q, psi0), &others));
            prop_assert!(e < TOL, "world frame at ψ0 = {}: mismatch {}", psi0, e);
            s.controller.placement.yaw_frame = true;
            let r = realised_poles(&s, pose).expect("valid");
            let e = mismatch(&r.poles, &mul(&mul(&p, &q), &others));
            prop_assert!(e < TOL, "yaw frame at ψ0 = {}: mismatch {}", psi0, e);
        }

        /// K = 1: drag-aware placement realises the designed poles; the naive
        /// one realises the drag-shifted cubic of the module doc instead.
        #[test]
        fn random_designs_with_drag(x in design(), y in design(), g in gains()) {
            let a = -1.0 / 1.1;
            let mut s = scenario(x, y, g, 1.0);
            let pose = [0.6, 0.6, 0.5, 0.0];
            let (p, q) = (designed(&x), designed(&y));
            let others = other_poles(&g);
            let r = realised_poles(&s, pose).expect("valid");
            let e = mismatch(&r.poles, &mul(&mul(&naive_drag(&p, a), &naive_drag(&q, a)), &others));
            prop_assert!(e < TOL, "naive placement: mismatch {}", e);
            s.controller.placement.drag_aware = true;
            let r = realised_poles(&s, pose).expect("valid");
            let e = mismatch(&r.poles, &mul(&mul(&p, &q), &others));
            prop_assert!(e < TOL, "drag-aware placement: mismatch {}", e);
        }
    }
}
