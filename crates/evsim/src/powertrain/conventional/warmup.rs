//! The engine's warm-up: one lumped thermal node (block, oil and coolant) whose temperature sets
//! the friction, so that a cold start costs fuel that a hot one does not.
//!
//! - Friction rises with the oil's viscosity: `fmep(T) = fmep_warm · (ν(T)/ν(T_warm))^n`, the
//!   form of Shayler, Leong and Murphy's cold-friction model (ASME J. Eng. Gas Turbines Power
//!   127, 2005: rubbing friction scales as viscosity to a power of about 0.24 in mixed and
//!   hydrodynamic lubrication). The viscosity follows an Arrhenius law, `ν ∝ exp(B/T)`, with
//!   `B` from an SAE 5W-30 oil's typical 62 cSt at 40 °C and 10.5 cSt at 100 °C (its grade
//!   allows 9.3 to 12.5 at 100 °C, SAE J300): `B = ln(62/10.5) / (1/313.15 − 1/373.15)` =
//!   3,459 K. At 24 °C the friction is then 1.66 times the warm engine's at 90 °C, at −7 °C
//!   2.29 times: Shayler's measured 20 °C and −10 °C figures are about 1.6 and 2.5.
//! - The node (the block, its oil and coolant; its heat capacity and the viscosity exponent are
//!   fitted on the EPA list's training makers to each car's cold-start bag: see
//!   `file::THERMAL_MASS_KJ_PER_K_L`) gains a share of the fuel's energy (the coolant's and oil's share of the heat,
//!   friction included: 25 to 35 % at part load, Heywood, *Internal Combustion Engine
//!   Fundamentals*, §12.1) and loses heat to the air around it through a conductance; the
//!   thermostat holds it at its warm temperature once there (the radiator takes the rest).
//!
//! A run starts warm, except on the FTP-75 (a cold-start test after a 12 to 36 h soak at 20 to
//! 30 °C, 40 CFR 86.132: the engine at the middle of that, [`FTP_SOAK_C`]) and where the run
//! names an ambient or a soak temperature (the engine soaked at it).

/// 0 °C in kelvin.
const KELVIN: f64 = 273.15;

/// The oil viscosity's Arrhenius temperature, K (see the module's description).
pub const OIL_VISCOSITY_K: f64 = 3_459.0;

/// The FTP-75's soak temperature, °C (75 °F, the middle of 68 to 86 °F).
pub const FTP_SOAK_C: f64 = 23.9;

/// The warm-up's parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Warmup {
    /// The thermostat's temperature, °C: the engine's when warm.
    pub warm_c: f64,
    /// The node's heat capacity, J/K.
    pub heat_capacity_j_per_k: f64,
    /// The share of the fuel's energy the node gains.
    pub heat_share: f64,
    /// Its conductance to the air around it, W/K.
    pub loss_w_per_k: f64,
    /// The power of the viscosity ratio the friction scales by.
    pub friction_exponent: f64,
}

/// The node in a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Node {
    /// Its temperature, °C.
    pub engine_c: f64,
    /// Its temperature at the start, °C.
    pub start_c: f64,
    /// The air around it, °C.
    pub air_c: f64,
    /// When the thermostat first opened, s from the start (`None`: not yet).
    pub warm_after_s: Option<f64>,
}

impl Warmup {
    /// The node at the start: soaked at `soak_c`, or warm (`None`).
    pub fn start(&self, soak_c: Option<f64>) -> Node {
        let t = soak_c.map_or(self.warm_c, |t| t.min(self.warm_c));
        Node {
            engine_c: t,
            start_c: t,
            air_c: soak_c.unwrap_or(FTP_SOAK_C),
            warm_after_s: soak_c.is_none().then_some(0.0),
        }
    }

    /// The friction's factor over the warm engine's at `engine_c`, °C (1 when warm).
    pub fn friction_factor(&self, engine_c: f64) -> f64 {
        if engine_c >= self.warm_c {
            return 1.0;
        }
        let inv = |c: f64| 1.0 / (c + KELVIN);
        // libm's exp, not the platform's: the same bits natively and in the browser, where one
        // last digit of friction can change a gear chosen at the margin and the run after it.
        libm::exp(OIL_VISCOSITY_K * (inv(engine_c) - inv(self.warm_c)) * self.friction_exponent)
    }

    /// Steps `node` over `h` s ending at time `t` s from the start, the engine burning
    /// `fuel_w`: explicit Euler, the thermostat capping it at the warm temperature.
    pub fn step(&self, node: &mut Node, fuel_w: f64, h: f64, t: f64) {
        if node.engine_c >= self.warm_c {
            return;
        }
        let gain = self.heat_share * fuel_w - self.loss_w_per_k * (node.engine_c - node.air_c);
        node.engine_c += h * gain / self.heat_capacity_j_per_k;
        if node.engine_c >= self.warm_c {
            node.engine_c = self.warm_c;
            node.warm_after_s.get_or_insert(t);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn warmup() -> Warmup {
        Warmup {
            warm_c: 90.0,
            heat_capacity_j_per_k: 25e3,
            heat_share: 0.3,
            loss_w_per_k: 15.0,
            friction_exponent: 0.24,
        }
    }

    /// The viscosity law by hand: 62/10.5 between 40 and 100 °C; the friction factor at 24 °C
    /// exp(3459 · (1/297.15 − 1/363.15) · 0.24) = exp(0.50784) = 1.6617; 1 when warm.
    #[test]
    fn friction_by_the_oils_viscosity() {
        let ratio = (OIL_VISCOSITY_K * (1.0 / 313.15 - 1.0 / 373.15)).exp();
        assert!((ratio - 62.0 / 10.5).abs() < 0.01, "{ratio}");
        let w = warmup();
        assert!((w.friction_factor(24.0) - 1.6617).abs() < 1e-3);
        assert_eq!(w.friction_factor(90.0), 1.0);
        assert_eq!(w.friction_factor(95.0), 1.0);
        assert!(w.friction_factor(-7.0) > 2.2 && w.friction_factor(-7.0) < 2.4);
    }

    /// Heated at 20 kW of fuel from 24 °C: a gain of 0.3·20,000 − 15·(T − 24) W into 25 kJ/K,
    /// whose exact solution reaches 90 °C at t = −(C/UA)·ln(1 − 66·UA/6000) = 300.5 s; small
    /// steps of explicit Euler come to it, and the thermostat holds it there.
    #[test]
    fn the_node_warms_to_its_thermostat() {
        let w = warmup();
        let mut n = w.start(Some(24.0));
        assert_eq!((n.engine_c, n.warm_after_s), (24.0, None));
        let h = 0.01;
        let mut t = 0.0;
        while t < 400.0 {
            t += h;
            w.step(&mut n, 20e3, h, t);
        }
        let exact = -(25e3 / 15.0) * (1.0 - 66.0 * 15.0 / 6000.0_f64).ln();
        assert!(
            (n.warm_after_s.unwrap() - exact).abs() < 0.1,
            "{n:?} {exact}"
        );
        assert_eq!(n.engine_c, 90.0);
        // Warm from the start: already there, and nothing moves.
        let warm = w.start(None);
        assert_eq!((warm.engine_c, warm.warm_after_s), (90.0, Some(0.0)));
    }
}
