//! Exact integrals of quadratics over a step, split by sign.

/// Integral of the quadratic through `(0, fa)`, `(½, fm)`, `(1, fb)` over a step of length `h`,
/// split into its positive and negative parts: `(∫max(q,0), ∫min(q,0))`. Exact (to rounding) for
/// any quadratic, including one that changes sign inside the step.
#[inline]
pub fn split_quadratic(fa: f64, fm: f64, fb: f64, h: f64) -> (f64, f64) {
    let total = h / 6.0 * (fa + 4.0 * fm + fb);
    // q(s) = c0 + c1·s + c2·s².
    let c0 = fa;
    let c1 = 4.0 * fm - 3.0 * fa - fb;
    let c2 = 2.0 * fa + 2.0 * fb - 4.0 * fm;
    // Extreme value inside the step, if any.
    let interior = if c2 != 0.0 {
        let s = -c1 / (2.0 * c2);
        (s > 0.0 && s < 1.0).then_some(c0 + s * (c1 + s * c2))
    } else {
        None
    };
    let lo = fa.min(fb).min(interior.unwrap_or(fa));
    let hi = fa.max(fb).max(interior.unwrap_or(fa));
    if lo >= 0.0 {
        return (total, 0.0);
    }
    if hi <= 0.0 {
        return (0.0, total);
    }
    // The sign changes: integrate between the roots inside (0, 1).
    let mut cuts = [0.0, 1.0, 1.0, 1.0];
    let mut n = 1;
    let mut push = |r: f64| {
        if r > 0.0 && r < 1.0 {
            cuts[n] = r;
            n += 1;
        }
    };
    if c2.abs() <= 1e-14 * (c1.abs() + c0.abs()) {
        push(-c0 / c1);
    } else {
        let d = (c1 * c1 - 4.0 * c2 * c0).max(0.0).sqrt();
        let q = -0.5 * (c1 + c1.signum() * d);
        if q != 0.0 {
            push(q / c2);
            push(c0 / q);
        }
    }
    cuts[..n].sort_by(f64::total_cmp);
    cuts[n] = 1.0;
    let anti = |s: f64| s * (c0 + s * (c1 / 2.0 + s * c2 / 3.0));
    let (mut pos, mut neg) = (0.0, 0.0);
    for w in cuts[..=n].windows(2) {
        let part = h * (anti(w[1]) - anti(w[0]));
        let mid = 0.5 * (w[0] + w[1]);
        if c0 + mid * (c1 + mid * c2) >= 0.0 {
            pos += part;
        } else {
            neg += part;
        }
    }
    (pos, neg)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_signed_quadratics_are_simpson() {
        // q(s) = 1 + s²: ∫₀¹ = 4/3, over h = 3: 4.
        let (p, n) = split_quadratic(1.0, 1.25, 2.0, 3.0);
        assert!((p - 4.0).abs() < 1e-14 && n == 0.0);
        let (p, n) = split_quadratic(-1.0, -1.25, -2.0, 3.0);
        assert!(p == 0.0 && (n + 4.0).abs() < 1e-14);
    }

    #[test]
    fn sign_change_by_hand() {
        // q(s) = s − ½ over h = 2: positive part ∫_{½}^{1} = 1/8, times 2 = 1/4.
        let (p, n) = split_quadratic(-0.5, 0.0, 0.5, 2.0);
        assert!((p - 0.25).abs() < 1e-14 && (n + 0.25).abs() < 1e-14);
        // q(s) = (s − ¼)(s − ¾) = s² − s + 3/16: negative between the roots, ∫ = −1/48.
        let (p, n) = split_quadratic(3.0 / 16.0, -1.0 / 16.0, 3.0 / 16.0, 1.0);
        let neg = -1.0 / 48.0;
        let total = 1.0 / 3.0 - 0.5 + 3.0 / 16.0;
        assert!((n - neg).abs() < 1e-14, "{n}");
        assert!((p - (total - neg)).abs() < 1e-14, "{p}");
    }

    #[test]
    fn dips_below_zero_inside_are_caught() {
        // q(s) = 4(s − ½)² − 0.01 is positive at both ends and the middle sample is negative.
        let q = |s: f64| 4.0 * (s - 0.5) * (s - 0.5) - 0.01;
        let (_, n) = split_quadratic(q(0.0), q(0.5), q(1.0), 1.0);
        // Roots at ½ ± 0.05; ∫ of the negative part = −(4/3)·0.05³·2 ... by formula:
        let r = 0.05f64;
        let exact = -(0.01 * 2.0 * r - 4.0 * 2.0 * r.powi(3) / 3.0);
        assert!((n - exact).abs() < 1e-15, "{n} vs {exact}");
    }
}
