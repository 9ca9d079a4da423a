//! `[transmission]`: a conventional drive's gearbox (its kind, ratios or a CVT's range, its
//! efficiency and shift schedule) and its torque converter.

use super::converter::Converter;
use super::engine::Engine;
use super::gearbox::{
    rad_s, Gearbox, Kind, CVT_STEPS, HYSTERESIS, KINDS, MAX_GEARS, TORQUE_RESERVE,
};
use crate::chassis::road::Driveline;
use crate::error::{require_positive, Error, Result};
use crate::files::check::fraction;
use crate::keys::schema::section;

section! {
    /// `[transmission]`: a conventional drive's gearbox.
    #[derive(Debug, Clone, PartialEq)]
    pub(crate) struct TransmissionFile, defaults TransmissionFileDefaults {
        kind: String => (given_or "automatic".to_string(), shown "\"automatic\"") ["", "\"automatic\", \"dual_clutch\", \"automated_manual\", \"manual\" or \"cvt\"", None, "the kind: its default efficiency and lugging limit, and for a CVT a continuous ratio", Commented("\"automatic\"")];
        ratios: Vec<f64> => (optional "required, except for a CVT") ["", "> 0, falling, first gear first", None, "the gear ratios (engine speed over the final drive's input)", Commented("[5.519, 3.184, 2.050, 1.492, 1.235, 1.000, 0.801, 0.673]")];
        ratio_range: Vec<f64> => (optional "a CVT's only") ["", "two values > 0, the lowest gear first, falling", None, "a CVT's ratio at its lowest and at its highest (it takes any between)", Commented("[2.63, 0.38]")];
        efficiency: f64 => (optional "by kind: 0.95 automatic, 0.96 dual clutch and automated manual, 0.97 manual, 0.90 CVT") ["", "more than 0, at most 1", Some((0.85, 0.99)), "the gearbox's, in every gear, either way (gears, bearings, an automatic's pump, a CVT's belt and its pump)", Commented("0.95")];
        min_speed_rpm: f64 => (optional "1.6 times the engine's idle speed; 2.4 times for a manual") ["rpm", "> 0", Some((800.0, 2500.0)), "the schedule's lugging limit: it takes a gear above first only where the gear turns the engine at least this fast (for a manual, the shift points an EPA test follows keep the engine faster)", Commented("1100.0")];
        torque_reserve: f64 => (default TORQUE_RESERVE, shown "0.2") ["", "0 to less than 1", None, "the share of the full-load torque a gear must leave in reserve for the schedule to take it", Commented("0.2")];
        converter: bool => (optional "true for an automatic and a CVT, false for the others") ["", "true or false", None, "whether a torque converter joins the engine to the gears (a fluid coupling that slips and multiplies torque below its lockup)", Commented("true")];
        converter_k_factor_rpm_per_sqrt_nm: f64 => (default 120.0) ["rpm/√(N·m)", "> 0", Some((80.0, 200.0)), "the converter's capacity: pump speed over the square root of its torque below the coupling point (lower is tighter)", Commented("120.0")];
        converter_stall_torque_ratio: f64 => (default 1.9) ["", "at least 1", Some((1.5, 2.6)), "the converter's torque multiplication with the turbine at rest", Commented("1.9")];
        converter_coupling_speed_ratio: f64 => (default 0.87) ["", "more than 0, less than 1", Some((0.8, 0.92)), "the turbine-over-pump speed above which the converter multiplies no torque", Commented("0.87")];
        lockup_speed_kmh: f64 => (default 25.0) ["km/h", "≥ 0", Some((10.0, 80.0)), "the road speed above which the converter's lockup clutch is closed, in every gear", Commented("25.0")];
        lockup: bool => (default true) ["", "true or false", None, "whether the converter locks up at all (the EPA list's `Transmission Lockup?`)", Commented("true")];
        hysteresis: f64 => (optional "0.03; 0 for a CVT") ["", "≥ 0", None, "how much more fuel (a fraction) the present gear may burn than the best gear and be kept", Commented("0.03")];
    }
}

impl TransmissionFile {
    /// The kind, checked.
    fn kind(&self, o: &str) -> Result<Kind> {
        let name = self
            .kind
            .clone()
            .unwrap_or_else(TransmissionFileDefaults::kind);
        Kind::named(&name).ok_or_else(|| {
            let names: Vec<&str> = KINDS.iter().map(|k| k.name).collect();
            Error::invalid(
                o,
                "transmission.kind",
                format!("found \"{name}\", expected one of {}", names.join(", ")),
            )
        })
    }

    /// The ratios: a stepped box's own, or a CVT's range as [`CVT_STEPS`] ratios spaced evenly
    /// on a logarithmic scale.
    fn ratios(&self, o: &str, kind: &Kind) -> Result<Vec<f64>> {
        let falling = |r: &[f64]| {
            !r.is_empty()
                && r.iter().all(|x| x.is_finite() && *x > 0.0)
                && r.windows(2).all(|w| w[1] < w[0])
        };
        match (kind.continuous, &self.ratios, &self.ratio_range) {
            (false, Some(r), None) if r.len() > MAX_GEARS => Err(Error::invalid(
                o,
                "transmission.ratios",
                format!("{} ratios: expected at most {MAX_GEARS}", r.len()),
            )),
            (false, Some(r), None) if falling(r) => Ok(r.clone()),
            (false, Some(r), None) => Err(Error::invalid(
                o,
                "transmission.ratios",
                format!(
                    "{r:?}: expected at least one ratio, each above 0, falling from first gear"
                ),
            )),
            (false, None, _) => Err(Error::invalid(
                o,
                "transmission.ratios",
                format!("missing: a {} gearbox needs its ratios", kind.name),
            )),
            (false, Some(_), Some(_)) => Err(Error::invalid(
                o,
                "transmission.ratio_range",
                format!(
                    "a {} gearbox has ratios, not a range (a range is a CVT's)",
                    kind.name
                ),
            )),
            (true, None, Some(r)) if r.len() == 2 && falling(r) => {
                let n = CVT_STEPS;
                // libm's pow: the same ratios on every target (see `Warmup::friction_factor`).
                let step = libm::pow(r[1] / r[0], 1.0 / (n - 1) as f64);
                Ok((0..n).map(|k| r[0] * step.powi(k as i32)).collect())
            }
            (true, None, Some(r)) => Err(Error::invalid(
                o,
                "transmission.ratio_range",
                format!("{r:?}: expected two ratios above 0, the lowest gear's first and larger"),
            )),
            (true, Some(_), _) => Err(Error::invalid(
                o,
                "transmission.ratios",
                "a CVT takes ratio_range, not ratios",
            )),
            (true, None, None) => Err(Error::invalid(
                o,
                "transmission.ratio_range",
                "missing: a CVT needs its ratio range",
            )),
        }
    }

    /// The torque converter, checked (`None`: the kind has none or the file says so); its
    /// lockup speed through `driveline` to the final drive's input.
    fn converter(&self, o: &str, kind: &Kind, driveline: &Driveline) -> Result<Option<Converter>> {
        if !self.converter.unwrap_or(kind.converter) {
            return Ok(None);
        }
        require_positive(
            o,
            "transmission.converter_k_factor_rpm_per_sqrt_nm",
            self.converter_k_factor_rpm_per_sqrt_nm,
        )?;
        let tr = self.converter_stall_torque_ratio;
        if !(tr.is_finite() && tr >= 1.0) {
            return Err(Error::invalid(
                o,
                "transmission.converter_stall_torque_ratio",
                format!("{tr}: expected at least 1"),
            ));
        }
        let sr = self.converter_coupling_speed_ratio;
        if !(sr.is_finite() && sr > 0.0 && sr < 1.0) {
            return Err(Error::invalid(
                o,
                "transmission.converter_coupling_speed_ratio",
                format!("{sr}: expected more than 0, less than 1"),
            ));
        }
        let v = self.lockup_speed_kmh;
        if !(v.is_finite() && v >= 0.0) {
            return Err(Error::invalid(
                o,
                "transmission.lockup_speed_kmh",
                format!("{v}: expected ≥ 0"),
            ));
        }
        let lockup_w_out = if self.lockup {
            v / 3.6 * driveline.gear_ratio / driveline.wheel_radius_m
        } else {
            f64::INFINITY
        };
        Ok(Some(Converter {
            k_factor: Converter::k_from_rpm(self.converter_k_factor_rpm_per_sqrt_nm),
            stall_torque_ratio: tr,
            coupling_speed_ratio: sr,
            lockup_w_out,
        }))
    }

    /// The gearbox for `engine` on `driveline`, checked.
    pub(crate) fn build(&self, o: &str, engine: &Engine, driveline: &Driveline) -> Result<Gearbox> {
        let kind = self.kind(o)?;
        let ratios = self.ratios(o, &kind)?;
        let efficiency = self.efficiency.unwrap_or(kind.efficiency);
        fraction(o, "transmission.efficiency", efficiency, false)?;
        let min_speed = self
            .min_speed_rpm
            .map(rad_s)
            .unwrap_or(kind.lugging * engine.idle_speed);
        require_positive(o, "transmission.min_speed_rpm", min_speed)?;
        if !(self.torque_reserve.is_finite() && (0.0..1.0).contains(&self.torque_reserve)) {
            return Err(Error::invalid(
                o,
                "transmission.torque_reserve",
                format!("{}: expected 0 to less than 1", self.torque_reserve),
            ));
        }
        let hysteresis = self
            .hysteresis
            .unwrap_or(if kind.continuous { 0.0 } else { HYSTERESIS });
        if !(hysteresis.is_finite() && hysteresis >= 0.0) {
            return Err(Error::invalid(
                o,
                "transmission.hysteresis",
                format!("{hysteresis}: expected ≥ 0"),
            ));
        }
        Ok(Gearbox {
            kind: kind.name,
            ratios,
            efficiency,
            min_speed,
            torque_reserve: self.torque_reserve,
            hysteresis,
            converter: self.converter(o, &kind, driveline)?,
        })
    }
}
