//! Charts of a fleet validation: predicted against measured consumption on UDDS and HWFET with
//! the ±5 % band ([`ValidationScatter`], the engine vehicles' fuel economy likewise), and the
//! mean error by manufacturer ([`ErrorByManufacturer`]).

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::epa::validate::{Row, Validation};
use crate::error::Result;
use crate::output::charts::{titled_body, AXIS_TEXT, TEXT};
use crate::output::plot::{Chart, FONT_FAMILY, PALETTE};

/// Predicted against measured, one panel per cycle: the BEVs' wall consumption, or the engine
/// vehicles' fuel economy.
#[derive(Debug, Clone)]
pub struct ValidationScatter {
    /// (measured, predicted, training?, usable?) per vehicle, per cycle.
    points: [Vec<(f64, f64, bool, bool)>; 2],
    title: String,
    /// The chart's file name, its panels' cycles and its axes.
    name: &'static str,
    cycles: [&'static str; 2],
    axes: [&'static str; 2],
}

impl ValidationScatter {
    /// The chart of `v`.
    pub fn new(v: &Validation) -> Self {
        let pts = |f: fn(&Row) -> (f64, f64)| points(&v.rows, |r| (f(r), r.training, &r.status));
        Self {
            points: [
                pts(|r| (r.udds_measured_wh_per_mi, r.udds_predicted_wh_per_mi)),
                pts(|r| (r.hwfet_measured_wh_per_mi, r.hwfet_predicted_wh_per_mi)),
            ],
            title: format!(
                "Predicted against measured wall consumption: UDDS mean |error| {:.1} %, HWFET {:.1} % ({} vehicles)",
                100.0 * v.all.udds.mean_absolute_error,
                100.0 * v.all.hwfet.mean_absolute_error,
                v.all.udds.vehicles
            ),
            name: "validation",
            cycles: ["UDDS", "HWFET"],
            axes: ["measured (Wh/mi, wall, unadjusted)", "predicted (Wh/mi)"],
        }
    }

    /// The chart of an engine vehicles' validation `v`: the FTP-75's composite and the HWFET.
    pub fn engines(v: &crate::epa::engines::validate::EngineValidation) -> Self {
        let pts = |f: fn(&crate::epa::engines::validate::Row) -> (f64, f64)| {
            points(&v.rows, |r| (f(r), r.training, &r.status))
        };
        Self {
            points: [
                pts(|r| (r.ftp_measured_mpg, r.ftp_predicted_mpg)),
                pts(|r| (r.hwfet_measured_mpg, r.hwfet_predicted_mpg)),
            ],
            title: format!(
                "Predicted against measured fuel economy: FTP mean |error| {:.1} %, HWFET {:.1} % ({} vehicles)",
                100.0 * v.all.ftp.mean_absolute_error,
                100.0 * v.all.hwfet.mean_absolute_error,
                v.all.ftp.vehicles
            ),
            name: "validation-engines",
            cycles: ["FTP-75 composite", "HWFET"],
            axes: ["measured (mpg, unadjusted)", "predicted (mpg)"],
        }
    }
}

/// A scatter's points of `rows`: (measured, predicted, training?, usable?), from each row's
/// (measured, predicted), half and status.
fn points<R>(
    rows: &[R],
    of: impl Fn(&R) -> ((f64, f64), bool, &str),
) -> Vec<(f64, f64, bool, bool)> {
    rows.iter()
        .map(|r| {
            let ((m, p), training, status) = of(r);
            (m, p, training, status == "ok")
        })
        .collect()
}

impl Chart for ValidationScatter {
    fn name(&self) -> &str {
        self.name
    }

    fn size(&self) -> (u32, u32) {
        (1400, 720)
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        let body = titled_body(root, &self.title)?;
        let (w, _) = body.dim_in_pixel();
        let (left, right) = body.split_horizontally(w / 2);
        for ((area, points), cycle) in [left, right].iter().zip(&self.points).zip(self.cycles) {
            let all = points.iter().flat_map(|p| [p.0, p.1]);
            let lo = all.clone().fold(f64::INFINITY, f64::min);
            let hi = all.fold(f64::NEG_INFINITY, f64::max);
            let (lo, hi) = if lo.is_finite() && hi > lo {
                (lo * 0.92, hi * 1.05)
            } else {
                (0.0, 1.0)
            };
            let mut chart = ChartBuilder::on(area)
                .margin(16)
                .caption(cycle, (FONT_FAMILY, AXIS_TEXT))
                .x_label_area_size(60)
                .y_label_area_size(80)
                .build_cartesian_2d(lo..hi, lo..hi)?;
            chart
                .configure_mesh()
                .x_desc(self.axes[0])
                .y_desc(self.axes[1])
                .label_style((FONT_FAMILY, TEXT))
                .axis_desc_style((FONT_FAMILY, AXIS_TEXT))
                .light_line_style(RGBColor(246, 246, 246))
                .bold_line_style(RGBColor(222, 222, 222))
                .draw()?;
            let band = RGBColor(160, 160, 160);
            chart.draw_series(LineSeries::new([(lo, lo), (hi, hi)], BLACK.stroke_width(1)))?;
            for f in [0.95, 1.05] {
                chart
                    .draw_series(LineSeries::new(
                        [(lo, lo * f), (hi, hi * f)],
                        band.stroke_width(1),
                    ))?
                    .label(if f > 1.0 { "±5 %" } else { "" })
                    .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], band));
            }
            let (train, held) = (PALETTE[0], PALETTE[1]);
            chart
                .draw_series(
                    points
                        .iter()
                        .filter(|p| p.3 && p.2)
                        .map(|p| Circle::new((p.0, p.1), 5, train.filled())),
                )?
                .label("training (A-M)")
                .legend(move |(x, y)| Circle::new((x + 10, y), 5, train.filled()));
            chart
                .draw_series(
                    points
                        .iter()
                        .filter(|p| p.3 && !p.2)
                        .map(|p| Circle::new((p.0, p.1), 5, held.filled())),
                )?
                .label("held out (N-Z)")
                .legend(move |(x, y)| Circle::new((x + 10, y), 5, held.filled()));
            chart
                .draw_series(
                    points
                        .iter()
                        .filter(|p| !p.3)
                        .map(|p| Cross::new((p.0, p.1), 5, BLACK.stroke_width(2))),
                )?
                .label("left out (suspect)")
                .legend(|(x, y)| Cross::new((x + 10, y), 5, BLACK.stroke_width(2)));
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperLeft)
                .label_font((FONT_FAMILY, TEXT))
                .background_style(WHITE.mix(0.9))
                .border_style(RGBColor(200, 200, 200))
                .draw()?;
        }
        Ok(())
    }
}

/// The mean error per manufacturer, UDDS and HWFET side by side.
#[derive(Debug, Clone)]
pub struct ErrorByManufacturer {
    /// (manufacturer, vehicles, mean UDDS error, mean HWFET error), alphabetically.
    rows: Vec<(String, usize, f64, f64)>,
}

impl ErrorByManufacturer {
    /// The chart of `v`'s usable vehicles.
    pub fn new(v: &Validation) -> Self {
        let mut by: std::collections::BTreeMap<String, Vec<&Row>> = Default::default();
        for r in v.rows.iter().filter(|r| r.status == "ok") {
            by.entry(r.manufacturer.clone()).or_default().push(r);
        }
        let rows = by
            .into_iter()
            .map(|(m, rs)| {
                let n = rs.len() as f64;
                (
                    m,
                    rs.len(),
                    rs.iter().map(|r| r.udds_error).sum::<f64>() / n,
                    rs.iter().map(|r| r.hwfet_error).sum::<f64>() / n,
                )
            })
            .collect();
        Self { rows }
    }
}

impl Chart for ErrorByManufacturer {
    fn name(&self) -> &str {
        "error_by_manufacturer"
    }

    fn size(&self) -> (u32, u32) {
        (1100, 160 + 44 * self.rows.len().max(1) as u32)
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        let body = titled_body(
            root,
            "Mean error of predicted wall consumption, by manufacturer",
        )?;
        let n = self.rows.len().max(1);
        let extreme = self
            .rows
            .iter()
            .flat_map(|r| [r.2.abs(), r.3.abs()])
            .fold(0.05f64, f64::max)
            * 100.0
            * 1.1;
        let mut chart = ChartBuilder::on(&body)
            .margin(16)
            .x_label_area_size(56)
            .y_label_area_size(300)
            .build_cartesian_2d(-extreme..extreme, 0.0..n as f64)?;
        let names: Vec<String> = self
            .rows
            .iter()
            .map(|r| format!("{} ({})", r.0, r.1))
            .collect();
        chart
            .configure_mesh()
            .x_desc("predicted / measured − 1 (%)")
            .y_labels(n)
            .y_label_formatter(&|y: &f64| {
                let k = (n as f64 - y - 0.5).round();
                if (y.fract() - 0.5).abs() < 1e-9 && k >= 0.0 && (k as usize) < names.len() {
                    names[k as usize].clone()
                } else {
                    String::new()
                }
            })
            .disable_y_mesh()
            .label_style((FONT_FAMILY, TEXT))
            .axis_desc_style((FONT_FAMILY, AXIS_TEXT))
            .light_line_style(RGBColor(246, 246, 246))
            .bold_line_style(RGBColor(222, 222, 222))
            .draw()?;
        let (cu, ch) = (PALETTE[0], PALETTE[2]);
        let top = |k: usize| (n - k) as f64;
        chart
            .draw_series(self.rows.iter().enumerate().map(|(k, r)| {
                Rectangle::new(
                    [(0.0, top(k) - 0.5), (100.0 * r.2, top(k) - 0.1)],
                    cu.filled(),
                )
            }))?
            .label("UDDS")
            .legend(move |(x, y)| Rectangle::new([(x, y - 6), (x + 20, y + 6)], cu.filled()));
        chart
            .draw_series(self.rows.iter().enumerate().map(|(k, r)| {
                Rectangle::new(
                    [(0.0, top(k) - 0.9), (100.0 * r.3, top(k) - 0.5)],
                    ch.filled(),
                )
            }))?
            .label("HWFET")
            .legend(move |(x, y)| Rectangle::new([(x, y - 6), (x + 20, y + 6)], ch.filled()));
        // Each manufacturer's name (and vehicle count) beside its bars, right-aligned.
        let style = TextStyle::from((FONT_FAMILY, TEXT).into_font()).pos(
            plotters::style::text_anchor::Pos::new(
                plotters::style::text_anchor::HPos::Right,
                plotters::style::text_anchor::VPos::Center,
            ),
        );
        for (k, r) in self.rows.iter().enumerate() {
            let (px, py) = chart.backend_coord(&(-extreme, top(k) - 0.5));
            body.draw(&Text::new(
                format!("{} ({})", r.0, r.1),
                (px - 10, py),
                style.clone(),
            ))?;
        }
        for x in [-5.0, 0.0, 5.0] {
            chart.draw_series(LineSeries::new(
                [(x, 0.0), (x, n as f64)],
                BLACK.mix(if x == 0.0 { 0.8 } else { 0.3 }),
            ))?;
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::LowerRight)
            .label_font((FONT_FAMILY, TEXT))
            .background_style(WHITE.mix(0.9))
            .border_style(RGBColor(200, 200, 200))
            .draw()?;
        Ok(())
    }
}

/// Writes both charts (SVG and PNG) into `dir`.
pub fn save_validation_plots(v: &Validation, dir: &Path) -> Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    out.extend(crate::output::write_chart(dir, &ValidationScatter::new(v))?);
    out.extend(crate::output::write_chart(
        dir,
        &ErrorByManufacturer::new(v),
    )?);
    Ok(out)
}
