//! The conventional drive as the run loops see it: its step (the chassis's chain to the final
//! drive's input, a gear by the schedule, the engine's operating point and fuel), its books,
//! history and summary.

use super::results::{EngineTemperatures, FuelSummary};
use super::warmup::Node;
use super::{Conventional, Point};
use crate::chassis::kinematics::{friction_brake, ChainConstants};
use crate::chassis::Chassis;
use crate::components::battery::Pack;
use crate::components::map_motor::Envelope;
use crate::error::{check_finite as check, Result};
use crate::powertrain::{Drive, Limit, Powertrain, Start, Wheels};
use crate::results::ledger::VehicleLedger;
use crate::results::Run;
use crate::run::core::Core;
use crate::run::prepared::{CycleStep, PreparedCycle};
use crate::run::search::{toward, Candidates};
use crate::run::summary::{self, Store};
use crate::run::totals::{at, book_drive, DriveFigures, PARTS};

/// The conventional drive's columns, in file order.
pub(crate) const COLUMNS: &[&str] = &[
    "time_s",
    "target_speed_kmh",
    "speed_kmh",
    "trace_shortfall_kmh",
    "grade_pct",
    "tractive_force_n",
    "wheel_power_w",
    // The gear (1: first), the engine's speed, rpm, and brake torque, N·m; its fuel, g/s and
    // W; the final drive's input power, W; the launch clutch's or the converter's slip, W.
    "gear",
    "engine_speed_rpm",
    "engine_torque_nm",
    "fuel_rate_g_per_s",
    "fuel_power_w",
    "shaft_power_w",
    "clutch_slip_w",
    "friction_brake_power_w",
];

/// The sums the conventional drive books beside the chassis's, in the slots the electric
/// drive books its own in (`DriveFigures` books the gearbox's loss in the motor's and the
/// clutch's slip in the inverter's).
const GEARBOX: usize = at::MOTOR;
const SLIP: usize = at::INVERTER;
const FRICTION: usize = at::R0;
const PUMPING: usize = at::RC;
const HEAT: usize = at::RC_STORED;
const FUEL: usize = at::CHEM_OUT;
const ALTERNATOR: usize = at::CHEM_IN;

/// A step of the conventional drive at a candidate end speed.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Step {
    w: Wheels,
    p: Point,
    limit: Limit,
    /// How far beyond the engine's full load (its torque over the most, less 1).
    over: f64,
}

/// What a step works with.
struct Ctx<'a> {
    drive: &'a Conventional,
    chain: &'a ChainConstants<f64>,
    /// The gear the step starts in, the accessories' draw at the crankshaft, W, and the
    /// engine's friction over a warm engine's.
    present: usize,
    accessories: f64,
    cold: f64,
}

impl Candidates for Ctx<'_> {
    type Step = Step;

    fn evaluate(&self, s: &CycleStep, v0: f64, v: f64) -> Step {
        let v_mean = 0.5 * (v0 + v);
        let c = self.chain.chain(v_mean, (v - v0) / s.h, s.sin, s.cos);
        let w = Wheels::of(v, v_mean, &c.k);
        let d = self.drive;
        let (w_out, t_out, acc) = (c.k.motor_speed.max(0.0), c.torque, self.accessories);
        let cold = self.cold;
        let (g, p) = d.gearbox.choose(
            self.present,
            (w_out, d.engine.idle_speed),
            |g| d.fuel_bound(g, w_out, t_out, acc, cold),
            |g| d.candidate(g, w_out, t_out, acc, cold),
        );
        let p = p.unwrap_or_else(|| d.point(g, w_out, t_out, acc, self.cold));
        let grip = c.bound.then(|| self.chain.body.grip_force(s.cos));
        self.step(w, p, grip)
    }

    fn wheels(t: &Step) -> &Wheels {
        &t.w
    }

    fn wheels_mut(t: &mut Step) -> &mut Wheels {
        &mut t.w
    }

    fn limit(t: &Step) -> Limit {
        t.limit
    }

    fn unlimit(t: &mut Step) {
        t.limit = Limit::None;
    }

    fn margin(&self, s: &CycleStep, t: &Step) -> f64 {
        let grip = t.w.force / self.chain.body.grip_force(s.cos).max(1e-9) - 1.0;
        grip.max(t.over)
    }

    fn idle(&self, t: &mut Step, _h: f64) {
        let p = self
            .drive
            .point(t.p.gear, 0.0, 0.0, self.accessories, self.cold);
        *t = self.step(t.w, p, None);
    }
}

impl Ctx<'_> {
    /// The step of point `p` under wheels `w`: its friction brakes, and the limit that binds
    /// (`grip`: the driven tyres' most force, where it may bind).
    fn step(&self, mut w: Wheels, p: Point, grip: Option<f64>) -> Step {
        w.friction = if w.force < 0.0 {
            friction_brake(w.wheel, p.shaft, self.chain.regen_efficiency)
        } else {
            0.0
        };
        let most = p.most;
        let over = if most > 0.0 {
            p.engine_torque / most - 1.0
        } else {
            1.0
        };
        let limit = if p.beyond && w.force > 0.0 {
            Limit::Motor
        } else if grip.is_some_and(|g| w.force > g) {
            Limit::Grip
        } else {
            Limit::None
        };
        Step { w, p, limit, over }
    }
}

/// What the conventional drive carries from step to step.
pub(crate) struct State {
    /// The present gear.
    gear: usize,
    /// Fuel burned, J; shifts; steps in each gear.
    fuel_j: f64,
    shifts: usize,
    in_gear: Vec<usize>,
    /// The engine's thermal node, and the time from the run's start, s.
    node: Node,
    t0: f64,
}

impl Drive for Conventional {
    type State = State;
    type Cache = ChainConstants<f64>;

    fn of(pt: &Powertrain) -> Option<&Self> {
        match pt {
            Powertrain::Conventional(p) => Some(p),
            _ => None,
        }
    }

    fn columns(&self) -> &'static [&'static str] {
        COLUMNS
    }

    fn start(&self, ch: &Chassis, core: &mut Core, start: Start) -> (State, Self::Cache) {
        if let Some(h) = &mut core.recorder.history {
            let mut row = [0.0; COLUMNS.len()];
            (row[0], row[1], row[2], row[7]) = (core.t0, core.v0 * 3.6, core.v0 * 3.6, 1.0);
            row[8] = self.engine.idle_speed * 30.0 / std::f64::consts::PI;
            h.push(&row);
        }
        let state = State {
            gear: 0,
            fuel_j: 0.0,
            shifts: 0,
            in_gear: vec![0; self.gearbox.ratios.len()],
            node: self.warmup.start(start.engine_c),
            t0: core.t0,
        };
        // No envelope at the final drive's input: the engine's limits are tested in its own step.
        (state, ChainConstants::new(ch, Envelope::unbounded()))
    }

    fn step(
        &self,
        ch: &Chassis,
        core: &mut Core,
        st: &mut State,
        chain: &mut Self::Cache,
        s: &CycleStep,
        ask: Option<f64>,
        index: usize,
        last: bool,
    ) -> Result<bool> {
        core.paths.step += 1;
        let ctx = Ctx {
            drive: self,
            chain,
            present: st.gear,
            accessories: self.accessories_w(ch.aux_power_w),
            cold: self.warmup.friction_factor(st.node.engine_c),
        };
        let (step, delivered) = toward(&ctx, &mut core.totals.limits, s, core.v, ask);
        let (w, p, h) = (step.w, step.p, s.h);
        let fuel = p.engine.fuel;
        let sum = w.force + w.wheel + fuel + w.v;
        if !sum.is_finite() {
            check(
                index,
                s.t,
                &[
                    ("tractive_force_n", w.force),
                    ("wheel_power_w", w.wheel),
                    ("fuel_power_w", fuel),
                    ("speed_kmh", w.v),
                ],
            )?;
        }
        if p.gear != st.gear {
            st.shifts += 1;
            st.gear = p.gear;
        }
        st.in_gear[p.gear] += 1;
        st.fuel_j += fuel * h;
        self.warmup.step(&mut st.node, fuel, h, s.t - st.t0);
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
                // The gearbox's loss, then the clutch's slip, in the slots `book_drive` books
                // the motor's and the inverter's in.
                electrical: p.gearbox_in,
                magnetic: 0.0,
                dc: p.gearbox_in + p.slip,
                aux: ch.aux_power_w,
            },
        );
        let op = p.engine;
        part[FRICTION] += op.friction * h;
        part[PUMPING] += op.pumping * h;
        part[HEAT] += (fuel - (op.brake + op.friction + op.pumping)) * h;
        part[FUEL] += fuel * h;
        part[ALTERNATOR] += (p.accessories - ch.aux_power_w) * h;
        let shortfall = s.v - w.v;
        t.book_shortfall(shortfall, h);
        core.v = w.v;
        t.steps += 1;
        if let Some(hist) = core.recorder.due(last) {
            hist.push(&[
                s.t,
                s.v * 3.6,
                w.v * 3.6,
                shortfall * 3.6,
                s.grade * 100.0,
                w.force,
                w.wheel,
                (p.gear + 1) as f64,
                p.engine_speed * 30.0 / std::f64::consts::PI,
                p.engine_torque,
                self.fuel.kg_of_j(fuel) * 1e3,
                fuel,
                p.shaft,
                p.slip,
                -w.friction,
            ]);
        }
        Ok(delivered)
    }

    fn changed(&self, _st: &mut State, _cache: &mut Self::Cache, _pack: bool) {}

    fn net_energy_j(core: &Core) -> f64 {
        core.totals.sum(FUEL)
    }

    fn losses_j(core: &Core) -> (f64, f64) {
        (0.0, core.totals.sum(GEARBOX) + core.totals.sum(SLIP))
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
        let lines: [(&str, &str, f64); 14] = [
            ("aero_wh", "aerodynamic", s(at::AERO)),
            ("rolling_wh", "rolling", s(at::ROLLING)),
            ("grade_wh", "grade", s(at::GRADE)),
            ("kinetic_wh", "kinetic (net)", s(at::KINETIC)),
            ("driveline_wh", "final drive", s(at::DRIVELINE)),
            ("gearbox_wh", "gearbox", s(GEARBOX)),
            ("clutch_slip_wh", "clutch or converter slip", s(SLIP)),
            ("engine_friction_wh", "engine friction", s(FRICTION)),
            ("engine_pumping_wh", "engine pumping", s(PUMPING)),
            ("engine_heat_wh", "engine heat (exhaust, coolant)", s(HEAT)),
            ("alternator_wh", "alternator", s(ALTERNATOR)),
            ("aux_wh", "auxiliaries", s(at::AUX)),
            ("friction_brake_wh", "friction brakes", s(at::FRICTION)),
            ("fuel_wh", "fuel", s(FUEL)),
        ];
        let (sinks, source) = lines.split_at(13);
        let sink_j: Vec<f64> = sinks.iter().map(|l| l.2).collect();
        let source_j = [source[0].2];
        let ledger = VehicleLedger::new(sinks, source, VehicleLedger::closure(&source_j, &sink_j));
        let fuel_kg = self.fuel.kg_of_j(st.fuel_j);
        let tank_j = self.tank_kg * self.fuel.lower_heating_value_j_per_kg;
        let store = Store {
            net_j: s(FUEL),
            charger_efficiency: 1.0,
            usable_j: tank_j,
            soc_initial: 1.0,
            soc_final: 1.0 - fuel_kg / self.tank_kg,
            terminal_out_j: s(FUEL),
            regen_j: 0.0,
            ranges: [[0.0; 2]; 2],
        };
        let mut run = summary::finish(name, cycle, core, store, ledger)?;
        let distance_m = run.summary.distance_km * 1e3;
        run.summary.fuel = Some(FuelSummary::of(
            &self.fuel, fuel_kg, distance_m, st.in_gear, st.shifts,
        ));
        if let Some(f) = run.summary.fuel.as_mut() {
            f.engine = EngineTemperatures::of(&st.node);
        }
        Ok(run)
    }

    fn pack(&self) -> Option<&Pack> {
        None
    }

    fn pack_mut(&mut self) -> Option<&mut Pack> {
        None
    }

    fn soc_initial(&self) -> f64 {
        1.0
    }

    fn charger_efficiency(&self) -> f64 {
        1.0
    }

    fn max_speed(&self) -> f64 {
        let top = self.gearbox.ratios.last().copied().unwrap_or(1.0);
        self.engine.max_speed / top
    }

    fn peak_power_w(&self) -> Option<f64> {
        let e = &self.engine;
        let (x, y) = (e.full_load.x(), e.full_load.y());
        Some(x.iter().zip(y).map(|(w, t)| w * t).fold(0.0, f64::max))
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
