//! The operating quadrant of a machine, as in the paper's Figure 2.

/// Quadrant of the speed–torque plane: 1 forward motoring (ω > 0, T > 0), 2 reverse braking
/// (ω < 0, T > 0), 3 reverse motoring (both < 0), 4 forward braking (ω > 0, T < 0); 0 at rest with
/// no torque.
///
/// On the axes: at zero speed the torque's sign says which way the machine is starting
/// (T > 0 → 1, T < 0 → 3); at zero torque the speed's sign says which way it is coasting
/// (ω > 0 → 1, ω < 0 → 3).
#[inline]
pub fn quadrant(speed: f64, torque: f64) -> u8 {
    let forward = speed > 0.0 || (speed == 0.0 && torque > 0.0);
    let reverse = speed < 0.0 || (speed == 0.0 && torque < 0.0);
    match (forward, reverse) {
        (true, _) if torque >= 0.0 => 1,
        (true, _) => 4,
        (_, true) if torque <= 0.0 => 3,
        (_, true) => 2,
        _ => 0,
    }
}

#[cfg(test)]
mod tests {
    use super::quadrant;

    #[test]
    fn figure_two() {
        assert_eq!(quadrant(10.0, 5.0), 1);
        assert_eq!(quadrant(-10.0, 5.0), 2);
        assert_eq!(quadrant(-10.0, -5.0), 3);
        assert_eq!(quadrant(10.0, -5.0), 4);
        assert_eq!(quadrant(0.0, 0.0), 0);
        assert_eq!(quadrant(0.0, 5.0), 1);
        assert_eq!(quadrant(0.0, -5.0), 3);
        assert_eq!(quadrant(10.0, 0.0), 1);
        assert_eq!(quadrant(-10.0, 0.0), 3);
    }
}
