//! The plant's fixed-step integration schemes (docs/model.md §6). Both hold the input over the
//! communication step (ZOH) and take equal sub-steps of at most `internal_step`.

use serde::{Deserialize, Serialize};

crate::enumeration::declare! {
    /// Scheme of `Plant::step`; the numbers are the FMU's Enumeration items.
    #[derive(Serialize, Deserialize)]
    #[serde(rename_all = "lowercase")]
    pub enum Integrator: "Integrator",
        "The plant's fixed-step scheme inside a communication step (docs/model.md §6)";
    C "CrfIntegrator", "CRF_INTEGRATOR_";
    {
        Rk6 = 1, "RK6", "RK6",
            "Butcher's 7-stage sixth-order Runge-Kutta: 7 evaluations per internal step";
        Rk4 = 2, "RK4", "RK4",
            "Classical fourth-order Runge-Kutta: 4 evaluations per internal step";
    }
}

/// Butcher's (6, 7) tableau (J. C. Butcher, "On Runge–Kutta processes of high order",
/// J. Austral. Math. Soc. 4, 1964): nodes c, rows of A without their zeros, weights b.
/// `tests/core/integrator.rs` measures its sixth order on the plant.
pub mod rk6 {
    pub const C2: f64 = 1.0 / 3.0;
    pub const C3: f64 = 2.0 / 3.0;
    /// c₄ = c₂; c₆ = c₅ = 1/2; c₇ = 1.
    pub const C5: f64 = 0.5;
    pub const A21: f64 = 1.0 / 3.0;
    pub const A32: f64 = 2.0 / 3.0;
    pub const A4: [f64; 3] = [1.0 / 12.0, 1.0 / 3.0, -1.0 / 12.0];
    pub const A5: [f64; 4] = [-1.0 / 16.0, 9.0 / 8.0, -3.0 / 16.0, -3.0 / 8.0];
    /// a₆₁ = 0.
    pub const A6: [f64; 4] = [9.0 / 8.0, -3.0 / 8.0, -3.0 / 4.0, 1.0 / 2.0];
    /// a₇₁ … a₇₄ and a₇₆ (a₇₅ = 0).
    pub const A7: [f64; 5] = [
        9.0 / 44.0,
        -9.0 / 11.0,
        63.0 / 44.0,
        18.0 / 11.0,
        -16.0 / 11.0,
    ];
    /// b₁ = b₇, b₃ = b₄, b₅ = b₆ (b₂ = 0).
    pub const B17: f64 = 11.0 / 120.0;
    pub const B34: f64 = 27.0 / 40.0;
    pub const B56: f64 = -4.0 / 15.0;
}
