//! Time-varying asymmetric bounds k_b(t) < e₁ < k_c(t) (12)-(14) and the barrier pieces of the
//! BLF (15)-(24): S, μ, λ, and Λ₁ of the virtual control (22).

#[cfg(not(feature = "std"))]
use crate::math::Real;
use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

use crate::params::{self, ParamResult, fail, path};

/// Largest |μ| used inside λ; beyond it (15) is undefined and the sample counts as a violation.
pub const MU_CLAMP: f64 = 0.999;

/// k(t) = amplitude · e^(−rate·t) + offset per joint (docs/equations.md §3).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Bound {
    /// rad
    pub amplitude: [f64; 2],
    /// k(∞), rad
    pub offset: [f64; 2],
    /// 1/s
    pub rate: f64,
}

impl Bound {
    /// The defaults as a constant, which the FMU variable tables read their start values from.
    pub const DEFAULT: Self = Self {
        amplitude: [0.0; 2],
        offset: [0.0; 2],
        rate: 1.0,
    };
}

impl Default for Bound {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// The funnel: lower bound k_b < 0 and upper bound k_c > 0 at every t.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FunnelParams {
    pub k_b: Bound,
    pub k_c: Bound,
}

impl FunnelParams {
    /// k_b = −[0.12e^(−t) + 0.03, 0.13e^(−t) + 0.05], k_c = [0.45e^(−t) + 0.05, 0.35e^(−t) + 0.07].
    ///
    /// The defaults as a constant, which the FMU variable tables read their start values from.
    pub const DEFAULT: Self = Self {
        k_b: Bound {
            amplitude: [-0.12, -0.13],
            offset: [-0.03, -0.05],
            rate: 1.0,
        },
        k_c: Bound {
            amplitude: [0.45, 0.35],
            offset: [0.05, 0.07],
            rate: 1.0,
        },
    };
}

impl Default for FunnelParams {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// One bound at one instant: value k, k̇, r = k̇/k and ṙ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoundPoint {
    pub k: Vector2<f64>,
    pub k_dot: Vector2<f64>,
    pub r: Vector2<f64>,
    pub r_dot: Vector2<f64>,
}

impl Bound {
    #[inline]
    fn decay(&self, t: f64) -> f64 {
        (-self.rate * t).exp()
    }

    /// The bound at the instant where e^(−rate·t) is `decay`.
    #[inline]
    fn at(&self, decay: f64) -> BoundPoint {
        let l = self.rate;
        let mut p = BoundPoint {
            k: Vector2::zeros(),
            k_dot: Vector2::zeros(),
            r: Vector2::zeros(),
            r_dot: Vector2::zeros(),
        };
        for i in 0..2 {
            let a = self.amplitude[i] * decay;
            let k = a + self.offset[i];
            let k_dot = -l * a;
            let k_ddot = l * l * a;
            let r = k_dot / k;
            p.k[i] = k;
            p.k_dot[i] = k_dot;
            p.r[i] = r;
            p.r_dot[i] = k_ddot / k - r * r;
        }
        p
    }

    /// Sign-definite for all t ≥ 0: k moves monotonically from amplitude + offset to offset.
    fn validate(&self, prefix: &str, sign: f64, name: &str) -> ParamResult {
        params::each(prefix, "amplitude", &self.amplitude, params::finite)?;
        params::each(prefix, "offset", &self.offset, params::finite)?;
        params::non_negative(prefix, "rate", self.rate)?;
        let rule = if sign < 0.0 { "< 0" } else { "> 0" };
        for i in 0..2 {
            if sign * self.offset[i] <= 0.0 {
                return Err(fail(
                    path(prefix, format_args!("offset[{i}]")),
                    self.offset[i],
                    format_args!(
                        "{name}(t) must stay {rule}, but {name}(∞) = {}",
                        self.offset[i]
                    ),
                ));
            }
            let start = self.amplitude[i] + self.offset[i];
            if sign * start <= 0.0 {
                return Err(fail(
                    path(prefix, format_args!("amplitude[{i}]")),
                    self.amplitude[i],
                    format_args!("{name}(t) must stay {rule}, but {name}(0) = {start}"),
                ));
            }
        }
        Ok(())
    }
}

/// Both bounds at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FunnelPoint {
    pub b: BoundPoint,
    pub c: BoundPoint,
}

impl FunnelParams {
    #[inline]
    pub fn at(&self, t: f64) -> FunnelPoint {
        // Both bounds decay at the same rate in the paper: one exp serves both, bit for bit.
        let decay_b = self.k_b.decay(t);
        let decay_c = if self.k_c.rate.to_bits() == self.k_b.rate.to_bits() {
            decay_b
        } else {
            self.k_c.decay(t)
        };
        FunnelPoint {
            b: self.k_b.at(decay_b),
            c: self.k_c.at(decay_c),
        }
    }

    pub fn validate(&self, prefix: &str) -> ParamResult {
        self.k_b.validate(&path(prefix, "k_b"), -1.0, "k_b")?;
        self.k_c.validate(&path(prefix, "k_c"), 1.0, "k_c")
    }

    /// Whether e₁ lies strictly inside (k_b(t), k_c(t)) on both joints.
    pub fn contains(&self, t: f64, e1: &Vector2<f64>) -> bool {
        let f = self.at(t);
        (0..2).all(|i| f.b.k[i] < e1[i] && e1[i] < f.c.k[i])
    }
}

impl FunnelPoint {
    /// Λ₁ᵢ = √(χ_s + (k̇_b/k_b)² + (k̇_c/k_c)²) (22) and its time derivative.
    #[inline]
    pub fn lambda1(&self, chi_s: f64) -> (Vector2<f64>, Vector2<f64>) {
        let mut l = Vector2::zeros();
        let mut l_dot = Vector2::zeros();
        for i in 0..2 {
            let (rb, rc) = (self.b.r[i], self.c.r[i]);
            l[i] = (chi_s + rb * rb + rc * rc).sqrt();
            l_dot[i] = (rb * self.b.r_dot[i] + rc * self.c.r_dot[i]) / l[i];
        }
        (l, l_dot)
    }

    /// S, μ and λ of (16)-(18), (24) for the tracking error e₁.
    #[inline]
    pub fn barrier(&self, e1: &Vector2<f64>) -> Barrier {
        let mut out = Barrier {
            s: [false; 2],
            mu: Vector2::zeros(),
            lambda: Vector2::zeros(),
            clamped: [false; 2],
        };
        for i in 0..2 {
            let upper = e1[i] > 0.0; // S(e₁ᵢ) (16)
            let k = if upper { self.c.k[i] } else { self.b.k[i] };
            let mu = e1[i] / k; // (17)-(18): μᵢ ≥ 0
            let used = if mu >= MU_CLAMP {
                out.clamped[i] = true;
                MU_CLAMP
            } else {
                mu
            };
            out.s[i] = upper;
            out.mu[i] = mu;
            out.lambda[i] = 1.0 / (k * k * (1.0 - used * used)); // (24)
        }
        out
    }
}

/// Barrier quantities per joint at one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Barrier {
    pub s: [bool; 2],
    /// μ as computed (may be ≥ 1 when the bound is violated).
    pub mu: Vector2<f64>,
    /// λ with |μ| clamped at [`MU_CLAMP`].
    pub lambda: Vector2<f64>,
    /// Where the clamp acted: e₁ on or beyond the bound at this sample.
    pub clamped: [bool; 2],
}

impl Barrier {
    pub fn inside(&self) -> bool {
        self.mu.iter().all(|m| *m < 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_bounds_at_zero_and_infinity() {
        let f = FunnelParams::default();
        let p0 = f.at(0.0);
        assert!((p0.b.k - Vector2::new(-0.15, -0.18)).norm() < 1e-15);
        assert!((p0.c.k - Vector2::new(0.50, 0.42)).norm() < 1e-15);
        let p = f.at(200.0);
        assert!((p.b.k - Vector2::new(-0.03, -0.05)).norm() < 1e-15);
        assert!((p.c.k - Vector2::new(0.05, 0.07)).norm() < 1e-15);
    }

    #[test]
    fn ratio_and_its_derivative_against_closed_form_and_finite_differences() {
        let f = FunnelParams::default();
        for t in [0.0, 0.5, 3.0] {
            let p = f.at(t);
            // docs/equations.md §3: r = −a e^(−t)/(a e^(−t) + c), ṙ = a c e^(−t)/(a e^(−t) + c)².
            let (a, c) = (0.12_f64, 0.03_f64);
            let e = (-t).exp();
            assert!((p.b.r[0] - (-a * e / (a * e + c))).abs() < 1e-14);
            assert!((p.b.r_dot[0] - a * c * e / (a * e + c).powi(2)).abs() < 1e-13);
            let h = 1e-6;
            let fd = (f.at(t + h).c.r - f.at((t - h).max(0.0)).c.r) / (h + h.min(t));
            assert!((fd - p.c.r_dot).norm() < 1e-6);
        }
    }

    #[test]
    fn lambda1_value_at_zero_and_derivative() {
        let f = FunnelParams::default();
        let (l, _) = f.at(0.0).lambda1(0.5);
        // docs/equations.md §5: Λ₁₁(0) = 1.396, → √0.5.
        assert!((l[0] - 1.396).abs() < 1e-3, "{l}");
        let (l_inf, _) = f.at(100.0).lambda1(0.5);
        assert!((l_inf[0] - 0.5_f64.sqrt()).abs() < 1e-12);
        let h = 1e-6;
        for t in [0.2, 1.0, 4.0] {
            let (_, ld) = f.at(t).lambda1(0.5);
            let fd = (f.at(t + h).lambda1(0.5).0 - f.at(t - h).lambda1(0.5).0) / (2.0 * h);
            assert!((fd - ld).norm() < 1e-7, "t {t}: {fd} vs {ld}");
        }
    }

    #[test]
    fn barrier_lambda_equals_the_two_forms_of_24() {
        let f = FunnelParams::default();
        let p = f.at(2.0);
        let e1 = Vector2::new(-0.02, 0.05);
        let bar = p.barrier(&e1);
        assert_eq!(bar.s, [false, true]);
        let direct0 = 1.0 / (p.b.k[0].powi(2) - e1[0].powi(2));
        let direct1 = 1.0 / (p.c.k[1].powi(2) - e1[1].powi(2));
        assert!((bar.lambda[0] - direct0).abs() < 1e-9 * direct0);
        assert!((bar.lambda[1] - direct1).abs() < 1e-9 * direct1);
        assert!(bar.inside());
        let out = p.barrier(&Vector2::new(-1.0, 0.0));
        assert!(!out.inside() && out.clamped[0] && out.lambda[0].is_finite());
    }

    #[test]
    fn validation_rejects_a_non_negative_lower_bound() {
        let mut f = FunnelParams::default();
        f.k_b.offset[0] = 0.03;
        let err = f.validate("bounds").unwrap_err();
        assert_eq!(err.field, "bounds.k_b.offset[0]");
        assert_eq!(err.value, "0.03");
        let mut f = FunnelParams::default();
        f.k_c.amplitude[1] = -0.5;
        assert_eq!(
            f.validate("bounds").unwrap_err().field,
            "bounds.k_c.amplitude[1]"
        );
    }
}
