//! Locating the first constraint crossing of the continuation (docs/model.md sections
//! 2.7 and 5.2): the step cap the margins predict, the probe that sets it before the
//! first step, the cheap trials that bracket a crossing without new evaluations, and
//! the Illinois bracket shared with the exact search.

use super::Grasp;
use super::constraints::{ConstraintKind, Constraints};
use super::dopri::{Stages, dense_state, pull_back, sync_contacts};
use super::evaluate::{Evaluation, PathBuffers, apply, residual_at, respond_geometric};
use crate::error::Result;
/// The constraints' margins (into `cons.margin`) at the state `s` into the crossed step,
/// from the continuous extension corrected onto (M5) with the last evaluation's
/// stiffness and M, with the contact frames and components of the corrected state
/// computed exactly but no new evaluation: exact (to the correction's second order)
/// for the margins that read only the forces, the frames and q ([`follows_state`]),
/// stale for the others (the effort's J, the stability's K_O and M). `p.y_next`
/// receives the corrected state.
#[allow(clippy::too_many_arguments)]
pub(super) fn cheap_trial(
    grasp: &Grasp,
    eval: &mut Evaluation,
    p: &mut PathBuffers,
    cons: &mut Constraints,
    s: f64,
    h: f64,
    f_scale: f64,
    frozen: bool,
) -> Result<()> {
    let alpha = dense_state(p, s, h);
    let r = residual_at(grasp, eval, &p.y_star);
    respond_geometric(grasp, eval, &r, &mut p.c2)?;
    apply(&p.y_star, &p.c2, 1.0, alpha, &mut p.y_next);
    sync_contacts(grasp, eval, &p.y_next, frozen);
    cons.evaluate(grasp, eval, &p.y_next.q, f_scale);
    Ok(())
}

/// Whether a constraint's margin reads only the contact forces, their frames and q (so
/// that [`cheap_trial`] gives it exactly).
pub(super) fn follows_state(kind: ConstraintKind) -> bool {
    matches!(
        kind,
        ConstraintKind::Contact
            | ConstraintKind::Friction
            | ConstraintKind::Energy
            | ConstraintKind::Stress
            | ConstraintKind::JointLimit
    )
}

/// Illinois regula falsi on the bracket [lo, hi] of a crossing (alpha's units, from the
/// crossed step's start), following the margin `kb`, whose values at the ends are
/// `g_lo` > 0 > `g_hi` (halved at an end kept twice in a row, so that the bracket
/// shrinks from both sides).
pub(super) struct Illinois {
    pub(super) lo: f64,
    pub(super) hi: f64,
    pub(super) g_lo: f64,
    pub(super) g_hi: f64,
    pub(super) side: i8,
    pub(super) kb: usize,
}

impl Illinois {
    pub(super) fn new(hi: f64, kb: usize, m_lo: &[f64], m_hi: &[f64]) -> Self {
        Illinois {
            lo: 0.0,
            hi,
            g_lo: m_lo[kb],
            g_hi: m_hi[kb],
            side: 0,
            kb,
        }
    }

    /// The regula falsi point on the followed margin; if that falls outside (lo, hi),
    /// the midpoint, or, when the feasible end's margin is exactly 0 inside the step
    /// (the crossing is there, and halving would approach it one bit at a time),
    /// `width / 2` (the bracket's target width) above the feasible end. (At the step's
    /// start, halving it is: a margin at 0 there may be one that does not fall, and the
    /// halving finds the one that does.)
    pub(super) fn point(&self, width: f64) -> f64 {
        let s = self.lo + (self.hi - self.lo) * self.g_lo / (self.g_lo - self.g_hi);
        if s > self.lo && s < self.hi {
            s
        } else if self.g_lo == 0.0 && self.lo > 0.0 && self.lo + 0.5 * width < self.hi {
            self.lo + 0.5 * width
        } else {
            0.5 * (self.lo + self.hi)
        }
    }

    /// A feasible trial at `s` with the margins `m`: the new feasible end.
    pub(super) fn feasible(&mut self, s: f64, m: &[f64]) {
        self.lo = s;
        self.g_lo = m[self.kb];
        if self.side == 1 {
            self.g_hi *= 0.5;
        }
        self.side = 1;
    }

    /// An infeasible trial at `s` with the margins `m`, those of the feasible end being
    /// `m_lo`. If the followed margin holds at `s`, another constraint crossed first:
    /// the search follows `first` (its index) from then on.
    pub(super) fn infeasible(&mut self, s: f64, m: &[f64], m_lo: &[f64], first: usize) {
        self.hi = s;
        if m[self.kb] >= 0.0 {
            self.kb = first;
            self.g_lo = m_lo[self.kb];
            self.side = 0;
        } else if self.side == -1 {
            self.g_lo *= 0.5;
        } else {
            self.side = -1;
        }
        self.g_hi = m[self.kb];
    }
}

/// Trials of [`cheap_bracket`] before it gives up (the exact search then starts from
/// the whole step).
pub(super) const CHEAP_TRIALS: usize = 60;

/// The crossing of the crossed step of size `h` bracketed on [`cheap_trial`]s to `width`
/// (alpha's units) by Illinois regula falsi, following the margin `kb` (of a kind that
/// [`follows_state`]) from its values `m_lo` at the step's start and `m_hi` at its end,
/// switching to another such margin that turns out to cross first. Only the margins
/// that follow the state judge a trial. Returns the bracket's ends (its feasible end
/// inside the step) and the margin followed, with the margins at the infeasible end in
/// `hi_margins` (and at the feasible one in `lo_margins`); `None` when the bracket does
/// not close (it then leaves no trace but the scratch buffers).
#[allow(clippy::too_many_arguments)]
pub(super) fn cheap_bracket(
    grasp: &Grasp,
    eval: &mut Evaluation,
    p: &mut PathBuffers,
    cons: &mut Constraints,
    kb: usize,
    h: f64,
    width: f64,
    f_scale: f64,
    frozen: bool,
    lo_margins: &mut [f64],
    hi_margins: &mut [f64],
) -> Result<Option<(f64, f64, usize)>> {
    let mut il = Illinois::new(h, kb, lo_margins, hi_margins);
    // The followed margin at the trial before the bracket's ends, for inverse quadratic
    // interpolation (`None` until there is one, or after the margin followed changed).
    let mut third: Option<(f64, f64)> = None;
    for _ in 0..CHEAP_TRIALS {
        if il.hi - il.lo <= width {
            return Ok((il.lo > 0.0).then_some((il.lo, il.hi, il.kb)));
        }
        let (lo, hi, g_lo, g_hi) = (il.lo, il.hi, lo_margins[il.kb], hi_margins[il.kb]);
        let s = third
            .and_then(|(s3, g3)| inverse_quadratic(lo, g_lo, hi, g_hi, s3, g3))
            .unwrap_or_else(|| il.point(width));
        let kb_before = il.kb;
        cheap_trial(grasp, eval, p, cons, s, h, f_scale, frozen)?;
        let mut worst: Option<(usize, f64)> = None;
        for (k, (id, &m)) in cons.ids.iter().zip(&cons.margin).enumerate() {
            if follows_state(id.kind) && worst.is_none_or(|w| m < w.1) {
                worst = Some((k, m));
            }
        }
        let Some((kw, mw)) = worst else {
            return Ok(None);
        };
        if mw >= 0.0 {
            third = Some((lo, g_lo));
            lo_margins.copy_from_slice(&cons.margin);
            il.feasible(s, lo_margins);
        } else {
            third = Some((hi, g_hi));
            hi_margins.copy_from_slice(&cons.margin);
            il.infeasible(s, hi_margins, lo_margins, kw);
        }
        if il.kb != kb_before {
            third = None;
        }
    }
    Ok(None)
}

/// The zero of the quadratic in g through (g_lo, lo), (g_hi, hi), (g3, s3) (inverse
/// quadratic interpolation, as in Brent's method: on a smooth margin it converges at
/// order 1.8 where regula falsi's Illinois variant has 1.44), if the three margins are
/// distinct and the zero lies strictly inside the bracket (lo, hi); `None` otherwise.
fn inverse_quadratic(lo: f64, g_lo: f64, hi: f64, g_hi: f64, s3: f64, g3: f64) -> Option<f64> {
    let (d12, d13, d23) = (g_lo - g_hi, g_lo - g3, g_hi - g3);
    if d12 == 0.0 || d13 == 0.0 || d23 == 0.0 {
        return None;
    }
    let s = lo * g_hi * g3 / (d12 * d13) - hi * g_lo * g3 / (d12 * d23)
        + s3 * g_lo * g_hi / (d13 * d23);
    (s > lo && s < hi).then_some(s)
}

/// Once the crossing's bracket is closed (width <= `alpha_tolerance`), one more trial at
/// this fraction of the width below the crossing estimated by the secant of the followed
/// margin. The feasible end may otherwise lie anywhere in the bracket, depending on the
/// side the trials happened to fall: alpha_max would jump by up to the width for a tiny
/// change of the grasp, and at the default 1e-6 the width alone would exceed the 5e-7
/// accuracy kept on alpha_max (tests/accuracy_tight.rs). On a bracket this narrow the
/// secant's error is far below the offset, so the trial is feasible and alpha_max lies
/// within about 1e-3 alpha_tolerance of the crossing.
pub(super) const POLISH: f64 = 1e-3;

/// The narrowest bracket worth closing on a step that ends at `alpha_end`: 1000 ulps
/// of alpha there (the precedent of `min_ik_tolerance`). The trial states are the
/// step's start plus increments in s, so below the round-off of the step's own scale
/// their margins are noise; a crossing near alpha = 0 (a constraint on its bound from
/// the start, where the relative `alpha_tolerance` asks for nothing) would otherwise be
/// halved towards it for the whole trial budget and land wherever the noise first
/// reads feasible.
pub(super) fn bracket_floor(alpha_end: f64) -> f64 {
    (1e3 * f64::EPSILON * alpha_end).max(f64::MIN_POSITIVE)
}

/// How far past a predicted crossing a step is allowed to reach, relative to the
/// distance to it: the crossing then lies in the last tenth of the step, where its
/// dense output is nearly as accurate as its end.
pub(super) const OVERSHOOT: f64 = 0.1;

/// A crossing step no longer than this fraction of the step that its error estimate
/// allows has a dense output well within the step tolerance (the error scales as h^5:
/// 0.5^5 of the step's, whose estimate is below the tolerance).
pub(super) const DENSE_TRUSTED: f64 = 0.5;

/// The error of a step's dense output at the fraction `theta` of the step, estimated
/// from the step's error estimate `err` (M8): 16 theta^2 (1 - theta)^2 err. The
/// continuous extension (M8a) meets the step's ends in value and slope, so its own
/// error vanishes to second order at both ends, as an interpolant's with those
/// conditions does; the factor is 1 at mid-step. Its size there relative to `err` is
/// not known, so [`DENSE_BUDGET`] is set by measurement.
pub(super) fn dense_error(theta: f64, err: f64) -> f64 {
    16.0 * theta * theta * (1.0 - theta) * (1.0 - theta) * err
}

/// A crossing step is retaken to just past the crossing when [`dense_error`] at the
/// crossing exceeds this fraction of the step tolerance. Over the planner's candidates
/// of six example plans (the third table of `cargo bench --bench steps`), 0.05 brings
/// every friction crossing within 5e-7 of the tight reference (four of 8,619 paths were
/// at 5.2e-7 to 9.0e-7, crossing at 0.88 of steps at 0.74 to 0.83 of the tolerance), at
/// 0 to 6 % more evaluations per set; 0.02 gives the same accuracy at up to 8 %.
pub(super) const DENSE_BUDGET: f64 = 0.05;

/// A crossing at or past this fraction of its step is located on the step's dense
/// output whatever the step's size (the output's error vanishes at the step's end,
/// where it meets the end's exact value and tangent).
pub(super) const TRUST_END: f64 = 0.9;

/// The step cap never falls below this fraction of the step that error control
/// allows (a margin just above zero would otherwise make the steps vanish).
pub(super) const CAP_FLOOR: f64 = 1e-3;

/// The step from the last accepted state to just past ([`OVERSHOOT`]) the first
/// crossing that the secant of each decreasing margin predicts, from the margins one
/// step back (`prev`) and now (`cur`), `dalpha` apart; `None` when no margin falls.
/// Capping steps so keeps the step that crosses a constraint short, its crossing near
/// its end.
pub(super) fn crossing_cap(prev: &[f64], cur: &[f64], dalpha: f64) -> Option<f64> {
    if dalpha.is_nan() || dalpha <= 0.0 {
        return None;
    }
    let mut d = f64::INFINITY;
    for (p, c) in prev.iter().zip(cur) {
        if c < p && *c >= 0.0 {
            d = d.min(c * dalpha / (p - c));
        }
    }
    d.is_finite().then_some(d * (1.0 + OVERSHOOT))
}

/// The longest first step of alpha_max, in first steps of `continuation::first_step`
/// (which sizes the first step of a path without constraints, `integrate_to`'s): a
/// path whose crossing the probe of [`probe_cap`] puts within reach is capped there
/// instead. (Not further: the first step is sized without any error estimate, and on
/// a path that curves, such as the Allegro pen of tests/curved_path.rs, a longer one
/// is rejected and its retry sized as blindly.)
pub(super) const FIRST_REACH: f64 = 5.0;

/// The step cap before the first step: the first crossing along the initial tangent,
/// y_n (+) (corr + s v1), found by a secant iteration on cheap trials there (their
/// contact frames and components computed exactly, no evaluation), from the margins `m0`
/// at y_n and a first trial at `s`, plus [`OVERSHOOT`]. The margins are not linear in
/// alpha even where the path nearly is (a friction cone's margin is not linear in the
/// forces), so one secant from y_n alone falls short of the crossing, by a third on
/// the paper's grasp, and the path would then take a step it did not need. `scratch`
/// (as long as `m0`) holds the previous trial's margins. `None` when no margin falls.
#[allow(clippy::too_many_arguments)]
pub(super) fn probe_cap(
    grasp: &Grasp,
    eval: &mut Evaluation,
    p: &mut PathBuffers,
    cons: &mut Constraints,
    s: f64,
    f_scale: f64,
    frozen: bool,
    m0: &[f64],
    scratch: &mut [f64],
) -> Option<f64> {
    let r_n = p.y_n.x_wo.rotation;
    (p.stage_pull[0], p.stage_vel[0]) = pull_back(&r_n, &p.v1, &p.y_n.x_wo);
    let mut w = [0.0; 7];
    w[0] = 1.0;
    let mut probe = |s: f64, p: &mut PathBuffers, cons: &mut Constraints| {
        Stages::of(
            &p.y_n,
            &p.corr,
            &p.v1,
            &p.stages,
            &p.v_end,
            &p.stage_pull,
            &p.stage_vel,
        )
        .state(&w, s, p.y_n.alpha + s, None, &mut p.y_star);
        sync_contacts(grasp, eval, &p.y_star, frozen);
        cons.evaluate(grasp, eval, &p.y_star.q, f_scale);
    };
    scratch.copy_from_slice(m0);
    let (mut s_a, mut s_b) = (0.0, s);
    probe(s_b, p, cons);
    let mut d = secant_root(s_a, scratch, s_b, &cons.margin)?;
    for _ in 0..PROBE_ITERATIONS {
        if (d - s_b).abs() <= PROBE_CONVERGED * d {
            break;
        }
        scratch.copy_from_slice(&cons.margin);
        (s_a, s_b) = (s_b, d);
        probe(s_b, p, cons);
        d = secant_root(s_a, scratch, s_b, &cons.margin)?;
    }
    Some(d * (1.0 + OVERSHOOT))
}

/// Cheap trials of [`probe_cap`] after its first, at most.
const PROBE_ITERATIONS: usize = 3;

/// [`probe_cap`]'s iteration stops once its prediction moves by less than this
/// fraction (a step cap needs no more).
const PROBE_CONVERGED: f64 = 0.02;

/// The first positive zero among the margins' secants through (`s_a`, `m_a`) and
/// (`s_b`, `m_b`), over the margins that fall from `s_a` to `s_b`; `None` if none does.
fn secant_root(s_a: f64, m_a: &[f64], s_b: f64, m_b: &[f64]) -> Option<f64> {
    let ds = s_b - s_a;
    let mut d = f64::INFINITY;
    for (a, b) in m_a.iter().zip(m_b) {
        let slope = (b - a) / ds;
        if slope < 0.0 {
            let root = s_b - b / slope;
            if root > 0.0 {
                d = d.min(root);
            }
        }
    }
    d.is_finite().then_some(d)
}
