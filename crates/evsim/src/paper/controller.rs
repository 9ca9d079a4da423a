//! The paper's ideal, lossless motor controller, equations (4) and (5): a DC-DC converter of
//! gain K between the battery (low side, `L`) and the motor (high side, `H`):
//! `V_H = K · V_L` (4) and `I_H = I_L / K` (5), so `V_L · I_L = V_H · I_H`.

/// The ideal controller has no parameters beyond its gain, which the P-I controller sets.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct IdealController;

impl IdealController {
    /// Battery-side voltage and current `(V_L, I_L)` for motor-side `(V_H, I_H)` at gain `k`.
    #[inline]
    pub fn low_side(k: f64, high_voltage_v: f64, high_current_a: f64) -> (f64, f64) {
        (high_voltage_v / k, high_current_a * k)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lossless_transfer() {
        let (v, i) = IdealController::low_side(2.5, 500.0, 40.0);
        assert_eq!((v, i), (200.0, 100.0));
        assert_eq!(v * i, 500.0 * 40.0);
    }
}
