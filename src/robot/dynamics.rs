//! Lumped-mass Lagrange dynamics of the constant-curvature robot (model.md §2):
//! M(q) = diag(m₁₁(θ), m₂₂(θ)) + εI, C(q, q̇) from Christoffel symbols, G(q) = ∂U/∂q,
//! all in force-equivalent units (divided by `r_norm`, model.md §3).

use nalgebra::{Matrix2, Vector2};

use super::params::{MAX_DISKS, RobotParams};
use super::shape::{SERIES_BELOW, closed, series, shape_at, sin_cos};

/// One lumped disk at arc length s_j = j L / n, as the coefficients its terms need
/// (m_j point mass: disk + backbone share + tool on the end disk; I_a, I_z disk inertias).
#[derive(Debug, Clone, Copy, Default)]
struct Node {
    /// m s⁴/L², of m₁₁ (A′² + B′²).
    w: f64,
    /// 2 (s/L) m s⁴/L², of dm₁₁/dθ.
    dw: f64,
    /// m s², of m₂₂ A².
    p: f64,
    /// 2 (s/L) m s², of dm₂₂/dθ.
    dp: f64,
    i_a: f64,
    i_z: f64,
    /// 2 (s/L) I_a and 2 (s/L) I_z.
    di_a: f64,
    di_z: f64,
    /// m s (s/L), of G_θ; m s, of G_φ and U.
    g: f64,
    ms: f64,
    /// j and 1/j, so that 1/β_j = (1/β₁)/j needs no division.
    j: f64,
    inv_j: f64,
    /// s/L.
    frac: f64,
}

/// M, M′ and G at one configuration; M and G depend on θ and φ only.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Terms {
    /// Diagonal of M (ε included), force-equivalent kg·m.
    pub m: [f64; 2],
    /// dm₁₁/dθ, dm₂₂/dθ.
    pub dm: [f64; 2],
    /// Gravity and elastic force G(q), N.
    pub g: [f64; 2],
}

impl Terms {
    pub fn mass(&self) -> Matrix2<f64> {
        Matrix2::new(self.m[0], 0.0, 0.0, self.m[1])
    }

    /// C(q, q̇) from the Christoffel symbols of M = diag(m₁(θ), m₂(θ)) (model.md §2).
    pub fn coriolis(&self, q_dot: &Vector2<f64>) -> Matrix2<f64> {
        let (td, pd) = (q_dot[0], q_dot[1]);
        let (d1, d2) = (self.dm[0], self.dm[1]);
        Matrix2::new(0.5 * d1 * td, -0.5 * d2 * pd, 0.5 * d2 * pd, 0.5 * d2 * td)
    }

    /// C(q, q̇) q̇ without forming the matrix.
    #[inline(always)]
    pub fn coriolis_times(&self, q_dot: &Vector2<f64>, v: &Vector2<f64>) -> Vector2<f64> {
        let (td, pd) = (q_dot[0], q_dot[1]);
        let (d1, d2) = (self.dm[0], self.dm[1]);
        Vector2::new(
            0.5 * d1 * td * v[0] - 0.5 * d2 * pd * v[1],
            0.5 * d2 * pd * v[0] + 0.5 * d2 * td * v[1],
        )
    }

    pub fn gravity(&self) -> Vector2<f64> {
        Vector2::new(self.g[0], self.g[1])
    }

    /// M⁻¹ v for the diagonal M.
    #[inline(always)]
    pub fn solve(&self, v: &Vector2<f64>) -> Vector2<f64> {
        Vector2::new(v[0] / self.m[0], v[1] / self.m[1])
    }
}

/// The robot's dynamics for one parameter set and mass factor; precomputed once, no heap.
#[derive(Debug, Clone)]
pub struct Dynamics {
    nodes: [Node; MAX_DISKS],
    n: usize,
    /// θ per node step: β_j = j · θ / n.
    inv_n: f64,
    /// Σ I_a (s/L)², the constant part of m₁₁.
    m11_const: f64,
    /// Bending stiffness K_e (force-equivalent), N/rad.
    k_e: f64,
    /// Regularising inertia ε (force-equivalent), kg·m.
    eps: f64,
    gravity: [f64; 3],
}

impl Dynamics {
    /// Builds the lumped model. `mass_factor` scales every mass and inertia (ε too), not K_e:
    /// 1 is the nominal model M₀, C₀, G₀; the default true plant uses 1.2 (model.md §5).
    pub fn new(p: &RobotParams, mass_factor: f64) -> Self {
        let n = (p.disks as usize).clamp(1, MAX_DISKS);
        let radius = 0.5 * p.disk_diameter;
        let disk_area = std::f64::consts::PI * radius * radius;
        let backbone_share = p.backbone_mass() / n as f64;
        let scale = mass_factor / p.r_norm;
        let mut nodes = [Node::default(); MAX_DISKS];
        for (j, node) in nodes.iter_mut().take(n).enumerate() {
            let end = j + 1 == n;
            let thickness = if end {
                p.end_disk_thickness
            } else {
                p.spacer_thickness
            };
            let m_disk = p.disk_density * disk_area * thickness;
            let tip = if end { p.tip_mass } else { 0.0 };
            let frac = (j + 1) as f64 / n as f64;
            let m = (m_disk + backbone_share + tip) * scale;
            let s = frac * p.length;
            let i_a = m_disk * (3.0 * radius * radius + thickness * thickness) / 12.0 * scale;
            let i_z = m_disk * radius * radius / 2.0 * scale;
            let w = m * s * s * frac * frac;
            *node = Node {
                w,
                dw: 2.0 * frac * w,
                p: m * s * s,
                dp: 2.0 * frac * m * s * s,
                i_a,
                i_z,
                di_a: 2.0 * frac * i_a,
                di_z: 2.0 * frac * i_z,
                g: m * s * frac,
                ms: m * s,
                j: (j + 1) as f64,
                inv_j: 1.0 / (j + 1) as f64,
                frac,
            };
        }
        let m11_const = nodes[..n].iter().map(|x| x.i_a * x.frac * x.frac).sum();
        Self {
            nodes,
            n,
            inv_n: 1.0 / n as f64,
            m11_const,
            k_e: p.bending_stiffness() / p.r_norm,
            eps: p.epsilon_gen * scale,
            gravity: p.gravity,
        }
    }

    /// M, M′ and G at (θ, φ): one pass over the disks (model.md §2, §8).
    #[inline]
    pub fn terms(&self, theta: f64, phi: f64) -> Terms {
        // β_j = j β₁. One sin/cos of β₁/2, then rotate the half angle from node to node
        // (error grows like j·ε_mach); sin β = 2 sh ch, vers β = 2 sh² has no cancellation.
        let beta1 = theta * self.inv_n;
        let inv_beta1 = 1.0 / beta1;
        let (sd, cd) = sin_cos(0.5 * beta1);
        let (mut sh, mut ch) = (sd, cd);
        let [gx, gy, gz] = self.gravity;
        let (g_plane, g_perp) = if gx == 0.0 && gy == 0.0 {
            (0.0, 0.0)
        } else {
            let (sp, cp) = phi.sin_cos();
            (gx * cp + gy * sp, -gx * sp + gy * cp)
        };

        let (mut m11, mut m22) = (self.eps + self.m11_const, self.eps);
        let (mut dm11, mut dm22) = (0.0, 0.0);
        let (mut g_theta, mut g_phi) = (self.k_e * theta, 0.0);
        for node in &self.nodes[..self.n] {
            let beta = beta1 * node.j;
            let sin = 2.0 * sh * ch;
            let vers = 2.0 * sh * sh;
            let cos = 1.0 - vers;
            let x = if beta.abs() < SERIES_BELOW {
                series(beta)
            } else {
                closed(inv_beta1 * node.inv_j, sin, cos, vers)
            };
            m11 += node.w * (x.da * x.da + x.db * x.db);
            m22 += node.p * x.a * x.a + node.i_a * sin * sin + node.i_z * vers * vers;
            dm11 += node.dw * (x.da * x.dda + x.db * x.ddb);
            dm22 += node.dp * x.a * x.da + node.di_a * sin * cos + node.di_z * vers * sin;
            g_theta -= node.g * (x.da * g_plane + x.db * gz);
            g_phi -= node.ms * x.a;
            (sh, ch) = (sh * cd + ch * sd, ch * cd - sh * sd);
        }
        Terms {
            m: [m11, m22],
            dm: [dm11, dm22],
            g: [g_theta, g_phi * g_perp],
        }
    }

    /// Potential energy U(q) = ½ K_e θ² − Σ m_j g·p_j (force-equivalent, J per m of lever arm).
    pub fn potential(&self, theta: f64, phi: f64) -> f64 {
        let (sp, cp) = phi.sin_cos();
        let [gx, gy, gz] = self.gravity;
        let mut u = 0.5 * self.k_e * theta * theta;
        for node in &self.nodes[..self.n] {
            let x = shape_at(theta * node.frac);
            // m g·p with p = s [A cos φ, A sin φ, B]
            u -= node.ms * (x.a * (gx * cp + gy * sp) + x.b * gz);
        }
        u
    }

    /// Kinetic plus potential energy, relative to the straight robot at rest.
    pub fn energy(&self, q: &Vector2<f64>, q_dot: &Vector2<f64>) -> f64 {
        let t = self.terms(q[0], q[1]);
        0.5 * q_dot.dot(&(t.mass() * q_dot)) + self.potential(q[0], q[1]) - self.potential(0.0, 0.0)
    }

    /// Linear stiffness of θ at the straight configuration (elastic minus gravity), N/rad.
    pub fn stiffness_at_straight(&self) -> f64 {
        let h = 1e-6;
        (self.terms(h, 0.0).g[0] - self.terms(-h, 0.0).g[0]) / (2.0 * h)
    }

    pub fn epsilon(&self) -> f64 {
        self.eps
    }
}
