//! Four f64 lanes (two on wasm `simd128`: [`LANES`]), one run each: the
//! structure-of-arrays value the lockstep step computes with.
//!
//! Every operation is the scalar IEEE operation applied to each lane on its
//! own, in the order the expression is written: `a * b + c` is, per lane j,
//! `a[j] * b[j] + c[j]`, rounded after the product and after the sum, exactly
//! as the scalar loop rounds it (Rust never fuses a multiply and an add and
//! never reassociates). The compiler packs the four lanes into one SIMD
//! instruction where it can (one AVX register, two SSE2 or wasm `simd128`
//! ones); whatever it emits, each lane's bits are the scalar expression's.
//! Functions with branches or special cases (`max`, `clamp`, the guards) go
//! through [`F4::map`] with the scalar function itself, so they cannot drift
//! from it.

use std::ops::{Add, Div, Mul, Neg, Not, Sub};

/// Lanes in a lockstep group.
#[cfg(not(all(target_arch = "wasm32", target_feature = "simd128")))]
pub const LANES: usize = 4;
/// Lanes in a lockstep group on wasm `simd128`: one f64x2 register. Four
/// lanes (two registers per value) were measured at 0.65× one run at a time
/// in headless Chromium (wall time), two at 1.10× per CPU second there and
/// 1.79× in Node (README, "Speed").
#[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
pub const LANES: usize = 2;

/// One f64 per lane.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(
    not(all(target_arch = "wasm32", target_feature = "simd128")),
    repr(C, align(32))
)]
#[cfg_attr(
    all(target_arch = "wasm32", target_feature = "simd128"),
    repr(C, align(16))
)]
pub struct F4(pub [f64; LANES]);

/// One flag per lane, as a SIMD mask: all ones (set) or all zeros, so that
/// a comparison, a combination of flags and a choice by them each stay one
/// vector instruction (flags as `bool`s cost packing and unpacking).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct M4(pub [u64; LANES]);

impl F4 {
    /// The same value in every lane.
    #[inline(always)]
    pub fn splat(v: f64) -> Self {
        Self([v; LANES])
    }

    /// Lane j is `f(j)`.
    #[inline(always)]
    pub fn from_fn(f: impl FnMut(usize) -> f64) -> Self {
        Self(std::array::from_fn(f))
    }

    /// The scalar `f` on each lane.
    #[inline(always)]
    pub fn map(self, f: impl Fn(f64) -> f64) -> Self {
        Self(self.0.map(f))
    }

    /// The scalar `f` on each pair of lanes.
    #[inline(always)]
    pub fn zip(self, o: Self, f: impl Fn(f64, f64) -> f64) -> Self {
        Self::from_fn(|j| f(self.0[j], o.0[j]))
    }

    /// |x| per lane.
    #[inline(always)]
    pub fn abs(self) -> Self {
        self.map(f64::abs)
    }

    /// √x per lane: IEEE square root, correctly rounded on every target, so
    /// the vector instruction gives each lane the scalar `f64::sqrt`'s bits.
    #[inline(always)]
    pub fn sqrt(self) -> Self {
        self.map(f64::sqrt)
    }

    /// `f64::max` per lane (NaN loses to a number, as in the scalar code).
    #[cfg(not(all(target_arch = "wasm32", target_feature = "simd128")))]
    #[inline(always)]
    pub fn max(self, o: Self) -> Self {
        self.zip(o, f64::max)
    }

    /// `f64::max` per lane on wasm `simd128`, three vector instructions.
    ///
    /// wasm32 has no instruction for `f64::max` (IEEE maxNum: a NaN loses to
    /// a number); `f64x2.max` propagates NaN instead. So rustc calls libm's
    /// `fmax` for it, the scalar loop and the lanes alike (one call per lane,
    /// each lane taken out of its register and put back), which is
    ///
    /// ```text
    /// fmax(x, y) = y           if x is NaN
    ///              x < y ? y : x  otherwise
    /// ```
    ///
    /// and `x < y ? y : x` is, lane by lane, the definition of `f64x2.pmax(x, y)`
    /// (one `maxpd` on x86): here it is pmax with the NaN lanes of x replaced
    /// by y, the same choice between the same two values for every input,
    /// signed zeros and NaN included (test `max_and_clamp_are_the_scalar_functions`).
    #[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
    #[inline(always)]
    pub fn max(self, o: Self) -> Self {
        use std::arch::wasm32::{f64x2_ne, f64x2_pmax, v128_bitselect};
        let (x, y) = (simd::to(self), simd::to(o));
        simd::from(v128_bitselect(y, f64x2_pmax(x, y), f64x2_ne(x, x)))
    }

    /// `f64::clamp(lo, hi)` per lane (NaN stays NaN), for lo ≤ hi.
    #[cfg(not(all(target_arch = "wasm32", target_feature = "simd128")))]
    #[inline(always)]
    pub fn clamp(self, lo: f64, hi: f64) -> Self {
        self.map(|v| v.clamp(lo, hi))
    }

    /// `f64::clamp(lo, hi)` per lane on wasm `simd128`: two vector instructions.
    ///
    /// `f64::clamp` is `if x < lo { x = lo }; if x > hi { x = hi }`; the first
    /// is `f64x2.pmax(x, lo)` (x < lo ? lo : x) and the second `f64x2.pmin(x, hi)`
    /// (hi < x ? hi : x), by those instructions' definitions: the same
    /// comparisons choosing between the same values, NaN and signed zeros included.
    #[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
    #[inline(always)]
    pub fn clamp(self, lo: f64, hi: f64) -> Self {
        use std::arch::wasm32::{f64x2_pmax, f64x2_pmin, f64x2_splat};
        debug_assert!(lo <= hi);
        let x = f64x2_pmax(simd::to(self), f64x2_splat(lo));
        simd::from(f64x2_pmin(x, f64x2_splat(hi)))
    }

    /// Per lane: `self[j] <= o[j]` (false for NaN).
    #[inline(always)]
    pub fn le(self, o: Self) -> M4 {
        M4::from_fn(|j| self.0[j] <= o.0[j])
    }

    /// Per lane: `self[j] > o[j]` (false for NaN).
    #[inline(always)]
    pub fn gt(self, o: Self) -> M4 {
        M4::from_fn(|j| self.0[j] > o.0[j])
    }

    /// Per lane: `self[j] >= o[j]` (false for NaN).
    #[inline(always)]
    pub fn ge(self, o: Self) -> M4 {
        M4::from_fn(|j| self.0[j] >= o.0[j])
    }
}

/// All ones: a set lane of [`M4`].
const SET: u64 = u64::MAX;

impl M4 {
    #[inline(always)]
    pub fn splat(b: bool) -> Self {
        Self([if b { SET } else { 0 }; LANES])
    }

    /// Lane j is set when `f(j)`.
    #[inline(always)]
    pub fn from_fn(mut f: impl FnMut(usize) -> bool) -> Self {
        Self(std::array::from_fn(|j| if f(j) { SET } else { 0 }))
    }

    /// Lane `j`'s flag.
    #[inline(always)]
    pub fn get(self, j: usize) -> bool {
        self.0[j] != 0
    }

    /// Sets lane `j`'s flag.
    #[inline(always)]
    pub fn set(&mut self, j: usize, b: bool) {
        self.0[j] = if b { SET } else { 0 };
    }

    #[inline(always)]
    pub fn and(self, o: Self) -> Self {
        Self(std::array::from_fn(|j| self.0[j] & o.0[j]))
    }

    #[inline(always)]
    pub fn or(self, o: Self) -> Self {
        Self(std::array::from_fn(|j| self.0[j] | o.0[j]))
    }

    /// True when every lane is set.
    #[cfg(not(all(target_arch = "wasm32", target_feature = "simd128")))]
    #[inline(always)]
    pub fn all(self) -> bool {
        self.0.iter().fold(SET, |a, &b| a & b) != 0
    }

    /// True when some lane is set.
    #[cfg(not(all(target_arch = "wasm32", target_feature = "simd128")))]
    #[inline(always)]
    pub fn any(self) -> bool {
        self.0.iter().fold(0, |a, &b| a | b) != 0
    }

    /// True when every lane is set: one `i64x2.all_true` on wasm `simd128`
    /// (a lane is all ones or all zeros, so "nonzero" is "set").
    #[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
    #[inline(always)]
    pub fn all(self) -> bool {
        std::arch::wasm32::i64x2_all_true(std::arch::wasm32::u64x2(self.0[0], self.0[1]))
    }

    /// True when some lane is set: one `v128.any_true` on wasm `simd128`.
    #[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
    #[inline(always)]
    pub fn any(self) -> bool {
        std::arch::wasm32::v128_any_true(std::arch::wasm32::u64x2(self.0[0], self.0[1]))
    }

    /// Per lane: `yes[j]` where set, else `no[j]`, by the bits (a choice, no
    /// arithmetic: each lane keeps the bits of the branch its scalar run takes).
    #[inline(always)]
    pub fn select(self, yes: F4, no: F4) -> F4 {
        F4::from_fn(|j| {
            let m = self.0[j];
            f64::from_bits((yes.0[j].to_bits() & m) | (no.0[j].to_bits() & !m))
        })
    }
}

macro_rules! lane_op {
    ($tr:ident, $f:ident, $op:tt) => {
        impl $tr for F4 {
            type Output = F4;
            #[inline(always)]
            fn $f(self, o: F4) -> F4 {
                F4::from_fn(|j| self.0[j] $op o.0[j])
            }
        }
        impl $tr<f64> for F4 {
            type Output = F4;
            #[inline(always)]
            fn $f(self, o: f64) -> F4 {
                F4::from_fn(|j| self.0[j] $op o)
            }
        }
        impl $tr<F4> for f64 {
            type Output = F4;
            #[inline(always)]
            fn $f(self, o: F4) -> F4 {
                F4::from_fn(|j| self $op o.0[j])
            }
        }
    };
}

lane_op!(Add, add, +);
lane_op!(Sub, sub, -);
lane_op!(Mul, mul, *);
lane_op!(Div, div, /);

impl Not for M4 {
    type Output = M4;
    #[inline(always)]
    fn not(self) -> M4 {
        M4(self.0.map(|b| !b))
    }
}

impl Neg for F4 {
    type Output = F4;
    #[inline(always)]
    fn neg(self) -> F4 {
        self.map(|v| -v)
    }
}

/// The lanes as one wasm `v128` register and back (the two lanes are the
/// register's two f64 lanes, in order).
#[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
mod simd {
    use super::F4;
    use std::arch::wasm32::{f64x2, f64x2_extract_lane, v128};

    #[inline(always)]
    pub fn to(v: F4) -> v128 {
        f64x2(v.0[0], v.0[1])
    }

    #[inline(always)]
    pub fn from(v: v128) -> F4 {
        F4([f64x2_extract_lane::<0>(v), f64x2_extract_lane::<1>(v)])
    }
}

/// A 12-state vector, one run per lane (index with [`crate::state::idx`]).
pub type State4 = [F4; crate::state::N_STATES];

/// Lane `j` of a lane vector, as the scalar loop's value.
#[inline(always)]
pub fn lane<const N: usize>(v: &[F4; N], j: usize) -> [f64; N] {
    std::array::from_fn(|i| v[i].0[j])
}

/// Writes a scalar vector into lane `j`.
#[inline(always)]
pub fn set_lane<const N: usize>(v: &mut [F4; N], j: usize, s: &[f64; N]) {
    for i in 0..N {
        v[i].0[j] = s[i];
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    /// Each lane is its own scalar expression, rounding and NaN rules included.
    #[test]
    fn lanes_are_scalar_expressions() {
        // The first LANES of four values (two on wasm simd128).
        let of = |v: [f64; 4]| F4::from_fn(|j| v[j]);
        let a = of([1.0, -0.0, f64::NAN, 3.0e300]);
        let b = of([3.0, 2.0, 1.0, 1.0e10]);
        let c = of([0.1, f64::INFINITY, 0.0, -1.0]);
        let v = a * b + c / b - 2.0 * a;
        for j in 0..LANES {
            let s = a.0[j] * b.0[j] + c.0[j] / b.0[j] - 2.0 * a.0[j];
            assert_eq!(v.0[j].to_bits(), s.to_bits(), "lane {j}");
        }
        let m = a.max(F4::splat(0.5));
        assert_eq!(m.0[..], [1.0, 0.5, 0.5, 3.0e300][..LANES]);
        let pick = a.gt(F4::splat(0.0)).select(b, c);
        assert_eq!(pick.0[0], 3.0);
        assert_eq!(pick.0[1], f64::INFINITY);
        if let Some(&v) = pick.0.get(2) {
            assert_eq!(v, 0.0, "NaN > 0 is false");
        }
    }

    /// `F4::max` and `F4::clamp` give each lane the scalar `f64::max` and
    /// `f64::clamp`, bit for bit, over every pair of a set of awkward values
    /// (NaN, ±0, ±∞, the subnormals, the guard's neighbours): on wasm
    /// `simd128` they are vector instructions, not the scalar functions.
    #[test]
    fn max_and_clamp_are_the_scalar_functions() {
        let g = crate::control::sosmc::COS_GUARD;
        let vals = [
            f64::NAN,
            -f64::NAN,
            0.0,
            -0.0,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::MIN_POSITIVE / 4.0,
            -f64::MIN_POSITIVE / 4.0,
            1.0,
            -1.0,
            1.0 + f64::EPSILON,
            -1.0 - f64::EPSILON,
            g,
            -g,
            f64::from_bits(g.to_bits() + 1),
            f64::from_bits(g.to_bits() - 1),
            0.3,
            -7.5e300,
        ];
        let bits = |v: F4| v.0.map(f64::to_bits);
        for (i, &a) in vals.iter().enumerate() {
            for (k, &b) in vals.iter().enumerate() {
                // Each lane a different pair, so that a swap of lanes shows.
                let x = F4::from_fn(|j| vals[(i + j) % vals.len()]);
                let y = F4::from_fn(|j| vals[(k + 3 * j) % vals.len()]);
                let want = F4::from_fn(|j| x.0[j].max(y.0[j]));
                assert_eq!(
                    bits(x.max(y)),
                    bits(want),
                    "max({a}, {b}) and the next lanes"
                );
            }
            let x = F4::from_fn(|j| vals[(i + j) % vals.len()]);
            let want = F4::from_fn(|j| x.0[j].clamp(-1.0, 1.0));
            assert_eq!(
                bits(x.clamp(-1.0, 1.0)),
                bits(want),
                "clamp({a}) and the next lanes"
            );
        }
    }
}
