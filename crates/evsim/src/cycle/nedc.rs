//! The New European Driving Cycle, generated from its definition in UN ECE R83 (Annex 4a):
//! four elementary urban cycles (ECE-15, 195 s each) and one extra-urban cycle (EUDC, 400 s),
//! 1180 s in all, sampled at 1 Hz.

use super::SpeedCycle;

/// One row of the definition: its length in seconds and the speed at its end in km/h. Speed
/// changes linearly within a row; an idle or a cruise ends at the speed it starts with.
type Row = (u32, f64);

/// The elementary urban cycle (ECE-15): 195 s.
const ECE15: [Row; 25] = [
    (11, 0.0),
    (4, 15.0),
    (8, 15.0),
    (2, 10.0),
    (3, 0.0),
    (21, 0.0),
    (5, 15.0),
    (2, 15.0),
    (5, 32.0),
    (24, 32.0),
    (8, 10.0),
    (3, 0.0),
    (21, 0.0),
    (5, 15.0),
    (2, 15.0),
    (9, 35.0),
    (2, 35.0),
    (8, 50.0),
    (12, 50.0),
    (8, 35.0),
    (13, 35.0),
    (2, 32.0),
    (7, 10.0),
    (3, 0.0),
    (7, 0.0),
];

/// The extra-urban driving cycle (EUDC): 400 s.
const EUDC: [Row; 21] = [
    (20, 0.0),
    (5, 15.0),
    (2, 15.0),
    (9, 35.0),
    (2, 35.0),
    (8, 50.0),
    (2, 50.0),
    (13, 70.0),
    (50, 70.0),
    (8, 50.0),
    (69, 50.0),
    (13, 70.0),
    (50, 70.0),
    (35, 100.0),
    (30, 100.0),
    (20, 120.0),
    (10, 120.0),
    (16, 80.0),
    (8, 50.0),
    (10, 0.0),
    (20, 0.0),
];

/// The NEDC at 1 Hz: 1181 points from t = 0 to 1180 s, at rest at both ends.
pub(crate) fn nedc() -> Option<SpeedCycle> {
    build("nedc", &[&ECE15, &ECE15, &ECE15, &ECE15, &EUDC])
}

/// One ECE-15 at 1 Hz (196 points, 195 s).
#[cfg(test)]
fn ece15() -> Option<SpeedCycle> {
    build("ece15", &[&ECE15])
}

/// The EUDC at 1 Hz (401 points, 400 s).
#[cfg(test)]
fn eudc() -> Option<SpeedCycle> {
    build("eudc", &[&EUDC])
}

/// Samples the rows end to end at 1 Hz, starting at rest at t = 0.
fn build(name: &str, parts: &[&[Row]]) -> Option<SpeedCycle> {
    let (mut time, mut speed_kmh) = (vec![0.0], vec![0.0]);
    for &(seconds, end) in parts.iter().flat_map(|rows| rows.iter()) {
        let start = speed_kmh.last().copied().unwrap_or(0.0);
        let t0 = time.last().copied().unwrap_or(0.0);
        for k in 1..=seconds {
            time.push(t0 + f64::from(k));
            speed_kmh.push(start + (end - start) * f64::from(k) / f64::from(seconds));
        }
    }
    let speed_mps = speed_kmh.iter().map(|v| v / 3.6).collect();
    let origin = format!("<built-in {name}>");
    SpeedCycle::new(name, &origin, 0, time, speed_mps, Vec::new()).ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Distance in km/h·s (∫v dt with v in km/h), so hand sums stay exact.
    fn kmh_s(c: &SpeedCycle) -> f64 {
        c.stats().distance_m * 3.6
    }

    #[test]
    fn parts_have_their_defined_lengths() {
        let (e, u, n) = (ece15().unwrap(), eudc().unwrap(), nedc().unwrap());
        assert_eq!((e.duration_s(), e.len()), (195.0, 196));
        assert_eq!((u.duration_s(), u.len()), (400.0, 401));
        assert_eq!((n.duration_s(), n.len()), (1180.0, 1181));
    }

    #[test]
    fn distances_match_hand_sums() {
        // ECE-15, row by row (mean speed × seconds, km/h·s): 30 + 120 + 25 + 15 + 37.5 + 30
        // + 117.5 + 768 + 168 + 15 + 37.5 + 30 + 225 + 70 + 340 + 600 + 340 + 455 + 67 + 147
        // + 15 = 3652.5 km/h·s = 1014.583 m.
        assert!((kmh_s(&ece15().unwrap()) - 3652.5).abs() < 1e-9);
        // EUDC: 37.5 + 30 + 225 + 70 + 340 + 100 + 780 + 3500 + 480 + 3450 + 780 + 3500 + 2975
        // + 3000 + 2200 + 1200 + 1600 + 520 + 250 = 25037.5 km/h·s = 6954.861 m.
        assert!((kmh_s(&eudc().unwrap()) - 25037.5).abs() < 1e-9);
        assert!((kmh_s(&nedc().unwrap()) - (4.0 * 3652.5 + 25037.5)).abs() < 1e-8);
    }

    #[test]
    fn samples_follow_the_rows() {
        let n = nedc().unwrap();
        let kmh = |t: usize| n.speed_mps()[t] * 3.6;
        // Idle 11 s, then 0 → 15 km/h in 4 s: 3.75 km/h at t = 12, 15 at t = 15.
        assert_eq!(kmh(11), 0.0);
        assert!((kmh(12) - 3.75).abs() < 1e-12 && (kmh(15) - 15.0).abs() < 1e-12);
        // The EUDC starts at 4 × 195 = 780 s; its rows end at 20, 25, 27, 36, 38, 46, 48, 61,
        // 111, 119, 188, 201, 251, 286, 316, 336 and 346 s, so 120 km/h holds over 1116..1126.
        assert!((kmh(1116) - 120.0).abs() < 1e-12 && (kmh(1126) - 120.0).abs() < 1e-12);
        assert!(kmh(1115) < 120.0 && kmh(1127) < 120.0);
        assert_eq!((kmh(1160), kmh(1180)), (0.0, 0.0));
    }
}
