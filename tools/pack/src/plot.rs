//! SVG time plots for the FMU documentation (plotters, SVG backend).
//!
//! Read in a browser at the page's width: text of 15-18 px (plotters writes a font of size s
//! as 0.8 s px), ticks at round values written without a trailing `.0`, a flag or mode panel
//! ticked at its values only, and the legend beside the plot rather than over the curves.

use std::ops::Range;

use plotters::coord::ranged1d::{KeyPointHint, NoDefaultFormatting, ValueFormatter};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

/// One panel: a y-axis label and named series of `(t, y)` points.
pub struct Panel {
    pub y_label: &'static str,
    pub series: Vec<(&'static str, Vec<(f64, f64)>)>,
}

const COLORS: [RGBColor; 4] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
];

const WIDTH: u32 = 860;
const PANEL_HEIGHT: u32 = 190;
/// The legend's column right of the plots.
const LEGEND_WIDTH: u32 = 180;
const TICK_FONT: u32 = 18;
const LABEL_FONT: u32 = 19;
const LEGEND_ROW: i32 = 24;

/// Stacked panels sharing the time axis, as an SVG document.
pub fn panels(title: &str, panels: &[Panel]) -> Result<String, String> {
    let mut svg = String::new();
    {
        let count = u32::try_from(panels.len()).map_err(|e| e.to_string())?;
        let root = SVGBackend::with_string(&mut svg, (WIDTH, 44 + PANEL_HEIGHT * count))
            .into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let root = root
            .titled(title, ("sans-serif", 22))
            .map_err(|e| e.to_string())?;
        let areas = root.split_evenly((panels.len(), 1));
        for (i, (panel, area)) in panels.iter().zip(areas.iter()).enumerate() {
            let (plot, legend) = area.split_horizontally(WIDTH - LEGEND_WIDTH);
            draw(panel, &plot, i + 1 == panels.len()).map_err(|e| e.to_string())?;
            draw_legend(panel, &legend).map_err(|e| e.to_string())?;
        }
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(svg)
}

/// A linear axis with ticks of our choosing, labelled by [`number`] with as many decimals as
/// the tick spacing needs (plotters' own combinator for chosen ticks, `WithKeyPoints`, cannot
/// take a label formatter for `f64`).
struct Axis {
    linear: RangedCoordf64,
    ticks: Vec<f64>,
    decimals: usize,
}

impl Axis {
    fn new(range: Range<f64>, ticks: Vec<f64>) -> Axis {
        let spacing = ticks
            .windows(2)
            .map(|w| w[1] - w[0])
            .fold(f64::INFINITY, f64::min);
        // One decimal more than the spacing's first digit: 0.05 -> 3, 200 -> 0 (trimmed).
        let decimals = if spacing.is_finite() && spacing > 0.0 {
            (1.0 - libm::log10(spacing).floor()).clamp(0.0, 15.0) as usize
        } else {
            6
        };
        Axis {
            linear: range.into(),
            ticks,
            decimals,
        }
    }
}

impl Ranged for Axis {
    type FormatOption = NoDefaultFormatting;
    type ValueType = f64;
    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        self.linear.map(value, limit)
    }
    fn key_points<Hint: KeyPointHint>(&self, _: Hint) -> Vec<f64> {
        self.ticks.clone()
    }
    fn range(&self) -> Range<f64> {
        self.linear.range()
    }
}

impl ValueFormatter<f64> for Axis {
    fn format(value: &f64) -> String {
        number(*value, 6)
    }
    fn format_ext(&self, value: &f64) -> String {
        number(*value, self.decimals)
    }
}

type Area<'a> = DrawingArea<SVGBackend<'a>, plotters::coord::Shift>;

/// The panel's plot; the time axis is described under the last panel only.
fn draw(panel: &Panel, area: &Area<'_>, last: bool) -> Result<(), Box<dyn std::error::Error>> {
    let values = || panel.series.iter().flat_map(|(_, s)| s.iter());
    let (mut t0, mut t1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for &(t, y) in values() {
        t0 = t0.min(t);
        t1 = t1.max(t);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    // A flag (0/1) or a mode (-1 to 3): whole values in [-1, 4] only, ticked at the values it
    // takes, a flag always at 0 and 1.
    let mut levels: Vec<f64> = values().map(|&(_, y)| y).collect();
    levels.sort_by(f64::total_cmp);
    levels.dedup();
    let discrete = levels
        .iter()
        .all(|y| y.fract() == 0.0 && (-1.0..=4.0).contains(y));
    let (y_ticks, low, high) = if discrete {
        if levels.iter().all(|y| *y == 0.0 || *y == 1.0) {
            levels = vec![0.0, 1.0];
        }
        let (first, last) = (levels[0], levels[levels.len() - 1]);
        (levels, first - 0.2, last + 0.2)
    } else {
        // A constant series sits in the middle of a range of half its size either way.
        let pad = if y1 > y0 {
            (y1 - y0) * 0.06
        } else {
            (y1.abs() * 0.5).max(1e-9)
        };
        let ticks = nice_ticks(y0 - pad, y1 + pad, 4);
        (ticks, y0 - pad, y1 + pad)
    };
    let x = Axis::new(t0..t1, nice_ticks(t0, t1, 8));
    let y = Axis::new(low..high, y_ticks);
    let mut chart = ChartBuilder::on(area)
        .margin(8)
        .margin_right(16)
        .x_label_area_size(if last { 48 } else { 28 })
        .y_label_area_size(92)
        .build_cartesian_2d(x, y)?;
    chart
        .configure_mesh()
        .x_desc(if last { "time [s]" } else { "" })
        .y_desc(panel.y_label)
        .label_style(("sans-serif", TICK_FONT))
        .axis_desc_style(("sans-serif", LABEL_FONT))
        .light_line_style(WHITE.mix(0.0))
        .bold_line_style(BLACK.mix(0.12))
        .draw()?;
    for (i, (_, data)) in panel.series.iter().enumerate() {
        let color = COLORS[i % COLORS.len()];
        chart.draw_series(LineSeries::new(data.iter().copied(), color.stroke_width(2)))?;
    }
    Ok(())
}

/// The names of the panel's series, each after a stroke of its colour, from the top.
fn draw_legend(panel: &Panel, area: &Area<'_>) -> Result<(), Box<dyn std::error::Error>> {
    for (i, (name, _)) in panel.series.iter().enumerate() {
        let color = COLORS[i % COLORS.len()];
        let y = 20 + LEGEND_ROW * i32::try_from(i)?;
        area.draw(&PathElement::new(
            vec![(0, y), (20, y)],
            color.stroke_width(2),
        ))?;
        area.draw(&Text::new(
            *name,
            (26, y - 8),
            ("sans-serif", TICK_FONT).into_font(),
        ))?;
    }
    Ok(())
}

/// About `count` ticks at round values (1, 2 or 5 times a power of ten apart) within
/// `[low, high]`.
fn nice_ticks(low: f64, high: f64, count: u32) -> Vec<f64> {
    let span = high - low;
    if span.is_nan() || span <= 0.0 {
        return vec![low];
    }
    let raw = span / f64::from(count);
    let magnitude = 10f64.powi(libm::log10(raw).floor() as i32);
    // The round step nearest to the raw one (from 0.7 of it up): about `count` ticks.
    let step = [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * magnitude)
        .find(|s| *s >= 0.7 * raw)
        .unwrap_or(10.0 * magnitude);
    // Ends on the bounds when they are multiples of the step, despite rounding.
    let first = (low / step - 1e-9).ceil() as i64;
    let last = (high / step + 1e-9).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

/// A tick value as people write it, to `decimals` places: `1500`, `0.25`, `-0.1` (no trailing
/// `.0`, no `0.30000000000000004`).
fn number(v: f64, decimals: usize) -> String {
    let text = format!("{v:.decimals$}");
    let text = if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.')
    } else {
        &text
    };
    if text == "-0" {
        "0".into()
    } else {
        text.into()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn labels(low: f64, high: f64, count: u32) -> Vec<String> {
        let axis = Axis::new(low..high, nice_ticks(low, high, count));
        axis.ticks.iter().map(|v| axis.format_ext(v)).collect()
    }

    #[test]
    fn ticks_are_round_and_written_plainly() {
        let quarter_tenths = [
            "0", "0.05", "0.1", "0.15", "0.2", "0.25", "0.3", "0.35", "0.4",
        ];
        assert_eq!(labels(0.0, 0.4, 8), quarter_tenths);
        assert_eq!(
            labels(480.0, 1520.0, 5),
            ["600", "800", "1000", "1200", "1400"]
        );
        let negative = ["-1000", "-800", "-600", "-400", "-200", "0"];
        assert_eq!(labels(-1030.0, 30.0, 5), negative);
        // A tiny span keeps its digits.
        let tiny = [
            "0.00000001",
            "0.000000015",
            "0.00000002",
            "0.000000025",
            "0.00000003",
        ];
        assert_eq!(labels(1e-8, 3e-8, 4), tiny);
        assert_eq!(number(0.30000000000000004, 6), "0.3");
        assert_eq!(number(-0.0, 6), "0");
        assert_eq!(number(1500.0, 0), "1500");
    }
}
