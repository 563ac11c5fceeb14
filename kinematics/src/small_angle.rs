//! Trigonometric ratios that are exact and smooth through zero.
//!
//! The constant-curvature formulas divide by the bending angle; these functions give the same
//! values without a division near zero, so α = 0 is an ordinary configuration.

/// Below this |x| the Taylor series is used: its first omitted term is below 1e-17 relative.
const SERIES_BELOW: f64 = 1e-3;

/// sin(x) / x.
#[inline]
pub fn sinc(x: f64) -> f64 {
    if x.abs() < SERIES_BELOW {
        let x2 = x * x;
        1.0 - x2 / 6.0 * (1.0 - x2 / 20.0)
    } else {
        x.sin() / x
    }
}

/// d/dx of sin(x)/x, i.e. (x cos x − sin x) / x².
#[inline]
pub fn sinc_derivative(x: f64) -> f64 {
    if x.abs() < SERIES_BELOW {
        let x2 = x * x;
        -x / 3.0 * (1.0 - x2 / 10.0 * (1.0 - x2 / 28.0))
    } else {
        (x * x.cos() - x.sin()) / (x * x)
    }
}

/// (1 − cos x) / x.
#[inline]
pub fn versine_ratio(x: f64) -> f64 {
    let h = sinc(0.5 * x);
    0.5 * x * h * h
}

/// d/dx of (1 − cos x) / x, i.e. (x sin x − 1 + cos x) / x².
#[inline]
pub fn versine_ratio_derivative(x: f64) -> f64 {
    // (1 − cos x)/x = (x/2)·sinc²(x/2)  ⇒  d/dx = ½ sinc² + (x/2)·sinc·sinc'.
    let h = sinc(0.5 * x);
    0.5 * h * h + 0.5 * x * h * sinc_derivative(0.5 * x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn series_and_closed_form_agree_at_the_switch() {
        for &x in &[SERIES_BELOW * 0.999_999, SERIES_BELOW * 1.000_001] {
            assert!((sinc(x) - x.sin() / x).abs() < 1e-16);
            let closed = (x * x.cos() - x.sin()) / (x * x);
            // The closed form itself loses ~1e-10 to cancellation here; the series does not.
            assert!((sinc_derivative(x) - closed).abs() < 1e-9);
        }
    }

    #[test]
    fn derivatives_match_central_differences() {
        for &x in &[-1.4, -0.3, -1e-4, 0.0, 2e-4, 0.7, 1.48] {
            let h = 1e-6;
            let fd = (sinc(x + h) - sinc(x - h)) / (2.0 * h);
            assert!((sinc_derivative(x) - fd).abs() < 1e-8, "sinc' at {x}");
            let fd = (versine_ratio(x + h) - versine_ratio(x - h)) / (2.0 * h);
            assert!((versine_ratio_derivative(x) - fd).abs() < 1e-8, "vers' at {x}");
        }
    }

    #[test]
    fn versine_ratio_matches_definition() {
        for &x in &[-1.4, -0.3, 0.05, 0.7, 1.48] {
            let direct: f64 = (1.0 - f64::cos(x)) / x;
            assert!((versine_ratio(x) - direct).abs() < 1e-14);
        }
        assert_eq!(versine_ratio(0.0), 0.0);
        assert_eq!(sinc(0.0), 1.0);
    }
}
