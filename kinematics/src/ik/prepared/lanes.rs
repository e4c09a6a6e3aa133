//! The articulated runs of one pose evaluated as lanes: structure-of-arrays state, one
//! evaluation of every lane per round, then each active lane's bookkeeping.
//!
//! Why: an articulated iteration is a dependency chain of four square roots and three
//! divisions, so a run alone waits on latency, and runs interleaved by the processor only
//! partly overlap. Written over arrays, the evaluation compiles to packed square roots and
//! divisions (two or more lanes per instruction). Every lane does exactly the scalar
//! operations of its own run, in the same order (no fused multiply-add: Rust never contracts),
//! so a run's bits do not depend on which lanes it shares a round with. A lane that has ended
//! keeps being evaluated on its frozen state until every lane has ended; its results are
//! ignored.

#![allow(
    clippy::needless_range_loop,
    reason = "lane-indexed loops over several structure-of-arrays columns at once"
)]

use super::{Fail, IterativeOptions, OffsetClass, RunState, Target};
use crate::ik::arm::{AXIS_TOLERANCE, REACH_TOLERANCE};

/// The articulated loop's constants (see [`super::Loop::Articulated`]).
#[derive(Clone, Copy, Debug)]
pub(super) struct Articulated {
    pub l1: f64,
    pub c0: f64,
    pub inv_2l3: f64,
}

/// The per-lane values of one evaluation at the lanes' current forearm origins `w`.
struct Eval<const N: usize> {
    rho: [f64; N],
    d: [f64; N],
    m: [f64; N],
    /// `(c1, s1, K3, cψ, sψ, W_z)`.
    x: [[f64; N]; 6],
    n: [f64; N],
    next: [[f64; N]; 3],
    cpe: [f64; N],
}

/// Evaluates every lane: the articulated arm of the lane's branch at `w` (trig-free, see the
/// module docs of [`super`]), `ẑ_F`, the next forearm origin and CPE.
#[inline(always)]
fn evaluate<const N: usize>(
    g: &Articulated,
    t: &Target,
    w: &[[f64; N]; 3],
    sh: &[f64; N],
    el: &[f64; N],
    sl: &[f64; N],
    e: &mut Eval<N>,
) {
    for i in 0..N {
        let (wx, wy, wz) = (w[0][i], w[1][i], w[2][i]);
        let rho = (wx * wx + wy * wy).sqrt();
        let inv_rho = sh[i] / rho;
        let (c1, s1) = (wx * inv_rho, wy * inv_rho);
        let k3 = sh[i] * rho - g.l1;
        let d2 = k3 * k3 + wz * wz;
        let d = d2.sqrt();
        let m = (d2 + g.c0) * g.inv_2l3;
        let inv_d = 1.0 / d;
        let cd = (m * inv_d).clamp(-1.0, 1.0);
        let sd = el[i] * (1.0 - cd * cd).max(0.0).sqrt();
        let (cb, sb) = (k3 * inv_d, wz * inv_d);
        // ψ = β ± δ.
        let cp = cb * cd - sb * sd;
        let sp = sb * cd + cb * sd;
        let v = [c1 * cp + t.y[0], s1 * cp + t.y[1], sp + t.y[2]];
        let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        let k = sl[i] / n;
        let next = [t.p[0] - k * v[0], t.p[1] - k * v[1], t.p[2] - k * v[2]];
        let dd = [next[0] - wx, next[1] - wy, next[2] - wz];
        e.rho[i] = rho;
        e.d[i] = d;
        e.m[i] = m;
        e.x[0][i] = c1;
        e.x[1][i] = s1;
        e.x[2][i] = k3;
        e.x[3][i] = cp;
        e.x[4][i] = sp;
        e.x[5][i] = wz;
        e.n[i] = n;
        for c in 0..3 {
            e.next[c][i] = next[c];
        }
        e.cpe[i] = (dd[0] * dd[0] + dd[1] * dd[1] + dd[2] * dd[2]).sqrt();
    }
}

/// Why the articulated arm evaluation at `(rho, d, m)` stops a run, if it does: the forearm
/// origin on the first axis, or out of the branch's reach (also every NaN).
#[inline(always)]
fn arm_failure(rho: f64, d: f64, m: f64) -> Option<Fail> {
    if rho < AXIS_TOLERANCE || rho.is_nan() {
        Some(Fail::Singular)
    } else if !(d >= AXIS_TOLERANCE && m.abs() <= d * (1.0 + REACH_TOLERANCE)) {
        Some(Fail::Unreachable)
    } else {
        None
    }
}

/// Runs `list`'s (branch, class) runs (at most [`LANES`]) to their ends from the
/// zero-offset guess `W₀ = P`, writing the ended states (outcome, forearm origin and arm of
/// the last evaluation) to `out`. The runs start as eight lanes; whenever at most half of
/// the lanes are still going, those go on as a kernel half as wide (no packed work spent on
/// ended runs; the bits are the same, each lane being independent). `lanes` adds switching to
/// the free iteration, other starts and CPE histories ([`Lanes`]).
pub(super) fn run(
    g: &Articulated,
    t: &Target,
    l: f64,
    list: &[(usize, OffsetClass)],
    opts: &IterativeOptions,
    lanes: Lanes<'_>,
    out: &mut [RunState],
) {
    let Lanes {
        switch,
        starts,
        history,
    } = lanes;
    let ctx = Context { g, t, opts, switch };
    let n = list.len().min(LANES).min(out.len());
    let mut going = [0usize; LANES];
    for (i, &(branch, class)) in list[..n].iter().enumerate() {
        out[i] = RunState::new(t, branch, class, l);
        if let Some(w) = starts.get(i) {
            out[i].w = *w;
        }
        going[i] = i;
    }
    let mut len = n;
    if len > 4 {
        len = phase::<8>(&ctx, history, out, &mut going, len, 4);
    }
    if len > 2 {
        len = phase::<4>(&ctx, history, out, &mut going, len, 2);
    }
    if len > 1 {
        len = phase::<2>(&ctx, history, out, &mut going, len, 1);
    }
    if len > 0 {
        phase::<1>(&ctx, history, out, &mut going, len, 0);
    }
}

/// The options of one [`run`] call beyond the plain runs (all empty for those).
pub(super) struct Lanes<'a> {
    /// A run that goes on with a CPE below this stops there, marked `switched` (its state
    /// ready for the next iteration): the free iteration's Newton tail takes over
    /// ([`super::PreparedIteration::leading`]); `0` never stops a run.
    pub switch: f64,
    /// `starts[run]`, where `starts` has an entry for the run, replaces its zero-offset guess
    /// (the loop's frame, metres).
    pub starts: &'a [[f64; 3]],
    /// Each run's CPE after every successful evaluation is pushed to `history[run]`, where
    /// `history` has an entry for it (an empty slice records nothing).
    pub history: &'a mut [Vec<f64>],
}

/// What every phase of one [`run`] call shares.
struct Context<'a> {
    g: &'a Articulated,
    t: &'a Target,
    opts: &'a IterativeOptions,
    switch: f64,
}

/// Most runs of one [`run`] call.
pub(super) const LANES: usize = 8;

/// Steps the `len ≤ N` runs `states[going[..len]]` (all still going) as `N` lanes until at
/// most `stop` of them are still going; moves the still-going ones to the front of `going`
/// and returns their number. Each lane's forearm origin is read from and written back to
/// its state.
fn phase<const N: usize>(
    ctx: &Context<'_>,
    history: &mut [Vec<f64>],
    states: &mut [RunState],
    going: &mut [usize; LANES],
    len: usize,
    stop: usize,
) -> usize {
    // Lanes past `len` repeat the first run's values (evaluated, never used).
    let first = &states[going[0]];
    let mut sh = [first.shoulder(); N];
    let mut el = [first.elbow(); N];
    let mut sl = [first.sl; N];
    let mut w = [[first.w[0]; N], [first.w[1]; N], [first.w[2]; N]];
    for j in 1..len {
        let st = &states[going[j]];
        sh[j] = st.shoulder();
        el[j] = st.elbow();
        sl[j] = st.sl;
        for c in 0..3 {
            w[c][j] = st.w[c];
        }
    }
    let mut e = Eval {
        rho: [0.0; N],
        d: [0.0; N],
        m: [0.0; N],
        x: [[0.0; N]; 6],
        n: [0.0; N],
        next: [[0.0; N]; 3],
        cpe: [0.0; N],
    };
    let opts = ctx.opts;
    loop {
        evaluate(ctx.g, ctx.t, &w, &sh, &el, &sl, &mut e);
        let mut active = 0;
        for j in 0..len {
            let i = going[j];
            let st = &mut states[i];
            if !st.active || !st.begin(opts) {
                continue;
            }
            let iteration = st.run.iterations + 1;
            if let Some(f) = arm_failure(e.rho[j], e.d[j], e.m[j]) {
                st.fail(f.at(iteration));
                continue;
            }
            let going_on = st.advance(iteration, e.n[j], e.cpe[j], opts);
            // A successful evaluation (not the wrist singularity): its arm and CPE count.
            if st.run.iterations == iteration {
                st.x = std::array::from_fn(|k| e.x[k][j]);
                if let Some(h) = history.get_mut(i) {
                    h.push(e.cpe[j]);
                }
            }
            if going_on {
                for c in 0..3 {
                    w[c][j] = e.next[c][j];
                }
                if e.cpe[j] < ctx.switch {
                    st.active = false;
                    st.switched = true;
                } else {
                    active += 1;
                }
            }
        }
        if active <= stop {
            break;
        }
    }
    let mut kept = 0;
    for j in 0..len {
        let i = going[j];
        states[i].w = [w[0][j], w[1][j], w[2][j]];
        if states[i].active {
            going[kept] = i;
            kept += 1;
        }
    }
    kept
}
