//! The ambient temperature of a sweep's runs: `ambient_c = T` for every case, or `ambient_c` as
//! a parameter's key, a condition of the run varied like a vehicle key (the base vehicle's
//! `[thermal]` model is stepped at it; `evsim temperature-sweep` is its one-parameter case).

use super::spec::{Base, Parameter, Sweep};
use crate::error::{Error, Result};

/// The key a parameter varies the ambient by, and the sweep file's key for a fixed one.
pub const KEY: &str = "ambient_c";

/// Where a sweep's cases take their ambient temperature from.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum SweepAmbient {
    /// Isothermal runs.
    #[default]
    None,
    /// Every case at this ambient, °C.
    Fixed(f64),
    /// The parameter at this index in the sweep's parameters.
    Parameter(usize),
}

impl SweepAmbient {
    /// The sweep's ambient from its file (`fixed`, its parameters), checked against what the
    /// base is: `thermal` is whether the base vehicle has a thermal model, `None` for a sweep of
    /// the paper's scenario.
    pub(super) fn read(
        origin: &str,
        fixed: Option<f64>,
        parameters: &[Parameter],
        thermal: Option<bool>,
    ) -> Result<Self> {
        let varied = parameters.iter().position(|p| p.key == KEY);
        let ambient = match (fixed, varied) {
            (Some(_), Some(k)) => {
                return Err(Error::invalid(
                    origin,
                    &format!("parameter[{k}] ({KEY})"),
                    "the sweep also sets ambient_c for every case: give it once",
                ))
            }
            (Some(t), None) => {
                crate::thermal::check_celsius(origin, KEY, t)?;
                Self::Fixed(t)
            }
            (None, Some(k)) => Self::Parameter(k),
            (None, None) => Self::None,
        };
        let at = match varied {
            Some(k) => format!("parameter[{k}] ({KEY})"),
            None => KEY.to_string(),
        };
        match (ambient, thermal) {
            (Self::None, _) | (_, Some(true)) => Ok(ambient),
            (_, None) => Err(Error::invalid(
                origin,
                &at,
                "applies to a sweep of a vehicle with a [thermal] section; the paper's model has no thermal part",
            )),
            (_, Some(false)) => Err(Error::invalid(
                origin,
                &at,
                "the base vehicle has no [thermal] section, so its runs do not depend on the ambient temperature (`evsim keys vehicle` lists the section's keys)",
            )),
        }
    }

    /// A case's ambient temperature, °C, from its parameters' `values`.
    pub fn of(&self, values: &[f64]) -> Option<f64> {
        match *self {
            Self::None => None,
            Self::Fixed(t) => Some(t),
            Self::Parameter(k) => values.get(k).copied(),
        }
    }

    /// The index of the parameter that varies the ambient, if one does.
    pub fn parameter(&self) -> Option<usize> {
        match *self {
            Self::Parameter(k) => Some(k),
            _ => None,
        }
    }
}

impl Sweep {
    /// The sweep with every case at `ambient_c` (`evsim sweep --ambient-c`), checked as the
    /// file's `ambient_c` is; the design id takes it in, so that shards run at different
    /// ambients do not merge.
    pub fn with_ambient(mut self, ambient_c: f64) -> Result<Self> {
        let thermal = match &self.base {
            Base::Vehicle(t) => Some(t.build(&self.base_origin, &[])?.thermal.is_some()),
            Base::Scenario(_) => None,
        };
        let given = if self.ambient == SweepAmbient::None {
            ambient_c
        } else {
            return Err(Error::invalid(
                &self.origin,
                KEY,
                "the sweep file sets the ambient temperature already",
            ));
        };
        self.ambient = SweepAmbient::read(&self.origin, Some(given), &self.parameters, thermal)?;
        self.design = super::design::splitmix64(self.design ^ ambient_c.to_bits());
        Ok(self)
    }
}
