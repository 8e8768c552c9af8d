//! A minimal complex number, enough for poles and cubic roots.

use serde::{Deserialize, Serialize};

#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Complex {
    pub re: f64,
    pub im: f64,
}

impl Complex {
    pub const fn new(re: f64, im: f64) -> Self {
        Self { re, im }
    }
    pub const fn real(re: f64) -> Self {
        Self { re, im: 0.0 }
    }
    pub fn scale(self, k: f64) -> Self {
        Self::new(self.re * k, self.im * k)
    }
    pub fn abs(self) -> f64 {
        libm::hypot(self.re, self.im)
    }
    /// Principal square root.
    pub fn sqrt(self) -> Self {
        let r = self.abs();
        let re = libm::sqrt(0.5 * (r + self.re).max(0.0));
        let im = libm::sqrt(0.5 * (r - self.re).max(0.0));
        Self::new(re, if self.im < 0.0 { -im } else { im })
    }
}

impl std::fmt::Display for Complex {
    /// `-2.2`, `-2.2+2.2j`, `-2.2-2.2j`: the form the CLI accepts.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let p = f.precision().unwrap_or(4);
        if self.im == 0.0 {
            write!(f, "{:.*}", p, self.re)
        } else {
            write!(f, "{:.*}{:+.*}j", p, self.re, p, self.im)
        }
    }
}

impl std::ops::Add for Complex {
    type Output = Complex;
    fn add(self, o: Self) -> Self {
        Self::new(self.re + o.re, self.im + o.im)
    }
}

impl std::ops::Sub for Complex {
    type Output = Complex;
    fn sub(self, o: Self) -> Self {
        Self::new(self.re - o.re, self.im - o.im)
    }
}

impl std::ops::Mul for Complex {
    type Output = Complex;
    fn mul(self, o: Self) -> Self {
        Self::new(
            self.re * o.re - self.im * o.im,
            self.re * o.im + self.im * o.re,
        )
    }
}
