//! Typical gear ratio sets by gear count, for a car whose own ratios the list does not give:
//! each a production gearbox's published ratios. An imported car takes the set of its gear
//! count, scaled so that its top gear with the list's axle ratio turns the engine at the list's
//! N/V; only the set's spread and steps matter to a run (its engine speed in each gear is the
//! N/V times the speed times that gear's ratio over the top gear's).

/// A ratio set: gear count, ratios (first gear first), and the gearbox they are from.
pub struct RatioSet {
    /// The gear count.
    pub gears: usize,
    /// The ratios.
    pub ratios: &'static [f64],
    /// Where they are from.
    pub source: &'static str,
}

/// The sets.
pub const SETS: [RatioSet; 7] = [
    RatioSet {
        gears: 4,
        ratios: &[2.921, 1.568, 1.000, 0.705],
        source: "GM 4T65-E four-speed automatic (GM Powertrain specifications)",
    },
    RatioSet {
        gears: 5,
        ratios: &[3.520, 2.042, 1.400, 1.000, 0.716],
        source: "Aisin A750 five-speed automatic (Toyota specifications)",
    },
    RatioSet {
        gears: 6,
        ratios: &[4.584, 2.964, 1.912, 1.446, 1.000, 0.746],
        source: "GM 6T40 six-speed automatic (GM Powertrain specifications)",
    },
    RatioSet {
        gears: 7,
        ratios: &[4.377, 2.859, 1.921, 1.368, 1.000, 0.820, 0.728],
        source: "Mercedes-Benz 7G-Tronic (722.9) seven-speed automatic (Daimler specifications)",
    },
    RatioSet {
        gears: 8,
        ratios: &[4.714, 3.143, 2.106, 1.667, 1.285, 1.000, 0.839, 0.667],
        source: "ZF 8HP eight-speed automatic (ZF specifications)",
    },
    RatioSet {
        gears: 9,
        ratios: &[4.70, 2.84, 1.91, 1.38, 1.00, 0.81, 0.70, 0.58, 0.48],
        source: "ZF 9HP nine-speed automatic (ZF specifications)",
    },
    RatioSet {
        gears: 10,
        ratios: &[
            4.696, 2.985, 2.146, 1.769, 1.520, 1.275, 1.000, 0.854, 0.689, 0.636,
        ],
        source: "Ford-GM 10R80 ten-speed automatic (Ford specifications)",
    },
];

/// A CVT's ratio range where the car's own is not known: Jatco's CVT8 (JF016E), 2.631 to
/// 0.378 (Jatco specifications), scaled as a set is.
pub const CVT_RANGE: [f64; 2] = [2.631, 0.378];

/// The set of `gears` gears.
pub fn set(gears: usize) -> Option<&'static RatioSet> {
    SETS.iter().find(|s| s.gears == gears)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every set falls from first gear and has as many ratios as its count; spreads (first
    /// over top) between 4 and 10, as production gearboxes have.
    #[test]
    fn the_sets_are_gearboxes() {
        for s in &SETS {
            assert_eq!(s.ratios.len(), s.gears);
            assert!(s.ratios.windows(2).all(|w| w[1] < w[0]), "{}", s.source);
            let spread = s.ratios[0] / s.ratios[s.gears - 1];
            assert!((4.0..10.5).contains(&spread), "{} {spread}", s.source);
        }
        assert!(set(3).is_none() && set(8).is_some());
    }
}
