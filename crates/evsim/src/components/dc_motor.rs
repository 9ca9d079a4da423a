//! The paper's separately excited DC machine, equations (1)–(3):
//!
//! * `T_d = K_m · I_a` (1), torque from armature current;
//! * `V_d = K_m · ω` (2), back-EMF from shaft speed;
//! * `V_H = I_H · R_a + L_H · dI_H/dt + V_d` (3), the armature circuit, with `I_H = I_a`.
//!
//! In the paper's model the torque is prescribed, so the current and its derivative follow from
//! the cycle; the motor has no state of its own beyond what the cycle gives.

use serde::{Deserialize, Serialize};

use crate::error::{require_positive, Result};

/// Parameters of the DC machine.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DcMotor {
    /// Torque constant K_m, N·m/A (numerically equal to the back-EMF constant in V·s/rad).
    pub torque_constant_nm_per_a: f64,
    /// Armature resistance R_a, Ω.
    pub armature_resistance_ohm: f64,
    /// Armature inductance L_H, H.
    pub armature_inductance_h: f64,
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

    /// The decay factor `e^{−h/τ}` and the mean-weight `φ = (τ/h)(1 − e^{−h/τ})` of the armature
    /// circuit over a step of length `h`, with τ = L_H/R_a.
    #[inline]
    fn armature_weights(&self, h: f64) -> (f64, f64) {
        let x = h * self.armature_resistance_ohm / self.armature_inductance_h;
        let decay = (-x).exp();
        let phi = if x < 1e-6 {
            1.0 - 0.5 * x
        } else {
            -(-x).exp_m1() / x
        };
        (decay, phi)
    }

    /// The armature current over a step of length `h` at constant terminal voltage and speed,
    /// from `i0`: `i(t) = i_ss + (i0 − i_ss)·e^{−t/τ}`, `i_ss = (V − K_m·ω)/R_a`. Exact, for any
    /// step, however short τ is. Returns `(current at the end, mean current)`, A.
    pub fn armature_response(&self, i0: f64, voltage_v: f64, speed: f64, h: f64) -> (f64, f64) {
        let (decay, phi) = self.armature_weights(h);
        let i_ss = (voltage_v - self.back_emf(speed)) / self.armature_resistance_ohm;
        (i_ss + (i0 - i_ss) * decay, i_ss + (i0 - i_ss) * phi)
    }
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
