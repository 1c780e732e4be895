//! Lumped-mass Lagrange dynamics of the constant-curvature robot (docs/model.md §2):
//! M(q) = diag(m₁₁(θ), m₂₂(θ)) + εI, C(q, q̇) from Christoffel symbols, G(q) = ∂U/∂q,
//! all in force-equivalent units (divided by `r_norm`, docs/model.md §3).

use nalgebra::{Matrix2, Vector2};

#[cfg(not(target_arch = "x86_64"))]
use super::lanes::F4;
use super::lanes::Lanes4;
#[cfg(target_arch = "x86_64")]
use super::lanes::{Avx, Sse};
use super::params::{MAX_DISKS, RobotParams};
use super::poly::{ROWS, Simd};
use super::shape::{SERIES_BELOW, ShapeOf, closed_in, series_in, shape_at};
use super::table::{self, DM11, DM22, FIT_LIMIT, G_A, G_DA, G_DB, M11, M22, Table};
use crate::trig::sin_cos;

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

/// Nodes 2k and 2k + 1 in the node kernel's lane order (node 2k of configurations 0 and 1,
/// then node 2k + 1 of both): each coefficient of [`Node`] as [c₂ₖ, c₂ₖ, c₂ₖ₊₁, c₂ₖ₊₁], so a
/// lane's coefficient is one aligned load away. An odd disk count pads with a zero node.
#[derive(Debug, Clone, Copy, Default)]
#[repr(align(32))]
struct NodePair {
    w: [f64; 4],
    dw: [f64; 4],
    p: [f64; 4],
    dp: [f64; 4],
    i_a: [f64; 4],
    i_z: [f64; 4],
    di_a: [f64; 4],
    di_z: [f64; 4],
    g: [f64; 4],
    ms: [f64; 4],
    j: [f64; 4],
    inv_j: [f64; 4],
}

impl NodePair {
    fn new(a: &Node, b: &Node) -> Self {
        let lanes = |f: fn(&Node) -> f64| [f(a), f(a), f(b), f(b)];
        Self {
            w: lanes(|x| x.w),
            dw: lanes(|x| x.dw),
            p: lanes(|x| x.p),
            dp: lanes(|x| x.dp),
            i_a: lanes(|x| x.i_a),
            i_z: lanes(|x| x.i_z),
            di_a: lanes(|x| x.di_a),
            di_z: lanes(|x| x.di_z),
            g: lanes(|x| x.g),
            ms: lanes(|x| x.ms),
            j: lanes(|x| x.j),
            inv_j: lanes(|x| x.inv_j),
        }
    }
}

/// Per-lane choice between two sets of shape functions.
#[inline(always)]
fn blend<V: Lanes4>(mask: V, yes: ShapeOf<V>, no: ShapeOf<V>) -> ShapeOf<V> {
    ShapeOf {
        a: V::select(mask, yes.a, no.a),
        b: V::select(mask, yes.b, no.b),
        da: V::select(mask, yes.da, no.da),
        db: V::select(mask, yes.db, no.db),
        dda: V::select(mask, yes.dda, no.dda),
        ddb: V::select(mask, yes.ddb, no.ddb),
    }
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

    /// C(q, q̇) from the Christoffel symbols of M = diag(m₁(θ), m₂(θ)) (docs/model.md §2).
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
    /// The same nodes for the kernel, ⌈n/2⌉ of them in use.
    pairs: [NodePair; MAX_DISKS / 2],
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
    /// The disk sums fitted in θ (docs/model.md §10), used for |θ| ≤ [`FIT_LIMIT`] unless
    /// `exact`.
    table: Table,
    exact: bool,
    /// The table's register form, chosen once.
    simd: Simd,
}

impl Dynamics {
    /// Builds the lumped model. `mass_factor` scales every mass and inertia (ε too), not K_e:
    /// 1 is the nominal model M₀, C₀, G₀; the default true plant uses 1.2 (docs/model.md §5).
    pub fn new(p: &RobotParams, mass_factor: f64) -> Self {
        let n = (p.disks as usize).clamp(1, MAX_DISKS);
        let radius = 0.5 * p.disk_diameter;
        let disk_area = core::f64::consts::PI * radius * radius;
        let backbone_share = p.backbone_mass() / n as f64;
        let scale = mass_factor / p.r_norm;
        // Filled in place: on a microcontroller's stack, local node arrays copied into the
        // result would cost their size twice over.
        let mut d = Self {
            nodes: [Node::default(); MAX_DISKS],
            pairs: [NodePair::default(); MAX_DISKS / 2],
            n,
            inv_n: 1.0 / n as f64,
            m11_const: 0.0,
            k_e: p.bending_stiffness() / p.r_norm,
            eps: p.epsilon_gen * scale,
            gravity: p.gravity,
            table: Table::default(),
            exact: table::exact(),
            simd: Simd::best(),
        };
        for (j, node) in d.nodes.iter_mut().take(n).enumerate() {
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
        d.m11_const = d.nodes[..n].iter().map(|x| x.i_a * x.frac * x.frac).sum();
        let (nodes, pairs) = (&d.nodes, &mut d.pairs);
        for (k, pair) in pairs.iter_mut().enumerate() {
            // The zero padding node after an odd last disk still gets its j, so β_j is finite.
            let pad = |j: usize| Node {
                j: (j + 1) as f64,
                inv_j: 1.0 / (j + 1) as f64,
                ..Node::default()
            };
            let node = |j: usize| if j < n { nodes[j] } else { pad(j) };
            *pair = NodePair::new(&node(2 * k), &node(2 * k + 1));
        }
        let fitted = Table::fit(|theta| d.accurate_sums(theta));
        d.table = fitted;
        d
    }

    /// M, M′ and G at (θ, φ): from the fitted disk sums, or one pass over the disks where
    /// |θ| > [`FIT_LIMIT`] (docs/model.md §2, §8, §10).
    #[inline]
    pub fn terms(&self, theta: f64, phi: f64) -> Terms {
        self.terms_on(theta, phi, self.simd)
    }

    /// [`Dynamics::terms`] in a chosen register form (all give the same bits).
    #[inline(always)]
    pub(crate) fn terms_on(&self, theta: f64, phi: f64, simd: Simd) -> Terms {
        // NaN fails the comparison and takes the exact path too.
        let tabulated = !self.exact && theta.abs() <= FIT_LIMIT;
        if !tabulated {
            return self.exact_pair_out_of_line([theta, theta], [phi, phi])[0];
        }
        let s = self.table.sums(theta, simd);
        let gz = self.gravity[2];
        let (g_plane, g_perp) = self.gravity_plane(phi);
        Terms {
            m: [s[M11], self.eps + s[M22]],
            dm: [s[DM11], s[DM22]],
            g: [
                self.k_e * theta - (s[G_DA] * g_plane + s[G_DB] * gz),
                -s[G_A] * g_perp,
            ],
        }
    }

    /// [`Dynamics::terms`] at two configurations (the RK4 stages come in pairs).
    #[inline]
    pub fn terms_pair(&self, theta: [f64; 2], phi: [f64; 2]) -> [Terms; 2] {
        if self.exact {
            // Both in one pass of the disk loop, as before the table.
            return self.exact_pair_out_of_line(theta, phi);
        }
        [self.terms(theta[0], phi[0]), self.terms(theta[1], phi[1])]
    }

    /// Gravity's components in the bending plane at φ and across it (g_x cos φ + g_y sin φ,
    /// −g_x sin φ + g_y cos φ); no sin/cos for the upright robot.
    #[inline(always)]
    fn gravity_plane(&self, phi: f64) -> (f64, f64) {
        let [gx, gy, _] = self.gravity;
        if gx == 0.0 && gy == 0.0 {
            (0.0, 0.0)
        } else {
            let (sp, cp) = sin_cos(phi);
            (gx * cp + gy * sp, -gx * sp + gy * cp)
        }
    }

    /// The disk loop kept out of the table's hot path (|θ| > π, or `table::set_exact`), so that
    /// the path stays small enough to inline into the RK4 stages.
    #[cold]
    #[inline(never)]
    fn exact_pair_out_of_line(&self, theta: [f64; 2], phi: [f64; 2]) -> [Terms; 2] {
        self.exact_terms_pair(theta, phi)
    }

    /// M, M′ and G by one pass over the disks, at any θ (docs/model.md §2, §8).
    #[inline]
    pub fn exact_terms(&self, theta: f64, phi: f64) -> Terms {
        // The kernel always evaluates two configurations; the second is spare here.
        self.exact_terms_pair([theta, theta], [phi, phi])[0]
    }

    /// [`Dynamics::exact_terms`] at two configurations in one pass. Each result is bit for bit
    /// what the node loop gives for its configuration alone (`reference_terms` in the tests is
    /// that loop, written out scalar).
    #[inline]
    pub fn exact_terms_pair(&self, theta: [f64; 2], phi: [f64; 2]) -> [Terms; 2] {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx2") {
                // SAFETY: the CPU has AVX2, checked just above; that is all the callee needs.
                return unsafe { self.terms_pair_avx2(theta[0], theta[1], phi[0], phi[1]) };
            }
            self.kernel::<Sse>(theta, phi)
        }
        #[cfg(not(target_arch = "x86_64"))]
        self.kernel::<F4>(theta, phi)
    }

    /// The kernel with its four lanes in one AVX register instead of two SSE2 ones. No FMA
    /// (not enabled, and Rust never contracts a * b + c by itself), so the results are the
    /// portable path's bit for bit.
    ///
    /// The angles come as four scalars, in registers: an array would be stored by the caller
    /// as two f64 and loaded here as one vector, which the CPU cannot forward.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn terms_pair_avx2(&self, theta0: f64, theta1: f64, phi0: f64, phi1: f64) -> [Terms; 2] {
        self.kernel::<Avx>([theta0, theta1], [phi0, phi1])
    }

    /// The node loop of docs/model.md §8 for two configurations. Lanes are (node j of configuration
    /// 0, of configuration 1, node j + 1 of 0, of 1): the per-node formulas run on all four
    /// at once, while the half-angle recurrence and every running sum keep the scalar loop's
    /// order, node after node, so no result changes in the last bit.
    #[inline(always)]
    fn kernel<V: Lanes4>(&self, theta: [f64; 2], phi: [f64; 2]) -> [Terms; 2] {
        let beta1 = [theta[0] * self.inv_n, theta[1] * self.inv_n];
        // |β_j| ≥ |β₁| (j ≥ 1, and rounding is monotone): if β₁ is past the series branch,
        // so is every node, and the loop can skip the test.
        if beta1[0].abs().min(beta1[1].abs()) >= SERIES_BELOW {
            self.node_loop::<V, false>(theta, phi, beta1)
        } else {
            self.node_loop::<V, true>(theta, phi, beta1)
        }
    }

    #[inline(always)]
    fn node_loop<V: Lanes4, const SERIES: bool>(
        &self,
        theta: [f64; 2],
        phi: [f64; 2],
        beta1: [f64; 2],
    ) -> [Terms; 2] {
        let inv_beta1 = [1.0 / beta1[0], 1.0 / beta1[1]];
        // β_j = j β₁. One sin/cos of β₁/2, then rotate the half angle from node to node
        // (error grows like j·ε_mach); sin β = 2 sh ch, vers β = 2 sh² has no cancellation.
        let (sd0, cd0) = sin_cos(0.5 * beta1[0]);
        let (sd1, cd1) = sin_cos(0.5 * beta1[1]);
        let (sd, cd) = (V::half([sd0, sd1]), V::half([cd0, cd1]));
        let rotate = |s: V::Half, c: V::Half| (s * cd + c * sd, c * cd - s * sd);
        let gz = self.gravity[2];
        let plane = [self.gravity_plane(phi[0]), self.gravity_plane(phi[1])];
        let both = |x: [f64; 2]| V::from_array([x[0], x[1], x[0], x[1]]);
        let (b1, ib1) = (both(beta1), both(inv_beta1));
        let g_plane = both([plane[0].0, plane[1].0]);
        let (one, two, g_z) = (V::splat(1.0), V::splat(2.0), V::splat(gz));

        // Running sums [m₁₁, m₂₂, m₁₁′, m₂₂′] per configuration, and [G_θ, Σ m s A] of both.
        let m11 = self.eps + self.m11_const;
        let mut acc = [V::from_array([m11, self.eps, 0.0, 0.0]); 2];
        let mut acc_g = V::from_array([self.k_e * theta[0], 0.0, self.k_e * theta[1], 0.0]);
        let (mut sh, mut ch) = (sd, cd);
        for (k, x) in self.pairs[..self.n.div_ceil(2)].iter().enumerate() {
            let (sh1, ch1) = rotate(sh, ch);
            let (s, c) = (V::concat(sh, sh1), V::concat(ch, ch1));
            (sh, ch) = rotate(sh1, ch1);

            let sin = two * s * c;
            let vers = two * s * s;
            let cos = one - vers;
            let mut f = closed_in(ib1 * V::load(&x.inv_j), sin, cos, vers);
            if SERIES {
                let beta = b1 * V::load(&x.j);
                let near_zero = beta.abs_lt(SERIES_BELOW);
                if V::any(near_zero) {
                    f = blend(near_zero, series_in(beta), f);
                }
            }
            let c_m11 = V::load(&x.w) * (f.da * f.da + f.db * f.db);
            let c_m22 = V::load(&x.p) * f.a * f.a
                + V::load(&x.i_a) * sin * sin
                + V::load(&x.i_z) * vers * vers;
            let c_dm11 = V::load(&x.dw) * (f.da * f.dda + f.db * f.ddb);
            let c_dm22 = V::load(&x.dp) * f.a * f.da
                + V::load(&x.di_a) * sin * cos
                + V::load(&x.di_z) * vers * sin;
            let c_g = V::load(&x.g) * (f.da * g_plane + f.db * g_z);
            let c_ma = V::load(&x.ms) * f.a;

            // Rows: [m₁₁, m₂₂, m₁₁′, m₂₂′] terms of (node j, config 0), (j, 1), (j + 1, 0), …
            let rows = V::transpose(c_m11, c_m22, c_dm11, c_dm22);
            let g_rows = V::interleave(c_g, c_ma);
            acc[0] += rows[0];
            acc[1] += rows[1];
            acc_g -= g_rows[0];
            if 2 * k + 1 < self.n {
                acc[0] += rows[2];
                acc[1] += rows[3];
                acc_g -= g_rows[1];
            }
        }
        let g = acc_g.to_array();
        let terms = |i: usize| {
            let a = acc[i].to_array();
            Terms {
                m: [a[0], a[1]],
                dm: [a[2], a[3]],
                g: [g[2 * i], g[2 * i + 1] * plane[i].1],
            }
        };
        [terms(0), terms(1)]
    }

    /// The table's sums at θ from the power series of the shape functions, accurate to a few
    /// ulp for |β| ≤ π where the closed forms lose digits near β = 0 (lanes of `table`; m₂₂
    /// without ε).
    pub(crate) fn accurate_sums(&self, theta: f64) -> [f64; ROWS] {
        self.series_sums(theta, |x| x)
    }

    /// The same with every term through `t`: |·| gives the scale the sums' rounding (and a
    /// fit's error) is relative to where a sum changes sign.
    fn series_sums(&self, theta: f64, t: impl Fn(f64) -> f64) -> [f64; ROWS] {
        let mut s = [0.0; ROWS];
        s[M11] = self.eps + self.m11_const;
        for node in &self.nodes[..self.n] {
            let x = series_shape(theta * node.frac);
            s[M11] += t(node.w * (x.da * x.da + x.db * x.db));
            s[M22] +=
                t(node.p * x.a * x.a) + t(node.i_a * x.sin * x.sin) + t(node.i_z * x.vers * x.vers);
            s[DM11] += t(node.dw * x.da * x.dda) + t(node.dw * x.db * x.ddb);
            s[DM22] += t(node.dp * x.a * x.da)
                + t(node.di_a * x.sin * (1.0 - x.vers))
                + t(node.di_z * x.vers * x.sin);
            s[G_DA] += t(node.g * x.da);
            s[G_DB] += t(node.g * x.db);
            s[G_A] += t(node.ms * x.a);
        }
        s
    }

    /// Potential energy U(q) = ½ K_e θ² − Σ m_j g·p_j (force-equivalent, J per m of lever arm).
    pub fn potential(&self, theta: f64, phi: f64) -> f64 {
        let (sp, cp) = sin_cos(phi);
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

/// Shape functions with sin β and vers β, summed from their power series (the fit's data).
struct SeriesShape {
    a: f64,
    da: f64,
    dda: f64,
    db: f64,
    ddb: f64,
    sin: f64,
    vers: f64,
}

/// With p_k = β^k / k!: A = Σ ∓p_{k−1}/k, A′ = Σ ∓p_{k−2}/k, A″ = Σ ∓p_{k−3}/k over even k ≥ 2
/// (sign −(−1)^{k/2}), and B, B′, B″ the same over odd k (sign (−1)^{(k−1)/2}). At |β| ≤ π the
/// terms stay below 5 and p_k < 1e-20 from k = 36 on.
fn series_shape(beta: f64) -> SeriesShape {
    let mut p = [0.0; 40];
    p[0] = 1.0;
    for k in 1..p.len() {
        p[k] = p[k - 1] * beta / k as f64;
    }
    let mut x = SeriesShape {
        a: 0.0,
        da: 0.0,
        dda: 0.0,
        db: 0.0,
        ddb: 0.0,
        sin: 0.0,
        vers: 0.0,
    };
    for k in (1..p.len()).rev() {
        let kf = k as f64;
        if k % 2 == 0 {
            let sign = if k % 4 == 0 { -1.0 } else { 1.0 };
            x.vers += sign * p[k];
            x.a += sign * p[k - 1] / kf;
            x.da += sign * p[k - 2] / kf;
            if k >= 4 {
                x.dda += sign * p[k - 3] / kf;
            }
        } else {
            let sign = if k % 4 == 1 { 1.0 } else { -1.0 };
            x.sin += sign * p[k];
            if k >= 3 {
                x.db += sign * p[k - 2] / kf;
                x.ddb += sign * p[k - 3] / kf;
            }
        }
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::shape::{closed, series};

    impl Dynamics {
        /// The node loop as first written: scalar, one node after the other.
        fn reference_terms(&self, theta: f64, phi: f64) -> Terms {
            let beta1 = theta * self.inv_n;
            let inv_beta1 = 1.0 / beta1;
            let (sd, cd) = sin_cos(0.5 * beta1);
            let (mut sh, mut ch) = (sd, cd);
            let gz = self.gravity[2];
            let (g_plane, g_perp) = self.gravity_plane(phi);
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
    }

    fn bits(t: &Terms) -> [u64; 6] {
        [t.m[0], t.m[1], t.dm[0], t.dm[1], t.g[0], t.g[1]].map(f64::to_bits)
    }

    /// θ from the straight robot (both zeros, the series branch, its edge) to large bending.
    fn thetas() -> Vec<f64> {
        let mut v = vec![
            0.0, -0.0, 1e-300, 0.1, -0.1, 0.0999, 0.1001, 7.0, -12.0, 100.0,
        ];
        v.extend((-400..=400).map(|i| i as f64 * 7.3e-3 + 1e-9));
        v
    }

    fn robots() -> Vec<RobotParams> {
        let base = RobotParams::default();
        let mut out = vec![base];
        for disks in [1, 2, 7, 31, 32] {
            out.push(RobotParams { disks, ..base });
        }
        out.push(RobotParams {
            gravity: [3.0, -4.0, -8.0],
            disks: 9,
            ..base
        });
        out
    }

    #[test]
    fn kernel_is_the_scalar_loop_bit_for_bit() {
        for p in robots() {
            let d = Dynamics::new(&p, 1.2);
            let th = thetas();
            for (i, &a) in th.iter().enumerate() {
                let b = th[(i * 7 + 3) % th.len()];
                let (pa, pb) = (0.3 * i as f64, -1.1);
                let [ta, tb] = d.exact_terms_pair([a, b], [pa, pb]);
                assert_eq!(
                    bits(&ta),
                    bits(&d.reference_terms(a, pa)),
                    "{} disks, θ {a}",
                    p.disks
                );
                assert_eq!(
                    bits(&tb),
                    bits(&d.reference_terms(b, pb)),
                    "{} disks, θ {b}",
                    p.disks
                );
                assert_eq!(bits(&d.exact_terms(a, pa)), bits(&ta));
            }
        }
    }

    /// Largest |table − series| / Σ|terms| per sum over θ ∈ [−π, π], and where. A sum of one
    /// disk has isolated zeros (A′(β) = 0 at β ≈ 2.33), where no relative bound exists, so
    /// Σ|terms| is floored at 1 % of its largest value over the range. Every register form of
    /// the table must give the same bits.
    fn table_errors(d: &Dynamics) -> [(f64, f64); ROWS] {
        let mut grid: Vec<f64> = (-3000..=3000)
            .map(|i| i as f64 * FIT_LIMIT / 3000.0)
            .collect();
        grid.extend([
            1e-300, -1e-300, 1e-9, 0.0999, 0.1, 0.1001, 2.3311, FIT_LIMIT,
        ]);
        let scales: Vec<_> = grid.iter().map(|&t| d.series_sums(t, f64::abs)).collect();
        let mut floor = [0.0_f64; ROWS];
        for s in &scales {
            (0..ROWS).for_each(|r| floor[r] = floor[r].max(1e-2 * s[r]));
        }
        let mut worst = [(0.0, 0.0); ROWS];
        for (&theta, scale) in grid.iter().zip(&scales) {
            let got = d.table.sums(theta, Simd::plain());
            for path in Simd::all() {
                let other = d.table.sums(theta, path).map(f64::to_bits);
                assert_eq!(other, got.map(f64::to_bits), "{path:?} at θ {theta}");
            }
            let want = d.accurate_sums(theta);
            for r in 0..7 {
                let err = (got[r] - want[r]).abs() / scale[r].max(floor[r]);
                if err > worst[r].0 {
                    worst[r] = (err, theta);
                }
            }
        }
        worst
    }

    #[test]
    fn table_is_within_1e_12_of_the_disk_sums() {
        for p in robots() {
            for mass in [1.0, 1.2] {
                let d = Dynamics::new(&p, mass);
                for (r, (err, theta)) in table_errors(&d).iter().enumerate() {
                    assert!(
                        *err <= 1e-12,
                        "{} disks, sum {r}: {err:e} at θ {theta}",
                        p.disks
                    );
                }
            }
        }
    }

    #[test]
    fn lane_forms_agree_bit_for_bit() {
        // The plain-array form against whichever the CPU gets, and against SSE2 on x86-64.
        for p in robots() {
            let d = Dynamics::new(&p, 1.0);
            for &a in &thetas() {
                let (th, ph) = ([a, 0.5 * a + 0.01], [0.2, -a]);
                let want = d.kernel::<crate::robot::lanes::F4>(th, ph);
                let got = d.exact_terms_pair(th, ph);
                #[cfg(target_arch = "x86_64")]
                {
                    let sse = d.kernel::<Sse>(th, ph);
                    assert_eq!(want.map(|t| bits(&t)), sse.map(|t| bits(&t)), "SSE2, θ {a}");
                }
                assert_eq!(want.map(|t| bits(&t)), got.map(|t| bits(&t)), "θ {a}");
            }
        }
    }
}
