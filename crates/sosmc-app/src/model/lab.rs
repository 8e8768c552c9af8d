//! The lab's model: controller A and B flying the same scenario, and their runs.
//!
//! A and B share everything except their controller: which law flies
//! (`controller.kind`, SOSMC or PID) and that law's own settings (the SOSMC's
//! gains and pole placement, the PID's gains). Plant, reference, disturbance,
//! noise, mixer, integrator and the controller's model of the quadrotor (its
//! mass/inertia error is a property of the experiment, set for both) are shared. An edit of one controller re-runs that controller; an edit of the
//! shared part re-runs both. Runs are synchronous: the paper's 50 s run takes a
//! few milliseconds, well inside one frame.
//!
//! A side may also fly its law as the firmware builds it (`sosmc-fw` in f32,
//! [`crate::model::firmware`]): a choice of the lab, not of the scenario, so a
//! scenario file stays the core's (the link carries it beside the scenarios).

pub use super::side::Side;
use sosmc::{ControllerKind, Preset, Scenario, SimResult};
use web_time::Instant;

/// One controller's latest run.
#[derive(Clone, Debug)]
pub struct Run {
    pub result: SimResult,
    /// Wall time of `sosmc::run`, ms.
    pub sim_ms: f64,
    /// Poles of the whole loop (the plant's 12 states, and a PID's integrals)
    /// linearised at hover on the last waypoint, to show beside a SOSMC's
    /// designed ones (None if they could not be computed).
    pub realised: Option<sosmc::RealisedPoles>,
    /// Flown by the firmware's build: the status bits its steps met
    /// (`sosmc_fw::status`); None for the core's law.
    pub firmware_status: Option<u32>,
    /// The loop's stability margins at the same hover, computed the first
    /// time they are asked for ([`Lab::margins`]): a frequency sweep per
    /// channel costs tens of milliseconds, several re-runs' worth, so a
    /// re-run does not pay for it unless the margins are on screen.
    pub margins: std::cell::OnceCell<Result<sosmc::margins::Margins, String>>,
    /// The run's chattering spectrum and its predicted limit cycle, computed
    /// the first time they are asked for ([`Lab::chattering`]): they need the
    /// run flown again with every step recorded.
    pub chattering: std::cell::OnceCell<Result<crate::model::chattering::Chatter, String>>,
}

/// The two scenarios and their runs.
#[derive(Clone, Debug)]
pub struct Lab {
    scenarios: [Scenario; 2],
    runs: [Option<Run>; 2],
    /// Which sides fly their law as the firmware builds it (f32, `sosmc-fw`).
    firmware: [bool; 2],
    /// Why the last run of a side produced no result (scenarios are validated
    /// before they are stored; the firmware refuses per-stage control).
    errors: [Option<String>; 2],
    /// Wall time of the most recent run, ms.
    pub last_sim_ms: f64,
    /// Bumped whenever a run replaces a trajectory, so views rebuild caches only then.
    pub version: u64,
}

impl Default for Lab {
    /// The paper's comparison: A = `reference` poles, B = the §3.3 coefficients.
    fn default() -> Self {
        let base = Scenario::default();
        Self::new(
            base.clone().with_preset(Preset::Reference),
            base.with_preset(Preset::S33),
        )
    }
}

/// The parts of a scenario A and B share: all but the controller's kind and
/// each law's own settings.
pub fn shared_part(sc: &Scenario) -> Scenario {
    let mut s = sc.clone();
    s.controller.kind = Default::default();
    s.controller.pid = Default::default();
    s.controller.super_twisting = Default::default();
    s.controller.gains = Default::default();
    s.controller.placement = Default::default();
    s
}

/// `target` with `from`'s shared part and its own controller (kind, SOSMC
/// gains and placement, PID gains).
pub fn with_shared(target: &Scenario, from: &Scenario) -> Scenario {
    let mut s = from.clone();
    s.controller.kind = target.controller.kind;
    s.controller.pid = target.controller.pid;
    s.controller.super_twisting = target.controller.super_twisting;
    s.controller.gains = target.controller.gains;
    s.controller.placement = target.controller.placement;
    s
}

/// The name the lab shows for a kind of controller.
pub fn kind_label(kind: ControllerKind) -> &'static str {
    match kind {
        ControllerKind::Sosmc => "SOSMC",
        ControllerKind::Pid => "PID",
        ControllerKind::SuperTwisting => "super-twisting",
    }
}

/// The preset a placement equals, if any (both channels linked to its design).
pub fn preset_of(sc: &Scenario) -> Option<Preset> {
    let pl = &sc.controller.placement;
    if pl.y_phi.is_some() {
        return None;
    }
    Preset::ALL.into_iter().find(|p| p.design() == pl.x_theta)
}

/// [`Lab::propose`] on a given pair (a change of several steps is checked
/// step by step on the pairs it would make before any of it is stored).
pub fn propose_in(pair: &[Scenario; 2], side: Side, sc: Scenario) -> Result<[Scenario; 2], String> {
    sc.validate().map_err(|e| e.to_string())?;
    let other = with_shared(&pair[side.other().index()], &sc);
    let mut pair = pair.clone();
    pair[side.index()] = sc;
    pair[side.other().index()] = other;
    Ok(pair)
}

/// `sc` flying the x–θ design `d` (y–φ linked) as a SOSMC: what a sweep's
/// pick and the optimiser's "apply to B" give B.
pub fn with_design(sc: &Scenario, d: sosmc::Design) -> Scenario {
    let mut sc = sc.clone();
    sc.controller.kind = ControllerKind::Sosmc;
    sc.controller.placement.x_theta = d;
    sc.controller.placement.y_phi = None;
    sc
}

impl Lab {
    /// Runs both scenarios. `b`'s shared part is replaced by `a`'s.
    pub fn new(a: Scenario, b: Scenario) -> Self {
        Self::with_firmware(a, b, [false; 2])
    }

    /// [`Lab::new`], with the sides `firmware` marks flying the firmware's build.
    pub fn with_firmware(a: Scenario, b: Scenario, firmware: [bool; 2]) -> Self {
        let b = with_shared(&b, &a);
        let mut lab = Self {
            scenarios: [a, b],
            runs: [None, None],
            firmware,
            errors: [None, None],
            last_sim_ms: 0.0,
            version: 0,
        };
        lab.rerun(Side::A);
        lab.rerun(Side::B);
        lab
    }

    pub fn scenario(&self, side: Side) -> &Scenario {
        &self.scenarios[side.index()]
    }

    pub fn run(&self, side: Side) -> Option<&Run> {
        self.runs[side.index()].as_ref()
    }

    /// `side`'s stability margins of the tilt channels (`sosmc::margins`, the
    /// loop broken at each actuator input, linearised at hover on the last waypoint as the
    /// realised poles are), computed once per run; None without a run.
    pub fn margins(&self, side: Side) -> Option<&Result<sosmc::margins::Margins, String>> {
        let run = self.run(side)?;
        Some(run.margins.get_or_init(|| {
            let sc = self.scenario(side);
            let pose = sc.reference.waypoints.last().map_or([0.0; 4], |w| w.pose());
            sosmc::margins::tilt_margins(sc, pose).map_err(|e| e.to_string())
        }))
    }

    /// `side`'s chattering, measured on its run flown with every step
    /// recorded and predicted by the describing function
    /// ([`crate::model::chattering`]), computed once per run; None without a run.
    pub fn chattering(
        &self,
        side: Side,
    ) -> Option<&Result<crate::model::chattering::Chatter, String>> {
        let run = self.run(side)?;
        Some(run.chattering.get_or_init(|| {
            crate::model::chattering::analyse(self.scenario(side), self.firmware(side))
        }))
    }

    pub fn result(&self, side: Side) -> Option<&SimResult> {
        self.run(side).map(|r| &r.result)
    }

    pub fn error(&self, side: Side) -> Option<&str> {
        self.errors[side.index()].as_deref()
    }

    pub fn preset(&self, side: Side) -> Option<Preset> {
        preset_of(self.scenario(side))
    }

    /// Which law flies `side`.
    pub fn kind(&self, side: Side) -> ControllerKind {
        self.scenario(side).controller.kind
    }

    /// Whether `side` flies its law as the firmware builds it.
    pub fn firmware(&self, side: Side) -> bool {
        self.firmware[side.index()]
    }

    /// Both sides' firmware choice, A then B.
    pub fn firmware_sides(&self) -> [bool; 2] {
        self.firmware
    }

    /// What flies `side`, as the lab names it ("SOSMC", "PID", "SOSMC (firmware f32)").
    pub fn flight_label(&self, side: Side) -> String {
        let kind = kind_label(self.kind(side));
        match (self.firmware(side), self.kind(side)) {
            (false, _) => kind.to_string(),
            (true, ControllerKind::Sosmc) => crate::model::firmware::SOSMC_FIRMWARE_LABEL.into(),
            (true, _) => format!("{kind} (firmware f32)"),
        }
    }

    /// Switches `side` to another of the core's laws (leaving the firmware's
    /// build if it flew that); its other law's settings are kept, so switching
    /// back restores them. Returns the sides re-run (none if `side` already
    /// flies `kind` in the core).
    pub fn set_kind(&mut self, side: Side, kind: ControllerKind) -> Vec<Side> {
        let mut sc = self.scenario(side).clone();
        sc.controller.kind = kind;
        let was_firmware = std::mem::replace(&mut self.firmware[side.index()], false);
        // The kind alone never makes a valid scenario invalid.
        let rerun = self.set(side, sc).unwrap_or_default();
        if was_firmware && !rerun.contains(&side) {
            self.rerun(side);
            return vec![side];
        }
        rerun
    }

    /// Flies `side`'s SOSMC as the firmware builds it (f32, `sosmc-fw`), with
    /// its poles and gains. Refused, changing nothing, where the firmware
    /// cannot fly the scenario (per-stage control). Returns the sides re-run.
    pub fn set_firmware_sosmc(&mut self, side: Side) -> Result<Vec<Side>, String> {
        let mut sc = self.scenario(side).clone();
        sc.controller.kind = ControllerKind::Sosmc;
        if let Some(why) = crate::model::firmware::refusal(&sc) {
            return Err(format!("the firmware cannot fly {}: {why}", side.name()));
        }
        let pair = self.propose(side, sc)?;
        if self.firmware(side) && pair == self.scenarios {
            return Ok(Vec::new());
        }
        self.firmware[side.index()] = true;
        let mut rerun = self.commit(pair);
        if !rerun.contains(&side) {
            self.rerun(side);
            rerun.push(side);
        }
        Ok(rerun)
    }

    /// Runs one side again and times it.
    pub fn rerun(&mut self, side: Side) {
        let t0 = Instant::now();
        let sc = &self.scenarios[side.index()];
        let out = if self.firmware(side) {
            crate::model::firmware::run(sc).map(|(r, st)| (r, Some(st)))
        } else {
            sosmc::run(sc).map(|r| (r, None)).map_err(|e| e.to_string())
        };
        let ms = t0.elapsed().as_secs_f64() * 1e3;
        self.last_sim_ms = ms;
        self.version += 1;
        match out {
            Ok((result, firmware_status)) => {
                let sc = &self.scenarios[side.index()];
                let pose = sc.reference.waypoints.last().map_or([0.0; 4], |w| w.pose());
                let realised = sosmc::realised_poles(sc, pose).ok();
                self.runs[side.index()] = Some(Run {
                    result,
                    sim_ms: ms,
                    realised,
                    firmware_status,
                    margins: std::cell::OnceCell::new(),
                    chattering: std::cell::OnceCell::new(),
                });
                self.errors[side.index()] = None;
            }
            Err(e) => {
                self.runs[side.index()] = None;
                self.errors[side.index()] = Some(e);
            }
        }
    }

    /// Checks a proposed new scenario for `side` without storing it.
    ///
    /// Returns the pair of scenarios that would result: the shared part of the
    /// edited one is copied to the other side.
    pub fn propose(&self, side: Side, sc: Scenario) -> Result<[Scenario; 2], String> {
        propose_in(&self.scenarios, side, sc)
    }

    /// Both scenarios, A then B.
    pub fn scenarios(&self) -> &[Scenario; 2] {
        &self.scenarios
    }

    /// Stores a validated pair of scenarios and re-runs what changed.
    /// Returns which sides were re-run.
    pub fn commit(&mut self, pair: [Scenario; 2]) -> Vec<Side> {
        let mut changed = Vec::new();
        for side in Side::BOTH {
            let i = side.index();
            if pair[i] != self.scenarios[i] {
                changed.push(side);
            }
        }
        let [a, b] = pair;
        self.scenarios = [a, b];
        for side in &changed {
            self.rerun(*side);
        }
        changed
    }

    /// Replaces one side's scenario (validated; the shared part goes to both).
    /// An invalid scenario changes nothing and returns the reason.
    pub fn set(&mut self, side: Side, sc: Scenario) -> Result<Vec<Side>, String> {
        let pair = self.propose(side, sc)?;
        Ok(self.commit(pair))
    }

    /// Sets a side's poles to a preset (both channels linked).
    pub fn set_preset(&mut self, side: Side, p: Preset) -> Vec<Side> {
        let sc = self.scenario(side).clone().with_preset(p);
        // A preset only changes the placement, which is always valid.
        self.set(side, sc).unwrap_or_default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_is_the_papers_comparison() {
        let lab = Lab::default();
        assert_eq!(lab.preset(Side::A), Some(Preset::Reference));
        assert_eq!(lab.preset(Side::B), Some(Preset::S33));
        let (a, b) = (lab.result(Side::A).unwrap(), lab.result(Side::B).unwrap());
        assert_ne!(a.metrics.rmse.x, b.metrics.rmse.x);
    }

    #[test]
    fn controller_edit_reruns_only_its_side() {
        let mut lab = Lab::default();
        let a_before = lab.result(Side::A).unwrap().metrics.clone();
        let mut sc = lab.scenario(Side::B).clone();
        sc.controller.gains.boundary_layer = 0.2;
        let rerun = lab.set(Side::B, sc).unwrap();
        assert_eq!(rerun, vec![Side::B]);
        assert_eq!(lab.result(Side::A).unwrap().metrics, a_before);
    }

    #[test]
    fn shared_edit_goes_to_both() {
        let mut lab = Lab::default();
        let mut sc = lab.scenario(Side::B).clone();
        sc.noise.sigma_angle = 0.01;
        let rerun = lab.set(Side::B, sc).unwrap();
        assert_eq!(rerun, vec![Side::A, Side::B]);
        assert_eq!(lab.scenario(Side::A).noise.sigma_angle, 0.01);
        // B kept its own poles.
        assert_eq!(lab.preset(Side::B), Some(Preset::S33));
    }

    #[test]
    fn the_kind_and_the_pid_gains_belong_to_one_side() {
        let mut lab = Lab::default();
        let a_before = lab.result(Side::A).unwrap().metrics.clone();
        assert_eq!(lab.set_kind(Side::B, ControllerKind::Pid), vec![Side::B]);
        assert_eq!(lab.kind(Side::A), ControllerKind::Sosmc);
        assert_eq!(lab.kind(Side::B), ControllerKind::Pid);
        assert_eq!(lab.result(Side::A).unwrap().metrics, a_before);
        // A PID gain of B stays B's; a shared edit of B keeps A a SOSMC.
        let mut sc = lab.scenario(Side::B).clone();
        sc.controller.pid.kp_xy = 2.0;
        sc.noise.sigma_angle = 0.001;
        assert_eq!(lab.set(Side::B, sc).unwrap(), vec![Side::A, Side::B]);
        assert_eq!(lab.kind(Side::A), ControllerKind::Sosmc);
        assert_eq!(lab.scenario(Side::A).controller.pid.kp_xy, 1.5);
        assert_eq!(lab.scenario(Side::A).noise.sigma_angle, 0.001);
        // Back to the SOSMC: its poles were kept all along.
        lab.set_kind(Side::B, ControllerKind::Sosmc);
        assert_eq!(lab.preset(Side::B), Some(Preset::S33));
        assert_eq!(
            lab.set_kind(Side::B, ControllerKind::Sosmc),
            Vec::<Side>::new()
        );
    }

    #[test]
    fn the_firmware_build_is_a_sides_own_and_leaves_with_a_kind_switch() {
        let mut lab = Lab::default();
        lab.set_kind(Side::B, ControllerKind::Pid);
        let a_before = lab.result(Side::A).unwrap().metrics.clone();
        // From the PID straight to the SOSMC's firmware build: B flies its SOSMC again.
        assert_eq!(lab.set_firmware_sosmc(Side::B), Ok(vec![Side::B]));
        assert!(lab.firmware(Side::B) && !lab.firmware(Side::A));
        assert_eq!(lab.kind(Side::B), ControllerKind::Sosmc);
        assert_eq!(lab.flight_label(Side::B), "SOSMC (firmware f32)");
        assert_eq!(lab.result(Side::A).unwrap().metrics, a_before);
        let fw = lab.result(Side::B).unwrap().metrics.clone();
        // Asked again: nothing to do.
        assert_eq!(lab.set_firmware_sosmc(Side::B), Ok(vec![]));
        // A shared edit re-runs B with the firmware still.
        let mut sc = lab.scenario(Side::A).clone();
        sc.noise.sigma_angle = 0.0;
        lab.set(Side::A, sc).unwrap();
        assert!(lab.firmware(Side::B));
        assert_eq!(lab.result(Side::B).unwrap().metrics, fw);
        // The core's SOSMC: same scenario, so only the build changes, and B re-runs.
        assert_eq!(lab.set_kind(Side::B, ControllerKind::Sosmc), vec![Side::B]);
        assert!(!lab.firmware(Side::B));
        let core = sosmc::run(lab.scenario(Side::B)).unwrap();
        assert_eq!(lab.result(Side::B).unwrap().metrics, core.metrics);
        assert_ne!(core.metrics, fw);
    }

    #[test]
    fn invalid_scenario_changes_nothing() {
        let mut lab = Lab::default();
        let version = lab.version;
        let mut sc = lab.scenario(Side::A).clone();
        sc.plant.m = -1.0;
        let err = lab.set(Side::A, sc).unwrap_err();
        assert!(err.contains("plant.m"), "{err}");
        assert_eq!(lab.version, version);
        assert_eq!(lab.scenario(Side::A).plant.m, 1.1);
    }
}
