//! Where a test that holds on one side of an interval stops holding: the search behind a step
//! at a limit (the highest end speed the drive train reaches, the most regeneration the battery
//! takes, the speed at which coasting balances road load).
//!
//! Each of those tests comes with a margin that is continuous where the figures are, at most 0
//! where the test holds and above 0 where it fails. The search steps by regula falsi whose
//! stale end has its margin scaled down (as Anderson and Björck scale it), which needs a handful
//! of evaluations where the margin is smooth; where the secant gives no step, or has not halved
//! the bracket in three, it halves the bracket instead, and each step keeps at least half the
//! tolerance from either end of it, so the bracket always shrinks. Which side a point lies on is
//! the test's own answer, never the margin's: the point returned passes the test.

/// A point's side of the boundary and its margin, with what the caller keeps of it.
pub(crate) struct Probe<T> {
    /// Whether the test holds at the point.
    pub holds: bool,
    /// The margin: at most 0 where the test holds, above 0 where it fails (a margin of the
    /// wrong sign is taken as 0 or the least positive number, by the test's answer).
    pub margin: f64,
    pub value: T,
}

/// At most this many evaluations. A margin that gives the secant nothing costs about four a
/// halving of the bracket, so this narrows any bracket by some 2⁵⁰; the drive train's margins,
/// smooth, take 5 to 9 in all.
const MAX_PROBES: usize = 200;

/// The last point at which `test` held, and what it gave there, once the bracket from `holds`
/// (where it holds, with its margin and value) to `fails` (where it fails, with its margin) is
/// at most `tol` wide. The ends may come in either order.
pub(crate) fn search<T>(
    holds: (f64, f64, T),
    fails: (f64, f64),
    tol: f64,
    mut test: impl FnMut(f64) -> Probe<T>,
) -> (f64, T) {
    let (mut a, mut ga, mut best) = (holds.0, holds.1.min(0.0), holds.2);
    let (mut b, mut gb) = (fails.0, fails.1.max(f64::MIN_POSITIVE));
    // Which end moved last (-1: the end that holds, 1: the one that fails), and the bracket's
    // widths over the last three steps.
    let mut last = 0;
    let mut widths = [f64::INFINITY; 3];
    for _ in 0..MAX_PROBES {
        let width = (b - a).abs();
        // Narrow enough, or not a number (then no step could narrow it).
        if width <= tol || width.is_nan() || tol.is_nan() {
            break;
        }
        // Within the bracket less half the tolerance at each end (`width > tol`: lo < hi).
        let (lo, hi) = (a.min(b) + 0.5 * tol, a.max(b) - 0.5 * tol);
        let secant = a - ga * (b - a) / (gb - ga);
        // A bisection where the secant gives no step, or where the bracket did not halve over
        // the last three steps.
        let stalled = width > 0.5 * widths[0];
        let x = if secant.is_finite() && !stalled {
            secant.clamp(lo, hi)
        } else {
            0.5 * (a + b)
        };
        widths = [widths[1], widths[2], width];
        let p = test(x);
        // Anderson and Björck's scaling of the end that stays, where the same end moves twice
        // running: by how much the moving end's margin fell, or by half.
        let scale = |new: f64, old: f64| {
            let m = 1.0 - new / old;
            if m > 0.0 {
                m
            } else {
                0.5
            }
        };
        if p.holds {
            let g = p.margin.min(0.0);
            if last == -1 {
                gb *= scale(g, ga);
            }
            (a, ga, best, last) = (x, g, p.value, -1);
        } else {
            let g = p.margin.max(f64::MIN_POSITIVE);
            if last == 1 {
                ga *= scale(g, gb);
            }
            (b, gb, last) = (x, g, 1);
        }
    }
    (a, best)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Searches for where `x·x ≤ c` stops holding on `[0, 2c]`, counting the evaluations.
    fn root(c: f64, tol: f64) -> (f64, usize) {
        let mut n = 0;
        let test = |x: f64| {
            n += 1;
            Probe {
                holds: x * x <= c,
                margin: x * x - c,
                value: x,
            }
        };
        let far = 2.0 * c.max(1.0);
        let (x, v) = search((0.0, -c, 0.0), (far, far * far - c), tol, test);
        assert_eq!(x, v);
        (x, n)
    }

    #[test]
    fn finds_a_square_root_in_few_steps_and_returns_a_point_where_the_test_holds() {
        for c in [2.0f64, 0.01, 1e6] {
            let tol = 1e-12 * c.sqrt();
            let (x, n) = root(c, tol);
            assert!(x * x <= c, "{c}: {x} does not pass");
            assert!((x - c.sqrt()).abs() <= tol, "{c}: {x} against {}", c.sqrt());
            // At most half what a bisection needs (41 to 51 here).
            let bisection = (2.0 * c.max(1.0) / tol).log2();
            assert!(n as f64 <= 0.5 * bisection, "{c}: {n} evaluations");
        }
    }

    #[test]
    fn a_margin_that_jumps_or_lies_still_narrows_to_the_tolerance() {
        // The test fails beyond 0.3; the margin is a step, all but 0 where the test holds and
        // huge where it fails (with the wrong sign just below the boundary). Each secant then
        // lands next to the end that holds, and the bisections take over.
        let mut n = 0;
        let test = |x: f64| {
            n += 1;
            Probe {
                holds: x <= 0.3,
                margin: if x < 0.29 { -1e-12 } else { 1e12 },
                value: (),
            }
        };
        let (x, ()) = search((0.0, -1e-12, ()), (1.0, 1e12), 1e-9, test);
        assert!(x <= 0.3 && 0.3 - x <= 1e-9, "{x}");
        // About four evaluations a halving: 113 here.
        assert!(n <= MAX_PROBES, "{n}");
        // The ends in the other order: the test holds above the boundary.
        let test = |x: f64| Probe {
            holds: x >= -0.75,
            margin: -0.75 - x,
            value: x,
        };
        let (x, v) = search((0.0, -0.75, 0.0), (-4.0, 3.25), 1e-12, test);
        assert!(x >= -0.75 && x + 0.75 <= 1e-12 && x == v, "{x}");
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(400))]

        /// A boundary anywhere in a bracket of any width, with the test holding on either side
        /// of it and a margin that rises through it as `(x − root)·(1 + bend·(x − root)²)` (or a
        /// kinked one where `bend` is negative): the point returned passes the test and lies
        /// within the tolerance of the boundary, in at most the probes allowed.
        #[test]
        fn any_monotone_margin_gives_a_point_that_passes_within_the_tolerance(
            lo in -1e3f64..1e3,
            width in 1e-6f64..1e4,
            at in 0.0f64..1.0,
            bend in -2.0f64..50.0,
            holds_below in proptest::bool::ANY,
        ) {
            let root = lo + at * width;
            // (Never below a few units in the last place, which no bracket narrows past.)
            let tol = 1e-9 * width + 1e-14 * (lo.abs() + width);
            let shape = |d: f64| if bend >= 0.0 {
                d * (1.0 + bend * d * d / (width * width))
            } else if d > 0.0 {
                // A kink: steeper past the boundary.
                -bend * 5.0 * d
            } else {
                d
            };
            // The margin rises away from where the test holds.
            let margin = |x: f64| if holds_below { shape(x - root) } else { shape(root - x) };
            let passes = |x: f64| if holds_below { x <= root } else { x >= root };
            let (a, b) = if holds_below { (lo, lo + width) } else { (lo + width, lo) };
            proptest::prop_assume!(passes(a) && !passes(b));
            let mut n = 0;
            let (x, v) = search((a, margin(a), a), (b, margin(b)), tol, |x| {
                n += 1;
                Probe { holds: passes(x), margin: margin(x), value: x }
            });
            proptest::prop_assert_eq!(x, v);
            proptest::prop_assert!(passes(x), "{} does not pass", x);
            proptest::prop_assert!((x - root).abs() <= tol, "{} against {} ({} probes)", x, root, n);
            proptest::prop_assert!(n <= MAX_PROBES);
        }
    }

    #[test]
    fn a_bracket_already_narrow_returns_the_end_that_holds() {
        let test = |_| -> Probe<u8> { panic!("nothing to evaluate") };
        assert_eq!(
            search((1.0, -1.0, 7u8), (1.0 + 1e-12, 1.0), 1e-9, test),
            (1.0, 7)
        );
    }
}
