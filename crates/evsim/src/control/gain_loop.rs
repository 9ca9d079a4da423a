//! The algebraic loop K → (4)–(6) → B_err → K, solved exactly.
//!
//! With the motor side fixed at an instant (`V_H`, `I_H`), a gain K gives
//! `V_L = V_H/K`, `I_L = K·I_H` and the battery error
//! `B_err(K) = E_B(calc) − E_B = V_H/K − K·I_H·R_A − E_B`.
//! The P-I output, discretised, is affine in the error: `K = g·B_err(K) + c`, where `g` and `c`
//! come from the controller's gains, its integrator and the step (see [`crate::control::pi_gain`]).
//! Multiplying `f(K) = K − g·B_err(K) − c = 0` by K gives the quadratic
//! `a·K² + b·K − g·V_H = 0`, `a = 1 + g·I_H·R_A`, `b = g·E_B − c`.
//!
//! Of its two roots, the one on which `K·f(K)` is increasing is the stable one: a larger K than it
//! makes the controller ask for a smaller one, and vice versa. It is
//! `K* = (−b + √D) / (2a)`, `D = b² + 4·a·g·V_H`, and whatever the signs it is the root with
//! `2aK* + b = √D ≥ 0`. For `V_H > 0` and `a > 0` it is the only positive root. When `K* < K_min`
//! (or there is no real root and the controller asks for less than `K_min` everywhere) the output
//! saturates at `K_min`.

/// The motor-side operating point and battery constants the loop sees at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoopPoint {
    /// Motor terminal voltage V_H, V.
    pub motor_voltage_v: f64,
    /// Motor current I_H, A.
    pub motor_current_a: f64,
    /// Battery internal voltage E_B, V.
    pub internal_voltage_v: f64,
    /// Battery resistance R_A, Ω.
    pub resistance_ohm: f64,
}

impl LoopPoint {
    /// Battery error at gain `k`: `V_H/K − K·I_H·R_A − E_B`, V.
    #[inline]
    pub fn battery_error(&self, k: f64) -> f64 {
        self.motor_voltage_v / k
            - k * self.motor_current_a * self.resistance_ohm
            - self.internal_voltage_v
    }
}

/// The loop's solution at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoopSolution {
    /// Gain K.
    pub gain: f64,
    /// Battery error B_err at that gain, V.
    pub battery_error_v: f64,
    /// True when the gain sits at its lower limit.
    pub saturated: bool,
}

/// The loop has no stable finite solution: the controller asks for an ever larger gain.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unbounded;

/// Solves `K = g·B_err(K) + c` for the stable root, saturating at `k_min`.
///
/// Returns [`Unbounded`] when `a = 1 + g·I_H·R_A ≤ 0` and no stable root exists (a regeneration
/// current so large that the proportional path alone outruns the battery resistance).
#[inline]
pub fn solve_gain(
    point: &LoopPoint,
    g: f64,
    c: f64,
    k_min: f64,
) -> Result<LoopSolution, Unbounded> {
    let a = 1.0 + g * point.motor_current_a * point.resistance_ohm;
    let b = g * point.internal_voltage_v - c;
    let gv = g * point.motor_voltage_v;
    let d = b * b + 4.0 * a * gv;
    let saturated = || LoopSolution {
        gain: k_min,
        battery_error_v: point.battery_error(k_min),
        saturated: true,
    };
    if d < 0.0 {
        // No real root: f keeps one sign. For a > 0 it is positive (the controller asks for less
        // than any K), so the output rests at K_min; for a ≤ 0 it asks for more than any K.
        return if a > 0.0 {
            Ok(saturated())
        } else {
            Err(Unbounded)
        };
    }
    // 1/(2a) and 1/g do not depend on c, so in a time-stepping loop (where c carries the
    // integrator from step to step) they are computed off the critical path.
    let inv_2a = 0.5 / a;
    let sq = d.sqrt();
    // K* = (−b + √D)/(2a) = 2gV_H/(b + √D): use the form without cancellation. For a = 0,
    // inv_2a is infinite and K* is not finite, which is handled below.
    let k = if b > 0.0 {
        2.0 * gv / (b + sq)
    } else {
        (sq - b) * inv_2a
    };
    if !k.is_finite() || (a <= 0.0 && k <= 0.0) {
        return if a > 0.0 {
            Ok(saturated())
        } else {
            Err(Unbounded)
        };
    }
    if k >= k_min {
        // At the root K = g·B_err + c, so B_err = (K − c)/g without a division on the critical
        // path; the rounding it adds, ε·K/g, is why small g takes the direct form.
        let battery_error_v = if g >= 1e-6 {
            (k - c) * (1.0 / g)
        } else {
            point.battery_error(k)
        };
        Ok(LoopSolution {
            gain: k,
            battery_error_v,
            saturated: false,
        })
    } else {
        Ok(saturated())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Independent reference: bisection on f(K) = K − g·B_err(K) − c over [k_min, 1e4], taking
    /// K_min when f(K_min) ≥ 0 (the controller asks for no more than K_min there).
    fn bisection(p: &LoopPoint, g: f64, c: f64, k_min: f64) -> f64 {
        let f = |k: f64| k - g * p.battery_error(k) - c;
        if f(k_min) >= 0.0 {
            return k_min;
        }
        let (mut lo, mut hi) = (k_min, 1.0e4);
        assert!(f(hi) > 0.0, "no bracket");
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if f(mid) > 0.0 {
                hi = mid
            } else {
                lo = mid
            }
        }
        0.5 * (lo + hi)
    }

    #[test]
    fn matches_bisection_over_a_grid_of_operating_points() {
        let mut checked = 0;
        for &vh in &[0.0, 0.5, 5.0, 19.0, 20.0, 21.0, 100.0, 350.0, 600.0] {
            for &ih in &[-300.0, -120.0, -10.0, 0.0, 10.0, 150.0, 400.0] {
                for &g in &[1e-4, 2e-3, 0.02, 0.2] {
                    for &c in &[0.0, 0.1, 0.5, 2.0, 3.5] {
                        for &ra in &[0.01, 0.1] {
                            let p = LoopPoint {
                                motor_voltage_v: vh,
                                motor_current_a: ih,
                                internal_voltage_v: 200.0,
                                resistance_ohm: ra,
                            };
                            if 1.0 + g * ih * ra <= 0.0 {
                                continue;
                            }
                            let s = solve_gain(&p, g, c, 0.1).unwrap();
                            let r = bisection(&p, g, c, 0.1);
                            assert!(
                                (s.gain - r).abs() <= 1e-9 * r.max(1.0),
                                "V_H={vh} I_H={ih} g={g} c={c}: {} vs {r}",
                                s.gain
                            );
                            assert!(
                                !s.saturated || r == 0.1,
                                "V_H={vh} I_H={ih} g={g} c={c}: saturated but bisection found {r}"
                            );
                            checked += 1;
                        }
                    }
                }
            }
        }
        assert!(checked > 2000);
    }

    #[test]
    fn standstill_rests_at_k_min_with_the_full_error() {
        // V_H = 0, I_H = 0: B_err = −E_B whatever K; the controller asks for c − g·E_B < K_min.
        let p = LoopPoint {
            motor_voltage_v: 0.0,
            motor_current_a: 0.0,
            internal_voltage_v: 200.0,
            resistance_ohm: 0.1,
        };
        let s = solve_gain(&p, 0.01, 0.1, 0.1).unwrap();
        assert_eq!(
            (s.gain, s.battery_error_v, s.saturated),
            (0.1, -200.0, true)
        );
    }

    #[test]
    fn solution_zeroes_the_error_when_the_integrator_already_holds_the_answer() {
        // If c equals the gain that makes B_err = 0, then K = c exactly: V_H = 400 V, I_H = 0
        // needs V_L = 200 V, K = 2.
        let p = LoopPoint {
            motor_voltage_v: 400.0,
            motor_current_a: 0.0,
            internal_voltage_v: 200.0,
            resistance_ohm: 0.1,
        };
        let s = solve_gain(&p, 0.05, 2.0, 0.1).unwrap();
        assert!((s.gain - 2.0).abs() < 1e-12 && s.battery_error_v.abs() < 1e-9);
    }

    #[test]
    fn strong_regeneration_takes_the_stable_root_or_reports_unbounded() {
        // a = 1 + g·I_H·R_A = 1 + 0.2·(−100)·0.1 = −1 < 0. With V_H = 300 V, c = 0.1:
        // b = 0.2·200 − 0.1 = 39.9, D = 39.9² − 4·0.2·300 = 1352.01, both roots positive; the stable
        // one is the smaller, K = 2·0.2·300/(39.9 + √1352.01) = 0.78264...
        let p = LoopPoint {
            motor_voltage_v: 300.0,
            motor_current_a: -100.0,
            internal_voltage_v: 200.0,
            resistance_ohm: 0.1,
        };
        let s = solve_gain(&p, 0.2, 0.1, 0.1).unwrap();
        let expected = 120.0 / (39.9 + 1352.01f64.sqrt());
        assert!((s.gain - expected).abs() < 1e-12, "{}", s.gain);
        assert!((s.gain - 0.2 * p.battery_error(s.gain) - 0.1).abs() < 1e-9);
        // V_H < 0 with a < 0: the only positive root is unstable, the controller runs away.
        let q = LoopPoint {
            motor_voltage_v: -50.0,
            ..p
        };
        assert_eq!(solve_gain(&q, 0.2, 5.0, 0.1), Err(Unbounded));
    }
}
