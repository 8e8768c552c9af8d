//! The float type the law is written over: `f32` on a flight controller's FPU,
//! `f64` to compare with the lab's core.
//!
//! Only what the law uses: the four operations, comparisons, |·|, max, and sin/cos
//! through `libm` (`sincosf` / `sincos`), so the f64 build calls the very function
//! the core calls and agrees with it bit for bit. `clamp` is written out here
//! because `f32::clamp` asserts `min <= max` (a panic path); this one cannot panic.

use core::ops::{Add, Div, Mul, Neg, Sub};

/// A floating-point number the controller can run in.
pub trait Real:
    Copy
    + PartialOrd
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    const ZERO: Self;
    const ONE: Self;
    /// The nearest value of this type (a rounding for f32).
    fn of(v: f64) -> Self;
    fn to_f64(self) -> f64;
    fn abs(self) -> Self;
    /// IEEE maxNum, as `f64::max`: a NaN operand loses.
    fn max(self, o: Self) -> Self;
    /// (sin, cos) through libm.
    fn sin_cos(self) -> (Self, Self);
    fn is_finite(self) -> bool;

    /// `lo` below `lo`, `hi` above `hi`, NaN stays NaN (as `f64::clamp`, without its assert).
    #[inline(always)]
    fn clamp_to(self, lo: Self, hi: Self) -> Self {
        if self < lo {
            lo
        } else if self > hi {
            hi
        } else {
            self
        }
    }
}

impl Real for f32 {
    const ZERO: Self = 0.0;
    const ONE: Self = 1.0;
    #[inline(always)]
    fn of(v: f64) -> Self {
        v as f32
    }
    #[inline(always)]
    fn to_f64(self) -> f64 {
        f64::from(self)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        f32::abs(self)
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        f32::max(self, o)
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        libm::sincosf(self)
    }
    #[inline(always)]
    fn is_finite(self) -> bool {
        f32::is_finite(self)
    }
}

impl Real for f64 {
    const ZERO: Self = 0.0;
    const ONE: Self = 1.0;
    #[inline(always)]
    fn of(v: f64) -> Self {
        v
    }
    #[inline(always)]
    fn to_f64(self) -> f64 {
        self
    }
    #[inline(always)]
    fn abs(self) -> Self {
        f64::abs(self)
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        f64::max(self, o)
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        libm::sincos(self)
    }
    #[inline(always)]
    fn is_finite(self) -> bool {
        f64::is_finite(self)
    }
}
