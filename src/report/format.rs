//! Number formatting for the report (pure functions of the values).

use faer::c64;

/// A real number with `sig` significant digits; tiny values in scientific notation.
pub fn real(x: f64, sig: usize) -> String {
    if x == 0.0 {
        return "0".into();
    }
    let a = x.abs();
    if !(1e-3..1e6).contains(&a) {
        let s = format!("{:.*e}", sig.saturating_sub(1), x);
        return s.replace('-', "−");
    }
    let digits = (sig as i32 - 1 - a.log10().floor() as i32).max(0) as usize;
    format!("{:.*}", digits, x).replace('-', "−")
}

/// A non-negative integer with its digits in groups of three, separated by a narrow
/// no-break space (36 125, 559 173); four-digit numbers stay ungrouped (1205).
pub fn integer(n: u64) -> String {
    let digits = n.to_string();
    if digits.len() <= 4 {
        return digits;
    }
    let mut out = String::new();
    for (i, ch) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i).is_multiple_of(3) {
            out.push('\u{202F}');
        }
        out.push(ch);
    }
    out
}

/// One complex value, with the imaginary unit; parts below `zero` print as 0.
pub fn complex(z: c64, sig: usize, zero: f64) -> String {
    let (re, im) = (
        if z.re.abs() < zero { 0.0 } else { z.re },
        if z.im.abs() < zero { 0.0 } else { z.im },
    );
    match (re == 0.0, im == 0.0) {
        (true, true) => "0".into(),
        (false, true) => real(re, sig),
        (true, false) => format!("{}i", real(im, sig)),
        (false, false) => format!(
            "{} {} {}i",
            real(re, sig),
            if im < 0.0 { "−" } else { "+" },
            real(im.abs(), sig)
        ),
    }
}

/// A list of values, ± pairs merged ("±3.7889i"), in the given order otherwise.
pub fn values(vals: &[c64], sig: usize, zero: f64) -> String {
    let mut used = vec![false; vals.len()];
    let mut parts = vec![];
    for i in 0..vals.len() {
        if used[i] {
            continue;
        }
        used[i] = true;
        let z = vals[i];
        let scale = z.norm().max(zero);
        let partner = (i + 1..vals.len())
            .find(|&j| !used[j] && (vals[j] + z).norm() <= 1e-9 * scale && z.norm() > zero);
        match partner {
            Some(j) => {
                used[j] = true;
                let p = if z.re.abs() >= z.im.abs() {
                    c64::new(z.re.abs(), 0.0)
                } else {
                    c64::new(0.0, z.im.abs())
                };
                let p = if z.re.abs() > zero && z.im.abs() > zero {
                    c64::new(z.re.abs(), z.im.abs())
                } else {
                    p
                };
                parts.push(format!("±{}", complex(p, sig, zero)));
            }
            None => parts.push(complex(z, sig, zero)),
        }
    }
    parts.join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formats_pairs_and_noise() {
        let v = [c64::new(0.0, -3.788_897), c64::new(0.0, 3.788_897)];
        assert_eq!(values(&v, 5, 1e-12), "±3.7889i");
        assert_eq!(
            values(&[c64::new(-1.7499, 0.0), c64::new(1.7499, 0.0)], 5, 1e-12),
            "±1.7499"
        );
        assert_eq!(
            values(&[c64::new(0.0, 0.0), c64::new(-2.2e-4, 0.0)], 3, 1e-12),
            "0, −2.20e−4"
        );
        assert_eq!(real(1.234567891, 6), "1.23457");
        assert_eq!(integer(485), "485");
        assert_eq!(integer(1205), "1205");
        assert_eq!(integer(36125), "36\u{202F}125");
        assert_eq!(integer(1559173), "1\u{202F}559\u{202F}173");
    }
}
