//! A vehicle run's summary from its books: the chassis's figures (distance, wheel energy, the
//! friction brakes, the trace, the limits) and the store's (energy per distance, at the wall,
//! state of charge, range), whatever the powertrain.

use super::api::Run;
use super::core::Core;
use super::prepared::PreparedCycle;
use super::totals::at;
use crate::error::{check_finite as check, Result};
use crate::results::ledger::{VehicleLedger, J_PER_WH};
use crate::results::vehicle::VehicleSummary;

/// Kilometres per mile.
pub const MI_KM: f64 = 1.609_344;
/// Energy content of a gallon of gasoline for MPGe, Wh.
pub const WH_PER_GALLON: f64 = 33_705.0;

/// What a run's store gives its summary.
pub(crate) struct Store {
    /// Net energy drawn (out less in), J.
    pub net_j: f64,
    /// Wall to store.
    pub charger_efficiency: f64,
    /// Usable energy, J.
    pub usable_j: f64,
    /// State of charge at the start and at the end.
    pub soc_initial: f64,
    pub soc_final: f64,
    /// Energy out of its terminals, J (≥ 0), and into them while regenerating (≤ 0).
    pub terminal_out_j: f64,
    pub regen_j: f64,
    /// Highest and lowest current and terminal voltage, `[[i_max, i_min], [v_max, v_min]]`
    /// (A, V); zeros for a store without them.
    pub ranges: [[f64; 2]; 2],
}

/// The summary and history of `core`'s run of vehicle `name` on `cycle`, its store and ledger
/// as given; every figure checked finite.
pub(crate) fn finish(
    name: &str,
    cycle: &PreparedCycle,
    mut core: Core,
    store: Store,
    ledger: VehicleLedger,
) -> Result<Run> {
    let t = &core.totals;
    let net_wh = store.net_j / J_PER_WH;
    let km = t.sum(at::DISTANCE) / 1000.0;
    let per_km = if km > 0.0 { net_wh / km } else { 0.0 };
    let per_mi = per_km * MI_KM;
    let wall = per_mi / store.charger_efficiency;
    let usable_kwh = store.usable_j / 3.6e6;
    let any = t.steps > 0;
    let ranges = store.ranges;
    let summary = VehicleSummary {
        vehicle: name.to_string(),
        cycle: cycle.name.clone(),
        duration_s: cycle.duration_s(),
        distance_km: km,
        target_distance_km: cycle.distance_m / 1000.0,
        consumption_wh_per_km: per_km,
        consumption_wh_per_mi: per_mi,
        consumption_wh_per_mi_wall: wall,
        mpge_unadjusted: if wall > 0.0 {
            WH_PER_GALLON / wall
        } else {
            0.0
        },
        wheel_energy_positive_wh: t.sum(at::WHEEL_POS) / J_PER_WH,
        wheel_energy_negative_wh: t.sum(at::WHEEL_NEG) / J_PER_WH,
        battery_terminal_out_wh: store.terminal_out_j / J_PER_WH,
        regen_energy_wh: store.regen_j / J_PER_WH,
        friction_brake_energy_wh: t.sum(at::FRICTION) / J_PER_WH,
        soc_initial: store.soc_initial,
        soc_final: store.soc_final,
        usable_energy_kwh: usable_kwh,
        range_km: if per_km > 0.0 {
            usable_kwh * 1e3 / per_km
        } else {
            0.0
        },
        trace_miss_max_kmh: t.miss_max * 3.6,
        trace_miss_seconds: t.miss_time,
        aux_unserved_wh: t.aux_unserved / J_PER_WH,
        limited_steps: t.limits,
        battery_current_max_a: if any { ranges[0][0] } else { 0.0 },
        battery_current_min_a: if any { ranges[0][1] } else { 0.0 },
        battery_voltage_max_v: if any { ranges[1][0] } else { 0.0 },
        battery_voltage_min_v: if any { ranges[1][1] } else { 0.0 },
        ledger,
        ftp_weighted_wh_per_mi_wall: None,
        ftp_bags: None,
        fuel: None,
        hybrid: None,
        thermal: None,
        inputs: None,
    };
    // Every ledger term feeds the closure, so one test covers them all.
    let last = cycle.steps.last().map_or(cycle.t0, |s| s.t);
    check(
        t.steps,
        last,
        &[
            ("ledger", summary.ledger.closure_relative_error),
            ("consumption_wh_per_km", summary.consumption_wh_per_km),
            ("wheel_energy_negative_wh", summary.wheel_energy_negative_wh),
            ("soc", summary.soc_final),
            // Quotients and sums that extreme inputs overflow (a tiny charger efficiency or
            // consumption, huge auxiliaries).
            (
                "consumption_wh_per_mi_wall",
                summary.consumption_wh_per_mi_wall,
            ),
            ("mpge_unadjusted", summary.mpge_unadjusted),
            ("range_km", summary.range_km),
            ("aux_unserved_wh", summary.aux_unserved_wh),
        ],
    )?;
    Ok(Run {
        summary,
        history: core.recorder.history.take(),
        thermal: None,
        paths: core.paths,
        forward: None,
    })
}
