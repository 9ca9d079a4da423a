//! The power split's planetary (Willis's relation, the torque split) and its runs.
use super::*;
use crate::cycle::builtin;
use crate::run::{run, PreparedCycle, RunSpec};
use crate::vehicle::Vehicle;

const PRIUS: &str = include_str!("../../../../../vehicles/toyota-prius-2022.toml");

fn vehicle(overrides: &[&str]) -> Vehicle {
    let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    Vehicle::from_toml_str("prius", PRIUS, &o).unwrap()
}

fn planetary(d: &TwoMotor) -> Planetary {
    match d.coupling {
        Coupling::Planetary(p) => p,
        _ => panic!("not a power split"),
    }
}

pub(super) fn drive(v: &Vehicle) -> &TwoMotor {
    match &v.powertrain {
        crate::powertrain::Powertrain::TwoMotor(p) => p,
        _ => panic!("not a two-machine hybrid"),
    }
}

pub(super) const ROOM: PackRoom = PackRoom {
    discharge: 1e6,
    charge: -1e6,
};

/// Willis's relation for the 30/78 set (k = 2.6): the engine at 2,000 rpm with the ring at
/// 3,000 rpm turns the sun at 3.6·2000 − 2.6·3000 = −600 rpm; 100 N·m on the carrier puts
/// −100/3.6 = −27.78 N·m on the sun and 72.22 on the ring; the powers balance.
#[test]
fn the_planetary_by_hand() {
    let pl = planetary(drive(&vehicle(&[])));
    assert!((pl.ring_over_sun - 2.6).abs() < 1e-15);
    let rpm = std::f64::consts::PI / 30.0;
    let w_s = pl.sun_speed(2000.0 * rpm, 3000.0 * rpm);
    assert!((w_s / rpm + 600.0).abs() < 1e-9, "{}", w_s / rpm);
    let (t_s, t_r) = pl.torques(100.0);
    assert!((t_s + 100.0 / 3.6).abs() < 1e-12 && (t_r - 260.0 / 3.6).abs() < 1e-12);
    // Engine power = the ring's share less the sun's (lossless).
    let (w_e, w_r) = (2000.0 * rpm, 3000.0 * rpm);
    assert!((100.0 * w_e - (t_r * w_r - t_s * w_s)).abs() < 1e-9);
}

/// The engine running: the generator reacts its torque, MG2 gives the rest of the ring's
/// through its 2.636 reduction; the machines' electrical powers are their maps'.
#[test]
fn a_point_splits_the_engines_torque_between_the_ring_and_the_generator() {
    let v = vehicle(&[]);
    let d = drive(&v);
    let rpm = std::f64::consts::PI / 30.0;
    let (w_r, t_r) = (2500.0 * rpm, 150.0);
    let p = d
        .point((w_r, t_r), Some((1800.0 * rpm, 90.0)), false, 1.0, ROOM)
        .unwrap();
    let (t_s, t_ring) = planetary(d).torques(90.0);
    assert_eq!(p.generator_torque, t_s);
    assert!((p.motor_torque - (150.0 - t_ring) / 2.636).abs() < 1e-12);
    assert!((p.ring_torque - 150.0).abs() < 1e-9 && (p.shaft - 150.0 * w_r).abs() < 1e-6);
    let g = d.generator.electrical_power(p.generator_speed, t_s).0;
    let m = d.motor.electrical_power(p.motor_speed, p.motor_torque).0;
    let dc = |e: f64| if e >= 0.0 { e / 0.97 } else { e * 0.97 };
    assert!((p.dc - (dc(g) + dc(m))).abs() < 1e-9);
    assert_eq!(p.engine, d.engine.at(1800.0 * rpm, 90.0, 1.0));
    // The engine off, the generator turns backwards at −2.6 × the ring, free.
    let off = d.point((w_r, t_r), None, false, 1.0, ROOM).unwrap();
    assert!((off.generator_speed + 2.6 * w_r).abs() < 1e-9 && off.generator_torque == 0.0);
    assert!((off.motor_torque - 150.0 / 2.636).abs() < 1e-12);
    // Beyond the generator's top speed the engine cannot stay off.
    assert!(d
        .point((5000.0 * rpm, 10.0), None, false, 1.0, ROOM)
        .is_none());
}

/// Every run's ledger closes; the pack ends near its target; the trace is followed within the
/// EPA's 2 mph (US06's hardest accelerations at speed ask more of the ring than the engine's
/// share and MG2's 53 kW give, by up to 2.3 km/h).
#[test]
fn every_run_closes_its_ledger_and_sustains_its_charge() {
    let v = vehicle(&[]);
    for cycle in ["udds", "hwfet", "us06", "ftp75"] {
        let c = PreparedCycle::new(&builtin(cycle).unwrap());
        let s = run(&v, &c, &RunSpec::backward()).unwrap().summary;
        assert!(s.ledger.closure_relative_error < 1e-9, "{cycle}");
        assert!(
            (s.soc_final - 0.55).abs() < 0.15,
            "{cycle}: {}",
            s.soc_final
        );
        assert!(
            s.trace_miss_max_kmh < 3.2,
            "{cycle}: {}",
            s.trace_miss_max_kmh
        );
        let h = s.hybrid.as_ref().unwrap();
        assert!(h.correction.is_some() && h.engine_starts > 0, "{cycle}");
    }
}

/// The file's indicated efficiency gives Toyota's 40 % peak brake efficiency.
#[test]
fn the_engine_peaks_at_its_makers_brake_efficiency() {
    let v = vehicle(&[]);
    let e = &drive(&v).engine;
    let rpm = std::f64::consts::PI / 30.0;
    let best = (100..=550)
        .map(|n| {
            let w = f64::from(n) * 10.0 * rpm;
            let op = e.at(w, e.max_torque(w), 1.0);
            op.brake / op.fuel
        })
        .fold(0.0, f64::max);
    assert!((best - 0.40).abs() < 0.002, "{best}");
}

/// A power split refuses the rule-based controller, a missing gear set, and names a bad
/// generator key as the generator's.
#[test]
fn bad_power_split_files_are_refused_with_their_key() {
    let refused = |set: &str, key: &str| {
        let e = Vehicle::from_toml_str("prius", PRIUS, &[set.to_string()]).unwrap_err();
        assert!(e.to_string().contains(key), "{set}: {e}");
    };
    refused("hybrid.controller=\"rule_based\"", "hybrid.controller");
    refused("generator.peak_power_kw=-1.0", "generator.peak_power_kw");
    refused("planetary.sun_teeth=0.0", "planetary.sun_teeth");
    refused("transmission.ratios=[1.0]", "transmission");
    let no_set = PRIUS.replace("[planetary]", "[unused]");
    assert!(Vehicle::from_toml_str("prius", &no_set, &[]).is_err());
}

/// The shortest run of the engine that ends in electric driving (not in braking or at rest),
/// s, on UDDS with `set`.
fn shortest_run_into_electric(set: &[&str]) -> f64 {
    let c = PreparedCycle::new(&builtin("udds").unwrap());
    let spec = RunSpec::backward().recording(crate::run::Record::Every(1));
    let r = run(&vehicle(set), &c, &spec).unwrap();
    let h = r.history.unwrap();
    let (t, mode) = (h.column("time_s").unwrap(), h.column("mode").unwrap());
    let (mut since, mut shortest) = (None, f64::INFINITY);
    for i in 1..t.len() {
        match (mode[i - 1] == 2.0, mode[i] == 2.0) {
            (false, true) => since = Some(t[i - 1]),
            (true, false) if mode[i] == 1.0 => {
                shortest = shortest.min(t[i - 1] - since.unwrap_or(0.0));
            }
            (true, false) => since = None,
            _ => {}
        }
    }
    shortest
}

/// Once started, the engine runs `hybrid.engine_min_on_s` before the car drives on electric
/// alone; without the minimum ECMS stops it sooner.
#[test]
fn the_engine_runs_its_minimum_time_before_electric_driving() {
    assert!(shortest_run_into_electric(&[]) >= 30.0);
    let free = shortest_run_into_electric(&["hybrid.engine_min_on_s=0.0"]);
    assert!(free < 30.0, "{free}");
}

/// The optimum bounds the controllers: to the final state of charge ECMS ended at, with or
/// without its minimum on-time, dynamic programming burns no more than ECMS did; and ending
/// higher costs more fuel.
#[test]
fn dynamic_programming_bounds_ecms() {
    use super::optimum::Grid;
    let c = PreparedCycle::new(&builtin("udds").unwrap());
    let grid = Grid {
        low: 0.45,
        high: 0.65,
        nodes: 81,
    };
    let v = vehicle(&[]);
    let d = drive(&v);
    for set in [&[][..], &["hybrid.engine_min_on_s=0.0"][..]] {
        let s = run(&vehicle(set), &c, &RunSpec::backward())
            .unwrap()
            .summary;
        let ecms = s.fuel.as_ref().unwrap().fuel_kg;
        let o = d.optimum(&v.chassis, &c, grid, Some(s.soc_final)).unwrap();
        assert!(o.fuel_kg < ecms, "{set:?}: {} against {ecms}", o.fuel_kg);
        assert!(
            o.soc_final > s.soc_final - 0.002,
            "{} {}",
            o.soc_final,
            s.soc_final
        );
    }
    let level = d.optimum(&v.chassis, &c, grid, None).unwrap();
    let higher = d.optimum(&v.chassis, &c, grid, Some(0.60)).unwrap();
    assert!(higher.fuel_kg > level.fuel_kg && higher.soc_final > 0.598);
    assert!(
        (level.soc_final - 0.55).abs() < 0.005,
        "{}",
        level.soc_final
    );
    // A grid that is not one, or that leaves out the starting SOC, is refused.
    let bad = [
        (0.45, 0.65, 1),
        (0.6, 0.7, 81),
        (0.55, 0.55, 81),
        (0.45, 0.65, 1 << 40),
    ];
    for (low, high, nodes) in bad {
        let g = Grid { low, high, nodes };
        assert!(d.optimum(&v.chassis, &c, g, None).is_err(), "{g:?}");
    }
}
