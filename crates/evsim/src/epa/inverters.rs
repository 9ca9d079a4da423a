//! What each make and model's traction inverter switches with, and at what voltage
//! (`data/epa/inverters.csv`, embedded), with its source. The test car list does not say.

use super::facts::{csv_error, first, records};
use crate::error::Result;

/// The embedded table.
pub const INVERTERS_CSV: &str = include_str!("../../../../data/epa/inverters.csv");

/// The DC-link voltage of a car the table does not list, V.
pub const DEFAULT_DC_LINK_V: f64 = 400.0;

/// An inverter's power semiconductor.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Semiconductor {
    /// Silicon IGBTs (with their on-state knee voltage and tail current).
    SiIgbt,
    /// Silicon-carbide MOSFETs (resistive on-state, fast switching).
    SicMosfet,
}

/// The inverter's loss ∝ phase current at peak current, a share of peak power: the imported
/// default for silicon IGBTs at 400 V, ∝ the DC-link voltage (the switching energy per event),
/// a silicon-carbide inverter's `d.sic_linear_ratio` of a silicon one's.
pub fn linear_loss(semiconductor: Semiconductor, dc_link_v: f64, d: &super::Defaults) -> f64 {
    let ratio = match semiconductor {
        Semiconductor::SiIgbt => 1.0,
        Semiconductor::SicMosfet => d.sic_linear_ratio,
    };
    d.inverter_linear * ratio * dc_link_v / DEFAULT_DC_LINK_V
}

/// One row of the table.
#[derive(Debug, Clone, PartialEq)]
pub struct InverterFact {
    /// Make.
    pub make: String,
    /// Text the model's name contains (case-insensitive).
    pub model: String,
    /// The semiconductor.
    pub semiconductor: Semiconductor,
    /// The DC-link (pack) voltage class, V.
    pub dc_link_v: f64,
    /// Where the facts come from.
    pub source: String,
    /// Line in the table.
    pub line: usize,
}

/// Reads a table in the format of `data/epa/inverters.csv` (`#` lines are comments).
pub fn parse(origin: &str, text: &str) -> Result<Vec<InverterFact>> {
    let bad = |line: usize, column: &str, message: String| csv_error(origin, line, column, message);
    let mut rows = Vec::new();
    for (line, record) in records(origin, text)? {
        let f = |i: usize| record.get(i).unwrap_or("").trim();
        let semiconductor = match f(2) {
            "si_igbt" => Semiconductor::SiIgbt,
            "sic_mosfet" => Semiconductor::SicMosfet,
            other => {
                return Err(bad(
                    line,
                    "semiconductor",
                    format!("found `{other}`, expected si_igbt or sic_mosfet"),
                ))
            }
        };
        let dc_link_v = f(3)
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite() && (100.0..=1500.0).contains(v))
            .ok_or_else(|| {
                bad(
                    line,
                    "dc_link_v",
                    format!("`{}` is not a voltage of 100 to 1500 V", f(3)),
                )
            })?;
        if f(4).is_empty() {
            return Err(bad(line, "source", "is empty: every fact needs one".into()));
        }
        rows.push(InverterFact {
            make: f(0).to_string(),
            model: f(1).to_string(),
            semiconductor,
            dc_link_v,
            source: f(4).to_string(),
            line,
        });
    }
    Ok(rows)
}

/// The first row of `rows` for `make` (or `manufacturer`) whose model text `model` contains.
pub fn find<'a>(
    rows: &'a [InverterFact],
    make: &str,
    manufacturer: &str,
    model: &str,
) -> Option<&'a InverterFact> {
    first(rows, |h| (&h.make, &h.model), make, manufacturer, model)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_reads_and_finds_its_rows() {
        let rows = parse("inverters.csv", INVERTERS_CSV).unwrap();
        let m3 = find(&rows, "Tesla", "Tesla", "Model 3 Long Range AWD").unwrap();
        assert_eq!(m3.semiconductor, Semiconductor::SicMosfet);
        let taycan = find(&rows, "Porsche", "Porsche", "Taycan 4S Perf Battery").unwrap();
        assert_eq!(
            (taycan.semiconductor, taycan.dc_link_v),
            (Semiconductor::SiIgbt, 800.0)
        );
        assert!(find(&rows, "Tesla", "Tesla", "Model S Long Range").is_none());
        assert!(find(&rows, "Ford", "FOMOCO", "Mach-E").is_none());
        assert!(rows.iter().all(|r| !r.source.is_empty()));
        let e = parse(
            "x.csv",
            "make,model,semiconductor,dc_link_v,source\nA,B,gan,400,s\n",
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("semiconductor") && e.contains("gan"), "{e}");
    }
}
