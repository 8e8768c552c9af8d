//! Command-line definitions (clap derive).
//!
//! Two kinds of flags: those that change the *simulation* (`--preset`, `--poles`,
//! `--poles-y`, `--phi`, `--sliding`, `--dt`, `--every`, `--control-rate`, `--delay`,
//! `--motor-tau` and its limits) are fields of the scenario and override
//! what the `--scenario` file says; those that only choose the *output*
//! (`--csv`, `--json`, `--checksum`) exist on the command line only.
//!
//! Flag values are checked here, while parsing, so that a bad value is refused
//! with exit code 2 and a message naming the flag before anything runs.

use clap::{Args, Parser, Subcommand};
use sosmc::batch::Shard;
use sosmc::{ControllerKind, Design, Preset};
use std::path::PathBuf;

#[derive(Debug, Parser)]
#[command(
    name = "sosmc",
    version,
    about = "Second-order sliding-mode control of a quadrotor: run, compare, list presets, benchmark.",
    long_about = None
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run one simulation and print its metrics.
    Run(RunArgs),
    /// Run the same scenario with several pole designs, metrics side by side.
    Compare(CompareArgs),
    /// List the pole presets: polynomial, roots, Hurwitz, ζ and ωn, settling estimate.
    Presets(PresetsArgs),
    /// Time the run in-process (default: the paper's scenario).
    Bench(BenchArgs),
    /// Designed poles and the realised poles of the linearised closed loop, per mode.
    Poles(PolesArgs),
    /// Fly presets or controllers on the same plants drawn around nominal: per-run
    /// rows and each metric's distribution, on all cores (shardable).
    Montecarlo(MonteCarloArgs),
    /// Run a list of scenario files, or one scenario with a list of patches, on
    /// all cores: one row per run (shardable).
    Batch(BatchArgs),
    /// A grid over two parameters of the x–θ polynomial (real, re, im, zeta, wn),
    /// one full run per cell (shardable).
    Sweep(SweepArgs),
    /// Search the x–θ poles (y–φ linked) for the lowest weighted cost, from the presets.
    Optimize(OptimizeArgs),
    /// Join the `--shard` parts of one batch into the file the whole batch gives.
    Merge(MergeArgs),
    /// The gains and parameters a firmware needs (C, Rust or JSON), and its test vectors.
    Export(crate::export::ExportArgs),
    /// Gain, phase and delay margins of the linearised loop per channel, broken at the actuator input.
    Margins(PolesArgs),
    /// Redo the paper's study and write a report (HTML and Markdown with SVG
    /// figures) with a verdict on each of its claims.
    Reproduce(ReproduceArgs),
}

/// Where the scenario comes from and the simulation flags every command shares.
#[derive(Debug, Args)]
pub struct ScenarioArgs {
    /// Scenario JSON file (default: the paper's run, as in assets/scenarios/paper.json).
    #[arg(long, value_name = "FILE")]
    pub scenario: Option<PathBuf>,
    /// Boundary layer Φ of sat(s/Φ), ≥ 0 (0 = pure sign). Sets controller.gains.boundary_layer.
    #[arg(long, value_name = "X", value_parser = non_negative, allow_negative_numbers = true)]
    pub phi: Option<f64>,
    /// Discretisation of the SOSMC's reaching law at the control period: explicit
    /// (the paper's) or implicit (the set-valued sign solved at each sample, no
    /// numerical chattering with --phi 0). Sets controller.gains.sliding.
    #[arg(long, value_name = "FORM", value_parser = sliding)]
    pub sliding: Option<sosmc::Sliding>,
    /// Control period and RK4 step in seconds, > 0. Sets dt.
    #[arg(long, value_name = "S", value_parser = positive, allow_negative_numbers = true)]
    pub dt: Option<f64>,
    /// A reference time series: CSV with columns t,x,y,z,psi (and optionally
    /// vx,vy,vz,dpsi and ax,ay,az,ddpsi). Sets reference.path.
    #[arg(long, value_name = "CSV")]
    pub reference: Option<PathBuf>,
    #[command(flatten)]
    pub actuation: LoopArgs,
}

/// The loop between the law and the plant (default: the paper's ideal loop).
#[derive(Clone, Debug, Default, Args)]
pub struct LoopArgs {
    /// Run the law at HZ (its period a whole number of steps), output held in
    /// between. Sets mixer.control_period = 1/HZ.
    #[arg(long, value_name = "HZ", value_parser = positive, allow_negative_numbers = true)]
    pub control_rate: Option<f64>,
    /// Computation delay, s (≥ 0), from a sample to its output taking effect,
    /// rounded up to whole steps. Sets mixer.delay.
    #[arg(long, value_name = "S", value_parser = non_negative, allow_negative_numbers = true)]
    pub delay: Option<f64>,
    /// Release jitter of the law's samples, s (≥ 0, shorter than the control
    /// period): each sample late by up to S, uniformly, on the step grid.
    /// Sets mixer.jitter (seed: mixer.jitter_seed in the file).
    #[arg(long, value_name = "S", value_parser = non_negative, allow_negative_numbers = true)]
    pub jitter: Option<f64>,
    /// First-order lag of the rotor speeds, time constant in s (> 0). Sets mixer.motor.tau.
    #[arg(long, value_name = "S", value_parser = positive, allow_negative_numbers = true)]
    pub motor_tau: Option<f64>,
    /// Lowest rotor speed, rad/s (≥ 0). Sets mixer.motor.omega_min (needs a motor).
    #[arg(long, value_name = "W", value_parser = non_negative, allow_negative_numbers = true)]
    pub motor_omega_min: Option<f64>,
    /// Highest rotor speed, rad/s (≥ 0). Sets mixer.motor.omega_max (needs a motor).
    #[arg(long, value_name = "W", value_parser = non_negative, allow_negative_numbers = true)]
    pub motor_omega_max: Option<f64>,
    /// Largest rotor acceleration |dω/dt|, rad/s² (> 0). Sets mixer.motor.slew (needs a motor).
    #[arg(long, value_name = "R", value_parser = positive, allow_negative_numbers = true)]
    pub motor_slew: Option<f64>,
    /// What the law sees: `ideal` (the true state) or `kalman` (IMU and
    /// position fixes through the Mahony attitude filter and the Kalman
    /// filter, the file's `sensors` section or its defaults). Sets `sensors`.
    #[arg(long, value_name = "KIND", value_parser = estimator)]
    pub estimator: Option<Estimator>,
}

/// The `--estimator` choice.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Estimator {
    Ideal,
    Kalman,
}

/// The pole design of one run.
#[derive(Debug, Args)]
pub struct DesignArgs {
    /// The feedback law: sosmc (the paper's), pid (the cascaded PID baseline) or
    /// super-twisting (on the SOSMC's surfaces). Sets controller.kind. `firmware` (`run` only): the scenario's law as the
    /// firmware runs it (sosmc-fw in f32, through its C ABI).
    #[arg(long, value_name = "KIND", value_parser = crate::firmware::ControllerChoice::parse)]
    pub controller: Option<crate::firmware::ControllerChoice>,
    /// Pole preset for both channels: reference, table1, s33, eq19, eq19-complex.
    /// Sets controller.placement (y–φ linked to x–θ).
    #[arg(long, value_name = "NAME", value_parser = preset, conflicts_with = "poles")]
    pub preset: Option<Preset>,
    /// Three poles of the x–θ channel, e.g. -2,-2,-2 or -2.2+2.2j,-2.2-2.2j,-0.5.
    /// Sets controller.placement.x_theta and links y–φ to it.
    #[arg(long, value_name = "P1,P2,P3", value_parser = poles, allow_hyphen_values = true)]
    pub poles: Option<PoleSet>,
    /// Three poles of the y–φ channel alone (applied after --preset/--poles).
    /// Sets controller.placement.y_phi.
    #[arg(long, value_name = "P1,P2,P3", value_parser = poles, allow_hyphen_values = true)]
    pub poles_y: Option<PoleSet>,
    /// A shape for both channels: a prototype (binomial, butterworth, bessel, itae,
    /// itae-opt, iae-opt, itae-opt-ff) or a preset's name; at --omega0, else at the
    /// design's own ω0. Applied after --preset/--poles; y–φ linked.
    #[arg(long, value_name = "NAME", value_parser = shape_name, conflicts_with = "poles")]
    pub shape: Option<sosmc::control::shape::ShapeName>,
    /// Re-time the design(s) to this speed ω0 = p0^(1/3) (rad/s, > 0), keeping each
    /// one's shape: `--preset s33 --omega0 2`. Applied last, to both channels.
    #[arg(long, value_name = "W", value_parser = positive, allow_negative_numbers = true)]
    pub omega0: Option<f64>,
}

#[derive(Debug, Args)]
pub struct RunArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    #[command(flatten)]
    pub design: DesignArgs,
    /// Keep one trajectory row every N steps (≥ 1). Sets record_every (default 10).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..))]
    pub every: Option<u32>,
    /// Write the trajectory to this CSV file (output only).
    #[arg(long, value_name = "PATH")]
    pub csv: Option<PathBuf>,
    /// Print one JSON object instead of the table (output only).
    #[arg(long)]
    pub json: bool,
    /// Hash every state of every step and print the hash (output only).
    #[arg(long)]
    pub checksum: bool,
    #[command(flatten)]
    pub firmware: crate::firmware::FirmwareArgs,
}

#[derive(Debug, Args)]
pub struct PolesArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    #[command(flatten)]
    pub design: DesignArgs,
    /// Yaw of the hover point, rad (default: the last waypoint's).
    #[arg(long, value_name = "X", allow_negative_numbers = true, value_parser = number)]
    pub psi: Option<f64>,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Args)]
pub struct CompareArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// A preset to compare (repeat: --preset reference --preset s33).
    #[arg(long = "preset", value_name = "NAME", value_parser = preset)]
    pub presets: Vec<Preset>,
    /// A controller kind to compare with the scenario's own design (repeatable:
    /// --controller sosmc --controller pid; runs after the pole designs).
    #[arg(long = "controller", value_name = "KIND", value_parser = controller_kind)]
    pub controllers: Vec<ControllerKind>,
    /// A pole set to compare, as for `run --poles` (repeatable; runs after the presets).
    #[arg(long = "poles", value_name = "P1,P2,P3", value_parser = poles, allow_hyphen_values = true)]
    pub poles: Vec<PoleSet>,
    /// Print one JSON object {"runs": [...], "best": {...}} instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Hash every state of every step of each run.
    #[arg(long)]
    pub checksum: bool,
}

#[derive(Debug, Args)]
pub struct PresetsArgs {
    /// Print a JSON array instead of the table.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Args)]
pub struct BenchArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    #[command(flatten)]
    pub design: DesignArgs,
    /// Timed runs (≥ 1), after 3 untimed warm-up runs; with --throughput, the runs of each batch.
    #[arg(long, value_name = "N", default_value_t = 50, value_parser = clap::value_parser!(u32).range(1..))]
    pub runs: u32,
    /// Print one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
    /// Quad-steps per second (one vehicle advanced one step) of a batch of --runs, on one
    /// core and on --threads: the scenario's copies and a Monte Carlo mix.
    #[arg(long)]
    pub throughput: bool,
    /// Threads of --throughput's all-core batches (0: one per core).
    #[arg(long, value_name = "N", default_value_t = 0, requires = "throughput")]
    pub threads: usize,
    /// Lanes of --throughput's lockstep batches (1..=4), each timed beside the scalar
    /// batch (one lane); 1: the scalar batches only.
    #[arg(long, value_name = "L", default_value_t = 4, requires = "throughput",
          value_parser = clap::value_parser!(u8).range(1..=4))]
    pub lanes: u8,
}

#[derive(Debug, Args)]
pub struct MonteCarloArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// Plants to draw (≥ 1); each variant flies every one.
    #[arg(long, value_name = "N", default_value_t = 100, value_parser = at_least_one)]
    pub runs: usize,
    /// Mass, inertias and drag each drawn uniformly within ± PCT % of nominal (0..=90).
    /// The controller keeps the nominal model.
    #[arg(long, value_name = "PCT", default_value_t = 10.0, value_parser = spread, allow_negative_numbers = true)]
    pub spread: f64,
    /// A preset to fly (repeatable: --preset s33 --preset reference).
    #[arg(long = "preset", value_name = "NAME", value_parser = preset)]
    pub presets: Vec<Preset>,
    /// A controller kind to fly with the scenario's own design (repeatable; after the presets).
    #[arg(long = "controller", value_name = "KIND", value_parser = controller_kind)]
    pub controllers: Vec<ControllerKind>,
    /// Master seed: the same seed draws the same plants.
    #[arg(long, value_name = "S", default_value_t = 1)]
    pub seed: u64,
    /// Add a constant horizontal wind force drawn uniformly over the disc of this radius, N.
    #[arg(long, value_name = "N", default_value_t = 0.0, value_parser = non_negative, allow_negative_numbers = true)]
    pub wind: f64,
    /// Give each plant its own measurement-noise seed (when the scenario has noise on).
    #[arg(long)]
    pub vary_noise: bool,
    /// Each rotor's lag τ drawn uniformly within ± PCT % of the scenario's (0..=90;
    /// needs a motor lag: --motor-tau or mixer.motor). Adds columns tau1..tau4.
    #[arg(long, value_name = "PCT", default_value_t = 0.0, value_parser = spread, allow_negative_numbers = true)]
    pub motor_tau_spread: f64,
    /// Add to each plant's computation delay one drawn uniformly in [0, S) s
    /// (0..=1; rounded up to whole steps by the loop). Adds a column delay.
    #[arg(long, value_name = "S", default_value_t = 0.0, value_parser = non_negative, allow_negative_numbers = true)]
    pub delay_spread: f64,
    /// Scale the sensors' noises (IMU densities, fixes' σ) of each plant by one
    /// factor within ± PCT % (0..=90; needs sensors: --estimator kalman or a
    /// sensors section). Adds a column sensor_noise.
    #[arg(long, value_name = "PCT", default_value_t = 0.0, value_parser = spread, allow_negative_numbers = true)]
    pub sensor_noise_spread: f64,
    /// Draw each plant's control period within ± PCT % of the scenario's,
    /// rounded to whole integration steps (0..=90; needs a sampled loop:
    /// --control-rate or mixer.control_period). Adds a column control_period.
    #[arg(long, value_name = "PCT", default_value_t = 0.0, value_parser = spread, allow_negative_numbers = true)]
    pub control_rate_spread: f64,
    #[command(flatten)]
    pub out: BatchOutArgs,
}

/// The outputs and slicing every batch command shares.
#[derive(Debug, Args)]
pub struct BatchOutArgs {
    /// Write one row per run (parameters, status, every metric) to this CSV file.
    #[arg(long, value_name = "PATH")]
    pub csv: Option<PathBuf>,
    /// JSON (rows and distributions): alone, on stdout instead of the table; with a PATH, to that file.
    #[arg(long, value_name = "PATH", num_args = 0..=1)]
    pub json: Option<Option<PathBuf>>,
    /// Run only the I-th of N interleaved slices (runs k with k mod N = I-1), for
    /// several machines; join the parts with `sosmc merge`.
    #[arg(long, value_name = "I/N", value_parser = shard)]
    pub shard: Option<Shard>,
    /// Threads (0: one per core).
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub threads: usize,
}

#[derive(Debug, Args)]
pub struct BatchArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// A JSON array of merge patches onto the scenario (`--scenario` or the paper's),
    /// each `{...}` or `{"name": "...", "patch": {...}}`; one run per patch.
    #[arg(long, value_name = "FILE")]
    pub patches: Option<PathBuf>,
    /// Scenario files, one run each (instead of --patches).
    #[arg(value_name = "SCENARIO")]
    pub files: Vec<PathBuf>,
    #[command(flatten)]
    pub out: BatchOutArgs,
}

#[derive(Debug, Args)]
pub struct SweepArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// The x axis: NAME=FROM:TO:COUNT (COUNT 1..=200; either direction), e.g. real=0.5:-3:8.
    /// NAME is a pole parameter (real, re, im, zeta, wn), a speed-and-shape one (omega0,
    /// a2, a1 of λ³ + a2ω0 λ² + a1ω0² λ + ω0³) or a loop one around the scenario's own
    /// design (control_rate Hz, delay s, motor_tau s: as --control-rate, --delay,
    /// --motor-tau; fix_latency s and imu_noise × the defaults, of the sensors);
    /// the axes and holds are of one family.
    #[arg(long, value_name = "NAME=FROM:TO:COUNT", value_parser = axis, allow_hyphen_values = true)]
    pub x: sosmc::sweep::Axis,
    /// The y axis, as --x, e.g. re=-2.2:-4.2:5. Without it, a line along x: one cell at the
    /// base design's value of the family's next free parameter (im, zeta, …; a2, a1, omega0;
    /// delay, control_rate),
    /// e.g. `--preset s33 --x omega0=1:3:9` flies s33's shape at nine speeds.
    #[arg(long, value_name = "NAME=FROM:TO:COUNT", value_parser = axis, allow_hyphen_values = true)]
    pub y: Option<sosmc::sweep::Axis>,
    /// Hold a parameter (repeatable), e.g. im=2.2, zeta=0.7 or omega0=2. What neither the axes
    /// nor --hold give comes from the base design (--preset, or the scenario's): its im first;
    /// for omega0, a2, a1 its speed and shape.
    #[arg(long, value_name = "NAME=VALUE", value_parser = hold, allow_hyphen_values = true)]
    pub hold: Vec<(sosmc::sweep::Param, f64)>,
    /// The base design (what the axes and holds leave open).
    #[arg(long, value_name = "NAME", value_parser = preset)]
    pub preset: Option<Preset>,
    /// The metric the terminal grid shows: a key such as rmse.x, settling_time.x,
    /// peak_tilt.theta, chattering.u2, effort.u2, steady_state_error.x, or `cost`.
    #[arg(long, value_name = "M", default_value = "rmse.x")]
    pub metric: String,
    /// With --metric cost: a weighted sum of metrics, e.g. "rmse.x + rmse.y + 0.01*chattering.u2"
    /// (weights ≥ 0; default rmse.x + rmse.y + 0.001*chattering.u2 + 0.001*chattering.u3
    /// + peak_tilt.phi + peak_tilt.theta).
    #[arg(long, value_name = "EXPR", allow_hyphen_values = true)]
    pub cost: Option<String>,
    #[command(flatten)]
    pub out: BatchOutArgs,
}

#[derive(Debug, Args)]
pub struct OptimizeArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// The cost: a weighted sum of metrics, e.g. "rmse.x + rmse.y + 0.01*chattering.u2"
    /// (weights ≥ 0; default rmse.x + rmse.y + 0.001*chattering.u2 + 0.001*chattering.u3
    /// + peak_tilt.phi + peak_tilt.theta).
    #[arg(long, value_name = "EXPR", allow_hyphen_values = true)]
    pub cost: Option<String>,
    /// Weights set on the cost's terms: NAME=W,... with NAME a metric key or chattering,
    /// tilt, effort, settling, steady (e.g. chattering=0.01,tilt=0 ; 0 drops a term, a
    /// new NAME adds one).
    #[arg(long, value_name = "NAME=W,...", allow_hyphen_values = true)]
    pub weights: Option<String>,
    /// A preset to start from (repeatable; default all five).
    #[arg(long, value_name = "PRESET", value_parser = preset)]
    pub start: Vec<Preset>,
    /// Nelder–Mead runs from the best this many presets.
    #[arg(long, value_name = "K", default_value_t = 2, value_parser = at_least_one)]
    pub starts: usize,
    /// Average the cost over N plants drawn within ±--spread % (seed --seed).
    #[arg(long, value_name = "N", value_parser = at_least_one)]
    pub robust: Option<usize>,
    /// The robust set's spread, % (0..=90).
    #[arg(long, value_name = "PCT", default_value_t = 10.0, value_parser = spread, allow_negative_numbers = true)]
    pub spread: f64,
    /// The robust set's seed.
    #[arg(long, value_name = "S", default_value_t = 1)]
    pub seed: u64,
    /// Evaluations in all, the presets' included.
    #[arg(long, value_name = "K", default_value_t = 300)]
    pub max_evals: usize,
    /// pair (a real pole and a complex pair) or reals (three real poles).
    #[arg(long, value_name = "FORM", default_value = "pair", value_parser = form)]
    pub form: sosmc::optimize::Form,
    /// Bound on the poles' size: |p| ≤ R rad/s.
    #[arg(long, value_name = "R", default_value_t = 10.0, value_parser = positive)]
    pub max_pole: f64,
    /// Least damping of the pair: ζ ≥ Z (0 < Z < 1; 0.7 lets the pair overshoot 4.6 %).
    #[arg(long, value_name = "Z", default_value_t = sosmc::optimize::DEFAULT_MIN_ZETA, allow_negative_numbers = true)]
    pub min_zeta: f64,
    /// Least decay rate of every pole: Re p ≤ −A rad/s (A ≥ 0; 0.4 settles the slowest
    /// mode to 2 % in ln 50/0.4 = 9.8 s).
    #[arg(long, value_name = "A", default_value_t = sosmc::optimize::DEFAULT_MIN_DECAY, allow_negative_numbers = true)]
    pub min_decay: f64,
    /// Print one JSON object (best design, its metrics, each preset's cost, the path).
    #[arg(long)]
    pub json: bool,
    /// Threads for a robust set (0: one per core).
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub threads: usize,
    /// Search the optimum *shape* at this fixed speed ω0 (rad/s, > 0) instead of the
    /// poles: Nelder–Mead over (a2, a1) from the best prototype or preset shape at ω0,
    /// each of them priced too (--cost, --weights, --max-evals apply).
    #[arg(long, value_name = "W", value_parser = positive, allow_negative_numbers = true)]
    pub omega0: Option<f64>,
    /// Instead of a cost: the fastest speed ω0 of every prototype and preset shape within
    /// the bounds (--max-tilt, --realisable), by bisection over ω0 in 0.25…8 rad/s.
    #[arg(long, conflicts_with = "omega0")]
    pub fastest: bool,
    /// With --fastest or --omega0, a hard constraint: the largest peak |φ|, |θ| allowed,
    /// rad (--fastest's default 0.1; --omega0 has none unless given).
    #[arg(long, value_name = "RAD", allow_negative_numbers = true)]
    pub max_tilt: Option<f64>,
    /// With --fastest or --omega0, a hard constraint: no step may ask a rotor for ω² < 0.
    #[arg(long)]
    pub realisable: bool,
    /// With --fastest or --omega0, a hard constraint: every x and y step settles to 2 %
    /// before the next.
    #[arg(long)]
    pub settled: bool,
}

#[derive(Debug, Args)]
pub struct ReproduceArgs {
    /// The folder to write report.html, report.md and the figures into
    /// (refused if it exists and is not empty, unless --force).
    #[arg(long, value_name = "DIR", required_unless_present = "readme_table")]
    pub out: Option<PathBuf>,
    /// Replace the contents of an existing, non-empty --out folder.
    #[arg(long)]
    pub force: bool,
    /// Plants in the Monte Carlo robustness set (each flown by every variant).
    #[arg(long, value_name = "N", default_value_t = sosmc_report::Options::default().draws)]
    pub runs: usize,
    /// Threads (0: one per core).
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub threads: usize,
    /// Print only the README's table (the presets on the paper's scenario) and exit.
    #[arg(long, conflicts_with_all = ["out", "force"])]
    pub readme_table: bool,
}

#[derive(Debug, Args)]
pub struct MergeArgs {
    /// The merged file (written whole, or not at all).
    #[arg(short = 'o', long = "output", value_name = "PATH")]
    pub output: PathBuf,
    /// The parts: the CSV (or JSON) files of `--shard 1/N` … `--shard N/N`, in any order.
    #[arg(value_name = "PART", required = true)]
    pub parts: Vec<PathBuf>,
}

/// Three poles as the user wrote them (the text labels `compare`'s columns).
#[derive(Clone, Debug)]
pub struct PoleSet {
    pub text: String,
    pub design: Design,
}

fn number(s: &str) -> Result<f64, String> {
    let v: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("`{s}` is not a number"))?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(format!("must be a finite number, got `{s}`"))
    }
}

fn positive(s: &str) -> Result<f64, String> {
    let v = number(s)?;
    if v > 0.0 {
        Ok(v)
    } else {
        Err(format!("must be > 0, got {v}"))
    }
}

fn non_negative(s: &str) -> Result<f64, String> {
    let v = number(s)?;
    if v >= 0.0 {
        Ok(v)
    } else {
        Err(format!("must be >= 0, got {v}"))
    }
}

fn at_least_one(s: &str) -> Result<usize, String> {
    let n: usize = s
        .trim()
        .parse()
        .map_err(|_| format!("`{s}` is not a whole number"))?;
    if n == 0 {
        return Err("must be at least 1".into());
    }
    Ok(n)
}

fn spread(s: &str) -> Result<f64, String> {
    let v = number(s)?;
    let max = sosmc::montecarlo::MAX_SPREAD_PCT;
    if (0.0..=max).contains(&v) {
        Ok(v)
    } else {
        Err(format!("must be between 0 and {max} %, got {v}"))
    }
}

fn axis(s: &str) -> Result<sosmc::sweep::Axis, String> {
    sosmc::sweep::Axis::parse(s)
}

fn hold(s: &str) -> Result<(sosmc::sweep::Param, f64), String> {
    let (name, v) = s
        .split_once('=')
        .ok_or_else(|| format!("`{s}` is not NAME=VALUE (e.g. im=2.2)"))?;
    Ok((sosmc::sweep::Param::from_name(name.trim())?, number(v)?))
}

fn form(s: &str) -> Result<sosmc::optimize::Form, String> {
    sosmc::optimize::Form::from_name(s)
}

fn shard(s: &str) -> Result<Shard, String> {
    Shard::parse(s)
}

fn estimator(s: &str) -> Result<Estimator, String> {
    match s {
        "ideal" => Ok(Estimator::Ideal),
        "kalman" => Ok(Estimator::Kalman),
        _ => Err(format!("unknown estimator `{s}` (ideal, kalman)")),
    }
}

fn sliding(s: &str) -> Result<sosmc::Sliding, String> {
    sosmc::Sliding::from_name(s)
}

fn controller_kind(s: &str) -> Result<ControllerKind, String> {
    ControllerKind::from_name(s)
}

fn shape_name(s: &str) -> Result<sosmc::control::shape::ShapeName, String> {
    sosmc::control::shape::ShapeName::from_name(s.trim())
}

fn preset(s: &str) -> Result<Preset, String> {
    Preset::from_name(s.trim())
}

fn poles(s: &str) -> Result<PoleSet, String> {
    let items: Vec<&str> = s.split(',').map(str::trim).collect();
    let design = Design::parse_poles(&items)?;
    Ok(PoleSet {
        text: items.join(","),
        design,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    #[test]
    fn definitions_are_consistent() {
        Cli::command().debug_assert();
    }

    #[test]
    fn flag_values_are_checked() {
        assert!(positive("0").is_err());
        assert!(positive("-1").is_err());
        assert!(positive("inf").is_err());
        assert_eq!(positive("1e-3"), Ok(1e-3));
        assert!(non_negative("nan").is_err());
        assert_eq!(non_negative("0"), Ok(0.0));
        assert!(poles("1,2").is_err());
        assert!(poles("-1,-2,x").is_err());
        let p = poles(" -2.2+2.2j, -2.2-2.2j ,-0.5").expect("a valid pole set");
        assert_eq!(p.design, Preset::Eq19Complex.design());
        assert_eq!(p.text, "-2.2+2.2j,-2.2-2.2j,-0.5");
    }

    #[test]
    fn negative_poles_are_values_not_flags() {
        let cli = Cli::try_parse_from(["sosmc", "run", "--poles", "-1,-2,-3", "--dt", "0.002"])
            .expect("hyphenated poles parse");
        let Command::Run(r) = cli.command else {
            panic!("parsed as another command")
        };
        let p = r.design.poles.expect("poles given");
        assert_eq!(p.design, Design::RealPoles([-1.0, -2.0, -3.0]));
        assert_eq!(r.scenario.dt, Some(0.002));
    }

    #[test]
    fn negative_numbers_reach_the_value_check() {
        let e = Cli::try_parse_from(["sosmc", "run", "--dt", "-1"]).expect_err("dt < 0");
        assert!(e.to_string().contains("must be > 0"), "{e}");
        let e = Cli::try_parse_from(["sosmc", "run", "--phi", "-0.1"]).expect_err("phi < 0");
        assert!(e.to_string().contains("must be >= 0"), "{e}");
    }

    #[test]
    fn loop_flags_parse_and_are_checked() {
        let cli = Cli::try_parse_from([
            "sosmc",
            "run",
            "--control-rate",
            "250",
            "--delay",
            "0.002",
            "--motor-tau",
            "0.02",
            "--motor-omega-max",
            "3",
        ])
        .expect("loop flags parse");
        let Command::Run(r) = cli.command else {
            panic!("parsed as another command")
        };
        let l = &r.scenario.actuation;
        assert_eq!(
            (l.control_rate, l.delay, l.motor_tau, l.motor_omega_max),
            (Some(250.0), Some(0.002), Some(0.02), Some(3.0))
        );
        for (flag, v, want) in [
            ("--delay", "-0.001", "must be >= 0"),
            ("--motor-tau", "0", "must be > 0"),
            ("--control-rate", "-5", "must be > 0"),
        ] {
            let e = Cli::try_parse_from(["sosmc", "run", flag, v]).expect_err(flag);
            assert!(e.to_string().contains(want), "{flag}: {e}");
        }
    }

    #[test]
    fn sliding_parses_and_refuses_other_names() {
        let cli = Cli::try_parse_from(["sosmc", "compare", "--sliding", "implicit"])
            .expect("--sliding implicit parses");
        let Command::Compare(c) = cli.command else {
            panic!("parsed as another command")
        };
        assert_eq!(c.scenario.sliding, Some(sosmc::Sliding::Implicit));
        let e = Cli::try_parse_from(["sosmc", "run", "--sliding", "semi"]).expect_err("bad name");
        assert!(e.to_string().contains("explicit, implicit"), "{e}");
    }

    #[test]
    fn preset_and_poles_conflict() {
        assert!(
            Cli::try_parse_from(["sosmc", "run", "--preset", "s33", "--poles", "-1,-1,-1"])
                .is_err()
        );
    }
}
