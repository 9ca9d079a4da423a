//! Plots: stacked time-series panels, rendered to SVG text or PNG bytes with an embedded font
//! (DejaVu Sans), so that no system font library is needed.

use std::cell::Cell;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::error::{Error, Result};

#[cfg_attr(target_arch = "wasm32", allow(dead_code))]
static FONT: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");
const FAMILY: &str = "sans-serif";

/// Colours used for series, in order.
pub const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(140, 86, 75),
    RGBColor(23, 190, 207),
    RGBColor(127, 127, 127),
];

/// One line in a panel.
#[derive(Debug, Clone)]
pub struct Series<'a> {
    /// Legend text; an empty label draws no legend.
    pub label: String,
    /// Values, one per x.
    pub values: &'a [f64],
    /// Scale applied before drawing (e.g. 1e-3 for W → kW).
    pub scale: f64,
}

impl<'a> Series<'a> {
    /// A line with its legend text (empty for none) and a scale applied before drawing.
    pub fn new(label: &str, values: &'a [f64], scale: f64) -> Self {
        Self {
            label: label.to_string(),
            values,
            scale,
        }
    }
}

/// One set of axes.
#[derive(Debug, Clone)]
pub struct Panel<'a> {
    /// Y-axis label, with unit.
    pub y_label: String,
    /// Lines drawn in this panel.
    pub series: Vec<Series<'a>>,
    /// Draw only this span of x (a zoomed view), labelled on its own x axis; `None` for all.
    pub x_window: Option<(f64, f64)>,
}

impl<'a> Panel<'a> {
    /// Axes over the figure's whole x range.
    pub fn new(y_label: &str, series: Vec<Series<'a>>) -> Self {
        Self {
            y_label: y_label.to_string(),
            series,
            x_window: None,
        }
    }
}

/// A figure: panels stacked over a shared x axis.
#[derive(Debug, Clone)]
pub struct Figure<'a> {
    /// File stem (`battery_error` → `battery_error.svg`, `battery_error.png`).
    pub name: String,
    /// Title drawn at the top.
    pub title: String,
    /// X-axis label, with unit.
    pub x_label: String,
    /// X values shared by all series.
    pub x: &'a [f64],
    /// Panels, top to bottom.
    pub panels: Vec<Panel<'a>>,
}

/// Something that draws itself on a plotters drawing area: a [`Figure`] of time series, or one
/// of the charts in [`super::charts`]. [`to_svg`] and [`to_png`] render any of them.
pub trait Chart {
    /// File stem.
    fn name(&self) -> &str;
    /// Width and height in pixels.
    fn size(&self) -> (u32, u32);
    /// Draws the chart.
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>>;
}

fn plot_error(name: &str, e: impl std::fmt::Display) -> Error {
    Error::Plot {
        name: name.to_string(),
        message: e.to_string(),
    }
}

/// Renders a chart as an SVG document.
pub fn to_svg(chart: &impl Chart) -> Result<String> {
    register_font();
    let mut text = String::new();
    {
        let root = SVGBackend::with_string(&mut text, chart.size()).into_drawing_area();
        chart.draw(&root).map_err(|e| plot_error(chart.name(), e))?;
        root.present().map_err(|e| plot_error(chart.name(), e))?;
    }
    Ok(text)
}

/// How thick lines are drawn. A vector backend strokes a polyline (its viewer joins the
/// segments within a miter limit); a raster one gets a brush: the line drawn one pixel wide at
/// each offset of a square of the line's width, so that no join reaches beyond half the width
/// from the data (plotters' raster polylines join thick segments with unlimited miters, which at
/// a sharp corner spike far past the data).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Pen {
    Stroke,
    Brush,
}

thread_local! {
    /// The pen of the rendering under way on this thread ([`to_png`] sets the brush).
    static PEN: Cell<Pen> = const { Cell::new(Pen::Stroke) };
}

/// Renders a chart as a PNG image (text drawn with the embedded font).
pub fn to_png(chart: &impl Chart) -> Result<Vec<u8>> {
    to_png_with(chart, Pen::Brush)
}

fn to_png_with(chart: &impl Chart, pen: Pen) -> Result<Vec<u8>> {
    register_font();
    let (w, h) = chart.size();
    let err = |e: &dyn std::fmt::Display| plot_error(chart.name(), e);
    let mut pixels = vec![0u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut pixels, (w, h)).into_drawing_area();
        let before = PEN.with(|p| p.replace(pen));
        let drawn = chart.draw(&root);
        PEN.with(|p| p.set(before));
        drawn.map_err(|e| err(&e))?;
        root.present().map_err(|e| err(&e))?;
    }
    let mut out = Vec::new();
    let mut encoder = png::Encoder::new(&mut out, w, h);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder.write_header().map_err(|e| err(&e))?;
    writer.write_image_data(&pixels).map_err(|e| err(&e))?;
    writer.finish().map_err(|e| err(&e))?;
    Ok(out)
}

/// The font family registered for all charts.
pub const FONT_FAMILY: &str = FAMILY;

impl Figure<'_> {
    /// Renders the figure as an SVG document.
    pub fn to_svg(&self) -> Result<String> {
        to_svg(self)
    }

    /// Renders the figure as a PNG image.
    pub fn to_png(&self) -> Result<Vec<u8>> {
        to_png(self)
    }
}

impl Chart for Figure<'_> {
    fn name(&self) -> &str {
        &self.name
    }

    fn size(&self) -> (u32, u32) {
        (1000, 70 + 260 * self.panels.len() as u32)
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        root.fill(&WHITE)?;
        // 30 px, or smaller where the title would not fit in 95 % of the width.
        let width = root.dim_in_pixel().0;
        let size = super::charts::fitted_title_size(root, &self.title, 30, width * 19 / 20)?;
        let root = root.titled(&self.title, (FAMILY, size).into_font())?;
        let areas = root.split_evenly((self.panels.len(), 1));
        let full = padded_range(self.x.iter().copied(), 0.0);
        for (k, (area, panel)) in areas.iter().zip(&self.panels).enumerate() {
            let (x0, x1) = panel.x_window.unwrap_or(full);
            let (i0, i1) = match panel.x_window {
                Some((a, b)) => (
                    self.x.partition_point(|&v| v < a),
                    self.x.partition_point(|&v| v <= b),
                ),
                None => (0, self.x.len()),
            };
            let lines: Vec<Vec<(f64, f64)>> = panel
                .series
                .iter()
                .map(|s| {
                    decimate(
                        &self.x[i0..i1],
                        &s.values[i0.min(s.values.len())..i1.min(s.values.len())],
                        s.scale,
                        2400,
                    )
                })
                .collect();
            let (y0, y1) = padded_range(lines.iter().flatten().map(|p| p.1), 0.06);
            let last = k + 1 == self.panels.len()
                || panel.x_window.is_some()
                || self.panels[k + 1].x_window.is_some();
            let mut chart = ChartBuilder::on(area)
                .margin(12)
                .margin_right(28)
                .x_label_area_size(if last { 46 } else { 28 })
                .y_label_area_size(90)
                .build_cartesian_2d(x0..x1, y0..y1)?;
            let mut mesh = chart.configure_mesh();
            let tick = |v: &f64| tick_label(*v);
            mesh.y_desc(panel.y_label.as_str())
                .x_labels(11)
                .y_labels(7)
                .x_label_formatter(&tick)
                .y_label_formatter(&tick)
                .label_style((FAMILY, 18))
                .axis_desc_style((FAMILY, 20))
                .light_line_style(RGBColor(246, 246, 246))
                .bold_line_style(RGBColor(220, 220, 220));
            if last {
                mesh.x_desc(self.x_label.as_str());
            }
            mesh.draw()?;
            if y0 < 0.0 && y1 > 0.0 {
                chart.draw_series(LineSeries::new([(x0, 0.0), (x1, 0.0)], BLACK.mix(0.5)))?;
            }
            let mut any_label = false;
            for (i, (series, line)) in panel.series.iter().zip(lines).enumerate() {
                let color = PALETTE[i % PALETTE.len()];
                // With several lines, the first is drawn wide and pale underneath, so that a line
                // that lies on it (achieved speed on target speed) leaves it visible.
                let (shade, width) = if i == 0 && panel.series.len() > 1 {
                    (pale(color), 5)
                } else {
                    (color, 2)
                };
                let drawn = match PEN.with(Cell::get) {
                    Pen::Stroke => {
                        chart.draw_series(LineSeries::new(line, shade.stroke_width(width)))?
                    }
                    Pen::Brush => {
                        // One data unit in pixels, to offset the line by whole pixels.
                        let (pw, ph) = chart.plotting_area().dim_in_pixel();
                        let dx = (x1 - x0) / f64::from(pw.max(1));
                        let dy = (y1 - y0) / f64::from(ph.max(1));
                        let w = i32::try_from(width).unwrap_or(2);
                        let offsets = (0..w).flat_map(|a| (0..w).map(move |b| (a, b)));
                        let mut drawn = None;
                        for (a, b) in offsets {
                            let (ox, oy) = (
                                f64::from(2 * a - w + 1) / 2.0,
                                f64::from(2 * b - w + 1) / 2.0,
                            );
                            let moved = line.iter().map(|&(x, y)| (x + ox * dx, y + oy * dy));
                            drawn = Some(
                                chart.draw_series(LineSeries::new(moved, shade.stroke_width(1)))?,
                            );
                        }
                        match drawn {
                            Some(d) => d,
                            None => {
                                chart.draw_series(LineSeries::new(line, shade.stroke_width(1)))?
                            }
                        }
                    }
                };
                if !series.label.is_empty() {
                    any_label = true;
                    // The legend's swatch in the line's own colour (pale for the wide first line).
                    drawn.label(series.label.as_str()).legend(move |(x, y)| {
                        PathElement::new([(x, y), (x + 20, y)], shade.stroke_width(3))
                    });
                }
            }
            if any_label {
                chart
                    .configure_series_labels()
                    .position(SeriesLabelPosition::UpperRight)
                    .background_style(WHITE.mix(0.85))
                    .border_style(RGBColor(180, 180, 180))
                    .label_font((FAMILY, 18))
                    .draw()?;
            }
        }
        Ok(())
    }
}

/// A colour mixed with white (45 % of it): the wide first line's, opaque, so that the brush's
/// overlapping passes do not darken it.
fn pale(c: RGBColor) -> RGBColor {
    let mix = |v: u8| (0.45 * f64::from(v) + 0.55 * 255.0).round() as u8;
    RGBColor(mix(c.0), mix(c.1), mix(c.2))
}

fn register_font() {
    // The browser draws its own charts: plotters has no font registry on wasm32, and evsim's
    // pictures are not drawn there.
    #[cfg(not(target_arch = "wasm32"))]
    {
        static DONE: std::sync::OnceLock<()> = std::sync::OnceLock::new();
        DONE.get_or_init(|| {
            // The font is part of the binary; failing to parse it would be a build defect that
            // every plot test would show.
            let style = plotters::style::FontStyle::Normal;
            let _ = plotters::style::register_font(FAMILY, style, FONT);
        });
    }
}

/// A tick label: at most four decimals, no trailing zeros, no "-0".
fn tick_label(v: f64) -> String {
    let s = format!("{v:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".to_string()
    } else {
        s.replace('-', "−")
    }
}

/// A range covering the values with a relative margin; never empty, never non-finite.
fn padded_range(values: impl Iterator<Item = f64>, margin: f64) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let span = hi - lo;
    if span <= 1e-12 * hi.abs().max(1.0) {
        let pad = 0.5 * hi.abs().max(1.0);
        return (lo - pad, hi + pad);
    }
    (lo - margin * span, hi + margin * span)
}

/// Reduces a line to at most about `max_points` points, keeping each bucket's minimum and
/// maximum in order, so that spikes stay visible.
pub fn decimate(x: &[f64], y: &[f64], scale: f64, max_points: usize) -> Vec<(f64, f64)> {
    let n = x.len().min(y.len());
    if n <= max_points {
        return (0..n).map(|i| (x[i], y[i] * scale)).collect();
    }
    let buckets = (max_points / 2).max(1);
    let mut out = Vec::with_capacity(2 * buckets + 2);
    for b in 0..buckets {
        let (lo, hi) = (b * n / buckets, ((b + 1) * n / buckets).min(n));
        if lo >= hi {
            continue;
        }
        let (mut imin, mut imax) = (lo, lo);
        for i in lo..hi {
            if y[i] < y[imin] {
                imin = i;
            }
            if y[i] > y[imax] {
                imax = i;
            }
        }
        let (first, second) = if imin <= imax {
            (imin, imax)
        } else {
            (imax, imin)
        };
        out.push((x[first], y[first] * scale));
        if second != first {
            out.push((x[second], y[second] * scale));
        }
    }
    if out.last().map(|p| p.0) != Some(x[n - 1]) {
        out.push((x[n - 1], y[n - 1] * scale));
    }
    out
}

#[cfg(test)]
mod tests;
