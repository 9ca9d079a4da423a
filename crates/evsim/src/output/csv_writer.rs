//! Time series as CSV: a header of unit-named columns, one row per recorded instant.

use std::io::Write;

/// Writes named columns of equal length as CSV.
pub fn write_columns_csv<W: Write>(columns: &[(&str, &[f64])], mut out: W) -> std::io::Result<()> {
    let header: Vec<&str> = columns.iter().map(|c| c.0).collect();
    writeln!(out, "{}", header.join(","))?;
    let rows = columns.iter().map(|c| c.1.len()).min().unwrap_or(0);
    let mut line = String::with_capacity(256);
    for i in 0..rows {
        line.clear();
        for (k, (_, values)) in columns.iter().enumerate() {
            use std::fmt::Write as _;
            if k > 0 {
                line.push(',');
            }
            let _ = write!(line, "{}", values[i]);
        }
        line.push('\n');
        out.write_all(line.as_bytes())?;
    }
    out.flush()
}

/// Appends the shortest digits that read back as `v` exactly, in the notation of `{v:?}`: no
/// exponent from 10⁻⁴ to 10¹⁶, where `ryu` writes them in a fraction of the time `{:?}` takes;
/// `{:?}` elsewhere. The digits are `{:?}`'s but where `v` lies exactly halfway between two
/// shortest forms (it takes a double with a short exact expansion, such as
/// 98451309963899.125): `ryu` takes the even one (`…899.12`), `{:?}` the other (`…899.13`).
/// Both read back as `v`.
pub(crate) fn push_f64(line: &mut String, v: f64) {
    let a = v.abs();
    if a == 0.0 || (1e-4..1e16).contains(&a) {
        line.push_str(ryu::Buffer::new().format_finite(v));
    } else {
        use std::fmt::Write as _;
        let _ = write!(line, "{v:?}");
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pushed(v: f64) -> String {
        let mut s = String::new();
        push_f64(&mut s, v);
        s
    }

    #[test]
    fn floats_are_written_as_debug_writes_them() {
        let by_hand = [
            (0.0, "0.0"),
            (-0.0, "-0.0"),
            (1500.0, "1500.0"),
            (0.1, "0.1"),
            (1e-4, "0.0001"),
            (9.99e-5, "9.99e-5"),
            (1e15, "1000000000000000.0"),
            (2203336375726147.0 + 0.25, "2203336375726147.2"),
            (98451309963899.0 + 0.125, "98451309963899.12"),
            (123456789012.125, "123456789012.125"),
            (1e16, "1e16"),
            (-2.5e-7, "-2.5e-7"),
            (f64::NAN, "NaN"),
            (f64::NEG_INFINITY, "-inf"),
        ];
        for (v, text) in by_hand {
            assert_eq!(pushed(v), text);
        }
    }

    proptest::proptest! {
        /// Any bits, and numbers near the switches to an exponent: the shortest digits that
        /// read back exactly, in `{:?}`'s notation; `{:?}`'s own text but in a tie.
        #[test]
        fn any_float_is_written_in_shortest_digits_that_read_back(bits in proptest::num::u64::ANY, k in -6i32..18, m in 1.0f64..10.0) {
            for v in [f64::from_bits(bits), m * 10f64.powi(k), -m * 10f64.powi(k)] {
                let (ours, debug) = (pushed(v), format!("{v:?}"));
                if v.is_nan() {
                    proptest::prop_assert_eq!(ours, debug);
                    continue;
                }
                let back: f64 = ours.parse().unwrap();
                proptest::prop_assert_eq!(back.to_bits(), v.to_bits(), "{}", ours);
                proptest::prop_assert_eq!(ours.len(), debug.len(), "{} against {}", ours, debug);
                if ours != debug {
                    // A tie: the same digits but the last, one apart.
                    let (a, b) = (ours.as_bytes(), debug.as_bytes());
                    let n = a.len() - 1;
                    proptest::prop_assert!(a[..n] == b[..n] && a[n].abs_diff(b[n]) == 1, "{} against {}", ours, debug);
                }
            }
        }
    }
}
