//! A backward-facing run at an ambient temperature: the vehicle's `[thermal]` model stepped
//! beside the drive.
//!
//! The cycle is cut into thermal steps of `thermal.step_s` of cycle time (each at least one of
//! the cycle's steps, ending on one). Over a thermal step the pack's resistances (the Arrhenius
//! factor at the pack's temperature at its start) and the HVAC's electrical power (what brings
//! the cabin to its set point by the step's end, within the HVAC's capacity) are held: they are
//! the vehicle's own parameters for that stretch, which the run takes on every path (the block,
//! the window, `Runner::step`) as it would a vehicle file's. Then the pack and the cabin step
//! exactly over it, the pack heated by the circuit's losses over the stretch, each seeing the
//! other's temperature at the start. On the FTP-75, thermal steps end where its bags do, and the
//! 10-minute soak after bag 2 is run parked with the key off. A vehicle without a thermal model
//! runs as [`run_backward`] runs it.

use super::model::Ambient;
use crate::chassis::Chassis;
use crate::error::{Error, Result};
use crate::powertrain::{each_drive, Drive, Start};
use crate::results::ledger::J_PER_WH;
use crate::results::Run;
use crate::run::backward::{drive_range, energy_and_distance, run_backward_soaked, RunState};
use crate::run::paths::Choice;
use crate::run::prepared::PreparedCycle;
use crate::thermal::model::{ConditioningFlows, NodeStep, MOVING_MPS};
use crate::thermal::{ThermalHistory, ThermalSummary};
use crate::vehicle::{ThermalModel, Vehicle};

mod nodes;
use nodes::{Nodes, Sources};

/// The backward run of `veh` on `cycle` at `ambient` for a vehicle with a thermal model
/// (`[thermal]`), recording every `save_interval`-th step (0: none; a history records the
/// thermal steps too), on the paths `paths` chooses; the plain run for one without.
pub(crate) fn run_backward_at_on(
    veh: &Vehicle,
    cycle: &PreparedCycle,
    save_interval: usize,
    ambient: Ambient,
    paths: Choice,
) -> Result<Run> {
    let Some(th) = veh.thermal.as_ref() else {
        let soak = ambient.soak_c.unwrap_or(ambient.ambient_c);
        return run_backward_soaked(veh, cycle, save_interval, paths, Some(soak));
    };
    let how = How {
        record: (save_interval, cycle.steps.len()),
        ambient,
        start: Start {
            dynamics: false,
            paths,
            engine_c: Some(ambient.soak_c.unwrap_or(ambient.ambient_c)),
        },
    };
    each_drive!(&veh.powertrain, |p| run_thermal(
        veh,
        p,
        th,
        cycle,
        how,
        |(p, ch), run, first, end| drive_range(p, ch, run, cycle, first, end)
    ))
}

/// How a thermal run runs: `record` is (every how many steps a history row, 0 for none; how
/// many steps the run takes, for the history's size), in `ambient`, its powertrain started as
/// `start` says.
#[derive(Debug, Clone, Copy)]
pub(crate) struct How {
    pub record: (usize, usize),
    pub ambient: Ambient,
    pub start: Start,
}

/// The thermal model `th` of `veh` (whose powertrain is `p`) stepped beside a drive of `cycle`,
/// whichever way `drive` takes the cycle's steps `first..end` on a run (the backward run's, or
/// the forward run's driver).
pub(crate) fn run_thermal<P: Drive>(
    veh: &Vehicle,
    _p: &P,
    th: &ThermalModel,
    cycle: &PreparedCycle,
    how: How,
    mut drive: impl FnMut((&P, &Chassis), &mut RunState<P>, usize, usize) -> Result<()>,
) -> Result<Run> {
    let (record, ambient) = (how.record, how.ambient);
    let (save_interval, history_steps) = record;
    let origin = cycle.name.as_str();
    crate::thermal::check_celsius(origin, "ambient_c", ambient.ambient_c)?;
    let soak = ambient.soak_c.unwrap_or(ambient.ambient_c);
    crate::thermal::check_celsius(origin, "soak_c", soak)?;
    crate::run::check_history(origin, "save_interval", history_steps, save_interval)?;
    let t_amb = ambient.ambient_c;
    let n = cycle.steps.len();
    let (pack, cabin, hvac) = (&th.pack, &th.cabin, &th.hvac);
    let g_pk = th.coolant.map_or(0.0, |c| c.conductance_to_pack_w_per_k);
    let mut work = veh.clone();
    let mut run: Option<RunState<P>> = None;
    let mut nodes = Nodes::soaked(soak);
    let mut s = ThermalSummary {
        ambient_c: t_amb,
        step_s: th.step_s,
        pack_start_c: soak,
        cabin_start_c: soak,
        cabin_min_c: soak,
        cabin_max_c: soak,
        resistance_factor_start: pack.resistance_factor(soak),
        ..ThermalSummary::default()
    };
    let mut history = (save_interval > 0).then(ThermalHistory::default);
    let record_row = |h: &mut Option<ThermalHistory>, t: f64, n: &Nodes, heat, power, f| {
        if let Some(h) = h {
            push(h, t, n.t_pack, n.t_cab, heat, power, f);
        }
    };
    record_row(
        &mut history,
        cycle.t0,
        &nodes,
        0.0,
        0.0,
        s.resistance_factor_start,
    );
    // The pack's losses of the step before, W, which its conditioning reckons with.
    let mut losses_w = 0.0;
    let (mut loss_before, mut drive_before) = (0.0, 0.0);
    let (mut time, mut k) = (cycle.t0, 0);
    let mut last_factor = 1.0;
    let bag_ends: Vec<usize> = crate::run::ftp::bag_ends(cycle).map_or(Vec::new(), |b| b.to_vec());
    let (mut bags, mut bag_start) = (Vec::new(), (0.0, 0.0));
    while k < n {
        // The thermal step: the cycle's steps that end within `step_s` of its start, at least
        // one (told from the cycle's times alone, so every path takes the same).
        // (A step ends where an FTP-75 bag does.)
        let goal = time + th.step_s * (1.0 + 1e-12);
        let mut end = k + 1;
        while end < n && cycle.steps[end].t <= goal && !bag_ends.contains(&end) {
            end += 1;
        }
        let dt = cycle.steps[end - 1].t - time;
        // The fresh air while the key is on (driving and stopped alike).
        let ua = cabin_shell_w_per_k(th, &cycle.steps[k..end]) + cabin.ventilation_w_per_k();
        // The pack at its temperature: its resistances scaled anew only where their factor
        // changed (a table's copy), its charge limit each step.
        let factor = pack.resistance_factor(nodes.t_pack);
        let pack_changed = factor != last_factor;
        if let (Some(w), Some(base)) = (work.powertrain.battery_mut(), veh.powertrain.battery()) {
            if pack_changed {
                w.set_resistance_factor(base, factor);
            }
            w.max_charge_power_w = charge_limit_w(veh, nodes.t_pack);
        }
        if pack_changed {
            last_factor = factor;
        }
        let links = [
            (ua, t_amb),
            (pack.conductance_to_cabin_w_per_k, nodes.t_pack),
        ];
        let ask = if dt > 0.0 {
            NodeStep::heat_to_reach(
                nodes.t_cab,
                cabin.heat_capacity_j_per_k,
                hvac.set_point_c,
                &links,
                dt,
            ) - th.cabin_other_heat_w
        } else {
            0.0
        };
        let flows = hvac.flows(ask, nodes.t_cab, t_amb);
        // The pack's heater or chiller, reckoning with the losses of the step before.
        let pack_links = pack.links(t_amb, nodes.t_cab, (g_pk, nodes.t_cool));
        let cond = th.conditioning.map_or(ConditioningFlows::default(), |c| {
            c.flows(
                nodes.t_pack,
                pack.heat_capacity_j_per_k,
                &pack_links,
                losses_w,
                dt,
            )
        });
        work.chassis.aux_power_w =
            veh.chassis.aux_power_w + flows.electrical_w() + cond.heater_w + cond.chiller_w;
        let p = P::of(&work.powertrain)
            .ok_or_else(|| Error::invalid(origin, "powertrain", "changed kind within a run"))?;
        let ch = &work.chassis;
        let r = match &mut run {
            None => run.insert(RunState::start(
                p,
                ch,
                (cycle.t0, cycle.v0),
                (save_interval, history_steps),
                how.start,
            )),
            Some(r) => {
                p.changed(&mut r.st, &mut r.cache, pack_changed);
                r
            }
        };
        r.core.end = end;
        drive((p, ch), r, k, end)?;
        let (loss, drive_loss) = P::losses_j(&r.core);
        if end == n || bag_ends.contains(&end) {
            let now = energy_and_distance::<P>(&r.core);
            bags.push((now.0 - bag_start.0, now.1 - bag_start.1));
            bag_start = now;
        }
        let src = Sources {
            pack_j: loss - loss_before,
            conditioning_w: cond.heat_w,
            drive_j: drive_loss - drive_before,
            hvac_w: flows.heat_to_cabin_w,
            cabin_ua: ua,
        };
        (loss_before, drive_before) = (loss, drive_loss);
        losses_w = if dt > 0.0 { src.pack_j / dt } else { 0.0 };
        nodes.step(th, t_amb, &src, dt);
        s.pack_heater_wh += cond.heater_w * dt / J_PER_WH;
        s.pack_chiller_wh += cond.chiller_w * dt / J_PER_WH;
        s.heat_pump_wh += flows.heat_pump_w * dt / J_PER_WH;
        s.resistance_heater_wh += flows.resistance_w * dt / J_PER_WH;
        s.air_conditioning_wh += flows.cooling_w * dt / J_PER_WH;
        s.cabin_min_c = s.cabin_min_c.min(nodes.t_cab);
        s.cabin_max_c = s.cabin_max_c.max(nodes.t_cab);
        time = cycle.steps[end - 1].t;
        let (heat, power) = (flows.heat_to_cabin_w, flows.electrical_w());
        record_row(&mut history, time, &nodes, heat, power, factor);
        // The FTP-75's soak after bag 2: parked, the key off (no HVAC, no losses, the cabin's
        // shell at rest and no fresh air).
        if bag_ends.get(1) == Some(&end) {
            let parked = Sources {
                cabin_ua: cabin.conductance_w_per_k(0.0),
                ..Sources::default()
            };
            nodes.step(th, t_amb, &parked, crate::run::ftp::SOAK_S);
            s.cabin_min_c = s.cabin_min_c.min(nodes.t_cab);
            s.cabin_max_c = s.cabin_max_c.max(nodes.t_cab);
            let f = pack.resistance_factor(nodes.t_pack);
            record_row(&mut history, time, &nodes, 0.0, 0.0, f);
        }
        k = end;
    }
    let Some(r) = run else {
        return Err(Error::invalid(origin, "cycle", "has no steps"));
    };
    let p = P::of(&work.powertrain)
        .ok_or_else(|| Error::invalid(origin, "powertrain", "changed kind within a run"))?;
    let mut run = r.finish(p, &work.chassis, &veh.name, cycle)?;
    nodes.summarise(th, &mut s);
    let limit_kw = |t: f64| {
        th.charge_limit_w
            .as_ref()
            .map(|_| charge_limit_w(veh, t) / 1e3)
    };
    s.charge_limit_start_kw = limit_kw(soak);
    s.charge_limit_end_kw = limit_kw(nodes.t_pack);
    // The HVAC's electrical energy, out of the auxiliaries' line into lines of its own.
    let ledger = &mut run.summary.ledger;
    let heating = s.heat_pump_wh + s.resistance_heater_wh;
    ledger.take("aux_wh", heating + s.air_conditioning_wh);
    ledger.insert_after("aux_wh", "cabin_heating_wh", "cabin heating", heating);
    let cooling = s.air_conditioning_wh;
    ledger.insert_after(
        "cabin_heating_wh",
        "cabin_cooling_wh",
        "cabin cooling",
        cooling,
    );
    if th.conditioning.is_some() {
        let conditioning = s.pack_heater_wh + s.pack_chiller_wh;
        ledger.take("aux_wh", conditioning);
        let key = "pack_conditioning_wh";
        ledger.insert_after("cabin_cooling_wh", key, "pack conditioning", conditioning);
    }
    if let [a, b, c] = bags[..] {
        let w = crate::run::ftp::weighted_wh_per_mi([a, b, c]);
        run.summary.ftp_weighted_wh_per_mi_wall = Some(w / veh.powertrain.charger_efficiency());
        run.summary.ftp_bags = Some([a, b, c]);
    }
    run.summary.thermal = Some(Box::new(s));
    run.thermal = history;
    Ok(run)
}

/// The cabin shell's conductance over a thermal step of the cycle's `steps`, W/K: the time at
/// rest (each step at its mean speed) at rest's, the time moving at that of the mean moving
/// speed (the node's equation is linear in it; one look-up of the film a step).
fn cabin_shell_w_per_k(th: &ThermalModel, steps: &[crate::run::prepared::CycleStep]) -> f64 {
    let (mut rest, mut moving, mut distance) = (0.0, 0.0, 0.0);
    for c in steps {
        let v = 0.5 * (c.v_start + c.v);
        if v.abs() < MOVING_MPS {
            rest += c.h;
        } else {
            moving += c.h;
            distance += v.abs() * c.h;
        }
    }
    let cabin = &th.cabin;
    if moving > 0.0 {
        (rest * cabin.conductance_w_per_k(0.0)
            + moving * cabin.conductance_w_per_k(distance / moving))
            / (rest + moving)
    } else {
        cabin.conductance_w_per_k(0.0)
    }
}

/// `veh` with its pack as a soak at `t_c` leaves it, by its thermal model: its resistances by
/// their Arrhenius factor, its charge limit by the temperature's (unchanged without one). What
/// a short test (the performance runs) takes, too short for the pack to warm.
pub fn soaked(veh: &Vehicle, t_c: f64) -> Vehicle {
    let mut work = veh.clone();
    if let (Some(th), Some(base)) = (veh.thermal.as_ref(), veh.powertrain.battery()) {
        let factor = th.pack.resistance_factor(t_c);
        if let Some(pack) = work.powertrain.battery_mut() {
            pack.set_resistance_factor(base, factor);
            pack.max_charge_power_w = charge_limit_w(veh, t_c);
        }
    }
    work
}

/// The pack's charge power limit at `t_pack_c`, W: the lesser of `[battery]`'s and the thermal
/// model's at that temperature.
fn charge_limit_w(veh: &Vehicle, t_pack_c: f64) -> f64 {
    let by_temperature = veh
        .thermal
        .as_ref()
        .and_then(|th| th.charge_limit_w.as_ref());
    let base = veh
        .powertrain
        .battery()
        .map_or(f64::INFINITY, |p| p.max_charge_power_w);
    by_temperature.map_or(base, |t| base.min(t.eval(t_pack_c)))
}

#[allow(clippy::too_many_arguments)]
fn push(h: &mut ThermalHistory, t: f64, pack: f64, cabin: f64, heat: f64, power: f64, factor: f64) {
    h.time_s.push(t);
    h.pack_c.push(pack);
    h.cabin_c.push(cabin);
    h.hvac_heat_w.push(heat);
    h.hvac_electrical_w.push(power);
    h.resistance_factor.push(factor);
}

/// Runs of `veh` on `cycle` at each of `ambients_c`, each soaked at its ambient, in parallel:
/// the summary of each (or why it could not run), in order.
pub fn temperature_sweep(
    veh: &Vehicle,
    cycle: &PreparedCycle,
    ambients_c: &[f64],
) -> Vec<Result<crate::results::VehicleSummary>> {
    use rayon::prelude::*;
    ambients_c
        .par_iter()
        .map(|&ambient_c| {
            let at = Ambient {
                ambient_c,
                soak_c: None,
            };
            let spec = crate::run::RunSpec::backward().at(Some(at));
            crate::run::run(veh, cycle, &spec).map(|r| r.summary)
        })
        .collect()
}
