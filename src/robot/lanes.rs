//! Four f64 lanes for the node loop of the dynamics, in three interchangeable forms: two SSE2
//! registers (the portable x86-64 build), one AVX register (chosen at run time where the CPU
//! has AVX2) and a plain array (other targets). All three do element-wise IEEE arithmetic only
//! (no fused multiply-add, no reassociation), so each lane computes bit for bit what scalar
//! code with the same operations computes. The compiler does not vectorise the node loop well
//! by itself (its SLP pass splits it into shuffles and spills), hence the explicit registers.

use core::ops::{Add, AddAssign, Div, Mul, Neg, Sub, SubAssign};

/// What the shape-function formulas need from a number: f64 itself or lanes of it.
pub(crate) trait Lane:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    fn splat(x: f64) -> Self;
}

impl Lane for f64 {
    #[inline(always)]
    fn splat(x: f64) -> Self {
        x
    }
}

/// Four lanes with loads, comparisons, a per-lane choice and the shuffles of the node loop. A
/// mask is a value of the same type whose lanes are all-ones (true) or all-zeros (false).
pub(crate) trait Lanes4: Lane + AddAssign + SubAssign {
    /// Two lanes, for the half-angle recurrence (one value per configuration).
    type Half: Copy + Add<Output = Self::Half> + Sub<Output = Self::Half> + Mul<Output = Self::Half>;
    fn half(x: [f64; 2]) -> Self::Half;
    /// [lo₀, lo₁, hi₀, hi₁].
    fn concat(lo: Self::Half, hi: Self::Half) -> Self;
    fn from_array(x: [f64; 4]) -> Self;
    fn to_array(self) -> [f64; 4];
    fn load(x: &[f64; 4]) -> Self;
    /// |x| < bound per lane (false for NaN, as in scalar code).
    fn abs_lt(self, bound: f64) -> Self;
    fn any(mask: Self) -> bool;
    /// `yes` where `mask` is set, `no` elsewhere.
    fn select(mask: Self, yes: Self, no: Self) -> Self;
    /// Rows of the 4×4 matrix whose columns are a, b, c, d: [aᵢ, bᵢ, cᵢ, dᵢ] for i = 0…3.
    fn transpose(a: Self, b: Self, c: Self, d: Self) -> [Self; 4];
    /// [x₀, y₀, x₁, y₁] and [x₂, y₂, x₃, y₃].
    fn interleave(x: Self, y: Self) -> [Self; 2];
}

#[cfg(any(test, not(target_arch = "x86_64")))]
pub(crate) use plain::F4;

/// Plain array lanes, for targets without the SIMD forms below (and the tests' reference).
#[cfg(any(test, not(target_arch = "x86_64")))]
mod plain {
    use super::{Lane, Lanes4};
    use core::ops::{Add, AddAssign, Div, Mul, Neg, Sub, SubAssign};

    #[derive(Debug, Clone, Copy, PartialEq)]
    pub(crate) struct F4(pub [f64; 4]);

    /// Two plain lanes.
    #[derive(Debug, Clone, Copy, PartialEq)]
    pub(crate) struct F2(pub [f64; 2]);

    macro_rules! array_ops {
        ($t:ident, $n:literal) => {
            array_ops!(@op $t, $n, Add, add, +);
            array_ops!(@op $t, $n, Sub, sub, -);
            array_ops!(@op $t, $n, Mul, mul, *);
            array_ops!(@op $t, $n, Div, div, /);
        };
        (@op $t:ident, $n:literal, $trait:ident, $method:ident, $op:tt) => {
            impl $trait for $t {
                type Output = $t;
                #[inline(always)]
                fn $method(self, o: $t) -> $t {
                    $t(core::array::from_fn(|i| self.0[i] $op o.0[i]))
                }
            }
        };
    }
    array_ops!(F4, 4);
    array_ops!(F2, 2);

    impl Neg for F4 {
        type Output = F4;
        #[inline(always)]
        fn neg(self) -> F4 {
            F4(self.0.map(|x| -x))
        }
    }

    impl AddAssign for F4 {
        #[inline(always)]
        fn add_assign(&mut self, o: F4) {
            *self = *self + o;
        }
    }

    impl SubAssign for F4 {
        #[inline(always)]
        fn sub_assign(&mut self, o: F4) {
            *self = *self - o;
        }
    }

    impl Lane for F4 {
        #[inline(always)]
        fn splat(x: f64) -> Self {
            F4([x; 4])
        }
    }

    impl Lanes4 for F4 {
        type Half = F2;
        #[inline(always)]
        fn half(x: [f64; 2]) -> F2 {
            F2(x)
        }
        #[inline(always)]
        fn concat(lo: F2, hi: F2) -> Self {
            F4([lo.0[0], lo.0[1], hi.0[0], hi.0[1]])
        }
        #[inline(always)]
        fn from_array(x: [f64; 4]) -> Self {
            F4(x)
        }
        #[inline(always)]
        fn to_array(self) -> [f64; 4] {
            self.0
        }
        #[inline(always)]
        fn load(x: &[f64; 4]) -> Self {
            F4(*x)
        }
        #[inline(always)]
        fn abs_lt(self, bound: f64) -> Self {
            F4(self
                .0
                .map(|x| f64::from_bits(if x.abs() < bound { !0 } else { 0 })))
        }
        #[inline(always)]
        fn any(mask: Self) -> bool {
            mask.0.iter().any(|m| m.to_bits() != 0)
        }
        #[inline(always)]
        fn select(mask: Self, yes: Self, no: Self) -> Self {
            F4(core::array::from_fn(|i| {
                if mask.0[i].to_bits() != 0 {
                    yes.0[i]
                } else {
                    no.0[i]
                }
            }))
        }
        #[inline(always)]
        fn transpose(a: Self, b: Self, c: Self, d: Self) -> [Self; 4] {
            core::array::from_fn(|i| F4([a.0[i], b.0[i], c.0[i], d.0[i]]))
        }
        #[inline(always)]
        fn interleave(x: Self, y: Self) -> [Self; 2] {
            let (x, y) = (x.0, y.0);
            [F4([x[0], y[0], x[1], y[1]]), F4([x[2], y[2], x[3], y[3]])]
        }
    }
}

#[cfg(target_arch = "x86_64")]
pub(crate) use x86::{Avx, Sse};

#[cfg(target_arch = "x86_64")]
mod x86 {
    use super::{Lane, Lanes4};
    use core::arch::x86_64::*;
    use core::ops::{Add, AddAssign, Div, Mul, Neg, Sub, SubAssign};

    // The SSE2 intrinsics are `unsafe` to call only because they carry
    // `#[target_feature(enable = "sse2")]`; SSE2 is part of every x86-64 CPU, which is what
    // every `SAFETY: SSE2` below refers to.

    /// Two lanes in one SSE2 register (also the half of an AVX register).
    #[derive(Debug, Clone, Copy)]
    pub(crate) struct X2(__m128d);

    /// Four lanes in two SSE2 registers.
    #[derive(Debug, Clone, Copy)]
    pub(crate) struct Sse([__m128d; 2]);

    macro_rules! x2_op {
        ($trait:ident, $method:ident, $intr:ident) => {
            impl $trait for X2 {
                type Output = X2;
                #[inline(always)]
                fn $method(self, o: X2) -> X2 {
                    // SAFETY: SSE2.
                    X2(unsafe { $intr(self.0, o.0) })
                }
            }
        };
    }
    x2_op!(Add, add, _mm_add_pd);
    x2_op!(Sub, sub, _mm_sub_pd);
    x2_op!(Mul, mul, _mm_mul_pd);

    macro_rules! sse_op {
        ($trait:ident, $method:ident, $intr:ident) => {
            impl $trait for Sse {
                type Output = Sse;
                #[inline(always)]
                fn $method(self, o: Sse) -> Sse {
                    // SAFETY: SSE2.
                    unsafe { Sse([$intr(self.0[0], o.0[0]), $intr(self.0[1], o.0[1])]) }
                }
            }
        };
    }
    sse_op!(Add, add, _mm_add_pd);
    sse_op!(Sub, sub, _mm_sub_pd);
    sse_op!(Mul, mul, _mm_mul_pd);
    sse_op!(Div, div, _mm_div_pd);

    impl Neg for Sse {
        type Output = Sse;
        #[inline(always)]
        fn neg(self) -> Sse {
            // SAFETY: SSE2.
            unsafe {
                let sign = _mm_set1_pd(-0.0);
                Sse([_mm_xor_pd(self.0[0], sign), _mm_xor_pd(self.0[1], sign)])
            }
        }
    }

    impl AddAssign for Sse {
        #[inline(always)]
        fn add_assign(&mut self, o: Sse) {
            *self = *self + o;
        }
    }

    impl SubAssign for Sse {
        #[inline(always)]
        fn sub_assign(&mut self, o: Sse) {
            *self = *self - o;
        }
    }

    impl Lane for Sse {
        #[inline(always)]
        fn splat(x: f64) -> Self {
            // SAFETY: SSE2.
            Sse([unsafe { _mm_set1_pd(x) }; 2])
        }
    }

    impl Lanes4 for Sse {
        type Half = X2;
        #[inline(always)]
        fn half(x: [f64; 2]) -> X2 {
            // SAFETY: SSE2.
            X2(unsafe { _mm_set_pd(x[1], x[0]) })
        }
        #[inline(always)]
        fn concat(lo: X2, hi: X2) -> Self {
            Sse([lo.0, hi.0])
        }
        #[inline(always)]
        fn from_array(x: [f64; 4]) -> Self {
            // SAFETY: SSE2.
            unsafe { Sse([_mm_set_pd(x[1], x[0]), _mm_set_pd(x[3], x[2])]) }
        }
        #[inline(always)]
        fn to_array(self) -> [f64; 4] {
            let mut out = [0.0; 4];
            // SAFETY: SSE2; `out` has room for the four f64 the unaligned stores write.
            unsafe {
                _mm_storeu_pd(out.as_mut_ptr(), self.0[0]);
                _mm_storeu_pd(out.as_mut_ptr().add(2), self.0[1]);
            }
            out
        }
        #[inline(always)]
        fn load(x: &[f64; 4]) -> Self {
            // SAFETY: SSE2; `x` holds the four f64 the unaligned loads read.
            unsafe { Sse([_mm_loadu_pd(x.as_ptr()), _mm_loadu_pd(x.as_ptr().add(2))]) }
        }
        #[inline(always)]
        fn abs_lt(self, bound: f64) -> Self {
            // SAFETY: SSE2.
            unsafe {
                let (sign, b) = (_mm_set1_pd(-0.0), _mm_set1_pd(bound));
                Sse(self.0.map(|x| _mm_cmplt_pd(_mm_andnot_pd(sign, x), b)))
            }
        }
        #[inline(always)]
        fn any(mask: Self) -> bool {
            // SAFETY: SSE2.
            unsafe { (_mm_movemask_pd(mask.0[0]) | _mm_movemask_pd(mask.0[1])) != 0 }
        }
        #[inline(always)]
        fn select(mask: Self, yes: Self, no: Self) -> Self {
            // SAFETY: SSE2.
            unsafe {
                let pick = |i: usize| {
                    _mm_or_pd(
                        _mm_and_pd(mask.0[i], yes.0[i]),
                        _mm_andnot_pd(mask.0[i], no.0[i]),
                    )
                };
                Sse([pick(0), pick(1)])
            }
        }
        #[inline(always)]
        fn transpose(a: Self, b: Self, c: Self, d: Self) -> [Self; 4] {
            // SAFETY: SSE2.
            unsafe {
                let (a, b, c, d) = (a.0, b.0, c.0, d.0);
                [
                    Sse([_mm_unpacklo_pd(a[0], b[0]), _mm_unpacklo_pd(c[0], d[0])]),
                    Sse([_mm_unpackhi_pd(a[0], b[0]), _mm_unpackhi_pd(c[0], d[0])]),
                    Sse([_mm_unpacklo_pd(a[1], b[1]), _mm_unpacklo_pd(c[1], d[1])]),
                    Sse([_mm_unpackhi_pd(a[1], b[1]), _mm_unpackhi_pd(c[1], d[1])]),
                ]
            }
        }
        #[inline(always)]
        fn interleave(x: Self, y: Self) -> [Self; 2] {
            // SAFETY: SSE2.
            unsafe {
                let (x, y) = (x.0, y.0);
                [
                    Sse([_mm_unpacklo_pd(x[0], y[0]), _mm_unpackhi_pd(x[0], y[0])]),
                    Sse([_mm_unpacklo_pd(x[1], y[1]), _mm_unpackhi_pd(x[1], y[1])]),
                ]
            }
        }
    }

    /// Four lanes in one AVX register. Only ever created inside functions compiled with
    /// `#[target_feature(enable = "avx2")]` that run after `is_x86_feature_detected!("avx2")`
    /// (`Dynamics::terms_pair`); the type is private to the robot module, which keeps to that.
    /// Trait methods cannot carry the target feature themselves (safe trait methods may not),
    /// so each AVX intrinsic call is an `unsafe` block resting on this invariant (`SAFETY:
    /// AVX`); they are `inline(always)` and end up inside the AVX2 function.
    #[derive(Debug, Clone, Copy)]
    pub(crate) struct Avx(__m256d);

    macro_rules! avx_op {
        ($trait:ident, $method:ident, $intr:ident) => {
            impl $trait for Avx {
                type Output = Avx;
                #[inline(always)]
                fn $method(self, o: Avx) -> Avx {
                    // SAFETY: AVX.
                    Avx(unsafe { $intr(self.0, o.0) })
                }
            }
        };
    }
    avx_op!(Add, add, _mm256_add_pd);
    avx_op!(Sub, sub, _mm256_sub_pd);
    avx_op!(Mul, mul, _mm256_mul_pd);
    avx_op!(Div, div, _mm256_div_pd);

    impl Neg for Avx {
        type Output = Avx;
        #[inline(always)]
        fn neg(self) -> Avx {
            // SAFETY: AVX.
            Avx(unsafe { _mm256_xor_pd(self.0, _mm256_set1_pd(-0.0)) })
        }
    }

    impl AddAssign for Avx {
        #[inline(always)]
        fn add_assign(&mut self, o: Avx) {
            *self = *self + o;
        }
    }

    impl SubAssign for Avx {
        #[inline(always)]
        fn sub_assign(&mut self, o: Avx) {
            *self = *self - o;
        }
    }

    impl Lane for Avx {
        #[inline(always)]
        fn splat(x: f64) -> Self {
            // SAFETY: AVX.
            Avx(unsafe { _mm256_set1_pd(x) })
        }
    }

    impl Lanes4 for Avx {
        type Half = X2;
        #[inline(always)]
        fn half(x: [f64; 2]) -> X2 {
            // SAFETY: SSE2.
            X2(unsafe { _mm_set_pd(x[1], x[0]) })
        }
        #[inline(always)]
        fn concat(lo: X2, hi: X2) -> Self {
            // SAFETY: AVX.
            Avx(unsafe { _mm256_set_m128d(hi.0, lo.0) })
        }
        #[inline(always)]
        fn from_array(x: [f64; 4]) -> Self {
            // SAFETY: AVX.
            Avx(unsafe { _mm256_set_pd(x[3], x[2], x[1], x[0]) })
        }
        #[inline(always)]
        fn to_array(self) -> [f64; 4] {
            let mut out = [0.0; 4];
            // SAFETY: AVX; `out` has room for the four f64 the unaligned store writes.
            unsafe { _mm256_storeu_pd(out.as_mut_ptr(), self.0) };
            out
        }
        #[inline(always)]
        fn load(x: &[f64; 4]) -> Self {
            // SAFETY: AVX; `x` holds the four f64 the unaligned load reads.
            Avx(unsafe { _mm256_loadu_pd(x.as_ptr()) })
        }
        #[inline(always)]
        fn abs_lt(self, bound: f64) -> Self {
            // SAFETY: AVX.
            Avx(unsafe {
                let abs = _mm256_andnot_pd(_mm256_set1_pd(-0.0), self.0);
                _mm256_cmp_pd::<_CMP_LT_OQ>(abs, _mm256_set1_pd(bound))
            })
        }
        #[inline(always)]
        fn any(mask: Self) -> bool {
            // SAFETY: AVX.
            unsafe { _mm256_movemask_pd(mask.0) != 0 }
        }
        #[inline(always)]
        fn select(mask: Self, yes: Self, no: Self) -> Self {
            // SAFETY: AVX.
            Avx(unsafe { _mm256_blendv_pd(no.0, yes.0, mask.0) })
        }
        #[inline(always)]
        fn transpose(a: Self, b: Self, c: Self, d: Self) -> [Self; 4] {
            // SAFETY: AVX.
            unsafe {
                let t0 = _mm256_unpacklo_pd(a.0, b.0); // a₀ b₀ a₂ b₂
                let t1 = _mm256_unpackhi_pd(a.0, b.0); // a₁ b₁ a₃ b₃
                let t2 = _mm256_unpacklo_pd(c.0, d.0);
                let t3 = _mm256_unpackhi_pd(c.0, d.0);
                [
                    Avx(_mm256_permute2f128_pd::<0x20>(t0, t2)),
                    Avx(_mm256_permute2f128_pd::<0x20>(t1, t3)),
                    Avx(_mm256_permute2f128_pd::<0x31>(t0, t2)),
                    Avx(_mm256_permute2f128_pd::<0x31>(t1, t3)),
                ]
            }
        }
        #[inline(always)]
        fn interleave(x: Self, y: Self) -> [Self; 2] {
            // SAFETY: AVX.
            unsafe {
                let lo = _mm256_unpacklo_pd(x.0, y.0); // x₀ y₀ x₂ y₂
                let hi = _mm256_unpackhi_pd(x.0, y.0); // x₁ y₁ x₃ y₃
                [
                    Avx(_mm256_permute2f128_pd::<0x20>(lo, hi)),
                    Avx(_mm256_permute2f128_pd::<0x31>(lo, hi)),
                ]
            }
        }
    }
}
