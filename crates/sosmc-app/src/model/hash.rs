//! The whole experiment in a URL hash, so a copied link reopens it.
//!
//! Format: `#s=` + base64url(JSON `{"a": patch, "b": patch}`), each patch the
//! merge-patch difference from the default scenario (short for small edits).
//! A side flown by the firmware's build is listed beside them, `"firmware":
//! ["b"]` (only when there is one, so a link without it is what it always was:
//! the choice is the lab's, not the scenario's).
//!
//! Reading a link is lenient where it can be: a link is often hand-edited,
//! truncated by a mail client, or written by an older lab, and losing a whole
//! experiment to one bad number would be worse than opening the rest of it.
//! So a side whose patch does not apply whole is applied setting by setting,
//! and every setting that could not be read is named in [`Restored::problems`]
//! for the lab to show. Only a link whose envelope cannot be read at all (no
//! `s=`, not base64, not UTF-8, not a JSON object) is an error.

use crate::model::lab::{Lab, Side, with_shared};
use crate::model::patch::{diff, patch_scenario};
use base64::Engine;
use base64::engine::general_purpose::URL_SAFE_NO_PAD;
use serde_json::{Map, Value};
use sosmc::Scenario;

const PREFIX: &str = "s=";

/// At most this many partial patches are tried per side when its patch does not
/// apply whole: each try re-parses a scenario, and a hostile link could list
/// thousands of keys. What is left untried is reported, not dropped silently.
const MAX_TRIES: usize = 256;

/// At most this many problems are listed; the rest are counted in the last line.
const MAX_PROBLEMS: usize = 12;

fn default_value() -> Value {
    serde_json::to_value(Scenario::default()).unwrap_or(Value::Null)
}

/// The envelope's key listing the sides flown by the firmware's build.
const FIRMWARE_KEY: &str = "firmware";

/// The hash (without `#`) that encodes both scenarios (and the sides flown by
/// the firmware's build).
pub fn encode(lab: &Lab) -> String {
    let base = default_value();
    let mut obj = Map::new();
    for side in Side::BOTH {
        let v = serde_json::to_value(lab.scenario(side)).unwrap_or(Value::Null);
        obj.insert(
            side.key().into(),
            diff(&base, &v).unwrap_or(Value::Object(Map::new())),
        );
    }
    let fw: Vec<Value> = Side::BOTH
        .into_iter()
        .filter(|s| lab.firmware(*s))
        .map(|s| Value::from(s.key()))
        .collect();
    if !fw.is_empty() {
        obj.insert(FIRMWARE_KEY.into(), Value::Array(fw));
    }
    let json = Value::Object(obj).to_string();
    format!("{PREFIX}{}", URL_SAFE_NO_PAD.encode(json))
}

/// What a link gave.
#[derive(Clone, Debug, PartialEq)]
pub struct Restored {
    /// A's and B's scenarios: every setting of the link that could be read,
    /// the defaults for the rest. Both are valid scenarios.
    pub scenarios: [Scenario; 2],
    /// Which sides fly the firmware's build (A then B).
    pub firmware: [bool; 2],
    /// One line per setting that could not be read, naming it (`b.plant.m: …`).
    /// Empty when the whole link was read.
    pub problems: Vec<String>,
}

/// Reads the JSON object inside a hash (with or without `#`).
fn envelope(hash: &str) -> Result<Map<String, Value>, String> {
    let h = hash.trim_start_matches('#');
    let data = h
        .strip_prefix(PREFIX)
        .ok_or_else(|| format!("the link's state does not start with `{PREFIX}`"))?;
    let bytes = URL_SAFE_NO_PAD
        .decode(data.trim_end_matches('='))
        .map_err(|e| format!("the link's state is not base64: {e}"))?;
    let text = String::from_utf8(bytes).map_err(|_| "the link's state is not UTF-8".to_string())?;
    match serde_json::from_str(&text) {
        Ok(Value::Object(obj)) => Ok(obj),
        Ok(other) => Err(format!(
            "the link's state is not a JSON object of sides (it is {})",
            kind(&other)
        )),
        Err(e) => Err(format!("the link's state is not JSON: {e}")),
    }
}

/// "a string", "an array" … for messages.
fn kind(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "an array",
        Value::Object(_) => "an object",
    }
}

/// `value` placed at `path` inside empty objects: `{"plant": {"m": 2}}`.
fn nest(path: &[&str], value: &Value) -> Value {
    path.iter().rev().fold(value.clone(), |inner, key| {
        let mut m = Map::new();
        m.insert((*key).to_string(), inner);
        Value::Object(m)
    })
}

/// One side's patch, applied as far as it can be read.
struct SideReader {
    sc: Scenario,
    /// The settings that could not be read: their path in the patch, and why.
    failed: Vec<(Vec<String>, String)>,
    /// Partial patches tried so far on this side.
    tries: usize,
}

impl SideReader {
    /// Reads `patch` (a side's value in the link) onto the default scenario.
    fn read(patch: Option<&Value>) -> Self {
        let mut r = Self {
            sc: Scenario::default(),
            failed: Vec::new(),
            tries: 0,
        };
        match patch {
            None => {}
            Some(p @ Value::Object(_)) => r.apply(&[], p),
            Some(p) => r.failed.push((
                Vec::new(),
                format!("expected an object of changes, got {}", kind(p)),
            )),
        }
        r
    }

    /// Applies `value` at `path`. If it does not apply and the scenario has an
    /// object there too, its keys are applied one by one; otherwise it is
    /// recorded with the core's reason. Descending only where the scenario
    /// has the same structure keeps a design form (`real_and_pair: {…}`) or a
    /// new gust whole, since their fields only make sense together.
    fn apply(&mut self, path: &[&str], value: &Value) {
        let owned = || path.iter().map(|k| (*k).to_string()).collect::<Vec<_>>();
        if self.tries >= MAX_TRIES {
            let why = "not tried (the link has too many settings that do not apply)";
            self.failed.push((owned(), why.into()));
            return;
        }
        self.tries += 1;
        let err = match patch_scenario(&self.sc, &nest(path, value)) {
            Ok(sc) => {
                self.sc = sc;
                return;
            }
            Err(e) => e,
        };
        let here = serde_json::to_value(&self.sc).ok();
        let known = here
            .as_ref()
            .and_then(|v| v.pointer(&pointer(path)))
            .and_then(Value::as_object);
        match (value, known) {
            (Value::Object(keys), Some(known)) if !keys.is_empty() => {
                for (k, v) in keys {
                    let mut p = path.to_vec();
                    p.push(k);
                    // Scenarios refuse unknown fields, so one need not be tried;
                    // but `preset` is the patches' own shortcut, and an object of
                    // one key is an enum's form (`{"real_poles": …}`) where
                    // another form's name is valid.
                    let try_it = known.contains_key(k)
                        || known.len() == 1
                        || (path.is_empty() && k == "preset");
                    if try_it {
                        self.apply(&p, v);
                    } else {
                        let owned: Vec<String> = p.iter().map(|k| (*k).to_string()).collect();
                        self.failed.push((owned, "not a setting of the lab".into()));
                    }
                }
            }
            _ => self.failed.push((owned(), err)),
        }
    }
}

/// The JSON pointer (RFC 6901) of a path of keys.
fn pointer<S: AsRef<str>>(path: &[S]) -> String {
    path.iter()
        .map(|k| format!("/{}", k.as_ref().replace('~', "~0").replace('/', "~1")))
        .collect()
}

/// Whether a path lies in the part of a scenario A and B share (all but the
/// controller's kind and each law's own settings: see [`crate::model::lab`]).
fn is_shared(path: &[String]) -> bool {
    match path {
        [] => false,
        [c, rest @ ..] if c == "controller" => matches!(
            rest.first().map(String::as_str),
            Some(k) if !matches!(k, "kind" | "pid" | "gains" | "placement")
        ),
        _ => true,
    }
}

/// A and B share the experiment (plant, reference, noise …) and the lab takes
/// it from A. A shared setting A's copy could not give is taken from B's copy
/// of the link where that reads; what B cannot give either stays reported.
fn fill_shared_from_b(a: &mut SideReader, b: &SideReader, b_patch: Option<&Value>) {
    let failed = std::mem::take(&mut a.failed);
    for (path, why) in failed {
        let from_b = match path.as_slice() {
            // Nothing of A could be read: all of its experiment is B's.
            [] => {
                a.sc = with_shared(&a.sc, &b.sc);
                None
            }
            [c] if c == "controller" => {
                a.sc.controller.model = b.sc.controller.model;
                None
            }
            _ if is_shared(&path) => {
                b_patch
                    .and_then(|p| p.pointer(&pointer(&path)))
                    .and_then(|v| {
                        let keys: Vec<&str> = path.iter().map(String::as_str).collect();
                        patch_scenario(&a.sc, &nest(&keys, v)).ok()
                    })
            }
            _ => None,
        };
        match from_b {
            Some(sc) => a.sc = sc,
            None => a.failed.push((path, why)),
        }
    }
}

/// "b.plant.m: why", for the lab's banner. The core's reason names the field
/// itself and where in its input it failed: the field is said once, and the
/// line and column (of the lab's own re-serialised JSON, not of the link) go.
fn describe(side: Side, path: &[String], why: &str) -> String {
    let dotted = path.join(".");
    let mut why = why;
    if let Some(i) = why.rfind(" (line ")
        && why.ends_with(')')
    {
        why = &why[..i];
    }
    if !dotted.is_empty()
        && let Some(rest) = why.strip_prefix(&format!("{dotted}: "))
    {
        why = rest;
    }
    if dotted.is_empty() {
        format!("{}: {why}", side.key())
    } else {
        format!("{}.{dotted}: {why}", side.key())
    }
}

/// Decodes a hash (with or without `#`) into A's and B's scenarios, keeping
/// whatever can be read; see the module's documentation.
pub fn decode(hash: &str) -> Result<Restored, String> {
    let obj = envelope(hash)?;
    let mut problems: Vec<String> = obj
        .keys()
        .filter(|k| !Side::BOTH.iter().any(|s| s.key() == k.as_str()) && *k != FIRMWARE_KEY)
        .map(|k| format!("`{k}`: not a side of the lab (expected a or b)"))
        .collect();
    let firmware = read_firmware(obj.get(FIRMWARE_KEY), &mut problems);
    let mut a = SideReader::read(obj.get(Side::A.key()));
    let b = SideReader::read(obj.get(Side::B.key()));
    if obj.contains_key(Side::A.key()) {
        fill_shared_from_b(&mut a, &b, obj.get(Side::B.key()));
    } else {
        // A link of B alone: the experiment is B's.
        a.sc = with_shared(&a.sc, &b.sc);
    }
    for (side, r) in [(Side::A, &a), (Side::B, &b)] {
        problems.extend(r.failed.iter().map(|(p, why)| describe(side, p, why)));
    }
    if problems.len() > MAX_PROBLEMS {
        let more = problems.len() - (MAX_PROBLEMS - 1);
        problems.truncate(MAX_PROBLEMS - 1);
        problems.push(format!("… and {more} more"));
    }
    Ok(Restored {
        scenarios: [a.sc, b.sc],
        firmware,
        problems,
    })
}

/// The envelope's list of sides flown by the firmware's build: every side key
/// that reads, each other entry named in `problems`.
fn read_firmware(v: Option<&Value>, problems: &mut Vec<String>) -> [bool; 2] {
    let mut fw = [false; 2];
    let items = match v {
        None => return fw,
        Some(Value::Array(items)) => items,
        Some(other) => {
            problems.push(format!(
                "`{FIRMWARE_KEY}`: expected a list of sides (\"a\", \"b\"), got {}",
                kind(other)
            ));
            return fw;
        }
    };
    for item in items {
        match Side::BOTH.iter().find(|s| item.as_str() == Some(s.key())) {
            Some(s) => fw[s.index()] = true,
            None => problems.push(format!(
                "`{FIRMWARE_KEY}`: {item} is not a side of the lab (expected \"a\" or \"b\")"
            )),
        }
    }
    fw
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn hash_of(v: &Value) -> String {
        format!("#{PREFIX}{}", URL_SAFE_NO_PAD.encode(v.to_string()))
    }

    #[test]
    fn round_trip() {
        let mut lab = Lab::default();
        let mut sc = lab.scenario(Side::B).clone();
        sc.controller.gains.boundary_layer = 0.123;
        sc.noise.sigma_angle = 0.002;
        lab.set(Side::B, sc).unwrap();
        let h = encode(&lab);
        let r = decode(&format!("#{h}")).unwrap();
        assert_eq!(r.problems, Vec::<String>::new());
        assert_eq!(&r.scenarios[0], lab.scenario(Side::A));
        assert_eq!(&r.scenarios[1], lab.scenario(Side::B));
    }

    #[test]
    fn an_unreadable_envelope_is_an_error() {
        assert!(decode("#s=!!!").unwrap_err().contains("base64"));
        assert!(decode("#hello").unwrap_err().contains("does not start"));
        let e = decode(&hash_of(&json!([1, 2]))).unwrap_err();
        assert!(e.contains("not a JSON object"), "{e}");
        let text = URL_SAFE_NO_PAD.encode("{\"a\": ");
        assert!(
            decode(&format!("s={text}"))
                .unwrap_err()
                .contains("not JSON")
        );
    }

    #[test]
    fn a_bad_setting_is_named_and_the_rest_is_kept() {
        let h = hash_of(&json!({
            "a": {"plant": {"m": -2, "jx": 0.02}, "noise": {"sigma_angle": 0.003}},
            "b": {"controller": {"gains": {"boundary_layer": 0.2}}},
        }));
        let r = decode(&h).unwrap();
        assert_eq!(r.problems.len(), 1, "{:?}", r.problems);
        assert_eq!(r.problems, ["a.plant.m: must be > 0, got -2"]);
        let [a, b] = &r.scenarios;
        assert_eq!(a.plant.m, Scenario::default().plant.m);
        assert_eq!(a.plant.jx, 0.02);
        assert_eq!(a.noise.sigma_angle, 0.003);
        assert_eq!(b.controller.gains.boundary_layer, 0.2);
    }

    #[test]
    fn a_broken_side_leaves_the_other_and_the_shared_part_from_it() {
        let h = hash_of(&json!({
            "a": "garbage",
            "b": {"noise": {"sigma_angle": 0.004}, "controller": {"gains": {"cz": 3.0}}},
        }));
        let r = decode(&h).unwrap();
        assert_eq!(r.problems.len(), 1);
        assert!(
            r.problems[0].starts_with("a: expected an object"),
            "{:?}",
            r.problems
        );
        let [a, b] = &r.scenarios;
        assert_eq!(b.controller.gains.cz, 3.0);
        // A keeps its own (default) controller but flies B's experiment.
        assert_eq!(
            a.controller.gains.cz,
            Scenario::default().controller.gains.cz
        );
        assert_eq!(a.noise.sigma_angle, 0.004);
    }

    #[test]
    fn a_shared_setting_a_cannot_give_is_read_from_b() {
        let h = hash_of(&json!({
            "a": {"noise": {"sigma_angle": "0.002", "seed": 7}, "controller": {"gains": {"cz": 2.0}}},
            "b": {"noise": {"sigma_angle": 0.002, "seed": 7}},
        }));
        let r = decode(&h).unwrap();
        assert_eq!(r.problems, Vec::<String>::new());
        let [a, b] = &r.scenarios;
        assert_eq!(a.noise, b.noise);
        assert_eq!(a.noise.sigma_angle, 0.002);
        assert_eq!(a.controller.gains.cz, 2.0);
        // A's own settings are never taken from B.
        let h = hash_of(&json!({
            "a": {"controller": {"gains": {"cz": "x"}}},
            "b": {"controller": {"gains": {"cz": 3.0}}},
        }));
        let r = decode(&h).unwrap();
        assert_eq!(r.problems.len(), 1);
        assert_eq!(
            r.scenarios[0].controller.gains.cz,
            Scenario::default().controller.gains.cz
        );
    }

    #[test]
    fn the_controller_kind_is_a_sides_own() {
        let mut lab = Lab::default();
        lab.set_kind(Side::B, sosmc::ControllerKind::Pid);
        let mut sc = lab.scenario(Side::B).clone();
        sc.controller.pid.max_tilt = 0.5;
        lab.set(Side::B, sc).unwrap();
        let r = decode(&encode(&lab)).unwrap();
        assert_eq!(r.problems, Vec::<String>::new());
        assert_eq!(&r.scenarios[0], lab.scenario(Side::A));
        assert_eq!(&r.scenarios[1], lab.scenario(Side::B));
        // A's unreadable kind is not taken from B: it is A's own setting.
        let h = hash_of(&json!({
            "a": {"controller": {"kind": "lqr"}},
            "b": {"controller": {"kind": "pid"}},
        }));
        let r = decode(&h).unwrap();
        assert_eq!(r.problems.len(), 1, "{:?}", r.problems);
        assert!(
            r.problems[0].starts_with("a.controller.kind"),
            "{:?}",
            r.problems
        );
        assert_eq!(r.scenarios[0].controller.kind, sosmc::ControllerKind::Sosmc);
        assert_eq!(r.scenarios[1].controller.kind, sosmc::ControllerKind::Pid);
    }

    #[test]
    fn a_design_form_is_read_whole() {
        let h = hash_of(&json!({"b": {"controller": {"placement": {"x_theta":
            {"real_and_pair": {"real": -1.0, "re": -2.0, "im": "wide"}}}}}}));
        let r = decode(&h).unwrap();
        assert_eq!(r.problems.len(), 1, "{:?}", r.problems);
        assert!(r.problems[0].contains("im"), "{:?}", r.problems);
        assert_eq!(r.scenarios[1], Scenario::default());
    }

    #[test]
    fn the_firmware_choice_round_trips_and_is_absent_by_default() {
        let mut lab = Lab::default();
        let plain = encode(&lab);
        let r = decode(&plain).unwrap();
        assert_eq!(r.firmware, [false, false]);
        lab.set_firmware_sosmc(Side::B)
            .expect("the paper's scenario flies");
        let h = encode(&lab);
        assert_ne!(h, plain);
        let r = decode(&h).unwrap();
        assert!(r.problems.is_empty(), "{:?}", r.problems);
        assert_eq!(r.firmware, [false, true]);
        assert_eq!(&r.scenarios[1], lab.scenario(Side::B));
        // A bad entry is named; the good ones and the scenarios are kept.
        let bad = hash_of(&json!({"a": {}, "firmware": ["a", "c", 3]}));
        let r = decode(&bad).unwrap();
        assert_eq!(r.firmware, [true, false]);
        assert_eq!(r.problems.len(), 2, "{:?}", r.problems);
        let r = decode(&hash_of(&json!({"firmware": "b"}))).unwrap();
        assert_eq!(r.firmware, [false, false]);
        assert!(r.problems[0].contains("list of sides"), "{:?}", r.problems);
    }

    #[test]
    fn unknown_sides_and_keys_are_reported() {
        let h = hash_of(&json!({"c": {}, "a": {"plant": {"mass": 2}, "dt": 0.002}}));
        let r = decode(&h).unwrap();
        assert_eq!(r.problems.len(), 2, "{:?}", r.problems);
        assert!(r.problems.iter().any(|p| p.starts_with("`c`")));
        assert!(
            r.problems
                .contains(&"a.plant.mass: not a setting of the lab".to_string())
        );
        assert_eq!(r.scenarios[0].dt, 0.002);
    }

    #[test]
    fn a_link_of_many_bad_keys_is_cut_short() {
        let keys: Map<String, Value> = (0..5000).map(|i| (format!("k{i}"), json!(i))).collect();
        let h = hash_of(&json!({"a": {"plant": Value::Object(keys)}}));
        let r = decode(&h).unwrap();
        assert_eq!(r.problems.len(), MAX_PROBLEMS);
        assert!(r.problems.last().unwrap().contains("more"));
        assert_eq!(r.scenarios[0], Scenario::default());
    }
}
