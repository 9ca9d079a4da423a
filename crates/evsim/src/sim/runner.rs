//! The bookkeeping shared by the backward- and forward-facing vehicle runs: the battery's state,
//! the energy ledger, limits, trace statistics and the history. A run hands it one step at a
//! time with the end speed it asks for; it finds what the drive train can deliver, steps the
//! battery once and records.

pub(super) mod block;
mod maps;
pub(super) mod paths;
mod totals;

use super::backward::{coast, highest_reachable, Ctx, Limit, Step, MI_KM, WH_PER_GALLON};
use super::dc_drive::DcDrive;
use super::prepared::{CycleStep, PreparedCycle};
use super::VehicleRun;
use crate::components::battery::{Circuit, PackState, StepConstants, Window};
use crate::error::{check_finite as check, Result};
use crate::ledger::J_PER_WH;
use crate::output::vehicle::{History, VehicleSummary, ELECTRIC_COLUMNS};
use crate::quadrant::quadrant;
use crate::vehicle::Vehicle;
use totals::{at, book_drive, book_pack, DriveFigures, Totals, PARTS};

/// A vehicle run in progress.
pub(super) struct Runner<'a> {
    veh: &'a Vehicle,
    ctx: Ctx<'a>,
    state: PackState,
    /// The battery's constants for the current step length (recomputed when it changes).
    constants: StepConstants,
    /// The run's sums and statistics.
    totals: Totals,
    history: Option<History>,
    /// The DC machine's armature current and the gain loop, when they are stepped as states of
    /// their own (forward runs; see [`DcDrive`]).
    pub dc: Option<DcDrive<'a>>,
    save: usize,
    until_save: usize,
    /// Achieved speed at the end of the last step, m/s.
    pub v: f64,
    /// The fast path's columns, made on its first block.
    columns: Option<Box<block::Columns>>,
    /// How the fast path's loops are compiled.
    pub(super) kernel: paths::Kernel,
    /// How many of a block's steps the fast path's first pass takes at once.
    pub(super) width: paths::Width,
    /// The most steps the next block takes (see `Runner::follow`).
    block_steps: usize,
    /// The battery's last window (see `Pack::window`), for the next block.
    window: Window,
    /// How many steps each path took.
    pub(super) paths: paths::PathCounts,
    /// The index of the first step a block may not take (a thermal step's end; the cycle's
    /// length otherwise).
    pub(super) end: usize,
}

/// What a run owns, between two stretches of it with different vehicles (the thermal run's
/// steps: the same vehicle with its resistances and auxiliary draw set anew).
pub(super) struct Carry {
    state: PackState,
    totals: Totals,
    history: Option<History>,
    save: usize,
    until_save: usize,
    v: f64,
    dc_current_prev: f64,
    kernel: paths::Kernel,
    width: paths::Width,
    block_steps: usize,
    paths: paths::PathCounts,
}

impl Drop for Runner<'_> {
    fn drop(&mut self) {
        if let Some(columns) = self.columns.take() {
            block::Columns::give_back(columns);
        }
    }
}

impl Carry {
    /// Forgets the next step's source voltage, which the last step worked out with the pack's
    /// old parameters (`PackState::carry`): the next step looks it up with the new ones.
    pub(super) fn pack_changed(&mut self) {
        self.state.carry = crate::components::battery::Carry::NONE;
    }
}

impl<'a> Runner<'a> {
    /// Starts at time `t0` and speed `v0`, recording every `save`-th step (0: none) of about
    /// `steps` steps.
    pub(super) fn new(veh: &'a Vehicle, t0: f64, v0: f64, save: usize, steps: usize) -> Self {
        let pack = &veh.battery;
        let mut state = pack.initial_state(veh.soc_initial);
        let mut history =
            (save > 0).then(|| History::with_capacity(ELECTRIC_COLUMNS, steps / save.max(1) + 2));
        if let Some(h) = &mut history {
            use crate::output::vehicle::electric_column as col;
            let c = pack.circuit(&mut state, &pack.constants(1.0));
            let mut row = [0.0; 18];
            row[col::TIME] = t0;
            row[col::TARGET_SPEED] = v0 * 3.6;
            row[col::SPEED] = v0 * 3.6;
            row[col::BATTERY_VOLTAGE] = c.ocv_v;
            row[col::SOC] = state.soc;
            h.push(&row);
        }
        Self {
            veh,
            ctx: Ctx::new(veh),
            state,
            constants: pack.constants(f64::NAN),
            totals: Totals::new(),
            history,
            dc: None,
            save,
            until_save: save,
            v: v0,
            columns: None,
            kernel: paths::Kernel::detect(),
            width: paths::Width::detect(),
            block_steps: block::BLOCK,
            window: Window::NONE,
            paths: paths::PathCounts::default(),
            end: usize::MAX,
        }
    }

    /// The run's owned state, for [`Runner::resume`] with another vehicle.
    pub(super) fn release(mut self) -> Carry {
        Carry {
            state: self.state,
            totals: self.totals,
            history: self.history.take(),
            save: self.save,
            until_save: self.until_save,
            v: self.v,
            dc_current_prev: self.ctx.dc_current_prev,
            kernel: self.kernel,
            width: self.width,
            block_steps: self.block_steps,
            paths: self.paths,
        }
    }

    /// The run carried on with `veh`, from where [`Runner::release`] left it (after
    /// [`Carry::pack_changed`] where the pack's parameters changed): the same run as
    /// one [`Runner`] would take had the vehicle's parameters changed there.
    pub(super) fn resume(veh: &'a Vehicle, c: Carry) -> Self {
        let mut ctx = Ctx::new(veh);
        ctx.dc_current_prev = c.dc_current_prev;
        Self {
            veh,
            ctx,
            state: c.state,
            constants: veh.battery.constants(f64::NAN),
            totals: c.totals,
            history: c.history,
            dc: None,
            save: c.save,
            until_save: c.until_save,
            v: c.v,
            columns: None,
            kernel: c.kernel,
            width: c.width,
            block_steps: c.block_steps,
            window: Window::NONE,
            paths: c.paths,
            end: usize::MAX,
        }
    }

    /// The battery's net chemical energy so far (out less in), J, and the distance, m.
    pub(super) fn energy_and_distance(&self) -> (f64, f64) {
        let a = self.totals.accumulator();
        (
            a.battery_chemical_out_j + a.battery_chemical_in_j,
            self.totals.sum(at::DISTANCE),
        )
    }

    /// The battery's resistive losses so far (R0 and the RC resistors), J.
    #[inline]
    pub(super) fn resistive_loss_j(&self) -> f64 {
        let a = self.totals.accumulator();
        a.battery_r0_j + a.battery_rc_j
    }

    /// The drive's losses so far (the motors' and the inverters'), J: the coolant loop's heat.
    pub(super) fn drive_loss_j(&self) -> f64 {
        let a = self.totals.accumulator();
        a.motor_j + a.inverter_j
    }

    /// Steps the DC machine's armature current (and the paper's gain loop, if the vehicle has
    /// one) as states of their own, instead of taking the current the torque needs.
    pub(super) fn with_dc_dynamics(mut self, t0: f64) -> Self {
        if let crate::vehicle::Motor::Dc(d) = &self.veh.motor {
            self.dc = Some(DcDrive::new(d, t0, self.history.is_some()));
        }
        self
    }

    /// One step `s` (the trace's target at its end is `s.v`) asking for end speed `ask`, or, with
    /// `None`, for no tractive or braking force at all (coasting); `index` numbers the step in
    /// messages, `last` forces a history row. Returns whether the step delivered what was asked
    /// (the achieved speed is then [`Runner::v`]).
    #[inline(always)]
    pub(super) fn step(
        &mut self,
        s: &CycleStep,
        ask: Option<f64>,
        index: usize,
        last: bool,
    ) -> Result<bool> {
        self.paths.step += 1;
        let veh = self.veh;
        let pack = &veh.battery;
        // NaN at the start, so the first step always computes them.
        if self.constants.h() != s.h {
            self.constants = pack.constants(s.h);
        }
        let kc = &self.constants;
        let circuit = pack.circuit(&mut self.state, kc);
        let dis = pack.available_discharge(self.state.soc, &circuit);
        self.ctx.available_traction = (dis - veh.aux_power_w).max(0.0);
        self.ctx.discharge_total = dis;
        self.ctx.available_charge = pack.available_charge(self.state.soc, &circuit);
        // The step is built in one place and changed there: moving it through a tuple or a
        // `match` cost a copy of its 200 bytes a step.
        let mut delivered = true;
        let mut step = match ask {
            None => coast(&self.ctx, s, self.v),
            Some(ask) => self.ctx.evaluate(s, self.v, ask),
        };
        if let (Some(ask), limit @ (Limit::Motor | Limit::Grip | Limit::Battery)) =
            (ask, step.limit)
        {
            match limit {
                Limit::Motor => self.totals.limits.motor += 1,
                Limit::Grip => self.totals.limits.grip += 1,
                _ => self.totals.limits.battery += 1,
            }
            step = highest_reachable(&self.ctx, &CycleStep { v: ask, ..*s }, self.v, &step);
            delivered = false;
        }
        if let Some(dc) = &mut self.dc {
            dc.respond(&self.ctx, s, self.v, &mut step);
        }
        self.book(s, &step, &circuit, index, last)?;
        Ok(delivered)
    }

    /// Steps the battery under the chosen step (its circuit `circuit` was computed for it) and
    /// books the step: ledger, limits, statistics, history.
    #[inline(always)]
    fn book(
        &mut self,
        s: &CycleStep,
        step: &Step,
        circuit: &Circuit,
        index: usize,
        last: bool,
    ) -> Result<()> {
        let veh = self.veh;
        let pack = &veh.battery;
        let kc = &self.constants;
        match step.regen_limit {
            Limit::Motor => self.totals.limits.regen_motor += 1,
            Limit::Battery => self.totals.limits.regen_battery += 1,
            Limit::None | Limit::Grip => {}
        }
        let flows = pack.step(&mut self.state, kc, circuit, step.terminal);
        self.ctx.dc_current_prev = step.dc_current;
        if let Some(dc) = &mut self.dc {
            let record = self.history.is_some() && (self.until_save == 1 || last);
            dc.after_pack(circuit, s.t, s.h, index, record)?;
        }
        // A NaN or infinity in any of these makes their plain sum non-finite: one comparison in
        // the common case, the named check only when it fails.
        let sum = step.force
            + step.wheel
            + step.motor_torque
            + flows.current_a
            + step.v
            + step.electrical
            + self.state.soc;
        if !sum.is_finite() {
            check(
                index,
                s.t,
                &[
                    ("tractive_force_n", step.force),
                    ("wheel_power_w", step.wheel),
                    ("motor_torque_nm", step.motor_torque),
                    ("battery_current_a", flows.current_a),
                    ("speed_kmh", step.v),
                    ("motor_power_w", step.electrical),
                    ("soc", self.state.soc),
                ],
            )?;
        }

        let h = s.h;
        let t = &mut self.totals;
        let part = &mut t.parts[t.steps % PARTS];
        let drive = DriveFigures {
            h,
            v_mean: step.v_mean,
            aero: step.aero,
            rolling: step.rolling,
            grade: step.grade,
            inertia: step.inertia,
            wheel: step.wheel,
            friction: step.friction,
            shaft: step.shaft,
            electrical: step.electrical,
            magnetic: step.magnetic,
            dc: step.dc,
            aux: step.aux,
        };
        book_drive(part, &drive);
        book_pack(part, h, &flows);
        t.motor_magnetic += step.magnetic * h;
        t.aux_unserved += (veh.aux_power_w - step.aux) * h;
        let shortfall = s.v - step.v;
        if shortfall > t.miss_max {
            t.miss_max = shortfall;
        }
        if shortfall > 0.1 / 3.6 {
            t.miss_time += h;
        }
        self.v = step.v;
        t.steps += 1;

        if let Some(hist) = &mut self.history {
            self.until_save -= 1;
            if self.until_save == 0 || last {
                self.until_save = self.save;
                hist.push(&[
                    s.t,
                    s.v * 3.6,
                    step.v * 3.6,
                    shortfall * 3.6,
                    s.grade * 100.0,
                    step.force,
                    step.wheel,
                    step.motor_speed * 30.0 / std::f64::consts::PI,
                    step.motor_torque,
                    step.eta,
                    f64::from(quadrant(step.motor_speed, step.motor_torque)),
                    step.electrical,
                    step.dc,
                    flows.power_w,
                    flows.current_a,
                    flows.terminal_v,
                    self.state.soc,
                    -step.friction,
                ]);
            }
        }
        Ok(())
    }

    /// The run's summary and history, with how many steps each path took.
    pub(super) fn finish_counted(
        self,
        cycle: &PreparedCycle,
    ) -> Result<(VehicleRun, paths::PathCounts)> {
        let paths = self.paths;
        self.finish(cycle).map(|run| (run, paths))
    }

    /// The run's summary and history.
    pub(super) fn finish(mut self, cycle: &PreparedCycle) -> Result<VehicleRun> {
        let veh = self.veh;
        let t = &self.totals;
        let acc = &t.accumulator();
        let ledger = acc.ledger();
        let net_chem_wh = (acc.battery_chemical_out_j + acc.battery_chemical_in_j) / J_PER_WH;
        let km = t.sum(at::DISTANCE) / 1000.0;
        let per_km = if km > 0.0 { net_chem_wh / km } else { 0.0 };
        let per_mi = per_km * MI_KM;
        let wall = per_mi / veh.charger_efficiency;
        let usable_kwh = veh.battery.usable_energy_j() / 3.6e6;
        let any = t.steps > 0;
        let ranges = t.ranges();
        let summary = VehicleSummary {
            vehicle: veh.name.clone(),
            cycle: cycle.name.clone(),
            duration_s: cycle.duration_s(),
            distance_km: km,
            target_distance_km: cycle.distance_m / 1000.0,
            consumption_wh_per_km: per_km,
            consumption_wh_per_mi: per_mi,
            consumption_wh_per_mi_wall: wall,
            mpge_unadjusted: if wall > 0.0 {
                WH_PER_GALLON / wall
            } else {
                0.0
            },
            wheel_energy_positive_wh: t.sum(at::WHEEL_POS) / J_PER_WH,
            wheel_energy_negative_wh: t.sum(at::WHEEL_NEG) / J_PER_WH,
            battery_terminal_out_wh: t.sum(at::TERMINAL_OUT) / J_PER_WH,
            regen_energy_wh: t.sum(at::REGEN) / J_PER_WH,
            friction_brake_energy_wh: acc.friction_brake_j / J_PER_WH,
            soc_initial: veh.soc_initial,
            soc_final: self.state.soc,
            usable_energy_kwh: usable_kwh,
            range_km: if per_km > 0.0 {
                usable_kwh * 1e3 / per_km
            } else {
                0.0
            },
            trace_miss_max_kmh: t.miss_max * 3.6,
            trace_miss_seconds: t.miss_time,
            aux_unserved_wh: t.aux_unserved / J_PER_WH,
            limited_steps: t.limits,
            battery_current_max_a: if any { ranges[0][0] } else { 0.0 },
            battery_current_min_a: if any { ranges[0][1] } else { 0.0 },
            battery_voltage_max_v: if any { ranges[1][0] } else { 0.0 },
            battery_voltage_min_v: if any { ranges[1][1] } else { 0.0 },
            ledger,
            ftp_weighted_wh_per_mi_wall: None,
            thermal: None,
            inputs: None,
        };
        // Every ledger term feeds the closure, so one test covers them all.
        let last = cycle.steps.last().map_or(cycle.t0, |s| s.t);
        check(
            t.steps,
            last,
            &[
                ("ledger", summary.ledger.closure_relative_error),
                ("consumption_wh_per_km", summary.consumption_wh_per_km),
                ("wheel_energy_negative_wh", summary.wheel_energy_negative_wh),
                ("soc", summary.soc_final),
                // Quotients and sums that extreme inputs overflow (a tiny charger efficiency or
                // consumption, huge auxiliaries).
                (
                    "consumption_wh_per_mi_wall",
                    summary.consumption_wh_per_mi_wall,
                ),
                ("mpge_unadjusted", summary.mpge_unadjusted),
                ("range_km", summary.range_km),
                ("aux_unserved_wh", summary.aux_unserved_wh),
            ],
        )?;
        Ok(VehicleRun {
            summary,
            history: self.history.take(),
            thermal: None,
        })
    }
}
