//! The fuel-cell electric car (Toyota's Mirai, Hyundai's NEXO): a fuel-cell stack feeding the
//! DC link through a boost converter, a buffer pack beside it, and the traction machine on the
//! final drive. The stack's net power costs hydrogen at its net system efficiency (the
//! stack's and its auxiliaries': compressor, pumps, humidifier) over the fraction of its rated
//! power it gives; the converter passes the rest at a fixed efficiency. The energy management
//! is the hybrids' ECMS (`parallel::control`): each step it chooses the stack's power among
//! none, the power that carries the car with the pack idle, and power levels to its rating,
//! costing hydrogen plus the equivalence factor times the pack's source power; a started stack
//! runs `hybrid.engine_min_on_s` while the car drives. The books, the ledger's pack and
//! machine lines and the summary are the hybrids' (`parallel::books`), the step's search and
//! limits the two-machine hybrids' (`two_motor::step`).
//!
//! Not modelled: the stack's warm-up and its cold start, its power's ramp rate, its voltage
//! (the converter holds the link's at the pack's), and the hydrogen the stack purges.

pub mod file;
pub(crate) mod run;

use crate::components::battery::Pack;
use crate::components::inverter::Inverter;
use crate::components::map_motor::MapMotor;
use crate::powertrain::conventional::engine::Operating;
use crate::powertrain::conventional::Fuel;
use crate::powertrain::parallel::control::ECMS_LEVELS;
use crate::powertrain::parallel::{torque_for_dc, Control, Mode, PackRoom};
use crate::powertrain::two_motor::step::{Ctx, Picks};
use crate::powertrain::two_motor::{machine_cap, Point};
use crate::powertrain::Limit;
use crate::table::Table1;

/// The fuel-cell stack and its auxiliaries.
#[derive(Debug, Clone, PartialEq)]
pub struct Stack {
    /// Its rated net power, W.
    pub max_power_w: f64,
    /// Its net system efficiency (net electrical power over hydrogen's, lower heating value)
    /// over its net power as a fraction of the rated.
    pub efficiency: Table1,
}

impl Stack {
    /// The hydrogen's power (lower heating value) for net power `p` W (none at none).
    pub fn hydrogen_w(&self, p: f64) -> f64 {
        if p <= 0.0 {
            0.0
        } else {
            p / self.efficiency.eval(p / self.max_power_w)
        }
    }
}

/// A fuel-cell car's parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct FuelCell {
    /// The stack.
    pub stack: Stack,
    /// The stack's boost converter's efficiency.
    pub dc_dc_efficiency: f64,
    /// Hydrogen, and the tank's, kg.
    pub fuel: Fuel,
    /// The tank's hydrogen, kg.
    pub tank_kg: f64,
    /// The traction machine, on the final drive's input.
    pub motor: MapMotor,
    /// Its inverter: efficiency over |electrical power|.
    pub inverter: Table1,
    /// The buffer pack.
    pub battery: Pack,
    /// The state of charge at the start.
    pub soc_initial: f64,
    /// The energy management (ECMS).
    pub control: Control,
}

impl FuelCell {
    /// The point with the final drive's input at `w` (rad/s, ≥ 0) asking `t` (N·m), the stack
    /// giving `net` W (0: off), the pack's room `room`; `None` beyond the machine's top speed.
    /// The stack's power is the engine's brake power in [`Point::engine`] (its hydrogen the
    /// fuel), its converter's output the generator's electrical power (negative: into the
    /// link).
    pub fn point(&self, (w, t): (f64, f64), net: f64, room: PackRoom) -> Option<Point> {
        if w > self.motor.max_speed_rad_s {
            return None;
        }
        let net = net.clamp(0.0, self.stack.max_power_w);
        let inverter = Inverter::new(&self.inverter);
        let mut p = Point {
            mode: match (net > 0.0, t) {
                (true, _) => Mode::Engine,
                (false, t) if t < 0.0 => Mode::Regen,
                (false, t) if t > 0.0 => Mode::Electric,
                _ => Mode::Off,
            },
            engine: Operating {
                brake: net,
                fuel: self.stack.hydrogen_w(net),
                ..Operating::default()
            },
            generator_electrical: -net * self.dc_dc_efficiency,
            motor_speed: w,
            ..Point::default()
        };
        let cap = machine_cap(&self.motor, w, t);
        let mut t_m = t;
        if t.abs() > cap * (1.0 + 1e-12) {
            if t < 0.0 && net == 0.0 {
                // Regenerating at the envelope: the friction brakes take the rest.
                t_m = -cap;
                p.regen_limit = Limit::Motor;
            } else {
                p.beyond = true;
            }
        }
        let electrics = |p: &mut Point, t_m: f64| {
            p.motor_torque = t_m;
            p.motor_electrical = self.motor.electrical_power(w, t_m).0;
            p.dc = inverter.dc_side(p.motor_electrical) + p.generator_electrical;
        };
        electrics(&mut p, t_m);
        if p.dc < room.charge && p.mode == Mode::Regen {
            // The pack takes no more: the machine regenerates less.
            let target = room.charge - p.generator_electrical;
            electrics(
                &mut p,
                torque_for_dc(&self.motor, &self.inverter, w, t_m, target),
            );
            p.regen_limit = Limit::Battery;
        }
        if p.dc > room.discharge * (1.0 + 1e-12) || p.dc < room.charge * (1.0 + 1e-12) {
            p.beyond = p.beyond || p.mode != Mode::Regen;
        }
        p.ring_torque = p.motor_torque;
        p.shaft = p.motor_torque * w;
        Some(p)
    }
}

impl Picks for FuelCell {
    /// The stack off, at the power that carries the car with the pack idle (its auxiliaries
    /// served), and, driving, at each power level; the stack off's point where none delivers.
    fn choose(&self, ctx: &Ctx<'_, Self>, _v: f64, w: f64, t: f64) -> Point {
        let room = ctx.room;
        let mut best: Option<Point> = None;
        let off = self.point((w, t), 0.0, room);
        ctx.take(&mut best, off, false);
        if let (Some(o), true) = (off, t > 0.0) {
            let carry = (o.dc + ctx.costing.aux) / self.dc_dc_efficiency;
            let most = self.stack.max_power_w;
            let levels = (1..=ECMS_LEVELS).map(|i| most * i as f64 / ECMS_LEVELS as f64);
            for net in std::iter::once(carry).chain(levels) {
                ctx.take(&mut best, self.point((w, t), net, room), true);
            }
        }
        best.or(off).unwrap_or(Point {
            beyond: true,
            ..Point::default()
        })
    }

    fn motor_ring_torque(&self, w_m: f64) -> f64 {
        self.motor.max_torque(w_m)
    }

    /// The converter's loss: the stack's net power less what it passes on.
    fn generator_loss(&self, p: &Point) -> f64 {
        p.engine.brake + p.generator_electrical
    }
}

#[cfg(test)]
mod tests;
