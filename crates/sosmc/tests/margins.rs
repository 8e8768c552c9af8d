//! Every margin confirmed by simulation of the linearised 12-state loop
//! (the loop `sosmc poles` linearises, split at the actuator): with the
//! channel's gain scaled, or its input delayed, just inside the margin the
//! loop's response decays; just outside it grows.

use sosmc::margins::{Margins, SplitLoop, margins_of, split_loop};
use sosmc::{Preset, Scenario};

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

/// ẋ = A0 x + Σ_{j≠ch} b_j k_j x(t) + gain·b_ch k_ch x(t − delay), from a small
/// perturbation of every state, by RK4 at `steps_per_delay` steps per delay (the
/// delayed signal interpolated linearly between grid points; before t = 0 the
/// history is the initial state). Returns the peak |x| over the last fifth of
/// [0, t_end] divided by the peak over the fifth before it: < 1 decays, > 1 grows.
fn growth(l: &SplitLoop, ch: usize, gain: f64, delay: f64, t_end: f64) -> f64 {
    let n = l.n();
    let mut g = [1.0; 4];
    g[ch] = 0.0;
    let a = l.closed(g);
    let h = if delay > 0.0 { delay / 200.0 } else { 1e-3 }.min(2e-3);
    let lag = if delay > 0.0 {
        (delay / h).round() as usize
    } else {
        0
    };
    let steps = (t_end / h).ceil() as usize;
    let kx = |x: &[f64]| (0..n).map(|j| l.k[ch][j] * x[j]).sum::<f64>();
    let f = |x: &[f64], w: f64| -> Vec<f64> {
        (0..n)
            .map(|i| (0..n).map(|j| a[i][j] * x[j]).sum::<f64>() + gain * l.b[i][ch] * w)
            .collect()
    };
    let mut x = vec![1e-3; n];
    let mut hist = vec![kx(&x)]; // w at grid points 0, h, 2h, …
    let w_at = |hist: &[f64], k: f64| -> f64 {
        // w at grid position k (may be fractional or negative).
        if k <= 0.0 {
            return hist[0];
        }
        let i = k.floor() as usize;
        let fr = k - i as f64;
        let a = hist[i.min(hist.len() - 1)];
        let b = hist[(i + 1).min(hist.len() - 1)];
        a + fr * (b - a)
    };
    let (mut p1, mut p2) = (0.0f64, 0.0f64);
    for s in 0..steps {
        let k = s as f64 - lag as f64;
        let (w0, wm, w1) = if lag == 0 {
            (f64::NAN, f64::NAN, f64::NAN)
        } else {
            (w_at(&hist, k), w_at(&hist, k + 0.5), w_at(&hist, k + 1.0))
        };
        let ww = |x: &[f64], wd: f64| if lag == 0 { kx(x) } else { wd };
        let k1 = f(&x, ww(&x, w0));
        let x2: Vec<f64> = (0..n).map(|i| x[i] + 0.5 * h * k1[i]).collect();
        let k2 = f(&x2, ww(&x2, wm));
        let x3: Vec<f64> = (0..n).map(|i| x[i] + 0.5 * h * k2[i]).collect();
        let k3 = f(&x3, ww(&x3, wm));
        let x4: Vec<f64> = (0..n).map(|i| x[i] + h * k3[i]).collect();
        let k4 = f(&x4, ww(&x4, w1));
        for i in 0..n {
            x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        hist.push(kx(&x));
        let t = (s + 1) as f64 * h;
        let norm = x.iter().map(|v| v * v).sum::<f64>().sqrt();
        if t > 0.6 * t_end && t <= 0.8 * t_end {
            p1 = p1.max(norm);
        } else if t > 0.8 * t_end {
            p2 = p2.max(norm);
        }
    }
    p2 / p1
}

fn paper(p: Preset) -> (Scenario, [f64; 4]) {
    let sc = Scenario::default().with_preset(p);
    let w = sc.reference.waypoints.last().expect("waypoints");
    let pose = [w.x, w.y, w.z, w.psi];
    (sc, pose)
}

#[test]
fn every_margin_is_confirmed_by_simulating_the_linear_loop() {
    for preset in [Preset::Reference, Preset::S33] {
        let (sc, pose) = paper(preset);
        let l = split_loop(&sc, pose).expect("valid");
        let Margins::Stable { channels } = margins_of(&l).expect("finite") else {
            panic!("{} is stable", preset.name());
        };
        assert_eq!(channels.len(), 4);
        let mut checked = 0;
        for (ch, m) in channels.iter().enumerate() {
            // Long enough for 40 periods of the crossing's frequency.
            let period = |w: f64| 2.0 * std::f64::consts::PI / w;
            if let (Some(g), Some(w)) = (m.gain_up, m.gain_up_freq) {
                let t = 40.0 * period(w.max(0.05));
                let inside = growth(&l, ch, 0.95 * g, 0.0, t);
                let outside = growth(&l, ch, 1.05 * g, 0.0, t);
                assert!(
                    inside < 1.0 && outside > 1.0,
                    "{} {} gain {g}: {inside} {outside}",
                    preset.name(),
                    m.channel
                );
                checked += 1;
            }
            if m.gain_up.is_none() {
                // No upper limit: even fifty times the gain stays stable.
                let grows = growth(&l, ch, 50.0, 0.0, 20.0);
                assert!(
                    grows < 1.0,
                    "{} {} at 50× gain: {grows}",
                    preset.name(),
                    m.channel
                );
            }
            if m.gain_down > 0.0 {
                let t = 200.0;
                let inside = growth(&l, ch, 1.05 * m.gain_down, 0.0, t);
                let outside = growth(&l, ch, 0.95 * m.gain_down, 0.0, t);
                assert!(
                    inside < 1.0 && outside > 1.0,
                    "{} {} gain down: {inside} {outside}",
                    preset.name(),
                    m.channel
                );
                checked += 1;
            }
            if let (Some(d), Some(w)) = (m.delay, m.crossover) {
                let t = 40.0 * period(w);
                let inside = growth(&l, ch, 1.0, 0.95 * d, t);
                let outside = growth(&l, ch, 1.0, 1.05 * d, t);
                assert!(
                    inside < 1.0 && outside > 1.0,
                    "{} {} delay {d}: {inside} {outside}",
                    preset.name(),
                    m.channel
                );
                checked += 1;
            }
        }
        assert!(
            checked >= 4,
            "{}: only {checked} margins checked",
            preset.name()
        );
    }
}

#[test]
fn an_unstable_design_has_no_margins() {
    let mut sc = Scenario::default();
    sc.controller.placement.x_theta = sosmc::Design::RealPoles([0.5, -2.0, -2.0]);
    sc.controller.placement.y_phi = None;
    let w = sc.reference.waypoints.last().expect("waypoints");
    let pose = [w.x, w.y, w.z, w.psi];
    let m = sosmc::margins::margins(&sc, pose).expect("valid");
    assert!(
        matches!(m, Margins::Unstable { rightmost } if rightmost.re > 0.0),
        "{m:?}"
    );
}

/// The tilt channels alone are the same numbers as in the whole set.
#[test]
fn the_tilt_margins_are_the_whole_sets_tilt_channels() {
    let (sc, pose) = paper(Preset::S33);
    let all = sosmc::margins::margins(&sc, pose).expect("margins");
    let tilt = sosmc::margins::tilt_margins(&sc, pose).expect("margins");
    let (Margins::Stable { channels: all }, Margins::Stable { channels: tilt }) = (all, tilt)
    else {
        panic!("s33 is stable");
    };
    assert_eq!(tilt.len(), 2);
    for c in &tilt {
        assert!(
            c.channel == "x-theta" || c.channel == "y-phi",
            "{}",
            c.channel
        );
        assert_eq!(Some(c), all.iter().find(|a| a.channel == c.channel));
    }
}
