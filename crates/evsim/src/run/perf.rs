//! Performance tests from forward-facing runs: acceleration (0–100 km/h, 0–60 mph), passing
//! (80–120 km/h), top speed, the steepest grade held at 50 km/h and the steepest hill start.
//!
//! "Full throttle" asks each step for 15 m/s² more speed than the vehicle has (more than any
//! road car's tyres give); the drive train delivers the most its motor, battery and limits
//! allow. Tyre grip is not modelled, so a vehicle with more torque than grip is quicker here
//! than on the road.

use serde::Serialize;

use super::backward::RunState;
use super::paths::Choice;
use super::prepared::CycleStep;
use crate::error::Result;
use crate::powertrain::{each_drive, Drive, Start};
use crate::vehicle::Vehicle;

/// What a full-throttle ask exceeds the current speed by, per second, m/s².
const ASK_MPS2: f64 = 15.0;
const DT: f64 = 0.05;

/// The performance figures.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Performance {
    /// Vehicle name.
    pub vehicle: String,
    /// 0 to 100 km/h, s (null if never reached).
    pub zero_to_100_kmh_s: Option<f64>,
    /// 0 to 60 mph, s.
    pub zero_to_60_mph_s: Option<f64>,
    /// 80 to 120 km/h, s.
    pub passing_80_120_kmh_s: Option<f64>,
    /// Top speed, km/h (where full throttle no longer accelerates, or the motor's top speed).
    pub top_speed_kmh: f64,
    /// The steepest grade held at a steady 50 km/h, %.
    pub max_grade_at_50_kmh_pct: f64,
    /// The steepest grade from which it starts and reaches 10 km/h within 10 s, %.
    pub hill_start_grade_pct: f64,
    /// The ambient temperature the pack was soaked at, °C (`None`: isothermal).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ambient_c: Option<f64>,
    /// The 0-to-top-speed run: time, s.
    pub acceleration_time_s: Vec<f64>,
    /// The 0-to-top-speed run: speed, km/h.
    pub acceleration_speed_kmh: Vec<f64>,
}

fn flat(t: f64, grade: f64) -> CycleStep {
    let norm = (1.0 + grade * grade).sqrt();
    CycleStep {
        t,
        h: DT,
        v: 0.0,
        v_start: 0.0,
        grade,
        sin: grade / norm,
        cos: 1.0 / norm,
    }
}

/// Full throttle from `v0` for up to `duration` s on `grade`; returns (time, speed) at each step
/// end, stopping early once `stop(v)` holds.
pub(crate) fn full_throttle(
    veh: &Vehicle,
    v0: f64,
    grade: f64,
    duration: f64,
    stop: impl Fn(f64, f64) -> bool,
) -> Result<Vec<(f64, f64)>> {
    each_drive!(&veh.powertrain, |p| throttle(
        veh, p, v0, grade, duration, &stop
    ))
}

/// A performance test's run of `veh` (whose powertrain is `p`) from speed `v0`, over `n` steps.
fn test_run<P: Drive>(veh: &Vehicle, p: &P, v0: f64, n: usize) -> RunState<P> {
    let start = Start {
        dynamics: true,
        paths: Choice::detect(),
        engine_c: None,
    };
    RunState::start(p, &veh.chassis, (0.0, v0), (0, n), start)
}

fn throttle<P: Drive>(
    veh: &Vehicle,
    p: &P,
    v0: f64,
    grade: f64,
    duration: f64,
    stop: &impl Fn(f64, f64) -> bool,
) -> Result<Vec<(f64, f64)>> {
    let n = (duration / DT).round() as usize;
    let mut r = test_run(veh, p, v0, n);
    let mut out = vec![(0.0, v0)];
    for k in 0..n {
        let t = (k + 1) as f64 * DT;
        let mut s = flat(t, grade);
        // Full throttle, up to the car's limiter.
        s.v = (r.core.v + ASK_MPS2 * DT).min(veh.chassis.top_speed_mps.max(r.core.v));
        r.step(p, &veh.chassis, &s, Some(s.v), k + 1, false)?;
        let prev = out[out.len() - 1].1;
        out.push((t, r.core.v));
        if stop(prev, r.core.v) {
            break;
        }
    }
    Ok(out)
}

/// The time at which a run first reaches `v` (linear between steps), minus the time it first
/// reaches `from`.
pub(crate) fn time_between(run: &[(f64, f64)], from: f64, to: f64) -> Option<f64> {
    let at = |v: f64| -> Option<f64> {
        if run.first()?.1 >= v {
            return Some(run[0].0);
        }
        run.windows(2)
            .find(|w| w[1].1 >= v)
            .map(|w| w[0].0 + (w[1].0 - w[0].0) * (v - w[0].1) / (w[1].1 - w[0].1))
    };
    Some(at(to)? - at(from)?)
}

/// Whether the vehicle holds `v` (m/s) for 10 s on `grade`: the ask is the same speed each step.
pub(crate) fn holds(veh: &Vehicle, v: f64, grade: f64) -> Result<bool> {
    each_drive!(&veh.powertrain, |p| holds_on(veh, p, v, grade))
}

fn holds_on<P: Drive>(veh: &Vehicle, p: &P, v: f64, grade: f64) -> Result<bool> {
    let n = (10.0 / DT) as usize;
    let mut r = test_run(veh, p, v, n);
    for k in 0..n {
        let mut s = flat((k + 1) as f64 * DT, grade);
        s.v = v;
        r.step(p, &veh.chassis, &s, Some(v), k + 1, false)?;
    }
    Ok(r.core.v >= v * (1.0 - 1e-3))
}

/// The largest grade in [0, 1) (rise over run) for which `ok(grade)`, by bisection.
pub(crate) fn steepest(ok: impl FnMut(f64) -> Result<bool>) -> Result<f64> {
    steepest_within(ok, 30)
}

/// [`steepest`] in `iterations` bisections (to 2⁻ⁿ).
pub(crate) fn steepest_within(
    mut ok: impl FnMut(f64) -> Result<bool>,
    iterations: usize,
) -> Result<f64> {
    if !ok(0.0)? {
        return Ok(0.0);
    }
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..iterations {
        let mid = 0.5 * (lo + hi);
        if ok(mid)? {
            lo = mid
        } else {
            hi = mid
        }
    }
    Ok(lo)
}

/// [`performance`] with the pack soaked at `ambient_c` (its resistances and charge limit by
/// its thermal model, `[thermal]`; the tests are too short for it to warm, and the HVAC's draw
/// is left out).
pub fn performance_at(veh: &Vehicle, ambient_c: Option<f64>) -> Result<Performance> {
    match ambient_c.filter(|_| veh.thermal.is_some()) {
        Some(t) => {
            crate::thermal::check_celsius(&veh.name, "ambient_c", t)?;
            let mut p = performance(&crate::thermal::soaked(veh, t))?;
            p.ambient_c = Some(t);
            Ok(p)
        }
        None => performance(veh),
    }
}

/// Full throttle from rest to where it stops accelerating (≤ 0.01 m/s² over a step), or
/// sooner at `stop_at` m/s: (time, speed) at each step's end.
pub(crate) fn acceleration_run(veh: &Vehicle, stop_at: Option<f64>) -> Result<Vec<(f64, f64)>> {
    let stop = stop_at.unwrap_or(f64::INFINITY);
    full_throttle(veh, 0.0, 0.0, 600.0, |a, b| {
        b >= stop || (b > 1.0 && (b - a) / DT < 0.01)
    })
}

/// The pack's power over a 10 s pulse from rest at the bottom of its window (`soc_min`: its
/// open-circuit voltage and resistance there, the RC pairs charging over the pulse, within its
/// current, power and voltage limits), and the most the drive draws at full torque (see
/// `Electric::full_torque_demand_w`), W: a pack that gives the second when empty gives the
/// drive's full performance at any state of charge. `None` for a powertrain without a pack.
pub fn battery_power_w(veh: &Vehicle) -> Option<(f64, f64)> {
    /// The pulse, s.
    const PULSE_S: f64 = 10.0;
    let ch = &veh.chassis;
    let pack = veh.powertrain.battery()?;
    let demand = veh.powertrain.full_torque_demand_w(ch)?;
    let soc = pack.soc_min;
    let mut state = pack.initial_state(soc);
    let c = pack.circuit(&mut state, &pack.constants(PULSE_S));
    Some((pack.pulse_discharge(&c), demand))
}

/// Runs the performance tests.
pub fn performance(veh: &Vehicle) -> Result<Performance> {
    let kmh = |v: f64| v / 3.6;
    let accel = acceleration_run(veh, None)?;
    let top = accel.iter().map(|p| p.1).fold(0.0, f64::max);
    let passing = full_throttle(veh, kmh(80.0), 0.0, 120.0, |_, b| b >= kmh(120.0))?;
    let max_grade = steepest(|g| holds(veh, kmh(50.0), g))?;
    let hill_start = steepest(|g| {
        Ok(full_throttle(veh, 0.0, g, 10.0, |_, b| b >= kmh(10.0))?
            .last()
            .is_some_and(|p| p.1 >= kmh(10.0)))
    })?;
    Ok(Performance {
        vehicle: veh.name.clone(),
        zero_to_100_kmh_s: time_between(&accel, 0.0, kmh(100.0)),
        zero_to_60_mph_s: time_between(&accel, 0.0, 60.0 * 0.447_04),
        passing_80_120_kmh_s: time_between(&passing, kmh(80.0), kmh(120.0)),
        top_speed_kmh: top * 3.6,
        max_grade_at_50_kmh_pct: 100.0 * max_grade,
        hill_start_grade_pct: 100.0 * hill_start,
        ambient_c: None,
        acceleration_time_s: accel.iter().map(|p| p.0).collect(),
        acceleration_speed_kmh: accel.iter().map(|p| p.1 * 3.6).collect(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn time_between_interpolates() {
        let run = [(0.0, 0.0), (1.0, 10.0), (2.0, 20.0)];
        assert_eq!(time_between(&run, 0.0, 15.0), Some(1.5));
        assert_eq!(time_between(&run, 5.0, 15.0), Some(1.0));
        assert_eq!(time_between(&run, 0.0, 25.0), None);
    }
}
