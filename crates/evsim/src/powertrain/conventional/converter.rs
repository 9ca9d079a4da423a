//! The torque converter of an automatic or a CVT: a fluid coupling that multiplies torque while
//! it slips, and a lockup clutch that joins the engine to the gearbox above a speed.
//!
//! Unlocked, the pump (engine side) absorbs `T_p = (ω_p / K)²` while the turbine turns at
//! `ω_t = SR · ω_p` no faster than the coupling point `SR_c`, and `T_p (ω_p / K)² · (1 − SR) /
//! (1 − SR_c)` above it, falling to nothing as the speeds meet (the K-factor form of the
//! converter's capacity, SAE J643's test quantities); the turbine delivers `T_t = TR · T_p`, the
//! torque ratio falling linearly from its stall value at `SR = 0` to 1 at the coupling point (a
//! typical converter's characteristic: Kotwicki, SAE 820393, "Dynamic Models for Torque
//! Converter Equipped Vehicles"). Given the turbine's speed and torque (the gearbox's input),
//! the speed ratio solves a quadratic on either side of the coupling point, so the step needs
//! no iteration. What the pump takes beyond what the turbine delivers is the slip's heat.

/// Radians a second per rpm.
const RPM: f64 = std::f64::consts::PI / 30.0;

/// A torque converter's parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Converter {
    /// The K-factor: pump speed over the square root of its torque below the coupling point,
    /// rad/s per √(N·m).
    pub k_factor: f64,
    /// The torque ratio at stall (turbine at rest).
    pub stall_torque_ratio: f64,
    /// The speed ratio of the coupling point (torque ratio 1 from there on).
    pub coupling_speed_ratio: f64,
    /// The final drive's input speed above which the lockup clutch is closed, rad/s (infinite:
    /// never).
    pub lockup_w_out: f64,
}

/// The pump's side of a converter delivering a turbine speed and torque.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pump {
    /// Pump (engine) speed, rad/s.
    pub speed: f64,
    /// Pump torque, N·m.
    pub torque: f64,
}

impl Converter {
    /// The K-factor from rpm per √(N·m).
    pub fn k_from_rpm(k_rpm: f64) -> f64 {
        k_rpm * RPM
    }

    /// The torque ratio at speed ratio `sr`.
    pub fn torque_ratio(&self, sr: f64) -> f64 {
        let c = self.coupling_speed_ratio;
        if sr >= c {
            1.0
        } else {
            self.stall_torque_ratio + (1.0 - self.stall_torque_ratio) * sr.max(0.0) / c
        }
    }

    /// The pump's torque at pump speed `w_p` and speed ratio `sr`, N·m.
    pub fn pump_torque(&self, w_p: f64, sr: f64) -> f64 {
        let c = self.coupling_speed_ratio;
        let capacity = (w_p / self.k_factor).powi(2);
        if sr <= c {
            capacity
        } else {
            capacity * ((1.0 - sr) / (1.0 - c)).max(0.0)
        }
    }

    /// The pump's speed and torque that deliver turbine torque `t_t` (N·m, > 0) at turbine
    /// speed `w_t` (rad/s, ≥ 0): the speed ratio from `TR(SR)·T_p(ω_t/SR, SR) = T_t`, whose two
    /// sides are quadratics in `SR` once multiplied through by `SR²`.
    pub fn pump(&self, w_t: f64, t_t: f64) -> Pump {
        let (c, k2) = (self.coupling_speed_ratio, self.k_factor * self.k_factor);
        let tr0 = self.stall_torque_ratio;
        if t_t <= 0.0 {
            return Pump {
                speed: w_t,
                torque: 0.0,
            };
        }
        if w_t <= 0.0 {
            // Stall: T_t = TR₀ (ω_p/K)².
            return Pump {
                speed: self.k_factor * (t_t / tr0).sqrt(),
                torque: t_t / tr0,
            };
        }
        let w2 = w_t * w_t / k2;
        // Below the coupling point: −T_t·SR² + (1 − TR₀)/SR_c·w²·SR + TR₀·w² = 0.
        // Each root in the form that loses no digits where T_t is small.
        let (b, c0) = ((1.0 - tr0) / c * w2, tr0 * w2);
        let sr = 2.0 * c0 / ((b * b + 4.0 * t_t * c0).sqrt() - b);
        let sr = if sr <= c {
            sr
        } else {
            // Above it: −T_t·SR² − q·SR + q = 0, q = w²/(1 − SR_c).
            let q = w2 / (1.0 - c);
            2.0 * q / (q + (q * q + 4.0 * t_t * q).sqrt())
        };
        Pump {
            speed: w_t / sr,
            torque: t_t / self.torque_ratio(sr),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn converter() -> Converter {
        Converter {
            k_factor: Converter::k_from_rpm(120.0),
            stall_torque_ratio: 2.0,
            coupling_speed_ratio: 0.85,
            lockup_w_out: f64::INFINITY,
        }
    }

    /// The solved pump meets the converter's own relations, below and above the coupling point
    /// and at stall; its power is never less than the turbine's (the slip's heat ≥ 0).
    #[test]
    fn the_pump_meets_the_characteristic() {
        let c = converter();
        for (w_t, t_t) in [
            (0.0, 100.0),
            (50.0, 150.0),
            (150.0, 100.0),
            (300.0, 20.0),
            (400.0, 1.0),
        ] {
            let p = c.pump(w_t, t_t);
            let sr = w_t / p.speed;
            let delivered = c.torque_ratio(sr) * c.pump_torque(p.speed, sr);
            assert!(
                (delivered - t_t).abs() < 1e-9 * t_t,
                "{w_t} {t_t}: {delivered}"
            );
            assert!((p.torque - c.pump_torque(p.speed, sr)).abs() < 1e-9 * t_t);
            assert!(p.torque * p.speed >= t_t * w_t - 1e-9, "{w_t} {t_t}");
            assert!((0.0..1.0).contains(&sr));
        }
    }

    /// At stall by hand: 100 N·m at the turbine takes 50 N·m at the pump (torque ratio 2),
    /// turning at K·√50 = 120 rpm · 7.0711 = 848.5 rpm.
    #[test]
    fn stall_by_hand() {
        let p = converter().pump(0.0, 100.0);
        assert!((p.torque - 50.0).abs() < 1e-12);
        assert!((p.speed / RPM - 120.0 * 50f64.sqrt()).abs() < 1e-9);
    }
}
