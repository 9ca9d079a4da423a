//! Checks of file values that several sections share: fractions, optional limits, defaults.

use crate::error::{require_positive, Error, Result};

/// Checks that `v` is a fraction (above 0, or from 0 with `allow_zero`, to 1), naming a value
/// that looks like a percentage.
pub(crate) fn fraction(origin: &str, key: &str, v: f64, allow_zero: bool) -> Result<()> {
    let ok = v.is_finite() && v <= 1.0 && if allow_zero { v >= 0.0 } else { v > 0.0 };
    if ok {
        Ok(())
    } else {
        let lo = if allow_zero { "0" } else { "more than 0" };
        let hint = if v > 1.0 && v <= 100.0 {
            " (a fraction, not a percentage)"
        } else {
            ""
        };
        Err(Error::invalid(
            origin,
            key,
            format!("found {v}, expected a fraction from {lo} to 1{hint}"),
        ))
    }
}

/// An optional limit: the value where given (checked positive), else no limit (∞).
pub(crate) fn optional_positive(origin: &str, key: &str, v: Option<f64>) -> Result<f64> {
    match v {
        Some(v) => require_positive(origin, key, v).map(|_| v),
        None => Ok(f64::INFINITY),
    }
}
