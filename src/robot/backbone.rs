//! Map from the pulling forces of secondary backbones 1 and 2 to the force-equivalent generalised
//! force (docs/model.md §3): F = B(q) f, B = [[cos(β₁−φ), cos(β₂−φ)], [θ sin(β₁−φ), θ sin(β₂−φ)]].
//! A post-processing helper only: det B = θ sin(2π/3) vanishes for the straight robot.

#[cfg(not(feature = "std"))]
use crate::math::Real;
use nalgebra::{Matrix2, Vector2};

/// Angular positions β₁ = 0, β₂ = 2π/3 of the two driving backbones on the disk.
pub const BACKBONE_ANGLES: [f64; 2] = [0.0, 2.0 * core::f64::consts::FRAC_PI_3];

pub fn backbone_matrix(q: &Vector2<f64>) -> Matrix2<f64> {
    let (theta, phi) = (q[0], q[1]);
    let [b1, b2] = BACKBONE_ANGLES;
    Matrix2::new(
        (b1 - phi).cos(),
        (b2 - phi).cos(),
        theta * (b1 - phi).sin(),
        theta * (b2 - phi).sin(),
    )
}

/// Backbone forces f = B(q)⁻¹ F, or `None` where B is singular (|θ| below `min_theta`).
pub fn backbone_forces(
    q: &Vector2<f64>,
    force: &Vector2<f64>,
    min_theta: f64,
) -> Option<Vector2<f64>> {
    if q[0].abs() < min_theta {
        return None;
    }
    backbone_matrix(q).try_inverse().map(|b| b * force)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn determinant_is_theta_sin_two_thirds_pi() {
        for (theta, phi) in [(0.3, 0.1), (1.7, -2.0), (0.0, 1.0)] {
            let det = backbone_matrix(&Vector2::new(theta, phi)).determinant();
            assert!((det - theta * (2.0 * core::f64::consts::FRAC_PI_3).sin()).abs() < 1e-14);
        }
    }

    #[test]
    fn forces_round_trip_and_singularity_is_reported() {
        let q = Vector2::new(0.8, 0.4);
        let f = Vector2::new(3.0, -1.5);
        let force = backbone_matrix(&q) * f;
        let back = backbone_forces(&q, &force, 1e-6).unwrap();
        assert!((back - f).norm() < 1e-12);
        assert!(backbone_forces(&Vector2::new(0.0, 0.4), &force, 1e-6).is_none());
    }
}
