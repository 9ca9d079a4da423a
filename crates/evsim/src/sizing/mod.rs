//! Sizing a vehicle to its requirements: the battery, motor and gearing (any numeric keys)
//! that meet a cycle's range, an acceleration, a top speed and a grade at the least mass, cost
//! or consumption, the mass a fixed point of the components' sizes (`evsim size`).

pub mod control;
pub mod evaluate;
pub mod margins;
pub mod objective;
pub mod pareto;
pub mod search;
pub mod spec;
mod variable;

pub use control::{ControlResult, EnergyManagement};
pub use evaluate::{Check, Design, Evaluator, MASS_TOLERANCE_KG};
pub use margins::{margins, Margins};
pub use objective::{Criterion, Objective};
pub use pareto::Front;
pub use search::{size, Sizing, Unmet};
pub use spec::{Requirements, SizingSpec, Variable};

/// What `sizing.json` holds: the spec and its base vehicle, the variables' keys, whether a
/// design is feasible, the best design (each requirement's value and margin, its mass and
/// breakdown, the fixed point's iterations), what no design meets, the evaluations, the grid,
/// the refinements and rounds, the Pareto front and the energy-management stage, and the
/// search's time (`seconds`).
pub fn report(
    spec_name: &str,
    spec: &SizingSpec,
    sizing: &Sizing,
    seconds: f64,
) -> serde_json::Value {
    serde_json::json!({
        "spec": spec_name,
        "vehicle": spec.vehicle_file.display().to_string(),
        "keys": sizing.keys,
        "feasible": sizing.best.is_some(),
        "best": sizing.best,
        "unmet": sizing.unmet,
        "evaluations": sizing.evaluations,
        "grid": sizing.grid,
        "refinements": sizing.refinements,
        "rounds": sizing.rounds,
        "front": sizing.front,
        "energy_management": sizing.control,
        "seconds": seconds,
    })
}

/// The vehicle file of the chosen design: the base file with the variables' values and the
/// mass set (comments kept, `calibrate::set_in_text`), named as sized by `spec_name`, and a
/// closing comment with the values; an error where no design was feasible.
pub fn design_text(spec: &SizingSpec, sizing: &Sizing, spec_name: &str) -> crate::Result<String> {
    let Some(best) = &sizing.best else {
        return Err(crate::Error::invalid(
            &spec.origin,
            "requirements",
            "no design within the variables' bounds meets every requirement",
        ));
    };
    let mut values: Vec<(String, f64)> = sizing
        .keys
        .iter()
        .cloned()
        .zip(best.values.iter().copied())
        .collect();
    values.push((spec.mass.mass_key.clone(), best.mass_kg));
    if let Some(c) = &sizing.control {
        values.extend(c.keys.iter().cloned().zip(c.values.iter().copied()));
    }
    let text = crate::calibrate::set_in_text(&spec.vehicle_text, &values)?;
    // The top-level `name` (before the first section), as the sized design's.
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    for line in lines.iter_mut() {
        if line.trim_start().starts_with('[') {
            break;
        }
        let Ok(t) = toml::from_str::<toml::Table>(line) else {
            continue;
        };
        if let Some(name) = t.get("name").and_then(|n| n.as_str()) {
            let sized = format!("{name} sized by {spec_name}");
            *line = format!("name = {}", toml::Value::String(sized));
            break;
        }
    }
    let listed: Vec<String> = values.iter().map(|(k, v)| format!("{k} = {v}")).collect();
    Ok(format!(
        "{}\n\n# Sized by `evsim size {spec_name}`: {}.\n",
        lines.join("\n"),
        listed.join(", ")
    ))
}
