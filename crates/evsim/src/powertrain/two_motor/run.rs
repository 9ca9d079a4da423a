//! A two-machine hybrid as the run loops see it: its step (ECMS over the engine off, the engine
//! on its operating line and a series-parallel's clutch closed, `step`), and the books every
//! hybrid keeps (`parallel::books`).

use super::picking::{shared_drive, Parts};
use super::{Coupling, Point, TwoMotor};
use crate::components::battery::PackFlows;
use crate::powertrain::parallel::books::Source;
use crate::powertrain::{Drive, Powertrain, Wheels};
use crate::run::prepared::CycleStep;

/// A two-machine hybrid's columns, in file order.
pub(crate) const COLUMNS: &[&str] = &[
    "time_s",
    "target_speed_kmh",
    "speed_kmh",
    "trace_shortfall_kmh",
    "grade_pct",
    "tractive_force_n",
    "wheel_power_w",
    // 0 off, 1 electric, 2 engine, 3 regenerating, 4 the engine through a series-parallel's
    // clutch; the engine's speed, rpm, torque, N·m, fuel,
    // g/s and W; MG1's speed, rpm, torque, N·m, electrical power, W; MG2's the same; the pack's
    // terminal power, W, current, A, voltage, V, state of charge; the ring's power, W.
    "mode",
    "engine_speed_rpm",
    "engine_torque_nm",
    "fuel_rate_g_per_s",
    "fuel_power_w",
    "generator_speed_rpm",
    "generator_torque_nm",
    "generator_power_w",
    "motor_speed_rpm",
    "motor_torque_nm",
    "motor_power_w",
    "battery_power_w",
    "battery_current_a",
    "battery_voltage_v",
    "soc",
    "shaft_power_w",
    "friction_brake_power_w",
    // The engine's brake power, W.
    "engine_power_w",
];

const RPM: f64 = 30.0 / std::f64::consts::PI;

impl TwoMotor {
    /// What the shared run (`picking`) needs of it.
    fn parts(&self) -> Parts<'_> {
        Parts {
            battery: &self.battery,
            soc_initial: self.soc_initial,
            control: &self.control,
            warmup: Some(&self.warmup),
            fuel: &self.fuel,
            tank_kg: self.tank_kg,
            source: Source::Engine { generator: true },
            engine_ring: self.coupling.engine_ring(self.engine.peak_torque()),
        }
    }
}

impl Drive for TwoMotor {
    shared_drive!(20);

    fn of(pt: &Powertrain) -> Option<&Self> {
        match pt {
            Powertrain::TwoMotor(p) => Some(p),
            _ => None,
        }
    }

    fn max_speed(&self) -> f64 {
        // The ring's top speed: MG2's through its reduction, and a power split's generator's
        // backwards with the engine at its top speed.
        let by_motor = self.motor.max_speed_rad_s / self.coupling.motor_ratio();
        match &self.coupling {
            Coupling::Planetary(pl) => {
                let k = pl.ring_over_sun;
                let w_g = self.generator.max_speed_rad_s;
                by_motor.min(((1.0 + k) * self.engine.max_speed + w_g) / k)
            }
            Coupling::Series(_) => by_motor,
        }
    }

    fn peak_power_w(&self) -> Option<f64> {
        let e = &self.engine;
        let (x, y) = (e.full_load.x(), e.full_load.y());
        let engine = x.iter().zip(y).map(|(w, t)| w * t).fold(0.0, f64::max);
        Some(engine + self.motor.peak_power_w)
    }
}

/// The history's row of a step.
fn row(
    s: &CycleStep,
    w: &Wheels,
    p: &Point,
    fuel: f64,
    flows: &PackFlows,
    soc: f64,
    fuel_kg_per_s: f64,
) -> [f64; COLUMNS.len()] {
    [
        s.t,
        s.v * 3.6,
        w.v * 3.6,
        (s.v - w.v) * 3.6,
        s.grade * 100.0,
        w.force,
        w.wheel,
        if p.locked { 4.0 } else { p.mode.code() },
        p.engine_speed * RPM,
        p.engine_torque,
        fuel_kg_per_s * 1e3,
        fuel,
        p.generator_speed * RPM,
        p.generator_torque,
        p.generator_electrical,
        p.motor_speed * RPM,
        p.motor_torque,
        p.motor_electrical,
        flows.power_w,
        flows.current_a,
        flows.terminal_v,
        soc,
        p.shaft,
        -w.friction,
        p.engine.brake,
    ]
}
