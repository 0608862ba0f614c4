//! Axes shared by every figure kind: 1-2-5 and decade ticks, tick labels, ranges.

use super::*;

/// A 1-2-5 step giving about `target` intervals over `span`.
pub(super) fn nice_step(span: f64, target: usize) -> f64 {
    let raw = span / target.max(1) as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let f = raw / mag;
    let m = if f < 1.5 {
        1.0
    } else if f < 3.0 {
        2.0
    } else if f < 7.0 {
        5.0
    } else {
        10.0
    };
    m * mag
}

/// Removes trailing zeros (and a trailing point) of a fixed-point number.
pub(super) fn trim_zeros(s: String) -> String {
    if !s.contains('.') {
        return s;
    }
    let t = s.trim_end_matches('0').trim_end_matches('.');
    t.to_string()
}

pub(super) fn fix_negative_zero(s: String) -> String {
    if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
        s[1..].to_string()
    } else {
        s
    }
}

/// `v` in scientific notation with enough mantissa digits to resolve `step`, e.g. `1.5e-4`.
pub(super) fn format_scientific(v: f64, step: f64) -> String {
    let mut e = v.abs().log10().floor() as i32;
    let step_e = (step.abs().log10() + 1e-9).floor() as i32;
    let digits = (e - step_e).clamp(0, 12) as usize;
    let mut m = format!("{:.*}", digits, v / 10f64.powi(e));
    if m.trim_start_matches('-').starts_with("10") {
        e += 1;
        m = format!("{:.*}", digits.saturating_sub(1), v / 10f64.powi(e));
    }
    format!("{}e{}", trim_zeros(m), e)
}

/// Compact label of a linear tick at `v` on an axis with tick spacing `step`.
pub(super) fn format_tick(v: f64, step: f64, scientific: bool) -> String {
    if v.abs() < step.abs() * 1e-6 {
        return "0".to_string();
    }
    if scientific {
        return format_scientific(v, step);
    }
    let decimals = (-(step.log10() + 1e-9).floor()).clamp(0.0, 15.0) as usize;
    fix_negative_zero(trim_zeros(format!("{:.*}", decimals, v)))
}

/// Whether the ticks of a linear axis over `[lo, hi]` with `step` read better in scientific
/// notation (very small steps or very large values).
pub(super) fn wants_scientific(lo: f64, hi: f64, step: f64) -> bool {
    let max_abs = lo.abs().max(hi.abs());
    step < 1e-3 || max_abs >= 1e5
}

/// Label of a log-axis tick at `m * 10^d` (m a small integer).
pub(super) fn format_decade_multiple(m: u32, d: i32) -> String {
    if (0..=3).contains(&d) {
        (u64::from(m) * 10u64.pow(d as u32)).to_string()
    } else if (-3..0).contains(&d) {
        format!("{:.*}", (-d) as usize, f64::from(m) * 10f64.powi(d))
    } else {
        format!("{m}e{d}")
    }
}

/// One axis in plot space (log10 of the data for log axes) with its ticks.
#[derive(Clone, Debug)]
pub(super) struct AxisSpec {
    pub(super) lo: f64,
    pub(super) hi: f64,
    pub(super) log: bool,
    /// Major ticks (plot-space position, label); these get grid lines and labels.
    pub(super) ticks: Vec<(f64, String)>,
    /// Minor grid lines (plot-space positions).
    pub(super) minor: Vec<f64>,
}

impl AxisSpec {
    pub(super) fn linear(lo: f64, hi: f64, target: usize) -> AxisSpec {
        let step = nice_step(hi - lo, target);
        let sci = wants_scientific(lo, hi, step);
        let (k0, k1) = if step.is_finite() && step > 0.0 {
            (
                (lo / step - 1e-9).ceil() as i64,
                (hi / step + 1e-9).floor() as i64,
            )
        } else {
            (1, 0) // degenerate (overflowing) range: no ticks rather than garbage
        };
        let k1 = k1.min(k0.saturating_add(100));
        let ticks = (k0..=k1)
            .map(|k| {
                let v = k as f64 * step;
                (v, format_tick(v, step, sci))
            })
            .collect();
        AxisSpec {
            lo,
            hi,
            log: false,
            ticks,
            minor: Vec::new(),
        }
    }

    /// `lo`, `hi` are log10 of the data range; `minor_ok` allows grid lines at 2..9 × 10^d.
    pub(super) fn logarithmic(lo: f64, hi: f64, target: usize, minor_ok: bool) -> AxisSpec {
        let inside = |p: f64| p >= lo - 1e-9 && p <= hi + 1e-9;
        let d_lo = lo.floor() as i32;
        let d_hi = hi.ceil() as i32;
        let decades: Vec<i32> = (d_lo..=d_hi).filter(|&d| inside(f64::from(d))).collect();
        let mut ticks = Vec::new();
        let mut minor = Vec::new();
        if decades.len() >= 2 {
            let every = decades.len().div_ceil(target.max(1)).max(1) as i32;
            for &d in &decades {
                if d.rem_euclid(every) == 0 {
                    ticks.push((f64::from(d), format_decade_multiple(1, d)));
                } else {
                    minor.push(f64::from(d));
                }
            }
            if every == 1 && minor_ok {
                for d in d_lo..=d_hi {
                    for m in 2..=9u32 {
                        let p = f64::from(d) + f64::from(m).log10();
                        if inside(p) {
                            minor.push(p);
                        }
                    }
                }
            }
        } else {
            for d in d_lo..=d_hi {
                for m in 1..=9u32 {
                    let p = f64::from(d) + f64::from(m).log10();
                    if !inside(p) {
                        continue;
                    }
                    if matches!(m, 1 | 2 | 5) {
                        ticks.push((p, format_decade_multiple(m, d)));
                    } else {
                        minor.push(p);
                    }
                }
            }
            if ticks.len() < 3 {
                // Less than about a decade: plain linear ticks of the data values read better.
                let (a, b) = (10f64.powf(lo), 10f64.powf(hi));
                // Log compression crowds the upper ticks: use fewer of them.
                let lin = AxisSpec::linear(a, b, (target / 2).max(3));
                ticks = lin
                    .ticks
                    .into_iter()
                    .filter(|(v, _)| *v > 0.0)
                    .map(|(v, s)| (v.log10(), s))
                    .collect();
                minor.clear();
            }
        }
        AxisSpec {
            lo,
            hi,
            log: true,
            ticks,
            minor,
        }
    }

    /// Data value to plot space, `None` if not representable (non-finite, or ≤ 0 on log).
    pub(super) fn to_plot(&self, v: f64) -> Option<f64> {
        if !v.is_finite() {
            None
        } else if self.log {
            (v > 0.0).then(|| v.log10())
        } else {
            Some(v)
        }
    }

    pub(super) fn label_for(&self, p: f64) -> String {
        self.ticks
            .iter()
            .min_by(|a, b| (a.0 - p).abs().total_cmp(&(b.0 - p).abs()))
            .map(|t| t.1.clone())
            .unwrap_or_default()
    }

    pub(super) fn max_label_width(&self, px: u32) -> u32 {
        self.ticks
            .iter()
            .map(|t| text_width(&t.1, px))
            .max()
            .unwrap_or(0)
    }

    pub(super) fn coord(&self) -> TickedRange {
        TickedRange {
            lo: self.lo,
            hi: self.hi,
            major: self.ticks.iter().map(|t| t.0).collect(),
            minor: self.minor.clone(),
        }
    }
}

/// A linear plotters coordinate whose key points (grid lines, ticks) are given explicitly.
#[derive(Clone, Debug)]
pub(super) struct TickedRange {
    pub(super) lo: f64,
    pub(super) hi: f64,
    pub(super) major: Vec<f64>,
    pub(super) minor: Vec<f64>,
}

impl Ranged for TickedRange {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        let frac = (value - self.lo) / (self.hi - self.lo);
        let len = f64::from(limit.1 - limit.0);
        // Saturating conversion keeps far-away values harmless.
        limit.0 + (len * frac).round() as i32
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            self.minor.clone()
        } else {
            self.major.clone()
        }
    }

    fn range(&self) -> Range<f64> {
        self.lo..self.hi
    }
}

/// Validates a fixed data range of one axis and converts it to plot space.
pub(super) fn check_range(
    axis: &'static str,
    range: (f64, f64),
    log: bool,
) -> Result<(f64, f64), PlotError> {
    let (lo, hi) = range;
    let err = |reason| PlotError::InvalidRange {
        axis,
        lo,
        hi,
        reason,
    };
    if !lo.is_finite() || !hi.is_finite() {
        return Err(err("bounds must be finite"));
    }
    if lo >= hi {
        return Err(err("lower bound must be below upper bound"));
    }
    if log {
        if lo <= 0.0 {
            return Err(err("log axis bounds must be positive"));
        }
        Ok((lo.log10(), hi.log10()))
    } else {
        Ok((lo, hi))
    }
}

/// Padded plot-space range around finite plot-space values.
pub(super) fn auto_range(values: impl Iterator<Item = f64>, log: bool) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if lo > hi {
        // No data: 0..1 (linear) or 1..10 (log).
        return (0.0, 1.0);
    }
    if hi - lo <= f64::EPSILON * lo.abs().max(hi.abs()) {
        let half = if log {
            0.5
        } else if lo == 0.0 {
            1.0
        } else {
            0.1 * lo.abs()
        };
        return (lo - half, hi + half);
    }
    let pad = 0.05 * (hi - lo);
    (lo - pad, hi + pad)
}
