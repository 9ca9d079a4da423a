//! Loss models of traction machines by type, scaled from their ratings, and the equivalent map
//! of two or more machines sharing the work (an all-wheel-drive car's axles).
//!
//! Each machine's loss is a sum of terms from their physical sources, as fractions of its peak
//! power `P` at torque ratio `t = T/T_peak` and speed ratio `s = ω/ω_max`:
//!
//! | term | permanent magnet | induction | separately excited |
//! |---|---|---|---|
//! | fixed, while carrying torque | c₀ | c₀ + c_m | c₀ |
//! | stator (and rotor) copper, ∝ current² | c_cu·t² | 1.5·c_cu·t² | c_cu·t² |
//! | rotor excitation (field winding) | none | none | c_f·√t |
//! | iron, hysteresis ∝ f and eddy ∝ f², as f^1.5 | c_fe·s^1.5 | c_fe·s^1.5·√t | c_fe·s^1.5·√t |
//! | friction and windage, ∝ ω³ | c_w·s³ | c_w·s³ | c_w·s³ |
//!
//! A permanent-magnet rotor carries its flux whether or not the machine works, so its iron loss
//! is there at any speed, idle or not (the drag of an unpowered PM motor). An induction machine
//! and a wound-rotor (separately excited) one make their flux from current: under loss-minimising
//! flux control the flux, and with it the iron loss, falls with the load (here as √t), and an
//! idle one draws no excitation at all, leaving friction and windage. An induction machine's
//! copper loss is higher at the same torque: the rotor bars carry current too (factor 1.5, the
//! usual rotor-to-stator copper ratio of traction induction machines being 0.4 to 0.6), and while
//! it works its stator carries magnetising current besides (c_m, about a third of the stator's
//! rated current, whose copper loss is a tenth of the rated copper loss: c_m = 0.1·c_cu). A wound
//! rotor needs field current while it works (c_f). The coefficients are
//! c₀ = 0.002, c_cu = 0.03, c_fe = 0.016, c_w = 0.01, c_f = 0.006 (evsim's generic PM map, with
//! the excitation term sized so that a wound-rotor machine sits about a point below a PM one at
//! light load, as published comparisons find); `scale` multiplies them all.
//!
//! A unit may carry its inverter's losses too, from the phase current it carries (taken as its
//! torque ratio `t`, the share of its peak current): `k_lin·t + k_quad·t²` of its peak power.
//! The linear term is the switching loss (each switching event's energy ∝ the DC-link voltage
//! and the current) and a silicon IGBT's on-state knee voltage (∝ current); the quadratic
//! term the resistive conduction loss. Unlike a share of the power through the inverter, they
//! stay where the current is high and the power low: at low speed, under high torque, in
//! the city.

use crate::error::{Error, Result};

/// Loss-model coefficients of the generic PM map (fractions of peak power): fixed, copper, iron,
/// windage.
pub const GENERIC_LOSS: [f64; 4] = [0.002, 0.03, 0.016, 0.01];
/// Field-winding loss of a separately excited machine at full torque (fraction of peak power).
pub const FIELD_LOSS: f64 = 0.006;
/// Copper loss of an induction machine relative to a PM machine at the same torque.
pub const INDUCTION_COPPER: f64 = 1.5;
/// Magnetising copper loss of a working induction machine (fraction of peak power).
pub const MAGNETISING_LOSS: f64 = 0.003;

/// The kind of traction machine, which sets the shape of its losses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Machine {
    /// Permanent-magnet synchronous (including PM-assisted reluctance).
    PermanentMagnet,
    /// Induction (asynchronous).
    Induction,
    /// Separately (electrically) excited synchronous, with a wound rotor.
    SeparatelyExcited,
}

impl Machine {
    /// The names a vehicle file uses.
    pub const NAMES: [&'static str; 3] = ["permanent_magnet", "induction", "separately_excited"];

    /// The machine named `name` (one of [`Machine::NAMES`]).
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "permanent_magnet" => Some(Self::PermanentMagnet),
            "induction" => Some(Self::Induction),
            "separately_excited" => Some(Self::SeparatelyExcited),
            _ => None,
        }
    }

    /// Loss as a fraction of peak power at torque ratio `t ≥ 0` and speed ratio `s ≥ 0`, with
    /// every coefficient multiplied by `scale`. At `t = 0` the machine is idle but spinning.
    pub fn loss_fraction(self, t: f64, s: f64, scale: f64) -> f64 {
        let [c0, cu, fe, w] = GENERIC_LOSS;
        let working = if t > 0.0 { c0 } else { 0.0 };
        let iron = fe * s * s.sqrt();
        let windage = w * s * s * s;
        let loss = match self {
            Self::PermanentMagnet => working + cu * t * t + iron + windage,
            Self::Induction => {
                let magnetising = if t > 0.0 { MAGNETISING_LOSS } else { 0.0 };
                working + magnetising + INDUCTION_COPPER * cu * t * t + iron * t.sqrt() + windage
            }
            Self::SeparatelyExcited => {
                working + cu * t * t + FIELD_LOSS * t.sqrt() + iron * t.sqrt() + windage
            }
        };
        scale * loss
    }
}

/// One machine of a drive: its kind and its ratings (all machines of a drive share the motor
/// speed they are referred to).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unit {
    /// Kind of machine.
    pub machine: Machine,
    /// Peak power, W.
    pub peak_power_w: f64,
    /// Peak torque, N·m.
    pub peak_torque_nm: f64,
    /// Its inverter's losses from the phase current, as fractions of its peak power at its
    /// peak current: linear (switching, an IGBT's knee) and quadratic (resistive); zero where
    /// the vehicle's `[inverter]` accounts for the inverter instead.
    pub inverter_loss: [f64; 2],
}

impl Unit {
    /// Loss at `(speed, torque)`, W, for a drive of top speed `max_speed` (rad/s): the
    /// machine's, `scale` on its terms, and its inverter's.
    pub fn loss_w(&self, max_speed: f64, speed: f64, torque: f64, scale: f64) -> f64 {
        let t = (torque.abs() / self.peak_torque_nm).min(1.0);
        let s = speed.abs() / max_speed;
        let [linear, quadratic] = self.inverter_loss;
        self.peak_power_w
            * (self.machine.loss_fraction(t, s, scale) + linear * t + quadratic * t * t)
    }

    /// Largest torque at `speed`, N·m.
    pub fn max_torque(&self, max_speed: f64, speed: f64) -> f64 {
        super::map_motor::envelope_torque(self.peak_torque_nm, self.peak_power_w, max_speed, speed)
    }
}

/// Points tried for the split of a torque between two machines (and their neighbours refined).
const SPLITS: usize = 48;

/// The least total loss of `units` delivering `torque` together at `speed`, W, and the share
/// of the torque the first one takes. Two machines: the split is searched over everything both
/// envelopes allow (losses are not convex in the split: an idle induction machine costs almost
/// nothing, so the best split is often all on one axle); more than two share in proportion to
/// their ratings.
pub fn best_split(
    units: &[Unit],
    max_speed: f64,
    speed: f64,
    torque: f64,
    scale: f64,
) -> (f64, f64) {
    let total = |first: f64| {
        units[0].loss_w(max_speed, speed, first, scale)
            + units[1].loss_w(max_speed, speed, torque - first, scale)
    };
    match units {
        [one] => (one.loss_w(max_speed, speed, torque, scale), 1.0),
        [a, b] => {
            let lo = (torque - b.max_torque(max_speed, speed)).max(0.0);
            let hi = a.max_torque(max_speed, speed).min(torque);
            if hi <= lo {
                // Beyond both envelopes together: in proportion to the ratings.
                let share = a.peak_torque_nm / (a.peak_torque_nm + b.peak_torque_nm);
                return (total(torque * share), share);
            }
            let mut best = (total(lo), lo);
            for i in 1..=SPLITS {
                let first = lo + (hi - lo) * i as f64 / SPLITS as f64;
                let l = total(first);
                if l < best.0 {
                    best = (l, first);
                }
            }
            // Refine around the best point by golden-section search within its neighbours.
            let step = (hi - lo) / SPLITS as f64;
            let (mut x0, mut x1) = ((best.1 - step).max(lo), (best.1 + step).min(hi));
            let g = 0.5 * (5f64.sqrt() - 1.0);
            for _ in 0..40 {
                let (p, q) = (x1 - g * (x1 - x0), x0 + g * (x1 - x0));
                if total(p) < total(q) {
                    x1 = q;
                } else {
                    x0 = p;
                }
            }
            let x = 0.5 * (x0 + x1);
            let refined = (total(x), x);
            let (loss, first) = if refined.0 < best.0 { refined } else { best };
            (loss, if torque > 0.0 { first / torque } else { 1.0 })
        }
        _ => {
            let sum: f64 = units.iter().map(|u| u.peak_torque_nm).sum();
            let loss = units
                .iter()
                .map(|u| u.loss_w(max_speed, speed, torque * u.peak_torque_nm / sum, scale))
                .sum();
            (loss, units[0].peak_torque_nm / sum)
        }
    }
}

/// Checks a drive's machines: at least one, shares of power that are positive and finite.
pub fn check_units(origin: &str, key: &str, units: &[Unit]) -> Result<()> {
    if units.is_empty() {
        return Err(Error::invalid(
            origin,
            key,
            "is empty: give one [[motor.unit]] per machine",
        ));
    }
    for u in units {
        if !(u.peak_power_w.is_finite() && u.peak_power_w > 0.0 && u.peak_torque_nm > 0.0) {
            return Err(Error::invalid(
                origin,
                key,
                "needs positive, finite ratings",
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn loss_terms_by_hand() {
        // PM at t = 0.5, s = 0.25: 0.002 + 0.03·0.25 + 0.016·0.125 + 0.01/64 = 0.0116563.
        let pm = Machine::PermanentMagnet.loss_fraction(0.5, 0.25, 1.0);
        assert!(
            (pm - (0.002 + 0.0075 + 0.002 + 0.01 / 64.0)).abs() < 1e-15,
            "{pm}"
        );
        // Induction there: 0.002 + 0.003 + 0.045·0.25 + 0.002·√0.5 + 0.01/64.
        let im = Machine::Induction.loss_fraction(0.5, 0.25, 1.0);
        let by_hand = 0.002 + 0.003 + 0.01125 + 0.002 * 0.5f64.sqrt() + 0.01 / 64.0;
        assert!((im - by_hand).abs() < 1e-15, "{im}");
        // Idle: a PM machine keeps its iron loss, the others only windage.
        assert!(
            (Machine::PermanentMagnet.loss_fraction(0.0, 0.25, 1.0) - (0.002 + 0.01 / 64.0)).abs()
                < 1e-15
        );
        assert!((Machine::Induction.loss_fraction(0.0, 0.25, 1.0) - 0.01 / 64.0).abs() < 1e-15);
        assert!(
            (Machine::SeparatelyExcited.loss_fraction(0.0, 0.25, 2.0) - 0.02 / 64.0).abs() < 1e-15
        );
    }

    fn unit(machine: Machine, kw: f64, nm: f64) -> Unit {
        Unit {
            inverter_loss: [0.0; 2],
            machine,
            peak_power_w: kw * 1e3,
            peak_torque_nm: nm,
        }
    }

    #[test]
    fn a_light_load_goes_to_one_machine_and_an_idle_induction_machine_costs_only_windage() {
        // PM rear 200 kW / 400 N·m, induction front 150 kW / 300 N·m, top speed 1500 rad/s.
        let (rear, front) = (
            unit(Machine::PermanentMagnet, 200.0, 400.0),
            unit(Machine::Induction, 150.0, 300.0),
        );
        let (w, t) = (500.0, 40.0);
        let (loss, share) = best_split(&[rear, front], 1500.0, w, t, 1.0);
        // All on the PM rear: its loss at t = 0.1 plus the idle front's windage.
        let s = w / 1500.0;
        let all_rear = rear.loss_w(1500.0, w, t, 1.0) + front.loss_w(1500.0, w, 0.0, 1.0);
        assert!((share - 1.0).abs() < 1e-9, "{share}");
        assert!(
            (loss - all_rear).abs() < 1e-9 * all_rear,
            "{loss} {all_rear}"
        );
        assert!((front.loss_w(1500.0, w, 0.0, 1.0) - 150e3 * 0.01 * s * s * s).abs() < 1e-9);
        // The best split is never worse than any other.
        for i in 0..=20 {
            let first = t * i as f64 / 20.0;
            let other =
                rear.loss_w(1500.0, w, first, 1.0) + front.loss_w(1500.0, w, t - first, 1.0);
            assert!(loss <= other * (1.0 + 1e-12), "{i}: {loss} > {other}");
        }
        // Two equal PM machines share a heavy torque equally (copper ∝ T² is least when split).
        let pm = unit(Machine::PermanentMagnet, 150.0, 300.0);
        let (_, share) = best_split(&[pm, pm], 1500.0, 300.0, 400.0, 1.0);
        assert!((share - 0.5).abs() < 1e-6, "{share}");
    }
}
