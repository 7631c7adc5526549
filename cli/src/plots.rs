//! Figures as PNG and SVG (`plotters`, the DejaVu Sans font compiled in, so no system font
//! library is needed): lines with optional error bars, bars with 95 % intervals, and a policy
//! surface with the samples drawn as circles sized by their weight.

use std::path::Path;
use std::sync::Once;

use anyhow::{anyhow, Result};
use plotters::prelude::*;

static FONT: Once = Once::new();

fn ensure_font() {
    FONT.call_once(|| {
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            dejavu::sans::regular(),
        );
    });
}

/// One line of a line plot.
#[derive(Debug, Clone)]
pub struct Series {
    pub name: String,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    /// Half widths of error bars, one per point.
    pub err: Option<Vec<f64>>,
}

const COLOURS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
];

fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = ((hi - lo) * 0.05).max(1e-9);
    (lo - pad, hi + pad)
}

macro_rules! on_both_backends {
    ($stem:expr, |$area:ident| $body:block) => {{
        ensure_font();
        let stem: &Path = $stem;
        if let Some(dir) = stem.parent() {
            if !dir.as_os_str().is_empty() {
                std::fs::create_dir_all(dir)?;
            }
        }
        let svg = stem.with_extension("svg");
        let png = stem.with_extension("png");
        {
            let $area = SVGBackend::new(&svg, (900, 600)).into_drawing_area();
            $body
            $area.present().map_err(|e| anyhow!("{}: {e}", svg.display()))?;
        }
        {
            let $area = BitMapBackend::new(&png, (900, 600)).into_drawing_area();
            $body
            $area.present().map_err(|e| anyhow!("{}: {e}", png.display()))?;
        }
        Ok(())
    }};
}

/// Lines (with error bars where given) in `stem.png` and `stem.svg`.
pub fn lines(
    stem: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
) -> Result<()> {
    let xs = range(series.iter().flat_map(|s| s.x.iter().copied()));
    let ys = range(series.iter().flat_map(|s| {
        let e = s.err.clone().unwrap_or_else(|| vec![0.0; s.y.len()]);
        s.y.iter()
            .zip(e)
            .flat_map(|(y, e)| [y - e, y + e])
            .collect::<Vec<_>>()
    }));
    on_both_backends!(stem, |area| {
        area.fill(&WHITE).map_err(|e| anyhow!("{e}"))?;
        let mut chart = ChartBuilder::on(&area)
            .caption(title, ("sans-serif", 22))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .build_cartesian_2d(xs.0..xs.1, ys.0..ys.1)
            .map_err(|e| anyhow!("{e}"))?;
        chart
            .configure_mesh()
            .x_desc(x_label)
            .y_desc(y_label)
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(|e| anyhow!("{e}"))?;
        for (i, s) in series.iter().enumerate() {
            let colour = COLOURS[i % COLOURS.len()];
            let points: Vec<(f64, f64)> = s.x.iter().copied().zip(s.y.iter().copied()).collect();
            chart
                .draw_series(LineSeries::new(points.clone(), colour.stroke_width(2)))
                .map_err(|e| anyhow!("{e}"))?
                .label(s.name.clone())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour));
            chart
                .draw_series(points.iter().map(|&p| Circle::new(p, 3, colour.filled())))
                .map_err(|e| anyhow!("{e}"))?;
            if let Some(err) = &s.err {
                chart
                    .draw_series(
                        points.iter().zip(err).map(|(&(x, y), e)| {
                            ErrorBar::new_vertical(x, y - e, y, y + e, colour, 6)
                        }),
                    )
                    .map_err(|e| anyhow!("{e}"))?;
            }
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .label_font(("sans-serif", 14))
            .draw()
            .map_err(|e| anyhow!("{e}"))?;
    })
}

/// Bars as points with 95 % intervals, one per label.
pub fn bars(stem: &Path, title: &str, y_label: &str, bars: &[(String, f64, f64)]) -> Result<()> {
    let ys = range(bars.iter().flat_map(|b| [b.1 - b.2, b.1 + b.2, 0.0]));
    let labels: Vec<String> = bars.iter().map(|b| b.0.clone()).collect();
    on_both_backends!(stem, |area| {
        area.fill(&WHITE).map_err(|e| anyhow!("{e}"))?;
        let n = bars.len().max(1) as f64;
        let mut chart = ChartBuilder::on(&area)
            .caption(title, ("sans-serif", 22))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .build_cartesian_2d(-0.5..n - 0.5, ys.0..ys.1)
            .map_err(|e| anyhow!("{e}"))?;
        let names = labels.clone();
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_labels(bars.len().max(1))
            .x_label_formatter(&move |x: &f64| {
                let i = x.round();
                if (x - i).abs() < 1e-6 && i >= 0.0 {
                    names.get(i as usize).cloned().unwrap_or_default()
                } else {
                    String::new()
                }
            })
            .y_desc(y_label)
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(|e| anyhow!("{e}"))?;
        for (i, b) in bars.iter().enumerate() {
            let colour = COLOURS[i % COLOURS.len()];
            let x = i as f64;
            chart
                .draw_series(std::iter::once(Rectangle::new(
                    [(x - 0.3, 0.0), (x + 0.3, b.1)],
                    colour.mix(0.6).filled(),
                )))
                .map_err(|e| anyhow!("{e}"))?;
            chart
                .draw_series(std::iter::once(ErrorBar::new_vertical(
                    x,
                    b.1 - b.2,
                    b.1,
                    b.1 + b.2,
                    BLACK,
                    10,
                )))
                .map_err(|e| anyhow!("{e}"))?;
        }
    })
}

/// The colour of a surface cell whose value lies `t` of the way up the colour scale (0 blue,
/// 1 red): the map the cells and their colour bar share.
fn scale_colour(t: f64) -> HSLColor {
    HSLColor(0.66 * (1.0 - t.clamp(0.0, 1.0)), 0.8, 0.55)
}

/// Width of the colour bar's area at the right of a surface figure, pixels.
const COLOUR_BAR_WIDTH: u32 = 130;

/// A surface `z(x, y)` on a grid as coloured cells, with points drawn as circles whose radius
/// grows with their weight (the paper's figs. 7-8), and at its right a colour bar that gives the
/// value of each colour in `labels.2` (what z is, with its unit).
pub fn surface(
    stem: &Path,
    title: &str,
    labels: (&str, &str, &str),
    grid: (&[f64], &[f64], &[Vec<f64>]),
    points: &[(f64, f64, f64)],
) -> Result<()> {
    let (xs, ys, z) = grid;
    if xs.len() < 2 || ys.len() < 2 {
        return Err(anyhow!("a surface needs at least 2 x 2 grid points"));
    }
    let zr = range(z.iter().flatten().copied());
    let max_w = points.iter().map(|p| p.2).fold(0.0, f64::max).max(1e-12);
    on_both_backends!(stem, |area| {
        area.fill(&WHITE).map_err(|e| anyhow!("{e}"))?;
        let area = area
            .titled(title, ("sans-serif", 20))
            .map_err(|e| anyhow!("{e}"))?;
        let width = area.dim_in_pixel().0;
        let (plot, bar) = area.split_horizontally(width.saturating_sub(COLOUR_BAR_WIDTH));
        let mut chart = ChartBuilder::on(&plot)
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(xs[0]..xs[xs.len() - 1], ys[0]..ys[ys.len() - 1])
            .map_err(|e| anyhow!("{e}"))?;
        chart
            .configure_mesh()
            .x_desc(labels.0)
            .y_desc(labels.1)
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(|e| anyhow!("{e}"))?;
        let mut cells = Vec::new();
        for i in 0..xs.len() - 1 {
            for j in 0..ys.len() - 1 {
                let t = (z[i][j] - zr.0) / (zr.1 - zr.0);
                cells.push(Rectangle::new(
                    [(xs[i], ys[j]), (xs[i + 1], ys[j + 1])],
                    scale_colour(t).filled(),
                ));
            }
        }
        chart.draw_series(cells).map_err(|e| anyhow!("{e}"))?;
        chart
            .draw_series(points.iter().map(|&(x, y, w)| {
                let r = 1.0 + 9.0 * (w / max_w).sqrt();
                Circle::new((x, y), r as i32, BLACK.stroke_width(1))
            }))
            .map_err(|e| anyhow!("{e}"))?;
        // The colour bar: the same map over the same range, its values on the right axis. The
        // top and bottom margins line it up with the plot's area (12 + the x labels' 40 below).
        let mut scale = ChartBuilder::on(&bar)
            .margin_top(12)
            .margin_bottom(52)
            .margin_left(8)
            .margin_right(4)
            .right_y_label_area_size(62)
            .build_cartesian_2d(0.0..1.0, zr.0..zr.1)
            .map_err(|e| anyhow!("{e}"))?;
        scale
            .configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .y_desc(labels.2)
            .y_labels(8)
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(|e| anyhow!("{e}"))?;
        let steps = 100;
        let step = (zr.1 - zr.0) / steps as f64;
        scale
            .draw_series((0..steps).map(|k| {
                let low = zr.0 + step * k as f64;
                Rectangle::new(
                    [(0.0, low), (1.0, low + step)],
                    scale_colour((k as f64 + 0.5) / steps as f64).filled(),
                )
            }))
            .map_err(|e| anyhow!("{e}"))?;
        scale
            .draw_series(std::iter::once(Rectangle::new(
                [(0.0, zr.0), (1.0, zr.1)],
                BLACK.stroke_width(1),
            )))
            .map_err(|e| anyhow!("{e}"))?;
    })
}

#[cfg(test)]
mod tests {
    /// The colour bar is drawn: its label (with the unit) is in the SVG, and its 100 steps
    /// beside the grid's cells.
    #[test]
    fn a_surface_has_a_colour_bar_with_its_label() {
        let dir = tempfile::tempdir().expect("tempdir");
        let stem = dir.path().join("surface");
        let xs: Vec<f64> = (0..5).map(|i| i as f64 * 0.5).collect();
        let ys = xs.clone();
        let z: Vec<Vec<f64>> = xs
            .iter()
            .map(|x| ys.iter().map(|y| x + y).collect())
            .collect();
        super::surface(
            &stem,
            "t",
            ("x (m)", "y (m)", "z (m/s)"),
            (&xs, &ys, &z),
            &[(1.0, 1.0, 1.0)],
        )
        .expect("drawn");
        let svg = std::fs::read_to_string(stem.with_extension("svg")).expect("svg");
        assert!(svg.contains("z (m/s)"), "no colour bar label");
        let cells = (xs.len() - 1) * (ys.len() - 1);
        assert!(
            svg.matches("<rect").count() >= cells + 100,
            "{} rectangles",
            svg.matches("<rect").count()
        );
        assert!(stem.with_extension("png").exists());
    }
}
