//! SVG line plots (plotters) for the `run` report.

use plotters::coord::Shift;
use plotters::prelude::*;

/// Colours of the series, in order.
const COLORS: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];

/// How a series is drawn.
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum Style {
    Line,
    Dashed,
    /// Markers only.
    Points,
    /// Vertical bars from 0 (a spectrum), with markers.
    Stems,
}

/// One curve of a plot.
#[derive(Clone)]
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub style: Style,
    /// Index into the colour list; `None`: grey.
    pub color: Option<usize>,
}

impl Series {
    pub fn new(
        label: impl Into<String>,
        points: Vec<(f64, f64)>,
        style: Style,
        color: usize,
    ) -> Self {
        Series {
            label: label.into(),
            points,
            style,
            color: Some(color),
        }
    }

    /// A grey reference line without a legend entry when `label` is empty.
    pub fn reference(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Series {
            label: label.into(),
            points,
            style: Style::Dashed,
            color: None,
        }
    }
}

/// One chart: title, axis labels (quantity and unit) and curves.
#[derive(Clone)]
pub struct Plot {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
    /// Fixed x range (otherwise the data's).
    pub x_range: Option<(f64, f64)>,
    /// Fixed y range (otherwise the data's, with a margin).
    pub y_range: Option<(f64, f64)>,
}

impl Plot {
    pub fn new(title: &str, x_label: &str, y_label: &str, series: Vec<Series>) -> Plot {
        Plot {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series,
            x_range: None,
            y_range: None,
        }
    }

    pub fn x_range(mut self, a: f64, b: f64) -> Plot {
        self.x_range = Some((a, b));
        self
    }

    pub fn y_range(mut self, a: f64, b: f64) -> Plot {
        self.y_range = Some((a, b));
        self
    }

    fn ranges(&self) -> ((f64, f64), (f64, f64)) {
        let finite = |v: f64| v.is_finite();
        let xs = self
            .series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.0))
            .filter(|v| finite(*v));
        let ys = self
            .series
            .iter()
            .flat_map(|s| {
                let stem = s.style == Style::Stems;
                s.points
                    .iter()
                    .map(|p| p.1)
                    .chain(stem.then_some(0.0))
                    .collect::<Vec<_>>()
            })
            .filter(|v| finite(*v));
        let span = |it: &mut dyn Iterator<Item = f64>| {
            it.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            })
        };
        let (mut x0, mut x1) = self.x_range.unwrap_or_else(|| span(&mut xs.into_iter()));
        let (mut y0, mut y1) = self.y_range.unwrap_or_else(|| {
            let (a, b) = span(&mut ys.into_iter());
            let m = 0.05 * (b - a).abs().max(1e-12 * a.abs().max(b.abs()));
            (a - m, b + m)
        });
        if !(x0.is_finite() && x1.is_finite()) {
            (x0, x1) = (0.0, 1.0);
        }
        if !(y0.is_finite() && y1.is_finite()) {
            (y0, y1) = (0.0, 1.0);
        }
        if x1 <= x0 {
            (x0, x1) = (x0 - 0.5, x0 + 0.5);
        }
        if y1 <= y0 {
            let m = 0.5 * y0.abs().max(1e-9);
            (y0, y1) = (y0 - m, y0 + m);
        }
        ((x0, x1), (y0, y1))
    }

    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> anyhow::Result<()>
    where
        DB::ErrorType: 'static,
    {
        let ((x0, x1), (y0, y1)) = self.ranges();
        let mut chart = ChartBuilder::on(area)
            .caption(&self.title, ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(42)
            .y_label_area_size(70)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|e| anyhow::anyhow!("plot {}: {e:?}", self.title))?;
        chart
            .configure_mesh()
            .x_desc(&self.x_label)
            .y_desc(&self.y_label)
            .label_style(("sans-serif", 13))
            .axis_desc_style(("sans-serif", 14))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(|e| anyhow::anyhow!("plot {}: {e:?}", self.title))?;
        let mut legend = false;
        for s in &self.series {
            let color = s
                .color
                .map_or(RGBColor(150, 150, 150), |i| COLORS[i % COLORS.len()]);
            let pts: Vec<(f64, f64)> = s
                .points
                .iter()
                .copied()
                .filter(|p| p.0.is_finite() && p.1.is_finite())
                .collect();
            let width = if s.color.is_some() { 2 } else { 1 };
            let style = ShapeStyle::from(&color).stroke_width(width);
            let anno = match s.style {
                Style::Line => chart.draw_series(LineSeries::new(pts, style)),
                Style::Dashed => chart.draw_series(DashedLineSeries::new(pts, 6, 4, style)),
                Style::Points => chart.draw_series(
                    pts.into_iter()
                        .map(|p| Circle::new(p, 4, ShapeStyle::from(&color).filled())),
                ),
                Style::Stems => {
                    for p in &pts {
                        chart
                            .draw_series(LineSeries::new([(p.0, 0.0), *p], style))
                            .map_err(|e| anyhow::anyhow!("plot {}: {e:?}", self.title))?;
                    }
                    chart.draw_series(
                        pts.into_iter()
                            .map(|p| Circle::new(p, 4, ShapeStyle::from(&color).filled())),
                    )
                }
            }
            .map_err(|e| anyhow::anyhow!("plot {}: {e:?}", self.title))?;
            if !s.label.is_empty() {
                legend = true;
                anno.label(s.label.clone()).legend(move |(x, y)| {
                    PathElement::new([(x, y), (x + 18, y)], color.stroke_width(2))
                });
            }
        }
        if legend {
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(RGBColor(180, 180, 180))
                .label_font(("sans-serif", 12))
                .position(SeriesLabelPosition::UpperRight)
                .draw()
                .map_err(|e| anyhow::anyhow!("plot {}: {e:?}", self.title))?;
        }
        Ok(())
    }
}

/// Width of one chart, px.
const WIDTH: u32 = 760;
/// Height of one chart, px.
const HEIGHT: u32 = 420;

/// DejaVu Sans (Bitstream Vera license, data/fonts/LICENSE), embedded so
/// that text renders the same on every machine, with or without system fonts.
static FONT: &[u8] = include_bytes!("../../../data/fonts/DejaVuSans.ttf");

/// Registers the embedded font as plotters' "sans-serif" (once).
fn register_font() -> anyhow::Result<()> {
    static DONE: std::sync::OnceLock<Result<(), String>> = std::sync::OnceLock::new();
    DONE.get_or_init(|| {
        plotters::style::register_font("sans-serif", FontStyle::Normal, FONT)
            .map_err(|_| "the embedded font is invalid".to_string())
    })
    .clone()
    .map_err(|e| anyhow::anyhow!(e))
}

/// Writes `plots`, stacked vertically, as a PNG image to `path`.
pub fn png(plots: &[Plot], path: &std::path::Path) -> anyhow::Result<()> {
    register_font()?;
    let rows = plots.len().max(1);
    let root = BitMapBackend::new(path, (WIDTH, HEIGHT * rows as u32)).into_drawing_area();
    root.fill(&WHITE)
        .map_err(|e| anyhow::anyhow!("png: {e:?}"))?;
    let areas = root.split_evenly((rows, 1));
    for (p, a) in plots.iter().zip(&areas) {
        p.draw(a)?;
    }
    root.present()
        .map_err(|e| anyhow::anyhow!("png {}: {e:?}", path.display()))?;
    Ok(())
}

/// The SVG document of `plots`, stacked vertically.
pub fn svg(plots: &[Plot]) -> anyhow::Result<String> {
    register_font()?;
    let mut out = String::new();
    {
        let rows = plots.len().max(1);
        let root =
            SVGBackend::with_string(&mut out, (WIDTH, HEIGHT * rows as u32)).into_drawing_area();
        root.fill(&WHITE)
            .map_err(|e| anyhow::anyhow!("svg: {e:?}"))?;
        let areas = root.split_evenly((rows, 1));
        for (p, a) in plots.iter().zip(&areas) {
            p.draw(a)?;
        }
        root.present().map_err(|e| anyhow::anyhow!("svg: {e:?}"))?;
    }
    Ok(out)
}
