//! What heats each make and model's cabin (`data/epa/heaters.csv`, embedded): a heat pump or a
//! resistance heater, with its source. The test car list does not say.

use super::facts::{csv_error, first, records};
use crate::error::Result;

/// The embedded table.
pub const HEATERS_CSV: &str = include_str!("../../../../data/epa/heaters.csv");

/// One row of the table.
#[derive(Debug, Clone, PartialEq)]
pub struct HeaterFact {
    /// Make.
    pub make: String,
    /// Text the model's name contains (case-insensitive).
    pub model: String,
    /// A heat pump (backed by a resistance heater) rather than a resistance heater alone.
    pub heat_pump: bool,
    /// Where the fact comes from.
    pub source: String,
    /// Line in the table.
    pub line: usize,
}

/// Reads a table in the format of `data/epa/heaters.csv` (`#` lines are comments).
pub fn parse(origin: &str, text: &str) -> Result<Vec<HeaterFact>> {
    let bad = |line: usize, column: &str, message: String| csv_error(origin, line, column, message);
    let mut rows = Vec::new();
    for (line, record) in records(origin, text)? {
        let f = |i: usize| record.get(i).unwrap_or("").trim();
        let heat_pump = match f(2) {
            "heat_pump" => true,
            "resistance" => false,
            other => {
                return Err(bad(
                    line,
                    "heater",
                    format!("found `{other}`, expected heat_pump or resistance"),
                ))
            }
        };
        if f(3).is_empty() {
            return Err(bad(line, "source", "is empty: every fact needs one".into()));
        }
        rows.push(HeaterFact {
            make: f(0).to_string(),
            model: f(1).to_string(),
            heat_pump,
            source: f(3).to_string(),
            line,
        });
    }
    Ok(rows)
}

/// The first row of `rows` for `make` (or `manufacturer`) whose model text `model` contains.
pub fn find<'a>(
    rows: &'a [HeaterFact],
    make: &str,
    manufacturer: &str,
    model: &str,
) -> Option<&'a HeaterFact> {
    first(rows, |h| (&h.make, &h.model), make, manufacturer, model)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_tesla_of_2022_has_a_heat_pump_and_the_rest_are_not_assumed_to() {
        let rows = parse("heaters.csv", HEATERS_CSV).unwrap();
        for model in [
            "Model 3 Long Range AWD",
            "Model S Plaid (21\" Wheels)",
            "Model X Long Range",
            "Model Y Standard Range RWD",
        ] {
            assert!(
                find(&rows, "Tesla", "Tesla", model).unwrap().heat_pump,
                "{model}"
            );
        }
        assert!(
            !find(&rows, "Chevrolet", "General Motors", "Bolt EUV")
                .unwrap()
                .heat_pump
        );
        assert!(find(&rows, "Ford", "FOMOCO", "Mustang Mach-E").is_none());
        assert!(parse("x", "make,model,heater,source\nA,B,gas,\"s\"\n").is_err());
    }
}
