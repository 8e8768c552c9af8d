//! `--shard I/N`: the I-th of N interleaved slices of a batch.
//!
//! Shard I (1-based) holds the runs whose index k has k mod N = I − 1. Slices
//! are interleaved rather than contiguous so that runs that cost more (a
//! Monte Carlo study's variants alternate; a sweep's rows grow harder towards
//! one edge) spread over the machines.

use serde::{Deserialize, Serialize};
use std::fmt;

/// One slice of a batch.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// 1-based.
    pub index: usize,
    pub count: usize,
}

impl Shard {
    /// Reads `I/N` with 1 ≤ I ≤ N.
    pub fn parse(s: &str) -> Result<Shard, String> {
        let (i, n) = s
            .split_once('/')
            .ok_or_else(|| format!("`{s}` is not of the form I/N (e.g. 1/4)"))?;
        let num = |t: &str, what: &str| {
            t.trim()
                .parse::<usize>()
                .map_err(|_| format!("`{s}`: {what} `{t}` is not a whole number"))
        };
        let (index, count) = (num(i, "I")?, num(n, "N")?);
        if count == 0 {
            return Err(format!("`{s}`: N must be at least 1"));
        }
        if index == 0 || index > count {
            return Err(format!("`{s}`: I must be between 1 and N = {count}"));
        }
        Ok(Shard { index, count })
    }

    /// Whether run `k` belongs to this shard.
    pub fn holds(self, k: usize) -> bool {
        k % self.count == self.index - 1
    }

    /// This shard's run indices out of `len`, ascending.
    pub fn indices(self, len: usize) -> impl Iterator<Item = usize> {
        (self.index - 1..len).step_by(self.count)
    }

    /// How many of `len` runs this shard holds.
    pub fn len_of(self, len: usize) -> usize {
        if len < self.index {
            0
        } else {
            (len - self.index) / self.count + 1
        }
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn shards_partition_every_batch() {
        for len in 0..40 {
            for count in 1..7 {
                let mut seen = vec![0; len];
                for index in 1..=count {
                    let s = Shard { index, count };
                    let idx: Vec<usize> = s.indices(len).collect();
                    assert_eq!(idx.len(), s.len_of(len), "{s} of {len}");
                    for k in idx {
                        assert!(s.holds(k));
                        seen[k] += 1;
                    }
                }
                assert!(seen.iter().all(|&c| c == 1), "len {len} count {count}");
            }
        }
    }

    #[test]
    fn bad_shards_are_named() {
        assert_eq!(Shard::parse("2/4"), Ok(Shard { index: 2, count: 4 }));
        for (s, needle) in [
            ("3/2", "between 1 and N = 2"),
            ("0/2", "between 1 and N"),
            ("1/0", "at least 1"),
            ("x/2", "`x` is not a whole number"),
            ("-1/2", "not a whole number"),
            ("12", "not of the form I/N"),
        ] {
            let e = Shard::parse(s).unwrap_err();
            assert!(e.contains(needle), "{s}: {e}");
        }
    }
}
