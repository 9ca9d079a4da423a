//! A two-machine hybrid as the run loops see it: its step (ECMS over the engine off, the engine
//! on its operating line and a series-parallel's clutch closed, `step`), and the books every
//! hybrid keeps (`parallel::books`).

use super::step::Ctx;
use super::{Coupling, Point, TwoMotor};
use crate::chassis::Chassis;
use crate::components::battery::{Pack, PackFlows};
use crate::error::Result;
use crate::powertrain::parallel::books::{self, Books, Cache, Taken};
use crate::powertrain::{Drive, Powertrain, Start, Wheels};
use crate::results::Run;
use crate::run::core::Core;
use crate::run::prepared::{CycleStep, PreparedCycle};
use crate::run::search::toward;
use crate::run::totals::at;

/// A two-machine hybrid's columns, in file order.
pub(crate) const COLUMNS: &[&str] = &[
    "time_s",
    "target_speed_kmh",
    "speed_kmh",
    "trace_shortfall_kmh",
    "grade_pct",
    "tractive_force_n",
    "wheel_power_w",
    // 0 off, 1 electric, 2 engine, 3 regenerating, 4 the engine through a series-parallel's
    // clutch; the engine's speed, rpm, torque, N·m, fuel,
    // g/s and W; MG1's speed, rpm, torque, N·m, electrical power, W; MG2's the same; the pack's
    // terminal power, W, current, A, voltage, V, state of charge; the ring's power, W.
    "mode",
    "engine_speed_rpm",
    "engine_torque_nm",
    "fuel_rate_g_per_s",
    "fuel_power_w",
    "generator_speed_rpm",
    "generator_torque_nm",
    "generator_power_w",
    "motor_speed_rpm",
    "motor_torque_nm",
    "motor_power_w",
    "battery_power_w",
    "battery_current_a",
    "battery_voltage_v",
    "soc",
    "shaft_power_w",
    "friction_brake_power_w",
];

const RPM: f64 = 30.0 / std::f64::consts::PI;

impl Drive for TwoMotor {
    type State = Books;
    type Cache = Cache;

    fn of(pt: &Powertrain) -> Option<&Self> {
        match pt {
            Powertrain::TwoMotor(p) => Some(p),
            _ => None,
        }
    }

    fn columns(&self) -> &'static [&'static str] {
        COLUMNS
    }

    fn start(&self, ch: &Chassis, core: &mut Core, start: Start) -> (Books, Cache) {
        let mut books = Books::start(&self.battery, self.soc_initial, &self.warmup, core, start);
        if let Some(h) = &mut core.recorder.history {
            let c = self
                .battery
                .circuit(&mut books.pack, &self.battery.constants(1.0));
            let mut row = [0.0; COLUMNS.len()];
            (row[0], row[1], row[2]) = (core.t0, core.v0 * 3.6, core.v0 * 3.6);
            (row[20], row[21]) = (c.ocv_v, books.pack.soc);
            h.push(&row);
        }
        let cache = Cache::new(ch, &self.battery);
        (books, cache)
    }

    fn step(
        &self,
        ch: &Chassis,
        core: &mut Core,
        b: &mut Books,
        cache: &mut Cache,
        s: &CycleStep,
        ask: Option<f64>,
        index: usize,
        last: bool,
    ) -> Result<bool> {
        core.paths.step += 1;
        let sp = b.step_pack(&self.battery, &mut cache.constants, ch, &self.control, s.h);
        let ctx = Ctx {
            drive: self,
            chain: &cache.chain,
            was_on: b.on,
            cold: self.warmup.friction_factor(b.node.engine_c),
            room: sp.room,
            costing: sp.costing,
            engine_ring: self.coupling.engine_ring(self.engine.peak_torque()),
        };
        let (step, delivered) = toward(&ctx, &mut core.totals.limits, s, core.v, ask);
        let (w, p) = (step.w, step.p);
        p.regen_limit.count_regen(&mut core.totals.limits);
        let fuel = b.fuel(p.mode, p.engine.fuel, sp.costing.start_w);
        let generator_mech = p.generator_torque * p.generator_speed;
        let taken = Taken {
            mode: p.mode,
            engine: p.engine,
            fuel,
            motor: (p.motor_speed, p.motor_torque, p.motor_electrical),
            generator_loss: p.generator_electrical - generator_mech,
            dc: p.dc,
            // The ring's power is the final drive's input; no gearbox, no slip.
            drive: (p.shaft, p.shaft, p.shaft),
        };
        let kc = &cache.constants;
        let flows = b.book(
            (&self.battery, kc, &self.warmup),
            core,
            (ch, s, &w),
            &sp,
            &taken,
        );
        b.check((index, s), &w, fuel, p.dc, &flows)?;
        b.add_inverter(p.dc, p.motor_electrical + p.generator_electrical, s.h);
        if let Some(hist) = core.recorder.due(last) {
            let kg = self.fuel.kg_of_j(fuel);
            hist.push(&row(s, &w, &p, fuel, &flows, b.pack.soc, kg));
        }
        Ok(delivered)
    }

    fn changed(&self, _st: &mut Books, cache: &mut Cache, pack: bool) {
        cache.changed(&self.battery, pack);
    }

    fn net_energy_j(core: &Core) -> f64 {
        books::net_energy_j(core)
    }

    fn losses_j(core: &Core) -> (f64, f64) {
        let t = &core.totals;
        (t.sum(at::R0) + t.sum(at::RC), 0.0)
    }

    fn finish(
        &self,
        _ch: &Chassis,
        name: &str,
        core: Core,
        b: Books,
        cycle: &PreparedCycle,
    ) -> Result<Run> {
        let ledger = b.ledger(&core.totals, &[], true);
        b.finish(
            (name, cycle),
            core,
            ledger,
            (&self.fuel, self.tank_kg),
            self.soc_initial,
            &self.control,
            (Vec::new(), 0),
        )
    }

    fn pack(&self) -> Option<&Pack> {
        Some(&self.battery)
    }

    fn pack_mut(&mut self) -> Option<&mut Pack> {
        Some(&mut self.battery)
    }

    fn soc_initial(&self) -> f64 {
        self.soc_initial
    }

    fn charger_efficiency(&self) -> f64 {
        1.0
    }

    fn max_speed(&self) -> f64 {
        // The ring's top speed: MG2's through its reduction, and a power split's generator's
        // backwards with the engine at its top speed.
        let by_motor = self.motor.max_speed_rad_s / self.coupling.motor_ratio();
        match &self.coupling {
            Coupling::Planetary(pl) => {
                let k = pl.ring_over_sun;
                let w_g = self.generator.max_speed_rad_s;
                by_motor.min(((1.0 + k) * self.engine.max_speed + w_g) / k)
            }
            Coupling::Series(_) => by_motor,
        }
    }

    fn peak_power_w(&self) -> Option<f64> {
        let e = &self.engine;
        let (x, y) = (e.full_load.x(), e.full_load.y());
        let engine = x.iter().zip(y).map(|(w, t)| w * t).fold(0.0, f64::max);
        Some(engine + self.motor.peak_power_w)
    }

    fn full_torque_demand_w(&self, _ch: &Chassis) -> Option<f64> {
        None
    }

    fn complete(&self, summary: &mut crate::results::vehicle::VehicleSummary) {
        let ftp = summary.ftp_weighted_wh_per_mi_wall.zip(summary.ftp_bags);
        if let (Some(f), Some((w, bags))) = (summary.fuel.as_mut(), ftp) {
            f.weigh_ftp(&self.fuel, w, bags);
        }
    }
}

/// The history's row of a step.
fn row(
    s: &CycleStep,
    w: &Wheels,
    p: &Point,
    fuel: f64,
    flows: &PackFlows,
    soc: f64,
    fuel_kg_per_s: f64,
) -> [f64; COLUMNS.len()] {
    [
        s.t,
        s.v * 3.6,
        w.v * 3.6,
        (s.v - w.v) * 3.6,
        s.grade * 100.0,
        w.force,
        w.wheel,
        if p.locked { 4.0 } else { p.mode.code() },
        p.engine_speed * RPM,
        p.engine_torque,
        fuel_kg_per_s * 1e3,
        fuel,
        p.generator_speed * RPM,
        p.generator_torque,
        p.generator_electrical,
        p.motor_speed * RPM,
        p.motor_torque,
        p.motor_electrical,
        flows.power_w,
        flows.current_a,
        flows.terminal_v,
        soc,
        p.shaft,
        -w.friction,
    ]
}
