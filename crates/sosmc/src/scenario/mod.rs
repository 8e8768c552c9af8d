//! A scenario: everything one simulation needs, as serde JSON.
//!
//! Every field has a default (the paper's run), so a file only needs what it
//! changes. Unknown fields are refused, so a typo is an error, not a silent default.

mod held;
pub(crate) mod loop_checks;
pub(crate) mod sensor_checks;

use crate::control::pid::PidGains;
use crate::control::placement::{Design, Preset};
use crate::control::sosmc::{Gains, Placement};
use crate::control::super_twisting::SuperTwistingGains;
use crate::disturbance::DisturbanceConfig;
use crate::integrate::{Method, Rk45Tolerances};
use crate::loop_config::{MixerConfig, SensorsConfig};
use crate::noise::NoiseConfig;
use crate::params::QuadParams;
use crate::reference::ReferenceConfig;
use crate::state::{N_STATES, STATE_NAMES, State};
use serde::{Deserialize, Serialize};

/// Which feedback law flies the plant.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ControllerKind {
    /// The paper's second-order sliding-mode controller (`gains`, `placement`).
    #[default]
    Sosmc,
    /// The cascaded PID baseline (`pid`).
    Pid,
    /// Super-twisting on the SOSMC's surfaces (`gains.cz`, `gains.cpsi`,
    /// `placement`; its own `super_twisting` gains).
    #[serde(rename = "super-twisting", alias = "super_twisting")]
    SuperTwisting,
}

impl ControllerKind {
    pub const ALL: [ControllerKind; 3] = [
        ControllerKind::Sosmc,
        ControllerKind::Pid,
        ControllerKind::SuperTwisting,
    ];

    /// The scenario's (and the CLI's) name for it.
    pub fn name(self) -> &'static str {
        match self {
            ControllerKind::Sosmc => "sosmc",
            ControllerKind::Pid => "pid",
            ControllerKind::SuperTwisting => "super-twisting",
        }
    }

    /// True for the laws on the SOSMC's placed surfaces (the designed
    /// polynomials are theirs): `sosmc` and `super-twisting`.
    pub fn has_surfaces(self) -> bool {
        self != ControllerKind::Pid
    }

    pub fn from_name(s: &str) -> Result<Self, String> {
        Self::ALL
            .into_iter()
            .find(|k| k.name() == s)
            .ok_or_else(|| {
                format!("unknown controller kind `{s}` (one of: sosmc, pid, super-twisting)")
            })
    }
}

/// When the controller is evaluated within an RK4 step.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ControlUpdate {
    /// Once at the step's start, held over the step (zero-order hold; a
    /// discrete controller at the integration rate).
    #[default]
    Held,
    /// At every RK4 stage, as Simulink's ODE4 evaluates a continuous
    /// controller block (RK4 only; internal states still advance once per step).
    Stage,
}

/// The controller part of a scenario: which law, its own model of the
/// quadrotor, and each law's gains (the SOSMC's `gains` and `placement`, the
/// PID's `pid`); a file written before `kind` existed is a SOSMC.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ControllerConfig {
    pub kind: ControllerKind,
    /// Gains of the cascaded PID (used when `kind` is `pid`).
    pub pid: PidGains,
    /// Gains of the super-twisting law (used when `kind` is `super-twisting`,
    /// on the surfaces `gains.cz`, `gains.cpsi` and `placement` define).
    pub super_twisting: SuperTwistingGains,
    /// The controller's model. Equal to the plant by default; change it to study
    /// robustness to a mass or inertia error.
    pub model: QuadParams,
    pub gains: Gains,
    pub placement: Placement,
}

/// Limits beyond which a run is declared diverged and stopped.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Limits {
    /// Largest |position| (m) and |velocity| (m/s).
    pub max_translation: f64,
    /// Largest |angular rate| (rad/s).
    pub max_rate: f64,
}

impl Default for Limits {
    fn default() -> Self {
        Self {
            max_translation: 1.0e3,
            max_rate: 1.0e3,
        }
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Scenario {
    pub name: String,
    /// Simulated time, s.
    pub duration: f64,
    /// Control period and RK4 step, s.
    pub dt: f64,
    pub integrator: Method,
    /// When the controller is evaluated within a step (`held`: once, at its start).
    pub control_update: ControlUpdate,
    pub rk45: Rk45Tolerances,
    /// Keep one trajectory sample every this many steps (metrics use every step).
    pub record_every: u32,
    /// Initial state, in the order of [`State`].
    pub initial: State,
    pub plant: QuadParams,
    pub controller: ControllerConfig,
    pub reference: ReferenceConfig,
    pub disturbance: DisturbanceConfig,
    pub noise: NoiseConfig,
    /// What the vehicle measures and how the controller's estimate is made
    /// ([`crate::sensing`]); absent, the controller sees the true state.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sensors: Option<SensorsConfig>,
    pub mixer: MixerConfig,
    pub limits: Limits,
}

impl Default for Scenario {
    /// The paper's scenario (§4, Tables 1–3) with the reference study's poles.
    fn default() -> Self {
        Self {
            name: "paper".into(),
            duration: 50.0,
            dt: 0.001,
            integrator: Method::Rk4,
            control_update: ControlUpdate::Held,
            rk45: Rk45Tolerances::default(),
            record_every: 10,
            initial: [0.0; N_STATES],
            plant: QuadParams::default(),
            controller: ControllerConfig::default(),
            reference: ReferenceConfig::default(),
            disturbance: DisturbanceConfig::default(),
            noise: NoiseConfig::default(),
            sensors: None,
            mixer: MixerConfig::default(),
            limits: Limits::default(),
        }
    }
}

/// Most trajectory samples a run may store (each is ~230 bytes): a bound on
/// memory, so a long run at a fine dt is refused instead of exhausting it.
pub const MAX_SAMPLES: u64 = 500_000;

/// Why a scenario was refused.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ScenarioError {
    /// The JSON did not parse or did not match the schema.
    #[error("{path}: {message} (line {line}, column {column})")]
    Parse {
        /// Dotted path of the offending field, e.g. `plant.m` (`.` for the top level).
        path: String,
        message: String,
        line: usize,
        column: usize,
    },
    /// A value parsed but is not usable.
    #[error("{field}: {problem}")]
    Invalid { field: String, problem: String },
}

/// The refusal of `field`'s value, naming the field: every section's
/// validation (the loop's, the sensors') words its refusals this one way.
pub(crate) fn invalid(field: impl Into<String>, problem: impl Into<String>) -> ScenarioError {
    ScenarioError::Invalid {
        field: field.into(),
        problem: problem.into(),
    }
}

/// A number as a person reads it in a message: the shortest form that gives the
/// value back, in exponent form when it is very large or very small (so
/// `duration: 1e300` reads `1e300`, not three hundred digits).
pub fn readable(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 || !v.is_finite() || (1e-4..1e9).contains(&a) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

fn check_path(p: &crate::path::Path) -> Result<(), ScenarioError> {
    use crate::path::Path;
    match p {
        Path::Circle(o) | Path::FigureEight(o) => {
            let key = if matches!(p, Path::Circle(_)) {
                "circle"
            } else {
                "figure-eight"
            };
            let f = |n: &str| format!("reference.path.{key}.{n}");
            all_finite(&f("center"), &o.center)?;
            positive(&f("radius"), o.radius)?;
            positive(&f("period"), o.period)?;
            finite(&f("psi"), o.psi)?;
        }
        Path::Samples(s) => {
            if s.len() < 2 {
                return Err(invalid(
                    "reference.path.samples",
                    format!("needs at least two samples, got {}", s.len()),
                ));
            }
            for (i, row) in s.iter().enumerate() {
                let f = |n: &str| format!("reference.path.samples[{i}].{n}");
                finite(&f("t"), row.t)?;
                all_finite(&f("pos"), &row.pos)?;
                if let Some(v) = &row.vel {
                    all_finite(&f("vel"), v)?;
                }
                if let Some(a) = &row.acc {
                    all_finite(&f("acc"), a)?;
                }
                if i > 0 && row.t <= s[i - 1].t {
                    return Err(invalid(
                        f("t"),
                        format!(
                            "sample times must increase: {} follows {}",
                            readable(row.t),
                            readable(s[i - 1].t)
                        ),
                    ));
                }
            }
        }
    }
    Ok(())
}

pub(crate) fn finite(field: &str, v: f64) -> Result<(), ScenarioError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(invalid(
            field,
            format!("must be a finite number, got {}", readable(v)),
        ))
    }
}

pub(crate) fn positive(field: &str, v: f64) -> Result<(), ScenarioError> {
    finite(field, v)?;
    if v > 0.0 {
        Ok(())
    } else {
        Err(invalid(field, format!("must be > 0, got {}", readable(v))))
    }
}

pub(crate) fn non_negative(field: &str, v: f64) -> Result<(), ScenarioError> {
    finite(field, v)?;
    if v >= 0.0 {
        Ok(())
    } else {
        Err(invalid(field, format!("must be >= 0, got {}", readable(v))))
    }
}

pub(crate) fn all_finite(field: &str, vs: &[f64]) -> Result<(), ScenarioError> {
    for (i, v) in vs.iter().enumerate() {
        finite(&format!("{field}[{i}]"), *v)?;
    }
    Ok(())
}

fn check_params(prefix: &str, p: &QuadParams) -> Result<(), ScenarioError> {
    positive(&format!("{prefix}.m"), p.m)?;
    positive(&format!("{prefix}.l"), p.l)?;
    positive(&format!("{prefix}.jx"), p.jx)?;
    positive(&format!("{prefix}.jy"), p.jy)?;
    positive(&format!("{prefix}.jz"), p.jz)?;
    positive(&format!("{prefix}.g"), p.g)?;
    positive(&format!("{prefix}.b"), p.b)?;
    positive(&format!("{prefix}.k"), p.k)?;
    finite(&format!("{prefix}.omega_r_jr"), p.omega_r_jr)?;
    for (i, k) in p.drag.iter().enumerate() {
        non_negative(&format!("{prefix}.drag[{i}]"), *k)?;
    }
    Ok(())
}

fn check_design(field: &str, d: &Design) -> Result<(), ScenarioError> {
    if !d.is_finite() {
        return Err(invalid(
            field,
            "poles and coefficients must be finite numbers",
        ));
    }
    if let Design::RealAndPair { im, .. } = d
        && *im == 0.0
    {
        return Err(invalid(
            field,
            "the pair's imaginary part is 0: use real_poles for three real poles",
        ));
    }
    Ok(())
}

/// A parse error with the path of the last field the parser reached, and a
/// message a person can act on.
fn parse_error(text: &str, full_path: String, inner: serde_json::Error) -> ScenarioError {
    // A path ends in `?` where the parser had not yet read the next key (a
    // truncated file, a stray comma): name the last field it knows instead.
    let known = full_path.trim_end_matches('?').trim_end_matches('.');
    let path = if known.is_empty() { "." } else { known }.to_string();
    // serde_json appends " at line L column C"; we report those separately.
    let msg = inner.to_string();
    let msg = match msg.rfind(" at line ") {
        Some(i) => msg[..i].to_string(),
        None => msg,
    };
    let (line, column) = (inner.line(), inner.column());
    let message = if inner.is_eof() {
        format!("the text ends before this value is complete ({msg}; is the file truncated?)")
    } else if non_json_number_at(text, line, column) {
        "NaN and Infinity are not JSON numbers: give a finite number".to_string()
    } else if msg == "expected value" {
        "expected a value of this field's type (a number, string, array or object as in assets/scenarios/paper.json)".to_string()
    } else if msg == "trailing characters" && path != "." {
        "more elements than this field takes, or text it does not expect".to_string()
    } else {
        msg
    };
    ScenarioError::Parse {
        path,
        message,
        line,
        column,
    }
}

/// True when a `NaN`/`Infinity` token stands at (1-based) `line`, `column`.
fn non_json_number_at(text: &str, line: usize, column: usize) -> bool {
    let Some(l) = text.lines().nth(line.saturating_sub(1)) else {
        return false;
    };
    let from = l
        .char_indices()
        .nth(column.saturating_sub(2))
        .map_or(l.len(), |(i, _)| i);
    let rest = l[from..].trim_start_matches(|c: char| c == '-' || c == ':' || c.is_whitespace());
    ["NaN", "Infinity", "inf", "nan"]
        .iter()
        .any(|t| rest.starts_with(t))
}

/// The path of the first place where the file gives an array and the
/// scenario has an object (so serde read the object's fields by position).
fn array_for_object(
    input: &serde_json::Value,
    canon: &serde_json::Value,
    at: String,
) -> Option<String> {
    use serde_json::Value;
    let here = || {
        if at.is_empty() {
            ".".to_string()
        } else {
            at.clone()
        }
    };
    match (input, canon) {
        (Value::Array(_), Value::Object(_)) => Some(here()),
        (Value::Object(i), Value::Object(c)) => i.iter().find_map(|(k, v)| {
            let p = if at.is_empty() {
                k.clone()
            } else {
                format!("{at}.{k}")
            };
            c.get(k).and_then(|cv| array_for_object(v, cv, p))
        }),
        (Value::Array(i), Value::Array(c)) => i
            .iter()
            .zip(c)
            .enumerate()
            .find_map(|(n, (v, cv))| array_for_object(v, cv, format!("{at}[{n}]"))),
        _ => None,
    }
}

impl Scenario {
    /// Parses and validates a scenario. Errors name the field and the line.
    pub fn from_json(text: &str) -> Result<Scenario, ScenarioError> {
        let de = &mut serde_json::Deserializer::from_str(text);
        let s: Scenario = serde_path_to_error::deserialize(&mut *de)
            .map_err(|e| parse_error(text, e.path().to_string(), e.into_inner()))?;
        // One document per file: text after it is a mistake, not a comment.
        de.end().map_err(|e| ScenarioError::Parse {
            path: ".".into(),
            message: "text follows the end of the scenario".into(),
            line: e.line(),
            column: e.column(),
        })?;
        // serde reads a struct from an array too (fields by position); a file
        // that does so is unreadable to a person and breaks on any new field.
        if let (Ok(input), Ok(canon)) = (
            serde_json::from_str::<serde_json::Value>(text),
            serde_json::to_value(&s),
        ) && let Some(path) = array_for_object(&input, &canon, String::new())
        {
            return Err(invalid(
                path,
                "expected an object with named fields, got an array",
            ));
        }
        s.validate()?;
        Ok(s)
    }

    pub fn to_json_pretty(&self) -> String {
        // Serialising plain data with finite floats cannot fail.
        serde_json::to_string_pretty(self).unwrap_or_default()
    }

    /// Sets both channels to a preset's poles (y–φ linked to x–θ).
    pub fn with_preset(mut self, p: Preset) -> Self {
        self.controller.placement.x_theta = p.design();
        self.controller.placement.y_phi = None;
        self
    }

    /// Number of RK4/control steps: round(duration/dt).
    pub fn steps(&self) -> u64 {
        (self.duration / self.dt).round() as u64
    }

    /// Refuses values the simulation cannot run with. Non-Hurwitz poles are
    /// allowed (a user may want to see instability); [`crate::sim`] reports them.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        positive("dt", self.dt)?;
        positive("duration", self.duration)?;
        let ratio = self.duration / self.dt;
        if !ratio.is_finite() || ratio > 5.0e7 {
            return Err(invalid(
                "dt",
                format!(
                    "duration/dt = {} steps is more than 50 million",
                    readable(libm::round(ratio))
                ),
            ));
        }
        if self.steps() == 0 {
            return Err(invalid(
                "duration",
                format!(
                    "{} s is shorter than half a step (dt = {} s): nothing to simulate",
                    readable(self.duration),
                    readable(self.dt)
                ),
            ));
        }
        if self.record_every == 0 {
            return Err(invalid("record_every", "must be >= 1"));
        }
        let stored = self.steps() / u64::from(self.record_every) + 1;
        if stored > MAX_SAMPLES {
            return Err(invalid(
                "record_every",
                format!(
                    "{stored} trajectory samples would be stored (at most {MAX_SAMPLES}): raise record_every"
                ),
            ));
        }
        for (i, v) in self.initial.iter().enumerate() {
            finite(&format!("initial[{i}] ({})", STATE_NAMES[i]), *v)?;
        }
        check_params("plant", &self.plant)?;
        check_params("controller.model", &self.controller.model)?;
        let g = &self.controller.gains;
        finite("controller.gains.cz", g.cz)?;
        finite("controller.gains.cpsi", g.cpsi)?;
        all_finite("controller.gains.eps", &g.eps)?;
        all_finite("controller.gains.n", &g.n)?;
        non_negative("controller.gains.boundary_layer", g.boundary_layer)?;
        let pl = &self.controller.placement;
        check_design("controller.placement.x_theta", &pl.x_theta)?;
        if let Some(y) = &pl.y_phi {
            check_design("controller.placement.y_phi", y)?;
        }
        for (name, v) in self.controller.pid.named() {
            let field = format!("controller.pid.{name}");
            finite(&field, v)?;
            non_negative(&field, v)?;
        }
        for (name, v) in self.controller.super_twisting.named() {
            positive(&format!("controller.super_twisting.{name}"), v)?;
        }
        let pid = &self.controller.pid;
        if !(pid.max_tilt > 0.0 && pid.max_tilt < 1.4) {
            return Err(invalid(
                "controller.pid.max_tilt",
                format!("must be in (0, 1.4) rad, got {}", readable(pid.max_tilt)),
            ));
        }
        if self.control_update == ControlUpdate::Stage && self.integrator != Method::Rk4 {
            return Err(invalid(
                "control_update",
                "\"stage\" evaluates the controller at RK4's stages: it needs integrator \"rk4\"",
            ));
        }
        positive("rk45.rtol", self.rk45.rtol)?;
        positive("rk45.atol", self.rk45.atol)?;

        let r = &self.reference;
        non_negative("reference.transition", r.transition)?;
        if r.waypoints.is_empty() {
            return Err(invalid(
                "reference.waypoints",
                "needs at least one waypoint",
            ));
        }
        let mut prev = f64::NEG_INFINITY;
        for (i, w) in r.waypoints.iter().enumerate() {
            let f = |n: &str| format!("reference.waypoints[{i}].{n}");
            finite(&f("t"), w.t)?;
            finite(&f("x"), w.x)?;
            finite(&f("y"), w.y)?;
            finite(&f("z"), w.z)?;
            finite(&f("psi"), w.psi)?;
            if w.t < 0.0 {
                return Err(invalid(
                    f("t"),
                    format!("must be >= 0, got {}", readable(w.t)),
                ));
            }
            if w.t <= prev {
                return Err(invalid(
                    f("t"),
                    format!(
                        "waypoint times must increase: {} follows {}",
                        readable(w.t),
                        readable(prev)
                    ),
                ));
            }
            prev = w.t;
        }

        if let Some(p) = &r.path {
            check_path(p)?;
        }

        let d = &self.disturbance;
        all_finite("disturbance.wind_force", &d.wind_force)?;
        all_finite("disturbance.wind_torque", &d.wind_torque)?;
        if let Some(gu) = &d.gust {
            finite("disturbance.gust.start", gu.start)?;
            non_negative("disturbance.gust.duration", gu.duration)?;
            all_finite("disturbance.gust.force", &gu.force)?;
            all_finite("disturbance.gust.torque", &gu.torque)?;
        }
        let n = &self.noise;
        non_negative("noise.sigma_angle", n.sigma_angle)?;
        non_negative("noise.sigma_rate", n.sigma_rate)?;
        non_negative("noise.sigma_position", n.sigma_position)?;
        non_negative("noise.sigma_velocity", n.sigma_velocity)?;
        positive("mixer.omega_sq_max", self.mixer.omega_sq_max)?;
        loop_checks::validate(self)?;
        sensor_checks::validate(self)?;
        positive("limits.max_translation", self.limits.max_translation)?;
        positive("limits.max_rate", self.limits.max_rate)?;
        Ok(())
    }
}

#[cfg(test)]
mod message_tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn huge_numbers_read_in_exponent_form() {
        let mut sc = Scenario::default();
        sc.duration = 1e300;
        let e = sc.validate().expect_err("too many steps").to_string();
        assert!(e.contains("1e303 steps"), "{e}");
        assert!(e.len() < 80, "{e}");
        sc = Scenario::default();
        sc.dt = -2.5e-12;
        let e = sc.validate().expect_err("negative dt").to_string();
        assert_eq!(e, "dt: must be > 0, got -2.5e-12");
        assert_eq!(readable(0.001), "0.001");
        assert_eq!(readable(12.5), "12.5");
    }

    #[test]
    fn a_truncated_file_names_the_last_field_it_reached() {
        let text = crate::PAPER_SCENARIO_JSON;
        for cut in [10, 200, 500, 1500, text.len() - 2] {
            let e = Scenario::from_json(&text[..cut]).expect_err("truncated");
            let msg = e.to_string();
            assert!(!msg.contains('?') || msg.contains("truncated?"), "{msg}");
            assert!(msg.contains("truncated"), "{msg}");
            let ScenarioError::Parse { path, .. } = e else {
                panic!("a parse error: {msg}");
            };
            assert!(
                path == "." || !(path.is_empty() || path.ends_with('.')),
                "{path}"
            );
        }
        let e = Scenario::from_json(&text[..1500]).expect_err("truncated");
        assert!(e.to_string().starts_with("reference.waypoints[1]:"), "{e}");
    }

    #[test]
    fn arrays_for_objects_and_text_after_the_document_are_refused() {
        for (text, field) in [
            ("[]", "."),
            (r#"["x", 5, 0.01]"#, "."),
            (r#"{"plant": [1.1, 0.21]}"#, "plant"),
            (
                r#"{"reference": {"waypoints": [[0, 1, 2, 3, 4]]}}"#,
                "reference.waypoints[0]",
            ),
        ] {
            let e = Scenario::from_json(text).expect_err(text).to_string();
            assert!(
                e.starts_with(&format!("{field}: expected an object")),
                "{text}: {e}"
            );
        }
        for text in [
            r#"{"dt": 0.001} {"dt": 0.002}"#,
            r#"{"dt": 0.001} trailing"#,
        ] {
            let e = Scenario::from_json(text).expect_err(text).to_string();
            assert!(e.contains("text follows the end"), "{text}: {e}");
        }
        // Arrays where the scenario has arrays stay fine.
        let ok = Scenario::from_json(r#"{"controller": {"gains": {"eps": [1, 1, 0.5, 0.5]}}}"#);
        assert!(ok.is_ok(), "{ok:?}");
    }

    #[test]
    fn unclear_parser_messages_are_explained() {
        for (text, want) in [
            (
                r#"{"duration": NaN}"#,
                "NaN and Infinity are not JSON numbers",
            ),
            (
                r#"{"duration": -Infinity}"#,
                "NaN and Infinity are not JSON numbers",
            ),
            (
                r#"{"integrator": 4}"#,
                "expected a value of this field's type",
            ),
            (
                r#"{"controller": {"gains": {"eps": [1,2,3,4,5]}}}"#,
                "more elements than this field takes",
            ),
            (r#"{"duration": 1e308}"#, "more than 50 million"),
            (r#"{"duration": 1e-300}"#, "nothing to simulate"),
        ] {
            let e = Scenario::from_json(text).expect_err(text).to_string();
            assert!(e.contains(want), "{text}: {e}");
            assert!(e.len() < 200, "{text}: {e}");
        }
    }
}
