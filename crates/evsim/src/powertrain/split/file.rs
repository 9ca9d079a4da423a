//! The power split's own file section, `[planetary]`: the gear set and MG2's reduction. Its
//! engine and fuel are the conventional drive's sections, its MG2 the electric drive's
//! `[motor]`, its MG1 a `[generator]` of the same keys, its inverter and pack the electric
//! drive's, its energy management the parallel hybrid's `[hybrid]` (ECMS).

use super::Planetary;
use crate::error::{require_positive, Result};
use crate::keys::schema::section;

section! {
    /// `[planetary]`: a power split's gear set.
    #[derive(Debug, Clone, PartialEq)]
    pub(crate) struct PlanetaryFile, defaults PlanetaryFileDefaults {
        sun_teeth: f64 => (required) ["", "> 0", Some((20.0, 50.0)), "the sun gear's teeth (the generator, MG1, turns with the sun)", Commented("30")];
        ring_teeth: f64 => (required) ["", "> 0", Some((50.0, 100.0)), "the ring gear's teeth (the ring drives the final drive; the engine turns the carrier)", Commented("78")];
        motor_ratio: f64 => (default 1.0) ["", "> 0", Some((1.0, 5.0)), "MG2's speed over the ring's (its reduction gear)", Commented("2.636")];
    }
}

impl PlanetaryFile {
    /// The gear set, checked.
    pub(crate) fn build(&self, o: &str) -> Result<Planetary> {
        require_positive(o, "planetary.sun_teeth", self.sun_teeth)?;
        require_positive(o, "planetary.ring_teeth", self.ring_teeth)?;
        require_positive(o, "planetary.motor_ratio", self.motor_ratio)?;
        Ok(Planetary {
            ring_over_sun: self.ring_teeth / self.sun_teeth,
            motor_ratio: self.motor_ratio,
        })
    }
}
