//! What the thermal tests share: the Model 3 with FASTSim 3.1.0's thermal Bolt's pack and
//! cabin, and the runs' settings.
#![allow(dead_code)]

pub use evsim::thermal::Ambient;
pub use evsim::{PreparedCycle, RunSpec, Vehicle};

pub const MODEL3: &str = include_str!("../../../../vehicles/tesla-model-3-lr-awd-2022.toml");

/// FASTSim 3.1.0's thermal Bolt's pack and cabin, with a resistance heater.
pub fn thermal(extra: &str) -> String {
    format!(
        "{MODEL3}\n[thermal]\nstep_s = 10.0\n\
         [thermal.pack]\nheat_capacity_j_per_k = 193522.0\nconductance_to_ambient_w_per_k = 58.28\n\
         conductance_to_cabin_w_per_k = 1.208\nactivation_energy_j_per_mol = 20000.0\n\
         [thermal.cabin]\nheat_capacity_j_per_k = 74366.5\nshell_w_per_m2_k = 15.03\n\
         film_at_rest_w_per_m2_k = 234.8\nlength_m = 5.703\narea_m2 = 10.07\n\
         [thermal.hvac]\nheating_capacity_w = 15000.0\ncooling_capacity_w = 5000.0\n\
         cooling_fraction_of_carnot = 0.1673\n{extra}"
    )
}

pub fn vehicle(text: &str, set: &[&str]) -> Vehicle {
    let set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
    Vehicle::from_toml_str("v", text, &set).unwrap()
}

pub fn udds() -> PreparedCycle {
    PreparedCycle::new(&evsim::cycle::resolve_cycle("udds").unwrap())
}

pub fn at(ambient_c: f64) -> Ambient {
    Ambient {
        ambient_c,
        soak_c: None,
    }
}

pub const NONE: RunSpec = RunSpec::backward();
