//! The driver of a forward-facing run: P-I on the speed error with feed-forward of the trace's
//! acceleration. Each step it asks for an end speed; the drive train delivers it or as much as
//! its limits allow, and the driver's integral holds while it cannot (anti-windup).
//!
//! Asking for an end speed is asking for a force: over a step of length h from speed v₀, the
//! force the vehicle needs to reach v₁ follows from the same step equation the backward run
//! uses, so the pedal position is that force over what the drive train can give (reported as
//! the accelerator and brake commands).

use crate::error::{require_non_negative, Result};
use crate::keys::schema::section;

section! {
    /// Driver gains (a drive scenario's `[driver]`).
    #[derive(Debug, Clone, Copy, PartialEq)]
    pub struct Driver, defaults DriverDefaults {
        /// Proportional gain on the speed error, 1/s (acceleration asked per m/s of error).
        pub kp_per_s: f64 => (default 2.0) ["1/s", "≥ 0", None, "the driver's gain on the speed error, (m/s²)/(m/s)", Set("2.0")];
        /// Integral gain, 1/s² (acceleration asked per metre of accumulated error).
        pub ki_per_s2: f64 => (default 0.2) ["1/s²", "≥ 0", None, "its integral gain, (m/s²)/m", Set("0.2")];
        /// How far ahead on the trace the feed-forward looks, s.
        pub look_ahead_s: f64 => (default 0.0) ["s", "≥ 0", None, "how far ahead on the trace the driver's feed-forward looks", Set("0.0")];
    }
}

impl Default for Driver {
    /// The documented gains.
    fn default() -> Self {
        Self {
            kp_per_s: DriverDefaults::kp_per_s(),
            ki_per_s2: DriverDefaults::ki_per_s2(),
            look_ahead_s: DriverDefaults::look_ahead_s(),
        }
    }
}

/// The driver's memory.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DriverState {
    /// ∫ (v_ref − v) dt, m.
    pub integral_m: f64,
}

impl Driver {
    /// Checks the gains; `prefix` names them in errors.
    pub fn validate(&self, origin: &str, prefix: &str) -> Result<()> {
        require_non_negative(origin, &format!("{prefix}.kp_per_s"), self.kp_per_s)?;
        require_non_negative(origin, &format!("{prefix}.ki_per_s2"), self.ki_per_s2)?;
        require_non_negative(origin, &format!("{prefix}.look_ahead_s"), self.look_ahead_s)
    }

    /// The end speed asked for over a step of length `h` from speed `v`, given the trace at the
    /// step's start and end (looked ahead by `look_ahead_s` where the caller does so). Where the
    /// trace is at rest at both ends the driver holds the brake and asks for nothing.
    #[inline]
    pub fn target(
        &self,
        state: &DriverState,
        v: f64,
        v_ref_start: f64,
        v_ref_end: f64,
        h: f64,
    ) -> f64 {
        if v_ref_start <= 0.0 && v_ref_end <= 0.0 {
            // A stop in the trace: the driver holds the brake.
            return 0.0;
        }
        let feed_forward = (v_ref_end - v_ref_start) / h;
        let error = v_ref_start - v;
        let accel = feed_forward + self.kp_per_s * error + self.ki_per_s2 * state.integral_m;
        (v + accel * h).max(0.0)
    }

    /// Advances the integral by the step's error, unless the drive train could not deliver
    /// what was asked (then it holds: anti-windup); clears it at a stop in the trace.
    #[inline]
    pub fn update(
        &self,
        state: &mut DriverState,
        error_m_per_s: f64,
        h: f64,
        delivered: bool,
        stopped: bool,
    ) {
        if stopped {
            // Held at a stop, there is nothing left to catch up.
            state.integral_m = 0.0;
        } else if delivered {
            state.integral_m += error_m_per_s * h;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn feed_forward_alone_follows_a_ramp_exactly() {
        // On the trace and no integral: asks exactly for the trace's next speed.
        let d = Driver::default();
        let s = DriverState::default();
        assert_eq!(d.target(&s, 10.0, 10.0, 11.5, 1.0), 11.5);
        // 1 m/s behind with kp = 2 /s over 0.1 s: 0.2 m/s more than the ramp.
        assert!((d.target(&s, 9.0, 10.0, 10.1, 0.1) - (9.0 + (1.0 + 2.0) * 0.1)).abs() < 1e-12);
        // Never asks for a negative speed.
        assert_eq!(d.target(&s, 0.5, 0.0, 0.0, 1.0), 0.0);
    }

    #[test]
    fn integral_holds_while_saturated() {
        let d = Driver::default();
        let mut s = DriverState::default();
        d.update(&mut s, 2.0, 0.5, true, false);
        assert_eq!(s.integral_m, 1.0);
        d.update(&mut s, 2.0, 0.5, false, false);
        assert_eq!(s.integral_m, 1.0);
        d.update(&mut s, 2.0, 0.5, true, true);
        assert_eq!(s.integral_m, 0.0);
    }
}
