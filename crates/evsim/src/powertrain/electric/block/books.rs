//! A block's books four steps at a time, a step a lane (AVX2 only): the pack's flows
//! (`StepConstants::flows`) and the books (`totals::book_drive`, `totals::book_pack`) of four
//! consecutive steps of one run, each step adding to its own part of the sums (see `totals`).

use super::battery::{BookColumns, FlowColumns};
use super::BLOCK;
use crate::components::battery::StepConstants;
use crate::lane::{Avx2 as Avx, F64x4 as V, Wide};
use crate::run::totals::{at, PARTS};
use crate::run::totals::{book_drive, book_pack, DriveFigures};

/// Steps booked at once, one to each part of the sums.
const LANES: usize = PARTS;

/// Books `groups` groups of four rows of `cols` from row `first` on, whose first step adds to
/// part 0, into `parts` (and their terminal voltages and powers into `out`). False, with
/// nothing booked, where the CPU lacks AVX2.
pub(super) fn book_rows(
    cols: &BookColumns<'_>,
    first: usize,
    groups: usize,
    parts: &mut [[f64; at::SUMS]; PARTS],
    out: Option<&mut FlowColumns>,
) -> bool {
    let Some(avx) = Avx::detect() else {
        return false;
    };
    // SAFETY: `avx` proves that the CPU has AVX2.
    unsafe { compiled(avx, cols, first, groups, parts, out) };
    true
}

#[target_feature(enable = "avx2")]
fn compiled(
    avx: Avx,
    cols: &BookColumns<'_>,
    first: usize,
    groups: usize,
    parts: &mut [[f64; at::SUMS]; PARTS],
    out: Option<&mut FlowColumns>,
) {
    match cols.k.active() {
        0 => rows::<0>(avx, cols, first, groups, parts, out),
        1 => rows::<1>(avx, cols, first, groups, parts, out),
        _ => rows::<2>(avx, cols, first, groups, parts, out),
    }
}

/// Four numbers of `x` from row `j` on.
///
/// # Safety
/// `j + LANES <= x.len()`.
#[inline(always)]
unsafe fn at(x: &[f64], j: usize) -> &[f64; LANES] {
    debug_assert!(j + LANES <= x.len());
    // SAFETY: the caller's rows lie within `x`.
    unsafe { &*x.as_ptr().add(j).cast::<[f64; LANES]>() }
}

/// [`at`] to write.
///
/// # Safety
/// `j + LANES <= x.len()`.
#[inline(always)]
unsafe fn at_mut(x: &mut [f64], j: usize) -> &mut [f64; LANES] {
    debug_assert!(j + LANES <= x.len());
    // SAFETY: the caller's rows lie within `x`.
    unsafe { &mut *x.as_mut_ptr().add(j).cast::<[f64; LANES]>() }
}

#[inline(always)]
fn rows<const A: usize>(
    avx: Avx,
    cols: &BookColumns<'_>,
    first: usize,
    groups: usize,
    parts: &mut [[f64; at::SUMS]; PARTS],
    mut out: Option<&mut FlowColumns>,
) {
    let (c, p, k) = (cols.chain, cols.pack, cols.k);
    // Every row read or written below lies within the block's columns (the RC voltages' one
    // row more), and the loads and stores take no bounds checks.
    let end = first + LANES * groups;
    if end > BLOCK {
        return;
    }
    let rows = (0..groups).map(|g| first + LANES * g);
    // Each sum's four parts, a part a lane.
    let mut sums: [V; at::SUMS] = std::array::from_fn(|at| avx.each(|q| parts[q][at]));
    // The drive train's books, then the battery's: each loop's sums stay in registers.
    let (aux, zero) = (avx.splat(cols.aux_w), avx.splat(0.0));
    for j in rows.clone() {
        // SAFETY: `j + LANES <= end <= BLOCK`, each column's length.
        let ld = |x: &[f64; BLOCK]| avx.load(unsafe { at(x, j) });
        let d = DriveFigures {
            h: ld(&c.h),
            v_mean: ld(&c.v_mean),
            aero: ld(&c.aero),
            rolling: ld(&c.rolling),
            grade: ld(&c.grade),
            inertia: ld(&c.inertia),
            wheel: ld(&c.wheel),
            friction: ld(&c.friction),
            shaft: ld(&c.torque) * ld(&c.motor_speed),
            electrical: ld(&c.electrical),
            magnetic: zero,
            dc: ld(&c.dc),
            aux,
        };
        book_drive(&mut sums, &d);
    }
    let k = StepConstants::<V>::of(avx, [k; LANES]);
    for j in rows {
        // SAFETY: `j + LANES <= end <= BLOCK`, and the RC voltages' columns are one row longer.
        let ld = |x: &[f64], row: usize| avx.load(unsafe { at(x, row) });
        let i = ld(&p.current_a, j);
        let r0 = ld(&p.r0, j);
        let v0 = [ld(&p.v_rc[0], j), ld(&p.v_rc[1], j)];
        let v1 = [ld(&p.v_rc[0], j + 1), ld(&p.v_rc[1], j + 1)];
        let (ocv, e, r) = (ld(&p.ocv, j), ld(&p.e, j), k.resistance(r0));
        let f = k.flows(ocv, e, r, r0, i, &v0, &v1, A);
        book_pack(&mut sums, ld(&c.h, j), &f);
        if let Some(o) = out.as_deref_mut() {
            // SAFETY: as above.
            f.terminal_v.store(unsafe { at_mut(&mut o.terminal_v, j) });
            f.power_w.store(unsafe { at_mut(&mut o.power_w, j) });
        }
    }
    for (q, part) in parts.iter_mut().enumerate() {
        for (at, sum) in sums.iter().enumerate() {
            part[at] = sum.lane(q);
        }
    }
}
