//! The two-machine hybrids' own file sections: `[planetary]` (a power split's gear set and
//! MG2's reduction) and `[series]` (a series or series-parallel's ratios and clutch). Their
//! engine and fuel are the conventional drive's sections, MG2 the electric drive's `[motor]`,
//! MG1 a `[generator]` of the same keys, the inverter and pack the electric drive's, the
//! energy management the parallel hybrid's `[hybrid]` (ECMS).

use super::{Lockup, Planetary, Series};
use crate::error::{require_non_negative, require_positive, Result};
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

section! {
    /// `[series]`: a series or series-parallel hybrid's coupling.
    #[derive(Debug, Clone, PartialEq)]
    pub(crate) struct SeriesFile, defaults SeriesFileDefaults {
        generator_ratio: f64 => (default 1.0) ["", "> 0", Some((0.5, 4.0)), "the generator's speed over the engine's", Commented("1.0")];
        motor_ratio: f64 => (default 1.0) ["", "> 0", Some((1.0, 5.0)), "the traction machine's (MG2's) speed over the final drive's input (its reduction gear)", Commented("2.454")];
        lockup_ratio: f64 => (optional "no clutch to the wheels: a series hybrid") ["", "> 0", Some((0.5, 1.5)), "a series-parallel hybrid's clutch: the engine's speed over the final drive's input with it closed", Commented("0.832")];
        lockup_min_speed_kmh: f64 => (default 70.0) ["km/h", ">= 0", Some((30.0, 100.0)), "the road speed above which the clutch may close", Commented("70")];
    }
}

impl SeriesFile {
    /// The coupling, checked.
    pub(crate) fn build(&self, o: &str) -> Result<Series> {
        require_positive(o, "series.generator_ratio", self.generator_ratio)?;
        require_positive(o, "series.motor_ratio", self.motor_ratio)?;
        require_non_negative(o, "series.lockup_min_speed_kmh", self.lockup_min_speed_kmh)?;
        let lockup = match self.lockup_ratio {
            Some(r) => {
                require_positive(o, "series.lockup_ratio", r)?;
                Some(Lockup {
                    ratio: r,
                    min_speed: self.lockup_min_speed_kmh / 3.6,
                })
            }
            None => None,
        };
        Ok(Series {
            generator_ratio: self.generator_ratio,
            motor_ratio: self.motor_ratio,
            lockup,
        })
    }
}
