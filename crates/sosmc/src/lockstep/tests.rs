//! Every lane of a lockstep group gives its scalar run's result, bit for bit.

use super::tests_on_every_target::lanes_are_scalar_runs;
use super::*;
use crate::disturbance::Gust;
use crate::noise::Pcg32;
use crate::state::idx;
use crate::{Design, Preset, Schedule};

/// A qualifying scenario off the paper's in many directions at once, from
/// `rng`: presets or poles anywhere (some unstable, some too aggressive),
/// Φ = 0 or not, the gains, dt and the duration (so lanes end at different
/// steps), mass and inertia ±30 %, the model's mass off the plant's, noise with
/// its own seed (sometimes huge), wind and a gust, the mixer's clamp, the yaw
/// frame, drag-aware placement, the hover schedule, a tilted, spinning start.
fn random_scenario(rng: &mut Pcg32) -> Scenario {
    let mut u = |a: f64, b: f64| a + (b - a) * rng.next_f64();
    let mut sc = Scenario::default();
    sc.duration = u(0.3, 4.0);
    sc.dt = [1e-3, 5e-4, 2e-3][(u(0.0, 3.0) as usize).min(2)];
    sc.record_every = 1 + u(0.0, 40.0) as u32;
    let pl = &mut sc.controller.placement;
    pl.x_theta = if u(0.0, 1.0) < 0.4 {
        Preset::ALL[(u(0.0, 5.0) as usize).min(4)].design()
    } else {
        Design::RealAndPair {
            real: u(-12.0, 0.5),
            re: u(-12.0, 0.5),
            im: u(0.01, 6.0),
        }
    };
    if u(0.0, 1.0) < 0.2 {
        pl.y_phi = Some(Design::RealAndPair {
            real: u(-6.0, -0.5),
            re: u(-6.0, -0.5),
            im: u(0.01, 3.0),
        });
    }
    pl.yaw_frame = u(0.0, 1.0) < 0.25;
    pl.drag_aware = u(0.0, 1.0) < 0.25;
    if u(0.0, 1.0) < 0.25 {
        pl.schedule = Schedule::Hover;
    }
    let g = &mut sc.controller.gains;
    g.boundary_layer = if u(0.0, 1.0) < 0.2 { 0.0 } else { u(1e-3, 0.3) };
    g.cz = u(0.5, 3.0);
    g.cpsi = u(0.5, 3.0);
    for i in 0..4 {
        g.eps[i] *= u(0.5, 2.0);
        g.n[i] *= u(0.5, 2.0);
    }
    let p = &mut sc.plant;
    p.m *= u(0.7, 1.3);
    p.jx *= u(0.7, 1.3);
    p.jy *= u(0.7, 1.3);
    p.jz *= u(0.7, 1.3);
    sc.controller.model.m *= u(0.8, 1.25);
    if u(0.0, 1.0) < 0.4 {
        sc.noise.seed = u(0.0, 1e6) as u64;
        let big = if u(0.0, 1.0) < 0.2 { 50.0 } else { 1.0 };
        sc.noise.sigma_angle = big * u(0.0, 0.01);
        sc.noise.sigma_rate = big * u(0.0, 0.02);
        sc.noise.sigma_position = u(0.0, 0.01);
        sc.noise.sigma_velocity = u(0.0, 0.01);
    }
    if u(0.0, 1.0) < 0.3 {
        sc.disturbance.wind_force = [u(-1.0, 1.0), u(-1.0, 1.0), u(-0.5, 0.5)];
        sc.disturbance.wind_torque = [u(-0.01, 0.01), 0.0, u(-0.01, 0.01)];
    }
    if u(0.0, 1.0) < 0.2 {
        sc.disturbance.gust = Some(Gust {
            start: u(0.0, 1.0),
            duration: u(0.05, 0.5),
            force: [u(-3.0, 3.0), 0.0, u(-2.0, 2.0)],
            torque: [0.0, u(-0.05, 0.05), 0.0],
        });
    }
    if u(0.0, 1.0) < 0.3 {
        sc.mixer.saturate = true;
        sc.mixer.omega_sq_max = u(0.55, 2.0);
    }
    sc.initial[idx::PHI] = u(-0.6, 0.6);
    sc.initial[idx::DTHETA] = u(-3.0, 3.0);
    sc.initial[idx::DPSI] = u(-1.0, 1.0);
    // The paper's setpoints come at 10 s, 20 s, …: squeezed into the run, so
    // that the metrics see switches (segments, steps, the steady-state
    // windows, lobes) within its few seconds; sometimes a switch that moves
    // nothing, a smooth shape, or a circling path instead.
    let r = &mut sc.reference;
    if u(0.0, 1.0) < 0.7 {
        let squeeze = u(0.01, 0.12);
        for w in &mut r.waypoints {
            w.t *= squeeze;
        }
        if u(0.0, 1.0) < 0.3 {
            let w1 = r.waypoints[1];
            r.waypoints[2] = crate::reference::Waypoint {
                t: r.waypoints[2].t,
                ..w1
            };
        }
        r.transition = u(0.02, 1.0);
        r.shape = crate::reference::Shape::ALL[(u(0.0, 3.0) as usize).min(2)];
    }
    if u(0.0, 1.0) < 0.08 {
        r.path = Some(crate::path::Path::Circle(crate::path::Orbit {
            period: u(1.0, 6.0),
            ..Default::default()
        }));
    }
    sc
}

/// Debug prints every f64 so that it reads back to the same bits (NaN too).
fn bits(r: &Result<SimResult, ScenarioError>) -> String {
    format!("{r:?}")
}

/// 60 random qualifying scenarios of the SOSMC, 16 of the PID, 16 of the
/// super-twisting law, 12 of the SOSMC with implicit sliding and 24 of the
/// four in a sampled loop (some jittered), interleaved with a few the
/// lockstep path does not cover (RK45, per-stage control, motors, sensors)
/// and one
/// refused: on 4, 3 and 2 lanes every result is the scalar run's (outcome,
/// metrics, samples, the checksum of every state at every step), in order.
#[test]
fn lockstep_lanes_equal_scalar_runs() {
    let opts = RunOptions { checksum: true };
    let mut rng = Pcg32::new(2026, 0);
    let mut scs: Vec<Scenario> = (0..60).map(|_| random_scenario(&mut rng)).collect();
    // The PID's lanes: random scenarios flown by it, its gains varied too
    // (some clamp the tilt, some leave it free; the integrals wind and clamp).
    for _ in 0..16 {
        let mut sc = random_scenario(&mut rng);
        sc.controller.kind = ControllerKind::Pid;
        let mut u = |a: f64, b: f64| a + (b - a) * rng.next_f64();
        let g = &mut sc.controller.pid;
        g.kp_xy *= u(0.5, 2.0);
        g.ki_xy *= u(0.0, 3.0);
        g.kp_att *= u(0.5, 1.5);
        g.ki_z *= u(0.0, 3.0);
        g.max_tilt = u(0.05, 0.5);
        g.i_limit = u(0.01, 2.0);
        g.i_band = u(0.01, 1.0);
        let at = (u(0.0, 1.0) * scs.len() as f64) as usize;
        scs.insert(at, sc);
    }
    // The super-twisting's lanes: random scenarios flown by it, k1 and k2
    // varied (some too weak to hold the surfaces, some chattering hard).
    for _ in 0..16 {
        let mut sc = random_scenario(&mut rng);
        sc.controller.kind = ControllerKind::SuperTwisting;
        let mut u = |a: f64, b: f64| a + (b - a) * rng.next_f64();
        let g = &mut sc.controller.super_twisting;
        for i in 0..4 {
            g.k1[i] *= u(0.2, 3.0);
            g.k2[i] *= u(0.0, 3.0);
        }
        let at = (u(0.0, 1.0) * scs.len() as f64) as usize;
        scs.insert(at, sc);
    }
    // The SOSMC's implicit reaching law: random scenarios with it (Φ = 0 in
    // some: the set-valued sign solved at each sample).
    for _ in 0..12 {
        let mut sc = random_scenario(&mut rng);
        sc.controller.gains.sliding = Sliding::Implicit;
        let at = (rng.next_f64() * scs.len() as f64) as usize;
        scs.insert(at, sc);
    }
    // The sampled loop (a control period of 1–6 steps, a delay of 0–3 steps,
    // whole or not): random scenarios of each law with it, the noise drawn
    // and the integrals advanced only at samples.
    for i in 0..24 {
        let mut sc = random_scenario(&mut rng);
        let mut u = |a: f64, b: f64| a + (b - a) * rng.next_f64();
        sc.controller.kind = [
            ControllerKind::Sosmc,
            ControllerKind::Pid,
            ControllerKind::SuperTwisting,
        ][i % 3];
        if i % 4 == 3 {
            sc.controller.gains.sliding = Sliding::Implicit;
        }
        sc.mixer.control_period = Some(sc.dt * (1.0 + u(0.0, 6.0).floor()));
        sc.mixer.delay = if u(0.0, 1.0) < 0.3 {
            0.0
        } else {
            u(0.0, 3.0) * sc.dt
        };
        if i % 3 == 1 {
            // Jitter: each sample up to J late, J below the period.
            let p = sc.mixer.control_period.unwrap_or(sc.dt);
            sc.mixer.jitter = u(0.05, 0.95) * p;
            sc.mixer.jitter_seed = u(0.0, 1e6) as u64;
        }
        let at = (u(0.0, 1.0) * scs.len() as f64) as usize;
        scs.insert(at, sc);
    }
    let mut odd = Scenario::default();
    odd.duration = 1.0;
    let mut rk45 = odd.clone();
    rk45.integrator = Method::Rk45;
    let mut stage = odd.clone();
    stage.control_update = ControlUpdate::Stage;
    let mut motors = odd.clone();
    motors.mixer.motor = Some(crate::actuation::MotorConfig::lag(0.02));
    let mut sampled = odd.clone();
    sampled.mixer.control_period = Some(0.004);
    let mut sensed = odd.clone();
    sensed.sensors = Some(crate::sensing::SensorsConfig::default());
    let mut bad = odd.clone();
    bad.dt = -1.0;
    // Whole paper runs (50 s, every switch, window and lobe), among them.
    let paper = Scenario::default();
    scs.insert(11, paper.clone());
    scs.insert(30, paper.clone().with_preset(Preset::S33));
    let mut clamped = paper;
    clamped.mixer.saturate = true;
    clamped.mixer.omega_sq_max = 0.6;
    scs.insert(45, clamped);
    for (at, sc) in [rk45, stage, motors, sensed, sampled, bad]
        .into_iter()
        .enumerate()
    {
        scs.insert(7 * at + 3, sc);
    }
    let refs: Vec<&Scenario> = scs.iter().collect();
    let scalar: Vec<_> = scs
        .iter()
        .map(|sc| crate::sim::run_with(sc, opts))
        .collect();
    let diverged = scalar
        .iter()
        .filter(|r| r.as_ref().is_ok_and(|r| r.outcome.is_diverged()))
        .count();
    assert!(
        (5..40).contains(&diverged),
        "{diverged} of {} diverged: widen the cases",
        scs.len()
    );
    let lengths: std::collections::BTreeSet<u64> = scalar
        .iter()
        .filter_map(|r| r.as_ref().ok().map(|r| r.steps))
        .collect();
    assert!(lengths.len() > 30, "runs of many lengths");
    // The metrics' events happen within the runs, not only at their ends.
    let metrics = || {
        scalar
            .iter()
            .filter_map(|r| r.as_ref().ok().map(|r| &r.metrics))
    };
    let switched = metrics().filter(|m| m.yardstick_segments.len() > 8).count();
    assert!(switched > 10, "{switched} runs with switches");
    let windows = metrics()
        .filter(|m| m.steady_state_per_switch.len() > 2)
        .count();
    assert!(windows > 10, "{windows} runs with several windows");
    let crossed = metrics()
        .filter(|m| m.oscillation.crossings.iter().flatten().sum::<u64>() > 0)
        .count();
    assert!(crossed > 5, "{crossed} runs with lobes after the first");
    assert!(scalar.iter().any(|r| r.is_err()), "one refused");
    for lanes in [4, 3, 2] {
        let lock = run_all(&refs, lanes, opts);
        assert_eq!(lock.len(), scalar.len());
        for (i, (a, b)) in lock.iter().zip(&scalar).enumerate() {
            assert_eq!(bits(a), bits(b), "{lanes} lanes, case {i}: {:?}", scs[i]);
        }
    }
}

/// The lockstep path is taken: the qualifying scenarios are most of them,
/// and the ones it does not cover are named.
#[test]
fn what_qualifies() {
    let sc = Scenario::default();
    assert!(qualifies(&sc));
    let mut other = sc.clone();
    other.integrator = Method::Rk45;
    assert!(!qualifies(&other));
    let mut other = sc.clone();
    other.mixer.delay = 0.002;
    other.mixer.control_period = Some(0.004);
    assert!(qualifies(&other), "the sampled loop");
    other.mixer.motor = Some(crate::actuation::MotorConfig::lag(0.02));
    assert!(!qualifies(&other), "the rotors' dynamics");
    other.mixer.motor = None;
    other.mixer.jitter = 0.001;
    assert!(qualifies(&other), "jitter");
    let mut twisting = sc.clone();
    twisting.controller.kind = ControllerKind::SuperTwisting;
    assert!(qualifies(&twisting));
    twisting.control_update = ControlUpdate::Stage;
    assert!(!qualifies(&twisting));
    let mut implicit = sc.clone();
    implicit.controller.gains.sliding = Sliding::Implicit;
    assert!(qualifies(&implicit));
    let mut pid = sc.clone();
    pid.controller.kind = ControllerKind::Pid;
    assert!(qualifies(&pid));
    pid.controller.gains.sliding = Sliding::Implicit;
    assert!(qualifies(&pid), "the SOSMC's sliding is not the PID's");
}

/// PID runs fly in lockstep groups of their own beside the SOSMC's, each
/// lane its scalar run bit for bit, and the lanes do take them: the group's
/// law is the PID (its rows are not the SOSMC's).
#[test]
fn pid_runs_fly_in_their_own_lanes() {
    let mut short = Scenario::default();
    short.duration = 4.0;
    let mut pid = short.clone();
    pid.controller.kind = ControllerKind::Pid;
    let mut heavy = pid.clone();
    heavy.plant.m *= 1.2;
    let runs = [&pid, &short, &heavy, &short, &pid, &heavy];
    let lock = lanes_are_scalar_runs(&runs, 4);
    let (a, b) = (
        lock[0].as_ref().expect("pid"),
        lock[1].as_ref().expect("sosmc"),
    );
    assert_ne!(a.checksum, b.checksum);
    assert_eq!(a.samples[10].s, [0.0; 4], "the PID has no surfaces");
}

/// The four laws' runs (the SOSMC explicit and implicit, the PID, the
/// super-twisting), interleaved, fly in groups of their own, each lane
/// its scalar run bit for bit; the super-twisting's lanes carry their
/// integrals (its surfaces' values are not the SOSMC's on the same scenario).
#[test]
fn the_four_laws_fly_in_their_own_lanes() {
    let mut short = Scenario::default();
    short.duration = 4.0;
    let mut st = short.clone();
    st.controller.kind = ControllerKind::SuperTwisting;
    let mut pid = short.clone();
    pid.controller.kind = ControllerKind::Pid;
    let mut strong = st.clone();
    strong.controller.super_twisting.k2 = [3.0, 3.0, 4.0, 4.0];
    let mut implicit = short.clone();
    implicit.controller.gains.sliding = Sliding::Implicit;
    implicit.controller.gains.boundary_layer = 0.0;
    let runs = [
        &st, &short, &pid, &strong, &implicit, &st, &pid, &strong, &short, &implicit, &st,
    ];
    let lock = lanes_are_scalar_runs(&runs, 4);
    let (a, b) = (
        lock[0].as_ref().expect("st"),
        lock[1].as_ref().expect("sosmc"),
    );
    assert_ne!(a.checksum, b.checksum);
    assert_ne!(a.samples[100].s, b.samples[100].s);
}

/// The paper run in a lane of a full group keeps the paper's checksum.
#[test]
fn the_paper_run_in_a_lane_keeps_its_checksum() {
    let paper = Scenario::default();
    let mut short = Scenario::default();
    short.duration = 3.0;
    let runs = [&short, &paper, &short, &short, &short];
    let r = run_all(&runs, 4, RunOptions { checksum: true });
    let paper_result = r[1].as_ref().expect("valid");
    assert_eq!(paper_result.checksum, Some(0x05b3_ecac_beca_dd85));
}
