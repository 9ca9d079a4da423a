//! The two-machine hybrids: an engine, a generator (MG1) and a traction machine (MG2) with a
//! pack, the traction machine driving the final drive through a reduction gear, and the engine
//! coupled to the generator and the wheels in one of two ways ([`Coupling`]):
//!
//! - **power split** (Toyota's and Lexus's hybrid systems, Ford's power-split): one planetary
//!   gear set whose carrier the engine turns, whose sun turns the generator and whose ring
//!   drives the final drive;
//! - **series** (the range extender), the engine turning the generator alone, and
//!   **series-parallel** (Honda's two-motor hybrid), the same with a clutch that joins the
//!   engine to the final drive at one fixed ratio above a road speed.
//!
//! It is composed of the parts the other drives have: the conventional drive's engine, warm-up
//! and fuel, two map machines, an inverter and a pack, and the parallel hybrid's energy
//! management (`parallel::control`: ECMS), books and summary.
//!
//! In series the engine's power reaches the wheels only through the generator, the DC link and
//! MG2; the generator sets the engine's speed, which the controller puts on its operating line.
//! With the clutch closed the engine turns at the ratio times the final drive's input speed,
//! its torque goes to the wheels, and MG2 adds or takes the difference; the generator turns
//! with the engine, idle.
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
pub mod optimum;
pub(crate) mod picking;
pub(crate) mod run;
pub(crate) mod step;

use crate::components::battery::Pack;
use crate::components::inverter::Inverter;
use crate::components::map_motor::MapMotor;
use crate::powertrain::conventional::engine::Operating;
use crate::powertrain::conventional::{Engine, Fuel, Warmup};
use crate::powertrain::parallel::{torque_for_dc, Control, Mode, PackRoom};
use crate::table::Table1;

/// How the engine is coupled to the generator and the final drive.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Coupling {
    /// A planetary gear set (a power split).
    Planetary(Planetary),
    /// The engine on the generator alone, with a clutch to the final drive where one is given
    /// (series, series-parallel).
    Series(Series),
}

/// A series or series-parallel coupling.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Series {
    /// The generator's speed over the engine's.
    pub generator_ratio: f64,
    /// MG2's speed over the final drive's input.
    pub motor_ratio: f64,
    /// The clutch to the final drive, where there is one.
    pub lockup: Option<Lockup>,
}

/// A series-parallel hybrid's clutch: the engine joined to the final drive at one ratio.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lockup {
    /// The engine's speed over the final drive's input with the clutch closed.
    pub ratio: f64,
    /// The road speed above which it may close, m/s.
    pub min_speed: f64,
}

/// How the engine's torque `t_e` at `w_e` reaches the machines and the ring at `w_r`: the
/// generator's speed and torque and the engine's share of the ring's torque.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Link {
    /// The generator's speed, rad/s.
    pub generator_speed: f64,
    /// The generator's torque (the engine's reaction), N·m.
    pub generator_torque: f64,
    /// The engine's torque at the ring, N·m.
    pub ring_torque: f64,
}

impl Coupling {
    /// MG2's speed over the final drive's input.
    pub fn motor_ratio(&self) -> f64 {
        match self {
            Coupling::Planetary(p) => p.motor_ratio,
            Coupling::Series(s) => s.motor_ratio,
        }
    }

    /// The engine at `w_e` giving `t_e` with the ring at `w_r`, the clutch closed where
    /// `locked` (a series-parallel's; the caller gives `w_e` at the ratio).
    pub fn link(&self, w_e: f64, t_e: f64, w_r: f64, locked: bool) -> Link {
        match self {
            Coupling::Planetary(p) => {
                let (generator_torque, ring_torque) = p.torques(t_e);
                Link {
                    generator_speed: p.sun_speed(w_e, w_r),
                    generator_torque,
                    ring_torque,
                }
            }
            Coupling::Series(s) => {
                let g = s.generator_ratio;
                let (generator_torque, ring_torque) = match (locked, s.lockup) {
                    (true, Some(l)) => (0.0, t_e * l.ratio),
                    _ => (-t_e / g, 0.0),
                };
                Link {
                    generator_speed: w_e * g,
                    generator_torque,
                    ring_torque,
                }
            }
        }
    }

    /// The engine speeds at which the generator turns within `±w_generator_max` with the ring
    /// at `w_r`, rad/s: (lowest, highest).
    pub fn engine_speeds(&self, w_r: f64, w_generator_max: f64) -> (f64, f64) {
        match self {
            Coupling::Planetary(p) => p.carrier_speeds(w_r, w_generator_max),
            Coupling::Series(s) => (0.0, w_generator_max / s.generator_ratio),
        }
    }

    /// A series-parallel's clutch.
    pub fn lockup(&self) -> Option<Lockup> {
        match self {
            Coupling::Planetary(_) => None,
            Coupling::Series(s) => s.lockup,
        }
    }

    /// The most torque the engine's `peak` (N·m) can give the ring.
    pub fn engine_ring(&self, peak: f64) -> f64 {
        match self {
            Coupling::Planetary(p) => p.torques(peak).1,
            Coupling::Series(s) => s.lockup.map_or(0.0, |l| l.ratio * peak),
        }
    }

    /// The powertrain kind's name, as a vehicle file's `powertrain` key gives it.
    pub fn kind(&self) -> &'static str {
        match self {
            Coupling::Planetary(_) => "power_split",
            Coupling::Series(_) => "series",
        }
    }
}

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

/// A two-machine hybrid's parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct TwoMotor {
    /// The engine on the carrier.
    pub engine: Engine,
    /// Its warm-up.
    pub warmup: Warmup,
    /// The fuel it burns, and the tank's, kg.
    pub fuel: Fuel,
    /// The tank's fuel, kg.
    pub tank_kg: f64,
    /// MG1, on the sun or the engine.
    pub generator: MapMotor,
    /// MG2, on the final drive's input through the coupling's `motor_ratio`.
    pub motor: MapMotor,
    /// The machines' inverter: efficiency over |electrical power|, each machine's own.
    pub inverter: Table1,
    /// The pack.
    pub battery: Pack,
    /// The state of charge at the start.
    pub soc_initial: f64,
    /// The engine's coupling.
    pub coupling: Coupling,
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
    /// Whether a series-parallel's clutch is closed.
    pub locked: bool,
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

impl TwoMotor {
    /// The point with the ring (the final drive's input) at `w_r` (rad/s, ≥ 0) asking `t_r`
    /// (N·m), the engine off (`None`) or at speed and torque `(w_e, t_e)`, a series-parallel's
    /// clutch closed where `locked`, the engine's friction `cold` times a warm one's, the
    /// pack's room `room`. `None` where a machine would turn beyond its top speed, or the
    /// engine outside idle to its top speed.
    pub fn point(
        &self,
        at: (f64, f64),
        engine: Option<(f64, f64)>,
        locked: bool,
        cold: f64,
        room: PackRoom,
    ) -> Option<Point> {
        let w_e = engine.map_or(0.0, |(w, _)| w);
        let most = self.engine.max_torque(w_e);
        self.point_knowing(at, (engine, locked), most, cold, room)
    }

    /// [`TwoMotor::point`] where the engine's full-load torque at its speed is known
    /// (`most`).
    pub(crate) fn point_knowing(
        &self,
        (w_r, t_r): (f64, f64),
        (engine, locked): (Option<(f64, f64)>, bool),
        most: f64,
        cold: f64,
        room: PackRoom,
    ) -> Option<Point> {
        let (w_e, t_e) = engine.unwrap_or((0.0, 0.0));
        let e = &self.engine;
        if engine.is_some() && !(e.idle_speed..=e.max_speed).contains(&w_e) {
            return None;
        }
        let t_e = if engine.is_some() {
            t_e.clamp(0.0, most)
        } else {
            0.0
        };
        let motor_ratio = self.coupling.motor_ratio();
        let link = self.coupling.link(w_e, t_e, w_r, locked);
        let (w_s, w_m) = (link.generator_speed, w_r * motor_ratio);
        if w_s.abs() > self.generator.max_speed_rad_s || w_m > self.motor.max_speed_rad_s {
            return None;
        }
        let (t_s, t_ring_e) = (link.generator_torque, link.ring_torque);
        let mut p = Point {
            mode: match (engine.is_some(), t_r) {
                (true, _) => Mode::Engine,
                (false, t) if t < 0.0 => Mode::Regen,
                (false, t) if t > 0.0 => Mode::Electric,
                _ => Mode::Off,
            },
            engine_speed: w_e,
            engine_torque: t_e,
            locked: locked && engine.is_some(),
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
        let mut t_m = (t_r - t_ring_e) / motor_ratio;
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
        p.ring_torque = t_ring_e + p.motor_torque * motor_ratio;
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
pub(crate) fn machine_cap(machine: &MapMotor, w: f64, t: f64) -> f64 {
    if t * w >= 0.0 {
        machine.max_torque(w.abs())
    } else {
        machine.max_regen_torque(w.abs())
    }
}

#[cfg(test)]
mod tests;

#[cfg(test)]
mod series_tests;
