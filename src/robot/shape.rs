//! Constant-curvature shape functions (docs/model.md §1): A(β) = (1 − cos β)/β, B(β) = sin β/β and
//! their first two derivatives, with a Taylor branch near β = 0 where the closed forms cancel.

use super::lanes::Lane;

/// Below this |β| the series is used. Series truncation (β⁸ terms) and closed-form cancellation
/// (≈ ε_mach/β²) are both below 1e-11 relative here.
pub const SERIES_BELOW: f64 = 1e-2;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shape {
    pub a: f64,
    pub b: f64,
    pub da: f64,
    pub db: f64,
    pub dda: f64,
    pub ddb: f64,
}

/// Shape functions at β from sin β, cos β and vers β = 1 − cos β (the caller gets all three
/// from a half-angle recurrence, so vers carries no cancellation). Each derivative follows from
/// the previous one: A′ = (sin β − A)/β, A″ = (cos β − 2A′)/β, and likewise for B.
#[inline(always)]
pub fn shape(beta: f64, sin: f64, cos: f64, vers: f64) -> Shape {
    if beta.abs() < SERIES_BELOW {
        series(beta)
    } else {
        closed(1.0 / beta, sin, cos, vers)
    }
}

/// The closed forms, given 1/β; only accurate for |β| ≥ [`SERIES_BELOW`].
#[inline(always)]
pub fn closed(inv: f64, sin: f64, cos: f64, vers: f64) -> Shape {
    closed_in(inv, sin, cos, vers).into()
}

/// [`closed`] for scalars or lanes; the same operations in the same order, so each lane is
/// bit for bit the scalar result.
#[inline(always)]
pub(crate) fn closed_in<T: Lane>(inv: T, sin: T, cos: T, vers: T) -> ShapeOf<T> {
    let two = T::splat(2.0);
    let a = vers * inv;
    let b = sin * inv;
    let da = (sin - a) * inv;
    let db = (cos - b) * inv;
    ShapeOf {
        a,
        b,
        da,
        db,
        dda: (cos - two * da) * inv,
        ddb: (-sin - two * db) * inv,
    }
}

/// [`Shape`] for scalars or lanes.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ShapeOf<T> {
    pub a: T,
    pub b: T,
    pub da: T,
    pub db: T,
    pub dda: T,
    pub ddb: T,
}

impl From<ShapeOf<f64>> for Shape {
    #[inline(always)]
    fn from(x: ShapeOf<f64>) -> Self {
        Shape {
            a: x.a,
            b: x.b,
            da: x.da,
            db: x.db,
            dda: x.dda,
            ddb: x.ddb,
        }
    }
}

/// Shape functions at β, computing the trigonometry itself (for code off the hot path).
pub fn shape_at(beta: f64) -> Shape {
    let (sh, ch) = crate::trig::sin_cos(0.5 * beta);
    shape(beta, 2.0 * sh * ch, 1.0 - 2.0 * sh * sh, 2.0 * sh * sh)
}

/// Taylor series of the shape functions to β⁷ (odd functions) / β⁶ (even functions).
#[inline(always)]
pub fn series(beta: f64) -> Shape {
    series_in(beta).into()
}

/// [`series`] for scalars or lanes, operation for operation (divisions included).
#[inline(always)]
pub(crate) fn series_in<T: Lane>(beta: T) -> ShapeOf<T> {
    let c = T::splat;
    let b2 = beta * beta;
    let b4 = b2 * b2;
    let b6 = b4 * b2;
    ShapeOf {
        a: beta * (c(0.5) - b2 / c(24.0) + b4 / c(720.0) - b6 / c(40320.0)),
        b: c(1.0) - b2 / c(6.0) + b4 / c(120.0) - b6 / c(5040.0),
        da: c(0.5) - b2 / c(8.0) + b4 / c(144.0) - b6 / c(5760.0),
        db: beta * (c(-1.0 / 3.0) + b2 / c(30.0) - b4 / c(840.0) + b6 / c(45360.0)),
        dda: beta * (c(-0.25) + b2 / c(36.0) - b4 / c(960.0) + b6 / c(50400.0)),
        ddb: c(-1.0 / 3.0) + b2 / c(10.0) - b4 / c(168.0) + b6 / c(6480.0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn closed(beta: f64) -> Shape {
        let (s, c) = beta.sin_cos();
        Shape {
            a: (1.0 - c) / beta,
            b: s / beta,
            da: (beta * s - 1.0 + c) / (beta * beta),
            db: (beta * c - s) / (beta * beta),
            dda: (beta * beta * c - 2.0 * beta * s + 2.0 - 2.0 * c) / beta.powi(3),
            ddb: (-beta * beta * s - 2.0 * beta * c + 2.0 * s) / beta.powi(3),
        }
    }

    fn max_rel(x: Shape, y: Shape) -> f64 {
        let pairs = [
            (x.a, y.a),
            (x.b, y.b),
            (x.da, y.da),
            (x.db, y.db),
            (x.dda, y.dda),
            (x.ddb, y.ddb),
        ];
        pairs
            .iter()
            .map(|(p, q)| (p - q).abs() / q.abs().max(1e-300))
            .fold(0.0, f64::max)
    }

    #[test]
    fn series_matches_the_textbook_closed_form_where_both_are_accurate() {
        // At β = 0.05…0.3 the naive closed form is accurate to ~1e-12, the series to ~1e-13.
        for beta in [0.05, 0.1, 0.2, 0.3, -0.1] {
            let err = max_rel(series(beta), closed(beta));
            assert!(err < 1e-9, "beta {beta}: {err}");
        }
    }

    #[test]
    fn closed_form_matches_the_textbook_form_away_from_zero() {
        for beta in [0.05, 0.3, 1.0, 2.0, 3.1, -1.4] {
            let err = max_rel(shape_at(beta), closed(beta));
            assert!(err < 1e-10, "beta {beta}: {err}");
        }
    }

    #[test]
    fn branches_agree_at_the_switch() {
        for beta in [SERIES_BELOW * 0.999_999, SERIES_BELOW * 1.000_001] {
            let err = max_rel(shape_at(beta), series(beta));
            assert!(err < 1e-10, "beta {beta}: {err}");
        }
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let h = 1e-5;
        for beta in [-2.5, -0.7, 0.003, 0.4, 1.3, 2.9] {
            let (p, m, f) = (shape_at(beta + h), shape_at(beta - h), shape_at(beta));
            assert!(((p.a - m.a) / (2.0 * h) - f.da).abs() < 1e-8);
            assert!(((p.b - m.b) / (2.0 * h) - f.db).abs() < 1e-8);
            assert!(((p.da - m.da) / (2.0 * h) - f.dda).abs() < 1e-8);
            assert!(((p.db - m.db) / (2.0 * h) - f.ddb).abs() < 1e-8);
        }
    }

    #[test]
    fn generic_forms_are_the_scalar_formulas_bit_for_bit() {
        for i in -2000..=2000 {
            let beta = i as f64 * 1.7e-3 + 1e-7;
            let b2 = beta * beta;
            let b4 = b2 * b2;
            let b6 = b4 * b2;
            let s = series(beta);
            assert_eq!(s.a, beta * (0.5 - b2 / 24.0 + b4 / 720.0 - b6 / 40320.0));
            assert_eq!(s.b, 1.0 - b2 / 6.0 + b4 / 120.0 - b6 / 5040.0);
            assert_eq!(s.da, 0.5 - b2 / 8.0 + b4 / 144.0 - b6 / 5760.0);
            assert_eq!(
                s.db,
                beta * (-1.0 / 3.0 + b2 / 30.0 - b4 / 840.0 + b6 / 45360.0)
            );
            assert_eq!(
                s.dda,
                beta * (-0.25 + b2 / 36.0 - b4 / 960.0 + b6 / 50400.0)
            );
            assert_eq!(s.ddb, -1.0 / 3.0 + b2 / 10.0 - b4 / 168.0 + b6 / 6480.0);
            let (sin, cos) = beta.sin_cos();
            let (inv, vers) = (1.0 / beta, 1.0 - cos);
            let c = super::closed(inv, sin, cos, vers);
            let (a, b) = (vers * inv, sin * inv);
            let (da, db) = ((sin - a) * inv, (cos - b) * inv);
            assert_eq!([c.a, c.b, c.da, c.db], [a, b, da, db]);
            assert_eq!(c.dda, (cos - 2.0 * da) * inv);
            assert_eq!(c.ddb, (-sin - 2.0 * db) * inv);
        }
    }

    #[test]
    fn parity_allows_negative_bending() {
        let s = series(-0.004);
        let t = series(0.004);
        assert_eq!(s.a, -t.a);
        assert_eq!(s.b, t.b);
        assert_eq!(s.da, t.da);
    }
}
