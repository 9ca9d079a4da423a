//! The vector lane types' operations against `f64`, lane by lane and to the bit.

macro_rules! lane_tests {
    ($name:ident, $proof:ident, $v:ident, $lanes:literal) => {
        mod $name {
            use crate::lane::{$proof, $v, Lane, Wide};
            const LANES: usize = $lanes;

            /// Whether lane `l` of `m` holds.
            fn holds(m: <$v as Lane>::Mask, l: usize) -> bool {
                <$v as Wide<LANES>>::mask_lane(m, l)
            }

            #[test]
            fn lanes_are_f64_lane_by_lane_to_the_bit() {
                let Some(t) = $proof::detect() else {
                    return;
                };
                let values = [1.5, -0.0, 0.0, f64::NAN, 3.0, f64::INFINITY, -2.0, 1e-300];
                for x0 in values {
                    for y0 in values {
                        // Lanes beyond the fourth repeat the first four, negated.
                        let sign = |l: usize| if l < 4 { 1.0 } else { -1.0 };
                        let xs: [f64; LANES] =
                            std::array::from_fn(|l| [x0, y0, -x0, 0.5][l % 4] * sign(l));
                        let ys: [f64; LANES] =
                            std::array::from_fn(|l| [y0, x0, 0.0, -y0][l % 4] * sign(l));
                        let (a, b) = (t.lanes(xs), t.lanes(ys));
                        for l in 0..LANES {
                            let (x, y) = (xs[l], ys[l]);
                            let bits = |v: $v| v.lane(l).to_bits();
                            assert_eq!(bits(a + b), (x + y).to_bits());
                            assert_eq!(bits(a - b), (x - y).to_bits());
                            assert_eq!(bits(a * b), (x * y).to_bits());
                            assert_eq!(bits(a / b), (x / y).to_bits());
                            assert_eq!(bits(2.0 * a - 1.0), (2.0 * x - 1.0).to_bits());
                            assert_eq!(bits(-a), (-x).to_bits());
                            assert_eq!(bits(a.abs()), x.abs().to_bits());
                            assert_eq!(bits(a.sqrt()), x.sqrt().to_bits());
                            assert_eq!(bits(a.trunc()), x.trunc().to_bits());
                            assert_eq!(bits((a * 3.7).trunc()), (x * 3.7).trunc().to_bits());
                            assert_eq!(holds(a.is_nan(), l), x.is_nan());
                            let small = (a.abs() * 7.0).trunc();
                            let want = (x.abs() * 7.0).trunc();
                            if want < 1e9 {
                                assert_eq!(small.to_indices()[l], want as usize);
                            }
                            assert_eq!(bits(a.max(b)), x.max(y).to_bits(), "max({x}, {y})");
                            assert_eq!(bits(a.lesser(b)), if y < x { y } else { x }.to_bits());
                            assert_eq!(bits(a.greater(b)), if y > x { y } else { x }.to_bits());
                            assert_eq!(holds(a.eq(b), l), x == y);
                            assert_eq!(holds(a.lt(b), l), x < y);
                            assert_eq!(holds(a.le(b), l), x <= y);
                            assert_eq!(holds(a.gt(b), l), x > y);
                            assert_eq!(holds(a.ge(b), l), x >= y);
                            assert_eq!(
                                holds(!a.lt(b), l),
                                x.partial_cmp(&y) != Some(std::cmp::Ordering::Less)
                            );
                            assert_eq!(holds(a.lt(b) | a.gt(b), l), (x < y) | (x > y));
                            assert_eq!(holds(a.le(b) & a.ge(b), l), (x <= y) & (x >= y));
                            let chosen = if x < y { x } else { y };
                            assert_eq!(bits(a.lt(b).select(a, b)), chosen.to_bits());
                        }
                    }
                }
                let m = t.mask(|l| l == 2);
                assert!(m.any() && holds(m, 2) && !holds(m, 1) && !holds(m, 3));
                assert!(!t.mask(|_| false).any() && !m.all() && t.mask(|_| true).all());
                assert_eq!(t.each(|l| l as f64).lane(LANES - 1), (LANES - 1) as f64);
            }

            #[test]
            fn pairs_put_each_lanes_pair_in_its_lane() {
                let Some(t) = $proof::detect() else {
                    return;
                };
                // Pairs from scattered places of one array, as a map's corners are read.
                let z: Vec<f64> = (0..64).map(|k| k as f64 * 1.5 - 7.0).collect();
                let at: [usize; LANES] = std::array::from_fn(|l| (l * 13 + 5) % 60);
                let pairs: [&[f64; 2]; LANES] =
                    std::array::from_fn(|l| z[at[l]..].first_chunk().unwrap());
                let (first, second) = t.pairs(pairs);
                for l in 0..LANES {
                    assert_eq!(first.lane(l).to_bits(), z[at[l]].to_bits(), "lane {l}");
                    assert_eq!(second.lane(l).to_bits(), z[at[l] + 1].to_bits(), "lane {l}");
                }
            }
        }
    };
}

#[cfg(target_arch = "x86_64")]
lane_tests!(avx2, Avx2, F64x4, 4);
#[cfg(target_arch = "x86_64")]
lane_tests!(avx512, Avx512, F64x8, 8);

/// `whole` is truncation towards zero with NaN as 0, in `f64` as in the vectors.
#[test]
fn whole_is_truncation_with_nan_as_zero() {
    use crate::lane::Lane;
    let mut x = 1e-3_f64;
    let mut values = vec![
        0.0,
        -0.0,
        0.5,
        -0.5,
        2.5,
        -2.5,
        4503599627370495.5,
        1e18,
        f64::NAN,
    ];
    while x < 1e18 {
        values.extend([x, -x, x + 0.5, -x - 0.5]);
        x *= 1.37;
    }
    for v in values {
        let want = if v.is_nan() { 0.0 } else { v.trunc() };
        // Equal as numbers: a zero's sign may differ (the index it stands for does not).
        assert_eq!(Lane::whole(v), want, "{v}");
    }
}
