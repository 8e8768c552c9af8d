//! Partial changes to the lab, as JSON: `{"a": {..}, "b": {..}, "both": {..}}`.
//!
//! Each value is a JSON merge patch (RFC 7386) onto that side's scenario, so
//! `{"b": {"controller": {"gains": {"boundary_layer": 0.1}}}}` changes one
//! number. `{"b": {"preset": "eq19"}}` is a shortcut for that preset's poles.
//! A change is checked whole before anything is stored: an invalid one changes nothing.

use crate::lab::{Lab, Side};
use serde_json::{Map, Value};
use sosmc::{Preset, Scenario};

/// RFC 7386: objects merge key by key, `null` removes, anything else replaces.
pub fn merge(target: &mut Value, patch: &Value) {
    let Value::Object(p) = patch else {
        *target = patch.clone();
        return;
    };
    if !target.is_object() {
        *target = Value::Object(Map::new());
    }
    if let Value::Object(t) = target {
        for (k, v) in p {
            if v.is_null() {
                t.remove(k);
            } else {
                merge(t.entry(k.clone()).or_insert(Value::Null), v);
            }
        }
    }
}

/// The smallest merge patch that turns `from` into `to` (arrays replace whole).
pub fn diff(from: &Value, to: &Value) -> Option<Value> {
    match (from, to) {
        (Value::Object(f), Value::Object(t)) => {
            let mut out = Map::new();
            for (k, tv) in t {
                match f.get(k) {
                    Some(fv) => {
                        if let Some(d) = diff(fv, tv) {
                            out.insert(k.clone(), d);
                        }
                    }
                    None => {
                        out.insert(k.clone(), tv.clone());
                    }
                }
            }
            for k in f.keys() {
                if !t.contains_key(k) {
                    out.insert(k.clone(), Value::Null);
                }
            }
            (!out.is_empty()).then_some(Value::Object(out))
        }
        _ => (from != to).then(|| to.clone()),
    }
}

/// A pole design is one of `real_poles`, `real_and_pair` or `coefficients`
/// (an externally tagged enum): a patch that names one form replaces the
/// other, instead of merging into an object with two forms.
fn replace_design_forms(v: &mut Value, patch: &Value) {
    for key in ["x_theta", "y_phi"] {
        let at = format!("/controller/placement/{key}");
        let Some(p) = patch.pointer(&at).and_then(Value::as_object) else {
            continue;
        };
        if let Some(t) = v.pointer_mut(&at).and_then(Value::as_object_mut) {
            t.retain(|k, _| p.contains_key(k));
        }
    }
}

/// Applies a merge patch to a scenario, through the core's parser (so errors
/// name the field). `preset` is taken out first and applied after.
pub fn patch_scenario(sc: &Scenario, patch: &Value) -> Result<Scenario, String> {
    let mut patch = patch.clone();
    let preset = match patch.as_object_mut().and_then(|o| o.remove("preset")) {
        None | Some(Value::Null) => None,
        Some(Value::String(name)) => Some(Preset::from_name(&name)?),
        Some(other) => return Err(format!("preset: expected a preset name, got {other}")),
    };
    let mut v = serde_json::to_value(sc).map_err(|e| e.to_string())?;
    merge(&mut v, &patch);
    replace_design_forms(&mut v, &patch);
    let text = serde_json::to_string(&v).map_err(|e| e.to_string())?;
    let out = Scenario::from_json(&text).map_err(|e| e.to_string())?;
    Ok(match preset {
        Some(p) => out.with_preset(p),
        None => out,
    })
}

/// Works out the pair of scenarios a change would give, without storing it.
///
/// `both` applies to both sides first, then `a`, then `b`; the shared part of
/// the last side a patch touched wins (A and B always share it).
pub fn propose(lab: &Lab, change: &str) -> Result<[Scenario; 2], String> {
    propose_on(lab.scenario(Side::A), lab.scenario(Side::B), change)
}

/// [`propose`] on a copy of the two scenarios (the browser hook checks a
/// change this way before queueing it for the next frame).
pub fn propose_on(a: &Scenario, b: &Scenario, change: &str) -> Result<[Scenario; 2], String> {
    let v: Value = serde_json::from_str(change).map_err(|e| format!("not JSON: {e}"))?;
    let Value::Object(obj) = v else {
        return Err("expected an object like {\"b\": {...}}".into());
    };
    for k in obj.keys() {
        if !matches!(k.as_str(), "a" | "b" | "both") {
            return Err(format!("unknown key `{k}` (expected a, b or both)"));
        }
    }
    let mut pair = [a.clone(), b.clone()];
    if let Some(p) = obj.get("both") {
        for side in Side::BOTH {
            pair[side.index()] =
                patch_scenario(&pair[side.index()], p).map_err(|e| format!("both: {e}"))?;
        }
    }
    for side in Side::BOTH {
        if let Some(p) = obj.get(side.key()) {
            let new = patch_scenario(&pair[side.index()], p)
                .map_err(|e| format!("{}: {e}", side.key()))?;
            let other = side.other().index();
            pair[other] = crate::lab::with_shared(&pair[other], &new);
            pair[side.index()] = new;
        }
    }
    Ok(pair)
}

/// Applies a change to the lab; returns the sides re-run.
pub fn apply(lab: &mut Lab, change: &str) -> Result<Vec<Side>, String> {
    let pair = propose(lab, change)?;
    Ok(lab.commit(pair))
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn merge_and_diff_round_trip() {
        let a = json!({"x": 1, "o": {"p": 2, "q": [1, 2]}, "gone": true});
        let b = json!({"x": 1, "o": {"p": 3, "q": [1]}, "new": "n"});
        let d = diff(&a, &b).unwrap();
        let mut m = a.clone();
        merge(&mut m, &d);
        assert_eq!(m, b);
        assert_eq!(diff(&a, &a), None);
    }

    #[test]
    fn gain_patch_and_preset_shortcut() {
        let mut lab = Lab::default();
        let rerun = apply(
            &mut lab,
            r#"{"b": {"controller": {"gains": {"boundary_layer": 0.1}}}}"#,
        )
        .unwrap();
        assert_eq!(rerun, vec![Side::B]);
        assert_eq!(lab.scenario(Side::B).controller.gains.boundary_layer, 0.1);
        apply(&mut lab, r#"{"b": {"preset": "eq19"}}"#).unwrap();
        assert_eq!(lab.preset(Side::B), Some(Preset::Eq19));
    }

    #[test]
    fn a_design_patch_replaces_the_form() {
        let mut lab = Lab::default();
        // B is given as coefficients (s33); a patch in pole form replaces them.
        apply(
            &mut lab,
            r#"{"b": {"controller": {"placement": {"x_theta": {"real_poles": [0.5, -2, -2]}}}}}"#,
        )
        .unwrap();
        let pl = lab.scenario(Side::B).controller.placement;
        assert_eq!(pl.x_theta, sosmc::Design::RealPoles([0.5, -2.0, -2.0]));
        assert!(lab.result(Side::B).unwrap().outcome.is_diverged());
        // Same form: fields merge.
        apply(&mut lab, r#"{"a": {"preset": "eq19-complex"}}"#).unwrap();
        apply(
            &mut lab,
            r#"{"a": {"controller": {"placement": {"x_theta": {"real_and_pair": {"im": 1.5}}}}}}"#,
        )
        .unwrap();
        assert_eq!(
            lab.scenario(Side::A).controller.placement.x_theta,
            sosmc::Design::RealAndPair {
                real: -0.5,
                re: -2.2,
                im: 1.5
            }
        );
    }

    #[test]
    fn invalid_patch_changes_nothing() {
        let mut lab = Lab::default();
        let before = lab.scenario(Side::B).clone();
        for bad in [
            r#"{"b": {"plant": {"m": -1}}}"#,
            r#"{"b": {"controler": {}}}"#,
            r#"{"b": {"preset": "nope"}}"#,
            r#"{"c": {}}"#,
            "not json",
        ] {
            assert!(apply(&mut lab, bad).is_err(), "{bad}");
            assert_eq!(lab.scenario(Side::B), &before);
        }
        let e = apply(&mut lab, r#"{"b": {"plant": {"m": "heavy"}}}"#).unwrap_err();
        assert!(e.contains("plant.m"), "{e}");
    }
}
