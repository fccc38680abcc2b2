//! The figures: learning curves (one per method) with translucent mean ± standard-error bands,
//! optional error bars at a fixed x spacing (as in the paper's Figures 2 and 5), a legend, a title
//! and axis labels, drawn to a PNG and an SVG with the same layout.
//!
//! Drawing is headless: every text uses the bundled DejaVu Sans font, registered with plotters'
//! `ab_glyph` support on first use, so no system font or library is needed. This module only draws;
//! callers compute the curves.

use std::collections::BTreeMap;
use std::fmt::Display;
use std::path::{Path, PathBuf};

use pamdp_font::{FONT_FAMILY, FontError, ensure_font_registered};
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::ExperimentError;

/// Why a figure could not be drawn.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// The figure or a curve cannot be drawn (says which and why).
    #[error("{0}")]
    Input(String),
    /// The plotters backend failed.
    #[error("drawing failed: {0}")]
    Backend(String),
    /// The bundled font could not be registered.
    #[error(transparent)]
    Font(#[from] FontError),
    /// The file could not be written.
    #[error("cannot write the file: {0}")]
    Write(#[from] std::io::Error),
}

/// One method's curve: x, mean, and the standard error (NaN where there is none).
#[derive(Debug, Clone, PartialEq)]
pub struct Curve {
    /// The legend label (the method's name).
    pub label: String,
    /// The x values (training episodes).
    pub x: Vec<f64>,
    /// The across-run mean at each x; NaN points are skipped.
    pub mean: Vec<f64>,
    /// The standard error of the mean at each x; NaN: no band at that point.
    pub se: Vec<f64>,
}

/// A figure's text and axes.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// The caption above the plot.
    pub title: String,
    /// The x axis label.
    pub x_label: String,
    /// The y axis label.
    pub y_label: String,
    /// Fixed y range, or None to fit the data (with a margin).
    pub y_range: Option<(f64, f64)>,
    /// Draw error bars (mean ± se) at multiples of this x spacing, as the paper does (2000 episodes on Goal,
    /// 5000 on Platform), in addition to the shaded band; None: band only.
    pub error_bars_every: Option<f64>,
}

/// The image size in pixels, for both the PNG and the SVG.
const SIZE: (u32, u32) = (1000, 600);
/// Curves with more points than this are thinned for drawing.
const MAX_DRAWN_POINTS: usize = 2000;
/// Curves with at most this many drawn points also get a marker at each point.
const MAX_MARKED_POINTS: usize = 50;
/// The fraction of the data's span added above and below a fitted y range.
const FIT_MARGIN: f64 = 0.05;
/// A fitted x range starts at 0 when its data start within this fraction of their span after it.
const X_ORIGIN_SNAP: f64 = 0.05;
/// Minor grid lines between two labelled ticks.
const MINOR_GRID_LINES: usize = 1;
/// The opacity of the mean ± se bands.
const BAND_OPACITY: f64 = 0.2;
/// The title's font size.
const TITLE_SIZE: u32 = 24;
/// The axis labels' font size.
const AXIS_LABEL_SIZE: u32 = 18;
/// The tick labels' font size.
const TICK_LABEL_SIZE: u32 = 15;
/// The legend labels' font size.
const LEGEND_SIZE: u32 = 16;
/// The width of an error bar's caps, in pixels.
const ERROR_BAR_CAP: u32 = 8;

/// The line colours, one per curve in order (repeating after the last): a ten-colour qualitative
/// palette whose neighbours are easy to tell apart.
const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// The legend corners, in order of preference when several cover the curves equally little.
const LEGEND_CORNERS: [SeriesLabelPosition; 4] = [
    SeriesLabelPosition::UpperLeft,
    SeriesLabelPosition::LowerRight,
    SeriesLabelPosition::UpperRight,
    SeriesLabelPosition::LowerLeft,
];

/// Draws `curves` into `png` (1000×600 px, white background) and `svg` (same layout): one coloured line
/// per curve with a translucent mean ± se band, legend (label per curve), title, axis labels, ticks.
/// Curves longer than ~2000 points are thinned for drawing (keep the first and last points).
///
/// Points whose x or mean is not finite are skipped (the line joins their neighbours); a point whose
/// se is not finite has no band (the band is split there). With a fixed `y_range`, values outside it
/// are drawn at its edge. Errors about the input name the PNG file; a failed write names the file
/// that could not be written.
pub fn draw(figure: &Figure, curves: &[Curve], png: &Path, svg: &Path) -> Result<(), ExperimentError> {
    let at = |path: &Path, cause: PlotError| ExperimentError::Plot { path: PathBuf::from(path), cause };
    ensure_font_registered().map_err(|e| at(png, e.into()))?;
    let plan = Plan::new(figure, curves).map_err(|e| at(png, e))?;
    let svg_text = render_svg(&plan).map_err(|e| at(svg, e))?;
    render_png(&plan, png).map_err(|e| at(png, e))?;
    std::fs::write(svg, svg_text).map_err(|e| at(svg, e.into()))
}

/// Everything needed to draw a figure, checked and in data coordinates.
struct Plan<'a> {
    figure: &'a Figure,
    series: Vec<Series>,
    x_range: (f64, f64),
    y_range: (f64, f64),
}

/// One curve ready to draw: its thinned line, its bands and its error bars. (Plotters clamps every
/// point to the plotting area, so values outside a fixed y range are drawn at its edge.)
struct Series {
    label: String,
    colour: RGBColor,
    line: Vec<(f64, f64)>,
    bands: Vec<Vec<(f64, f64)>>,
    error_bars: Vec<ErrorBarAt>,
}

/// One error bar: from mean - se to mean + se at x.
struct ErrorBarAt {
    x: f64,
    low: f64,
    high: f64,
}

/// A point of a curve with a finite x and mean.
#[derive(Clone, Copy)]
struct Point {
    x: f64,
    mean: f64,
    se: f64,
}

impl Point {
    /// Whether the point has a usable standard error.
    fn has_se(&self) -> bool {
        self.se.is_finite()
    }
}

impl<'a> Plan<'a> {
    /// Checks the input and lays out every curve, or says what is wrong.
    fn new(figure: &'a Figure, curves: &[Curve]) -> Result<Self, PlotError> {
        check_figure(figure)?;
        if curves.is_empty() {
            return Err(PlotError::Input("no curves to draw".to_string()));
        }
        let points: Vec<Vec<Point>> = curves
            .iter()
            .enumerate()
            .map(|(index, curve)| check_curve(index, curve).map(|()| finite_points(curve)))
            .collect::<Result<_, _>>()?;
        if points.iter().all(Vec::is_empty) {
            return Err(PlotError::Input("every curve's values are non-finite: nothing to draw".to_string()));
        }
        let x_range = fitted_x_range(&points);
        let y_range = figure.y_range.unwrap_or_else(|| fitted_y_range(&points));
        let series = curves
            .iter()
            .zip(&points)
            .enumerate()
            .map(|(index, (curve, points))| Series::new(curve, index, points, figure.error_bars_every))
            .collect();
        Ok(Self { figure, series, x_range, y_range })
    }
}

/// Checks the figure's fixed y range and error-bar spacing.
fn check_figure(figure: &Figure) -> Result<(), PlotError> {
    if let Some((low, high)) = figure.y_range
        && !(low.is_finite() && high.is_finite() && low < high)
    {
        return Err(PlotError::Input(format!("the y range ({low}, {high}) must be finite and increasing")));
    }
    if let Some(every) = figure.error_bars_every
        && !(every.is_finite() && every > 0.0)
    {
        return Err(PlotError::Input(format!("the error-bar spacing {every} must be finite and positive")));
    }
    Ok(())
}

/// Checks that a curve has points and that its x, mean and se have the same length.
fn check_curve(index: usize, curve: &Curve) -> Result<(), PlotError> {
    let name = format!("curve {index} ({:?})", curve.label);
    if curve.x.is_empty() {
        return Err(PlotError::Input(format!("{name} has no points")));
    }
    if curve.mean.len() != curve.x.len() || curve.se.len() != curve.x.len() {
        return Err(PlotError::Input(format!(
            "{name} has {} x, {} mean and {} se values (they must be equally many)",
            curve.x.len(),
            curve.mean.len(),
            curve.se.len()
        )));
    }
    Ok(())
}

/// The curve's points with a finite x and mean, in order.
fn finite_points(curve: &Curve) -> Vec<Point> {
    curve
        .x
        .iter()
        .zip(&curve.mean)
        .zip(&curve.se)
        .filter(|((x, mean), _)| x.is_finite() && mean.is_finite())
        .map(|((&x, &mean), &se)| Point { x, mean, se })
        .collect()
}

/// The x range of all points, starting at 0 when the data start just after it (episodes counted
/// from 1); a single x value gets a unit margin on each side.
fn fitted_x_range(points: &[Vec<Point>]) -> (f64, f64) {
    let (low, high) = span(points.iter().flatten().map(|p| p.x));
    if low >= high {
        (low - 1.0, high + 1.0)
    } else if low > 0.0 && low <= (high - low) * X_ORIGIN_SNAP {
        (0.0, high)
    } else {
        (low, high)
    }
}

/// The y range of all means ± se, with a margin; a single y value gets a margin of a tenth of it.
fn fitted_y_range(points: &[Vec<Point>]) -> (f64, f64) {
    let values = points.iter().flatten().flat_map(|p| {
        let se = if p.has_se() { p.se.abs() } else { 0.0 };
        [p.mean - se, p.mean + se]
    });
    let (low, high) = span(values);
    let margin = if low < high { (high - low) * FIT_MARGIN } else { (low.abs() * 0.1).max(0.1) };
    (low - margin, high + margin)
}

/// The smallest and largest of finite `values` (which must not be empty).
fn span(values: impl Iterator<Item = f64>) -> (f64, f64) {
    values.fold((f64::INFINITY, f64::NEG_INFINITY), |(low, high), v| (low.min(v), high.max(v)))
}

/// At most about `MAX_DRAWN_POINTS` of `points`, evenly strided, always keeping the first and last.
fn thinned(points: &[Point]) -> Vec<Point> {
    if points.len() <= MAX_DRAWN_POINTS {
        return points.to_vec();
    }
    let stride = points.len().div_ceil(MAX_DRAWN_POINTS);
    let mut kept: Vec<Point> = points.iter().step_by(stride).copied().collect();
    if !(points.len() - 1).is_multiple_of(stride)
        && let Some(&last) = points.last()
    {
        kept.push(last);
    }
    kept
}

impl Series {
    /// Lays out curve number `index`, whose finite points are `points`.
    fn new(curve: &Curve, index: usize, points: &[Point], bars_every: Option<f64>) -> Self {
        let drawn = thinned(points);
        let line = drawn.iter().map(|p| (p.x, p.mean)).collect();
        let bands = drawn.split(|p| !p.has_se()).filter(|run| run.len() >= 2).map(band_outline).collect();
        let error_bars = bars_every
            .map(|every| {
                error_bar_points(points, every)
                    .into_iter()
                    .map(|p| ErrorBarAt { x: p.x, low: p.mean - p.se, high: p.mean + p.se })
                    .collect()
            })
            .unwrap_or_default();
        Self { label: curve.label.clone(), colour: PALETTE[index % PALETTE.len()], line, bands, error_bars }
    }
}

/// The outline of the mean ± se band over `run` (every point has an se): the upper edge left to
/// right, then the lower edge back.
fn band_outline(run: &[Point]) -> Vec<(f64, f64)> {
    let upper = run.iter().map(|p| (p.x, p.mean + p.se));
    let lower = run.iter().rev().map(|p| (p.x, p.mean - p.se));
    upper.chain(lower).collect()
}

/// For each multiple of `every` within the curve's x span, the point with an se nearest to it
/// (within half a spacing).
fn error_bar_points(points: &[Point], every: f64) -> Vec<Point> {
    let (first, last) = span(points.iter().map(|p| p.x));
    let mut nearest: BTreeMap<i64, (f64, Point)> = BTreeMap::new();
    for point in points.iter().filter(|p| p.has_se()) {
        let multiple = (point.x / every).round();
        let target = multiple * every;
        if target < first || target > last {
            continue;
        }
        let distance = (point.x - target).abs();
        // Saturating: x values beyond i64's range (not episodes) still get a key.
        let key = multiple as i64;
        match nearest.get(&key) {
            Some((best, _)) if *best <= distance => {}
            _ => {
                nearest.insert(key, (distance, *point));
            }
        }
    }
    nearest.into_values().map(|(_, point)| point).collect()
}

/// Draws the plan into an SVG document and returns its text.
fn render_svg(plan: &Plan) -> Result<String, PlotError> {
    let mut text = String::new();
    {
        let root = SVGBackend::with_string(&mut text, SIZE).into_drawing_area();
        render(&root, plan)?;
        root.present().map_err(|e| PlotError::Backend(format!("cannot finish the SVG: {e}")))?;
    }
    Ok(text)
}

/// Draws the plan into the PNG file `png`.
fn render_png(plan: &Plan, png: &Path) -> Result<(), PlotError> {
    let root = BitMapBackend::new(png, SIZE).into_drawing_area();
    render(&root, plan)?;
    root.present().map_err(|e| PlotError::Backend(format!("cannot write the PNG: {e}")))
}

/// A drawing error as a message.
fn describe(error: impl Display) -> PlotError {
    PlotError::Backend(error.to_string())
}

/// A text style in the bundled font.
fn text_style(size: u32) -> TextStyle<'static> {
    TextStyle::from((FONT_FAMILY, size).into_font())
}

/// Draws the whole figure onto `root`: background, axes, bands, error bars, lines, legend.
fn render<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, plan: &Plan) -> Result<(), PlotError> {
    root.fill(&WHITE).map_err(describe)?;
    let (x_low, x_high) = plan.x_range;
    let (y_low, y_high) = plan.y_range;
    let mut chart = ChartBuilder::on(root)
        .caption(&plan.figure.title, text_style(TITLE_SIZE))
        .margin(20)
        .margin_right(40)
        .x_label_area_size(55)
        .y_label_area_size(75)
        .build_cartesian_2d(x_low..x_high, y_low..y_high)
        .map_err(describe)?;
    chart
        .configure_mesh()
        .x_desc(&plan.figure.x_label)
        .y_desc(&plan.figure.y_label)
        .axis_desc_style(text_style(AXIS_LABEL_SIZE))
        .label_style(text_style(TICK_LABEL_SIZE))
        .x_label_formatter(&|x| tick_label(*x))
        .y_label_formatter(&|y| tick_label(*y))
        .bold_line_style(RGBColor(220, 220, 220))
        .light_line_style(RGBColor(242, 242, 242))
        .max_light_lines(MINOR_GRID_LINES)
        .draw()
        .map_err(describe)?;
    for series in &plan.series {
        let fill = series.colour.mix(BAND_OPACITY).filled();
        chart.draw_series(series.bands.iter().map(|band| Polygon::new(band.clone(), fill))).map_err(describe)?;
    }
    let cap_half_width = (x_high - x_low) * f64::from(ERROR_BAR_CAP) / 2.0 / f64::from(plot_width(&chart));
    for series in &plan.series {
        let style = series.colour.stroke_width(1);
        let bars = series.error_bars.iter().flat_map(|bar| error_bar_strokes(bar, cap_half_width));
        chart.draw_series(bars.map(|stroke| PathElement::new(stroke, style))).map_err(describe)?;
    }
    for series in &plan.series {
        draw_line(&mut chart, series)?;
    }
    let corner = legend_corner(root, plan, chart.plotting_area().dim_in_pixel())?;
    chart
        .configure_series_labels()
        .position(corner)
        .label_font(text_style(LEGEND_SIZE))
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(160, 160, 160))
        .draw()
        .map_err(describe)
}

/// The width of the chart's plotting area in pixels (at least 1).
fn plot_width<DB: DrawingBackend>(chart: &Chart<'_, DB>) -> u32 {
    chart.plotting_area().dim_in_pixel().0.max(1)
}

/// The three strokes of an error bar: the vertical bar from low to high and a cap at each end.
fn error_bar_strokes(bar: &ErrorBarAt, cap_half_width: f64) -> [Vec<(f64, f64)>; 3] {
    let cap = |y: f64| vec![(bar.x - cap_half_width, y), (bar.x + cap_half_width, y)];
    [vec![(bar.x, bar.low), (bar.x, bar.high)], cap(bar.low), cap(bar.high)]
}

/// The chart type `render` draws on.
type Chart<'a, DB> =
    ChartContext<'a, DB, Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>>;

/// Draws a series' line (with markers when it has few points) and registers its legend entry.
fn draw_line<DB: DrawingBackend>(chart: &mut Chart<'_, DB>, series: &Series) -> Result<(), PlotError> {
    let colour = series.colour;
    chart
        .draw_series(LineSeries::new(series.line.iter().copied(), colour.stroke_width(2)))
        .map_err(describe)?
        .label(series.label.as_str())
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 22, y)], colour.stroke_width(3)));
    if series.line.len() <= MAX_MARKED_POINTS {
        let markers = series.line.iter().map(|&point| Circle::new(point, 3, colour.filled()));
        chart.draw_series(markers).map_err(describe)?;
    }
    Ok(())
}

/// A tick label: integers without a fractional part, other values with up to three decimals.
fn tick_label(value: f64) -> String {
    if value == value.trunc() && value.abs() < 1e15 {
        format!("{value:.0}")
    } else {
        let text = format!("{value:.3}");
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    }
}

/// The legend corner (of `plot_size` pixels) that covers the fewest curve points.
fn legend_corner<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    plan: &Plan,
    plot_size: (u32, u32),
) -> Result<SeriesLabelPosition, PlotError> {
    let (width, height) = legend_size(root, plan)?;
    let box_width = width / f64::from(plot_size.0.max(1));
    let box_height = height / f64::from(plot_size.1.max(1));
    let samples = normalised_samples(plan);
    let covered = |corner: &SeriesLabelPosition| {
        let (left, bottom) = corner_origin(corner, box_width, box_height);
        samples
            .iter()
            .filter(|(x, y)| *x >= left && *x <= left + box_width && *y >= bottom && *y <= bottom + box_height)
            .count()
    };
    let best = LEGEND_CORNERS.iter().min_by_key(|corner| covered(corner));
    Ok(best.cloned().unwrap_or(SeriesLabelPosition::UpperLeft))
}

/// The estimated legend box size in pixels (as plotters lays it out: labels, sample lines, margins).
fn legend_size<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, plan: &Plan) -> Result<(f64, f64), PlotError> {
    let style = text_style(LEGEND_SIZE);
    let mut widest = 0_u32;
    for series in &plan.series {
        let (width, _) = root.estimate_text_size(&series.label, &style).map_err(describe)?;
        widest = widest.max(width);
    }
    let line_height = f64::from(LEGEND_SIZE) * 1.25;
    let entries = plan.series.len() as f64;
    Ok((f64::from(widest) + 30.0 + 20.0 + 5.0, entries * line_height + 20.0 + 5.0))
}

/// The lower-left corner, in plot fractions (0..1, y up), of a legend box of the given size.
fn corner_origin(corner: &SeriesLabelPosition, box_width: f64, box_height: f64) -> (f64, f64) {
    match corner {
        SeriesLabelPosition::UpperLeft => (0.0, 1.0 - box_height),
        SeriesLabelPosition::UpperRight => (1.0 - box_width, 1.0 - box_height),
        SeriesLabelPosition::LowerRight => (1.0 - box_width, 0.0),
        _ => (0.0, 0.0),
    }
}

/// Points along every line (with points in between, so sparse lines count) and band edge, in plot
/// fractions (0..1, y up).
fn normalised_samples(plan: &Plan) -> Vec<(f64, f64)> {
    const STEPS: usize = 8;
    let (x_low, x_high) = plan.x_range;
    let (y_low, y_high) = plan.y_range;
    let normalise = |(x, y): (f64, f64)| ((x - x_low) / (x_high - x_low), (y - y_low) / (y_high - y_low));
    let mut samples = Vec::new();
    for series in &plan.series {
        for pair in series.line.windows(2) {
            let ((x0, y0), (x1, y1)) = (pair[0], pair[1]);
            samples.extend((0..STEPS).map(|step| {
                let t = step as f64 / STEPS as f64;
                normalise((x0 + t * (x1 - x0), y0 + t * (y1 - y0)))
            }));
        }
        samples.extend(series.line.last().copied().map(normalise));
        samples.extend(series.bands.iter().flatten().copied().map(normalise));
    }
    samples
}

#[cfg(test)]
mod tests {
    use super::*;

    fn points(xs: &[f64]) -> Vec<Point> {
        xs.iter().map(|&x| Point { x, mean: x, se: 0.1 }).collect()
    }

    #[test]
    fn short_curves_are_not_thinned() {
        let all = points(&(0..MAX_DRAWN_POINTS).map(|i| i as f64).collect::<Vec<_>>());
        assert_eq!(thinned(&all).len(), MAX_DRAWN_POINTS);
    }

    #[test]
    fn long_curves_are_thinned_keeping_first_and_last() {
        for n in [2001_usize, 4000, 20_000, 20_001, 123_457] {
            let all = points(&(0..n).map(|i| i as f64).collect::<Vec<_>>());
            let kept = thinned(&all);
            assert!(kept.len() <= MAX_DRAWN_POINTS + 1, "{n}: {}", kept.len());
            assert!(kept.len() >= MAX_DRAWN_POINTS / 2, "{n}: {}", kept.len());
            assert_eq!(kept.first().map(|p| p.x), Some(0.0));
            assert_eq!(kept.last().map(|p| p.x), Some((n - 1) as f64));
            assert!(kept.windows(2).all(|w| w[0].x < w[1].x), "{n}: not increasing");
        }
    }

    #[test]
    fn non_finite_means_and_xs_are_skipped() {
        let curve = Curve {
            label: "a".into(),
            x: vec![1.0, 2.0, f64::NAN, 4.0],
            mean: vec![0.1, f64::NAN, 0.3, f64::INFINITY],
            se: vec![0.0; 4],
        };
        let kept: Vec<f64> = finite_points(&curve).iter().map(|p| p.x).collect();
        assert_eq!(kept, vec![1.0]);
    }

    #[test]
    fn error_bars_sit_at_the_nearest_point_to_each_multiple() {
        let mut all = points(&(1..=10_000).map(f64::from).collect::<Vec<_>>());
        all[1999].se = f64::NAN; // x = 2000 has no se: its neighbour takes the bar
        let xs: Vec<f64> = error_bar_points(&all, 2000.0).iter().map(|p| p.x).collect();
        assert_eq!(xs.len(), 5);
        assert!(xs[0] == 1999.0 || xs[0] == 2001.0, "{xs:?}");
        assert_eq!(&xs[1..], &[4000.0, 6000.0, 8000.0, 10_000.0]);
    }

    #[test]
    fn sparse_points_far_from_multiples_still_get_the_nearest_bar() {
        let all = points(&[0.0, 900.0, 3100.0]);
        let xs: Vec<f64> = error_bar_points(&all, 1000.0).iter().map(|p| p.x).collect();
        assert_eq!(xs, vec![0.0, 900.0, 3100.0]);
    }

    #[test]
    fn bands_split_where_se_is_missing() {
        let mut run = points(&[1.0, 2.0, 3.0, 4.0, 5.0]);
        run[2].se = f64::NAN;
        let bands: Vec<_> = run.split(|p| !p.has_se()).filter(|r| r.len() >= 2).map(band_outline).collect();
        assert_eq!(bands.len(), 2);
        assert_eq!(bands[0], vec![(1.0, 1.1), (2.0, 2.1), (2.0, 1.9), (1.0, 0.9)]);
    }

    #[test]
    fn fitted_ranges_cover_the_data_with_a_margin() {
        let all = vec![points(&[0.0, 10.0])];
        let (low, high) = fitted_y_range(&all);
        assert!(low < -0.1 && high > 10.1, "{low} {high}");
        assert!(low > -1.0 && high < 11.0, "{low} {high}");
        assert_eq!(fitted_x_range(&all), (0.0, 10.0));
        assert_eq!(fitted_x_range(&[points(&[1.0, 20_000.0])]), (0.0, 20_000.0));
        assert_eq!(fitted_x_range(&[points(&[5000.0, 20_000.0])]), (5000.0, 20_000.0));
        assert_eq!(fitted_x_range(&[points(&[-3.0, 20.0])]), (-3.0, 20.0));
        let single = vec![vec![Point { x: 5.0, mean: 0.3, se: f64::NAN }]];
        assert_eq!(fitted_x_range(&single), (4.0, 6.0));
        let (low, high) = fitted_y_range(&single);
        assert!(low < 0.3 && high > 0.3, "{low} {high}");
    }

    #[test]
    fn tick_labels_are_short() {
        assert_eq!(tick_label(20_000.0), "20000");
        assert_eq!(tick_label(0.25), "0.25");
        assert_eq!(tick_label(0.1 + 0.2), "0.3");
        assert_eq!(tick_label(-1.5), "-1.5");
    }

    #[test]
    fn the_palette_has_distinct_colours() {
        for (i, a) in PALETTE.iter().enumerate() {
            for b in &PALETTE[i + 1..] {
                let distance = (i32::from(a.0) - i32::from(b.0)).abs()
                    + (i32::from(a.1) - i32::from(b.1)).abs()
                    + (i32::from(a.2) - i32::from(b.2)).abs();
                assert!(distance > 60, "{a:?} {b:?}");
            }
        }
    }

    #[test]
    fn the_legend_avoids_the_curves() {
        let figure = Figure {
            title: String::new(),
            x_label: String::new(),
            y_label: String::new(),
            y_range: None,
            error_bars_every: None,
        };
        // A falling diagonal leaves the upper right and lower left free; a rising one the others.
        let falling = Curve { label: "m".into(), x: vec![0.0, 1.0], mean: vec![1.0, 0.0], se: vec![f64::NAN; 2] };
        let rising = Curve { label: "m".into(), x: vec![0.0, 1.0], mean: vec![0.0, 1.0], se: vec![f64::NAN; 2] };
        let plan = Plan::new(&figure, &[falling]).unwrap_or_else(|e| panic!("{e}"));
        let samples = normalised_samples(&plan);
        let upper_left = samples.iter().filter(|(x, y)| *x < 0.2 && *y > 0.8).count();
        assert!(upper_left > 0);
        let rising_plan = Plan::new(&figure, &[rising]).unwrap_or_else(|e| panic!("{e}"));
        let mut text = String::new();
        let root = SVGBackend::with_string(&mut text, SIZE).into_drawing_area();
        assert!(ensure_font_registered().is_ok());
        let corner = legend_corner(&root, &plan, (800, 450)).unwrap_or_else(|e| panic!("{e}"));
        assert!(matches!(corner, SeriesLabelPosition::UpperRight | SeriesLabelPosition::LowerLeft));
        let corner = legend_corner(&root, &rising_plan, (800, 450)).unwrap_or_else(|e| panic!("{e}"));
        assert!(matches!(corner, SeriesLabelPosition::UpperLeft));
    }
}
