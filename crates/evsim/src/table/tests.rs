//! Look-ups by hand, hinted against searched, and the errors of bad tables.

use super::*;

#[test]
fn one_dimensional_by_hand() {
    let t = Table1::new(
        "t",
        "soc",
        "ocv_v",
        vec![0.0, 0.5, 1.0],
        vec![300.0, 350.0, 400.0],
    )
    .unwrap();
    assert_eq!(t.eval(0.25), 325.0);
    assert_eq!(t.eval(-1.0), 300.0);
    assert_eq!(t.eval(2.0), 400.0);
    assert!((t.mean(0.0, 1.0) - 350.0).abs() < 1e-12);
    // Mean over [0.25, 0.75]: the function is linear, so the midpoint value.
    assert!((t.mean(0.25, 0.75) - 350.0).abs() < 1e-12);
    assert_eq!(Table1::constant(2.0).eval(9.0), 2.0);
}

#[test]
fn mean_of_a_kinked_table_by_hand_and_as_trapezoids() {
    // y = 0 to 1 over [0, 1], then flat at 1 up to 3: the mean over [0.5, 2.5] is
    // (0.5·(0.5 + 1)/2 + 1.5·1) / 2 = 0.9375.
    let t = Table1::new("t", "x", "y", vec![0.0, 1.0, 3.0], vec![0.0, 1.0, 1.0]).unwrap();
    assert!((t.mean(0.5, 2.5) - 0.9375).abs() < 1e-15);
    // Beyond the ends the table is flat: over [-1, 0] it is 0, over [3, 5] it is 1.
    assert_eq!(t.mean(-1.0, 0.0), 0.0);
    assert_eq!(t.mean(3.0, 5.0), 1.0);
    // To the bit, the trapezoids through every breakpoint inside the interval, summed in order,
    // on even and uneven axes.
    let even = Table1::new(
        "t",
        "x",
        "y",
        vec![0.0, 0.1, 0.2, 0.3],
        vec![3.0, 3.3, 3.35, 4.1],
    );
    let uneven = Table1::new(
        "t",
        "x",
        "y",
        vec![0.0, 0.07, 0.5, 0.9, 1.0],
        vec![2.9, 3.4, 3.7, 4.0, 4.2],
    );
    for t in [even.unwrap(), uneven.unwrap()] {
        for (a, b) in [
            (0.0, 1.0),
            (0.05, 0.95),
            (0.1, 0.2),
            (0.13, 0.14),
            (-0.5, 0.61),
        ] {
            let mut pts = vec![a];
            pts.extend(t.x().iter().copied().filter(|&p| p > a && p < b));
            pts.push(b);
            let area: f64 = pts
                .windows(2)
                .map(|w| 0.5 * (t.eval(w[0]) + t.eval(w[1])) * (w[1] - w[0]))
                .sum();
            assert_eq!(
                t.mean(a, b).to_bits(),
                (area / (b - a)).to_bits(),
                "[{a}, {b}]"
            );
        }
    }
}

#[test]
fn bilinear_by_hand() {
    // z = x + 10·y on a 2×2 grid is reproduced exactly by bilinear interpolation.
    let t = Table2::new(
        "t",
        ["x", "y", "z"],
        vec![0.0, 2.0],
        vec![0.0, 1.0],
        &[vec![0.0, 10.0], vec![2.0, 12.0]],
    )
    .unwrap();
    assert!((t.eval(0.5, 0.25) - 3.0).abs() < 1e-12);
    assert_eq!(t.eval(5.0, 5.0), 12.0);
    // z = x·y is bilinear too: at (1, 0.5) it is 0.5·(corner mix) = 1·0.5.
    let p = Table2::new(
        "t",
        ["x", "y", "z"],
        vec![0.0, 2.0],
        vec![0.0, 1.0],
        &[vec![0.0, 0.0], vec![0.0, 2.0]],
    )
    .unwrap();
    assert!((p.eval(1.0, 0.5) - 0.5).abs() < 1e-12);
}

#[test]
fn the_last_interval_gives_the_searchs_value_to_the_bit() {
    // A hinted look-up on an uneven axis tries the interval of last time; the search (a
    // hint that names no interval) finds it on the axis. Both must give the same bits, at
    // the breakpoints and the edges too.
    let xs = vec![0.0, 0.05, 0.1, 0.2, 0.3, 0.5, 0.7, 0.9, 1.0];
    let ys = vec![3.0, 3.3, 3.42, 3.52, 3.6, 3.72, 3.88, 4.06, 4.18];
    let t = Table1::new("t", "x", "y", xs, ys).unwrap();
    let mut hint = 0;
    for k in 0..=10_000 {
        let v = k as f64 / 9_999.0 - 1e-4;
        let hinted = t.eval_hinted(v, &mut hint);
        // Tried where the hint says, and found there.
        let again = t.eval_hinted(v, &mut hint.clone());
        let mut nowhere = usize::MAX;
        let searched = t.eval_hinted(v, &mut nowhere);
        assert_eq!(hinted.to_bits(), searched.to_bits(), "{v}");
        assert_eq!(again.to_bits(), searched.to_bits(), "{v}");
    }
}

#[test]
fn hinted_and_even_look_ups_agree_with_the_search() {
    // Uneven axis (hint path) and even axis (multiplication path), against a direct formula.
    let xs = vec![0.0, 0.1, 0.3, 0.35, 0.8, 1.0];
    let ys: Vec<f64> = xs.iter().map(|x| 3.0 * x + 1.0).collect();
    let uneven = Table1::new("t", "x", "y", xs, ys).unwrap();
    let even = Table1::new(
        "t",
        "x",
        "y",
        vec![0.0, 0.25, 0.5, 0.75, 1.0],
        vec![1.0, 1.75, 2.5, 3.25, 4.0],
    )
    .unwrap();
    let mut hint = 0;
    for k in 0..=1000 {
        // Sweep back and forth so the hint is tried, missed and searched.
        let v = if k % 7 == 0 {
            1.0 - k as f64 / 1000.0
        } else {
            k as f64 / 1000.0
        };
        assert!(
            (uneven.eval_hinted(v, &mut hint) - (3.0 * v + 1.0)).abs() < 1e-12,
            "{v}"
        );
        assert!((even.eval(v) - (3.0 * v + 1.0)).abs() < 1e-12, "{v}");
    }
}

#[test]
fn rejects_bad_tables_naming_the_key() {
    let e = Table1::new(
        "v.toml",
        "battery.ocv_soc",
        "battery.ocv_v",
        vec![0.0, 0.5, 0.4],
        vec![1.0; 3],
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("battery.ocv_soc") && e.contains("not increasing"),
        "{e}"
    );
    let e = Table1::new("v.toml", "a", "b", vec![], vec![])
        .unwrap_err()
        .to_string();
    assert!(e.contains("empty"), "{e}");
    let e = Table2::new(
        "v.toml",
        ["s", "t", "motor.efficiency"],
        vec![0.0, 1.0],
        vec![0.0],
        &[vec![1.0], vec![1.0, 2.0]],
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("motor.efficiency") && e.contains("row 2"), "{e}");
}

/// The scalar look-up's interval on an even axis, worked out in integers, is `locate_even`'s
/// (which the lanes take), to the bit: inside, at and beyond both ends, and for NaN.
#[test]
fn the_scalar_even_look_up_is_locate_even() {
    for (lo, hi, n) in [
        (0.0, 100.0, 25),
        (-3.0, 7.5, 8),
        (10.0, 10.5, 2),
        (0.0, 1e4, 101),
    ] {
        let x: Vec<f64> = (0..n)
            .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
            .collect();
        let axis = Axis::new(x);
        let inv = axis.inv_step.expect("an even axis");
        let mut values: Vec<f64> = (0..=4000)
            .map(|k| lo - 0.1 * (hi - lo) + 1.2 * (hi - lo) * k as f64 / 4000.0)
            .collect();
        values.extend([lo, hi, f64::NAN, f64::INFINITY, f64::NEG_INFINITY]);
        values.extend(axis.x.iter().flat_map(|&b| [b, b.next_up(), b.next_down()]));
        for v in values {
            let (i, f) = axis.locate(v, &mut 0);
            let (gi, gf) = locate_even(lo, hi, inv, axis.last as f64, v);
            assert_eq!(
                (i as f64, f.to_bits()),
                (gi, gf.to_bits()),
                "{v} on {lo}..{hi}"
            );
        }
    }
}
