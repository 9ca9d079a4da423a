//! Several backward runs on one cycle stepped side by side, a lane each: a sweep's fast path.
//!
//! One run's steps wait on each other through the battery (each step's SOC on the last one's
//! current), and its sums must be added in step order. Runs of different vehicles on the same
//! cycle depend on nothing of each other's, so [`LANES`] of them step together: each step's
//! chain, battery limits, flows and books for every lane at once, which the compiler runs as
//! one instruction for all lanes where the lanes' figures are worked out alike, and the lanes'
//! battery recurrences overlap.
//!
//! Each lane does what [`Runner::follow`] and [`Runner::step`] do for its vehicle, with the same
//! operations in the same order: the same figures, to the bit, as the vehicle run alone
//! (`sim::follow_tests` holds them to it). The lanes follow the trace together for as long as no
//! lane meets a limit; at a step where one does, every lane takes that step through
//! [`Runner::step`]. A lane that falls behind the trace, or whose figures come out non-finite
//! or fail, ends the lanes: every run then finishes alone from where it stands.
//!
//! The lanes are AVX registers (`v`), so they run where the CPU has AVX2; elsewhere, and for
//! vehicles that cannot share a group (a DC machine, packs with different numbers of RC pairs),
//! each run goes alone through [`Runner::follow`].

#[cfg(target_arch = "x86_64")]
mod books;
#[cfg(target_arch = "x86_64")]
mod kernel;
#[cfg(target_arch = "x86_64")]
mod lookup;
#[cfg(target_arch = "x86_64")]
mod map;
#[cfg(target_arch = "x86_64")]
mod step;
#[cfg(target_arch = "x86_64")]
mod v;

use super::block::Kernel;
use super::Runner;
use crate::error::Result;
use crate::sim::backward::{drive_from, VehicleRun};
use crate::sim::prepared::PreparedCycle;
use crate::vehicle::Vehicle;
#[cfg(target_arch = "x86_64")]
use {
    super::block::chain::Constants, crate::components::battery::Pack,
    crate::components::map_motor::MapMotor, crate::vehicle::Motor,
};

/// Runs stepped side by side.
pub const LANES: usize = 4;

/// Runs each of `vehicles` over `cycle`, backward-facing and summary only, [`LANES`] at a time
/// side by side where the CPU allows: the runs [`run_backward`](crate::sim::run_backward) gives
/// with no history, to the bit, in order.
pub fn run_backward_lanes(vehicles: &[&Vehicle], cycle: &PreparedCycle) -> Vec<Result<VehicleRun>> {
    run_lanes_on(vehicles, cycle, Kernel::detect())
}

/// [`run_backward_lanes`] with the loops compiled as `kernel` says.
pub(in crate::sim) fn run_lanes_on(
    vehicles: &[&Vehicle],
    cycle: &PreparedCycle,
    kernel: Kernel,
) -> Vec<Result<VehicleRun>> {
    let mut out = Vec::with_capacity(vehicles.len());
    let mut groups = vehicles.chunks_exact(LANES);
    for group in groups.by_ref() {
        let group: [&Vehicle; LANES] = std::array::from_fn(|l| group[l]);
        out.extend(run_group(group, cycle, kernel));
    }
    for veh in groups.remainder() {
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
fn alone(mut runner: Runner<'_>, cycle: &PreparedCycle, first: usize) -> Result<VehicleRun> {
    drive_from(&mut runner, cycle, first)?;
    runner.finish(cycle)
}

/// What a lane needs of its vehicle, found once per run.
#[cfg(target_arch = "x86_64")]
#[derive(Clone, Copy)]
struct Lane<'a> {
    motor: &'a MapMotor,
    pack: &'a Pack,
    chain: Constants,
    aux_w: f64,
    /// RC pairs in use, the same in every lane of a group.
    active: usize,
}

/// One group of runs, side by side while they can be.
fn run_group(
    vehicles: [&Vehicle; LANES],
    cycle: &PreparedCycle,
    kernel: Kernel,
) -> Vec<Result<VehicleRun>> {
    let mut runners = vehicles.map(|v| runner(v, cycle, kernel));
    let (k, failed) = side_by_side(&mut runners, cycle, kernel);
    runners
        .into_iter()
        .zip(failed)
        .map(|(r, failed)| match failed {
            Some(e) => Err(e),
            None => alone(r, cycle, k),
        })
        .collect()
}

/// Takes `runners` side by side from the cycle's start for as long as they can be. Returns the
/// step they reached and the lanes that failed there.
#[cfg(target_arch = "x86_64")]
fn side_by_side(
    runners: &mut [Runner<'_>; LANES],
    cycle: &PreparedCycle,
    kernel: Kernel,
) -> (usize, [Option<crate::Error>; LANES]) {
    let n = cycle.steps.len();
    let mut failed: [Option<crate::Error>; LANES] = Default::default();
    let mut k = 0;
    let (Kernel::Avx2, Some(avx), Some(lanes)) = (kernel, v::Avx::detect(), lanes(runners)) else {
        return (k, failed);
    };
    while k < n {
        let Some(taken) = step::follow(avx, runners, &lanes, cycle, k) else {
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

/// Without AVX lanes (other architectures), every run goes alone.
#[cfg(not(target_arch = "x86_64"))]
fn side_by_side(
    _runners: &mut [Runner<'_>; LANES],
    _cycle: &PreparedCycle,
    _kernel: Kernel,
) -> (usize, [Option<crate::Error>; LANES]) {
    (0, Default::default())
}

/// The lanes of a group: only map motors step side by side, and only packs with as many RC
/// pairs in use.
#[cfg(target_arch = "x86_64")]
fn lanes<'a>(runners: &[Runner<'a>; LANES]) -> Option<[Lane<'a>; LANES]> {
    let active = |r: &Runner<'_>| r.veh.battery.constants(1.0).active();
    let first = active(&runners[0]);
    let mut lanes = Vec::with_capacity(LANES);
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
            chain: Constants::new(veh, &r.ctx, motor),
            aux_w: veh.aux_power_w,
            active: first,
        });
    }
    lanes.try_into().ok()
}

/// How many steps a group of `vehicles` takes side by side from the start of `cycle`, where this
/// CPU has the lanes.
#[cfg(test)]
pub(in crate::sim) fn probe_side_by_side(
    vehicles: [&Vehicle; LANES],
    cycle: &PreparedCycle,
) -> Option<usize> {
    #[cfg(target_arch = "x86_64")]
    {
        let mut runners = vehicles.map(|v| runner(v, cycle, Kernel::detect()));
        let lanes = lanes(&runners)?;
        step::follow(v::Avx::detect()?, &mut runners, &lanes, cycle, 0)
    }
    #[cfg(not(target_arch = "x86_64"))]
    None
}
