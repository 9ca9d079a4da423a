//! The FTP-75's bags: its cold-start phase (bag 1, the first 505 s), its stabilised phase (bag
//! 2, to 1,369 s), a 10-minute soak parked with the key off, and its hot-start phase (bag 3, the
//! first 505 s again), weighted as the EPA weights them (40 CFR 600.113: 0.43 for the cold-start
//! UDDS of bags 1 and 2, 0.57 for the hot-start one of bags 3 and 2, each per mile).

use super::prepared::PreparedCycle;

/// The ends of bags 1 and 2, s from the start.
pub const BAG_ENDS_S: [f64; 2] = [505.0, 1369.0];

/// The soak between bags 2 and 3, parked with the key off, s.
pub const SOAK_S: f64 = 600.0;

/// The weights of the cold-start and the hot-start UDDS.
pub const WEIGHTS: [f64; 2] = [0.43, 0.57];

/// The indices of the steps after which bags 1 and 2 end, for the built-in `ftp75` (its steps
/// end there); `None` for any other cycle.
pub(crate) fn bag_ends(cycle: &PreparedCycle) -> Option<[usize; 2]> {
    if cycle.name != "ftp75" {
        return None;
    }
    let at = |t: f64| {
        cycle
            .steps
            .iter()
            .position(|s| s.t == cycle.t0 + t)
            .map(|k| k + 1)
    };
    Some([at(BAG_ENDS_S[0])?, at(BAG_ENDS_S[1])?])
}

/// The engine's temperature at the start of `cycle`: the FTP-75's soak where it is the
/// built-in `ftp75` (a cold-start test), `None` (warm) for any other cycle.
pub(crate) fn engine_soak_c(cycle: &PreparedCycle) -> Option<f64> {
    bag_ends(cycle).map(|_| crate::powertrain::conventional::warmup::FTP_SOAK_C)
}

/// The weighted energy per mile, from each bag's energy (J) and distance (m): `0.43·(E1 + E2)/
/// (d1 + d2) + 0.57·(E3 + E2)/(d3 + d2)`, Wh/mi.
pub(crate) fn weighted_wh_per_mi(bags: [(f64, f64); 3]) -> f64 {
    let per_mi = |(e1, d1): (f64, f64), (e2, d2): (f64, f64)| {
        (e1 + e2) / crate::results::ledger::J_PER_WH / ((d1 + d2) / 1000.0 / super::backward::MI_KM)
    };
    WEIGHTS[0] * per_mi(bags[0], bags[1]) + WEIGHTS[1] * per_mi(bags[2], bags[1])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_weighting_by_hand() {
        // Bags of 100, 200 and 80 Wh over 3.59, 4.11 and 3.59 miles (as metres).
        let m = |mi: f64| mi * 1609.344;
        let bags = [
            (100.0 * 3600.0, m(3.59)),
            (200.0 * 3600.0, m(4.11)),
            (80.0 * 3600.0, m(3.59)),
        ];
        let want = 0.43 * 300.0 / 7.70 + 0.57 * 280.0 / 7.70;
        assert!((weighted_wh_per_mi(bags) - want).abs() < 1e-12);
        let ftp = PreparedCycle::new(&crate::cycle::builtin("ftp75").unwrap());
        let [a, b] = bag_ends(&ftp).unwrap();
        assert_eq!((ftp.steps[a - 1].t, ftp.steps[b - 1].t), (505.0, 1369.0));
        let udds = PreparedCycle::new(&crate::cycle::builtin("udds").unwrap());
        assert_eq!(bag_ends(&udds), None);
    }
}
