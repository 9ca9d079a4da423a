//! The key list against the readers: it names every key they accept and nothing else, its
//! defaults are what a run takes, its required keys are refused when left out, its templates
//! run, and `docs/keys.md` is what it generates.

use super::*;
use crate::{DriveScenario, Scenario, Vehicle};

const MODEL3: &str = include_str!("../../../../../vehicles/tesla-model-3-lr-awd-2022.toml");
const DC: &str = include_str!("../../../../../vehicles/paper-dc-ev.toml");
const PAPER: &str = include_str!("../../../../../scenarios/paper.toml");
const IDEAL: &str = include_str!("../../../../../vehicles/ideal-drive-model-3-chassis.toml");
const CAMRY: &str = include_str!("../../../../../vehicles/toyota-camry-le-2.5-8at-2022.toml");
const PRIUS: &str = include_str!("../../../../../vehicles/toyota-prius-2022.toml");
const ACCORD: &str = include_str!("../../../../../vehicles/honda-accord-hybrid-2022.toml");
const MIRAI: &str = include_str!("../../../../../vehicles/toyota-mirai-2022.toml");
const ELANTRA_HYBRID: &str =
    include_str!("../../../../../vehicles/hyundai-elantra-hybrid-blue-2022.toml");

/// Whether `path` is a key of the conventional drive's sections.
fn conventional(path: &str) -> bool {
    ["engine.", "transmission.", "fuel."]
        .iter()
        .any(|s| path.starts_with(s))
}

fn table(text: &str) -> toml::Table {
    text.parse().unwrap()
}

fn section_mut<'a>(t: &'a mut toml::Table, section: &str) -> &'a mut toml::Table {
    let mut current = t;
    for part in section.split('.').filter(|p| !p.is_empty()) {
        let (name, array) = match part.strip_suffix("[]") {
            Some(n) => (n, true),
            None => (part, false),
        };
        let entry = current
            .entry(name.to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        current = if array {
            entry.as_array_mut().unwrap()[0].as_table_mut().unwrap()
        } else {
            entry.as_table_mut().unwrap()
        };
    }
    current
}

/// The field names the reader of `section` accepts, from serde's message for an unknown one.
fn accepted(mut t: toml::Table, section: &str, read: &dyn Fn(&str) -> String) -> Vec<String> {
    section_mut(&mut t, section).insert("zz_probe".into(), toml::Value::Integer(1));
    let message = read(&toml::to_string(&t).unwrap());
    let list = message
        .split("unknown field `zz_probe`, expected ")
        .nth(1)
        .unwrap_or_else(|| panic!("{section}: {message}"));
    let list = list.lines().next().unwrap();
    list.split('`')
        .skip(1)
        .step_by(2)
        .map(str::to_string)
        .collect()
}

/// Every key the reader takes, by probing each section the list names.
fn reader_keys(kind: Kind, base: &toml::Table, read: &dyn Fn(&str) -> String) -> Vec<String> {
    let mut sections: Vec<&str> = kind.keys().iter().map(|k| split(k.path).0).collect();
    sections.dedup();
    let mut out = Vec::new();
    for s in sections {
        for name in accepted(base.clone(), s, read) {
            // A field that is itself a section (`motor.gain_controller`, `body`) is listed by
            // its own probe.
            let path = if s.is_empty() {
                name
            } else {
                format!("{s}.{name}")
            };
            let is_section = kind.keys().iter().any(|k| {
                k.path.starts_with(&format!("{path}.")) || k.path.starts_with(&format!("{path}[]."))
            });
            if !is_section {
                out.push(path);
            }
        }
    }
    out.sort();
    out
}

fn listed(kind: Kind) -> Vec<String> {
    let mut v: Vec<String> = kind.keys().iter().map(|k| k.path.to_string()).collect();
    v.sort();
    v
}

fn vehicle_error(text: &str) -> String {
    Vehicle::from_toml_str("v", text, &[])
        .unwrap_err()
        .to_string()
}

/// The Model 3 with a DC motor's section, a gain controller and a drive of two machines, so
/// that every section is there to probe.
fn every_section() -> toml::Table {
    let mut t = table(MODEL3);
    let dc = table(DC);
    let motor = section_mut(&mut t, "motor");
    motor.insert(
        "gain_controller".into(),
        dc["motor"]["gain_controller"].clone(),
    );
    let unit: toml::Table = "machine = \"induction\"\npower_share = 1.0"
        .parse()
        .unwrap();
    motor.insert(
        "unit".into(),
        toml::Value::Array(vec![toml::Value::Table(unit)]),
    );
    // A power split's [generator] takes [motor]'s keys.
    let generator = t["motor"].clone();
    t.insert("generator".into(), generator);
    t.insert("thermal".into(), toml::Value::Table(table(THERMAL)));
    t
}

/// A `[thermal]` section with every key (a heat pump's too).
const THERMAL: &str = "step_s = 10.0
[pack]
heat_capacity_j_per_k = 193522.0
conductance_to_ambient_w_per_k = 58.3
conductance_to_cabin_w_per_k = 1.2
activation_energy_j_per_mol = 20000.0
reference_c = 25.0
[cabin]
heat_capacity_j_per_k = 74366.5
shell_w_per_m2_k = 15.0
film_at_rest_w_per_m2_k = 234.8
length_m = 5.7
area_m2 = 10.07
other_heat_w = 0.0
[coolant]
heat_capacity_j_per_k = 40000.0
conductance_to_pack_w_per_k = 30.0
radiator_w_per_k = 70.0
[hvac]
set_point_c = 22.0
heater = \"heat_pump\"
heating_capacity_w = 15000.0
cooling_capacity_w = 5000.0
cooling_fraction_of_carnot = 0.17
heat_pump_fraction_of_carnot = 0.3
heat_pump_capacity_w = 5000.0
heat_pump_min_ambient_c = -10.0
cop_max = 10.0
";

#[test]
fn the_vehicle_list_names_every_key_the_reader_takes_and_no_other() {
    assert_eq!(
        reader_keys(Kind::Vehicle, &every_section(), &vehicle_error),
        listed(Kind::Vehicle)
    );
}

#[test]
fn the_scenario_list_names_every_key_the_reader_takes_and_no_other() {
    let read = |text: &str| {
        Scenario::from_toml_str("s", text, None, &[])
            .unwrap_err()
            .to_string()
    };
    assert_eq!(
        reader_keys(Kind::Scenario, &table(PAPER), &read),
        listed(Kind::Scenario)
    );
}

#[test]
fn the_drive_and_sweep_lists_name_every_key_their_readers_take() {
    let drive = table(&template(Kind::Drive));
    let read = |text: &str| {
        DriveScenario::from_toml_str("d", text, None, &[])
            .unwrap_err()
            .to_string()
    };
    assert_eq!(reader_keys(Kind::Drive, &drive, &read), listed(Kind::Drive));
    let mut sweep = table(&template(Kind::Sweep));
    let derived: toml::Table =
        "key = \"aux.power_w\"\nfrom = \"body.mass_kg\"\nbase = 0.0\nper_unit = 0.1"
            .parse()
            .unwrap();
    sweep.insert(
        "derived".into(),
        toml::Value::Array(vec![toml::Value::Table(derived)]),
    );
    let read = |text: &str| {
        crate::sweep::Sweep::from_toml_str("s", text, None)
            .unwrap_err()
            .to_string()
    };
    assert_eq!(reader_keys(Kind::Sweep, &sweep, &read), listed(Kind::Sweep));
}

#[test]
fn the_sizing_list_names_every_key_its_reader_takes() {
    // The template with its commented sections given, so that each can be probed.
    let mut sizing = table(&template(Kind::Sizing));
    let extra: toml::Table = "[[cost]]\nkey = \"battery.cells_parallel\"\nper_unit = 1.0\n\
         [energy_management]\ncycle = \"udds\"\n\
         [[energy_management.variable]]\nkey = \"brakes.regen_full_speed_kmh\"\nmin = 5.0\nmax = 20.0\n"
        .parse()
        .unwrap();
    sizing.extend(extra);
    let read = |text: &str| {
        crate::sizing::SizingSpec::from_toml_str("s", text, None)
            .unwrap_err()
            .to_string()
    };
    assert_eq!(
        reader_keys(Kind::Sizing, &sizing, &read),
        listed(Kind::Sizing)
    );
    // A missing required key is named with every other one.
    let mut t = table(&template(Kind::Sizing));
    t.remove("vehicle");
    remove(&mut t, "mass_model.glider_kg");
    let e = read(&toml::to_string(&t).unwrap());
    assert!(
        e.contains("missing keys: vehicle, mass_model.glider_kg"),
        "{e}"
    );
}

/// A base file in which `path` takes effect: the physical road load's density, the DC machine's
/// keys, the gain controller's.
fn base_for(path: &str) -> toml::Table {
    if path == "road_load.air_density_kg_m3" {
        let mut t = table(MODEL3);
        let rl: toml::Table = "drag_coefficient = 0.23\nfrontal_area_m2 = 2.22\nrolling_resistance_coefficient = 0.0085".parse().unwrap();
        t.insert("road_load".into(), toml::Value::Table(rl));
        remove(&mut t, "motor.drag_in_road_load");
        return t;
    }
    if path.starts_with("motor.current_loop") || path.starts_with("motor.gain_controller") {
        return table(DC);
    }
    if path.starts_with("ideal.") {
        return table(IDEAL);
    }
    if path.starts_with("hybrid.") {
        return table(ELANTRA_HYBRID);
    }
    if path.starts_with("planetary.") {
        return table(PRIUS);
    }
    if path.starts_with("series.") {
        return table(ACCORD);
    }
    if path.starts_with("fuel_cell.") {
        return table(MIRAI);
    }
    if conventional(path) {
        return table(CAMRY);
    }
    if path.starts_with("thermal.") {
        let mut t = table(MODEL3);
        let mut thermal = table(THERMAL);
        if path == "thermal.hvac.heater" {
            // The default heater takes no heat pump's keys.
            let hvac = section_mut(&mut thermal, "hvac");
            hvac.retain(|k, _| !k.starts_with("heat_pump_"));
        }
        t.insert("thermal".into(), toml::Value::Table(thermal));
        return t;
    }
    let mut t = table(MODEL3);
    if path.starts_with("battery.rc_") {
        // The pairs' two lists go together: the default of one needs the other's too.
        remove(&mut t, "battery.rc_resistance_ohm");
        remove(&mut t, "battery.rc_capacitance_f");
    }
    t
}

fn remove(t: &mut toml::Table, path: &str) {
    let (s, name) = split(path);
    section_mut(t, s).remove(name);
}

fn set(t: &mut toml::Table, path: &str, value: &str) {
    let (s, name) = split(path);
    let v: toml::Table = format!("v = {value}").parse().unwrap();
    section_mut(t, s).insert(name.to_string(), v["v"].clone());
}

#[test]
fn each_documented_default_is_what_a_vehicle_takes_without_the_key() {
    let mut checked = 0;
    for k in Kind::Vehicle.keys() {
        let Need::Default(value) = k.need else {
            continue;
        };
        // [generator] is [motor]'s schema, whose defaults are checked as [motor]'s.
        if k.path.starts_with("generator.") {
            continue;
        }
        let mut without = base_for(k.path);
        remove(&mut without, k.path);
        let mut with = without.clone();
        set(&mut with, k.path, value);
        let a = Vehicle::from_table("v", without).unwrap_or_else(|e| panic!("{}: {e}", k.path));
        let b = Vehicle::from_table("v", with).unwrap_or_else(|e| panic!("{}: {e}", k.path));
        assert_eq!(a, b, "{}: the default is not {value}", k.path);
        checked += 1;
    }
    assert!(checked >= 20, "{checked}");
}

#[test]
fn each_documented_default_of_a_scenario_is_what_it_takes() {
    for k in Kind::Scenario.keys() {
        let Need::Default(value) = k.need else {
            continue;
        };
        let mut without = table(PAPER);
        remove(&mut without, k.path);
        let mut with = without.clone();
        set(&mut with, k.path, value);
        let read = |t: toml::Table| {
            Scenario::from_toml_str("s", &toml::to_string(&t).unwrap(), None, &[]).unwrap()
        };
        assert_eq!(read(without), read(with), "{}", k.path);
    }
}

#[test]
fn every_missing_required_key_is_named_at_once() {
    let mut t = table(MODEL3);
    for path in [
        "body.mass_kg",
        "driveline.gear_ratio",
        "battery.ocv_v",
        "name",
    ] {
        remove(&mut t, path);
    }
    let e = Vehicle::from_table("v", t).unwrap_err().to_string();
    assert_eq!(
        e,
        "v: missing keys: name, body.mass_kg, driveline.gear_ratio, battery.ocv_v (`evsim keys vehicle` lists every key; `evsim new vehicle` writes a template)"
    );
    // Each required key alone, in each kind's own file.
    for k in Kind::Vehicle
        .keys()
        .iter()
        .filter(|k| k.need == Need::Required && !k.path.starts_with("generator."))
    {
        let mut t = if k.path.starts_with("ideal.") {
            table(IDEAL)
        } else if k.path.starts_with("planetary.") {
            table(PRIUS)
        } else if k.path.starts_with("series.") {
            table(ACCORD)
        } else if k.path.starts_with("fuel_cell.") {
            table(MIRAI)
        } else if conventional(k.path) {
            table(CAMRY)
        } else {
            every_section()
        };
        remove(&mut t, k.path);
        let e = Vehicle::from_table("v", t).unwrap_err().to_string();
        let shown = k.path.replace("[]", "[0]");
        assert!(
            e.contains(&format!("missing key: {shown}")),
            "{}: {e}",
            k.path
        );
    }
    let mut t = table(PAPER);
    t.remove("cycle");
    remove(&mut t, "motor.armature_resistance_ohm");
    let e = Scenario::from_toml_str("s", &toml::to_string(&t).unwrap(), None, &[]).unwrap_err();
    assert!(
        e.to_string()
            .contains("missing keys: motor.armature_resistance_ohm, [cycle]"),
        "{e}"
    );
}

#[test]
fn the_templates_read_and_run_as_written() {
    use crate::cycle::builtin;
    let vehicle = template(Kind::Vehicle);
    let v = Vehicle::from_toml_str("new vehicle", &vehicle, &[]).unwrap();
    assert_eq!(v.implausible(), []);
    let run = crate::run(
        &v,
        &crate::PreparedCycle::new(&builtin("udds").unwrap()),
        &crate::RunSpec::backward(),
    )
    .unwrap();
    assert!(run.summary.trace_miss_max_kmh < 0.1);
    // It is the Model 3 of vehicles/ (the same values), written from the key list.
    let mut m3 = Vehicle::from_toml_str("m3", MODEL3, &[]).unwrap();
    m3.name = "My sedan".into();
    assert_eq!(v, m3);
    let s = Scenario::from_toml_str("new scenario", &template(Kind::Scenario), None, &[]).unwrap();
    crate::run_paper(&s.model, s.options, &s.origin).unwrap();
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("vehicle.toml"), &vehicle).unwrap();
    DriveScenario::from_toml_str("new drive", &template(Kind::Drive), Some(dir.path()), &[])
        .unwrap();
    let sweep =
        crate::sweep::Sweep::from_toml_str("new sweep", &template(Kind::Sweep), Some(dir.path()))
            .unwrap();
    assert_eq!(sweep.total_cases(), 2 * 3);
    // The sizing template sizes the template vehicle's parallel strings to its range.
    let spec = crate::sizing::SizingSpec::from_toml_str(
        "new sizing",
        &template(Kind::Sizing),
        Some(dir.path()),
    )
    .unwrap();
    let sized = crate::sizing::size(&crate::sizing::Evaluator::new(&spec).unwrap()).unwrap();
    let best = sized.best.unwrap();
    assert!(best.feasible() && (30.0..=60.0).contains(&best.values[0]));
    // Every key is in its template, set or commented out (but those left out on purpose).
    for kind in Kind::ALL {
        let text = template(kind);
        for k in kind.keys().iter().filter(|k| k.example != Example::Omitted) {
            let name = split(k.path).1;
            assert!(
                text.lines().any(|l| l
                    .trim_start_matches("# ")
                    .starts_with(&format!("{name} = "))),
                "{}",
                k.path
            );
        }
    }
}

#[test]
fn the_keys_document_is_up_to_date() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/keys.md");
    let on_disk = std::fs::read_to_string(path).unwrap_or_default();
    assert!(
        on_disk == markdown(),
        "docs/keys.md is stale: cargo run -- keys --markdown > docs/keys.md"
    );
}
