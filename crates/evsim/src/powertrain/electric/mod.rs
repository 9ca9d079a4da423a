//! The battery-electric drive: traction machines (an efficiency map, or the paper's DC
//! machine: [`Traction`]), an inverter, a pack and a charger. A step at any end speed
//! (`step::Ctx::evaluate`) and, along the trace, the block (`block`): the same formulas, to the
//! bit; the books and the summary (`run`).

pub(crate) mod block;
mod run;
pub(crate) mod step;

use crate::components::battery::{Circuit, Pack};
use crate::components::map_motor::{self, Envelope, MapMotor};
use crate::error::Result;
use crate::powertrain::dc::results::{DcDriveHistory, DcDriveSummary};
use crate::run::prepared::CycleStep;
use crate::table::Table1;
use step::{Ctx, Step};

/// A battery-electric drive with traction machine `M`.
#[derive(Debug, Clone, PartialEq)]
pub struct Electric<M> {
    /// The traction machine (or machines, as one equivalent map).
    pub motor: M,
    /// Inverter efficiency over the power through it, |W| (both directions; one value when the
    /// file gives one).
    pub inverter: Table1,
    /// Battery pack.
    pub battery: Pack,
    /// SOC at the start of a run.
    pub soc_initial: f64,
    /// Charger efficiency (wall → battery).
    pub charger_efficiency: f64,
}

/// A traction machine of the battery-electric drive: its envelope and its electrical power,
/// and, for a machine whose current is a state of its own (the DC machine's armature), what a
/// forward-facing run steps of it.
pub(crate) trait Traction: std::fmt::Debug + Clone + PartialEq {
    /// What a forward-facing run steps of the machine (`()` where the current follows the
    /// torque at once).
    type Dynamics;

    /// Peak motoring torque (N·m), peak power (W) and top speed (rad/s).
    fn peaks(&self) -> (f64, f64, f64);

    /// The envelope the chain tests torques against.
    fn envelope(&self) -> Envelope<f64>;

    /// Largest motoring torque at `speed`, N·m.
    fn max_torque(&self, speed: f64) -> f64;

    /// Top speed, rad/s.
    fn max_speed(&self) -> f64 {
        self.peaks().2
    }

    /// Whether motoring torque `torque` (N·m) at speed `w` (rad/s) lies beyond the envelope,
    /// exactly (see `map_motor::beyond_envelope`).
    #[inline]
    fn beyond_envelope(&self, w: f64, torque: f64) -> bool {
        let (t, p, s) = self.peaks();
        map_motor::beyond_envelope(t, p, s, w, torque)
    }

    /// The electrical power (W), the efficiency (or the shaft-to-electrical power ratio), the
    /// current (A; 0 where it is not a state) and the rate the machine's magnetic energy
    /// changes (W) at `speed` and `torque` over a step of length `h` that starts at current
    /// `current_prev`; `hint` is a map look-up's.
    fn electrical(
        &self,
        speed: f64,
        torque: f64,
        h: f64,
        current_prev: f64,
        hint: &mut [usize; 2],
    ) -> (f64, f64, f64, f64);

    /// The current that holds `torque` in steady state (A; 0 where it is not a state).
    fn steady_current(&self, _torque: f64) -> f64 {
        0.0
    }

    /// The machine's efficiency map, for the block (`None`: every step goes one at a time).
    fn map(&self) -> Option<&MapMotor> {
        None
    }

    /// A forward-facing run's dynamics from time `t0` (`record`: with a history of them).
    fn dynamics(&self, _t0: f64, _record: bool) -> Option<Self::Dynamics> {
        None
    }

    /// Replaces `step` (what the asked torque would give with an instant current) by the step
    /// as the dynamics deliver it.
    fn respond(
        &self,
        _d: &mut Self::Dynamics,
        _ctx: &Ctx<'_, Self>,
        _s: &CycleStep,
        _v0: f64,
        _step: &mut Step,
    ) {
    }

    /// After the battery's step (its circuit was `c`): the dynamics' own books for the step
    /// that ended at `t`, number `index` (`record`: a history row).
    fn after_pack(
        &self,
        _d: &mut Self::Dynamics,
        _c: &Circuit,
        _t: f64,
        _h: f64,
        _index: usize,
        _record: bool,
    ) -> Result<()> {
        Ok(())
    }

    /// The dynamics' record and summary, at the run's end `t_end`.
    fn finish_dynamics(
        &self,
        _d: Self::Dynamics,
        _t_end: f64,
    ) -> Option<(Option<DcDriveHistory>, DcDriveSummary)> {
        None
    }
}

impl Traction for MapMotor {
    type Dynamics = ();

    fn peaks(&self) -> (f64, f64, f64) {
        (self.peak_torque_nm, self.peak_power_w, self.max_speed_rad_s)
    }

    fn envelope(&self) -> Envelope<f64> {
        Envelope::of_peaks(
            (self.peak_torque_nm, self.peak_power_w),
            (self.regen_torque_nm, self.regen_power_w),
            self.max_speed_rad_s,
        )
    }

    fn max_torque(&self, speed: f64) -> f64 {
        MapMotor::max_torque(self, speed)
    }

    #[inline(always)]
    fn electrical(
        &self,
        speed: f64,
        torque: f64,
        _h: f64,
        _current_prev: f64,
        hint: &mut [usize; 2],
    ) -> (f64, f64, f64, f64) {
        let (p, eta) = self.electrical_power_hinted(speed, torque, hint);
        (p, eta, 0.0, 0.0)
    }

    fn map(&self) -> Option<&MapMotor> {
        Some(self)
    }
}

#[allow(private_bounds)]
impl<M: Traction> Electric<M> {
    /// The most terminal power the drive train draws at full motoring torque anywhere on the
    /// motor's speed range (W, auxiliaries `aux_w` included; a machine whose current is a state
    /// in steady state), the pack's own limits left out: what a pack must give for the drive's
    /// full performance. Taken at the envelope's corner and at 401 speeds from rest to the top
    /// (losses that rise with speed can put the most beyond the corner).
    pub(crate) fn full_torque_demand_w(&self, ch: &crate::chassis::Chassis) -> f64 {
        /// Speeds from rest to the top speed.
        const POINTS: usize = 400;
        let chain = crate::chassis::kinematics::ChainConstants::new(ch, self.motor.envelope());
        let mut ctx = Ctx {
            drive: self,
            ch,
            chain: &chain,
            inverter: crate::components::inverter::Inverter::new(&self.inverter),
            available_traction: 0.0,
            available_charge: 0.0,
            discharge_total: f64::INFINITY,
            dc_current_prev: 0.0,
            map_hint: std::cell::Cell::new([0, 0]),
        };
        let (peak_torque, peak_power, top) = self.motor.peaks();
        // The envelope's corner, where full torque meets full power, and speeds evenly spread.
        let corner = (peak_power / peak_torque).min(top);
        (0..=POINTS)
            .map(|k| top * k as f64 / POINTS as f64)
            .chain([corner])
            .map(|speed| {
                let torque = self.motor.max_torque(speed);
                ctx.dc_current_prev = self.motor.steady_current(torque);
                let mut step = Step {
                    motor_speed: speed,
                    motor_torque: torque,
                    ..Default::default()
                };
                step.w.force = 1.0;
                ctx.finish(&mut step, 1.0);
                step.terminal
            })
            .fold(0.0, f64::max)
    }
}
