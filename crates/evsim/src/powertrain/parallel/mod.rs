//! The parallel hybrid with its machine between the engine's clutch and the gearbox (P2: the
//! Hyundai and Kia hybrids, the F-150's, most plug-ins). It is composed of the parts the other
//! drives already have: the conventional drive's engine, warm-up, gearbox and fuel
//! (`powertrain::conventional`), a map machine with its inverter and a pack
//! (`components`), and a rule-based energy management (`control`) that decides, each step,
//! whether the engine runs and how the torque at the gearbox's input is split.
//!
//! The machine turns with the gearbox's input. With the clutch open the engine is off (no fuel,
//! no drag): the machine drives alone (electric) or regenerates (braking). With the clutch
//! closed the engine turns with the input (at idle, the clutch slipping, below it) and gives the
//! input's torque plus what the controller wants charged (or less what it wants discharged);
//! the machine gives the difference, within its envelope and the pack's limits. Each gear's
//! split is costed as fuel power plus an equivalence factor times the pack's terminal power,
//! and the gear of least cost is taken (with hysteresis), so the gearbox serves the hybrid as
//! the conventional schedule serves the engine.

pub(crate) mod books;
pub mod control;
pub mod file;
pub mod results;
pub(crate) mod run;
mod step;

pub use control::Control;

use crate::components::battery::Pack;
use crate::components::inverter::Inverter;
use crate::components::map_motor::MapMotor;
use crate::powertrain::conventional::engine::Operating;
use crate::powertrain::Conventional;
use crate::table::Table1;

/// A parallel (P2) hybrid's parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct Parallel {
    /// The engine, its warm-up, the gearbox and the fuel (its alternator unused: a hybrid's
    /// accessories are served from the pack).
    pub engine: Conventional,
    /// The machine at the gearbox's input.
    pub motor: MapMotor,
    /// The machine's inverter: efficiency over |electrical power|.
    pub inverter: Table1,
    /// The pack.
    pub battery: Pack,
    /// The state of charge at the start.
    pub soc_initial: f64,
    /// The energy management.
    pub control: Control,
}

/// What the hybrid does in a step.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Mode {
    /// At rest, or coasting with nothing asked: the engine off.
    #[default]
    Off,
    /// The machine drives alone, the engine off.
    Electric,
    /// The engine runs and drives; the machine charges or assists.
    Engine,
    /// Braking: the machine regenerates, the engine off.
    Regen,
}

impl Mode {
    /// The history's code: 0 off, 1 electric, 2 engine, 3 regenerating.
    pub fn code(self) -> f64 {
        match self {
            Mode::Off => 0.0,
            Mode::Electric => 1.0,
            Mode::Engine => 2.0,
            Mode::Regen => 3.0,
        }
    }
}

/// The pack's limits over a step as the split sees them: the most the machine may draw at
/// the terminals (the auxiliaries served first), W (≥ 0), and the most it may charge, W (≤ 0).
#[derive(Debug, Clone, Copy)]
pub struct PackRoom {
    /// Largest terminal power for the machine, W.
    pub discharge: f64,
    /// Largest terminal charge power, W (≤ 0).
    pub charge: f64,
}

/// A gear's split at one operating point.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Split {
    /// The gear (0: first).
    pub gear: usize,
    /// What the hybrid does.
    pub mode: Mode,
    /// Engine speed (0 when off), rad/s.
    pub engine_speed: f64,
    /// Engine brake torque, N·m.
    pub engine_torque: f64,
    /// The engine's powers (brake, friction, pumping, fuel), W.
    pub engine: Operating,
    /// The machine's speed, rad/s.
    pub motor_speed: f64,
    /// The machine's torque, N·m.
    pub motor_torque: f64,
    /// The machine's electrical power, W.
    pub electrical: f64,
    /// The inverter's DC side, W.
    pub dc: f64,
    /// The gearbox's input torque, N·m.
    pub input_torque: f64,
    /// The gearbox's input power, W.
    pub gearbox_in: f64,
    /// The gearbox's output power (the final drive's input), W.
    pub shaft: f64,
    /// The engine clutch's slip loss, W (≥ 0).
    pub slip: f64,
    /// What the controller makes of it: fuel power plus the equivalence factor times the pack's
    /// source power, W.
    pub cost: f64,
    /// Whether the split cannot deliver the torque asked.
    pub beyond: bool,
    /// Which limit a regenerating split met (the machine's envelope, the pack's acceptance).
    pub(crate) regen_limit: crate::powertrain::Limit,
}

impl Parallel {
    /// The split in gear `g` at the gearbox's output speed `w_out` (rad/s, ≥ 0) and torque
    /// `t_out` (N·m): with the engine off (`engine` `None`), or running and asked for torque
    /// `engine` at its clutch (N·m, held within 0 and its full load; the machine gives the rest
    /// of the input's torque), the engine's friction `cold` times a warm one's, the pack's room
    /// `room`. `None` where the gear turns the machine or the running engine beyond its top
    /// speed. Its `cost` is left for the controller to fill.
    pub fn split(
        &self,
        g: usize,
        at: (f64, f64),
        engine: Option<f64>,
        cold: f64,
        room: PackRoom,
    ) -> Option<Split> {
        self.split_knowing(g, at, engine, None, cold, room)
    }

    /// [`Parallel::split`] where the engine's full-load torque at its speed in gear `g` is
    /// known (`most`; `None`: looked up).
    pub(crate) fn split_knowing(
        &self,
        g: usize,
        (w_out, t_out): (f64, f64),
        engine: Option<f64>,
        most: Option<f64>,
        cold: f64,
        room: PackRoom,
    ) -> Option<Split> {
        let gb = &self.engine.gearbox;
        let w_in = w_out * gb.ratios[g];
        let running = engine.is_some();
        if w_in > self.motor.max_speed_rad_s || (running && w_in > self.engine.engine.max_speed) {
            return None;
        }
        let t_in = gb.input_torque(g, t_out);
        let mut s = match engine {
            Some(t_e) => {
                let e = &self.engine.engine;
                let most = most.unwrap_or_else(|| e.max_torque(w_in.max(e.idle_speed)));
                self.engine_split(w_in, t_in, t_e, most, cold, room)
            }
            None => self.electric_split(w_in, t_in, room),
        };
        s.gear = g;
        s.motor_speed = w_in;
        s.gearbox_in = s.input_torque * w_in;
        s.shaft = gb.output_torque(g, s.input_torque) * w_out;
        Some(s)
    }

    /// The engine torque at the clutch that gives the input torque `t_in` at input speed `w_in`
    /// and charges the pack at `charge` W besides (negative: the machine assists), N·m.
    pub fn torque_to_charge(&self, w_in: f64, t_in: f64, charge: f64) -> f64 {
        let charge_torque = if w_in > 0.0 { charge / w_in } else { 0.0 };
        t_in.max(0.0) + charge_torque
    }

    /// The machine alone at input speed `w_in` and torque `t_in`, the engine off.
    fn electric_split(&self, w_in: f64, t_in: f64, room: PackRoom) -> Split {
        let m = &self.motor;
        let mut s = Split {
            mode: if t_in < 0.0 {
                Mode::Regen
            } else if t_in > 0.0 {
                Mode::Electric
            } else {
                Mode::Off
            },
            ..Split::default()
        };
        let mut t = t_in;
        if t < 0.0 {
            let cap = m.max_regen_torque(w_in);
            if -t > cap {
                t = -cap;
                s.regen_limit = crate::powertrain::Limit::Motor;
            }
        } else if t > m.max_torque(w_in) * (1.0 + 1e-12) {
            s.beyond = true;
        }
        self.electrics(&mut s, w_in, t);
        if s.dc < room.charge {
            let t = torque_for_dc(&self.motor, &self.inverter, w_in, t, room.charge);
            self.electrics(&mut s, w_in, t);
            s.regen_limit = crate::powertrain::Limit::Battery;
        }
        if s.dc > room.discharge * (1.0 + 1e-12) {
            s.beyond = true;
        }
        s.input_torque = s.motor_torque;
        s
    }

    /// The engine running at input speed `w_in` (at idle, its clutch slipping, below idle),
    /// the input asking `t_in`, the engine asked for `t_e`.
    #[allow(clippy::too_many_arguments)]
    fn engine_split(
        &self,
        w_in: f64,
        t_in: f64,
        t_e: f64,
        most: f64,
        cold: f64,
        room: PackRoom,
    ) -> Split {
        let e = &self.engine.engine;
        let m = &self.motor;
        let w_e = w_in.max(e.idle_speed);
        let mut t_e = t_e.clamp(0.0, most);
        let mut t_m = t_in - t_e;
        // The machine within its envelope; the engine takes up what the machine cannot.
        let regen_cap = m.max_regen_torque(w_in);
        if t_m < -regen_cap {
            t_m = -regen_cap;
            t_e = (t_in - t_m).max(0.0);
        }
        let mut s = Split {
            mode: Mode::Engine,
            ..Split::default()
        };
        if t_m > m.max_torque(w_in) * (1.0 + 1e-12) {
            s.beyond = true;
        }
        self.electrics(&mut s, w_in, t_m);
        // The pack: charge no faster than it takes (the engine gives less), draw no more than
        // it gives (the engine gives more, to its full load).
        if s.dc < room.charge || s.dc > room.discharge {
            let target = s.dc.clamp(room.charge, room.discharge);
            let t_fit = torque_for_dc(&self.motor, &self.inverter, w_in, t_m, target);
            let t_e_fit = t_in - t_fit;
            t_e = t_e_fit.clamp(0.0, most);
            t_m = t_in - t_e;
            self.electrics(&mut s, w_in, t_m);
            if s.dc > room.discharge * (1.0 + 1e-9) + 1e-9 {
                s.beyond = true;
            }
        }
        let op = e.at_most(w_e, t_e, cold, most);
        s.engine_speed = w_e;
        s.engine_torque = t_e;
        s.engine = op;
        s.slip = t_e * (w_e - w_in);
        s.input_torque = t_e + t_m;
        s
    }

    /// The machine's electrical and DC-side powers at speed `w` and torque `t`, into `s`.
    fn electrics(&self, s: &mut Split, w: f64, t: f64) {
        let (electrical, _) = self.motor.electrical_power(w, t);
        s.motor_torque = t;
        s.electrical = electrical;
        s.dc = Inverter::new(&self.inverter).dc_side(electrical);
    }
}

/// The torque of `motor` at speed `w`, between 0 and `t` (same sign), whose DC side through
/// `inverter` is `target` (which lies between 0's and `t`'s), on the side that keeps within
/// it: false position, the DC power rising with the torque. Both hybrids hold a machine to
/// the pack's room with it.
pub(crate) fn torque_for_dc(
    motor: &MapMotor,
    inverter: &Table1,
    w: f64,
    t: f64,
    target: f64,
) -> f64 {
    let inverter = Inverter::new(inverter);
    let dc = |t: f64| inverter.dc_side(motor.electrical_power(w, t).0);
    // At zero torque the machine draws its no-load loss: a target beyond it takes 0.
    let (mut lo, mut hi) = if t >= 0.0 { (0.0, t) } else { (t, 0.0) };
    if (dc(lo) - target) * (dc(hi) - target) > 0.0 {
        return if (dc(0.0) - target).abs() < (dc(t) - target).abs() {
            0.0
        } else {
            t
        };
    }
    // False position with the Illinois halving (the DC power is nearly linear in the
    // torque): to 10⁻⁹ of the target within it, or the bracket to 10⁻¹² of the torque.
    let (mut f_lo, mut f_hi) = (dc(lo) - target, dc(hi) - target);
    for _ in 0..60 {
        if hi - lo <= 1e-12 * t.abs().max(1.0) {
            break;
        }
        let x = hi - f_hi * (hi - lo) / (f_hi - f_lo);
        let x = if x > lo && x < hi { x } else { 0.5 * (lo + hi) };
        let f = dc(x) - target;
        // Close enough, and on the side that keeps within the target.
        if f.abs() <= 1e-9 * target.abs().max(1.0) && (t >= 0.0) == (f <= 0.0) {
            return x;
        }
        if f > 0.0 {
            (hi, f_hi) = (x, f);
            f_lo *= 0.5;
        } else {
            (lo, f_lo) = (x, f);
            f_hi *= 0.5;
        }
    }
    // The side that keeps within the target.
    if t >= 0.0 {
        lo
    } else {
        hi
    }
}

#[cfg(test)]
mod tests;
