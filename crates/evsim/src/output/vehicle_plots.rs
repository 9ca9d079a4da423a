//! Figures of a vehicle run.

use super::charts::{EfficiencyMapChart, LedgerChart};
use super::plot::{Figure, Panel, Series};
use crate::results::{History, VehicleSummary};
use crate::vehicle::Vehicle;

/// Speed trace, power flow, and the battery's state or the engine's and gearbox's.
pub fn vehicle_figures<'a>(h: &'a History, s: &VehicleSummary, _v: &Vehicle) -> Vec<Figure<'a>> {
    let x: &[f64] = h.time_s();
    let c = |name: &str| h.column_or_empty(name);
    let title = |what: &str| format!("{what}: {} on {}", s.vehicle, s.cycle);
    let fig = |name: &str, title: String, panels| Figure {
        name: name.into(),
        title,
        x_label: "time (s)".into(),
        x,
        panels,
    };
    let mut speed = vec![
        Panel::new(
            "speed (km/h)",
            vec![
                Series::new("target", c("target_speed_kmh"), 1.0),
                Series::new("achieved", c("speed_kmh"), 1.0),
            ],
        ),
        Panel::new(
            "shortfall (km/h)",
            vec![Series::new("", c("trace_shortfall_kmh"), 1.0)],
        ),
    ];
    // The road's grade, where the cycle has one.
    if c("grade_pct").iter().any(|&g| g != 0.0) {
        speed.push(Panel::new(
            "grade (%)",
            vec![Series::new("", c("grade_pct"), 1.0)],
        ));
    }
    let has = |name: &str| h.column(name).is_some();
    let mut power = vec![Series::new("wheels", c("wheel_power_w"), 1e-3)];
    if has("fuel_power_w") {
        power.push(Series::new("fuel", c("fuel_power_w"), 1e-3));
    } else {
        power.push(Series::new("battery", c("battery_power_w"), 1e-3));
    }
    power.push(Series::new(
        "friction brakes",
        c("friction_brake_power_w"),
        -1e-3,
    ));
    let mut figures = vec![
        fig("speed", title("Speed"), speed),
        fig(
            "power",
            title("Power flow"),
            vec![Panel::new("power (kW)", power)],
        ),
    ];
    if has("soc") {
        figures.push(fig(
            "battery",
            title("Battery"),
            vec![
                Panel::new("SOC (%)", vec![Series::new("", c("soc"), 100.0)]),
                Panel::new(
                    "current (A)",
                    vec![Series::new("", c("battery_current_a"), 1.0)],
                ),
                Panel::new(
                    "terminal voltage (V)",
                    vec![Series::new("", c("battery_voltage_v"), 1.0)],
                ),
            ],
        ));
    }
    if has("mode") {
        // A hybrid's or a fuel-cell car's modes (0 off, 1 electric, 2 the engine or stack on,
        // 3 regenerating, 4 a series-parallel's clutch closed), its pack, and the power between
        // its parts.
        let mut flows = vec![Series::new("wheels", c("wheel_power_w"), 1e-3)];
        for (name, label) in [
            ("engine_power_w", "engine"),
            ("fuel_cell_power_w", "fuel cell"),
            ("generator_power_w", "generator (electrical)"),
            ("motor_power_w", "motor (electrical)"),
            ("battery_power_w", "battery"),
        ] {
            if has(name) {
                flows.push(Series::new(label, c(name), 1e-3));
            }
        }
        figures.push(fig(
            "hybrid",
            title("Modes and power flows"),
            vec![
                Panel::new("mode", vec![Series::new("", c("mode"), 1.0)]),
                Panel::new("SOC (%)", vec![Series::new("", c("soc"), 100.0)]),
                Panel::new("power (kW)", flows),
            ],
        ));
    }
    if has("gear") {
        figures.push(fig(
            "engine",
            title("Engine and gears"),
            vec![
                Panel::new("gear", vec![Series::new("", c("gear"), 1.0)]),
                Panel::new(
                    "engine speed (rpm)",
                    vec![Series::new("", c("engine_speed_rpm"), 1.0)],
                ),
                Panel::new(
                    "fuel (g/s)",
                    vec![Series::new("", c("fuel_rate_g_per_s"), 1.0)],
                ),
            ],
        ));
    }
    figures
}

/// The charts of a vehicle run besides its time series.
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleCharts {
    /// Operating points over the motor's efficiency map; `None` for a motor without a map.
    pub efficiency_map: Option<EfficiencyMapChart>,
    /// The energy ledger as bars.
    pub ledger: LedgerChart,
}

/// The efficiency map (map motors only) and the energy ledger.
pub fn vehicle_charts(h: &History, s: &VehicleSummary, v: &Vehicle) -> VehicleCharts {
    VehicleCharts {
        efficiency_map: EfficiencyMapChart::new(h, s, v),
        ledger: LedgerChart::new(s),
    }
}
