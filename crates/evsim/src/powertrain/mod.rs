//! The powertrain seam. A vehicle is a chassis (`crate::chassis`) and a powertrain; the
//! chassis turns each step of a cycle into what the wheels ask (speed, force, power, the step's
//! length) and the powertrain delivers what it can. Each kind is a room of its own, a variant of
//! [`Powertrain`] and an implementation of [`Drive`], the one interface the run loops (backward,
//! forward, thermal, the FTP's bags, the performance tests) call:
//!
//! - [`electric`]: the battery-electric drive (efficiency-map machines, inverter, pack, charger)
//!   and its fast path along the trace;
//! - [`dc`]: the paper's DC machine in a car (the battery-electric drive's step with the DC
//!   machine's losses, and, forward-facing, its armature current and gain loop as states);
//! - [`ideal`]: a drive of fixed efficiency from an ideal store, what the car would use with a
//!   perfect drive;
//! - [`conventional`]: the conventional drive, an engine through a stepped gearbox burning a fuel;
//! - [`parallel`]: the parallel (P2) hybrid, the conventional drive's engine and gearbox with a
//!   machine and a pack between them, and its energy management;
//! - [`two_motor`]: the two-machine hybrids, an engine and two machines on a planetary gear set
//!   (a power split) or the engine on the generator with a clutch to the wheels (series,
//!   series-parallel);
//! - [`fuel_cell`]: the fuel-cell car, a stack and a buffer pack on the traction machine's DC
//!   link.
//!
//! A kind gives its step (a candidate end speed's figures, its limits, the search where one
//! binds), its state and caches, its ledger lines, its history columns and its summary; the run
//! loops, the thermal loop, sweeps, sizing, calibration and the outputs know it only through
//! [`Drive`]. The loops are generic over it, so each kind's step is compiled into them (no
//! trait object in the hot loop); [`each_drive`] is the one `match` that picks the kind.

pub mod conventional;
pub mod dc;
pub mod electric;
pub mod fuel_cell;
pub mod ideal;
pub mod parallel;
pub mod two_motor;

pub(crate) use crate::chassis::kinematics::Wheels;
use crate::chassis::Chassis;
use crate::components::battery::Pack;
use crate::components::map_motor::MapMotor;
use crate::error::Result;
use crate::results::Run;
use crate::run::core::Core;
pub(crate) use crate::run::core::Limit;
use crate::run::prepared::{CycleStep, PreparedCycle};

pub use conventional::Conventional;
pub use dc::DcTraction;
pub use electric::Electric;
pub use fuel_cell::FuelCell;
pub use ideal::Ideal;
pub use parallel::Parallel;
pub use two_motor::TwoMotor;

/// A vehicle's powertrain: one variant per kind. (The hybrid, an engine drive and an electric
/// one, is the largest; a vehicle is built once and borrowed by every run, so its size costs
/// nothing a step, where a box would cost an indirection in every kind's match.)
#[derive(Debug, Clone, PartialEq)]
#[allow(clippy::large_enum_variant)]
pub enum Powertrain {
    /// A battery-electric drive: efficiency-map machines, inverter, pack and charger.
    Electric(Electric<MapMotor>),
    /// The paper's separately excited DC machine with its ideal converter, a pack and a charger.
    Dc(Electric<DcTraction>),
    /// A drive of fixed efficiency from an ideal energy store.
    Ideal(Ideal),
    /// An engine through a stepped gearbox, burning a fuel.
    Conventional(Conventional),
    /// A parallel hybrid: an engine and a machine at the gearbox's input, a pack.
    Parallel(Parallel),
    /// A two-machine hybrid: an engine, a generator and a traction machine, coupled by a
    /// planetary gear set (a power split) or in series with a clutch to the wheels, a pack.
    TwoMotor(TwoMotor),
    /// A fuel-cell car: a stack and a buffer pack on the traction machine's DC link.
    FuelCell(FuelCell),
}

/// Runs `$body` with `$p` bound to the powertrain `$pt`'s own kind (a reference to the
/// variant's value): the one place that lists the kinds for the run loops.
macro_rules! each_drive {
    ($pt:expr, |$p:ident| $body:expr) => {
        match $pt {
            $crate::powertrain::Powertrain::Electric($p) => $body,
            $crate::powertrain::Powertrain::Dc($p) => $body,
            $crate::powertrain::Powertrain::Ideal($p) => $body,
            $crate::powertrain::Powertrain::Conventional($p) => $body,
            $crate::powertrain::Powertrain::Parallel($p) => $body,
            $crate::powertrain::Powertrain::TwoMotor($p) => $body,
            $crate::powertrain::Powertrain::FuelCell($p) => $body,
        }
    };
}
pub(crate) use each_drive;

impl Powertrain {
    /// The kind's name, as a vehicle file's `powertrain` key gives it.
    pub fn kind(&self) -> &'static str {
        match self {
            Powertrain::Electric(_) => "electric",
            Powertrain::Dc(_) => "dc",
            Powertrain::Ideal(_) => "ideal",
            Powertrain::Conventional(_) => "conventional",
            Powertrain::Parallel(_) => "parallel",
            Powertrain::TwoMotor(p) => p.coupling.kind(),
            Powertrain::FuelCell(_) => "fuel_cell",
        }
    }

    /// The traction battery, for the kinds that have one.
    pub fn battery(&self) -> Option<&Pack> {
        each_drive!(self, |p| p.pack())
    }

    /// [`Powertrain::battery`], to change (a thermal step's resistances, a sizing's cells).
    pub fn battery_mut(&mut self) -> Option<&mut Pack> {
        each_drive!(self, |p| p.pack_mut())
    }

    /// The state of charge a run starts at (1 for a store that has none of its own).
    pub fn soc_initial(&self) -> f64 {
        each_drive!(self, |p| p.soc_initial())
    }

    /// See [`Drive::set_soc_initial`].
    pub fn set_soc_initial(&mut self, soc: f64) -> bool {
        each_drive!(self, |p| p.set_soc_initial(soc))
    }

    /// Wall to store: the charger's efficiency (1 where nothing is charged from the wall).
    pub fn charger_efficiency(&self) -> f64 {
        each_drive!(self, |p| p.charger_efficiency())
    }

    /// The driven shaft's top speed (the final drive's input), rad/s.
    pub fn max_speed(&self) -> f64 {
        each_drive!(self, |p| p.max_speed())
    }

    /// See [`Drive::complete`].
    pub(crate) fn complete(&self, summary: &mut crate::results::vehicle::VehicleSummary) {
        each_drive!(self, |p| p.complete(summary))
    }

    /// The drive's peak motoring power at the shaft, W (`None`: no envelope).
    pub fn peak_power_w(&self) -> Option<f64> {
        each_drive!(self, |p| p.peak_power_w())
    }

    /// The most the drive draws from its pack at full torque, W (`None`: no pack).
    pub fn full_torque_demand_w(&self, ch: &Chassis) -> Option<f64> {
        each_drive!(self, |p| Drive::full_torque_demand_w(p, ch))
    }
}

/// How a run starts a powertrain.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Start {
    /// Forward-facing: the powertrain's own fast dynamics (a DC armature's current) are stepped
    /// as states.
    pub dynamics: bool,
    /// Which paths may take the run's steps.
    pub paths: crate::run::paths::Choice,
    /// The engine's temperature at the start, °C, soaked at it (`None`: warm).
    pub engine_c: Option<f64>,
}

/// A kind of powertrain, as the run loops see it. `State` is what it carries from step to step
/// (a pack's state, an armature's current); `Cache` what it keeps only to be quick (step
/// constants, look-up hints, a fast path's columns), which [`Drive::changed`] drops where the
/// vehicle's parameters change in the course of a run (a thermal step's). The vehicle is passed
/// to every call: nothing of it is kept.
pub(crate) trait Drive: Sized {
    /// What the run carries from step to step.
    type State;
    /// What the run keeps to be quick.
    type Cache;

    /// This kind's value in `pt`, if `pt` is of this kind.
    fn of(pt: &Powertrain) -> Option<&Self>;

    /// The history's columns, in file order: the chassis's first (time, speeds, grade, force,
    /// wheel power), the kind's own, the friction brakes' last.
    fn columns(&self) -> &'static [&'static str];

    /// Starts a run at time `t0` and speed `v0`: the state, the caches, and the history's first
    /// row (where `core` records one).
    fn start(&self, ch: &Chassis, core: &mut Core, start: Start) -> (Self::State, Self::Cache);

    /// One step `s` (the trace's target at its end is `s.v`) asking for end speed `ask`, or,
    /// with `None`, for no tractive or braking force at all (coasting); `index` numbers the
    /// step in messages, `last` forces a history row. Books it in `core`; returns whether it
    /// delivered what was asked (the achieved speed is then `core.v`).
    #[allow(clippy::too_many_arguments)]
    fn step(
        &self,
        ch: &Chassis,
        core: &mut Core,
        st: &mut Self::State,
        cache: &mut Self::Cache,
        s: &CycleStep,
        ask: Option<f64>,
        index: usize,
        last: bool,
    ) -> Result<bool>;

    /// Follows the trace from `cycle.steps[first]` on for as long as the drive delivers it, in
    /// one go where the kind has a fast path for it: how many steps it took, and whether it
    /// stopped before a step that [`Drive::step`] must take. A kind without one takes none.
    fn follow(
        &self,
        _ch: &Chassis,
        _core: &mut Core,
        _st: &mut Self::State,
        _cache: &mut Self::Cache,
        _cycle: &PreparedCycle,
        _first: usize,
    ) -> Result<(usize, bool)> {
        Ok((0, true))
    }

    /// The vehicle's parameters changed between two stretches of a run (a thermal step's
    /// auxiliaries and, with `pack`, its pack's resistances): drops what was worked out from
    /// the old ones.
    fn changed(&self, st: &mut Self::State, cache: &mut Self::Cache, pack: bool);

    /// The net energy drawn from the stores so far (out less in), J.
    fn net_energy_j(core: &Core) -> f64;

    /// The heat so far of the pack's resistive losses and of the drive's losses (motors,
    /// inverters: the coolant loop's), J, for a thermal model.
    fn losses_j(core: &Core) -> (f64, f64);

    /// The run's summary and history, `core`'s books closed.
    fn finish(
        &self,
        ch: &Chassis,
        name: &str,
        core: Core,
        st: Self::State,
        cycle: &PreparedCycle,
    ) -> Result<Run>;

    /// A forward run's own figures of the powertrain's dynamics (a DC drive's armature and gain
    /// loop), at its end `t_end`.
    fn finish_dynamics(
        &self,
        _st: &mut Self::State,
        _t_end: f64,
    ) -> Option<(
        Option<crate::powertrain::dc::results::DcDriveHistory>,
        crate::powertrain::dc::results::DcDriveSummary,
    )> {
        None
    }

    /// The traction battery, for a kind that has one (a thermal model heats it).
    fn pack(&self) -> Option<&Pack>;

    /// [`Drive::pack`], to change.
    fn pack_mut(&mut self) -> Option<&mut Pack>;

    /// The state of charge a run starts at.
    fn soc_initial(&self) -> f64;

    /// Starts runs at state of charge `soc`, where the kind's store has one of its own (a
    /// charge correction's second run starts where the first ended); whether it has.
    fn set_soc_initial(&mut self, _soc: f64) -> bool {
        false
    }

    /// Wall to store.
    fn charger_efficiency(&self) -> f64;

    /// The driven shaft's top speed, rad/s.
    fn max_speed(&self) -> f64;

    /// The drive's peak motoring power at the shaft, W (`None`: no envelope).
    fn peak_power_w(&self) -> Option<f64>;

    /// Completes a finished run's summary with the figures that need the whole run (an engine
    /// drive's FTP-75 composite fuel economy, from the weighting the run loops did).
    fn complete(&self, _summary: &mut crate::results::vehicle::VehicleSummary) {}

    /// The most the drive draws from its pack at full torque anywhere on its speed range, W
    /// (`None`: no pack to draw from).
    fn full_torque_demand_w(&self, ch: &Chassis) -> Option<f64>;
}
