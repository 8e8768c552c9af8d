//! Reading the browser hook's study commands: serde types that refuse
//! unknown fields, read from the change's JSON with the refused field named.
//!
//! May import: serde only (each study's command type lives with its study
//! and is read through here).

use serde::de::DeserializeOwned;
use serde_json::Value;

/// Reads `v` as a command `T` whose place in the change is `what` (`study`,
/// `study.reproduce`): a refusal names the field (`study.sweep.x: …`), an
/// unknown one included (`study.bogus: unknown field, expected one of …`).
pub fn read<T: DeserializeOwned>(v: &Value, what: &str) -> Result<T, String> {
    if !v.is_object() {
        return Err(format!("{what}: expected an object of settings, not {v}"));
    }
    serde_path_to_error::deserialize(v).map_err(|e| {
        let path = e.path().to_string();
        let at = if path == "." {
            what.to_string()
        } else {
            format!("{what}.{path}")
        };
        let msg = e.into_inner().to_string();
        // serde names an unknown field in its message, the path is its parent's.
        match msg
            .strip_prefix("unknown field `")
            .and_then(|r| r.split_once('`'))
        {
            Some((name, rest)) => format!("{at}.{name}: unknown field{rest}"),
            None => format!("{at}: {msg}"),
        }
    })
}
