//! The rotors' lag time constants: one τ for all four rotors (a number in a
//! scenario, `"tau": 0.02`) or one per rotor (`"tau": [0.02, 0.03, 0.02,
//! 0.03]`, rotors in the mixer's order). Real motors of one airframe differ
//! (wear, ESC firmware, a replaced motor), and unequal lags turn a collective
//! thrust change into a torque: with τ_i ≠ τ_j the delivered ω_i² and ω_j²
//! part while they settle, so the mixer's yaw and roll/pitch sums see a
//! transient they did not ask for.
//!
//! Four equal values are the number itself, bit for bit (the rotors read
//! τ_i from the same four slots either way), and are written back as it.

use serde::de::{self, SeqAccess, Visitor};
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::fmt;

/// τ_i, s, of rotors 1–4.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tau(pub [f64; 4]);

impl Tau {
    /// The same τ for every rotor.
    pub const fn uniform(tau: f64) -> Self {
        Self([tau; 4])
    }

    /// τ of rotor `i` (0-based).
    #[inline]
    pub fn get(&self, i: usize) -> f64 {
        self.0[i]
    }

    /// The common τ when all four are the same number, else `None`.
    pub fn common(&self) -> Option<f64> {
        let t = self.0[0];
        self.0[1..]
            .iter()
            .all(|v| v.to_bits() == t.to_bits())
            .then_some(t)
    }

    /// The slowest rotor's τ (the lowest actuator bandwidth, 1/(2π·max τ_i)).
    pub fn slowest(&self) -> f64 {
        self.0.iter().copied().fold(f64::NEG_INFINITY, f64::max)
    }

    /// The mean τ, ¼·Σ τ_i: one lag for a channel that mixes all four rotors.
    pub fn mean(&self) -> f64 {
        self.0.iter().sum::<f64>() / 4.0
    }

    /// τ_i · f_i (a Monte Carlo draw's factors).
    pub fn scaled(&self, f: &[f64; 4]) -> Self {
        Self(std::array::from_fn(|i| self.0[i] * f[i]))
    }
}

impl From<f64> for Tau {
    fn from(tau: f64) -> Self {
        Self::uniform(tau)
    }
}

impl fmt::Display for Tau {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.common() {
            Some(t) => write!(f, "{t}"),
            None => {
                let [a, b, c, d] = self.0;
                write!(f, "[{a}, {b}, {c}, {d}]")
            }
        }
    }
}

impl Serialize for Tau {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self.common() {
            Some(t) => s.serialize_f64(t),
            None => self.0.serialize(s),
        }
    }
}

struct TauVisitor;

impl<'de> Visitor<'de> for TauVisitor {
    type Value = Tau;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a time constant in s, or an array of 4 (one per rotor)")
    }

    fn visit_f64<E: de::Error>(self, v: f64) -> Result<Tau, E> {
        Ok(Tau::uniform(v))
    }

    fn visit_i64<E: de::Error>(self, v: i64) -> Result<Tau, E> {
        Ok(Tau::uniform(v as f64))
    }

    fn visit_u64<E: de::Error>(self, v: u64) -> Result<Tau, E> {
        Ok(Tau::uniform(v as f64))
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Tau, A::Error> {
        let mut out = [0.0; 4];
        for (i, slot) in out.iter_mut().enumerate() {
            *slot = seq.next_element::<f64>()?.ok_or_else(|| {
                de::Error::custom(format!(
                    "an array of tau takes 4 time constants (one per rotor), got {i}"
                ))
            })?;
        }
        if seq.next_element::<de::IgnoredAny>()?.is_some() {
            return Err(de::Error::custom(
                "an array of tau takes 4 time constants (one per rotor), got more",
            ));
        }
        Ok(Tau(out))
    }
}

impl<'de> Deserialize<'de> for Tau {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Tau, D::Error> {
        d.deserialize_any(TauVisitor)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn a_number_and_four_equal_values_read_alike_and_write_as_the_number() {
        let one: Tau = serde_json::from_str("0.02").expect("number");
        let four: Tau = serde_json::from_str("[0.02, 0.02, 0.02, 0.02]").expect("array");
        assert_eq!(one, four);
        assert_eq!(serde_json::to_string(&four).expect("json"), "0.02");
        let int: Tau = serde_json::from_str("1").expect("integer");
        assert_eq!(int, Tau::uniform(1.0));
        let apart = Tau([0.01, 0.02, 0.03, 0.04]);
        let text = serde_json::to_string(&apart).expect("json");
        assert_eq!(text, "[0.01,0.02,0.03,0.04]");
        assert_eq!(serde_json::from_str::<Tau>(&text).expect("back"), apart);
        assert_eq!((apart.slowest(), apart.common()), (0.04, None));
        assert!((apart.mean() - 0.025).abs() < 1e-15);
    }

    #[test]
    fn arrays_of_other_lengths_and_other_types_are_refused() {
        for (text, what) in [
            ("[0.02, 0.02, 0.02]", "got 3"),
            ("[0.02, 0.02, 0.02, 0.02, 0.02]", "got more"),
            ("\"fast\"", "array of 4"),
            ("{\"tau\": 1}", "array of 4"),
        ] {
            let e = serde_json::from_str::<Tau>(text)
                .expect_err(text)
                .to_string();
            assert!(e.contains(what), "{text}: {e}");
        }
    }
}
