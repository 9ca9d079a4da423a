//! The vehicle file's keys (read by `vehicle::file`, `motor_file`, `inverter_file`,
//! `battery_file`). The template's values are the 2022 Model 3's (vehicles/).

use super::Example::{Commented, Set};
use super::Need::{Alternative, Default, Optional, Required};
use super::{key, Key};

const COAST: &str = "a coastdown road load (a_n, b_n_per_mps, c_n_per_mps2) or a physical one (drag_coefficient, frontal_area_m2, rolling_resistance_coefficient)";
const CAPACITY: &str = "capacity_kwh or capacity_ah";
const R0: &str = "resistance_ohm, or resistance_soc with resistance_table_ohm";

/// The sections only one kind of powertrain reads, with that kind.
const POWERTRAIN_SECTIONS: [(&str, &str); 5] = [
    ("motor", "electric"),
    ("inverter", "electric"),
    ("battery", "electric"),
    ("charger", "electric"),
    ("ideal", "ideal"),
];

/// Whether a file of `powertrain` reads the key at `path` (a key of the chassis, or of that
/// powertrain's sections).
pub(super) fn of_powertrain(path: &str, powertrain: &str) -> bool {
    let section = path.split(['.', '[']).next().unwrap_or_default();
    POWERTRAIN_SECTIONS
        .iter()
        .all(|&(s, kind)| s != section || kind == powertrain)
}

pub(super) const KEYS: &[Key] = &[
    key("name", "", Required, "text", None, "the vehicle's name, in outputs", Set("\"My sedan\"")),
    key("description", "", Optional("none"), "text", None, "free text", Commented("\"where the values come from\"")),
    key("powertrain", "", Default("\"electric\""), "\"electric\" or \"ideal\"", None, "what drives the wheels: a battery-electric drive ([motor], [inverter], [battery], [charger]), or an ideal drive of fixed efficiency ([ideal])", Commented("\"electric\"")),
    // [body]
    key("body.mass_kg", "kg", Required, "> 0", Some((300.0, 40_000.0)), "test mass: the vehicle with its driver and load, as the road load was measured", Set("1927.8")),
    key("body.rotating_inertia_kg_m2", "kg·m²", Default("0.0"), "≥ 0", None, "inertia of the wheels and what turns with them at wheel speed (the motor's own is motor.rotor_inertia_kg_m2)", Set("0.0")),
    key("body.tyre_friction_coefficient", "", Default("0.9"), "> 0", Some((0.1, 1.3)), "tyre-road friction coefficient (0.9 dry asphalt, 0.5 wet, 0.1 ice)", Set("0.9")),
    key("body.driven_axle_weight_fraction", "", Default("1.0"), "more than 0, at most 1", Some((0.3, 1.0)), "share of the weight on the driven wheels (1 for all-wheel drive)", Set("1.0")),
    // [road_load]
    key("road_load.a_n", "N", Alternative(COAST), "finite", Some((10.0, 5_000.0)), "coastdown A: the constant term of the road-load force", Set("155.60")),
    key("road_load.b_n_per_mps", "N/(m/s)", Alternative(COAST), "finite (negative allowed while A + B·v + C·v² ≥ 0 up to top speed)", None, "coastdown B: the term proportional to speed", Set("0.86073")),
    key("road_load.c_n_per_mps2", "N/(m/s)²", Alternative(COAST), "finite (as B)", Some((0.05, 10.0)), "coastdown C: the term proportional to speed squared", Set("0.32942")),
    key("road_load.drag_coefficient", "", Alternative(COAST), "> 0", None, "aerodynamic drag coefficient C_d (drag_coefficient × frontal_area_m2 is typically 0.15 to 10 m²)", Commented("0.23")),
    key("road_load.frontal_area_m2", "m²", Alternative(COAST), "> 0", None, "frontal area A", Commented("2.22")),
    key("road_load.rolling_resistance_coefficient", "", Alternative(COAST), "≥ 0", Some((0.003, 0.03)), "rolling resistance coefficient C_rr", Commented("0.0085")),
    key("road_load.air_density_kg_m3", "kg/m³", Default("1.2"), "> 0", Some((0.7, 1.5)), "air density, for a physical road load only", Commented("1.2")),
    // [driveline]
    key("driveline.gear_ratio", "", Required, "> 0", Some((1.0, 40.0)), "overall ratio, motor speed over wheel speed", Set("9.0")),
    key("driveline.wheel_radius_m", "m", Required, "> 0", Some((0.15, 0.8)), "dynamic rolling radius of the tyres", Set("0.334")),
    key("driveline.efficiency", "", Required, "more than 0, at most 1", Some((0.8, 1.0)), "efficiency of the gears and shafts, motor to wheels", Set("0.97")),
    key("driveline.regen_efficiency", "", Optional("the same as efficiency"), "more than 0, at most 1", Some((0.8, 1.0)), "efficiency from the wheels back to the motor", Commented("0.97")),
    // [motor]
    key("motor.type", "", Required, "\"map\" or \"dc\"", None, "an efficiency-map machine, or the paper's separately excited DC machine", Set("\"map\"")),
    key("motor.peak_power_kw", "kW", Required, "> 0", Some((1.0, 2_000.0)), "peak mechanical power (all machines together)", Set("300.0")),
    key("motor.peak_torque_nm", "N·m", Required, "> 0", None, "peak torque at the motor shaft", Set("510.0")),
    key("motor.max_speed_rpm", "rpm", Required, "> 0", None, "top motor speed", Set("18000.0")),
    key("motor.regen_peak_power_kw", "kW", Optional("the same as peak_power_kw"), "> 0", None, "peak regenerative (braking) power, map motors", Set("75.0")),
    key("motor.regen_peak_torque_nm", "N·m", Optional("the same as peak_torque_nm"), "> 0", None, "peak regenerative torque, map motors", Set("300.0")),
    key("motor.rotor_inertia_kg_m2", "kg·m²", Default("0.0"), "≥ 0", None, "rotor inertia, at motor speed (reflected through the gear ratio)", Commented("0.0")),
    key("motor.generic_map_power_kw", "kW", Optional("peak_power_kw"), "> 0", None, "the rating the generic loss map is scaled to (the continuous rating of a machine whose peak is short-term)", Set("211.0")),
    key("motor.machine", "", Default("\"permanent_magnet\""), "\"permanent_magnet\", \"induction\" or \"separately_excited\"", None, "the kind of machine the generic map models", Commented("\"permanent_magnet\"")),
    key("motor.loss_scale", "", Default("1.0"), "≥ 0", None, "a factor on every loss term of the generic map", Commented("1.0")),
    key("motor.inverter_linear_loss_fraction", "", Default("0.0"), "0 to 1", None, "the inverter's loss ∝ phase current (switching, an IGBT's knee), folded into the generic map: its share of each machine's peak power at its peak current (the current taken as the torque's share of the peak); then [inverter] is usually efficiency 1, and the ledger's motor line holds both", Commented("0.015")),
    key("motor.inverter_quadratic_loss_fraction", "", Default("0.0"), "0 to 1", None, "the inverter's resistive conduction loss ∝ current², folded into the generic map as the linear one", Commented("0.01")),
    key("motor.drag_in_road_load", "", Default("false"), "true or false; true needs a coastdown road load", None, "the coastdown was run with this drive turning unpowered, so its force already holds the machines' drag (their loss at zero torque: a PM rotor's iron loss, windage): the generic map then counts only the losses above it", Set("true")),
    key("motor.efficiency_speed_rpm", "rpm", Optional("the generic map"), "rising", None, "a measured map's speeds (with efficiency_torque_nm and efficiency)", Commented("[0.0, 6000.0, 12000.0, 18000.0]")),
    key("motor.efficiency_torque_nm", "N·m", Optional("the generic map"), "rising, ≥ 0", None, "a measured map's torques (|torque|: the map serves both directions)", Commented("[0.0, 250.0, 510.0]")),
    key("motor.efficiency", "", Optional("the generic map"), "more than 0, at most 1; one row per speed", None, "a measured map: efficiency at each speed (rows) and torque (columns)", Commented("[[0.80, 0.85, 0.84], [0.85, 0.95, 0.94], [0.85, 0.95, 0.93], [0.85, 0.94, 0.92]]")),
    key("motor.torque_constant_nm_per_a", "N·m/A", Optional("type = \"dc\" needs it"), "> 0", None, "DC machine: torque per armature ampere (= back-EMF per rad/s)", Commented("1.7")),
    key("motor.armature_resistance_ohm", "Ω", Optional("type = \"dc\" needs it"), "> 0", None, "DC machine: armature resistance", Commented("0.05")),
    key("motor.armature_inductance_h", "H", Optional("type = \"dc\" needs it"), "> 0", None, "DC machine: armature inductance", Commented("0.01")),
    key("motor.max_voltage_v", "V", Optional("what drives peak torque at top speed"), "> 0", None, "DC machine: the converter's highest armature voltage", Commented("400.0")),
    key("motor.current_loop_time_constant_s", "s", Default("0.005"), "> 0", None, "DC machine: time constant of the chopper's current loop", Commented("0.005")),
    key("motor.gain_controller.kp_per_v", "1/V", Required, "≥ 0", None, "DC machine, optional section: the paper's P-I loop of the converter gain K, proportional gain on the battery error", Commented("0.002")),
    key("motor.gain_controller.ki_per_v_s", "1/(V·s)", Required, "≥ 0", None, "integral gain", Commented("0.25")),
    key("motor.gain_controller.integrator_initial", "", Default("0.1"), "finite", None, "the integral term at the start", Commented("0.1")),
    key("motor.gain_controller.gain_min", "", Default("0.1"), "> 0", None, "the lowest gain K", Commented("0.1")),
    key("motor.unit[].machine", "", Required, "as motor.machine", None, "a drive of several machines (one [[motor.unit]] each): this one's kind", Commented("\"permanent_magnet\"")),
    key("motor.unit[].power_share", "", Required, "more than 0, at most 1; the shares sum to 1", None, "its share of the combined peak power and torque", Commented("0.6")),
    // [inverter]
    key("inverter.efficiency", "", Default("1.0"), "more than 0, at most 1", Some((0.8, 1.0)), "one efficiency for every power", Set("0.975")),
    key("inverter.efficiency_power_kw", "kW", Optional("one efficiency"), "rising, ≥ 0", None, "a map over |power| through the inverter (with efficiency_table)", Commented("[0.0, 10.0, 50.0, 300.0]")),
    key("inverter.efficiency_table", "", Optional("one efficiency"), "more than 0, at most 1", None, "the map's efficiencies", Commented("[0.90, 0.96, 0.98, 0.97]")),
    key("inverter.switching_loss_fraction", "", Optional("one efficiency"), "0 to 1", None, "a loss model instead (with conduction_loss_fraction and rated_power_kw): switching loss as a share of the power through it", Commented("0.012")),
    key("inverter.conduction_loss_fraction", "", Optional("one efficiency"), "0 to 1", None, "conduction loss (∝ current²) as a share of the power at rated_power_kw", Commented("0.01")),
    key("inverter.rated_power_kw", "kW", Optional("one efficiency"), "> 0", None, "the power at which conduction_loss_fraction applies", Commented("300.0")),
    key("inverter.standby_w", "W", Default("0.0"), "≥ 0", Some((0.0, 3_000.0)), "the drive's draw while the vehicle is on (gate drivers, controllers, coolant pump), served with the auxiliaries", Commented("0.0")),
    // [battery]
    key("battery.capacity_kwh", "kWh", Alternative(CAPACITY), "> 0", Some((0.5, 1_000.0)), "pack energy at the mean open-circuit voltage", Commented("82.0")),
    key("battery.capacity_ah", "Ah", Alternative(CAPACITY), "> 0", None, "capacity (of a cell, with cells_series and cells_parallel)", Set("4.8")),
    key("battery.cells_series", "", Optional("pack-level values"), "a whole number ≥ 1", None, "cells in series: then OCV, resistances, voltages and capacity_ah are a cell's", Set("96")),
    key("battery.cells_parallel", "", Optional("pack-level values"), "a whole number ≥ 1", None, "cells in parallel", Set("46")),
    key("battery.soc_initial", "", Required, "0 to 1", None, "state of charge at the start", Set("0.95")),
    key("battery.soc_min", "", Default("0.0"), "0 to 1, below soc_max", None, "the lowest state of charge used", Set("0.03")),
    key("battery.soc_max", "", Default("1.0"), "more than 0, at most 1", None, "the highest state of charge used (regeneration stops there)", Set("0.97")),
    key("battery.ocv_soc", "", Required, "rising, within 0 to 1", None, "the open-circuit voltage table's states of charge", Set("[0.0, 0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]")),
    key("battery.ocv_v", "V", Required, "> 0, one per ocv_soc", None, "open-circuit voltage at each ocv_soc", Set("[3.00, 3.30, 3.42, 3.52, 3.60, 3.66, 3.72, 3.80, 3.88, 3.96, 4.06, 4.18]")),
    key("battery.resistance_ohm", "Ω", Alternative(R0), "> 0", None, "series (ohmic) resistance R0", Set("0.020")),
    key("battery.resistance_soc", "", Alternative(R0), "rising, within 0 to 1", None, "a resistance table's states of charge", Commented("[0.0, 0.5, 1.0]")),
    key("battery.resistance_table_ohm", "Ω", Alternative(R0), "> 0", None, "R0 at each resistance_soc", Commented("[0.030, 0.020, 0.022]")),
    key("battery.rc_resistance_ohm", "Ω", Default("[]"), "> 0 each; 0, 1 or 2 values", None, "resistances of the RC pairs (polarisation)", Set("[0.010]")),
    key("battery.rc_capacitance_f", "F", Default("[]"), "> 0 each; one per rc_resistance_ohm", None, "capacitances of the RC pairs", Set("[3000.0]")),
    key("battery.max_discharge_current_a", "A", Optional("no limit"), "> 0", None, "discharge current limit (pack)", Commented("1200.0")),
    key("battery.max_charge_current_a", "A", Optional("no limit"), "> 0", None, "charge current limit (pack)", Commented("400.0")),
    key("battery.max_discharge_power_kw", "kW", Optional("no limit"), "> 0", None, "discharge power limit", Commented("350.0")),
    key("battery.max_charge_power_kw", "kW", Optional("no limit"), "> 0", None, "charge (regeneration) power limit", Commented("100.0")),
    key("battery.min_voltage_v", "V", Default("0.0"), "≥ 0", None, "lowest terminal voltage (a cell's, with cells_series)", Set("2.7")),
    key("battery.max_voltage_v", "V", Optional("no limit"), "> 0", None, "highest terminal voltage (a cell's, with cells_series)", Set("4.2")),
    // [ideal]: powertrain = "ideal"
    key("ideal.efficiency", "", Required, "more than 0, at most 1", None, "an ideal drive's efficiency from its store to the driven shaft (the final drive's input)", Commented("0.9")),
    key("ideal.regen_efficiency", "", Optional("the same as efficiency"), "more than 0, at most 1", None, "from the driven shaft back to the store while regenerating", Commented("0.9")),
    key("ideal.capacity_kwh", "kWh", Required, "> 0", Some((0.5, 1_000.0)), "the ideal store's usable energy", Commented("75.0")),
    key("ideal.soc_initial", "", Default("1.0"), "0 to 1", None, "the store's state of charge at the start", Commented("1.0")),
    // [brakes]
    key("brakes.regen_max_fraction", "", Default("1.0"), "0 to 1", None, "the most of the braking the motor takes; friction brakes the rest", Set("1.0")),
    key("brakes.regen_zero_speed_kmh", "km/h", Default("3.0"), "≥ 0", None, "below this speed the friction brakes take all the braking", Set("3.0")),
    key("brakes.regen_full_speed_kmh", "km/h", Default("12.0"), "above regen_zero_speed_kmh", None, "from this speed regeneration takes its full share (linear in between)", Set("12.0")),
    // [aux]
    key("aux.power_w", "W", Default("0.0"), "≥ 0", Some((0.0, 20_000.0)), "constant auxiliary draw from the pack (12 V loads, controllers)", Set("250.0")),
    // [charger]
    key("charger.efficiency", "", Default("1.0"), "more than 0, at most 1", Some((0.6, 1.0)), "wall to battery (of the conversion alone when standby_w is given)", Set("0.90")),
    key("charger.power_kw", "kW", Optional("needed with standby_w"), "> 0", None, "power into the battery while charging", Commented("7.0")),
    key("charger.standby_w", "W", Optional("none"), "≥ 0", None, "what the vehicle draws from the wall while it charges besides the conversion's loss", Commented("100.0")),
    // [thermal]: stepped by a run at an ambient temperature (--ambient-c); the values are
    // FASTSim 3.1.0's thermal 2020 Bolt's
    key("thermal.step_s", "s", Default("60.0"), "> 0", Some((0.1, 600.0)), "the thermal step: the pack's resistances and the HVAC's power are held over it (a cycle step at least)", Commented("60.0")),
    key("thermal.pack.heat_capacity_j_per_k", "J/K", Required, "> 0", Some((1e4, 2e6)), "the pack's heat capacity (cell mass × specific heat, with its structure)", Commented("193522.0")),
    key("thermal.pack.conductance_to_ambient_w_per_k", "W/K", Required, "≥ 0", Some((0.0, 500.0)), "the pack's conductance to ambient", Commented("58.28")),
    key("thermal.pack.conductance_to_cabin_w_per_k", "W/K", Default("0.0"), "≥ 0", Some((0.0, 100.0)), "the pack's conductance to the cabin", Commented("1.208")),
    key("thermal.pack.activation_energy_j_per_mol", "J/mol", Default("0.0"), "≥ 0", Some((0.0, 100_000.0)), "the Arrhenius activation energy of the pack's resistances, from the cells' data (0: the resistances do not change with temperature)", Commented("0.0")),
    key("thermal.pack.reference_c", "°C", Default("25.0"), "-100 to 100", None, "the temperature at which [battery] gives the resistances", Commented("25.0")),
    key("thermal.pack.charge_limit_c", "°C", Optional("no limit by temperature"), "rising, -100 to 100", None, "the temperatures of the pack's charge (regeneration) power limit", Commented("[-10.0, 0.0, 10.0, 25.0]")),
    key("thermal.pack.charge_limit_kw", "kW", Optional("with charge_limit_c"), "≥ 0, one per charge_limit_c", None, "the pack's charge power limit at each charge_limit_c (held beyond the ends; the lesser of it and battery.max_charge_power_kw holds)", Commented("[10.0, 30.0, 80.0, 150.0]")),
    key("thermal.pack.heater_capacity_w", "W", Default("0.0"), "≥ 0", Some((0.0, 20_000.0)), "the pack heater's most heat (a resistance; 0: none), on while the key is", Commented("0.0")),
    key("thermal.pack.heater_set_point_c", "°C", Optional("needed with heater_capacity_w above 0"), "-100 to 100, below chiller_set_point_c", None, "the heater keeps the pack at or above it", Commented("5.0")),
    key("thermal.pack.chiller_capacity_w", "W", Default("0.0"), "≥ 0", Some((0.0, 20_000.0)), "the pack chiller's most heat taken (0: none)", Commented("0.0")),
    key("thermal.pack.chiller_set_point_c", "°C", Optional("needed with chiller_capacity_w above 0"), "-100 to 100", None, "the chiller keeps the pack at or below it", Commented("35.0")),
    key("thermal.pack.chiller_cop", "", Optional("needed with chiller_capacity_w above 0"), "> 0", Some((0.5, 10.0)), "heat the chiller takes per electrical watt", Commented("3.0")),
    key("thermal.cabin.heat_capacity_j_per_k", "J/K", Required, "> 0", Some((1e4, 1e6)), "the cabin's heat capacity (air, seats, trim)", Commented("74366.5")),
    key("thermal.cabin.shell_w_per_m2_k", "W/(m²·K)", Required, "> 0", Some((0.5, 50.0)), "the shell's heat transfer coefficient (glass, panels), in series with the outer film", Commented("15.03")),
    key("thermal.cabin.film_at_rest_w_per_m2_k", "W/(m²·K)", Required, "> 0", Some((1.0, 500.0)), "the outer film's coefficient at rest (free convection; forced convection at speed is a flat plate's)", Commented("234.8")),
    key("thermal.cabin.length_m", "m", Required, "> 0", Some((1.0, 20.0)), "the cabin's length along the flow, for the film at speed", Commented("5.703")),
    key("thermal.cabin.area_m2", "m²", Required, "> 0", Some((1.0, 60.0)), "the area the cabin exchanges heat with ambient through", Commented("10.07")),
    key("thermal.cabin.fresh_air_kg_per_s", "kg/s", Default("0.0"), "≥ 0", Some((0.0, 0.2)), "outside air the HVAC draws through the cabin while it runs (the rest recirculated): a load ṁ·c_p·(cabin − ambient)", Commented("0.02")),
    key("thermal.cabin.other_heat_w", "W", Default("0.0"), "≥ 0", Some((0.0, 2_000.0)), "heat into the cabin from the sun and the occupants", Commented("0.0")),
    key("thermal.coolant.heat_capacity_j_per_k", "J/K", Optional("no coolant loop (the [thermal.coolant] section)"), "> 0", Some((1e3, 1e6)), "the coolant loop's heat capacity (coolant, drive units, pump), heated by the motors' and inverters' losses", Commented("40000.0")),
    key("thermal.coolant.conductance_to_pack_w_per_k", "W/K", Optional("with the section"), "≥ 0", Some((0.0, 500.0)), "the loop's conductance to the pack (its cold plate)", Commented("30.0")),
    key("thermal.coolant.radiator_w_per_k", "W/K", Optional("with the section"), "≥ 0", Some((0.0, 2_000.0)), "the radiator's conductance to ambient", Commented("70.0")),
    key("thermal.hvac.set_point_c", "°C", Default("22.0"), "-100 to 100", Some((15.0, 30.0)), "the cabin's set point", Commented("22.0")),
    key("thermal.hvac.heater", "", Default("\"resistance\""), "\"resistance\" or \"heat_pump\"", None, "what heats the cabin: a resistance (PTC) heater, or a heat pump backed by one", Commented("\"resistance\"")),
    key("thermal.hvac.heating_capacity_w", "W", Required, "≥ 0", Some((0.0, 20_000.0)), "the most heat into the cabin", Commented("15000.0")),
    key("thermal.hvac.cooling_capacity_w", "W", Default("0.0"), "≥ 0", Some((0.0, 20_000.0)), "the most heat the A/C takes out (0: none)", Commented("5000.0")),
    key("thermal.hvac.cooling_fraction_of_carnot", "", Optional("needed with cooling_capacity_w above 0"), "more than 0, at most 1", Some((0.05, 0.7)), "the A/C's COP as a fraction of Carnot's", Commented("0.1673")),
    key("thermal.hvac.heat_pump_fraction_of_carnot", "", Optional("needed with heater = \"heat_pump\""), "more than 0, at most 1", Some((0.05, 0.7)), "the heat pump's COP as a fraction of Carnot's (cabin over ambient)", Commented("0.3")),
    key("thermal.hvac.heat_pump_capacity_w", "W", Optional("needed with heater = \"heat_pump\""), "> 0", Some((500.0, 15_000.0)), "the most heat the heat pump gives; the resistance heater gives the rest", Commented("5000.0")),
    key("thermal.hvac.heat_pump_min_ambient_c", "°C", Optional("needed with heater = \"heat_pump\""), "-100 to 100", None, "below this ambient the heat pump is off", Commented("-10.0")),
    key("thermal.hvac.cop_max", "", Default("10.0"), "≥ 1", Some((1.0, 20.0)), "the highest COP either way (Carnot's grows without bound as the temperatures meet)", Commented("10.0")),
];
