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
//! The lanes are vector registers: eight lanes of AVX-512 (`x8`) where the CPU has AVX-512F and
//! DQ, else four of AVX2 (`x4`). Both compile the same code (`group`, `step`, `kernel`,
//! `books`, `map`, `lookup`), each with its own lane types (`v8`, `v4`) and lane count. A CPU
//! without AVX2, other architectures, and vehicles that cannot share a group (a DC machine,
//! packs with different numbers of RC pairs) run each run alone through [`Runner::follow`].

/// A lane width's `follow`: `step::follow_in` compiled for the instruction set that `$feature`
/// names (which the width's `v::Avx` proves the CPU has), with the number of RC pairs fixed at
/// compile time. For `x4` and `x8`, which differ in nothing else here.
#[cfg(target_arch = "x86_64")]
macro_rules! follow_compiled_for {
    ($feature:literal) => {
        /// Follows the trace from step `first` in every lane; see [`step::follow_in`].
        fn follow(
            avx: v::Avx,
            runners: &mut [Runner<'_>; LANES],
            lanes: &[Lane<'_>; LANES],
            cycle: &PreparedCycle,
            first: usize,
        ) -> Option<usize> {
            // SAFETY: `avx` proves that the CPU has the instruction set `$feature` names.
            unsafe { follow_compiled(avx, runners, lanes, cycle, first) }
        }

        #[target_feature(enable = $feature)]
        fn follow_compiled(
            avx: v::Avx,
            runners: &mut [Runner<'_>; LANES],
            lanes: &[Lane<'_>; LANES],
            cycle: &PreparedCycle,
            first: usize,
        ) -> Option<usize> {
            match lanes[0].active {
                0 => step::follow_in::<0>(avx, runners, lanes, cycle, first),
                1 => step::follow_in::<1>(avx, runners, lanes, cycle, first),
                _ => step::follow_in::<2>(avx, runners, lanes, cycle, first),
            }
        }

        /// [`map::columns`] where the CPU has this width, the motor's map is on even axes and
        /// the inverter has one efficiency; otherwise false, with the columns as they were.
        pub(super) fn map_columns(
            motor: &MapMotor,
            inverter: Inverter<'_>,
            speed: &[f64; BLOCK],
            torque: &[f64; BLOCK],
            n: usize,
            out: MapColumns<'_>,
        ) -> bool {
            let (Some(avx), Some(grid), Some(inverter)) = (
                v::Avx::detect(),
                motor.efficiency.even_grid(),
                inverter.constant(),
            ) else {
                return false;
            };
            // SAFETY: `avx` proves that the CPU has the instruction set `$feature` names.
            unsafe { map_columns_compiled(avx, grid, inverter, speed, torque, n, out) };
            true
        }

        #[target_feature(enable = $feature)]
        fn map_columns_compiled(
            avx: v::Avx,
            grid: EvenGrid<'_>,
            inverter: (f64, f64),
            speed: &[f64; BLOCK],
            torque: &[f64; BLOCK],
            n: usize,
            out: MapColumns<'_>,
        ) {
            map::columns(avx, grid, inverter, speed, torque, n, out)
        }
    };
}

#[cfg(target_arch = "x86_64")]
mod x4;
#[cfg(target_arch = "x86_64")]
mod x8;

use super::block::Kernel;
use super::block::{BookColumns, FlowColumns, BLOCK};
use super::totals::{at::SUMS, PARTS};
use super::Runner;
use crate::components::inverter::Inverter;
use crate::components::map_motor::MapMotor;
use crate::error::Result;
use crate::sim::backward::{drive_from, VehicleRun};
use crate::sim::prepared::PreparedCycle;
use crate::vehicle::Vehicle;
#[cfg(target_arch = "x86_64")]
use {
    crate::components::battery::Pack, crate::table::EvenGrid,
    crate::vehicle::chain::ChainConstants, crate::vehicle::Motor,
};

/// The most runs stepped side by side: groups of this many consecutive runs use every lane
/// whatever the CPU has.
pub const LANES: usize = 8;

/// How many runs step side by side.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(in crate::sim) enum Width {
    /// None: each run alone.
    Alone,
    /// Four, in AVX2 registers.
    #[cfg(target_arch = "x86_64")]
    Four,
    /// Eight, in AVX-512 registers (and what is left over four at a time).
    #[cfg(target_arch = "x86_64")]
    Eight,
}

impl Width {
    /// Runs a group of this width holds.
    #[cfg(test)]
    pub(in crate::sim) const fn lanes(self) -> usize {
        match self {
            Width::Alone => 1,
            #[cfg(target_arch = "x86_64")]
            Width::Four => 4,
            #[cfg(target_arch = "x86_64")]
            Width::Eight => 8,
        }
    }

    /// The most this CPU takes.
    pub(in crate::sim) fn detect() -> Self {
        #[cfg(target_arch = "x86_64")]
        {
            if x8::detect() {
                return Width::Eight;
            }
            if x4::detect() {
                return Width::Four;
            }
        }
        Width::Alone
    }
}

/// Runs each of `vehicles` over `cycle`, backward-facing and summary only, side by side where
/// the CPU allows: the runs [`run_backward`](crate::sim::run_backward) gives with no history,
/// to the bit, in order.
pub fn run_backward_lanes(vehicles: &[&Vehicle], cycle: &PreparedCycle) -> Vec<Result<VehicleRun>> {
    run_lanes_on(vehicles, cycle, Kernel::detect(), Width::detect())
}

/// [`run_backward_lanes`] with the loops compiled as `kernel` says, `width` at a time (lanes
/// run only with a vector kernel).
pub(in crate::sim) fn run_lanes_on(
    vehicles: &[&Vehicle],
    cycle: &PreparedCycle,
    kernel: Kernel,
    width: Width,
) -> Vec<Result<VehicleRun>> {
    let mut out = Vec::with_capacity(vehicles.len());
    #[allow(unused_mut)]
    let mut rest = vehicles;
    #[cfg(target_arch = "x86_64")]
    if kernel != Kernel::Portable {
        if width == Width::Eight {
            rest = x8::run_groups(rest, cycle, kernel, &mut out);
        }
        if width != Width::Alone {
            rest = x4::run_groups(rest, cycle, kernel, &mut out);
        }
    }
    for veh in rest {
        out.push(alone(runner(veh, cycle, kernel), cycle, 0));
    }
    out
}

/// Where [`map_columns`] writes a block's motor efficiencies, electrical powers and inverter
/// DC-side powers.
pub(in crate::sim::runner) struct MapColumns<'a> {
    pub eta: &'a mut [f64; BLOCK],
    pub electrical: &'a mut [f64; BLOCK],
    pub dc: &'a mut [f64; BLOCK],
}

/// The motor map and the inverter over the first `n` steps of one run's block, `width`'s lanes a
/// step each: the figures the block works out a step at a time, to the bit. False, with the
/// columns as they were, where the width is [`Width::Alone`], the CPU lacks it, the motor's map
/// is not on even axes or the inverter's efficiency is not one number.
#[allow(unused_variables)]
pub(in crate::sim::runner) fn map_columns(
    width: Width,
    motor: &MapMotor,
    inverter: Inverter<'_>,
    speed: &[f64; BLOCK],
    torque: &[f64; BLOCK],
    n: usize,
    out: MapColumns<'_>,
) -> bool {
    match width {
        Width::Alone => false,
        #[cfg(target_arch = "x86_64")]
        Width::Four => x4::map_columns(motor, inverter, speed, torque, n, out),
        #[cfg(target_arch = "x86_64")]
        Width::Eight => x8::map_columns(motor, inverter, speed, torque, n, out),
    }
}

/// Books `groups` groups of four rows of a block from row `first` on, whose first step adds to
/// part 0 of the sums, four steps to a vector instruction: what the block books a row at a
/// time, to the bit. False, with nothing booked, where the CPU lacks AVX2 (or this is not
/// x86-64).
#[allow(unused_variables)]
pub(in crate::sim::runner) fn book_rows(
    cols: &BookColumns<'_>,
    first: usize,
    groups: usize,
    parts: &mut [[f64; SUMS]; PARTS],
    out: Option<&mut FlowColumns>,
) -> bool {
    #[cfg(target_arch = "x86_64")]
    return x4::book_rows(cols, first, groups, parts, out);
    #[cfg(not(target_arch = "x86_64"))]
    false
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
    chain: ChainConstants<f64>,
    aux_w: f64,
    /// RC pairs in use, the same in every lane of a group.
    active: usize,
}

/// The lanes of a group: only map motors step side by side, and only packs with as many RC
/// pairs in use.
#[cfg(target_arch = "x86_64")]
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
        Width::Four => x4::probe(vehicles.try_into().ok()?, cycle),
        #[cfg(target_arch = "x86_64")]
        Width::Eight => x8::probe(vehicles.try_into().ok()?, cycle),
        Width::Alone => None,
    }
}
