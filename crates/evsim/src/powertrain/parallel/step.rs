//! One step of the parallel hybrid at a candidate end speed: the chassis's chain to the
//! gearbox's output, the controller's engine decision (rule-based) or its candidates (ECMS),
//! each gear's splits and their costs, the split of least cost with the gearbox's hysteresis,
//! and the limits the searches need.

use super::control::{Costing, Strategy, ECMS_LEVELS};
use super::{Mode, PackRoom, Parallel, Split};
use crate::chassis::kinematics::{friction_brake, ChainConstants};
use crate::powertrain::{Limit, Wheels};
use crate::run::prepared::CycleStep;
use crate::run::search::Candidates;

/// A step at a candidate end speed.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Step {
    pub(super) w: Wheels,
    pub(super) p: Split,
    limit: Limit,
    over: f64,
}

/// What a step works with.
pub(super) struct Ctx<'a> {
    pub(super) drive: &'a Parallel,
    pub(super) chain: &'a ChainConstants<f64>,
    pub(super) present: usize,
    pub(super) was_on: bool,
    pub(super) soc: f64,
    pub(super) cold: f64,
    pub(super) room: PackRoom,
    /// The cost's terms over the step.
    pub(super) costing: Costing,
}

impl Ctx<'_> {
    /// The split's cost: fuel power, a start's where the engine was off, and the equivalence
    /// factor times the pack's source power for its terminal power (infinite beyond the most
    /// the circuit gives).
    fn cost(&self, mut s: Split) -> Split {
        let starts = s.mode == Mode::Engine && !self.was_on;
        s.cost = if self.costing.held && s.mode == Mode::Electric {
            f64::INFINITY
        } else {
            self.costing.cost(s.engine.fuel, s.dc, starts)
        };
        s
    }

    /// Gear `g`'s splits as the controller sees them, each given to `f`: the rule-based
    /// controller's one (the engine off, or on at the input's torque and the band's charge);
    /// ECMS's engine off (driving or braking) and, driving, on at each of its torque levels.
    fn splits(&self, g: usize, (w_out, t_out): (f64, f64), on: bool, f: &mut impl FnMut(Split)) {
        let d = self.drive;
        let gb = &d.engine.gearbox;
        let w_in = w_out * gb.ratios[g];
        let idle = d.engine.engine.idle_speed;
        let lugs = g > 0 && w_in.max(idle) < gb.min_speed;
        let at = (w_out, t_out);
        let most = d.engine.engine.max_torque(w_in.max(idle));
        let mut take = |engine: Option<f64>| {
            if let Some(s) = d.split_knowing(g, at, engine, Some(most), self.cold, self.room) {
                f(self.cost(s));
            }
        };
        match d.control.strategy {
            Strategy::RuleBased => {
                if !on {
                    take(None);
                } else if !lugs {
                    let t_in = gb.input_torque(g, t_out);
                    let charge = d.control.charge_w(self.soc);
                    take(Some(d.torque_to_charge(w_in, t_in, charge)));
                }
            }
            Strategy::Ecms => {
                take(None);
                if t_out > 0.0 && !lugs {
                    for k in 0..=ECMS_LEVELS {
                        take(Some(most * k as f64 / ECMS_LEVELS as f64));
                    }
                }
            }
        }
    }

    /// The split of least cost over the gears from the present one, with the gearbox's
    /// hysteresis on the present gear's; the lowest gear's first split where none delivers.
    fn choose(&self, on: bool, at: (f64, f64)) -> Option<Split> {
        let gb = &self.drive.engine.gearbox;
        let mut best: Option<Split> = None;
        let mut present: Option<Split> = None;
        let mut fallback: Option<Split> = None;
        for g in gb.gears() {
            self.splits(g, at, on, &mut |s| {
                if fallback.is_none() {
                    fallback = Some(s);
                }
                if s.beyond || !s.cost.is_finite() {
                    return;
                }
                if g == self.present && present.is_none_or(|p| s.cost < p.cost) {
                    present = Some(s);
                }
                if best.is_none_or(|b| s.cost < b.cost) {
                    best = Some(s);
                }
            });
        }
        match (best, present) {
            (Some(b), Some(p)) => {
                let band = gb.hysteresis * b.cost.abs().max((at.0 * at.1).abs()).max(1e3);
                Some(if p.cost <= b.cost + band { p } else { b })
            }
            (Some(b), None) => Some(b),
            (None, _) => fallback,
        }
    }

    /// The step of split `p` under wheels `w` (`grip`: the driven tyres' most force, where it
    /// may bind).
    fn step(&self, mut w: Wheels, p: Split, grip: Option<f64>) -> Step {
        w.friction = if w.force < 0.0 {
            friction_brake(w.wheel, p.shaft, self.chain.regen_efficiency)
        } else {
            0.0
        };
        let d = self.drive;
        let w_in = p.motor_speed;
        let mut capacity = d.motor.max_torque(w_in);
        if p.mode == Mode::Engine {
            capacity += d.engine.engine.max_torque(p.engine_speed);
        }
        let over = if capacity > 0.0 {
            p.input_torque / capacity - 1.0
        } else {
            1.0
        }
        .max((p.dc - self.room.discharge) / self.room.discharge.max(1.0));
        let limit = if p.beyond && w.force > 0.0 {
            Limit::Motor
        } else if grip.is_some_and(|g| w.force > g) {
            Limit::Grip
        } else {
            Limit::None
        };
        Step { w, p, limit, over }
    }
}

impl Candidates for Ctx<'_> {
    type Step = Step;

    fn evaluate(&self, s: &CycleStep, v0: f64, v: f64) -> Step {
        let v_mean = 0.5 * (v0 + v);
        let c = self.chain.chain(v_mean, (v - v0) / s.h, s.sin, s.cos);
        let w = Wheels::of(v, v_mean, &c.k);
        let at = (c.k.motor_speed.max(0.0), c.torque);
        let control = &self.drive.control;
        let p_out = at.0 * at.1;
        let held = self.costing.held && p_out > 0.0;
        let on = held || control.engine_on(self.was_on, v_mean, p_out, self.soc);
        // The rule-based controller's machine alone where it can, the engine where it cannot.
        let split = match self.choose(on, at) {
            Some(p) if !on && p.beyond && at.1 > 0.0 => self.choose(true, at).or(Some(p)),
            other => other,
        };
        let p = split.unwrap_or_default();
        let grip = c.bound.then(|| self.chain.body.grip_force(s.cos));
        self.step(w, p, grip)
    }

    fn wheels(t: &Step) -> &Wheels {
        &t.w
    }

    fn wheels_mut(t: &mut Step) -> &mut Wheels {
        &mut t.w
    }

    fn limit(t: &Step) -> Limit {
        t.limit
    }

    fn unlimit(t: &mut Step) {
        t.limit = Limit::None;
    }

    fn margin(&self, s: &CycleStep, t: &Step) -> f64 {
        let grip = t.w.force / self.chain.body.grip_force(s.cos).max(1e-9) - 1.0;
        grip.max(t.over)
    }

    fn idle(&self, t: &mut Step, _h: f64) {
        let p = Split {
            gear: t.p.gear,
            ..Split::default()
        };
        *t = self.step(t.w, p, None);
    }
}
