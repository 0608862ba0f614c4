//! Writes sample figures of every plot kind to `target/plots_demo/*.svg`
//! (or to the directory given as the first argument).

use std::path::PathBuf;

use rotorfrm::report::plots::{
    complex_plane, root_locus, xy_plot, Axes, Marker, PlotError, PlotStyle, Series,
};

const HELP: &str = "plots_demo — write sample figures of every plot kind

USAGE: cargo run --release --example plots_demo -- [DIR]

  DIR      output directory (default: target/plots_demo in the crate root)
  --help   this text";

fn main() -> Result<(), Box<dyn std::error::Error>> {
    if std::env::args().skip(1).any(|a| a == "--help" || a == "-h") {
        println!("{HELP}");
        return Ok(());
    }
    let dir = std::env::args_os()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target/plots_demo"));
    std::fs::create_dir_all(&dir)?;
    let style = PlotStyle::default();

    let figures: Vec<(&str, Result<String, PlotError>)> = vec![
        ("complex_plane", complex_plane_demo(&style)),
        ("complex_plane_small_real", small_real_demo(&style)),
        (
            "complex_plane_zero",
            complex_plane(
                &style,
                "All eigenvalues at the origin",
                &[Series::new("λ", vec![(0.0, 0.0), (0.0, 0.0)])],
            ),
        ),
        ("root_locus", root_locus_demo(&style)),
        ("xy_lines", xy_demo(&style)),
        ("xy_loglog", loglog_demo(&style)),
        (
            "xy_empty",
            xy_plot(&style, &Axes::new("No data", "x", "y"), &[]),
        ),
    ];
    for (name, svg) in figures {
        let path = dir.join(format!("{name}.svg"));
        std::fs::write(&path, svg?)?;
        println!("wrote {}", path.display());
    }
    Ok(())
}

fn complex_plane_demo(style: &PlotStyle) -> Result<String, PlotError> {
    let computed = Series::new(
        "computed",
        vec![(0.0, 3.79), (0.0, -3.79), (1.75, 0.0), (-1.75, 0.0)],
    );
    let reference = Series::new(
        "reference",
        vec![(0.0, 3.79), (0.0, -3.79), (1.75, 0.0), (-1.75, 0.0)],
    )
    .with_marker(Some(Marker::HollowCircle))
    .with_color(1);
    complex_plane(style, "Eigenvalues at 300 rpm", &[computed, reference])
}

fn small_real_demo(style: &PlotStyle) -> Result<String, PlotError> {
    let s = Series::new(
        "lightly damped",
        vec![(-1e-4, 4.0), (-1e-4, -4.0), (-2.5e-5, 1.2), (-2.5e-5, -1.2)],
    )
    .with_marker(Some(Marker::Cross));
    complex_plane(style, "Lightly damped modes", &[s])
}

fn root_locus_demo(style: &PlotStyle) -> Result<String, PlotError> {
    // λ² = a(Ω): a pair on the real axis (±0.75) that meets at 0 and moves to ±2i.
    let lambda = |omega: f64| {
        let a = 0.5625 - 4.5625 * omega / 600.0;
        if a >= 0.0 {
            [(a.sqrt(), 0.0), (-a.sqrt(), 0.0)]
        } else {
            [(0.0, (-a).sqrt()), (0.0, -(-a).sqrt())]
        }
    };
    let mut points = Vec::new();
    for k in 0..=60 {
        let omega = 10.0 * f64::from(k);
        for (re, im) in lambda(omega) {
            points.push((re, im, omega));
        }
    }
    let reference: Vec<(f64, f64)> = [0.0, 150.0, 450.0, 600.0]
        .iter()
        .flat_map(|&w| lambda(w))
        .collect();
    let overlay = Series::new("published (reference)", reference)
        .with_marker(Some(Marker::Cross))
        .with_color(1);
    root_locus(
        style,
        "Root locus of the free rotation mode",
        &points,
        "rotor speed (rpm)",
        &[overlay],
    )
}

fn xy_demo(style: &PlotStyle) -> Result<String, PlotError> {
    let speeds: Vec<f64> = (0..=12).map(|k| 50.0 * f64::from(k)).collect();
    let series = (0..3)
        .map(|m| {
            let f0 = 1.0 + f64::from(m) * 1.4;
            Series::new(
                format!("mode {}", m + 1),
                speeds
                    .iter()
                    .map(|&w| (w, f0 + 0.002 * f64::from(m + 1) * w))
                    .collect(),
            )
            .with_line(true)
            .with_marker(Some(
                [Marker::Circle, Marker::Square, Marker::Triangle][m as usize],
            ))
            .with_color(m as usize)
        })
        .collect::<Vec<_>>();
    xy_plot(
        style,
        &Axes::new(
            "Natural frequencies versus rotor speed",
            "rotor speed (rpm)",
            "frequency (Hz)",
        ),
        &series,
    )
}

fn loglog_demo(style: &PlotStyle) -> Result<String, PlotError> {
    let sizes = [12.0, 24.0, 48.0, 96.0, 192.0, 384.0, 768.0, 1536.0];
    let dense = Series::new(
        "dense QZ",
        sizes.iter().map(|&n: &f64| (n, 2e-8 * n.powi(3))).collect(),
    )
    .with_line(true);
    let sparse = Series::new(
        "shift-invert",
        sizes
            .iter()
            .map(|&n: &f64| (n, 3e-6 * n.powf(1.3)))
            .collect(),
    )
    .with_line(true)
    .with_marker(Some(Marker::Square))
    .with_color(1);
    let slope =
        Series::line("O(n³)", vec![(10.0, 1e-5), (2000.0, 1e-5 * 200f64.powi(3))]).with_color(6);
    xy_plot(
        style,
        &Axes::new("Solver time", "problem size n (DOF)", "wall time (s)").with_log(true, true),
        &[dense, sparse, slope],
    )
}
