//! Tests of the figures: valid, deterministic SVG for any input.

use super::*;

fn count(svg: &str, needle: &str) -> usize {
    svg.matches(needle).count()
}

fn assert_valid(svg: &str) {
    assert!(svg.starts_with("<svg"), "{}", &svg[..svg.len().min(80)]);
    assert!(svg.trim_end().ends_with("</svg>"));
    assert_eq!(count(svg, "<text"), count(svg, "</text>"));
}

/// All tick-label-like text contents of the SVG.
fn texts(svg: &str) -> Vec<String> {
    svg.split("</text>")
        .filter_map(|chunk| chunk.rsplit_once('>').map(|(_, t)| t.trim().to_string()))
        .filter(|t| !t.is_empty())
        .collect()
}

fn sample_series() -> Vec<Series> {
    vec![
        Series::new(
            "computed",
            vec![(0.0, 3.79), (0.0, -3.79), (1.75, 0.0), (-1.75, 0.0)],
        ),
        Series::new("reference", vec![(0.1, 3.7), (0.1, -3.7)])
            .with_marker(Some(Marker::Cross))
            .with_color(1),
    ]
}

#[test]
fn default_style() {
    let s = PlotStyle::default();
    assert_eq!((s.width, s.height, s.font_family), (720, 480, "sans-serif"));
    assert_eq!(s.palette, OKABE_ITO);
}

#[test]
fn xy_plot_has_title_labels_and_markers() {
    let axes = Axes::new(
        "Frequencies & speeds",
        "rotor speed (rpm)",
        "frequency (Hz)",
    );
    let series = vec![
        Series::new("a", vec![(0.0, 1.0), (100.0, 1.5), (200.0, 2.5)]).with_line(true),
        Series::new("b", vec![(0.0, 2.0), (200.0, 3.0)])
            .with_marker(Some(Marker::Triangle))
            .with_color(2),
    ];
    let svg = xy_plot(&PlotStyle::default(), &axes, &series).unwrap();
    assert_valid(&svg);
    assert!(svg.contains("Frequencies &amp; speeds"));
    assert!(svg.contains("rotor speed (rpm)"));
    assert!(svg.contains("frequency (Hz)"));
    // 3 data circles + 1 legend sample; 2 triangles + 1 legend sample.
    assert_eq!(count(&svg, "<circle"), 4);
    assert_eq!(count(&svg, "<polygon"), 3);
    // One data polyline and its legend sample, besides the tick marks.
    assert!(svg.contains("stroke=\"#0072B2\" stroke-width=\"2\""));
}

#[test]
fn output_is_deterministic() {
    let style = PlotStyle::default();
    let a = complex_plane(&style, "λ", &sample_series()).unwrap();
    let b = complex_plane(&style, "λ", &sample_series()).unwrap();
    assert_eq!(a, b);
    let pts: Vec<(f64, f64, f64)> = (0..20)
        .map(|k| (0.1 * f64::from(k), 1.0, f64::from(k)))
        .collect();
    let a = root_locus(&style, "t", &pts, "p", &sample_series()).unwrap();
    let b = root_locus(&style, "t", &pts, "p", &sample_series()).unwrap();
    assert_eq!(a, b);
    let axes = Axes::new("t", "n", "s").with_log(true, true);
    let s = [Series::new("x", vec![(10.0, 1e-3), (1000.0, 2.0)])];
    assert_eq!(
        xy_plot(&style, &axes, &s).unwrap(),
        xy_plot(&style, &axes, &s).unwrap()
    );
}

#[test]
fn complex_plane_labels_markers_and_zero_axes() {
    let svg = complex_plane(&PlotStyle::default(), "Eigenvalues", &sample_series()).unwrap();
    assert_valid(&svg);
    assert!(svg.contains("Eigenvalues"));
    assert!(svg.contains("Re λ (1/s)"));
    assert!(svg.contains("Im λ (1/s)"));
    assert_eq!(count(&svg, "<circle"), 4 + 1);
    assert_eq!(count(&svg, "<polygon"), 2 + 1);
    // Two zero axes.
    assert_eq!(count(&svg, "stroke=\"#555555\""), 2);
    // Symmetric ranges: "0" is a tick on both axes, and ticks come in ± pairs.
    let t = texts(&svg);
    assert!(t.iter().filter(|s| *s == "0").count() >= 2);
    for s in t.iter().filter(|s| s.starts_with('-')) {
        assert!(t.contains(&s[1..].to_string()), "missing mirror of {s}");
    }
}

#[test]
fn complex_plane_all_zero_and_empty() {
    let style = PlotStyle::default();
    let zero = [Series::new("z", vec![(0.0, 0.0); 3])];
    let svg = complex_plane(&style, "zero", &zero).unwrap();
    assert_valid(&svg);
    assert_eq!(count(&svg, "<circle"), 3 + 1);
    let t = texts(&svg);
    assert!(
        t.contains(&"1".to_string()) && t.contains(&"-1".to_string()),
        "{t:?}"
    );
    let svg = complex_plane(&style, "empty", &[]).unwrap();
    assert_valid(&svg);
    assert_eq!(count(&svg, "<circle"), 0);
    assert!(svg.contains("Re λ (1/s)"));
}

#[test]
fn non_finite_points_are_skipped() {
    let style = PlotStyle::default();
    let s = [Series::new(
        "n",
        vec![
            (1.0, 2.0),
            (f64::NAN, 1.0),
            (f64::INFINITY, 0.0),
            (0.5, f64::NEG_INFINITY),
            (2.0, 3.0),
        ],
    )
    .with_line(true)];
    let svg = xy_plot(&style, &Axes::new("t", "x", "y"), &s).unwrap();
    assert_valid(&svg);
    assert_eq!(count(&svg, "<circle"), 2 + 1);
    let svg = complex_plane(&style, "t", &s).unwrap();
    assert_eq!(count(&svg, "<circle"), 2 + 1);
    let pts = [
        (1.0, 1.0, 0.0),
        (f64::NAN, 0.0, 1.0),
        (0.0, 1.0, f64::NAN),
        (0.5, 0.5, 2.0),
    ];
    let svg = root_locus(&style, "t", &pts, "p", &[]).unwrap();
    assert_eq!(count(&svg, "<circle"), 2);
    let all_nan = [Series::new("n", vec![(f64::NAN, f64::NAN)])];
    assert_valid(&xy_plot(&style, &Axes::default(), &all_nan).unwrap());
}

#[test]
fn empty_xy_plot_is_valid_and_labelled() {
    let svg = xy_plot(&PlotStyle::default(), &Axes::default(), &[]).unwrap();
    assert_valid(&svg);
    // Empty labels fall back to "x" and "y".
    let t = texts(&svg);
    assert!(t.contains(&"x".to_string()) && t.contains(&"y".to_string()));
    assert_eq!(count(&svg, "<circle"), 0);
}

#[test]
fn loglog_axes() {
    let axes = Axes::new("Scaling", "problem size", "time (s)").with_log(true, true);
    let s = [Series::new(
        "t",
        vec![
            (10.0, 1e-4),
            (100.0, 0.01),
            (1000.0, 1.0),
            (-5.0, 1.0),
            (100.0, 0.0),
        ],
    )
    .with_line(true)];
    let svg = xy_plot(&PlotStyle::default(), &axes, &s).unwrap();
    assert_valid(&svg);
    let t = texts(&svg);
    for want in ["10", "100", "1000", "1e-4", "0.01", "1"] {
        assert!(t.contains(&want.to_string()), "missing tick {want}: {t:?}");
    }
    // Non-positive values cannot be shown on a log axis.
    assert_eq!(count(&svg, "<circle"), 3 + 1);
}

#[test]
fn narrow_log_range_uses_125_ticks() {
    let spec = AxisSpec::logarithmic(2f64.log10(), 30f64.log10(), 6, true);
    let labels: Vec<&str> = spec.ticks.iter().map(|t| t.1.as_str()).collect();
    assert_eq!(labels, ["2", "5", "10", "20"]);
    let spec = AxisSpec::logarithmic(2f64.log10(), 3f64.log10(), 6, true);
    assert!(spec.ticks.len() >= 2, "{:?}", spec.ticks);
}

#[test]
fn tick_labels_are_compact() {
    assert_eq!(format_tick(1e-4, 5e-5, true), "1e-4");
    assert_eq!(format_tick(-1.5e-4, 5e-5, true), "-1.5e-4");
    assert_eq!(format_tick(0.30000000000000004, 0.1, false), "0.3");
    assert_eq!(format_tick(-0.0, 0.1, false), "0");
    assert_eq!(format_tick(2.0, 0.5, false), "2");
    assert_eq!(format_tick(250000.0, 50000.0, true), "2.5e5");
    assert_eq!(format_decade_multiple(1, -3), "0.001");
    assert_eq!(format_decade_multiple(2, 5), "2e5");
    for (lo, hi) in [
        (-1.2e-4, 1.2e-4),
        (0.0, 1.0),
        (-4.6, 4.6),
        (0.0, 6e5),
        (1e-7, 3e-7),
        (99.0, 101.0),
    ] {
        let spec = AxisSpec::linear(lo, hi, 6);
        assert!(spec.ticks.len() >= 2, "{lo} {hi}");
        for (_, label) in &spec.ticks {
            assert!(label.len() <= 7, "label {label} for ({lo}, {hi})");
        }
    }
}

#[test]
fn tiny_real_parts_get_their_own_scale() {
    let s = [Series::new("m", vec![(-1e-4, 4.0), (-1e-4, -4.0)])];
    let svg = complex_plane(&PlotStyle::default(), "t", &s).unwrap();
    let t = texts(&svg);
    assert!(t.contains(&"-1e-4".to_string()), "{t:?}");
    // Numerical noise is not magnified.
    let s = [Series::new("m", vec![(1e-15, 4.0), (-1e-15, -4.0)])];
    let svg = complex_plane(&PlotStyle::default(), "t", &s).unwrap();
    assert!(!svg.contains("e-15"));
    // Forced equal aspect.
    let style = PlotStyle::default().with_aspect(Aspect::Equal);
    let s = [Series::new("m", vec![(-1e-4, 4.0), (-1e-4, -4.0)])];
    let svg = complex_plane(&style, "t", &s).unwrap();
    assert!(!svg.contains("e-4"));
}

#[test]
fn root_locus_colour_bar_and_overlays() {
    let pts: Vec<(f64, f64, f64)> = (0..=60)
        .flat_map(|k| {
            let w = 10.0 * f64::from(k);
            let a = 0.5625 - 4.5625 * w / 600.0;
            let r = a.abs().sqrt();
            if a >= 0.0 {
                [(r, 0.0, w), (-r, 0.0, w)]
            } else {
                [(0.0, r, w), (0.0, -r, w)]
            }
        })
        .collect();
    let overlay = Series::new("published", vec![(0.0, 2.0), (0.0, -2.0)])
        .with_marker(Some(Marker::Cross))
        .with_color(1);
    let svg = root_locus(
        &PlotStyle::default(),
        "Locus",
        &pts,
        "rotor speed (rpm)",
        &[overlay],
    )
    .unwrap();
    assert_valid(&svg);
    assert!(svg.contains("Locus") && svg.contains("rotor speed (rpm)"));
    assert!(svg.contains("Re λ (1/s)") && svg.contains("Im λ (1/s)"));
    assert_eq!(count(&svg, "<circle"), pts.len());
    assert_eq!(count(&svg, "<polygon"), 2 + 1);
    assert!(svg.contains("published"));
    // The ends of the colour map appear in the bar; ticks span the parameter range.
    let first = viridis(0.5 / 128.0).to_plotters();
    assert!(svg.contains(&format!(
        "fill=\"#{:02X}{:02X}{:02X}\"",
        first.0, first.1, first.2
    )));
    let t = texts(&svg);
    assert!(
        t.contains(&"0".to_string()) && t.contains(&"600".to_string()),
        "{t:?}"
    );
    // A constant parameter and no points at all are fine.
    let svg = root_locus(&PlotStyle::default(), "c", &[(1.0, 1.0, 5.0)], "p", &[]).unwrap();
    assert_eq!(count(&svg, "<circle"), 1);
    assert_valid(&root_locus(&PlotStyle::default(), "e", &[], "", &[]).unwrap());
}

/// Width of the plot frame (the first black unfilled rectangle).
fn frame_width(svg: &str) -> u32 {
    let line = svg
        .lines()
        .find(|l| l.starts_with("<rect") && l.contains("fill=\"none\" stroke=\"#000000\""))
        .expect("frame");
    let w = line.split("width=\"").nth(1).unwrap();
    w[..w.find('"').unwrap()].parse().unwrap()
}

#[test]
fn legend_outside_right_narrows_the_plot() {
    let series = sample_series();
    let inside = PlotStyle::default();
    let outside = PlotStyle::default().with_legend(LegendPosition::OutsideRight);
    let hidden = PlotStyle::default().with_legend(LegendPosition::Hidden);
    let a = complex_plane(&inside, "t", &series).unwrap();
    let b = complex_plane(&outside, "t", &series).unwrap();
    let c = complex_plane(&hidden, "t", &series).unwrap();
    assert!(frame_width(&b) + 100 < frame_width(&a));
    assert!(b.contains(">\ncomputed\n<") && b.contains(">\nreference\n<"));
    // the hidden legend: no legend text (the series groups keep their data-label)
    assert!(!c.contains(">\ncomputed\n<"));
    assert_eq!(count(&c, "<circle"), 4);
    let pts = [(0.0, 1.0, 0.0), (0.0, -1.0, 1.0)];
    let d = root_locus(&outside, "t", &pts, "p", &series).unwrap();
    assert_valid(&d);
    assert!(d.contains("reference"));
}

#[test]
fn fixed_ranges_clip_and_validate() {
    let style = PlotStyle::default();
    let axes = Axes::new("t", "x", "y")
        .with_x_range(0.0, 1.0)
        .with_y_range(0.0, 1.0);
    let s = [
        Series::new("s", vec![(-1.0, 0.5), (0.5, 0.5), (2.0, 0.5), (0.5, 1e300)]).with_line(true),
    ];
    let svg = xy_plot(&style, &axes, &s).unwrap();
    assert_eq!(count(&svg, "<circle"), 1 + 1);
    let bad = Axes::new("t", "x", "y").with_x_range(1.0, 1.0);
    assert!(matches!(
        xy_plot(&style, &bad, &s),
        Err(PlotError::InvalidRange { axis: "x", .. })
    ));
    let bad = Axes::new("t", "x", "y")
        .with_y_range(0.0, 1.0)
        .with_log(false, true);
    assert!(matches!(
        xy_plot(&style, &bad, &s),
        Err(PlotError::InvalidRange { axis: "y", .. })
    ));
    let tiny = PlotStyle::default().with_size(10, 10);
    assert!(matches!(
        xy_plot(&tiny, &axes, &s),
        Err(PlotError::InvalidStyle(_))
    ));
}

#[test]
fn extreme_values_do_not_panic() {
    let style = PlotStyle::default();
    let s = [Series::new("big", vec![(-1.7e308, 1e-300), (1.7e308, 1e300)]).with_line(true)];
    assert_valid(&xy_plot(&style, &Axes::new("t", "x", "y"), &s).unwrap());
    assert_valid(&xy_plot(&style, &Axes::new("t", "x", "y").with_log(false, true), &s).unwrap());
    assert_valid(&complex_plane(&style, "t", &s).unwrap());
    let flat = [Series::new("f", vec![(1e16, 5.0), (1e16, 5.0)])];
    assert_valid(&xy_plot(&style, &Axes::new("t", "x", "y"), &flat).unwrap());
}

#[test]
fn clipping_keeps_segments_inside() {
    let runs = clipped_runs(
        &[
            Some((-1.0, 0.5)),
            Some((0.5, 0.5)),
            Some((2.0, 0.5)),
            None,
            Some((0.2, 0.2)),
            Some((0.4, 0.4)),
        ],
        (0.0, 1.0),
        (0.0, 1.0),
    );
    assert_eq!(
        runs,
        vec![
            vec![(0.0, 0.5), (0.5, 0.5), (1.0, 0.5)],
            vec![(0.2, 0.2), (0.4, 0.4)]
        ]
    );
    assert!(clip_segment((2.0, 2.0), (3.0, 3.0), (0.0, 1.0), (0.0, 1.0)).is_none());
}

#[test]
fn viridis_ends_and_font_size() {
    assert_eq!(viridis(0.0), Rgb(0x44, 0x01, 0x54));
    assert_eq!(viridis(1.0), Rgb(0xFD, 0xE7, 0x25));
    assert_eq!(viridis(f64::NAN), viridis(0.0));
    assert_eq!(viridis(2.0), viridis(1.0));
    for px in 1..100 {
        let written = format!("font-size=\"{}\"", plotters_font_size(px) / 1.24);
        assert_eq!(tidy_font_sizes(&written), format!("font-size=\"{px}\""));
    }
    assert_eq!(
        tidy_font_sizes("a font-size=\"12.5\" b"),
        "a font-size=\"12.5\" b"
    );
    let style = PlotStyle::default().with_font("serif", 13);
    let svg = xy_plot(&style, &Axes::new("t", "x", "y"), &[]).unwrap();
    assert!(svg.contains("font-size=\"13\"") && svg.contains("font-size=\"16\""));
    assert!(!svg.contains("0000000"), "long float in SVG");
    assert!(svg.contains("font-family=\"serif\""));
}

#[test]
fn dashes_follow_the_line_across_vertices() {
    // 30 px right then 30 px down, dashes 8 on / 4 off
    let pieces = dash_pieces(&[(0, 0), (30, 0), (30, 30)], 8.0, 4.0);
    assert_eq!(pieces[0], vec![(0, 0), (8, 0)]);
    assert_eq!(pieces[1], vec![(12, 0), (20, 0)]);
    // the third dash starts at 24 and turns the corner: 6 px right, 2 px down
    assert_eq!(pieces[2], vec![(24, 0), (30, 0), (30, 2)]);
    assert_eq!(pieces.len(), 5);
    let svg = xy_plot(
        &PlotStyle::default(),
        &Axes::new("t", "x", "y"),
        &[Series::line("ref", vec![(0.0, 0.0), (1.0, 1.0)]).with_dash(true)],
    )
    .unwrap();
    assert_valid(&svg);
    // many short strokes instead of one polyline (plus the legend sample's dashes)
    assert!(
        count(&svg, "<polyline") > 20,
        "{}",
        count(&svg, "<polyline")
    );
}
