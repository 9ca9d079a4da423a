//! Runs at an ambient temperature with the pack conditioned (a heater, a chiller) and a coolant
//! loop: their heat and energy on their own lines, their keys checked.

mod thermal_common;

use evsim::run;
use thermal_common::*;

#[test]
fn a_pack_heater_warms_the_pack_and_its_energy_has_its_own_line() {
    let c = udds();
    let v = vehicle(
        &thermal(""),
        &[
            "thermal.pack.heater_capacity_w=4000.0",
            "thermal.pack.heater_set_point_c=5.0",
        ],
    );
    let base = run(&vehicle(&thermal(""), &[]), &c, &NONE.at(Some(at(-6.7)))).unwrap();
    let run = run(&v, &c, &NONE.at(Some(at(-6.7)))).unwrap();
    let s = &run.summary;
    let th = s.thermal.as_ref().unwrap();
    assert!(s.ledger.closure_relative_error < 1e-9);
    assert!(th.heat_closure_relative_error < 1e-9);
    // A resistance heater: its heat is its electrical energy, the ledger's own line.
    assert!((th.pack_heater_wh - th.pack_conditioning_heat_wh).abs() < 1e-9);
    assert_eq!(s.ledger.wh("pack_conditioning_wh"), Some(th.pack_heater_wh));
    assert_eq!(base.summary.ledger.wh("pack_conditioning_wh"), None);
    // 4 kW for the 1369 s at most; the pack (193.5 kJ/K) rises at most 4 kW × t / C.
    let most_wh = 4000.0 * s.duration_s / 3600.0;
    assert!(th.pack_heater_wh > 0.3 * most_wh && th.pack_heater_wh <= most_wh * (1.0 + 1e-12));
    let rise_most = 4000.0 * s.duration_s / 193_522.0;
    assert!(th.pack_end_c > base.summary.thermal.as_ref().unwrap().pack_end_c + 5.0);
    assert!(
        // (at its set point, give or take what the losses of a step differ from the last's)
        th.pack_end_c < -6.7 + rise_most + 1.0 && (th.pack_end_c - 5.0).abs() < 0.01,
        "{} {rise_most}",
        th.pack_end_c
    );
    // The warmer pack's resistances are lower (its loss is not: the heater's own current
    // flows through them).
    let base_th = base.summary.thermal.as_ref().unwrap();
    assert!(th.resistance_factor_end < 0.8 * base_th.resistance_factor_end);
    let aux = v.chassis.aux_power_w * s.duration_s / 3600.0;
    assert!((s.ledger.wh("aux_wh").unwrap() - aux).abs() < 1e-9 * aux);
}

#[test]
fn a_pack_chiller_holds_the_pack_down_at_its_cop() {
    let c = udds();
    let v = vehicle(
        &thermal(""),
        &[
            "thermal.pack.chiller_capacity_w=3000.0",
            "thermal.pack.chiller_set_point_c=30.0",
            "thermal.pack.chiller_cop=2.5",
        ],
    );
    let hot = Ambient {
        ambient_c: 40.0,
        soak_c: Some(40.0),
    };
    let s = run(&v, &c, &NONE.at(Some(hot))).unwrap().summary;
    let th = s.thermal.as_ref().unwrap();
    assert!(s.ledger.closure_relative_error < 1e-9 && th.heat_closure_relative_error < 1e-9);
    assert!(th.pack_conditioning_heat_wh < 0.0 && th.pack_end_c < 40.0);
    assert!((th.pack_chiller_wh * 2.5 + th.pack_conditioning_heat_wh).abs() < 1e-9);
    assert_eq!(th.pack_heater_wh, 0.0);
}

#[test]
fn conditioning_keys_come_with_their_set_points() {
    let text = thermal("");
    for (set, key) in [
        (
            vec!["thermal.pack.heater_capacity_w=1000.0"],
            "heater_set_point_c",
        ),
        (
            vec![
                "thermal.pack.chiller_capacity_w=1000.0",
                "thermal.pack.chiller_set_point_c=30.0",
            ],
            "chiller_cop",
        ),
        (
            vec!["thermal.pack.heater_set_point_c=5.0"],
            "heater_set_point_c",
        ),
    ] {
        let set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
        let e = Vehicle::from_toml_str("v", &text, &set)
            .unwrap_err()
            .to_string();
        assert!(e.contains(key), "{e}");
    }
}

#[test]
fn a_coolant_loop_carries_the_drives_losses_to_the_pack_and_the_radiator() {
    let c = udds();
    let text = format!(
        "{}\n[thermal.coolant]\nheat_capacity_j_per_k = 40000.0\n\
         conductance_to_pack_w_per_k = 30.0\nradiator_w_per_k = 20.0\n",
        thermal("")
    );
    let v = vehicle(&text, &[]);
    let s = run(&v, &c, &NONE.at(Some(at(-6.7)))).unwrap().summary;
    let th = s.thermal.as_ref().unwrap();
    let k = th.coolant.unwrap();
    assert!(th.heat_closure_relative_error < 1e-9 && s.ledger.closure_relative_error < 1e-9);
    // Its heat is the drive's losses, the ledger's motor and inverter lines.
    let drive = s.ledger.wh("motor_wh").unwrap() + s.ledger.wh("inverter_wh").unwrap();
    assert!(
        (k.drive_heat_wh - drive).abs() < 1e-9 * drive,
        "{} {drive}",
        k.drive_heat_wh
    );
    // It warms above ambient and warms the pack, which ends warmer than without the loop.
    let without = run(&vehicle(&thermal(""), &[]), &c, &NONE.at(Some(at(-6.7)))).unwrap();
    let pack_without = without.summary.thermal.unwrap().pack_end_c;
    assert!(k.end_c > -6.7 && k.to_pack_wh > 0.0 && k.to_ambient_wh > 0.0);
    assert!(
        th.pack_end_c > pack_without,
        "{} {pack_without}",
        th.pack_end_c
    );
}
