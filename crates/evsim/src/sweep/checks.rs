//! A sweep's checks before its first case: each varied key must move a figure the sweep's rows
//! carry, and the base must build with each parameter alone at its extremes.

use super::design::Axis;
use super::figures::Figures;
use super::spec::{Base, Sweep};
use crate::error::{Error, Result};
use crate::vehicle::{Powertrain, Vehicle};
use crate::RunMode;

/// Vehicle keys (or sections) that only a forward-facing run reads (`run::dc_drive`).
const FORWARD_ONLY: [&str; 4] = [
    "motor.gain_controller",
    "motor.armature_inductance_h",
    "motor.current_loop_time_constant_s",
    "motor.max_voltage_v",
];

/// Whether a vehicle key is read by forward-facing runs only.
pub(crate) fn forward_only(key: &str) -> bool {
    FORWARD_ONLY.iter().any(|f| within(key, f))
}

/// The gain loop's section of a DC vehicle.
const GAIN_LOOP: &str = "motor.gain_controller";

/// The figures of a sweep of `vehicle` in `mode`: a DC machine's forward-facing runs add the
/// armature's, and, with the paper's gain loop, the loop's; an engine drive's or a fuel cell's
/// its fuel's (a hybrid's as run, before J1711's correction).
pub(super) fn vehicle_figures(vehicle: &Vehicle, mode: RunMode) -> Figures {
    match (mode, &vehicle.powertrain) {
        (RunMode::Forward, Powertrain::Dc(dc)) if dc.motor.gain_controller.is_some() => {
            Figures::GainLoop
        }
        (RunMode::Forward, Powertrain::Dc(_)) => Figures::DcDrive,
        (
            _,
            Powertrain::Conventional(_)
            | Powertrain::Parallel(_)
            | Powertrain::TwoMotor(_)
            | Powertrain::FuelCell(_),
        ) => Figures::Fuel,
        _ => Figures::Vehicle,
    }
}

fn within(key: &str, section: &str) -> bool {
    key == section || key.starts_with(&format!("{section}."))
}

impl Sweep {
    /// Refuses a varied key whose effect no column shows, then builds the base with each
    /// parameter alone at its lowest and at its highest value (over the cases, for a random
    /// one): a key that the base file does not take, or a range that reaches values it refuses,
    /// is an error before the first case runs, naming the parameter, the value and why. (Cases
    /// that combine values into a base that cannot be built still run, with the reason in their
    /// error column.)
    pub(super) fn check_extremes(&self) -> Result<()> {
        let refuse = |k: usize, key: &str, why: &str| {
            Err(Error::invalid(
                &self.origin,
                &format!("parameter[{k}] ({key})"),
                why,
            ))
        };
        for (k, p) in self.parameters.iter().enumerate() {
            let key = p.key.as_str();
            if !matches!(self.base, Base::Vehicle(_)) {
                continue;
            }
            if self.mode == RunMode::Backward && forward_only(key) {
                return refuse(k, key, "is read by forward-facing runs only (the DC drive's armature dynamics and gain loop), and this sweep runs backward-facing, so every row would be the same: set mode = \"forward\"");
            }
            if within(key, GAIN_LOOP) && self.figures != Figures::GainLoop {
                return refuse(k, key, "belongs to the paper's gain loop, which the base vehicle does not have (no [motor.gain_controller] section): setting it would change what the vehicle is, not a value of it");
            }
        }
        let (low, high) = self.extremes();
        for (k, p) in self.parameters.iter().enumerate() {
            if self.ambient.parameter() == Some(k) {
                for value in [low[k], high[k]] {
                    let at = format!("parameter[{k}] ({})", p.key);
                    crate::thermal::check_celsius(&self.origin, &at, value)?;
                }
                continue;
            }
            for (which, value) in [("lowest", low[k]), ("highest", high[k])] {
                let origin = format!("{} ({} = {value})", self.base_origin, p.key);
                // With the keys that follow it.
                let mut set = vec![(p.key.as_str(), value)];
                set.extend(
                    self.derived
                        .iter()
                        .filter(|d| d.from == k)
                        .map(|d| (d.key.as_str(), d.value(value))),
                );
                if let Err(e) = self.build_base(&origin, &set) {
                    return Err(Error::invalid(
                        &self.origin,
                        &format!("parameter[{k}] ({})", p.key),
                        format!(
                            "at its {which} value, {value}, the {} cannot be built: {e}",
                            self.base_kind()
                        ),
                    ));
                }
            }
        }
        Ok(())
    }

    /// "vehicle" or "scenario", for messages.
    fn base_kind(&self) -> &'static str {
        match self.base {
            Base::Vehicle(_) => "vehicle",
            Base::Scenario(_) => "scenario",
        }
    }

    /// Each parameter's lowest and highest value over the cases.
    fn extremes(&self) -> (Vec<f64>, Vec<f64>) {
        let mut low = vec![f64::INFINITY; self.parameters.len()];
        let mut high = vec![f64::NEG_INFINITY; self.parameters.len()];
        for (k, p) in self.parameters.iter().enumerate() {
            if let Axis::Grid(v) = &p.axis {
                low[k] = v.iter().copied().fold(f64::INFINITY, f64::min);
                high[k] = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            }
        }
        // The random parameters' extremes over the samples (the grid varies the rest).
        if self
            .parameters
            .iter()
            .any(|p| !matches!(p.axis, Axis::Grid(_)))
        {
            for sample in 0..self.samples() {
                let case = self.case(sample);
                for (k, p) in self.parameters.iter().enumerate() {
                    if !matches!(p.axis, Axis::Grid(_)) {
                        low[k] = low[k].min(case.values[k]);
                        high[k] = high[k].max(case.values[k]);
                    }
                }
            }
        }
        (low, high)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every shipped vehicle that burns a fuel sweeps with its fuel's figures; the electric
    /// car without.
    #[test]
    fn every_fuel_burning_kind_sweeps_with_its_fuel() {
        let file = |text: &str| Vehicle::from_toml_str("v", text, &[]).unwrap();
        for text in [
            include_str!("../../../../vehicles/toyota-camry-le-2.5-8at-2022.toml"),
            include_str!("../../../../vehicles/hyundai-elantra-hybrid-blue-2022.toml"),
            include_str!("../../../../vehicles/toyota-prius-2022.toml"),
            include_str!("../../../../vehicles/honda-accord-hybrid-2022.toml"),
            include_str!("../../../../vehicles/toyota-mirai-2022.toml"),
        ] {
            let v = file(text);
            assert!(
                vehicle_figures(&v, RunMode::Backward) == Figures::Fuel,
                "{}",
                v.name
            );
        }
        let ev = file(include_str!(
            "../../../../vehicles/tesla-model-3-lr-awd-2022.toml"
        ));
        assert!(vehicle_figures(&ev, RunMode::Backward) == Figures::Vehicle);
    }
}
