//! Lumped thermal models: a node of one temperature (the pack, the cabin) exchanging heat with
//! others through conductances, heated by its sources; the pack's resistance by temperature; the
//! cabin's conductance to ambient by speed. Temperatures in °C (differences in K), powers in W,
//! heat capacities in J/K, conductances in W/K.
//!
//! A node's step is the exact solution of its linear equation over the step with the inputs held
//! (`C·dT/dt = Q + Σ G_i·(T_i − T)`), so a step of any length is the limit of many short ones,
//! and the heat each link carries over the step is its exact integral: the books close.

pub mod conditioning;
pub mod hvac;

#[cfg(test)]
mod tests;

/// Where a thermal run starts and what it runs in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ambient {
    /// Ambient temperature, °C.
    pub ambient_c: f64,
    /// The pack's and the cabin's temperature at the start, °C (`None`: soaked at ambient).
    pub soak_c: Option<f64>,
}

pub use conditioning::{ConditioningFlows, PackConditioning};
pub use hvac::{HeatSource, Hvac, HvacFlows};

/// 0 °C in kelvin.
pub const KELVIN_AT_0C: f64 = 273.15;

/// The molar gas constant, J/(mol·K) (exact since the 2019 SI).
pub const GAS_CONSTANT_J_PER_MOL_K: f64 = 8.314_462_618;

/// A link of a node to a body at a held temperature: (conductance W/K, its temperature °C).
pub type Link = (f64, f64);

/// A node's step of `dt` s from `t0` (°C), with heat capacity `c` (J/K, > 0), a source of
/// `heat_w` and `links`, all held over the step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NodeStep {
    /// The temperature at the step's end, °C.
    pub end_c: f64,
    /// The step's mean temperature (the integral of T over the step, / dt), °C: what each link's
    /// heat follows from.
    pub mean_c: f64,
}

impl NodeStep {
    /// The exact step: with `G = Σ G_i` and the equilibrium `T_eq = (Q + Σ G_i·T_i)/G`,
    /// `T(dt) = T_eq + (T0 − T_eq)·e^(−G·dt/C)`; with no link, `T0 + Q·dt/C`.
    pub fn exact(t0: f64, c: f64, heat_w: f64, links: &[Link], dt: f64) -> Self {
        let g: f64 = links.iter().map(|l| l.0).sum();
        if g <= 0.0 || dt <= 0.0 {
            let end_c = t0 + heat_w * dt / c;
            return Self {
                end_c,
                mean_c: 0.5 * (t0 + end_c),
            };
        }
        let t_eq = (heat_w + links.iter().map(|&(gi, ti)| gi * ti).sum::<f64>()) / g;
        let x = g * dt / c;
        // 1 − e^(−x), without the cancellation of a small x.
        let decayed = -(-x).exp_m1();
        let end_c = t_eq + (t0 - t_eq) * (1.0 - decayed);
        // ∫ T dt / dt = T_eq + (T0 − T_eq)·(1 − e^(−x))/x.
        let mean_c = t_eq + (t0 - t_eq) * decayed / x;
        Self { end_c, mean_c }
    }

    /// The source that brings the node from `t0` to `target_c` over `dt` (the inverse of
    /// [`NodeStep::exact`]): with `x = G·dt/C`, `T_eq = (target − T0·e^(−x)) / (1 − e^(−x))` and
    /// `Q = G·T_eq − Σ G_i·T_i`; with no link, `C·(target − T0)/dt`.
    pub fn heat_to_reach(t0: f64, c: f64, target_c: f64, links: &[Link], dt: f64) -> f64 {
        let g: f64 = links.iter().map(|l| l.0).sum();
        if g <= 0.0 {
            return c * (target_c - t0) / dt;
        }
        let x = g * dt / c;
        let decayed = -(-x).exp_m1();
        let t_eq = t0 + (target_c - t0) / decayed;
        g * t_eq - links.iter().map(|&(gi, ti)| gi * ti).sum::<f64>()
    }

    /// The heat a link of conductance `g` to a body at `other_c` brings the node over `dt`, J.
    pub fn link_heat_j(&self, g: f64, other_c: f64, dt: f64) -> f64 {
        g * (other_c - self.mean_c) * dt
    }
}

/// A lumped pack: its heat capacity, its links to ambient and to the cabin, and how its
/// resistance rises in the cold.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PackThermal {
    /// Heat capacity, J/K (cell mass × specific heat, with the pack's structure).
    pub heat_capacity_j_per_k: f64,
    /// Conductance to ambient, W/K.
    pub conductance_to_ambient_w_per_k: f64,
    /// Conductance to the cabin, W/K.
    pub conductance_to_cabin_w_per_k: f64,
    /// Activation energy of the resistance's Arrhenius law, J/mol.
    pub activation_energy_j_per_mol: f64,
    /// The temperature at which the pack's resistances are given, °C.
    pub reference_c: f64,
}

impl PackThermal {
    /// The factor on the pack's resistances at `t_c` (°C): the Arrhenius law
    /// `exp(E_a/R · (1/T − 1/T_ref))`, 1 at the reference temperature, rising in the cold.
    pub fn resistance_factor(&self, t_c: f64) -> f64 {
        let (t, t_ref) = (t_c + KELVIN_AT_0C, self.reference_c + KELVIN_AT_0C);
        (self.activation_energy_j_per_mol / GAS_CONSTANT_J_PER_MOL_K * (1.0 / t - 1.0 / t_ref))
            .exp()
    }

    /// The pack's step of `dt` s from `t0` with `heat_w` of losses (the circuit's), ambient at
    /// `ambient_c`, the cabin at `cabin_c`, the coolant's link `coolant` (conductance and
    /// temperature; `(0, 0)` without a coolant loop), and `conditioning_w` from a heater (> 0)
    /// or a chiller (< 0).
    #[allow(clippy::too_many_arguments)]
    pub fn step(
        &self,
        t0: f64,
        heat_w: f64,
        conditioning_w: f64,
        ambient_c: f64,
        cabin_c: f64,
        coolant: Link,
        dt: f64,
    ) -> NodeStep {
        NodeStep::exact(
            t0,
            self.heat_capacity_j_per_k,
            heat_w + conditioning_w,
            &self.links(ambient_c, cabin_c, coolant),
            dt,
        )
    }

    /// The pack's links: to ambient, to the cabin, and the coolant's.
    pub fn links(&self, ambient_c: f64, cabin_c: f64, coolant: Link) -> [Link; 3] {
        [
            (self.conductance_to_ambient_w_per_k, ambient_c),
            (self.conductance_to_cabin_w_per_k, cabin_c),
            coolant,
        ]
    }
}

/// A coolant loop: one lumped node (the coolant, the drive units' and the pump's masses) heated
/// by the drive's losses (the motors' and the inverters'), linked to the pack through its cold
/// plate and to ambient through the radiator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coolant {
    /// Heat capacity, J/K.
    pub heat_capacity_j_per_k: f64,
    /// Conductance to the pack, W/K.
    pub conductance_to_pack_w_per_k: f64,
    /// The radiator's conductance to ambient, W/K.
    pub radiator_w_per_k: f64,
}

impl Coolant {
    /// The coolant's step of `dt` s from `t0` with the drive's losses `heat_w`, ambient at
    /// `ambient_c` and the pack at `pack_c`.
    pub fn step(&self, t0: f64, heat_w: f64, ambient_c: f64, pack_c: f64, dt: f64) -> NodeStep {
        NodeStep::exact(
            t0,
            self.heat_capacity_j_per_k,
            heat_w,
            &[
                (self.radiator_w_per_k, ambient_c),
                (self.conductance_to_pack_w_per_k, pack_c),
            ],
            dt,
        )
    }
}

/// Air at 273 K and 1 atm, for the cabin's outer film: thermal conductivity W/(m·K), kinematic
/// viscosity m²/s and Prandtl number (Incropera & DeWitt, Fundamentals of Heat and Mass
/// Transfer, 6th ed., table A.4, interpolated between its 250 K and 300 K rows).
pub const AIR: (f64, f64, f64) = (0.0241, 1.349e-5, 0.714);

/// Air's specific heat at constant pressure, J/(kg·K) (the same table, 1.006 kJ/(kg·K) at 250 K
/// and 1.007 at 300 K).
pub const AIR_CP_J_PER_KG_K: f64 = 1006.0;

/// The speed from which the cabin's film is forced convection's, m/s (2 mph).
pub const MOVING_MPS: f64 = 0.894_08;

/// The Reynolds number at which a flat plate's boundary layer turns turbulent.
pub const RE_TRANSITION: f64 = 5e5;

/// A lumped cabin: its heat capacity and its conductance to ambient, through the shell in series
/// with the outer film, which forced convection thickens with speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cabin {
    /// Heat capacity of the air, seats and trim, J/K.
    pub heat_capacity_j_per_k: f64,
    /// The shell's (glass, panels, insulation) heat transfer coefficient, W/(m²·K).
    pub shell_w_per_m2_k: f64,
    /// The outer film's coefficient at rest (natural convection), W/(m²·K).
    pub film_at_rest_w_per_m2_k: f64,
    /// Length along the flow, m.
    pub length_m: f64,
    /// Area exchanging heat with ambient, m².
    pub area_m2: f64,
    /// Outside air the HVAC's blower draws through the cabin while it runs (the rest of its flow
    /// recirculated), kg/s: it leaves at the cabin's temperature, a conductance `ṁ·c_p` to
    /// ambient beside the shell's.
    pub fresh_air_kg_per_s: f64,
}

impl Cabin {
    /// The outer film's coefficient at `speed_mps`: below [`MOVING_MPS`], the one given for
    /// rest; moving, a flat plate's mean over its length, `Nu = 0.664·Re^(1/2)·Pr^(1/3)` in
    /// laminar flow and `(0.037·Re^(4/5) − 871)·Pr^(1/3)` once it turns turbulent at
    /// Re = 5·10⁵ (Incropera & DeWitt, 6th ed., eqs. 7.30 and 7.38), as FASTSim 3's lumped
    /// cabin takes them.
    pub fn film_w_per_m2_k(&self, speed_mps: f64) -> f64 {
        if speed_mps.abs() < MOVING_MPS {
            return self.film_at_rest_w_per_m2_k;
        }
        let (k, nu, pr) = AIR;
        let re = speed_mps.abs() * self.length_m / nu;
        let nusselt = if re < RE_TRANSITION {
            0.664 * re.sqrt()
        } else {
            0.037 * re.powf(0.8) - 871.0
        } * pr.cbrt();
        nusselt * k / self.length_m
    }

    /// The conductance to ambient at `speed_mps`, W/K: the shell and the film in series.
    pub fn conductance_w_per_k(&self, speed_mps: f64) -> f64 {
        let film = self.film_w_per_m2_k(speed_mps);
        self.area_m2 / (1.0 / self.shell_w_per_m2_k + 1.0 / film)
    }

    /// The fresh air's conductance to ambient while the HVAC runs, `ṁ·c_p`, W/K (0 parked with
    /// the key off, when the blower stops).
    pub fn ventilation_w_per_k(&self) -> f64 {
        self.fresh_air_kg_per_s * AIR_CP_J_PER_KG_K
    }

    /// The cabin's step of `dt` s from `t0` at `speed_mps` with the HVAC running (the fresh air
    /// drawn), with `heat_w` from its sources (the HVAC's heat, negative when it cools; the sun,
    /// the occupants), ambient at `ambient_c` and the pack's link (`pack`: its conductance and
    /// temperature).
    pub fn step(
        &self,
        t0: f64,
        speed_mps: f64,
        heat_w: f64,
        ambient_c: f64,
        pack: Link,
        dt: f64,
    ) -> NodeStep {
        NodeStep::exact(
            t0,
            self.heat_capacity_j_per_k,
            heat_w,
            &[
                (
                    self.conductance_w_per_k(speed_mps) + self.ventilation_w_per_k(),
                    ambient_c,
                ),
                pack,
            ],
            dt,
        )
    }
}
