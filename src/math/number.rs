//! Short text of numbers for messages and file names: at most six significant
//! digits, scientific notation outside [1e-3, 1e6) (`1e-300`, not 300 digits), no
//! trailing zeros. Deterministic: the same value always gives the same text.

use std::fmt;

/// `v` in at most six significant digits (see the module docs).
pub fn short(v: f64) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if (1e-3..1e6).contains(&a) {
        let digits = (5 - a.log10().floor() as i32).clamp(0, 8) as usize;
        let s = trim_zeros(&format!("{v:.digits$}"));
        // rounding may reach 1e6 (999999.7 → "1000000"): scientific then
        if s.parse::<f64>().is_ok_and(|r| r.abs() < 1e6) {
            return s;
        }
    }
    let s = format!("{v:.5e}");
    match s.split_once('e') {
        Some((m, e)) => format!("{}e{e}", trim_zeros(m)),
        None => s,
    }
}

fn trim_zeros(s: &str) -> String {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s.to_string()
    }
}

/// Displays an `f64` as [`short`] does: `format!("got {}", Short(x))`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Short(pub f64);

impl fmt::Display for Short {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&short(self.0))
    }
}

/// Displays a slice of `f64` as `[a, b, c]` with [`short`] elements.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShortList<'a>(pub &'a [f64]);

impl fmt::Display for ShortList<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let parts: Vec<String> = self.0.iter().map(|&v| short(v)).collect();
        write!(f, "[{}]", parts.join(", "))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_short_and_exact_where_they_can_be() {
        let cases = [
            (0.0, "0"),
            (7.0, "7"),
            (-0.3, "-0.3"),
            (2.617993877991494, "2.61799"),
            (30.0, "30"),
            (1e-300, "1e-300"),
            (1e300, "1e300"),
            (-7.4e-5, "-7.4e-5"),
            (2.1e11, "2.1e11"),
            (123456.7, "123457"),
            (999999.7, "1e6"),
            (0.001, "0.001"),
            (9223372036854775807.0, "9.22337e18"),
        ];
        for (v, want) in cases {
            assert_eq!(short(v), want, "{v:e}");
        }
        assert_eq!(format!("{}", Short(f64::NAN)), "NaN");
        assert_eq!(ShortList(&[1.0, 2.5e-7]).to_string(), "[1, 2.5e-7]");
    }
}
