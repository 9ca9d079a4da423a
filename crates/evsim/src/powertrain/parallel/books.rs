//! What both hybrids (the parallel and the power split) carry and add up the same way: the
//! pack's state and the engine's thermal node, the engine's and the machines' sums, a step's
//! pack limits and cost terms, the run's books, and the summary's fuel and hybrid blocks. Each
//! hybrid's own step decides its operating point and passes its figures here.

use super::control::{Control, Costing};
use super::results::HybridSummary;
use super::{Mode, PackRoom};
use crate::chassis::Chassis;
use crate::components::battery::{Circuit, Pack, PackFlows, PackState, StepConstants};
use crate::error::Result;
use crate::powertrain::conventional::engine::Operating;
use crate::powertrain::conventional::results::{EngineTemperatures, FuelSummary};
use crate::powertrain::conventional::warmup::Node;
use crate::powertrain::conventional::{Fuel, Warmup};
use crate::powertrain::{Start, Wheels};
use crate::results::ledger::{Line, VehicleLedger};
use crate::results::Run;
use crate::run::core::Core;
use crate::run::prepared::{CycleStep, PreparedCycle};
use crate::run::summary::{self, Store};
use crate::run::totals::{at, book_drive, book_pack, DriveFigures, Totals, PARTS};

/// The sums (J) a hybrid adds up one step at a time (it has one path: plain sums).
pub(crate) mod sum {
    pub(crate) const FUEL: usize = 0;
    pub(crate) const FRICTION: usize = 1;
    pub(crate) const PUMPING: usize = 2;
    pub(crate) const HEAT: usize = 3;
    /// The traction machine's loss, and the generator's (a power split's MG1).
    pub(crate) const MOTOR: usize = 4;
    pub(crate) const GENERATOR: usize = 5;
    pub(crate) const INVERTER: usize = 6;
    /// The traction machine's shaft energy out (≥ 0) and in (≤ 0).
    pub(crate) const SHAFT_OUT: usize = 7;
    pub(crate) const SHAFT_IN: usize = 8;
    pub(crate) const N: usize = 9;
}

/// What a hybrid's fuel turns into before its machines, for the ledger's lines: an engine's
/// friction, pumping and heat (and a generator's loss), or a fuel cell's heat and its DC/DC
/// converter's loss.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Source {
    Engine { generator: bool },
    FuelCell,
}

/// What a hybrid carries from step to step besides its own (a gear).
pub(crate) struct Books {
    /// Whether the engine ran in the last step, and for how long since it started, s.
    pub on: bool,
    pub on_s: f64,
    pub pack: PackState,
    /// The engine's thermal node (`None`: no engine, a fuel cell's).
    pub node: Option<Node>,
    pub t0: f64,
    pub starts: usize,
    pub sums: [f64; sum::N],
    /// Time with the engine on, and with the machine driving alone, s.
    pub engine_s: f64,
    pub electric_s: f64,
}

/// What a hybrid keeps to be quick: the chain's constants to its driven shaft (no envelope
/// there: each hybrid tests its machines' and engine's own), and the pack's step constants.
pub(crate) struct Cache {
    pub chain: crate::chassis::kinematics::ChainConstants<f64>,
    pub constants: StepConstants,
}

impl Cache {
    /// At a run's start (the pack's constants worked out at the first step).
    pub(crate) fn new(ch: &Chassis, pack: &Pack) -> Self {
        Cache {
            chain: crate::chassis::kinematics::ChainConstants::new(
                ch,
                crate::components::map_motor::Envelope::unbounded(),
            ),
            constants: pack.constants(f64::NAN),
        }
    }

    /// The pack's parameters changed (a thermal step's): its constants are worked out anew.
    pub(crate) fn changed(&mut self, pack: &Pack, changed: bool) {
        if changed {
            self.constants = pack.constants(f64::NAN);
        }
    }
}

/// A hybrid run's net energy from its stores as its test counts it: the fuel's (the pack's
/// net change is reported and judged beside it, J1711), J.
pub(crate) fn net_energy_j(core: &Core) -> f64 {
    core.totals.sum(at::FUEL)
}

/// A step's pack: its circuit, the auxiliaries it serves (W), its room for the machines and
/// the cost's terms.
pub(crate) struct StepPack {
    pub circuit: Circuit,
    pub aux: f64,
    pub room: PackRoom,
    pub costing: Costing,
}

/// The pack in `state` over a step (`kc`): its circuit, the auxiliaries' `aux_w` it serves
/// (W: all of it where it can), and the machines' room beside them.
pub(crate) fn pack_room(
    pack: &Pack,
    state: &mut PackState,
    kc: &StepConstants,
    aux_w: f64,
) -> (Circuit, f64, PackRoom) {
    let circuit = pack.circuit(state, kc);
    let soc = state.soc;
    let discharge = pack.available_discharge(soc, &circuit);
    let aux = aux_w.min(discharge.max(0.0));
    let room = PackRoom {
        discharge: (discharge - aux).max(0.0),
        charge: pack.available_charge(soc, &circuit).min(0.0),
    };
    (circuit, aux, room)
}

/// What a step gives the books: the operating point's mode, the engine's powers (its fuel
/// without a start's, W), the machines' (traction: speed, torque, electrical; the generator's
/// loss; all machines' electrical power, W), the DC side (W), and the figures `book_drive`
/// takes between the final drive and the machines (`shaft`, `electrical`, `dc`: see the
/// kinds' slot use).
pub(crate) struct Taken {
    pub mode: Mode,
    pub engine: Operating,
    pub motor: (f64, f64, f64),
    pub generator_loss: f64,
    pub electrical: f64,
    pub dc: f64,
    pub drive: (f64, f64, f64),
}

impl Books {
    /// At a run's start: the pack at `soc_initial`, the engine soaked as `start` says.
    pub(crate) fn start(
        pack: &Pack,
        soc_initial: f64,
        warmup: Option<&Warmup>,
        core: &Core,
        start: Start,
    ) -> Self {
        Books {
            on: false,
            on_s: 0.0,
            pack: pack.initial_state(soc_initial),
            node: warmup.map(|w| w.start(start.engine_c)),
            t0: core.t0,
            starts: 0,
            sums: [0.0; sum::N],
            engine_s: 0.0,
            electric_s: 0.0,
        }
    }

    /// The pack over step `s`: its constants (`kc`, worked out anew where the step's length
    /// changed), circuit, the auxiliaries it serves, the machines' room and the cost's terms.
    pub(crate) fn step_pack(
        &mut self,
        pack: &Pack,
        kc: &mut StepConstants,
        ch: &Chassis,
        control: &Control,
        h: f64,
    ) -> StepPack {
        if kc.h() != h {
            *kc = pack.constants(h);
        }
        let (circuit, aux, room) = pack_room(pack, &mut self.pack, kc, ch.aux_power_w);
        let soc = self.pack.soc;
        StepPack {
            circuit,
            aux,
            room,
            costing: Costing {
                equivalence: control.equivalence_at(soc),
                start_w: control.start_fuel_j / h,
                held: self.on && self.on_s < control.min_on_s,
                circuit,
                aux,
            },
        }
    }

    /// The fuel power of a step in `mode` burning `fuel` W: a start's `start_w` added (and
    /// counted) where the engine starts.
    fn fuel(&mut self, mode: Mode, fuel: f64, start_w: f64) -> f64 {
        if mode == Mode::Engine && !self.on {
            self.starts += 1;
            fuel + start_w
        } else {
            fuel
        }
    }

    /// Steps the pack under the step `t` (the pack's `sp` for it), adds it to the sums and to
    /// the run's books in `core`; the pack's flows.
    /// Books step `t` (the `index`-th, the pack's `sp` for it): its fuel with a start's
    /// (counted), the pack's step, the sums, the run's books in `core` and the inverters'
    /// loss; refuses figures that are not finite. The fuel power (W) and the pack's flows.
    pub(crate) fn book(
        &mut self,
        parts: (&Pack, &StepConstants, Option<&Warmup>),
        core: &mut Core,
        (ch, s, w, index): (&Chassis, &CycleStep, &Wheels, usize),
        sp: &StepPack,
        t: &Taken,
    ) -> Result<(f64, PackFlows)> {
        let fuel = self.fuel(t.mode, t.engine.fuel, sp.costing.start_w);
        let flows = self.book_flows(parts, core, (ch, s, w), sp, t, fuel);
        self.check((index, s), w, fuel, t.dc, &flows)?;
        self.sums[sum::INVERTER] += (t.dc - t.electrical) * s.h;
        Ok((fuel, flows))
    }

    /// The engine's friction over a warm one's, from the thermal node (1: no engine, or
    /// `warmup` not given).
    pub(crate) fn cold(&self, warmup: Option<&Warmup>) -> f64 {
        match (warmup, self.node) {
            (Some(w), Some(n)) => w.friction_factor(n.engine_c),
            _ => 1.0,
        }
    }

    /// [`Books::book`]'s pack step and sums, with the step's `fuel` power (W).
    fn book_flows(
        &mut self,
        (pack, kc, warmup): (&Pack, &StepConstants, Option<&Warmup>),
        core: &mut Core,
        (ch, s, w): (&Chassis, &CycleStep, &Wheels),
        sp: &StepPack,
        t: &Taken,
        fuel: f64,
    ) -> PackFlows {
        let h = s.h;
        let flows = pack.step(&mut self.pack, kc, &sp.circuit, t.dc + sp.aux);
        let on = t.mode == Mode::Engine;
        // The time since the engine started: from a start's step on.
        self.on_s = match (on, self.on) {
            (true, true) => self.on_s + h,
            (true, false) => h,
            (false, _) => 0.0,
        };
        self.on = on;
        let (op, m) = (t.engine, &mut self.sums);
        m[sum::FUEL] += fuel * h;
        m[sum::FRICTION] += op.friction * h;
        m[sum::PUMPING] += op.pumping * h;
        m[sum::HEAT] += (fuel - (op.brake + op.friction + op.pumping)) * h;
        let (w_m, t_m, e_m) = t.motor;
        let shaft = t_m * w_m;
        m[sum::MOTOR] += (e_m - shaft) * h;
        m[sum::GENERATOR] += t.generator_loss * h;
        m[if shaft >= 0.0 {
            sum::SHAFT_OUT
        } else {
            sum::SHAFT_IN
        }] += shaft * h;
        match t.mode {
            Mode::Engine => self.engine_s += h,
            Mode::Electric => self.electric_s += h,
            _ => {}
        }
        if let (Some(w), Some(n)) = (warmup, &mut self.node) {
            w.step(n, fuel, h, s.t - self.t0);
        }
        let totals = &mut core.totals;
        let part = &mut totals.parts[totals.steps % PARTS];
        let (shaft, electrical, dc) = t.drive;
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
                shaft,
                electrical,
                magnetic: 0.0,
                dc,
                aux: sp.aux,
            },
        );
        book_pack(part, h, &flows);
        part[at::FUEL] += fuel * h;
        totals.aux_unserved += (ch.aux_power_w - sp.aux) * h;
        totals.book_shortfall(s.v - w.v, h);
        core.v = w.v;
        totals.steps += 1;
        flows
    }

    /// Refuses a step whose figures are not finite, naming them (`index` numbers the step).
    fn check(
        &self,
        (index, s): (usize, &CycleStep),
        w: &Wheels,
        fuel: f64,
        dc: f64,
        flows: &PackFlows,
    ) -> Result<()> {
        let soc = self.pack.soc;
        let sum = w.force + w.wheel + fuel + w.v + dc + flows.current_a + soc;
        if sum.is_finite() {
            return Ok(());
        }
        crate::error::check_finite(
            index,
            s.t,
            &[
                ("tractive_force_n", w.force),
                ("wheel_power_w", w.wheel),
                ("fuel_power_w", fuel),
                ("speed_kmh", w.v),
                ("motor_power_w", dc),
                ("battery_current_a", flows.current_a),
                ("soc", soc),
            ],
        )
    }

    /// The ledger's source, machine and pack lines from these sums and the run's `t`, with a
    /// kind's own lines `own` (its gearbox's) after the final drive's.
    pub(crate) fn ledger(&self, t: &Totals, own: &[Line], source: Source) -> VehicleLedger {
        let s = |at| t.sum(at);
        let m = &self.sums;
        let mut sinks: Vec<Line> = vec![
            ("aero_wh", "aerodynamic", s(at::AERO)),
            ("rolling_wh", "rolling", s(at::ROLLING)),
            ("grade_wh", "grade", s(at::GRADE)),
            ("kinetic_wh", "kinetic (net)", s(at::KINETIC)),
            ("driveline_wh", "final drive", s(at::DRIVELINE)),
        ];
        sinks.extend_from_slice(own);
        match source {
            Source::Engine { generator } => {
                sinks.extend_from_slice(&[
                    ("engine_friction_wh", "engine friction", m[sum::FRICTION]),
                    ("engine_pumping_wh", "engine pumping", m[sum::PUMPING]),
                    (
                        "engine_heat_wh",
                        "engine heat (exhaust, coolant)",
                        m[sum::HEAT],
                    ),
                ]);
                if generator {
                    sinks.push(("generator_wh", "generator (MG1)", m[sum::GENERATOR]));
                }
            }
            Source::FuelCell => sinks.extend_from_slice(&[
                ("fuel_cell_wh", "fuel cell (heat)", m[sum::HEAT]),
                ("dc_dc_wh", "DC/DC converter", m[sum::GENERATOR]),
            ]),
        }
        sinks.extend_from_slice(&[
            ("motor_wh", "motor", m[sum::MOTOR]),
            ("inverter_wh", "inverter", m[sum::INVERTER]),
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
        ]);
        let sources = [
            ("fuel_wh", "fuel", m[sum::FUEL]),
            ("battery_out_wh", "battery out", s(at::CHEM_OUT)),
            ("battery_in_wh", "battery in", s(at::CHEM_IN)),
        ];
        let sink_j: Vec<f64> = sinks.iter().map(|l| l.2).collect();
        let source_j: Vec<f64> = sources.iter().map(|l| l.2).collect();
        VehicleLedger::new(&sinks, &sources, VehicleLedger::closure(&source_j, &sink_j))
    }

    /// The run's summary and history: the fuel (`fuel`, a tank of `tank_kg`) as the store, the
    /// pack's figures, the fuel and hybrid blocks (`gears`: the steps in each gear and the
    /// shifts, where the kind has gears).
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn finish(
        self,
        (name, cycle): (&str, &PreparedCycle),
        core: Core,
        ledger: VehicleLedger,
        (fuel, tank_kg): (&Fuel, f64),
        soc_initial: f64,
        control: &Control,
        gears: (Vec<usize>, usize),
    ) -> Result<Run> {
        let t = &core.totals;
        let fuel_j = self.sums[sum::FUEL];
        let store = Store {
            net_j: fuel_j,
            charger_efficiency: 1.0,
            usable_j: tank_kg * fuel.lower_heating_value_j_per_kg,
            soc_initial,
            soc_final: self.pack.soc,
            terminal_out_j: t.sum(at::TERMINAL_OUT),
            regen_j: t.sum(at::REGEN),
            ranges: t.ranges(),
        };
        let battery_net_wh = (t.sum(at::TERMINAL_OUT) + t.sum(at::REGEN)) / 3600.0;
        let mut run = summary::finish(name, cycle, core, store, ledger)?;
        let distance_m = run.summary.distance_km * 1e3;
        let mut f = FuelSummary::of(fuel, fuel.kg_of_j(fuel_j), distance_m, gears.0, gears.1);
        if let Some(n) = &self.node {
            f.engine = EngineTemperatures::of(n);
        }
        run.summary.fuel = Some(f);
        let (ratio, sustaining) = HybridSummary::net_energy(battery_net_wh, fuel_j / 3600.0);
        run.summary.hybrid = Some(HybridSummary {
            controller: control.strategy.name().to_string(),
            engine_starts: self.starts,
            engine_on_s: self.engine_s,
            electric_s: self.electric_s,
            motor_shaft_out_wh: self.sums[sum::SHAFT_OUT] / 3600.0,
            motor_shaft_in_wh: self.sums[sum::SHAFT_IN] / 3600.0,
            battery_net_wh,
            net_energy_change_fraction: ratio,
            charge_sustaining: sustaining,
            correction: None,
        });
        Ok(run)
    }
}
