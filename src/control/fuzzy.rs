//! Single-input Gaussian fuzzy system for the AFFTC baseline (docs/equations.md §12, proposed completion):
//! 7 rules with centres spread over (−b, b), normalised firing strengths ξ(s).

#[cfg(not(feature = "std"))]
use crate::math::Real;
use nalgebra::SVector;

pub const RULES: usize = 7;
pub type Strengths = SVector<f64, RULES>;

/// ξ_l(s) = μ_l/Σμ with μ_l = exp(−((s − c_l)/w)²), c_l = −b + (l−1)·2b/6, w = 2b/6.
/// Normalised through exp(x − max x), so it never divides 0 by 0 far outside (−b, b).
#[inline]
pub fn strengths(s: f64, b: f64) -> Strengths {
    let w = 2.0 * b / (RULES - 1) as f64;
    let mut x = Strengths::zeros();
    for l in 0..RULES {
        let c = -b + l as f64 * w;
        let z = (s - c) / w;
        x[l] = -z * z;
    }
    let top = x.max();
    x.apply(|v| *v = (*v - top).exp());
    let sum = x.sum();
    x / sum
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn strengths_sum_to_one_and_peak_at_the_nearest_centre() {
        for s in [-5.0, -0.6, 0.0, 0.13, 1e6] {
            let x = strengths(s, 0.6);
            assert!((x.sum() - 1.0).abs() < 1e-14);
            assert!(x.iter().all(|v| v.is_finite() && *v >= 0.0));
        }
        let x = strengths(0.0, 2.0);
        assert_eq!(x.imax(), 3);
        let direct: Vec<f64> = (0..RULES)
            .map(|l| {
                let c = -2.0 + l as f64 * (4.0 / 6.0);
                (-((0.3 - c) / (4.0 / 6.0)).powi(2)).exp()
            })
            .collect();
        let total: f64 = direct.iter().sum();
        let x = strengths(0.3, 2.0);
        for l in 0..RULES {
            assert!((x[l] - direct[l] / total).abs() < 1e-14);
        }
    }
}
