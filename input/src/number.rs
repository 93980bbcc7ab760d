//! Numbers as messages and tables show them: plain where plain is short,
//! in exponent form where plain would run to hundreds of digits (a limit
//! of 1e300 printed plain is 301 characters).

/// `x` with `digits` significant digits after the point: plain for
/// magnitudes from 1e-4 to below 1e6, exponent form otherwise (and
/// `NaN`, `inf` as Rust writes them).
pub fn shown(x: f64, digits: usize) -> String {
    let magnitude = x.abs();
    if x == 0.0 || !x.is_finite() || (1e-4..1e6).contains(&magnitude) {
        format!("{x:.digits$}")
    } else {
        format!("{x:.digits$e}")
    }
}

/// `x` as short as it reads back exactly: Rust's shortest form where that
/// is under 1e6 in magnitude and not tiny, exponent form otherwise.
pub fn exact(x: f64) -> String {
    let magnitude = x.abs();
    if x == 0.0 || !x.is_finite() || (1e-4..1e6).contains(&magnitude) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn huge_and_tiny_numbers_are_short() {
        assert_eq!(shown(1e300, 3), "1.000e300");
        assert_eq!(shown(0.01234, 3), "0.012");
        assert_eq!(shown(-2.5, 1), "-2.5");
        assert_eq!(shown(f64::NAN, 2), "NaN");
        assert_eq!(exact(1e300), "1e300");
        assert_eq!(exact(30.0), "30");
        assert_eq!(exact(0.5), "0.5");
        assert_eq!(exact(1e-300), "1e-300");
    }
}
