//! One step of a two-machine hybrid at a candidate end speed: the chassis's chain to the
//! ring (the final drive's input), ECMS over the engine off, the engine at power levels on its
//! operating line and, a series-parallel's clutch closed, at torque levels, and the limits the
//! searches need.

use super::{Point, TwoMotor};
use crate::chassis::kinematics::{friction_brake, ChainConstants};
use crate::powertrain::parallel::control::{Costing, ECMS_LEVELS};
use crate::powertrain::parallel::{Mode, PackRoom};
use crate::powertrain::{Limit, Wheels};
use crate::run::prepared::CycleStep;
use crate::run::search::Candidates;

/// A step at a candidate end speed.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Step {
    pub(crate) w: Wheels,
    pub(crate) p: Point,
    limit: Limit,
    over: f64,
}

/// A drive whose step picks one operating point at the ring (the final drive's input): the
/// two-machine hybrids and the fuel-cell car, which share this step's search and limits.
pub(crate) trait Picks: Sized {
    /// The point of least cost at road speed `v` with the ring at `w_r` asking `t_r`.
    fn choose(&self, ctx: &Ctx<'_, Self>, v: f64, w_r: f64, t_r: f64) -> Point;
    /// The most torque the traction machine gives the ring at its speed `w_m`, N·m.
    fn motor_ring_torque(&self, w_m: f64) -> f64;
    /// The loss between the generator's (or a stack's converter's) shaft or source and its
    /// electrical power at `p`, W.
    fn generator_loss(&self, p: &Point) -> f64 {
        p.generator_electrical - p.generator_torque * p.generator_speed
    }
}

/// What a step works with.
pub(crate) struct Ctx<'a, D> {
    pub(crate) drive: &'a D,
    pub(crate) chain: &'a ChainConstants<f64>,
    pub(crate) was_on: bool,
    pub(crate) cold: f64,
    pub(crate) room: PackRoom,
    pub(crate) costing: Costing,
    /// The most torque the engine gives the ring (at its peak torque), N·m.
    pub(crate) engine_ring: f64,
}

impl<D> Ctx<'_, D> {
    /// Keeps `p` (the engine or stack on where `on`) in `best` where it delivers at less cost;
    /// a point that drives electrically while the engine is held on is not a candidate.
    pub(crate) fn take(&self, best: &mut Option<Point>, p: Option<Point>, on: bool) {
        if let Some(mut p) = p.filter(|p| !(self.costing.held && p.mode == Mode::Electric)) {
            p.cost = self.costing.cost(p.engine.fuel, p.dc, on && !self.was_on);
            if !p.beyond && p.cost.is_finite() && best.is_none_or(|b| p.cost < b.cost) {
                *best = Some(p);
            }
        }
    }
}

impl TwoMotor {
    /// Each point a controller may choose at road speed `v` with the ring at `w_r` asking
    /// `t_r`, given to `f` with whether the engine runs: the engine off, and, driving, the
    /// engine at `levels` power levels on its operating line and, a series-parallel's clutch
    /// closed where the road speed allows, alone and at `levels` torque levels. The engine's
    /// friction is `cold` times a warm one's; the pack's room is `room`.
    pub(crate) fn candidates(
        &self,
        (cold, room): (f64, PackRoom),
        (v, w_r, t_r): (f64, f64, f64),
        levels: usize,
        f: &mut impl FnMut(Option<Point>, bool),
    ) {
        let e = &self.engine;
        f(self.point((w_r, t_r), None, false, cold, room), false);
        if t_r <= 0.0 {
            return;
        }
        // The engine on its operating line at each power level, its speed held where the
        // generator can turn.
        let (lo, hi) = self
            .coupling
            .engine_speeds(w_r, self.generator.max_speed_rad_s);
        let (lo, hi) = (lo.max(e.idle_speed), hi.min(e.max_speed));
        let p_most = self.line.x().last().copied().unwrap_or(0.0);
        for i in 1..=levels {
            let p = p_most * i as f64 / levels as f64;
            let w_e = self.line.eval(p).clamp(lo, hi.max(lo));
            let most = e.max_torque(w_e);
            let t_e = (p / w_e).min(most);
            let at = (Some((w_e, t_e)), false);
            f(self.point_knowing((w_r, t_r), at, most, cold, room), true);
        }
        if let Some(l) = self.coupling.lockup().filter(|l| v >= l.min_speed) {
            // The clutch closed: the engine alone, and at torque levels with MG2 making up the
            // difference.
            let w_e = l.ratio * w_r;
            let most = e.max_torque(w_e);
            let alone = std::iter::once(t_r / l.ratio);
            let torques = (1..=levels).map(|i| most * i as f64 / levels as f64);
            for t_e in alone.chain(torques) {
                let at = (Some((w_e, t_e)), true);
                f(self.point_knowing((w_r, t_r), at, most, cold, room), true);
            }
        }
    }
}

impl Picks for TwoMotor {
    /// The candidate of least cost ([`TwoMotor::candidates`] at ECMS's levels); the engine
    /// off's point where none delivers.
    fn choose(&self, ctx: &Ctx<'_, Self>, v: f64, w_r: f64, t_r: f64) -> Point {
        let mut best: Option<Point> = None;
        let mut off: Option<Point> = None;
        let mut take = |p: Option<Point>, on: bool| {
            if !on {
                off = p;
            }
            ctx.take(&mut best, p, on)
        };
        self.candidates((ctx.cold, ctx.room), (v, w_r, t_r), ECMS_LEVELS, &mut take);
        best.or(off).unwrap_or(Point {
            beyond: true,
            ..Point::default()
        })
    }

    fn motor_ring_torque(&self, w_m: f64) -> f64 {
        self.motor.max_torque(w_m) * self.coupling.motor_ratio()
    }
}

impl<D: Picks> Ctx<'_, D> {
    fn step(&self, mut w: Wheels, p: Point, grip: Option<f64>) -> Step {
        w.friction = if w.force < 0.0 {
            friction_brake(w.wheel, p.shaft, self.chain.regen_efficiency)
        } else {
            0.0
        };
        let capacity = self.engine_ring + self.drive.motor_ring_torque(p.motor_speed);
        let over = if capacity > 0.0 {
            p.ring_torque / capacity - 1.0
        } else {
            1.0
        };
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

impl<D: Picks> Candidates for Ctx<'_, D> {
    type Step = Step;

    fn evaluate(&self, s: &CycleStep, v0: f64, v: f64) -> Step {
        let v_mean = 0.5 * (v0 + v);
        let c = self.chain.chain(v_mean, (v - v0) / s.h, s.sin, s.cos);
        let w = Wheels::of(v, v_mean, &c.k);
        let p = self
            .drive
            .choose(self, v_mean, c.k.motor_speed.max(0.0), c.torque);
        let grip = c.bound.then(|| self.chain.body.grip_force(s.cos));
        let mut step = self.step(w, p, grip);
        // Beyond every point: the search's margin is the ring's torque over its most.
        if p.beyond {
            step.over = step.over.max(1e-9);
        }
        step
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
        *t = self.step(t.w, Point::default(), None);
    }
}
