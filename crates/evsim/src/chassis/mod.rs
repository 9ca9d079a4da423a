//! The chassis: body and test mass, road load, wheels and final drive, tyre grip, the braking
//! blend between the powertrain and the friction brakes, and the auxiliaries' load. It turns a
//! cycle's step into what the wheels ask of the powertrain (`kinematics`) and books road load,
//! inertia, grade, the final drive's loss and the friction brakes; the powertrain does the rest
//! (see `crate::powertrain`).

pub(crate) mod kinematics;
pub mod road;

pub use road::{Driveline, Forces, RegenBlend, RoadLoad, G};

/// A validated chassis.
#[derive(Debug, Clone, PartialEq)]
pub struct Chassis {
    /// Test mass, kg.
    pub mass_kg: f64,
    /// Mass for acceleration: test mass plus rotating inertia reflected to the wheels (the
    /// powertrain's included), kg.
    pub inertial_mass_kg: f64,
    /// Tyre friction coefficient × the share of the weight on driven wheels: the most tractive
    /// force per newton of weight normal to the road before the driven wheels slip.
    pub grip: f64,
    /// Road load.
    pub road_load: RoadLoad,
    /// The final drive and wheels.
    pub driveline: Driveline,
    /// How braking is shared between the powertrain and the friction brakes.
    pub regen: RegenBlend,
    /// Constant load while the car is on: the auxiliaries and the drive's standby draw, W.
    pub aux_power_w: f64,
    /// The speed the car's controller holds it to, m/s (infinite: no limiter). Forward runs
    /// and the performance tests honour it; a backward run follows its trace.
    pub top_speed_mps: f64,
}
