//! The per-step metrics of a lockstep group on the lanes: the update
//! [`crate::metrics::Accumulator::record`] makes at a quiet step (see
//! `metrics::Hot`), for four runs at once.
//!
//! Each run keeps its own [`crate::metrics::Accumulator`] for everything
//! else (segments, steps, windows, lobes). At a step that is not quiet the
//! run takes its values back from the lanes (`Acc4::lane`), the scalar
//! `record` makes the step, and the lanes take the result
//! (`Acc4::set_lane`); a lobe start found on the lanes goes through the
//! scalar tracker the same way. In between, each lane makes the scalar
//! update's operations on the same values in the same order (per axis a,
//! with e = r_a − x_a and m = |e|):
//!
//! ```text
//! Σe² += e·e                        (RMSE; ISE beside it)
//! peak = max(peak, m) by m > peak;  lobe = m if e·sign > 0 and m > lobe
//! IAE += m;  ITAE += n·m  (n = k − k_switch);  last5 = k where m > band5
//! peak2 = max(peak2, (x − target)·dir);  last2 = k where |x − target| > band2
//! Σ|e| += m in the steady-state window;  peak tilt = max(peak, |φ|), max(peak, |θ|)
//! Σu_i² += u_i·u_i;  TV += |u_i − u_i,prev|  (and the applied u's when the mixer clamps)
//! ```
//!
//! so that the values handed back are the scalar run's bit for bit (the
//! lockstep test compares every metric).
//!
//! Step numbers in the "last step outside" fields are whole numbers below
//! 2⁵³ here, exact in f64; −1 stands for "none yet".

use super::lanes::{F4, LANES, M4, State4};
use crate::metrics::{AXIS_STATE, Hot, Tilt};
use crate::state::idx;

/// "No step yet" in the f64 form of a step number.
const NONE: f64 = -1.0;

/// The scalar `u64::MAX` ("never") of the 2 % band's last exit.
const NEVER: u64 = u64::MAX;

fn from_step(k: Option<u64>) -> f64 {
    k.map_or(NONE, |k| k as f64)
}

fn to_step(v: f64) -> Option<u64> {
    (v >= 0.0).then_some(v as u64)
}

/// The quiet-step metrics of every lane (see the module's comment).
#[derive(Clone, Copy, Debug, Default)]
pub struct Acc4 {
    sq: [F4; 4],
    n: [u64; LANES],
    osc_peak: [F4; 4],
    osc_sign: [F4; 4],
    osc_lobe: [F4; 4],
    osc_band: [F4; 4],
    yard_start: F4,
    yard_k_start: [u64; LANES],
    yard_abs: [F4; 4],
    yard_sq: [F4; 4],
    yard_tabs: [F4; 4],
    yard_band: [F4; 4],
    yard_last: [F4; 4],
    step_target: [F4; 4],
    step_dir: [F4; 4],
    step_band: [F4; 4],
    step_peak: [F4; 4],
    step_last: [F4; 4],
    win_sum: [F4; 4],
    win_n: [u64; LANES],
    /// Lanes whose quiet steps add to their steady-state window.
    win_on: M4,
    tilt_phi: F4,
    tilt_theta: F4,
    effort: [F4; 4],
    effort_applied: [F4; 4],
    prev_u: [F4; 4],
    prev_ua: [F4; 4],
    tv: [F4; 2],
    tv_applied: [F4; 2],
    clamps: M4,
    unrealisable: [u64; LANES],
}

/// Writes `s[a]` into lane `j` of `v[a]`.
#[inline(always)]
fn put<const N: usize>(v: &mut [F4; N], j: usize, s: &[f64; N]) {
    for a in 0..N {
        v[a].0[j] = s[a];
    }
}

/// Lane `j` of `v`.
#[inline(always)]
fn get<const N: usize>(v: &[F4; N], j: usize) -> [f64; N] {
    std::array::from_fn(|a| v[a].0[j])
}

impl Acc4 {
    /// Lane `j` takes a run's per-step state; `in_window`: its quiet steps
    /// add to the steady-state window ([`crate::metrics::Accumulator::window_plan`]).
    pub(crate) fn set_lane(&mut self, j: usize, h: &Hot, in_window: bool) {
        put(&mut self.sq, j, &h.sq);
        self.n[j] = h.n;
        put(&mut self.osc_peak, j, &h.osc.peak);
        put(&mut self.osc_sign, j, &h.osc.sign);
        put(&mut self.osc_lobe, j, &h.osc.lobe_peak);
        put(&mut self.osc_band, j, &h.osc.band);
        let y = &h.yard;
        self.yard_start.0[j] = y.k_start as f64;
        self.yard_k_start[j] = y.k_start;
        put(&mut self.yard_abs, j, &y.abs);
        put(&mut self.yard_sq, j, &y.sq);
        put(&mut self.yard_tabs, j, &y.tabs);
        put(&mut self.yard_band, j, &y.band);
        put(&mut self.yard_last, j, &y.last_out.map(from_step));
        put(&mut self.step_target, j, &h.step_target);
        put(&mut self.step_dir, j, &h.step_dir);
        put(&mut self.step_band, j, &h.step_band);
        put(&mut self.step_peak, j, &h.step_peak);
        let last2 = h
            .step_last_outside
            .map(|k| from_step((k != NEVER).then_some(k)));
        put(&mut self.step_last, j, &last2);
        put(&mut self.win_sum, j, &h.win_sum);
        self.win_n[j] = h.win_n;
        self.win_on.set(j, in_window);
        self.tilt_phi.0[j] = h.peak_tilt.phi;
        self.tilt_theta.0[j] = h.peak_tilt.theta;
        put(&mut self.effort, j, &h.effort);
        put(&mut self.effort_applied, j, &h.effort_applied);
        put(&mut self.prev_u, j, &h.prev_u);
        put(&mut self.prev_ua, j, &h.prev_ua);
        put(&mut self.tv, j, &h.tv);
        put(&mut self.tv_applied, j, &h.tv_applied);
        self.clamps.set(j, h.clamps);
        self.unrealisable[j] = h.unrealisable;
    }

    /// Lane `j`'s per-step state, as [`Acc4::set_lane`] takes it.
    pub(crate) fn lane(&self, j: usize) -> Hot {
        let mut osc = crate::oscillation::HotState::default();
        osc.peak = get(&self.osc_peak, j);
        osc.sign = get(&self.osc_sign, j);
        osc.lobe_peak = get(&self.osc_lobe, j);
        osc.band = get(&self.osc_band, j);
        let yard = crate::yardstick::HotState {
            k_start: self.yard_k_start[j],
            abs: get(&self.yard_abs, j),
            sq: get(&self.yard_sq, j),
            tabs: get(&self.yard_tabs, j),
            band: get(&self.yard_band, j),
            last_out: get(&self.yard_last, j).map(to_step),
        };
        Hot {
            sq: get(&self.sq, j),
            n: self.n[j],
            osc,
            yard,
            step_target: get(&self.step_target, j),
            step_dir: get(&self.step_dir, j),
            step_band: get(&self.step_band, j),
            step_peak: get(&self.step_peak, j),
            step_last_outside: get(&self.step_last, j).map(|v| to_step(v).unwrap_or(NEVER)),
            win_sum: get(&self.win_sum, j),
            win_n: self.win_n[j],
            peak_tilt: Tilt {
                phi: self.tilt_phi.0[j],
                theta: self.tilt_theta.0[j],
            },
            effort: get(&self.effort, j),
            effort_applied: get(&self.effort_applied, j),
            prev_u: get(&self.prev_u, j),
            prev_ua: get(&self.prev_ua, j),
            tv: get(&self.tv, j),
            tv_applied: get(&self.tv_applied, j),
            clamps: self.clamps.get(j),
            unrealisable: self.unrealisable[j],
        }
    }

    /// A quiet step on every lane: `k` the step (as f64), `x` the true
    /// states, `r` the reference positions, `u` the commanded and `ua` the
    /// applied inputs, `realisable` the mixer's flags. Lanes that are not
    /// quiet this step compute too, and are overwritten or ignored by the
    /// caller. Returns the errors e and the lanes where some axis leaves its
    /// band with a new sign (a lobe starts: the scalar tracker's
    /// `new_lobes` must follow on those lanes).
    #[inline(always)]
    pub fn record(
        &mut self,
        k: F4,
        x: &State4,
        r: &[F4; 4],
        u: &[F4; 4],
        ua: &[F4; 4],
        realisable: M4,
    ) -> ([F4; 4], M4) {
        let zero = F4::splat(0.0);
        let mut e = [zero; 4];
        let mut fresh = M4::splat(false);
        let n_yard = k - self.yard_start;
        for a in 0..4 {
            let xa = x[AXIS_STATE[a]];
            let ea = r[a] - xa;
            e[a] = ea;
            self.sq[a] = self.sq[a] + ea * ea;
            // Oscillation (`oscillation::Tracker::sample`).
            let m = ea.abs();
            let p = self.osc_peak[a];
            self.osc_peak[a] = m.gt(p).select(m, p);
            let vs = ea * self.osc_sign[a];
            let l = self.osc_lobe[a];
            self.osc_lobe[a] = vs.gt(zero).and(m.gt(l)).select(m, l);
            fresh = fresh.or(m.gt(self.osc_band[a]).and(vs.le(zero)));
            // Yardsticks (`yardstick::Tracker::sample`, with an interval).
            self.yard_abs[a] = self.yard_abs[a] + m;
            self.yard_sq[a] = self.yard_sq[a] + ea * ea;
            self.yard_tabs[a] = self.yard_tabs[a] + n_yard * m;
            self.yard_last[a] = m.gt(self.yard_band[a]).select(k, self.yard_last[a]);
            // The 2 % steps.
            let dev = xa - self.step_target[a];
            self.step_peak[a] = self.step_peak[a].max(dev * self.step_dir[a]);
            self.step_last[a] = dev.abs().gt(self.step_band[a]).select(k, self.step_last[a]);
            // The steady-state window.
            self.win_sum[a] = self.win_on.select(self.win_sum[a] + m, self.win_sum[a]);
        }
        for j in 0..LANES {
            self.n[j] += 1;
            self.win_n[j] += self.win_on.0[j] & 1;
            self.unrealisable[j] += u64::from(!realisable.get(j));
        }
        self.tilt_phi = self.tilt_phi.max(x[idx::PHI].abs());
        self.tilt_theta = self.tilt_theta.max(x[idx::THETA].abs());
        for i in 0..4 {
            self.effort[i] = self.effort[i] + u[i] * u[i];
            let ea = self.effort_applied[i] + ua[i] * ua[i];
            self.effort_applied[i] = self.clamps.select(ea, self.effort_applied[i]);
        }
        for (t, i) in [(0, 1), (1, 2)] {
            self.tv[t] = self.tv[t] + (u[i] - self.prev_u[i]).abs();
            let ta = self.tv_applied[t] + (ua[i] - self.prev_ua[i]).abs();
            self.tv_applied[t] = self.clamps.select(ta, self.tv_applied[t]);
        }
        for i in 0..4 {
            self.prev_ua[i] = self.clamps.select(ua[i], self.prev_ua[i]);
        }
        self.prev_u = *u;
        (e, fresh)
    }
}
