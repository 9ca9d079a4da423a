//! The `[battery]` section of a vehicle file: pack-level values, or cell values scaled by
//! `cells_series` and `cells_parallel`.

use crate::keys::schema::section;

use crate::components::battery::RcPair;
use crate::components::Pack;
use crate::error::{require_non_negative, require_positive, Error, Result};
use crate::files::check::{fraction, optional_positive};
use crate::table::Table1;

/// A pack's capacity, in either unit.
const CAPACITY: &str = "capacity_kwh or capacity_ah";
/// Its series resistance: one value, or a table over the state of charge.
const R0: &str = "resistance_ohm, or resistance_soc with resistance_table_ohm";

section! {
    /// `[battery]`: the pack, or a cell and the pack's cells in series and in parallel.
    #[derive(Debug, Clone)]
    pub(super) struct BatteryFile, defaults BatteryFileDefaults {
        capacity_kwh: f64 => (alternative CAPACITY) ["kWh", "> 0", Some((0.5, 1_000.0)), "pack energy at the mean open-circuit voltage", Commented("82.0")];
        capacity_ah: f64 => (alternative CAPACITY) ["Ah", "> 0", None, "capacity (of a cell, with cells_series and cells_parallel)", Set("4.8")];
        cells_series: u32 => (optional "pack-level values") ["", "a whole number ≥ 1", None, "cells in series: then OCV, resistances, voltages and capacity_ah are a cell's", Set("96")];
        cells_parallel: u32 => (optional "pack-level values") ["", "a whole number ≥ 1", None, "cells in parallel", Set("46")];
        soc_initial: f64 => (required) ["", "0 to 1", None, "state of charge at the start", Set("0.95")];
        soc_min: f64 => (default 0.0) ["", "0 to 1, below soc_max", None, "the lowest state of charge used", Set("0.03")];
        soc_max: f64 => (default 1.0) ["", "more than 0, at most 1", None, "the highest state of charge used (regeneration stops there)", Set("0.97")];
        ocv_soc: Vec<f64> => (required) ["", "rising, within 0 to 1", None, "the open-circuit voltage table's states of charge", Set("[0.0, 0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]")];
        ocv_v: Vec<f64> => (required) ["V", "> 0, one per ocv_soc", None, "open-circuit voltage at each ocv_soc", Set("[3.00, 3.30, 3.42, 3.52, 3.60, 3.66, 3.72, 3.80, 3.88, 3.96, 4.06, 4.18]")];
        resistance_ohm: f64 => (alternative R0) ["Ω", "> 0", None, "series (ohmic) resistance R0", Set("0.020")];
        resistance_soc: Vec<f64> => (alternative R0) ["", "rising, within 0 to 1", None, "a resistance table's states of charge", Commented("[0.0, 0.5, 1.0]")];
        resistance_table_ohm: Vec<f64> => (alternative R0) ["Ω", "> 0", None, "R0 at each resistance_soc", Commented("[0.030, 0.020, 0.022]")];
        rc_resistance_ohm: Vec<f64> => (default Vec::new(), shown "[]") ["Ω", "> 0 each; 0, 1 or 2 values", None, "resistances of the RC pairs (polarisation)", Set("[0.010]")];
        rc_capacitance_f: Vec<f64> => (default Vec::new(), shown "[]") ["F", "> 0 each; one per rc_resistance_ohm", None, "capacitances of the RC pairs", Set("[3000.0]")];
        max_discharge_current_a: f64 => (optional "no limit") ["A", "> 0", None, "discharge current limit (pack)", Commented("1200.0")];
        max_charge_current_a: f64 => (optional "no limit") ["A", "> 0", None, "charge current limit (pack)", Commented("400.0")];
        max_discharge_power_kw: f64 => (optional "no limit") ["kW", "> 0", None, "discharge power limit", Commented("350.0")];
        max_charge_power_kw: f64 => (optional "no limit") ["kW", "> 0", None, "charge (regeneration) power limit", Commented("100.0")];
        min_voltage_v: f64 => (given_or 0.0) ["V", "≥ 0", None, "lowest terminal voltage (a cell's, with cells_series)", Set("2.7")];
        max_voltage_v: f64 => (optional "no limit") ["V", "> 0", None, "highest terminal voltage (a cell's, with cells_series)", Set("4.2")];
    }
}

impl BatteryFile {
    pub(super) fn build(&self, o: &str) -> Result<(Pack, f64)> {
        let (ns, np) = match (self.cells_series, self.cells_parallel) {
            (None, None) => (1.0, 1.0),
            (Some(s), Some(p)) if s > 0 && p > 0 => (f64::from(s), f64::from(p)),
            (Some(_), Some(_)) => return Err(Error::invalid(o, "battery.cells_series", "cells_series and cells_parallel must be at least 1")),
            _ => return Err(Error::invalid(o, "battery.cells_series", "give both cells_series and cells_parallel (then OCV, resistance and capacity_ah are per cell), or neither")),
        };
        let ocv_v: Vec<f64> = self.ocv_v.iter().map(|v| v * ns).collect();
        let ocv = Table1::new(
            o,
            "battery.ocv_soc",
            "battery.ocv_v",
            self.ocv_soc.clone(),
            ocv_v,
        )?;
        if ocv.x()[0] < 0.0 || ocv.x()[ocv.x().len() - 1] > 1.0 {
            return Err(Error::invalid(
                o,
                "battery.ocv_soc",
                "holds values outside 0 to 1 (SOC is a fraction)",
            ));
        }
        if let Some(i) = ocv.y().windows(2).position(|w| w[1] < w[0]) {
            return Err(Error::invalid(o, "battery.ocv_v", format!("falls from {} to {} (entries {} and {}); open-circuit voltage must not fall as SOC rises", self.ocv_v[i], self.ocv_v[i + 1], i + 1, i + 2)));
        }
        if ocv.y()[0] <= 0.0 {
            return Err(Error::invalid(o, "battery.ocv_v", "must be above 0 V"));
        }
        let scale_r = ns / np;
        let r0 = match (
            self.resistance_ohm,
            &self.resistance_soc,
            &self.resistance_table_ohm,
        ) {
            (Some(r), None, None) => {
                require_positive(o, "battery.resistance_ohm", r)?;
                Table1::constant(r * scale_r)
            }
            (None, Some(s), Some(r)) => {
                if let Some(v) = r.iter().find(|v| !(v.is_finite() && **v > 0.0)) {
                    return Err(Error::invalid(
                        o,
                        "battery.resistance_table_ohm",
                        format!("holds {v}; expected resistances above 0"),
                    ));
                }
                Table1::new(
                    o,
                    "battery.resistance_soc",
                    "battery.resistance_table_ohm",
                    s.clone(),
                    r.iter().map(|v| v * scale_r).collect(),
                )?
            }
            _ => return Err(Error::invalid(
                o,
                "battery.resistance_ohm",
                "give resistance_ohm (one value) or both resistance_soc and resistance_table_ohm",
            )),
        };
        if self.rc_resistance_ohm.len() != self.rc_capacitance_f.len()
            || self.rc_resistance_ohm.len() > 2
        {
            return Err(Error::invalid(o, "battery.rc_resistance_ohm", format!("has {} values and rc_capacitance_f {}; give 0, 1 or 2 RC pairs, one value each", self.rc_resistance_ohm.len(), self.rc_capacitance_f.len())));
        }
        let mut rc = [RcPair::default(); 2];
        for (k, (&r, &c)) in self
            .rc_resistance_ohm
            .iter()
            .zip(&self.rc_capacitance_f)
            .enumerate()
        {
            require_positive(o, &format!("battery.rc_resistance_ohm[{k}]"), r)?;
            require_positive(o, &format!("battery.rc_capacitance_f[{k}]"), c)?;
            rc[k] = RcPair {
                resistance_ohm: r * scale_r,
                capacitance_f: c * np / ns,
            };
        }
        let capacity_ah = match (self.capacity_kwh, self.capacity_ah) {
            (Some(kwh), None) => {
                require_positive(o, "battery.capacity_kwh", kwh)?;
                kwh * 1e3 / ocv.mean(0.0, 1.0)
            }
            (None, Some(ah)) => {
                require_positive(o, "battery.capacity_ah", ah)?;
                ah * np
            }
            _ => return Err(Error::invalid(o, "battery.capacity_kwh", "give capacity_kwh (pack energy at the mean open-circuit voltage) or capacity_ah, one of them")),
        };
        fraction(o, "battery.soc_initial", self.soc_initial, true)?;
        fraction(o, "battery.soc_min", self.soc_min, true)?;
        fraction(o, "battery.soc_max", self.soc_max, false)?;
        if self.soc_min >= self.soc_max {
            return Err(Error::invalid(
                o,
                "battery.soc_min",
                format!("{} is not below soc_max ({})", self.soc_min, self.soc_max),
            ));
        }
        let kw = |key: &str, v: Option<f64>| optional_positive(o, key, v.map(|x| x * 1e3));
        let pack = Pack {
            capacity_c: capacity_ah * 3600.0,
            ocv,
            r0,
            rc,
            soc_min: self.soc_min,
            soc_max: self.soc_max,
            max_discharge_current_a: optional_positive(
                o,
                "battery.max_discharge_current_a",
                self.max_discharge_current_a,
            )?,
            max_charge_current_a: optional_positive(
                o,
                "battery.max_charge_current_a",
                self.max_charge_current_a,
            )?,
            max_discharge_power_w: kw(
                "battery.max_discharge_power_kw",
                self.max_discharge_power_kw,
            )?,
            max_charge_power_w: kw("battery.max_charge_power_kw", self.max_charge_power_kw)?,
            min_voltage_v: match self.min_voltage_v {
                Some(v) => require_non_negative(o, "battery.min_voltage_v", v).map(|_| v * ns)?,
                None => BatteryFileDefaults::min_voltage_v() * ns,
            },
            max_voltage_v: optional_positive(o, "battery.max_voltage_v", self.max_voltage_v)? * ns,
        };
        // A capacity near f64::MAX overflows once scaled to coulombs and joules.
        let usable_j = pack.usable_energy_j();
        if !usable_j.is_finite() {
            let key = if self.capacity_kwh.is_some() {
                "battery.capacity_kwh"
            } else {
                "battery.capacity_ah"
            };
            let message = format!(
                "gives a pack of {} C with {usable_j} J usable, too large to represent",
                pack.capacity_c
            );
            return Err(Error::invalid(o, key, message));
        }
        Ok((pack, self.soc_initial))
    }
}
