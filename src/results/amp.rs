//! HAWCStab2-style modal amplitudes (`.amp`): per tracked mode and sweep point, the
//! amplitude and phase of the blade-tip motion split into blade harmonics, in the
//! column layout HAWCStab2 writes and CampbellViewer's HAWCStab2 reader takes.
//!
//! Layout (CampbellViewer, `interfaces/hawcstab2.py`, `read_amp_data`: five header
//! lines skipped, then `numpy.loadtxt`): column 1 the operating point (here the rotor
//! speed [rpm]; HAWCStab2 writes the wind speed), then for every mode 30 columns, 15
//! sensors × (amplitude, phase [deg]) in the order [`SENSORS`]:
//! `TWR x, TWR y, TWR yaw, SFT x, SFT y, SFT tor, Sym edge, BW edge, FW edge,
//! Sym flap, BW flap, FW flap, Sym tors, BW tors, FW tors`.
//!
//! Our columns: with `u_i` the tip deflection of blade i (edge = in plane, flap = out
//! of plane [m], torsion [rad], coned blade frame, [`crate::modal::shape`]), the blade
//! harmonics of [`crate::modal::participation`], `c_k = (1/N) Σ_i u_i e^{+ikψ_i}`:
//! `Sym` = `c_0`, `FW` = `c_1`, `BW` = `c_{N−1}` (for Ω ≥ 0; swapped for Ω < 0), each
//! as `|c_k|` and `arg c_k` [deg]. What differs from HAWCStab2:
//! - no tower: the three `TWR` sensors are 0;
//! - `SFT x`, `SFT y` are the hub's in-plane translations (hub-frame Y, Z) [m],
//!   `SFT tor` its rotation about the rotor axis [rad] (HAWCStab2: the shaft's);
//! - the scale is the mode shape's (the largest blade translation 1, or the largest
//!   torsion angle 1 rad for a torsion mode) and the phase reference is that
//!   component; HAWCStab2 normalizes its eigenvectors otherwise, so compare the
//!   columns of one mode with each other, not absolute values across tools;
//! - the amplitudes are of the rotating-frame eigenvector (`BW`/`FW` name the blade
//!   harmonics, whichever frame the `.cmb` is in).

use super::campbell::Campbell;
use crate::modal::{shape, ModalSet, Mode};
use faer::c64;

/// The 15 sensors of a HAWCStab2 `.amp` file, in its column order (two columns
/// each: amplitude, phase).
pub const SENSORS: [&str; 15] = [
    "TWR x [m]",
    "TWR y [m]",
    "TWR yaw [rad]",
    "SFT x [m]",
    "SFT y [m]",
    "SFT tor [rad]",
    "Sym edge [m]",
    "BW edge [m]",
    "FW edge [m]",
    "Sym flap [m]",
    "BW flap [m]",
    "FW flap [m]",
    "Sym tors [rad]",
    "BW tors [rad]",
    "FW tors [rad]",
];

/// Amplitude and phase [deg] of the 15 [`SENSORS`] of one mode, `None` without its
/// eigenvector.
pub fn amplitudes(mode: &Mode, set: &ModalSet) -> Option<[(f64, f64); 15]> {
    let s = shape(mode, &set.layout)?;
    let n = s.blades.len();
    let pol = |c: c64| {
        let a = c.norm();
        let ph = if a > 0.0 {
            c.im.atan2(c.re).to_degrees()
        } else {
            0.0
        };
        (a, ph)
    };
    let mut out = [(0.0, 0.0); 15];
    for (j, k) in [1usize, 2, 3].iter().enumerate() {
        out[3 + j] = pol(s.hub[*k]);
    }
    let forward_first = set.speed >= 0.0;
    let tip = |f: &dyn Fn(usize) -> c64, k: usize| -> c64 {
        let mut c = c64::new(0.0, 0.0);
        for i in 0..n {
            let a = 2.0 * std::f64::consts::PI * ((k * i) % n) as f64 / n as f64;
            c += f(i) * c64::new(a.cos(), a.sin());
        }
        c / n as f64
    };
    let last = s.span.len().checked_sub(1)?;
    let motions: [&dyn Fn(usize) -> c64; 3] = [
        &|i| s.blades[i].edge[last],
        &|i| s.blades[i].flap[last],
        &|i| s.blades[i].torsion[last],
    ];
    for (m, f) in motions.iter().enumerate() {
        let sym = tip(*f, 0);
        let (fw, bw) = if n >= 3 {
            (tip(*f, 1), tip(*f, n - 1))
        } else {
            (c64::new(0.0, 0.0), c64::new(0.0, 0.0))
        };
        let (fw, bw) = if forward_first { (fw, bw) } else { (bw, fw) };
        out[6 + 3 * m] = pol(sym);
        out[7 + 3 * m] = pol(bw);
        out[8 + 3 * m] = pol(fw);
    }
    Some(out)
}

/// The `.amp` file of a Campbell diagram: five `#` header lines (title, mode
/// numbers, column numbers, sensor names, our mode names), then one row per sweep
/// point: the rotor speed [rpm] and 30 columns per line of the diagram (the first
/// [`super::campbell::cmb::MODES`]); `nan` where a mode is absent or has no vector.
pub fn write(c: &Campbell) -> String {
    let lines: Vec<_> = c.lines.iter().take(super::campbell::cmb::MODES).collect();
    let mut modes = String::from("# Mode number:");
    let mut cols = String::from("# Column num.:");
    let mut names = String::from("# Rotor speed [rpm]");
    for (m, l) in lines.iter().enumerate() {
        for (j, s) in SENSORS.iter().enumerate() {
            modes.push_str(&format!(" {} {}", l.mode, l.mode));
            cols.push_str(&format!(" {} {}", 2 + 30 * m + 2 * j, 3 + 30 * m + 2 * j));
            names.push_str(&format!("; {s}; phase [deg]"));
        }
    }
    let labels: Vec<String> = lines
        .iter()
        .map(|l| format!("{}={}", l.mode, l.name.replace(' ', "_")))
        .collect();
    let mut out = format!(
        "# rotorfrm modal amplitudes at the blade tip (HAWCStab2 .amp layout; rotor speed instead of wind speed; no tower: TWR columns 0)\n{modes}\n{cols}\n{names}\n# modes {}\n",
        labels.join(" ")
    );
    for (k, speed) in c.rotor_speed_rpm.iter().enumerate() {
        let mut row = vec![format!("{speed:.8e}")];
        for l in &lines {
            match l.points[k].as_ref().and_then(|p| p.amplitudes) {
                Some(a) => {
                    for (amp, ph) in a {
                        row.push(format!("{amp:.6e}"));
                        row.push(format!("{ph:.3}"));
                    }
                }
                None => row.extend(std::iter::repeat_n("nan".to_string(), 30)),
            }
        }
        out.push_str(&row.join(" "));
        out.push('\n');
    }
    out
}
