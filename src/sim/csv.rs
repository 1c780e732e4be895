//! CSV of every signal at every sample (`crf simulate --out`); column names are the FMUs'
//! output names, whose units and descriptions the variable tables give, except the few in
//! [`NOT_FMU_OUTPUTS`].

use std::io::{self, Write};

use super::campaign::report::Column;
use super::runner::Row;

/// The columns that are no output of either FMU, with their unit and meaning.
pub const NOT_FMU_OUTPUTS: [Column; 3] = [
    Column {
        name: "time",
        unit: "s",
        description: "Sample time t_k = k T",
    },
    Column {
        name: "theta_d_dot",
        unit: "rad/s",
        description: "Desired theta rate, d theta_d / dt",
    },
    Column {
        name: "phi_d_dot",
        unit: "rad/s",
        description: "Desired phi rate, d phi_d / dt",
    },
];

pub const COLUMNS: &[&str] = &[
    "time",
    "theta",
    "phi",
    "theta_dot",
    "phi_dot",
    "theta_d",
    "phi_d",
    "theta_d_dot",
    "phi_d_dot",
    "e1_1",
    "e1_2",
    "k_b1",
    "k_b2",
    "k_c1",
    "k_c2",
    "mu1",
    "mu2",
    "eta1_1",
    "eta1_2",
    "e2_1",
    "e2_2",
    "fat1",
    "fat2",
    "delta_hat1",
    "delta_hat2",
    "s1",
    "s2",
    "fuzzy1",
    "fuzzy2",
    "u_F1",
    "u_F2",
    "bound_ok",
    "u1",
    "u2",
    "d1",
    "d2",
    "xi1",
    "xi2",
];

/// Signals per sample: the length of a CSV line and of a row of `crf_simulate`.
pub const N_COLUMNS: usize = COLUMNS.len();

pub fn write_header(w: &mut impl Write) -> io::Result<()> {
    writeln!(w, "{}", COLUMNS.join(","))
}

/// The sample's signals in the order of [`COLUMNS`] (`bound_ok` as 0 or 1).
pub fn values(r: &Row) -> [f64; N_COLUMNS] {
    let c = &r.control;
    let p = &r.plant;
    [
        r.t,
        r.q[0],
        r.q[1],
        r.q_dot[0],
        r.q_dot[1],
        c.q_d[0],
        c.q_d[1],
        c.q_d_dot[0],
        c.q_d_dot[1],
        c.e1[0],
        c.e1[1],
        c.k_b[0],
        c.k_b[1],
        c.k_c[0],
        c.k_c[1],
        c.mu[0],
        c.mu[1],
        c.eta1[0],
        c.eta1[1],
        c.e2[0],
        c.e2[1],
        c.w_hat_phi[0],
        c.w_hat_phi[1],
        c.delta_hat[0],
        c.delta_hat[1],
        c.s[0],
        c.s[1],
        c.fuzzy[0],
        c.fuzzy[1],
        c.u_f[0],
        c.u_f[1],
        f64::from(u8::from(c.bound_ok)),
        p.u[0],
        p.u[1],
        p.d[0],
        p.d[1],
        p.xi[0],
        p.xi[1],
    ]
}

/// Shortest round-trip formatting, so a reader gets the exact f64 back.
pub fn write_row(w: &mut impl Write, r: &Row) -> io::Result<()> {
    for (i, x) in values(r).iter().enumerate() {
        if i > 0 {
            w.write_all(b",")?;
        }
        write!(w, "{x}")?;
    }
    w.write_all(b"\n")
}
