//! The paper's DC drive in a car: the separately excited DC machine of Mohd, Hassan & Aziz
//! (2015) with its ideal converter of gain K, a pack and a charger. Backward-facing, its step is
//! the battery-electric drive's (`powertrain::electric`) with the machine's copper loss and the
//! rate its magnetic energy changes; forward-facing, the armature current is a state of its own
//! and the paper's P-I loop of K runs beside it (`dynamics`).

mod dynamics;
pub mod results;

use super::electric::step::{power_ratio, Ctx, Step};
use super::electric::Traction;
use crate::components::battery::Circuit;
use crate::components::map_motor::Envelope;
use crate::components::DcMotor;
use crate::error::Result;
use crate::powertrain::dc::results::{DcDriveHistory, DcDriveSummary};
use crate::run::prepared::CycleStep;
pub(crate) use dynamics::DcDrive;

/// The paper's DC machine as a traction motor, with its envelope.
#[derive(Debug, Clone, PartialEq)]
pub struct DcTraction {
    /// The machine's electrical constants.
    pub machine: DcMotor,
    /// Peak power, W.
    pub peak_power_w: f64,
    /// Peak torque (both directions), N·m.
    pub peak_torque_nm: f64,
    /// Top speed, rad/s.
    pub max_speed_rad_s: f64,
    /// Largest armature voltage the current controller can apply, V.
    pub max_voltage_v: f64,
    /// Time constant of the closed current loop, s: the armature current answers a new target
    /// as `1 − e^{−t/τ_c}` (within the voltage limit).
    pub current_loop_time_constant_s: f64,
    /// The paper's P-I controller of the converter gain K on the battery error, if the vehicle
    /// has one (forward-facing runs step it; it shapes no power, as the converter is ideal).
    pub gain_controller: Option<crate::control::PiGain>,
}

impl Traction for DcTraction {
    type Dynamics = DcDrive;

    fn peaks(&self) -> (f64, f64, f64) {
        (self.peak_torque_nm, self.peak_power_w, self.max_speed_rad_s)
    }

    /// A DC machine regenerates within its motoring envelope.
    fn envelope(&self) -> Envelope<f64> {
        Envelope::of_peaks(
            (self.peak_torque_nm, self.peak_power_w),
            (self.peak_torque_nm, self.peak_power_w),
            self.max_speed_rad_s,
        )
    }

    #[inline]
    fn max_torque(&self, speed: f64) -> f64 {
        crate::components::map_motor::envelope_torque(
            self.peak_torque_nm,
            self.peak_power_w,
            self.max_speed_rad_s,
            speed,
        )
    }

    #[inline(always)]
    fn electrical(
        &self,
        speed: f64,
        torque: f64,
        h: f64,
        current_prev: f64,
        _hint: &mut [usize; 2],
    ) -> (f64, f64, f64, f64) {
        let k = &self.machine;
        let i = k.current(torque);
        let magnetic = (k.magnetic_energy(i) - k.magnetic_energy(current_prev)) / h;
        let p = torque * speed + k.copper_loss(i) + magnetic;
        (p, power_ratio(torque * speed, p), i, magnetic)
    }

    fn steady_current(&self, torque: f64) -> f64 {
        self.machine.current(torque)
    }

    fn dynamics(&self, t0: f64, record: bool) -> Option<DcDrive> {
        Some(DcDrive::new(self, t0, record))
    }

    fn respond(
        &self,
        d: &mut DcDrive,
        ctx: &Ctx<'_, Self>,
        s: &CycleStep,
        v0: f64,
        step: &mut Step,
    ) {
        d.respond(self, ctx, s, v0, step);
    }

    fn after_pack(
        &self,
        d: &mut DcDrive,
        c: &Circuit,
        t: f64,
        h: f64,
        index: usize,
        record: bool,
    ) -> Result<()> {
        d.after_pack(self, c, t, h, index, record)
    }

    fn finish_dynamics(
        &self,
        d: DcDrive,
        t_end: f64,
    ) -> Option<(Option<DcDriveHistory>, DcDriveSummary)> {
        Some(d.finish(t_end))
    }
}
