//! One step of the battery-electric drive at a candidate end speed: the chain to the motor's
//! shaft (`chassis::kinematics::ChainConstants::chain`, the same as the block's), the exact
//! envelope and grip tests where the chain's division-free ones flag the step, the motor's
//! electrical power, the inverter, the auxiliaries and the battery's terminals, and the most
//! regeneration the pack takes where its charge limit binds.

use super::{Electric, Traction as Machine};
use crate::chassis::kinematics::{friction_brake, ChainConstants};
use crate::chassis::Chassis;
use crate::components::inverter::Inverter;
use crate::powertrain::{Limit, Wheels};
use crate::run::boundary::{search, Probe};
use crate::run::prepared::CycleStep;
use crate::run::search::Candidates;

/// Everything about one step at a candidate end speed.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Step {
    /// The chassis's figures.
    pub w: Wheels,
    pub motor_speed: f64,
    pub motor_torque: f64,
    pub shaft: f64,
    pub electrical: f64,
    pub magnetic: f64,
    pub eta: f64,
    pub dc: f64,
    pub terminal: f64,
    pub aux: f64,
    pub dc_current: f64,
    pub limit: Limit,
    pub regen_limit: Limit,
}

/// What a step of the battery-electric drive works with: the drive, the chassis, the chain's
/// constants, the inverter and the pack's limits over the step.
pub(crate) struct Ctx<'a, M> {
    pub drive: &'a Electric<M>,
    pub ch: &'a Chassis,
    pub chain: &'a ChainConstants<f64>,
    pub inverter: Inverter<'a>,
    /// Largest terminal discharge power for traction over this step, W.
    pub available_traction: f64,
    /// Largest terminal charge power over this step (≤ 0), W.
    pub available_charge: f64,
    /// Largest terminal discharge power over this step, auxiliaries included, W.
    pub discharge_total: f64,
    /// DC machine current at the end of the previous step, A.
    pub dc_current_prev: f64,
    /// Efficiency-map look-up hint.
    pub map_hint: std::cell::Cell<[usize; 2]>,
}

impl<M: Machine> Ctx<'_, M> {
    /// The forces of the step from `v0` to `v` under `s`, and the motor's speed; no torque yet.
    #[inline(always)]
    pub(crate) fn kinematics(&self, s: &CycleStep, v0: f64, v: f64) -> Step {
        let v_mean = 0.5 * (v0 + v);
        let k = self
            .chain
            .body
            .kinematics(v_mean, (v - v0) / s.h, s.sin, s.cos);
        Step {
            w: Wheels::of(v, v_mean, &k),
            motor_speed: k.motor_speed,
            ..Step::default()
        }
    }

    /// The force at the wheels that a motor torque gives: through the driveline's efficiency
    /// one way when driving, the other when regenerating, N.
    #[inline]
    pub(crate) fn wheel_force(&self, torque: f64) -> f64 {
        if torque >= 0.0 {
            torque / self.chain.traction_arm
        } else {
            torque / self.chain.regen_arm
        }
    }

    /// The step from `v0` to `v` under `s`. Traction beyond the limits is flagged, not clipped.
    ///
    /// The chain is the one every path takes ([`ChainConstants::chain`]); where its
    /// division-free tests say the motor's envelope or the tyres' grip may bind, the exact
    /// tests decide.
    #[inline(always)]
    pub(crate) fn evaluate(&self, s: &CycleStep, v0: f64, v: f64) -> Step {
        let h = s.h;
        let v_mean = 0.5 * (v0 + v);
        let c = self.chain.chain(v_mean, (v - v0) / h, s.sin, s.cos);
        let mut out = Step {
            w: Wheels::of(v, v_mean, &c.k),
            motor_speed: c.k.motor_speed,
            motor_torque: c.torque,
            ..Step::default()
        };
        let force = out.w.force;
        if c.bound {
            if self
                .drive
                .motor
                .beyond_envelope(out.motor_speed, out.motor_torque)
            {
                out.limit = Limit::Motor;
            } else if force > self.chain.body.grip_force(s.cos) {
                // More than the driven tyres can carry: they would slip.
                out.limit = Limit::Grip;
            }
        }
        if c.regen_limited {
            out.regen_limit = Limit::Motor;
        }
        self.finish(&mut out, h);
        let charge = self.available_charge;
        if force < 0.0 && out.terminal < charge {
            // The battery cannot take it all: the most regeneration torque it can take, to 10⁻¹²
            // of the torque asked (the margin, the power beyond the limit, is smooth in it).
            out.regen_limit = Limit::Battery;
            let asked = (out.motor_torque, charge - out.terminal);
            let mut probe = out;
            probe.motor_torque = 0.0;
            self.finish(&mut probe, h);
            let fits = |t: &Step| Probe {
                holds: t.terminal >= charge,
                margin: charge - t.terminal,
                value: (),
            };
            let (torque, ()) = if probe.terminal >= charge {
                search(
                    (0.0, charge - probe.terminal, ()),
                    asked,
                    1e-12 * asked.0.abs(),
                    |x| {
                        probe.motor_torque = x;
                        self.finish(&mut probe, h);
                        fits(&probe)
                    },
                )
            } else {
                // Not even with no regeneration: the motor idles.
                (0.0, ())
            };
            out.motor_torque = torque;
            self.finish(&mut out, h);
        }
        if force >= 0.0 && out.limit == Limit::None && out.dc > self.available_traction {
            out.limit = Limit::Battery;
        }
        out
    }

    /// How far step `t` (of trace step `s`) lies beyond the drive train's traction limits, each
    /// as a fraction of the limit, the largest of them: above 0 where one binds, continuous in
    /// the step's end speed (what the search for the highest reachable speed searches on;
    /// whether a limit binds is `evaluate`'s to say).
    fn traction_margin(&self, s: &CycleStep, t: &Step) -> f64 {
        let m = &self.drive.motor;
        let speed = t.motor_speed / m.max_speed() - 1.0;
        let torque = t.motor_torque / m.max_torque(t.motor_speed).max(1e-9) - 1.0;
        let grip = t.w.force / self.chain.body.grip_force(s.cos).max(1e-9) - 1.0;
        let battery = (t.dc - self.available_traction) / self.available_traction.max(1e3);
        speed.max(torque).max(grip).max(battery)
    }

    /// Fills in the powers downstream of the motor torque.
    #[inline(always)]
    pub(crate) fn finish(&self, out: &mut Step, h: f64) {
        out.shaft = out.motor_torque * out.motor_speed;
        if out.w.force < 0.0 {
            // Regenerated share at the wheels; friction takes the rest of the braking power.
            out.w.friction = friction_brake(out.w.wheel, out.shaft, self.chain.regen_efficiency);
        } else {
            out.w.friction = 0.0;
        }
        let mut hint = self.map_hint.get();
        let (p, eta, i, magnetic) = self.drive.motor.electrical(
            out.motor_speed,
            out.motor_torque,
            h,
            self.dc_current_prev,
            &mut hint,
        );
        self.map_hint.set(hint);
        out.electrical = p;
        out.eta = eta;
        out.dc_current = i;
        out.magnetic = magnetic;
        self.supply(out);
    }

    /// Fills in the powers upstream of the motor's electrical power: inverter, auxiliaries and
    /// the battery terminals.
    #[inline(always)]
    pub(crate) fn supply(&self, out: &mut Step) {
        out.dc = self.inverter.dc_side(out.electrical);
        // Auxiliaries are served in full whenever the pack can; a pack at the bottom of its window
        // serves what it has left (regenerated power included), and the rest goes unserved.
        out.aux = self
            .ch
            .aux_power_w
            .min((self.discharge_total - out.dc).max(0.0));
        out.terminal = out.dc + out.aux;
    }
}

impl<M: Machine> Candidates for Ctx<'_, M> {
    type Step = Step;

    #[inline(always)]
    fn evaluate(&self, s: &CycleStep, v0: f64, v: f64) -> Step {
        Ctx::evaluate(self, s, v0, v)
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
        self.traction_margin(s, t)
    }

    fn idle(&self, t: &mut Step, h: f64) {
        t.motor_torque = 0.0;
        self.finish(t, h);
    }
}

/// A DC machine's efficiency as the ratio of shaft and electrical power, whichever way the power
/// flows (≤ 1), 0 when idle.
#[inline]
pub(crate) fn power_ratio(shaft: f64, electrical: f64) -> f64 {
    if electrical.abs() > 0.0 {
        let r = (shaft / electrical).abs();
        r.min(1.0 / r)
    } else {
        0.0
    }
}
