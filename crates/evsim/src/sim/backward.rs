//! The backward-facing (quasi-static) vehicle run: from the speed the cycle asks for at each
//! step, the force at the wheels, then back through driveline, motor, inverter and battery, each
//! within its limits. Where the drive train cannot deliver, the vehicle does what it can: the
//! step's end speed is lowered to the highest speed it can reach and the shortfall is recorded;
//! the next step starts from the achieved speed.
//!
//! Over a step of length h from achieved speed v₀ to v₁, the vehicle moves at the mean speed
//! v̄ = (v₀ + v₁)/2 with acceleration (v₁ − v₀)/h, so that `m·a·v̄·h = ½·m·(v₁² − v₀²)` exactly and
//! the energies of each step add up with no residual.

use super::boundary::{search, Probe};
use super::prepared::{CycleStep, PreparedCycle};
use super::runner::paths::{Kernel, PathCounts, Width};
use super::runner::Runner;
use crate::components::inverter::Inverter;
use crate::error::Result;
use crate::output::vehicle::{History, VehicleSummary};
use crate::vehicle::chain::{friction_brake, ChainConstants, Kinematics};
use crate::vehicle::{Motor, Vehicle};

/// What to record.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct VehicleRunOptions {
    /// Record every n-th step (and the first and last); 0 records nothing.
    pub save_interval: usize,
}

/// The result of a vehicle run.
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleRun {
    /// Whole-run figures.
    pub summary: VehicleSummary,
    /// Recorded signals, if asked for.
    pub history: Option<History>,
    /// The thermal steps of a run at an ambient temperature (`thermal.csv`), if asked for.
    pub thermal: Option<crate::output::ThermalHistory>,
}

/// Which limit shaped a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub(super) enum Limit {
    #[default]
    None,
    Motor,
    Battery,
    Grip,
}

/// Everything about one step at a candidate end speed.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct Step {
    pub(super) v: f64,
    pub(super) v_mean: f64,
    pub(super) aero: f64,
    pub(super) rolling: f64,
    pub(super) grade: f64,
    pub(super) inertia: f64,
    pub(super) force: f64,
    pub(super) wheel: f64,
    pub(super) friction: f64,
    pub(super) motor_speed: f64,
    pub(super) motor_torque: f64,
    pub(super) shaft: f64,
    pub(super) electrical: f64,
    pub(super) magnetic: f64,
    pub(super) eta: f64,
    pub(super) dc: f64,
    pub(super) terminal: f64,
    pub(super) aux: f64,
    pub(super) dc_current: f64,
    pub(super) limit: Limit,
    pub(super) regen_limit: Limit,
}

impl Step {
    /// The step to end speed `v` at mean speed `v_mean` with kinematics `k`; no torque yet.
    #[inline(always)]
    fn of(v: f64, v_mean: f64, k: &Kinematics<f64>) -> Self {
        Step {
            v,
            v_mean,
            aero: k.aero,
            rolling: k.rolling,
            grade: k.grade,
            inertia: k.inertia,
            force: k.force,
            wheel: k.wheel,
            motor_speed: k.motor_speed,
            ..Step::default()
        }
    }
}

pub(super) struct Ctx<'a> {
    veh: &'a Vehicle,
    /// What the step's chain needs of the vehicle: its kinematics, the regeneration blend, the
    /// motor's envelope and the driveline's arms.
    pub(super) chain: ChainConstants<f64>,
    /// Largest terminal discharge power for traction over this step, W.
    pub(super) available_traction: f64,
    /// Largest terminal charge power over this step (≤ 0), W.
    pub(super) available_charge: f64,
    /// Largest terminal discharge power over this step, auxiliaries included, W.
    pub(super) discharge_total: f64,
    /// DC machine current at the end of the previous step, A.
    pub(super) dc_current_prev: f64,
    /// Efficiency-map look-up hint.
    pub(super) map_hint: std::cell::Cell<[usize; 2]>,
    /// The inverter.
    inverter: Inverter<'a>,
}

impl<'a> Ctx<'a> {
    pub(super) fn new(veh: &'a Vehicle) -> Self {
        Ctx {
            veh,
            available_traction: 0.0,
            available_charge: 0.0,
            discharge_total: 0.0,
            dc_current_prev: 0.0,
            chain: ChainConstants::new(veh),
            map_hint: std::cell::Cell::new([0, 0]),
            inverter: Inverter::new(&veh.inverter),
        }
    }
}

impl Ctx<'_> {
    /// Electrical power and (for the DC machine) current, copper-loss share and magnetic energy
    /// change rate, for a motor operating point over a step of length `h`.
    #[inline(always)]
    fn electrical(&self, speed: f64, torque: f64, h: f64) -> (f64, f64, f64, f64) {
        match &self.veh.motor {
            Motor::Map(m) => {
                let mut hint = self.map_hint.get();
                let (p, eta) = m.electrical_power_hinted(speed, torque, &mut hint);
                self.map_hint.set(hint);
                (p, eta, 0.0, 0.0)
            }
            Motor::Dc(d) => {
                let k = &d.machine;
                let i = k.current(torque);
                let magnetic = (k.magnetic_energy(i) - k.magnetic_energy(self.dc_current_prev)) / h;
                let p = torque * speed + k.copper_loss(i) + magnetic;
                (p, power_ratio(torque * speed, p), i, magnetic)
            }
        }
    }

    #[inline(always)]
    pub(super) fn dc_side(&self, electrical: f64) -> f64 {
        self.inverter().dc_side(electrical)
    }

    /// The inverter, by value: a loop over steps then loads nothing through `self`.
    #[inline(always)]
    pub(super) fn inverter(&self) -> Inverter<'_> {
        self.inverter
    }

    /// The forces of the step from `v0` to `v` under `s`, and the motor's speed; no torque yet.
    #[inline(always)]
    pub(super) fn kinematics(&self, s: &CycleStep, v0: f64, v: f64) -> Step {
        let v_mean = 0.5 * (v0 + v);
        let k = self
            .chain
            .body
            .kinematics(v_mean, (v - v0) / s.h, s.sin, s.cos);
        Step::of(v, v_mean, &k)
    }

    /// The force at the wheels that a motor torque gives: through the driveline's efficiency
    /// one way when driving, the other when regenerating, N.
    #[inline]
    pub(super) fn wheel_force(&self, torque: f64) -> f64 {
        if torque >= 0.0 {
            torque / self.chain.traction_arm
        } else {
            torque / self.chain.regen_arm
        }
    }

    /// The step from `v0` to `v` under `s`. Traction beyond the limits is flagged, not clipped.
    ///
    /// The chain is the one every path takes ([`ChainConstants::chain`]); where its
    /// division-free tests say the motor's envelope or the tyres' grip may bind, the exact
    /// tests decide.
    #[inline(always)]
    pub(super) fn evaluate(&self, s: &CycleStep, v0: f64, v: f64) -> Step {
        let veh = self.veh;
        let h = s.h;
        let v_mean = 0.5 * (v0 + v);
        let c = self.chain.chain(v_mean, (v - v0) / h, s.sin, s.cos);
        let mut out = Step::of(v, v_mean, &c.k);
        out.motor_torque = c.torque;
        let force = out.force;
        if c.bound {
            if veh.motor.beyond_envelope(out.motor_speed, out.motor_torque) {
                out.limit = Limit::Motor;
            } else if force > self.chain.body.grip_force(s.cos) {
                // More than the driven tyres can carry: they would slip.
                out.limit = Limit::Grip;
            }
        }
        if c.regen_limited {
            out.regen_limit = Limit::Motor;
        }
        self.finish(&mut out, h);
        let charge = self.available_charge;
        if force < 0.0 && out.terminal < charge {
            // The battery cannot take it all: the most regeneration torque it can take, to 10⁻¹²
            // of the torque asked (the margin, the power beyond the limit, is smooth in it).
            out.regen_limit = Limit::Battery;
            let asked = (out.motor_torque, charge - out.terminal);
            let mut probe = out;
            probe.motor_torque = 0.0;
            self.finish(&mut probe, h);
            let fits = |t: &Step| Probe {
                holds: t.terminal >= charge,
                margin: charge - t.terminal,
                value: (),
            };
            let (torque, ()) = if probe.terminal >= charge {
                search(
                    (0.0, charge - probe.terminal, ()),
                    asked,
                    1e-12 * asked.0.abs(),
                    |x| {
                        probe.motor_torque = x;
                        self.finish(&mut probe, h);
                        fits(&probe)
                    },
                )
            } else {
                // Not even with no regeneration: the motor idles.
                (0.0, ())
            };
            out.motor_torque = torque;
            self.finish(&mut out, h);
        }
        if force >= 0.0 && out.limit == Limit::None && out.dc > self.available_traction {
            out.limit = Limit::Battery;
        }
        out
    }

    /// How far step `t` (of trace step `s`) lies beyond the drive train's traction limits, each
    /// as a fraction of the limit, the largest of them: above 0 where one binds, continuous in
    /// the step's end speed (what [`highest_reachable`] searches on; whether a limit binds is
    /// `evaluate`'s to say).
    fn traction_margin(&self, s: &CycleStep, t: &Step) -> f64 {
        let veh = self.veh;
        let m = &veh.motor;
        let speed = t.motor_speed / m.max_speed() - 1.0;
        let torque = t.motor_torque / m.max_torque(t.motor_speed).max(1e-9) - 1.0;
        let grip = t.force / self.chain.body.grip_force(s.cos).max(1e-9) - 1.0;
        let battery = (t.dc - self.available_traction) / self.available_traction.max(1e3);
        speed.max(torque).max(grip).max(battery)
    }

    /// Fills in the powers downstream of the motor torque.
    #[inline(always)]
    pub(super) fn finish(&self, out: &mut Step, h: f64) {
        let d = &self.veh.driveline;
        out.shaft = out.motor_torque * out.motor_speed;
        if out.force < 0.0 {
            // Regenerated share at the wheels; friction takes the rest of the braking power.
            out.friction = friction_brake(out.wheel, out.shaft, d.regen_efficiency);
        } else {
            out.friction = 0.0;
        }
        let (p, eta, i, magnetic) = self.electrical(out.motor_speed, out.motor_torque, h);
        out.electrical = p;
        out.eta = eta;
        out.dc_current = i;
        out.magnetic = magnetic;
        self.supply(out);
    }

    /// Fills in the powers upstream of the motor's electrical power: inverter, auxiliaries and
    /// the battery terminals.
    #[inline(always)]
    pub(super) fn supply(&self, out: &mut Step) {
        out.dc = self.dc_side(out.electrical);
        // Auxiliaries are served in full whenever the pack can; a pack at the bottom of its window
        // serves what it has left (regenerated power included), and the rest goes unserved.
        out.aux = self
            .veh
            .aux_power_w
            .min((self.discharge_total - out.dc).max(0.0));
        out.terminal = out.dc + out.aux;
    }
}

/// A DC machine's efficiency as the ratio of shaft and electrical power, whichever way the power
/// flows (≤ 1), 0 when idle.
#[inline]
pub(super) fn power_ratio(shaft: f64, electrical: f64) -> f64 {
    if electrical.abs() > 0.0 {
        let r = (shaft / electrical).abs();
        r.min(1.0 / r)
    } else {
        0.0
    }
}

/// Runs a vehicle over a prepared cycle, backward-facing.
pub fn run_backward(
    veh: &Vehicle,
    cycle: &PreparedCycle,
    options: VehicleRunOptions,
) -> Result<VehicleRun> {
    run_backward_on(veh, cycle, options, Kernel::detect(), Width::detect())
}

/// [`run_backward`], with how many of the run's steps each path took (the same run: the
/// counts say only how it was computed).
pub fn run_backward_counted(
    veh: &Vehicle,
    cycle: &PreparedCycle,
    options: VehicleRunOptions,
) -> Result<(VehicleRun, PathCounts)> {
    run_backward_counted_on(veh, cycle, options, Kernel::detect(), Width::detect())
}

/// [`run_backward`] with the blocks' loops compiled as `kernel` says, and their first pass's
/// motor map `width`'s lanes at a time.
pub(super) fn run_backward_on(
    veh: &Vehicle,
    cycle: &PreparedCycle,
    options: VehicleRunOptions,
    kernel: Kernel,
    width: Width,
) -> Result<VehicleRun> {
    run_backward_counted_on(veh, cycle, options, kernel, width).map(|(run, _)| run)
}

/// [`run_backward_counted`] compiled and as wide as `kernel` and `width` say.
pub(super) fn run_backward_counted_on(
    veh: &Vehicle,
    cycle: &PreparedCycle,
    options: VehicleRunOptions,
    kernel: Kernel,
    width: Width,
) -> Result<(VehicleRun, PathCounts)> {
    super::check_history(
        &cycle.name,
        "save_interval",
        cycle.steps.len(),
        options.save_interval,
    )?;
    let mut runner = Runner::new(
        veh,
        cycle.t0,
        cycle.v0,
        options.save_interval,
        cycle.steps.len(),
    );
    runner.kernel = kernel;
    runner.width = width;
    let weighted = match super::ftp::bag_ends(cycle) {
        None => {
            drive_from(&mut runner, cycle, 0)?;
            None
        }
        Some(ends) => Some(drive_bags(&mut runner, cycle, ends)?),
    };
    let (mut run, paths) = runner.finish_counted(cycle)?;
    run.summary.ftp_weighted_wh_per_mi_wall = weighted.map(|w| w / veh.charger_efficiency);
    Ok((run, paths))
}

/// Takes `runner` over the FTP-75's three bags (ending after steps `ends` and at the end), and
/// returns the battery's energy weighted over them, Wh/mi (see `sim::ftp`).
fn drive_bags(runner: &mut Runner<'_>, cycle: &PreparedCycle, ends: [usize; 2]) -> Result<f64> {
    let mut bags = [(0.0, 0.0); 3];
    let (mut before, mut k) = ((0.0, 0.0), 0);
    for (bag, end) in ends.into_iter().chain([cycle.steps.len()]).enumerate() {
        runner.end = end;
        drive_range(runner, cycle, k, end)?;
        let now = runner.energy_and_distance();
        bags[bag] = (now.0 - before.0, now.1 - before.1);
        (before, k) = (now, end);
    }
    runner.end = usize::MAX;
    Ok(super::ftp::weighted_wh_per_mi(bags))
}

/// Takes `runner` over the steps of `cycle` from `cycle.steps[first]` to the end.
pub(super) fn drive_from(
    runner: &mut Runner<'_>,
    cycle: &PreparedCycle,
    first: usize,
) -> Result<()> {
    drive_range(runner, cycle, first, cycle.steps.len())
}

/// Takes `runner` over the steps of `cycle` from `cycle.steps[first]` up to, not including,
/// `cycle.steps[end]` (its blocks end there too: `runner.end` must not be below `end`).
pub(super) fn drive_range(
    runner: &mut Runner<'_>,
    cycle: &PreparedCycle,
    first: usize,
    end: usize,
) -> Result<()> {
    let n = cycle.steps.len();
    let end = end.min(n);
    let mut k = first;
    while k < end {
        // In blocks while the trace is followed; a step at which a limit binds, one at a time.
        let (taken, stopped) = runner.follow(cycle, k)?;
        k += taken;
        // (A block that took nothing stops, whatever it says: the run always moves on.)
        if k < end && (stopped || taken == 0) {
            let s = &cycle.steps[k];
            runner.step(s, Some(s.v), k + 1, k + 1 == n)?;
            k += 1;
        }
    }
    Ok(())
}

/// Kilometres per mile.
pub const MI_KM: f64 = 1.609_344;
/// Energy content of a gallon of gasoline for MPGe, Wh.
pub const WH_PER_GALLON: f64 = 33_705.0;

/// The highest end speed in `[0, s.v]` the drive train can reach from `v0`, to 10⁻⁹ of the
/// speed (see [`boundary`](super::boundary)), where `s.v` is beyond its limits (`beyond` is
/// the step to it).
pub(super) fn highest_reachable(ctx: &Ctx<'_>, s: &CycleStep, v0: f64, beyond: &Step) -> Step {
    let stop = ctx.evaluate(s, v0, 0.0);
    if stop.limit != Limit::None {
        // Not even slowing to a stop within the step is possible under the limits (the battery
        // is empty, say): no traction at all, the vehicle coasts.
        return coast(ctx, s, v0);
    }
    let probe = |v: f64| {
        let t = ctx.evaluate(s, v0, v);
        Probe {
            holds: t.limit == Limit::None,
            margin: ctx.traction_margin(s, &t),
            value: t,
        }
    };
    let holds = (0.0, ctx.traction_margin(s, &stop), stop);
    let fails = (s.v, ctx.traction_margin(s, beyond));
    search(holds, fails, 1e-9 * s.v.max(1.0), probe).1
}

/// The step with no tractive force: the end speed at which road load alone balances the
/// deceleration. If road load would stop the vehicle within the step, it ends at rest and the
/// road-load terms are scaled to the kinetic energy actually given up, so the books still close.
#[cold]
pub(super) fn coast(ctx: &Ctx<'_>, s: &CycleStep, v0: f64) -> Step {
    let at_rest = ctx.evaluate(s, v0, 0.0);
    if at_rest.force > 0.0 {
        let mut t = at_rest;
        let road = t.aero + t.rolling + t.grade;
        let k = if road > 0.0 { -t.inertia / road } else { 0.0 };
        t.aero *= k;
        t.rolling *= k;
        t.grade *= k;
        t.force = 0.0;
        t.wheel = 0.0;
        t.motor_torque = 0.0;
        t.limit = Limit::None;
        ctx.finish(&mut t, s.h);
        return t;
    }
    // F(v) rises with v: the speed at which F = 0, from below (F ≤ 0: no traction), to 10⁻¹⁴
    // of the speed.
    let hi = v0.max(s.v);
    let fast = ctx.evaluate(s, v0, hi);
    if fast.force <= 0.0 {
        // Road load and the slope slow the vehicle even at the higher of the two speeds.
        let mut t = fast;
        t.limit = Limit::None;
        return t;
    }
    let probe = |v: f64| {
        let t = ctx.evaluate(s, v0, v);
        Probe {
            holds: t.force <= 0.0,
            margin: t.force,
            value: t,
        }
    };
    let tol = 1e-14 * hi.max(1.0);
    let (_, mut best) = search((0.0, at_rest.force, at_rest), (hi, fast.force), tol, probe);
    best.limit = Limit::None;
    best
}
