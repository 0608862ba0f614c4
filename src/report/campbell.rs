//! The Campbell content of a study report: the diagram of each case in the rotating
//! and the ground frame (frequency and damping panels, lines numbered in the legend,
//! the 1P, NP, 2NP and 3NP excitation lines), the compact table of the tracked modes, and the mode
//! shape figures (flap, edge and torsion against the span, one line per blade).

use super::format;
use super::plots::{stacked, Marker, Panel, PanelNote as Note, PlotError, PlotStyle, Series};
use crate::results::campbell::Campbell;
use crate::results::modes::{Complex1, ModeResult};
use serde::Serialize;

/// Which frequencies a diagram shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Frame {
    Rotating,
    Ground,
}

impl Frame {
    pub fn label(&self) -> &'static str {
        match self {
            Frame::Rotating => "rotating",
            Frame::Ground => "ground",
        }
    }
}

const MARKERS: [Marker; 5] = [
    Marker::Circle,
    Marker::Square,
    Marker::Triangle,
    Marker::Cross,
    Marker::HollowCircle,
];

/// Colour and marker of mode line `mode` (1-based): 8 colours, then the next marker.
fn look(mode: usize) -> (usize, Marker) {
    let k = mode.saturating_sub(1);
    (k % 8, MARKERS[(k / 8) % MARKERS.len()])
}

/// The excitation orders drawn: 1P and the blade-passing multiples NP, 2NP and 3NP
/// (the orders a rotor of N blades excites most: HAWCStab2 and the OpenFAST Campbell
/// tools draw the same few), those of them that reach the frequency range of the
/// panel within the speed range (a line whose top falls below half the plotted
/// speeds is left out, it would only crowd the origin).
fn excitation_orders(blades: usize, top_hz: f64, max_rpm: f64) -> Vec<usize> {
    if max_rpm <= 0.0 || !max_rpm.is_finite() {
        return vec![1];
    }
    let n = blades.max(1);
    let mut out = vec![1];
    for k in [n, 2 * n, 3 * n] {
        let reaches = (k as f64) * max_rpm / 60.0 <= 2.0 * top_hz.max(0.0);
        if k > 1 && !out.contains(&k) && (reaches || out.len() < 2) {
            out.push(k);
        }
    }
    out
}

/// Keeps the labels (x, y, text) at least `gap_x` / `gap_y` apart in both axes:
/// a label that would overlap one already kept is dropped (the lines stay;
/// the kept labels name every other one). Input in drawing order (1P first).
fn spaced_labels(labels: Vec<Note>, gap_x: f64, gap_y: f64) -> Vec<Note> {
    let mut kept: Vec<Note> = Vec::with_capacity(labels.len());
    for l in labels {
        let clear = kept
            .iter()
            .all(|k| (k.x - l.x).abs() >= gap_x || (k.y - l.y).abs() >= gap_y);
        if clear {
            kept.push(l);
        }
    }
    kept
}

/// The Campbell diagram of one case in `frame`: frequency [Hz] and damping ratio
/// [%] against the rotor speed [rpm].
pub fn figure(c: &Campbell, frame: Frame, title: &str) -> Result<String, PlotError> {
    let rpm = &c.rotor_speed_rpm;
    let (fmin_rpm, fmax_rpm) = rpm
        .iter()
        .filter(|x| x.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |a, &x| {
            (a.0.min(x), a.1.max(x))
        });
    let get = |p: &crate::results::campbell::CampbellPoint| match frame {
        Frame::Rotating => (p.frequency_hz, p.damping_percent),
        Frame::Ground => (p.ground_frequency_hz, p.ground_damping_percent),
    };
    let mut freq = vec![];
    let mut damp = vec![];
    let mut legend = vec![];
    let mut notes = vec![];
    let mut top: f64 = 0.0;
    for l in &c.lines {
        let (color, marker) = look(l.mode);
        let pts: Vec<(f64, f64, f64)> = l
            .points
            .iter()
            .zip(rpm)
            .map(|(p, &x)| match p {
                Some(p) => (x, get(p).0, get(p).1),
                None => (x, f64::NAN, f64::NAN),
            })
            .collect();
        top = pts
            .iter()
            .map(|p| p.1)
            .filter(|f| f.is_finite())
            .fold(top, f64::max);
        let s = |v: Vec<(f64, f64)>| {
            Series::line("", v)
                .with_marker(Some(marker))
                .with_color(color)
        };
        freq.push(s(pts.iter().map(|p| (p.0, p.1)).collect()));
        damp.push(s(pts.iter().map(|p| (p.0, p.2)).collect()));
        legend.push(
            Series::line(format!("{} {}", l.mode, l.name), vec![])
                .with_marker(Some(marker))
                .with_color(color),
        );
    }
    let y_top = if top > 0.0 { 1.08 * top } else { 1.0 };
    let mut excitation = vec![];
    let mut order_labels = vec![];
    if fmax_rpm.is_finite() && fmax_rpm > fmin_rpm {
        for k in excitation_orders(c.blades, y_top, fmax_rpm) {
            let line: Vec<(f64, f64)> = [fmin_rpm, fmax_rpm]
                .iter()
                .map(|&x| (x, k as f64 * x / 60.0))
                .collect();
            excitation.push(Series::line("", line).with_dash(true).with_color(6));
            // label where the line leaves the panel: its end or its top
            let x_at_top = 60.0 * y_top / k as f64;
            let (x, y) = if x_at_top < fmax_rpm {
                (x_at_top - 0.06 * (fmax_rpm - fmin_rpm), 0.97 * y_top)
            } else {
                (
                    0.94 * fmax_rpm + 0.06 * fmin_rpm,
                    k as f64 * fmax_rpm / 60.0,
                )
            };
            order_labels.push(Note {
                x,
                y,
                text: format!("{}P", k),
                color: None,
            });
        }
    }
    notes.extend(spaced_labels(
        order_labels,
        0.08 * (fmax_rpm - fmin_rpm).abs(),
        0.045 * y_top,
    ));
    if !excitation.is_empty() {
        legend.push(
            Series::line("1P, NP, 2NP, 3NP excitation", vec![])
                .with_dash(true)
                .with_color(6),
        );
    }
    let mut fseries = excitation;
    fseries.extend(freq);
    let style = PlotStyle::default().with_size(980, 760);
    let x_range = (fmax_rpm > fmin_rpm).then_some((fmin_rpm, fmax_rpm));
    stacked(
        &style,
        title,
        "rotor speed (rpm)",
        x_range,
        &[
            Panel {
                y_label: format!("frequency, {} frame (Hz)", frame.label()),
                series: fseries,
                y_range: Some((0.0, y_top)),
                notes,
            },
            Panel {
                y_label: "damping ratio (%)".into(),
                y_range: floored_range(&damp, DAMPING_FLOOR_PERCENT),
                series: damp,
                notes: vec![],
            },
        ],
        &legend,
    )
}

/// The smallest half-range of the damping panel [%]: damping ratios all below it
/// (an undamped model's round-off, |ζ| ~ 1e-10 %) show on ±0.01 %, flat at 0, instead
/// of magnified into lines that look like damping.
const DAMPING_FLOOR_PERCENT: f64 = 0.01;

/// The smallest half-range of a mode-shape panel (flap and edge of the normalized
/// shape, torsion in rad per unit of it): a component that is round-off (~1e-14)
/// shows flat at 0 instead of magnified into a shape.
const SHAPE_FLOOR: f64 = 0.01;

/// A panel's y range: the data's own (`None`) unless every value is within
/// ±`floor`, then ±`floor`.
fn floored_range(series: &[Series], floor: f64) -> Option<(f64, f64)> {
    let largest = series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.1))
        .filter(|d| d.is_finite())
        .fold(0.0_f64, |a, d| a.max(d.abs()));
    (largest < floor).then_some((-floor, floor))
}

/// One row of the compact table of a Campbell diagram.
#[derive(Clone, Debug, Serialize)]
pub struct TableRow {
    pub mode: usize,
    pub name: String,
    /// Rotating-frame frequency [Hz] at each shown speed ("" where absent).
    pub values: Vec<String>,
    pub confidence: String,
}

/// The compact table of a case: mode × (at most `columns`) sweep speeds.
#[derive(Clone, Debug, Serialize)]
pub struct Table {
    pub case: usize,
    pub subcase: String,
    pub speeds: Vec<String>,
    pub rows: Vec<TableRow>,
    pub refinements: usize,
}

/// At most `columns` evenly spread indices of `n` (first and last included).
fn spread(n: usize, columns: usize) -> Vec<usize> {
    if n <= columns {
        return (0..n).collect();
    }
    let mut v: Vec<usize> = (0..columns)
        .map(|k| (k as f64 * (n - 1) as f64 / (columns - 1) as f64).round() as usize)
        .collect();
    v.dedup();
    v
}

/// The compact table of `c`.
pub fn table(c: &Campbell, columns: usize) -> Table {
    let cols = spread(c.rotor_speed_rpm.len(), columns);
    Table {
        case: c.case,
        subcase: c.subcase.clone(),
        speeds: cols
            .iter()
            .map(|&k| format::real(c.rotor_speed_rpm[k], 4))
            .collect(),
        rows: c
            .lines
            .iter()
            .map(|l| TableRow {
                mode: l.mode,
                name: l.name.clone(),
                values: cols
                    .iter()
                    .map(|&k| {
                        l.points[k]
                            .as_ref()
                            .map(|p| format::real(p.frequency_hz, 4))
                            .unwrap_or_default()
                    })
                    .collect(),
                confidence: l
                    .min_confidence
                    .map(|x| format!("{x:.2}"))
                    .unwrap_or_default(),
            })
            .collect(),
        refinements: c.refinements,
    }
}

fn re(v: &[Complex1]) -> Vec<f64> {
    v.iter().map(|z| f64::from(z.0[0])).collect()
}

/// Phase [deg] of `b` relative to `a` (weighted by the components' product).
fn phase(a: &[Complex1], b: &[Complex1]) -> f64 {
    let (mut x, mut y) = (0.0_f64, 0.0_f64);
    for (p, q) in a.iter().zip(b) {
        let (pr, pi) = (f64::from(p.0[0]), f64::from(p.0[1]));
        let (qr, qi) = (f64::from(q.0[0]), f64::from(q.0[1]));
        // conj(p) q
        x += pr * qr + pi * qi;
        y += pr * qi - pi * qr;
    }
    if x == 0.0 && y == 0.0 {
        0.0
    } else {
        y.atan2(x).to_degrees()
    }
}

/// The mode-shape figure of a mode with a shape: flap, edge and torsion against the
/// span, one line per blade (the snapshot Re of the normalized shape; the legend
/// gives each blade's phase against blade 1).
pub fn shape_figure(m: &ModeResult, title: &str) -> Option<Result<String, PlotError>> {
    let s = m.shape.as_ref()?;
    let span = &s.span_m;
    let mut legend = vec![];
    let mut panels: Vec<Panel> = ["flap", "edge", "torsion"]
        .iter()
        .map(|what| Panel {
            y_label: match *what {
                "torsion" => "torsion (rad)".into(),
                w => format!("{w} (−)"),
            },
            ..Panel::default()
        })
        .collect();
    let b0 = s.blades.first()?;
    let all0: Vec<Complex1> = b0
        .flap
        .iter()
        .chain(&b0.edge)
        .chain(&b0.torsion)
        .copied()
        .collect();
    for (i, b) in s.blades.iter().enumerate() {
        let all: Vec<Complex1> = b
            .flap
            .iter()
            .chain(&b.edge)
            .chain(&b.torsion)
            .copied()
            .collect();
        let ph = phase(&all0, &all);
        let color = i % 8;
        for (panel, v) in panels.iter_mut().zip([&b.flap, &b.edge, &b.torsion]) {
            panel.series.push(
                Series::line("", span.iter().copied().zip(re(v)).collect())
                    .with_marker(Some(Marker::Circle))
                    .with_color(color),
            );
        }
        legend.push(
            Series::line(format!("blade {} ({:+.0}°)", i + 1, ph), vec![])
                .with_marker(Some(Marker::Circle))
                .with_color(color),
        );
    }
    for panel in &mut panels {
        panel.y_range = floored_range(&panel.series, SHAPE_FLOOR);
    }
    let style = PlotStyle::default().with_size(760, 640).with_marker_size(2);
    let x = span
        .iter()
        .copied()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |a, v| {
            (a.0.min(v), a.1.max(v))
        });
    let xr = (x.1 > x.0).then_some(x);
    Some(stacked(
        &style,
        title,
        "distance from the blade root (m)",
        xr,
        &panels,
        &legend,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn excitation_lines_are_1p_and_the_first_three_blade_passing_orders() {
        // a slow 4-blade rotor under high modes: 1P, 4P, 8P, 12P (no 44P fan)
        assert_eq!(excitation_orders(4, 50.0, 60.0), vec![1, 4, 8, 12]);
        // 3 blades: the wind-turbine set 1P, 3P, 6P, 9P
        assert_eq!(excitation_orders(3, 2.0, 12.1), vec![1, 3, 6, 9]);
        // a fast rotor: 12P would leave the panel before half the speed range
        assert_eq!(excitation_orders(4, 20.0, 300.0), vec![1, 4, 8]);
        // NP is drawn even when it leaves the panel early; one blade: 1P, 2P, 3P
        assert_eq!(excitation_orders(4, 1.0, 600.0), vec![1, 4]);
        assert_eq!(excitation_orders(1, 10.0, 60.0), vec![1, 2, 3]);
        assert_eq!(excitation_orders(3, 10.0, 0.0), vec![1]);
    }

    #[test]
    fn overlapping_order_labels_are_dropped_in_drawing_order() {
        let n = |x: f64, y: f64, t: &str| Note {
            x,
            y,
            text: t.into(),
            color: None,
        };
        let kept = spaced_labels(
            vec![
                n(50.0, 1.0, "1P"),
                n(50.0, 4.0, "4P"),
                n(50.0, 4.2, "8P"),
                n(10.0, 4.2, "12P"),
            ],
            5.0,
            0.5,
        );
        let texts: Vec<&str> = kept.iter().map(|k| k.text.as_str()).collect();
        assert_eq!(texts, vec!["1P", "4P", "12P"]);
    }

    #[test]
    fn round_off_damping_and_shapes_show_flat_on_the_floor_range_real_ones_on_their_own() {
        let s = |v: f64| vec![Series::line("", vec![(0.0, v), (1.0, -v / 2.0)])];
        let floor = DAMPING_FLOOR_PERCENT;
        assert_eq!(floored_range(&s(1.7e-10), floor), Some((-0.01, 0.01)));
        assert_eq!(floored_range(&s(0.5), floor), None);
        let gap = vec![Series::line("", vec![(0.0, f64::NAN), (1.0, 0.0)])];
        assert_eq!(floored_range(&gap, floor), Some((-0.01, 0.01)));
        // a torsion of round-off size in a shape: flat on ±0.01; a real one: its own
        assert_eq!(floored_range(&s(-2e-14), SHAPE_FLOOR), Some((-0.01, 0.01)));
        assert_eq!(floored_range(&s(0.3), SHAPE_FLOOR), None);
    }
}
