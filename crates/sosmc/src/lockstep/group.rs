//! The lockstep driver: up to [`LANES`] runs advance one step at a time side
//! by side, the law, the mixer and the plant on all lanes at once, each
//! run's scalar side ([`Lane`]) on its own. A run that ends (its last step,
//! or divergence) leaves its lane, which takes the next run of the queue; once
//! the queue is empty, ended lanes idle (they keep computing on their last
//! values, and nothing reads them) until every run is done.

use super::lane::{Lane, LawInputs};
use super::lanes::{F4, LANES, M4, State4, lane, set_lane};
use super::metrics::Acc4;
use super::mixer::Mixer4;
use super::pid::Pid4;
use super::plant::{Derived4, Wrench4, rk4_step};
use super::sosmc::{ImplicitSosmc4, Output4, Ref4, Sosmc4};
use super::super_twisting::SuperTwisting4;
use super::trig::{Trig4, fresh_trig};
use crate::actuation::{self, Loop};
use crate::control::ControlOutput;
use crate::control::pid::Pid;
use crate::control::sosmc::{COS_GUARD, Sosmc};
use crate::control::super_twisting::SuperTwisting;
use crate::mixer::Mixed;
use crate::scenario::Scenario;
use crate::sim::{RunOptions, SimResult};
use crate::state::idx;

/// A law the lanes fly: one run's law per lane, computed for all lanes at
/// once with the scalar law's operations ([`Sosmc4`], [`ImplicitSosmc4`], [`Pid4`], [`SuperTwisting4`]).
pub trait Law4: Default {
    /// Puts the law of run `sc` into lane `j` (from its start: no state kept).
    fn load(&mut self, j: usize, sc: &Scenario);
    /// Every lane's output at the measured states `x` (sin/cos `t`), the
    /// references `r` and the control periods `dt`; a law with state (the
    /// PID's integrals) advances it in the lanes of `commit`, those whose
    /// law samples at this step, as the scalar `Controller::compute`.
    fn compute(&mut self, x: &State4, t: &Trig4, r: &Ref4, dt: F4, commit: M4) -> Output4;
}

impl Law4 for Sosmc4 {
    fn load(&mut self, j: usize, sc: &Scenario) {
        let c = &sc.controller;
        self.set_lane(j, &Sosmc::new(&c.model, c.gains, c.placement));
    }
    #[inline(always)]
    fn compute(&mut self, x: &State4, t: &Trig4, r: &Ref4, _dt: F4, _: M4) -> Output4 {
        Sosmc4::compute(self, x, t, r)
    }
}

impl Law4 for Pid4 {
    fn load(&mut self, j: usize, sc: &Scenario) {
        let c = &sc.controller;
        self.set_lane(j, &Pid::new(&c.model, c.pid));
    }
    #[inline(always)]
    fn compute(&mut self, x: &State4, t: &Trig4, r: &Ref4, dt: F4, commit: M4) -> Output4 {
        Pid4::compute(self, x, t, r, dt, commit)
    }
}

impl Law4 for ImplicitSosmc4 {
    fn load(&mut self, j: usize, sc: &Scenario) {
        let c = &sc.controller;
        self.0
            .set_lane(j, &Sosmc::new(&c.model, c.gains, c.placement));
    }
    #[inline(always)]
    fn compute(&mut self, x: &State4, t: &Trig4, r: &Ref4, dt: F4, _: M4) -> Output4 {
        ImplicitSosmc4::compute(self, x, t, r, dt)
    }
}

impl Law4 for SuperTwisting4 {
    fn load(&mut self, j: usize, sc: &Scenario) {
        let c = &sc.controller;
        let law = SuperTwisting::new(&c.model, c.gains, c.placement, c.super_twisting);
        self.set_lane(j, &law);
    }
    #[inline(always)]
    fn compute(&mut self, x: &State4, t: &Trig4, r: &Ref4, dt: F4, commit: M4) -> Output4 {
        SuperTwisting4::compute(self, x, t, r, dt, commit)
    }
}

/// Everything the lanes compute with: the runs' parameters and states.
#[derive(Default)]
struct Vectors<L> {
    plant: Derived4,
    law: L,
    mixer: Mixer4,
    dt: F4,
    x: State4,
    prev_ang: [F4; 3],
    prev_trig: Trig4,
    w: Wrench4,
    law_in: LawInputs,
    /// The divergence checks' bounds on |position|, |velocity| and |rate|,
    /// capped at f64::MAX as in [`crate::sim`]'s filter.
    max_translation: F4,
    max_rate: F4,
    /// The runs' per-step metrics on quiet steps.
    acc: Acc4,
    /// Each lane's control period N·dt (dt in the ideal loop): the law's dt.
    law_dt: F4,
    /// Each lane's output as last sampled: what a lane whose law does not
    /// sample at a step holds (the sampled loop's zero-order hold; kept only
    /// while some lane flies a sampled loop, whose first step samples).
    held: Output4,
    /// Each lane's step number k as f64 (exact: k < 2⁵³), counted on the
    /// lanes (0 at a run's load, +1 a step) rather than converted from each
    /// run's u64 counter every step: a conversion and a lane insert per lane
    /// that wasm `simd128` makes one scalar instruction at a time.
    k: F4,
}

impl<L: Law4> Vectors<L> {
    /// Lane `j` takes the run `sc` from its initial state.
    fn load(&mut self, j: usize, sc: &Scenario) {
        self.plant.set_lane(j, &sc.plant.derived());
        self.law.load(j, sc);
        self.mixer.set_lane(j, &sc.mixer, sc.plant.b, sc.plant.k);
        self.dt.0[j] = sc.dt;
        // The scalar loop's `control_dt`: dt, or N·dt in a sampled loop.
        self.law_dt.0[j] = Loop::new(sc).map_or(sc.dt, |l| l.period as f64 * sc.dt);
        set_lane(&mut self.x, j, &sc.initial);
        self.w.set_lane(j, &crate::plant::Wrench::default());
        self.max_translation.0[j] = sc.limits.max_translation.min(f64::MAX);
        self.max_rate.0[j] = sc.limits.max_rate.min(f64::MAX);
        self.k.0[j] = 0.0;
    }

    /// Per lane, the filter of [`crate::sim`]'s divergence checks: every
    /// state finite and within its bound, and cos φ·cos θ above the guard.
    /// A lane that fails it takes the scalar checks, which name the reason.
    #[inline(always)]
    fn within(&self, x: &State4, trig: &Trig4) -> M4 {
        let mut ok = M4::splat(true);
        for (i, v) in x.iter().enumerate() {
            let bound = match i {
                idx::X | idx::DX | idx::Y | idx::DY | idx::Z | idx::DZ => self.max_translation,
                idx::DPHI | idx::DTHETA | idx::DPSI => self.max_rate,
                _ => F4::splat(f64::MAX),
            };
            ok = ok.and(v.abs().le(bound));
        }
        let cc = trig.cphi * trig.ctheta;
        ok.and(cc.ge(F4::splat(COS_GUARD)))
    }
}

/// Runs every scenario of `runs` (each validated and qualifying, see
/// [`super::qualifies`], all flown by the law `L`) in lockstep on `lanes`
/// lanes (1 to [`LANES`]); results in the order of `runs`.
pub fn run_group<L: Law4>(runs: &[&Scenario], lanes: usize, opts: RunOptions) -> Vec<SimResult> {
    // The ideal loop's groups (the common case) compile without the sampled
    // loop's per-step choices: measured 3 % more instructions with them.
    if runs.iter().any(|sc| actuation::is_active(&sc.mixer)) {
        run_group_on::<L, true>(runs, lanes, opts)
    } else {
        run_group_on::<L, false>(runs, lanes, opts)
    }
}

#[inline(always)]
fn run_group_on<L: Law4, const LOOPED: bool>(
    runs: &[&Scenario],
    lanes: usize,
    opts: RunOptions,
) -> Vec<SimResult> {
    #[cfg(target_arch = "x86_64")]
    if std::is_x86_feature_detected!("avx2") {
        // SAFETY: `run_group_avx2` needs AVX2, which the CPU was just seen to have.
        return unsafe { run_group_avx2::<L, LOOPED>(runs, lanes, opts) };
    }
    run_group_body::<L, LOOPED>(runs, lanes, opts)
}

/// [`run_group_body`] compiled with AVX2 enabled: four f64 lanes in one
/// register (the scalar loop's reason for the same, in [`crate::sim`]).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn run_group_avx2<L: Law4, const LOOPED: bool>(
    runs: &[&Scenario],
    lanes: usize,
    opts: RunOptions,
) -> Vec<SimResult> {
    run_group_body::<L, LOOPED>(runs, lanes, opts)
}

/// Per lane, `fresh` where the law sampled (`sampled`), else `held`.
#[inline(always)]
fn hold(sampled: M4, fresh: &Output4, held: &Output4) -> Output4 {
    let pick = |a: &[F4], b: &[F4], o: &mut [F4]| {
        for i in 0..o.len() {
            o[i] = sampled.select(a[i], b[i]);
        }
    };
    let mut o = Output4::default();
    pick(&fresh.u, &held.u, &mut o.u);
    pick(&fresh.s, &held.s, &mut o.s);
    pick(&fresh.c, &held.c, &mut o.c);
    o
}

/// The run in `slot` has ended: its result goes to its place.
#[cold]
fn retire(slot: &mut Option<Lane>, j: usize, acc: &Acc4, results: &mut [Option<SimResult>]) {
    if let Some(run) = slot.take() {
        let i = run.slot;
        results[i] = Some(run.finish(j, acc));
    }
}

#[inline(always)]
fn run_group_body<L: Law4, const LOOPED: bool>(
    runs: &[&Scenario],
    lanes: usize,
    opts: RunOptions,
) -> Vec<SimResult> {
    let width = lanes.clamp(1, LANES);
    let mut results: Vec<Option<SimResult>> = (0..runs.len()).map(|_| None).collect();
    let mut queue = runs.iter().enumerate();
    let mut slots: [Option<Lane>; LANES] = std::array::from_fn(|_| None);
    let mut v = Vectors::<L>::default();
    loop {
        for j in 0..width {
            if slots[j].is_none()
                && let Some((i, sc)) = queue.next()
            {
                v.load(j, sc);
                slots[j] = Some(Lane::new(i, sc, opts));
            }
        }
        let active = M4::from_fn(|j| slots[j].is_some());
        if !active.any() {
            break;
        }
        // The step start's sin/cos: rotated on from the last step's, fresh
        // (libm) where the run's own loop takes fresh ones.
        let x = v.x;
        // A run that ended this step is out of `slots` before the law runs, so
        // the second pass below sees only the runs that started it.
        let ang = [x[idx::PHI], x[idx::THETA], x[idx::PSI]];
        let fresh = M4::from_fn(|j| slots[j].as_ref().is_none_or(Lane::fresh_trig));
        let inc = [
            ang[0] - v.prev_ang[0],
            ang[1] - v.prev_ang[1],
            ang[2] - v.prev_ang[2],
        ];
        let mut trig = v.prev_trig.shifted_from(&inc, fresh, || ang);
        // The law's states: the true ones, unless some lane measures them
        // with noise (then that lane's are written over by its `start`).
        let noisy = slots.iter().flatten().any(Lane::noisy);
        if noisy {
            v.law_in.x = x;
        }
        v.law_in.t = trig;
        for j in 0..LANES {
            if slots[j].as_ref().is_some_and(Lane::fresh_trig) {
                let t = fresh_trig(&[x[idx::PHI].0[j], x[idx::THETA].0[j], x[idx::PSI].0[j]]);
                trig.set_lane(j, &t);
                v.law_in.t.set_lane(j, &t);
            }
        }
        // After the fresh values: the filter sees each lane's own sin/cos.
        let within = v.within(&x, &trig);
        for j in 0..LANES {
            let Some(run) = slots[j].as_mut() else {
                continue;
            };
            let ok = within.get(j);
            if !run.start(j, &x, &trig.lane(j), ok, &mut v.law_in) {
                retire(&mut slots[j], j, &v.acc, &mut results);
            }
        }
        let law_x = if noisy { &v.law_in.x } else { &x };
        // In the ideal loop every law samples at every step. With a sampled
        // loop in some lane: the lanes whose law samples at this step, the
        // others holding their last output (`Actuation::held`), and each
        // looped lane's u through its run's delay line.
        let looped = LOOPED && slots.iter().flatten().any(Lane::looped);
        let sampled = if looped {
            M4::from_fn(|j| slots[j].as_ref().is_some_and(Lane::sampled))
        } else {
            M4::splat(true)
        };
        let (t, r, dt) = (&v.law_in.t, &v.law_in.r, v.law_dt);
        let out = if !looped {
            v.law.compute(law_x, t, r, dt, sampled)
        } else if !sampled.any() {
            // No lane's law samples (their periods in step): all hold, and
            // a law with state would change none of it.
            v.held
        } else {
            let fresh = v.law.compute(law_x, t, r, dt, sampled);
            v.held = hold(sampled, &fresh, &v.held);
            v.held
        };
        let mixed = if looped {
            let mut u = out.u;
            for j in 0..LANES {
                if let Some(run) = slots[j].as_mut()
                    && let Some(a) = run.applied(lane(&out.u, j), sampled.get(j))
                {
                    for (i, v) in a.into_iter().enumerate() {
                        u[i].0[j] = v;
                    }
                }
            }
            v.mixer.mix(&u)
        } else {
            v.mixer.mix(&out.u)
        };
        // Before the runs' step counters move on: which lanes' metrics are a
        // quiet step on the lanes, and each lane's step.
        let quiet = M4::from_fn(|j| slots[j].as_ref().is_some_and(Lane::quiet));
        // Each running lane's step, as its run's own counter says (idle
        // lanes count on; nothing reads them).
        let k = v.k;
        debug_assert!((0..LANES).all(|j| slots[j].as_ref().is_none_or(|r| r.k as f64 == k.0[j])));
        for j in 0..LANES {
            let Some(run) = slots[j].as_mut() else {
                continue;
            };
            let whole = || ControlOutput {
                u: lane(&out.u, j),
                s: lane(&out.s, j),
                c: lane(&out.c, j),
            };
            let m = || Mixed {
                omega_sq: lane(&mixed.omega_sq, j),
                realisable: mixed.realisable.get(j),
                u: lane(&mixed.u, j),
            };
            if !run.end(j, &x, whole, m, &v.acc, &mut v.w) {
                retire(&mut slots[j], j, &v.acc, &mut results);
            }
        }
        let (e, lobes) = v
            .acc
            .record(k, &x, &v.law_in.r.pos, &out.u, &mixed.u, mixed.realisable);
        for j in 0..LANES {
            let Some(run) = slots[j].as_mut() else {
                continue;
            };
            if !quiet.get(j) {
                run.hand_to_lanes(j, &mut v.acc);
            } else if lobes.get(j) {
                let ej = lane(&e, j);
                run.new_lobes(j, &ej, &mut v.acc);
            }
        }
        let idle = M4::from_fn(|j| slots[j].is_none());
        v.prev_ang = ang;
        v.prev_trig = trig;
        v.x = rk4_step(&v.plant, &x, &trig, &mixed.u, &v.w, v.dt, idle);
        v.k = v.k + 1.0;
    }
    results.into_iter().flatten().collect()
}
