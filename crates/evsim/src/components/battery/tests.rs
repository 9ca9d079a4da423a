//! The pack's tests: hand-worked circuits, limits and energies.
use super::*;

/// A 100 Ah pack with a linear OCV (300 to 400 V), 0.1 Ω and the given RC pairs.
pub(super) fn pack(rc: [RcPair; 2]) -> Pack {
    Pack {
        capacity_c: 100.0 * 3600.0,
        ocv: Table1::new("t", "s", "v", vec![0.0, 1.0], vec![300.0, 400.0]).unwrap(),
        r0: Table1::constant(0.1),
        rc,
        soc_min: 0.05,
        soc_max: 0.95,
        max_discharge_current_a: 500.0,
        max_charge_current_a: 200.0,
        max_discharge_power_w: f64::INFINITY,
        max_charge_power_w: f64::INFINITY,
        min_voltage_v: 0.0,
        max_voltage_v: f64::INFINITY,
    }
}

#[test]
fn resistive_pack_by_hand() {
    // SOC 0.5: OCV 350 V, R 0.1 Ω. P = 35 kW: 0.1·I² − 350·I + 35000 = 0 → I = 101.6 A.
    let p = pack([RcPair::default(); 2]);
    let mut s = p.initial_state(0.5);
    let k = p.constants(1.0);
    let c = p.circuit(&mut s, &k);
    let f = p.step(&mut s, &k, &c, 35_000.0);
    let i = (350.0 - (350.0f64.powi(2) - 4.0 * 0.1 * 35_000.0).sqrt()) / 0.2;
    assert!((f.current_a - i).abs() < 1e-9);
    assert!((f.power_w - 35_000.0).abs() < 1e-6);
    assert!((f.chemical_j - (f.power_w + f.r0_loss_j)).abs() < 1e-6);
    // SOC falls by I·h/Q.
    assert!((s.soc - (0.5 - i / 360_000.0)).abs() < 1e-15);
}

#[test]
fn rc_pair_follows_its_exponential_and_the_ledger_closes() {
    // Constant 100 A into one RC pair (R = 0.05 Ω, C = 1000 F, τ = 50 s) for 50 steps of 1 s:
    // v(50 s) = I·R·(1 − e^{−1}) = 5·0.63212 = 3.1606 V.
    let p = pack([
        RcPair {
            resistance_ohm: 0.05,
            capacitance_f: 1000.0,
        },
        RcPair::default(),
    ]);
    let mut s = p.initial_state(0.9);
    let k = p.constants(1.0);
    let (mut chem, mut out, mut loss) = (0.0, 0.0, 0.0);
    for _ in 0..50 {
        // Choose the power that gives 100 A on this step: P = (E − 100·R)·100.
        let c = p.circuit(&mut s, &k);
        let f = p.step(&mut s, &k, &c, (c.e - 100.0 * c.r) * 100.0);
        assert!((f.current_a - 100.0).abs() < 1e-9);
        chem += f.chemical_j;
        out += f.power_w;
        loss += f.r0_loss_j + f.rc_loss_j + f.rc_stored_j;
    }
    assert!((s.v_rc[0] - 5.0 * (1.0 - (-1.0f64).exp())).abs() < 1e-9);
    assert!((chem - out - loss).abs() < 1e-6 * chem);
    // Stored energy ½CV² at the end.
    let stored = 0.5 * 1000.0 * s.v_rc[0].powi(2);
    assert!(stored > 0.0);
}

#[test]
fn limits_by_hand() {
    let p = pack([RcPair::default(); 2]);
    let s = p.initial_state(0.5);
    let c = p.circuit(&mut s.clone(), &p.constants(1.0));
    let (dis, chg) = p.available(&s, &c);
    // Current limit 500 A: (350 − 50)·500 = 150 kW; charge 200 A: (350 + 20)·(−200) = −74 kW.
    assert!(
        (dis - 150_000.0).abs() < 1e-6 && (chg + 74_000.0).abs() < 1e-6,
        "{dis} {chg}"
    );
    // Outside the window nothing is allowed in that direction.
    let mut low = p.initial_state(0.05);
    let c_low = p.circuit(&mut low, &p.constants(1.0));
    assert_eq!(p.available(&low, &c_low).0, 0.0);
    let mut high = p.initial_state(0.95);
    let c_high = p.circuit(&mut high, &p.constants(1.0));
    assert_eq!(p.available(&high, &c_high).1, 0.0);
    // Near the window's ends the SOC room bounds the current: 0.0001 of 100 Ah is 36 A for a
    // 1 s step, so at most about (E − 36·R)·36 W.
    let mut near = p.initial_state(0.0501);
    let c_near = p.circuit(&mut near, &p.constants(1.0));
    let i = 0.0001 * 360_000.0;
    assert!((p.available(&near, &c_near).0 - (c_near.e - i * c_near.r) * i).abs() < 1e-6);
    // Beyond the circuit's maximum (E²/4R = 306 kW at SOC 0.5) there is no current.
    assert!(Pack::current_for_power(&c, 400_000.0).is_none());
    // Usable energy: 100 Ah · mean OCV over [0.05, 0.95] (350 V) · 0.9 = 31.5 kWh.
    assert!((p.usable_energy_j() / 3.6e6 - 31.5).abs() < 1e-9);
}

/// The carried source voltage (`carry`) is the one looked up afresh from the state, to within
/// a few of its last bits, step after step, with an RC pair's voltage and a SOC that moves both
/// ways over an even and an uneven OCV axis; a step that crosses a breakpoint carries nothing,
/// and the step after it looks the voltage up.
#[test]
fn the_carried_source_voltage_is_the_one_looked_up() {
    let table = |x: &[f64], y: &[f64]| Table1::new("t", "s", "v", x.to_vec(), y.to_vec()).unwrap();
    let even = table(&[0.0, 1.0], &[300.0, 400.0]);
    let uneven = table(&[0.0, 0.3, 0.45, 1.0], &[300.0, 330.0, 345.0, 400.0]);
    for (ocv, crossings) in [(even, 0), (uneven, 4)] {
        let mut p = pack([
            RcPair {
                resistance_ohm: 0.02,
                capacitance_f: 2000.0,
            },
            RcPair::default(),
        ]);
        p.ocv = ocv;
        // 2 Ah: 20 kW moves the SOC by about 0.8 % a step.
        p.capacity_c = 2.0 * 3600.0;
        let k = p.constants(1.0);
        let mut s = p.initial_state(0.5);
        let (mut carried, mut dropped) = (0, 0);
        for n in 0..80 {
            let power = if n % 40 < 20 { 20_000.0 } else { -20_000.0 };
            let mut fresh = s;
            fresh.carry = Carry::NONE;
            let fresh = p.circuit(&mut fresh, &k).e;
            let holds = s.carry.holds(s.soc, &k);
            let c = p.circuit(&mut s, &k);
            if holds {
                carried += 1;
                assert!(
                    (c.e - fresh).abs() <= 1e-12 * fresh,
                    "step {n}: carried {} against {fresh}",
                    c.e
                );
            } else {
                assert_eq!(c.e.to_bits(), fresh.to_bits(), "step {n}");
            }
            p.step(&mut s, &k, &c, power);
            dropped += usize::from(!s.carry.holds(s.soc, &k));
        }
        assert_eq!(dropped, crossings);
        assert_eq!(carried, 79 - crossings);
    }
}
