//! Several backward runs on one cycle stepped side by side, a lane each: a sweep's fast path.
//!
//! One run's steps wait on each other through the battery (each step's SOC on the last one's
//! current), and its sums must be added in step order. Runs of different vehicles on the same
//! cycle depend on nothing of each other's, so several of them step together: each step's
//! chain, battery limits, flows and books for every lane at once, as one vector instruction for
//! all lanes, and the lanes' battery recurrences overlap.
//!
//! Each lane does what [`Runner::follow`] and [`Runner::step`] do for its vehicle, with the same
//! operations in the same order: the same figures, to the bit, as the vehicle run alone
//! (`sim::lanes_tests` holds them to it). The lanes follow the trace together for as long as no
//! lane meets a limit; at a step where one does, every lane takes that step through
//! [`Runner::step`]. A lane that falls behind the trace, or whose figures come out non-finite
//! or fail, ends the lanes: every run then finishes alone from where it stands.
//!
//! The lanes are vector registers: eight lanes of AVX-512 ([`F64x8`]) where the CPU has AVX-512F
//! and DQ, else four of AVX2 ([`F64x4`]). The code (`group`, `step`, `books`, `lookup`,
//! `window`) is generic over the lane type and its width; each width has one entry point
//! compiled for its instruction set ([`Vector::follow`]), around the same generic function. A
//! CPU without AVX2, other architectures, and vehicles that cannot share a group (a DC machine,
//! packs with different numbers of RC pairs) run each run alone through [`Runner::follow`].

mod books;
mod group;
mod lookup;
mod step;
mod window;

use super::paths::{Kernel, PathCounts, Width};
use super::Runner;
use crate::components::battery::Pack;
use crate::components::map_motor::MapMotor;
use crate::error::Result;
use crate::lane::Wide;
#[cfg(target_arch = "x86_64")]
use crate::lane::{Avx2, Avx512, F64x4, F64x8};
use crate::sim::backward::{drive_from, VehicleRun};
use crate::sim::prepared::PreparedCycle;
use crate::vehicle::chain::ChainConstants;
use crate::vehicle::{Motor, Vehicle};

/// The most runs stepped side by side: groups of this many consecutive runs use every lane
/// whatever the CPU has.
pub const LANES: usize = 8;

/// A vector lane type whose runs step side by side, with its entry point compiled for its
/// instruction set.
pub(super) trait Vector<const N: usize>: Wide<N> {
    /// The proof, where this CPU has the instructions.
    fn detect() -> Option<Self::Proof>;

    /// Follows the trace from step `first` in every lane: [`step::follow_in`] compiled for the
    /// instruction set, with the number of RC pairs fixed at compile time.
    fn follow(
        p: Self::Proof,
        runners: &mut [Runner<'_>; N],
        lanes: &[Lane<'_>; N],
        cycle: &PreparedCycle,
        first: usize,
    ) -> Option<usize>;
}

/// [`step::follow_in`] for each number of RC pairs.
#[inline(always)]
fn follow_any<L: Wide<N>, const N: usize>(
    p: L::Proof,
    runners: &mut [Runner<'_>; N],
    lanes: &[Lane<'_>; N],
    cycle: &PreparedCycle,
    first: usize,
) -> Option<usize> {
    match lanes[0].active {
        0 => step::follow_in::<L, N, 0>(p, runners, lanes, cycle, first),
        1 => step::follow_in::<L, N, 1>(p, runners, lanes, cycle, first),
        _ => step::follow_in::<L, N, 2>(p, runners, lanes, cycle, first),
    }
}

/// [`Vector`] for lane type `$v` of `$n` lanes with proof `$p`, compiled for `$feature`.
#[cfg(target_arch = "x86_64")]
macro_rules! vector {
    ($v:ident, $p:ident, $n:literal, $feature:literal) => {
        impl Vector<$n> for $v {
            fn detect() -> Option<$p> {
                $p::detect()
            }

            fn follow(
                p: $p,
                runners: &mut [Runner<'_>; $n],
                lanes: &[Lane<'_>; $n],
                cycle: &PreparedCycle,
                first: usize,
            ) -> Option<usize> {
                #[target_feature(enable = $feature)]
                fn compiled(
                    p: $p,
                    runners: &mut [Runner<'_>; $n],
                    lanes: &[Lane<'_>; $n],
                    cycle: &PreparedCycle,
                    first: usize,
                ) -> Option<usize> {
                    follow_any::<$v, $n>(p, runners, lanes, cycle, first)
                }
                // SAFETY: `p` proves that the CPU has the instructions `$feature` names.
                unsafe { compiled(p, runners, lanes, cycle, first) }
            }
        }
    };
}
#[cfg(target_arch = "x86_64")]
vector!(F64x4, Avx2, 4, "avx2");
#[cfg(target_arch = "x86_64")]
vector!(F64x8, Avx512, 8, "avx512f,avx512dq");

/// Runs each of `vehicles` over `cycle`, backward-facing and summary only, side by side where
/// the CPU allows: the runs [`run_backward`](crate::sim::run_backward) gives with no history,
/// to the bit, in order.
pub fn run_backward_lanes(vehicles: &[&Vehicle], cycle: &PreparedCycle) -> Vec<Result<VehicleRun>> {
    let runs = run_lanes_on(vehicles, cycle, Kernel::detect(), Width::detect());
    runs.into_iter().map(|(run, _)| run).collect()
}

/// A run, with how many of its steps each path took.
pub(in crate::sim) type Counted = (Result<VehicleRun>, PathCounts);

/// [`run_backward_lanes`] with the loops compiled as `kernel` says, `width` at a time (lanes
/// run only with a vector kernel).
pub(in crate::sim) fn run_lanes_on(
    vehicles: &[&Vehicle],
    cycle: &PreparedCycle,
    kernel: Kernel,
    width: Width,
) -> Vec<Counted> {
    let mut out = Vec::with_capacity(vehicles.len());
    #[allow(unused_mut)]
    let mut rest = vehicles;
    #[cfg(target_arch = "x86_64")]
    if kernel != Kernel::Portable {
        if width == Width::Eight {
            rest = group::run_groups::<F64x8, 8>(rest, cycle, kernel, &mut out);
        }
        if width != Width::Alone {
            rest = group::run_groups::<F64x4, 4>(rest, cycle, kernel, &mut out);
        }
    }
    for veh in rest {
        out.push(alone(runner(veh, cycle, kernel), cycle, 0));
    }
    out
}

/// A summary-only runner for `veh` on `cycle`.
fn runner<'a>(veh: &'a Vehicle, cycle: &PreparedCycle, kernel: Kernel) -> Runner<'a> {
    let mut r = Runner::new(veh, cycle.t0, cycle.v0, 0, cycle.steps.len());
    r.kernel = kernel;
    r
}

/// `runner`'s run from `cycle.steps[first]` on, alone.
fn alone(mut runner: Runner<'_>, cycle: &PreparedCycle, first: usize) -> Counted {
    let driven = drive_from(&mut runner, cycle, first);
    let paths = runner.paths;
    (driven.and_then(|()| runner.finish(cycle)), paths)
}

/// What a lane needs of its vehicle, found once per run.
#[derive(Clone, Copy)]
pub(super) struct Lane<'a> {
    motor: &'a MapMotor,
    pack: &'a Pack,
    chain: ChainConstants<f64>,
    aux_w: f64,
    /// RC pairs in use, the same in every lane of a group.
    active: usize,
}

/// The lanes of a group: only map motors step side by side, and only packs with as many RC
/// pairs in use.
fn lanes<'a, const N: usize>(runners: &[Runner<'a>; N]) -> Option<[Lane<'a>; N]> {
    let active = |r: &Runner<'_>| r.veh.battery.constants(1.0).active();
    let first = active(runners.first()?);
    let mut lanes = Vec::with_capacity(N);
    for r in runners {
        let (veh, Motor::Map(motor)) = (r.veh, &r.veh.motor) else {
            return None;
        };
        if active(r) != first {
            return None;
        }
        lanes.push(Lane {
            motor,
            pack: &veh.battery,
            chain: r.ctx.chain?,
            aux_w: veh.aux_power_w,
            active: first,
        });
    }
    lanes.try_into().ok()
}

/// How many steps `vehicles` take side by side from the start of `cycle` (four or eight of them,
/// as `width` says), where this CPU has the lanes.
#[cfg(test)]
pub(in crate::sim) fn probe_side_by_side(
    vehicles: &[&Vehicle],
    cycle: &PreparedCycle,
    width: Width,
) -> Option<usize> {
    match width {
        #[cfg(target_arch = "x86_64")]
        Width::Four => group::probe::<F64x4, 4>(vehicles.try_into().ok()?, cycle),
        #[cfg(target_arch = "x86_64")]
        Width::Eight => group::probe::<F64x8, 8>(vehicles.try_into().ok()?, cycle),
        Width::Alone => None,
    }
}
