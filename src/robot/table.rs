//! The disk sums of M, M′ and G as polynomials in θ², fitted once per robot and mass factor
//! (docs/model.md §10). They depend on θ only: β_j = j θ / n. Even sums are P(θ²), odd ones
//! θ P(θ²), and m₂₂ − ε is θ² P(θ²), so each keeps its relative accuracy at the straight robot
//! (θ = 0) where the closed forms cancel. Outside |θ| ≤ [`FIT_LIMIT`] the caller evaluates the
//! disks exactly.

#[cfg(not(feature = "std"))]
use crate::math::Real;
use core::sync::atomic::{AtomicBool, Ordering};

use super::poly::{self, ROWS, Row, Simd, TERMS};

/// The fitted range of |θ|, rad: every β_j then lies in [−π, π].
pub const FIT_LIMIT: f64 = core::f64::consts::PI;

/// Lanes of a table row: the sums' polynomial parts.
pub(crate) const M11: usize = 0;
pub(crate) const M22: usize = 1;
pub(crate) const DM11: usize = 2;
pub(crate) const DM22: usize = 3;
/// Σ m s (s/L) A′(β_j), Σ m s (s/L) B′(β_j): G_θ's gravity parts.
pub(crate) const G_DA: usize = 4;
pub(crate) const G_DB: usize = 5;
/// Σ m s A(β_j): G_φ's.
pub(crate) const G_A: usize = 6;

/// Power of θ each sum carries outside its polynomial: [m₁₁, m₂₂ − ε, m₁₁′, m₂₂′, …].
const THETA_POWER: [u32; ROWS] = [0, 2, 1, 1, 0, 1, 1, 0];

static EXACT: AtomicBool = AtomicBool::new(false);

/// Whether `Dynamics` built from now on evaluate every disk instead of the table (the accuracy
/// tests and benchmarks compare both; nothing else sets it).
#[doc(hidden)]
pub fn set_exact(exact: bool) {
    EXACT.store(exact, Ordering::SeqCst);
}

pub(crate) fn exact() -> bool {
    EXACT.load(Ordering::SeqCst)
}

/// The fitted polynomials, in u = 2θ²/π² − 1 ∈ [−1, 1].
#[derive(Debug, Clone, Default)]
pub(crate) struct Table {
    c: [Row; TERMS],
}

impl Table {
    /// Interpolates `sums` (the seven sums of [`super::dynamics::Dynamics::accurate_sums`], each
    /// divided by its θ power) at the Chebyshev points of u and rewrites the Chebyshev series in
    /// powers of u. All arithmetic is IEEE (the crate's own sin/cos), so every CPU gets the same
    /// table.
    pub(crate) fn fit(sums: impl Fn(f64) -> [f64; ROWS]) -> Self {
        let n = TERMS;
        let angle = |i: usize| core::f64::consts::PI * (i as f64 + 0.5) / n as f64;
        let values: [[f64; ROWS]; TERMS] = core::array::from_fn(|i| {
            let u = crate::trig::cos(angle(i));
            let theta = ((u + 1.0) * 0.5).sqrt() * FIT_LIMIT;
            let s = sums(theta);
            core::array::from_fn(|r| s[r] / theta.powi(THETA_POWER[r] as i32))
        });
        // Chebyshev coefficients c_k = (2/n) Σᵢ f(uᵢ) T_k(uᵢ), c₀ halved.
        let mut cheb = [[0.0; ROWS]; TERMS];
        for (k, ck) in cheb.iter_mut().enumerate() {
            for (i, v) in values.iter().enumerate() {
                let t = crate::trig::cos(k as f64 * angle(i));
                for (x, vr) in ck.iter_mut().zip(v) {
                    *x += vr * t;
                }
            }
            let scale = if k == 0 { 1.0 } else { 2.0 } / n as f64;
            ck.iter_mut().for_each(|x| *x *= scale);
        }
        // T_k in powers of u by T_{k+1} = 2u T_k − T_{k−1}.
        let (mut prev, mut cur) = ([0.0; TERMS], [0.0; TERMS]);
        (prev[0], cur[1]) = (1.0, 1.0);
        let mut c = [Row::default(); TERMS];
        for (k, ck) in cheb.iter().enumerate() {
            let t = if k == 0 { prev } else { cur };
            for (p, tp) in t.iter().enumerate() {
                for (x, cr) in c[p].0.iter_mut().zip(ck) {
                    *x += cr * tp;
                }
            }
            if k >= 1 {
                let mut next = [0.0; TERMS];
                for p in 0..TERMS {
                    next[p] = -prev[p] + if p > 0 { 2.0 * cur[p - 1] } else { 0.0 };
                }
                (prev, cur) = (cur, next);
            }
        }
        Self { c }
    }

    /// The seven sums at θ, |θ| ≤ [`FIT_LIMIT`], each with its θ power applied.
    #[inline(always)]
    pub(crate) fn sums(&self, theta: f64, simd: Simd) -> [f64; ROWS] {
        let x = theta * theta;
        let u = x * (2.0 / (FIT_LIMIT * FIT_LIMIT)) - 1.0;
        let p = poly::eval(&self.c, u, simd);
        let power = [1.0, theta, x];
        core::array::from_fn(|r| p[r] * power[THETA_POWER[r] as usize])
    }
}
