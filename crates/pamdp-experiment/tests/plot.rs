//! The figures: both files are written, decode, carry every text, and bad input is refused with an
//! error naming the file.

use std::path::{Path, PathBuf};
use std::time::Instant;

use pamdp_experiment::ExperimentError;
use pamdp_experiment::plot::{Curve, Figure, draw};

/// A rising learning curve of `n` points (x = 1..=n) levelling off at `level`, with a shrinking se.
fn learning_curve(label: &str, n: usize, level: f64, rate: f64) -> Curve {
    let x: Vec<f64> = (1..=n).map(|i| i as f64).collect();
    let mean = x.iter().map(|&x| level * (1.0 - (-x / rate).exp())).collect();
    let se = x.iter().map(|&x| 0.04 / (1.0 + x / rate).sqrt()).collect();
    Curve { label: label.to_string(), x, mean, se }
}

fn goal_figure() -> Figure {
    Figure {
        title: "Goal domain: goal scoring probability".to_string(),
        x_label: "Training episodes".to_string(),
        y_label: "Goal probability".to_string(),
        y_range: Some((0.0, 0.475)),
        error_bars_every: Some(2000.0),
    }
}

struct Outputs {
    _dir: tempfile::TempDir,
    png: PathBuf,
    svg: PathBuf,
}

fn outputs() -> Outputs {
    let dir = tempfile::tempdir().unwrap_or_else(|e| panic!("tempdir: {e}"));
    let png = dir.path().join("figure.png");
    let svg = dir.path().join("figure.svg");
    Outputs { _dir: dir, png, svg }
}

fn draw_ok(figure: &Figure, curves: &[Curve]) -> Outputs {
    let out = outputs();
    draw(figure, curves, &out.png, &out.svg).unwrap_or_else(|e| panic!("draw failed: {e}"));
    out
}

fn decode_png(path: &Path) -> image::RgbImage {
    image::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display())).to_rgb8()
}

/// Every text node of the SVG, joined by newlines (the SVG must parse).
fn svg_texts(path: &Path) -> String {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let document = roxmltree::Document::parse(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    document.descendants().filter(|node| node.is_text()).filter_map(|node| node.text()).collect::<Vec<_>>().join("\n")
}

fn non_white_pixels(image: &image::RgbImage) -> usize {
    image.pixels().filter(|p| p.0 != [255, 255, 255]).count()
}

/// Whether some pixel is within a small distance of `rgb` (a line colour drawn opaque).
fn has_colour(image: &image::RgbImage, rgb: [u8; 3]) -> bool {
    image.pixels().any(|p| p.0.iter().zip(rgb).all(|(&a, b)| a.abs_diff(b) <= 12))
}

fn assert_plot_error(result: Result<(), ExperimentError>, expected: &Path, what: &str) {
    match result {
        Err(err @ ExperimentError::Plot { .. }) => {
            let ExperimentError::Plot { path, cause } = &err else { unreachable!() };
            assert_eq!(path, expected, "{what}: {cause}");
            println!("{what}: {err}");
        }
        other => panic!("{what}: expected a Plot error naming {}, got {other:?}", expected.display()),
    }
}

#[test]
fn three_long_curves_draw_to_png_and_svg_with_every_text() {
    let curves = [
        learning_curve("Q-PAMDP(1)", 20_000, 0.35, 3000.0),
        learning_curve("Q-PAMDP(∞)", 20_000, 0.33, 5000.0),
        learning_curve("eNAC", 20_000, 0.15, 4000.0),
    ];
    let figure = goal_figure();
    let out = outputs();
    let start = Instant::now();
    draw(&figure, &curves, &out.png, &out.svg).unwrap_or_else(|e| panic!("draw failed: {e}"));
    println!("drawing 3 curves × 20 000 points (PNG + SVG) took {:?}", start.elapsed());

    let image = decode_png(&out.png);
    assert_eq!(image.dimensions(), (1000, 600));
    assert_eq!(image.get_pixel(0, 0).0, [255, 255, 255], "white background");
    assert!(non_white_pixels(&image) > 10_000, "the PNG is (nearly) all white");
    for rgb in [[31, 119, 180], [255, 127, 14], [44, 160, 44]] {
        assert!(has_colour(&image, rgb), "no line drawn in {rgb:?}");
    }

    let texts = svg_texts(&out.svg);
    for expected in [&figure.title, &figure.x_label, &figure.y_label] {
        assert!(texts.contains(expected.as_str()), "the SVG lacks {expected:?}");
    }
    for curve in &curves {
        assert!(texts.lines().any(|line| line == curve.label), "the SVG lacks the legend label {:?}", curve.label);
    }
    assert!(texts.lines().any(|line| line == "20000"), "the SVG lacks the x tick 20000: {texts}");
    let svg = std::fs::read_to_string(&out.svg).unwrap_or_else(|e| panic!("{e}"));
    assert!(svg.contains("DejaVu Sans"), "the SVG text does not use the bundled font");
}

#[test]
fn fixed_and_fitted_y_ranges_both_work() {
    let curves = [learning_curve("a", 500, 2.0, 100.0), learning_curve("b", 500, -1.0, 50.0)];
    let fixed = Figure { y_range: Some((-5.0, 5.0)), error_bars_every: Some(100.0), ..goal_figure() };
    let fitted = Figure { y_range: None, ..fixed.clone() };
    let fixed_out = draw_ok(&fixed, &curves);
    let fitted_out = draw_ok(&fitted, &curves);
    let fixed_texts = svg_texts(&fixed_out.svg);
    let fitted_texts = svg_texts(&fitted_out.svg);
    assert!(fixed_texts.lines().any(|l| l == "-4" || l == "-5"), "no fixed-range tick: {fixed_texts}");
    assert!(!fitted_texts.lines().any(|l| l == "-4" || l == "-5"), "the fitted range is too wide: {fitted_texts}");
    assert_ne!(decode_png(&fixed_out.png), decode_png(&fitted_out.png));
}

#[test]
fn values_outside_a_fixed_range_stay_inside_the_plot() {
    // The whole curve lies below the range: it is drawn along the x axis (plotters clamps points to the
    // plotting area), not in the tick labels or off the image.
    let low = Curve { label: "low".into(), x: vec![0.0, 1.0, 2.0], mean: vec![-0.5; 3], se: vec![0.01; 3] };
    let figure = Figure { y_range: Some((0.0, 1.0)), error_bars_every: None, ..goal_figure() };
    let out = draw_ok(&figure, &[low]);
    let image = decode_png(&out.png);
    let blue_rows: Vec<u32> =
        image.enumerate_pixels().filter(|(_, _, p)| p.0 == [31, 119, 180]).map(|(_, y, _)| y).collect();
    let lowest = blue_rows.iter().max().copied().unwrap_or(0);
    assert!(lowest > 400, "the line is not drawn along the x axis (lowest blue row {lowest})");
    assert!(lowest < 600 - 55, "the line is drawn below the plot, at row {lowest}");
}

#[test]
fn a_single_point_curve_works() {
    let single = Curve { label: "once".into(), x: vec![1000.0], mean: vec![0.2], se: vec![0.05] };
    for y_range in [None, Some((0.0, 0.475))] {
        let out = draw_ok(&Figure { y_range, ..goal_figure() }, std::slice::from_ref(&single));
        assert!(has_colour(&decode_png(&out.png), [31, 119, 180]), "the single point is not drawn");
        assert!(svg_texts(&out.svg).lines().any(|l| l == "once"));
    }
}

#[test]
fn curves_with_nan_se_and_nan_means_work() {
    let mut partial = learning_curve("partial se", 3000, 0.3, 500.0);
    for i in (0..3000).step_by(7) {
        partial.se[i] = f64::NAN;
    }
    partial.mean[10] = f64::NAN;
    partial.mean[2999] = f64::NAN;
    let mut no_se = learning_curve("no se", 3000, 0.2, 500.0);
    no_se.se = vec![f64::NAN; 3000];
    let all_nan =
        Curve { label: "never evaluated".into(), x: vec![1.0, 2.0], mean: vec![f64::NAN; 2], se: vec![f64::NAN; 2] };
    for y_range in [None, Some((0.0, 0.475))] {
        let out = draw_ok(&Figure { y_range, ..goal_figure() }, &[partial.clone(), no_se.clone(), all_nan.clone()]);
        assert!(non_white_pixels(&decode_png(&out.png)) > 5_000);
        let texts = svg_texts(&out.svg);
        assert!(texts.lines().any(|l| l == "no se") && texts.lines().any(|l| l == "never evaluated"));
    }
}

#[test]
fn more_curves_than_palette_colours_work() {
    let curves: Vec<Curve> =
        (0..12).map(|i| learning_curve(&format!("method {i}"), 200, 0.03 * f64::from(i), 50.0)).collect();
    let out = draw_ok(&Figure { y_range: None, ..goal_figure() }, &curves);
    let texts = svg_texts(&out.svg);
    assert!(curves.iter().all(|c| texts.lines().any(|l| l == c.label)));
}

#[test]
fn bad_input_is_a_plot_error_naming_the_png() {
    let good = learning_curve("good", 10, 0.3, 5.0);
    let empty = Curve { label: "empty".into(), x: vec![], mean: vec![], se: vec![] };
    let short_mean = Curve { mean: vec![0.1; 9], ..good.clone() };
    let short_se = Curve { se: vec![0.1; 11], ..good.clone() };
    let non_finite =
        Curve { label: "nan".into(), x: vec![1.0, f64::NAN], mean: vec![f64::NAN, 0.5], se: vec![0.1, 0.1] };
    let inf_x = Curve { label: "inf".into(), x: vec![f64::INFINITY], mean: vec![0.5], se: vec![0.1] };
    let cases: [(&str, Figure, Vec<Curve>); 8] = [
        ("no curves", goal_figure(), vec![]),
        ("a curve with no points", goal_figure(), vec![good.clone(), empty]),
        ("mean shorter than x", goal_figure(), vec![short_mean]),
        ("se longer than x", goal_figure(), vec![good.clone(), short_se]),
        ("all values non-finite", goal_figure(), vec![non_finite, inf_x]),
        ("an empty y range", Figure { y_range: Some((0.5, 0.5)), ..goal_figure() }, vec![good.clone()]),
        ("a NaN y range", Figure { y_range: Some((f64::NAN, 1.0)), ..goal_figure() }, vec![good.clone()]),
        ("a zero error-bar spacing", Figure { error_bars_every: Some(0.0), ..goal_figure() }, vec![good]),
    ];
    for (what, figure, curves) in cases {
        let out = outputs();
        assert_plot_error(draw(&figure, &curves, &out.png, &out.svg), &out.png, what);
        assert!(!out.png.exists() && !out.svg.exists(), "{what}: a file was written");
    }
}

#[test]
fn unwritable_outputs_are_plot_errors_naming_the_file() {
    let curves = [learning_curve("good", 10, 0.3, 5.0)];
    let out = outputs();
    let missing = out.png.with_file_name("missing-directory");
    let bad_png = missing.join("figure.png");
    let bad_svg = missing.join("figure.svg");
    assert_plot_error(draw(&goal_figure(), &curves, &bad_png, &out.svg), &bad_png, "unwritable PNG");
    assert_plot_error(draw(&goal_figure(), &curves, &out.png, &bad_svg), &bad_svg, "unwritable SVG");
}
