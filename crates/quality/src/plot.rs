//! The study's charts, drawn with plotters into PNG files (text in egui's default font).

use std::path::Path;
use std::sync::Once;

use plotters::prelude::*;

/// One line of a chart: its name and points.
pub type Series = (String, Vec<(f64, f64)>);

pub use plotters::chart::SeriesLabelPosition;

fn fonts() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        plotters::style::register_font("sans-serif", FontStyle::Normal, epaint_default_fonts::UBUNTU_LIGHT)
            .unwrap_or_else(|_| panic!("egui's default font is a valid TrueType font"));
    });
}

fn plot_error<E: std::fmt::Display>(path: &Path) -> impl FnOnce(E) -> anyhow::Error + '_ {
    move |e| anyhow::anyhow!("cannot draw {}: {e}", path.display())
}

/// How a chart's axes go: labels, ranges, a log scale on y, where the legend sits.
pub struct Axes<'a> {
    /// Label of x.
    pub x_label: &'a str,
    /// Label of y.
    pub y_label: &'a str,
    /// Range of x.
    pub x: std::ops::Range<f64>,
    /// Range of y.
    pub y: std::ops::Range<f64>,
    /// A log scale on y.
    pub log_y: bool,
    /// Where the legend goes.
    pub legend: SeriesLabelPosition,
}

/// A line chart of `series`.
pub fn lines(path: &Path, title: &str, axes: Axes<'_>, series: &[Series]) -> anyhow::Result<()> {
    let Axes { x_label, y_label, x, y, log_y, legend } = axes;
    fonts();
    let root = BitMapBackend::new(path, (900, 560)).into_drawing_area();
    root.fill(&WHITE).map_err(plot_error(path))?;
    let mut builder = ChartBuilder::on(&root);
    builder.caption(title, ("sans-serif", 24)).margin(16).x_label_area_size(44).y_label_area_size(72);
    let colour = |i: usize| Palette99::pick(i).to_rgba();
    macro_rules! draw {
        ($chart:expr) => {{
            let mut chart = $chart;
            chart
                .configure_mesh()
                .x_desc(x_label)
                .y_desc(y_label)
                .label_style(("sans-serif", 15))
                .draw()
                .map_err(plot_error(path))?;
            for (i, (name, points)) in series.iter().enumerate() {
                let c = colour(i);
                chart
                    .draw_series(LineSeries::new(points.iter().copied(), c.stroke_width(2)))
                    .map_err(plot_error(path))?
                    .label(name.as_str())
                    .legend(move |(px, py)| {
                        PathElement::new(vec![(px, py), (px + 24, py)], c.stroke_width(2))
                    });
            }
            chart
                .configure_series_labels()
                .position(legend)
                .label_font(("sans-serif", 15))
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .draw()
                .map_err(plot_error(path))?;
        }};
    }
    if log_y {
        draw!(builder.build_cartesian_2d(x, y.log_scale()).map_err(plot_error(path))?);
    } else {
        draw!(builder.build_cartesian_2d(x, y).map_err(plot_error(path))?);
    }
    root.present().map_err(plot_error(path))?;
    Ok(())
}

/// Avalanche bias matrices side by side: input bit across, output bit up, white for no bias
/// and full red for a bias of 0.1 or more either way.
pub fn bias_maps(path: &Path, maps: &[(String, Vec<[f64; 32]>)]) -> anyhow::Result<()> {
    fonts();
    let root = BitMapBackend::new(path, (1200, 260 * maps.len() as u32)).into_drawing_area();
    root.fill(&WHITE).map_err(plot_error(path))?;
    for (area, (name, bias)) in root.split_evenly((maps.len(), 1)).iter().zip(maps) {
        let mut chart = ChartBuilder::on(area)
            .caption(format!("{name}: flip rate - 1/2"), ("sans-serif", 20))
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(40)
            .build_cartesian_2d(0..bias.len() as i32, 0..32)
            .map_err(plot_error(path))?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("input bit (x 0-31, y 32-63, seed 64-95)")
            .y_desc("output bit")
            .label_style(("sans-serif", 13))
            .draw()
            .map_err(plot_error(path))?;
        let cells = bias.iter().enumerate().flat_map(|(i, row)| {
            row.iter().enumerate().map(move |(j, &b)| {
                let t = (b.abs() / 0.1).min(1.0);
                let c = RGBColor(255, (255.0 * (1.0 - t)) as u8, (255.0 * (1.0 - t)) as u8);
                Rectangle::new([(i as i32, j as i32), (i as i32 + 1, j as i32 + 1)], c.filled())
            })
        });
        chart.draw_series(cells).map_err(plot_error(path))?;
    }
    root.present().map_err(plot_error(path))?;
    Ok(())
}
