//! The Campbell diagram of a rotor-speed sweep: the tracked modes of one case
//! ([`crate::modal::track`]) as lines of frequency and damping against the rotor
//! speed, in the rotating and the ground frame, and their interchange files:
//! `campbell.csv`, a HAWCStab2-style `.cmb` ([`cmb`]) and `.amp` ([`super::amp`]).

use crate::modal::{LineEnd, ModalSet, ModeLimit, Tracking};
use serde::Serialize;

/// One tracked mode at one sweep point.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CampbellPoint {
    /// Rotating-frame damped frequency [Hz].
    pub frequency_hz: f64,
    /// Ground-frame frequency [Hz] (see [`crate::results::ModeResult`]).
    pub ground_frequency_hz: f64,
    /// Damping ratio [%] in the rotating frame (0 where unresolved).
    pub damping_percent: f64,
    /// Damping ratio [%] with the ground-frame frequency, −Re λ / |Re λ + i ω_g|.
    pub ground_damping_percent: f64,
    /// Re λ [1/s] (the same in both frames; 0 where unresolved).
    pub real_part: f64,
    /// The mode's own name at this point.
    pub name: String,
    /// Row in the point's mode table.
    pub index: usize,
    /// MAC with the line's mode at the previous point (the weakest sub-step when the
    /// step was refined); `None` at the line's first point.
    pub mac: Option<f64>,
    /// Confidence of that link ([`crate::modal::track`]).
    pub confidence: Option<f64>,
    /// Blade-tip amplitudes and phases [deg] of the 15 `.amp` sensors
    /// ([`super::amp`]); not in results.json.
    #[serde(skip)]
    pub amplitudes: Option<[(f64, f64); 15]>,
}

/// One tracked mode along the sweep.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CampbellLine {
    /// 1-based mode number (lines ordered by their frequency where they start).
    pub mode: usize,
    /// The line's label: the name its points carry most often (the first on ties).
    pub name: String,
    /// The smallest link confidence along the line (`None`: a single point).
    pub min_confidence: Option<f64>,
    /// One entry per sweep value (`null` where the mode is not tracked there).
    pub points: Vec<Option<CampbellPoint>>,
    /// How the line ends: `"sweep-end"` (at the last sweep value), `"left-window"`
    /// (its mode moved above the tracked modes), `"lost"` (no mode of the next
    /// value continues it).
    pub end: LineEnd,
}

/// The Campbell diagram of one case.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Campbell {
    pub case: usize,
    pub subcase: String,
    /// Number of blades N (the NP excitation line).
    pub blades: usize,
    /// The sweep's rotor speeds [rpm].
    pub rotor_speed_rpm: Vec<f64>,
    pub lines: Vec<CampbellLine>,
    /// Midpoints analysed to resolve uncertain tracking steps.
    pub refinements: usize,
    /// The most midpoints the tracking was allowed
    /// ([`crate::modal::TrackParams::budget`]).
    pub refinement_budget: usize,
}

/// The point of row `row` of `set`.
fn point(set: &ModalSet, row: usize, lp: &crate::modal::LinePoint) -> CampbellPoint {
    let m = &set.modes[row];
    let zeta = if m.damping_resolved() {
        m.damping_ratio().unwrap_or(0.0)
    } else {
        0.0
    };
    let wg = 2.0 * std::f64::consts::PI * m.ground_frequency_hz(set.speed);
    let sigma = if m.damping_resolved() {
        m.lambda.re
    } else {
        0.0
    };
    let ng = (sigma * sigma + wg * wg).sqrt();
    CampbellPoint {
        frequency_hz: m.frequency_hz(),
        ground_frequency_hz: m.ground_frequency_hz(set.speed),
        damping_percent: 100.0 * zeta,
        ground_damping_percent: if ng > 0.0 { -100.0 * sigma / ng } else { 0.0 },
        real_part: sigma,
        name: m.name.clone(),
        index: m.index,
        mac: lp.mac,
        confidence: lp.confidence,
        amplitudes: super::amp::amplitudes(m, set),
    }
}

/// The most frequent name of a line's points (the first on ties).
fn label(points: &[Option<CampbellPoint>]) -> String {
    let mut counts: Vec<(String, usize)> = vec![];
    for p in points.iter().flatten() {
        match counts.iter_mut().find(|(n, _)| *n == p.name) {
            Some(c) => c.1 += 1,
            None => counts.push((p.name.clone(), 1)),
        }
    }
    let mut best: Option<&(String, usize)> = None;
    for c in &counts {
        if best.is_none_or(|b| c.1 > b.1) {
            best = Some(c);
        }
    }
    best.map(|b| b.0.clone()).unwrap_or_default()
}

/// The Campbell diagram of case `case` from the tracking of its points (`sets[k]`
/// at rotor speed `rotor_speed_rpm[k]`; `None` for a point that failed), keeping the
/// lines that are within `limit` at one point at least.
pub fn campbell(
    case: usize,
    subcase: &str,
    blades: usize,
    rotor_speed_rpm: Vec<f64>,
    sets: &[Option<&ModalSet>],
    tracking: &Tracking,
    limit: &ModeLimit,
) -> Campbell {
    let mut lines: Vec<CampbellLine> = tracking
        .lines
        .iter()
        .filter(|l| {
            l.points
                .iter()
                .enumerate()
                .any(|(k, p)| match (p, sets[k]) {
                    (Some(p), Some(s)) => {
                        let m = &s.modes[p.mode];
                        limit.admits(m.index, m.frequency_hz())
                    }
                    _ => false,
                })
        })
        .map(|l| {
            let points: Vec<Option<CampbellPoint>> = l
                .points
                .iter()
                .enumerate()
                .map(|(k, p)| Some(point(sets[k]?, p.as_ref()?.mode, p.as_ref()?)))
                .collect();
            let min_confidence = points
                .iter()
                .flatten()
                .filter_map(|p| p.confidence)
                .reduce(f64::min);
            CampbellLine {
                mode: 0,
                name: label(&points),
                min_confidence,
                points,
                end: l.end,
            }
        })
        .collect();
    let start = |l: &CampbellLine| {
        l.points
            .iter()
            .enumerate()
            .find_map(|(k, p)| p.as_ref().map(|p| (k, p.frequency_hz)))
            .unwrap_or((usize::MAX, f64::INFINITY))
    };
    lines.sort_by(|a, b| {
        let (ka, fa) = start(a);
        let (kb, fb) = start(b);
        fa.total_cmp(&fb).then(ka.cmp(&kb))
    });
    for (i, l) in lines.iter_mut().enumerate() {
        l.mode = i + 1;
    }
    Campbell {
        case,
        subcase: subcase.into(),
        blades,
        rotor_speed_rpm,
        lines,
        refinements: tracking.refinements,
        refinement_budget: tracking.budget,
    }
}

/// A CSV field: quoted when it holds a comma, a quote or a line break.
fn field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// `campbell.csv`: `rotor_speed_rpm,mode,name,frequency_hz,damping_percent,frame,mac`,
/// one line per point and mode, the rotating frame first, then the ground frame
/// (each by mode, then speed); `mac` empty at a line's first point.
pub fn csv(c: &Campbell) -> String {
    let mut out =
        String::from("rotor_speed_rpm,mode,name,frequency_hz,damping_percent,frame,mac\n");
    for frame in ["rotating", "ground"] {
        for l in &c.lines {
            for (k, p) in l.points.iter().enumerate() {
                let Some(p) = p else { continue };
                let (f, z) = if frame == "rotating" {
                    (p.frequency_hz, p.damping_percent)
                } else {
                    (p.ground_frequency_hz, p.ground_damping_percent)
                };
                let mac = p.mac.map(|m| format!("{m:.6}")).unwrap_or_default();
                out.push_str(&format!(
                    "{},{},{},{:.9e},{:.6e},{frame},{mac}\n",
                    c.rotor_speed_rpm[k],
                    l.mode,
                    field(&l.name),
                    f,
                    z
                ));
            }
        }
    }
    out
}

/// The HAWCStab2-style `.cmb` file (see [`cmb::write`]).
pub mod cmb {
    use super::Campbell;

    /// Modes per block: CampbellViewer's HAWCStab2 reader expects 60 (its older
    /// version indexes the blocks at columns 1, 61 and 121; the newer one takes
    /// three blocks when (columns − 1)/2 is a multiple of 3, which 180 is).
    pub const MODES: usize = 60;

    /// One `.cmb` file of case `c` in `frame` (`"ground"`: HAWCStab2's
    /// convention, or `"rotating"`): a one-line `#` header ending with the number
    /// of modes, then one row per
    /// sweep point: the rotor speed [rpm], the frequencies [Hz] of modes 1–60,
    /// their damping ratios [%] and the real parts of their eigenvalues [1/s];
    /// `nan` where a mode is absent (lines beyond 60 are left out).
    pub fn write(c: &Campbell, frame: &str) -> String {
        let ground = frame == "ground";
        let names: Vec<String> = c
            .lines
            .iter()
            .take(MODES)
            .map(|l| format!("{}={}", l.mode, l.name.replace(' ', "_")))
            .collect();
        // one header line (CampbellViewer skips it); its last token is the number of
        // modes (the convention pyDatView's HAWCStab2 reader relies on)
        let mut out = format!(
            "# rotorfrm Campbell data, {frame} frame: rotor speed [rpm], frequency [Hz] x {MODES}, damping ratio [%] x {MODES}, real part [1/s] x {MODES}; modes {}; number of modes {MODES}\n",
            names.join(" ")
        );
        for (k, speed) in c.rotor_speed_rpm.iter().enumerate() {
            let mut row = vec![format!("{speed:.8e}")];
            let mut freq = vec![];
            let mut damp = vec![];
            let mut real = vec![];
            for m in 0..MODES {
                match c.lines.get(m).and_then(|l| l.points[k].as_ref()) {
                    Some(p) => {
                        let (f, z) = if ground {
                            (p.ground_frequency_hz, p.ground_damping_percent)
                        } else {
                            (p.frequency_hz, p.damping_percent)
                        };
                        freq.push(format!("{f:.8e}"));
                        damp.push(format!("{z:.8e}"));
                        real.push(format!("{:.8e}", p.real_part));
                    }
                    None => {
                        freq.push("nan".into());
                        damp.push("nan".into());
                        real.push("nan".into());
                    }
                }
            }
            row.extend(freq);
            row.extend(damp);
            row.extend(real);
            out.push_str(&row.join(" "));
            out.push('\n');
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pt(f: f64, z: f64, mac: Option<f64>) -> Option<CampbellPoint> {
        Some(CampbellPoint {
            frequency_hz: f,
            ground_frequency_hz: f + 0.5,
            damping_percent: z,
            ground_damping_percent: z / 2.0,
            real_part: -0.01,
            name: "1st BW flap".into(),
            index: 3,
            mac,
            confidence: mac,
            amplitudes: Some(std::array::from_fn(|j| (j as f64, -(j as f64)))),
        })
    }

    fn sample() -> Campbell {
        Campbell {
            case: 0,
            subcase: "a, b".into(),
            blades: 3,
            rotor_speed_rpm: vec![0.0, 10.0, 20.0],
            lines: vec![
                CampbellLine {
                    mode: 1,
                    name: "1st BW flap".into(),
                    min_confidence: Some(0.9),
                    points: vec![pt(1.0, 0.1, None), pt(1.1, 0.2, Some(0.99)), None],
                    end: LineEnd::Lost,
                },
                CampbellLine {
                    mode: 2,
                    name: "1st collective, edge".into(),
                    min_confidence: None,
                    points: vec![None, None, pt(3.0, 0.3, None)],
                    end: LineEnd::SweepEnd,
                },
            ],
            refinements: 0,
            refinement_budget: 4,
        }
    }

    /// The layout CampbellViewer's HAWCStab2 reader takes (`numpy.loadtxt`,
    /// one header line skipped): every row all numbers (`nan` allowed), the speed
    /// then three blocks of the same number of modes, which the newer reader
    /// recognises by `((columns − 1)/2) mod 3 = 0`; the header's last token is the
    /// number of modes (pyDatView's reader).
    #[test]
    fn cmb_has_the_hawcstab2_layout() {
        let c = sample();
        for frame in ["ground", "rotating"] {
            let text = cmb::write(&c, frame);
            let mut lines = text.lines();
            let head = lines.next().unwrap();
            assert!(head.starts_with('#'));
            let n: usize = head.split_whitespace().last().unwrap().parse().unwrap();
            assert_eq!(n, cmb::MODES);
            let rows: Vec<Vec<f64>> = lines
                .map(|l| l.split_whitespace().map(|x| x.parse().unwrap()).collect())
                .collect();
            assert_eq!(rows.len(), 3);
            for r in &rows {
                assert_eq!(r.len(), 1 + 3 * n);
                assert_eq!(((r.len() - 1) / 2) % 3, 0);
            }
            assert_eq!(rows[1][0], 10.0);
            let f = if frame == "ground" { 1.6 } else { 1.1 };
            assert!((rows[1][1] - f).abs() < 1e-12);
            let z = if frame == "ground" { 0.1 } else { 0.2 };
            assert!((rows[1][1 + n] - z).abs() < 1e-12);
            assert!((rows[1][1 + 2 * n] + 0.01).abs() < 1e-12);
            let f2 = if frame == "ground" { 3.5 } else { 3.0 };
            assert!(rows[2][1].is_nan() && rows[2][2] == f2 && rows[0][2].is_nan());
        }
    }

    /// The layout CampbellViewer's HAWCStab2 `.amp` reader takes: five header lines
    /// skipped, then all numbers, the speed and 15 × 2 columns per mode, mode i's
    /// sensor j amplitude at column `30 i + 1 + 2 j`, its phase at the next.
    #[test]
    fn amp_has_the_hawcstab2_layout() {
        let c = sample();
        let text = super::super::amp::write(&c);
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 5 + 3);
        assert!(lines[..5].iter().all(|l| l.starts_with('#')));
        assert!(lines[3].contains("Sym edge [m]; phase [deg]; BW edge [m]"));
        let rows: Vec<Vec<f64>> = lines[5..]
            .iter()
            .map(|l| l.split_whitespace().map(|x| x.parse().unwrap()).collect())
            .collect();
        for r in &rows {
            assert_eq!(r.len(), 1 + 2 * 15 * 2);
        }
        assert_eq!(rows[1][0], 10.0);
        // line 1 at 10 rpm: sensor j's amplitude j, phase −j
        for j in 0..15 {
            assert_eq!(rows[1][1 + 2 * j], j as f64);
            assert_eq!(rows[1][2 + 2 * j], -(j as f64));
        }
        // line 2 absent at 0 and 10 rpm, present at 20; line 1 absent at 20
        assert!(rows[0][31].is_nan() && rows[1][31].is_nan());
        assert_eq!(rows[2][31 + 2 * 9], 9.0);
        assert!(rows[2][1].is_nan());
        // the column numbers of the header match the layout (1-based, speed = 1)
        let cols: Vec<usize> = lines[2]
            .split_whitespace()
            .skip(3)
            .map(|x| x.parse().unwrap())
            .collect();
        assert_eq!(cols.len(), 60);
        assert_eq!((cols[0], cols[1], cols[30]), (2, 3, 32));
    }

    #[test]
    fn csv_has_one_line_per_point_mode_and_frame() {
        let t = csv(&sample());
        let lines: Vec<&str> = t.lines().collect();
        assert_eq!(
            lines[0],
            "rotor_speed_rpm,mode,name,frequency_hz,damping_percent,frame,mac"
        );
        assert_eq!(lines.len(), 1 + 2 * 3);
        assert!(lines[1].starts_with("0,1,1st BW flap,1.0"));
        assert!(lines[1].ends_with(",rotating,"));
        assert!(lines[2].ends_with(",rotating,0.990000"));
        assert!(lines[3].contains(",\"1st collective, edge\","));
        assert!(lines[4].starts_with("0,1,1st BW flap,1.5") && lines[4].contains(",ground,"));
    }
}
