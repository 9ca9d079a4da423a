//! Vehicles: body and road load, driveline, motor, inverter, battery, brakes, auxiliaries and
//! charger, assembled from a TOML vehicle file (see [`file`]).

mod battery_file;
pub(crate) mod chain;
pub mod file;
mod inverter_file;
mod motor_file;
mod plausible;
pub mod road;
mod template;
mod thermal_file;

use crate::components::{DcMotor, MapMotor, Pack};
pub use plausible::Implausible;
pub use road::{Driveline, Forces, RegenBlend, RoadLoad, G};
pub use template::VehicleTemplate;
pub(crate) use thermal_file::celsius as check_celsius;
pub use thermal_file::ThermalModel;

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

impl DcTraction {
    /// Largest torque magnitude at `speed`, N·m.
    #[inline]
    pub fn max_torque(&self, speed: f64) -> f64 {
        crate::components::map_motor::envelope_torque(
            self.peak_torque_nm,
            self.peak_power_w,
            self.max_speed_rad_s,
            speed,
        )
    }
}

/// The traction motor.
#[derive(Debug, Clone, PartialEq)]
pub enum Motor {
    /// Map-based motor.
    Map(MapMotor),
    /// The paper's DC machine with an ideal controller.
    Dc(DcTraction),
}

impl Motor {
    /// Largest motoring torque at `speed`, N·m.
    #[inline]
    pub fn max_torque(&self, speed: f64) -> f64 {
        match self {
            Motor::Map(m) => m.max_torque(speed),
            Motor::Dc(d) => d.max_torque(speed),
        }
    }

    /// Largest regenerating torque magnitude at `speed`, N·m.
    #[inline]
    pub fn max_regen_torque(&self, speed: f64) -> f64 {
        match self {
            Motor::Map(m) => m.max_regen_torque(speed),
            Motor::Dc(d) => d.max_torque(speed),
        }
    }

    /// Whether motoring torque `torque` (N·m) at speed `w` (rad/s) lies beyond the motor's
    /// envelope, exactly (see `map_motor::beyond_envelope`).
    #[inline]
    pub(crate) fn beyond_envelope(&self, w: f64, torque: f64) -> bool {
        let (t, p, s) = self.envelope();
        crate::components::map_motor::beyond_envelope(t, p, s, w, torque)
    }

    /// The envelope's peak torque (N·m), peak power (W) and top speed (rad/s).
    #[inline]
    pub(crate) fn envelope(&self) -> (f64, f64, f64) {
        match self {
            Motor::Map(m) => (m.peak_torque_nm, m.peak_power_w, m.max_speed_rad_s),
            Motor::Dc(d) => (d.peak_torque_nm, d.peak_power_w, d.max_speed_rad_s),
        }
    }

    /// The envelope the chain tests torques against (a DC machine regenerates within its
    /// motoring envelope).
    pub(crate) fn chain_envelope(&self) -> crate::components::map_motor::Envelope<f64> {
        use crate::components::map_motor::Envelope;
        match self {
            Motor::Map(m) => Envelope::of_peaks(
                (m.peak_torque_nm, m.peak_power_w),
                (m.regen_torque_nm, m.regen_power_w),
                m.max_speed_rad_s,
            ),
            Motor::Dc(d) => Envelope::of_peaks(
                (d.peak_torque_nm, d.peak_power_w),
                (d.peak_torque_nm, d.peak_power_w),
                d.max_speed_rad_s,
            ),
        }
    }

    /// Top speed, rad/s.
    pub fn max_speed(&self) -> f64 {
        match self {
            Motor::Map(m) => m.max_speed_rad_s,
            Motor::Dc(d) => d.max_speed_rad_s,
        }
    }
}

/// A validated vehicle.
#[derive(Debug, Clone, PartialEq)]
pub struct Vehicle {
    /// Display name.
    pub name: String,
    /// Test mass, kg.
    pub mass_kg: f64,
    /// Mass for acceleration: test mass plus rotating inertia reflected to the wheels, kg.
    pub inertial_mass_kg: f64,
    /// Tyre friction coefficient × the share of the weight on driven wheels: the most tractive
    /// force per newton of weight normal to the road before the driven wheels slip.
    pub grip: f64,
    /// Road load.
    pub road_load: RoadLoad,
    /// Driveline.
    pub driveline: Driveline,
    /// Traction motor.
    pub motor: Motor,
    /// Inverter efficiency over the power through it, |W| (both directions; one value when the
    /// file gives one).
    pub inverter: crate::table::Table1,
    /// Battery pack.
    pub battery: Pack,
    /// SOC at the start of a run.
    pub soc_initial: f64,
    /// Regeneration blending.
    pub regen: RegenBlend,
    /// Constant load while the car is on: the auxiliaries and the drive's standby draw, W.
    pub aux_power_w: f64,
    /// Charger efficiency (wall → battery).
    pub charger_efficiency: f64,
    /// The pack's, the cabin's and the HVAC's thermal model (`[thermal]`), which a run at an
    /// ambient temperature steps; `None`: the vehicle runs at one implicit temperature.
    pub thermal: Option<ThermalModel>,
}
