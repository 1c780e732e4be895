//! The f64 functions std has as methods and core lacks, from `libm`, for the `no_std` build:
//! a module that imports [`Real`] keeps calling `x.sin()`. With std the inherent methods are
//! used, so the host's numbers are std's.

pub(crate) trait Real: Sized {
    fn sin(self) -> f64;
    fn cos(self) -> f64;
    fn sin_cos(self) -> (f64, f64);
    fn exp(self) -> f64;
    fn sqrt(self) -> f64;
    fn ceil(self) -> f64;
    fn hypot(self, other: f64) -> f64;
    fn powi(self, n: i32) -> f64;
}

impl Real for f64 {
    fn sin(self) -> f64 {
        libm::sin(self)
    }
    fn cos(self) -> f64 {
        libm::cos(self)
    }
    fn sin_cos(self) -> (f64, f64) {
        // std's sin_cos is (sin, cos), so is this.
        (libm::sin(self), libm::cos(self))
    }
    fn exp(self) -> f64 {
        libm::exp(self)
    }
    fn sqrt(self) -> f64 {
        libm::sqrt(self)
    }
    fn ceil(self) -> f64 {
        libm::ceil(self)
    }
    fn hypot(self, other: f64) -> f64 {
        libm::hypot(self, other)
    }
    /// Square-and-multiply in the order of compiler-rt's `__powidf2`, which std's `powi`
    /// lowers to.
    fn powi(self, n: i32) -> f64 {
        let mut base = self;
        let mut e = n.unsigned_abs();
        let mut r = 1.0;
        loop {
            if e & 1 == 1 {
                r *= base;
            }
            e /= 2;
            if e == 0 {
                break;
            }
            base *= base;
        }
        if n < 0 { 1.0 / r } else { r }
    }
}
