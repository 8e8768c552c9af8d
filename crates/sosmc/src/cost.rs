//! A weighted sum of metrics, the one number a sweep can colour by and an
//! optimiser can minimise: `rmse.x + rmse.y + 0.01*chattering.u2`.
//!
//! Every metric is lower-is-better, so a non-negative weighted sum is too.
//! A run that did not fly the whole duration (diverged, refused, or a design
//! that is not Hurwitz) costs +∞; a step that never settled makes a settling
//! term +∞; a term with nothing to measure (no step on that axis) adds 0.

use crate::batch::{Cell, Row, Status, metric_keys};
use serde::{Deserialize, Serialize};
use std::fmt;

/// The default cost: tracking in the plane, plus what it costs in the
/// attitude loop, chattering (Σ|Δu| of the torques u2 and u3) and peak tilt
/// (|φ| and |θ|), each at a weight the user can change.
///
/// Why these weights: tracking alone is no design criterion (faster poles
/// keep lowering RMSE until the size bound stops them, at 40,000 steps of
/// 50,000 needing ω² < 0 on the paper's run), so the attitude terms must
/// count. At 0.001 m per N·m of chattering and 1 m per rad of peak tilt,
/// each attitude term of the reference study's (λ+2)³ weighs 0.10–0.17
/// against its 0.25 m of RMSE x + y: the same order, neither dominant.
pub const DEFAULT: &str = "rmse.x + rmse.y + 0.001*chattering.u2 + 0.001*chattering.u3 \
                           + peak_tilt.phi + peak_tilt.theta";

/// Only tracking in the plane (the default before the attitude terms).
pub const TRACKING: &str = "rmse.x + rmse.y";

/// `Σ weight·metric` over named metrics.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Cost {
    /// (weight, metric key), weights ≥ 0.
    pub terms: Vec<(f64, String)>,
}

impl Default for Cost {
    fn default() -> Self {
        Cost::parse(DEFAULT).unwrap_or(Cost { terms: Vec::new() })
    }
}

impl Cost {
    /// Reads `term + term + …`, each term `key`, `W*key` or `key*W` with W ≥ 0.
    pub fn parse(text: &str) -> Result<Cost, String> {
        let keys = metric_keys();
        let mut terms = Vec::new();
        for raw in text.split('+') {
            let t = raw.trim();
            if t.is_empty() {
                return Err(format!(
                    "`{text}`: an empty term (two `+` in a row, or one at an end)"
                ));
            }
            let (w, key) = match t.split_once('*') {
                None => (1.0, t),
                Some((a, b)) => {
                    let (a, b) = (a.trim(), b.trim());
                    match (a.parse::<f64>(), b.parse::<f64>()) {
                        (Ok(w), _) => (w, b),
                        (_, Ok(w)) => (w, a),
                        _ => return Err(format!("`{t}`: a term is KEY or WEIGHT*KEY")),
                    }
                }
            };
            if !w.is_finite() || w < 0.0 {
                return Err(format!(
                    "`{t}`: the weight must be a finite number ≥ 0, got {w}"
                ));
            }
            if !keys.iter().any(|k| k == key) {
                return Err(format!(
                    "`{key}` is not a metric (one of: {})",
                    keys.join(", ")
                ));
            }
            terms.push((w, key.to_string()));
        }
        Ok(Cost { terms })
    }

    /// Sets weights `NAME=W,NAME=W`: NAME a metric key, or `chattering`
    /// (u2 and u3), `tilt` (peak φ and θ), `effort` (u2 and u3), `settling`
    /// (x and y), `steady` (steady-state x and y). A key the cost has gets
    /// the new weight (0 drops it); a key it lacks is added.
    pub fn with_weights(mut self, text: &str) -> Result<Cost, String> {
        for item in text.split(',').map(str::trim).filter(|s| !s.is_empty()) {
            let (name, w) = item
                .split_once('=')
                .ok_or_else(|| format!("`{item}` is not NAME=WEIGHT (e.g. chattering=0.01)"))?;
            let w: f64 = w
                .trim()
                .parse()
                .map_err(|_| format!("`{item}`: `{w}` is not a number"))?;
            if !w.is_finite() || w < 0.0 {
                return Err(format!("`{item}`: the weight must be a finite number ≥ 0"));
            }
            let keys: Vec<String> = match name.trim() {
                "chattering" => vec!["chattering.u2".into(), "chattering.u3".into()],
                "tilt" => vec!["peak_tilt.phi".into(), "peak_tilt.theta".into()],
                "effort" => vec!["effort.u2".into(), "effort.u3".into()],
                "settling" => vec!["settling_time.x".into(), "settling_time.y".into()],
                "steady" => vec!["steady_state_error.x".into(), "steady_state_error.y".into()],
                k if metric_keys().iter().any(|m| m == k) => vec![k.to_string()],
                k => {
                    return Err(format!(
                        "`{k}` is neither a metric nor one of chattering, tilt, effort, settling, steady"
                    ));
                }
            };
            for k in keys {
                match self.terms.iter_mut().find(|(_, key)| *key == k) {
                    Some(t) => t.0 = w,
                    None => self.terms.push((w, k)),
                }
            }
            self.terms.retain(|(w, _)| *w > 0.0);
        }
        Ok(self)
    }

    /// The cost of metric cells in the order of [`metric_keys`].
    pub fn of_cells(&self, cells: &[Cell]) -> f64 {
        let keys = metric_keys();
        let mut sum = 0.0;
        for (w, key) in &self.terms {
            let Some(c) = keys
                .iter()
                .position(|k| k == key)
                .and_then(|i| cells.get(i))
            else {
                return f64::INFINITY;
            };
            match c.score() {
                Some(v) if v.is_nan() => return f64::INFINITY,
                // 0·∞ would be NaN: a zero weight drops its term.
                Some(v) if *w > 0.0 => sum += w * v,
                _ => {}
            }
        }
        sum
    }

    /// The cost of one run: +∞ unless it flew the whole duration.
    pub fn of_row(&self, row: &Row) -> f64 {
        if row.status != Status::Ok {
            return f64::INFINITY;
        }
        self.of_cells(&row.metrics)
    }
}

impl fmt::Display for Cost {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let parts: Vec<String> = self
            .terms
            .iter()
            .map(|(w, k)| {
                if *w == 1.0 {
                    k.clone()
                } else {
                    format!("{w}*{k}")
                }
            })
            .collect();
        write!(f, "{}", parts.join(" + "))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn costs_parse_and_refuse_by_name() {
        let c = Cost::parse("rmse.x + 2*rmse.y + chattering.u2 * 0.01").expect("valid");
        assert_eq!(
            c.terms,
            vec![
                (1.0, "rmse.x".to_string()),
                (2.0, "rmse.y".into()),
                (0.01, "chattering.u2".into())
            ]
        );
        assert_eq!(c.to_string(), "rmse.x + 2*rmse.y + 0.01*chattering.u2");
        for (bad, needle) in [
            ("rmse.q", "`rmse.q` is not a metric"),
            ("-1*rmse.x", "≥ 0"),
            ("rmse.x +", "empty term"),
            ("a*b", "KEY or WEIGHT*KEY"),
        ] {
            let e = Cost::parse(bad).unwrap_err();
            assert!(e.contains(needle), "{bad}: {e}");
        }
    }

    #[test]
    fn cells_sum_with_never_infinite_and_absent_zero() {
        let keys = metric_keys();
        let mut cells = vec![Cell::Absent; keys.len()];
        let at = |k: &str| keys.iter().position(|x| x == k).expect("key");
        cells[at("rmse.x")] = Cell::Value(0.5);
        cells[at("rmse.y")] = Cell::Value(0.25);
        let c = Cost::parse("rmse.x + 4*rmse.y + settling_time.z").expect("valid");
        assert_eq!(c.of_cells(&cells), 1.5);
        cells[at("settling_time.z")] = Cell::Never;
        assert_eq!(c.of_cells(&cells), f64::INFINITY);
        let zero = Cost::parse("rmse.x + 0*settling_time.z").expect("valid");
        assert_eq!(zero.of_cells(&cells), 0.5);
    }
}
