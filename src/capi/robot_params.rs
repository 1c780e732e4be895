//! `CrfRobotParams`: the robot model, both the plant's (before its mass factor) and the nominal
//! model a controller uses. Mirrors `crf::robot::RobotParams`.

use crate::robot::RobotParams;
use serde::{Deserialize, Serialize};

/// Physical parameters of the multi-backbone continuum robot (docs/model.md §5). The defaults are the
/// paper scenario's; everything except `length` and `pitch_radius` is an assumption.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CrfRobotParams {
    /// Backbone length L, m (> 0).
    pub length: f64,
    /// Pitch radius r of the secondary backbones, m (>= 0).
    pub pitch_radius: f64,
    /// Lever arm that turns generalised torques into force-equivalent N, m (> 0; 1 gives N·m).
    pub r_norm: f64,
    /// Moving disks (spacers plus end disk), 1 ..= 32.
    pub disks: u32,
    /// Disk diameter, m.
    pub disk_diameter: f64,
    /// Spacer disk thickness, m.
    pub spacer_thickness: f64,
    /// End disk thickness, m.
    pub end_disk_thickness: f64,
    /// Disk material density, kg/m^3.
    pub disk_density: f64,
    /// Tool point mass at the end disk, kg.
    pub tip_mass: f64,
    /// Young's modulus of the backbones, Pa.
    pub youngs_modulus: f64,
    /// Primary backbone diameter, m.
    pub primary_diameter: f64,
    /// Secondary backbone diameter (three of them), m.
    pub secondary_diameter: f64,
    /// Backbone density, kg/m^3.
    pub backbone_density: f64,
    /// Gravity vector in the base frame, m/s^2.
    pub gravity: [f64; 3],
    /// Regularising inertia added to both diagonal entries of M, kg·m^2 (> 0).
    pub epsilon_gen: f64,
}

impl From<&RobotParams> for CrfRobotParams {
    fn from(p: &RobotParams) -> Self {
        Self {
            length: p.length,
            pitch_radius: p.pitch_radius,
            r_norm: p.r_norm,
            disks: p.disks,
            disk_diameter: p.disk_diameter,
            spacer_thickness: p.spacer_thickness,
            end_disk_thickness: p.end_disk_thickness,
            disk_density: p.disk_density,
            tip_mass: p.tip_mass,
            youngs_modulus: p.youngs_modulus,
            primary_diameter: p.primary_diameter,
            secondary_diameter: p.secondary_diameter,
            backbone_density: p.backbone_density,
            gravity: p.gravity,
            epsilon_gen: p.epsilon_gen,
        }
    }
}

impl From<&CrfRobotParams> for RobotParams {
    fn from(p: &CrfRobotParams) -> Self {
        Self {
            length: p.length,
            pitch_radius: p.pitch_radius,
            r_norm: p.r_norm,
            disks: p.disks,
            disk_diameter: p.disk_diameter,
            spacer_thickness: p.spacer_thickness,
            end_disk_thickness: p.end_disk_thickness,
            disk_density: p.disk_density,
            tip_mass: p.tip_mass,
            youngs_modulus: p.youngs_modulus,
            primary_diameter: p.primary_diameter,
            secondary_diameter: p.secondary_diameter,
            backbone_density: p.backbone_density,
            gravity: p.gravity,
            epsilon_gen: p.epsilon_gen,
        }
    }
}
