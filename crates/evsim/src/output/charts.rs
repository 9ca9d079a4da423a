//! Charts of a vehicle run that are not time series: the motor's efficiency map with the run's
//! operating points ([`EfficiencyMapChart`]) and the energy ledger as bars ([`LedgerChart`]).
//! Both implement [`Chart`], so [`super::plot::to_svg`] and [`super::plot::to_png`] render them.
//! The ledger chart lives in `ledger_chart.rs`.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::plot::{Chart, FONT_FAMILY};
use crate::components::MapMotor;
use crate::results::{History, VehicleSummary};
use crate::vehicle::{Powertrain, Vehicle};

/// Font sizes as plotters takes them: it draws text at `size / 1.24` pixels per em, so the
/// smallest text here is 18 / 1.24 = 14.5 px.
pub(crate) const TEXT: u32 = 18;
/// Axis descriptions.
pub(crate) const AXIS_TEXT: u32 = 20;
/// Titles, shrunk to fit down to [`TEXT`].
pub(super) const TITLE_TEXT: u32 = 28;

/// rad/s per rpm.
const RAD_S_PER_RPM: f64 = std::f64::consts::PI / 30.0;

/// Lower edges of the efficiency bands (fractions); below the first is the band "< 70 %".
pub const BAND_EDGES: [f64; 10] = [0.70, 0.80, 0.85, 0.88, 0.90, 0.92, 0.94, 0.95, 0.96, 0.97];

/// One colour per band, lowest efficiency first (ColorBrewer "Spectral", reversed).
const BAND_COLORS: [RGBColor; BAND_EDGES.len() + 1] = [
    RGBColor(94, 79, 162),
    RGBColor(50, 136, 189),
    RGBColor(102, 194, 165),
    RGBColor(171, 221, 164),
    RGBColor(230, 245, 152),
    RGBColor(255, 255, 191),
    RGBColor(254, 224, 139),
    RGBColor(253, 174, 97),
    RGBColor(244, 109, 67),
    RGBColor(213, 62, 79),
    RGBColor(158, 1, 66),
];

/// The band an efficiency falls in: 0 below 70 %, `k` in `[BAND_EDGES[k-1], BAND_EDGES[k])`,
/// and the last band at or above 97 %. NaN falls in band 0.
pub fn band(efficiency: f64) -> usize {
    BAND_EDGES.iter().take_while(|&&e| efficiency >= e).count()
}

/// A band's label: "< 70 %", "95–96 %", "≥ 97 %".
pub fn band_label(band: usize) -> String {
    let pct = |e: f64| format!("{:.0}", e * 100.0);
    match band {
        0 => format!("< {} %", pct(BAND_EDGES[0])),
        b if b >= BAND_EDGES.len() => format!("≥ {} %", pct(BAND_EDGES[BAND_EDGES.len() - 1])),
        b => format!("{}–{} %", pct(BAND_EDGES[b - 1]), pct(BAND_EDGES[b])),
    }
}

/// How much of a map cell lies inside the torque envelope.
#[derive(Debug, Clone, PartialEq)]
pub enum CellShape {
    /// Entirely outside: left unfilled.
    Outside,
    /// Entirely inside: filled as a rectangle.
    Full,
    /// Cut by the envelope: filled as this polygon, (speed, |torque|) vertices.
    Clipped(Vec<(f64, f64)>),
}

/// Samples across a cut cell's width when following the envelope.
const CLIP_SAMPLES: usize = 4;

/// Where a non-increasing `f` falls to `level` within `[a, b]` (`f(a) > level ≥ f(b)`): the
/// end of the span where `f` stays above `level`.
fn crossing(f: impl Fn(f64) -> f64, level: f64, mut a: f64, mut b: f64) -> f64 {
    for _ in 0..48 {
        let m = 0.5 * (a + b);
        if f(m) > level {
            a = m;
        } else {
            b = m;
        }
    }
    0.5 * (a + b)
}

/// The part of the cell `[x0, x1] × [y0, y1]` (speed × |torque|, `0 ≤ y0 < y1`) under the
/// envelope `|torque| ≤ envelope(speed)`, which must not increase with speed (true of a
/// torque-and-power-limited motor, and of its drop to zero above top speed). A cut cell's
/// polygon ends where the envelope meets the cell's edges, so that it has no zero-height
/// slivers (which a rasteriser would draw as lines beyond the envelope).
pub fn cell_shape(envelope: impl Fn(f64) -> f64, x0: f64, x1: f64, y0: f64, y1: f64) -> CellShape {
    if envelope(x0) <= y0 {
        return CellShape::Outside;
    }
    if envelope(x1) >= y1 {
        return CellShape::Full;
    }
    // The bottom edge runs to where the envelope falls to y0 (or to x1).
    let xb = if envelope(x1) > y0 {
        x1
    } else {
        crossing(&envelope, y0, x0, x1)
    };
    let mut xs: Vec<f64> = (0..=CLIP_SAMPLES)
        .map(|k| x0 + (xb - x0) * k as f64 / CLIP_SAMPLES as f64)
        .collect();
    // Where the envelope falls below the top edge: a corner of the polygon.
    if envelope(x0) > y1 {
        xs.push(crossing(&envelope, y1, x0, xb));
        xs.sort_by(f64::total_cmp);
    }
    let mut points = vec![(x0, y0), (xb, y0)];
    for &x in xs.iter().rev() {
        let p = (x, envelope(x).clamp(y0, y1));
        if points.last() != Some(&p) {
            points.push(p);
        }
    }
    if points.len() > 2 && points.last() == points.first() {
        points.pop();
    }
    // A cell the envelope only touches (at a drop, such as the one at top speed) is empty.
    if polygon_area(&points) <= 1e-9 * (x1 - x0) * (y1 - y0) {
        return CellShape::Outside;
    }
    CellShape::Clipped(points)
}

/// The area of a simple polygon (shoelace formula).
fn polygon_area(points: &[(f64, f64)]) -> f64 {
    let n = points.len();
    let twice: f64 = (0..n)
        .map(|i| {
            let (a, b) = (points[i], points[(i + 1) % n]);
            a.0 * b.1 - b.0 * a.1
        })
        .sum();
    0.5 * twice.abs()
}

/// A filled region of the map, (rpm, N·m) vertices, and its band.
#[derive(Debug, Clone, PartialEq)]
struct MapPatch {
    points: Vec<(f64, f64)>,
    band: usize,
}

/// Cells along speed.
const MAP_COLUMNS: usize = 120;
/// Cells along torque on each side of zero.
const MAP_ROWS_PER_SIDE: usize = 40;
/// At most this many operating points are drawn (every n-th beyond).
const MAX_POINTS: usize = 20_000;

/// The map's filled patches: cells inside the envelope, cut along it, with runs of full cells of
/// one band in a column merged into one rectangle.
fn map_patches(m: &MapMotor) -> Vec<MapPatch> {
    let max_rpm = m.max_speed_rad_s / RAD_S_PER_RPM;
    let mut patches = Vec::new();
    for (sign, peak) in [(1.0, m.peak_torque_nm), (-1.0, m.regen_torque_nm)] {
        let envelope = |rpm: f64| {
            // The top speed itself is inside the envelope, whatever the rounding of rpm.
            let w = if (rpm - max_rpm).abs() <= 1e-9 * max_rpm {
                m.max_speed_rad_s
            } else {
                rpm * RAD_S_PER_RPM
            };
            if sign > 0.0 {
                m.max_torque(w)
            } else {
                m.max_regen_torque(w)
            }
        };
        let dy = peak / MAP_ROWS_PER_SIDE as f64;
        for i in 0..MAP_COLUMNS {
            let x0 = max_rpm * i as f64 / MAP_COLUMNS as f64;
            let x1 = max_rpm * (i + 1) as f64 / MAP_COLUMNS as f64;
            let xc = 0.5 * (x0 + x1);
            // A run of full cells of one band: (band, |torque| from, |torque| to).
            let mut run: Option<(usize, f64, f64)> = None;
            let flush = |run: &mut Option<(usize, f64, f64)>, patches: &mut Vec<MapPatch>| {
                if let Some((band, a, b)) = run.take() {
                    patches.push(MapPatch {
                        points: vec![
                            (x0, sign * a),
                            (x1, sign * a),
                            (x1, sign * b),
                            (x0, sign * b),
                        ],
                        band,
                    });
                }
            };
            for j in 0..MAP_ROWS_PER_SIDE {
                let (y0, y1) = (dy * j as f64, dy * (j + 1) as f64);
                match cell_shape(envelope, x0, x1, y0, y1) {
                    CellShape::Outside => break,
                    CellShape::Full => {
                        let b = band(m.efficiency(xc * RAD_S_PER_RPM, 0.5 * (y0 + y1)));
                        match &mut run {
                            Some((rb, _, to)) if *rb == b => *to = y1,
                            _ => {
                                flush(&mut run, &mut patches);
                                run = Some((b, y0, y1));
                            }
                        }
                    }
                    CellShape::Clipped(points) => {
                        flush(&mut run, &mut patches);
                        let top = envelope(xc).clamp(y0, y1);
                        let b = band(m.efficiency(xc * RAD_S_PER_RPM, 0.5 * (y0 + top)));
                        patches.push(MapPatch {
                            points: points.into_iter().map(|(x, y)| (x, sign * y)).collect(),
                            band: b,
                        });
                    }
                }
            }
            flush(&mut run, &mut patches);
        }
    }
    patches
}

/// The envelope as a closed line: motoring limit from zero to top speed, down the top-speed
/// edge, regeneration limit back to zero, (rpm, N·m).
fn envelope_line(m: &MapMotor) -> Vec<(f64, f64)> {
    let w_max = m.max_speed_rad_s;
    let mut speeds: Vec<f64> = (0..=400).map(|k| w_max * k as f64 / 400.0).collect();
    // The corners, so that they stay sharp.
    for corner in [
        m.peak_power_w / m.peak_torque_nm,
        m.regen_power_w / m.regen_torque_nm,
    ] {
        if corner.is_finite() && corner > 0.0 && corner < w_max {
            speeds.push(corner);
        }
    }
    speeds.sort_by(f64::total_cmp);
    let rpm = |w: f64| w / RAD_S_PER_RPM;
    let mut line: Vec<(f64, f64)> = speeds.iter().map(|&w| (rpm(w), m.max_torque(w))).collect();
    line.extend(
        speeds
            .iter()
            .rev()
            .map(|&w| (rpm(w), -m.max_regen_torque(w))),
    );
    line.push(line[0]);
    line
}

/// Fills `root` white and draws `title` (shrunk to fit the width); returns the area below it.
pub(crate) fn titled_body<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
) -> std::result::Result<DrawingArea<DB, Shift>, DrawingAreaErrorKind<DB::ErrorType>> {
    root.fill(&WHITE)?;
    let (width, _) = root.dim_in_pixel();
    let size = fitted_title_size(root, title, TITLE_TEXT, width - 40)?;
    root.titled(title, (FONT_FAMILY, size).into_font())
}

/// Title font size: `preferred`, smaller (down to [`TEXT`]) if the text would not fit `width`.
pub(super) fn fitted_title_size<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    text: &str,
    preferred: u32,
    width: u32,
) -> std::result::Result<u32, DrawingAreaErrorKind<DB::ErrorType>> {
    let mut size = preferred;
    while size > TEXT {
        let (w, _) = root.estimate_text_size(text, &(FONT_FAMILY, size).into_font().into())?;
        if w <= width {
            break;
        }
        size -= 1;
    }
    Ok(size)
}

/// A tick label: no decimals, a true minus sign, no "-0".
pub(super) fn integer_tick(v: f64) -> String {
    let r = v.round();
    if r == 0.0 {
        "0".to_string()
    } else {
        format!("{r:.0}").replace('-', "−")
    }
}

/// The motor's efficiency map over speed × torque, with the run's operating points.
#[derive(Debug, Clone, PartialEq)]
pub struct EfficiencyMapChart {
    name: String,
    title: String,
    max_rpm: f64,
    peak_torque_nm: f64,
    regen_torque_nm: f64,
    patches: Vec<MapPatch>,
    envelope: Vec<(f64, f64)>,
    /// Operating points, (rpm, N·m).
    points: Vec<(f64, f64)>,
}

impl EfficiencyMapChart {
    /// The chart for a run of `vehicle`; `None` for a motor without a map (the DC machine).
    pub fn new(h: &History, s: &VehicleSummary, vehicle: &Vehicle) -> Option<Self> {
        let Powertrain::Electric(e) = &vehicle.powertrain else {
            return None;
        };
        let m = &e.motor;
        let (speed, torque) = (h.column("motor_speed_rpm")?, h.column("motor_torque_nm")?);
        let n = speed.len().min(torque.len());
        let stride = n.div_ceil(MAX_POINTS).max(1);
        let points = (0..n)
            .step_by(stride)
            .map(|i| (speed[i], torque[i]))
            .filter(|(w, t)| w.is_finite() && t.is_finite() && t.abs() > 1e-9)
            .collect();
        Some(Self {
            name: "efficiency_map".into(),
            title: format!(
                "Motor operating points over its efficiency map: {} on {}",
                s.vehicle, s.cycle
            ),
            max_rpm: m.max_speed_rad_s / RAD_S_PER_RPM,
            peak_torque_nm: m.peak_torque_nm,
            regen_torque_nm: m.regen_torque_nm,
            patches: map_patches(m),
            envelope: envelope_line(m),
            points,
        })
    }

    /// The title drawn at the top.
    pub fn title(&self) -> &str {
        &self.title
    }
}

/// Width of the colour key beside the map, px.
const KEY_WIDTH: u32 = 250;

impl Chart for EfficiencyMapChart {
    fn name(&self) -> &str {
        &self.name
    }

    fn size(&self) -> (u32, u32) {
        (1260, 840)
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        let (width, _) = root.dim_in_pixel();
        let body = titled_body(root, &self.title)?;
        let (plot_area, key_area) = body.split_horizontally(width - KEY_WIDTH);
        let (t_lo, t_hi) = (-1.06 * self.regen_torque_nm, 1.06 * self.peak_torque_nm);
        let x_hi = 1.03 * self.max_rpm;
        let mut chart = ChartBuilder::on(&plot_area)
            .margin(14)
            .margin_right(8)
            .x_label_area_size(64)
            .y_label_area_size(100)
            .build_cartesian_2d(0.0..x_hi, t_lo..t_hi)?;
        let tick = |v: &f64| integer_tick(*v);
        chart
            .configure_mesh()
            .x_desc("motor speed (rpm)")
            .y_desc("motor torque (N·m)")
            .x_labels(10)
            .y_labels(12)
            .x_label_formatter(&tick)
            .y_label_formatter(&tick)
            .label_style((FONT_FAMILY, TEXT))
            .axis_desc_style((FONT_FAMILY, AXIS_TEXT))
            .light_line_style(RGBColor(246, 246, 246))
            .bold_line_style(RGBColor(222, 222, 222))
            .draw()?;
        chart.draw_series(
            self.patches
                .iter()
                .map(|p| Polygon::new(p.points.clone(), BAND_COLORS[p.band].filled())),
        )?;
        chart.draw_series(LineSeries::new(
            [(0.0, 0.0), (self.max_rpm, 0.0)],
            BLACK.mix(0.35),
        ))?;
        chart.draw_series(LineSeries::new(
            self.envelope.iter().copied(),
            BLACK.stroke_width(2),
        ))?;
        let dot = BLACK.mix(0.35).filled();
        chart.draw_series(self.points.iter().map(|&p| Circle::new(p, 2, dot)))?;
        draw_key(&key_area, self.points.len())
    }
}

/// The colour key: one swatch per band, highest first, then the envelope and the points.
fn draw_key<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    n_points: usize,
) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let label =
        TextStyle::from((FONT_FAMILY, TEXT).into_font()).pos(Pos::new(HPos::Left, VPos::Center));
    let (x, sw, row) = (8, 36, 32);
    let mut y = 24;
    area.draw(&Text::new(
        "efficiency",
        (x, y),
        TextStyle::from((FONT_FAMILY, AXIS_TEXT).into_font())
            .pos(Pos::new(HPos::Left, VPos::Center)),
    ))?;
    y += 28;
    for b in (0..BAND_COLORS.len()).rev() {
        area.draw(&Rectangle::new(
            [(x, y), (x + sw, y + row)],
            BAND_COLORS[b].filled(),
        ))?;
        area.draw(&Text::new(
            band_label(b),
            (x + sw + 10, y + row / 2),
            label.clone(),
        ))?;
        y += row;
    }
    area.draw(&Rectangle::new(
        [(x, y - row * BAND_COLORS.len() as i32), (x + sw, y)],
        RGBColor(120, 120, 120),
    ))?;
    y += 38;
    area.draw(&PathElement::new(
        [(x, y), (x + sw, y)],
        BLACK.stroke_width(2),
    ))?;
    area.draw(&Text::new(
        "torque envelope",
        (x + sw + 10, y),
        label.clone(),
    ))?;
    y += 34;
    for dx in [6, 14, 22, 28] {
        area.draw(&Circle::new(
            (x + dx, y + (dx % 3) - 1),
            2,
            BLACK.mix(0.35).filled(),
        ))?;
    }
    area.draw(&Text::new(
        "operating points",
        (x + sw + 10, y),
        label.clone(),
    ))?;
    y += 24;
    area.draw(&Text::new(
        format!("{n_points} with torque ≠ 0"),
        (x + sw + 10, y),
        label,
    ))?;
    Ok(())
}

pub use super::ledger_chart::LedgerChart;

#[cfg(test)]
#[path = "charts_tests.rs"]
mod tests;
