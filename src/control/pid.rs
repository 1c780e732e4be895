//! PID baseline (docs/equations.md §11): u_F = −K_p e − K_d ė − K_i ∫e, rectangle-rule integral, no model
//! compensation. Output saturation and anti-windup (conditional integration) are options, off by
//! default as in the paper.

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

#[cfg(feature = "std")]
use super::finite;
use super::funnel::FunnelParams;
use super::reference::RefPoint;
use super::{Controller, Counters, NotSampled, Signals, count, report_funnel};
use crate::params::{self, ParamResult};
#[cfg(feature = "std")]
use crate::snapshot::{Reader, Snapshot, SnapshotError, Writer};

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PidParams {
    /// N/rad
    pub kp: [f64; 2],
    /// N/(rad·s)
    pub ki: [f64; 2],
    /// N·s/rad
    pub kd: [f64; 2],
    /// Clamp |u_Fᵢ| to `limit`.
    pub saturate: bool,
    /// N
    pub limit: [f64; 2],
    /// Freeze the integral while saturated and the error would drive further into saturation.
    pub anti_windup: bool,
}

impl PidParams {
    /// The defaults as a constant, which the FMU variable tables read their start values from.
    pub const DEFAULT: Self = Self {
        kp: [10.0, 10.0],
        ki: [8.0, 8.0],
        kd: [20.0, 20.0],
        saturate: false,
        limit: [50.0, 50.0],
        anti_windup: false,
    };
}

impl Default for PidParams {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl PidParams {
    pub fn validate(&self, prefix: &str) -> ParamResult {
        params::each(prefix, "kp", &self.kp, params::non_negative)?;
        params::each(prefix, "ki", &self.ki, params::non_negative)?;
        params::each(prefix, "kd", &self.kd, params::non_negative)?;
        params::each(prefix, "limit", &self.limit, params::positive)
    }
}

#[derive(Debug, Clone, Copy)]
struct Sample {
    e: Vector2<f64>,
    /// Integration frozen on this joint (anti-windup).
    hold: [bool; 2],
}

#[derive(Debug, Clone)]
pub struct Pid {
    p: PidParams,
    bounds: FunnelParams,
    /// ∫₀ᵗ e dϑ over the committed samples.
    integral: Vector2<f64>,
    last: Option<Sample>,
    signals: Signals,
    counters: Counters,
}

impl Pid {
    pub fn new(p: &PidParams, bounds: &FunnelParams) -> Self {
        Self {
            p: *p,
            bounds: *bounds,
            integral: Vector2::zeros(),
            last: None,
            signals: Signals::default(),
            counters: Counters::default(),
        }
    }
}

impl Controller for Pid {
    fn sample(
        &mut self,
        t: f64,
        q: &Vector2<f64>,
        q_dot: &Vector2<f64>,
        r: &RefPoint,
    ) -> Vector2<f64> {
        let p = &self.p;
        let e = q - r.q;
        let e_dot = q_dot - r.q_dot;
        let mut u = Vector2::zeros();
        let mut hold = [false; 2];
        for i in 0..2 {
            let raw = -p.kp[i] * e[i] - p.kd[i] * e_dot[i] - p.ki[i] * self.integral[i];
            u[i] = raw;
            if p.saturate && raw.abs() > p.limit[i] {
                u[i] = raw.signum() * p.limit[i];
                // Integrating e changes u at the rate −K_i e: hold it if that deepens saturation.
                hold[i] = p.anti_windup && (-p.ki[i] * e[i]) * raw.signum() > 0.0;
            }
        }
        let s = &mut self.signals;
        let f = self.bounds.at(t);
        report_funnel(s, &f, &e);
        s.t = t;
        s.q_d = r.q;
        s.q_d_dot = r.q_dot;
        s.eta1 = r.q_dot;
        s.e2 = e_dot;
        s.u_f = u;
        self.last = Some(Sample { e, hold });
        u
    }

    fn advance(&mut self, h: f64) -> Result<(), NotSampled> {
        let smp = self.last.take().ok_or(NotSampled)?;
        for i in 0..2 {
            if !smp.hold[i] {
                self.integral[i] += smp.e[i] * h;
            }
        }
        count(&mut self.counters, &self.signals, false);
        Ok(())
    }

    fn signals(&self) -> &Signals {
        &self.signals
    }

    fn counters(&self) -> &Counters {
        &self.counters
    }

    fn reset(&mut self) {
        self.integral = Vector2::zeros();
        self.last = None;
        self.signals = Signals::default();
        self.counters = Counters::default();
    }
}

#[cfg(feature = "std")]
impl Snapshot for Pid {
    fn save(&self, w: &mut Writer) {
        w.f64s(self.integral.as_slice());
        self.counters.save(w);
    }

    fn load(&mut self, r: &mut Reader<'_>) -> Result<(), SnapshotError> {
        r.f64s(self.integral.as_mut_slice())?;
        finite(self.integral.iter())?;
        self.counters = Counters::load(r)?;
        self.last = None;
        Ok(())
    }
}
