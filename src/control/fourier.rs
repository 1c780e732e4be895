//! Fourier-series basis of the FAT (25): φ(t) = [1, cos ω_f t, sin ω_f t, …, cos 6ω_f t, sin 6ω_f t].
//! The paper names Z = [x₁, x₂, ρ, ς] as the input, but its basis depends on time only.

use nalgebra::SVector;

/// Harmonics in the basis (paper: 6).
pub const HARMONICS: usize = 6;
/// Basis length 1 + 2·6 = 13.
pub const N_BASIS: usize = 1 + 2 * HARMONICS;

pub type Basis = SVector<f64, N_BASIS>;

/// φ(t) for base frequency ω_f (paper: π/6); one sin/cos, then the angle-addition recurrence.
#[inline]
pub fn basis(t: f64, omega_f: f64) -> Basis {
    let (s1, c1) = crate::trig::sin_cos(omega_f * t);
    let mut phi = Basis::zeros();
    phi[0] = 1.0;
    let (mut s, mut c) = (s1, c1);
    for k in 0..HARMONICS {
        phi[1 + 2 * k] = c;
        phi[2 + 2 * k] = s;
        (s, c) = (s * c1 + c * s1, c * c1 - s * s1);
    }
    phi
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_direct_evaluation() {
        let w = core::f64::consts::PI / 6.0;
        for t in [0.0, 0.37, 11.0, 59.999] {
            let phi = basis(t, w);
            assert_eq!(phi[0], 1.0);
            for k in 1..=HARMONICS {
                let a = k as f64 * w * t;
                assert!((phi[2 * k - 1] - a.cos()).abs() < 1e-13, "cos {k} at {t}");
                assert!((phi[2 * k] - a.sin()).abs() < 1e-13, "sin {k} at {t}");
            }
        }
    }
}
