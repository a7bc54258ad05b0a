//! SVG line charts: the one place the CLI draws. A figure is a column of [`Chart`]s, each with
//! labelled axes (units in the label), optional log scales, series and text annotations.

use anyhow::{anyhow, Result};
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::prelude::*;
use plotters_backend::{BackendColor, BackendCoord, BackendTextStyle, DrawingErrorKind};

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Style {
    Solid,
    Dashed,
    Points,
}

/// One line on a chart.
#[derive(Debug, Clone)]
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub style: Style,
    /// Index into the palette; series sharing a colour (a curve and its envelope) share an index.
    pub color: usize,
}

impl Series {
    pub fn line(label: impl Into<String>, points: Vec<(f64, f64)>, color: usize) -> Self {
        Self { label: label.into(), points, style: Style::Solid, color }
    }

    pub fn dashed(label: impl Into<String>, points: Vec<(f64, f64)>, color: usize) -> Self {
        Self { label: label.into(), points, style: Style::Dashed, color }
    }
}

/// Points a long signal keeps when drawn as a line ([`thin`], [`Envelope`]): enough for a panel
/// 800–1000 px wide (two or more points per pixel column), small enough for light SVG files.
pub const LINE_POINTS: usize = 4000;

/// At most `max_points` of `points` (in drawing order) for a line plot, keeping the peaks: the
/// points are cut into `max_points / 2` runs of (nearly) equal length and each run contributes
/// its minimum and its maximum, in their original order. A plain stride would drop the spikes a
/// vibration plot is read for; this draws the same outline as the full signal. Inputs of at
/// most `max_points` come back whole; NaN never counts as a run's extreme. `max_points` is taken
/// as at least 2.
pub fn thin<I>(points: I, max_points: usize) -> Vec<(f64, f64)>
where
    I: IntoIterator<Item = (f64, f64)>,
    I::IntoIter: ExactSizeIterator,
{
    let points = points.into_iter();
    let mut envelope = Envelope::new(points.len(), max_points);
    for (x, y) in points {
        envelope.push(x, y);
    }
    envelope.finish()
}

/// [`thin`] of the points `(x[i], y[i])` of two columns (as long as the shorter), the same points,
/// found run by run: a run's first minimum and first maximum in a tight loop over its slice.
pub fn thin_columns(x: &[f64], y: &[f64], max_points: usize) -> Vec<(f64, f64)> {
    let n = x.len().min(y.len());
    let (x, y) = (&x[..n], &y[..n]);
    if n <= max_points {
        return x.iter().copied().zip(y.iter().copied()).collect();
    }
    let buckets = (max_points / 2).max(1);
    let mut points = Vec::with_capacity(2 * buckets);
    for b in 0..buckets {
        let run = b * n / buckets..(b + 1) * n / buckets;
        let Some(first) = y[run.clone()].iter().position(|v| !v.is_nan()) else { continue };
        let first = run.start + first;
        let (mut lo, mut hi) = (first, first);
        let (mut lo_value, mut hi_value) = (y[first], y[first]);
        for (i, &v) in (first + 1..).zip(&y[first + 1..run.end]) {
            // NaN compares false both ways; strict comparisons keep the first of equal extremes
            if v < lo_value {
                (lo, lo_value) = (i, v);
            }
            if v > hi_value {
                (hi, hi_value) = (i, v);
            }
        }
        let (a, b) = (lo.min(hi), lo.max(hi));
        points.push((x[a], y[a]));
        if b != a {
            points.push((x[b], y[b]));
        }
    }
    points
}

/// [`thin`] for a signal that arrives one point at a time (a simulation's rows). When the signal
/// is as long as announced to [`Envelope::new`], memory stays within `max_points` and
/// [`Envelope::push`] does not allocate; points past the announced length go on in runs of the
/// same length, so the output grows with them (and may then allocate).
#[derive(Debug, Clone)]
pub struct Envelope {
    /// Expected number of points; 0 when every point is kept.
    total: usize,
    buckets: usize,
    /// Points pushed so far.
    pushed: usize,
    /// Current run, and the point count at which it ends: run b covers
    /// [b·total/buckets, (b+1)·total/buckets).
    bucket: usize,
    bucket_end: usize,
    /// (index, x, y) of the current run's minimum and maximum so far.
    lo: Option<(usize, f64, f64)>,
    hi: Option<(usize, f64, f64)>,
    points: Vec<(f64, f64)>,
}

impl Envelope {
    /// For a signal of `total_points` (the expected length; points pushed beyond it go on in runs
    /// of the same length) drawn with at most `max_points`.
    pub fn new(total_points: usize, max_points: usize) -> Self {
        let buckets = (max_points / 2).max(1);
        let total = if total_points <= max_points { 0 } else { total_points };
        Self {
            total,
            buckets,
            pushed: 0,
            bucket: 0,
            bucket_end: total / buckets,
            lo: None,
            hi: None,
            points: Vec::with_capacity(total_points.min(max_points.max(2)) + 2),
        }
    }

    #[inline]
    pub fn push(&mut self, x: f64, y: f64) {
        if self.total == 0 {
            self.points.push((x, y));
            return;
        }
        if !y.is_nan() {
            let here = Some((self.pushed, x, y));
            // strict comparisons: the first of equal extremes wins
            if !matches!(self.lo, Some((_, _, lo)) if lo <= y) {
                self.lo = here;
            }
            if !matches!(self.hi, Some((_, _, hi)) if hi >= y) {
                self.hi = here;
            }
        }
        self.pushed += 1;
        if self.pushed == self.bucket_end {
            self.flush();
            self.bucket += 1;
            // total > max_points >= 2·buckets, so every run holds at least two points
            self.bucket_end = (self.bucket + 1) * self.total / self.buckets;
        }
    }

    fn flush(&mut self) {
        if let (Some(lo), Some(hi)) = (self.lo.take(), self.hi.take()) {
            let (first, second) = if lo.0 <= hi.0 { (lo, hi) } else { (hi, lo) };
            self.points.push((first.1, first.2));
            if second.0 != first.0 {
                self.points.push((second.1, second.2));
            }
        }
    }

    /// The kept points, in the order they were pushed.
    pub fn finish(mut self) -> Vec<(f64, f64)> {
        self.flush();
        self.points
    }
}

/// One panel of a figure.
#[derive(Debug, Clone, Default)]
pub struct Chart {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub log_x: bool,
    pub log_y: bool,
    pub series: Vec<Series>,
    /// Text placed at data coordinates.
    pub annotations: Vec<(f64, f64, String)>,
    /// Fixed y range; computed from the data when `None`.
    pub y_range: Option<(f64, f64)>,
}

const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
];

fn color(index: usize) -> RGBColor {
    PALETTE[index % PALETTE.len()]
}

/// Renders the charts one above the other into an SVG document.
pub fn render_svg(charts: &[Chart], width: u32, panel_height: u32) -> Result<String> {
    let mut svg = String::new();
    let mut points = Vec::new();
    let height = panel_height * charts.len().max(1) as u32;
    let backend = Polylines { svg: SVGBackend::with_string(&mut svg, (width, height)), points: &mut points };
    render_on(backend, charts)?;
    Ok(Polylines::fill_in(&svg, &points))
}

/// The charts drawn on `backend`, one panel each, one above the other.
fn render_on<DB: DrawingBackend>(backend: DB, charts: &[Chart]) -> Result<()> {
    let root = backend.into_drawing_area();
    root.fill(&WHITE).map_err(|e| anyhow!("drawing: {e}"))?;
    let panels = root.split_evenly((charts.len().max(1), 1));
    for (chart, area) in charts.iter().zip(panels.iter()) {
        draw_chart(area, chart)?;
    }
    root.present().map_err(|e| anyhow!("drawing: {e}"))
}

/// plotters' SVG backend with the points of its polylines (the series' lines) written here.
/// plotters formats each point through `core::fmt`, about 1 000 instructions a point and most of
/// a plot's cost; here each polyline goes to the SVG backend without points, in order, its points
/// kept as text, and [`Polylines::fill_in`] puts them into the document: the same bytes (test
/// `fast_polylines_draw_what_plotters_draws`).
struct Polylines<'a> {
    svg: SVGBackend<'a>,
    /// Each polyline's `points` attribute, in the order drawn.
    points: &'a mut Vec<Vec<u8>>,
}

impl Polylines<'_> {
    /// `svg` with every polyline's empty `points` attribute, in order, the text of `points` (ASCII,
    /// as [`push_point`] writes it).
    fn fill_in(svg: &str, points: &[Vec<u8>]) -> String {
        const EMPTY_POINTS: &str = "points=\"\"";
        let mut out = String::with_capacity(svg.len() + points.iter().map(Vec::len).sum::<usize>());
        let mut rest = svg;
        let mut points = points.iter();
        while let Some(at) = rest.find("<polyline ") {
            let Some(empty) = rest[at..].find(EMPTY_POINTS) else { break };
            let Some(text) = points.next() else { break };
            let value = at + empty + EMPTY_POINTS.len() - 1;
            out.push_str(&rest[..value]);
            out.push_str(std::str::from_utf8(text).expect("a polyline's points are ASCII"));
            rest = &rest[value..];
        }
        out.push_str(rest);
        out
    }
}

/// The point `x,y ` of a polyline's `points`, as `{x},{y} ` writes it, appended to `out`.
fn push_point(out: &mut Vec<u8>, (x, y): BackendCoord) {
    let (mut xs, mut ys) = ([0u8; 11], [0u8; 11]);
    let (at_x, at_y) = (integer_text(&mut xs, x), integer_text(&mut ys, y));
    let mut point = [0u8; 24];
    let (nx, ny) = (xs.len() - at_x, ys.len() - at_y);
    point[..nx].copy_from_slice(&xs[at_x..]);
    point[nx] = b',';
    point[nx + 1..nx + 1 + ny].copy_from_slice(&ys[at_y..]);
    point[nx + 1 + ny] = b' ';
    out.extend_from_slice(&point[..nx + ny + 2]);
}

/// `v`'s decimal digits (and sign) at the end of `digits`, two at a time; returns where they start.
fn integer_text(digits: &mut [u8; 11], v: i32) -> usize {
    const PAIRS: &[u8; 200] = b"0001020304050607080910111213141516171819\
        2021222324252627282930313233343536373839\
        4041424344454647484950515253545556575859\
        6061626364656667686970717273747576777879\
        8081828384858687888990919293949596979899";
    let mut magnitude = v.unsigned_abs();
    let mut at = digits.len();
    while magnitude >= 100 {
        let pair = 2 * (magnitude % 100) as usize;
        magnitude /= 100;
        at -= 2;
        digits[at..at + 2].copy_from_slice(&PAIRS[pair..pair + 2]);
    }
    if magnitude >= 10 {
        let pair = 2 * magnitude as usize;
        at -= 2;
        digits[at..at + 2].copy_from_slice(&PAIRS[pair..pair + 2]);
    } else {
        at -= 1;
        digits[at] = b'0' + magnitude as u8;
    }
    if v < 0 {
        at -= 1;
        digits[at] = b'-';
    }
    at
}

impl DrawingBackend for Polylines<'_> {
    type ErrorType = <SVGBackend<'static> as DrawingBackend>::ErrorType;

    fn get_size(&self) -> (u32, u32) {
        self.svg.get_size()
    }
    fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.svg.ensure_prepared()
    }
    fn present(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.svg.present()
    }
    fn draw_pixel(
        &mut self,
        point: BackendCoord,
        color: BackendColor,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.svg.draw_pixel(point, color)
    }
    fn draw_line<S: plotters_backend::BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.svg.draw_line(from, to, style)
    }
    fn draw_rect<S: plotters_backend::BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.svg.draw_rect(upper_left, bottom_right, style, fill)
    }
    fn draw_path<S: plotters_backend::BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        // the SVG backend draws nothing of a transparent line, and so keeps no points
        if style.color().alpha == 0.0 {
            return Ok(());
        }
        let path = path.into_iter();
        let mut text = Vec::with_capacity(12 * path.size_hint().0);
        for point in path {
            push_point(&mut text, point);
        }
        self.points.push(text);
        self.svg.draw_path(std::iter::empty(), style)
    }
    fn draw_circle<S: plotters_backend::BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.svg.draw_circle(center, radius, style, fill)
    }
    fn fill_polygon<S: plotters_backend::BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.svg.fill_polygon(vert, style)
    }
    fn draw_text<S: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &S,
        pos: BackendCoord,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.svg.draw_text(text, style, pos)
    }
    fn estimate_text_size<S: BackendTextStyle>(
        &self,
        text: &str,
        style: &S,
    ) -> Result<(u32, u32), DrawingErrorKind<Self::ErrorType>> {
        self.svg.estimate_text_size(text, style)
    }
    fn blit_bitmap(
        &mut self,
        pos: BackendCoord,
        size: (u32, u32),
        src: &[u8],
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.svg.blit_bitmap(pos, size, src)
    }
}

fn finite_extent(values: impl Iterator<Item = f64>, positive_only: bool) -> Option<(f64, f64)> {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for v in values.filter(|v| v.is_finite() && (!positive_only || *v > 0.0)) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    (lo <= hi).then_some((lo, hi))
}

fn padded(range: (f64, f64), log: bool) -> (f64, f64) {
    let (lo, hi) = range;
    if log {
        // A finite but absurd range (a PSD of 1e300) must stay drawable: plotters lists every
        // decade's ticks, and an infinite end never ends that list. Keep the top 60 decades.
        let hi = hi.clamp(1e-290, 1e290);
        let lo = lo.clamp(hi * 1e-60, hi);
        if hi <= lo {
            (lo / 10.0, hi * 10.0)
        } else {
            (lo, hi)
        }
    } else if hi - lo <= f64::EPSILON * hi.abs().max(1.0) {
        (lo - 1.0, hi + 1.0)
    } else {
        let pad = 0.05 * (hi - lo);
        (lo - pad, hi + pad)
    }
}

fn draw_chart<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    chart: &Chart,
) -> Result<()> {
    let xs = chart.series.iter().flat_map(|s| s.points.iter().map(|p| p.0));
    let ys = chart.series.iter().flat_map(|s| s.points.iter().map(|p| p.1));
    let x_range = padded(finite_extent(xs, chart.log_x).unwrap_or((0.1, 1.0)), chart.log_x);
    let y_range = chart
        .y_range
        .unwrap_or_else(|| padded(finite_extent(ys, chart.log_y).unwrap_or((0.1, 1.0)), chart.log_y));
    let xr = x_range.0..x_range.1;
    let yr = y_range.0..y_range.1;
    match (chart.log_x, chart.log_y) {
        (false, false) => draw_in(area, chart, xr, yr),
        (true, false) => draw_in(area, chart, xr.log_scale(), yr),
        (false, true) => draw_in(area, chart, xr, yr.log_scale()),
        (true, true) => draw_in(area, chart, xr.log_scale(), yr.log_scale()),
    }
}

fn draw_in<DB: DrawingBackend, X, Y>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    chart: &Chart,
    x_spec: X,
    y_spec: Y,
) -> Result<()>
where
    X: AsRangedCoord<Value = f64>,
    Y: AsRangedCoord<Value = f64>,
    X::CoordDescType: ValueFormatter<f64>,
    Y::CoordDescType: ValueFormatter<f64>,
{
    let err = |e: &dyn std::fmt::Display| anyhow!("drawing '{}': {e}", chart.title);
    let mut ctx = ChartBuilder::on(area)
        .caption(&chart.title, ("sans-serif", 18))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(x_spec, y_spec)
        .map_err(|e| err(&e))?;
    ctx.configure_mesh()
        .x_desc(&chart.x_label)
        .y_desc(&chart.y_label)
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(|e| err(&e))?;
    let mut has_legend = false;
    for series in &chart.series {
        let c = color(series.color);
        let points = series.points.iter().copied().filter(|(x, y)| x.is_finite() && y.is_finite());
        let drawn = match series.style {
            Style::Solid => {
                ctx.draw_series(LineSeries::new(points, c.stroke_width(1))).map_err(|e| err(&e))?
            }
            Style::Dashed => ctx
                .draw_series(DashedLineSeries::new(points, 6, 4, c.stroke_width(1)))
                .map_err(|e| err(&e))?,
            Style::Points => {
                ctx.draw_series(points.map(|p| Circle::new(p, 2, c.filled()))).map_err(|e| err(&e))?
            }
        };
        if !series.label.is_empty() {
            has_legend = true;
            drawn.label(&series.label).legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], c));
        }
    }
    for (x, y, text) in &chart.annotations {
        ctx.draw_series(std::iter::once(Text::new(text.clone(), (*x, *y), ("sans-serif", 13))))
            .map_err(|e| err(&e))?;
    }
    if has_legend {
        ctx.configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(|e| err(&e))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thin_keeps_the_extremes_in_order_and_bounds_the_points() {
        let n = 100_000;
        let y = |i: usize| match i {
            54_321 => 7.0,
            777 => -5.0,
            _ => (i as f64 * 0.01).sin(),
        };
        let points = thin((0..n).map(|i| (i as f64, y(i))), 3000);
        assert!(points.len() <= 3000, "{}", points.len());
        assert!(points.contains(&(54_321.0, 7.0)) && points.contains(&(777.0, -5.0)));
        assert!(points.windows(2).all(|w| w[0].0 < w[1].0), "order kept");
        // every kept point is one of the input's
        assert!(points.iter().all(|&(x, v)| v == y(x as usize)));
    }

    #[test]
    fn thin_returns_short_signals_whole_and_skips_nan() {
        let short: Vec<(f64, f64)> = (0..10).map(|i| (i as f64, -(i as f64))).collect();
        assert_eq!(thin(short.iter().copied(), 10), short);
        let with_nan = (0..100).map(|i| (i as f64, if i < 50 { f64::NAN } else { 1.0 }));
        let points = thin(with_nan, 10);
        assert!(points.iter().all(|p| p.1 == 1.0) && !points.is_empty());
    }

    #[test]
    fn thin_uses_the_whole_budget_and_streaming_past_the_expected_length_goes_on_in_runs() {
        // 7501 rows into 1500 points: runs of 10 or 11, each with a distinct min and max
        let ramp = |n: usize| (0..n).map(|i| (i as f64, i as f64));
        assert_eq!(thin(ramp(7501), 1500).len(), 1500);
        let mut envelope = Envelope::new(10_000, 1000);
        for (x, y) in ramp(12_000) {
            envelope.push(x, y);
        }
        assert_eq!(envelope.finish().len(), 1200, "extra points go on in runs of the same length");
    }

    #[test]
    fn streamed_envelope_keeps_each_runs_first_minimum_and_maximum() {
        let signal: Vec<(f64, f64)> =
            (0..12_345).map(|i| (i as f64 * 1e-3, (i as f64 * 0.37).sin())).collect();
        let mut envelope = Envelope::new(signal.len(), 1000);
        for &(x, y) in &signal {
            envelope.push(x, y);
        }
        // the definition written out as a batch: 500 runs [b·n/500, (b+1)·n/500), each giving
        // its first minimum and first maximum in index order
        let n = signal.len();
        let mut expected = Vec::new();
        for b in 0..500 {
            let run = &signal[b * n / 500..(b + 1) * n / 500];
            let first_index_of = |better: fn(f64, f64) -> bool| {
                (0..run.len()).fold(0, |best, i| if better(run[i].1, run[best].1) { i } else { best })
            };
            let (lo, hi) = (first_index_of(|a, b| a < b), first_index_of(|a, b| a > b));
            expected.push(run[lo.min(hi)]);
            if lo != hi {
                expected.push(run[lo.max(hi)]);
            }
        }
        assert_eq!(envelope.finish(), expected);
    }

    /// The columns' thinning keeps exactly the streamed envelope's points, whatever the length
    /// against the budget, with NaN (a run of nothing but NaN too), ties, infinities and signed
    /// zeros among the values.
    #[test]
    fn thinning_two_columns_keeps_the_points_the_envelope_keeps() {
        let specials = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 0.0, -0.0, 1.0, 1.0];
        for (n, budget) in
            [(0, 10), (1, 1), (5, 5), (6, 5), (7, 1), (100, 2), (1000, 3), (12_345, 1000), (30_001, 1500)]
        {
            for pattern in 0..4u64 {
                let y: Vec<f64> = (0..n)
                    .map(|i| {
                        let hash = (i as u64 ^ pattern).wrapping_mul(0x9e37_79b9_7f4a_7c15) >> 59;
                        match (pattern, hash as usize) {
                            (0, _) => (i as f64 * 0.37).sin(),
                            (1, k) if k < specials.len() => specials[k],
                            (2, _) if i < n / 3 => f64::NAN,
                            (3, _) => (i % 4) as f64,
                            _ => hash as f64 - 16.0,
                        }
                    })
                    .collect();
                let x: Vec<f64> = (0..n).map(|i| i as f64 * 2e-3).collect();
                let mut envelope = Envelope::new(n, budget);
                for (&a, &b) in x.iter().zip(&y) {
                    envelope.push(a, b);
                }
                let (streamed, batch) = (envelope.finish(), thin_columns(&x, &y, budget));
                let bits =
                    |p: &[(f64, f64)]| p.iter().map(|&(a, b)| (a.to_bits(), b.to_bits())).collect::<Vec<_>>();
                assert_eq!(bits(&batch), bits(&streamed), "{n} points into {budget}, pattern {pattern}");
            }
        }
    }

    /// The polylines' points written here give plotters' own document, byte for byte: lines,
    /// dashes, points, a legend, log axes, a series past its panel's range and an empty series;
    /// and a point's coordinates as `{}` writes them, whatever their sign.
    #[test]
    fn fast_polylines_draw_what_plotters_draws() {
        let wave =
            |k: f64| (0..700).map(|i| (i as f64 * 0.01, (i as f64 * k).sin() * 3.0)).collect::<Vec<_>>();
        let charts = vec![
            Chart {
                title: "lines <&> dashes".into(),
                x_label: "t (s)".into(),
                y_label: "z (m)".into(),
                series: vec![
                    Series::line("a", wave(0.05), 0),
                    Series::dashed("b", wave(0.11), 1),
                    Series { label: String::new(), points: wave(0.3), style: Style::Points, color: 2 },
                    Series::line("", Vec::new(), 3),
                ],
                y_range: Some((-1.0, 1.0)),
                ..Default::default()
            },
            Chart {
                title: "log".into(),
                x_label: "n".into(),
                y_label: "G".into(),
                log_x: true,
                log_y: true,
                series: vec![Series::line("g", (1..300).map(|i| (i as f64, 1.0 / i as f64)).collect(), 4)],
                ..Default::default()
            },
        ];
        let ours = render_svg(&charts, 900, 300).unwrap();
        let mut theirs = String::new();
        render_on(SVGBackend::with_string(&mut theirs, (900, 600)), &charts).unwrap();
        assert!(ours.matches("<polyline").count() >= 4, "the lines and the legend's");
        assert!(ours == theirs, "the documents differ");
        let edges =
            [99, 100, 9_999, 10_000, 999_999_999, 1_000_000_000, i32::MAX].into_iter().flat_map(|v| [v, -v]);
        for v in (-20_000..=20_000).chain(edges).chain([i32::MIN]) {
            let mut text = b"0,0 ".to_vec();
            push_point(&mut text, (v, v / -3));
            assert_eq!(text, format!("0,0 {v},{} ", v / -3).as_bytes());
            let mut digits = [0u8; 11];
            let at = integer_text(&mut digits, v);
            assert_eq!(&digits[at..], v.to_string().as_bytes());
        }
    }

    #[test]
    fn a_log_axis_of_absurd_values_stays_finite_and_short() {
        for range in [(1e308, 1e308), (1e-300, 1e300), (5e-324, 1.0)] {
            let (lo, hi) = padded(range, true);
            assert!(lo > 0.0 && hi.is_finite() && hi / lo <= 1e61, "{range:?}: {lo} {hi}");
        }
        assert_eq!(padded((0.1, 10.0), true), (0.1, 10.0));
    }

    #[test]
    fn renders_linear_and_log_charts_with_labels() {
        let line = Series::line("z", (1..50).map(|i| (i as f64, (i as f64).sqrt())).collect(), 0);
        let charts = vec![
            Chart {
                title: "lin".into(),
                x_label: "t (s)".into(),
                y_label: "z (m)".into(),
                series: vec![line.clone()],
                ..Default::default()
            },
            Chart {
                title: "log".into(),
                x_label: "n (cycles/m)".into(),
                y_label: "Gd (m³)".into(),
                log_x: true,
                log_y: true,
                series: vec![line],
                ..Default::default()
            },
        ];
        let svg = render_svg(&charts, 800, 300).unwrap();
        assert!(svg.starts_with("<svg"));
        assert!(svg.contains("t (s)") && svg.contains("Gd (m³)"));
    }
}
