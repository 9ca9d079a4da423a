//! A hybrid run's rows beside its fuel's: how the engine ran, what the pack did, and J1711's
//! verdict on its net energy with the corrected figure.

use evsim::powertrain::parallel::results::HybridSummary;
use evsim::results::VehicleSummary;

/// Replaces the engine vehicle's braking and loss rows with a hybrid's and adds its own.
pub(super) fn rows(rows: &mut Vec<(&str, String)>, s: &VehicleSummary, h: &HybridSummary) {
    let wh = |key: &str| s.ledger.wh(key).unwrap_or(0.0);
    let fuel_cell = s.ledger.wh("fuel_cell_wh").is_some();
    let (source, unit) = if fuel_cell {
        ("fuel cell", "mi/kg")
    } else {
        ("engine", "mpg")
    };
    let set = |rows: &mut Vec<(&str, String)>, name: &str, text: String| {
        if let Some(r) = rows.iter_mut().find(|r| r.0 == name) {
            r.1 = text;
        }
    };
    set(
        rows,
        "braking",
        format!(
            "{:.1} Wh into the pack (regeneration, the {source} off, and the {source}'s charge); friction brakes {:.1} Wh",
            -s.regen_energy_wh, s.friction_brake_energy_wh
        ),
    );
    let losses = if fuel_cell {
        format!(
            "fuel cell heat {:.1}, DC/DC {:.1}, motor {:.1}, inverter {:.1}, battery {:.1}, final drive {:.1}, aux {:.1} Wh",
            wh("fuel_cell_wh"), wh("dc_dc_wh"), wh("motor_wh"), wh("inverter_wh"),
            wh("battery_resistive_wh"), wh("driveline_wh"), wh("aux_wh")
        )
    } else {
        format!(
            "engine heat {:.1}, friction {:.1}, pumping {:.1}, gearbox {:.1}, clutch {:.1}, generator {:.1}, motor {:.1}, inverter {:.1}, battery {:.1}, final drive {:.1}, aux {:.1} Wh",
            wh("engine_heat_wh"), wh("engine_friction_wh"), wh("engine_pumping_wh"), wh("gearbox_wh"),
            wh("clutch_slip_wh"), wh("generator_wh"), wh("motor_wh"), wh("inverter_wh"),
            wh("battery_resistive_wh"), wh("driveline_wh"), wh("aux_wh")
        )
    };
    set(rows, "losses", losses);
    let at = rows
        .iter()
        .position(|r| r.0 == "gears")
        .map_or(rows.len(), |i| i + 1);
    let verdict = if h.charge_sustaining {
        "within J1711's 1 %"
    } else {
        "outside J1711's 1 %"
    };
    let corrected = match &h.correction {
        Some(c) if c.method == "regression" => format!(
            "; corrected to no net change: {:.2} {unit}, {:.1} g CO2/mi (a second run from SOC {:.4})",
            c.fuel_economy_mpg,
            c.co2_g_per_mi,
            c.second_soc_initial.unwrap_or(f64::NAN)
        ),
        _ => String::new(),
    };
    rows.insert(
        at,
        (
            "hybrid",
            format!(
                "{}: {source} on {:.0} s, electric {:.0} s, {} starts; SOC {:.4} → {:.4}",
                h.controller,
                h.engine_on_s,
                h.electric_s,
                h.engine_starts,
                s.soc_initial,
                s.soc_final
            ),
        ),
    );
    rows.insert(
        at + 1,
        (
            "pack net",
            format!(
                "{:+.1} Wh ({:+.2} % of the fuel's energy, {verdict}){corrected}",
                h.battery_net_wh,
                100.0 * h.net_energy_change_fraction
            ),
        ),
    );
}
