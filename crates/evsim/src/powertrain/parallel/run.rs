//! The parallel hybrid as the run loops see it: its step (the chassis's chain to the gearbox's
//! output, the controller's engine decision, each gear's split and the gear of least cost, the
//! pack stepped under it), its books, history and summary.

use super::results::HybridSummary;
use super::step::{Ctx, Step};
use super::{Mode, PackRoom, Parallel, Split};
use crate::chassis::kinematics::ChainConstants;
use crate::chassis::Chassis;
use crate::components::battery::{Circuit, Pack, PackState, StepConstants};
use crate::components::map_motor::Envelope;
use crate::error::{check_finite as check, Result};
use crate::powertrain::conventional::results::{EngineTemperatures, FuelSummary};
use crate::powertrain::conventional::warmup::Node;
use crate::powertrain::{Drive, Powertrain, Start};
use crate::results::ledger::VehicleLedger;
use crate::results::Run;
use crate::run::core::Core;
use crate::run::prepared::{CycleStep, PreparedCycle};
use crate::run::search::toward;
use crate::run::summary::{self, Store};
use crate::run::totals::{at, book_drive, book_pack, DriveFigures, PARTS};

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
];

const RPM: f64 = 30.0 / std::f64::consts::PI;
/// The slots `book_drive` books the motor's and the inverter's losses in take the gearbox's
/// loss and the clutch's slip (as the conventional drive's do).
const GEARBOX: usize = at::MOTOR;
const SLIP: usize = at::INVERTER;

/// What the hybrid carries from step to step.
pub(crate) struct State {
    gear: usize,
    on: bool,
    pack: PackState,
    node: Node,
    t0: f64,
    shifts: usize,
    in_gear: Vec<usize>,
    starts: usize,
    /// Plain sums, J (the hybrid has one path, so its own books need no parts): fuel (starts
    /// included), the engine's friction, pumping and heat, the machine's and the inverter's
    /// losses, the machine's shaft energy out and in; times, s.
    fuel_j: f64,
    friction_j: f64,
    pumping_j: f64,
    heat_j: f64,
    motor_j: f64,
    inverter_j: f64,
    shaft_out_j: f64,
    shaft_in_j: f64,
    engine_s: f64,
    electric_s: f64,
}

/// What the hybrid keeps to be quick.
pub(crate) struct Cache {
    chain: ChainConstants<f64>,
    constants: StepConstants,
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
        let mut pack = self.battery.initial_state(self.soc_initial);
        if let Some(h) = &mut core.recorder.history {
            let c = self
                .battery
                .circuit(&mut pack, &self.battery.constants(1.0));
            let mut row = [0.0; COLUMNS.len()];
            (row[0], row[1], row[2], row[8]) = (core.t0, core.v0 * 3.6, core.v0 * 3.6, 1.0);
            (row[18], row[19]) = (c.ocv_v, pack.soc);
            h.push(&row);
        }
        let state = State {
            gear: 0,
            on: false,
            pack,
            node: self.engine.warmup.start(start.engine_c),
            t0: core.t0,
            shifts: 0,
            in_gear: vec![0; self.engine.gearbox.ratios.len()],
            starts: 0,
            fuel_j: 0.0,
            friction_j: 0.0,
            pumping_j: 0.0,
            heat_j: 0.0,
            motor_j: 0.0,
            inverter_j: 0.0,
            shaft_out_j: 0.0,
            shaft_in_j: 0.0,
            engine_s: 0.0,
            electric_s: 0.0,
        };
        let cache = Cache {
            chain: ChainConstants::new(ch, Envelope::unbounded()),
            constants: self.battery.constants(f64::NAN),
        };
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
        let pack = &self.battery;
        if cache.constants.h() != s.h {
            cache.constants = pack.constants(s.h);
        }
        let circuit = pack.circuit(&mut st.pack, &cache.constants);
        let discharge = pack.available_discharge(st.pack.soc, &circuit);
        let aux = ch.aux_power_w.min(discharge.max(0.0));
        let control = &self.control;
        let ctx = Ctx {
            circuit,
            aux,
            equivalence: control.equivalence_at(st.pack.soc),
            start_w: control.start_fuel_j / s.h,
            drive: self,
            chain: &cache.chain,
            present: st.gear,
            was_on: st.on,
            soc: st.pack.soc,
            cold: self.engine.warmup.friction_factor(st.node.engine_c),
            room: PackRoom {
                discharge: (discharge - aux).max(0.0),
                charge: pack.available_charge(st.pack.soc, &circuit).min(0.0),
            },
        };
        let (step, delivered) = toward(&ctx, &mut core.totals.limits, s, core.v, ask);
        self.book(
            ch,
            core,
            st,
            &cache.constants,
            s,
            &step,
            &circuit,
            aux,
            index,
            last,
        )?;
        Ok(delivered)
    }

    fn changed(&self, _st: &mut State, cache: &mut Cache, pack: bool) {
        if pack {
            cache.constants = self.battery.constants(f64::NAN);
        }
    }

    fn net_energy_j(core: &Core) -> f64 {
        // The fuel's: a hybrid's test result is its fuel, the pack's net change reported and
        // judged beside it (J1711).
        core.totals.sum(at::FUEL)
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
        let s = |at| t.sum(at);
        let ledger = ledger(t, &st);
        let fuel = &self.engine.fuel;
        let fuel_kg = fuel.kg_of_j(st.fuel_j);
        let store = Store {
            net_j: st.fuel_j,
            charger_efficiency: 1.0,
            usable_j: self.engine.tank_kg * fuel.lower_heating_value_j_per_kg,
            soc_initial: self.soc_initial,
            soc_final: st.pack.soc,
            terminal_out_j: s(at::TERMINAL_OUT),
            regen_j: s(at::REGEN),
            ranges: t.ranges(),
        };
        let battery_net_wh = (s(at::TERMINAL_OUT) + s(at::REGEN)) / 3600.0;
        let mut run = summary::finish(name, cycle, core, store, ledger)?;
        let distance_m = run.summary.distance_km * 1e3;
        let mut f = FuelSummary::of(fuel, fuel_kg, distance_m, st.in_gear, st.shifts);
        f.engine = EngineTemperatures::of(&st.node);
        run.summary.fuel = Some(f);
        let (ratio, sustaining) = HybridSummary::net_energy(battery_net_wh, st.fuel_j / 3600.0);
        run.summary.hybrid = Some(HybridSummary {
            controller: self.control.strategy.name().to_string(),
            engine_starts: st.starts,
            engine_on_s: st.engine_s,
            electric_s: st.electric_s,
            motor_shaft_out_wh: st.shaft_out_j / 3600.0,
            motor_shaft_in_wh: st.shaft_in_j / 3600.0,
            battery_net_wh,
            net_energy_change_fraction: ratio,
            charge_sustaining: sustaining,
            correction: None,
        });
        Ok(run)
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
    /// Steps the pack under the chosen step (its circuit `circuit` was computed for it, the
    /// auxiliaries `aux` served from it) and books the step: the engine's and the machine's
    /// sums, the ledger, the limits, the history.
    #[allow(clippy::too_many_arguments)]
    fn book(
        &self,
        ch: &Chassis,
        core: &mut Core,
        st: &mut State,
        kc: &StepConstants,
        s: &CycleStep,
        step: &Step,
        circuit: &Circuit,
        aux: f64,
        index: usize,
        last: bool,
    ) -> Result<()> {
        let pack = &self.battery;
        let (w, p, h) = (step.w, step.p, s.h);
        p.regen_limit.count_regen(&mut core.totals.limits);
        let on = p.mode == Mode::Engine;
        let start_j = if on && !st.on {
            st.starts += 1;
            self.control.start_fuel_j / h
        } else {
            0.0
        };
        let fuel = p.engine.fuel + start_j;
        let flows = pack.step(&mut st.pack, kc, circuit, p.dc + aux);
        let sum = w.force + w.wheel + fuel + w.v + p.dc + flows.current_a + st.pack.soc;
        if !sum.is_finite() {
            check(
                index,
                s.t,
                &[
                    ("tractive_force_n", w.force),
                    ("wheel_power_w", w.wheel),
                    ("fuel_power_w", fuel),
                    ("speed_kmh", w.v),
                    ("motor_power_w", p.dc),
                    ("battery_current_a", flows.current_a),
                    ("soc", st.pack.soc),
                ],
            )?;
        }
        st.add(&p, fuel, h);
        self.engine.warmup.step(&mut st.node, fuel, h, s.t - st.t0);
        let t = &mut core.totals;
        let part = &mut t.parts[t.steps % PARTS];
        book_drive(
            part,
            &DriveFigures {
                h,
                v_mean: w.v_mean,
                aero: w.aero,
                rolling: w.rolling,
                grade: w.grade,
                inertia: w.inertia,
                wheel: w.wheel,
                friction: w.friction,
                shaft: p.shaft,
                electrical: p.gearbox_in,
                magnetic: 0.0,
                dc: p.gearbox_in + p.slip,
                aux,
            },
        );
        book_pack(part, h, &flows);
        part[at::FUEL] += fuel * h;
        t.aux_unserved += (ch.aux_power_w - aux) * h;
        let shortfall = s.v - w.v;
        t.book_shortfall(shortfall, h);
        core.v = w.v;
        t.steps += 1;
        if let Some(hist) = core.recorder.due(last) {
            hist.push(&self.row(s, &w, &p, fuel, &flows, st.pack.soc));
        }
        Ok(())
    }
}

impl State {
    /// Adds a step of split `p` burning `fuel` W (a start's included) over `h` s to the
    /// hybrid's own sums.
    fn add(&mut self, p: &Split, fuel: f64, h: f64) {
        self.on = p.mode == Mode::Engine;
        if p.gear != self.gear {
            self.shifts += 1;
            self.gear = p.gear;
        }
        self.in_gear[p.gear] += 1;
        let op = p.engine;
        self.fuel_j += fuel * h;
        self.friction_j += op.friction * h;
        self.pumping_j += op.pumping * h;
        self.heat_j += (fuel - (op.brake + op.friction + op.pumping)) * h;
        let shaft = p.motor_torque * p.motor_speed;
        self.motor_j += (p.electrical - shaft) * h;
        self.inverter_j += (p.dc - p.electrical) * h;
        if shaft >= 0.0 {
            self.shaft_out_j += shaft * h;
        } else {
            self.shaft_in_j += shaft * h;
        }
        if p.mode == Mode::Engine {
            self.engine_s += h;
        } else if p.mode == Mode::Electric {
            self.electric_s += h;
        }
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
        ]
    }
}

/// The run's ledger: its chassis's, gearbox's and pack's sums in `t`, the engine's and the
/// machine's in `st`; fuel and the pack's chemical energy its sources.
fn ledger(t: &crate::run::totals::Totals, st: &State) -> VehicleLedger {
    let s = |at| t.sum(at);
    let sinks: [(&str, &str, f64); 16] = [
        ("aero_wh", "aerodynamic", s(at::AERO)),
        ("rolling_wh", "rolling", s(at::ROLLING)),
        ("grade_wh", "grade", s(at::GRADE)),
        ("kinetic_wh", "kinetic (net)", s(at::KINETIC)),
        ("driveline_wh", "final drive", s(at::DRIVELINE)),
        ("gearbox_wh", "gearbox", s(GEARBOX)),
        ("clutch_slip_wh", "engine clutch slip", s(SLIP)),
        ("engine_friction_wh", "engine friction", st.friction_j),
        ("engine_pumping_wh", "engine pumping", st.pumping_j),
        (
            "engine_heat_wh",
            "engine heat (exhaust, coolant)",
            st.heat_j,
        ),
        ("motor_wh", "motor", st.motor_j),
        ("inverter_wh", "inverter", st.inverter_j),
        ("aux_wh", "auxiliaries", s(at::AUX)),
        ("friction_brake_wh", "friction brakes", s(at::FRICTION)),
        (
            "battery_resistive_wh",
            "battery resistance",
            s(at::R0) + s(at::RC),
        ),
        (
            "battery_rc_stored_wh",
            "battery RC stored",
            s(at::RC_STORED),
        ),
    ];
    let sources = [
        ("fuel_wh", "fuel", st.fuel_j),
        ("battery_out_wh", "battery out", s(at::CHEM_OUT)),
        ("battery_in_wh", "battery in", s(at::CHEM_IN)),
    ];
    let sink_j: Vec<f64> = sinks.iter().map(|l| l.2).collect();
    let source_j: Vec<f64> = sources.iter().map(|l| l.2).collect();
    VehicleLedger::new(&sinks, &sources, VehicleLedger::closure(&source_j, &sink_j))
}
