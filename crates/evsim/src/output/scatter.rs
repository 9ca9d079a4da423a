//! A scatter chart of figures against one input, one panel a figure, in groups (a sweep's
//! cycles, or the values of a third column): the sweep's own plots and `evsim sweep plot`.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::charts::{titled_body, AXIS_TEXT, TEXT};
use super::plot::{Chart, FONT_FAMILY, PALETTE};

/// The most points drawn per group (evenly spaced through the rows): a million-case sweep
/// stays a readable figure and a small file.
pub const MAX_POINTS: usize = 5_000;

/// Points in groups, each with its legend text.
pub type Groups = Vec<(String, Vec<(f64, f64)>)>;

/// Panels of points against one input, stacked, sharing the x axis.
#[derive(Debug, Clone)]
pub struct ScatterChart {
    /// File stem.
    pub name: String,
    /// Title.
    pub title: String,
    /// X-axis label.
    pub x_label: String,
    /// (y-axis label, groups) per panel, top to bottom.
    pub panels: Vec<(String, Groups)>,
}

impl ScatterChart {
    /// A chart of one panel, its groups each thinned to [`MAX_POINTS`] and cleared of
    /// non-finite points.
    pub fn new(name: &str, title: &str, x_label: &str, y_label: &str, groups: Groups) -> Self {
        Self::stacked(name, title, x_label, vec![(y_label.to_string(), groups)])
    }

    /// A chart of stacked panels, (y-axis label, groups) each, top to bottom.
    pub fn stacked(name: &str, title: &str, x_label: &str, panels: Vec<(String, Groups)>) -> Self {
        let thin = |groups: Groups| -> Groups {
            groups
                .into_iter()
                .map(|(label, points)| {
                    let finite: Vec<(f64, f64)> = points
                        .into_iter()
                        .filter(|p| p.0.is_finite() && p.1.is_finite())
                        .collect();
                    let step = finite.len().div_ceil(MAX_POINTS).max(1);
                    (label, finite.into_iter().step_by(step).collect())
                })
                .collect()
        };
        Self {
            name: name.into(),
            title: title.into(),
            x_label: x_label.into(),
            panels: panels.into_iter().map(|(y, g)| (y, thin(g))).collect(),
        }
    }
}

fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = if hi > lo {
        0.05 * (hi - lo)
    } else {
        0.5 * hi.abs().max(1.0)
    };
    (lo - pad, hi + pad)
}

impl Chart for ScatterChart {
    fn name(&self) -> &str {
        &self.name
    }

    fn size(&self) -> (u32, u32) {
        (1000, 420 + 280 * self.panels.len().max(1) as u32)
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        let body = titled_body(root, &self.title)?;
        let all = || {
            self.panels
                .iter()
                .flat_map(|(_, g)| g.iter().flat_map(|(_, p)| p.iter()))
        };
        // One x range for every panel, so that they line up.
        let (x0, x1) = range(all().map(|p| p.0));
        let areas = body.split_evenly((self.panels.len().max(1), 1));
        let last = self.panels.len().saturating_sub(1);
        for (k, ((y_label, groups), area)) in self.panels.iter().zip(&areas).enumerate() {
            let (y0, y1) = range(groups.iter().flat_map(|(_, p)| p.iter()).map(|p| p.1));
            let mut chart = ChartBuilder::on(area)
                .margin(16)
                .margin_right(30)
                .x_label_area_size(60)
                .y_label_area_size(90)
                .build_cartesian_2d(x0..x1, y0..y1)?;
            chart
                .configure_mesh()
                .x_desc(if k == last { self.x_label.as_str() } else { "" })
                .y_desc(y_label.as_str())
                .label_style((FONT_FAMILY, TEXT))
                .axis_desc_style((FONT_FAMILY, AXIS_TEXT))
                .light_line_style(RGBColor(246, 246, 246))
                .bold_line_style(RGBColor(222, 222, 222))
                .draw()?;
            for (i, (label, points)) in groups.iter().enumerate() {
                let color = PALETTE[i % PALETTE.len()];
                // A group of one point (a chosen design) is drawn larger, over the others.
                let radius = if points.len() == 1 { 7 } else { 3 };
                let drawn = chart.draw_series(
                    points
                        .iter()
                        .map(|&p| Circle::new(p, radius, color.filled())),
                )?;
                if !label.is_empty() {
                    drawn
                        .label(label.as_str())
                        .legend(move |(x, y)| Circle::new((x + 10, y), 4, color.filled()));
                }
            }
            // The legend once, in the top panel.
            if k == 0 && groups.iter().any(|(l, _)| !l.is_empty()) {
                chart
                    .configure_series_labels()
                    .position(SeriesLabelPosition::UpperLeft)
                    .background_style(WHITE.mix(0.85))
                    .border_style(RGBColor(180, 180, 180))
                    .label_font((FONT_FAMILY, TEXT))
                    .draw()?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn groups_are_thinned_and_cleared_and_render() {
        let many: Vec<(f64, f64)> = (0..12_345)
            .map(|i| (f64::from(i), f64::from(i % 7)))
            .collect();
        let c = ScatterChart::new(
            "s",
            "t",
            "x",
            "y",
            vec![
                ("a".into(), many),
                ("b".into(), vec![(1.0, f64::NAN), (2.0, 3.0)]),
            ],
        );
        let groups = &c.panels[0].1;
        assert!(groups[0].1.len() <= MAX_POINTS && groups[0].1.len() >= MAX_POINTS / 2);
        assert_eq!(groups[0].1[0], (0.0, 0.0));
        assert_eq!(groups[1].1, [(2.0, 3.0)]);
        let svg = super::super::plot::to_svg(&c).unwrap();
        assert!(svg.contains("<circle"));
        // Both groups in the legend.
        assert!(svg.lines().any(|l| l.trim() == "a") && svg.lines().any(|l| l.trim() == "b"));
    }
}
