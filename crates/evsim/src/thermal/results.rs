//! A thermal run's figures (`thermal` in `summary.json`) and its thermal steps (`thermal.csv`).

use serde::Serialize;

/// Figures of a run at an ambient temperature.
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct ThermalSummary {
    /// Ambient temperature, °C.
    pub ambient_c: f64,
    /// The thermal step, s.
    pub step_s: f64,
    /// The pack's temperature at the start and the end, °C.
    pub pack_start_c: f64,
    /// See `pack_start_c`.
    pub pack_end_c: f64,
    /// The cabin's temperature at the start and the end, °C.
    pub cabin_start_c: f64,
    /// See `cabin_start_c`.
    pub cabin_end_c: f64,
    /// The cabin's lowest and highest temperature at the thermal steps' ends, °C.
    pub cabin_min_c: f64,
    /// See `cabin_min_c`.
    pub cabin_max_c: f64,
    /// The factor on the pack's resistances at the start and the end.
    pub resistance_factor_start: f64,
    /// See `resistance_factor_start`.
    pub resistance_factor_end: f64,
    /// The pack's charge (regeneration) power limit by its temperature at the start and the
    /// end, kW (`None`: the file gives none by temperature).
    pub charge_limit_start_kw: Option<f64>,
    /// See `charge_limit_start_kw`.
    pub charge_limit_end_kw: Option<f64>,
    /// Heat the pack's circuit generated (its R0 and RC losses), Wh.
    pub pack_heat_generated_wh: f64,
    /// Heat the pack gave ambient and the cabin, Wh.
    pub pack_heat_to_ambient_wh: f64,
    /// See `pack_heat_to_ambient_wh`.
    pub pack_heat_to_cabin_wh: f64,
    /// Heat stored in the pack (its heat capacity × its rise), Wh.
    pub pack_heat_stored_wh: f64,
    /// Heat the pack's heater and chiller put in (negative: took out), Wh.
    pub pack_conditioning_heat_wh: f64,
    /// Electrical energy of the pack's heater and of its chiller, Wh.
    pub pack_heater_wh: f64,
    /// See `pack_heater_wh`.
    pub pack_chiller_wh: f64,
    /// The coolant loop's figures, for a vehicle with one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub coolant: Option<CoolantSummary>,
    /// Heat the HVAC put into the cabin (negative: took out), Wh.
    pub cabin_hvac_heat_wh: f64,
    /// Heat the cabin lost to ambient, Wh.
    pub cabin_heat_to_ambient_wh: f64,
    /// Electrical energy of the heat pump, the resistance heater and the A/C, Wh.
    pub heat_pump_wh: f64,
    /// See `heat_pump_wh`.
    pub resistance_heater_wh: f64,
    /// See `heat_pump_wh`.
    pub air_conditioning_wh: f64,
    /// |stored − generated + given| ÷ the largest of them, for the pack and for the cabin (their
    /// heat books).
    pub heat_closure_relative_error: f64,
}

/// A coolant loop's figures over a run.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct CoolantSummary {
    /// Its temperature at the start and the end, °C.
    pub start_c: f64,
    /// See `start_c`.
    pub end_c: f64,
    /// Heat the drive's losses (motors, inverters) gave it, Wh.
    pub drive_heat_wh: f64,
    /// Heat it gave ambient through the radiator, and the pack, Wh.
    pub to_ambient_wh: f64,
    /// See `to_ambient_wh`.
    pub to_pack_wh: f64,
}

/// The thermal steps' values, at each step's end (and the start).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ThermalHistory {
    /// Time, s.
    pub time_s: Vec<f64>,
    /// The pack's temperature, °C.
    pub pack_c: Vec<f64>,
    /// The cabin's temperature, °C.
    pub cabin_c: Vec<f64>,
    /// The HVAC's heat into the cabin over the step that ends here, W.
    pub hvac_heat_w: Vec<f64>,
    /// The HVAC's electrical power over that step, W.
    pub hvac_electrical_w: Vec<f64>,
    /// The factor on the pack's resistances over that step.
    pub resistance_factor: Vec<f64>,
}

impl ThermalHistory {
    /// The columns, named as in `thermal.csv`.
    pub fn columns(&self) -> [(&'static str, &[f64]); 6] {
        [
            ("time_s", &self.time_s),
            ("pack_c", &self.pack_c),
            ("cabin_c", &self.cabin_c),
            ("hvac_heat_w", &self.hvac_heat_w),
            ("hvac_electrical_w", &self.hvac_electrical_w),
            ("resistance_factor", &self.resistance_factor),
        ]
    }
}

impl ThermalHistory {
    /// The values at each of `times` (the run's history), for `timeseries.csv`: the
    /// temperatures between the thermal steps' ends linearly, the HVAC's heat and power and the
    /// resistance factor of the thermal step each time falls in (held over it). Where two rows
    /// share a time (the FTP-75's soak), a time at it takes the first and a time after it the
    /// second.
    pub fn at_times(&self, times: &[f64]) -> [(&'static str, Vec<f64>); 5] {
        let t = &self.time_s;
        let n = t.len();
        let (mut pack, mut cabin) = (Vec::with_capacity(times.len()), Vec::new());
        let (mut heat, mut power, mut factor) = (Vec::new(), Vec::new(), Vec::new());
        for &x in times {
            let j = t.partition_point(|&s| s < x).min(n.saturating_sub(1));
            let point = |v: &[f64]| match j {
                _ if n == 0 => f64::NAN,
                0 => v[0],
                j if t[j] <= x => v[j],
                // `j − 1` is the last row before `x`, after a soak's.
                j => {
                    let f = (x - t[j - 1]) / (t[j] - t[j - 1]);
                    v[j - 1] + f * (v[j] - v[j - 1])
                }
            };
            let held = |v: &[f64]| if n == 0 { f64::NAN } else { v[j] };
            pack.push(point(&self.pack_c));
            cabin.push(point(&self.cabin_c));
            heat.push(held(&self.hvac_heat_w));
            power.push(held(&self.hvac_electrical_w));
            factor.push(held(&self.resistance_factor));
        }
        [
            ("pack_c", pack),
            ("cabin_c", cabin),
            ("hvac_heat_w", heat),
            ("hvac_electrical_w", power),
            ("resistance_factor", factor),
        ]
    }
}
