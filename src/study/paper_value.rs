//! The paper's printed eigenvalues, as written in its tables ("±3.79i", "0, 0",
//! "0, −0.0002", "±πi, ±0.0063, ±0.0139i"), parsed into values and their printed
//! precision. These are references to compare against — never an input to a solver.

use faer::c64;

/// One printed value: the number and the half-unit of its last printed digit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Printed {
    pub value: c64,
    /// Half a unit of the last printed digit (0 for symbolic π and exact zeros).
    pub half_ulp: f64,
}

/// Parse error with the offending token.
#[derive(Debug, thiserror::Error, PartialEq)]
#[error("cannot read paper value {token:?}: expected e.g. \"±3.79i\", \"0\", \"-0.0002\", \"±π\"")]
pub struct ParseError {
    pub token: String,
}

/// Parses the printed text of a table cell into its list of values.
pub fn parse(text: &str) -> Result<Vec<Printed>, ParseError> {
    let mut out = vec![];
    for tok in text.split(',') {
        let t = tok.trim().replace(' ', "").replace('−', "-");
        if t.is_empty() {
            return Err(ParseError { token: tok.into() });
        }
        let (pm, rest) = if let Some(r) = t.strip_prefix('±') {
            (true, r.to_string())
        } else {
            (false, t.clone())
        };
        let (imag, rest) = if let Some(r) = rest.strip_suffix('i') {
            (true, r.to_string())
        } else {
            (false, rest)
        };
        let (neg, body) = if let Some(r) = rest.strip_prefix('-') {
            (true, r.to_string())
        } else {
            (false, rest)
        };
        let (mag, half) = if body == "π" || body == "pi" {
            (std::f64::consts::PI, 0.0)
        } else {
            let v: f64 = body.parse().map_err(|_| ParseError { token: tok.into() })?;
            let decimals = body.split('.').nth(1).map(|d| d.len()).unwrap_or(0);
            let half = if v == 0.0 {
                0.0
            } else {
                0.5 * 10f64.powi(-(decimals as i32))
            };
            (v, half)
        };
        let v = if neg { -mag } else { mag };
        let z = if imag {
            c64::new(0.0, v)
        } else {
            c64::new(v, 0.0)
        };
        if pm {
            out.push(Printed {
                value: -z,
                half_ulp: half,
            });
            out.push(Printed {
                value: z,
                half_ulp: half,
            });
        } else {
            out.push(Printed {
                value: z,
                half_ulp: half,
            });
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_the_paper_notations() {
        let v = parse("±3.79i").unwrap();
        assert_eq!(v.len(), 2);
        assert_eq!(v[1].value, c64::new(0.0, 3.79));
        assert!((v[1].half_ulp - 0.005).abs() < 1e-15);
        let v = parse("0, -0.0002").unwrap();
        assert_eq!(v[1].value, c64::new(-0.0002, 0.0));
        let v = parse("±πi, ±0.0063, ±0.0139i").unwrap();
        assert_eq!(v.len(), 6);
        assert_eq!(v[0].half_ulp, 0.0);
        assert!(parse("±abc").is_err());
        assert!(parse("").is_err());
    }
}
