//! Properties over random valid vehicles and cycles (proptest): the ledger closes, limits hold
//! at every step, regeneration never returns more than the braking energy, results repeat
//! bitwise, and energy use moves the right way with mass, drag, rolling and efficiency.

use evsim::cycle::SpeedCycle;
use evsim::vehicle::Powertrain;
use evsim::{PreparedCycle, Record, Run as VehicleRun, RunSpec, Vehicle};
use proptest::prelude::*;

/// A random but valid vehicle, written as a vehicle file so that it takes the public path.
#[derive(Debug, Clone)]
struct Spec {
    mass: f64,
    a: f64,
    b: f64,
    c: f64,
    gear: f64,
    radius: f64,
    driveline: f64,
    power_kw: f64,
    torque: f64,
    rpm: f64,
    regen_kw: f64,
    inverter: f64,
    capacity_ah: f64,
    ocv_low: f64,
    ocv_span: f64,
    r0: f64,
    rc: usize,
    soc0: f64,
    aux: f64,
    regen_fraction: f64,
    charge_a: f64,
}

impl Spec {
    fn toml(&self) -> String {
        let ocv: Vec<String> = (0..=4)
            .map(|k| {
                format!(
                    "{:.4}",
                    self.ocv_low + self.ocv_span * (k as f64 / 4.0).sqrt()
                )
            })
            .collect();
        let rc = match self.rc {
            0 => String::new(),
            1 => "rc_resistance_ohm = [0.01]\nrc_capacitance_f = [3000.0]\n".to_string(),
            _ => "rc_resistance_ohm = [0.01, 0.02]\nrc_capacitance_f = [2000.0, 40000.0]\n"
                .to_string(),
        };
        format!(
            "name = \"random\"\n[body]\nmass_kg = {}\n[road_load]\na_n = {}\nb_n_per_mps = {}\nc_n_per_mps2 = {}\n\
             [driveline]\ngear_ratio = {}\nwheel_radius_m = {}\nefficiency = {}\n\
             [motor]\ntype = \"map\"\npeak_power_kw = {}\npeak_torque_nm = {}\nmax_speed_rpm = {}\nregen_peak_power_kw = {}\n\
             [inverter]\nefficiency = {}\n\
             [battery]\ncapacity_ah = {}\nsoc_initial = {}\nsoc_min = 0.05\nsoc_max = 0.95\nocv_soc = [0.0, 0.25, 0.5, 0.75, 1.0]\nocv_v = [{}]\n\
             resistance_ohm = {}\n{}max_charge_current_a = {}\nmin_voltage_v = 1.0\n\
             [brakes]\nregen_max_fraction = {}\n[aux]\npower_w = {}\n[charger]\nefficiency = 0.9\n",
            self.mass, self.a, self.b, self.c, self.gear, self.radius, self.driveline, self.power_kw, self.torque, self.rpm,
            self.regen_kw, self.inverter, self.capacity_ah, self.soc0, ocv.join(", "), self.r0, rc, self.charge_a,
            self.regen_fraction, self.aux
        )
    }

    fn vehicle(&self) -> Vehicle {
        Vehicle::from_toml_str("random", &self.toml(), &[])
            .expect("the strategy makes valid vehicles")
    }
}

fn spec() -> impl Strategy<Value = Spec> {
    (
        (
            800.0..3500.0f64,
            50.0..300.0f64,
            0.0..3.0f64,
            0.2..0.7f64,
            4.0..12.0f64,
            0.28..0.38f64,
            0.85..0.99f64,
        ),
        (
            20.0..400.0f64,
            80.0..700.0f64,
            6000.0..20000.0f64,
            10.0..150.0f64,
            0.85..0.99f64,
        ),
        (
            5.0..300.0f64,
            200.0..400.0f64,
            20.0..120.0f64,
            0.005..0.3f64,
            0usize..3,
            prop_oneof![0.06..0.95f64, 0.93..0.95f64, 0.05..0.052f64],
            0.0..2000.0f64,
            0.0..1.0f64,
            10.0..1000.0f64,
        ),
    )
        .prop_map(
            |(
                (mass, a, b, c, gear, radius, driveline),
                (power_kw, torque, rpm, regen_kw, inverter),
                (capacity_ah, ocv_low, ocv_span, r0, rc, soc0, aux, regen_fraction, charge_a),
            )| Spec {
                mass,
                a,
                b,
                c,
                gear,
                radius,
                driveline,
                power_kw,
                torque,
                rpm,
                regen_kw,
                inverter,
                capacity_ah,
                ocv_low,
                ocv_span,
                r0,
                rc,
                soc0,
                aux,
                regen_fraction,
                charge_a,
            },
        )
}

/// A random cycle: 1 Hz or uneven steps, speeds from a bounded random walk that starts and ends
/// at rest, optional grade.
fn cycle(flat: bool) -> impl Strategy<Value = SpeedCycle> {
    (
        proptest::collection::vec((0.2..3.0f64, -3.0..3.0f64, -0.06..0.06f64), 5..120),
        any::<bool>(),
    )
        .prop_map(move |(steps, even)| {
            let (mut t, mut v, mut g) = (vec![0.0], vec![0.0], vec![0.0]);
            for (k, (dt, dv, grade)) in steps.iter().enumerate() {
                let last = k + 1 == steps.len();
                let h = if even { 1.0 } else { *dt };
                t.push(t[k] + h);
                v.push(if last {
                    0.0
                } else {
                    (v[k] + dv * h).clamp(0.0, 40.0)
                });
                g.push(if flat { 0.0 } else { *grade });
            }
            SpeedCycle::new("random", "proptest", 0, t, v, g).unwrap()
        })
}

fn run(v: &Vehicle, c: &SpeedCycle) -> VehicleRun {
    evsim::run(
        v,
        &PreparedCycle::new(c),
        &RunSpec::backward().recording(Record::every(1)),
    )
    .unwrap()
}

fn map(v: &Vehicle) -> &evsim::components::MapMotor {
    match &v.powertrain {
        Powertrain::Electric(e) => &e.motor,
        _ => unreachable!("the strategy makes map motors"),
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    #[test]
    fn every_run_keeps_its_books_and_its_limits(s in spec(), c in cycle(false)) {
        let v = s.vehicle();
        let r = run(&v, &c);
        let sum = &r.summary;
        prop_assert!(sum.ledger.closure_relative_error < 1e-9, "closure {}", sum.ledger.closure_relative_error);
        prop_assert!(-sum.regen_energy_wh <= -sum.wheel_energy_negative_wh + 1e-9);
        prop_assert!(sum.friction_brake_energy_wh >= -1e-12);
        let h = r.history.unwrap();
        let m = map(&v);
        let b = v.battery().unwrap();
        let aux_soc = s.aux * c.duration_s() / (b.capacity_c * s.ocv_low);
        for i in 1..h.len() {
            let w = h.column("motor_speed_rpm").unwrap()[i] * std::f64::consts::PI / 30.0;
            let t = h.column("motor_torque_nm").unwrap()[i];
            prop_assert!(t <= m.max_torque(w) * (1.0 + 1e-9) + 1e-9, "torque {} > {} at step {}", t, m.max_torque(w), i);
            prop_assert!(-t <= m.max_regen_torque(w) * (1.0 + 1e-9) + 1e-9);
            prop_assert!(h.column("battery_current_a").unwrap()[i] >= -s.charge_a * (1.0 + 1e-9), "charge current {}", h.column("battery_current_a").unwrap()[i]);
            prop_assert!(h.column("soc").unwrap()[i] <= b.soc_max + 1e-12 || h.column("soc").unwrap()[i] <= h.column("soc").unwrap()[i - 1], "SOC {} above the window", h.column("soc").unwrap()[i]);
            prop_assert!(h.column("soc").unwrap()[i] >= b.soc_min - aux_soc - 1e-12 || h.column("soc").unwrap()[i] >= h.column("soc").unwrap()[i - 1], "SOC {} below the window", h.column("soc").unwrap()[i]);
            prop_assert!(h.column("speed_kmh").unwrap()[i] <= h.column("target_speed_kmh").unwrap()[i] + 1e-9);
            prop_assert!(h.column("battery_voltage_v").unwrap()[i] > 0.0);
            // The terminal power never exceeds the circuit's maximum, which at least E²/(4R)
            // bounds: with E ≤ the highest OCV and R ≥ R0.
            let e_max = s.ocv_low + s.ocv_span;
            prop_assert!(h.column("battery_power_w").unwrap()[i] <= e_max * e_max / (4.0 * s.r0) * (1.0 + 1e-9));
            for x in [h.column("battery_current_a").unwrap()[i], h.column("battery_power_w").unwrap()[i], h.column("motor_power_w").unwrap()[i], h.column("tractive_force_n").unwrap()[i], h.column("soc").unwrap()[i]] {
                prop_assert!(x.is_finite());
            }
        }
    }

    #[test]
    fn runs_repeat_bitwise_and_across_threads(s in spec(), c in cycle(false)) {
        let v = s.vehicle();
        let a = run(&v, &c);
        let b = std::thread::scope(|scope| scope.spawn(|| run(&v, &c)).join().unwrap());
        prop_assert_eq!(a, b);
    }

    #[test]
    fn more_load_never_lowers_energy_without_regeneration(s in spec(), c in cycle(true), k in 1.01..1.5f64) {
        // A strong drive train, so that both vehicles follow the trace, and no regeneration.
        let base = Spec { power_kw: 400.0, torque: 700.0, rpm: 20000.0, capacity_ah: 300.0, soc0: 0.9, regen_fraction: 0.0, ..s };
        let energy = |s: &Spec| {
            let r = run(&s.vehicle(), &c).summary;
            (r.ledger.wh("battery_out_wh").unwrap() + r.ledger.wh("battery_in_wh").unwrap(), r.trace_miss_max_kmh)
        };
        let (e0, miss0) = energy(&base);
        prop_assume!(miss0 == 0.0);
        // Where the vehicle slows more gently than its road load alone would slow it, the
        // drive still pushes, and a heavier vehicle's kinetic energy pays part of that push
        // (the lighter one's drive pays it, through its losses): more mass may then cost less.
        // Mass is compared only where every slowing step is braked.
        let h = run(&base.vehicle(), &c).history.unwrap();
        let pushes_while_slowing =
            (1..h.len()).any(|i| h.column("speed_kmh").unwrap()[i] < h.column("speed_kmh").unwrap()[i - 1] && h.column("tractive_force_n").unwrap()[i] > 0.0);
        let mut heavier = vec![
            Spec { c: base.c * k, ..base.clone() },
            Spec { a: base.a * k, ..base.clone() },
        ];
        if !pushes_while_slowing {
            heavier.push(Spec { mass: base.mass * k, ..base.clone() });
        }
        for heavier in heavier {
            let (e1, miss1) = energy(&heavier);
            prop_assume!(miss1 == 0.0);
            prop_assert!(e1 >= e0 - 1e-9 * e0.abs(), "{} < {}", e1, e0);
        }
        for better in [
            Spec { driveline: (base.driveline * k).min(1.0), ..base.clone() },
            Spec { inverter: (base.inverter * k).min(1.0), ..base.clone() },
        ] {
            let (e1, _) = energy(&better);
            prop_assert!(e1 <= e0 + 1e-9 * e0.abs(), "{} > {}", e1, e0);
        }
    }
}
