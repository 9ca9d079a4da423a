//! Tests of the efficiency-map and ledger charts.

use super::*;
use crate::components::DcMotor;
use crate::cycle::builtin;
use crate::output::ledger_chart::{wh_label, BarKind, LEDGER_MIN_WH};
use crate::output::plot::{to_png, to_svg};
use crate::run::{Record, Run as VehicleRun, RunSpec};
use crate::vehicle::DcTraction;
use crate::{run, PreparedCycle};

const MODEL3: &str = include_str!("../../../../vehicles/tesla-model-3-lr-awd-2022.toml");

fn model3() -> Vehicle {
    Vehicle::from_toml_str("model 3", MODEL3, &[]).unwrap()
}

fn udds(v: &Vehicle) -> VehicleRun {
    let cycle = PreparedCycle::new(&builtin("udds").unwrap());
    run(v, &cycle, &RunSpec::backward().recording(Record::every(1))).unwrap()
}

fn map_motor(v: &Vehicle) -> &MapMotor {
    match &v.powertrain {
        crate::powertrain::Powertrain::Electric(e) => &e.motor,
        _ => panic!("the Model 3 has a map motor"),
    }
}

/// Renders to SVG (holding `title`) and to a PNG of the chart's size.
fn check_renders(chart: &impl Chart, title: &str) {
    let svg = to_svg(chart).unwrap();
    assert!(
        svg.starts_with("<svg") && svg.contains(title),
        "title in the SVG"
    );
    let png = to_png(chart).unwrap();
    let decoder = png::Decoder::new(std::io::Cursor::new(&png));
    let reader = decoder.read_info().unwrap();
    let info = reader.info();
    assert_eq!((info.width, info.height), chart.size());
}

#[test]
fn bands_by_hand() {
    assert_eq!(band(0.955), 8);
    assert_eq!(band_label(8), "95–96 %");
    assert_eq!(band(0.95), 8, "a band holds its lower edge");
    assert_eq!(band(0.9499), 7);
    assert_eq!(band_label(7), "94–95 %");
    assert_eq!(band(0.5), 0);
    assert_eq!(band_label(0), "< 70 %");
    assert_eq!(band(0.975), 10);
    assert_eq!(band_label(10), "≥ 97 %");
    assert_eq!(band(0.875), 3);
    assert_eq!(band_label(3), "85–88 %");
    assert_eq!(band(f64::NAN), 0);
    assert_eq!(BAND_COLORS.len(), BAND_EDGES.len() + 1);
}

#[test]
fn cells_outside_the_envelope_stay_unfilled() {
    // Model 3: 300 kW, 510 N·m to 18,000 rpm; regeneration 75 kW, 300 N·m.
    let v = model3();
    let m = map_motor(&v);
    let up = |rpm: f64| m.max_torque(rpm * RAD_S_PER_RPM);
    let down = |rpm: f64| m.max_regen_torque(rpm * RAD_S_PER_RPM);
    // At twice peak torque, at low speed: outside.
    assert_eq!(
        cell_shape(up, 1000.0, 1150.0, 1020.0, 1035.0),
        CellShape::Outside
    );
    // Just above peak torque (510 N·m) at low speed: outside; just below: inside.
    assert_eq!(
        cell_shape(up, 1000.0, 1150.0, 510.0, 522.75),
        CellShape::Outside
    );
    assert_eq!(
        cell_shape(up, 1000.0, 1150.0, 497.25, 510.0),
        CellShape::Full
    );
    // Beyond top speed nothing is filled, even at small torque; a cell starting at top
    // speed (where the envelope drops from 159 N·m to zero) is empty too.
    assert_eq!(
        cell_shape(up, 18_010.0, 18_160.0, 0.0, 12.75),
        CellShape::Outside
    );
    assert_eq!(
        cell_shape(up, 18_000.0, 18_150.0, 0.0, 12.75),
        CellShape::Outside
    );
    // The last column ends at top speed and is filled up to the envelope there.
    assert_eq!(
        cell_shape(up, 17_850.0, 18_000.0, 0.0, 12.75),
        CellShape::Full
    );
    // Regeneration: twice its peak (300 N·m) is outside; 100 N·m at 2000 rpm (where the
    // limit is 300 N·m, 75 kW / 209.4 rad/s = 358 N·m being more) inside.
    assert_eq!(
        cell_shape(down, 1000.0, 1150.0, 600.0, 607.5),
        CellShape::Outside
    );
    assert_eq!(
        cell_shape(down, 2000.0, 2150.0, 97.5, 105.0),
        CellShape::Full
    );
    // At 9000 rpm (942.5 rad/s) the power limit is 300 kW / 942.5 = 318.3 N·m; at 9150 rpm
    // 313.1 N·m: a cell from 310 to 320 N·m is cut, its top following the envelope.
    match cell_shape(up, 9000.0, 9150.0, 310.0, 320.0) {
        CellShape::Clipped(p) => {
            assert_eq!(p[..2], [(9000.0, 310.0), (9150.0, 310.0)]);
            let top_left = p.last().unwrap();
            assert!((top_left.1 - 318.31).abs() < 0.01, "{top_left:?}");
            assert!(p.iter().all(|&(x, y)| y <= up(x) + 1e-9 && y >= 310.0));
        }
        other => panic!("expected a cut cell, got {other:?}"),
    }
    // From 8900 to 9300 rpm, 315 to 320 N·m: the envelope leaves the top edge at
    // 300 kW / 320 N·m = 937.5 rad/s = 8952.5 rpm and meets the bottom edge at
    // 300 kW / 315 N·m = 952.4 rad/s = 9094.6 rpm, where the polygon ends.
    match cell_shape(up, 8900.0, 9300.0, 315.0, 320.0) {
        CellShape::Clipped(p) => {
            let rpm = |w: f64| w / RAD_S_PER_RPM;
            assert_eq!(p[0], (8900.0, 315.0));
            assert!((p[1].0 - rpm(300_000.0 / 315.0)).abs() < 1e-6, "{p:?}");
            assert_eq!(p[1].1, 315.0);
            let corner = p.iter().find(|q| (q.0 - rpm(937.5)).abs() < 1e-6);
            assert_eq!(corner.map(|q| q.1), Some(320.0), "{p:?}");
            assert_eq!(p.last(), Some(&(8900.0, 320.0)));
            let right = p.iter().map(|q| q.0).fold(0.0, f64::max);
            assert_eq!(right, p[1].0, "nothing beyond the bottom crossing");
        }
        other => panic!("expected a cut cell, got {other:?}"),
    }
    // The whole map: every patch vertex lies inside the envelope, on its side of zero.
    let patches = map_patches(m);
    assert!(patches.len() > 100);
    for p in &patches {
        for &(x, y) in &p.points {
            let limit = if y >= 0.0 { up(x) } else { down(x) };
            assert!(y.abs() <= limit + 1e-9, "({x}, {y}) outside");
            assert!((0.0..=18_000.0 + 1e-9).contains(&x));
        }
    }
}

#[test]
fn map_chart_renders_a_run() {
    let v = model3();
    let run = udds(&v);
    let h = run.history.as_ref().unwrap();
    let chart = EfficiencyMapChart::new(h, &run.summary, &v).unwrap();
    assert_eq!(
        chart.title(),
        "Motor operating points over its efficiency map: \
         2022 Tesla Model 3 Long Range AWD on udds"
    );
    let moving = h
        .column("motor_torque_nm")
        .unwrap()
        .iter()
        .filter(|t| **t != 0.0)
        .count();
    assert!(moving > 500 && moving < h.len());
    assert_eq!(chart.points.len(), moving, "zero-torque points left out");
    check_renders(&chart, chart.title());
}

#[test]
fn a_dc_motor_has_no_map_chart() {
    let v = model3();
    let crate::powertrain::Powertrain::Electric(e) = v.powertrain.clone() else {
        panic!("the Model 3 has a map motor");
    };
    let dc = crate::powertrain::Electric {
        motor: DcTraction {
            machine: DcMotor {
                torque_constant_nm_per_a: 0.5,
                armature_resistance_ohm: 0.05,
                armature_inductance_h: 1e-3,
            },
            peak_power_w: 100_000.0,
            peak_torque_nm: 300.0,
            max_speed_rad_s: 1000.0,
            max_voltage_v: 600.0,
            current_loop_time_constant_s: 0.005,
            gain_controller: None,
        },
        inverter: e.inverter,
        battery: e.battery,
        soc_initial: e.soc_initial,
        charger_efficiency: e.charger_efficiency,
    };
    let v = Vehicle {
        powertrain: crate::powertrain::Powertrain::Dc(dc),
        ..v
    };
    let h = History::default();
    assert!(EfficiencyMapChart::new(&h, &udds(&model3()).summary, &v).is_none());
}

#[test]
fn ledger_chart_renders_and_groups_its_bars() {
    let run = udds(&model3());
    let l = &run.summary.ledger;
    let chart = LedgerChart::new(&run.summary);
    assert_eq!(
        chart.title(),
        format!(
            "Energy ledger: 2022 Tesla Model 3 Long Range AWD on udds (closure {:.1e})",
            l.closure_relative_error
        )
    );
    assert_eq!(&chart.bars[0].label, "battery out");
    assert_eq!(&chart.bars[1].label, "battery in");
    assert_eq!(&chart.bars[2].label, "battery net");
    assert!(chart.bars[..3].iter().all(|b| b.kind == BarKind::Source));
    assert!(chart.bars[3..].iter().all(|b| b.kind != BarKind::Source));
    // Every term of at least 0.05 Wh is there, once; nothing smaller.
    for (label, wh) in l.terms() {
        let n = chart.bars.iter().filter(|b| b.label == label).count();
        assert_eq!(n, usize::from(wh.abs() >= LEDGER_MIN_WH), "{label}");
    }
    assert!(chart
        .bars
        .iter()
        .all(|b| (b.kind == BarKind::Returned) == (b.wh < 0.0) || b.kind == BarKind::Source));
    assert_eq!(wh_label(-20.0), "−20.0 Wh");
    assert_eq!(wh_label(123.44), "123.4 Wh");
    let svg = to_svg(&chart).unwrap();
    assert!(
        svg.contains(&wh_label(l.wh("aero_wh").unwrap()))
            && svg.contains(&wh_label(l.wh("battery_in_wh").unwrap()))
    );
    check_renders(&chart, chart.title());
}
