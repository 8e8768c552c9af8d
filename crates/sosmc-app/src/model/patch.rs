//! Partial changes to the lab, as JSON: `{"a": {..}, "b": {..}, "both": {..}}`.
//!
//! Each value is a JSON merge patch onto that side's scenario, applied by the
//! core's rules ([`sosmc::patch`]), so
//! `{"b": {"controller": {"gains": {"boundary_layer": 0.1}}}}` changes one
//! number. `{"b": {"preset": "eq19"}}` is a shortcut for that preset's poles.
//! A change is checked whole before anything is stored: an invalid one changes nothing.

use crate::model::lab::{Lab, Side};
use serde_json::Value;
use sosmc::Scenario;

pub use sosmc::patch::{diff, merge};

/// Applies a merge patch to one side's scenario by the core's rules
/// ([`sosmc::patch::apply`]); the error is the core's message, naming the field.
pub fn patch_scenario(sc: &Scenario, patch: &Value) -> Result<Scenario, String> {
    sosmc::patch::apply(sc, patch).map_err(|e| e.to_string())
}

/// Works out the pair of scenarios a change would give, without storing it.
///
/// `both` applies to both sides first, then `a`, then `b`; the shared part of
/// the last side a patch touched wins (A and B always share it).
pub fn propose(lab: &Lab, change: &str) -> Result<[Scenario; 2], String> {
    propose_on(lab.scenario(Side::A), lab.scenario(Side::B), change)
}

/// [`propose`] on two given scenarios (the app's `apply_change`, which the
/// browser hook's `set` calls, works on the lab's own pair this way).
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
            pair[other] = crate::model::lab::with_shared(&pair[other], &new);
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
        assert_eq!(lab.preset(Side::B), Some(sosmc::Preset::Eq19));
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
