//! The ideal drive as the run loops see it: its step (the chassis's chain to the driven shaft,
//! the store's power through one efficiency each way), its books, history and summary.

use super::Ideal;
use crate::chassis::kinematics::ChainConstants;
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

/// The ideal drive's columns, in file order.
pub(crate) const COLUMNS: &[&str] = &[
    "time_s",
    "target_speed_kmh",
    "speed_kmh",
    "trace_shortfall_kmh",
    "grade_pct",
    "tractive_force_n",
    "wheel_power_w",
    // The driven shaft's speed, rpm, and torque, N·m; the store's power into the drive, W, and
    // with the auxiliaries, W; the store's state of charge at the step's end.
    "shaft_speed_rpm",
    "shaft_torque_nm",
    "drive_power_w",
    "store_power_w",
    "soc",
    "friction_brake_power_w",
];

/// The sums the ideal drive books beside the chassis's: its loss (the slot the
/// battery-electric drive books its motor's in), the auxiliaries, the store's energy out and
/// in.
const LOSS: usize = at::MOTOR;
const OUT: usize = at::CHEM_OUT;
const IN: usize = at::CHEM_IN;

/// A step of the ideal drive at a candidate end speed.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Step {
    w: Wheels,
    shaft_speed: f64,
    torque: f64,
    shaft: f64,
    /// The store's power into the drive, and with the auxiliaries, W.
    drive: f64,
    store: f64,
    limit: Limit,
}

/// What a step works with.
struct Ctx<'a> {
    drive: &'a Ideal,
    ch: &'a Chassis,
    chain: &'a ChainConstants<f64>,
}

impl Ctx<'_> {
    fn finish(&self, out: &mut Step) {
        out.shaft = out.torque * out.shaft_speed;
        out.w.friction = if out.w.force < 0.0 {
            crate::chassis::kinematics::friction_brake(
                out.w.wheel,
                out.shaft,
                self.chain.regen_efficiency,
            )
        } else {
            0.0
        };
        out.drive = self.drive.store_power(out.shaft);
        out.store = out.drive + self.ch.aux_power_w;
    }
}

impl Candidates for Ctx<'_> {
    type Step = Step;

    fn evaluate(&self, s: &CycleStep, v0: f64, v: f64) -> Step {
        let v_mean = 0.5 * (v0 + v);
        let c = self.chain.chain(v_mean, (v - v0) / s.h, s.sin, s.cos);
        let mut out = Step {
            w: Wheels::of(v, v_mean, &c.k),
            shaft_speed: c.k.motor_speed,
            torque: c.torque,
            ..Step::default()
        };
        // No envelope: only the tyres' grip binds.
        if c.bound && out.w.force > self.chain.body.grip_force(s.cos) {
            out.limit = Limit::Grip;
        }
        self.finish(&mut out);
        out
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
        t.w.force / self.chain.body.grip_force(s.cos).max(1e-9) - 1.0
    }

    fn idle(&self, t: &mut Step, _h: f64) {
        t.torque = 0.0;
        self.finish(t);
    }
}

/// What the ideal drive carries from step to step: the store's net energy out, J.
pub(crate) struct State {
    drawn_j: f64,
}

impl Ideal {
    fn soc(&self, st: &State) -> f64 {
        self.soc_initial - st.drawn_j / self.capacity_j
    }
}

impl Drive for Ideal {
    type State = State;
    type Cache = ChainConstants<f64>;

    fn of(pt: &Powertrain) -> Option<&Self> {
        match pt {
            Powertrain::Ideal(p) => Some(p),
            _ => None,
        }
    }

    fn columns(&self) -> &'static [&'static str] {
        COLUMNS
    }

    fn start(&self, ch: &Chassis, core: &mut Core, _start: Start) -> (State, Self::Cache) {
        if let Some(h) = &mut core.recorder.history {
            let mut row = [0.0; COLUMNS.len()];
            (row[0], row[1], row[2]) = (core.t0, core.v0 * 3.6, core.v0 * 3.6);
            row[11] = self.soc_initial;
            h.push(&row);
        }
        (
            State { drawn_j: 0.0 },
            ChainConstants::new(ch, Envelope::unbounded()),
        )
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
            ch,
            chain,
        };
        let (step, delivered) = toward(&ctx, &mut core.totals.limits, s, core.v, ask);
        let w = step.w;
        let (h, energy) = (s.h, step.store * s.h);
        st.drawn_j += energy;
        let sum = w.force + w.wheel + step.store + w.v;
        if !sum.is_finite() {
            check(
                index,
                s.t,
                &[
                    ("tractive_force_n", w.force),
                    ("wheel_power_w", w.wheel),
                    ("store_power_w", step.store),
                    ("speed_kmh", w.v),
                ],
            )?;
        }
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
                shaft: step.shaft,
                electrical: step.drive,
                magnetic: 0.0,
                dc: step.drive,
                aux: ch.aux_power_w,
            },
        );
        let (out, store_in) = if energy >= 0.0 {
            (energy, 0.0)
        } else {
            (0.0, energy)
        };
        part[OUT] += out;
        part[IN] += store_in;
        part[at::TERMINAL_OUT] += out;
        part[at::REGEN] += store_in;
        let shortfall = s.v - w.v;
        t.book_shortfall(shortfall, h);
        core.v = w.v;
        t.steps += 1;
        let soc = self.soc(st);
        if let Some(hist) = core.recorder.due(last) {
            hist.push(&[
                s.t,
                s.v * 3.6,
                w.v * 3.6,
                shortfall * 3.6,
                s.grade * 100.0,
                w.force,
                w.wheel,
                step.shaft_speed * 30.0 / std::f64::consts::PI,
                step.torque,
                step.drive,
                step.store,
                soc,
                -w.friction,
            ]);
        }
        Ok(delivered)
    }

    fn changed(&self, _st: &mut State, _cache: &mut Self::Cache, _pack: bool) {}

    fn net_energy_j(core: &Core) -> f64 {
        core.totals.sum(OUT) + core.totals.sum(IN)
    }

    fn losses_j(core: &Core) -> (f64, f64) {
        (0.0, core.totals.sum(LOSS))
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
        let sinks = [
            s(at::AERO),
            s(at::ROLLING),
            s(at::GRADE),
            s(at::KINETIC),
            s(at::DRIVELINE),
            s(LOSS),
            s(at::AUX),
            s(at::FRICTION),
        ];
        let sources = [s(OUT), s(IN)];
        let ledger = VehicleLedger::new(
            &[
                ("aero_wh", "aerodynamic", sinks[0]),
                ("rolling_wh", "rolling", sinks[1]),
                ("grade_wh", "grade", sinks[2]),
                ("kinetic_wh", "kinetic (net)", sinks[3]),
                ("driveline_wh", "driveline", sinks[4]),
                ("drive_wh", "ideal drive", sinks[5]),
                ("aux_wh", "auxiliaries", sinks[6]),
                ("friction_brake_wh", "friction brakes", sinks[7]),
            ],
            &[
                ("store_out_wh", "store out", sources[0]),
                ("store_in_wh", "store in", sources[1]),
            ],
            VehicleLedger::closure(&sources, &sinks),
        );
        let store = Store {
            net_j: sources[0] + sources[1],
            charger_efficiency: 1.0,
            usable_j: self.capacity_j,
            soc_initial: self.soc_initial,
            soc_final: self.soc(&st),
            terminal_out_j: s(at::TERMINAL_OUT),
            regen_j: s(at::REGEN),
            ranges: [[0.0; 2]; 2],
        };
        summary::finish(name, cycle, core, store, ledger)
    }

    fn pack(&self) -> Option<&Pack> {
        None
    }

    fn pack_mut(&mut self) -> Option<&mut Pack> {
        None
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
        f64::INFINITY
    }

    fn peak_power_w(&self) -> Option<f64> {
        None
    }

    fn full_torque_demand_w(&self, _ch: &crate::chassis::Chassis) -> Option<f64> {
        None
    }
}
