//! The engine: full-load torque, and fuel from the Willans line, its losses by speed and load.
//!
//! Fuel power is the indicated work over the indicated efficiency: `P_fuel = (P_brake +
//! P_friction + P_pumping) / η_i`, where the losses are mean effective pressures over the swept
//! volume, `P = mep · V_d · n / 2` for a four-stroke engine turning `n` revolutions a second:
//! - friction `fmep = f₀ + f₁·N + f₂·N²` (N in thousands of rpm), the form of Heywood's
//!   correlation for spark-ignition engines (J. B. Heywood, *Internal Combustion Engine
//!   Fundamentals*, 1988, §13.6: total friction 0.97 + 0.15 N + 0.05 N² bar at full load, of
//!   which about 0.2 bar is pumping at wide-open throttle);
//! - pumping `pmep = p₀ · (1 − load)`, which is largest with the throttle closed and vanishes at
//!   full load (`load` the indicated work net of pumping over its most at that speed); a diesel
//!   or a late-closing Atkinson intake throttles little, so its `p₀` is small.
//!
//! Braking, the engine absorbs up to its friction, pumping and the accessories' draw with its
//! fuel cut off (deceleration fuel cut-off); what it cannot absorb the friction brakes take.

use crate::table::Table1;

/// An engine's parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct Engine {
    /// Swept volume, m³.
    pub displacement_m3: f64,
    /// Full-load brake torque by engine speed (rad/s → N·m), over idle to the top speed.
    pub full_load: Table1,
    /// Idle speed, rad/s.
    pub idle_speed: f64,
    /// The highest speed, rad/s.
    pub max_speed: f64,
    /// Gross indicated efficiency: fuel power to indicated power.
    pub indicated_efficiency: f64,
    /// Friction mean effective pressure's terms, Pa: `f₀ + f₁·N + f₂·N²`, N in 1000 rpm.
    pub friction_pa: [f64; 3],
    /// Pumping mean effective pressure with the throttle closed, Pa.
    pub pumping_pa: f64,
}

/// What the engine does at one operating point, W.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Operating {
    /// Brake power, W (negative: absorbed, with the fuel cut off).
    pub brake: f64,
    /// Friction, W (≥ 0).
    pub friction: f64,
    /// Pumping, W (≥ 0).
    pub pumping: f64,
    /// Fuel power (chemical, at the lower heating value), W (≥ 0).
    pub fuel: f64,
}

/// Radians a second per rpm.
const RPM: f64 = std::f64::consts::PI / 30.0;

impl Engine {
    /// The swept volume over the four-stroke cycle's two revolutions per radian: power is
    /// `mep · volume_per_rad · ω`.
    fn volume_per_rad(&self) -> f64 {
        self.displacement_m3 / (4.0 * std::f64::consts::PI)
    }

    /// The most brake torque at speed `w` (rad/s), N·m; 0 outside idle to the top speed.
    pub fn max_torque(&self, w: f64) -> f64 {
        if (self.idle_speed..=self.max_speed).contains(&w) {
            self.full_load.eval(w)
        } else {
            0.0
        }
    }

    /// The full-load curve's highest torque, N·m.
    pub fn peak_torque(&self) -> f64 {
        self.full_load.y().iter().fold(0.0, |m: f64, &t| m.max(t))
    }

    /// The friction mean effective pressure at speed `w` (rad/s), Pa.
    pub fn fmep(&self, w: f64) -> f64 {
        let n = w / RPM / 1000.0;
        let [f0, f1, f2] = self.friction_pa;
        f0 + (f1 + f2 * n) * n
    }

    /// The operating point delivering brake torque `torque` (N·m) at speed `w` (rad/s), its
    /// friction `cold` times the warm engine's, the fuel cut off where the torque is negative
    /// enough that friction and pumping absorb it (the brake torque is held at least minus
    /// them: see [`Engine::drag_torque`]). The load that sets the pumping is counted against
    /// the warm engine's indicated work at full load.
    pub fn at(&self, w: f64, torque: f64, cold: f64) -> Operating {
        self.at_most(w, torque, cold, self.max_torque(w))
    }

    /// [`Engine::at`] where the most brake torque at `w` is known: `most`, N·m.
    pub fn at_most(&self, w: f64, torque: f64, cold: f64, most: f64) -> Operating {
        let k = self.volume_per_rad();
        let warm = self.fmep(w);
        let fmep = warm * cold;
        // Indicated work net of pumping, as a pressure, against its most at this speed.
        let bmep = torque / k;
        let full = most / k + warm;
        let load = if full > 0.0 {
            ((bmep + fmep) / full).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let pmep = self.pumping_pa * (1.0 - load);
        let (friction, pumping) = (fmep * k * w, pmep * k * w);
        let brake = torque.max(-(fmep + pmep) * k) * w;
        Operating {
            brake,
            friction,
            pumping,
            fuel: ((brake + friction + pumping) / self.indicated_efficiency).max(0.0),
        }
    }

    /// The torque friction (`cold` times the warm engine's) and pumping absorb with the fuel
    /// cut off at speed `w`, N·m (≥ 0).
    pub fn drag_torque(&self, w: f64, cold: f64) -> f64 {
        (self.fmep(w) * cold + self.pumping_pa) * self.volume_per_rad()
    }

    /// The full-load curve of an engine whose curve is not published: the peak torque from
    /// idle to where the rated power takes over (rising from 75 % of it at idle to all of it at
    /// 40 % of the rated speed), the rated power to the rated speed, falling to 85 % of it at
    /// the top speed. (`rated` and `top` in rad/s, `idle` too; `peak_nm` at most the rated
    /// power's torque at 40 % of the rated speed is not required: the power bounds it.)
    pub fn generic_full_load(
        peak_nm: f64,
        rated_w: f64,
        idle: f64,
        rated: f64,
        top: f64,
    ) -> (Vec<f64>, Vec<f64>) {
        let knee = (0.4 * rated).max(idle * 1.01);
        let mut speeds = vec![idle, knee];
        let steps = 16;
        for i in 1..=steps {
            speeds.push(knee + (rated - knee) * i as f64 / steps as f64);
        }
        if top > rated {
            speeds.push(top);
        }
        let torque = speeds
            .iter()
            .map(|&w| {
                let rising = if w < knee {
                    0.75 + 0.25 * (w - idle) / (knee - idle)
                } else {
                    1.0
                };
                let power = if w <= rated {
                    rated_w
                } else {
                    rated_w * (1.0 - 0.15 * (w - rated) / (top - rated))
                };
                (peak_nm * rising).min(power / w)
            })
            .collect();
        (speeds, torque)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 2.5 L engine of 150 kW at 6,600 rpm and 250 N·m, idling at 700 rpm.
    fn engine() -> Engine {
        let (x, y) =
            Engine::generic_full_load(250.0, 150e3, 700.0 * RPM, 6600.0 * RPM, 6800.0 * RPM);
        Engine {
            displacement_m3: 2.5e-3,
            full_load: Table1::new("t", "x", "y", x, y).unwrap(),
            idle_speed: 700.0 * RPM,
            max_speed: 6800.0 * RPM,
            indicated_efficiency: 0.4,
            friction_pa: [75e3, 15e3, 5e3],
            pumping_pa: 70e3,
        }
    }

    /// At 3,000 rpm and 100 N·m, by hand: fmep = 75 + 45 + 45 = 165 kPa; V/(4π) = 1.9894e-4 m³;
    /// bmep = 100/1.9894e-4 = 502.65 kPa; the most torque there is the peak, 250 N·m (bmep
    /// 1256.6 kPa), so load = (502.65 + 165)/(1256.6 + 165) = 0.46964 and pmep = 70·(1 −
    /// 0.46964) = 37.125 kPa; the swept volume a second over two is 2.5 L · 50/2 = 0.0625 m³/s,
    /// so friction is 10,312.5 W and pumping 2,320.3 W; at ω = 314.16 rad/s the brake power is
    /// 31,415.9 W, and the fuel (31,415.9 + 10,312.5 + 2,320.3)/0.4 = 110,121.9 W.
    #[test]
    fn the_willans_line_by_hand() {
        let e = engine();
        let w = 3000.0 * RPM;
        assert!((e.max_torque(w) - 250.0).abs() < 1e-9);
        let op = e.at(w, 100.0, 1.0);
        assert!((op.brake - 31_415.93).abs() < 0.01);
        assert!((op.friction - 10_312.5).abs() < 1e-6);
        assert!((op.pumping - 2_320.33).abs() < 0.01, "{}", op.pumping);
        assert!((op.fuel - 110_121.9).abs() < 0.1, "{}", op.fuel);
    }

    /// Idling (no brake torque) burns what friction and pumping take; braking harder than they
    /// absorb cuts the fuel off, the brake power held at minus their sum.
    #[test]
    fn idle_burns_its_losses_and_braking_cuts_the_fuel() {
        let e = engine();
        let w = e.idle_speed;
        let idle = e.at(w, 0.0, 1.0);
        assert!((idle.fuel - (idle.friction + idle.pumping) / 0.4).abs() < 1e-9);
        // 0.5 to 1 L/h of gasoline (42.9 MJ/kg, 0.743 kg/L) for a warm 2.5 L engine.
        let l_per_h = idle.fuel / 42.9e6 / 0.743 * 3600.0;
        assert!((0.5..1.0).contains(&l_per_h), "{l_per_h} L/h");
        let braking = e.at(w, -1000.0, 1.0);
        assert_eq!(braking.fuel, 0.0);
        let drag = e.drag_torque(w, 1.0) * w;
        assert!((braking.brake + drag).abs() < 1e-9 * drag);
        assert!((braking.friction + braking.pumping - drag).abs() < 1e-9 * drag);
    }

    /// The generic curve: the peak torque at the knee, the rated power at the rated speed, 85 %
    /// of it at the top, never above the peak, and nothing outside idle to the top.
    #[test]
    fn the_generic_full_load_curve() {
        let e = engine();
        let rated = 6600.0 * RPM;
        assert!((e.max_torque(rated) * rated - 150e3).abs() < 1e-6);
        let top = 6800.0 * RPM;
        assert!((e.max_torque(top) * top - 0.85 * 150e3).abs() < 1e-6);
        assert!((e.max_torque(e.idle_speed) - 0.75 * 250.0).abs() < 1e-9);
        for rpm in (700..6800).step_by(50) {
            assert!(e.max_torque(rpm as f64 * RPM) <= 250.0 + 1e-9);
        }
        assert_eq!(e.max_torque(600.0 * RPM), 0.0);
        assert_eq!(e.max_torque(7000.0 * RPM), 0.0);
    }
}
