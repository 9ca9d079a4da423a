//! `[[derived]]` keys of a sweep file: a vehicle key that follows a varied one,
//! `base + per_unit × parameter` (pack mass with pack size).

use crate::keys::schema::section;

use super::spec::Parameter;
use crate::error::{Error, Result};

section! {
    /// A `[[derived]]` entry, as written.
    #[derive(Debug)]
    pub(super) struct DerivedFile, defaults DerivedFileDefaults {
        key: String => (required) ["", "a numeric vehicle key, not also varied", None, "a key that follows a varied one ([[derived]]): set to base + per_unit × from in every case", Commented("\"road_load.a_n\"")];
        from: String => (required) ["", "a varied parameter's key", None, "the parameter it follows", Commented("\"body.mass_kg\"")];
        base: f64 => (required) ["", "finite", None, "its value where the parameter is 0 (in the key's unit)", Commented("0.0")];
        per_unit: f64 => (required) ["", "finite", None, "its change per unit of the parameter (a coastdown's A, the tyres' rolling resistance, grows 0.083 N per kg: C_rr 0.0085 × g; a pack's mass about 6 kg per kWh)", Commented("0.083")];
    }
}

/// A vehicle key set in every case from a varied parameter: `base + per_unit × value`.
#[derive(Debug, Clone, PartialEq)]
pub struct Derived {
    /// The key it sets.
    pub key: String,
    /// The index, in [`super::Sweep::parameters`], of the parameter it follows.
    pub from: usize,
    /// Its value where the parameter is 0.
    pub base: f64,
    /// Its change per unit of the parameter.
    pub per_unit: f64,
}

impl Derived {
    /// Its value where the parameter it follows is `x`.
    pub fn value(&self, x: f64) -> f64 {
        self.base + self.per_unit * x
    }
}

/// The entries checked: each follows a varied parameter, sets a key nothing else sets, and has
/// finite coefficients; errors name the entry (`derived[k] (KEY)`) in `origin`.
pub(super) fn read(
    origin: &str,
    entries: &[DerivedFile],
    parameters: &[Parameter],
) -> Result<Vec<Derived>> {
    let mut out = Vec::with_capacity(entries.len());
    for (k, d) in entries.iter().enumerate() {
        let at = format!("derived[{k}] ({})", d.key);
        let from = parameters
            .iter()
            .position(|p| p.key == d.from)
            .ok_or_else(|| {
                Error::invalid(
                    origin,
                    &at,
                    format!("follows `{}`, which is not a varied parameter", d.from),
                )
            })?;
        if parameters.iter().any(|p| p.key == d.key) || entries[..k].iter().any(|e| e.key == d.key)
        {
            return Err(Error::invalid(
                origin,
                &at,
                "is also varied or derived elsewhere; a key is set once",
            ));
        }
        if !(d.base.is_finite() && d.per_unit.is_finite()) {
            return Err(Error::invalid(
                origin,
                &at,
                "base and per_unit must be finite",
            ));
        }
        out.push(Derived {
            key: d.key.clone(),
            from,
            base: d.base,
            per_unit: d.per_unit,
        });
    }
    Ok(out)
}
