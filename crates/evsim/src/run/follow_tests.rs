//! The battery-electric drive's block (`Drive::follow`) against stepping every step one at a
//! time: the same runs to the bit, on cycles where limits bind and where they do not.

use super::backward::run_backward_on;
use super::paths::{Choice, Kernel, Width};
use super::prepared::PreparedCycle;
use super::{run, Record, Run as VehicleRun, RunSpec};
use crate::cycle::builtin;
use crate::error::Result;
use crate::vehicle::Vehicle;

const MODEL3: &str = include_str!("../../../../vehicles/tesla-model-3-lr-awd-2022.toml");
const BOLT: &str = include_str!("../../../../vehicles/chevrolet-bolt-ev-2017.toml");
const BOLT_2020: &str = include_str!("../../../../vehicles/chevrolet-bolt-ev-2020.toml");

/// The backward run with every step taken by `Drive::step`.
fn one_at_a_time(veh: &Vehicle, cycle: &PreparedCycle, save: usize) -> VehicleRun {
    one_at_a_time_or_error(veh, cycle, save).unwrap()
}

#[test]
fn following_in_blocks_is_stepping_one_at_a_time_to_the_bit() {
    type Binds = fn(&VehicleRun) -> bool;
    let cases: [(&str, &[&str], &str, Binds); 6] = [
        (MODEL3, &[], "udds", |_| true),
        (MODEL3, &[], "us06", |_| true),
        (BOLT, &[], "hwfet", |_| true),
        // The motor's envelope binds, and regeneration its own.
        (
            MODEL3,
            &[
                "motor.peak_power_kw=40",
                "motor.peak_torque_nm=150",
                "motor.regen_peak_power_kw=20",
            ],
            "us06",
            |r| r.summary.limited_steps.motor > 0 && r.summary.limited_steps.regen_motor > 0,
        ),
        // The battery's discharge and charge limits bind.
        (
            BOLT,
            &[
                "battery.max_discharge_power_kw=30",
                "battery.max_charge_current_a=20",
            ],
            "us06",
            |r| r.summary.limited_steps.battery > 0 && r.summary.limited_steps.regen_battery > 0,
        ),
        // A pack near the bottom of its window: the auxiliaries go unserved at the end.
        (
            MODEL3,
            &["battery.soc_initial=0.052", "aux.power_w=3000"],
            "udds",
            |r| r.summary.aux_unserved_wh > 0.0,
        ),
    ];
    for (text, set, cycle, binds) in cases {
        let set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
        let v = Vehicle::from_toml_str("t", text, &set).unwrap();
        let c = PreparedCycle::new(&builtin(cycle).unwrap());
        for save in [0, 1, 7] {
            let fast = run(&v, &c, &RunSpec::backward().recording(Record::every(save))).unwrap();
            let slow = one_at_a_time(&v, &c, save);
            assert!(binds(&slow), "{set:?} on {cycle}: the limit does not bind");
            assert_eq!(fast, slow, "{set:?} on {cycle}, save {save}");
            for (how, run) in every_kernel(&v, &c, save) {
                assert_eq!(run.unwrap(), slow, "{set:?} on {cycle}, save {save}, {how}");
            }
        }
    }
}

#[test]
fn packs_with_no_or_two_rc_pairs_and_r0_over_soc_follow_in_blocks_as_one_at_a_time() {
    // Pass 2 is compiled for each number of RC pairs; the Model 3 has one and a constant R0.
    // Here the 2020 Bolt's pack (no RC pair), and the Model 3's with two pairs and R0 over SOC.
    let two_pairs = two_rc_pairs(MODEL3).replace(
        "\nresistance_ohm = 0.020\n",
        "\nresistance_soc = [0.0, 0.5, 1.0]\nresistance_table_ohm = [0.026, 0.020, 0.019]\n",
    );
    let packs = [(BOLT_2020, 0, true), (two_pairs.as_str(), 2, false)];
    for (text, pairs, constant_r0) in packs {
        let v = Vehicle::from_toml_str("t", text, &[]).unwrap();
        let b = v.battery().unwrap();
        assert_eq!(b.constants(1.0).active(), pairs);
        assert_eq!(b.r0.constant_value().is_some(), constant_r0);
        for cycle in ["udds", "us06"] {
            let c = PreparedCycle::new(&builtin(cycle).unwrap());
            for save in [0, 1] {
                let slow = one_at_a_time(&v, &c, save);
                for (how, run) in every_kernel(&v, &c, save) {
                    assert_eq!(run.unwrap(), slow, "{pairs} pairs on {cycle}, {how}");
                }
            }
        }
    }
}

#[test]
fn motor_power_limits_a_hair_either_side_of_the_demand_run_as_one_step_at_a_time() {
    // Pass 1 tests the motor's power limit without dividing, with a slack of 10⁻⁹ that also
    // flags the steps within it of the limit (these then go through `Runner::step`). Around the
    // least peak power at which the run never meets the limit, found to 10⁻¹³ by bisection, the
    // blocks give the run of the steps one at a time, on either side.
    let c = PreparedCycle::new(&builtin("us06").unwrap());
    let binds = |v: &Vehicle| one_at_a_time(v, &c, 0).summary.limited_steps.motor > 0;
    let (lo, hi) = power_limit_bracket(binds);
    for kw in [lo, hi] {
        let v = model3_with_power(kw);
        let slow = one_at_a_time(&v, &c, 0);
        for (how, run) in every_kernel(&v, &c, 0) {
            assert_eq!(run.unwrap(), slow, "{kw} kW, {how}");
        }
    }
}

/// The Model 3 with a peak power of `kw` and torque enough that its power alone limits it.
pub(super) fn model3_with_power(kw: f64) -> Vehicle {
    let set = [
        format!("motor.peak_power_kw={kw:?}"),
        "motor.peak_torque_nm=5000".to_string(),
    ];
    Vehicle::from_toml_str("t", MODEL3, &set).unwrap()
}

/// Peak powers (kW) a relative 10⁻¹³ apart either side of the least at which the run of
/// [`model3_with_power`] no longer meets its motor's limit, as `binds` tells, found by bisection
/// between 10 and 1000 kW.
pub(super) fn power_limit_bracket(binds: impl Fn(&Vehicle) -> bool) -> (f64, f64) {
    let binds = |kw: f64| binds(&model3_with_power(kw));
    let (mut lo, mut hi) = (10.0, 1000.0);
    assert!(binds(lo) && !binds(hi));
    while (hi - lo) / hi > 1e-13 {
        let mid = 0.5 * (lo + hi);
        if binds(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    (lo, hi)
}

/// The run in blocks compiled for the build's own target with the motor map a step at a time,
/// and compiled for this CPU with the map a step at a time, four and eight steps at a time (each
/// where the CPU has the lanes; the map goes a step at a time where it has not).
fn every_kernel(
    veh: &Vehicle,
    cycle: &PreparedCycle,
    save: usize,
) -> Vec<(String, Result<VehicleRun>)> {
    let options = RunSpec::backward().recording(Record::every(save));
    let ways = [
        (Kernel::Portable, Width::Alone),
        (Kernel::detect(), Width::Alone),
        (Kernel::detect(), Width::Four),
        (Kernel::detect(), Width::Eight),
    ];
    ways.into_iter()
        .map(|(kernel, width)| {
            let paths = Choice {
                block: true,
                kernel,
                width,
            };
            let run = run_backward_on(veh, cycle, options.record.save_interval(), paths);
            (format!("{kernel:?}, map {width:?}"), run)
        })
        .collect()
}

/// The Model 3's file `text` with a second RC pair.
pub(super) fn two_rc_pairs(text: &str) -> String {
    text.replace(
        "rc_resistance_ohm = [0.010]",
        "rc_resistance_ohm = [0.006, 0.004]",
    )
    .replace(
        "rc_capacitance_f = [3000.0]",
        "rc_capacitance_f = [3000.0, 40000.0]",
    )
}

/// The run with every step taken by `Drive::step`, or its error.
pub(super) fn one_at_a_time_or_error(
    veh: &Vehicle,
    cycle: &PreparedCycle,
    save: usize,
) -> Result<VehicleRun> {
    let options = RunSpec::backward().recording(Record::every(save));
    let run = run_backward_on(
        veh,
        cycle,
        options.record.save_interval(),
        Choice::one_at_a_time(),
    )?;
    assert_eq!(
        run.paths.step,
        cycle.steps.len(),
        "every step one at a time"
    );
    Ok(run)
}

/// `cycle` with one step of 1e308 s while cruising: its energies overflow, so a block holding
/// it comes out non-finite and is dropped, and its steps go one at a time.
pub(super) fn long_step(cycle: &PreparedCycle) -> PreparedCycle {
    let mut long = cycle.clone();
    let k = (100..long.steps.len())
        .find(|&k| long.steps[k].v > 10.0 && long.steps[k].v_start > 10.0)
        .unwrap();
    long.steps[k].h = 1e308;
    long.trace.h[k] = 1e308;
    long.trace.accel[k] = (long.steps[k].v - long.steps[k].v_start) / 1e308;
    long
}

/// A walk in speed from rest, a (seconds, km/h per second) pair a step, kept within 0 to
/// 130 km/h: mostly followable, with steps hard enough to meet the limits.
pub(super) fn random_walk(trace: &[(u32, f64)]) -> PreparedCycle {
    let mut csv = String::from("time_s,speed_kmh\n0,0\n");
    let (mut t, mut speed) = (0, 0.0f64);
    for (dt, dv) in trace {
        t += dt;
        speed = (speed + dv * f64::from(*dt)).clamp(0.0, 130.0);
        csv.push_str(&format!("{t},{speed}\n"));
    }
    let cycle =
        crate::cycle::SpeedCycle::from_csv_bytes("random", "random.csv", csv.as_bytes()).unwrap();
    PreparedCycle::new(&cycle)
}

#[test]
fn extreme_inputs_end_the_same_way_in_blocks_and_one_at_a_time() {
    // Values at the edge of what validation lets through, where figures overflow: both paths
    // give the same run or the same error, naming the same step and signal.
    let udds = PreparedCycle::new(&builtin("udds").unwrap());
    let long = long_step(&udds);
    let cases: [(&[&str], &PreparedCycle); 5] = [
        (&[], &long),
        (&["road_load.c_n_per_mps2=1e306"], &udds),
        (&["body.mass_kg=1e307"], &udds),
        (&["aux.power_w=1e308"], &udds),
        (&["inverter.efficiency=1e-300"], &udds),
    ];
    let mut errors = 0;
    for (set, c) in cases {
        let set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
        let v = Vehicle::from_toml_str("t", MODEL3, &set).unwrap();
        for save in [0, 1, 7] {
            let fast = run(&v, c, &RunSpec::backward().recording(Record::every(save)));
            let slow = one_at_a_time_or_error(&v, c, save);
            let fast = fast.map(VehicleRun::without_paths);
            for (how, run) in every_kernel(&v, c, save) {
                let run = run.map(VehicleRun::without_paths);
                assert_eq!(format!("{run:?}"), format!("{fast:?}"), "{set:?}: {how}");
            }
            match (&fast, &slow) {
                (Ok(a), Ok(b)) => assert_eq!(a, b, "{set:?}"),
                (Err(a), Err(b)) => {
                    assert_eq!(a.to_string(), b.to_string(), "{set:?}");
                    errors += 1;
                }
                _ => panic!("{set:?}: {fast:?} against {slow:?}"),
            }
        }
    }
    // The long step and the auxiliaries, each with no history and two kinds of one.
    assert_eq!(
        errors, 6,
        "an extreme case no longer overflows: the test shows less"
    );
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(64))]

    /// Random cars on random traces, with the motor's, the battery's, regeneration's and the
    /// auxiliaries' limits anywhere from slack to binding most of the time: the blocks give the
    /// run that stepping one at a time gives, to the bit, or the same error.
    #[test]
    fn random_cars_and_traces_run_the_same_in_blocks(
        bolt in proptest::bool::ANY,
        mass in 800.0f64..3000.0,
        drag in 0.1f64..1.0,
        power_kw in 20.0f64..400.0,
        torque in 100.0f64..800.0,
        regen_kw in 5.0f64..150.0,
        discharge_kw in 10.0f64..400.0,
        charge_a in 5.0f64..300.0,
        soc in 0.04f64..0.97,
        aux_w in 0.0f64..5000.0,
        trace in proptest::collection::vec((1u32..4, -12.0f64..12.0), 2..120),
        save in 0usize..4,
    ) {
        let mut set = vec![
            format!("body.mass_kg={mass}"),
            format!("motor.peak_power_kw={power_kw}"),
            format!("motor.peak_torque_nm={torque}"),
            format!("motor.regen_peak_power_kw={regen_kw}"),
            format!("battery.max_discharge_power_kw={discharge_kw}"),
            format!("battery.max_charge_current_a={charge_a}"),
            format!("battery.soc_initial={soc}"),
            format!("aux.power_w={aux_w}"),
        ];
        if !bolt {
            set.push(format!("road_load.c_n_per_mps2={drag}"));
        }
        let text = if bolt { BOLT } else { MODEL3 };
        let Ok(v) = Vehicle::from_toml_str("t", text, &set) else {
            // A combination the file's own checks refuse (say, regeneration above the motor's
            // rating) is no case here.
            return Ok(());
        };
        let c = random_walk(&trace);
        let fast = run(&v, &c, &RunSpec::backward().recording(Record::every(save)));
        let slow = one_at_a_time_or_error(&v, &c, save);
        let others = every_kernel(&v, &c, save).into_iter().map(|(_, run)| run);
        for fast in std::iter::once(fast).chain(others) {
            match (&fast, &slow) {
                (Ok(a), Ok(b)) => proptest::prop_assert_eq!(a, b),
                (Err(a), Err(b)) => proptest::prop_assert_eq!(a.to_string(), b.to_string()),
                _ => proptest::prop_assert!(false, "{fast:?} against {slow:?}"),
            }
        }
    }
}

/// A run's columns go back to its thread for the next run (`block::Columns::take`): a run of
/// another car that starts where the last run's rows were must not take them up.
#[test]
fn a_run_takes_up_none_of_the_last_runs_rows() {
    use super::backward::{drive_range, RunState};
    use crate::powertrain::{Powertrain, Start};
    let cycle = PreparedCycle::new(&builtin("udds").unwrap());
    let n = cycle.steps.len();
    // A stop among the cycle's last steps, where the last run's last block holds rows, and
    // where a run starting from rest follows the trace at once.
    let first = (n - 40..n - 1)
        .find(|&k| cycle.steps[k].v_start == 0.0 && k > 0)
        .unwrap();
    let heavy =
        Vehicle::from_toml_str("model 3", MODEL3, &["body.mass_kg=2400".to_string()]).unwrap();
    let from_rest = |veh: &Vehicle| {
        let Powertrain::Electric(p) = &veh.powertrain else {
            panic!("the Model 3 is battery-electric");
        };
        let ch = &veh.chassis;
        let start = Start {
            dynamics: false,
            paths: Choice::detect(),
            engine_c: None,
        };
        let mut r = RunState::start(p, ch, (cycle.t0, 0.0), (1, n), start);
        drive_range(p, ch, &mut r, &cycle, first, n).unwrap();
        r.finish(p, ch, &veh.name, &cycle).unwrap()
    };
    // On a thread of its own (no columns to take up), and after the other car's run.
    let alone = std::thread::scope(|s| s.spawn(|| from_rest(&heavy)).join().unwrap());
    let model3 = Vehicle::from_toml_str("model 3", MODEL3, &[]).unwrap();
    let summary_only = RunSpec::backward();
    run(&model3, &cycle, &summary_only).unwrap();
    let after = from_rest(&heavy);
    assert_eq!(format!("{alone:?}"), format!("{after:?}"));
}
