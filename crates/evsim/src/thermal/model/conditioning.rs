//! The pack's conditioning: a heater that holds the pack at or above one set point and a chiller
//! that holds it at or below another, each within its capacity, over each thermal step (as the
//! cabin's HVAC does, [`super::NodeStep::heat_to_reach`]).

use super::{Link, NodeStep};

/// A pack heater and chiller.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PackConditioning {
    /// The most heat the heater gives, W (0: none).
    pub heater_capacity_w: f64,
    /// The heater keeps the pack at or above this, °C.
    pub heater_set_point_c: f64,
    /// The most heat the chiller takes, W (0: none).
    pub chiller_capacity_w: f64,
    /// The chiller keeps the pack at or below this, °C.
    pub chiller_set_point_c: f64,
    /// The chiller's COP (heat taken per electrical watt).
    pub chiller_cop: f64,
}

/// What the conditioning does over a step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ConditioningFlows {
    /// Heat into the pack, W (negative: taken out).
    pub heat_w: f64,
    /// The heater's electrical power, W (a resistance: its heat).
    pub heater_w: f64,
    /// The chiller's electrical power, W.
    pub chiller_w: f64,
}

impl PackConditioning {
    /// Over a step of `dt` s from the pack's `t0` (heat capacity `c`, `links`, its own losses
    /// expected at `losses_w`): the heat that ends the step at the heater's set point where the
    /// pack would end it below, or at the chiller's where above, within their capacities.
    pub fn flows(
        &self,
        t0: f64,
        c: f64,
        links: &[Link],
        losses_w: f64,
        dt: f64,
    ) -> ConditioningFlows {
        if dt <= 0.0 {
            return ConditioningFlows::default();
        }
        // What ends the step at each set point: heat where the pack would end it below the
        // heater's, cooling where above the chiller's (never both: the set points are ordered).
        let to = |target: f64| NodeStep::heat_to_reach(t0, c, target, links, dt) - losses_w;
        let heat = if self.heater_capacity_w > 0.0 {
            to(self.heater_set_point_c).clamp(0.0, self.heater_capacity_w)
        } else {
            0.0
        };
        if heat > 0.0 {
            return ConditioningFlows {
                heat_w: heat,
                heater_w: heat,
                chiller_w: 0.0,
            };
        }
        let cool = if self.chiller_capacity_w > 0.0 {
            (-to(self.chiller_set_point_c)).clamp(0.0, self.chiller_capacity_w)
        } else {
            0.0
        };
        ConditioningFlows {
            heat_w: -cool,
            heater_w: 0.0,
            chiller_w: cool / self.chiller_cop,
        }
    }
}
