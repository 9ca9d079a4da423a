//! The paper's separately excited DC machine, equations (1)–(3):
//!
//! * `T_d = K_m · I_a` (1), torque from armature current;
//! * `V_d = K_m · ω` (2), back-EMF from shaft speed;
//! * `V_H = I_H · R_a + L_H · dI_H/dt + V_d` (3), the armature circuit, with `I_H = I_a`.
//!
//! In the paper's model the torque is prescribed, so the current and its derivative follow from
//! the cycle; the motor has no state of its own beyond what the cycle gives.

use crate::error::{require_positive, Result};
use crate::keys::schema::section;

section! {
    /// Parameters of the DC machine (a paper scenario's `[motor]`).
    #[derive(Debug, Clone, Copy, PartialEq)]
    pub struct DcMotor, defaults DcMotorDefaults {
        /// Torque constant K_m, N·m/A (numerically equal to the back-EMF constant in V·s/rad).
        pub torque_constant_nm_per_a: f64 => (required) ["N·m/A", "> 0", None, "K_m: torque per armature ampere (= back-EMF per rad/s), eqs. (1)-(3)", Set("1.7")];
        /// Armature resistance R_a, Ω.
        pub armature_resistance_ohm: f64 => (required) ["Ω", "> 0", None, "R_a", Set("0.05")];
        /// Armature inductance L_H, H.
        pub armature_inductance_h: f64 => (required) ["H", "> 0", None, "L_H", Set("0.01")];
    }
}

/// The motor's electrical operating point at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DcOperatingPoint {
    /// Armature current I_H = I_a, A.
    pub current_a: f64,
    /// Terminal voltage V_H, V.
    pub voltage_v: f64,
}

impl DcMotor {
    /// Checks the parameters; `origin` and `prefix` (e.g. `motor`) name them in errors.
    pub fn validate(&self, origin: &str, prefix: &str) -> Result<()> {
        require_positive(
            origin,
            &format!("{prefix}.torque_constant_nm_per_a"),
            self.torque_constant_nm_per_a,
        )?;
        require_positive(
            origin,
            &format!("{prefix}.armature_resistance_ohm"),
            self.armature_resistance_ohm,
        )?;
        require_positive(
            origin,
            &format!("{prefix}.armature_inductance_h"),
            self.armature_inductance_h,
        )
    }

    /// Armature current for a shaft torque, eq. (1), A.
    #[inline]
    pub fn current(&self, torque_nm: f64) -> f64 {
        torque_nm / self.torque_constant_nm_per_a
    }

    /// Back-EMF at a shaft speed, eq. (2), V.
    #[inline]
    pub fn back_emf(&self, speed_rad_s: f64) -> f64 {
        self.torque_constant_nm_per_a * speed_rad_s
    }

    /// Terminal voltage and current, eq. (3), given torque, its rate of change and speed.
    #[inline]
    pub fn operating_point(
        &self,
        torque_nm: f64,
        torque_rate_nm_s: f64,
        speed_rad_s: f64,
    ) -> DcOperatingPoint {
        let current_a = self.current(torque_nm);
        let di_dt = self.current(torque_rate_nm_s);
        let voltage_v = current_a * self.armature_resistance_ohm
            + self.armature_inductance_h * di_dt
            + self.back_emf(speed_rad_s);
        DcOperatingPoint {
            current_a,
            voltage_v,
        }
    }

    /// Copper loss at a current, W.
    #[inline]
    pub fn copper_loss(&self, current_a: f64) -> f64 {
        current_a * current_a * self.armature_resistance_ohm
    }

    /// Energy stored in the armature inductance at a current, J.
    #[inline]
    pub fn magnetic_energy(&self, current_a: f64) -> f64 {
        0.5 * self.armature_inductance_h * current_a * current_a
    }

    /// The armature circuit's exponential weights over a step of length `h` (τ = L_H/R_a).
    #[inline]
    pub fn armature_weights(&self, h: f64) -> ArmatureWeights {
        let x = h * self.armature_resistance_ohm / self.armature_inductance_h;
        ArmatureWeights {
            h,
            decay: (-x).exp(),
            rise: -(-x).exp_m1(),
            phi: if x < 1e-6 {
                1.0 - 0.5 * x
            } else {
                -(-x).exp_m1() / x
            },
        }
    }

    /// The armature current over a step of length `h` at constant terminal voltage and speed,
    /// from `i0`: `i(t) = i_ss + (i0 − i_ss)·e^{−t/τ}`, `i_ss = (V − K_m·ω)/R_a`. Exact, for any
    /// step, however short τ is. Returns `(current at the end, mean current)`, A.
    pub fn armature_response(&self, i0: f64, voltage_v: f64, speed: f64, h: f64) -> (f64, f64) {
        let w = self.armature_weights(h);
        let i_ss = (voltage_v - self.back_emf(speed)) / self.armature_resistance_ohm;
        (i_ss + (i0 - i_ss) * w.decay, i_ss + (i0 - i_ss) * w.phi)
    }

    /// A current controller over one step (weights `w`) at speed `speed`: it holds the terminal
    /// voltage that brings the armature current from `i0` to `i_target` at the step's end
    /// (dead-beat on the end current, which cannot ring), within `±max_voltage_v`. The current
    /// follows its exact exponential under that voltage, so the step may be long or short
    /// against τ = L/R. The copper loss is the exact integral of `R·i(t)²`:
    /// with `i(t) = i_ss + b·e^{−t/τ}`, `∫R·i² = R·h·(i_ss² + 2·i_ss·b·φ + b²·φ·(1 + e^{−h/τ})/2)`,
    /// and then `V·ī·h = copper + ½L·(i₁² − i₀²) + K_m·ω·ī·h` holds exactly.
    #[inline]
    pub fn current_controlled_step(
        &self,
        w: &ArmatureWeights,
        i0: f64,
        i_target: f64,
        speed: f64,
        max_voltage_v: f64,
    ) -> ArmatureStep {
        let r = self.armature_resistance_ohm;
        let emf = self.back_emf(speed);
        let wanted = r * (i_target - i0 * w.decay) / w.rise + emf;
        let voltage_v = wanted.clamp(-max_voltage_v, max_voltage_v);
        let i_ss = (voltage_v - emf) / r;
        let b = i0 - i_ss;
        ArmatureStep {
            voltage_v,
            steady_current_a: i_ss,
            mean_current_a: i_ss + b * w.phi,
            end_current_a: i_ss + b * w.decay,
            copper_loss_j: r
                * w.h
                * (i_ss * i_ss + 2.0 * i_ss * b * w.phi + b * b * w.phi * 0.5 * (1.0 + w.decay)),
            voltage_limited: voltage_v != wanted,
        }
    }
}

/// The armature circuit's weights over one step: `e^{−h/τ}`, `1 − e^{−h/τ}` and the mean weight
/// `φ = (τ/h)(1 − e^{−h/τ})`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArmatureWeights {
    /// Step, s.
    pub h: f64,
    /// e^{−h/τ}.
    pub decay: f64,
    /// 1 − e^{−h/τ}, without cancellation for short steps.
    pub rise: f64,
    /// (τ/h)(1 − e^{−h/τ}).
    pub phi: f64,
}

/// One step of the armature under a current controller (see [`DcMotor::current_controlled_step`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ArmatureStep {
    /// Terminal voltage V_H held over the step, V.
    pub voltage_v: f64,
    /// The current the voltage would settle to, (V_H − K_m·ω)/R_a, A: within the step
    /// `i(t) = i_ss + (i₀ − i_ss)·e^{−t/τ}`.
    pub steady_current_a: f64,
    /// Mean armature current over the step, A (the torque it gives is K_m times it).
    pub mean_current_a: f64,
    /// Armature current at the step's end, A.
    pub end_current_a: f64,
    /// Copper loss over the step, ∫R_a·i² dt, J.
    pub copper_loss_j: f64,
    /// Whether the voltage limit held the current short of its target.
    pub voltage_limited: bool,
}

#[cfg(test)]
mod tests {
    use super::*;

    const M: DcMotor = DcMotor {
        torque_constant_nm_per_a: 2.0,
        armature_resistance_ohm: 0.5,
        armature_inductance_h: 0.1,
    };

    #[test]
    fn equations_one_to_three_by_hand() {
        // T = 10 N·m -> I = 5 A; dT/dt = 4 N·m/s -> dI/dt = 2 A/s; ω = 30 rad/s -> V_d = 60 V.
        // V_H = 5·0.5 + 0.1·2 + 60 = 62.7 V.
        let p = M.operating_point(10.0, 4.0, 30.0);
        assert_eq!(p.current_a, 5.0);
        assert!((p.voltage_v - 62.7).abs() < 1e-12);
        // Electrical power = shaft power + copper loss + rate of magnetic energy:
        // 62.7·5 = 313.5 = 10·30 + 25·0.5 + 0.1·5·2 = 300 + 12.5 + 1.
        assert!((p.voltage_v * p.current_a - (300.0 + M.copper_loss(5.0) + 1.0)).abs() < 1e-12);
        assert_eq!(M.magnetic_energy(5.0), 1.25);
    }

    #[test]
    fn rl_step_response_at_standstill() {
        // 100 V onto R = 0.5 Ω, L = 0.1 H (τ = 0.2 s) at rest from 0 A:
        // i(t) = 200·(1 − e^{−t/0.2}) A, mean over [0, h] = 200·(1 − (0.2/h)(1 − e^{−h/0.2})).
        for h in [1e-4, 0.01, 0.2, 1.0, 10.0] {
            let (end, mean) = M.armature_response(0.0, 100.0, 0.0, h);
            let exact_end = 200.0 * (1.0 - (-h / 0.2f64).exp());
            let exact_mean = 200.0 * (1.0 - 0.2 / h * (1.0 - (-h / 0.2f64).exp()));
            assert!(
                (end - exact_end).abs() < 1e-9 * 200.0,
                "h = {h}: {end} vs {exact_end}"
            );
            assert!(
                (mean - exact_mean).abs() < 1e-7 * 200.0,
                "h = {h}: {mean} vs {exact_mean}"
            );
        }
        // Two half steps are one whole step (the update is exact, not an approximation).
        let (a, _) = M.armature_response(0.0, 100.0, 0.0, 0.05);
        let (b, _) = M.armature_response(a, 100.0, 0.0, 0.05);
        let (c, _) = M.armature_response(0.0, 100.0, 0.0, 0.1);
        assert!((b - c).abs() < 1e-10);
    }

    #[test]
    fn current_controller_reaches_its_target_and_its_energy_closes() {
        // Unlimited, the end current is the target whatever the step against τ = 0.2 s.
        for h in [1e-4, 0.01, 0.1, 1.0] {
            let a =
                M.current_controlled_step(&M.armature_weights(h), 20.0, 120.0, 30.0, f64::INFINITY);
            assert!((a.end_current_a - 120.0).abs() < 1e-6, "h = {h}: {a:?}");
            assert!(!a.voltage_limited);
            // The mean lies between start and end.
            assert!(a.mean_current_a > 20.0 && a.mean_current_a < 120.0 + 1e-9);
            // V·ī·h = ∫R·i² + ½L(i₁² − i₀²) + K_m·ω·ī·h.
            let input = a.voltage_v * a.mean_current_a * h;
            let parts = a.copper_loss_j + M.magnetic_energy(a.end_current_a)
                - M.magnetic_energy(20.0)
                + M.back_emf(30.0) * a.mean_current_a * h;
            assert!(
                (input - parts).abs() < 1e-9 * input.abs().max(1.0),
                "h = {h}"
            );
        }
        // The copper loss against a fine quadrature of R·i(t)² along the exponential, with the
        // voltage held at a 50 V limit (the target of 80 A from −50 A in 0.3 s needs 78.7 V).
        let (h, i0) = (0.3, -50.0);
        let a = M.current_controlled_step(&M.armature_weights(h), i0, 80.0, 10.0, 50.0);
        assert!(a.voltage_limited, "{a:?}");
        assert_eq!(a.voltage_v, 50.0);
        let i_ss = (50.0 - M.back_emf(10.0)) / 0.5;
        let n = 100_000;
        let quad: f64 = (0..n)
            .map(|k| {
                let t = (k as f64 + 0.5) * h / n as f64;
                let i = i_ss + (i0 - i_ss) * (-t / 0.2f64).exp();
                0.5 * i * i * h / n as f64
            })
            .sum();
        assert!(
            (a.copper_loss_j - quad).abs() < 1e-6 * quad,
            "{} vs {quad}",
            a.copper_loss_j
        );
        // Held at the limit, the end current falls short of the target: 60 A steady, so
        // 60 − 110·e^{−1.5} = 35.46 A.
        let end = i_ss + (i0 - i_ss) * (-1.5f64).exp();
        assert!(
            (a.end_current_a - end).abs() < 1e-9 && (end - 35.456).abs() < 1e-3,
            "{end}"
        );
    }

    #[test]
    fn rejects_non_physical_parameters() {
        let mut m = M;
        m.armature_inductance_h = 0.0;
        let e = m.validate("s.toml", "motor").unwrap_err().to_string();
        assert!(
            e.contains("motor.armature_inductance_h") && e.contains("greater than 0"),
            "{e}"
        );
        m = M;
        m.torque_constant_nm_per_a = -1.0;
        assert!(m.validate("s.toml", "motor").is_err());
    }
}
