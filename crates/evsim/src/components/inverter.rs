//! The inverter between the pack and the motor: an efficiency that is one number, or a table
//! over the motor's electrical power, losing a share of the power whichever way it flows.

use crate::lane::Lane;
use crate::table::Table1;

/// A vehicle's inverter, by value (a loop over steps then loads nothing through a reference):
/// one efficiency with its inverse, or a table over |power| (W).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Inverter<'a> {
    constant: Option<(f64, f64)>,
    map: &'a Table1,
}

impl<'a> Inverter<'a> {
    /// The inverter whose efficiency over |power| is `map`.
    pub(crate) fn new(map: &'a Table1) -> Self {
        Inverter {
            constant: (map.x().len() == 1).then(|| (map.y()[0], 1.0 / map.y()[0])),
            map,
        }
    }

    /// The efficiency and its inverse, when they are one value (no table to look up).
    pub(crate) fn constant(&self) -> Option<(f64, f64)> {
        self.constant
    }

    /// DC-side power for the motor's electrical power, W.
    #[inline(always)]
    pub(crate) fn dc_side(&self, electrical: f64) -> f64 {
        let (eta, inv) = self.constant.unwrap_or_else(|| {
            let eta = self.map.eval(electrical.abs());
            (eta, 1.0 / eta)
        });
        dc_side(electrical, eta, inv)
    }
}

/// The DC-side power for the motor's electrical power `electrical` through an inverter of
/// efficiency `eta` (`inv` is `1/eta`): more than it while motoring, less while regenerating, W.
#[inline(always)]
pub(crate) fn dc_side<L: Lane>(electrical: L, eta: L, inv: L) -> L {
    L::select(
        electrical.ge(electrical.like(0.0)),
        electrical * inv,
        electrical * eta,
    )
}
