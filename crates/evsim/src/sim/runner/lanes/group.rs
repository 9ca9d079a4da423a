//! Groups of [`LANES`] runs side by side (compiled once for each lane width; see `lanes`).

use super::v::Avx;
use super::{alone, follow, lanes, runner, Runner, LANES};
use crate::error::Result;
use crate::lane::{Lane as _, Mask as _};
use crate::sim::backward::VehicleRun;
use crate::sim::prepared::PreparedCycle;
use crate::sim::runner::block::Kernel;
use crate::vehicle::Vehicle;

/// Whether this CPU has these lanes.
pub(in crate::sim::runner::lanes) fn detect() -> bool {
    Avx::detect().is_some()
}

/// Runs `vehicles` [`LANES`] at a time, pushing each run to `out` in order. Returns those
/// left over.
pub(in crate::sim::runner::lanes) fn run_groups<'a, 'v>(
    vehicles: &'a [&'v Vehicle],
    cycle: &PreparedCycle,
    kernel: Kernel,
    out: &mut Vec<Result<VehicleRun>>,
) -> &'a [&'v Vehicle] {
    let Some(avx) = Avx::detect() else {
        return vehicles;
    };
    let mut groups = vehicles.chunks_exact(LANES);
    for group in groups.by_ref() {
        let group: [&Vehicle; LANES] = std::array::from_fn(|l| group[l]);
        let mut runners = group.map(|v| runner(v, cycle, kernel));
        let (k, failed) = side_by_side(avx, &mut runners, cycle);
        out.extend(
            runners
                .into_iter()
                .zip(failed)
                .map(|(r, failed)| match failed {
                    Some(e) => Err(e),
                    None => alone(r, cycle, k),
                }),
        );
    }
    groups.remainder()
}

/// Takes `runners` side by side from the cycle's start for as long as they can be. Returns the
/// step they reached and the lanes that failed there.
fn side_by_side(
    avx: Avx,
    runners: &mut [Runner<'_>; LANES],
    cycle: &PreparedCycle,
) -> (usize, [Option<crate::Error>; LANES]) {
    let n = cycle.steps.len();
    let mut failed: [Option<crate::Error>; LANES] = Default::default();
    let mut k = 0;
    let Some(lanes) = lanes(runners) else {
        return (k, failed);
    };
    while k < n {
        let Some(taken) = follow(avx, runners, &lanes, cycle, k) else {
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
pub(in crate::sim::runner::lanes) fn probe(
    vehicles: [&Vehicle; LANES],
    cycle: &PreparedCycle,
) -> Option<usize> {
    let mut runners = vehicles.map(|v| runner(v, cycle, Kernel::detect()));
    let lanes = lanes(&runners)?;
    follow(Avx::detect()?, &mut runners, &lanes, cycle, 0)
}
