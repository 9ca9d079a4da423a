//! The forward-facing vehicle run: a driver follows the trace, and the vehicle's speed is
//! whatever the drive train delivers.
//!
//! The run steps on its own grid (`time_step_s`, 0.1 s by default), each cycle interval split
//! evenly. Each step the driver asks for an end speed (feed-forward of the trace's acceleration
//! plus P-I on the speed error); the drive train delivers it if every limit allows, or the
//! highest end speed it can reach, exactly as a backward step would. The vehicle's speed is
//! thus integrated by the implicit midpoint rule (the force over a step is evaluated at its
//! mean speed): second order, A-stable, and with the same exact energy bookkeeping as the
//! backward run, so both modes write the same signals and summaries and can be compared
//! directly.
//!
//! The drive train's fast states (battery RC voltages, SOC) are stepped with exact exponential
//! updates inside each step, so the step can be long compared with their time constants.

use super::api::{ForwardFigures, Run};
use super::backward::RunState;
use super::paths::Choice;
use super::prepared::{CycleStep, PreparedCycle};
use crate::chassis::Chassis;
use crate::control::{Driver, DriverState};
use crate::cycle::tolerance::check as tolerance_check;
use crate::error::{require_positive, Result};
use crate::powertrain::dc::results::{DcDriveHistory, DcDriveSummary};
use crate::powertrain::{each_drive, Drive, Start};
use crate::vehicle::Vehicle;

/// How a forward run steps and records.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ForwardOptions {
    /// Record every n-th step (and the first and last); 0 records nothing.
    pub save_interval: usize,
    /// Step, s.
    pub time_step_s: f64,
    /// The driver.
    pub driver: Driver,
}

/// The sub-steps a forward run at steps of `time_step_s` takes of each of `cycle`'s steps: each
/// cycle interval split evenly into steps no longer than it.
fn splits(cycle: &PreparedCycle, time_step_s: f64) -> impl Iterator<Item = usize> + '_ {
    cycle
        .steps
        .iter()
        .map(move |s| ((s.h / time_step_s).ceil() as usize).max(1))
}

/// How many steps a forward run at steps of `time_step_s` takes of `cycle`.
pub(crate) fn steps(cycle: &PreparedCycle, time_step_s: f64) -> usize {
    splits(cycle, time_step_s).sum()
}

/// The trace's speed at time `t` (linear between samples, held beyond the ends).
fn trace_at(cycle: &PreparedCycle, t: f64) -> f64 {
    let steps = &cycle.steps;
    if steps.is_empty() || t <= cycle.t0 {
        return cycle.v0;
    }
    let k = steps.partition_point(|s| s.t < t);
    match steps.get(k) {
        Some(s) => s.v_start + (s.v - s.v_start) * (1.0 - (s.t - t) / s.h),
        None => steps[steps.len() - 1].v,
    }
}

/// A driver following a cycle's trace on the forward run's grid: what it carries from one
/// stretch of the cycle to the next (a thermal run drives the cycle a thermal step at a time).
pub(super) struct Follow {
    driver: Driver,
    state: DriverState,
    /// Each cycle interval's sub-steps.
    splits: Vec<usize>,
    /// All the sub-steps.
    total: usize,
    /// Sub-steps taken.
    index: usize,
    /// The achieved speed at the start and at each cycle step's end, m/s.
    achieved: Vec<f64>,
}

impl Follow {
    pub(super) fn new(cycle: &PreparedCycle, options: ForwardOptions) -> Result<Self> {
        require_positive(&cycle.name, "time_step_s", options.time_step_s)?;
        options.driver.validate(&cycle.name, "driver")?;
        let splits: Vec<usize> = splits(cycle, options.time_step_s).collect();
        let total: usize = splits.iter().sum();
        super::check_history(&cycle.name, "save_interval", total, options.save_interval)?;
        let mut achieved = Vec::with_capacity(cycle.steps.len() + 1);
        achieved.push(cycle.v0);
        Ok(Self {
            driver: options.driver,
            state: DriverState::default(),
            splits,
            total,
            index: 0,
            achieved,
        })
    }

    /// Drives the cycle's steps `first..end` on `run` of powertrain `p` on chassis `ch`.
    pub(super) fn drive<P: Drive>(
        &mut self,
        (p, ch): (&P, &Chassis),
        run: &mut RunState<P>,
        cycle: &PreparedCycle,
        first: usize,
        end: usize,
    ) -> Result<()> {
        let driver = self.driver;
        let la = driver.look_ahead_s;
        for (s, &m) in cycle.steps[first..end].iter().zip(&self.splits[first..end]) {
            let hs = s.h / m as f64;
            let t_start = s.t - s.h;
            for j in 0..m {
                let ta = t_start + j as f64 * hs;
                let tb = if j + 1 == m { s.t } else { ta + hs };
                let v_ref_a = s.v_start + (s.v - s.v_start) * (j as f64 / m as f64);
                let v_ref_b = s.v_start + (s.v - s.v_start) * ((j + 1) as f64 / m as f64);
                let sub = CycleStep {
                    t: tb,
                    h: hs,
                    v: v_ref_b,
                    v_start: v_ref_a,
                    ..*s
                };
                let (ahead_a, ahead_b) = if la > 0.0 {
                    (trace_at(cycle, ta + la), trace_at(cycle, tb + la))
                } else {
                    (v_ref_a, v_ref_b)
                };
                let v0 = run.core.v;
                let wanted = driver.target(&self.state, v0, ahead_a, ahead_b, hs);
                // The car's limiter caps what the driver asks; while it does, the driver's
                // integral holds, as when the drive train cannot deliver (anti-windup).
                let ask = wanted.min(ch.top_speed_mps);
                self.index += 1;
                let last = self.index == self.total;
                let delivered =
                    run.step(p, ch, &sub, Some(ask), self.index, last)? && ask == wanted;
                let stopped = v_ref_a <= 0.0 && v_ref_b <= 0.0;
                driver.update(&mut self.state, v_ref_a - v0, hs, delivered, stopped);
            }
            self.achieved.push(run.core.v);
        }
        Ok(())
    }

    /// The forward run of `run`: how well the driver followed the trace.
    pub(super) fn finish(
        self,
        cycle: &PreparedCycle,
        mut run: Run,
        dc: Option<(Option<DcDriveHistory>, DcDriveSummary)>,
    ) -> Run {
        let achieved = self.achieved;
        let trace_t: Vec<f64> = std::iter::once(cycle.t0)
            .chain(cycle.steps.iter().map(|s| s.t))
            .collect();
        let trace_v: Vec<f64> = std::iter::once(cycle.v0)
            .chain(cycle.steps.iter().map(|s| s.v))
            .collect();
        let tolerance = tolerance_check(&trace_t, &trace_v, &trace_t, &achieved);
        let (mut max, mut sq) = (0.0f64, 0.0);
        for (a, r) in achieved.iter().zip(&trace_v) {
            let e = (a - r).abs();
            max = max.max(e);
            sq += e * e;
        }
        let rms = (sq / achieved.len() as f64).sqrt();
        let (dc_history, dc_summary) = match dc {
            Some((h, s)) => (h, Some(s)),
            None => (None, None),
        };
        run.forward = Some(Box::new(ForwardFigures {
            tolerance,
            trace_error_max_kmh: max * 3.6,
            trace_error_rms_kmh: rms * 3.6,
            dc_summary,
            dc_history,
        }));
        run
    }
}

/// The forward run of `veh` on `cycle`, on the paths `paths` chooses.
pub(crate) fn run_forward_on(
    veh: &Vehicle,
    cycle: &PreparedCycle,
    options: ForwardOptions,
    paths: Choice,
) -> Result<Run> {
    run_forward_soaked(veh, cycle, options, paths, None)
}

/// [`run_forward_on`] with an engine soaked at `soak_c` °C at the start (`None`: as the cycle
/// has it; see `run::backward::run_backward_soaked`).
fn run_forward_soaked(
    veh: &Vehicle,
    cycle: &PreparedCycle,
    options: ForwardOptions,
    paths: Choice,
    soak_c: Option<f64>,
) -> Result<Run> {
    let engine_c = soak_c.or_else(|| super::ftp::engine_soak_c(cycle));
    each_drive!(&veh.powertrain, |p| forward(
        veh,
        p,
        cycle,
        options,
        (paths, engine_c)
    ))
}

/// The forward run of `veh`, whose powertrain is `p`.
fn forward<P: Drive>(
    veh: &Vehicle,
    p: &P,
    cycle: &PreparedCycle,
    options: ForwardOptions,
    (paths, engine_c): (Choice, Option<f64>),
) -> Result<Run> {
    let mut follow = Follow::new(cycle, options)?;
    let ch = &veh.chassis;
    let start = Start {
        dynamics: true,
        paths,
        engine_c,
    };
    let record = (options.save_interval, follow.total);
    let mut run = RunState::start(p, ch, (cycle.t0, cycle.v0), record, start);
    follow.drive((p, ch), &mut run, cycle, 0, cycle.steps.len())?;
    let t_end = cycle.steps.last().map_or(cycle.t0, |s| s.t);
    let dc = p.finish_dynamics(&mut run.st, t_end);
    let out = run.finish(p, ch, &veh.name, cycle)?;
    Ok(follow.finish(cycle, out, dc))
}

/// The forward run of `veh` on `cycle` at `ambient` for a vehicle with a thermal model
/// (`[thermal]`), the thermal model stepped as the backward run's is; the plain run for one
/// without. A DC drive's armature and gain loop are not carried across thermal steps: such a
/// vehicle with a thermal model is refused.
pub(crate) fn run_forward_at_on(
    veh: &Vehicle,
    cycle: &PreparedCycle,
    options: ForwardOptions,
    ambient: crate::thermal::Ambient,
    paths: Choice,
) -> Result<Run> {
    let Some(th) = veh.thermal.as_ref() else {
        let soak = ambient.soak_c.unwrap_or(ambient.ambient_c);
        return run_forward_soaked(veh, cycle, options, paths, Some(soak));
    };
    if matches!(veh.powertrain, crate::powertrain::Powertrain::Dc(_)) {
        return Err(crate::Error::invalid(
            &veh.name,
            "thermal",
            "a forward-facing run at an ambient temperature takes a map or an ideal motor: the DC drive's armature and gain loop are not carried across thermal steps",
        ));
    }
    let mut follow = Follow::new(cycle, options)?;
    let record = (options.save_interval, follow.total);
    let how = crate::thermal::run::How {
        record,
        ambient,
        start: Start {
            dynamics: true,
            paths,
            engine_c: Some(ambient.soak_c.unwrap_or(ambient.ambient_c)),
        },
    };
    let run = each_drive!(&veh.powertrain, |p| crate::thermal::run::run_thermal(
        veh,
        p,
        th,
        cycle,
        how,
        |pc, r, first, end| follow.drive(pc, r, cycle, first, end)
    ))?;
    Ok(follow.finish(cycle, run, None))
}

/// A coast-down: from speed `v0`, no tractive or braking force, for `duration` s in steps of
/// `dt`; returns the speed at each step's end. Road load alone slows the vehicle.
pub fn coast_down(veh: &Vehicle, v0: f64, duration: f64, dt: f64) -> Result<Vec<f64>> {
    require_positive("coast-down", "dt", dt)?;
    each_drive!(&veh.powertrain, |p| coasting(veh, p, v0, duration, dt))
}

fn coasting<P: Drive>(veh: &Vehicle, p: &P, v0: f64, duration: f64, dt: f64) -> Result<Vec<f64>> {
    let n = (duration / dt).round().max(1.0) as usize;
    let ch = &veh.chassis;
    let start = Start {
        dynamics: true,
        paths: Choice::detect(),
        engine_c: None,
    };
    let mut run = RunState::start(p, ch, (0.0, v0), (0, n), start);
    let mut speeds = Vec::with_capacity(n);
    for k in 0..n {
        let s = CycleStep {
            t: (k + 1) as f64 * dt,
            h: dt,
            v: 0.0,
            v_start: 0.0,
            grade: 0.0,
            sin: 0.0,
            cos: 1.0,
        };
        run.step(p, ch, &s, None, k + 1, false)?;
        speeds.push(run.core.v);
    }
    Ok(speeds)
}
