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

/// The share of a silicon-IGBT inverter's linear loss at 400 V that is its IGBTs' on-state knee
/// (`V_ce0·I`); the rest is switching. Typical of traction IGBT modules at their peak current
/// and 10 kHz: conduction about 60 % of the loss (two-thirds of it the knee's), switching 40 %.
pub const SI_KNEE_SHARE: f64 = 0.5;

/// The inverter's loss ∝ phase current at peak current, a share of peak power. A machine is
/// wound for its pack, so at a given share of its peak power its current is ∝ 1/V: the
/// switching loss (each event's energy ∝ V·I) is then the same share at any voltage, the
/// knee's (`V_ce0·I`) falls as 1/V. A silicon IGBT inverter: `d.inverter_linear` at 400 V,
/// its knee share ([`SI_KNEE_SHARE`]) scaled by 400/V; a silicon-carbide MOSFET has no knee
/// (its on-state is resistive, in the quadratic term) and `d.sic_switching_ratio` of the
/// silicon switching loss.
pub fn linear_loss(semiconductor: Semiconductor, dc_link_v: f64, d: &super::Defaults) -> f64 {
    let switching = d.inverter_linear * (1.0 - SI_KNEE_SHARE);
    match semiconductor {
        Semiconductor::SiIgbt => {
            switching + d.inverter_linear * SI_KNEE_SHARE * DEFAULT_DC_LINK_V / dc_link_v
        }
        Semiconductor::SicMosfet => switching * d.sic_switching_ratio,
    }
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
