//! The whole experiment in a URL hash, so a copied link reopens it.
//!
//! Format: `#s=` + base64url(JSON `{"a": patch, "b": patch}`), each patch the
//! merge-patch difference from the default scenario (short for small edits).

use crate::lab::{Lab, Side};
use crate::patch::{diff, patch_scenario};
use base64::Engine;
use base64::engine::general_purpose::URL_SAFE_NO_PAD;
use serde_json::{Map, Value};
use sosmc::Scenario;

const PREFIX: &str = "s=";

fn default_value() -> Value {
    serde_json::to_value(Scenario::default()).unwrap_or(Value::Null)
}

/// The hash (without `#`) that encodes both scenarios.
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
    let json = Value::Object(obj).to_string();
    format!("{PREFIX}{}", URL_SAFE_NO_PAD.encode(json))
}

/// Decodes a hash (with or without `#`) into A's and B's scenarios.
pub fn decode(hash: &str) -> Result<[Scenario; 2], String> {
    let h = hash.trim_start_matches('#');
    let data = h
        .strip_prefix(PREFIX)
        .ok_or_else(|| format!("the link's state does not start with `{PREFIX}`"))?;
    let bytes = URL_SAFE_NO_PAD
        .decode(data.trim_end_matches('='))
        .map_err(|e| format!("the link's state is not base64: {e}"))?;
    let text = String::from_utf8(bytes).map_err(|_| "the link's state is not UTF-8".to_string())?;
    let v: Value =
        serde_json::from_str(&text).map_err(|e| format!("the link's state is not JSON: {e}"))?;
    let base = Scenario::default();
    let get = |side: Side| -> Result<Scenario, String> {
        let p = v
            .get(side.key())
            .cloned()
            .unwrap_or(Value::Object(Map::new()));
        patch_scenario(&base, &p).map_err(|e| format!("{}: {e}", side.key()))
    };
    Ok([get(Side::A)?, get(Side::B)?])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip() {
        let mut lab = Lab::default();
        let mut sc = lab.scenario(Side::B).clone();
        sc.controller.gains.boundary_layer = 0.123;
        sc.noise.sigma_angle = 0.002;
        lab.set(Side::B, sc).unwrap();
        let h = encode(&lab);
        let [a, b] = decode(&format!("#{h}")).unwrap();
        assert_eq!(&a, lab.scenario(Side::A));
        assert_eq!(&b, lab.scenario(Side::B));
    }

    #[test]
    fn garbage_is_refused() {
        assert!(decode("#s=!!!").is_err());
        assert!(decode("#hello").is_err());
        let bad = URL_SAFE_NO_PAD.encode(r#"{"a": {"plant": {"m": -2}}}"#);
        let e = decode(&format!("s={bad}")).unwrap_err();
        assert!(e.contains("plant.m"), "{e}");
    }
}
