//! The paper's figures, drawn from a run's history.

use super::PaperHistory;
use crate::output::plot::{Figure, Panel, Series};

/// The same panel restricted to `span` seconds from `t0` (the start transient).
fn zoom(mut p: Panel<'_>, t0: f64, span: f64) -> Panel<'_> {
    p.y_label = format!("{} (first {span} s)", p.y_label);
    p.x_window = Some((t0, t0 + span));
    p
}

/// The figures equivalent to the paper's Figures 3, 5, 6, 7, 8 and 9.
pub fn paper_figures(h: &PaperHistory) -> Vec<Figure<'_>> {
    let x: &[f64] = &h.time_s;
    let t0 = x.first().copied().unwrap_or(0.0);
    let fig = |name: &str, title: &str, panels| Figure {
        name: name.into(),
        title: title.into(),
        x_label: "time (s)".into(),
        x,
        panels,
    };
    vec![
        fig(
            "cycle",
            "Drive cycle: motor speed and torque (paper Fig. 3)",
            vec![
                Panel::new(
                    "speed ω (rad/s)",
                    vec![Series::new("", &h.speed_rad_s, 1.0)],
                ),
                Panel::new("torque T (N·m)", vec![Series::new("", &h.torque_nm, 1.0)]),
            ],
        ),
        fig(
            "road_power",
            "Road (shaft) power T·ω (paper Fig. 5)",
            vec![Panel::new(
                "power (kW)",
                vec![Series::new("", &h.road_power_w, 1e-3)],
            )],
        ),
        fig(
            "motor",
            "Motor voltage, current and power (paper Fig. 6)",
            vec![
                Panel::new(
                    "voltage V_H (V)",
                    vec![Series::new("", &h.motor_voltage_v, 1.0)],
                ),
                Panel::new(
                    "current I_H (A)",
                    vec![Series::new("", &h.motor_current_a, 1.0)],
                ),
                Panel::new(
                    "power V_H·I_H (kW)",
                    vec![Series::new("", &h.motor_power_w, 1e-3)],
                ),
            ],
        ),
        fig(
            "battery",
            "Battery voltage, current and power (paper Fig. 7)",
            vec![
                Panel::new(
                    "voltage V_L (V)",
                    vec![Series::new("", &h.battery_voltage_v, 1.0)],
                ),
                Panel::new(
                    "current I_L (A)",
                    vec![Series::new("", &h.battery_current_a, 1.0)],
                ),
                Panel::new(
                    "power V_L·I_L (kW)",
                    vec![Series::new("", &h.battery_power_w, 1e-3)],
                ),
            ],
        ),
        fig(
            "battery_error",
            "Battery error B_err = E_B(calculated) − E_B (paper Fig. 8)",
            vec![
                Panel::new("error (V)", vec![Series::new("", &h.battery_error_v, 1.0)]),
                zoom(
                    Panel::new("error (V)", vec![Series::new("", &h.battery_error_v, 1.0)]),
                    t0,
                    1.0,
                ),
            ],
        ),
        fig(
            "gain",
            "Controller gain K (paper Fig. 9)",
            vec![
                Panel::new("gain K (–)", vec![Series::new("", &h.gain, 1.0)]),
                zoom(
                    Panel::new("gain K (–)", vec![Series::new("", &h.gain, 1.0)]),
                    t0,
                    1.0,
                ),
            ],
        ),
    ]
}
