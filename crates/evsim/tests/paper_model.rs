//! The embedded paper scenario against the paper's reported figures and against analytic
//! references computed here from the cycle table alone.

use evsim::cycle::TorqueCycle;
use evsim::{run_paper, PaperModel, RunOptions, Scenario};

fn paper() -> Scenario {
    Scenario::paper().expect("the embedded scenario is valid")
}

fn within(value: f64, target: f64, relative: f64) -> bool {
    (value - target).abs() <= relative * target.abs()
}

#[test]
fn reproduces_the_papers_reported_figures() {
    let s = paper();
    let run = run_paper(&s.model, RunOptions { save_interval: 0 }, &s.origin).unwrap();
    let r = &run.summary;
    assert!(
        within(r.motoring_energy_wh, 745.0, 0.01),
        "motoring {}",
        r.motoring_energy_wh
    );
    assert!(
        within(r.regen_energy_wh, -413.0, 0.01),
        "regen {}",
        r.regen_energy_wh
    );
    assert_eq!(r.gain_min, 0.1);
    assert!(within(r.gain_max, 2.93, 0.01), "K max {}", r.gain_max);
    assert_eq!(r.battery_error_initial_v, -200.0);
    assert!(
        within(r.battery_error_peak_after_start_v, 23.5, 0.10),
        "peak {}",
        r.battery_error_peak_after_start_v
    );
    // "during motor starting": the peak falls inside the 0.2 s spin-up.
    assert!(r.battery_error_peak_after_start_time_s.unwrap() < 0.2);
    assert!(
        r.battery_error_within_1v_fraction >= 0.9,
        "{}",
        r.battery_error_within_1v_fraction
    );
    assert!(r.ledger_closure_relative_error < 1e-9);
    assert_eq!(r.steps, 100_000);
    assert_eq!(r.duration_s, 100.0);
}

/// ∫ f·g over a piece where both are linear: h·(fa·ga/3 + (fa·gb + fb·ga)/6 + fb·gb/3).
fn product_integral(h: f64, fa: f64, fb: f64, ga: f64, gb: f64) -> f64 {
    h * (fa * ga / 3.0 + (fa * gb + fb * ga) / 6.0 + fb * gb / 3.0)
}

/// Shaft energy split by sign and copper loss, straight from the table, in Wh.
fn table_energies(c: &TorqueCycle, km: f64, ra: f64) -> (f64, f64, f64) {
    let (t, w, q) = (c.time_s(), c.speed_rad_s(), c.torque_nm());
    let (mut pos, mut neg, mut copper) = (0.0, 0.0, 0.0);
    for i in 0..t.len() - 1 {
        let h = t[i + 1] - t[i];
        // Split the piece where the torque changes sign (speed is never negative here).
        let mut cuts = vec![0.0, 1.0];
        if q[i] * q[i + 1] < 0.0 {
            cuts.insert(1, q[i] / (q[i] - q[i + 1]));
        }
        for k in 0..cuts.len() - 1 {
            let lerp = |v: &[f64], s: f64| v[i] + (v[i + 1] - v[i]) * s;
            let (s0, s1) = (cuts[k], cuts[k + 1]);
            let e = product_integral(
                h * (s1 - s0),
                lerp(q, s0),
                lerp(q, s1),
                lerp(w, s0),
                lerp(w, s1),
            );
            if e >= 0.0 {
                pos += e
            } else {
                neg += e
            }
        }
        let (ia, ib) = (q[i] / km, q[i + 1] / km);
        copper += ra * product_integral(h, ia, ib, ia, ib);
    }
    (pos / 3600.0, neg / 3600.0, copper / 3600.0)
}

#[test]
fn ledger_terms_match_integrals_of_the_table() {
    let s = paper();
    let run = run_paper(&s.model, RunOptions { save_interval: 0 }, &s.origin).unwrap();
    let l = &run.summary.ledger;
    let m = &s.model.motor;
    let (pos, neg, copper) = table_energies(
        &s.model.cycle,
        m.torque_constant_nm_per_a,
        m.armature_resistance_ohm,
    );
    assert!(
        within(l.road_motoring_wh, pos, 1e-12),
        "{} vs {pos}",
        l.road_motoring_wh
    );
    assert!(
        within(l.road_braking_wh, neg, 1e-12),
        "{} vs {neg}",
        l.road_braking_wh
    );
    assert!(
        within(l.motor_copper_loss_wh, copper, 1e-12),
        "{} vs {copper}",
        l.motor_copper_loss_wh
    );
    // The cycle starts and ends with zero torque: no magnetic energy is left in L_H.
    assert!(l.magnetic_stored_wh.abs() < 1e-12);
    let sinks = l.road_wh + l.motor_copper_loss_wh + l.magnetic_stored_wh + l.controller_loss_wh;
    let gross = run.summary.motoring_energy_wh - run.summary.regen_energy_wh;
    assert!((l.battery_terminal_wh - sinks).abs() / gross < 1e-9);
}

#[test]
fn motor_side_energies_do_not_depend_on_the_step() {
    // They are exact integrals of polynomials; only the P-I loop's states depend on the step.
    let s = paper();
    let mut base = None;
    for dt in [4e-3, 1e-3, 2.5e-4] {
        let model = PaperModel {
            time_step_s: dt,
            ..s.model.clone()
        };
        let r = run_paper(&model, RunOptions { save_interval: 0 }, "test")
            .unwrap()
            .summary;
        let e = (
            r.motoring_energy_wh,
            r.regen_energy_wh,
            r.ledger.motor_copper_loss_wh,
        );
        let b = *base.get_or_insert(e);
        assert!(
            within(e.0, b.0, 1e-11) && within(e.1, b.1, 1e-11) && within(e.2, b.2, 1e-11),
            "{e:?} vs {b:?}"
        );
    }
}

#[test]
fn recorded_signals_obey_equations_four_to_six() {
    let s = paper();
    let run = run_paper(&s.model, RunOptions { save_interval: 7 }, &s.origin).unwrap();
    let h = run.history.unwrap();
    assert_eq!(h.time_s[0], 0.0);
    assert_eq!(*h.time_s.last().unwrap(), 100.0);
    assert_eq!(h.len(), 100_000 / 7 + 2);
    let (eb, ra) = (
        s.model.battery.internal_voltage_v,
        s.model.battery.resistance_ohm,
    );
    let km = s.model.motor.torque_constant_nm_per_a;
    for i in 0..h.len() {
        let k = h.gain[i];
        assert!(k >= 0.1);
        let vh = h.motor_voltage_v[i];
        let ih = h.motor_current_a[i];
        assert!((ih - h.torque_nm[i] / km).abs() < 1e-9, "eq. (1)");
        assert!(
            (h.battery_voltage_v[i] * k - vh).abs() < 1e-9 * vh.abs().max(1.0),
            "eq. (4)"
        );
        assert!(
            (h.battery_current_a[i] - ih * k).abs() < 1e-9 * ih.abs().max(1.0),
            "eq. (5)"
        );
        let implied = h.battery_voltage_v[i] - h.battery_current_a[i] * ra;
        assert!(
            (h.battery_error_v[i] - (implied - eb)).abs() < 1e-9,
            "eq. (6)-(7) at {}",
            h.time_s[i]
        );
        assert!(
            (h.battery_power_w[i] - h.motor_power_w[i]).abs()
                < 1e-9 * h.motor_power_w[i].abs().max(1.0)
        );
    }
}

#[test]
fn time_in_each_quadrant_follows_the_torque_sign() {
    // Speed is positive after t = 0, so the drive is in Q4 exactly where the torque is negative.
    let s = paper();
    let r = run_paper(&s.model, RunOptions { save_interval: 0 }, &s.origin)
        .unwrap()
        .summary;
    let (t, q) = (s.model.cycle.time_s(), s.model.cycle.torque_nm());
    let mut negative = 0.0;
    for i in 0..t.len() - 1 {
        let (a, b) = (q[i], q[i + 1]);
        let h = t[i + 1] - t[i];
        negative += match (a < 0.0, b < 0.0) {
            (true, true) => h,
            (false, false) => 0.0,
            (true, false) => h * a / (a - b),
            (false, true) => h * b / (b - a),
        };
    }
    assert!(
        (r.quadrant_time_s.q4_forward_braking - negative).abs() <= 2e-3,
        "{} vs {negative}",
        r.quadrant_time_s.q4_forward_braking
    );
    assert!((r.quadrant_time_s.q1_forward_motoring - (100.0 - negative)).abs() <= 2e-3);
    assert_eq!(
        r.quadrant_time_s.q2_reverse_braking + r.quadrant_time_s.q3_reverse_motoring,
        0.0
    );
}

#[test]
fn standstill_holds_the_full_error() {
    // The model's own limit: at rest V_H = 0 and no K ≥ 0.1 can raise E_B(calculated) above 0.
    let s = paper();
    let cycle =
        TorqueCycle::new("rest", 0, vec![0.0, 1.0], vec![0.0, 0.0], vec![0.0, 0.0]).unwrap();
    let model = PaperModel {
        cycle,
        ..s.model.clone()
    };
    let r = run_paper(&model, RunOptions { save_interval: 0 }, "rest")
        .unwrap()
        .summary;
    assert_eq!((r.gain_min, r.gain_max), (0.1, 0.1));
    assert_eq!(r.battery_error_within_1v_fraction, 0.0);
    assert_eq!(r.battery_error_settle_time_s, None);
    assert_eq!(r.motoring_energy_wh, 0.0);
}
