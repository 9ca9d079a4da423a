//! The conventional drive: an engine (`engine`: full-load torque, fuel from the Willans line)
//! through a stepped gearbox (`gearbox`: ratios, efficiency, a slipping launch, an economy
//! shift schedule) to the final drive, burning a fuel (`fuel`: heating value, density,
//! carbon) from a tank, the accessories served through an alternator. Its step (`run`) turns
//! the wheels' demand into a gear, an engine operating point and a fuel rate; its books close
//! from the fuel's chemical energy to the road.

pub mod engine;
pub mod file;
pub mod fuel;
pub mod gearbox;
pub mod results;
pub(crate) mod run;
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
    /// The launch clutch's slip loss, W (≥ 0).
    pub slip: f64,
    /// The accessories' draw at the crankshaft, W.
    pub accessories: f64,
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
    /// times the warm engine's. Below the speed at which gear
    /// `g` turns the engine at idle, the engine idles and the launch clutch slips (passing the
    /// gearbox's input torque driving, nothing braking).
    pub fn point(&self, g: usize, w_out: f64, t_out: f64, acc_w: f64, cold: f64) -> Point {
        let e = &self.engine;
        let w_in = w_out * self.gearbox.ratios[g];
        let slipping = w_in < e.idle_speed;
        let w_e = w_in.max(e.idle_speed);
        let t_in = if slipping && t_out < 0.0 {
            0.0
        } else {
            self.gearbox.input_torque(g, t_out)
        };
        let t_acc = acc_w / w_e;
        // Braking, the engine absorbs up to its drag with the accessories' draw: what it cannot
        // the brakes take.
        let t_in = t_in.max(-(e.drag_torque(w_e, cold) + t_acc));
        let torque = t_in + t_acc;
        let op = e.at(w_e, torque, cold);
        let gearbox_in = t_in * w_in;
        let shaft = self.gearbox.output_torque(g, t_in) * w_out;
        Point {
            gear: g,
            engine_speed: w_e,
            engine_torque: torque,
            engine: op,
            gearbox_in,
            shaft,
            slip: if slipping { t_in * (w_e - w_in) } else { 0.0 },
            accessories: acc_w,
            beyond: w_in > e.max_speed || torque > e.max_torque(w_e) * (1.0 + 1e-12),
        }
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
    ) -> gearbox::Candidate {
        if w_out * self.gearbox.ratios[g] > self.engine.max_speed {
            return None;
        }
        let p = self.point(g, w_out, t_out, acc_w, cold);
        let most = self.engine.max_torque(p.engine_speed);
        (!p.beyond).then(|| (p.engine_speed, p.engine_torque / most, p.engine.fuel))
    }
}

#[cfg(test)]
mod tests;
