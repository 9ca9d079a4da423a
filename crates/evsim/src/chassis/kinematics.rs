//! A step's chain from the road to the driven shaft (the final drive's input), written once over
//! a [`Lane`] type: the road-load forces, inertia, the final drive's speeds and arms, the
//! regeneration blend, the tyres' grip and the torque the powertrain is asked for within its
//! envelope. A powertrain's single step (any speed) takes it with `f64`; the battery-electric
//! drive's block takes [`ChainConstants::chain`] four consecutive steps to a vector where the
//! CPU has AVX2 (else a step at a time).

use super::road::{Driveline, RegenBlend, RoadCoefficients};
use super::{Chassis, G};
use crate::components::map_motor::Envelope;
use crate::lane::{Lane, Mask, Wide};

/// The road-load forces at one instant, N, a value per lane.
#[derive(Debug, Clone, Copy)]
pub(crate) struct RoadForces<L> {
    pub aero: L,
    pub rolling: L,
    pub grade: L,
}

impl<L: Lane> RoadCoefficients<L> {
    /// Lane `l`'s coefficients from `c[l]`.
    #[inline(always)]
    pub(crate) fn of<const N: usize>(p: L::Proof, c: [&RoadCoefficients; N]) -> Self
    where
        L: Wide<N>,
    {
        RoadCoefficients {
            aero: L::each(p, |l| c[l].aero),
            a_n: L::each(p, |l| c[l].a_n),
            b_n_per_mps: L::each(p, |l| c[l].b_n_per_mps),
            per_cos: L::each(p, |l| c[l].per_cos),
            physical: L::mask_each(p, |l| c[l].physical),
            weight: L::each(p, |l| c[l].weight),
        }
    }

    /// The forces at speed `v` (m/s, ≥ 0) on a slope with `sin θ`, `cos θ`: both rolling forces
    /// worked out and one kept, a select rather than a branch.
    #[inline(always)]
    pub(crate) fn forces(&self, v: L, sin: L, cos: L) -> RoadForces<L> {
        let coastdown = self.a_n + self.b_n_per_mps * v;
        let physical = self.per_cos * cos;
        RoadForces {
            aero: self.aero * v * v,
            rolling: L::select(self.physical, physical, coastdown),
            grade: self.weight * sin,
        }
    }

    /// [`RoadCoefficients::forces`] over a step at mean speed `v`, none where the vehicle stands
    /// still over the whole step (the brakes hold it).
    #[inline(always)]
    pub(crate) fn forces_moving(&self, v: L, sin: L, cos: L) -> RoadForces<L> {
        let f = self.forces(v, sin, cos);
        let (zero, moving) = (v.like(0.0), v.gt(v.like(0.0)));
        RoadForces {
            aero: L::select(moving, f.aero, zero),
            rolling: L::select(moving, f.rolling, zero),
            grade: L::select(moving, f.grade, zero),
        }
    }
}

/// The motor's speed for road speed `v` through a wheel of radius `r` and a gear of ratio
/// `gear`, rad/s.
#[inline(always)]
pub(crate) fn motor_speed<L: Lane>(v: L, r: L, gear: L) -> L {
    v / r * gear
}

/// The fraction of the braking force asked of the motor at speed `v` (see [`RegenBlend`]):
/// nothing at or below its zero speed, all of `max` at or above its full speed, a ramp between,
/// worked out only where some lane that `brakes` is on it.
#[inline(always)]
pub(crate) fn regen_fraction<L: Lane>(
    max: L,
    zero_speed: L,
    full_speed: L,
    v: L,
    brakes: L::Mask,
) -> L {
    let zero = v.like(0.0);
    let (low, high) = (v.le(zero_speed), v.ge(full_speed));
    let ramp = if (!(low | high) & brakes).any() {
        max * (v - zero_speed) / (full_speed - zero_speed)
    } else {
        zero
    };
    L::select(low, zero, L::select(high, max, ramp))
}

/// The friction brakes' share of braking power `wheel` at the wheels (W, ≤ 0) where the motor
/// takes shaft power `shaft` through a driveline of efficiency `regen_efficiency` when
/// regenerating.
#[inline(always)]
pub(crate) fn friction_brake<L: Lane>(wheel: L, shaft: L, regen_efficiency: L) -> L {
    wheel - shaft / regen_efficiency
}

/// What a step's kinematics need of a vehicle (any motor), a value per lane.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Body<L: Lane> {
    pub road: RoadCoefficients<L>,
    pub inertial_mass_kg: L,
    pub wheel_radius_m: L,
    pub gear_ratio: L,
    /// The regeneration blend's fraction and speeds (see [`RegenBlend`]).
    pub regen_max: L,
    pub regen_zero_mps: L,
    pub regen_full_mps: L,
    /// The most tractive force the driven tyres carry on the level, N (see [`Body::grip_force`]).
    pub grip_n: L,
}

/// A step's forces at mean speed `v_mean` and acceleration `accel`, with the motor's speed.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Kinematics<L> {
    pub aero: L,
    pub rolling: L,
    pub grade: L,
    /// The inertial force, N.
    pub inertia: L,
    /// The tractive force, N, and the wheel power, W.
    pub force: L,
    pub wheel: L,
    /// The motor's speed, rad/s.
    pub motor_speed: L,
}

impl Body<f64> {
    /// What the kinematics need of chassis `ch`.
    pub(crate) fn new(ch: &Chassis) -> Self {
        Body {
            road: ch.road_load.coefficients(ch.mass_kg),
            inertial_mass_kg: ch.inertial_mass_kg,
            wheel_radius_m: ch.driveline.wheel_radius_m,
            gear_ratio: ch.driveline.gear_ratio,
            regen_max: ch.regen.max_fraction,
            regen_zero_mps: ch.regen.zero_speed_mps,
            regen_full_mps: ch.regen.full_speed_mps,
            grip_n: ch.grip * ch.mass_kg * G,
        }
    }
}

impl<L: Lane> Body<L> {
    /// Lane `l`'s from `b[l]`.
    #[inline(always)]
    pub(crate) fn of<const N: usize>(p: L::Proof, b: [&Body<f64>; N]) -> Self
    where
        L: Wide<N>,
    {
        Body {
            road: RoadCoefficients::of(p, b.map(|b| &b.road)),
            inertial_mass_kg: L::each(p, |l| b[l].inertial_mass_kg),
            wheel_radius_m: L::each(p, |l| b[l].wheel_radius_m),
            gear_ratio: L::each(p, |l| b[l].gear_ratio),
            regen_max: L::each(p, |l| b[l].regen_max),
            regen_zero_mps: L::each(p, |l| b[l].regen_zero_mps),
            regen_full_mps: L::each(p, |l| b[l].regen_full_mps),
            grip_n: L::each(p, |l| b[l].grip_n),
        }
    }

    /// The most tractive force the driven tyres carry on a slope with `cos θ` before they slip:
    /// the friction coefficient times the weight on the driven wheels normal to the road, N.
    #[inline(always)]
    pub(crate) fn grip_force(&self, cos: L) -> L {
        self.grip_n * cos
    }

    /// The step at mean speed `vm` and acceleration `accel` on a slope with `sin θ`, `cos θ`:
    /// `m_eff·a` plus road load, the force times the mean speed at the wheels.
    #[inline(always)]
    pub(crate) fn kinematics(&self, vm: L, accel: L, sin: L, cos: L) -> Kinematics<L> {
        let f = self.road.forces_moving(vm, sin, cos);
        let inertia = self.inertial_mass_kg * accel;
        let force = inertia + f.aero + f.rolling + f.grade;
        Kinematics {
            aero: f.aero,
            rolling: f.rolling,
            grade: f.grade,
            inertia,
            force,
            wheel: force * vm,
            motor_speed: motor_speed(vm, self.wheel_radius_m, self.gear_ratio),
        }
    }

    /// The fraction of the braking force asked of the motor at speed `v`, worked out where a
    /// lane `brakes`.
    #[inline(always)]
    pub(crate) fn regen_fraction(&self, v: L, brakes: L::Mask) -> L {
        regen_fraction(
            self.regen_max,
            self.regen_zero_mps,
            self.regen_full_mps,
            v,
            brakes,
        )
    }
}

/// What a step's chain needs of a vehicle: its chassis and the envelope of the torque its
/// powertrain gives the driven shaft, a value per lane.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ChainConstants<L: Lane> {
    pub body: Body<L>,
    pub motor: Envelope<L>,
    /// Motor torque per newton at the wheels while driving and while regenerating, m (see
    /// [`Driveline::traction_arm`]).
    pub traction_arm: L,
    pub regen_arm: L,
    pub regen_efficiency: L,
}

/// A step's chain along the trace with the battery's limits open, up to the motor's shaft, a
/// value per lane.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Chain<L: Lane> {
    pub k: Kinematics<L>,
    pub torque: L,
    /// Friction-brake power at the wheels, W (≤ 0).
    pub friction: L,
    /// Whether the motor's regeneration envelope bound.
    pub regen_limited: L::Mask,
    /// Whether the motor's envelope or the tyres' grip binds (or may: see
    /// [`Envelope::may_be_beyond`]) while driving.
    pub bound: L::Mask,
}

impl ChainConstants<f64> {
    /// What the chain needs of chassis `ch` driven within `envelope` (the powertrain's, at the
    /// final drive's input).
    pub(crate) fn new(ch: &Chassis, envelope: Envelope<f64>) -> Self {
        ChainConstants {
            body: Body::new(ch),
            motor: envelope,
            traction_arm: ch.driveline.traction_arm(),
            regen_arm: ch.driveline.regen_arm(),
            regen_efficiency: ch.driveline.regen_efficiency,
        }
    }
}

impl<L: Lane> ChainConstants<L> {
    /// Lane `l`'s from `k[l]`.
    #[inline(always)]
    pub(crate) fn of<const N: usize>(p: L::Proof, k: [&ChainConstants<f64>; N]) -> Self
    where
        L: Wide<N>,
    {
        ChainConstants {
            body: Body::of(p, k.map(|k| &k.body)),
            motor: Envelope::of(p, k.map(|k| &k.motor)),
            traction_arm: L::each(p, |l| k[l].traction_arm),
            regen_arm: L::each(p, |l| k[l].regen_arm),
            regen_efficiency: L::each(p, |l| k[l].regen_efficiency),
        }
    }

    /// The step at mean speed `vm` and acceleration `accel` on a slope with `sin θ`, `cos θ`,
    /// as `Ctx::evaluate` works it out along the trace with the battery's limits open.
    ///
    /// Driving, the torque the force needs, and whether the motor or the tyres can give it,
    /// tested without the envelope's division ([`Envelope::may_be_beyond`], a superset of the
    /// exact test: a step flagged goes through `Runner::step`, which gives it its bits whether
    /// or not the limit binds). Braking, the motor's share of the force within its
    /// regeneration envelope, whose cap is worked out only where it may bind, and the friction
    /// brake's share; what only braking lanes use is worked out only where some lane brakes.
    #[inline(always)]
    pub(crate) fn chain(&self, vm: L, accel: L, sin: L, cos: L) -> Chain<L> {
        let zero = vm.like(0.0);
        let k = self.body.kinematics(vm, accel, sin, cos);
        let (force, w) = (k.force, k.motor_speed);
        let driving = force.ge(zero);
        let traction = force * self.traction_arm;
        // `envelope`'s speed floor.
        let floor = w.abs().max(vm.like(1e-9));
        let binds =
            self.motor.may_be_beyond(w, floor, traction) | force.gt(self.body.grip_force(cos));
        let mut chain = Chain {
            k,
            torque: traction,
            friction: zero,
            regen_limited: zero.lt(zero),
            bound: driving & binds,
        };
        if driving.all() {
            return chain;
        }
        let ask = self.body.regen_fraction(vm, !driving) * force * self.regen_arm;
        let regen = if (self.motor.regen_within(w, floor, ask) | driving).all() {
            ask
        } else {
            let cap = self.motor.regen_cap(w);
            chain.regen_limited = !driving & ask.lt(-cap);
            ask.max(-cap)
        };
        chain.torque = L::select(driving, traction, regen);
        let friction = friction_brake(k.wheel, regen * w, self.regen_efficiency);
        chain.friction = L::select(driving, zero, friction);
        chain
    }
}

impl Driveline {
    /// Motor torque per newton at the wheels while driving, `r/(G·η)`, m.
    #[inline(always)]
    pub(crate) fn traction_arm(&self) -> f64 {
        self.wheel_radius_m / (self.gear_ratio * self.efficiency)
    }

    /// Motor torque per newton at the wheels while regenerating, `r·η/G`, m.
    #[inline(always)]
    pub(crate) fn regen_arm(&self) -> f64 {
        self.wheel_radius_m * self.regen_efficiency / self.gear_ratio
    }
}

impl RegenBlend {
    /// Fraction of the braking force asked of the motor at speed `v`.
    #[inline]
    pub fn fraction(&self, v: f64) -> f64 {
        regen_fraction(
            self.max_fraction,
            self.zero_speed_mps,
            self.full_speed_mps,
            v,
            true,
        )
    }
}

/// What a step is of the chassis: the end speed, the forces and the powers at the wheels, as
/// every kind's step holds them.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Wheels {
    /// End speed, m/s, and the mean speed over the step.
    pub v: f64,
    pub v_mean: f64,
    /// Road-load forces and the inertial force, N.
    pub aero: f64,
    pub rolling: f64,
    pub grade: f64,
    pub inertia: f64,
    /// Tractive force, N, and wheel power, W.
    pub force: f64,
    pub wheel: f64,
    /// Friction-brake power at the wheels, W (≤ 0).
    pub friction: f64,
}

impl Wheels {
    /// The wheels of the step to end speed `v` at mean speed `v_mean`, from kinematics `k`.
    #[inline(always)]
    pub(crate) fn of(v: f64, v_mean: f64, k: &Kinematics<f64>) -> Self {
        Wheels {
            v,
            v_mean,
            aero: k.aero,
            rolling: k.rolling,
            grade: k.grade,
            inertia: k.inertia,
            force: k.force,
            wheel: k.wheel,
            friction: 0.0,
        }
    }
}
