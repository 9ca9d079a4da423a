//! The battery-electric drive as the run loops see it ([`Drive`]): its state (the pack's, the
//! machine's current, a forward run's dynamics), its caches (the pack's constants for the step
//! length, the chain's constants, the block's), one step with its books, and the summary.

use super::block::BlockCache;
use super::step::{Ctx, Step};
use super::{Electric, Traction};
use crate::chassis::kinematics::ChainConstants;
use crate::chassis::Chassis;
use crate::components::battery::{Circuit, Pack, PackState, StepConstants};
use crate::components::inverter::Inverter;
use crate::error::{check_finite as check, Result};
use crate::powertrain::{Drive, Limit, Powertrain, Start};
use crate::quadrant::quadrant;
use crate::results::vehicle::{electric_column as col, ELECTRIC_COLUMNS};
use crate::results::Run;
use crate::run::core::Core;
use crate::run::prepared::{CycleStep, PreparedCycle};
use crate::run::search::{coast, highest_reachable};
use crate::run::summary::{self, Store};
use crate::run::totals::{at, book_drive, book_pack, DriveFigures, PARTS};

/// What a battery-electric run carries from step to step.
pub(crate) struct State<D> {
    pub pack: PackState,
    /// The machine's current at the end of the previous step, A (a DC machine's).
    pub current_prev: f64,
    /// A forward run's dynamics of the machine (the DC armature and gain loop), where it has
    /// them.
    pub dynamics: Option<D>,
}

/// What a battery-electric run keeps to be quick.
pub(crate) struct Cache {
    /// The battery's constants for the current step length (recomputed when it changes).
    pub constants: StepConstants,
    /// The chain's constants, from the chassis and the machine's envelope.
    pub chain: ChainConstants<f64>,
    /// The motor map's look-up hint.
    pub map_hint: [usize; 2],
    /// The block's columns, window and widths.
    pub block: BlockCache,
}

/// The `Drive` of a battery-electric powertrain variant.
macro_rules! variant {
    ($machine:ty, $variant:ident) => {
        impl Drive for Electric<$machine> {
            type State = State<<$machine as Traction>::Dynamics>;
            type Cache = Cache;

            fn of(pt: &Powertrain) -> Option<&Self> {
                match pt {
                    Powertrain::$variant(p) => Some(p),
                    _ => None,
                }
            }

            fn columns(&self) -> &'static [&'static str] {
                ELECTRIC_COLUMNS
            }

            fn start(&self, ch: &Chassis, core: &mut Core, start: Start) -> (Self::State, Cache) {
                self.start_run(ch, core, start)
            }

            #[inline(always)]
            fn step(
                &self,
                ch: &Chassis,
                core: &mut Core,
                st: &mut Self::State,
                cache: &mut Cache,
                s: &CycleStep,
                ask: Option<f64>,
                index: usize,
                last: bool,
            ) -> Result<bool> {
                self.step_run(ch, core, st, cache, s, ask, index, last)
            }

            fn follow(
                &self,
                ch: &Chassis,
                core: &mut Core,
                st: &mut Self::State,
                cache: &mut Cache,
                cycle: &PreparedCycle,
                first: usize,
            ) -> Result<(usize, bool)> {
                super::block::follow(self, ch, core, st, cache, cycle, first)
            }

            fn changed(&self, st: &mut Self::State, cache: &mut Cache, pack: bool) {
                if pack {
                    st.pack.carry = crate::components::battery::Carry::NONE;
                }
                cache.constants = self.battery.constants(f64::NAN);
                cache.block.changed();
            }

            fn net_energy_j(core: &Core) -> f64 {
                let t = &core.totals;
                t.sum(at::CHEM_OUT) + t.sum(at::CHEM_IN)
            }

            fn losses_j(core: &Core) -> (f64, f64) {
                let t = &core.totals;
                (
                    t.sum(at::R0) + t.sum(at::RC),
                    t.sum(at::MOTOR) + t.sum(at::INVERTER),
                )
            }

            fn finish(
                &self,
                _ch: &Chassis,
                name: &str,
                core: Core,
                st: Self::State,
                cycle: &PreparedCycle,
            ) -> Result<Run> {
                self.finish_run(name, core, st, cycle)
            }

            fn finish_dynamics(
                &self,
                st: &mut Self::State,
                t_end: f64,
            ) -> Option<(
                Option<crate::powertrain::dc::results::DcDriveHistory>,
                crate::powertrain::dc::results::DcDriveSummary,
            )> {
                let d = st.dynamics.take()?;
                self.motor.finish_dynamics(d, t_end)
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
                self.charger_efficiency
            }

            fn max_speed(&self) -> f64 {
                self.motor.max_speed()
            }

            fn peak_power_w(&self) -> Option<f64> {
                Some(self.motor.peaks().1)
            }

            fn full_torque_demand_w(&self, ch: &crate::chassis::Chassis) -> Option<f64> {
                Some(Electric::full_torque_demand_w(self, ch))
            }
        }
    };
}
variant!(crate::components::map_motor::MapMotor, Electric);
variant!(crate::powertrain::dc::DcTraction, Dc);

#[allow(private_bounds)]
impl<M: Traction> Electric<M> {
    /// The run's state and caches at its start, and the history's first row.
    fn start_run(
        &self,
        ch: &Chassis,
        core: &mut Core,
        start: Start,
    ) -> (State<M::Dynamics>, Cache) {
        let pack = &self.battery;
        let mut state = pack.initial_state(self.soc_initial);
        if let Some(h) = &mut core.recorder.history {
            let c = pack.circuit(&mut state, &pack.constants(1.0));
            let mut row = [0.0; ELECTRIC_COLUMNS.len()];
            row[col::TIME] = core.t0;
            row[col::TARGET_SPEED] = core.v0 * 3.6;
            row[col::SPEED] = core.v0 * 3.6;
            row[col::BATTERY_VOLTAGE] = c.ocv_v;
            row[col::SOC] = state.soc;
            h.push(&row);
        }
        let record = core.recorder.history.is_some();
        let dynamics = if start.dynamics {
            self.motor.dynamics(core.t0, record)
        } else {
            None
        };
        let state = State {
            pack: state,
            current_prev: 0.0,
            dynamics,
        };
        let cache = Cache {
            constants: pack.constants(f64::NAN),
            chain: ChainConstants::new(ch, self.motor.envelope()),
            map_hint: [0, 0],
            block: BlockCache::new(start.paths),
        };
        (state, cache)
    }

    /// The step's context: the pack's limits over the step from its circuit `circuit`.
    #[inline(always)]
    pub(crate) fn context<'a>(
        &'a self,
        ch: &'a Chassis,
        cache: &'a Cache,
        soc: f64,
        circuit: &Circuit,
        current_prev: f64,
    ) -> Ctx<'a, M> {
        let pack = &self.battery;
        let dis = pack.available_discharge(soc, circuit);
        Ctx {
            drive: self,
            ch,
            chain: &cache.chain,
            inverter: Inverter::new(&self.inverter),
            available_traction: (dis - ch.aux_power_w).max(0.0),
            available_charge: pack.available_charge(soc, circuit),
            discharge_total: dis,
            dc_current_prev: current_prev,
            map_hint: std::cell::Cell::new(cache.map_hint),
        }
    }

    /// One step: see [`Drive::step`].
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn step_run(
        &self,
        ch: &Chassis,
        core: &mut Core,
        st: &mut State<M::Dynamics>,
        cache: &mut Cache,
        s: &CycleStep,
        ask: Option<f64>,
        index: usize,
        last: bool,
    ) -> Result<bool> {
        core.paths.step += 1;
        let pack = &self.battery;
        // NaN at the start, so the first step always computes them.
        if cache.constants.h() != s.h {
            cache.constants = pack.constants(s.h);
        }
        let circuit = pack.circuit(&mut st.pack, &cache.constants);
        let ctx = self.context(ch, cache, st.pack.soc, &circuit, st.current_prev);
        let v0 = core.v;
        // The step is built in one place and changed there: moving it through a tuple or a
        // `match` cost a copy of its 200 bytes a step.
        let mut delivered = true;
        let mut step = match ask {
            None => coast(&ctx, s, v0),
            Some(ask) => ctx.evaluate(s, v0, ask),
        };
        if let (Some(ask), limit @ (Limit::Motor | Limit::Grip | Limit::Battery)) =
            (ask, step.limit)
        {
            let l = &mut core.totals.limits;
            match limit {
                Limit::Motor => l.motor += 1,
                Limit::Grip => l.grip += 1,
                _ => l.battery += 1,
            }
            step = highest_reachable(&ctx, &CycleStep { v: ask, ..*s }, v0, &step);
            delivered = false;
        }
        if let Some(d) = &mut st.dynamics {
            self.motor.respond(d, &ctx, s, v0, &mut step);
        }
        let hint = ctx.map_hint.get();
        cache.map_hint = hint;
        self.book(
            ch,
            core,
            st,
            &cache.constants,
            s,
            &step,
            &circuit,
            index,
            last,
        )?;
        Ok(delivered)
    }

    /// Steps the battery under the chosen step (its circuit `circuit` was computed for it) and
    /// books the step: ledger, limits, statistics, history.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn book(
        &self,
        ch: &Chassis,
        core: &mut Core,
        st: &mut State<M::Dynamics>,
        kc: &StepConstants,
        s: &CycleStep,
        step: &Step,
        circuit: &Circuit,
        index: usize,
        last: bool,
    ) -> Result<()> {
        let pack = &self.battery;
        step.regen_limit.count_regen(&mut core.totals.limits);
        let flows = pack.step(&mut st.pack, kc, circuit, step.terminal);
        st.current_prev = step.dc_current;
        if let Some(d) = &mut st.dynamics {
            let record = core.recorder.will_record(last);
            self.motor.after_pack(d, circuit, s.t, s.h, index, record)?;
        }
        let w = &step.w;
        // A NaN or infinity in any of these makes their plain sum non-finite: one comparison in
        // the common case, the named check only when it fails.
        let sum = w.force
            + w.wheel
            + step.motor_torque
            + flows.current_a
            + w.v
            + step.electrical
            + st.pack.soc;
        if !sum.is_finite() {
            check(
                index,
                s.t,
                &[
                    ("tractive_force_n", w.force),
                    ("wheel_power_w", w.wheel),
                    ("motor_torque_nm", step.motor_torque),
                    ("battery_current_a", flows.current_a),
                    ("speed_kmh", w.v),
                    ("motor_power_w", step.electrical),
                    ("soc", st.pack.soc),
                ],
            )?;
        }

        let h = s.h;
        let t = &mut core.totals;
        let part = &mut t.parts[t.steps % PARTS];
        let drive = DriveFigures {
            h,
            v_mean: w.v_mean,
            aero: w.aero,
            rolling: w.rolling,
            grade: w.grade,
            inertia: w.inertia,
            wheel: w.wheel,
            friction: w.friction,
            shaft: step.shaft,
            electrical: step.electrical,
            magnetic: step.magnetic,
            dc: step.dc,
            aux: step.aux,
        };
        book_drive(part, &drive);
        book_pack(part, h, &flows);
        t.motor_magnetic += step.magnetic * h;
        t.aux_unserved += (ch.aux_power_w - step.aux) * h;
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
                step.motor_speed * 30.0 / std::f64::consts::PI,
                step.motor_torque,
                step.eta,
                f64::from(quadrant(step.motor_speed, step.motor_torque)),
                step.electrical,
                step.dc,
                flows.power_w,
                flows.current_a,
                flows.terminal_v,
                st.pack.soc,
                -w.friction,
            ]);
        }
        Ok(())
    }

    /// The run's summary and history.
    fn finish_run(
        &self,
        name: &str,
        core: Core,
        st: State<M::Dynamics>,
        cycle: &PreparedCycle,
    ) -> Result<Run> {
        let t = &core.totals;
        let acc = t.accumulator();
        let store = Store {
            net_j: acc.battery_chemical_out_j + acc.battery_chemical_in_j,
            charger_efficiency: self.charger_efficiency,
            usable_j: self.battery.usable_energy_j(),
            soc_initial: self.soc_initial,
            soc_final: st.pack.soc,
            terminal_out_j: t.sum(at::TERMINAL_OUT),
            regen_j: t.sum(at::REGEN),
            ranges: t.ranges(),
        };
        summary::finish(name, cycle, core, store, acc.ledger())
    }
}
