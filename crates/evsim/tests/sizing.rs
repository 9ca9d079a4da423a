//! Sizing (`evsim::sizing`): the mass fixed point, the search against an exhaustive
//! enumeration of a finer grid, the chosen design run again from its own file, and
//! specifications that cannot be met.

use std::path::Path;

use evsim::sizing::{size, Evaluator, SizingSpec};
use evsim::{run, PreparedCycle, RunSpec, Vehicle};

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");

fn spec(text: &str) -> SizingSpec {
    SizingSpec::from_toml_str("size.toml", text, Some(Path::new(ROOT))).unwrap()
}

/// The 2017 Bolt with its pack's cell capacity and its motor's power as variables.
fn bolt(requirements: &str, variables: &str, compounding: f64) -> String {
    format!(
        "vehicle = \"vehicles/chevrolet-bolt-ev-2017.toml\"\n\
         [requirements]\n{requirements}\n{variables}\n\
         [mass_model]\nglider_kg = 997.0\ncompounding = {compounding}\n\
         [[mass_model.per_unit]]\nkey = \"battery.capacity_ah\"\nkg_per_unit = 7.5\n\
         [[mass_model.per_unit]]\nkey = \"motor.peak_power_kw\"\nkg_per_unit = 1.0\n"
    )
}

const CAPACITY: &str = "[[variable]]\nkey = \"battery.capacity_ah\"\nmin = 15.0\nmax = 60.0\n";
const POWER: &str = "[[variable]]\nkey = \"motor.peak_power_kw\"\nmin = 50.0\nmax = 160.0\n";
const GEAR: &str =
    "[[variable]]\nkey = \"driveline.gear_ratio\"\nmin = 5.0\nmax = 9.0\nstep = 1.0\n";

#[test]
fn the_mass_is_the_fixed_point_of_its_components() {
    let s = spec(&bolt(
        "range_km = 200.0\nrange_cycle = \"udds\"",
        CAPACITY,
        0.1,
    ));
    let ev = Evaluator::new(&s).unwrap();
    // m = (997 + 7.5 × 40 + 1.0 × 150) / (1 − 0.1), the Bolt's own 150 kW.
    let (m, iterations, breakdown) = ev.mass(&[40.0]);
    let exact = (997.0 + 300.0 + 150.0) / 0.9;
    assert!((m - exact).abs() < 1e-6, "{m} {exact}");
    assert!((5..=12).contains(&iterations), "{iterations}");
    let sum: f64 = breakdown.iter().map(|(_, kg)| kg).sum();
    assert!((sum - m).abs() < 1e-9);
    // The vehicle built for it carries that mass.
    assert_eq!(ev.vehicle(&[40.0], m).unwrap().chassis.mass_kg, m);
}

/// The best feasible objective over an enumeration of `values` (each a full candidate).
fn exhaustive(ev: &Evaluator<'_>, candidates: &[Vec<f64>]) -> f64 {
    candidates
        .iter()
        .filter_map(|c| ev.evaluate(c).ok())
        .filter(|d| d.feasible())
        .map(|d| d.objective)
        .fold(f64::INFINITY, f64::min)
}

fn levels(min: f64, max: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|k| min + (max - min) * k as f64 / (n - 1) as f64)
        .collect()
}

#[test]
fn no_design_of_a_finer_grid_beats_the_one_chosen() {
    // Binding range (the pack alone), binding acceleration (the motor alone), and both with a
    // discrete gear that the top speed and the acceleration pull apart.
    let cases = [
        (
            bolt("range_km = 250.0\nrange_cycle = \"udds\"", CAPACITY, 0.1),
            vec![levels(15.0, 60.0, 31)],
        ),
        (
            bolt("zero_to_100_kmh_max_s = 9.0", POWER, 0.1),
            vec![levels(50.0, 160.0, 31)],
        ),
        (
            bolt(
                "range_km = 250.0\nrange_cycle = \"udds\"\nzero_to_100_kmh_max_s = 10.0\ntop_speed_min_kmh = 150.0",
                &format!("{POWER}{GEAR}"),
                0.05,
            ),
            vec![levels(50.0, 160.0, 13), vec![5.0, 6.0, 7.0, 8.0, 9.0]],
        ),
    ];
    for (text, axes) in cases {
        let s = spec(&format!("levels = 5\n{text}"));
        let ev = Evaluator::new(&s).unwrap();
        let sizing = size(&ev).unwrap();
        let best = sizing.best.expect("feasible");
        assert!(best.feasible());
        // The full factorial of the finer axes.
        let mut candidates = vec![Vec::new()];
        for axis in &axes {
            candidates = candidates
                .into_iter()
                .flat_map(|c: Vec<f64>| {
                    axis.iter().map(move |&x| {
                        let mut c = c.clone();
                        c.push(x);
                        c
                    })
                })
                .collect();
        }
        let finer = exhaustive(&ev, &candidates);
        assert!(
            best.objective <= finer * (1.0 + 1e-9),
            "chosen {} against {} on the finer grid ({:?})",
            best.objective,
            finer,
            best.values
        );
        // The binding requirement sits at its limit (the refinement's bisection), give or take
        // what a 2⁻²⁰ share of a grid interval moves it.
        let tightest = best
            .checks
            .iter()
            .map(|c| c.margin)
            .fold(f64::INFINITY, f64::min);
        assert!(
            (0.0..1e-3).contains(&tightest),
            "{tightest} {:?}",
            best.checks
        );
    }
}

#[test]
fn the_chosen_design_meets_its_requirements_when_run_from_its_own_file() {
    let s = spec(&bolt(
        "range_km = 220.0\nrange_cycle = \"udds\"\nzero_to_100_kmh_max_s = 9.5",
        &format!("{CAPACITY}{POWER}"),
        0.1,
    ));
    let ev = Evaluator::new(&s).unwrap();
    let best = size(&ev).unwrap().best.unwrap();
    let mut values: Vec<(String, f64)> = vec![
        ("battery.capacity_ah".into(), best.values[0]),
        ("motor.peak_power_kw".into(), best.values[1]),
    ];
    values.push(("body.mass_kg".into(), best.mass_kg));
    let text = evsim::calibrate::set_in_text(&s.vehicle_text, &values).unwrap();
    let v = Vehicle::from_toml_str("design.toml", &text, &[]).unwrap();
    let udds = PreparedCycle::new(&evsim::cycle::resolve_cycle("udds").unwrap());
    let range = run(&v, &udds, &RunSpec::backward())
        .unwrap()
        .summary
        .range_km;
    let perf = evsim::run::perf::performance(&v).unwrap();
    let check = |name: &str| best.checks.iter().find(|c| c.name == name).unwrap().value;
    assert_eq!(range, check("range_km"));
    assert!(range >= 220.0);
    assert!(perf.zero_to_100_kmh_s.unwrap() <= 9.5);
    assert!((perf.zero_to_100_kmh_s.unwrap() - check("zero_to_100_kmh_s")).abs() < 1e-12);
}

#[test]
fn a_specification_that_cannot_be_met_says_which_requirement_and_the_best_reached() {
    let s = spec(&bolt(
        "range_km = 900.0\nrange_cycle = \"udds\"\nzero_to_100_kmh_max_s = 12.0",
        CAPACITY,
        0.1,
    ));
    let ev = Evaluator::new(&s).unwrap();
    let sizing = size(&ev).unwrap();
    assert!(sizing.best.is_none());
    assert_eq!(sizing.unmet.len(), 1, "{:?}", sizing.unmet);
    let u = &sizing.unmet[0];
    assert_eq!(u.name, "range_km");
    // The most pack gives the most range (60 Ah), short of 900 km.
    assert_eq!(u.at, [60.0]);
    assert!(u.best_value < 900.0 && u.best_value > 300.0 && u.best_margin < 0.0);
}

#[test]
fn mistakes_in_the_specification_are_named() {
    let base = bolt("range_km = 200.0\nrange_cycle = \"udds\"", CAPACITY, 0.1);
    let cases = [
        (base.replace("range_cycle = \"udds\"", ""), "range_cycle"),
        (base.replace("min = 15.0", "min = 70.0"), "variable[0]"),
        (
            base.replace("battery.capacity_ah\"\nmin", "body.mass_kg\"\nmin"),
            "mass model's key",
        ),
        (format!("{base}\nspeed = 3\n"), "unknown field"),
        (
            base.replace(
                "range_km = 200.0\nrange_cycle = \"udds\"",
                "max_mass_kg = 2000.0",
            ),
            "asks for nothing",
        ),
        (
            base.replace("compounding = 0.1", "compounding = 1.5"),
            "compounding",
        ),
    ];
    for (text, why) in cases {
        let e = SizingSpec::from_toml_str("size.toml", &text, Some(Path::new(ROOT)))
            .map(|_| ())
            .unwrap_err()
            .to_string();
        assert!(e.contains(why), "{why}: {e}");
    }
    // A mass term on a key the vehicle file does not hold.
    let s = spec(&base.replace(
        "key = \"motor.peak_power_kw\"",
        "key = \"motor.peak_watts\"",
    ));
    let e = Evaluator::new(&s).unwrap_err().to_string();
    assert!(e.contains("motor.peak_watts"), "{e}");
}

#[test]
fn the_binding_requirements_margin_crosses_zero_at_the_chosen_value() {
    let s = spec(&bolt(
        "range_km = 250.0\nrange_cycle = \"udds\"",
        CAPACITY,
        0.1,
    ));
    let ev = Evaluator::new(&s).unwrap();
    let best = size(&ev).unwrap().best.unwrap();
    let m = &evsim::sizing::margins(&ev, &best).unwrap()[0];
    assert_eq!(m.key, "battery.capacity_ah");
    let (_, range) = m.margins.iter().find(|(n, _)| *n == "range_km").unwrap();
    for (x, margin) in m.x.iter().zip(range) {
        // Below the chosen capacity the range is missed, above it met (more pack, more range,
        // the mass it adds notwithstanding).
        if *x < best.values[0] - 1e-9 {
            assert!(*margin < 0.0, "{x} {margin}");
        } else if *x > best.values[0] + 1e-9 {
            assert!(*margin > 0.0, "{x} {margin}");
        }
    }
    // The mass rises with the pack: 7.5 kg per Ah, compounded by 1/(1 − 0.1).
    let slope = (m.mass_kg[m.mass_kg.len() - 1] - m.mass_kg[0]) / (m.x[m.x.len() - 1] - m.x[0]);
    assert!((slope - 7.5 / 0.9).abs() < 1e-6, "{slope}");
}

#[test]
fn a_cycle_followed_within_the_epa_band_sizes_the_motor() {
    // US06 forward-facing: the least power whose driver stays within ±2 mph / ±1 s.
    let s = spec(&format!(
        "levels = 5\n{}",
        bolt(
            "follow_cycle = \"us06\"",
            &POWER.replace("min = 50.0", "min = 20.0"),
            0.1
        )
    ));
    let ev = Evaluator::new(&s).unwrap();
    let best = size(&ev).unwrap().best.unwrap();
    let c = best
        .checks
        .iter()
        .find(|c| c.name == "follow_cycle_outside_kmh")
        .unwrap();
    assert_eq!(c.value, 0.0);
    let us06 = PreparedCycle::new(&evsim::cycle::resolve_cycle("us06").unwrap());
    let options = evsim::RunSpec {
        mode: evsim::run::Mode::Forward {
            time_step_s: evsim::run::FORWARD_STEP_S,
            driver: evsim::control::Driver::default(),
        },
        record: evsim::Record::every(0),
        ..evsim::RunSpec::backward()
    };
    let follow = |kw: f64| {
        let (m, _, _) = ev.mass(&[kw]);
        let v = ev.vehicle(&[kw], m).unwrap();
        evsim::run(&v, &us06, &options)
            .unwrap()
            .forward
            .unwrap()
            .tolerance
    };
    assert_eq!(follow(best.values[0]).violations, 0);
    // A little less power leaves the band (the design sits on the boundary).
    let weaker = follow(best.values[0] - 2.0);
    assert!(
        weaker.violations > 0 && weaker.worst_kmh > 0.0,
        "{weaker:?}"
    );
}
