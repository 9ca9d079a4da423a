//! The generic map and the map motor against hand computations.

use super::*;

fn motor() -> MapMotor {
    let (p, t, w) = (150_000.0, 300.0, 1500.0);
    MapMotor {
        peak_power_w: p,
        peak_torque_nm: t,
        regen_power_w: 100_000.0,
        regen_torque_nm: 250.0,
        max_speed_rad_s: w,
        efficiency: generic_map(p, t, w),
    }
}

#[test]
fn envelope_by_hand() {
    let m = motor();
    assert_eq!(m.max_torque(100.0), 300.0);
    assert_eq!(m.max_torque(1000.0), 150.0); // 150 kW / 1000 rad/s
    assert_eq!(m.max_regen_torque(1000.0), 100.0);
    assert_eq!(m.max_regen_torque(10.0), 250.0);
    assert_eq!(m.max_torque(1600.0), 0.0);
    assert_eq!(m.max_torque(0.0), 300.0);
}

#[test]
fn generic_efficiency_by_hand() {
    // Corner: T = 300, ω = 500 (= 150 kW), speed ratio 1/3.
    // loss/P = 0.002 + 0.03 + 0.016·(1/3)^1.5 + 0.01/27 = 0.0354496 → η = 1/1.0354496.
    let eta = generic_efficiency(150_000.0, 300.0, 1500.0, 500.0, 300.0);
    assert!((eta - 1.0 / 1.035_449_6).abs() < 1e-7, "{eta}");
    // The grid reproduces it at a grid point (ω = 500 is 8/24 of 1500, T = 300 is the last).
    let m = motor();
    assert!((m.efficiency(500.0, 300.0) - eta).abs() < 1e-12);
    // Regeneration returns less than the shaft power, motoring asks more.
    let (pe, e) = m.electrical_power(500.0, -100.0);
    assert!((pe + 50_000.0 * e).abs() < 1e-9 && pe > -50_000.0);
    let (pm, e) = m.electrical_power(500.0, 100.0);
    assert!((pm - 50_000.0 / e).abs() < 1e-9);
}

#[test]
fn the_remembered_generic_map_is_the_one_built_for_those_ratings() {
    let a = try_generic_map(200e3, 400.0, 1500.0).unwrap();
    assert_eq!(a, build_generic_map(200e3, 400.0, 1500.0).unwrap());
    let b = try_generic_map(100e3, 400.0, 1500.0).unwrap();
    assert_ne!(a, b);
    assert_eq!(b, build_generic_map(100e3, 400.0, 1500.0).unwrap());
    assert_eq!(try_generic_map(200e3, 400.0, 1500.0).unwrap(), a);
}

#[test]
fn a_map_net_of_drag_counts_the_losses_above_the_idle_ones_by_hand() {
    // One PM machine, 150 kW / 300 N·m, top 1500 rad/s, at ω = 500 (s = 1/3), T = 150
    // (t = 1/2): loss/P = 0.002 + 0.03/4 + 0.016·(1/3)^1.5 + 0.01/27; idle at that speed
    // 0.016·(1/3)^1.5 + 0.01/27 (the magnets' iron loss and windage), so net of the drag
    // 0.002 + 0.0075 = 0.0095 of 150 kW: 1425 W on a shaft power of 75 kW.
    let pm = Unit {
        machine: Machine::PermanentMagnet,
        peak_power_w: 150e3,
        peak_torque_nm: 300.0,
        inverter_loss: [0.0; 2],
    };
    let net = try_drive_map(&[pm], 300.0, 1500.0, 1.0, true).unwrap();
    let by_hand = 75e3 / (75e3 + 1425.0);
    assert!((net.eval(500.0, 150.0) - by_hand).abs() < 1e-12);
    let gross = try_drive_map(&[pm], 300.0, 1500.0, 1.0, false).unwrap();
    let s: f64 = 1.0 / 3.0;
    let full = 150e3 * (0.0095 + 0.016 * s.powf(1.5) + 0.01 / 27.0);
    assert!((gross.eval(500.0, 150.0) - 75e3 / (75e3 + full)).abs() < 1e-12);
    // Two machines: every machine's drag comes off, the idle one's too. A PM rear and an
    // induction front, at a light torque that the best split puts on the rear alone: net,
    // the rear's working loss (fixed and copper) and nothing of the front's windage.
    let im = Unit {
        machine: Machine::Induction,
        ..pm
    };
    let pair = try_drive_map(&[pm, im], 600.0, 1500.0, 1.0, true).unwrap();
    let (w, t) = (500.0, 30.0); // a grid point: 8/24 of the top speed, 1/20 of 600 N·m
    let (loss, share) = best_split(&[pm, im], 1500.0, w, t, 1.0);
    assert!((share - 1.0).abs() < 1e-9, "{share}");
    let drag = pm.loss_w(1500.0, w, 0.0, 1.0) + im.loss_w(1500.0, w, 0.0, 1.0);
    let working = 150e3 * (0.002 + 0.03 * 0.01);
    assert!(
        (loss - drag - working).abs() < 1e-9 * working,
        "{loss} {drag}"
    );
    let mech = w * t;
    assert!((pair.eval(w, t) - mech / (mech + working)).abs() < 1e-12);
}

#[test]
fn generic_map_is_plausible_everywhere() {
    let m = motor();
    let (lo, _) = m.efficiency.range();
    assert!(lo > 0.3, "{lo}");
    // Within the envelope the best point stays below 98 %.
    let mut best: f64 = 0.0;
    for i in 1..=60 {
        let w = 1500.0 * i as f64 / 60.0;
        for j in 1..=60 {
            let t = m.max_torque(w) * j as f64 / 60.0;
            best = best.max(m.efficiency(w, t));
        }
    }
    assert!(best > 0.96 && best < 0.98, "{best}");
    // Light torque at high speed is worse than mid-map.
    assert!(m.efficiency(1200.0, 15.0) < m.efficiency(600.0, 150.0));
}
