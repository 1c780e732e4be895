//! sin and cos for the step path, inlined: Cody–Waite reduction by π/2 and minimax polynomials
//! on [−π/4, π/4]. Within a few ulp of the library's results (measured: ≤ 2 ulp up to |x| = 10⁴,
//! 3 ulp near 10⁶), several times cheaper than a call into libm, which the plant would make some
//! hundred times per millisecond of simulated time (friction, disturbance, faults), and the same
//! bits on every x86-64 CPU (glibc picks different sin/cos code on CPUs with FMA). Arguments
//! beyond |x| = 10⁶ go to the library.

#[cfg(not(feature = "std"))]
use crate::math::Real;

/// π/2 in three parts (fdlibm's pio2_1, pio2_2, pio2_2t): the first two have 33 significant
/// bits, so k·part is exact for |k| < 2²⁰.
const PIO2_1: f64 = 1.570_796_326_734_125_6;
const PIO2_2: f64 = 6.077_100_506_303_966e-11;
const PIO2_2T: f64 = 2.022_266_248_795_950_6e-21;
/// Adding and subtracting 1.5·2⁵² rounds to the nearest integer without a libm call.
const ROUND: f64 = 6_755_399_441_055_744.0;
const LIBRARY_ABOVE: f64 = 1e6;
/// Below 2⁻²⁷, sin x = x in f64.
const TINY: f64 = 7.450_580_596_923_828e-9;

// Minimax coefficients on [−π/4, π/4] (those of fdlibm's __kernel_sin / __kernel_cos, error of
// the polynomials below 2⁻⁵⁸): degree 13 for sin, 14 for cos.
const S1: f64 = -0.16666666666666632;
const S2: f64 = 0.00833333333332249;
const S3: f64 = -0.0001984126982985795;
const S4: f64 = 2.7557313707070068e-06;
const S5: f64 = -2.5050760253406863e-08;
const S6: f64 = 1.58969099521155e-10;
const C1: f64 = 0.0416666666666666;
const C2: f64 = -0.001388888888887411;
const C3: f64 = 2.480158728947673e-05;
const C4: f64 = -2.7557314351390663e-07;
const C5: f64 = 2.087572321298175e-09;
const C6: f64 = -1.1359647557788195e-11;

/// sin x on |x| ≤ π/4.
#[inline(always)]
fn sin_kernel(x: f64) -> f64 {
    if x.abs() < TINY {
        return x; // exact to the last bit, and keeps the sign of −0
    }
    let z = x * x;
    x + x * z * (S1 + z * (S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)))))
}

/// cos x on |x| ≤ π/4.
#[inline(always)]
fn cos_kernel(x: f64) -> f64 {
    let z = x * x;
    1.0 - 0.5 * z + z * z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))))
}

/// x reduced to r ∈ [−π/4, π/4] with x = r + k π/2; the quadrant k mod 4.
#[inline(always)]
fn reduce(x: f64) -> (f64, i64) {
    let k = (x * core::f64::consts::FRAC_2_PI + ROUND) - ROUND;
    (
        ((x - k * PIO2_1) - k * PIO2_2) - k * PIO2_2T,
        (k as i64) & 3,
    )
}

fn in_kernel_range(x: f64) -> bool {
    x.abs() <= core::f64::consts::FRAC_PI_4
}

fn for_library(x: f64) -> bool {
    x.is_nan() || x.abs() >= LIBRARY_ABOVE // huge, infinite or NaN
}

/// (sin x, cos x).
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    if in_kernel_range(x) {
        return (sin_kernel(x), cos_kernel(x));
    }
    if for_library(x) {
        return x.sin_cos();
    }
    let (r, q) = reduce(x);
    let (s, c) = (sin_kernel(r), cos_kernel(r));
    match q {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

#[inline(always)]
pub fn sin(x: f64) -> f64 {
    if in_kernel_range(x) {
        return sin_kernel(x);
    }
    if for_library(x) {
        return x.sin();
    }
    let (r, q) = reduce(x);
    match q {
        0 => sin_kernel(r),
        1 => cos_kernel(r),
        2 => -sin_kernel(r),
        _ => -cos_kernel(r),
    }
}

#[inline(always)]
pub fn cos(x: f64) -> f64 {
    if in_kernel_range(x) {
        return cos_kernel(x);
    }
    if for_library(x) {
        return x.cos();
    }
    let (r, q) = reduce(x);
    match q {
        0 => cos_kernel(r),
        1 => -sin_kernel(r),
        2 => -cos_kernel(r),
        _ => sin_kernel(r),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Distance in units of the last place of the library's value.
    fn ulps(ours: f64, library: f64) -> f64 {
        let ulp = f64::from_bits(library.abs().to_bits() + 1) - library.abs();
        (ours - library).abs() / ulp.max(f64::MIN_POSITIVE)
    }

    #[test]
    fn within_a_few_ulp_of_the_library() {
        let mut x: u64 = 0x2545_F491_4F6C_DD1D;
        let mut worst: f64 = 0.0;
        for scale in [1.0, 10.0, 100.0, 1e4, 9e5] {
            for _ in 0..200_000 {
                x ^= x << 13;
                x ^= x >> 7;
                x ^= x << 17;
                let v = ((x >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0) * scale;
                let (s, c) = sin_cos(v);
                let (ls, lc) = v.sin_cos();
                assert_eq!((sin(v), cos(v)), (s, c), "one kernel for all three");
                worst = worst.max(ulps(s, ls)).max(ulps(c, lc));
            }
        }
        assert!(worst <= 4.0, "worst error {worst} ulp");
    }

    #[test]
    fn exact_points_and_the_library_fallback() {
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
        assert_eq!(sin(-0.0).to_bits(), (-0.0f64).to_bits());
        for x in [1e7, -3e9, f64::INFINITY, f64::NAN] {
            let (s, c) = sin_cos(x);
            let (ls, lc) = x.sin_cos();
            assert!(s.to_bits() == ls.to_bits() && c.to_bits() == lc.to_bits());
        }
        // Near multiples of π/2 the reduction keeps relative accuracy of the small result.
        let (s, _) = sin_cos(core::f64::consts::PI);
        assert!((s - core::f64::consts::PI.sin()).abs() < 1e-30);
        assert!(
            ulps(
                cos(core::f64::consts::FRAC_PI_2 * 7.0),
                (core::f64::consts::FRAC_PI_2 * 7.0).cos()
            ) <= 1.0
        );
    }
}
