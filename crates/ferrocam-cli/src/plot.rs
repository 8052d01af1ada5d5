//! Line and scatter plots rendered to both SVG and PNG.
//!
//! A [`Figure`] is a stack of [`Panel`]s sharing one x axis (time, angle or frequency;
//! linear or logarithmic); each panel has a y label with its unit and any number of named
//! [`Series`], drawn as lines or points, with a legend placed in the emptiest corner.
//! [`Figure::save`] stages `<stem>.svg` and `<stem>.png` in an [`OutDir`]: plotters draws
//! the SVG, resvg renders the PNG from it (anti-aliased). Text is set in DejaVu Sans
//! embedded in the binary, so PNG rendering needs no system fonts.
//!
//! ```no_run
//! # fn main() -> anyhow::Result<()> {
//! use ferrocam_cli::plot::{Figure, Panel};
//! let t: Vec<f64> = (0..100).map(|i| f64::from(i) * 1e-3).collect();
//! let out = ferrocam_cli::output::OutDir::create("out".as_ref())?;
//! Figure::new("Torque", "time t [s]")
//!     .panel(Panel::new("torque T [N·m]").line("cheb5", t.iter().map(|&t| (t, 10.0 * t))))
//!     .save(&out, "torque")?;
//! out.commit()?;
//! # Ok(())
//! # }
//! ```

use std::io::Write as _;
use std::ops::Range;
use std::sync::{Arc, Once, OnceLock};

use anyhow::{Result, anyhow};
use plotters::coord::Shift;
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::prelude::*;
use resvg::{tiny_skia, usvg};

use crate::output::OutDir;

/// DejaVu Sans (Debian `fonts-dejavu-core`), registered as plotters' `sans-serif` (text
/// metrics) and as resvg's (rendering).
const FONT: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");
const FAMILY: &str = "sans-serif";
/// Pixel size of one figure: width, and the height of each panel and of the title.
const WIDTH: u32 = 1100;
const PANEL_HEIGHT: u32 = 260;
const TITLE_HEIGHT: u32 = 40;
/// plotters rounds every coordinate to a whole unit of its canvas, which makes curves
/// visibly stepped at 1 unit per pixel; the figure is drawn on a canvas this many times
/// finer and the SVG declares the pixel size above (its viewBox keeps the fine
/// coordinates), so the SVG and the PNG resvg renders from it are resolved to ¼ pixel.
const FINE: u32 = 4;

/// `v` pixels in canvas units.
const fn px(v: u32) -> u32 {
    v * FINE
}

/// `v` pixels in canvas units, as a signed backend coordinate.
#[allow(clippy::cast_possible_wrap)] // px of a small constant: far below i32::MAX
const fn ipx(v: u32) -> i32 {
    px(v) as i32
}
/// Distinguishable colours (the "tab10" set), cycled per panel.
const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
];

/// Scale of the shared x axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scale {
    /// Linear.
    Linear,
    /// Base-10 logarithmic (Bode plots); points with x ≤ 0 are left out.
    Log,
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mark {
    /// A polyline through the points.
    Line,
    /// A dot at each point (measurements, estimates).
    Points,
}

/// A named set of (x, y) points. Non-finite points are skipped.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend entry.
    pub name: String,
    /// The points.
    pub points: Vec<(f64, f64)>,
    /// Line or points.
    pub mark: Mark,
}

/// One plot area of a figure: a y label with unit and its series.
#[derive(Debug, Clone)]
pub struct Panel {
    y_label: String,
    series: Vec<Series>,
}

impl Panel {
    /// An empty panel with y axis label `y_label`, e.g. `"torque T [N·m]"`.
    #[must_use]
    pub fn new(y_label: impl Into<String>) -> Self {
        Self {
            y_label: y_label.into(),
            series: Vec::new(),
        }
    }

    /// Adds a series drawn as a line.
    #[must_use]
    pub fn line(
        self,
        name: impl Into<String>,
        points: impl IntoIterator<Item = (f64, f64)>,
    ) -> Self {
        self.series(name, points, Mark::Line)
    }

    /// Adds a series drawn as points.
    #[must_use]
    pub fn points(
        self,
        name: impl Into<String>,
        points: impl IntoIterator<Item = (f64, f64)>,
    ) -> Self {
        self.series(name, points, Mark::Points)
    }

    /// Adds a series drawn with `mark`.
    #[must_use]
    pub fn series(
        mut self,
        name: impl Into<String>,
        points: impl IntoIterator<Item = (f64, f64)>,
        mark: Mark,
    ) -> Self {
        self.series.push(Series {
            name: name.into(),
            points: thin(points.into_iter().collect(), mark),
            mark,
        });
        self
    }
}

/// The most points a series keeps: ten per pixel column of the figure's width, far more
/// than the eye resolves, while a 10⁶-sample trace would make an SVG of tens of MB.
const MAX_POINTS: usize = 10 * WIDTH as usize;

/// `points` reduced to at most about [`MAX_POINTS`]: a line keeps the first, smallest,
/// largest and last point of each run of consecutive points (so peaks stay drawn), dots
/// keep every k-th point.
fn thin(points: Vec<(f64, f64)>, mark: Mark) -> Vec<(f64, f64)> {
    if points.len() <= MAX_POINTS {
        return points;
    }
    match mark {
        Mark::Points => {
            let step = points.len().div_ceil(MAX_POINTS);
            points.into_iter().step_by(step).collect()
        }
        Mark::Line => {
            let chunk = points.len().div_ceil(MAX_POINTS / 4);
            let mut kept = Vec::with_capacity(MAX_POINTS + 4);
            for run in points.chunks(chunk) {
                let by_y = |a: &&(f64, f64), b: &&(f64, f64)| a.1.total_cmp(&b.1);
                let (lo, hi) = (
                    run.iter().enumerate().min_by(|a, b| by_y(&a.1, &b.1)),
                    run.iter().enumerate().max_by(|a, b| by_y(&a.1, &b.1)),
                );
                let mut picks = vec![0, run.len() - 1];
                picks.extend(lo.map(|(i, _)| i));
                picks.extend(hi.map(|(i, _)| i));
                picks.sort_unstable();
                picks.dedup();
                kept.extend(picks.into_iter().map(|i| run[i]));
            }
            kept
        }
    }
}

/// Panels stacked vertically over one shared x axis, with a title.
#[derive(Debug, Clone)]
pub struct Figure {
    title: String,
    x_label: String,
    x_scale: Scale,
    panels: Vec<Panel>,
}

impl Figure {
    /// An empty figure titled `title` whose shared x axis is labelled `x_label`
    /// (with its unit, e.g. `"time t [s]"`), linear.
    #[must_use]
    pub fn new(title: impl Into<String>, x_label: impl Into<String>) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            x_scale: Scale::Linear,
            panels: Vec::new(),
        }
    }

    /// Sets the scale of the x axis.
    #[must_use]
    pub fn x_scale(mut self, scale: Scale) -> Self {
        self.x_scale = scale;
        self
    }

    /// Adds a panel below the others.
    #[must_use]
    pub fn panel(mut self, panel: Panel) -> Self {
        self.panels.push(panel);
        self
    }

    /// Stages `<stem>.svg` and `<stem>.png` in `out` (they appear on [`OutDir::commit`]).
    ///
    /// # Errors
    /// If the figure has no panel or no finite point, or a file cannot be written.
    pub fn save(&self, out: &OutDir, stem: &str) -> Result<()> {
        let svg = self.to_svg()?;
        let png = svg_to_png(&svg)?;
        out.write_with(&format!("{stem}.svg"), |w| Ok(w.write_all(svg.as_bytes())?))?;
        out.write_with(&format!("{stem}.png"), |w| Ok(w.write_all(&png)?))
    }

    /// The figure as an SVG document (for embedding, e.g. in an HTML report).
    ///
    /// # Errors
    /// If the figure has no panel or no finite point.
    pub fn to_svg(&self) -> Result<String> {
        let mut svg = String::new();
        {
            let (w, h) = self.size();
            let root = SVGBackend::with_string(&mut svg, (px(w), px(h))).into_drawing_area();
            self.draw(&root)?;
            root.present().map_err(plot_error)?;
        }
        Ok(declare_pixel_size(&svg, self.size()))
    }

    /// The figure's size in pixels.
    fn size(&self) -> (u32, u32) {
        let panels = u32::try_from(self.panels.len()).unwrap_or(1).max(1);
        (WIDTH, TITLE_HEIGHT + PANEL_HEIGHT * panels)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        register_font();
        anyhow::ensure!(
            !self.panels.is_empty(),
            "figure `{}` has no panel",
            self.title
        );
        let keep = |&(x, y): &(f64, f64)| {
            x.is_finite() && y.is_finite() && (self.x_scale == Scale::Linear || x > 0.0)
        };
        let x_range = padded_range(
            self.panels
                .iter()
                .flat_map(|p| &p.series)
                .flat_map(|s| s.points.iter().filter(|p| keep(p)).map(|p| p.0)),
            0.0,
        )
        .ok_or_else(|| anyhow!("figure `{}` has no finite point", self.title))?;

        root.fill(&WHITE).map_err(plot_error)?;
        // plotters pads the title by at most 5 canvas units: 4 pixels more above it.
        let body = root
            .margin(px(4), 0, 0, 0)
            .titled(&self.title, (FAMILY, px(24)))
            .map_err(plot_error)?;
        let areas = body.split_evenly((self.panels.len(), 1));
        for (i, (panel, area)) in self.panels.iter().zip(&areas).enumerate() {
            let y_range = padded_range(
                panel
                    .series
                    .iter()
                    .flat_map(|s| s.points.iter().filter(|p| keep(p)).map(|p| p.1)),
                0.06,
            )
            .unwrap_or(-1.0..1.0);
            let layout = PanelLayout {
                bottom: i + 1 == self.panels.len(),
                legend: self.emptiest_corner(panel, &keep, &x_range, &y_range),
            };
            match self.x_scale {
                Scale::Linear => {
                    draw_panel(area, x_range.clone(), y_range, panel, self, &layout, keep)
                }
                Scale::Log => draw_panel(
                    area,
                    x_range.clone().log_scale(),
                    y_range,
                    panel,
                    self,
                    &layout,
                    keep,
                ),
            }?;
        }
        Ok(())
    }

    /// The legend corner that covers the fewest points of `panel`: each corner's box is
    /// the outer 35 % of the plot's width and 30 % of its height.
    fn emptiest_corner(
        &self,
        panel: &Panel,
        keep: &impl Fn(&(f64, f64)) -> bool,
        x: &Range<f64>,
        y: &Range<f64>,
    ) -> SeriesLabelPosition {
        let to_axis = |v: f64| match self.x_scale {
            Scale::Linear => v,
            Scale::Log => v.log10(),
        };
        let fx = |v: f64| (to_axis(v) - to_axis(x.start)) / (to_axis(x.end) - to_axis(x.start));
        let fy = |v: f64| (v - y.start) / (y.end - y.start);
        // Upper right, upper left, lower right, lower left.
        let mut counts = [0_usize; 4];
        for &(px, py) in panel
            .series
            .iter()
            .flat_map(|s| &s.points)
            .filter(|p| keep(p))
        {
            let (right, left) = (fx(px) >= 0.65, fx(px) <= 0.35);
            let (upper, lower) = (fy(py) >= 0.70, fy(py) <= 0.30);
            counts[0] += usize::from(upper && right);
            counts[1] += usize::from(upper && left);
            counts[2] += usize::from(lower && right);
            counts[3] += usize::from(lower && left);
        }
        match (0..4).min_by_key(|&i| counts[i]) {
            Some(1) => SeriesLabelPosition::UpperLeft,
            Some(2) => SeriesLabelPosition::LowerRight,
            Some(3) => SeriesLabelPosition::LowerLeft,
            _ => SeriesLabelPosition::UpperRight,
        }
    }
}

/// Where a panel sits in its figure and where its legend goes.
struct PanelLayout {
    /// The bottom panel carries the x axis label.
    bottom: bool,
    legend: SeriesLabelPosition,
}

fn draw_panel<DB, X>(
    area: &DrawingArea<DB, Shift>,
    x_range: X,
    y_range: Range<f64>,
    panel: &Panel,
    figure: &Figure,
    layout: &PanelLayout,
    keep: impl Fn(&(f64, f64)) -> bool,
) -> Result<()>
where
    DB: DrawingBackend,
    X: AsRangedCoord<Value = f64>,
    X::CoordDescType: ValueFormatter<f64>,
{
    let mut chart = ChartBuilder::on(area)
        .margin_left(px(10))
        .margin_right(px(25))
        .margin_top(px(8))
        .margin_bottom(px(4))
        .x_label_area_size(px(if layout.bottom { 50 } else { 28 }))
        .y_label_area_size(px(90))
        .build_cartesian_2d(x_range, y_range)
        .map_err(plot_error)?;
    let mut mesh = chart.configure_mesh();
    mesh.y_desc(panel.y_label.as_str())
        .label_style((FAMILY, px(15)))
        .axis_desc_style((FAMILY, px(17)))
        .axis_style(BLACK.stroke_width(px(1)))
        .set_all_tick_mark_size(px(5))
        .light_line_style(RGBColor(235, 235, 235).stroke_width(px(1)))
        .bold_line_style(RGBColor(205, 205, 205).stroke_width(px(1)));
    if layout.bottom {
        mesh.x_desc(figure.x_label.as_str());
    }
    mesh.y_label_formatter(&tick_label);
    if figure.x_scale == Scale::Log {
        // plotters puts a tick at every 1..9 × 10^k; fewer labels keep them apart.
        mesh.x_labels(8);
    }
    mesh.x_label_formatter(&tick_label);
    mesh.draw().map_err(plot_error)?;
    for (k, series) in panel.series.iter().enumerate() {
        let color = PALETTE[k % PALETTE.len()];
        let points = series.points.iter().copied().filter(|p| keep(p));
        match series.mark {
            Mark::Line => chart
                .draw_series(LineSeries::new(points, color.stroke_width(px(2))))
                .map_err(plot_error)?
                .label(series.name.as_str())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + ipx(22), y)], color.stroke_width(px(3)))
                }),
            Mark::Points => chart
                .draw_series(points.map(|p| Circle::new(p, px(3), color.filled())))
                .map_err(plot_error)?
                .label(series.name.as_str())
                .legend(move |(x, y)| Circle::new((x + ipx(11), y), px(4), color.filled())),
        };
    }
    chart
        .configure_series_labels()
        .position(layout.legend.clone())
        .label_font((FAMILY, px(15)))
        .margin(px(5))
        .legend_area_size(px(30))
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(160, 160, 160).stroke_width(px(1)))
        .draw()
        .map_err(plot_error)?;
    Ok(())
}

/// `svg` as plotters wrote it on the fine canvas, with its root's `width` and `height`
/// set to the figure's `pixels`: the viewBox keeps the canvas, so every viewer scales it.
fn declare_pixel_size(svg: &str, pixels: (u32, u32)) -> String {
    let (w, h) = pixels;
    let canvas = format!("width=\"{}\" height=\"{}\"", px(w), px(h));
    svg.replacen(&canvas, &format!("width=\"{w}\" height=\"{h}\""), 1)
}

/// A tick value as short as it reads: `20`, `0.5`, `-4000`, `1.5e-6`.
fn tick_label(value: &f64) -> String {
    let v = *value;
    let magnitude = v.abs();
    // A tick computed as a multiple of its step can miss zero by rounding (2e-19).
    if magnitude < 1e-15 {
        return "0".to_owned();
    }
    let trim = |text: &str| text.trim_end_matches('0').trim_end_matches('.').to_owned();
    if (1e-3..1e6).contains(&magnitude) {
        trim(&format!("{v:.6}"))
    } else {
        let text = format!("{v:.3e}");
        let (mantissa, exponent) = text.split_once('e').unwrap_or((&text, "0"));
        format!("{}e{exponent}", trim(mantissa))
    }
}

/// The [min, max] of `values` widened by `pad` of its span on each side; a flat set gets
/// a span of its own. `None` if there is no value.
fn padded_range(values: impl Iterator<Item = f64>, pad: f64) -> Option<Range<f64>> {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    if lo > hi {
        return None;
    }
    let span = hi - lo;
    if span <= f64::EPSILON * hi.abs().max(lo.abs()) {
        let half = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
        return Some(lo - half..hi + half);
    }
    Some(lo - pad * span..hi + pad * span)
}

fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The font is embedded and known to parse (tested), so this cannot fail at run time.
        let _ = plotters::style::register_font(FAMILY, FontStyle::Normal, FONT);
    });
}

/// `svg` rendered to PNG bytes by resvg at its own size, with the embedded font as the
/// only one (`sans-serif` resolves to it).
fn svg_to_png(svg: &str) -> Result<Vec<u8>> {
    static FONTS: OnceLock<Arc<usvg::fontdb::Database>> = OnceLock::new();
    let fontdb = FONTS.get_or_init(|| {
        let mut db = usvg::fontdb::Database::new();
        db.load_font_data(FONT.to_vec());
        db.set_sans_serif_family("DejaVu Sans");
        Arc::new(db)
    });
    let options = usvg::Options {
        fontdb: Arc::clone(fontdb),
        ..usvg::Options::default()
    };
    let tree = usvg::Tree::from_str(svg, &options).map_err(plot_error)?;
    let size = tree.size().to_int_size();
    let mut pixmap = tiny_skia::Pixmap::new(size.width(), size.height())
        .ok_or_else(|| anyhow!("plotting failed: empty {size:?} image"))?;
    resvg::render(&tree, tiny_skia::Transform::default(), &mut pixmap.as_mut());
    pixmap.encode_png().map_err(plot_error)
}

fn plot_error(err: impl std::fmt::Debug) -> anyhow::Error {
    anyhow!("plotting failed: {err:?}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_series_are_thinned_but_keep_their_peaks() {
        let n = 1_000_000;
        let points: Vec<(f64, f64)> = (0..n)
            .map(|i| {
                let x = f64::from(i);
                (x, (x * 1e-4).sin() + if i == 123_457 { 5.0 } else { 0.0 })
            })
            .collect();
        let thinned = thin(points.clone(), Mark::Line);
        assert!(thinned.len() <= MAX_POINTS + 4, "{}", thinned.len());
        assert!(thinned.contains(&points[123_457]));
        assert_eq!(thinned.first(), points.first());
        assert_eq!(thinned.last(), points.last());
        assert!(thinned.windows(2).all(|w| w[0].0 < w[1].0));
        assert!(thin(points, Mark::Points).len() <= MAX_POINTS);
    }

    #[test]
    fn the_embedded_font_parses() {
        assert!(plotters::style::register_font(FAMILY, FontStyle::Normal, FONT).is_ok());
    }

    #[test]
    fn ranges_cover_the_data_and_survive_flat_sets() {
        assert_eq!(padded_range([1.0, 3.0].into_iter(), 0.0), Some(1.0..3.0));
        assert_eq!(padded_range([2.0, 2.0].into_iter(), 0.1), Some(1.8..2.2));
        assert_eq!(padded_range([0.0].into_iter(), 0.1), Some(-1.0..1.0));
        assert_eq!(padded_range(std::iter::empty(), 0.1), None);
    }

    #[test]
    fn writes_svg_and_png_with_log_x_and_points() {
        let dir = std::env::temp_dir().join(format!("ferrocam-plot-{}", std::process::id()));
        let out = OutDir::create(&dir).unwrap();
        let f: Vec<(f64, f64)> = (1..=50)
            .map(|i| (f64::from(i), 20.0 / f64::from(i)))
            .collect();
        Figure::new("Bode", "frequency f [Hz]")
            .x_scale(Scale::Log)
            .panel(
                Panel::new("gain [dB]")
                    .line("model", f.clone())
                    .points("measured", f),
            )
            .save(&out, "bode")
            .unwrap();
        assert!(Figure::new("empty", "x").save(&out, "empty").is_err());
        out.commit().unwrap();
        let png = std::fs::read(dir.join("bode.png")).unwrap();
        assert_eq!(&png[1..4], b"PNG");
        let svg = std::fs::read_to_string(dir.join("bode.svg")).unwrap();
        assert!(svg.contains("frequency f [Hz]") && svg.contains("measured"));
        // Drawn on the fine canvas, declared at the pixel size, rendered at that size.
        let (w, h) = (WIDTH, TITLE_HEIGHT + PANEL_HEIGHT);
        assert!(svg.starts_with(&format!(
            "<svg width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {} {}\"",
            px(w),
            px(h)
        )));
        assert_eq!(&png[16..24], [w.to_be_bytes(), h.to_be_bytes()].concat());
        assert!(!dir.join("empty.svg").exists());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
