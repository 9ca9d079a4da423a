//! The keys of the sizing file (`sizing::spec`, `evsim size`).

use super::files::key;
use super::Example::{Commented, Set};
use super::Key;
use super::Need::{Default, Optional, Required};

pub(super) const SIZING: &[Key] = &[
    key("vehicle", "", Required, "a vehicle file's path, relative to this file", "the base vehicle: every key the variables and the mass model do not set", Set("\"vehicle.toml\"")),
    key("objective", "", Default("\"mass\""), "\"mass\", \"cost\", \"consumption\" or \"pareto\"", "what the search minimises (consumption: battery Wh/km on objective_cycle; pareto: the front over the two criteria of `pareto`, its knee chosen)", Set("\"mass\"")),
    key("objective_cycle", "", Optional("with a consumption objective only"), "a built-in cycle or a CSV path", "the cycle of a consumption objective (or Pareto axis)", Commented("\"udds\"")),
    key("pareto", "", Optional("with objective = \"pareto\" only"), "two different of \"mass\", \"cost\", \"consumption\", \"range\"", "the front's two criteria (range: the range requirement's, maximised)", Commented("[\"mass\", \"range\"]")),
    key("levels", "", Default("9"), "2 to 65", "a continuous variable's values on the search's grid (a Pareto front's resolution)", Commented("9")),
    key("requirements.range_km", "km", Optional("no range asked for"), "> 0", "the least range on range_cycle", Set("500.0")),
    key("requirements.range_cycle", "", Optional("with range_km only; then required"), "a built-in cycle or a CSV path", "the range's cycle, driven from full to the bottom of the window", Set("\"udds\"")),
    key("requirements.range_basis", "", Default("\"unadjusted\""), "\"unadjusted\" or \"label\"", "the range as `evsim run` reports it, or the label's (0.7 times it)", Commented("\"label\"")),
    key("requirements.zero_to_100_kmh_max_s", "s", Optional("not asked for"), "> 0", "the longest 0-100 km/h at full throttle", Set("6.0")),
    key("requirements.top_speed_min_kmh", "km/h", Optional("not asked for"), "> 0", "the lowest top speed", Commented("180.0")),
    key("requirements.grade_pct", "%", Optional("not asked for"), "> 0; with grade_speed_kmh", "a grade held for 10 s at grade_speed_kmh", Commented("30.0")),
    key("requirements.grade_speed_kmh", "km/h", Optional("with grade_pct only; then required"), "> 0", "the speed the grade is held at", Commented("10.0")),
    key("requirements.max_mass_kg", "kg", Optional("no limit"), "> 0", "the heaviest design", Commented("2100.0")),
    key("requirements.follow_cycle", "", Optional("not asked for"), "a built-in cycle or a CSV path", "a cycle followed forward-facing (the default driver, 0.1 s) within the EPA's ±2 mph band", Commented("\"us06\"")),
    key("requirements.battery_power_margin_pct", "%", Optional("not asked for"), "above -100", "the least margin of the pack's 10 s power at the bottom of its window (soc_min) over the most the drive draws at full torque", Commented("10.0")),
    key("variable[].key", "", Required, "a numeric key of the base vehicle (`evsim keys vehicle`), not the mass model's key", "a design variable ([[variable]], once per key)", Set("\"battery.cells_parallel\"")),
    key("variable[].min", "", Required, "finite, below max", "its lowest value (in the key's unit)", Set("30")),
    key("variable[].max", "", Required, "finite", "its highest value", Set("60")),
    key("variable[].step", "", Optional("continuous"), "> 0, within the bounds", "a discrete variable's step (values min + k·step)", Set("2")),
    key("mass_model.mass_key", "", Default("\"body.mass_kg\""), "a numeric vehicle key", "the key the design's mass is written to", Commented("\"body.mass_kg\"")),
    key("mass_model.glider_kg", "kg", Required, "> 0", "everything the variables do not size (body, interior, driver and load as tested)", Set("1250.0")),
    key("mass_model.compounding", "", Default("0.0"), "0 to 0.9", "secondary mass (structure, suspension, brakes) per kg of the vehicle: the mass is the fixed point of m = glider + Σ terms + compounding·m", Set("0.1")),
    key("mass_model.per_unit[].key", "", Required, "a variable's key or a numeric key of the base vehicle", "a mass term ([[mass_model.per_unit]])", Set("\"battery.cells_parallel\"")),
    key("mass_model.per_unit[].kg_per_unit", "kg", Required, "≥ 0", "kg per unit of the key's value", Set("10.4")),
    key("cost[].key", "", Required, "a variable's key or a numeric key of the base vehicle", "a cost term ([[cost]]; with a cost objective or axis only)", Commented("\"battery.cells_parallel\"")),
    key("cost[].per_unit", "", Required, "≥ 0", "cost per unit of the key's value", Commented("1400.0")),
    key("energy_management.cycle", "", Optional("the consumption objective's cycle, else range_cycle"), "a built-in cycle or a CSV path", "the cycle whose battery Wh/km the second stage minimises at the chosen size ([energy_management]: optional)", Commented("\"udds\"")),
    key("energy_management.mode", "", Default("\"backward\""), "\"backward\" or \"forward\" (needed for the DC drive's gain-loop keys)", "how that cycle runs", Commented("\"backward\"")),
    key("energy_management.levels", "", Default("5"), "2 to 33", "a continuous control key's values on the stage's grid", Commented("5")),
    key("energy_management.variable[].key", "", Required, "a numeric vehicle key that no variable or mass term names", "a control key ([[energy_management.variable]]): regeneration blending, the gain loop's gains", Commented("\"brakes.regen_full_speed_kmh\"")),
    key("energy_management.variable[].min", "", Required, "finite, below max", "its lowest value", Commented("5.0")),
    key("energy_management.variable[].max", "", Required, "finite", "its highest value", Commented("20.0")),
    key("energy_management.variable[].step", "", Optional("continuous"), "> 0, within the bounds", "a discrete control key's step", Commented("1.0")),
];
