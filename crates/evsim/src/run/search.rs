//! The searches every powertrain's step shares, where it cannot take the step the trace or the
//! driver asks for: the highest end speed its limits reach, and coasting (no tractive or
//! braking force), each over a powertrain's own [`Candidates`].

use super::boundary::{search, Probe};
use super::core::Limit;
use super::prepared::CycleStep;
use crate::chassis::kinematics::Wheels;

/// A powertrain's step at any candidate end speed, with what the searches need of it.
pub(crate) trait Candidates {
    /// The step's figures.
    type Step: Copy;

    /// The step from `v0` to `v` under `s`; traction beyond the limits is flagged, not clipped.
    fn evaluate(&self, s: &CycleStep, v0: f64, v: f64) -> Self::Step;

    /// Its chassis figures.
    fn wheels(t: &Self::Step) -> &Wheels;

    /// [`Candidates::wheels`], to change.
    fn wheels_mut(t: &mut Self::Step) -> &mut Wheels;

    /// The limit that binds, if one does.
    fn limit(t: &Self::Step) -> Limit;

    /// Marks the step as within every limit.
    fn unlimit(t: &mut Self::Step);

    /// How far the step lies beyond the traction limits (above 0 where one binds, continuous
    /// in the end speed).
    fn margin(&self, s: &CycleStep, t: &Self::Step) -> f64;

    /// The step with the powertrain giving no torque, its wheels' figures as they are (what it
    /// draws all the same: the auxiliaries).
    fn idle(&self, t: &mut Self::Step, h: f64);
}

/// The highest end speed in `[0, s.v]` the drive train can reach from `v0`, to 10⁻⁹ of the
/// speed (see [`boundary`](super::boundary)), where `s.v` is beyond its limits (`beyond` is
/// the step to it).
pub(crate) fn highest_reachable<C: Candidates>(
    c: &C,
    s: &CycleStep,
    v0: f64,
    beyond: &C::Step,
) -> C::Step {
    let stop = c.evaluate(s, v0, 0.0);
    if C::limit(&stop) != Limit::None {
        // Not even slowing to a stop within the step is possible under the limits (the battery
        // is empty, say): no traction at all, the vehicle coasts.
        return coast(c, s, v0);
    }
    let probe = |v: f64| {
        let t = c.evaluate(s, v0, v);
        Probe {
            holds: C::limit(&t) == Limit::None,
            margin: c.margin(s, &t),
            value: t,
        }
    };
    let holds = (0.0, c.margin(s, &stop), stop);
    let fails = (s.v, c.margin(s, beyond));
    search(holds, fails, 1e-9 * s.v.max(1.0), probe).1
}

/// The step with no tractive force: the end speed at which road load alone balances the
/// deceleration. If road load would stop the vehicle within the step, it ends at rest and the
/// road-load terms are scaled to the kinetic energy actually given up, so the books still close.
#[cold]
pub(crate) fn coast<C: Candidates>(c: &C, s: &CycleStep, v0: f64) -> C::Step {
    let at_rest = c.evaluate(s, v0, 0.0);
    if C::wheels(&at_rest).force > 0.0 {
        let mut t = at_rest;
        let w = C::wheels_mut(&mut t);
        let road = w.aero + w.rolling + w.grade;
        let k = if road > 0.0 { -w.inertia / road } else { 0.0 };
        w.aero *= k;
        w.rolling *= k;
        w.grade *= k;
        w.force = 0.0;
        w.wheel = 0.0;
        C::unlimit(&mut t);
        c.idle(&mut t, s.h);
        return t;
    }
    // F(v) rises with v: the speed at which F = 0, from below (F ≤ 0: no traction), to 10⁻¹⁴
    // of the speed.
    let hi = v0.max(s.v);
    let fast = c.evaluate(s, v0, hi);
    if C::wheels(&fast).force <= 0.0 {
        // Road load and the slope slow the vehicle even at the higher of the two speeds.
        let mut t = fast;
        C::unlimit(&mut t);
        return t;
    }
    let probe = |v: f64| {
        let t = c.evaluate(s, v0, v);
        let force = C::wheels(&t).force;
        Probe {
            holds: force <= 0.0,
            margin: force,
            value: t,
        }
    };
    let tol = 1e-14 * hi.max(1.0);
    let at_rest_force = C::wheels(&at_rest).force;
    let (_, mut best) = search(
        (0.0, at_rest_force, at_rest),
        (hi, C::wheels(&fast).force),
        tol,
        probe,
    );
    C::unlimit(&mut best);
    best
}

/// A step of a kind whose only limits are traction's: toward `ask` (coasting where `None`),
/// or, where a limit binds, the highest end speed reachable under it, counted in `limits`.
/// Returns the step and whether it delivered what was asked.
pub(crate) fn toward<C: Candidates>(
    c: &C,
    limits: &mut crate::results::vehicle::LimitCounts,
    s: &CycleStep,
    v0: f64,
    ask: Option<f64>,
) -> (C::Step, bool) {
    let Some(ask) = ask else {
        return (coast(c, s, v0), true);
    };
    let step = c.evaluate(s, v0, ask);
    match C::limit(&step) {
        Limit::None => return (step, true),
        Limit::Grip => limits.grip += 1,
        Limit::Motor => limits.motor += 1,
        Limit::Battery => limits.battery += 1,
    }
    (
        highest_reachable(c, &CycleStep { v: ask, ..*s }, v0, &step),
        false,
    )
}
