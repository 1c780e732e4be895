//! Physical parameters of the multi-backbone continuum robot (docs/model.md §5).
//!
//! Everything except `length` and `pitch_radius` is an assumption of ours: the paper prints no
//! masses or stiffnesses. The same struct describes the "true" plant (scaled by a mass factor) and
//! the nominal model a controller uses.

#[cfg(not(feature = "std"))]
use crate::math::Real;
use serde::{Deserialize, Serialize};

use crate::params::{self, ParamResult, fail, path};

/// Largest number of lumped disks; the dynamics keep their nodes in a fixed array (no heap).
pub const MAX_DISKS: usize = 32;

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RobotParams {
    /// Backbone length L, m (paper).
    pub length: f64,
    /// Pitch radius r of the secondary backbones, m (paper).
    pub pitch_radius: f64,
    /// Lever arm that turns generalised torques into force-equivalent N (docs/model.md §3), m.
    /// 1 gives the N·m form.
    pub r_norm: f64,
    /// Moving disks, equally spaced: spacers plus the end disk.
    pub disks: u32,
    /// Disk diameter, m.
    pub disk_diameter: f64,
    /// Spacer disk thickness, m.
    pub spacer_thickness: f64,
    /// End disk thickness, m.
    pub end_disk_thickness: f64,
    /// Disk material density (Al 6061), kg/m³.
    pub disk_density: f64,
    /// Tool / end-effector point mass at the end disk, kg.
    pub tip_mass: f64,
    /// Young's modulus of the NiTi backbones, Pa.
    pub youngs_modulus: f64,
    /// Primary backbone diameter, m.
    pub primary_diameter: f64,
    /// Secondary backbone diameter (three of them), m.
    pub secondary_diameter: f64,
    /// Backbone density (NiTi), kg/m³.
    pub backbone_density: f64,
    /// Gravity vector in the base frame, m/s² (default: robot upright).
    pub gravity: [f64; 3],
    /// Regularising inertia added to both diagonal entries of M (docs/model.md §4), kg·m².
    pub epsilon_gen: f64,
}

impl RobotParams {
    /// The defaults as a constant, which the FMU variable tables read their start values from.
    pub const DEFAULT: Self = Self {
        length: 0.210,
        pitch_radius: 0.005,
        r_norm: 0.005,
        disks: 10,
        disk_diameter: 0.016,
        spacer_thickness: 0.003,
        end_disk_thickness: 0.005,
        disk_density: 2700.0,
        tip_mass: 0.020,
        youngs_modulus: 60e9,
        primary_diameter: 1.0e-3,
        secondary_diameter: 0.8e-3,
        backbone_density: 6450.0,
        gravity: [0.0, 0.0, -9.81],
        epsilon_gen: 1e-4,
    };
}

impl Default for RobotParams {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl RobotParams {
    /// Bending stiffness K_e = E (I_p + 3 I_s) / L in N·m/rad (generalised, before `r_norm`).
    pub fn bending_stiffness(&self) -> f64 {
        let second_moment = |d: f64| core::f64::consts::PI * d.powi(4) / 64.0;
        self.youngs_modulus
            * (second_moment(self.primary_diameter) + 3.0 * second_moment(self.secondary_diameter))
            / self.length
    }

    /// Mass of the four backbones, kg; lumped equally onto the moving disks.
    pub fn backbone_mass(&self) -> f64 {
        let area = |d: f64| core::f64::consts::PI * d * d / 4.0;
        self.backbone_density
            * self.length
            * (area(self.primary_diameter) + 3.0 * area(self.secondary_diameter))
    }

    pub fn validate(&self, prefix: &str) -> ParamResult {
        params::positive(prefix, "length", self.length)?;
        params::non_negative(prefix, "pitch_radius", self.pitch_radius)?;
        params::positive(prefix, "r_norm", self.r_norm)?;
        if self.disks == 0 || self.disks as usize > MAX_DISKS {
            return Err(fail(
                path(prefix, "disks"),
                self.disks,
                format_args!("must be between 1 and {MAX_DISKS}"),
            ));
        }
        params::non_negative(prefix, "disk_diameter", self.disk_diameter)?;
        params::non_negative(prefix, "spacer_thickness", self.spacer_thickness)?;
        params::non_negative(prefix, "end_disk_thickness", self.end_disk_thickness)?;
        params::non_negative(prefix, "disk_density", self.disk_density)?;
        params::non_negative(prefix, "tip_mass", self.tip_mass)?;
        params::non_negative(prefix, "youngs_modulus", self.youngs_modulus)?;
        params::non_negative(prefix, "primary_diameter", self.primary_diameter)?;
        params::non_negative(prefix, "secondary_diameter", self.secondary_diameter)?;
        params::non_negative(prefix, "backbone_density", self.backbone_density)?;
        params::each(prefix, "gravity", &self.gravity, params::finite)?;
        // Property 2 needs λ_min(M) > 0, which only ε guarantees at θ = 0 (docs/model.md §4).
        params::positive(prefix, "epsilon_gen", self.epsilon_gen)
    }
}
