//! A verdict on each of the paper's claims, computed from the numbers the
//! report prints, so the verdict and the tables cannot disagree (and a test
//! can change a number and see the verdict move).
//!
//! Every claim is "the paper's design beats the reference study's". The
//! paper has four readings of its design (Table 1's coefficients, §3.3's,
//! eq. 19 as printed and eq. 19 with a complex pair); each is compared with
//! `reference` ((λ + 2)³, the lab's reading of the reference study) on the
//! claim's metrics, all lower-is-better. On one metric a design is *better*
//! or *worse* when the two scores differ by more than the tables' tie
//! ([`sosmc::table::TIE`], values that read the same at 4 digits), *level*
//! otherwise; a design *beats* the reference when it is better on every
//! metric of the claim, *loses* when worse on every one, *mixed* otherwise
//! (ties aside). The claim **holds** when every reading beats the
//! reference, holds **for some readings** when some do, does **not hold**
//! when none does, and is **undecided** when every metric is level.

use std::collections::BTreeMap;

/// The paper's readings of its own design, by preset name.
pub const PAPER: [&str; 4] = ["table1", "s33", "eq19", "eq19-complex"];
/// The reference study's design.
pub const REFERENCE: &str = "reference";

/// One design's scores, key → value (lower is better; +∞ for a step that
/// never settled; a missing key is not measured).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Scores {
    pub name: String,
    pub values: BTreeMap<String, f64>,
}

/// The numbers the verdicts read.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Findings {
    /// The paper's scenario, each preset (the metrics table).
    pub nominal: Vec<Scores>,
    /// The same under each option (name, scores per preset).
    pub options: Vec<(String, Vec<Scores>)>,
    /// The robustness set: `p95.<key>`, `mean.<key>`, `p95d.<key>` (the 95th
    /// percentile of |Δ| from the variant's own nominal run,
    /// [`crate::sensitivity`]) and `diverged` (the fraction of runs that did
    /// not fly the whole duration) per variant.
    pub robust: Vec<Scores>,
    /// The robustness set in words (plants, wind, noise).
    pub robust_set: String,
    /// The paper's scenario with every preset re-timed to the reference's
    /// speed (the nominal claims judged again on shape alone).
    pub equal_speed: Vec<Scores>,
    /// That speed, ω0 = p0^(1/3) of the reference.
    pub omega0: f64,
    /// Every preset with the pure sign (Φ = 0), for the chattering claim.
    pub pure_sign: Vec<Scores>,
    /// Every shape at its fastest speed within the tilt bound: `rmse.x`,
    /// `rmse.y` there (+∞ when no speed is inside), and `omega0`.
    pub fastest: Vec<Scores>,
    /// Every shape at ω0 = [`Findings::omega0`] priced by the optimum
    /// search's cost (`cost`), and the search's best as `optimum`.
    pub at_speed: Vec<Scores>,
    /// Further readings of a claim: the same rule on other metrics or in
    /// another condition (the static offset, the linear loop's step, …).
    pub readings: Vec<(Claim, Reading)>,
}

/// One further reading of a claim, judged by the same rule: its scores at
/// each design's own speed and at the reference's.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Reading {
    /// A few words for the verdicts' table (`static offset`).
    pub label: String,
    /// Its metrics and condition, in full.
    pub what: String,
    /// The keys it is judged on (empty: the keys the claim's own verdict
    /// used, e.g. the oscillation claim without its level crossings).
    pub keys: Vec<String>,
    pub own: Vec<Scores>,
    /// The same at the reference's speed (empty when not flown there).
    pub equal: Vec<Scores>,
    /// Set each design against its own score here instead of the reference
    /// (the chattering claim's pure-sign runs in the same condition).
    pub against: Option<(String, Vec<Scores>)>,
}

/// A reading's verdict.
#[derive(Clone, Debug, PartialEq)]
pub struct Also {
    pub label: String,
    pub what: String,
    pub holds: Holds,
    pub designs: Vec<DesignResult>,
    pub equal_speed: Option<(Holds, Vec<DesignResult>)>,
}

impl Reading {
    /// The reading's verdict by the rule of this module; `claim_keys` are
    /// those of the claim's own verdict (for a reading with no keys of its own).
    pub fn judge(&self, claim_keys: &[&str]) -> Also {
        let keys: Vec<&str> = if self.keys.is_empty() {
            claim_keys.to_vec()
        } else {
            self.keys.iter().map(String::as_str).collect()
        };
        let run = |set: &[Scores]| match &self.against {
            Some((words, other)) => std::iter::once(REFERENCE)
                .chain(PAPER)
                .filter_map(|n| Some((find(set, n)?, find(other, n)?)))
                .map(|(d, r)| compare_pair(d, r, words, &keys))
                .collect::<Vec<_>>(),
            None => compare(set, &keys),
        };
        let designs = run(&self.own);
        let equal_speed = (!self.equal.is_empty()).then(|| {
            let d = run(&self.equal);
            (holds(&d), d)
        });
        Also {
            label: self.label.clone(),
            what: self.what.clone(),
            holds: holds(&designs),
            designs,
            equal_speed,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Claim {
    StepResponse,
    SteadyState,
    Oscillation,
    Tracking,
    Stability,
    Robustness,
    Chattering,
    Optimum,
}

impl Claim {
    pub const ALL: [Claim; 8] = [
        Claim::StepResponse,
        Claim::SteadyState,
        Claim::Oscillation,
        Claim::Tracking,
        Claim::Stability,
        Claim::Robustness,
        Claim::Chattering,
        Claim::Optimum,
    ];

    /// Whether the claim is judged again with every design at the
    /// reference's speed (the robustness set and the pure-sign comparison are
    /// flown at each design's own speed only).
    pub fn at_equal_speed(self) -> bool {
        !matches!(self, Claim::Robustness | Claim::Chattering)
    }

    /// The condition the claim's own verdict is judged in.
    pub fn condition(self) -> &'static str {
        match self {
            Claim::Stability => {
                "the whole loop linearised at hover on the last waypoint, the paper's plant (drag K = 1); a constant force and measurement noise do not enter a linearisation"
            }
            Claim::Robustness => {
                "the Monte Carlo set: the paper's scenario on perturbed plants with wind and measurement noise (the Robustness section)"
            }
            Claim::Optimum => {
                "the paper's scenario (drag K = 1, no disturbance, no noise), ideal loop"
            }
            _ => {
                "the paper's scenario as the lab reads it: drag K = 1 (Table 3), no disturbance, no noise, the ideal loop (control at 1 kHz, no delay, instant rotors)"
            }
        }
    }

    pub fn title(self) -> &'static str {
        match self {
            Claim::StepResponse => "a better step response",
            Claim::Stability => "better flight stability",
            Claim::Chattering => "chattering removed by the saturation function",
            Claim::Optimum => "an optimum characteristic equation",
            Claim::SteadyState => "smaller steady-state error",
            Claim::Oscillation => "less oscillation",
            Claim::Tracking => "more precise tracking",
            Claim::Robustness => "robustness",
        }
    }

    /// Where the paper says it.
    pub fn quote(self) -> &'static str {
        match self {
            Claim::StepResponse => {
                "\"It is foreseen that the proposed characteristic equation will provide less oscillations and better flight stability with less steady state error since its step response is better than the reference characteristic equation\" (§1)"
            }
            Claim::Stability => {
                "\"proposed controller better flight stability and less oscillation against noises are proved in the results\" (§1)"
            }
            Claim::Chattering => {
                "\"chattering effects on the torque inputs are eliminated by using saturation function\" (§4)"
            }
            Claim::Optimum => {
                "\"Boundaries of the equation are determined based on the reference study and optimum characteristic equation for the controller find out as follows\" (§3)"
            }
            Claim::SteadyState => {
                "\"Proposed optimum characteristic equation has small steady state errors when compared to the reference characteristic equation result\" (§4)"
            }
            Claim::Oscillation => {
                "\"When time is 10s. on the y axis there is small oscillations which caused by turning point on the axis x … proposed characteristic equation results have less steady state error and less oscillation\" (§4)"
            }
            Claim::Tracking => {
                "\"smaller steady state error, smaller oscillation and more precise flight tracking performance with respect to the reference study\" (§5)"
            }
            Claim::Robustness => {
                "\"proposed characteristic equation for SOSMC proved its robustness against disturbance rejection and yaw angle deflection\" (§5)"
            }
        }
    }

    /// The metrics the claim is judged on, and what they measure.
    pub fn keys(self) -> &'static [&'static str] {
        match self {
            Claim::StepResponse => &[
                "overshoot_pct.x",
                "overshoot_pct.y",
                "settling_5pct.x",
                "settling_5pct.y",
            ],
            Claim::Stability => &[
                "margin.delay.x",
                "margin.delay.y",
                "margin.phase.x",
                "margin.phase.y",
            ],
            Claim::Chattering => &["chattering.u2", "chattering.u3"],
            Claim::Optimum => &["rmse.x", "rmse.y"],
            Claim::SteadyState => &["steady_state_error.x", "steady_state_error.y"],
            Claim::Oscillation => &[
                "off_axis_excursion.x",
                "off_axis_excursion.y",
                "crossings.x",
                "crossings.y",
                "decay_ratio.x",
                "decay_ratio.y",
            ],
            Claim::Tracking => &["rmse.x", "rmse.y"],
            Claim::Robustness => &[
                "diverged",
                "boundary.spread",
                "p95d.rmse.x",
                "p95d.rmse.y",
                "p95d.steady_state_error.x",
                "p95d.steady_state_error.y",
                "p95d.off_axis_excursion.y",
            ],
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    Better,
    Worse,
    Level,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    Beats,
    Loses,
    Mixed,
    Level,
}

impl Outcome {
    /// [`Outcome::text`] with `against` in place of "the reference".
    pub fn text_against(self, against: &str) -> String {
        self.text().replace("the reference", against)
    }

    pub fn text(self) -> &'static str {
        match self {
            Outcome::Beats => "beats the reference",
            Outcome::Loses => "loses to the reference",
            Outcome::Mixed => "mixed",
            Outcome::Level => "level with the reference",
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Holds {
    Yes,
    Some,
    No,
    Undecided,
}

impl Holds {
    pub fn text(self) -> &'static str {
        match self {
            Holds::Yes => "holds",
            Holds::Some => "holds for some readings of the paper's design",
            Holds::No => "does not hold",
            Holds::Undecided => "undecided (the metrics cannot tell the designs apart)",
        }
    }
}

/// One metric of one design against the reference.
#[derive(Clone, Debug, PartialEq)]
pub struct KeyResult {
    pub key: String,
    pub design: Option<f64>,
    pub reference: Option<f64>,
    pub side: Side,
}

/// One design against the reference on one claim.
#[derive(Clone, Debug, PartialEq)]
pub struct DesignResult {
    pub name: String,
    /// What it is set against: `the reference`, or for the chattering
    /// claim `its pure-sign run`.
    pub against: String,
    pub outcome: Outcome,
    pub keys: Vec<KeyResult>,
}

/// The verdict on one claim.
#[derive(Clone, Debug, PartialEq)]
pub struct Verdict {
    pub claim: Claim,
    pub holds: Holds,
    pub designs: Vec<DesignResult>,
    /// The same rule under each option of the lab (for the nominal claims).
    pub under_options: Vec<(String, Holds)>,
    /// The same rule with every design re-timed to the reference's speed
    /// (None for the claims flown at their own speed only).
    pub equal_speed: Option<(Holds, Vec<DesignResult>)>,
    /// What the verdict rests on, in words, with the numbers.
    pub notes: Vec<String>,
    /// Where the verdict above holds: its condition, in words.
    pub condition: &'static str,
    /// The claim's further readings ([`Findings::readings`]), each judged.
    pub also: Vec<Also>,
}

impl Verdict {
    /// `claim: holds (at equal speed: holds)` (the CLI's line per verdict,
    /// and the lab's summary).
    pub fn line(&self) -> String {
        match &self.equal_speed {
            Some((h, _)) => format!(
                "{}: {} (at equal speed: {})",
                self.claim.title(),
                self.holds.text(),
                h.text()
            ),
            None => format!("{}: {}", self.claim.title(), self.holds.text()),
        }
    }
}

/// Lower-is-better comparison with the tables' tie.
pub fn side(design: Option<f64>, reference: Option<f64>) -> Side {
    match (design, reference) {
        (Some(d), Some(r)) => {
            if d == r
                || (d.is_finite()
                    && r.is_finite()
                    && (d - r).abs() <= sosmc::table::TIE * d.abs().max(r.abs()))
            {
                Side::Level
            } else if d < r {
                Side::Better
            } else {
                Side::Worse
            }
        }
        _ => Side::Level,
    }
}

fn find<'a>(set: &'a [Scores], name: &str) -> Option<&'a Scores> {
    set.iter().find(|s| s.name == name)
}

/// [`side`] for `key`: the margins are better when higher.
pub fn side_of(key: &str, design: Option<f64>, reference: Option<f64>) -> Side {
    if crate::fair::higher_is_better(key) {
        side(reference, design)
    } else {
        side(design, reference)
    }
}

/// Design `d` against `r` (named `against`) on `keys`.
pub fn compare_pair(d: &Scores, r: &Scores, against: &str, keys: &[&str]) -> DesignResult {
    let keys: Vec<KeyResult> = keys
        .iter()
        .map(|k| {
            let (dv, rv) = (d.values.get(*k).copied(), r.values.get(*k).copied());
            KeyResult {
                key: k.to_string(),
                design: dv,
                reference: rv,
                side: side_of(k, dv, rv),
            }
        })
        .collect();
    let better = keys.iter().any(|k| k.side == Side::Better);
    let worse = keys.iter().any(|k| k.side == Side::Worse);
    let outcome = match (better, worse) {
        (true, false) => Outcome::Beats,
        (false, true) => Outcome::Loses,
        (true, true) => Outcome::Mixed,
        (false, false) => Outcome::Level,
    };
    DesignResult {
        name: d.name.clone(),
        against: against.into(),
        outcome,
        keys,
    }
}

/// Each paper reading against the reference on `keys`.
pub fn compare(set: &[Scores], keys: &[&str]) -> Vec<DesignResult> {
    let Some(r) = find(set, REFERENCE) else {
        return Vec::new();
    };
    PAPER
        .iter()
        .filter_map(|name| find(set, name))
        .map(|d| compare_pair(d, r, "the reference", keys))
        .collect()
}

/// The reference and each paper reading with the saturation function
/// against the same design with the pure sign, on `keys`.
pub fn compare_with_pure_sign(f: &Findings, keys: &[&str]) -> Vec<DesignResult> {
    std::iter::once(REFERENCE)
        .chain(PAPER)
        .filter_map(|n| Some((find(&f.nominal, n)?, find(&f.pure_sign, n)?)))
        .map(|(d, r)| compare_pair(d, r, "its pure-sign run", keys))
        .collect()
}

/// The rule from the designs' outcomes.
pub fn holds(designs: &[DesignResult]) -> Holds {
    if designs.is_empty() || designs.iter().all(|d| d.outcome == Outcome::Level) {
        Holds::Undecided
    } else if designs.iter().all(|d| d.outcome == Outcome::Beats) {
        Holds::Yes
    } else if designs.iter().any(|d| d.outcome == Outcome::Beats) {
        Holds::Some
    } else {
        Holds::No
    }
}

fn shown(key: &str, v: Option<f64>) -> String {
    match v {
        None => "—".into(),
        Some(x) if x == f64::INFINITY && key == "boundary.spread" => format!(
            "beyond ±{} % (the largest tested)",
            crate::fmt::short(sosmc::montecarlo::MAX_SPREAD_PCT)
        ),
        Some(x) if x == f64::INFINITY && crate::fair::higher_is_better(key) => "unbounded".into(),
        Some(x) if x == f64::INFINITY => "never".into(),
        Some(x) if key == "diverged" => format!("{} %", crate::fmt::num(100.0 * x)),
        Some(x) if key.starts_with("margin.delay") => format!("{} ms", crate::fmt::num(1e3 * x)),
        Some(x) if key.starts_with("margin.phase") => format!("{}°", crate::fmt::num(x)),
        Some(x) if key == "boundary.spread" => format!("±{} %", crate::fmt::num(x)),
        Some(x) => crate::fmt::num(x),
    }
}

/// `s33: steady_state_error.x 0.01202 against 0.001465 (worse), …`.
pub fn design_line(d: &DesignResult) -> String {
    let parts: Vec<String> = d
        .keys
        .iter()
        .map(|k| {
            format!(
                "{} {} against {} ({})",
                k.key,
                shown(&k.key, k.design),
                shown(&k.key, k.reference),
                match k.side {
                    Side::Better => "better",
                    Side::Worse => "worse",
                    Side::Level => "level",
                }
            )
        })
        .collect();
    format!(
        "`{}` {}: {}",
        d.name,
        d.outcome.text_against(&d.against),
        parts.join("; ")
    )
}

fn outcome_of<'a>(designs: &'a [DesignResult], name: &str) -> Option<&'a DesignResult> {
    designs.iter().find(|d| d.name == name)
}

/// The verdict on `claim` from `f`.
pub fn verdict(f: &Findings, claim: Claim) -> Verdict {
    let set = if claim == Claim::Robustness {
        &f.robust
    } else {
        &f.nominal
    };
    let mut keys: Vec<&str> = claim.keys().to_vec();
    let mut notes = Vec::new();
    if claim == Claim::Oscillation {
        notes.extend(level_swings(set, &mut keys));
    }
    let designs = match claim {
        Claim::Chattering => compare_with_pure_sign(f, &keys),
        Claim::Optimum => compare(&f.fastest, &keys),
        _ => compare(set, &keys),
    };
    let h = holds(&designs);
    let equal_speed = if claim == Claim::Optimum {
        optimum_at_speed(f)
    } else {
        (claim.at_equal_speed() && !f.equal_speed.is_empty()).then(|| {
            let d = compare(&f.equal_speed, &keys);
            (holds(&d), d)
        })
    };
    if claim == Claim::Oscillation {
        notes.extend(added_rise(set));
    }
    let under_options = under_options(f, claim, &keys);
    notes.extend(eq19_reading(&designs));
    let equal_note = equal_speed
        .as_ref()
        .filter(|_| claim != Claim::Optimum)
        .map(|(h, _)| *h);
    notes.extend(claim_notes(f, claim, equal_note));
    notes.push(
        "The reference is (λ + 2)³, the lab's reading of the reference study [20]: the paper does not \
         print that study's polynomial (docs/model.md, \"What the paper does not state\")."
            .into(),
    );
    notes.push(setting(f, claim));
    let also = f
        .readings
        .iter()
        .filter(|(c, _)| *c == claim)
        .map(|(_, r)| r.judge(&keys))
        .collect();
    Verdict {
        claim,
        holds: h,
        designs,
        under_options,
        equal_speed,
        notes,
        condition: claim.condition(),
        also,
    }
}

/// The oscillation claim's swings (zero crossings, decay ratio) count only
/// where some design's differ: a level 0 everywhere says no design
/// oscillates, not that one oscillates less. Then they are dropped from
/// `keys` and the note says so.
fn level_swings(set: &[Scores], keys: &mut Vec<&str>) -> Option<String> {
    let swings = &keys[2..];
    let level = compare(set, swings)
        .iter()
        .all(|d| d.outcome == Outcome::Level);
    if !level {
        return None;
    }
    let sample = find(set, REFERENCE)
        .and_then(|r| r.values.get("crossings.x"))
        .copied();
    keys.truncate(2);
    Some(format!(
        "Zero crossings and decay ratio are level for every design (the reference's x crossings: {}): \
         no design's x or y error changes sign beyond the 2 % band after a step, so they do not \
         oscillate in that sense and the claim is judged on the off-axis excursion alone.",
        shown("crossings.x", sample)
    ))
}

/// The oscillation claim judged on the part of the excursion the step at
/// t = 10 s adds alone (the rise), beside the error each axis carries in.
fn added_rise(set: &[Scores]) -> Option<String> {
    let rise = compare(set, &["rise.y@10"]);
    if rise.is_empty() {
        return None;
    }
    let at = |n: &str, k: &str| shown(k, find(set, n).and_then(|s| s.values.get(k)).copied());
    let parts: Vec<String> = std::iter::once(REFERENCE)
        .chain(PAPER)
        .map(|n| {
            format!(
                "`{n}` {} m carried, {} m added",
                at(n, "carried.y@10"),
                at(n, "rise.y@10")
            )
        })
        .collect();
    Some(format!(
        "The excursion includes the error an axis carries into the segment. At t = 10 s (x steps, y is not commanded): {}. Judged on the part the step adds alone, the same rule says the claim {}.",
        parts.join("; "),
        holds(&rise).text()
    ))
}

/// The claim under each option set (none for the claims those sets cannot
/// judge: they have no margins and no pure-sign twins).
fn under_options(f: &Findings, claim: Claim, keys: &[&str]) -> Vec<(String, Holds)> {
    if matches!(
        claim,
        Claim::Robustness | Claim::Stability | Claim::Chattering | Claim::Optimum
    ) {
        return Vec::new();
    }
    f.options
        .iter()
        .map(|(name, s)| (name.clone(), holds(&compare(s, keys))))
        .collect()
}

/// The note when the two readings of eq. 19 (as printed, with a complex
/// pair) come out differently.
fn eq19_reading(designs: &[DesignResult]) -> Option<String> {
    let (a, b) = (
        outcome_of(designs, "eq19")?,
        outcome_of(designs, "eq19-complex")?,
    );
    (a.outcome != b.outcome).then(|| {
        format!(
            "It depends on the reading of eq. 19: as printed, (λ + 2.2)²(λ + 0.5), the design {}; \
             read with a complex pair, −2.2 ± 2.2j and −0.5 (whose coefficients round to §3.3's 5, 12, 5), it {}.",
            a.outcome.text(),
            b.outcome.text()
        )
    })
}

/// What the claim was judged on: the robustness set (and the claim on its
/// absolute percentiles), or the paper's scenario as the lab reads it.
fn setting(f: &Findings, claim: Claim) -> String {
    if claim != Claim::Robustness {
        return "On the paper's scenario as the lab reads it: setpoints held over the 10 s before each T, RK4 at \
                dt = 1 ms with the control held over a step, boundary layer Φ = 0.05, no noise."
            .into();
    }
    format!(
        "The set is the lab's, not the paper's (the paper gives no magnitudes for its noise and \
         disturbance): {}. Judged on sensitivity, not on absolute values: the share of runs that \
         diverged, the stability boundary (the largest spread of mass, inertias and drag at which a \
         fixed set of plants all fly within the spec of the report's \"Stability boundary\" table; higher \
         is better) and, over the runs that flew the whole duration, the 95th percentile of |Δ|, how far \
         a plant moves each metric from the same design's run on the nominal plant (`p95d.`). On the \
         absolute 95th percentiles (which also reward a design that performs better everywhere) the \
         same rule says the claim {}.",
        f.robust_set,
        holds(&compare(
            &f.robust,
            &[
                "diverged",
                "p95.rmse.x",
                "p95.rmse.y",
                "p95.steady_state_error.x",
                "p95.steady_state_error.y",
                "p95.off_axis_excursion.y",
            ],
        ))
        .text()
    )
}

/// "Optimum" at the reference's speed: each paper reading's shape against
/// the best shape the search found at that speed, on the search's cost. The
/// best costs no more than any candidate, so a reading at most *equals* it:
/// the claim holds for a reading that is level with it.
fn optimum_at_speed(f: &Findings) -> Option<(Holds, Vec<DesignResult>)> {
    let best = find(&f.at_speed, "optimum")?;
    let d: Vec<DesignResult> = PAPER
        .iter()
        .filter_map(|n| find(&f.at_speed, n))
        .map(|s| compare_pair(s, best, "the optimum shape at this speed", &["cost"]))
        .collect();
    if d.is_empty() {
        return None;
    }
    let level = d.iter().filter(|x| x.outcome == Outcome::Level).count();
    let h = if level == d.len() {
        Holds::Yes
    } else if level > 0 {
        Holds::Some
    } else {
        Holds::No
    };
    Some((h, d))
}

/// What a claim's metrics are, and what the equal-speed verdict adds.
fn claim_notes(f: &Findings, claim: Claim, equal: Option<Holds>) -> Vec<String> {
    let mut notes = Vec::new();
    match claim {
        Claim::Optimum => notes.push(optimum_note(f)),
        c => notes.extend(judged_on(c).map(String::from)),
    }
    if let Some(h) = equal {
        notes.push(equal_speed_note(f, h));
    }
    notes
}

/// How a claim's metrics are read, for the claims whose note is the same
/// for every study (None for the others).
fn judged_on(claim: Claim) -> Option<&'static str> {
    match claim {
        Claim::StepResponse => Some(
            "Judged on the flight's steps: the overshoot past each commanded step of x and y, and the \
             time to enter and stay within 5 % of it (capped at the step's length, so a step that never \
             settles reads as its length, not as infinity). The design ignores drag (K = 1), the plant \
             has it.",
        ),
        Claim::Stability => Some(
            "Judged on the margins of the whole 12-state loop linearised at hover on the last waypoint, \
             broken at the actuator input of the x–θ and y–φ channels: the delay margin (the smallest \
             input delay that destabilises the loop) and the phase margin, higher being better; an \
             unstable loop has none (0). The paper calls a design stable when its poles are in the left \
             half plane; every preset is, so the margins are what can tell them apart.",
        ),
        Claim::Chattering => Some(
            "Each design flown with the boundary layer Φ = 0.05 (the saturation function) against the same \
             design with Φ = 0 (the pure sign), on the chattering Σ|Δu| of the commanded torques u2, u3: \
             the claim holds when the saturation function lowers both for every reading, the reference's \
             (λ + 2)³ included. It is a claim about the switching term, not about the poles.",
        ),
        _ => None,
    }
}

/// The two questions of "optimum", with the fastest ω0 of the reference and
/// the paper's designs.
fn optimum_note(f: &Findings) -> String {
    let at = |n: &str, k: &str| find(&f.fastest, n).and_then(|s| s.values.get(k)).copied();
    let parts: Vec<String> = std::iter::once(REFERENCE)
        .chain(PAPER)
        .map(|n| {
            format!(
                "`{n}` ω0 = {}",
                at(n, "omega0").map_or("none".into(), crate::fmt::short)
            )
        })
        .collect();
    format!(
        "\"Optimum\" asks two questions, each answered here. What a user flying the law wants: \
         the fastest design of each shape whose flight keeps peak |φ|, |θ| within {} rad (a hard \
         bound, found by bisection over ω0), judged on how well it tracks there, so the shapes \
         are compared at an equal tilt budget ({}); that is the verdict above. What the title \
         claims, asked so that speed cannot win it: the best shape at the reference's speed \
         (Nelder–Mead over the Hurwitz shapes from every prototype and preset, priced by {}); \
         a reading holds if it is level with that optimum, which is the verdict at equal speed.",
        crate::fmt::short(crate::optimum::MAX_TILT),
        parts.join(", "),
        crate::optimum::COST
    )
}

/// The equal-speed verdict's sentence.
fn equal_speed_note(f: &Findings, h: Holds) -> String {
    format!(
        "At equal speed (every design re-timed to the reference's ω0 = p0^(1/3) = {}, its shape kept, \
         so the comparison is of shapes alone) the same rule says the claim {}.",
        crate::fmt::short(f.omega0),
        h.text()
    )
}

/// Every claim's verdict.
pub fn verdicts(f: &Findings) -> Vec<Verdict> {
    Claim::ALL.iter().map(|c| verdict(f, *c)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scores(name: &str, kv: &[(&str, f64)]) -> Scores {
        Scores {
            name: name.into(),
            values: kv.iter().map(|(k, v)| (k.to_string(), *v)).collect(),
        }
    }

    fn nominal(ref_sse: f64) -> Findings {
        let mut f = Findings::default();
        f.nominal.push(scores(
            REFERENCE,
            &[
                ("steady_state_error.x", ref_sse),
                ("steady_state_error.y", ref_sse),
            ],
        ));
        for (i, n) in PAPER.iter().enumerate() {
            let v = 0.01 + 0.001 * i as f64;
            f.nominal.push(scores(
                n,
                &[("steady_state_error.x", v), ("steady_state_error.y", v)],
            ));
        }
        f
    }

    #[test]
    fn the_verdict_follows_the_numbers() {
        // The reference's error is smaller than every paper reading's: no.
        assert_eq!(
            verdict(&nominal(0.001), Claim::SteadyState).holds,
            Holds::No
        );
        // Larger than all: holds.
        assert_eq!(verdict(&nominal(0.1), Claim::SteadyState).holds, Holds::Yes);
        // Between them: holds for some (the two lowest readings).
        let v = verdict(&nominal(0.0115), Claim::SteadyState);
        assert_eq!(v.holds, Holds::Some);
        assert_eq!(v.designs[0].outcome, Outcome::Beats);
        assert_eq!(v.designs[3].outcome, Outcome::Loses);
        // eq19 (index 2, 0.012) loses and eq19-complex (0.013) loses: no note on eq. 19.
        assert!(!v.notes.iter().any(|n| n.contains("reading of eq. 19")));
    }

    #[test]
    fn values_that_read_the_same_are_level() {
        let mut f = nominal(0.01);
        for s in &mut f.nominal {
            for v in s.values.values_mut() {
                *v = 0.01 * (1.0 + 1e-5);
            }
        }
        assert_eq!(verdict(&f, Claim::SteadyState).holds, Holds::Undecided);
        assert_eq!(side(Some(f64::INFINITY), Some(7.5)), Side::Worse);
    }

    #[test]
    fn level_crossings_leave_the_excursion_to_decide() {
        let mut f = Findings::default();
        let row = |name: &str, ex: f64, cross: f64| {
            scores(
                name,
                &[
                    ("off_axis_excursion.x", ex),
                    ("off_axis_excursion.y", ex),
                    ("crossings.x", cross),
                    ("crossings.y", 0.0),
                    ("decay_ratio.x", 0.0),
                    ("decay_ratio.y", 0.0),
                ],
            )
        };
        f.nominal.push(row(REFERENCE, 0.03, 0.0));
        for n in PAPER {
            f.nominal.push(row(n, 0.02, 0.0));
        }
        let v = verdict(&f, Claim::Oscillation);
        assert_eq!(v.holds, Holds::Yes);
        assert!(v.notes[0].contains("level for every design"));
        // One reading crossing zero twice now counts against it: mixed.
        f.nominal[3] = row("eq19", 0.02, 2.0);
        let v = verdict(&f, Claim::Oscillation);
        assert_eq!(v.holds, Holds::Some);
        assert_eq!(v.designs[2].outcome, Outcome::Mixed);
        assert!(v.notes.iter().any(|n| n.contains("reading of eq. 19")));
    }
}
