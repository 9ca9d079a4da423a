//! Charts of a vehicle run that are not time series: the motor's efficiency map with the run's
//! operating points ([`EfficiencyMapChart`]) and the energy ledger as bars ([`LedgerChart`]).
//! Both implement [`Chart`], so [`super::plot::to_svg`] and [`super::plot::to_png`] render them.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::plot::{Chart, FONT_FAMILY, PALETTE};
use super::{VehicleHistory, VehicleSummary};
use crate::components::MapMotor;
use crate::vehicle::{Motor, Vehicle};

/// Font sizes as plotters takes them: it draws text at `size / 1.24` pixels per em, so the
/// smallest text here is 18 / 1.24 = 14.5 px.
const TEXT: u32 = 18;
/// Axis descriptions.
const AXIS_TEXT: u32 = 20;
/// Titles, shrunk to fit down to [`TEXT`].
const TITLE_TEXT: u32 = 28;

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

/// Title font size: `preferred`, smaller (down to [`TEXT`]) if the text would not fit `width`.
fn fitted_title_size<DB: DrawingBackend>(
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
fn integer_tick(v: f64) -> String {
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
    pub fn new(h: &VehicleHistory, s: &VehicleSummary, vehicle: &Vehicle) -> Option<Self> {
        let Motor::Map(m) = &vehicle.motor else {
            return None;
        };
        let n = h.motor_speed_rpm.len().min(h.motor_torque_nm.len());
        let stride = n.div_ceil(MAX_POINTS).max(1);
        let points = (0..n)
            .step_by(stride)
            .map(|i| (h.motor_speed_rpm[i], h.motor_torque_nm[i]))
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
        root.fill(&WHITE)?;
        let (width, _) = root.dim_in_pixel();
        let size = fitted_title_size(root, &self.title, TITLE_TEXT, width - 40)?;
        let body = root.titled(&self.title, (FONT_FAMILY, size).into_font())?;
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

/// What a ledger bar stands for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum BarKind {
    /// The battery's chemical energy.
    Source,
    /// A loss or a store of energy.
    Sink,
    /// A sink giving energy back (negative).
    Returned,
}

impl BarKind {
    fn color(self) -> RGBColor {
        match self {
            BarKind::Source => PALETTE[0],
            BarKind::Sink => PALETTE[1],
            BarKind::Returned => PALETTE[2],
        }
    }

    fn legend(self) -> &'static str {
        match self {
            BarKind::Source => "source: battery chemical energy",
            BarKind::Sink => "sink: loss or stored energy",
            BarKind::Returned => "sink giving energy back",
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
struct Bar {
    label: String,
    wh: f64,
    kind: BarKind,
}

/// Terms smaller than this (they would read "0.0 Wh") are left out, Wh.
const LEDGER_MIN_WH: f64 = 0.05;

/// The energy ledger of a vehicle run as horizontal bars: the source (battery chemical energy
/// out, in, and net) above the sinks (losses and stores), each labelled with its value.
#[derive(Debug, Clone, PartialEq)]
pub struct LedgerChart {
    name: String,
    title: String,
    bars: Vec<Bar>,
}

impl LedgerChart {
    /// The chart of `s.ledger`.
    pub fn new(s: &VehicleSummary) -> Self {
        let l = &s.ledger;
        let mut sources = Vec::new();
        let mut sinks = Vec::new();
        for (label, wh) in l.terms() {
            if wh.abs() < LEDGER_MIN_WH || !wh.is_finite() {
                continue;
            }
            let (list, kind) = match label {
                "battery out" | "battery in" => (&mut sources, BarKind::Source),
                _ if wh < 0.0 => (&mut sinks, BarKind::Returned),
                _ => (&mut sinks, BarKind::Sink),
            };
            list.push(Bar {
                label: label.to_string(),
                wh,
                kind,
            });
        }
        if sources.len() == 2 {
            sources.push(Bar {
                label: "battery net".into(),
                wh: l.battery_out_wh + l.battery_in_wh,
                kind: BarKind::Source,
            });
        }
        Self {
            name: "ledger".into(),
            title: format!(
                "Energy ledger: {} on {} (closure {:.1e})",
                s.vehicle, s.cycle, l.closure_relative_error
            ),
            bars: sources.into_iter().chain(sinks).collect(),
        }
    }

    /// The title drawn at the top.
    pub fn title(&self) -> &str {
        &self.title
    }

    /// Rows from the top (a half-row gap between the source and the sinks) and their total.
    fn rows(&self) -> (Vec<f64>, f64) {
        let mut pos = Vec::with_capacity(self.bars.len());
        let mut y = 0.0;
        for (i, bar) in self.bars.iter().enumerate() {
            if i > 0 && bar.kind != BarKind::Source && self.bars[i - 1].kind == BarKind::Source {
                y += 0.5;
            }
            pos.push(y);
            y += 1.0;
        }
        (pos, y)
    }
}

/// "123.4 Wh", "−12.3 Wh".
fn wh_label(wh: f64) -> String {
    format!("{wh:.1} Wh").replace('-', "−")
}

/// Pixels per ledger row.
const ROW_PX: u32 = 42;

impl Chart for LedgerChart {
    fn name(&self) -> &str {
        &self.name
    }

    fn size(&self) -> (u32, u32) {
        let (_, rows) = self.rows();
        (1100, 210 + (ROW_PX as f64 * rows.max(1.0)).ceil() as u32)
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        root.fill(&WHITE)?;
        let (width, _) = root.dim_in_pixel();
        let size = fitted_title_size(root, &self.title, TITLE_TEXT, width - 40)?;
        let body = root.titled(&self.title, (FONT_FAMILY, size).into_font())?;
        let (legend_area, plot_area) = body.split_vertically(48);

        // Legend: one swatch per kind present, in a row.
        let label_style = TextStyle::from((FONT_FAMILY, TEXT).into_font())
            .pos(Pos::new(HPos::Left, VPos::Center));
        let mut x = 24;
        for kind in [BarKind::Source, BarKind::Sink, BarKind::Returned] {
            if !self.bars.iter().any(|b| b.kind == kind) {
                continue;
            }
            legend_area.draw(&Rectangle::new(
                [(x, 13), (x + 28, 33)],
                kind.color().filled(),
            ))?;
            legend_area.draw(&Text::new(kind.legend(), (x + 36, 23), label_style.clone()))?;
            let (w, _) = legend_area.estimate_text_size(kind.legend(), &label_style)?;
            x += 36 + w as i32 + 36;
        }

        let (pos, rows) = self.rows();
        let value_style = TextStyle::from((FONT_FAMILY, TEXT).into_font());
        let name_style = TextStyle::from((FONT_FAMILY, TEXT + 1).into_font());
        let label_px = self
            .bars
            .iter()
            .map(|b| {
                root.estimate_text_size(&wh_label(b.wh), &value_style)
                    .map(|s| s.0)
            })
            .try_fold(0, |m, w| w.map(|w| m.max(w)))?
            + 16;
        let name_px = self
            .bars
            .iter()
            .map(|b| root.estimate_text_size(&b.label, &name_style).map(|s| s.0))
            .try_fold(0, |m, w| w.map(|w| m.max(w)))?
            + 24;

        // x range: the bars plus room for the value labels beyond their ends.
        let lo = self.bars.iter().map(|b| b.wh).fold(0.0, f64::min);
        let hi = self.bars.iter().map(|b| b.wh).fold(0.0, f64::max);
        let span = (hi - lo).max(1.0);
        let (margin_left, margin_right) = (14u32, 28u32);
        let plot_px = (width - name_px - margin_left - margin_right) as f64;
        // Room for a label on a side holding bars, a sliver on a side without.
        let room = |has: bool| if has { label_px as f64 } else { 6.0 };
        let (room_lo, room_hi) = (room(lo < 0.0), room(hi > 0.0));
        let per_px = span / (plot_px - room_lo - room_hi).max(50.0);
        let (x0, x1) = (lo - room_lo * per_px, hi + room_hi * per_px);

        let mut chart = ChartBuilder::on(&plot_area)
            .margin_left(margin_left)
            .margin_right(margin_right)
            .margin_top(6)
            .margin_bottom(14)
            .x_label_area_size(64)
            .y_label_area_size(name_px)
            .build_cartesian_2d(x0..x1, -(rows - 0.5)..0.5)?;
        let tick = |v: &f64| integer_tick(*v);
        chart
            .configure_mesh()
            .disable_y_mesh()
            .y_labels(0)
            .x_labels(10)
            .x_label_formatter(&tick)
            .x_desc("energy (Wh)")
            .label_style((FONT_FAMILY, TEXT))
            .axis_desc_style((FONT_FAMILY, AXIS_TEXT))
            .light_line_style(RGBColor(246, 246, 246))
            .bold_line_style(RGBColor(222, 222, 222))
            .draw()?;
        chart.draw_series(self.bars.iter().zip(&pos).map(|(b, &p)| {
            Rectangle::new(
                [(0.0, -p - 0.33), (b.wh, -p + 0.33)],
                b.kind.color().filled(),
            )
        }))?;
        chart.draw_series(LineSeries::new([(0.0, 0.5), (0.0, 0.5 - rows)], BLACK))?;
        if let Some(i) = (1..self.bars.len()).find(|&i| {
            self.bars[i - 1].kind == BarKind::Source && self.bars[i].kind != BarKind::Source
        }) {
            let y = -(pos[i - 1] + pos[i]) / 2.0;
            chart.draw_series(LineSeries::new([(x0, y), (x1, y)], RGBColor(150, 150, 150)))?;
        }
        let axis_x = chart.backend_coord(&(x0, 0.0)).0;
        for (b, &p) in self.bars.iter().zip(&pos) {
            let (bx, by) = chart.backend_coord(&(b.wh, -p));
            root.draw(&Text::new(
                b.label.clone(),
                (axis_x - 12, by),
                name_style.pos(Pos::new(HPos::Right, VPos::Center)),
            ))?;
            let (dx, h) = if b.wh >= 0.0 {
                (8, HPos::Left)
            } else {
                (-8, HPos::Right)
            };
            root.draw(&Text::new(
                wh_label(b.wh),
                (bx + dx, by),
                value_style.pos(Pos::new(h, VPos::Center)),
            ))?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::components::DcMotor;
    use crate::cycle::builtin;
    use crate::output::plot::{to_png, to_svg};
    use crate::sim::VehicleRun;
    use crate::vehicle::DcTraction;
    use crate::{run_backward, PreparedCycle, VehicleRunOptions};

    const MODEL3: &str = include_str!("../../../../vehicles/tesla-model-3-lr-awd-2022.toml");

    fn model3() -> Vehicle {
        Vehicle::from_toml_str("model 3", MODEL3, &[]).unwrap()
    }

    fn udds(v: &Vehicle) -> VehicleRun {
        let cycle = PreparedCycle::new(&builtin("udds").unwrap());
        run_backward(v, &cycle, VehicleRunOptions { save_interval: 1 }).unwrap()
    }

    fn map_motor(v: &Vehicle) -> &MapMotor {
        match &v.motor {
            Motor::Map(m) => m,
            Motor::Dc(_) => panic!("the Model 3 has a map motor"),
        }
    }

    /// Renders to SVG (holding `title`) and to a PNG of the chart's size.
    fn check_renders(chart: &impl Chart, title: &str) {
        let svg = to_svg(chart).unwrap();
        assert!(
            svg.starts_with("<svg") && svg.contains(title),
            "title in the SVG"
        );
        let png = to_png(chart).unwrap();
        let decoder = png::Decoder::new(std::io::Cursor::new(&png));
        let reader = decoder.read_info().unwrap();
        let info = reader.info();
        assert_eq!((info.width, info.height), chart.size());
    }

    #[test]
    fn bands_by_hand() {
        assert_eq!(band(0.955), 8);
        assert_eq!(band_label(8), "95–96 %");
        assert_eq!(band(0.95), 8, "a band holds its lower edge");
        assert_eq!(band(0.9499), 7);
        assert_eq!(band_label(7), "94–95 %");
        assert_eq!(band(0.5), 0);
        assert_eq!(band_label(0), "< 70 %");
        assert_eq!(band(0.975), 10);
        assert_eq!(band_label(10), "≥ 97 %");
        assert_eq!(band(0.875), 3);
        assert_eq!(band_label(3), "85–88 %");
        assert_eq!(band(f64::NAN), 0);
        assert_eq!(BAND_COLORS.len(), BAND_EDGES.len() + 1);
    }

    #[test]
    fn cells_outside_the_envelope_stay_unfilled() {
        // Model 3: 300 kW, 510 N·m to 18,000 rpm; regeneration 75 kW, 300 N·m.
        let v = model3();
        let m = map_motor(&v);
        let up = |rpm: f64| m.max_torque(rpm * RAD_S_PER_RPM);
        let down = |rpm: f64| m.max_regen_torque(rpm * RAD_S_PER_RPM);
        // At twice peak torque, at low speed: outside.
        assert_eq!(
            cell_shape(up, 1000.0, 1150.0, 1020.0, 1035.0),
            CellShape::Outside
        );
        // Just above peak torque (510 N·m) at low speed: outside; just below: inside.
        assert_eq!(
            cell_shape(up, 1000.0, 1150.0, 510.0, 522.75),
            CellShape::Outside
        );
        assert_eq!(
            cell_shape(up, 1000.0, 1150.0, 497.25, 510.0),
            CellShape::Full
        );
        // Beyond top speed nothing is filled, even at small torque; a cell starting at top
        // speed (where the envelope drops from 159 N·m to zero) is empty too.
        assert_eq!(
            cell_shape(up, 18_010.0, 18_160.0, 0.0, 12.75),
            CellShape::Outside
        );
        assert_eq!(
            cell_shape(up, 18_000.0, 18_150.0, 0.0, 12.75),
            CellShape::Outside
        );
        // The last column ends at top speed and is filled up to the envelope there.
        assert_eq!(
            cell_shape(up, 17_850.0, 18_000.0, 0.0, 12.75),
            CellShape::Full
        );
        // Regeneration: twice its peak (300 N·m) is outside; 100 N·m at 2000 rpm (where the
        // limit is 300 N·m, 75 kW / 209.4 rad/s = 358 N·m being more) inside.
        assert_eq!(
            cell_shape(down, 1000.0, 1150.0, 600.0, 607.5),
            CellShape::Outside
        );
        assert_eq!(
            cell_shape(down, 2000.0, 2150.0, 97.5, 105.0),
            CellShape::Full
        );
        // At 9000 rpm (942.5 rad/s) the power limit is 300 kW / 942.5 = 318.3 N·m; at 9150 rpm
        // 313.1 N·m: a cell from 310 to 320 N·m is cut, its top following the envelope.
        match cell_shape(up, 9000.0, 9150.0, 310.0, 320.0) {
            CellShape::Clipped(p) => {
                assert_eq!(p[..2], [(9000.0, 310.0), (9150.0, 310.0)]);
                let top_left = p.last().unwrap();
                assert!((top_left.1 - 318.31).abs() < 0.01, "{top_left:?}");
                assert!(p.iter().all(|&(x, y)| y <= up(x) + 1e-9 && y >= 310.0));
            }
            other => panic!("expected a cut cell, got {other:?}"),
        }
        // From 8900 to 9300 rpm, 315 to 320 N·m: the envelope leaves the top edge at
        // 300 kW / 320 N·m = 937.5 rad/s = 8952.5 rpm and meets the bottom edge at
        // 300 kW / 315 N·m = 952.4 rad/s = 9094.6 rpm, where the polygon ends.
        match cell_shape(up, 8900.0, 9300.0, 315.0, 320.0) {
            CellShape::Clipped(p) => {
                let rpm = |w: f64| w / RAD_S_PER_RPM;
                assert_eq!(p[0], (8900.0, 315.0));
                assert!((p[1].0 - rpm(300_000.0 / 315.0)).abs() < 1e-6, "{p:?}");
                assert_eq!(p[1].1, 315.0);
                let corner = p.iter().find(|q| (q.0 - rpm(937.5)).abs() < 1e-6);
                assert_eq!(corner.map(|q| q.1), Some(320.0), "{p:?}");
                assert_eq!(p.last(), Some(&(8900.0, 320.0)));
                let right = p.iter().map(|q| q.0).fold(0.0, f64::max);
                assert_eq!(right, p[1].0, "nothing beyond the bottom crossing");
            }
            other => panic!("expected a cut cell, got {other:?}"),
        }
        // The whole map: every patch vertex lies inside the envelope, on its side of zero.
        let patches = map_patches(m);
        assert!(patches.len() > 100);
        for p in &patches {
            for &(x, y) in &p.points {
                let limit = if y >= 0.0 { up(x) } else { down(x) };
                assert!(y.abs() <= limit + 1e-9, "({x}, {y}) outside");
                assert!((0.0..=18_000.0 + 1e-9).contains(&x));
            }
        }
    }

    #[test]
    fn map_chart_renders_a_run() {
        let v = model3();
        let run = udds(&v);
        let h = run.history.as_ref().unwrap();
        let chart = EfficiencyMapChart::new(h, &run.summary, &v).unwrap();
        assert_eq!(
            chart.title(),
            "Motor operating points over its efficiency map: \
             2022 Tesla Model 3 Long Range AWD on udds"
        );
        let moving = h.motor_torque_nm.iter().filter(|t| **t != 0.0).count();
        assert!(moving > 500 && moving < h.len());
        assert_eq!(chart.points.len(), moving, "zero-torque points left out");
        check_renders(&chart, chart.title());
    }

    #[test]
    fn a_dc_motor_has_no_map_chart() {
        let mut v = model3();
        v.motor = Motor::Dc(DcTraction {
            machine: DcMotor {
                torque_constant_nm_per_a: 0.5,
                armature_resistance_ohm: 0.05,
                armature_inductance_h: 1e-3,
            },
            peak_power_w: 100_000.0,
            peak_torque_nm: 300.0,
            max_speed_rad_s: 1000.0,
        });
        let h = VehicleHistory::default();
        assert!(EfficiencyMapChart::new(&h, &udds(&model3()).summary, &v).is_none());
    }

    #[test]
    fn ledger_chart_renders_and_groups_its_bars() {
        let run = udds(&model3());
        let l = &run.summary.ledger;
        let chart = LedgerChart::new(&run.summary);
        assert_eq!(
            chart.title(),
            format!(
                "Energy ledger: 2022 Tesla Model 3 Long Range AWD on udds (closure {:.1e})",
                l.closure_relative_error
            )
        );
        assert_eq!(&chart.bars[0].label, "battery out");
        assert_eq!(&chart.bars[1].label, "battery in");
        assert_eq!(&chart.bars[2].label, "battery net");
        assert!(chart.bars[..3].iter().all(|b| b.kind == BarKind::Source));
        assert!(chart.bars[3..].iter().all(|b| b.kind != BarKind::Source));
        // Every term of at least 0.05 Wh is there, once; nothing smaller.
        for (label, wh) in l.terms() {
            let n = chart.bars.iter().filter(|b| b.label == label).count();
            assert_eq!(n, usize::from(wh.abs() >= LEDGER_MIN_WH), "{label}");
        }
        assert!(chart
            .bars
            .iter()
            .all(|b| (b.kind == BarKind::Returned) == (b.wh < 0.0) || b.kind == BarKind::Source));
        assert_eq!(wh_label(-20.0), "−20.0 Wh");
        assert_eq!(wh_label(123.44), "123.4 Wh");
        let svg = to_svg(&chart).unwrap();
        assert!(svg.contains(&wh_label(l.aero_wh)) && svg.contains(&wh_label(l.battery_in_wh)));
        check_renders(&chart, chart.title());
    }
}
