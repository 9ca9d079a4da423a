//! A [`Table1`] (the OCV, R0) looked up in every lane at once.
//!
//! On an uneven axis (the OCV's, most often) each lane keeps the interval its last look-up used,
//! and while every lane's value stays in its interval, the value is `y₀ + (v − x₀)·slope` for
//! all lanes in one go; a lane that leaves its interval sends every lane through
//! [`Table1::eval_hinted`] for that look-up. Tables of one value are that value; others go
//! lane by lane. The figures and the hints are those of `eval_hinted` alone, to the bit.

use crate::lane::{Mask, Wide};
use crate::table::{segment_value, Table1};

/// A table in every lane. (One lives on the stack for each run of steps: its size is no
/// matter.)
#[allow(clippy::large_enum_variant)]
pub(super) enum Lookup<'a, L, const N: usize> {
    /// One value everywhere, in every lane.
    Constant(L),
    /// Uneven axes in every lane.
    Segments(Segments<'a, L, N>),
    /// Lane by lane.
    Alone([&'a Table1; N]),
}

impl<'a, L: Wide<N>, const N: usize> Lookup<'a, L, N> {
    pub(super) fn new(p: L::Proof, tables: [&'a Table1; N], hints: &[usize; N]) -> Self {
        if let Some(y) = tables
            .iter()
            .map(|t| t.constant_value())
            .collect::<Option<Vec<_>>>()
        {
            return Lookup::Constant(L::each(p, |l| y[l]));
        }
        match Segments::new(p, tables, hints) {
            Some(s) => Lookup::Segments(s),
            None => Lookup::Alone(tables),
        }
    }

    /// The lanes' values where each lane's table holds one value everywhere.
    pub(super) fn constant(&self) -> Option<L> {
        match self {
            Lookup::Constant(y) => Some(*y),
            _ => None,
        }
    }

    /// Each lane's value at `v`, as `eval_hinted(v, hint)` gives it (and leaves the hint).
    #[inline(always)]
    pub(super) fn eval(&mut self, v: L, hints: &mut [usize; N]) -> L {
        match self {
            Lookup::Constant(y) => *y,
            Lookup::Segments(s) => s.eval(v, hints),
            Lookup::Alone(tables) => {
                let (p, v) = (v.proof(), v.to_array());
                L::from_array(
                    p,
                    std::array::from_fn(|l| tables[l].eval_hinted(v[l], &mut hints[l])),
                )
            }
        }
    }

    /// Each lane's straight piece of its table at `v`, as `Table1::piece(v, hint)` gives it:
    /// its ends and slope, the ends NaN where there is none.
    #[inline(always)]
    pub(super) fn piece(&self, v: L, hints: &[usize; N]) -> [L; 3] {
        let p = v.proof();
        match self {
            Lookup::Constant(_) => [
                L::splat(p, f64::NEG_INFINITY),
                L::splat(p, f64::INFINITY),
                L::splat(p, 0.0),
            ],
            Lookup::Segments(s) => [s.x0, s.x1, s.slope],
            Lookup::Alone(tables) => {
                let v = v.to_array();
                let piece: [_; N] = std::array::from_fn(|l| {
                    tables[l]
                        .piece(v[l], hints[l])
                        .unwrap_or((f64::NAN, f64::NAN, f64::NAN))
                });
                [
                    L::each(p, |l| piece[l].0),
                    L::each(p, |l| piece[l].1),
                    L::each(p, |l| piece[l].2),
                ]
            }
        }
    }
}

/// Each lane's table and the interval its hint names.
pub(super) struct Segments<'a, L, const N: usize> {
    tables: [&'a Table1; N],
    x0: L,
    x1: L,
    y0: L,
    slope: L,
}

impl<'a, L: Wide<N>, const N: usize> Segments<'a, L, N> {
    /// The look-up of `tables` from `hints`; `None` where a table has no intervals of its own
    /// (one value, or an evenly spaced axis), which the caller looks up lane by lane.
    pub(super) fn new(p: L::Proof, tables: [&'a Table1; N], hints: &[usize; N]) -> Option<Self> {
        if tables.iter().any(|t| t.segment(0).is_none()) {
            return None;
        }
        let mut segments = Segments {
            tables,
            x0: L::splat(p, 0.0),
            x1: L::splat(p, 0.0),
            y0: L::splat(p, 0.0),
            slope: L::splat(p, 0.0),
        };
        segments.refill(p, hints);
        Some(segments)
    }

    /// Each lane's value at `v`, as `eval_hinted(v, hint)` gives it (and leaves the hint).
    #[inline(always)]
    pub(super) fn eval(&mut self, v: L, hints: &mut [usize; N]) -> L {
        let inside = self.x0.le(v) & v.lt(self.x1);
        if inside.all() {
            return segment_value(self.x0, self.y0, self.slope, v);
        }
        let p = v.proof();
        let value = L::from_array(p, self.eval_alone(v.to_array(), hints));
        self.refill(p, hints);
        value
    }

    /// Each lane's value through `eval_hinted`.
    #[cold]
    #[inline(never)]
    fn eval_alone(&self, v: [f64; N], hints: &mut [usize; N]) -> [f64; N] {
        std::array::from_fn(|l| self.tables[l].eval_hinted(v[l], &mut hints[l]))
    }

    /// Takes up the intervals that `hints` name. Where a hint names none, the lane's interval
    /// is empty (its ends NaN), so its next look-up goes through `eval_hinted`.
    fn refill(&mut self, p: L::Proof, hints: &[usize; N]) {
        let s = std::array::from_fn::<_, N, _>(|l| {
            self.tables[l].segment(hints[l]).unwrap_or([f64::NAN; 4])
        });
        self.x0 = L::each(p, |l| s[l][0]);
        self.x1 = L::each(p, |l| s[l][1]);
        self.y0 = L::each(p, |l| s[l][2]);
        self.slope = L::each(p, |l| s[l][3]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each lane's look-ups, walked through values that stay in an interval, cross breakpoints
    /// both ways, jump, leave the table at both ends and are NaN, give the bits and the hints of
    /// `eval_hinted` in that lane alone.
    #[test]
    fn lookups_in_every_lane_are_each_lanes_alone() {
        #[cfg(target_arch = "x86_64")]
        {
            use crate::lane::{Avx2, Avx512, F64x4, F64x8};
            if let Some(p) = Avx2::detect() {
                walk::<F64x4, 4>(p);
            }
            if let Some(p) = Avx512::detect() {
                walk::<F64x8, 8>(p);
            }
        }
        walk::<f64, 1>(());
    }

    fn walk<L: Wide<N>, const N: usize>(p: L::Proof) {
        let table = |x: &[f64], y: &[f64]| Table1::new("t", "x", "y", x.to_vec(), y.to_vec());
        let uneven = table(
            &[0.0, 0.1, 0.25, 0.6, 0.9, 1.0],
            &[3.0, 3.4, 3.6, 3.75, 4.0, 4.2],
        );
        let other = table(&[0.0, 0.5, 0.55, 1.0], &[300.0, 350.0, 351.0, 400.0]);
        let even = table(&[0.0, 0.5, 1.0], &[1.0, 2.0, 4.0]);
        let constant = Table1::constant(0.05);
        let (uneven, other, even) = (uneven.unwrap(), other.unwrap(), even.unwrap());
        let walk: Vec<f64> = (0..400)
            .map(|k| 1.05 - 0.0031 * k as f64)
            .chain([
                0.3,
                0.3,
                0.95,
                -0.2,
                0.05,
                0.05,
                f64::NAN,
                0.5,
                0.55,
                0.5499,
                2.0,
            ])
            // Up to breakpoints exactly, from the interval below.
            .chain([0.2, 0.25, 0.5, 0.6, 0.52, 0.55, 0.05, 0.1, 0.95, 1.0])
            .collect();
        // Four lanes' tables, repeated across wider lanes.
        let groups: [[&Table1; 4]; 4] = [
            [&uneven, &other, &uneven, &other],
            [&uneven, &uneven, &even, &other],
            [&constant; 4],
            [&constant, &uneven, &constant, &other],
        ];
        for group in groups {
            let tables: [&Table1; N] = std::array::from_fn(|l| group[l % 4]);
            let mut hints = [0; N];
            let mut alone = [0; N];
            let mut lookup = Lookup::<L, N>::new(p, tables, &hints);
            for k in 0..walk.len() {
                // The lanes go through the walk at different places.
                let v = std::array::from_fn(|l| walk[(k + 37 * l) % walk.len()]);
                let got = lookup.eval(L::from_array(p, v), &mut hints).to_array();
                for l in 0..N {
                    let want = tables[l].eval_hinted(v[l], &mut alone[l]);
                    assert_eq!(got[l].to_bits(), want.to_bits(), "lane {l} at {}", v[l]);
                }
                assert_eq!(hints, alone);
            }
        }
    }
}
