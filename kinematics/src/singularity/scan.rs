//! Parallel, streamed, cancellable, shardable scans of a singularity [`Measure`] over a
//! joint-space [`Grid`].
//!
//! # What a scan computes
//! For every grid point (in the scanned slice) the measure `m` (signed `det J`, or a
//! non-negative scale-aware measure), and:
//! - the minimum and maximum of `|m|`, each with its grid index and joint vector;
//! - the count of points with `|m| < threshold` and the `max_listed` of them with the smallest
//!   `(|m|, index)`;
//! - sign changes of `det J` between grid neighbours along each varied axis — a singular
//!   surface crossed between two grid points even when no grid point is near zero. A pair is
//!   `(i, i + stride_a)`, counted once (for the lower index `i`); the `max_brackets` pairs with
//!   the smallest `(min(|det_i|, |det_j|), i, axis)` are listed. Zero or non-finite values
//!   never count as a sign change;
//! - a histogram of `log10 |m|` (exact zeros, underflow and overflow counted separately);
//! - the number of non-finite values (excluded from everything else).
//!
//! # Exact merging
//! Every field is either an integer sum or a selection under a total order on
//! `(value, index)`, so [`ScanResult::merge`] of the shards of a grid gives **exactly** the
//! result of one run (same minimum, counts, lists and histogram), whatever the chunking,
//! thread count or merge order. Results serialise to JSON ([`ScanResult::to_json`]) without
//! loss (serde_json's `float_roundtrip`).
//!
//! # Execution
//! The slice (the whole grid, or one [`Shard`]) is cut into contiguous chunks evaluated in
//! parallel with rayon (the current pool: wrap the call in `ThreadPool::install` to choose
//! the thread count). A chunk first evaluates its points into a buffer, a row of the last
//! grid axis at a time (for `det`, one [`Kinematics::det_along`] call per row: the generated
//! robots' determinant with the other joints' terms computed once per row), together with
//! the "halo" of points up to the largest neighbour stride past its end so that sign changes
//! across the chunk boundary are seen; a worker that goes on with the next chunk keeps that
//! halo instead of evaluating it again. Then the bookkeeping runs over the buffer row by row
//! in tight, branch-free passes: one pass for the minimum, maximum, non-finite and
//! below-threshold counts, the histogram from counts against the few bin edges the row
//! spans, and, only for a buffer whose determinants have both signs, sign changes counted
//! over one byte per point before any pair is listed. Neighbours beyond `max_halo` are evaluated one by one. Memory per worker is
//! bounded by the chunk length plus the halo (at most about 1.1 M values), whatever the grid
//! size.

use std::cmp::Ordering;
use std::collections::BinaryHeap;
use std::sync::atomic::{AtomicBool, Ordering as AtomicOrdering};

use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use thiserror::Error;

use super::grid::{Grid, GridError, Shard};
use super::measure::{Evaluator, Measure, MeasureError};
use crate::robot::Kinematics;

/// Bins of the `log10 |m|` histogram: `bins` equal bins over `[log10_min, log10_max)`.
///
/// Precisely, bin `b` counts the values with `E_b <= |m| < E_{b+1}`, where the linear edges
/// `E_b = 10^edge(b)` are computed once with `f64::powf` ([`HistogramSpec::linear_edge`]);
/// non-zero values below `E_0` are the underflow, values at or above `E_bins` the overflow.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct HistogramSpec {
    /// Lower edge of the first bin (log10 of the measure's unit).
    pub log10_min: f64,
    /// Upper edge of the last bin.
    pub log10_max: f64,
    /// Number of bins (≥ 1).
    pub bins: u32,
}

impl Default for HistogramSpec {
    /// `[-16, 4)` in 40 bins of half a decade.
    fn default() -> Self {
        HistogramSpec {
            log10_min: -16.0,
            log10_max: 4.0,
            bins: 40,
        }
    }
}

impl HistogramSpec {
    fn validate(&self) -> Result<(), ScanError> {
        if !(self.log10_min.is_finite() && self.log10_max.is_finite())
            || self.log10_min >= self.log10_max
            || self.bins == 0
        {
            return Err(ScanError::BadHistogram(*self));
        }
        Ok(())
    }

    /// Lower edge (log10) of bin `b` (`b = bins` gives the upper edge of the last bin).
    pub fn edge(&self, b: u32) -> f64 {
        self.log10_min + (self.log10_max - self.log10_min) * b as f64 / self.bins as f64
    }

    /// Lower edge of bin `b` in the measure's unit: `10^edge(b)`, the value the bins compare
    /// against.
    pub fn linear_edge(&self, b: u32) -> f64 {
        10f64.powf(self.edge(b))
    }
}

/// Default bound on the points one scan call evaluates ([`ScanOptions::max_points`]): 10^10,
/// about 20 minutes at 10^7 determinants per second. A larger grid is split into shards
/// ([`Shard`]), each run separately and combined exactly with [`ScanResult::merge_all`].
pub const MAX_SCAN_POINTS: u64 = 10_000_000_000;

/// Largest `max_listed` / `max_brackets` a scan or a result file may declare: the lists are
/// kept in memory whole.
pub const MAX_LISTED: usize = 1_000_000;

/// Options of a scan. `Default`: `det`, threshold 1e-6, 1000 listed points and brackets, sign
/// changes on, the default histogram, the whole grid, automatic chunking, at most
/// [`MAX_SCAN_POINTS`] points per call.
#[derive(Clone, Debug, PartialEq)]
pub struct ScanOptions {
    /// What to evaluate at each point.
    pub measure: Measure,
    /// Points with `|m| < threshold` are counted and the smallest listed (measure's unit;
    /// finite, ≥ 0). The paper uses 1e-6 for `det` in metres.
    pub threshold: f64,
    /// How many below-threshold points to keep (the smallest by `(|m|, index)`).
    pub max_listed: usize,
    /// Whether to detect sign changes of `det J` between neighbours (needs 6 joints; costs one
    /// extra `det_unchecked` per point when the measure is not `det`).
    pub sign_changes: bool,
    /// How many sign-change brackets to keep.
    pub max_brackets: usize,
    /// Histogram bins of `log10 |m|`.
    pub histogram: HistogramSpec,
    /// Scan only this shard of the grid (`None`: the whole grid).
    pub shard: Option<Shard>,
    /// Points per chunk (`None`: chosen from the grid's strides and the thread count).
    pub chunk_len: Option<u64>,
    /// Largest neighbour stride kept in a chunk's halo; neighbours further away are evaluated
    /// individually (bounded memory for grids with huge strides). Must be ≥ 1.
    pub max_halo: u64,
    /// Refuse to evaluate more points than this in one call ([`ScanError::TooManyPoints`]
    /// says how many shards would fit); the scanned slice is the shard, if any.
    pub max_points: u64,
}

impl Default for ScanOptions {
    fn default() -> Self {
        ScanOptions {
            measure: Measure::Det,
            threshold: 1e-6,
            max_listed: 1000,
            sign_changes: true,
            max_brackets: 1000,
            histogram: HistogramSpec::default(),
            shard: None,
            chunk_len: None,
            max_halo: 1 << 16,
            max_points: MAX_SCAN_POINTS,
        }
    }
}

/// Everything that defines a scan's meaning; two results merge only if their setups are equal.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ScanSetup {
    /// Robot name.
    pub robot: String,
    /// The grid.
    pub grid: Grid,
    /// The measure.
    pub measure: Measure,
    /// Listing threshold on `|m|`.
    pub threshold: f64,
    /// Bound of the below-threshold list.
    pub max_listed: usize,
    /// Whether sign changes were detected.
    pub sign_changes: bool,
    /// Bound of the bracket list.
    pub max_brackets: usize,
    /// Histogram bins.
    pub histogram: HistogramSpec,
}

/// One grid point with a value: its index, joint vector (SI: rad, m) and the signed measure
/// (`det J` for sign-change brackets).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GridPoint {
    /// Grid index.
    pub index: u64,
    /// Joint vector, radians / metres.
    pub q: Vec<f64>,
    /// The value (signed for `det`).
    pub value: f64,
}

/// Two grid neighbours along `axis` whose determinants have opposite signs: a singular surface
/// lies between them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SignChange {
    /// Axis index into [`Grid::axes`].
    pub axis: usize,
    /// Name of the joint of that axis.
    pub joint: String,
    /// The lower-index point, with `det J` as its value.
    pub lower: GridPoint,
    /// The point one step up along `axis`, with `det J` as its value.
    pub upper: GridPoint,
}

/// Histogram of `log10 |m|` over the finite values.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Histogram {
    /// The bins.
    pub spec: HistogramSpec,
    /// Count of exact zeros.
    pub zero: u64,
    /// Count of non-zero values below `10^log10_min`.
    pub underflow: u64,
    /// Count per bin.
    pub counts: Vec<u64>,
    /// Count of values at or above `10^log10_max`.
    pub overflow: u64,
}

/// The result of a scan of a grid or of part of it (see the module docs).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ScanResult {
    /// What was scanned and how.
    pub setup: ScanSetup,
    /// Grid index ranges `[start, end)` evaluated, sorted, disjoint and coalesced.
    pub coverage: Vec<[u64; 2]>,
    /// Number of points evaluated (the total length of `coverage`).
    pub points: u64,
    /// Points whose measure was NaN or infinite.
    pub non_finite: u64,
    /// Smallest `|m|` (ties: lowest index).
    pub min: Option<GridPoint>,
    /// Largest `|m|` (ties: lowest index).
    pub max: Option<GridPoint>,
    /// Number of points with `|m| < threshold`.
    pub below_threshold: u64,
    /// The smallest of them by `(|m|, index)`, ascending, at most `max_listed`.
    pub below: Vec<GridPoint>,
    /// Number of neighbour pairs whose `det J` changes sign.
    pub sign_changes: u64,
    /// The same, per axis.
    pub sign_changes_per_axis: Vec<u64>,
    /// The pairs with the smallest `(min(|det|), lower index, axis)`, at most `max_brackets`.
    pub brackets: Vec<SignChange>,
    /// `log10 |m|` histogram.
    pub histogram: Histogram,
}

/// Why a scan or a merge failed.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum ScanError {
    /// A bad grid or shard.
    #[error(transparent)]
    Grid(#[from] GridError),
    /// A bad measure for this robot.
    #[error(transparent)]
    Measure(#[from] MeasureError),
    /// The grid was built for a different robot (name or joints differ).
    #[error("the grid was built for robot `{grid}`, not for `{robot}`")]
    GridMismatch {
        /// Robot of the grid.
        grid: String,
        /// Robot scanned.
        robot: String,
    },
    /// The threshold is NaN, infinite or negative.
    #[error("threshold must be a finite number >= 0, got {0}")]
    BadThreshold(f64),
    /// The histogram bins are malformed.
    #[error(
        "bad histogram (log10_min = {}, log10_max = {}, bins = {}): need finite \
         log10_min < log10_max and bins >= 1",
        .0.log10_min, .0.log10_max, .0.bins
    )]
    BadHistogram(HistogramSpec),
    /// A tuning option is out of range.
    #[error("bad scan option {name} = {value}")]
    BadOption {
        /// Option name.
        name: &'static str,
        /// Its value.
        value: u64,
    },
    /// Sign changes need `det J`, hence 6 joints.
    #[error(
        "robot `{robot}` has {dof} joints; sign changes of det need a 6x6 Jacobian (turn them off)"
    )]
    SignChangesNeedSquare {
        /// Robot name.
        robot: String,
        /// Degrees of freedom.
        dof: usize,
    },
    /// The cancel flag was raised; `partial` holds what was finished (its `coverage` says which).
    #[error("scan cancelled after {} of the requested points", partial.points)]
    Cancelled {
        /// The completed chunks, a valid mergeable result.
        partial: Box<ScanResult>,
    },
    /// Two results with different setups cannot be merged.
    #[error("cannot merge scans with different {0}")]
    MergeMismatch(String),
    /// Two results cover overlapping index ranges (the same shard twice?).
    #[error(
        "cannot merge scans covering overlapping grid ranges [{}, {}) and [{}, {}) (the same shard twice?)",
        a[0], a[1], b[0], b[1]
    )]
    Overlap {
        /// A range of one result.
        a: [u64; 2],
        /// An overlapping range of the other.
        b: [u64; 2],
    },
    /// The slice to scan has more points than [`ScanOptions::max_points`].
    #[error(
        "the scan would evaluate {points} grid points, more than the limit of {max} per run: \
         split it into at least {shards} shards (`kin scan --shard k/{shards} --out FILE` for \
         k = 0, 1, …, {last}, then `kin merge`), or use coarser steps", last = shards - 1
    )]
    TooManyPoints {
        /// Points in the requested slice.
        points: u64,
        /// The limit.
        max: u64,
        /// The fewest shards of the whole grid that each fit under the limit.
        shards: u64,
    },
    /// Nothing to merge.
    #[error("no scan results to merge")]
    NothingToMerge,
    /// A result file could not be read.
    #[error("bad scan result JSON: {0}")]
    Json(String),
    /// A result file is well-formed JSON but its fields contradict each other or its grid
    /// (a truncated or hand-edited shard); the message names the field.
    #[error("inconsistent scan result: {0}")]
    Inconsistent(String),
}

/// `f64` ordered by `total_cmp` with a `u64` tiebreak, then an extra discriminator.
#[derive(Clone, Copy, Debug)]
struct Key {
    value: f64,
    index: u64,
    extra: u64,
}

impl PartialEq for Key {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}
impl Eq for Key {}
impl PartialOrd for Key {
    #[inline]
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Key {
    #[inline]
    fn cmp(&self, other: &Self) -> Ordering {
        self.value
            .total_cmp(&other.value)
            .then(self.index.cmp(&other.index))
            .then(self.extra.cmp(&other.extra))
    }
}

fn point_key(p: &GridPoint) -> Key {
    Key {
        value: p.value.abs(),
        index: p.index,
        extra: 0,
    }
}

fn bracket_key(b: &SignChange) -> Key {
    Key {
        value: b.lower.value.abs().min(b.upper.value.abs()),
        index: b.lower.index,
        extra: b.axis as u64,
    }
}

/// A bounded max-heap keeping the `cap` smallest items by key.
#[derive(Clone, Debug)]
struct Smallest<T> {
    cap: usize,
    heap: BinaryHeap<Entry<T>>,
}

#[derive(Clone, Debug)]
struct Entry<T> {
    key: Key,
    item: T,
}
impl<T> PartialEq for Entry<T> {
    fn eq(&self, o: &Self) -> bool {
        self.key == o.key
    }
}
impl<T> Eq for Entry<T> {}
impl<T> PartialOrd for Entry<T> {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl<T> Ord for Entry<T> {
    fn cmp(&self, o: &Self) -> Ordering {
        self.key.cmp(&o.key)
    }
}

impl<T> Smallest<T> {
    fn new(cap: usize) -> Self {
        Smallest {
            cap,
            heap: BinaryHeap::new(),
        }
    }

    #[inline]
    fn offer(&mut self, key: Key, item: impl FnOnce() -> T) {
        if self.heap.len() < self.cap {
            self.heap.push(Entry { key, item: item() });
        } else if self.heap.peek().is_some_and(|top| key < top.key) {
            self.heap.pop();
            self.heap.push(Entry { key, item: item() });
        }
    }

    fn absorb(&mut self, other: Smallest<T>) {
        for e in other.heap {
            self.offer(e.key, || e.item);
        }
    }

    fn into_sorted(self) -> Vec<T> {
        self.heap
            .into_sorted_vec()
            .into_iter()
            .map(|e| e.item)
            .collect()
    }
}

/// Raw values of a listed point or bracket during a scan (joint vectors filled in at the end).
#[derive(Clone, Copy, Debug)]
struct RawBracket {
    index: u64,
    axis: usize,
    lower: f64,
    upper: f64,
}

/// `1` for a positive value, `2` for a negative one, `0` for zero or NaN: two values change
/// sign (`(a > 0 && b < 0) || (a < 0 && b > 0)`) exactly when their classes OR to `3`.
#[inline]
fn sign_class(v: f64) -> u8 {
    u8::from(v > 0.0) | (u8::from(v < 0.0) << 1)
}

/// Whether `vals` holds both a value `> 0` and a value `< 0` (NaN is neither), in one pass
/// of vectorisable minima and maxima.
fn mixed_signs(vals: &[f64]) -> bool {
    const LANES: usize = 4;
    let mut lo = [0.0f64; LANES];
    let mut hi = [0.0f64; LANES];
    let mut quads = vals.chunks_exact(LANES);
    for quad in &mut quads {
        for l in 0..LANES {
            // NaN fails both comparisons and leaves the lanes alone.
            lo[l] = if quad[l] < lo[l] { quad[l] } else { lo[l] };
            hi[l] = if quad[l] > hi[l] { quad[l] } else { hi[l] };
        }
    }
    for &v in quads.remainder() {
        lo[0] = if v < lo[0] { v } else { lo[0] };
        hi[0] = if v > hi[0] { v } else { hi[0] };
    }
    lo.iter().any(|&v| v < 0.0) && hi.iter().any(|&v| v > 0.0)
}

/// Per-worker accumulator.
#[derive(Clone, Debug)]
struct Acc {
    coverage: Vec<[u64; 2]>,
    points: u64,
    non_finite: u64,
    min: Option<(Key, f64)>,
    max: Option<(Key, f64)>,
    below_count: u64,
    below: Smallest<(u64, f64)>,
    sign_total: u64,
    per_axis: Vec<u64>,
    brackets: Smallest<RawBracket>,
    /// Histogram counts by slot ([`HistBins::slot`]: underflow, the bins, overflow, zeros).
    hist: Vec<u64>,
}

/// Histogram slot lookup without a `log10` per point. Slots: `0` underflow, `1 + b` bin `b`,
/// `bins + 1` overflow, `bins + 2` exact zeros. A table indexed by the top bits of `x`
/// (exponent and three fraction bits: buckets `[x_lo, x_lo · 2^(1/8))`) holds the slot of each
/// bucket's lower end; exact comparisons against the linear edges move up from there (at most
/// one step when no bucket holds two edges, which holds for bins wider than 2^(1/8)).
struct HistBins {
    bins: i64,
    /// `edge_at[slot]`: the lower edge of the next slot up (`E_slot`, `+inf` past the last).
    edge_at: Vec<f64>,
    /// Slot of the lower end of bucket `bits >> SHIFT`.
    start: Vec<u32>,
    /// Whether one comparison always finds the slot (no bucket holds two edges).
    one_step: bool,
}

impl HistBins {
    /// Bits of `x` below the bucket key.
    const SHIFT: u32 = 49;

    fn new(s: &HistogramSpec) -> Self {
        let edges: Vec<f64> = (0..=s.bins).map(|b| s.linear_edge(b)).collect();
        let bins = s.bins as i64;
        // The exact slot of x > 0: the number of edges <= x (0 = underflow, bins + 1 = overflow).
        let exact = |x: f64| -> u32 { edges.partition_point(|&e| e <= x) as u32 };
        let keys = (f64::MAX.to_bits() >> Self::SHIFT) + 1;
        let start: Vec<u32> = (0..=keys)
            .map(|key| {
                let lower = f64::from_bits(key << Self::SHIFT);
                if lower.is_finite() {
                    exact(lower)
                } else {
                    s.bins + 1
                }
            })
            .collect();
        // A bucket [lower, next lower) holds at most one edge if the slots of its ends differ
        // by at most one.
        let one_step = start.windows(2).all(|w| w[1] - w[0] <= 1);
        let mut edge_at = edges;
        edge_at.push(f64::INFINITY);
        HistBins {
            bins,
            edge_at,
            start,
            one_step,
        }
    }

    /// Slot of `x` (finite, `>= 0`).
    #[inline]
    fn slot(&self, x: f64) -> usize {
        // The bucket's lower end is <= x, and slots grow with x: start there, move up.
        let mut slot = self.start[(x.to_bits() >> Self::SHIFT) as usize] as usize;
        if self.one_step {
            slot += usize::from(x >= self.edge_at[slot]);
        } else {
            while x >= self.edge_at[slot] {
                slot += 1;
            }
        }
        if x == 0.0 {
            self.bins as usize + 2
        } else {
            slot
        }
    }

    /// `-1` for underflow, `bins` for overflow, else the bin of `x` (`x > 0`, finite).
    #[cfg(test)]
    fn bin(&self, x: f64) -> i64 {
        self.slot(x) as i64 - 1
    }
}

impl Acc {
    fn new(opts: &ScanOptions, axes: usize) -> Self {
        Acc {
            coverage: Vec::new(),
            points: 0,
            non_finite: 0,
            min: None,
            max: None,
            below_count: 0,
            below: Smallest::new(opts.max_listed),
            sign_total: 0,
            per_axis: vec![0; axes],
            brackets: Smallest::new(opts.max_brackets),
            hist: vec![0; opts.histogram.bins as usize + 3],
        }
    }

    /// One point, the plain way: the reference [`Acc::add_run`] is tested against.
    #[cfg(test)]
    fn add_point(&mut self, index: u64, v: f64, threshold: f64, bins: &HistBins) {
        if !v.is_finite() {
            self.non_finite += 1;
            return;
        }
        let abs = v.abs();
        let key = Key {
            value: abs,
            index,
            extra: 0,
        };
        // On finite values ≥ +0 the plain comparisons agree with `Key`'s total order.
        if self
            .min
            .is_none_or(|(k, _)| abs < k.value || (abs == k.value && index < k.index))
        {
            self.min = Some((key, v));
        }
        // Largest |m|, ties to the lowest index.
        if self
            .max
            .is_none_or(|(k, _)| abs > k.value || (abs == k.value && index < k.index))
        {
            self.max = Some((key, v));
        }
        if abs < threshold {
            self.below_count += 1;
            self.below.offer(key, || (index, v));
        }
        self.hist[bins.slot(abs)] += 1;
    }

    #[inline]
    fn add_pair(&mut self, index: u64, axis: usize, a: f64, b: f64) {
        if (a > 0.0 && b < 0.0) || (a < 0.0 && b > 0.0) {
            self.sign_total += 1;
            self.per_axis[axis] += 1;
            let key = Key {
                value: a.abs().min(b.abs()),
                index,
                extra: axis as u64,
            };
            self.brackets.offer(key, || RawBracket {
                index,
                axis,
                lower: a,
                upper: b,
            });
        }
    }

    /// [`Acc::add_point`] for the consecutive points `first, first + 1, …` with values
    /// `vals`: the same counts, lists and histogram, without data-dependent branches on the
    /// common path. One pass over the row (four independent lanes, so that it vectorises)
    /// finds the smallest and largest `|m|` of the finite values and counts the non-finite
    /// values, the infinities, the zeros and the values below the threshold. The histogram
    /// follows from counts against its edges: every finite value is `>=` each edge up to the
    /// row's smallest and none is `>=` an edge above its largest, so only the edges `E_k` in
    /// `(lowest, highest]` need a counting pass (`#{finite |m| >= E_k}`, one comparison per
    /// value), and slot `s` gets the difference of the counts at `E_{s-1}` and `E_s`. A
    /// smooth row usually spans zero or one edge. The first positions of the smallest and
    /// largest values are looked up only when they beat the accumulator's (the first of equal
    /// values wins, as in index order); below-threshold points are listed by a second pass
    /// only for a row that has some.
    #[inline]
    fn add_run(&mut self, first: u64, vals: &[f64], threshold: f64, bins: &HistBins) {
        const LANES: usize = 4;
        let mut lowest = [f64::INFINITY; LANES];
        let mut highest = [-1.0f64; LANES];
        // Counts in f64 lanes (exact: a row is far shorter than 2^53), so that the
        // comparisons become masks added in vector registers.
        let mut non_finite = [0.0f64; LANES];
        let mut below = [0.0f64; LANES];
        let mut lane = |l: usize, v: f64| {
            let x = v.abs();
            // NaN and ±inf fail `x < inf`; the selects below see no NaN, so that they are
            // plain min/max instructions.
            let finite = x < f64::INFINITY;
            let low = if finite { x } else { f64::INFINITY };
            let high = if finite { x } else { -1.0 };
            lowest[l] = if low < lowest[l] { low } else { lowest[l] };
            highest[l] = if high > highest[l] { high } else { highest[l] };
            non_finite[l] += if finite { 0.0 } else { 1.0 };
            below[l] += if x < threshold { 1.0 } else { 0.0 };
        };
        let mut quads = vals.chunks_exact(LANES);
        for quad in &mut quads {
            for (l, &v) in quad.iter().enumerate() {
                lane(l, v);
            }
        }
        for (l, &v) in quads.remainder().iter().enumerate() {
            lane(l, v);
        }
        let lowest = lowest.into_iter().fold(f64::INFINITY, f64::min);
        let highest = highest.into_iter().fold(-1.0, f64::max);
        let non_finite = non_finite.iter().sum::<f64>() as u64;
        let below = below.iter().sum::<f64>() as u64;
        self.non_finite += non_finite;
        let finite = vals.len() as u64 - non_finite;
        if finite == 0 {
            return;
        }
        // Zeros (only when the smallest value is one: rare).
        let zeros = if lowest == 0.0 {
            vals.iter().filter(|v| **v == 0.0).count() as u64
        } else {
            0
        };
        // Edges `<= x` for a finite `x >= 0`: the slot of `x`, or none for zero.
        let edges_below = |x: f64| if x == 0.0 { 0 } else { bins.slot(x) };
        let (lo, hi) = (edges_below(lowest), edges_below(highest));
        // `ge(k)`: finite values `>= E_k` (NaN fails the comparison, infinity the second).
        let ge = |k: usize| -> u64 {
            if k < lo {
                finite
            } else if k >= hi {
                0
            } else {
                let edge = bins.edge_at[k];
                vals.iter()
                    .map(|v| {
                        let x = v.abs();
                        u64::from(x >= edge && x < f64::INFINITY)
                    })
                    .sum::<u64>()
            }
        };
        let mut above = finite;
        for slot in lo..=hi {
            let next = ge(slot);
            self.hist[slot] += above - next;
            above = next;
        }
        // Zeros are below every edge, so they were counted as underflow.
        self.hist[0] -= zeros;
        self.hist[bins.bins as usize + 2] += zeros;
        if below > 0 {
            self.below_count += below;
            for (t, &v) in vals.iter().enumerate() {
                let abs = v.abs();
                if abs < threshold {
                    let index = first + t as u64;
                    let key = Key {
                        value: abs,
                        index,
                        extra: 0,
                    };
                    self.below.offer(key, || (index, v));
                }
            }
        }
        if self.min.is_none_or(|(k, _)| lowest <= k.value) {
            let t = vals
                .iter()
                .position(|v| v.abs() == lowest)
                .expect("the minimum is in the row");
            let index = first + t as u64;
            if self
                .min
                .is_none_or(|(k, _)| lowest < k.value || (lowest == k.value && index < k.index))
            {
                let key = Key {
                    value: lowest,
                    index,
                    extra: 0,
                };
                self.min = Some((key, vals[t]));
            }
        }
        if self.max.is_none_or(|(k, _)| highest >= k.value) {
            let t = vals
                .iter()
                .position(|v| v.abs() == highest)
                .expect("the maximum is in the row");
            let index = first + t as u64;
            if self
                .max
                .is_none_or(|(k, _)| highest > k.value || (highest == k.value && index < k.index))
            {
                let key = Key {
                    value: highest,
                    index,
                    extra: 0,
                };
                self.max = Some((key, vals[t]));
            }
        }
    }

    /// [`Acc::add_pair`] for the pairs `(first + t, first + t + stride)` along `axis`, with
    /// lower values `lower[t]` and upper values `upper[t]` and their [`sign_class`]es: the
    /// sign changes are counted over the classes (bytes, no branch), and the pairs are listed
    /// only for a row that has one.
    #[inline]
    fn add_pairs(
        &mut self,
        first: u64,
        axis: usize,
        (lower, upper): (&[f64], &[f64]),
        (lower_class, upper_class): (&[u8], &[u8]),
    ) {
        // Classes are 0..=3, so `(a | b) + 1` has bit 2 set exactly for `a | b == 3`; an OR
        // over bytes vectorises.
        let any = lower_class
            .iter()
            .zip(upper_class)
            .fold(0u8, |acc, (&a, &b)| acc | ((a | b) + 1));
        if any & 4 == 0 {
            return;
        }
        for (t, (&a, &b)) in lower.iter().zip(upper).enumerate() {
            if (a > 0.0 && b < 0.0) || (a < 0.0 && b > 0.0) {
                self.add_pair(first + t as u64, axis, a, b);
            }
        }
    }

    fn merge(mut self, other: Acc) -> Acc {
        self.coverage.extend(other.coverage);
        self.coverage = coalesce(std::mem::take(&mut self.coverage));
        self.points += other.points;
        self.non_finite += other.non_finite;
        if let Some((k, v)) = other.min
            && self.min.is_none_or(|(m, _)| k < m)
        {
            self.min = Some((k, v));
        }
        if let Some((k, v)) = other.max
            && self
                .max
                .is_none_or(|(m, _)| k.value > m.value || (k.value == m.value && k.index < m.index))
        {
            self.max = Some((k, v));
        }
        self.below_count += other.below_count;
        self.below.absorb(other.below);
        self.sign_total += other.sign_total;
        for (a, b) in self.per_axis.iter_mut().zip(other.per_axis) {
            *a += b;
        }
        self.brackets.absorb(other.brackets);
        for (a, b) in self.hist.iter_mut().zip(other.hist) {
            *a += b;
        }
        self
    }

    fn finish(self, setup: ScanSetup) -> ScanResult {
        let slots = self.hist;
        let bins = slots.len() - 3;
        let grid = &setup.grid;
        let at = |index: u64, value: f64| GridPoint {
            index,
            q: grid.point(index).expect("index inside the grid"),
            value,
        };
        let below = self
            .below
            .into_sorted()
            .into_iter()
            .map(|(i, v)| at(i, v))
            .collect();
        let brackets = self
            .brackets
            .into_sorted()
            .into_iter()
            .map(|b| SignChange {
                axis: b.axis,
                joint: grid.axes()[b.axis].name.clone(),
                lower: at(b.index, b.lower),
                upper: at(b.index + grid.strides()[b.axis], b.upper),
            })
            .collect();
        ScanResult {
            coverage: coalesce(self.coverage),
            points: self.points,
            non_finite: self.non_finite,
            min: self.min.map(|(k, v)| at(k.index, v)),
            max: self.max.map(|(k, v)| at(k.index, v)),
            below_threshold: self.below_count,
            below,
            sign_changes: self.sign_total,
            sign_changes_per_axis: self.per_axis,
            brackets,
            histogram: Histogram {
                spec: setup.histogram,
                zero: slots[bins + 2],
                underflow: slots[0],
                counts: slots[1..=bins].to_vec(),
                overflow: slots[bins + 1],
            },
            setup,
        }
    }
}

/// Sorts and coalesces adjacent ranges (callers guarantee they are disjoint).
fn coalesce(mut ranges: Vec<[u64; 2]>) -> Vec<[u64; 2]> {
    ranges.retain(|r| r[0] < r[1]);
    ranges.sort_unstable();
    let mut out: Vec<[u64; 2]> = Vec::with_capacity(ranges.len());
    for r in ranges {
        match out.last_mut() {
            Some(last) if last[1] == r[0] => last[1] = r[1],
            _ => out.push(r),
        }
    }
    out
}

/// Chunk length: long enough that the halo (≤ `halo` extra points) costs ≤ 1/16, short enough
/// for ≥ 8 chunks per thread on mid-sized slices and ≤ 1 Mi points.
fn auto_chunk(halo: u64, slice: u64) -> u64 {
    let threads = rayon::current_num_threads().max(1) as u64;
    let mut c = (16 * halo).max(4096);
    let balanced = slice.div_ceil(8 * threads).max(256);
    if balanced < c {
        c = balanced.max(4 * halo);
    }
    c.clamp(1, 1 << 20)
}

/// The halo minimising the evaluations per chunk: a halo `h` costs `h` extra points, and each
/// compared axis with a stride beyond it one extra evaluation per point.
fn best_halo(strides: &[u64], chunk: u64, max_halo: u64) -> u64 {
    let cost = |h: u64| {
        let direct = strides.iter().filter(|s| **s > h).count() as u64;
        h.saturating_add(chunk.saturating_mul(direct))
    };
    std::iter::once(0)
        .chain(strides.iter().copied().filter(|s| *s <= max_halo))
        .min_by_key(|h| (cost(*h), *h))
        .unwrap_or(0)
}

/// Longest last grid axis whose joint values a worker keeps for every row.
const ROW_CACHE: u64 = 1 << 16;

/// One worker's reusable buffers and accumulator.
struct Worker<'a, K: Kinematics + ?Sized> {
    robot: &'a K,
    grid: &'a Grid,
    eval: Evaluator,
    separate_det: bool,
    /// Whether the measure is `det J` itself (evaluated without the measure dispatch).
    plain_det: bool,
    /// Measure values of the grid indices `held.0 .. held.1`.
    vals: Vec<f64>,
    /// `det J` of the same indices when the measure is not `det` (sign changes).
    dets: Vec<f64>,
    held: (u64, u64),
    /// [`sign_class`] of each held `det J` (only with sign changes, and only when
    /// `mixed_signs`; empty otherwise).
    classes: Vec<u8>,
    /// Whether the held `det J` values include both a positive and a negative one.
    mixed_signs: bool,
    q: Vec<f64>,
    /// Joint values of the last axis: all of them (`ROW_CACHE`), or the run being evaluated.
    row: Vec<f64>,
    digits: Vec<u64>,
    acc: Acc,
}

impl<K: Kinematics + ?Sized> Worker<'_, K> {
    /// Appends the values of the grid indices `from .. to` to `vals` (and `dets`), walking
    /// rows of the last axis with one joint update per point. `false` if cancelled.
    fn evaluate(&mut self, from: u64, to: u64, cancel: &AtomicBool) -> bool {
        let grid = self.grid;
        let axes = grid.axes();
        if from >= to {
            return true;
        }
        self.vals.reserve((to - from) as usize);
        if self.separate_det {
            self.dets.reserve((to - from) as usize);
        }
        grid.point_into(from, &mut self.q);
        self.digits.clear();
        self.digits
            .extend((0..axes.len()).map(|a| grid.digit(from, a)));
        let mut i = from;
        let mut since_check = 0u64;
        while i < to {
            if since_check >= 4096 || i == from {
                if cancel.load(AtomicOrdering::Relaxed) {
                    return false;
                }
                since_check = 0;
            }
            let Some(last) = axes.last() else {
                // No varied axis: a single point.
                self.vals.push(self.eval.eval(self.robot, &self.q));
                if self.separate_det {
                    self.dets.push(self.robot.det_unchecked(&self.q));
                }
                i += 1;
                continue;
            };
            let d0 = self.digits[axes.len() - 1];
            let run = (last.count - d0).min(to - i).min(4096);
            // `Axis::value` with the step number counted in f64 (exact below 2^53): the
            // same joint values, bit for bit.
            let value = |d: f64| (last.start + d * last.step) * last.scale;
            let joint = last.joint;
            let at = self.vals.len();
            self.vals.resize(at + run as usize, 0.0);
            let mut d = d0 as f64;
            if self.plain_det {
                // The row's joint values, then one `det_along` call (see its docs: the
                // other joints' terms are computed once per row).
                // Every row of a short last axis has the same joint values: computed once
                // per worker; a long one's run by run.
                let values = if last.count <= ROW_CACHE {
                    if self.row.len() as u64 != last.count {
                        self.row.clear();
                        self.row.extend((0..last.count).map(|t| value(t as f64)));
                    }
                    &self.row[d0 as usize..(d0 + run) as usize]
                } else {
                    self.row.clear();
                    self.row.extend((0..run).map(|t| value(d + t as f64)));
                    &self.row[..]
                };
                self.robot
                    .det_along(&self.q, joint, values, &mut self.vals[at..]);
            } else {
                for out in &mut self.vals[at..] {
                    self.q[joint] = value(d);
                    *out = self.eval.eval(self.robot, &self.q);
                    if self.separate_det {
                        self.dets.push(self.robot.det_unchecked(&self.q));
                    }
                    d += 1.0;
                }
            }
            i += run;
            since_check += run;
            // Carry into the outer axes when the row is finished.
            let n = axes.len();
            self.digits[n - 1] = d0 + run;
            if self.digits[n - 1] == last.count {
                self.digits[n - 1] = 0;
                self.q[last.joint] = last.value(0);
                for a in (0..n - 1).rev() {
                    self.digits[a] += 1;
                    if self.digits[a] < axes[a].count {
                        self.q[axes[a].joint] = axes[a].value(self.digits[a]);
                        break;
                    }
                    self.digits[a] = 0;
                    self.q[axes[a].joint] = axes[a].value(0);
                }
            }
        }
        true
    }

    /// Evaluates the chunk `lo .. hi` (and its halo up to `ext`), reusing the values of the
    /// previous chunk's halo when this chunk starts inside it, then accounts for every point
    /// and every neighbour pair whose lower point is in the chunk. `false` if cancelled.
    #[allow(clippy::too_many_arguments)]
    fn chunk(
        &mut self,
        lo: u64,
        hi: u64,
        halo: u64,
        pairs: bool,
        threshold: f64,
        bins: &HistBins,
        cancel: &AtomicBool,
    ) -> bool {
        let grid = self.grid;
        let ext = if pairs {
            (hi + halo).min(grid.len())
        } else {
            hi
        };
        // Values already held for lo.. (the previous chunk's halo) are the same numbers.
        let (held_lo, held_hi) = self.held;
        let kept = if held_lo <= lo && lo < held_hi {
            let skip = (lo - held_lo) as usize;
            let keep = ((held_hi.min(ext) - lo) as usize).min(self.vals.len() - skip);
            self.vals.copy_within(skip..skip + keep, 0);
            self.vals.truncate(keep);
            if self.separate_det {
                self.dets.copy_within(skip..skip + keep, 0);
                self.dets.truncate(keep);
            }
            // Classes exist only for a buffer with mixed signs (see below).
            if pairs && self.classes.len() >= skip + keep {
                self.classes.copy_within(skip..skip + keep, 0);
                self.classes.truncate(keep);
            } else {
                self.classes.clear();
            }
            keep as u64
        } else {
            self.vals.clear();
            self.dets.clear();
            self.classes.clear();
            0
        };
        self.held = (lo, lo + kept);
        if !self.evaluate(lo + kept, ext, cancel) {
            self.held = (0, 0);
            return false;
        }
        if pairs {
            let signs = if self.separate_det {
                &self.dets
            } else {
                &self.vals
            };
            // A pair changes sign only if one value is > 0 and the other < 0: a buffer
            // without both (the common case: a singular surface crosses few chunks) has no
            // sign change among its held pairs, and needs no classes.
            self.mixed_signs = mixed_signs(signs);
            if self.mixed_signs {
                let known = self.classes.len();
                self.classes
                    .extend(signs[known..].iter().map(|&v| sign_class(v)));
            } else {
                self.classes.clear();
            }
        }
        self.held = (lo, ext);
        self.account(lo, hi, ext, pairs, threshold, bins);
        // Coalesce on the fly: a worker usually gets consecutive chunks, so coverage stays
        // a handful of ranges however many chunks there are.
        match self.acc.coverage.last_mut() {
            Some(last) if last[1] == lo => last[1] = hi,
            _ => self.acc.coverage.push([lo, hi]),
        }
        self.acc.points += hi - lo;
        true
    }

    /// Adds the points `lo .. hi` (values held for `lo .. ext`) and their pairs to the
    /// accumulator, one row of the last axis at a time.
    fn account(
        &mut self,
        lo: u64,
        hi: u64,
        ext: u64,
        pairs: bool,
        threshold: f64,
        bins: &HistBins,
    ) {
        let grid = self.grid;
        let axes = grid.axes();
        let strides = grid.strides();
        let n = axes.len();
        self.digits.clear();
        self.digits.extend((0..n).map(|a| grid.digit(lo, a)));
        let mut i = lo;
        while i < hi {
            let run = match axes.last() {
                Some(last) => (last.count - self.digits[n - 1]).min(hi - i),
                None => hi - i,
            };
            let k = (i - lo) as usize;
            let end = k + run as usize;
            self.acc.add_run(i, &self.vals[k..end], threshold, bins);
            if pairs {
                for a in 0..n {
                    let stride = strides[a];
                    // Points of the run with a neighbour along `a`: all of them for an outer
                    // axis not at its last step; for the last axis, all but its last step.
                    let with_next = if a + 1 == n {
                        (axes[a].count - 1 - self.digits[a]).min(run)
                    } else if self.digits[a] + 1 < axes[a].count {
                        run
                    } else {
                        0
                    };
                    let with_next = with_next as usize;
                    // Neighbours inside the held values, then the rest one by one.
                    let held = ((ext - i).saturating_sub(stride) as usize).min(with_next);
                    let signs = if self.separate_det {
                        &self.dets
                    } else {
                        &self.vals
                    };
                    if held > 0 && self.mixed_signs {
                        let up = k + stride as usize;
                        let classes = &self.classes;
                        self.acc.add_pairs(
                            i,
                            a,
                            (&signs[k..k + held], &signs[up..up + held]),
                            (&classes[k..k + held], &classes[up..up + held]),
                        );
                    }
                    for t in held..with_next {
                        let j = i + t as u64 + stride;
                        grid.point_into(j, &mut self.q);
                        let b_val = self.robot.det_unchecked(&self.q);
                        let a_val = signs[k + t];
                        self.acc.add_pair(i + t as u64, a, a_val, b_val);
                    }
                }
            }
            i += run;
            // Advance the digits by `run` (to the next row when it is finished).
            if n > 0 {
                self.digits[n - 1] += run;
                if self.digits[n - 1] == axes[n - 1].count {
                    self.digits[n - 1] = 0;
                    for a in (0..n - 1).rev() {
                        self.digits[a] += 1;
                        if self.digits[a] < axes[a].count {
                            break;
                        }
                        self.digits[a] = 0;
                    }
                }
            }
        }
    }
}

/// Scans `grid` (or `opts.shard` of it) on `robot`.
///
/// `progress` is called from worker threads with the number of grid points completed since
/// the previous call (one call per chunk; connect it to `ProgressBar::inc`). Raising `cancel`
/// stops the scan at the next check (every 4096 points per worker) and returns
/// [`ScanError::Cancelled`] with the finished chunks as a valid partial result.
///
/// Works with any [`Kinematics`] (generated or interpreted; `K = dyn Kinematics` too).
pub fn scan<K: Kinematics + ?Sized>(
    robot: &K,
    grid: &Grid,
    opts: &ScanOptions,
    progress: &(dyn Fn(u64) + Sync),
    cancel: &AtomicBool,
) -> Result<ScanResult, ScanError> {
    let model = robot.model();
    let names_match = grid.joint_names().len() == model.dof()
        && grid
            .joint_names()
            .iter()
            .zip(&model.joints)
            .all(|(n, j)| *n == j.name);
    if grid.robot() != model.name || !names_match {
        return Err(ScanError::GridMismatch {
            grid: grid.robot().to_string(),
            robot: model.name.clone(),
        });
    }
    opts.measure.validate(model)?;
    if !(opts.threshold.is_finite() && opts.threshold >= 0.0) {
        return Err(ScanError::BadThreshold(opts.threshold));
    }
    opts.histogram.validate()?;
    if opts.max_halo == 0 {
        return Err(ScanError::BadOption {
            name: "max_halo",
            value: 0,
        });
    }
    for (name, value) in [
        ("max_listed", opts.max_listed),
        ("max_brackets", opts.max_brackets),
    ] {
        if value > MAX_LISTED {
            return Err(ScanError::BadOption {
                name,
                value: value as u64,
            });
        }
    }
    if opts.chunk_len == Some(0) {
        return Err(ScanError::BadOption {
            name: "chunk_len",
            value: 0,
        });
    }
    if opts.sign_changes && model.dof() != 6 {
        return Err(ScanError::SignChangesNeedSquare {
            robot: model.name.clone(),
            dof: model.dof(),
        });
    }
    let setup = ScanSetup {
        robot: model.name.clone(),
        grid: grid.clone(),
        measure: opts.measure,
        threshold: opts.threshold,
        max_listed: opts.max_listed,
        sign_changes: opts.sign_changes,
        max_brackets: opts.max_brackets,
        histogram: opts.histogram,
    };
    let range = opts.shard.map_or(0..grid.len(), |s| s.range(grid.len()));
    if range.end - range.start > opts.max_points {
        let max = opts.max_points.max(1);
        // Shard sizes differ by at most one point: n shards fit when ceil(len / n) <= max.
        return Err(ScanError::TooManyPoints {
            points: range.end - range.start,
            max: opts.max_points,
            shards: grid.len().div_ceil(max),
        });
    }
    let pairs = opts.sign_changes;
    // Strides of the axes whose neighbours are compared.
    let strides: Vec<u64> = if pairs {
        grid.axes()
            .iter()
            .zip(grid.strides())
            .filter(|(a, _)| a.count > 1)
            .map(|(_, s)| *s)
            .collect()
    } else {
        Vec::new()
    };
    let widest = strides
        .iter()
        .copied()
        .filter(|s| *s <= opts.max_halo)
        .max()
        .unwrap_or(0);
    let slice = range.end - range.start;
    let chunk = opts.chunk_len.unwrap_or_else(|| auto_chunk(widest, slice));
    let halo = best_halo(&strides, chunk, opts.max_halo);
    let n_chunks = slice.div_ceil(chunk);
    let bins = HistBins::new(&opts.histogram);
    let naxes = grid.axes().len();
    let separate_det = pairs && !opts.measure.is_signed();
    let acc = (0..n_chunks)
        .into_par_iter()
        .fold(
            || Worker {
                robot,
                grid,
                eval: Evaluator::new(opts.measure, model),
                separate_det,
                plain_det: opts.measure == Measure::Det,
                vals: Vec::new(),
                dets: Vec::new(),
                held: (0, 0),
                classes: Vec::new(),
                mixed_signs: false,
                q: vec![0.0; model.dof()],
                row: Vec::new(),
                digits: Vec::with_capacity(naxes),
                acc: Acc::new(opts, naxes),
            },
            |mut w, c| {
                if cancel.load(AtomicOrdering::Relaxed) {
                    return w;
                }
                let lo = range.start + c * chunk;
                let hi = (lo + chunk).min(range.end);
                if w.chunk(lo, hi, halo, pairs, opts.threshold, &bins, cancel) {
                    progress(hi - lo);
                }
                w
            },
        )
        .map(|w| w.acc)
        .reduce(|| Acc::new(opts, naxes), Acc::merge);
    let result = acc.finish(setup);
    if result.points < slice {
        return Err(ScanError::Cancelled {
            partial: Box::new(result),
        });
    }
    Ok(result)
}

impl ScanResult {
    /// Number of points of the whole grid.
    pub fn grid_len(&self) -> u64 {
        self.setup.grid.len()
    }

    /// Whether the result covers the whole grid.
    pub fn is_complete(&self) -> bool {
        self.coverage == [[0, self.grid_len()]] || (self.grid_len() == 0 && self.points == 0)
    }

    /// Merges `other` (another shard of the same scan) into `self`: exactly the result a single
    /// run over both slices gives. Errors if the setups differ or the coverages overlap.
    pub fn merge(&mut self, other: ScanResult) -> Result<(), ScanError> {
        check_same_setup(&self.setup, &other.setup)?;
        // Both coverages are sorted and disjoint; check the union for overlaps.
        let mut all: Vec<([u64; 2], bool)> = self
            .coverage
            .iter()
            .map(|r| (*r, false))
            .chain(other.coverage.iter().map(|r| (*r, true)))
            .collect();
        all.sort_unstable_by_key(|(r, _)| *r);
        for w in all.windows(2) {
            if w[1].0[0] < w[0].0[1] {
                return Err(ScanError::Overlap {
                    a: w[0].0,
                    b: w[1].0,
                });
            }
        }
        let mut coverage = std::mem::take(&mut self.coverage);
        coverage.extend(other.coverage);
        self.coverage = coalesce(coverage);
        self.points += other.points;
        self.non_finite += other.non_finite;
        if let Some(m) = other.min
            && self
                .min
                .as_ref()
                .is_none_or(|s| point_key(&m) < point_key(s))
        {
            self.min = Some(m);
        }
        if let Some(m) = other.max
            && self.max.as_ref().is_none_or(|s| {
                let (a, b) = (m.value.abs(), s.value.abs());
                a > b || (a == b && m.index < s.index)
            })
        {
            self.max = Some(m);
        }
        self.below_threshold += other.below_threshold;
        self.below = smallest_union(
            std::mem::take(&mut self.below),
            other.below,
            self.setup.max_listed,
            point_key,
        );
        self.sign_changes += other.sign_changes;
        for (a, b) in self
            .sign_changes_per_axis
            .iter_mut()
            .zip(other.sign_changes_per_axis)
        {
            *a += b;
        }
        self.brackets = smallest_union(
            std::mem::take(&mut self.brackets),
            other.brackets,
            self.setup.max_brackets,
            bracket_key,
        );
        let h = &mut self.histogram;
        h.zero += other.histogram.zero;
        h.underflow += other.histogram.underflow;
        h.overflow += other.histogram.overflow;
        for (a, b) in h.counts.iter_mut().zip(other.histogram.counts) {
            *a += b;
        }
        Ok(())
    }

    /// Merges any number of shard results (in any order).
    pub fn merge_all(
        results: impl IntoIterator<Item = ScanResult>,
    ) -> Result<ScanResult, ScanError> {
        let mut it = results.into_iter();
        let mut acc = it.next().ok_or(ScanError::NothingToMerge)?;
        for r in it {
            acc.merge(r)?;
        }
        Ok(acc)
    }

    /// Pretty JSON (lossless for every `f64`).
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("scan results contain only finite numbers")
    }

    /// Reads a result written by [`ScanResult::to_json`], checking its internal consistency
    /// (see [`ScanResult::validate`]): a shard file edited by hand or truncated is refused with
    /// the field that is wrong, so `kin merge` never reports numbers no scan produced.
    pub fn from_json(text: &str) -> Result<ScanResult, ScanError> {
        let r: ScanResult =
            serde_json::from_str(text).map_err(|e| ScanError::Json(e.to_string()))?;
        r.validate().map_err(ScanError::Inconsistent)?;
        Ok(r)
    }

    /// Checks every field against the grid and setup the result claims: counts within the
    /// points covered, listed points inside the coverage with their exact grid joint vectors,
    /// lists sorted and as long as the counts and bounds say, histogram totals equal to the
    /// finite values, brackets between true neighbours with opposite signs. Returns what is
    /// wrong.
    pub fn validate(&self) -> Result<(), String> {
        let setup = &self.setup;
        let grid = &setup.grid;
        let len = grid.len();
        let naxes = grid.axes().len();
        if setup.robot != grid.robot() {
            return Err(format!(
                "setup names robot `{}` but its grid is for `{}`",
                setup.robot,
                grid.robot()
            ));
        }
        if !(setup.threshold.is_finite() && setup.threshold >= 0.0) {
            return Err(format!(
                "threshold {} is not a finite number >= 0",
                setup.threshold
            ));
        }
        if setup.max_listed > MAX_LISTED || setup.max_brackets > MAX_LISTED {
            return Err(format!(
                "list bounds max_listed = {}, max_brackets = {} exceed {MAX_LISTED}",
                setup.max_listed, setup.max_brackets
            ));
        }
        setup.histogram.validate().map_err(|e| e.to_string())?;
        if self.histogram.spec != setup.histogram
            || self.histogram.counts.len() != setup.histogram.bins as usize
        {
            return Err("histogram bins differ from the setup".into());
        }
        // Coverage: sorted, disjoint, coalesced ranges inside the grid.
        if coalesce(self.coverage.clone()) != self.coverage
            || self.coverage.iter().any(|c| c[0] >= c[1])
        {
            return Err("coverage is not a sorted list of disjoint, non-empty ranges".into());
        }
        if self.coverage.last().is_some_and(|c| c[1] > len) {
            return Err(format!("coverage extends past the grid's {len} points"));
        }
        let covered: u64 = self.coverage.iter().map(|c| c[1] - c[0]).sum();
        if covered != self.points {
            return Err(format!(
                "points = {} but the coverage holds {covered}",
                self.points
            ));
        }
        let covers = |i: u64| {
            let k = self.coverage.partition_point(|c| c[1] <= i);
            k < self.coverage.len() && self.coverage[k][0] <= i
        };
        let finite = self.points.checked_sub(self.non_finite).ok_or_else(|| {
            format!(
                "non_finite = {} exceeds the {} points covered",
                self.non_finite, self.points
            )
        })?;
        if self.below_threshold > finite {
            return Err(format!(
                "below_threshold = {} exceeds the {finite} finite values",
                self.below_threshold
            ));
        }
        // A listed point must be the grid's own point, inside the coverage.
        let check_point = |what: &str, p: &GridPoint| -> Result<(), String> {
            if p.index >= len || !covers(p.index) {
                return Err(format!("{what} index {} is outside the coverage", p.index));
            }
            let q = grid.point(p.index).map_err(|e| e.to_string())?;
            if p.q.len() != q.len() || p.q.iter().zip(&q).any(|(a, b)| a.to_bits() != b.to_bits()) {
                return Err(format!(
                    "{what} at index {} does not have that grid point's joint values",
                    p.index
                ));
            }
            if !p.value.is_finite() {
                return Err(format!(
                    "{what} at index {} has a non-finite value",
                    p.index
                ));
            }
            Ok(())
        };
        match (&self.min, &self.max) {
            (None, None) if finite == 0 => {}
            (Some(min), Some(max)) if finite > 0 => {
                check_point("min", min)?;
                check_point("max", max)?;
                if min.value.abs() > max.value.abs() {
                    return Err("min |value| exceeds max |value|".into());
                }
                if (min.value.abs() < setup.threshold) != (self.below_threshold > 0) {
                    return Err(format!(
                        "min |value| = {:e} and below_threshold = {} disagree about threshold {:e}",
                        min.value.abs(),
                        self.below_threshold,
                        setup.threshold
                    ));
                }
            }
            _ => {
                return Err(format!(
                    "min/max must be present exactly when there are finite values ({finite})"
                ));
            }
        }
        let expected_below = self.below_threshold.min(setup.max_listed as u64);
        if self.below.len() as u64 != expected_below {
            return Err(format!(
                "{} listed points, but below_threshold = {} with max_listed = {} means {expected_below}",
                self.below.len(),
                self.below_threshold,
                setup.max_listed
            ));
        }
        for p in &self.below {
            check_point("listed point", p)?;
            if p.value.abs() >= setup.threshold {
                return Err(format!(
                    "listed point at index {} has |value| {:e}, not below the threshold {:e}",
                    p.index,
                    p.value.abs(),
                    setup.threshold
                ));
            }
        }
        if self
            .below
            .windows(2)
            .any(|w| point_key(&w[0]) >= point_key(&w[1]))
        {
            return Err("listed points are not sorted by (|value|, index)".into());
        }
        if let (Some(min), Some(first)) = (&self.min, self.below.first())
            && point_key(first) != point_key(min)
        {
            return Err("the first listed point is not the minimum".into());
        }
        // Sign changes.
        if self.sign_changes_per_axis.len() != naxes {
            return Err(format!(
                "{} per-axis sign-change counts for {naxes} axes",
                self.sign_changes_per_axis.len()
            ));
        }
        let total = self
            .sign_changes_per_axis
            .iter()
            .try_fold(0u64, |acc, &c| acc.checked_add(c));
        if total != Some(self.sign_changes) {
            return Err("sign_changes is not the sum of the per-axis counts".into());
        }
        for (a, &c) in self.sign_changes_per_axis.iter().enumerate() {
            let axis = &grid.axes()[a];
            // Each pair is counted at its lower point, one per covered point at most; none
            // along a single-valued axis, none when sign changes were off.
            if c > finite || (axis.count < 2 && c > 0) || (!setup.sign_changes && c > 0) {
                return Err(format!(
                    "{c} sign changes along `{}` is impossible for this coverage",
                    axis.name
                ));
            }
        }
        let expected_brackets = self.sign_changes.min(setup.max_brackets as u64);
        if self.brackets.len() as u64 != expected_brackets {
            return Err(format!(
                "{} brackets, but sign_changes = {} with max_brackets = {} means {expected_brackets}",
                self.brackets.len(),
                self.sign_changes,
                setup.max_brackets
            ));
        }
        for b in &self.brackets {
            if b.axis >= naxes {
                return Err(format!("bracket axis {} out of range", b.axis));
            }
            let axis = &grid.axes()[b.axis];
            let stride = grid.strides()[b.axis];
            if b.joint != axis.name
                || b.lower.index >= len
                || grid.digit(b.lower.index, b.axis) + 1 >= axis.count
                || b.upper.index != b.lower.index + stride
            {
                return Err(format!(
                    "bracket at index {} along `{}` does not join two grid neighbours",
                    b.lower.index, b.joint
                ));
            }
            check_point("bracket", &b.lower)?;
            // The upper point may lie past a shard's end (its det is evaluated there too).
            let q = grid.point(b.upper.index).map_err(|e| e.to_string())?;
            if b.upper.q.len() != q.len()
                || b.upper
                    .q
                    .iter()
                    .zip(&q)
                    .any(|(x, y)| x.to_bits() != y.to_bits())
                || !b.upper.value.is_finite()
            {
                return Err(format!(
                    "bracket upper point at index {} is not that grid point",
                    b.upper.index
                ));
            }
            let (lo, up) = (b.lower.value, b.upper.value);
            // The scan's own definition of a sign change (zeros never count).
            let opposite = (lo > 0.0 && up < 0.0) || (lo < 0.0 && up > 0.0);
            if !opposite {
                return Err(format!(
                    "bracket at index {} has no sign change ({:e}, {:e})",
                    b.lower.index, b.lower.value, b.upper.value
                ));
            }
        }
        if self
            .brackets
            .windows(2)
            .any(|w| bracket_key(&w[0]) >= bracket_key(&w[1]))
        {
            return Err("brackets are not sorted".into());
        }
        // Histogram: every finite value is in exactly one bucket.
        let h = &self.histogram;
        let buckets = [h.zero, h.underflow, h.overflow]
            .into_iter()
            .chain(h.counts.iter().copied())
            .try_fold(0u64, |acc, c| acc.checked_add(c));
        if buckets != Some(finite) {
            return Err(format!(
                "the histogram holds {} values, but {finite} finite values were scanned",
                buckets.map_or("more than 2^64".to_string(), |b| b.to_string())
            ));
        }
        Ok(())
    }
}

fn check_same_setup(a: &ScanSetup, b: &ScanSetup) -> Result<(), ScanError> {
    let what = if a.robot != b.robot {
        format!("robots (`{}` vs `{}`)", a.robot, b.robot)
    } else if a.grid != b.grid {
        format!("grids ({} vs {})", a.grid.describe(), b.grid.describe())
    } else if a.measure != b.measure {
        format!(
            "measures ({} vs {})",
            describe_measure(&a.measure),
            describe_measure(&b.measure)
        )
    } else if a.threshold != b.threshold {
        format!("thresholds ({} vs {})", a.threshold, b.threshold)
    } else if a.histogram != b.histogram {
        let h =
            |h: &HistogramSpec| format!("[{}, {}) in {} bins", h.log10_min, h.log10_max, h.bins);
        format!("histograms ({} vs {})", h(&a.histogram), h(&b.histogram))
    } else if a != b {
        "list bounds or sign-change settings".to_string()
    } else {
        return Ok(());
    };
    Err(ScanError::MergeMismatch(what))
}

/// `det`, or `sigma-min (length scale 0.5 m)`: a measure as a user named it.
fn describe_measure(m: &Measure) -> String {
    match m {
        Measure::Det => "det".into(),
        Measure::SigmaMin { length_scale }
        | Measure::InverseCondition { length_scale }
        | Measure::Manipulability { length_scale } => {
            format!("{} (length scale {length_scale} m)", m.name())
        }
    }
}

fn smallest_union<T>(a: Vec<T>, b: Vec<T>, cap: usize, key: fn(&T) -> Key) -> Vec<T> {
    let mut all: Vec<(Key, T)> = a.into_iter().chain(b).map(|x| (key(&x), x)).collect();
    all.sort_by_key(|x| x.0);
    all.truncate(cap);
    all.into_iter().map(|(_, x)| x).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::interpreter::DhRobot;
    use crate::singularity::grid::AngleUnit;
    use crate::test_support::robot;
    use std::sync::atomic::AtomicU64;

    /// Brute force over every point and every neighbour pair, for comparison.
    fn brute(r: &DhRobot, g: &Grid, threshold: f64) -> (u64, u64, Vec<u64>, u64) {
        let mut below = 0;
        let mut signs = 0;
        let mut per_axis = vec![0; g.axes().len()];
        let mut argmin = (f64::INFINITY, 0);
        for i in 0..g.len() {
            let d = r.det(&g.point(i).unwrap()).unwrap();
            if d.abs() < threshold {
                below += 1;
            }
            if d.abs() < argmin.0 {
                argmin = (d.abs(), i);
            }
            for (a, count) in per_axis.iter_mut().enumerate() {
                if let Some(j) = g.neighbor(i, a) {
                    let e = r.det(&g.point(j).unwrap()).unwrap();
                    if d * e < 0.0 {
                        signs += 1;
                        *count += 1;
                    }
                }
            }
        }
        (below, signs, per_axis, argmin.1)
    }

    /// The scan done point by point in index order on one thread ([`Acc::add_point`],
    /// [`Acc::add_pair`], a fresh evaluation for every neighbour): what the chunked, buffered,
    /// parallel scan must reproduce exactly.
    fn point_by_point(r: &DhRobot, g: &Grid, opts: &ScanOptions, setup: ScanSetup) -> ScanResult {
        let range = opts.shard.map_or(0..g.len(), |s| s.range(g.len()));
        let bins = HistBins::new(&opts.histogram);
        let mut acc = Acc::new(opts, g.axes().len());
        let mut eval = Evaluator::new(opts.measure, r.model());
        for i in range.clone() {
            let q = g.point(i).unwrap();
            acc.add_point(i, eval.eval(r, &q), opts.threshold, &bins);
            if opts.sign_changes {
                let a = r.det_unchecked(&q);
                for axis in 0..g.axes().len() {
                    if let Some(j) = g.neighbor(i, axis) {
                        let b = r.det_unchecked(&g.point(j).unwrap());
                        acc.add_pair(i, axis, a, b);
                    }
                }
            }
        }
        acc.coverage = vec![[range.start, range.end]];
        acc.points = range.end - range.start;
        acc.finish(setup)
    }

    /// Everything an accumulator holds about points, as comparable bits.
    #[allow(clippy::type_complexity)]
    fn point_summary(
        acc: Acc,
    ) -> (
        u64,
        [Option<(u64, u64, u64)>; 2],
        u64,
        Vec<(u64, u64)>,
        Vec<u64>,
    ) {
        let key = |m: Option<(Key, f64)>| m.map(|(k, v)| (k.value.to_bits(), k.index, v.to_bits()));
        (
            acc.non_finite,
            [key(acc.min), key(acc.max)],
            acc.below_count,
            acc.below
                .into_sorted()
                .into_iter()
                .map(|(i, v)| (i, v.to_bits()))
                .collect(),
            acc.hist,
        )
    }

    #[test]
    fn add_run_equals_add_point_on_awkward_values() {
        let spec = HistogramSpec::default();
        let e = spec.linear_edge(7);
        let awkward = [
            f64::NAN,
            0.3,
            -0.0,
            0.0,
            f64::INFINITY,
            -f64::INFINITY,
            5e-324,
            -2e-7,
            2e-7,
            e,
            -e,
            f64::from_bits(e.to_bits() - 1),
            1e300,
            -f64::MAX,
            0.3,
            -0.3,
            f64::NAN,
            1e-17,
            4e-6,
        ];
        for spec in [
            spec,
            HistogramSpec {
                log10_min: -9.0,
                log10_max: 1.0,
                bins: 900,
            },
        ] {
            let opts = ScanOptions {
                threshold: 1e-6,
                max_listed: 3,
                histogram: spec,
                ..ScanOptions::default()
            };
            let bins = HistBins::new(&spec);
            // Rows of every length and offset, in two orders of arrival.
            for split in 0..awkward.len() {
                for rev in [false, true] {
                    let mut run = Acc::new(&opts, 1);
                    let mut point = Acc::new(&opts, 1);
                    let (a, b) = awkward.split_at(split);
                    let parts = if rev {
                        [(split as u64, b), (0, a)]
                    } else {
                        [(0, a), (split as u64, b)]
                    };
                    for (first, vals) in parts {
                        run.add_run(first, vals, opts.threshold, &bins);
                        for (t, &v) in vals.iter().enumerate() {
                            point.add_point(first + t as u64, v, opts.threshold, &bins);
                        }
                    }
                    assert_eq!(
                        point_summary(run),
                        point_summary(point),
                        "split {split}, {spec:?}"
                    );
                }
            }
        }
    }

    /// Rows spanning many histogram edges (a sweep over 30 decades, the edges themselves and
    /// their neighbours, zeros, NaN and infinities sprinkled in): the edge-count histogram of
    /// [`Acc::add_run`] equals the slot-by-slot one of [`Acc::add_point`].
    #[test]
    fn add_run_equals_add_point_on_rows_across_many_edges() {
        for spec in [
            HistogramSpec::default(),
            HistogramSpec {
                log10_min: -9.0,
                log10_max: 1.0,
                bins: 900,
            },
            HistogramSpec {
                log10_min: -3.0,
                log10_max: -2.0,
                bins: 1,
            },
        ] {
            let opts = ScanOptions {
                threshold: 1e-4,
                max_listed: 5,
                histogram: spec,
                ..ScanOptions::default()
            };
            let bins = HistBins::new(&spec);
            let mut vals: Vec<f64> = (0..2000)
                .map(|t| {
                    let v = 10f64.powf(-22.0 + 0.015 * f64::from(t));
                    if t % 3 == 0 { -v } else { v }
                })
                .collect();
            for b in 0..=spec.bins {
                let e = spec.linear_edge(b);
                vals.extend([
                    e,
                    -e,
                    f64::from_bits(e.to_bits() - 1),
                    f64::from_bits(e.to_bits() + 1),
                ]);
            }
            for (t, special) in [0.0, -0.0, f64::NAN, f64::INFINITY, -f64::INFINITY]
                .into_iter()
                .enumerate()
            {
                vals.insert(37 * t + 11, special);
                vals.insert(vals.len() - 5 * t, special);
            }
            for row in [1usize, 3, 7, 101, 4096] {
                let mut run = Acc::new(&opts, 1);
                let mut point = Acc::new(&opts, 1);
                for (r, chunk) in vals.chunks(row).enumerate() {
                    let first = (r * row) as u64;
                    run.add_run(first, chunk, opts.threshold, &bins);
                    for (t, &v) in chunk.iter().enumerate() {
                        point.add_point(first + t as u64, v, opts.threshold, &bins);
                    }
                }
                assert_eq!(
                    point_summary(run),
                    point_summary(point),
                    "row {row}, {spec:?}"
                );
            }
        }
    }

    #[test]
    fn buffered_scan_equals_the_point_by_point_scan() {
        let r = robot("articulated-duj");
        let g = Grid::parse(
            r.model(),
            "theta3=-3:3:0.25,theta5=-50:50:5,theta6=-50:50:12.5",
            "theta2=4,theta4=57",
            AngleUnit::Degrees,
        )
        .unwrap();
        let cancel = AtomicBool::new(false);
        let fine = HistogramSpec {
            log10_min: -9.0,
            log10_max: 1.0,
            bins: 900,
        };
        let base = ScanOptions {
            threshold: 2e-2,
            max_listed: 17,
            max_brackets: 9,
            ..ScanOptions::default()
        };
        let variants = [
            base.clone(),
            ScanOptions {
                chunk_len: Some(1),
                max_halo: 1,
                ..base.clone()
            },
            ScanOptions {
                chunk_len: Some(33),
                max_halo: 40,
                histogram: fine,
                ..base.clone()
            },
            ScanOptions {
                chunk_len: Some(250),
                shard: Some(Shard::new(1, 3).unwrap()),
                ..base.clone()
            },
            ScanOptions {
                measure: Measure::SigmaMin { length_scale: 0.5 },
                threshold: 0.05,
                chunk_len: Some(97),
                ..base.clone()
            },
            ScanOptions {
                sign_changes: false,
                chunk_len: Some(64),
                ..base
            },
        ];
        for opts in variants {
            let res = scan(&r, &g, &opts, &|_| {}, &cancel).unwrap();
            let want = point_by_point(&r, &g, &opts, res.setup.clone());
            assert!(res.sign_changes > 0 || !opts.sign_changes);
            assert!(res.below_threshold > 0);
            assert_eq!(res, want, "{opts:?}");
        }
    }

    #[test]
    fn scan_matches_brute_force_with_every_chunking() {
        // Articulated arm around its elbow: det changes sign across theta3 ~ 0.
        let r = robot("articulated-duj");
        let g = Grid::parse(
            r.model(),
            "theta3=-3:3:0.5,theta5=-50:50:10,theta6=-50:50:25",
            "theta2=4,theta4=57",
            AngleUnit::Degrees,
        )
        .unwrap();
        let (below, signs, per_axis, argmin) = brute(&r, &g, 1e-3);
        assert!(signs > 0, "the grid must cross a singular surface");
        let cancel = AtomicBool::new(false);
        let mut reference: Option<ScanResult> = None;
        for (chunk, halo) in [
            (None, 1 << 16),
            (Some(1), 1),
            (Some(7), 5),
            (Some(100), 1 << 16),
        ] {
            let opts = ScanOptions {
                threshold: 1e-3,
                chunk_len: chunk,
                max_halo: halo,
                max_listed: 5,
                max_brackets: 3,
                ..ScanOptions::default()
            };
            let done = AtomicU64::new(0);
            let res = scan(
                &r,
                &g,
                &opts,
                &|n| {
                    done.fetch_add(n, AtomicOrdering::Relaxed);
                },
                &cancel,
            )
            .unwrap();
            assert_eq!(done.load(AtomicOrdering::Relaxed), g.len());
            assert_eq!(res.points, g.len());
            assert!(res.is_complete());
            assert_eq!(res.below_threshold, below);
            assert_eq!(res.sign_changes, signs);
            assert_eq!(res.sign_changes_per_axis, per_axis);
            assert_eq!(res.min.as_ref().unwrap().index, argmin);
            let hist_total: u64 = res.histogram.counts.iter().sum::<u64>()
                + res.histogram.zero
                + res.histogram.underflow
                + res.histogram.overflow;
            assert_eq!(hist_total, g.len());
            for b in &res.brackets {
                assert!(b.lower.value * b.upper.value < 0.0);
                assert_eq!(r.det(&b.lower.q).unwrap(), b.lower.value);
                assert_eq!(r.det(&b.upper.q).unwrap(), b.upper.value);
            }
            if let Some(reference) = &reference {
                assert_eq!(
                    &res, reference,
                    "chunking {chunk:?}/{halo} changed the result"
                );
            } else {
                reference = Some(res);
            }
        }
    }

    #[test]
    fn histogram_bins_match_the_edge_definition() {
        let mut x = 0x1234_5678_u64;
        let mut next = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x
        };
        for spec in [
            HistogramSpec::default(),
            HistogramSpec {
                log10_min: -3.3,
                log10_max: 2.9,
                bins: 7,
            },
            HistogramSpec {
                log10_min: -300.0,
                log10_max: 300.0,
                bins: 1,
            },
        ] {
            let bins = HistBins::new(&spec);
            let reference = |v: f64| -> i64 {
                let e: Vec<f64> = (0..=spec.bins).map(|b| spec.linear_edge(b)).collect();
                if v < e[0] {
                    -1
                } else {
                    (0..spec.bins as usize)
                        .find(|&b| v < e[b + 1])
                        .map_or(spec.bins as i64, |b| b as i64)
                }
            };
            let mut values: Vec<f64> = (0..=spec.bins)
                .flat_map(|b| {
                    let e = spec.linear_edge(b);
                    [
                        e,
                        f64::from_bits(e.to_bits() - 1),
                        f64::from_bits(e.to_bits() + 1),
                    ]
                })
                .collect();
            values.extend([f64::MIN_POSITIVE, 5e-324, f64::MAX, 1.0, 0.2]);
            for _ in 0..20000 {
                // Random positive finite doubles over the whole exponent range.
                let v = f64::from_bits(next() >> 2);
                if v.is_finite() && v > 0.0 {
                    values.push(v);
                }
                values.push(10f64.powf(-20.0 + 26.0 * (next() >> 11) as f64 / (1u64 << 53) as f64));
            }
            for v in values {
                assert_eq!(bins.bin(v), reference(v), "{v:e} in {spec:?}");
            }
        }
    }

    #[test]
    fn cancel_returns_a_partial_mergeable_result() {
        let r = robot("cylindrical2-duj");
        let g = Grid::parse(
            r.model(),
            "theta5=-50:50:5,theta6=-50:50:5",
            "r=0.5",
            AngleUnit::Degrees,
        )
        .unwrap();
        let cancel = AtomicBool::new(true);
        let e = scan(&r, &g, &ScanOptions::default(), &|_| {}, &cancel).unwrap_err();
        let ScanError::Cancelled { partial } = e else {
            panic!("expected Cancelled, got {e:?}")
        };
        assert_eq!(partial.points, 0);
        assert!(!partial.is_complete());
        // Cancelling from the progress callback after the first chunk.
        let cancel = AtomicBool::new(false);
        let opts = ScanOptions {
            chunk_len: Some(16),
            ..ScanOptions::default()
        };
        let e = scan(
            &r,
            &g,
            &opts,
            &|_| cancel.store(true, AtomicOrdering::Relaxed),
            &cancel,
        )
        .unwrap_err();
        let ScanError::Cancelled { partial } = e else {
            panic!()
        };
        assert!(partial.points > 0 && partial.points < g.len());
        let covered: u64 = partial.coverage.iter().map(|c| c[1] - c[0]).sum();
        assert_eq!(covered, partial.points);
    }

    #[test]
    fn bad_options_are_typed_errors() {
        let r = robot("cylindrical2-duj");
        let other = robot("spherical-duj");
        let g = Grid::parse(r.model(), "theta5=0:10:5", "r=0.5", AngleUnit::Degrees).unwrap();
        let c = AtomicBool::new(false);
        let run = |o: ScanOptions| scan(&r, &g, &o, &|_| {}, &c).unwrap_err();
        assert_eq!(
            run(ScanOptions {
                threshold: -1.0,
                ..Default::default()
            }),
            ScanError::BadThreshold(-1.0)
        );
        assert!(matches!(
            run(ScanOptions {
                measure: Measure::SigmaMin { length_scale: -2.0 },
                ..Default::default()
            }),
            ScanError::Measure(MeasureError::BadLengthScale(l)) if l == -2.0
        ));
        assert!(matches!(
            run(ScanOptions {
                histogram: HistogramSpec {
                    log10_min: 1.0,
                    log10_max: 1.0,
                    bins: 3
                },
                ..Default::default()
            }),
            ScanError::BadHistogram(_)
        ));
        assert!(matches!(
            run(ScanOptions {
                chunk_len: Some(0),
                ..Default::default()
            }),
            ScanError::BadOption {
                name: "chunk_len",
                ..
            }
        ));
        let e = scan(&other, &g, &ScanOptions::default(), &|_| {}, &c).unwrap_err();
        assert!(matches!(e, ScanError::GridMismatch { .. }));
        assert!(e.to_string().contains("cylindrical2-duj"));
    }

    #[test]
    fn merge_rejects_overlaps_and_mismatches() {
        let r = robot("cylindrical2-duj");
        let g = Grid::parse(r.model(), "theta5=-50:50:10", "r=0.5", AngleUnit::Degrees).unwrap();
        let c = AtomicBool::new(false);
        let shard = |k| ScanOptions {
            shard: Some(Shard::new(k, 2).unwrap()),
            ..Default::default()
        };
        let s0 = scan(&r, &g, &shard(0), &|_| {}, &c).unwrap();
        let mut twice = s0.clone();
        assert!(matches!(
            twice.merge(s0.clone()),
            Err(ScanError::Overlap { .. })
        ));
        let other = scan(
            &r,
            &g,
            &ScanOptions {
                threshold: 0.5,
                ..shard(1)
            },
            &|_| {},
            &c,
        )
        .unwrap();
        let mut a = s0.clone();
        let e = a.merge(other).unwrap_err();
        assert!(e.to_string().contains("thresholds"), "{e}");
        assert_eq!(
            ScanResult::merge_all(Vec::new()),
            Err(ScanError::NothingToMerge)
        );
        let json = s0.to_json();
        assert_eq!(ScanResult::from_json(&json).unwrap(), s0);
        assert!(matches!(
            ScanResult::from_json("{"),
            Err(ScanError::Json(_))
        ));
    }

    /// Tampered or truncated shard files are refused by `from_json`, naming the field.
    #[test]
    fn from_json_checks_every_field_against_the_grid() {
        let r = robot("articulated-duj");
        let g = Grid::parse(
            r.model(),
            "theta3=-3:3:0.5,theta5=-50:50:10",
            "theta2=4,theta4=57",
            AngleUnit::Degrees,
        )
        .unwrap();
        let cancel = AtomicBool::new(false);
        let opts = ScanOptions {
            threshold: 1e-2,
            max_listed: 4,
            max_brackets: 3,
            shard: Some(Shard::new(1, 2).unwrap()),
            ..ScanOptions::default()
        };
        let res = scan(&r, &g, &opts, &|_| {}, &cancel).unwrap();
        assert!(res.below_threshold > 0 && res.sign_changes > 0, "{res:?}");
        let good: serde_json::Value = serde_json::from_str(&res.to_json()).unwrap();
        assert_eq!(ScanResult::from_json(&good.to_string()).unwrap(), res);
        let refused = |edit: &dyn Fn(&mut serde_json::Value), needle: &str| {
            let mut v = good.clone();
            edit(&mut v);
            let e = ScanResult::from_json(&v.to_string())
                .unwrap_err()
                .to_string();
            assert!(e.contains(needle), "expected {needle:?} in {e}");
        };
        let points = res.points;
        refused(
            &|v| v["below_threshold"] = (points + 1).into(),
            "below_threshold",
        );
        refused(
            &|v| v["non_finite"] = 1_000_000.into(),
            "non_finite = 1000000",
        );
        refused(&|v| v["min"]["q"][0] = 1e308.into(), "min at index");
        refused(
            &|v| v["min"]["index"] = 0.into(),
            "min index 0 is outside the coverage",
        );
        refused(
            &|v| v["max"]["value"] = 0.0.into(),
            "min |value| exceeds max",
        );
        refused(
            &|v| v["below"][0]["value"] = 5.0.into(),
            "not below the threshold",
        );
        refused(
            &|v| {
                let first = v["below"][0].clone();
                v["below"].as_array_mut().unwrap().push(first);
            },
            "listed points",
        );
        refused(
            &|v| v["histogram"]["zero"] = 7.into(),
            "the histogram holds",
        );
        refused(&|v| v["sign_changes"] = 999.into(), "sum of the per-axis");
        refused(
            &|v| {
                v["sign_changes"] = 10_000.into();
                v["sign_changes_per_axis"][0] = 10_000.into();
                v["sign_changes_per_axis"][1] = 0.into();
            },
            "impossible",
        );
        refused(
            &|v| v["brackets"][0]["upper"]["value"] = 1.0.into(),
            "no sign change",
        );
        refused(
            &|v| v["brackets"][0]["upper"]["index"] = 0.into(),
            "neighbours",
        );
        refused(&|v| v["points"] = 1.into(), "coverage holds");
        refused(
            &|v| v["coverage"][0][1] = (g.len() + 5).into(),
            "past the grid",
        );
        refused(&|v| v["setup"]["threshold"] = (-1.0).into(), "threshold");
        refused(
            &|v| v["setup"]["max_listed"] = 2_000_000.into(),
            "list bounds",
        );
    }

    #[test]
    fn too_many_points_names_the_shards_needed() {
        let r = robot("articulated-duj");
        let g = Grid::parse(r.model(), "theta3=0:99:1", "", AngleUnit::Degrees).unwrap();
        let cancel = AtomicBool::new(false);
        let opts = ScanOptions {
            max_points: 30,
            ..ScanOptions::default()
        };
        let e = scan(&r, &g, &opts, &|_| {}, &cancel).unwrap_err();
        assert_eq!(
            e,
            ScanError::TooManyPoints {
                points: 100,
                max: 30,
                shards: 4
            }
        );
        assert!(e.to_string().contains("--shard k/4"), "{e}");
        // Each of the 4 shards fits.
        for k in 0..4 {
            let opts = ScanOptions {
                shard: Some(Shard::new(k, 4).unwrap()),
                ..opts.clone()
            };
            assert!(scan(&r, &g, &opts, &|_| {}, &cancel).is_ok());
        }
    }
}
