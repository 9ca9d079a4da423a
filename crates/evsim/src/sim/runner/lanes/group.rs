//! Groups of `N` runs side by side, for a vector lane type `L` of `N` lanes.

use super::{alone, lanes, runner, Counted, Runner, Vector};
use crate::sim::prepared::PreparedCycle;
use crate::sim::runner::paths::Kernel;
use crate::vehicle::Vehicle;

/// Runs `vehicles` `N` at a time, pushing each run to `out` in order. Returns those left over
/// (all of them where the CPU lacks the lanes).
pub(super) fn run_groups<'a, 'v, L: Vector<N>, const N: usize>(
    vehicles: &'a [&'v Vehicle],
    cycle: &PreparedCycle,
    kernel: Kernel,
    out: &mut Vec<Counted>,
) -> &'a [&'v Vehicle] {
    let Some(p) = L::detect() else {
        return vehicles;
    };
    let mut groups = vehicles.chunks_exact(N);
    for group in groups.by_ref() {
        let group: [&Vehicle; N] = std::array::from_fn(|l| group[l]);
        let mut runners = group.map(|v| runner(v, cycle, kernel));
        let (k, failed) = side_by_side::<L, N>(p, &mut runners, cycle);
        out.extend(
            runners
                .into_iter()
                .zip(failed)
                .map(|(r, failed)| match failed {
                    Some(e) => (Err(e), r.paths),
                    None => alone(r, cycle, k),
                }),
        );
    }
    groups.remainder()
}

/// Takes `runners` side by side from the cycle's start for as long as they can be. Returns the
/// step they reached and the lanes that failed there.
fn side_by_side<L: Vector<N>, const N: usize>(
    p: L::Proof,
    runners: &mut [Runner<'_>; N],
    cycle: &PreparedCycle,
) -> (usize, [Option<crate::Error>; N]) {
    let n = cycle.steps.len();
    let mut failed: [Option<crate::Error>; N] = std::array::from_fn(|_| None);
    let mut k = 0;
    let Some(lanes) = lanes(runners) else {
        return (k, failed);
    };
    while k < n {
        let Some(taken) = L::follow(p, runners, &lanes, cycle, k) else {
            break;
        };
        k += taken;
        if k >= n {
            break;
        }
        // A limit binds in some lane at step `k`, or the step length changes: each lane takes
        // the step alone.
        let s = &cycle.steps[k];
        for (r, f) in runners.iter_mut().zip(&mut failed) {
            if let Err(e) = r.step(s, Some(s.v), k + 1, k + 1 == n) {
                *f = Some(e);
            }
        }
        k += 1;
        if failed.iter().any(Option::is_some) {
            break;
        }
    }
    (k, failed)
}

/// How many steps a group of `vehicles` takes side by side from the start of `cycle`.
#[cfg(test)]
pub(super) fn probe<L: Vector<N>, const N: usize>(
    vehicles: [&Vehicle; N],
    cycle: &PreparedCycle,
) -> Option<usize> {
    let mut runners = vehicles.map(|v| runner(v, cycle, Kernel::detect()));
    let lanes = lanes(&runners)?;
    L::follow(L::detect()?, &mut runners, &lanes, cycle, 0)
}
