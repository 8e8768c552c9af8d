//! The runs behind the report: every preset on the paper's scenario (kept
//! whole, for the figures), the options the lab offers on top of it, the
//! PID baseline, the realised poles, the optimiser's design and a Monte
//! Carlo robustness set. Batches go through the caller's runner, so this
//! file has no threads and no clock.

use sosmc::batch::{Cell, GroupSummary, Row, Spec, Status, Variant, metric_keys, summarise};
use sosmc::control::placement::Design;
use sosmc::linearize::RealisedPoles;
use sosmc::montecarlo::MonteCarlo;
use sosmc::noise::NoiseConfig;
use sosmc::optimize::{Found, Problem, optimize};
use sosmc::table::{MetricRow, Reading, metric_rows};
use sosmc::{ChannelDesign, ControlUpdate, ControllerKind, Outcome, Preset, Scenario, SimResult};

/// What the report runs; [`Options::default`] is what `sosmc reproduce` and
/// the lab's button use.
#[derive(Clone, Debug, PartialEq)]
pub struct Options {
    /// Plants drawn in the robustness set (each flown by every variant).
    pub draws: usize,
    /// ± % of nominal for mass, inertias and drag in the robustness set.
    pub spread_pct: f64,
    /// Largest constant horizontal wind force drawn, N.
    pub wind: f64,
    /// Measurement noise in the robustness set (the README's noisy run's σ),
    /// each plant with its own noise seed.
    pub noise: bool,
    /// Seed of the robustness set.
    pub seed: u64,
    /// The optimiser's evaluations (the five presets included).
    pub optimize_evals: usize,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            draws: 64,
            spread_pct: 20.0,
            wind: 0.1,
            noise: true,
            seed: 1,
            optimize_evals: 60,
        }
    }
}

impl Options {
    /// (setting, problem) for options that cannot run.
    pub fn validate(&self) -> Result<(), (&'static str, String)> {
        if self.draws == 0 {
            return Err(("runs", "must be at least 1".into()));
        }
        if self.draws > 100_000 {
            return Err(("runs", "at most 100000 plants in a report".into()));
        }
        if self.optimize_evals < Preset::ALL.len() + 4 {
            return Err((
                "optimize-evals",
                format!("must be at least {}", Preset::ALL.len() + 4),
            ));
        }
        self.robust_set(Vec::new(), &Scenario::default())
            .validate()
            .or_else(|(k, m)| if k == "variants" { Ok(()) } else { Err((k, m)) })
    }

    /// The noise of the robustness set: σ = 0.002 rad, 0.01 rad/s, 5 mm, 0.01 m/s.
    pub fn noise_config() -> NoiseConfig {
        NoiseConfig {
            seed: 7,
            sigma_angle: 0.002,
            sigma_rate: 0.01,
            sigma_position: 0.005,
            sigma_velocity: 0.01,
        }
    }

    /// Runs in the robustness set: every plant flown by the five presets, the
    /// PID and the optimised design (a progress bar's total for that stage).
    pub fn robustness_runs(&self) -> usize {
        self.draws * (Preset::ALL.len() + 2)
    }

    fn robust_set(&self, variants: Vec<Variant>, _base: &Scenario) -> MonteCarlo {
        let mut mc = MonteCarlo::new(self.draws, self.spread_pct, self.seed, variants);
        mc.wind = self.wind;
        mc.vary_noise = self.noise;
        mc
    }
}

/// One run kept whole.
#[derive(Clone, Debug)]
pub struct Flown {
    pub name: String,
    pub scenario: Scenario,
    pub result: SimResult,
    /// Linearised at hover on the last waypoint (None if that failed).
    pub realised: Option<RealisedPoles>,
}

impl Flown {
    pub fn rows(&self) -> Vec<MetricRow> {
        metric_rows(&self.result.metrics)
    }
    pub fn completed(&self) -> bool {
        !self.result.outcome.is_diverged()
    }
}

/// One run of a batch, as the table shows it.
#[derive(Clone, Debug)]
pub struct Summary {
    pub name: String,
    pub status: Status,
    pub reason: String,
    pub rows: Vec<MetricRow>,
}

impl Summary {
    pub(crate) fn of(row: &Row) -> Self {
        let rows = sosmc::table::catalogue()
            .iter()
            .zip(&row.metrics)
            .map(|(m, c)| {
                let mut m = m.clone();
                m.reading = match c {
                    Cell::Value(v) => Reading::Value(*v),
                    Cell::Never => Reading::Never,
                    Cell::Absent => Reading::Absent,
                };
                m
            })
            .collect();
        Self {
            name: row.group.clone(),
            status: row.status,
            reason: row.reason.clone(),
            rows,
        }
    }
    pub fn completed(&self) -> bool {
        self.status == Status::Ok
    }
}

/// An option of the lab flown by every preset.
#[derive(Clone, Debug)]
pub struct OptionSet {
    /// Short name (`drag-aware`).
    pub name: &'static str,
    /// The scenario field it sets.
    pub field: &'static str,
    pub what: &'static str,
    pub runs: Vec<Summary>,
}

/// The optimiser's result.
#[derive(Clone, Debug)]
pub struct Optimised {
    pub found: Found,
    pub cost: String,
    pub max_pole: f64,
    pub min_zeta: f64,
    pub min_decay: f64,
    /// The region's limits the optimum sits on.
    pub limits: Vec<sosmc::optimize::Limit>,
    pub flown: Flown,
}

/// The robustness set and its distributions.
#[derive(Clone, Debug)]
pub struct Robustness {
    pub study: MonteCarlo,
    pub summaries: Vec<GroupSummary>,
    /// Each variant's own run on the nominal plant (the set's base scenario).
    pub nominal: Vec<Row>,
    /// How far the plants move each variant from that run.
    pub sensitivity: Vec<crate::sensitivity::GroupSensitivity>,
    /// Each preset's stability boundary (the largest plant spread inside the spec).
    pub boundary: Vec<crate::boundary::Boundary>,
}

/// Everything the report shows.
#[derive(Clone, Debug)]
pub struct Study {
    pub options: Options,
    pub base: Scenario,
    pub presets: Vec<Flown>,
    pub option_sets: Vec<OptionSet>,
    pub pid: Summary,
    pub optimised: Optimised,
    pub robustness: Robustness,
    /// Every preset at the reference's speed, the margins, the pure sign.
    pub fair: crate::fair::Fair,
    /// Every preset through each realistic-loop condition.
    pub conditions: Vec<crate::conditions::ConditionRuns>,
    /// The two questions of "optimum".
    pub optimum: crate::optimum::OptimumRuns,
    /// The chattering's lines beside the describing function's cycles.
    pub chattering: Vec<crate::chattering::ChatterRun>,
    /// The runs of the claims' further readings (the static offset, …).
    pub readings: crate::readings::Readings,
}

/// The pose the poles are linearised at: hover on the last waypoint, as `sosmc poles` does.
pub fn hover_pose(sc: &Scenario) -> [f64; 4] {
    sc.reference
        .waypoints
        .last()
        .map_or([0.0; 4], |w| [w.x, w.y, w.z, w.psi])
}

/// `base` flying design `d` with the SOSMC, y–φ linked (as `sosmc compare --preset`).
pub fn with_design(base: &Scenario, d: Design) -> Scenario {
    let mut sc = base.clone();
    sc.controller.placement.x_theta = d;
    sc.controller.placement.y_phi = None;
    sc.controller.kind = ControllerKind::Sosmc;
    sc
}

fn fly(name: &str, sc: Scenario) -> Result<Flown, String> {
    let result = sosmc::run(&sc).map_err(|e| format!("{name}: {e}"))?;
    let realised = sosmc::realised_poles(&sc, hover_pose(&sc)).ok();
    Ok(Flown {
        name: name.to_string(),
        scenario: sc,
        result,
        realised,
    })
}

/// Runs the study. `progress(fraction, what)` is told before each part.
pub fn gather(
    opts: &Options,
    runner: &dyn Fn(&Spec) -> Vec<Row>,
    progress: &mut dyn FnMut(f64, &str),
) -> Result<Study, String> {
    let pending = gather_until_robustness(opts, runner, progress)?;
    progress(ROBUSTNESS_FROM, ROBUSTNESS_STAGE);
    let rows = runner(&pending.spec());
    let study = pending.finish(&rows);
    progress(0.95, "writing the report");
    Ok(study)
}

/// Where the robustness set's batch starts in [`gather`]'s progress (it ends at 0.95).
pub const ROBUSTNESS_FROM: f64 = 0.35;
/// [`gather`]'s words for the robustness set's batch.
pub const ROBUSTNESS_STAGE: &str = "the Monte Carlo robustness set";

/// Everything of the study but the robustness set's runs, and that set: the
/// longest batch by far, which the browser runs on its pool of web workers
/// (every core) rather than in the worker that builds the rest.
#[derive(Clone, Debug)]
pub struct Pending {
    options: Options,
    base: Scenario,
    presets: Vec<Flown>,
    option_sets: Vec<OptionSet>,
    pid: Summary,
    optimised: Optimised,
    fair: crate::fair::Fair,
    conditions: Vec<crate::conditions::ConditionRuns>,
    optimum: crate::optimum::OptimumRuns,
    chattering: Vec<crate::chattering::ChatterRun>,
    readings: crate::readings::Readings,
    study: MonteCarlo,
    robust_nominal: Vec<Row>,
    boundary: Vec<crate::boundary::Boundary>,
}

impl Pending {
    /// The robustness set's batch.
    pub fn spec(&self) -> Spec {
        Spec::MonteCarlo(self.study.clone())
    }

    /// The study, with the batch's rows (in index order).
    pub fn finish(self, rows: &[Row]) -> Study {
        let summaries = summarise(rows, &metric_keys());
        Study {
            options: self.options,
            base: self.base,
            presets: self.presets,
            option_sets: self.option_sets,
            pid: self.pid,
            optimised: self.optimised,
            robustness: Robustness {
                study: self.study,
                summaries,
                sensitivity: crate::sensitivity::of(rows, &self.robust_nominal),
                nominal: self.robust_nominal,
                boundary: self.boundary,
            },
            fair: self.fair,
            conditions: self.conditions,
            optimum: self.optimum,
            chattering: self.chattering,
            readings: self.readings,
        }
    }
}

/// [`gather`] up to the robustness set's batch (progress to 0.35).
pub fn gather_until_robustness(
    opts: &Options,
    runner: &dyn Fn(&Spec) -> Vec<Row>,
    progress: &mut dyn FnMut(f64, &str),
) -> Result<Pending, String> {
    opts.validate().map_err(|(k, m)| format!("--{k}: {m}"))?;
    let base = Scenario::default();
    progress(0.0, "the presets on the paper's scenario");
    let mut presets = Vec::with_capacity(Preset::ALL.len());
    for p in Preset::ALL {
        presets.push(fly(p.name(), with_design(&base, p.design()))?);
    }

    progress(0.1, "the lab's options and the PID baseline");
    let (option_sets, pid_summary) = gather_options(&base, runner)?;

    progress(
        0.15,
        "every preset at the reference's speed, the margins, the pure sign",
    );
    let fair = crate::fair::gather(&base, runner)?;
    progress(
        0.17,
        "every preset through a realistic loop (rate, delay, motors, implicit)",
    );
    let conditions = crate::conditions::gather(&base, runner)?;
    progress(
        0.18,
        "every preset without drag, in §4's condition, and holding the last waypoint under a constant force",
    );
    let readings = crate::readings::gather(&base, runner)?;
    progress(
        0.19,
        "the optimum shape at ω0 = 2 and every shape's fastest speed within the tilt bound",
    );
    let optimum = crate::optimum::gather(&base, runner)?;
    progress(
        0.195,
        "the chattering's lines against the describing function's cycles",
    );
    let chattering = crate::chattering::gather(&base);

    progress(0.2, "the optimiser (Nelder–Mead from the presets)");
    let optimised = gather_optimised(&base, opts, runner)?;

    let mut mc_base = base.clone();
    if opts.noise {
        mc_base.noise = Options::noise_config();
    }
    let mc_variants = robust_variants(&mc_base, &optimised);
    let nominal_spec = Spec::List(
        mc_variants
            .iter()
            .map(|v| Variant {
                name: v.name.clone(),
                scenario: quiet(v.scenario.clone()),
            })
            .collect(),
    );
    let robust_nominal = runner(&nominal_spec);
    progress(
        0.3,
        "each preset's stability boundary (bisection over the plant spread)",
    );
    let designs: Vec<(String, Design)> = Preset::ALL
        .iter()
        .map(|p| (p.name().to_string(), p.design()))
        .collect();
    let boundary = crate::boundary::gather(&base, &designs, runner)?;
    let study = opts.robust_set(mc_variants, &mc_base);
    study
        .validate()
        .map_err(|(k, m)| format!("robustness set: --{k}: {m}"))?;
    Ok(Pending {
        options: opts.clone(),
        base,
        presets,
        option_sets,
        pid: pid_summary,
        optimised,
        fair,
        conditions,
        optimum,
        chattering,
        readings,
        study,
        robust_nominal,
        boundary,
    })
}

/// A batch run's scenario with no trajectory kept: its row needs the metrics only.
fn quiet(mut sc: Scenario) -> Scenario {
    sc.record_every = u32::MAX;
    sc
}

/// The lab's options, each on every preset, and the PID baseline, in one
/// batch: the option sets' rows and the PID's.
fn gather_options(
    base: &Scenario,
    runner: &dyn Fn(&Spec) -> Vec<Row>,
) -> Result<(Vec<OptionSet>, Summary), String> {
    type Setter = fn(&mut Scenario);
    let sets: [(&'static str, &'static str, &'static str, Setter); 3] = [
        (
            "drag-aware",
            "controller.placement.drag_aware",
            "placement that counts the drag a9, a10, so the realised poles are the designed ones",
            |sc| sc.controller.placement.drag_aware = true,
        ),
        (
            "yaw-frame",
            "controller.placement.yaw_frame",
            "position errors in the yaw-aligned frame, which decouples x and y at ψ ≠ 0",
            |sc| sc.controller.placement.yaw_frame = true,
        ),
        (
            "stage",
            "control_update = stage",
            "the control evaluated at every RK4 stage (Simulink's ODE4 on a continuous controller)",
            |sc| sc.control_update = ControlUpdate::Stage,
        ),
    ];
    let mut variants = Vec::new();
    for (name, _, _, set) in &sets {
        for p in Preset::ALL {
            let mut sc = with_design(base, p.design());
            set(&mut sc);
            variants.push(Variant {
                name: format!("{name}/{}", p.name()),
                scenario: quiet(sc),
            });
        }
    }
    let mut pid = base.clone();
    pid.controller.kind = ControllerKind::Pid;
    variants.push(Variant {
        name: "pid".into(),
        scenario: quiet(pid.clone()),
    });
    let spec = Spec::List(variants);
    let rows = runner(&spec);
    if rows.len() != spec.len() {
        return Err(format!(
            "the options batch returned {} of {} runs",
            rows.len(),
            spec.len()
        ));
    }
    let summaries: Vec<Summary> = rows.iter().map(Summary::of).collect();
    let n = Preset::ALL.len();
    let option_sets = sets
        .iter()
        .enumerate()
        .map(|(i, (name, field, what, _))| OptionSet {
            name,
            field,
            what,
            runs: summaries[i * n..(i + 1) * n]
                .iter()
                .zip(Preset::ALL)
                .map(|(s, p)| Summary {
                    name: p.name().into(),
                    ..s.clone()
                })
                .collect(),
        })
        .collect();
    let pid_summary = summaries
        .last()
        .cloned()
        .ok_or_else(|| "the options batch returned no PID run".to_string())?;
    Ok((option_sets, pid_summary))
}

/// The optimiser's design on the nominal plant (Nelder–Mead from the
/// presets, `opts.optimize_evals` evaluations), flown.
fn gather_optimised(
    base: &Scenario,
    opts: &Options,
    runner: &dyn Fn(&Spec) -> Vec<Row>,
) -> Result<Optimised, String> {
    let mut problem = Problem::new(base.clone());
    problem.max_evals = opts.optimize_evals;
    problem
        .validate()
        .map_err(|(k, m)| format!("optimiser: --{k}: {m}"))?;
    let found = optimize(&problem, runner, &mut |_| true);
    let opt_flown = fly("optimised", problem.scenario(found.best.design))?;
    Ok(Optimised {
        cost: sosmc::cost::DEFAULT.to_string(),
        max_pole: problem.max_pole,
        min_zeta: problem.min_zeta,
        min_decay: problem.min_decay,
        limits: problem.limits_at(&found.best.design),
        found,
        flown: opt_flown,
    })
}

/// The robustness set's variants on `mc_base`: every preset, the PID and the
/// optimiser's design.
fn robust_variants(mc_base: &Scenario, optimised: &Optimised) -> Vec<Variant> {
    let mut mc_variants: Vec<Variant> = Preset::ALL
        .iter()
        .map(|p| Variant {
            name: p.name().into(),
            scenario: with_design(mc_base, p.design()),
        })
        .collect();
    let mut mc_pid = mc_base.clone();
    mc_pid.controller.kind = ControllerKind::Pid;
    mc_variants.push(Variant {
        name: "pid".into(),
        scenario: mc_pid,
    });
    mc_variants.push(Variant {
        name: "optimised".into(),
        scenario: with_design(mc_base, optimised.found.best.design),
    });
    mc_variants
}

impl Study {
    pub fn preset(&self, name: &str) -> Option<&Flown> {
        self.presets.iter().find(|f| f.name == name)
    }
}

/// The designed channel of a flown SOSMC.
pub fn designed(f: &Flown) -> ChannelDesign {
    ChannelDesign::of(&f.scenario.controller.placement.x_theta)
}

/// `completed` or `diverged at t s: reason`.
pub fn outcome_text(o: &Outcome) -> String {
    match o {
        Outcome::Completed => "completed".into(),
        Outcome::Diverged { t, reason, .. } => format!("DIVERGED at {t:.3} s: {reason}"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// What the browser does (the robustness set's batch run elsewhere, its
    /// rows handed back) writes the report [`gather`] writes.
    #[test]
    fn the_study_in_two_steps_is_the_study_in_one() {
        let opts = Options {
            draws: 2,
            optimize_evals: 9,
            ..Options::default()
        };
        let runner = |spec: &Spec| sosmc::batch::run_serial(spec, 0..spec.len());
        let whole = gather(&opts, &runner, &mut |_, _| {}).expect("gathered");
        let pending = gather_until_robustness(&opts, &runner, &mut |_, _| {}).expect("pending");
        let spec = pending.spec();
        assert_eq!(
            spec.len(),
            2 * 7,
            "two plants, five presets, the PID and the optimised"
        );
        assert_eq!(spec.len(), opts.robustness_runs());
        let rows = sosmc::batch::run_serial(&spec, 0..spec.len());
        let parts = pending.finish(&rows);
        assert_eq!(
            crate::from_study(&whole).html,
            crate::from_study(&parts).html
        );
    }
}
