//! The paper's P-I controller, equation (8), which sets the controller gain K from the battery
//! error: `K = K_P·B_err + K_I·∫B_err dt`, with the integral term starting at 0.1 and K kept at or
//! above `K_min` (0.1) so that `V_L = V_H/K` stays finite at standstill.
//!
//! Discretisation: the integral term `x` is advanced by the trapezoidal rule,
//! `x_n = x_{n−1} + ½·dt·K_I·(B⁺_{n−1} + B_n)`, where `B⁺_{n−1}` is the error just after the
//! previous step ended (it differs from `B_{n−1}` only where the motor voltage jumps, at a knot of
//! the torque table). Because `B_n` depends on `K_n`, the step is implicit; it is affine in `B_n`,
//! `K_n = (K_P + ½·dt·K_I)·B_n + x_{n−1} + ½·dt·K_I·B⁺_{n−1}`, and [`solve_gain`] solves it
//! exactly.
//!
//! Anti-windup is conditional integration: while K sits at `K_min` and the error pushes it
//! further down (B < 0), the integral is held.

use super::gain_loop::{solve_gain, LoopPoint, LoopSolution, Unbounded};
use crate::error::{require_finite, require_non_negative, require_positive, Result};
use crate::keys::schema::section;

section! {
    /// Parameters of the P-I gain controller (a paper scenario's `[controller]`, a DC motor's
    /// `[motor.gain_controller]`).
    #[derive(Debug, Clone, Copy, PartialEq)]
    pub struct PiGain, defaults PiGainDefaults {
        /// Proportional gain K_P, 1/V.
        pub kp_per_v: f64 => (required) ["1/V", "≥ 0", None, "K_P of the paper's eq. (8): the P-I loop of the converter gain K, proportional gain on the battery error", Set("0.002")];
        /// Integral gain K_I, 1/(V·s).
        pub ki_per_v_s: f64 => (required) ["1/(V·s)", "≥ 0", None, "K_I of eq. (8), the integral gain", Set("0.25")];
        /// Initial value of the integral term K_I·∫B_err (the paper's 0.1).
        pub integrator_initial: f64 => (default 0.1) ["", "finite", None, "the integral term at the start", Set("0.1")];
        /// Lower limit of K (the paper's 0.1).
        pub gain_min: f64 => (default 0.1) ["", "> 0", None, "the lowest gain K", Set("0.1")];
    }
}

/// State of the P-I gain controller.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PiGainState {
    /// The integral term `x = x₀ + K_I·∫B_err dt`.
    pub integral: f64,
}

impl PiGain {
    /// Checks the parameters; `prefix` (e.g. `controller`) names them in errors.
    pub fn validate(&self, origin: &str, prefix: &str) -> Result<()> {
        require_non_negative(origin, &format!("{prefix}.kp_per_v"), self.kp_per_v)?;
        require_non_negative(origin, &format!("{prefix}.ki_per_v_s"), self.ki_per_v_s)?;
        require_finite(
            origin,
            &format!("{prefix}.integrator_initial"),
            self.integrator_initial,
        )?;
        require_positive(origin, &format!("{prefix}.gain_min"), self.gain_min)
    }

    /// The state at the start of a run.
    pub fn initial_state(&self) -> PiGainState {
        PiGainState {
            integral: self.integrator_initial,
        }
    }

    /// The loop's solution with the integral held, as at an instant (t = 0, or just after a
    /// jump of the motor voltage).
    #[inline]
    pub fn solve_now(
        &self,
        state: &PiGainState,
        point: &LoopPoint,
    ) -> Result<LoopSolution, Unbounded> {
        solve_gain(point, self.kp_per_v, state.integral, self.gain_min)
    }

    /// Advances the controller over one step of length `dt` that ends at `point`; `error_start`
    /// is the battery error at the start of the step.
    #[inline]
    pub fn step(
        &self,
        state: &mut PiGainState,
        error_start: f64,
        point: &LoopPoint,
        dt: f64,
    ) -> Result<LoopSolution, Unbounded> {
        let half = 0.5 * dt * self.ki_per_v_s;
        let c = state.integral + half * error_start;
        let sol = solve_gain(point, self.kp_per_v + half, c, self.gain_min)?;
        if !sol.saturated || sol.battery_error_v > 0.0 {
            state.integral = c + half * sol.battery_error_v;
        }
        Ok(sol)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pi() -> PiGain {
        PiGain {
            kp_per_v: 0.0,
            ki_per_v_s: 0.5,
            integrator_initial: 0.1,
            gain_min: 0.1,
        }
    }

    #[test]
    fn integral_follows_the_trapezoid_rule_when_unsaturated() {
        // With K_P = 0 and I_H = 0: B(K) = V_H/K − E_B. Take V_H = 400, E_B = 200, x = 1:
        // the step solves K = 1 + ½·dt·K_I·(B⁺ + 400/K − 200) with dt = 0.1, K_I = 0.5, B⁺ = 0:
        // K = 1 + 0.025·(400/K − 200) → K² + 4K − 10 = 0 → K = −2 + √14.
        let p = LoopPoint {
            motor_voltage_v: 400.0,
            motor_current_a: 0.0,
            internal_voltage_v: 200.0,
            resistance_ohm: 0.1,
        };
        let mut s = PiGainState { integral: 1.0 };
        let sol = pi().step(&mut s, 0.0, &p, 0.1).unwrap();
        let k = -2.0 + 14f64.sqrt();
        assert!((sol.gain - k).abs() < 1e-12);
        assert!(
            (s.integral - k).abs() < 1e-12,
            "with K_P = 0 the gain is the integral"
        );
    }

    #[test]
    fn integral_is_held_while_saturated_low() {
        let p = LoopPoint {
            motor_voltage_v: 0.0,
            motor_current_a: 0.0,
            internal_voltage_v: 200.0,
            resistance_ohm: 0.1,
        };
        let mut s = pi().initial_state();
        for _ in 0..100 {
            let sol = pi().step(&mut s, -200.0, &p, 0.01).unwrap();
            assert!(sol.saturated && sol.gain == 0.1);
        }
        assert_eq!(s.integral, 0.1);
    }

    #[test]
    fn validation_names_the_key() {
        let e = PiGain {
            gain_min: 0.0,
            ..pi()
        }
        .validate("x.toml", "controller")
        .unwrap_err()
        .to_string();
        assert!(e.contains("controller.gain_min"), "{e}");
        assert!(PiGain {
            ki_per_v_s: f64::NAN,
            ..pi()
        }
        .validate("x", "c")
        .is_err());
    }
}
