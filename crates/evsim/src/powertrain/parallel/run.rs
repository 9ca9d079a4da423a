//! The parallel hybrid as the run loops see it: its step (the controller's split of least cost
//! over the gears, `step`), the books both hybrids keep (`books`), and its gear's own.

use super::books::{self, Books, Cache, Source, Taken};
use super::step::Ctx;
use super::{Parallel, Split};
use crate::chassis::Chassis;
use crate::components::battery::Pack;
use crate::error::Result;
use crate::powertrain::{Drive, Powertrain, Start};
use crate::results::Run;
use crate::run::core::Core;
use crate::run::prepared::{CycleStep, PreparedCycle};
use crate::run::search::toward;
use crate::run::totals::at;

/// The hybrid's columns, in file order.
pub(crate) const COLUMNS: &[&str] = &[
    "time_s",
    "target_speed_kmh",
    "speed_kmh",
    "trace_shortfall_kmh",
    "grade_pct",
    "tractive_force_n",
    "wheel_power_w",
    // 0 off, 1 electric, 2 engine, 3 regenerating; the gear (1: first); the engine's speed,
    // rpm, torque, N·m, and fuel, g/s and W; the machine's torque, N·m, and electrical power,
    // W; the pack's terminal power, W, current, A, voltage, V, and state of charge; the final
    // drive's input power, W; the engine clutch's slip, W.
    "mode",
    "gear",
    "engine_speed_rpm",
    "engine_torque_nm",
    "fuel_rate_g_per_s",
    "fuel_power_w",
    "motor_speed_rpm",
    "motor_torque_nm",
    "motor_power_w",
    "battery_power_w",
    "battery_current_a",
    "battery_voltage_v",
    "soc",
    "shaft_power_w",
    "clutch_slip_w",
    "friction_brake_power_w",
    // The engine's brake power, W.
    "engine_power_w",
];

const RPM: f64 = 30.0 / std::f64::consts::PI;
/// The slots `book_drive` books the motor's and the inverter's losses in take the gearbox's
/// loss and the clutch's slip (as the conventional drive's do).
const GEARBOX: usize = at::MOTOR;
const SLIP: usize = at::INVERTER;

/// What the hybrid carries from step to step: the books both hybrids keep, and its gear's.
pub(crate) struct State {
    books: Books,
    gear: usize,
    shifts: usize,
    in_gear: Vec<usize>,
}

impl Drive for Parallel {
    type State = State;
    type Cache = Cache;

    fn of(pt: &Powertrain) -> Option<&Self> {
        match pt {
            Powertrain::Parallel(p) => Some(p),
            _ => None,
        }
    }

    fn columns(&self) -> &'static [&'static str] {
        COLUMNS
    }

    fn start(&self, ch: &Chassis, core: &mut Core, start: Start) -> (State, Cache) {
        let mut books = Books::start(
            &self.battery,
            self.soc_initial,
            Some(&self.engine.warmup),
            core,
            start,
        );
        if let Some(h) = &mut core.recorder.history {
            let c = self
                .battery
                .circuit(&mut books.pack, &self.battery.constants(1.0));
            let mut row = [0.0; COLUMNS.len()];
            (row[0], row[1], row[2], row[8]) = (core.t0, core.v0 * 3.6, core.v0 * 3.6, 1.0);
            (row[18], row[19]) = (c.ocv_v, books.pack.soc);
            h.push(&row);
        }
        let state = State {
            books,
            gear: 0,
            shifts: 0,
            in_gear: vec![0; self.engine.gearbox.ratios.len()],
        };
        let cache = Cache::new(ch, &self.battery);
        (state, cache)
    }

    fn step(
        &self,
        ch: &Chassis,
        core: &mut Core,
        st: &mut State,
        cache: &mut Cache,
        s: &CycleStep,
        ask: Option<f64>,
        index: usize,
        last: bool,
    ) -> Result<bool> {
        core.paths.step += 1;
        let b = &mut st.books;
        let sp = b.step_pack(&self.battery, &mut cache.constants, ch, &self.control, s.h);
        let ctx = Ctx {
            costing: sp.costing,
            drive: self,
            chain: &cache.chain,
            present: st.gear,
            was_on: b.on,
            soc: b.pack.soc,
            cold: b.cold(Some(&self.engine.warmup)),
            room: sp.room,
        };
        let (step, delivered) = toward(&ctx, &mut core.totals.limits, s, core.v, ask);
        let (w, p) = (step.w, step.p);
        p.regen_limit.count_regen(&mut core.totals.limits);
        let taken = Taken {
            mode: p.mode,
            engine: p.engine,
            motor: (p.motor_speed, p.motor_torque, p.electrical),
            generator_loss: 0.0,
            electrical: p.electrical,
            dc: p.dc,
            // The gearbox's loss and the clutch's slip in the machine's and the inverter's
            // slots.
            drive: (p.shaft, p.gearbox_in, p.gearbox_in + p.slip),
        };
        let kc = &cache.constants;
        let (fuel, flows) = b.book(
            (&self.battery, kc, Some(&self.engine.warmup)),
            core,
            (ch, s, &w, index),
            &sp,
            &taken,
        )?;
        if p.gear != st.gear {
            st.shifts += 1;
            st.gear = p.gear;
        }
        st.in_gear[p.gear] += 1;
        if let Some(hist) = core.recorder.due(last) {
            hist.push(&self.row(s, &w, &p, fuel, &flows, b.pack.soc));
        }
        Ok(delivered)
    }

    fn changed(&self, _st: &mut State, cache: &mut Cache, pack: bool) {
        cache.changed(&self.battery, pack);
    }

    fn net_energy_j(core: &Core) -> f64 {
        books::net_energy_j(core)
    }

    fn losses_j(core: &Core) -> (f64, f64) {
        let t = &core.totals;
        (t.sum(at::R0) + t.sum(at::RC), t.sum(GEARBOX) + t.sum(SLIP))
    }

    fn finish(
        &self,
        _ch: &Chassis,
        name: &str,
        core: Core,
        st: State,
        cycle: &PreparedCycle,
    ) -> Result<Run> {
        let t = &core.totals;
        let own = [
            ("gearbox_wh", "gearbox", t.sum(GEARBOX)),
            ("clutch_slip_wh", "engine clutch slip", t.sum(SLIP)),
        ];
        let ledger = st
            .books
            .ledger(t, &own, Source::Engine { generator: false });
        let e = &self.engine;
        st.books.finish(
            (name, cycle),
            core,
            ledger,
            (&e.fuel, e.tank_kg),
            self.soc_initial,
            &self.control,
            (st.in_gear, st.shifts),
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

    fn set_soc_initial(&mut self, soc: f64) -> bool {
        self.soc_initial = soc;
        true
    }

    fn charger_efficiency(&self) -> f64 {
        1.0
    }

    fn max_speed(&self) -> f64 {
        let top = self.engine.gearbox.ratios.last().copied().unwrap_or(1.0);
        self.engine.engine.max_speed.min(self.motor.max_speed_rad_s) / top
    }

    fn peak_power_w(&self) -> Option<f64> {
        let engine = Drive::peak_power_w(&self.engine).unwrap_or(0.0);
        Some(engine + self.motor.peak_power_w)
    }

    fn full_torque_demand_w(&self, _ch: &Chassis) -> Option<f64> {
        None
    }

    fn complete(&self, summary: &mut crate::results::vehicle::VehicleSummary) {
        Drive::complete(&self.engine, summary);
    }
}

impl Parallel {
    /// The history's row of a step under `s`: wheels `w`, split `p`, fuel `fuel` W, the pack's
    /// flows `flows` and its state of charge after it.
    fn row(
        &self,
        s: &CycleStep,
        w: &crate::powertrain::Wheels,
        p: &Split,
        fuel: f64,
        flows: &crate::components::battery::PackFlows,
        soc: f64,
    ) -> [f64; COLUMNS.len()] {
        let shortfall = s.v - w.v;
        [
            s.t,
            s.v * 3.6,
            w.v * 3.6,
            shortfall * 3.6,
            s.grade * 100.0,
            w.force,
            w.wheel,
            p.mode.code(),
            (p.gear + 1) as f64,
            p.engine_speed * RPM,
            p.engine_torque,
            self.engine.fuel.kg_of_j(fuel) * 1e3,
            fuel,
            p.motor_speed * RPM,
            p.motor_torque,
            p.electrical,
            flows.power_w,
            flows.current_a,
            flows.terminal_v,
            soc,
            p.shaft,
            p.slip,
            -w.friction,
            p.engine.brake,
        ]
    }
}
