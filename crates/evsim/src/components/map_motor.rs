//! A map-based traction motor: a torque envelope `min(T_peak, P_peak/ω)` for motoring and for
//! regeneration, a maximum speed, and an efficiency map over speed × |torque| (bilinear).
//!
//! The generic map (used when a file gives none) comes from a permanent-magnet loss model scaled
//! to the motor's ratings, evaluated on a grid:
//!
//! `P_loss = P_peak · (c₀ + c_cu·(T/T_peak)² + c_fe·(ω/ω_max)^1.5 + c_w·(ω/ω_max)³)`
//!
//! with c₀ = 0.002 (fixed losses while the motor carries torque), c_cu = 0.03 (copper, ∝ torque²
//! ∝ current²), c_fe = 0.016 (iron: hysteresis ∝ frequency and eddy currents ∝ frequency² at the
//! constant flux of a PM machine, taken together as frequency^1.5) and c_w = 0.01 (windage and
//! bearing friction, ∝ speed³). Efficiency is `P_mech / (P_mech + P_loss)` for motoring, and regeneration uses the
//! same map (`P_elec = P_mech·η`). For a motor whose corner speed is a third of its top speed this
//! gives 96.5 % at the corner (peak torque), up to 97.6 % along the power limit, about 94 % at a
//! tenth of peak torque at mid speed, and a fall towards zero torque, the shape of published maps
//! of PM traction motors.

use crate::lane::{Lane, Mask, Wide};
use crate::table::Table2;

pub use super::machine::GENERIC_LOSS;
use super::machine::{best_split, Machine, Unit};

/// A validated map motor.
#[derive(Debug, Clone, PartialEq)]
pub struct MapMotor {
    /// Peak motoring power, W.
    pub peak_power_w: f64,
    /// Peak motoring torque, N·m.
    pub peak_torque_nm: f64,
    /// Peak regenerating power (positive), W.
    pub regen_power_w: f64,
    /// Peak regenerating torque (positive), N·m.
    pub regen_torque_nm: f64,
    /// Top speed, rad/s.
    pub max_speed_rad_s: f64,
    /// Efficiency over (speed rad/s, |torque| N·m).
    pub efficiency: Table2,
}

/// The torque envelope of a traction motor: `min(T_peak, P_peak/|ω|)` up to its top speed, and
/// nothing beyond it, N·m.
#[inline]
pub fn envelope_torque(
    peak_torque_nm: f64,
    peak_power_w: f64,
    max_speed_rad_s: f64,
    speed: f64,
) -> f64 {
    envelope(peak_torque_nm, peak_power_w, max_speed_rad_s, speed)
}

/// [`envelope_torque`] over a lane type.
#[inline(always)]
pub(crate) fn envelope<L: Lane>(peak_torque: L, peak_power: L, max_speed: L, speed: L) -> L {
    let by_power = peak_power / speed.abs().max(speed.like(1e-9));
    let within = L::select(by_power.lt(peak_torque), by_power, peak_torque);
    L::select(speed.gt(max_speed), speed.like(0.0), within)
}

/// Whether motoring torque `torque` at speed `w` lies beyond the envelope of peak torque
/// `peak_torque`, power `peak_power` and top speed `max_speed`, exactly: beyond top speed, or
/// above `envelope·(1 + 10⁻¹²)` (what `Ctx::evaluate` tests; [`Envelope::may_be_beyond`] is the
/// division-free superset the fast paths test).
#[inline(always)]
pub(crate) fn beyond_envelope<L: Lane>(
    peak_torque: L,
    peak_power: L,
    max_speed: L,
    w: L,
    torque: L,
) -> L::Mask {
    let cap = envelope(peak_torque, peak_power, max_speed, w);
    w.gt(max_speed) | torque.gt(cap * (1.0 + 1e-12))
}

/// The electrical power for shaft power `mech` at efficiency `eta`: more than it when motoring,
/// less when regenerating, W. The division only where some lane motors.
#[inline(always)]
pub(crate) fn electrical_power<L: Lane>(mech: L, eta: L) -> L {
    let motoring = mech.ge(mech.like(0.0));
    if motoring.any() {
        L::select(motoring, mech / eta, mech * eta)
    } else {
        mech * eta
    }
}

/// A power limit less a margin far beyond the roundings of `P/ω` against `T`: `P − |P|·10⁻⁹`.
pub(crate) fn power_slack(power_w: f64) -> f64 {
    power_w - power_w.abs() * 1e-9
}

/// A map motor's envelope, a value per lane, with the tests of a torque against it.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Envelope<L: Lane> {
    pub peak_torque_nm: L,
    /// [`power_slack`] of the peak and regeneration powers, W.
    pub peak_power_slack_w: L,
    pub regen_torque_nm: L,
    pub regen_power_w: L,
    pub regen_power_slack_w: L,
    pub max_speed_rad_s: L,
    /// Whether the regeneration envelope is at least 0 everywhere (its torque and power are).
    pub regen_envelope_positive: L::Mask,
}

impl Envelope<f64> {
    /// No envelope: any torque at any speed (a drive whose limits are tested elsewhere, or
    /// none).
    pub(crate) fn unbounded() -> Self {
        let m = f64::MAX;
        Self::of_peaks((m, m), (m, m), m)
    }

    /// The envelope of peak torque and power `motoring` (N·m, W), of the most regeneration
    /// torque and power `regen`, and top speed `max_speed_rad_s`.
    pub(crate) fn of_peaks(motoring: (f64, f64), regen: (f64, f64), max_speed_rad_s: f64) -> Self {
        let (regen_torque_nm, regen_power_w) = regen;
        Envelope {
            peak_torque_nm: motoring.0,
            peak_power_slack_w: power_slack(motoring.1),
            regen_torque_nm,
            regen_power_w,
            regen_power_slack_w: power_slack(regen_power_w),
            max_speed_rad_s,
            regen_envelope_positive: regen_torque_nm >= 0.0 && regen_power_w >= 0.0,
        }
    }
}

impl<L: Lane> Envelope<L> {
    /// Lane `l`'s from `e[l]`.
    #[inline(always)]
    pub(crate) fn of<const N: usize>(p: L::Proof, e: [&Envelope<f64>; N]) -> Self
    where
        L: Wide<N>,
    {
        Envelope {
            peak_torque_nm: L::each(p, |l| e[l].peak_torque_nm),
            peak_power_slack_w: L::each(p, |l| e[l].peak_power_slack_w),
            regen_torque_nm: L::each(p, |l| e[l].regen_torque_nm),
            regen_power_w: L::each(p, |l| e[l].regen_power_w),
            regen_power_slack_w: L::each(p, |l| e[l].regen_power_slack_w),
            max_speed_rad_s: L::each(p, |l| e[l].max_speed_rad_s),
            regen_envelope_positive: L::mask_each(p, |l| e[l].regen_envelope_positive),
        }
    }

    /// A superset of [`beyond_envelope`] without its division (which costs as much as the rest
    /// of a step's chain): `torque > (P/ω)·(1 + 10⁻¹²)` as `torque·ω > P − |P|·10⁻⁹`, which
    /// holds wherever the exact test does (the slack is far beyond the roundings) and within
    /// 10⁻⁹ of the limit besides; `floor` is `max(|w|, 10⁻⁹)`, the envelope's speed floor. A
    /// step it flags goes to the exact test.
    #[inline(always)]
    pub(crate) fn may_be_beyond(&self, w: L, floor: L, torque: L) -> L::Mask {
        w.gt(self.max_speed_rad_s)
            | torque.gt(self.peak_torque_nm * (1.0 + 1e-12))
            | (torque * floor).gt(self.peak_power_slack_w)
    }

    /// The most regeneration torque at speed `w` (a magnitude), N·m.
    #[inline(always)]
    pub(crate) fn regen_cap(&self, w: L) -> L {
        envelope(
            self.regen_torque_nm,
            self.regen_power_w,
            self.max_speed_rad_s,
            w,
        )
    }

    /// Where `max(ask, −regen_cap(w)) = ask` can be shown without the envelope's division:
    /// `ask ≥ 0` (the cap being at least 0), or `−ask` within the envelope's torque and, with
    /// slack as in [`Envelope::may_be_beyond`], its power (`floor` as there). Elsewhere the cap
    /// is worked out.
    #[inline(always)]
    pub(crate) fn regen_within(&self, w: L, floor: L, ask: L) -> L::Mask {
        let less = -ask;
        (ask.ge(w.like(0.0)) & self.regen_envelope_positive)
            | (w.le(self.max_speed_rad_s)
                & less.le(self.regen_torque_nm)
                & (less * floor).le(self.regen_power_slack_w))
    }
}

impl MapMotor {
    /// Largest motoring torque at `speed`, N·m.
    #[inline]
    pub fn max_torque(&self, speed: f64) -> f64 {
        envelope_torque(
            self.peak_torque_nm,
            self.peak_power_w,
            self.max_speed_rad_s,
            speed,
        )
    }

    /// Largest regenerating torque magnitude at `speed`, N·m.
    #[inline]
    pub fn max_regen_torque(&self, speed: f64) -> f64 {
        envelope_torque(
            self.regen_torque_nm,
            self.regen_power_w,
            self.max_speed_rad_s,
            speed,
        )
    }

    /// Efficiency at `(speed, torque)`.
    #[inline]
    pub fn efficiency(&self, speed: f64, torque: f64) -> f64 {
        self.efficiency.eval(speed.abs(), torque.abs())
    }

    /// Electrical power for shaft power `torque·speed`: more than the shaft power when motoring,
    /// less when regenerating. Returns `(electrical W, efficiency)`.
    #[inline]
    pub fn electrical_power(&self, speed: f64, torque: f64) -> (f64, f64) {
        self.electrical_power_hinted(speed, torque, &mut [0, 0])
    }

    /// [`MapMotor::electrical_power`] with a look-up hint carried from step to step.
    #[inline]
    pub fn electrical_power_hinted(
        &self,
        speed: f64,
        torque: f64,
        hint: &mut [usize; 2],
    ) -> (f64, f64) {
        let mech = torque * speed;
        let eta = self.efficiency.eval_hinted(speed.abs(), torque.abs(), hint);
        (electrical_power(mech, eta), eta)
    }
}

/// Efficiency of the generic PM loss model at `(speed, torque)` for the given ratings.
pub fn generic_efficiency(
    peak_power_w: f64,
    peak_torque_nm: f64,
    max_speed: f64,
    speed: f64,
    torque: f64,
) -> f64 {
    let unit = Unit {
        inverter_loss: [0.0; 2],
        machine: Machine::PermanentMagnet,
        peak_power_w,
        peak_torque_nm,
    };
    efficiency_of(unit.loss_w(max_speed, speed, torque, 1.0), speed, torque)
}

fn efficiency_of(loss: f64, speed: f64, torque: f64) -> f64 {
    let mech = torque.abs() * speed.abs();
    if mech <= 0.0 {
        return 0.5;
    }
    mech / (mech + loss)
}

/// The generic map on a grid: 25 speeds × 21 torques, each from 0 to the rating. The row and
/// column at zero (where efficiency is undefined) copy their neighbours so that interpolation
/// near zero stays sensible.
///
/// # Panics
/// Where [`try_generic_map`] fails (ratings near the limits of `f64`).
pub fn generic_map(peak_power_w: f64, peak_torque_nm: f64, max_speed: f64) -> Table2 {
    try_generic_map(peak_power_w, peak_torque_nm, max_speed)
        .expect("the generic grid is increasing and finite")
}

/// [`generic_map`], or an error naming the part at fault (`speed`, `torque` or `efficiency`)
/// when the ratings are too extreme for it: a grid that overflows or does not increase, or
/// efficiencies that are not above 0 and at most 1.
pub fn try_generic_map(
    peak_power_w: f64,
    peak_torque_nm: f64,
    max_speed: f64,
) -> crate::Result<Table2> {
    let unit = Unit {
        inverter_loss: [0.0; 2],
        machine: Machine::PermanentMagnet,
        peak_power_w,
        peak_torque_nm,
    };
    try_drive_map(&[unit], peak_torque_nm, max_speed, 1.0, false)
}

/// The efficiency map of the machines `units` driving together (one machine, or the axles of
/// an all-wheel drive referred to one motor speed), over 25 speeds up to `max_speed` and 21
/// torques up to `peak_torque_nm`: at each point the torque split with the least loss
/// ([`best_split`]), each machine's loss from its type's model times `loss_scale`. Built once,
/// with the vehicle; a run looks it up as any map.
///
/// With `net_of_drag`, the map counts only the losses above the drive's drag: what its machines
/// lose turning at zero torque at that speed (a PM rotor's iron loss, every machine's windage),
/// which a coastdown run with the drive turning unpowered has already put into the road load.
pub fn try_drive_map(
    units: &[Unit],
    peak_torque_nm: f64,
    max_speed: f64,
    loss_scale: f64,
    net_of_drag: bool,
) -> crate::Result<Table2> {
    // A sweep builds thousands of vehicles with the same motor: keep each thread's last map
    // (its 525 efficiencies cost a power and a square root each, more with two machines).
    thread_local! {
        static LAST: std::cell::RefCell<Option<(Vec<u64>, Table2)>> =
            const { std::cell::RefCell::new(None) };
    }
    let mut key = vec![
        peak_torque_nm.to_bits(),
        max_speed.to_bits(),
        loss_scale.to_bits(),
        u64::from(net_of_drag),
    ];
    for u in units {
        key.extend([
            u.machine as u64,
            u.peak_power_w.to_bits(),
            u.peak_torque_nm.to_bits(),
            u.inverter_loss[0].to_bits(),
            u.inverter_loss[1].to_bits(),
        ]);
    }
    if let Some(table) = LAST.with_borrow(|last| {
        last.as_ref()
            .filter(|(k, _)| *k == key)
            .map(|(_, t)| t.clone())
    }) {
        return Ok(table);
    }
    let table = build_drive_map(units, peak_torque_nm, max_speed, loss_scale, net_of_drag)?;
    LAST.with_borrow_mut(|last| *last = Some((key, table.clone())));
    Ok(table)
}

fn build_drive_map(
    units: &[Unit],
    peak_torque_nm: f64,
    max_speed: f64,
    loss_scale: f64,
    net_of_drag: bool,
) -> crate::Result<Table2> {
    let speeds: Vec<f64> = (0..25).map(|i| max_speed * i as f64 / 24.0).collect();
    let torques: Vec<f64> = (0..21).map(|j| peak_torque_nm * j as f64 / 20.0).collect();
    let loss = |s: f64, t: f64| match units {
        [one] => one.loss_w(max_speed, s, t, loss_scale),
        _ => best_split(units, max_speed, s, t, loss_scale).0,
    };
    let rows: Vec<Vec<f64>> = speeds
        .iter()
        .map(|&s| {
            let s = s.max(speeds[1]);
            // The drive's drag at this speed: every machine's loss at zero torque, its least,
            // so the net loss is never negative.
            let drag = if net_of_drag {
                units
                    .iter()
                    .map(|u| u.loss_w(max_speed, s, 0.0, loss_scale))
                    .sum()
            } else {
                0.0
            };
            torques
                .iter()
                .map(|&t| {
                    let t = t.max(torques[1]);
                    efficiency_of(loss(s, t) - drag, s, t)
                })
                .collect()
        })
        .collect();
    let origin = "<generic map>";
    let table = Table2::new(
        origin,
        ["speed", "torque", "efficiency"],
        speeds,
        torques,
        &rows,
    )?;
    let (lo, hi) = table.range();
    if !(lo > 0.0 && hi <= 1.0) {
        let message =
            format!("holds values from {lo} to {hi}; expected fractions above 0 and at most 1");
        return Err(crate::Error::invalid(origin, "efficiency", message));
    }
    Ok(table)
}

#[cfg(test)]
fn build_generic_map(
    peak_power_w: f64,
    peak_torque_nm: f64,
    max_speed: f64,
) -> crate::Result<Table2> {
    let unit = Unit {
        inverter_loss: [0.0; 2],
        machine: Machine::PermanentMagnet,
        peak_power_w,
        peak_torque_nm,
    };
    build_drive_map(&[unit], peak_torque_nm, max_speed, 1.0, false)
}

#[cfg(test)]
mod tests;
