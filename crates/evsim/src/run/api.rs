//! The one run API: a vehicle, a prepared cycle and a [`RunSpec`] (backward or forward, the
//! step, an ambient temperature, what to record, which paths may take the steps) make a
//! [`Run`]. The command line, the Python binding, drive scenarios, sweeps, sizing, calibration,
//! the label and the fleet's validation all call [`run`].

use super::backward;
use super::forward::{self, ForwardOptions};
use super::paths::{Choice, Kernel, Width};
use super::prepared::PreparedCycle;
use crate::control::Driver;
use crate::error::Result;
pub use crate::results::{ForwardFigures, Run};
use crate::thermal::run as thermal;
use crate::thermal::Ambient;
use crate::vehicle::Vehicle;

/// How a run drives the cycle.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Mode {
    /// Backward-facing (quasi-static): the trace is followed where the drive train can, at the
    /// cycle's own steps.
    #[default]
    Backward,
    /// Forward-facing: a driver follows the trace on a grid of its own, and the speed is what
    /// the physics gives.
    Forward {
        /// The step, s (each cycle interval split evenly into steps no longer than it).
        time_step_s: f64,
        /// The driver.
        driver: Driver,
    },
}

impl Mode {
    /// A forward-facing run of the default driver at steps of `time_step_s`.
    pub fn forward(time_step_s: f64) -> Self {
        Mode::Forward {
            time_step_s,
            driver: Driver::default(),
        }
    }

    /// `"backward"` or `"forward"`.
    pub fn name(&self) -> &'static str {
        match self {
            Mode::Backward => "backward",
            Mode::Forward { .. } => "forward",
        }
    }
}

/// What a run records.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Record {
    /// The summary alone.
    #[default]
    Summary,
    /// A history row every n-th step (and the first and last), with the summary.
    Every(usize),
}

impl Record {
    /// Every how many steps a row (0: none).
    pub const fn save_interval(self) -> usize {
        match self {
            Record::Summary => 0,
            Record::Every(n) => n,
        }
    }

    /// Every `n`-th step, or none for 0.
    pub const fn every(n: usize) -> Self {
        if n == 0 {
            Record::Summary
        } else {
            Record::Every(n)
        }
    }
}

/// Which paths may take a run's steps. Each gives the same run, to the bit; they differ in
/// speed alone (and in [`Run::paths`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Paths {
    /// The fastest this CPU has: a powertrain's fast path along the trace, in the widest
    /// vector registers the CPU has.
    #[default]
    Fast,
    /// The fast path compiled for the build's own target, a step at a time (no vector
    /// instructions): what a CPU without AVX2 runs.
    Portable,
    /// Every step one at a time through the powertrain's own step (no fast path): the
    /// reference the others are held to.
    OneAtATime,
}

impl Paths {
    pub(crate) fn choice(self) -> Choice {
        match self {
            Paths::Fast => Choice::detect(),
            Paths::Portable => Choice {
                block: true,
                kernel: Kernel::Portable,
                width: Width::Alone,
            },
            Paths::OneAtATime => Choice {
                block: false,
                kernel: Kernel::Portable,
                width: Width::Alone,
            },
        }
    }
}

/// How to run a vehicle on a cycle.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RunSpec {
    /// Backward- or forward-facing.
    pub mode: Mode,
    /// The ambient temperature and the soak, for a vehicle with a thermal model (`[thermal]`;
    /// `None`, or a vehicle without one: the isothermal run).
    pub ambient: Option<Ambient>,
    /// What to record.
    pub record: Record,
    /// Which paths may take the steps.
    pub paths: Paths,
}

impl RunSpec {
    /// Backward-facing, isothermal, summary only, on the fast paths.
    pub const fn backward() -> Self {
        RunSpec {
            mode: Mode::Backward,
            ambient: None,
            record: Record::Summary,
            paths: Paths::Fast,
        }
    }

    /// Forward-facing at steps of `time_step_s`, the default driver, isothermal, summary only.
    pub fn forward(time_step_s: f64) -> Self {
        RunSpec {
            mode: Mode::forward(time_step_s),
            ..RunSpec::default()
        }
    }

    /// The same, recording as `record` says.
    pub const fn recording(self, record: Record) -> Self {
        RunSpec { record, ..self }
    }

    /// The same at `ambient`.
    pub const fn at(self, ambient: Option<Ambient>) -> Self {
        RunSpec { ambient, ..self }
    }

    /// The same on `paths`.
    pub const fn on(self, paths: Paths) -> Self {
        RunSpec { paths, ..self }
    }

    /// How many steps the run takes of `cycle`: its own steps backward-facing, the forward
    /// grid's (each cycle interval split into steps of at most the time step) forward-facing.
    pub fn steps(&self, cycle: &PreparedCycle) -> usize {
        match self.mode {
            Mode::Backward => cycle.steps.len(),
            Mode::Forward { time_step_s, .. } => forward::steps(cycle, time_step_s),
        }
    }
}

/// Runs `vehicle` on `cycle` as `spec` says (a hybrid's result corrected to no net change of
/// its pack's energy, where its run is outside J1711's tolerance: see `run::charge`).
pub fn run(vehicle: &Vehicle, cycle: &PreparedCycle, spec: &RunSpec) -> Result<Run> {
    let mut run = run_uncorrected(vehicle, cycle, spec)?;
    super::charge::correct(vehicle, cycle, spec, &mut run)?;
    Ok(run)
}

/// [`run`] without a hybrid's charge correction.
pub(crate) fn run_uncorrected(
    vehicle: &Vehicle,
    cycle: &PreparedCycle,
    spec: &RunSpec,
) -> Result<Run> {
    let paths = spec.paths.choice();
    let save_interval = spec.record.save_interval();
    // A vehicle without a thermal model takes the ambient as its engine's soak only.
    let ambient = spec.ambient;
    let mut run = match (spec.mode, ambient) {
        (Mode::Backward, None) => backward::run_backward_on(vehicle, cycle, save_interval, paths),
        (Mode::Backward, Some(a)) => {
            thermal::run_backward_at_on(vehicle, cycle, save_interval, a, paths)
        }
        (
            Mode::Forward {
                time_step_s,
                driver,
            },
            ambient,
        ) => {
            let options = ForwardOptions {
                save_interval,
                time_step_s,
                driver,
            };
            match ambient {
                None => forward::run_forward_on(vehicle, cycle, options, paths),
                Some(a) => forward::run_forward_at_on(vehicle, cycle, options, a, paths),
            }
        }
    }?;
    vehicle.powertrain.complete(&mut run.summary);
    Ok(run)
}
