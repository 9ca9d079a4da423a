//! The HVAC that holds the cabin at its set point: over each thermal step it delivers the heat
//! (or cooling) that brings the cabin to the set point by the step's end, within its capacity
//! (see [`super::NodeStep::heat_to_reach`]); a resistance heater (COP 1) or a heat pump (a
//! fraction of the Carnot COP, with resistance backup beyond its capacity and below its lowest
//! ambient) delivers heat, an A/C cooling at its own fraction of Carnot.

use super::KELVIN_AT_0C;

/// What heats the cabin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum HeatSource {
    /// A resistance (PTC) heater: every electrical watt a watt of heat.
    Resistance,
    /// A heat pump, backed by a resistance heater.
    HeatPump {
        /// Its COP as a fraction of the Carnot COP between the cabin and ambient.
        fraction_of_carnot: f64,
        /// The most heat it delivers, W; the resistance heater gives the rest.
        capacity_w: f64,
        /// Below this ambient, °C, it is off and the resistance heater gives all.
        min_ambient_c: f64,
    },
}

/// The HVAC's parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hvac {
    /// The cabin's set point, °C.
    pub set_point_c: f64,
    /// The most heat the system delivers, W.
    pub heating_capacity_w: f64,
    /// The most heat it removes, W.
    pub cooling_capacity_w: f64,
    /// What heats.
    pub source: HeatSource,
    /// The A/C's COP as a fraction of the Carnot COP between ambient and the cabin.
    pub cooling_fraction_of_carnot: f64,
    /// The highest COP either direction reaches (the Carnot COP grows without bound as the
    /// temperatures meet).
    pub cop_max: f64,
}

/// What the HVAC does over a step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct HvacFlows {
    /// Heat into the cabin, W (negative: removed).
    pub heat_to_cabin_w: f64,
    /// Electrical power of the heat pump, W.
    pub heat_pump_w: f64,
    /// Electrical power of the resistance heater, W.
    pub resistance_w: f64,
    /// Electrical power of the A/C, W.
    pub cooling_w: f64,
}

impl HvacFlows {
    /// All the HVAC's electrical power, W.
    pub fn electrical_w(&self) -> f64 {
        self.heat_pump_w + self.resistance_w + self.cooling_w
    }
}

/// The Carnot COP of heating a body at `hot_c` from one at `cold_c` (`T_hot / (T_hot − T_cold)`,
/// kelvin), infinite where they meet or the cold one is the warmer.
pub fn carnot_heating_cop(hot_c: f64, cold_c: f64) -> f64 {
    let lift = hot_c - cold_c;
    if lift <= 0.0 {
        f64::INFINITY
    } else {
        (hot_c + KELVIN_AT_0C) / lift
    }
}

impl Hvac {
    /// The heat pump's COP with the cabin at `cabin_c` and ambient at `ambient_c`: its fraction
    /// of Carnot, at least 1 (it is never worse than its resistance backup) and at most
    /// [`Hvac::cop_max`]; `None` for a resistance heater or below the pump's lowest ambient.
    pub fn heat_pump_cop(&self, cabin_c: f64, ambient_c: f64) -> Option<f64> {
        match self.source {
            HeatSource::HeatPump {
                fraction_of_carnot,
                min_ambient_c,
                ..
            } if ambient_c >= min_ambient_c => Some(
                (fraction_of_carnot * carnot_heating_cop(cabin_c, ambient_c))
                    .clamp(1.0, self.cop_max),
            ),
            _ => None,
        }
    }

    /// The A/C's COP, cooling the cabin at `cabin_c` into ambient at `ambient_c`: its fraction of
    /// the Carnot COP `T_cold / (T_hot − T_cold)`, at most [`Hvac::cop_max`].
    pub fn cooling_cop(&self, cabin_c: f64, ambient_c: f64) -> f64 {
        let carnot = carnot_heating_cop(ambient_c, cabin_c) - 1.0;
        (self.cooling_fraction_of_carnot * carnot).min(self.cop_max)
    }

    /// The heat `ask_w` (negative: cooling) held within the capacities, and the electrical
    /// power that delivers it with the cabin at `cabin_c` and ambient at `ambient_c`.
    pub fn flows(&self, ask_w: f64, cabin_c: f64, ambient_c: f64) -> HvacFlows {
        let heat = ask_w.clamp(-self.cooling_capacity_w, self.heating_capacity_w);
        let mut flows = HvacFlows {
            heat_to_cabin_w: heat,
            ..HvacFlows::default()
        };
        if heat > 0.0 {
            match (self.source, self.heat_pump_cop(cabin_c, ambient_c)) {
                (HeatSource::HeatPump { capacity_w, .. }, Some(cop)) => {
                    let pumped = heat.min(capacity_w);
                    flows.heat_pump_w = pumped / cop;
                    flows.resistance_w = heat - pumped;
                }
                _ => flows.resistance_w = heat,
            }
        } else if heat < 0.0 {
            flows.cooling_w = -heat / self.cooling_cop(cabin_c, ambient_c);
        }
        flows
    }
}
