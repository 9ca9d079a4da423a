//! The thermal components against their analytic solutions.

use super::*;

fn pack() -> PackThermal {
    PackThermal {
        heat_capacity_j_per_k: 193_522.0,
        conductance_to_ambient_w_per_k: 58.3,
        conductance_to_cabin_w_per_k: 1.2,
        activation_energy_j_per_mol: 30_000.0,
        reference_c: 25.0,
    }
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

#[test]
fn a_pack_without_current_cools_to_ambient_exponentially() {
    let p = PackThermal {
        conductance_to_cabin_w_per_k: 0.0,
        ..pack()
    };
    let (t0, ambient) = (25.0, -6.7);
    let tau = p.heat_capacity_j_per_k / p.conductance_to_ambient_w_per_k;
    for t in [1.0, 60.0, 3600.0, 36_000.0] {
        let want = ambient + (t0 - ambient) * (-t / tau).exp();
        // One step of t, and 1,000 steps of t/1000: the same (the exact solution composes).
        let one = p.step(t0, 0.0, 0.0, ambient, 0.0, (0.0, 0.0), t).end_c;
        let mut many = t0;
        for _ in 0..1000 {
            many = p
                .step(many, 0.0, 0.0, ambient, 0.0, (0.0, 0.0), t / 1000.0)
                .end_c;
        }
        assert!(
            (one - want).abs() < 1e-12 * (t0 - ambient),
            "{t}: {one} {want}"
        );
        assert!(
            (many - want).abs() < 1e-9 * (t0 - ambient),
            "{t}: {many} {want}"
        );
    }
}

#[test]
fn a_constant_loss_heats_the_pack_as_the_lumped_solution_says() {
    // I²R of 100 A through 0.1 Ω: 1 kW; the pack tends to ambient + Q/G with time constant C/G.
    let p = pack();
    let (q, ambient, cabin) = (100.0 * 100.0 * 0.1, 20.0, 20.0);
    let g = p.conductance_to_ambient_w_per_k + p.conductance_to_cabin_w_per_k;
    let tau = p.heat_capacity_j_per_k / g;
    let t = 1800.0;
    let want = 20.0 + q / g * (1.0 - (-t / tau).exp());
    let got = p.step(20.0, q, 0.0, ambient, cabin, (0.0, 0.0), t);
    assert!(rel(got.end_c - 20.0, want - 20.0) < 1e-12, "{got:?} {want}");
    // The books: the heat stored is the loss less what the links carried away, exactly.
    let stored = p.heat_capacity_j_per_k * (got.end_c - 20.0);
    let links = got.link_heat_j(p.conductance_to_ambient_w_per_k, ambient, t)
        + got.link_heat_j(p.conductance_to_cabin_w_per_k, cabin, t);
    assert!(
        rel(stored, q * t + links) < 1e-12,
        "{stored} {}",
        q * t + links
    );
    // With no links at all, the loss only heats: Q·t/C.
    let bare = NodeStep::exact(20.0, p.heat_capacity_j_per_k, q, &[], t);
    assert!(rel(bare.end_c - 20.0, q * t / p.heat_capacity_j_per_k) < 1e-15);
}

#[test]
fn the_resistance_factor_is_arrhenius() {
    let p = pack();
    assert_eq!(p.resistance_factor(25.0), 1.0);
    // Where 1/T − 1/T_ref = R·ln 2 / E_a, the resistance doubles.
    let t_ref = 25.0 + KELVIN_AT_0C;
    let t = 1.0 / (1.0 / t_ref + GAS_CONSTANT_J_PER_MOL_K * 2f64.ln() / 30_000.0);
    assert!(rel(p.resistance_factor(t - KELVIN_AT_0C), 2.0) < 1e-12);
    // Colder is more; warmer less.
    assert!(p.resistance_factor(-6.7) > 2.0 && p.resistance_factor(40.0) < 1.0);
}

fn cabin() -> Cabin {
    Cabin {
        heat_capacity_j_per_k: 74_366.5,
        shell_w_per_m2_k: 15.0,
        // Free convection of a gas: 2 to 25 W/(m²·K) (Incropera & DeWitt, table 1.1).
        film_at_rest_w_per_m2_k: 5.0,
        length_m: 5.7,
        area_m2: 10.07,
        fresh_air_kg_per_s: 0.0,
    }
}

#[test]
fn the_cabins_film_follows_the_flat_plate_correlations() {
    let c = cabin();
    let (k, nu, pr) = AIR;
    // 30 m/s over 5.7 m: Re ≈ 1.27e7, turbulent.
    let re: f64 = 30.0 * 5.7 / nu;
    let h = (0.037 * re.powf(0.8) - 871.0) * pr.cbrt() * k / 5.7;
    assert!(rel(c.film_w_per_m2_k(30.0), h) < 1e-12);
    // At rest and creeping, the film given for rest; moving, forced convection's.
    assert_eq!(c.film_w_per_m2_k(0.0), 5.0);
    assert_eq!(c.film_w_per_m2_k(0.5), 5.0);
    let re1: f64 = 1.0 * 5.7 / nu;
    let laminar = 0.664 * re1.sqrt() * pr.cbrt() * k / 5.7;
    assert!(rel(c.film_w_per_m2_k(1.0), laminar) < 1e-12);
    // The two regimes nearly meet at the transition (the 871 is chosen so).
    let at = RE_TRANSITION * nu / 5.7;
    let (lam, turb) = (c.film_w_per_m2_k(at * 0.999_999), c.film_w_per_m2_k(at));
    assert!(rel(lam, turb) < 0.02, "{lam} {turb}");
    // Shell and film in series.
    let ua = c.conductance_w_per_k(0.0);
    assert!(rel(ua, 10.07 / (1.0 / 15.0 + 1.0 / 5.0)) < 1e-15);
    assert!(c.conductance_w_per_k(30.0) > ua);
}

#[test]
fn a_cabin_heated_steadily_settles_q_over_ua_above_ambient() {
    let c = cabin();
    let (q, ambient) = (2_000.0, -6.7);
    let ua = c.conductance_w_per_k(0.0);
    let mut t = ambient;
    for _ in 0..200 {
        t = c.step(t, 0.0, q, ambient, (0.0, 0.0), 600.0).end_c;
    }
    assert!(
        rel(t - ambient, q / ua) < 1e-9,
        "{} {}",
        t - ambient,
        q / ua
    );
}

#[test]
fn fresh_air_adds_its_flow_times_air_s_specific_heat_to_the_load() {
    // 0.03 kg/s of outside air: 30.18 W/K beside the shell's conductance.
    let c = Cabin {
        fresh_air_kg_per_s: 0.03,
        ..cabin()
    };
    assert!(rel(c.ventilation_w_per_k(), 0.03 * 1006.0) < 1e-15);
    let (q, ambient) = (2_000.0, -6.7);
    let ua = 10.07 / (1.0 / 15.0 + 1.0 / 5.0) + 0.03 * 1006.0;
    let mut t = ambient;
    for _ in 0..200 {
        t = c.step(t, 0.0, q, ambient, (0.0, 0.0), 600.0).end_c;
    }
    assert!(
        rel(t - ambient, q / ua) < 1e-9,
        "{} {}",
        t - ambient,
        q / ua
    );
}

fn hvac(source: HeatSource) -> Hvac {
    Hvac {
        set_point_c: 22.0,
        heating_capacity_w: 15_000.0,
        cooling_capacity_w: 8_000.0,
        source,
        cooling_fraction_of_carnot: 0.17,
        cop_max: 20.0,
    }
}

#[test]
fn the_heat_pumps_cop_is_its_fraction_of_carnot() {
    let hp = HeatSource::HeatPump {
        fraction_of_carnot: 0.5,
        capacity_w: 6_000.0,
        min_ambient_c: -20.0,
    };
    let h = hvac(hp);
    // Cabin 22 °C, ambient −6.7 °C: Carnot 295.15 / 28.7.
    let cop = h.heat_pump_cop(22.0, -6.7).unwrap();
    assert!(rel(cop, 0.5 * 295.15 / 28.7) < 1e-14, "{cop}");
    // Never below its resistance backup, never above the cap, off below its lowest ambient.
    let poor = Hvac {
        source: HeatSource::HeatPump {
            fraction_of_carnot: 0.1,
            capacity_w: 6_000.0,
            min_ambient_c: -20.0,
        },
        ..h
    };
    assert_eq!(poor.heat_pump_cop(60.0, -19.0), Some(1.0));
    assert_eq!(h.heat_pump_cop(22.0, 21.9), Some(20.0));
    assert_eq!(h.heat_pump_cop(22.0, -25.0), None);
    assert_eq!(hvac(HeatSource::Resistance).heat_pump_cop(22.0, 0.0), None);
    // The A/C: 0.17 × 295.15 / (35 − 22) cooling a 22 °C cabin in 35 °C.
    assert!(rel(h.cooling_cop(22.0, 35.0), 0.17 * 295.15 / 13.0) < 1e-14);
}

#[test]
fn the_heat_to_reach_a_temperature_inverts_the_step() {
    let links = [(38.0, -6.7), (1.2, 10.0)];
    for dt in [0.1, 10.0, 600.0] {
        let q = NodeStep::heat_to_reach(5.0, 74_366.5, 22.0, &links, dt);
        let end = NodeStep::exact(5.0, 74_366.5, q, &links, dt).end_c;
        assert!((end - 22.0).abs() < 1e-9, "{dt}: {end}");
    }
    let bare = NodeStep::heat_to_reach(5.0, 1000.0, 7.0, &[], 4.0);
    assert!(rel(bare, 500.0) < 1e-15);
}

#[test]
fn the_hvac_holds_the_set_point_with_the_steady_heat_the_cabin_loses() {
    for source in [
        HeatSource::Resistance,
        HeatSource::HeatPump {
            fraction_of_carnot: 0.5,
            capacity_w: 1_000.0,
            min_ambient_c: -20.0,
        },
    ] {
        let (c, h) = (cabin(), hvac(source));
        let (ambient, dt) = (-6.7, 10.0);
        let mut t = ambient;
        let mut flows = HvacFlows::default();
        for _ in 0..2_000 {
            let links = [(c.conductance_w_per_k(0.0), ambient)];
            let ask =
                NodeStep::heat_to_reach(t, c.heat_capacity_j_per_k, h.set_point_c, &links, dt);
            flows = h.flows(ask, t, ambient);
            t = c
                .step(t, 0.0, flows.heat_to_cabin_w, ambient, (0.0, 0.0), dt)
                .end_c;
        }
        let ua = c.conductance_w_per_k(0.0);
        assert!((t - 22.0).abs() < 1e-9, "{source:?}: {t}");
        assert!(rel(flows.heat_to_cabin_w, ua * (22.0 - ambient)) < 1e-9);
        // Electrical power: heat / COP for what the pump gives, 1:1 for the rest.
        let e = match source {
            HeatSource::Resistance => flows.heat_to_cabin_w,
            HeatSource::HeatPump { capacity_w, .. } => {
                capacity_w / h.heat_pump_cop(t, ambient).unwrap()
                    + (flows.heat_to_cabin_w - capacity_w)
            }
        };
        assert!(rel(flows.electrical_w(), e) < 1e-12, "{source:?}");
    }
}

#[test]
fn the_demand_is_held_within_the_capacities() {
    let mut h = hvac(HeatSource::Resistance);
    h.heating_capacity_w = 3_000.0;
    let f = h.flows(50_000.0, -20.0, -20.0);
    assert_eq!(f.heat_to_cabin_w, 3_000.0);
    assert_eq!(f.resistance_w, 3_000.0);
    // Cooling at its capacity, through the A/C's COP.
    let f = h.flows(-50_000.0, 30.0, 35.0);
    assert_eq!(f.heat_to_cabin_w, -8_000.0);
    assert!(rel(f.cooling_w, 8_000.0 / h.cooling_cop(30.0, 35.0)) < 1e-15);
    assert_eq!(h.flows(0.0, 22.0, 22.0), HvacFlows::default());
}

#[test]
fn a_pack_heater_holds_the_pack_at_its_set_point_with_the_heat_it_loses_there() {
    let p = pack();
    let cond = PackConditioning {
        heater_capacity_w: 5_000.0,
        heater_set_point_c: 10.0,
        chiller_capacity_w: 5_000.0,
        chiller_set_point_c: 35.0,
        chiller_cop: 2.5,
    };
    let ambient = -10.0;
    let links = |cabin: f64| {
        [
            (p.conductance_to_ambient_w_per_k, ambient),
            (p.conductance_to_cabin_w_per_k, cabin),
        ]
    };
    let (mut t, mut heat) = (ambient, 0.0);
    for _ in 0..500 {
        let f = cond.flows(t, p.heat_capacity_j_per_k, &links(ambient), 0.0, 600.0);
        assert!(f.heat_w <= 5_000.0 && f.heat_w >= 0.0 && f.heater_w == f.heat_w);
        heat = f.heat_w;
        t = p
            .step(t, 0.0, f.heat_w, ambient, ambient, (0.0, 0.0), 600.0)
            .end_c;
    }
    let g = p.conductance_to_ambient_w_per_k + p.conductance_to_cabin_w_per_k;
    assert!((t - 10.0).abs() < 1e-9, "{t}");
    assert!(rel(heat, g * 20.0) < 1e-9, "{heat} {}", g * 20.0);
    // Within the band, nothing; above it, the chiller at its COP, its losses counted.
    assert_eq!(
        cond.flows(20.0, p.heat_capacity_j_per_k, &links(20.0), 0.0, 60.0),
        ConditioningFlows::default()
    );
    let hot = cond.flows(40.0, p.heat_capacity_j_per_k, &links(40.0), 500.0, 60.0);
    assert!(hot.heat_w < 0.0 && rel(hot.chiller_w, -hot.heat_w / 2.5) < 1e-15);
    // Held beyond its capacity: a pack far below its set point gets the capacity, no more.
    let cold = cond.flows(-30.0, p.heat_capacity_j_per_k, &links(-30.0), 0.0, 60.0);
    assert_eq!(cold.heat_w, 5_000.0);
}

#[test]
fn the_coolant_settles_where_the_drive_s_loss_leaves_by_radiator_and_pack() {
    // A steady 1 kW of drive losses, the pack held at 15 °C, ambient at −5 °C: the coolant
    // settles where G_rad·(T − T_amb) + G_pack·(T − T_pack) = Q.
    let c = Coolant {
        heat_capacity_j_per_k: 40_000.0,
        conductance_to_pack_w_per_k: 30.0,
        radiator_w_per_k: 70.0,
    };
    let mut t = -5.0;
    for _ in 0..200 {
        t = c.step(t, 1_000.0, -5.0, 15.0, 600.0).end_c;
    }
    let expected = (1_000.0 + 70.0 * -5.0 + 30.0 * 15.0) / 100.0;
    assert!((t - expected).abs() < 1e-9, "{t} {expected}");
}
