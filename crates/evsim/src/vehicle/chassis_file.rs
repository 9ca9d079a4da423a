//! The vehicle file's chassis sections: `[body]`, `[road_load]`, `[driveline]`, `[brakes]`,
//! `[aux]` and `[limits]`, each read and checked into the chassis's parts (`crate::chassis`).

use super::{Driveline, RegenBlend, RoadLoad};
use crate::error::{require_non_negative, require_positive, Error, Result};
use crate::files::check::fraction;
use crate::keys::schema::section;

section! {
    /// `[body]`: the test mass and the tyres' grip.
    #[derive(Debug, Clone)]
    pub(super) struct BodyFile, defaults BodyFileDefaults {
        pub(super) mass_kg: f64 => (required) ["kg", "> 0", Some((300.0, 40_000.0)), "test mass: the vehicle with its driver and load, as the road load was measured", Set("1927.8")];
        rotating_inertia_kg_m2: f64 => (default 0.0) ["kg·m²", "≥ 0", None, "inertia of the wheels and what turns with them at wheel speed (the motor's own is motor.rotor_inertia_kg_m2)", Set("0.0")];
        tyre_friction_coefficient: f64 => (default 0.9) ["", "> 0", Some((0.1, 1.3)), "tyre-road friction coefficient (0.9 dry asphalt, 0.5 wet, 0.1 ice)", Set("0.9")];
        driven_axle_weight_fraction: f64 => (default 1.0) ["", "more than 0, at most 1", Some((0.3, 1.0)), "share of the weight on the driven wheels (1 for all-wheel drive)", Set("1.0")];
    }
}

/// The road load's two forms.
const COAST: &str = "a coastdown road load (a_n, b_n_per_mps, c_n_per_mps2) or a physical one (drag_coefficient, frontal_area_m2, rolling_resistance_coefficient)";

section! {
    /// `[road_load]`: coastdown coefficients, or drag and rolling resistance.
    #[derive(Debug, Clone)]
    pub(super) struct RoadLoadFile, defaults RoadLoadFileDefaults {
        a_n: f64 => (alternative COAST) ["N", "finite", Some((10.0, 5_000.0)), "coastdown A: the constant term of the road-load force", Set("155.60")];
        b_n_per_mps: f64 => (alternative COAST) ["N/(m/s)", "finite (negative allowed while A + B·v + C·v² ≥ 0 up to top speed)", None, "coastdown B: the term proportional to speed", Set("0.86073")];
        c_n_per_mps2: f64 => (alternative COAST) ["N/(m/s)²", "finite (as B)", Some((0.05, 10.0)), "coastdown C: the term proportional to speed squared", Set("0.32942")];
        drag_coefficient: f64 => (alternative COAST) ["", "> 0", None, "aerodynamic drag coefficient C_d (drag_coefficient × frontal_area_m2 is typically 0.15 to 10 m²)", Commented("0.23")];
        frontal_area_m2: f64 => (alternative COAST) ["m²", "> 0", None, "frontal area A", Commented("2.22")];
        rolling_resistance_coefficient: f64 => (alternative COAST) ["", "≥ 0", Some((0.003, 0.03)), "rolling resistance coefficient C_rr", Commented("0.0085")];
        air_density_kg_m3: f64 => (given_or 1.2) ["kg/m³", "> 0", Some((0.7, 1.5)), "air density, for a physical road load only", Commented("1.2")];
    }
}

section! {
    /// `[driveline]`: the final drive and the wheels.
    #[derive(Debug, Clone)]
    pub(super) struct DrivelineFile, defaults DrivelineFileDefaults {
        gear_ratio: f64 => (required) ["", "> 0", Some((1.0, 40.0)), "overall ratio, motor speed over wheel speed", Set("9.0")];
        wheel_radius_m: f64 => (required) ["m", "> 0", Some((0.15, 0.8)), "dynamic rolling radius of the tyres", Set("0.334")];
        efficiency: f64 => (required) ["", "more than 0, at most 1", Some((0.8, 1.0)), "efficiency of the gears and shafts, motor to wheels", Set("0.97")];
        regen_efficiency: f64 => (optional "the same as efficiency") ["", "more than 0, at most 1", Some((0.8, 1.0)), "efficiency from the wheels back to the motor", Commented("0.97")];
    }
}

section! {
    /// `[brakes]`: how the braking is shared between regeneration and friction.
    #[derive(Debug, Clone)]
    pub(super) struct BrakesFile, defaults BrakesFileDefaults {
        regen_max_fraction: f64 => (default 1.0) ["", "0 to 1", None, "the most of the braking the motor takes; friction brakes the rest", Set("1.0")];
        regen_zero_speed_kmh: f64 => (default 3.0) ["km/h", "≥ 0", None, "below this speed the friction brakes take all the braking", Set("3.0")];
        regen_full_speed_kmh: f64 => (default 12.0) ["km/h", "above regen_zero_speed_kmh", None, "from this speed regeneration takes its full share (linear in between)", Set("12.0")];
    }
}

section! {
    /// `[aux]`: the auxiliaries' draw.
    #[derive(Debug, Clone)]
    pub(super) struct AuxFile, defaults AuxFileDefaults {
        pub(super) power_w: f64 => (default 0.0) ["W", "≥ 0", Some((0.0, 20_000.0)), "constant auxiliary draw from the pack (12 V loads, controllers)", Set("250.0")];
    }
}

section! {
    /// `[limits]`: what the car's own controller holds it to.
    #[derive(Debug, Clone)]
    pub(super) struct LimitsFile, defaults LimitsFileDefaults {
        top_speed_kmh: f64 => (optional "none: as fast as the drive train goes") ["km/h", "> 0", Some((60.0, 420.0)), "the speed the car's controller limits it to (its governor): forward runs and `evsim perf` hold it there; a backward run follows its trace whatever it asks", Set("233.4")];
    }
}

impl LimitsFile {
    /// The top speed the controller holds, m/s (infinite without a limiter).
    pub(super) fn top_speed_mps(&self, o: &str) -> Result<f64> {
        match self.top_speed_kmh {
            None => Ok(f64::INFINITY),
            Some(v) => {
                require_positive(o, "limits.top_speed_kmh", v)?;
                Ok(v / 3.6)
            }
        }
    }
}

impl BodyFile {
    /// Checks the section.
    pub(super) fn check(&self, o: &str) -> Result<()> {
        require_positive(o, "body.mass_kg", self.mass_kg)?;
        require_non_negative(
            o,
            "body.rotating_inertia_kg_m2",
            self.rotating_inertia_kg_m2,
        )?;
        require_positive(
            o,
            "body.tyre_friction_coefficient",
            self.tyre_friction_coefficient,
        )?;
        fraction(
            o,
            "body.driven_axle_weight_fraction",
            self.driven_axle_weight_fraction,
            false,
        )
    }

    /// The mass the road's force accelerates: the test mass, and the wheels' and the drive's
    /// rotors' inertia (`rotor_kg_m2` at the drive's shaft, through the final drive) at the
    /// wheels' radius.
    pub(super) fn inertial_mass_kg(&self, d: &Driveline, rotor_kg_m2: f64) -> f64 {
        let r = d.wheel_radius_m;
        self.mass_kg
            + (self.rotating_inertia_kg_m2 + rotor_kg_m2 * d.gear_ratio * d.gear_ratio) / (r * r)
    }

    /// The grip's share of the weight: friction on the driven axle.
    pub(super) fn grip(&self) -> f64 {
        self.tyre_friction_coefficient * self.driven_axle_weight_fraction
    }
}

impl DrivelineFile {
    /// The final drive and wheels.
    pub(super) fn build(&self, o: &str) -> Result<Driveline> {
        require_positive(o, "driveline.gear_ratio", self.gear_ratio)?;
        require_positive(o, "driveline.wheel_radius_m", self.wheel_radius_m)?;
        fraction(o, "driveline.efficiency", self.efficiency, false)?;
        let regen_efficiency = self.regen_efficiency.unwrap_or(self.efficiency);
        fraction(o, "driveline.regen_efficiency", regen_efficiency, false)?;
        Ok(Driveline {
            gear_ratio: self.gear_ratio,
            wheel_radius_m: self.wheel_radius_m,
            efficiency: self.efficiency,
            regen_efficiency,
        })
    }
}

impl BrakesFile {
    /// The braking blend.
    pub(super) fn build(&self, o: &str) -> Result<RegenBlend> {
        let b = self;
        fraction(o, "brakes.regen_max_fraction", b.regen_max_fraction, true)?;
        require_non_negative(o, "brakes.regen_zero_speed_kmh", b.regen_zero_speed_kmh)?;
        if !(b.regen_full_speed_kmh.is_finite() && b.regen_full_speed_kmh > b.regen_zero_speed_kmh)
        {
            return Err(Error::invalid(
                o,
                "brakes.regen_full_speed_kmh",
                format!(
                    "found {}, expected a speed above brakes.regen_zero_speed_kmh ({})",
                    b.regen_full_speed_kmh, b.regen_zero_speed_kmh
                ),
            ));
        }
        Ok(RegenBlend {
            max_fraction: b.regen_max_fraction,
            zero_speed_mps: b.regen_zero_speed_kmh / 3.6,
            full_speed_mps: b.regen_full_speed_kmh / 3.6,
        })
    }
}

impl RoadLoadFile {
    /// The road load, of either form.
    pub(super) fn build(&self, o: &str) -> Result<RoadLoad> {
        let coast = [self.a_n, self.b_n_per_mps, self.c_n_per_mps2];
        let phys = [
            self.drag_coefficient,
            self.frontal_area_m2,
            self.rolling_resistance_coefficient,
        ];
        let any_coast = coast.iter().any(Option::is_some);
        let any_phys = phys.iter().any(Option::is_some) || self.air_density_kg_m3.is_some();
        match (any_coast, any_phys) {
            (true, false) => {
                let names = ["road_load.a_n", "road_load.b_n_per_mps", "road_load.c_n_per_mps2"];
                let mut v = [0.0; 3];
                for (k, (x, name)) in coast.iter().zip(names).enumerate() {
                    let x = x.ok_or_else(|| Error::invalid(o, name, "missing: coastdown road load needs a_n, b_n_per_mps and c_n_per_mps2"))?;
                    if !x.is_finite() {
                        return Err(Error::invalid(o, name, format!("found {x}, expected a finite number")));
                    }
                    v[k] = x;
                }
                Ok(RoadLoad::Coastdown { a_n: v[0], b_n_per_mps: v[1], c_n_per_mps2: v[2] })
            }
            (false, true) => {
                let names = ["road_load.drag_coefficient", "road_load.frontal_area_m2", "road_load.rolling_resistance_coefficient"];
                let mut v = [0.0; 3];
                for (k, (x, name)) in phys.iter().zip(names).enumerate() {
                    let x = x.ok_or_else(|| Error::invalid(o, name, "missing: physical road load needs drag_coefficient, frontal_area_m2 and rolling_resistance_coefficient"))?;
                    require_non_negative(o, name, x)?;
                    v[k] = x;
                }
                let rho = self
                    .air_density_kg_m3
                    .unwrap_or_else(RoadLoadFileDefaults::air_density_kg_m3);
                require_positive(o, "road_load.air_density_kg_m3", rho)?;
                Ok(RoadLoad::Physical { drag_area_m2: v[0] * v[1], rolling_resistance_coefficient: v[2], air_density_kg_m3: rho })
            }
            (true, true) => Err(Error::invalid(o, "road_load", "give either coastdown coefficients (a_n, b_n_per_mps, c_n_per_mps2) or physical ones (drag_coefficient, frontal_area_m2, rolling_resistance_coefficient), not both")),
            (false, false) => Err(Error::invalid(o, "road_load", "is empty: give a_n, b_n_per_mps, c_n_per_mps2 or drag_coefficient, frontal_area_m2, rolling_resistance_coefficient")),
        }
    }
}
