//! One run's scalar side in a lockstep group: everything of
//! [`crate::sim`]'s loop that is not the law, the mixer or the plant: the
//! step counter and clock, the divergence checks, the checksum, the
//! reference's segments, the measurement noise, the metrics' steps that are
//! not quiet ([`Accumulator`], as in the scalar loop; the quiet ones are made
//! on the lanes, [`super::metrics`], and handed back and forth), the
//! recorded samples and the disturbance.
//!
//! The order of the calls is the scalar loop's, so that every number a run
//! reports is computed from the same values by the same code.

use super::lanes::{State4, lane, set_lane};
use super::metrics::Acc4;
use super::plant::Wrench4;
use super::sosmc::Ref4;
use super::trig::Trig4;
use crate::actuation::{Actuation, Loop};
use crate::control::ControlOutput;
use crate::metrics::Accumulator;
use crate::mixer::Mixed;
use crate::noise::{Pcg32, corrupt};
use crate::reference::{RefSample, Track};
use crate::scenario::Scenario;
use crate::sim::{
    ChannelDesign, FNV_OFFSET, Outcome, RunOptions, Sample, SimResult, TRIG_REFRESH, divergence,
    fnv_state,
};
use crate::state::{State, Trig, idx};

/// What the law sees in every lane: the measured states, their sin/cos
/// and the references.
#[derive(Clone, Copy, Debug, Default)]
pub struct LawInputs {
    pub x: State4,
    pub t: Trig4,
    pub r: Ref4,
}

/// One run in a lane.
pub struct Lane<'a> {
    /// The run's position in the caller's list.
    pub slot: usize,
    sc: &'a Scenario,
    pub k: u64,
    n: u64,
    track: Track,
    acc: Accumulator,
    noisy: bool,
    sigma: State,
    rng: Pcg32,
    disturbed: bool,
    every: u64,
    samples: Vec<Sample>,
    checksum: Option<u64>,
    hint: usize,
    seg: Option<usize>,
    next_switch: u64,
    target: [f64; 4],
    held: Option<RefSample>,
    /// This step's reference sample.
    r: RefSample,
    until_record: u64,
    outcome: Outcome,
    k_end: u64,
    /// The first step from which `acc.record` is not a quiet step
    /// ([`crate::metrics::Hot`]): steps before it are recorded on the lanes.
    quiet_until: u64,
    /// Whether the quiet steps add to the steady-state window.
    in_window: bool,
    /// True while the lanes ([`Acc4`]) hold this run's per-step metrics and
    /// `acc`'s copy of them is stale.
    on_lanes: bool,
    /// A sampled loop (its period, delay line and jitter clock; `None`: the
    /// ideal loop), whose sampling and delay the lanes use as the scalar loop does.
    sampling: Option<Loop>,
}

impl<'a> Lane<'a> {
    /// The run's scalar state before its first step (as `simulate_body` sets it up).
    pub fn new(slot: usize, sc: &'a Scenario, opts: RunOptions) -> Self {
        let dt = sc.dt;
        let n = sc.steps();
        let x0 = sc.initial;
        let start = [x0[idx::X], x0[idx::Y], x0[idx::Z], x0[idx::PSI]];
        let track = Track::new(&sc.reference, dt, start, n as f64 * dt);
        let acc = Accumulator::new(
            &track,
            dt,
            start,
            n,
            sc.mixer.saturate || crate::actuation::is_active(&sc.mixer),
        );
        let every = u64::from(sc.record_every);
        let target = track.target(None);
        Self {
            slot,
            sc,
            k: 0,
            n,
            acc,
            noisy: sc.noise.is_active(),
            sigma: sc.noise.sigmas(),
            rng: Pcg32::new(sc.noise.seed, 0),
            disturbed: !sc.disturbance.is_zero(),
            every,
            samples: Vec::with_capacity((n / every + 2) as usize),
            checksum: opts.checksum.then_some(FNV_OFFSET),
            hint: 0,
            seg: None,
            next_switch: 0,
            target,
            held: None,
            r: RefSample::default(),
            until_record: 0,
            outcome: Outcome::Completed,
            k_end: 0,
            quiet_until: 0,
            in_window: false,
            on_lanes: false,
            sampling: Loop::new(sc),
            track,
        }
    }

    /// True when the law sees a noisy measurement of the state (written into
    /// the law's inputs by [`Lane::start`]), not the state itself.
    #[inline(always)]
    pub fn noisy(&self) -> bool {
        self.noisy
    }

    /// True when the law samples at this step (`Actuation::samples_at`:
    /// every step in the ideal loop, every N-th in a sampled one, at the
    /// release clock's next step in a jittered one).
    #[inline(always)]
    pub fn sampled(&self) -> bool {
        self.sampling.as_ref().is_none_or(|l| l.samples_at(self.k))
    }

    /// True in a sampled loop (a control period or a delay).
    #[inline(always)]
    pub fn looped(&self) -> bool {
        self.sampling.is_some()
    }

    /// In a sampled loop, the u the plant gets at this step (`Loop::actuate`):
    /// the law's output `u` goes on the delay line when the law `sampled`
    /// (and a jittered clock draws its next release), and the line gives
    /// the latest output due. `None` in the ideal loop.
    #[inline(always)]
    pub fn applied(&mut self, u: [f64; 4], sampled: bool) -> Option<[f64; 4]> {
        let k = self.k;
        Some(self.sampling.as_mut()?.delayed(k, sampled, u))
    }

    /// True when this step's sin/cos are fresh libm values, not rotated on.
    #[inline(always)]
    pub fn fresh_trig(&self) -> bool {
        self.k.is_multiple_of(TRIG_REFRESH)
    }

    /// t_k = k·dt, through i64 as in the scalar loop.
    #[inline(always)]
    fn t(&self) -> f64 {
        (self.k as i64) as f64 * self.sc.dt
    }

    /// The step's start in lane `j` with the state `x` and its sin/cos
    /// (`within`: the lanes' filter of the divergence checks passed): the
    /// reference into `law.r` (only when it changes: a held setpoint is
    /// written once per segment), and with noise the measured state and its
    /// sin/cos into `law.x`, `law.t`. False when the run stops here (it
    /// diverged; the reason is kept).
    #[inline(always)]
    pub fn start(
        &mut self,
        j: usize,
        x4: &State4,
        trig: &Trig,
        within: bool,
        law: &mut LawInputs,
    ) -> bool {
        let k = self.k;
        if !within && let Some(reason) = divergence(&lane(x4, j), trig, self.sc) {
            self.outcome = Outcome::Diverged {
                t: self.t(),
                step: k,
                reason,
            };
            return false;
        }
        if let Some(h) = self.checksum.as_mut() {
            *h = fnv_state(*h, &lane(x4, j));
        }
        let mut fresh = false;
        if k >= self.next_switch {
            self.seg = self.track.segment_at(k, self.hint);
            if let Some(s) = self.seg {
                self.hint = s;
            }
            self.next_switch = self.track.next_switch_after(k);
            self.target = self.track.target(self.seg);
            self.held = self
                .track
                .is_constant_in(self.seg)
                .then(|| self.track.sample(k, self.seg));
            fresh = true;
        }
        match self.held {
            Some(r) if fresh => {
                self.r = r;
                law.r.set_lane(j, &r);
            }
            Some(_) => {}
            None => {
                self.r = self.track.sample(k, self.seg);
                law.r.set_lane(j, &self.r);
            }
        }
        // The noise is drawn when the law samples, as in the scalar loop.
        if self.noisy && self.sampled() {
            let xm = corrupt(&mut self.rng, &lane(x4, j), &self.sigma);
            set_lane(&mut law.x, j, &xm);
            law.t.set_lane(j, &Trig::of(&xm));
        }
        true
    }

    /// True when this step's metrics are a quiet step made on the lanes
    /// ([`Acc4::record`]), not by `acc.record`.
    #[inline(always)]
    pub fn quiet(&self) -> bool {
        self.k < self.quiet_until
    }

    /// The step's end, given the law's output and the mixer's: the metrics
    /// (unless the step is quiet: then the lanes make them, see
    /// [`Lane::quiet`]), the sample, and the disturbance over the step into
    /// `w4`; false when this was the run's last step. After a step that was
    /// not quiet, [`Lane::hand_to_lanes`] must follow once the lanes' update is done.
    #[inline(always)]
    pub fn end(
        &mut self,
        j: usize,
        x4: &State4,
        out: impl FnOnce() -> ControlOutput,
        mixed: impl FnOnce() -> Mixed,
        acc4: &Acc4,
        w4: &mut Wrench4,
    ) -> bool {
        let k = self.k;
        let last = k == self.n;
        let sample = self.until_record == 0 || last;
        let quiet = self.quiet();
        let (x, m, o) = if sample || !quiet {
            (lane(x4, j), Some(mixed()), Some(out()))
        } else {
            ([0.0; crate::state::N_STATES], None, None)
        };
        if let (false, Some(m), Some(o)) = (quiet, &m, &o) {
            self.take_from_lanes(j, acc4);
            self.acc.record(
                k,
                &x,
                &self.r.pos,
                self.seg,
                &self.target,
                (!last).then_some((&o.u, &m.u, m.realisable)),
            );
            let (event, adding) = self.acc.window_plan(k);
            self.quiet_until = event.min(self.next_switch).min(self.n);
            self.in_window = adding;
        }
        self.k_end = k + 1;
        if let (true, Some(m), Some(o)) = (sample, m, o) {
            self.until_record = self.every;
            self.samples.push(Sample {
                t: self.t(),
                x,
                u: o.u,
                u_applied: m.u,
                s: o.s,
                c: o.c,
                r: self.r.pos,
                omega_sq: m.omega_sq,
            });
        }
        self.until_record -= 1;
        if last {
            return false;
        }
        // Without a disturbance the lane's wrench stays the zero it was
        // loaded with (the scalar loop's `Wrench::default()`).
        if self.disturbed {
            w4.set_lane(j, &self.sc.disturbance.at(self.t()));
        }
        self.k += 1;
        true
    }

    /// `acc` takes this run's per-step metrics back from lane `j`.
    #[inline(always)]
    fn take_from_lanes(&mut self, j: usize, acc4: &Acc4) {
        if self.on_lanes {
            self.acc.set_hot(&acc4.lane(j));
            self.on_lanes = false;
        }
    }

    /// Lane `j` takes this run's per-step metrics from `acc` (after a step
    /// that was not quiet); a no-op while the lanes hold them.
    #[inline(always)]
    pub fn hand_to_lanes(&mut self, j: usize, acc4: &mut Acc4) {
        if !self.on_lanes {
            acc4.set_lane(j, &self.acc.hot(), self.in_window);
            self.on_lanes = true;
        }
    }

    /// A quiet step on the lanes found lobes starting in this run (errors
    /// `e`): the scalar tracker makes them, as its `sample` would have.
    #[cold]
    pub fn new_lobes(&mut self, j: usize, e: &[f64; 4], acc4: &mut Acc4) {
        self.take_from_lanes(j, acc4);
        self.acc.new_lobes(e);
        self.hand_to_lanes(j, acc4);
    }

    /// The run's result, as `simulate_body` returns it (lane `j` of `acc4`
    /// holds its metrics if the lanes have them).
    pub fn finish(mut self, j: usize, acc4: &Acc4) -> SimResult {
        self.take_from_lanes(j, acc4);
        let pl = self.sc.controller.placement;
        SimResult {
            outcome: self.outcome,
            metrics: self.acc.finish(self.k_end),
            design: [
                ChannelDesign::of(&pl.x_theta),
                ChannelDesign::of(&pl.y_design()),
            ],
            samples: self.samples,
            steps: self.k_end.saturating_sub(1),
            checksum: self.checksum,
            // Lockstep runs see the true state (`qualifies`): no estimate.
            estimated: Vec::new(),
            estimation: None,
        }
    }
}
