//! The backward-facing (quasi-static) vehicle run: from the speed the cycle asks for at each
//! step, the force at the wheels, then back through the powertrain, each part within its
//! limits. Where the drive train cannot deliver, the vehicle does what it can: the step's end
//! speed is lowered to the highest speed it can reach and the shortfall is recorded; the next
//! step starts from the achieved speed.
//!
//! Over a step of length h from achieved speed v₀ to v₁, the vehicle moves at the mean speed
//! v̄ = (v₀ + v₁)/2 with acceleration (v₁ − v₀)/h, so that `m·a·v̄·h = ½·m·(v₁² − v₀²)` exactly and
//! the energies of each step add up with no residual.

use super::api::Run;
use super::core::Core;
use super::paths::Choice;
use super::prepared::{CycleStep, PreparedCycle};
use crate::chassis::Chassis;
use crate::error::Result;
use crate::powertrain::{each_drive, Drive, Start};
use crate::vehicle::Vehicle;

pub use super::summary::{MI_KM, WH_PER_GALLON};

/// A run in progress: its own state (`core`: the speed, the books, the recorder), its
/// powertrain's state and its caches. The vehicle is passed to each call.
pub(crate) struct RunState<P: Drive> {
    pub core: Core,
    pub st: P::State,
    pub cache: P::Cache,
}

impl<P: Drive> RunState<P> {
    /// A run of `p` on chassis `ch` from time `t0` and speed `v0`, recording every `save`-th
    /// of about `steps` steps (0: none).
    pub(crate) fn start(
        p: &P,
        ch: &Chassis,
        (t0, v0): (f64, f64),
        (save, steps): (usize, usize),
        start: Start,
    ) -> Self {
        let mut core = Core::new(t0, v0, p.columns(), save, steps);
        let (st, cache) = p.start(ch, &mut core, start);
        RunState { core, st, cache }
    }

    /// One step: see [`Drive::step`].
    #[inline(always)]
    pub(crate) fn step(
        &mut self,
        p: &P,
        ch: &Chassis,
        s: &CycleStep,
        ask: Option<f64>,
        index: usize,
        last: bool,
    ) -> Result<bool> {
        p.step(
            ch,
            &mut self.core,
            &mut self.st,
            &mut self.cache,
            s,
            ask,
            index,
            last,
        )
    }

    /// The summary and history of vehicle `name`'s run on `cycle`.
    pub(crate) fn finish(
        self,
        p: &P,
        ch: &Chassis,
        name: &str,
        cycle: &PreparedCycle,
    ) -> Result<Run> {
        p.finish(ch, name, self.core, self.st, cycle)
    }
}

/// The backward run of `veh` on `cycle`, recording every `save_interval`-th step (0: none), on
/// the paths `paths` chooses.
pub(crate) fn run_backward_on(
    veh: &Vehicle,
    cycle: &PreparedCycle,
    save_interval: usize,
    paths: Choice,
) -> Result<Run> {
    run_backward_soaked(veh, cycle, save_interval, paths, None)
}

/// [`run_backward_on`] with an engine soaked at `soak_c` °C at the start (`None`: as the cycle
/// has it, cold on the FTP-75, warm on the others; see `powertrain::conventional::warmup`).
pub(crate) fn run_backward_soaked(
    veh: &Vehicle,
    cycle: &PreparedCycle,
    save_interval: usize,
    paths: Choice,
    soak_c: Option<f64>,
) -> Result<Run> {
    let engine_c = soak_c.or_else(|| super::ftp::engine_soak_c(cycle));
    each_drive!(&veh.powertrain, |p| backward(
        veh,
        p,
        cycle,
        save_interval,
        (paths, engine_c)
    ))
}

/// The backward run of `veh`, whose powertrain is `p`.
fn backward<P: Drive>(
    veh: &Vehicle,
    p: &P,
    cycle: &PreparedCycle,
    save_interval: usize,
    (paths, engine_c): (Choice, Option<f64>),
) -> Result<Run> {
    super::check_history(
        &cycle.name,
        "save_interval",
        cycle.steps.len(),
        save_interval,
    )?;
    let ch = &veh.chassis;
    let start = Start {
        dynamics: false,
        paths,
        engine_c,
    };
    let record = (save_interval, cycle.steps.len());
    let mut run = RunState::start(p, ch, (cycle.t0, cycle.v0), record, start);
    let weighted = match super::ftp::bag_ends(cycle) {
        None => {
            drive_range(p, ch, &mut run, cycle, 0, cycle.steps.len())?;
            None
        }
        Some(ends) => Some(drive_bags(p, ch, &mut run, cycle, ends)?),
    };
    let mut out = run.finish(p, ch, &veh.name, cycle)?;
    out.summary.ftp_weighted_wh_per_mi_wall =
        weighted.map(|b| super::ftp::weighted_wh_per_mi(b) / p.charger_efficiency());
    out.summary.ftp_bags = weighted;
    Ok(out)
}

/// Takes `run` over the FTP-75's three bags (ending after steps `ends` and at the end), and
/// returns each bag's net energy out of the stores, J, and distance, m.
fn drive_bags<P: Drive>(
    p: &P,
    ch: &Chassis,
    run: &mut RunState<P>,
    cycle: &PreparedCycle,
    ends: [usize; 2],
) -> Result<[(f64, f64); 3]> {
    let mut bags = [(0.0, 0.0); 3];
    let (mut before, mut k) = ((0.0, 0.0), 0);
    for (bag, end) in ends.into_iter().chain([cycle.steps.len()]).enumerate() {
        run.core.end = end;
        drive_range(p, ch, run, cycle, k, end)?;
        let now = energy_and_distance::<P>(&run.core);
        bags[bag] = (now.0 - before.0, now.1 - before.1);
        (before, k) = (now, end);
    }
    run.core.end = usize::MAX;
    Ok(bags)
}

/// The stores' net energy so far (out less in), J, and the distance, m.
pub(crate) fn energy_and_distance<P: Drive>(core: &Core) -> (f64, f64) {
    (
        P::net_energy_j(core),
        core.totals.sum(super::totals::at::DISTANCE),
    )
}

/// Takes `run` over the steps of `cycle` from `cycle.steps[first]` up to, not including,
/// `cycle.steps[end]` (its blocks end there too: `run.core.end` must not be below `end`).
pub(crate) fn drive_range<P: Drive>(
    p: &P,
    ch: &Chassis,
    run: &mut RunState<P>,
    cycle: &PreparedCycle,
    first: usize,
    end: usize,
) -> Result<()> {
    let n = cycle.steps.len();
    let end = end.min(n);
    let mut k = first;
    while k < end {
        // In blocks while the trace is followed; a step at which a limit binds, one at a time.
        let (taken, stopped) =
            p.follow(ch, &mut run.core, &mut run.st, &mut run.cache, cycle, k)?;
        k += taken;
        // (A block that took nothing stops, whatever it says: the run always moves on.)
        if k < end && (stopped || taken == 0) {
            let s = &cycle.steps[k];
            run.step(p, ch, s, Some(s.v), k + 1, k + 1 == n)?;
            k += 1;
        }
    }
    Ok(())
}
