//! Eight polynomials of one variable evaluated at once, lane by lane (the table of the disk sums,
//! `super::table`), in four interchangeable register forms: plain f64 (other targets and the
//! tests' reference), SSE2, AVX2 and AVX-512, the widest the CPU has chosen at run time. Each
//! does the same element-wise IEEE multiplications and additions in the same order (Estrin's
//! scheme, no fused multiply-add), so every form gives every lane the same bits.

use core::ops::{Add, Mul};

/// Coefficients per polynomial (degree + 1); Estrin's scheme below is written for 16.
pub(crate) const TERMS: usize = 16;
/// Polynomials per table row.
pub(crate) const ROWS: usize = 8;

/// Coefficient k of all eight polynomials side by side, one cache line.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
#[repr(align(64))]
pub(crate) struct Row(pub [f64; ROWS]);

/// A register of `N` f64 lanes.
pub(crate) trait Vf: Copy + Add<Output = Self> + Mul<Output = Self> {
    const N: usize;
    fn splat(x: f64) -> Self;
    /// Lanes `at .. at + N` of a row.
    fn load(row: &Row, at: usize) -> Self;
    fn store(self, out: &mut [f64; ROWS], at: usize);
}

impl Vf for f64 {
    const N: usize = 1;
    #[inline(always)]
    fn splat(x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn load(row: &Row, at: usize) -> Self {
        row.0[at]
    }
    #[inline(always)]
    fn store(self, out: &mut [f64; ROWS], at: usize) {
        out[at] = self;
    }
}

/// Σₖ cₖ uᵏ for the eight polynomials of `c`, by Estrin's scheme: the pairs, then the pairs of
/// pairs with u², u⁴, u⁸, a dependency chain of four multiply-adds instead of Horner's fifteen
/// (the plant's RK4 stages wait on it).
#[inline(always)]
pub(crate) fn estrin<V: Vf>(c: &[Row; TERMS], u: f64) -> [f64; ROWS] {
    let u1 = V::splat(u);
    let u2 = u1 * u1;
    let u4 = u2 * u2;
    let u8 = u4 * u4;
    let mut out = [0.0; ROWS];
    let mut at = 0;
    // No closures here: they would not inherit the caller's target features, and the
    // intrinsics inside them would become calls.
    while at < ROWS {
        let mut p = [V::splat(0.0); TERMS / 2];
        for (i, pi) in p.iter_mut().enumerate() {
            *pi = V::load(&c[2 * i], at) + V::load(&c[2 * i + 1], at) * u1;
        }
        let q = [
            p[0] + p[1] * u2,
            p[2] + p[3] * u2,
            p[4] + p[5] * u2,
            p[6] + p[7] * u2,
        ];
        let r = [q[0] + q[1] * u4, q[2] + q[3] * u4];
        (r[0] + r[1] * u8).store(&mut out, at);
        at += V::N;
    }
    out
}

#[cfg(target_arch = "x86_64")]
pub(crate) use x86::{Avx, Avx512, Sse};

#[cfg(target_arch = "x86_64")]
mod x86 {
    use super::{ROWS, Row, Vf};
    use core::arch::x86_64::*;
    use core::ops::{Add, Mul};

    /// Two lanes, SSE2 (every x86-64 CPU; `SAFETY: SSE2` below refers to that).
    #[derive(Clone, Copy)]
    pub(crate) struct Sse(__m128d);
    /// Four lanes. Only created inside functions compiled with `target_feature(enable =
    /// "avx2")` that run after the CPU was found to have it (`SAFETY: AVX`), as `Avx` of
    /// `super::super::lanes`.
    #[derive(Clone, Copy)]
    pub(crate) struct Avx(__m256d);
    /// Eight lanes, likewise behind `target_feature(enable = "avx512f")` (`SAFETY: AVX-512`).
    #[derive(Clone, Copy)]
    pub(crate) struct Avx512(__m512d);

    macro_rules! vf {
        ($t:ident, $n:literal, $raw:ty, $add:ident, $mul:ident, $set1:ident, $load:ident, $store:ident) => {
            impl Add for $t {
                type Output = $t;
                #[inline(always)]
                fn add(self, o: $t) -> $t {
                    // SAFETY: see the type's documentation.
                    $t(unsafe { $add(self.0, o.0) })
                }
            }
            impl Mul for $t {
                type Output = $t;
                #[inline(always)]
                fn mul(self, o: $t) -> $t {
                    // SAFETY: see the type's documentation.
                    $t(unsafe { $mul(self.0, o.0) })
                }
            }
            impl Vf for $t {
                const N: usize = $n;
                #[inline(always)]
                fn splat(x: f64) -> Self {
                    // SAFETY: see the type's documentation.
                    $t(unsafe { $set1(x) })
                }
                #[inline(always)]
                fn load(row: &Row, at: usize) -> Self {
                    assert!(at + $n <= ROWS);
                    // SAFETY: see the type's documentation; lanes at..at + N are in the row.
                    $t(unsafe { $load(row.0.as_ptr().add(at)) })
                }
                #[inline(always)]
                fn store(self, out: &mut [f64; ROWS], at: usize) {
                    assert!(at + $n <= ROWS);
                    // SAFETY: as for `load`.
                    unsafe { $store(out.as_mut_ptr().add(at), self.0) }
                }
            }
        };
    }
    vf!(
        Sse,
        2,
        __m128d,
        _mm_add_pd,
        _mm_mul_pd,
        _mm_set1_pd,
        _mm_loadu_pd,
        _mm_storeu_pd
    );
    vf!(
        Avx,
        4,
        __m256d,
        _mm256_add_pd,
        _mm256_mul_pd,
        _mm256_set1_pd,
        _mm256_loadu_pd,
        _mm256_storeu_pd
    );
    vf!(
        Avx512,
        8,
        __m512d,
        _mm512_add_pd,
        _mm512_mul_pd,
        _mm512_set1_pd,
        _mm512_loadu_pd,
        _mm512_storeu_pd
    );
}

/// The register forms.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Form {
    /// Other targets, and the tests' reference.
    #[cfg_attr(all(target_arch = "x86_64", not(test)), allow(dead_code))]
    Plain,
    #[cfg(target_arch = "x86_64")]
    Sse2,
    #[cfg(target_arch = "x86_64")]
    Avx2,
    #[cfg(target_arch = "x86_64")]
    Avx512,
}

/// A register form this CPU can run: made only by [`Simd::best`] and (tests) [`Simd::all`],
/// which ask the CPU, so [`eval`] need not ask again on every call.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Simd(Form);

impl Simd {
    /// The widest form.
    pub(crate) fn best() -> Self {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f") {
                return Simd(Form::Avx512);
            }
            if std::arch::is_x86_feature_detected!("avx2") {
                return Simd(Form::Avx2);
            }
            Simd(Form::Sse2)
        }
        #[cfg(not(target_arch = "x86_64"))]
        Simd(Form::Plain)
    }

    /// Every form this CPU can run, `Plain` first.
    #[cfg(test)]
    pub(crate) fn all() -> Vec<Self> {
        let mut v = vec![Simd(Form::Plain)];
        #[cfg(target_arch = "x86_64")]
        {
            v.push(Simd(Form::Sse2));
            if std::arch::is_x86_feature_detected!("avx2") {
                v.push(Simd(Form::Avx2));
            }
            if std::arch::is_x86_feature_detected!("avx512f") {
                v.push(Simd(Form::Avx512));
            }
        }
        v
    }

    #[cfg(test)]
    pub(crate) fn plain() -> Self {
        Simd(Form::Plain)
    }
}

/// [`estrin`] in the form `simd` names.
#[inline(always)]
pub(crate) fn eval(c: &[Row; TERMS], u: f64, simd: Simd) -> [f64; ROWS] {
    match simd.0 {
        Form::Plain => estrin::<f64>(c, u),
        #[cfg(target_arch = "x86_64")]
        Form::Sse2 => estrin::<Sse>(c, u),
        // SAFETY: a `Simd` names AVX-512F only where the CPU has it (`Simd::best`, `Simd::all`).
        #[cfg(target_arch = "x86_64")]
        Form::Avx512 => unsafe { eval_avx512(c, u) },
        // SAFETY: likewise for AVX2.
        #[cfg(target_arch = "x86_64")]
        Form::Avx2 => unsafe { eval_avx2(c, u) },
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn eval_avx512(c: &[Row; TERMS], u: f64) -> [f64; ROWS] {
    estrin::<Avx512>(c, u)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn eval_avx2(c: &[Row; TERMS], u: f64) -> [f64; ROWS] {
    estrin::<Avx>(c, u)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rows() -> [Row; TERMS] {
        let mut x: u64 = 0x2545_F491_4F6C_DD1D;
        core::array::from_fn(|_| {
            Row(core::array::from_fn(|_| {
                x ^= x << 13;
                x ^= x >> 7;
                x ^= x << 17;
                (x >> 11) as f64 / (1u64 << 53) as f64 - 0.5
            }))
        })
    }

    #[test]
    fn estrin_is_the_polynomial() {
        let c = rows();
        for u in [-1.0, -0.3, 0.0, 0.7, 1.0] {
            let got = eval(&c, u, Simd::plain());
            for (lane, g) in got.iter().enumerate() {
                let horner = c.iter().rev().fold(0.0, |acc, r| acc * u + r.0[lane]);
                assert!(
                    (g - horner).abs() < 1e-14,
                    "u {u} lane {lane}: {g} vs {horner}"
                );
            }
        }
    }

    #[test]
    fn every_register_form_gives_the_same_bits() {
        let c = rows();
        let paths = Simd::all();
        assert!(paths.len() >= 2 || !cfg!(target_arch = "x86_64"));
        assert!(paths.contains(&Simd::best()));
        for i in -1000..=1000 {
            let u = i as f64 * 1.0e-3 + 1e-7;
            let want = eval(&c, u, Simd::plain()).map(f64::to_bits);
            for &p in &paths {
                assert_eq!(eval(&c, u, p).map(f64::to_bits), want, "{p:?} at u {u}");
            }
        }
    }
}
