//! The fuel-cell car as the run loops see it: the two-machine hybrids' step (`two_motor::step`)
//! with the stack's choice (`super::Picks`), and the hybrids' books (`parallel::books`).

use super::FuelCell;
use crate::components::battery::PackFlows;
use crate::powertrain::parallel::books::Source;
use crate::powertrain::two_motor::picking::{shared_drive, Parts};
use crate::powertrain::two_motor::Point;
use crate::powertrain::{Drive, Powertrain, Wheels};
use crate::run::prepared::CycleStep;

/// The fuel-cell car's columns, in file order.
pub(crate) const COLUMNS: &[&str] = &[
    "time_s",
    "target_speed_kmh",
    "speed_kmh",
    "trace_shortfall_kmh",
    "grade_pct",
    "tractive_force_n",
    "wheel_power_w",
    // 0 off, 1 electric, 2 the stack on, 3 regenerating; the stack's net power, W, its
    // hydrogen, g/s and W (lower heating value), the converter's output, W; the machine's
    // speed, rpm, torque, N·m, electrical power, W; the pack's terminal power, W, current, A,
    // voltage, V, state of charge; the machine's shaft power, W.
    "mode",
    "fuel_cell_power_w",
    "hydrogen_rate_g_per_s",
    "hydrogen_power_w",
    "dc_dc_power_w",
    "motor_speed_rpm",
    "motor_torque_nm",
    "motor_power_w",
    "battery_power_w",
    "battery_current_a",
    "battery_voltage_v",
    "soc",
    "shaft_power_w",
    "friction_brake_power_w",
];

impl FuelCell {
    /// What the shared run (`two_motor::picking`) needs of it.
    fn parts(&self) -> Parts<'_> {
        Parts {
            battery: &self.battery,
            soc_initial: self.soc_initial,
            control: &self.control,
            warmup: None,
            fuel: &self.fuel,
            tank_kg: self.tank_kg,
            source: Source::FuelCell,
            engine_ring: 0.0,
        }
    }
}

impl Drive for FuelCell {
    shared_drive!(17);

    fn of(pt: &Powertrain) -> Option<&Self> {
        match pt {
            Powertrain::FuelCell(p) => Some(p),
            _ => None,
        }
    }

    fn max_speed(&self) -> f64 {
        self.motor.max_speed_rad_s
    }

    fn peak_power_w(&self) -> Option<f64> {
        Some(self.motor.peak_power_w)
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
        p.mode.code(),
        p.engine.brake,
        fuel_kg_per_s * 1e3,
        fuel,
        -p.generator_electrical,
        p.motor_speed * 30.0 / std::f64::consts::PI,
        p.motor_torque,
        p.motor_electrical,
        flows.power_w,
        flows.current_a,
        flows.terminal_v,
        soc,
        p.shaft,
        -w.friction,
    ]
}
