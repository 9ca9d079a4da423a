//! The energy ledger of a vehicle run as a horizontal bar chart: the battery's chemical energy
//! (sources) above, losses and stores (sinks) below, energy given back in its own colour.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::charts::{integer_tick, titled_body, AXIS_TEXT, TEXT};
use super::plot::{Chart, FONT_FAMILY, PALETTE};
use crate::results::VehicleSummary;

/// What a ledger bar stands for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum BarKind {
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
pub(super) struct Bar {
    pub(super) label: String,
    pub(super) wh: f64,
    pub(super) kind: BarKind,
}

/// Terms smaller than this (they would read "0.0 Wh") are left out, Wh.
pub(super) const LEDGER_MIN_WH: f64 = 0.05;

/// The energy ledger of a vehicle run as horizontal bars: the source (battery chemical energy
/// out, in, and net) above the sinks (losses and stores), each labelled with its value.
#[derive(Debug, Clone, PartialEq)]
pub struct LedgerChart {
    pub(super) name: String,
    pub(super) title: String,
    pub(super) bars: Vec<Bar>,
}

impl LedgerChart {
    /// The chart of `s.ledger`.
    pub fn new(s: &VehicleSummary) -> Self {
        let l = &s.ledger;
        let mut sources = Vec::new();
        let mut sinks = Vec::new();
        for line in l.lines() {
            let wh = line.wh;
            if wh.abs() < LEDGER_MIN_WH || !wh.is_finite() {
                continue;
            }
            let (list, kind) = match () {
                _ if line.source => (&mut sources, BarKind::Source),
                _ if wh < 0.0 => (&mut sinks, BarKind::Returned),
                _ => (&mut sinks, BarKind::Sink),
            };
            list.push(Bar {
                label: line.label.to_string(),
                wh,
                kind,
            });
        }
        // A store's energy out and in (the battery's), and their net.
        if let [out, back] = &sources[..] {
            let store = out.label.strip_suffix(" out").unwrap_or(&out.label);
            sources.push(Bar {
                label: format!("{store} net"),
                wh: out.wh + back.wh,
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
pub(super) fn wh_label(wh: f64) -> String {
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
        let (width, _) = root.dim_in_pixel();
        let body = titled_body(root, &self.title)?;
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
