//! The paper's battery, equation (6): `V_L = I_L · R_A + E_B`, an internal voltage `E_B` behind a
//! resistance `R_A`. The sign is the paper's: `E_B(calculated) = V_L − I_L · R_A` is the internal
//! voltage that the terminal quantities imply, and the P-I controller drives it to `E_B`.

use crate::keys::schema::section;

use crate::error::{require_positive, Result};

section! {
    /// Parameters of the paper's battery (a paper scenario's `[battery]`).
    #[derive(Debug, Clone, Copy, PartialEq)]
    pub struct PaperBattery, defaults PaperBatteryDefaults {
        /// Internal voltage E_B, V (the paper's −200 V error at rest implies 200 V).
        pub internal_voltage_v: f64 => (required) ["V", "> 0", None, "E_B, eq. (6)", Set("200.0")];
        /// Internal resistance R_A, Ω.
        pub resistance_ohm: f64 => (required) ["Ω", "> 0", None, "R_A", Set("0.02")];
    }
}

impl PaperBattery {
    /// Checks the parameters; `prefix` (e.g. `battery`) names them in errors.
    pub fn validate(&self, origin: &str, prefix: &str) -> Result<()> {
        require_positive(
            origin,
            &format!("{prefix}.internal_voltage_v"),
            self.internal_voltage_v,
        )?;
        require_positive(
            origin,
            &format!("{prefix}.resistance_ohm"),
            self.resistance_ohm,
        )
    }

    /// The internal voltage implied by terminal voltage and current, eq. (6) solved for E_B, V.
    #[inline]
    pub fn implied_internal_voltage(&self, terminal_voltage_v: f64, current_a: f64) -> f64 {
        terminal_voltage_v - current_a * self.resistance_ohm
    }

    /// Power dissipated in R_A, W.
    #[inline]
    pub fn resistive_loss(&self, current_a: f64) -> f64 {
        current_a * current_a * self.resistance_ohm
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equation_six_by_hand() {
        let b = PaperBattery {
            internal_voltage_v: 200.0,
            resistance_ohm: 0.1,
        };
        // V_L = 210 V, I_L = 50 A: E_B(calc) = 210 − 5 = 205 V; loss 250 W.
        assert_eq!(b.implied_internal_voltage(210.0, 50.0), 205.0);
        assert_eq!(b.resistive_loss(50.0), 250.0);
        assert!(PaperBattery {
            resistance_ohm: 0.0,
            ..b
        }
        .validate("s", "battery")
        .is_err());
    }
}
