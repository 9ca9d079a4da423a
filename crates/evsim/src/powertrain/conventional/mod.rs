//! The conventional drive: an engine (`engine`: full-load torque, fuel from the Willans line)
//! through a stepped gearbox (`gearbox`: ratios, efficiency, a slipping launch, an economy
//! shift schedule) to the final drive, burning a fuel (`fuel`: heating value, density,
//! carbon) from a tank, the accessories served through an alternator. Its step (`run`) turns
//! the wheels' demand into a gear, an engine operating point and a fuel rate; its books close
//! from the fuel's chemical energy to the road.

pub mod converter;
pub mod engine;
pub mod file;
pub mod fuel;
pub mod gearbox;
pub mod results;
pub(crate) mod run;
pub(crate) mod transmission_file;
pub mod warmup;

pub use engine::{Engine, Operating};
pub use fuel::Fuel;
pub use gearbox::Gearbox;
pub use warmup::Warmup;

/// A conventional drive's parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct Conventional {
    /// The engine.
    pub engine: Engine,
    /// The gearbox and its shift schedule.
    pub gearbox: Gearbox,
    /// The fuel it burns.
    pub fuel: Fuel,
    /// The tank's fuel, kg.
    pub tank_kg: f64,
    /// Electrical to mechanical: the alternator's efficiency serving the accessories.
    pub alternator_efficiency: f64,
    /// The engine's warm-up.
    pub warmup: Warmup,
}

/// How the engine meets the gearbox in a step: the engine's speed, rad/s; the gearbox's input
/// torque and what the engine gives for it (before the accessories), N·m; whether the torque
/// passes through unchanged (a clutch or a locked converter: braking, the engine's drag then
/// bounds it).
#[derive(Debug, Clone, Copy)]
struct Coupling {
    engine_speed: f64,
    t_in: f64,
    t_pump: f64,
    through: bool,
}

/// The drive at one operating point: a gear, the engine's speed and its work, the slip.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Point {
    /// The gear (0: first).
    pub gear: usize,
    /// Engine speed, rad/s.
    pub engine_speed: f64,
    /// Engine brake torque, N·m.
    pub engine_torque: f64,
    /// The engine's powers (brake, friction, pumping, fuel), W.
    pub engine: Operating,
    /// The gearbox's input power, W.
    pub gearbox_in: f64,
    /// Its output power (the final drive's input), W.
    pub shaft: f64,
    /// The launch clutch's or the torque converter's slip loss, W (≥ 0).
    pub slip: f64,
    /// The accessories' draw at the crankshaft, W.
    pub accessories: f64,
    /// The most brake torque at the engine's speed, N·m.
    pub most: f64,
    /// Whether the engine could not deliver (beyond its full load or its speed in every gear).
    pub beyond: bool,
}

impl Conventional {
    /// The accessories' mechanical draw for their electrical power `aux_w`, W.
    pub fn accessories_w(&self, aux_w: f64) -> f64 {
        aux_w / self.alternator_efficiency
    }

    /// The gear `g`'s operating point for output speed `w_out` (rad/s, ≥ 0) and torque `t_out`
    /// (N·m), the accessories drawing `acc_w` at the crankshaft, the engine's friction `cold`
    /// times the warm engine's; how the engine meets the gearbox (an unlocked converter, a
    /// slipping clutch, directly) is `Conventional::couple`'s.
    pub fn point(&self, g: usize, w_out: f64, t_out: f64, acc_w: f64, cold: f64) -> Point {
        let e = &self.engine;
        let w_in = w_out * self.gearbox.ratios[g];
        let c = self.couple(g, w_out, t_out, w_in);
        let t_acc = acc_w / c.engine_speed;
        // Braking, the engine absorbs up to its drag with the accessories' draw: what it cannot
        // the brakes take.
        let t_in = c.t_in.max(-(e.drag_torque(c.engine_speed, cold) + t_acc));
        let t_pump = if c.through { t_in } else { c.t_pump };
        let torque = t_pump + t_acc;
        let most = e.max_torque(c.engine_speed);
        let op = e.at_most(c.engine_speed, torque, cold, most);
        let gearbox_in = t_in * w_in;
        let shaft = self.gearbox.output_torque(g, t_in) * w_out;
        Point {
            gear: g,
            engine_speed: c.engine_speed,
            engine_torque: torque,
            engine: op,
            gearbox_in,
            shaft,
            slip: t_pump * c.engine_speed - gearbox_in,
            accessories: acc_w,
            most,
            beyond: w_in > e.max_speed || torque > most * (1.0 + 1e-12),
        }
    }

    /// How the engine meets the gearbox's input turning at `w_in` in gear `g` (output speed
    /// `w_out`, torque `t_out`): through an unlocked converter (see [`converter`]); through a
    /// slipping clutch (or a locked converter) below the speed at which the gear turns the
    /// engine at idle, passing the input torque driving and nothing braking; else directly.
    /// At rest the converter's load is taken off (the neutral idle of a 2022 automatic).
    fn couple(&self, g: usize, w_out: f64, t_out: f64, w_in: f64) -> Coupling {
        let idle = self.engine.idle_speed;
        let unlocked = self
            .gearbox
            .converter
            .filter(|c| w_out > 0.0 && w_out < c.lockup_w_out);
        if let Some(c) = unlocked {
            if t_out > 0.0 {
                let t_in = self.gearbox.input_torque(g, t_out);
                let p = c.pump(w_in, t_in);
                if p.speed >= idle {
                    return Coupling {
                        engine_speed: p.speed,
                        t_in,
                        t_pump: p.torque,
                        through: false,
                    };
                }
                // The engine at idle turns the pump faster than the demand needs: the turbine's
                // excess (creep) goes to the brakes with the slip.
                let t_pump = c.pump_torque(idle, w_in / idle);
                return Coupling {
                    engine_speed: idle,
                    t_in,
                    t_pump: t_pump.max(t_in * w_in / idle),
                    through: false,
                };
            }
            // Braking unlocked: below idle the engine creeps against the brakes; above it, it
            // idles in overrun, passing nothing.
            let t_pump = if w_in < idle {
                c.pump_torque(idle, w_in / idle)
            } else {
                0.0
            };
            return Coupling {
                engine_speed: idle,
                t_in: 0.0,
                t_pump,
                through: false,
            };
        }
        let slipping = w_in < idle;
        let t_in = if slipping && t_out < 0.0 {
            0.0
        } else {
            self.gearbox.input_torque(g, t_out)
        };
        Coupling {
            engine_speed: w_in.max(idle),
            t_in,
            t_pump: t_in,
            through: true,
        }
    }

    /// A lower bound of gear `g`'s fuel power at output speed `w_out` and torque `t_out`, the
    /// accessories drawing `acc_w`, the friction `cold` times a warm engine's: the brake power at
    /// least the gearbox's input power (the same in every gear) and the accessories', pumping at
    /// least 0, and the engine at least as fast as the gear turns it and idle (only idle where
    /// an unlocked converter overruns, braking). It rises as the gears fall, the friction's
    /// power rising with the speed.
    pub fn fuel_bound(&self, g: usize, w_out: f64, t_out: f64, acc_w: f64, cold: f64) -> f64 {
        let e = &self.engine;
        let gb = &self.gearbox;
        let p_in = gb.input_torque(g, t_out) * gb.ratios[g] * w_out;
        let overrun = t_out <= 0.0
            && gb
                .converter
                .is_some_and(|c| w_out > 0.0 && w_out < c.lockup_w_out);
        let w = if overrun {
            e.idle_speed
        } else {
            (w_out * gb.ratios[g]).max(e.idle_speed)
        };
        let friction = e.fmep(w) * cold * e.displacement_m3 / (4.0 * std::f64::consts::PI) * w;
        (p_in + acc_w + friction) / e.indicated_efficiency
    }

    /// Gear `g` as the shift schedule sees it at output speed `w_out` and torque `t_out`: the
    /// engine's speed, its load (brake torque over the most there) and its fuel power; `None`
    /// where the gear cannot deliver.
    pub fn candidate(
        &self,
        g: usize,
        w_out: f64,
        t_out: f64,
        acc_w: f64,
        cold: f64,
    ) -> gearbox::Candidate<Point> {
        if w_out * self.gearbox.ratios[g] > self.engine.max_speed {
            return None;
        }
        let p = self.point(g, w_out, t_out, acc_w, cold);
        (!p.beyond).then(|| (p.engine_speed, p.engine_torque / p.most, p.engine.fuel, p))
    }
}

#[cfg(test)]
mod tests;
