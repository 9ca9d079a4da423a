//! The power-split hybrid (Toyota's and Lexus's hybrid systems, Ford's power-split): one
//! planetary gear set whose carrier the engine turns, whose sun turns the generator (MG1) and
//! whose ring drives the final drive, with the traction machine (MG2) on the ring through a
//! reduction gear. It is composed of the parts the other drives have: the conventional drive's
//! engine, warm-up and fuel, two map machines, an inverter and a pack, and the parallel
//! hybrid's energy management (`parallel::control`: ECMS), books and summary.
//!
//! The planetary's speeds (Willis): `(1 + k)·ω_carrier = ω_sun + k·ω_ring`, `k` the ring's
//! teeth over the sun's. Its torques, lossless and at steady speed: the engine's torque `T_e`
//! on the carrier is met by `−T_e/(1 + k)` on the sun (the generator's reaction) and gives
//! `T_e·k/(1 + k)` to the ring. MG2 gives the rest of the ring's torque. The engine's speed is
//! free (the generator sets it: an electrically variable transmission), so the controller
//! chooses the engine's speed and torque together; with the engine off, the carrier stands and
//! the generator turns backwards, free, at `−k·ω_ring`, which its top speed bounds.
//!
//! Inertias of the engine and the machines while the engine's speed changes are not modelled
//! (the chassis's rotating inertia holds the wheels').

pub mod file;
pub(crate) mod run;
mod step;

use crate::components::battery::Pack;
use crate::components::inverter::Inverter;
use crate::components::map_motor::MapMotor;
use crate::powertrain::conventional::engine::Operating;
use crate::powertrain::conventional::{Engine, Fuel, Warmup};
use crate::powertrain::parallel::{torque_for_dc, Control, Mode, PackRoom};
use crate::table::Table1;

/// The planetary gear set and MG2's reduction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Planetary {
    /// The ring's teeth over the sun's, `k`.
    pub ring_over_sun: f64,
    /// MG2's speed over the ring's.
    pub motor_ratio: f64,
}

impl Planetary {
    /// The sun's (the generator's) speed for the carrier (the engine) at `w_e` and the ring at
    /// `w_r`, rad/s.
    pub fn sun_speed(&self, w_e: f64, w_r: f64) -> f64 {
        (1.0 + self.ring_over_sun) * w_e - self.ring_over_sun * w_r
    }

    /// The engine speeds at which the sun turns within `±w_sun_max` with the ring at `w_r`
    /// (Willis's relation solved for the carrier), rad/s: (lowest, highest).
    pub fn carrier_speeds(&self, w_r: f64, w_sun_max: f64) -> (f64, f64) {
        let k = self.ring_over_sun;
        (
            (k * w_r - w_sun_max) / (1.0 + k),
            (k * w_r + w_sun_max) / (1.0 + k),
        )
    }

    /// The engine's torque `t_e` split: (on the sun, on the ring), N·m.
    pub fn torques(&self, t_e: f64) -> (f64, f64) {
        let k = self.ring_over_sun;
        (-t_e / (1.0 + k), t_e * k / (1.0 + k))
    }
}

/// A power-split hybrid's parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct PowerSplit {
    /// The engine on the carrier.
    pub engine: Engine,
    /// Its warm-up.
    pub warmup: Warmup,
    /// The fuel it burns, and the tank's, kg.
    pub fuel: Fuel,
    /// The tank's fuel, kg.
    pub tank_kg: f64,
    /// MG1, on the sun.
    pub generator: MapMotor,
    /// MG2, on the ring through `planetary.motor_ratio`.
    pub motor: MapMotor,
    /// The machines' inverter: efficiency over |electrical power|, each machine's own.
    pub inverter: Table1,
    /// The pack.
    pub battery: Pack,
    /// The state of charge at the start.
    pub soc_initial: f64,
    /// The gear set.
    pub planetary: Planetary,
    /// The energy management (ECMS).
    pub control: Control,
    /// The engine's operating line: the speed of least fuel for each brake power (W → rad/s).
    pub line: Table1,
}

/// The powers the operating line is worked out at, evenly from none to the most.
const LINE_POWERS: usize = 40;
/// The speeds each power's least fuel is sought among, evenly from idle to the top speed.
const LINE_SPEEDS: usize = 200;

/// The engine's operating line (warm): for each brake power from none to its most, the speed
/// at which it burns least giving it within its full load.
pub fn operating_line(e: &Engine) -> crate::error::Result<Table1> {
    let speed =
        |i: usize| e.idle_speed + (e.max_speed - e.idle_speed) * i as f64 / LINE_SPEEDS as f64;
    let most = (0..=LINE_SPEEDS)
        .map(|i| speed(i) * e.max_torque(speed(i)))
        .fold(0.0, f64::max);
    let mut powers = Vec::with_capacity(LINE_POWERS + 1);
    let mut speeds = Vec::with_capacity(LINE_POWERS + 1);
    for k in 0..=LINE_POWERS {
        let p = most * k as f64 / LINE_POWERS as f64;
        let best = (0..=LINE_SPEEDS)
            .map(speed)
            .filter(|&w| p / w <= e.max_torque(w))
            .map(|w| (e.at(w, p / w, 1.0).fuel, w))
            .fold(
                (f64::INFINITY, e.idle_speed),
                |b, c| if c.0 < b.0 { c } else { b },
            );
        powers.push(p);
        speeds.push(best.1);
    }
    Table1::new(
        "",
        "engine.operating_line_power_w",
        "engine.operating_line_speed",
        powers,
        speeds,
    )
}

/// The drive at one operating point.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Point {
    /// What the hybrid does.
    pub mode: Mode,
    /// The engine's speed, rad/s, and brake torque, N·m.
    pub engine_speed: f64,
    /// The engine's brake torque, N·m.
    pub engine_torque: f64,
    /// The engine's powers, W.
    pub engine: Operating,
    /// MG1's speed, rad/s, torque, N·m, and electrical power, W.
    pub generator_speed: f64,
    /// MG1's torque, N·m.
    pub generator_torque: f64,
    /// MG1's electrical power, W.
    pub generator_electrical: f64,
    /// MG2's speed, rad/s.
    pub motor_speed: f64,
    /// MG2's torque, N·m.
    pub motor_torque: f64,
    /// MG2's electrical power, W.
    pub motor_electrical: f64,
    /// Both inverters' DC side, W.
    pub dc: f64,
    /// The ring's torque, N·m, and power (the final drive's input), W.
    pub ring_torque: f64,
    /// The ring's power, W.
    pub shaft: f64,
    /// Fuel plus the equivalence factor times the pack's source power, W (the controller's).
    pub cost: f64,
    /// Whether the point cannot give the torque asked within the machines and the pack.
    pub beyond: bool,
    /// Which limit a regenerating point met.
    pub(crate) regen_limit: crate::powertrain::Limit,
}

impl PowerSplit {
    /// The point with the ring at `w_r` (rad/s, ≥ 0) asking `t_r` (N·m), the engine off
    /// (`None`) or at speed and torque `(w_e, t_e)`, its friction `cold` times a warm one's, the
    /// pack's room `room`. `None` where a machine would turn beyond its top speed, or the
    /// engine outside idle to its top speed.
    pub fn point(
        &self,
        at: (f64, f64),
        engine: Option<(f64, f64)>,
        cold: f64,
        room: PackRoom,
    ) -> Option<Point> {
        let w_e = engine.map_or(0.0, |(w, _)| w);
        let most = self.engine.max_torque(w_e);
        self.point_knowing(at, engine, most, cold, room)
    }

    /// [`PowerSplit::point`] where the engine's full-load torque at its speed is known
    /// (`most`).
    pub(crate) fn point_knowing(
        &self,
        (w_r, t_r): (f64, f64),
        engine: Option<(f64, f64)>,
        most: f64,
        cold: f64,
        room: PackRoom,
    ) -> Option<Point> {
        let pl = &self.planetary;
        let (w_e, t_e) = engine.unwrap_or((0.0, 0.0));
        let e = &self.engine;
        if engine.is_some() && !(e.idle_speed..=e.max_speed).contains(&w_e) {
            return None;
        }
        let w_s = pl.sun_speed(w_e, w_r);
        let w_m = w_r * pl.motor_ratio;
        if w_s.abs() > self.generator.max_speed_rad_s || w_m > self.motor.max_speed_rad_s {
            return None;
        }
        let t_e = if engine.is_some() {
            t_e.clamp(0.0, most)
        } else {
            0.0
        };
        let (t_s, t_ring_e) = pl.torques(t_e);
        let mut p = Point {
            mode: match (engine.is_some(), t_r) {
                (true, _) => Mode::Engine,
                (false, t) if t < 0.0 => Mode::Regen,
                (false, t) if t > 0.0 => Mode::Electric,
                _ => Mode::Off,
            },
            engine_speed: w_e,
            engine_torque: t_e,
            generator_speed: w_s,
            generator_torque: t_s,
            motor_speed: w_m,
            ring_torque: t_r,
            shaft: t_r * w_r,
            ..Point::default()
        };
        // The generator within its envelope (its torque's magnitude at its speed's).
        if t_s.abs() > machine_cap(&self.generator, w_s, t_s) * (1.0 + 1e-12) {
            p.beyond = true;
        }
        let mut t_m = (t_r - t_ring_e) / pl.motor_ratio;
        let cap = machine_cap(&self.motor, w_m, t_m);
        if t_m.abs() > cap * (1.0 + 1e-12) {
            if t_m < 0.0 && engine.is_none() {
                // Regenerating at the envelope: the friction brakes take the rest.
                t_m = -cap;
                p.regen_limit = crate::powertrain::Limit::Motor;
            } else {
                p.beyond = true;
            }
        }
        self.electrics(&mut p, t_m);
        if p.dc < room.charge && p.mode == Mode::Regen {
            // The pack takes no more: MG2 regenerates less (MG1 turns free, drawing nothing).
            let generator_dc = p.dc - Inverter::new(&self.inverter).dc_side(p.motor_electrical);
            let target = room.charge - generator_dc;
            let t = torque_for_dc(&self.motor, &self.inverter, p.motor_speed, t_m, target);
            self.electrics(&mut p, t);
            p.regen_limit = crate::powertrain::Limit::Battery;
        }
        if p.dc > room.discharge * (1.0 + 1e-12) || p.dc < room.charge * (1.0 + 1e-12) {
            p.beyond = p.beyond || p.mode != Mode::Regen;
        }
        // What the ring passes on: the engine's share and MG2's, through its reduction.
        p.ring_torque = t_ring_e + p.motor_torque * pl.motor_ratio;
        p.shaft = p.ring_torque * w_r;
        p.engine = if engine.is_some() {
            e.at_most(w_e, t_e, cold, most)
        } else {
            Operating::default()
        };
        Some(p)
    }

    /// The machines' electrical powers and the inverters' DC side with MG2 at torque `t_m`.
    fn electrics(&self, p: &mut Point, t_m: f64) {
        let inverter = Inverter::new(&self.inverter);
        p.motor_torque = t_m;
        p.motor_electrical = self.motor.electrical_power(p.motor_speed, t_m).0;
        p.generator_electrical = self
            .generator
            .electrical_power(p.generator_speed, p.generator_torque)
            .0;
        p.dc = inverter.dc_side(p.motor_electrical) + inverter.dc_side(p.generator_electrical);
    }
}

/// The most torque `machine` gives at speed `w` in the direction of `t` (motoring where `t·w`
/// is positive, its regenerating envelope where negative), N·m.
fn machine_cap(machine: &MapMotor, w: f64, t: f64) -> f64 {
    if t * w >= 0.0 {
        machine.max_torque(w.abs())
    } else {
        machine.max_regen_torque(w.abs())
    }
}

#[cfg(test)]
mod tests;
