//! The run of a drive whose step picks one point at the final drive's input (`step::Picks`:
//! the two-machine hybrids and the fuel-cell car), written once: its start, its step on the
//! hybrids' books (`parallel::books`) and its finish. Each kind gives its parts (`Parts`), its
//! choice, and its history's row.

use super::step::{Ctx, Picks};
use super::Point;
use crate::chassis::Chassis;
use crate::components::battery::{Pack, PackFlows};
use crate::error::Result;
use crate::powertrain::conventional::{Fuel, Warmup};
use crate::powertrain::parallel::books::{Books, Cache, Source, Taken};
use crate::powertrain::parallel::Control;
use crate::powertrain::{Start, Wheels};
use crate::results::Run;
use crate::run::core::Core;
use crate::run::prepared::{CycleStep, PreparedCycle};
use crate::run::search::toward;

/// What the shared run needs of a drive besides its choice.
pub(crate) struct Parts<'a> {
    pub battery: &'a Pack,
    pub soc_initial: f64,
    pub control: &'a Control,
    /// The engine's warm-up (`None`: no engine).
    pub warmup: Option<&'a Warmup>,
    pub fuel: &'a Fuel,
    pub tank_kg: f64,
    /// The ledger's source lines.
    pub source: Source,
    /// The most torque the engine gives the ring, N·m (0: none reaches it).
    pub engine_ring: f64,
}

/// A step's history row as a kind writes it: the step, the wheels, the point, the fuel power
/// (W), the pack's flows, its state of charge and the fuel's rate, kg/s.
pub(crate) type Row<const N: usize> =
    fn(&CycleStep, &Wheels, &Point, f64, &PackFlows, f64, f64) -> [f64; N];

/// The run's start: the books, the cache, and the history's first row (at rest, the pack at its
/// open-circuit voltage in column `ocv_at` and its state of charge in the next).
pub(crate) fn start<const N: usize>(
    parts: &Parts,
    ch: &Chassis,
    core: &mut Core,
    start: Start,
    ocv_at: usize,
) -> (Books, Cache) {
    let battery = parts.battery;
    let mut books = Books::start(battery, parts.soc_initial, parts.warmup, core, start);
    if let Some(h) = &mut core.recorder.history {
        let c = battery.circuit(&mut books.pack, &battery.constants(1.0));
        let mut row = [0.0; N];
        (row[0], row[1], row[2]) = (core.t0, core.v0 * 3.6, core.v0 * 3.6);
        (row[ocv_at], row[ocv_at + 1]) = (c.ocv_v, books.pack.soc);
        h.push(&row);
    }
    (books, Cache::new(ch, battery))
}

/// One step: the pack's room and cost terms, the search over end speeds with the drive's
/// choice at each, the books, the check and the history's row. Whether the step delivered.
#[allow(clippy::too_many_arguments)]
pub(crate) fn step<D: Picks, const N: usize>(
    d: &D,
    parts: &Parts,
    (ch, core, b, cache): (&Chassis, &mut Core, &mut Books, &mut Cache),
    (s, ask, index, last): (&CycleStep, Option<f64>, usize, bool),
    row: Row<N>,
) -> Result<bool> {
    core.paths.step += 1;
    let sp = b.step_pack(parts.battery, &mut cache.constants, ch, parts.control, s.h);
    let ctx = Ctx {
        drive: d,
        chain: &cache.chain,
        was_on: b.on,
        cold: b.cold(parts.warmup),
        room: sp.room,
        costing: sp.costing,
        engine_ring: parts.engine_ring,
    };
    let (step, delivered) = toward(&ctx, &mut core.totals.limits, s, core.v, ask);
    let (w, p) = (step.w, step.p);
    p.regen_limit.count_regen(&mut core.totals.limits);
    let taken = Taken {
        mode: p.mode,
        engine: p.engine,
        motor: (p.motor_speed, p.motor_torque, p.motor_electrical),
        generator_loss: d.generator_loss(&p),
        electrical: p.motor_electrical + p.generator_electrical,
        dc: p.dc,
        // The ring's power is the final drive's input; no gearbox, no slip.
        drive: (p.shaft, p.shaft, p.shaft),
    };
    let kc = &cache.constants;
    let (fuel, flows) = b.book(
        (parts.battery, kc, parts.warmup),
        core,
        (ch, s, &w, index),
        &sp,
        &taken,
    )?;
    if let Some(hist) = core.recorder.due(last) {
        let kg = parts.fuel.kg_of_j(fuel);
        hist.push(&row(s, &w, &p, fuel, &flows, b.pack.soc, kg));
    }
    Ok(delivered)
}

/// The run's ledger, summary and history.
pub(crate) fn finish(
    parts: &Parts,
    name: &str,
    core: Core,
    b: Books,
    cycle: &PreparedCycle,
) -> Result<Run> {
    let ledger = b.ledger(&core.totals, &[], parts.source);
    b.finish(
        (name, cycle),
        core,
        ledger,
        (parts.fuel, parts.tank_kg),
        parts.soc_initial,
        parts.control,
        (Vec::new(), 0),
    )
}

/// The `Drive` methods every drive on this run writes alike, for a type with `battery`,
/// `soc_initial`, `fuel` and `parts()`, whose module holds its `COLUMNS` and its `row`: its
/// books and caches, start, step and finish through this module, its pack, its FTP composite.
/// `$ocv` is its history's open-circuit voltage column.
macro_rules! shared_drive {
    ($ocv:expr) => {
        type State = $crate::powertrain::parallel::books::Books;
        type Cache = $crate::powertrain::parallel::books::Cache;

        fn columns(&self) -> &'static [&'static str] {
            COLUMNS
        }

        fn start(
            &self,
            ch: &$crate::chassis::Chassis,
            core: &mut $crate::run::core::Core,
            start: $crate::powertrain::Start,
        ) -> (Self::State, Self::Cache) {
            $crate::powertrain::two_motor::picking::start::<{ COLUMNS.len() }>(
                &self.parts(),
                ch,
                core,
                start,
                $ocv,
            )
        }

        fn step(
            &self,
            ch: &$crate::chassis::Chassis,
            core: &mut $crate::run::core::Core,
            b: &mut Self::State,
            cache: &mut Self::Cache,
            s: &$crate::run::prepared::CycleStep,
            ask: Option<f64>,
            index: usize,
            last: bool,
        ) -> $crate::error::Result<bool> {
            let at = (s, ask, index, last);
            let parts = self.parts();
            $crate::powertrain::two_motor::picking::step(
                self,
                &parts,
                (ch, core, b, cache),
                at,
                row,
            )
        }

        fn changed(&self, _st: &mut Self::State, cache: &mut Self::Cache, pack: bool) {
            cache.changed(&self.battery, pack);
        }

        fn net_energy_j(core: &$crate::run::core::Core) -> f64 {
            $crate::powertrain::parallel::books::net_energy_j(core)
        }

        fn losses_j(core: &$crate::run::core::Core) -> (f64, f64) {
            use $crate::run::totals::at;
            let t = &core.totals;
            (t.sum(at::R0) + t.sum(at::RC), 0.0)
        }

        fn finish(
            &self,
            _ch: &$crate::chassis::Chassis,
            name: &str,
            core: $crate::run::core::Core,
            b: Self::State,
            cycle: &$crate::run::prepared::PreparedCycle,
        ) -> $crate::error::Result<$crate::results::Run> {
            $crate::powertrain::two_motor::picking::finish(&self.parts(), name, core, b, cycle)
        }

        fn pack(&self) -> Option<&$crate::components::battery::Pack> {
            Some(&self.battery)
        }

        fn pack_mut(&mut self) -> Option<&mut $crate::components::battery::Pack> {
            Some(&mut self.battery)
        }

        fn soc_initial(&self) -> f64 {
            self.soc_initial
        }

        fn set_soc_initial(&mut self, soc: f64) -> bool {
            self.soc_initial = soc;
            true
        }

        fn charger_efficiency(&self) -> f64 {
            1.0
        }

        fn full_torque_demand_w(&self, _ch: &$crate::chassis::Chassis) -> Option<f64> {
            None
        }

        fn complete(&self, summary: &mut $crate::results::vehicle::VehicleSummary) {
            let ftp = summary.ftp_weighted_wh_per_mi_wall.zip(summary.ftp_bags);
            if let (Some(f), Some((w, bags))) = (summary.fuel.as_mut(), ftp) {
                f.weigh_ftp(&self.fuel, w, bags);
            }
        }
    };
}
pub(crate) use shared_drive;
