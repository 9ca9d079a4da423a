//! Runs side by side (`runner::lanes`) against each run alone: the same runs to the bit, or the
//! same errors, in groups where limits bind in some lanes and not in others.

use super::backward::run_backward_on;
use super::follow_tests::{long_step, model3_with_power, power_limit_bracket, random_walk};
use super::prepared::PreparedCycle;
use super::runner::lanes::{run_lanes_on, LANES};
use super::runner::paths::Kernel;
use super::runner::paths::Width;
use super::VehicleRunOptions;
use crate::cycle::builtin;
use crate::vehicle::Vehicle;

const MODEL3: &str = include_str!("../../../../vehicles/tesla-model-3-lr-awd-2022.toml");
const BOLT: &str = include_str!("../../../../vehicles/chevrolet-bolt-ev-2017.toml");
const BOLT_2020: &str = include_str!("../../../../vehicles/chevrolet-bolt-ev-2020.toml");
const PAPER: &str = include_str!("../../../../vehicles/paper-dc-ev.toml");

fn vehicle(text: &str, set: &[&str]) -> Vehicle {
    let set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
    Vehicle::from_toml_str("t", text, &set).unwrap()
}

/// Each of `vehicles` on `cycle` side by side, eight and four at a time (and alone for the
/// rest), and alone, with the kernel this CPU takes and with the portable one: the same
/// results, to the bit (compared through `Debug`, which tells −0.0 from 0.0 and shows NaN).
/// Fewer than eight vehicles are taken again, shifted by one, to fill eight lanes.
fn same_side_by_side_and_alone(vehicles: &[Vehicle], cycle: &PreparedCycle, what: &str) {
    let alone: Vec<String> = vehicles
        .iter()
        .map(|v| {
            let options = VehicleRunOptions { save_interval: 0 };
            format!(
                "{:?}",
                run_backward_on(v, cycle, options, Kernel::detect(), Width::detect())
            )
        })
        .collect();
    let n = vehicles.len();
    let order: Vec<usize> = match n {
        0 => Vec::new(),
        n => (0..n.max(LANES)).map(|i| (i + i / n) % n).collect(),
    };
    let refs: Vec<&Vehicle> = order.iter().map(|&i| &vehicles[i]).collect();
    for width in [Width::Eight, Width::Four] {
        for kernel in [Kernel::detect(), Kernel::Portable] {
            let lanes = run_lanes_on(&refs, cycle, kernel, width);
            assert_eq!(lanes.len(), refs.len());
            for ((run, _), &i) in lanes.iter().zip(&order) {
                let how = format!("{what}: vehicle {i}, {width:?}, {kernel:?}");
                assert_eq!(format!("{run:?}"), alone[i], "{how}");
            }
        }
    }
}

#[test]
fn groups_where_limits_bind_in_some_lanes_run_as_each_alone() {
    let base = vehicle(MODEL3, &[]);
    // The motor's envelope binds (and the lane falls behind the trace), and regeneration its own.
    let weak = vehicle(
        MODEL3,
        &[
            "motor.peak_power_kw=40",
            "motor.peak_torque_nm=150",
            "motor.regen_peak_power_kw=20",
        ],
    );
    // Regeneration's charge limit binds, the trace still followed.
    let charge = vehicle(MODEL3, &["battery.max_charge_current_a=20"]);
    // Near the bottom of the window: the auxiliaries go unserved at the end.
    let low = vehicle(MODEL3, &["battery.soc_initial=0.052", "aux.power_w=3000"]);
    let heavy = vehicle(MODEL3, &["body.mass_kg=2600", "road_load.c_n_per_mps2=0.5"]);
    // The battery's discharge power limit, and its voltage limit while charging near full.
    let discharge = vehicle(BOLT, &["battery.max_discharge_power_kw=30"]);
    let full = vehicle(
        MODEL3,
        &["battery.soc_initial=0.965", "battery.max_voltage_v=4.16"],
    );
    let limits = |c: &PreparedCycle| {
        let summary = |v: &Vehicle| {
            let options = VehicleRunOptions { save_interval: 0 };
            run_backward_on(v, c, options, Kernel::detect(), Width::detect())
                .unwrap()
                .summary
        };
        let (d, f) = (summary(&discharge), summary(&full));
        assert!(
            d.limited_steps.battery > 0,
            "{}: the discharge limit does not bind",
            c.name
        );
        assert!(
            f.limited_steps.regen_battery > 0,
            "{}: the voltage limit does not bind",
            c.name
        );
    };
    for cycle in ["udds", "us06", "hwfet"] {
        let c = PreparedCycle::new(&builtin(cycle).unwrap());
        if cycle == "us06" {
            limits(&c);
        }
        let groups: [(&str, Vec<Vehicle>); 5] = [
            (
                "battery limits",
                vec![discharge.clone(), base.clone(), full.clone(), heavy.clone()],
            ),
            (
                "alike",
                vec![base.clone(), heavy.clone(), base.clone(), heavy.clone()],
            ),
            (
                "charge limit in one lane",
                vec![base.clone(), charge.clone(), heavy.clone(), base.clone()],
            ),
            (
                "behind the trace in one lane",
                vec![base.clone(), heavy.clone(), weak.clone(), base.clone()],
            ),
            // Two groups and one alone; the second group's lanes run out of charge.
            (
                "nine",
                vec![
                    base.clone(),
                    low.clone(),
                    heavy.clone(),
                    charge.clone(),
                    low.clone(),
                    low.clone(),
                    base.clone(),
                    low.clone(),
                    heavy.clone(),
                ],
            ),
        ];
        for (what, vehicles) in groups {
            same_side_by_side_and_alone(&vehicles, &c, &format!("{what} on {cycle}"));
        }
    }
}

#[test]
fn groups_that_cannot_share_lanes_run_alone() {
    // Packs with different numbers of RC pairs (the 2020 Bolt has none), and a DC machine.
    let c = PreparedCycle::new(&builtin("udds").unwrap());
    let m3 = vehicle(MODEL3, &[]);
    let mixed = [
        m3.clone(),
        vehicle(BOLT_2020, &[]),
        m3.clone(),
        vehicle(BOLT, &[]),
    ];
    same_side_by_side_and_alone(&mixed, &c, "RC pairs");
    let dc = [m3.clone(), m3.clone(), vehicle(PAPER, &[]), m3];
    same_side_by_side_and_alone(&dc, &c, "DC machine");
}

#[test]
fn extreme_inputs_end_the_same_way_side_by_side() {
    // As `follow_tests`' extreme inputs: figures that overflow, in some lanes of a group.
    let udds = PreparedCycle::new(&builtin("udds").unwrap());
    let long = long_step(&udds);
    let base = vehicle(MODEL3, &[]);
    let extreme: Vec<Vehicle> = [
        "road_load.c_n_per_mps2=1e306",
        "body.mass_kg=1e307",
        "aux.power_w=1e308",
        "inverter.efficiency=1e-300",
    ]
    .iter()
    .map(|s| vehicle(MODEL3, &[s]))
    .collect();
    same_side_by_side_and_alone(
        &[base.clone(), base.clone(), base.clone(), base.clone()],
        &long,
        "long step",
    );
    same_side_by_side_and_alone(&extreme, &udds, "extreme vehicles");
    for e in &extreme {
        let group = [base.clone(), e.clone(), base.clone(), base.clone()];
        same_side_by_side_and_alone(&group, &udds, "one extreme lane");
    }
}

#[test]
fn a_group_of_cars_alike_follows_the_whole_trace_side_by_side() {
    // Where no limit binds the lanes take every step together: the run of `follow` at the start
    // covers UDDS up to its first change of step length, or its end.
    use super::runner::lanes::probe_side_by_side;
    let c = PreparedCycle::new(&builtin("udds").unwrap());
    let v = vehicle(MODEL3, &[]);
    for width in [Width::Eight, Width::Four] {
        if let Some(taken) = probe_side_by_side(&[&v; LANES][..width.lanes()], &c, width) {
            assert_eq!(taken, c.steps.len(), "{width:?}");
        }
    }
}

#[test]
fn motor_power_limits_a_hair_either_side_of_the_demand_give_each_run_alone() {
    // The lanes test the motor's power limit without dividing, with a slack of 10⁻⁹ that also
    // flags the steps within it of the limit (these then go through `Runner::step`). Around the
    // least peak power at which the run alone never meets the limit, found to 10⁻¹³ by
    // bisection: just below, the lanes must flag the step where it binds; just above, they
    // flag it too, and either way each run keeps its bits.
    use super::runner::lanes::probe_side_by_side;
    let c = PreparedCycle::new(&builtin("us06").unwrap());
    let binds = |v: &Vehicle| {
        let options = VehicleRunOptions { save_interval: 0 };
        let (kernel, width) = (Kernel::detect(), Width::detect());
        let run = run_backward_on(v, &c, options, kernel, width).unwrap();
        run.summary.limited_steps.motor > 0
    };
    let (lo, hi) = power_limit_bracket(binds);
    let (below, above) = (model3_with_power(lo), model3_with_power(hi));
    for width in [Width::Eight, Width::Four] {
        let group = &[&above; LANES][..width.lanes()];
        if let Some(taken) = probe_side_by_side(group, &c, width) {
            assert!(taken < c.steps.len(), "{width:?}: the lanes flag no step");
        }
    }
    let base = vehicle(MODEL3, &[]);
    let group = [below.clone(), base, above.clone(), below, above];
    same_side_by_side_and_alone(&group, &c, "a hair either side");
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(32))]

    /// Eight or nine random cars on one random trace, with the limits anywhere from slack to binding
    /// most of the time: side by side, each gives the run it gives alone, or the same error.
    #[test]
    fn random_groups_run_as_each_alone(
        cars in proptest::collection::vec(
            (800.0f64..3000.0, 20.0f64..400.0, 5.0f64..150.0, 10.0f64..400.0, 5.0f64..300.0,
             0.04f64..0.97, 0.0f64..5000.0),
            LANES..=LANES + 1,
        ),
        trace in proptest::collection::vec((1u32..4, -12.0f64..12.0), 2..120),
    ) {
        let vehicles: Vec<Vehicle> = cars
            .iter()
            .filter_map(|&(mass, power_kw, regen_kw, discharge_kw, charge_a, soc, aux_w)| {
                let set = [
                    format!("body.mass_kg={mass}"),
                    format!("motor.peak_power_kw={power_kw}"),
                    format!("motor.regen_peak_power_kw={regen_kw}"),
                    format!("battery.max_discharge_power_kw={discharge_kw}"),
                    format!("battery.max_charge_current_a={charge_a}"),
                    format!("battery.soc_initial={soc}"),
                    format!("aux.power_w={aux_w}"),
                ];
                Vehicle::from_toml_str("t", MODEL3, &set).ok()
            })
            .collect();
        same_side_by_side_and_alone(&vehicles, &random_walk(&trace), "random");
    }
}

/// Packs whose OCV is on an evenly spaced axis (looked up lane by lane, with the carried source
/// voltage's piece from `Table1::piece`), in a group with packs on the file's uneven axis, their
/// SOC falling fast enough to cross breakpoints: each run as alone, to the bit.
#[test]
fn packs_on_an_even_ocv_axis_run_side_by_side_as_alone() {
    let cycle = PreparedCycle::new(&builtin("udds").unwrap());
    let even = [
        "battery.ocv_soc=[0.0, 0.25, 0.5, 0.75, 1.0]",
        "battery.ocv_v=[3.0, 3.5, 3.7, 3.9, 4.2]",
    ];
    let vehicles: Vec<Vehicle> = (0..8)
        .map(|n| {
            let mass = format!("body.mass_kg={}", 1600 + 100 * n);
            // A tenth of the capacity: the SOC falls by some 15 % over the cycle.
            let mut set = vec![
                mass.as_str(),
                "battery.capacity_ah=0.48",
                "battery.soc_initial=0.8",
            ];
            if n % 2 == 0 {
                set.extend(even);
            }
            vehicle(MODEL3, &set)
        })
        .collect();
    let soc = |v: &Vehicle| {
        let run = run_backward_on(
            v,
            &cycle,
            VehicleRunOptions { save_interval: 0 },
            Kernel::detect(),
            Width::Alone,
        );
        run.unwrap().summary.soc_final
    };
    // Every car crosses a breakpoint of its OCV: 0.75 on the even axis, 0.7 on the file's.
    assert!(
        vehicles.iter().all(|v| soc(v) < 0.7),
        "{:?}",
        vehicles.iter().map(soc).collect::<Vec<_>>()
    );
    // And they follow the whole trace side by side, so the lanes' look-ups are the ones tested.
    let refs: Vec<&Vehicle> = vehicles.iter().take(4).collect();
    if let Some(taken) = super::runner::lanes::probe_side_by_side(&refs, &cycle, Width::Four) {
        assert_eq!(taken, cycle.steps.len());
    }
    same_side_by_side_and_alone(&vehicles, &cycle, "even OCV axes");
}
