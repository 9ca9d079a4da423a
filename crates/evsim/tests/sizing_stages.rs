//! Sizing beyond one objective: the battery power margin against its hand-computed value, the
//! Pareto front against the designs it was taken from, and the energy-management stage
//! (regeneration blending that lowers the consumption; gain-loop gains that do not move it).

use std::path::Path;

use evsim::sizing::{size, Evaluator, SizingSpec};
use evsim::{run, PreparedCycle, RunSpec, Vehicle};

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");

fn spec(text: &str) -> SizingSpec {
    SizingSpec::from_toml_str("size.toml", text, Some(Path::new(ROOT))).unwrap()
}

/// The paper's DC drive in its small car, its motor's power the variable.
fn paper_dc(requirements: &str, rest: &str) -> String {
    format!(
        "vehicle = \"vehicles/paper-dc-ev.toml\"\n{rest}\n\
         [requirements]\n{requirements}\n\
         [[variable]]\nkey = \"motor.peak_power_kw\"\nmin = 60.0\nmax = 100.0\n\
         [mass_model]\nglider_kg = 1100.0\n\
         [[mass_model.per_unit]]\nkey = \"motor.peak_power_kw\"\nkg_per_unit = 1.0\n"
    )
}

#[test]
fn the_battery_power_margin_is_the_packs_power_over_the_drives_peak() {
    // The DC drive's peak draw, by hand: at the corner of its envelope (350 N·m up to
    // 85 kW), the shaft's 85 kW and the armature's copper loss R_a·(T/K_m)², through an ideal
    // converter, no auxiliaries.
    let copper = 0.05 * (350.0f64 / 1.7).powi(2);
    let demand = 85_000.0 + copper;
    // The pack at the bottom of its window (SOC 0.1: 54 × 3.55 V behind 54 × 0.37 mΩ) gives
    // its 120 kW limit; with the limit lifted and 3.0 V a cell the least terminal voltage, the
    // current (E − V_min)/R at V_min.
    let (e, r, v_min) = (54.0 * 3.55, 54.0 * 0.00037, 54.0 * 3.0);
    let cases = [
        ("", 120_000.0),
        (
            "battery.max_discharge_power_kw = 10000.0\nbattery.min_voltage_v = 3.0\n",
            v_min * (e - v_min) / r,
        ),
    ];
    for (set, available) in cases {
        let text = std::fs::read_to_string(format!("{ROOT}/vehicles/paper-dc-ev.toml")).unwrap();
        let settings: Vec<String> = set.lines().map(|l| l.replace(' ', "")).collect();
        let v = Vehicle::from_toml_str("dc", &text, &settings).unwrap();
        let (pack, drive) = evsim::run::perf::battery_power_w(&v).unwrap();
        assert!((drive / demand - 1.0).abs() < 1e-9, "{drive} {demand}");
        assert!((pack / available - 1.0).abs() < 1e-9, "{pack} {available}");
    }
    // As a requirement: met at 37 %, missed at 40 %, its margin relative to 1 + limit.
    let ratio = 120_000.0 / demand;
    for (pct, met) in [(37.0, true), (40.0, false)] {
        let s = spec(&paper_dc(&format!("battery_power_margin_pct = {pct}"), ""));
        let ev = Evaluator::new(&s).unwrap();
        let d = ev.evaluate(&[85.0]).unwrap();
        let c = &d.checks[0];
        assert!(
            (c.value - 100.0 * (ratio - 1.0)).abs() < 1e-6,
            "{}",
            c.value
        );
        assert!((c.margin - (ratio / (1.0 + pct / 100.0) - 1.0)).abs() < 1e-9);
        assert_eq!(d.feasible(), met);
    }
}

/// The 2017 Bolt, its cells' capacity and its motor's power the variables.
fn bolt(top: &str, extra: &str) -> String {
    format!(
        "vehicle = \"vehicles/chevrolet-bolt-ev-2017.toml\"\n{top}\n\
         [requirements]\nrange_km = 200.0\nrange_cycle = \"udds\"\nzero_to_100_kmh_max_s = 10.0\n\
         [[variable]]\nkey = \"battery.capacity_ah\"\nmin = 15.0\nmax = 60.0\n\
         [[variable]]\nkey = \"motor.peak_power_kw\"\nmin = 50.0\nmax = 160.0\n\
         [mass_model]\nglider_kg = 997.0\ncompounding = 0.1\n\
         [[mass_model.per_unit]]\nkey = \"battery.capacity_ah\"\nkg_per_unit = 7.5\n\
         [[mass_model.per_unit]]\nkey = \"motor.peak_power_kw\"\nkg_per_unit = 1.0\n{extra}"
    )
}

#[test]
fn the_pareto_front_holds_every_design_no_other_beats() {
    let s = spec(&bolt(
        "objective = \"pareto\"\npareto = [\"mass\", \"range\"]\nlevels = 7",
        "",
    ));
    let ev = Evaluator::new(&s).unwrap();
    let sizing = size(&ev).unwrap();
    let front = sizing.front.unwrap();
    assert_eq!(front.criteria, ["mass", "range"]);
    // Every candidate of the grid evaluated anew, in full: each feasible one is matched or
    // beaten on both mass and range by a design of the front, and no design of the front is
    // beaten on both by any.
    let axis = |min: f64, max: f64| (0..7).map(move |k| min + (max - min) * k as f64 / 6.0);
    let mut feasible = Vec::new();
    for c in axis(15.0, 60.0) {
        for p in axis(50.0, 160.0) {
            let d = ev.evaluate(&[c, p]).unwrap();
            if d.feasible() {
                feasible.push((d.mass_kg, d.checks[0].value));
            }
        }
    }
    // (The chart's points: the grid's feasible designs and the refined ones.)
    assert!(front.feasible.len() > feasible.len());
    let eps = 1e-9;
    for &(m, r) in &feasible {
        assert!(
            front
                .designs
                .iter()
                .any(|d| d.criteria[0] <= m + eps && d.criteria[1] >= r - eps),
            "{m} {r} is beaten by none of the front"
        );
    }
    for d in &front.designs {
        let (m, r) = (d.criteria[0], d.criteria[1]);
        assert!(
            !feasible
                .iter()
                .any(|&(m2, r2)| m2 <= m - eps && r2 >= r + eps),
            "{m} {r} on the front is beaten"
        );
    }
    // More range costs mass along the front; the chosen design is its knee, on it.
    for w in front.designs.windows(2) {
        assert!(w[1].criteria[0] > w[0].criteria[0] && w[1].criteria[1] > w[0].criteria[1]);
    }
    // Each refined to the least power that meets 0-100 km/h in 10 s: the acceleration binds
    // on the whole front (the grid's 18.3 kW steps would leave up to a step of room).
    for d in &front.designs {
        let accel = d
            .checks
            .iter()
            .find(|c| c.name == "zero_to_100_kmh_s")
            .unwrap();
        assert!((0.0..1e-4).contains(&accel.margin), "{:?}", d.values);
    }
    let chosen = &front.designs[front.chosen];
    assert_eq!(sizing.best.unwrap().values, chosen.values);
    assert!(front.designs.len() >= 3 && front.chosen > 0 && front.chosen < front.designs.len() - 1);
}

#[test]
fn energy_management_blends_regeneration_for_less_energy_and_resizes() {
    let em = "[energy_management]\n[[energy_management.variable]]\n\
              key = \"brakes.regen_full_speed_kmh\"\nmin = 5.0\nmax = 30.0\n";
    let plain = spec(&bolt("", ""));
    let managed = spec(&bolt("", em));
    let first = size(&Evaluator::new(&plain).unwrap()).unwrap();
    let ev = Evaluator::new(&managed).unwrap();
    let second = size(&ev).unwrap();
    let c = second.control.as_ref().unwrap();
    assert_eq!(c.cycle, "udds");
    // Regeneration from lower speeds recovers more: the stage takes the lowest bound, and the
    // consumption there, run apart from the stage, is below the file's 12 km/h.
    assert_eq!(c.values, [5.0]);
    let best = second.best.as_ref().unwrap();
    let udds = PreparedCycle::new(&evsim::cycle::builtin("udds").unwrap());
    let run = |kmh: f64| {
        let v = ev
            .controlled_vehicle(&best.values, best.mass_kg, &[kmh])
            .unwrap();
        run(&v, &udds, &RunSpec::backward())
            .unwrap()
            .summary
            .consumption_wh_per_km
    };
    assert!((run(5.0) - c.wh_per_km).abs() < 1e-9);
    assert!(run(5.0) < run(12.0) && run(12.0) < run(30.0));
    assert!((c.base_wh_per_km - run(12.0)).abs() < 1e-9);
    // The size found again with the new blending: a lighter pack meets the same range.
    assert_eq!(second.rounds, 2);
    let (a, b) = (first.best.unwrap(), second.best.clone().unwrap());
    assert!(
        b.values[0] < a.values[0] && b.mass_kg < a.mass_kg,
        "{:?} {:?}",
        a.values,
        b.values
    );
    assert!(b.feasible());
    // The design file carries the stage's value.
    let text = evsim::sizing::design_text(&managed, &second, "size.toml").unwrap();
    let mut v = Vehicle::from_toml_str("design", &text, &[]).unwrap();
    let built = ev.controlled_vehicle(&b.values, b.mass_kg, &[5.0]).unwrap();
    v.name.clone_from(&built.name);
    assert_eq!(v, built);
}

#[test]
fn gains_that_do_not_move_the_energy_keep_their_values() {
    // The gain loop sets the converter's gain K from the battery error; with an ideal
    // converter the energy drawn is the armature's, whatever K is, so the stage leaves the
    // file's gains (0.002 1/V, 0.25 1/(V·s)) and moves only the blending.
    let em = "[energy_management]\ncycle = \"wltc3b-extra-high\"\nmode = \"forward\"\nlevels = 3\n\
              [[energy_management.variable]]\nkey = \"motor.gain_controller.kp_per_v\"\nmin = 0.0005\nmax = 0.01\n\
              [[energy_management.variable]]\nkey = \"motor.gain_controller.ki_per_v_s\"\nmin = 0.05\nmax = 1.0\n\
              [[energy_management.variable]]\nkey = \"brakes.regen_full_speed_kmh\"\nmin = 5.0\nmax = 20.0\n";
    let s = spec(
        &paper_dc("zero_to_100_kmh_max_s = 12.0", "")
            .replace("[[variable]]", &format!("{em}[[variable]]")),
    );
    let sizing = size(&Evaluator::new(&s).unwrap()).unwrap();
    let c = sizing.control.unwrap();
    assert_eq!(c.values[..2], [0.002, 0.25]);
    assert!(
        (c.spans[0].1 / c.spans[0].0 - 1.0).abs() < 1e-6,
        "{:?}",
        c.spans
    );
    assert!(
        (c.spans[1].1 / c.spans[1].0 - 1.0).abs() < 1e-6,
        "{:?}",
        c.spans
    );
    assert_eq!(c.values[2], 5.0);
    assert!(c.spans[2].1 > c.spans[2].0 * 1.001);
    // Backward runs do not read the gain loop: asking for it there is refused.
    let backward = paper_dc("zero_to_100_kmh_max_s = 12.0", "").replace(
        "[[variable]]",
        &format!("{}[[variable]]", em.replace("mode = \"forward\"\n", "")),
    );
    let e = SizingSpec::from_toml_str("size.toml", &backward, Some(Path::new(ROOT)))
        .unwrap_err()
        .to_string();
    assert!(e.contains("forward-facing runs only"), "{e}");
}

#[test]
fn mistakes_in_the_later_stages_are_named() {
    let cases = [
        ("objective = \"pareto\"", "", "pareto"),
        ("objective = \"pareto\"\npareto = [\"mass\", \"mass\"]", "", "two different"),
        ("objective = \"range\"", "", "Pareto axis only"),
        ("pareto = [\"mass\", \"range\"]", "", "applies with objective"),
        (
            "",
            "[energy_management]\n[[energy_management.variable]]\nkey = \"motor.peak_power_kw\"\nmin = 1.0\nmax = 2.0\n",
            "cannot set it",
        ),
        ("", "[energy_management]\n", "none given"),
    ];
    for (top, extra, why) in cases {
        let e = SizingSpec::from_toml_str("size.toml", &bolt(top, extra), Some(Path::new(ROOT)))
            .map(|_| ())
            .unwrap_err()
            .to_string();
        assert!(e.contains(why), "{why}: {e}");
    }
}

#[test]
fn a_front_over_consumption_and_range_trades_one_for_the_other() {
    // More pack gives more range and, by its mass, costs energy per km: the front is the
    // designs whose extra consumption buys range (the least motor that meets 0-100 km/h at
    // each pack, lighter still).
    let s = spec(&bolt(
        "objective = \"pareto\"\npareto = [\"consumption\", \"range\"]\nobjective_cycle = \"udds\"\nlevels = 5",
        "",
    ));
    let sizing = size(&Evaluator::new(&s).unwrap()).unwrap();
    let front = sizing.front.unwrap();
    assert_eq!(front.criteria, ["consumption", "range"]);
    assert!(front.designs.len() >= 3, "{}", front.designs.len());
    for w in front.designs.windows(2) {
        assert!(w[1].criteria[0] > w[0].criteria[0] && w[1].criteria[1] > w[0].criteria[1]);
    }
    // Each design's consumption is its UDDS run's battery Wh/km, its range the requirement's.
    let ev = Evaluator::new(&s).unwrap();
    let udds = PreparedCycle::new(&evsim::cycle::builtin("udds").unwrap());
    for d in &front.designs {
        let v = ev.vehicle(&d.values, d.mass_kg).unwrap();
        let run = run(&v, &udds, &RunSpec::backward()).unwrap();
        assert!((d.criteria[0] - run.summary.consumption_wh_per_km).abs() < 1e-9);
        assert!((d.criteria[1] - run.summary.range_km).abs() < 1e-9);
        assert!(d.feasible());
    }
}
