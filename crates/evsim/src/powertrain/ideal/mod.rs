//! A drive of fixed efficiency from an ideal store: what the car would use with a perfect
//! drive train. The chassis's final drive and brakes are as the vehicle file gives them; between
//! the store and the driven shaft one efficiency while driving and one while regenerating, no
//! envelope (any torque at any speed; the tyres' grip still binds) and a store with no losses
//! and no limits, of a given usable energy. The ledger's `drive_wh` is the drive's whole loss.

pub(crate) mod file;
mod run;

/// The ideal drive.
#[derive(Debug, Clone, PartialEq)]
pub struct Ideal {
    /// Store to driven shaft, while driving.
    pub efficiency: f64,
    /// Driven shaft to store, while regenerating.
    pub regen_efficiency: f64,
    /// The store's usable energy, J.
    pub capacity_j: f64,
    /// State of charge at the start.
    pub soc_initial: f64,
}

impl Ideal {
    /// The store's power into the drive for shaft power `shaft`: more than it while driving,
    /// less while regenerating, W.
    #[inline(always)]
    pub(crate) fn store_power(&self, shaft: f64) -> f64 {
        if shaft >= 0.0 {
            shaft / self.efficiency
        } else {
            shaft * self.regen_efficiency
        }
    }
}

#[cfg(test)]
mod tests;
