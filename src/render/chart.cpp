#include "render/chart.hpp"

#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <memory>
#include <new>

#include "formation/geometry/angle.hpp"
#include "formation/io/atomic_file.hpp"
#include "render/drawing.hpp"

namespace formation::render {

namespace {

// Cairo refuses image surfaces larger than this on a side.
constexpr int kMaxSidePx = 32767;
// Coordinates beyond this are treated like infinities: spans between them,
// and their pixel positions, would overflow.
constexpr double kMaxMagnitude = 1e300;
// Pixel coordinates are kept within this distance of the plot area: cairo's
// fixed-point coordinates overflow not far beyond the surface, and the clip
// hides everything outside anyway.
constexpr double kPxLimit = 1e6;
// Above this many series the lines are drawn thin and translucent and the
// legend lists only the first kLegendRowsWhenMany.
constexpr std::size_t kManySeries = 12;
constexpr std::size_t kLegendRowsWhenMany = 8;
constexpr double kInf = std::numeric_limits<double>::infinity();

using detail::ContextPtr;
using detail::kText;
using detail::kWhite;
using detail::Rgb;
using detail::set_colour;
using detail::SurfacePtr;
using detail::write_to_atomic_file;
using detail::xml_escaped;
constexpr Rgb kMutedText{0.4, 0.4, 0.4};
constexpr Rgb kGrid{0.88, 0.88, 0.88};
constexpr Rgb kAxis{0.3, 0.3, 0.3};
constexpr Rgb kLegendEdge{0.75, 0.75, 0.75};
// matplotlib's "tab10": ten hues that stay apart from each other, and from
// the grey grid, on white.
constexpr std::array<Rgb, 10> kPalette{{
    {0.122, 0.467, 0.706},  // blue
    {1.000, 0.498, 0.055},  // orange
    {0.173, 0.627, 0.173},  // green
    {0.839, 0.153, 0.157},  // red
    {0.580, 0.404, 0.741},  // purple
    {0.549, 0.337, 0.294},  // brown
    {0.890, 0.467, 0.761},  // pink
    {0.498, 0.498, 0.498},  // grey
    {0.737, 0.741, 0.133},  // olive
    {0.090, 0.745, 0.812},  // cyan
}};

bool usable(double v) { return std::isfinite(v) && std::abs(v) <= kMaxMagnitude; }

std::size_t point_count(const Series& s) { return std::min(s.x.size(), s.y.size()); }

// ---- text

void set_font_options(cairo_t* cr) {
  // Unhinted metrics make text as wide on the image surface as on the SVG
  // surface, so one layout serves both formats and plot_frame.
  cairo_font_options_t* fo = cairo_font_options_create();
  cairo_font_options_set_hint_metrics(fo, CAIRO_HINT_METRICS_OFF);
  cairo_font_options_set_hint_style(fo, CAIRO_HINT_STYLE_NONE);
  cairo_font_options_set_antialias(fo, CAIRO_ANTIALIAS_GRAY);
  cairo_set_font_options(cr, fo);
  cairo_font_options_destroy(fo);
}

void use_font(cairo_t* cr, double size_px, bool bold = false) {
  cairo_select_font_face(cr, "sans", CAIRO_FONT_SLANT_NORMAL, bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size_px);
}

double text_width(cairo_t* cr, const std::string& s) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  return e.x_advance;
}

// Cairo's toy text API refuses invalid UTF-8 (and a context's error is
// sticky, ending the drawing), and XML refuses control characters: such
// bytes become '?' and ' '.
std::string printable(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    const std::size_t len = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xe ? 3 : (c >> 3) == 0x1e ? 4 : 0;
    bool ok = len > 0 && i + len <= s.size();
    char32_t cp = len == 1 ? c : len == 2 ? (c & 0x1f) : len == 3 ? (c & 0x0f) : (c & 0x07);
    for (std::size_t k = 1; ok && k < len; ++k) {
      const auto cc = static_cast<unsigned char>(s[i + k]);
      ok = (cc & 0xc0) == 0x80;
      cp = (cp << 6) | (cc & 0x3f);
    }
    if (ok && len > 1) {
      constexpr std::array<char32_t, 5> kLeast{0, 0, 0x80, 0x800, 0x10000};  // shorter forms are overlong
      ok = cp >= kLeast[len] && cp <= 0x10ffff && !(cp >= 0xd800 && cp <= 0xdfff);
    }
    if (!ok) {
      out += '?';
      ++i;
      continue;
    }
    if (len == 1 && (c < 0x20 || c == 0x7f)) {
      out += ' ';
    } else {
      out.append(s, i, len);
    }
    i += len;
  }
  return out;
}

void pop_utf8_char(std::string& s) {
  while (!s.empty() && (static_cast<unsigned char>(s.back()) & 0xc0) == 0x80) s.pop_back();
  if (!s.empty()) s.pop_back();
}

// The text, shortened with "..." until it is at most max_px wide in the
// current font. Text is printable() already.
std::string fit_text(cairo_t* cr, std::string s, double max_px) {
  // Measuring is per character from the end; nothing longer than this fits
  // in a picture anyway.
  constexpr std::size_t kMaxBytes = 300;
  bool cut = false;
  if (s.size() > kMaxBytes) {
    s.resize(kMaxBytes + 1);
    pop_utf8_char(s);
    cut = true;
  }
  if (!cut && text_width(cr, s) <= max_px) return s;
  const std::string ellipsis = "...";
  while (!s.empty()) {
    pop_utf8_char(s);
    while (!s.empty() && s.back() == ' ') s.pop_back();
    if (text_width(cr, s + ellipsis) <= max_px) return s + ellipsis;
  }
  return text_width(cr, ellipsis) <= max_px ? ellipsis : std::string();
}

// Draws s with its baseline at y, its left edge (align 0), centre (0.5) or
// right edge (1) at x.
void show_text(cairo_t* cr, double x, double baseline, const std::string& s, double align = 0.0) {
  if (s.empty()) return;
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  cairo_move_to(cr, x - align * e.x_advance, baseline);
  cairo_show_text(cr, s.c_str());
}

// ---- ranges and ticks

struct Range {
  double lo = kInf;
  double hi = -kInf;

  bool empty() const { return !(lo <= hi); }
  void add(double v) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
};

// True for a range too narrow to map (constant data, a single point).
bool is_flat(double lo, double hi) { return !(hi - lo > 1e-12 * std::max(std::abs(lo), std::abs(hi))); }

// How far a flat range is widened on each side, so the line sits in the
// middle of an axis with readable ticks.
double flat_pad(double v) { return v != 0.0 ? 0.1 * std::abs(v) : 1.0; }

// Point i's error bar, when it has one that can be drawn.
bool has_error_bar(const Series& s, std::size_t i) {
  return i < s.y_low.size() && i < s.y_high.size() && usable(s.y_low[i]) && usable(s.y_high[i]);
}

bool usable(const Box& b) {
  return usable(b.x) && usable(b.low) && usable(b.q1) && usable(b.median) && usable(b.q3) && usable(b.high);
}

void data_ranges(const Plot& plot, Range& xr, Range& yr) {
  for (const Series& s : plot.series) {
    const std::size_t n = point_count(s);
    for (std::size_t i = 0; i < n; ++i) {
      if (!usable(s.x[i]) || !usable(s.y[i])) continue;
      xr.add(s.x[i]);
      yr.add(s.y[i]);
      if (has_error_bar(s, i)) {
        yr.add(s.y_low[i]);
        yr.add(s.y_high[i]);
      }
    }
  }
  for (const Box& b : plot.boxes) {
    if (!usable(b)) continue;
    xr.add(b.x);
    for (double v : {b.low, b.q1, b.median, b.q3, b.high}) yr.add(v);
  }
}

// x spans the data exactly: a time axis should start at the first frame.
Range x_axis_range(Range data) {
  if (data.empty()) return {0.0, 1.0};
  if (is_flat(data.lo, data.hi)) {
    const double pad = flat_pad(0.5 * (data.lo + data.hi));
    return {data.lo - pad, data.hi + pad};
  }
  return data;
}

Range y_axis_range(const Plot& plot, Range data) {
  std::optional<double> fix_lo = plot.y_min && usable(*plot.y_min) ? plot.y_min : std::nullopt;
  std::optional<double> fix_hi = plot.y_max && usable(*plot.y_max) ? plot.y_max : std::nullopt;
  if (fix_lo && fix_hi && !(*fix_lo < *fix_hi)) {
    // Limits that leave nothing to show say nothing; the data decide.
    fix_lo.reset();
    fix_hi.reset();
  }
  double lo = data.empty() ? 0.0 : data.lo;
  double hi = data.empty() ? 1.0 : data.hi;
  if (fix_lo) lo = *fix_lo;
  if (fix_hi) hi = *fix_hi;
  if (fix_lo && fix_hi) return {lo, hi};
  if (is_flat(lo, hi)) {
    // Also when all data lie beyond the one given limit: the axis starts
    // there and the data are off the plot, as asked.
    if (fix_lo) return {lo, lo + 2.0 * flat_pad(lo)};
    if (fix_hi) return {hi - 2.0 * flat_pad(hi), hi};
    const double pad = flat_pad(0.5 * (lo + hi));
    return {lo - pad, hi + pad};
  }
  // A margin so the extremes do not run along the frame.
  const double margin = 0.05 * (hi - lo);
  if (!fix_lo) lo -= margin;
  if (!fix_hi) hi += margin;
  return {lo, hi};
}

// step = m * p with p a power of ten and m in [1, 10).
void decompose(double step, double& m, double& p) {
  p = std::pow(10.0, std::floor(std::log10(step)));
  m = step / p;
}

// The smallest of 1, 2, 5 x 10^k not below raw (> 0).
double nice_at_least(double raw) {
  double m = 0.0;
  double p = 0.0;
  decompose(raw, m, p);
  constexpr double kSlack = 1e-9;  // 0.2 decomposes as 2.0000000000000004 x 0.1
  return (m <= 1.0 + kSlack ? 1.0 : m <= 2.0 + kSlack ? 2.0 : m <= 5.0 + kSlack ? 5.0 : 10.0) * p;
}

// The nice step after a nice step: 1 -> 2 -> 5 -> 10.
double next_nice(double step) {
  double m = 0.0;
  double p = 0.0;
  decompose(step, m, p);
  return (m < 1.5 ? 2.0 : m < 3.5 ? 5.0 : 10.0) * p;
}

struct Ticks {
  std::vector<double> values;
  std::vector<std::string> labels;
};

std::string format_tick(double v, double step, double max_abs) {
  char buf[64];
  const int exp = static_cast<int>(std::floor(std::log10(step) + 1e-9));
  if (max_abs >= 1e6 || exp < -5) {
    // Fixed notation would be too long; as many significant digits as
    // tell neighbouring ticks apart.
    const int lead = static_cast<int>(std::floor(std::log10(std::max(max_abs, step))));
    std::snprintf(buf, sizeof buf, "%.*g", std::clamp(lead - exp + 1, 1, 15), v);
  } else {
    std::snprintf(buf, sizeof buf, "%.*f", std::max(0, -exp), v);
  }
  // A typographic minus (U+2212), as wide as a plus, not a hyphen.
  std::string out;
  for (const char* c = buf; *c != '\0'; ++c) {
    if (*c == '-') {
      out += "\u2212";
    } else {
      out += *c;
    }
  }
  return out;
}

// Ticks at the multiples of step within r, or nothing when there would be
// absurdly many (the caller takes a larger step).
Ticks make_ticks(Range r, double step) {
  constexpr double kMaxTicks = 1000.0;
  Ticks t;
  const double first = std::ceil(r.lo / step - 1e-9);
  const double last = std::floor(r.hi / step + 1e-9);
  const double count = last - first + 1.0;
  if (!std::isfinite(count) || count > kMaxTicks) return t;
  double max_abs = 0.0;
  for (int i = 0; i < static_cast<int>(count); ++i) {
    double v = (first + i) * step;
    // (k * step) for k = 0 may come out as -0, printed "-0".
    if (std::abs(v) < 1e-9 * step) v = 0.0;
    t.values.push_back(v);
    max_abs = std::max(max_abs, std::abs(v));
  }
  for (double v : t.values) t.labels.push_back(format_tick(v, step, max_abs));
  return t;
}

// Ticks at least min_gap_px apart on an axis of length_px showing r, and,
// when label widths are measured (x axis), with room between the labels.
Ticks choose_ticks(cairo_t* measure, Range r, double length_px, double min_gap_px, double label_gap_px,
                   bool labels_side_by_side) {
  const double px_per_unit = std::max(length_px, 1.0) / (r.hi - r.lo);
  double step = nice_at_least(min_gap_px / px_per_unit);
  Ticks previous;
  for (int attempt = 0; attempt < 40; ++attempt, step = next_nice(step)) {
    Ticks t = make_ticks(r, step);
    if (t.values.empty()) {
      if (previous.values.empty()) continue;  // too many ticks yet
      // Labels too wide for even two ticks on the axis: one in the middle.
      const std::size_t mid = previous.values.size() / 2;
      return {{previous.values[mid]}, {previous.labels[mid]}};
    }
    if (!labels_side_by_side) return t;
    double widest = 0.0;
    for (const std::string& l : t.labels) widest = std::max(widest, text_width(measure, l));
    if (step * px_per_unit >= widest + label_gap_px) return t;
    previous = std::move(t);
  }
  return previous;
}

// ---- layout

struct LegendRow {
  std::string text;
  std::ptrdiff_t series = -1;  // -1: the "and N more" row
};

// Everything placed before anything is drawn, by measuring text on a
// scratch surface, so plot_frame, PNG and SVG agree to the pixel.
struct Layout {
  PlotFrame frame;
  int width_px = 0;
  int height_px = 0;
  double base_px = 12.0;   // axis labels, legend
  double title_px = 14.0;  // title, bold
  double tick_font_px = 10.0;
  double pad_px = 10.0;  // image edge to anything
  double tick_len_px = 5.0;
  std::string title;
  std::string x_label;
  std::string y_label;
  Ticks x_ticks;
  Ticks y_ticks;
  std::vector<LegendRow> legend;
  double legend_x = 0.0;
  double legend_y = 0.0;
  double legend_w = 0.0;
  double legend_row_h = 0.0;
  double legend_font_px = 11.0;
  bool has_data = false;
  bool many = false;
};

Layout compute_layout(cairo_t* measure, const Plot& plot, int width_px, int height_px) {
  Layout lay;
  lay.width_px = width_px;
  lay.height_px = height_px;
  const double w = width_px;
  const double h = height_px;
  lay.base_px = std::clamp(std::min(h / 36.0, w / 60.0), 9.0, 20.0);
  lay.title_px = 1.2 * lay.base_px;
  lay.tick_font_px = 0.88 * lay.base_px;
  lay.legend_font_px = 0.92 * lay.base_px;
  lay.pad_px = 0.8 * lay.base_px;
  lay.tick_len_px = 0.4 * lay.base_px;
  const double base = lay.base_px;
  lay.many = plot.series.size() > kManySeries;

  Range xr;
  Range yr;
  data_ranges(plot, xr, yr);
  lay.has_data = !xr.empty();
  const std::size_t categories = plot.x_categories.size();
  // Categories sit half a slot in from either end.
  const Range x_axis = categories > 0 ? Range{-0.5, static_cast<double>(categories) - 0.5} : x_axis_range(xr);
  const Range y_axis = y_axis_range(plot, yr);

  // Vertical: title, plot area, x tick labels, x label.
  use_font(measure, lay.title_px, true);
  lay.title = fit_text(measure, printable(plot.title), w - 2.0 * lay.pad_px);
  const double top = std::round(lay.title.empty() ? lay.pad_px + 0.6 * lay.tick_font_px
                                                  : lay.pad_px + 0.85 * lay.title_px + 0.8 * base);
  use_font(measure, base);
  lay.x_label = printable(plot.x_label);
  lay.y_label = printable(plot.y_label);
  const double bottom_margin =
      lay.tick_len_px + 0.35 * base + lay.tick_font_px + (lay.x_label.empty() ? 0.0 : 0.55 * base + base) + lay.pad_px;
  const double bottom = std::round(h - bottom_margin);
  const double area_h = std::max(bottom - top, 1.0);

  // Horizontal: y label, y tick labels, plot area, legend.
  use_font(measure, lay.tick_font_px);
  lay.y_ticks = choose_ticks(measure, y_axis, area_h, std::max(2.5 * lay.tick_font_px, area_h / 8.0), 0.0, false);
  double widest_y_label = 0.0;
  for (const std::string& l : lay.y_ticks.labels) widest_y_label = std::max(widest_y_label, text_width(measure, l));
  const double left =
      std::round(lay.pad_px + (lay.y_label.empty() ? 0.0 : 1.6 * base) + widest_y_label + 0.4 * base + lay.tick_len_px);

  // The legend sits outside the plot area, right of it, so it never hides data.
  lay.legend_row_h = 1.5 * lay.legend_font_px;
  const double legend_pad = 0.6 * base;
  const double swatch = 1.8 * base;
  const std::size_t n = plot.series.size();
  const auto max_rows = static_cast<std::size_t>(std::max(0.0, std::floor((area_h - legend_pad) / lay.legend_row_h)));
  const auto rows_for = [n](std::size_t shown_rows) { return shown_rows + (shown_rows < n ? 1 : 0); };
  std::size_t shown = n <= kManySeries ? n : kLegendRowsWhenMany;
  if (rows_for(shown) > max_rows) shown = max_rows >= 1 ? max_rows - 1 : 0;
  bool has_legend = n > 0 && rows_for(shown) <= max_rows;
  double right = w - lay.pad_px;
  if (has_legend) {
    use_font(measure, lay.legend_font_px);
    const double max_text = std::max(0.3 * w - 2.0 * legend_pad - swatch - 0.5 * base, 3.0 * base);
    double widest = 0.0;
    for (std::size_t i = 0; i < shown; ++i) {
      std::string name = printable(plot.series[i].name);
      if (name.empty()) name = "series " + std::to_string(i + 1);
      LegendRow row{fit_text(measure, name, max_text), static_cast<std::ptrdiff_t>(i)};
      widest = std::max(widest, text_width(measure, row.text));
      lay.legend.push_back(std::move(row));
    }
    if (shown < n) {
      // Not shortened: how many are missing is the point of the row.
      LegendRow row{"and " + std::to_string(n - shown) + " more", -1};
      widest = std::max(widest, text_width(measure, row.text) - swatch - 0.5 * base);
      lay.legend.push_back(std::move(row));
    }
    lay.legend_w = std::ceil(2.0 * legend_pad + swatch + 0.5 * base + widest);
    right = std::round(w - lay.pad_px - lay.legend_w - 0.8 * base);
    lay.legend_x = right + 0.8 * base;
    lay.legend_y = top;
    // In a thumbnail the legend would squeeze the data into a sliver and
    // its names to a few letters; the data matter more.
    if (right - left < 0.5 * w) {
      lay.legend.clear();
      right = w - lay.pad_px;
      has_legend = false;
    }
  }
  right = std::max(right, left + 1.0);

  use_font(measure, lay.tick_font_px);
  const double x_gap = 1.5 * lay.tick_font_px;
  if (categories > 0) {
    // Every category named, each within its slot.
    const double slot = (right - left) / static_cast<double>(categories);
    for (std::size_t i = 0; i < categories; ++i) {
      lay.x_ticks.values.push_back(static_cast<double>(i));
      lay.x_ticks.labels.push_back(fit_text(measure, printable(plot.x_categories[i]), std::max(slot - x_gap, 1.0)));
    }
  } else {
    lay.x_ticks = choose_ticks(measure, x_axis, right - left, (right - left) / 10.0, x_gap, true);
  }
  if (categories == 0 && !has_legend && !lay.x_ticks.labels.empty()) {
    // The last tick label is centred on its tick and may reach past the edge.
    const double half = 0.5 * text_width(measure, lay.x_ticks.labels.back());
    if (right + half > w - 2.0) {
      right = std::max(std::round(w - 2.0 - half), left + 1.0);
      lay.x_ticks = choose_ticks(measure, x_axis, right - left, (right - left) / 10.0, x_gap, true);
    }
  }

  lay.frame = PlotFrame{left, top, right, bottom, x_axis.lo, x_axis.hi, y_axis.lo, y_axis.hi};
  use_font(measure, base);
  lay.y_label = fit_text(measure, lay.y_label, area_h);
  lay.x_label = fit_text(measure, lay.x_label, w - 2.0 * lay.pad_px);
  return lay;
}

// A scratch context for measuring text; the status says whether it works.
struct Measure {
  SurfacePtr surface{cairo_image_surface_create(CAIRO_FORMAT_RGB24, 1, 1)};
  ContextPtr cr{cairo_create(surface.get())};
  Measure() { set_font_options(cr.get()); }
  cairo_status_t status() const { return cairo_status(cr.get()); }
};

// ---- drawing

struct Px {
  double x;
  double y;
};

// Turns a series into a cairo path of at most two points per pixel column:
// a run of points in one column keeps only its lowest and its highest (in
// the order they came), so a one-sample spike survives. Non-finite points
// end the line; a line of one point is returned as a dot to draw.
class DecimatingPath {
 public:
  DecimatingPath(cairo_t* cr, std::vector<Px>& dots) : cr_(cr), dots_(dots) {}

  void add(Px p) {
    const double col = std::floor(p.x);
    if (has_bucket_ && col == col_) {
      ++index_;
      if (p.y > low_.y) {
        low_ = p;
        low_index_ = index_;
      }
      if (p.y < high_.y) {
        high_ = p;
        high_index_ = index_;
      }
      return;
    }
    flush();
    has_bucket_ = true;
    col_ = col;
    low_ = high_ = p;
    index_ = low_index_ = high_index_ = 0;
  }

  void end_line() {
    flush();
    if (points_in_line_ == 1) dots_.push_back(last_);
    points_in_line_ = 0;
    since_stroke_ = 0;
  }

 private:
  void flush() {
    if (!has_bucket_) return;
    has_bucket_ = false;
    if (low_index_ == high_index_) {
      emit(low_);
    } else if (low_index_ < high_index_) {
      emit(low_);
      emit(high_);
    } else {
      emit(high_);
      emit(low_);
    }
  }
  void emit(Px p) {
    if (points_in_line_ == 0) {
      cairo_move_to(cr_, p.x, p.y);
    } else {
      cairo_line_to(cr_, p.x, p.y);
      // Cairo strokes a path as one polygon, and a long jagged line that
      // crosses itself all over costs far more than its pieces do (4x for
      // noisy data here); the seams between pieces do not show.
      if (++since_stroke_ == kStrokeChunk) {
        cairo_stroke(cr_);
        cairo_move_to(cr_, p.x, p.y);
        since_stroke_ = 0;
      }
    }
    ++points_in_line_;
    last_ = p;
  }

  static constexpr std::size_t kStrokeChunk = 32;

  cairo_t* cr_;
  std::vector<Px>& dots_;
  bool has_bucket_ = false;
  double col_ = 0.0;
  Px low_{};   // largest pixel y: the lowest value
  Px high_{};  // smallest pixel y: the highest value
  std::size_t index_ = 0;
  std::size_t low_index_ = 0;
  std::size_t high_index_ = 0;
  std::size_t points_in_line_ = 0;
  std::size_t since_stroke_ = 0;
  Px last_{};
};

double series_line_px(const Layout& lay) { return lay.many ? 1.0 : 2.0; }
double series_alpha(const Layout& lay) { return lay.many ? 0.45 : 1.0; }

void draw_series(cairo_t* cr, const Layout& lay, const Series& s, Rgb colour) {
  const PlotFrame& f = lay.frame;
  const double width = series_line_px(lay);
  set_colour(cr, colour, series_alpha(lay));
  cairo_set_line_width(cr, width);
  if (lay.many) {
    // Thin translucent lines by the hundred or thousand: round joins and
    // full antialiasing would not show, but cost 40% more time.
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_BEVEL);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
    cairo_set_antialias(cr, CAIRO_ANTIALIAS_FAST);
  } else {
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  }
  std::vector<Px> dots;
  DecimatingPath path(cr, dots);
  const std::size_t n = point_count(s);
  for (std::size_t i = 0; i < n; ++i) {
    if (!usable(s.x[i]) || !usable(s.y[i])) {
      path.end_line();
      continue;
    }
    path.add({std::clamp(f.x_to_px(s.x[i]), f.left_px - kPxLimit, f.right_px + kPxLimit),
              std::clamp(f.y_to_px(s.y[i]), f.top_px - kPxLimit, f.bottom_px + kPxLimit)});
  }
  path.end_line();
  cairo_stroke(cr);
  // A lone point has no line to show it.
  for (const Px& d : dots) {
    cairo_new_sub_path(cr);
    cairo_arc(cr, d.x, d.y, 1.5 * width, 0.0, geometry::kTwoPi);
  }
  cairo_fill(cr);
}

// The pixel centre nearest v, so a one-pixel line is crisp.
double crisp(double v) { return std::floor(v) + 0.5; }

double clamp_x(const PlotFrame& f, double x) {
  return std::clamp(f.x_to_px(x), f.left_px - kPxLimit, f.right_px + kPxLimit);
}
double clamp_y(const PlotFrame& f, double y) {
  return std::clamp(f.y_to_px(y), f.top_px - kPxLimit, f.bottom_px + kPxLimit);
}

// Vertical bars with caps, in the series' colour.
void draw_error_bars(cairo_t* cr, const Layout& lay, const Series& s, Rgb colour) {
  const PlotFrame& f = lay.frame;
  const double cap = 0.35 * lay.base_px;
  set_colour(cr, colour, series_alpha(lay));
  cairo_set_line_width(cr, 1.5);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  const std::size_t n = point_count(s);
  for (std::size_t i = 0; i < n; ++i) {
    if (!usable(s.x[i]) || !has_error_bar(s, i)) continue;
    const double x = clamp_x(f, s.x[i]);
    const double lo = clamp_y(f, s.y_low[i]);
    const double hi = clamp_y(f, s.y_high[i]);
    cairo_move_to(cr, x, lo);
    cairo_line_to(cr, x, hi);
    cairo_move_to(cr, x - cap, lo);
    cairo_line_to(cr, x + cap, lo);
    cairo_move_to(cr, x - cap, hi);
    cairo_line_to(cr, x + cap, hi);
  }
  cairo_stroke(cr);
}

// Boxes a third of the way to their neighbours wide (of a category slot on
// a categorical axis), filled pale, edged and split at the median in the
// first palette colour.
void draw_boxes(cairo_t* cr, const Layout& lay, const Plot& plot) {
  const PlotFrame& f = lay.frame;
  std::vector<double> xs;
  for (const Box& b : plot.boxes) {
    if (usable(b)) xs.push_back(b.x);
  }
  std::sort(xs.begin(), xs.end());
  double spacing = plot.x_categories.empty() ? (f.x_max - f.x_min) / 4.0 : 1.0;
  for (std::size_t i = 1; i < xs.size(); ++i) {
    if (xs[i] > xs[i - 1]) spacing = std::min(spacing, xs[i] - xs[i - 1]);
  }
  const double half_px = std::max(1.5, 0.3 * spacing * (f.right_px - f.left_px) / (f.x_max - f.x_min));
  const Rgb edge = kPalette[0];
  const Rgb fill{0.78 + 0.22 * edge.r, 0.78 + 0.22 * edge.g, 0.78 + 0.22 * edge.b};
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  for (const Box& b : plot.boxes) {
    if (!usable(b)) continue;
    const double x = clamp_x(f, b.x);
    const double q1 = clamp_y(f, b.q1);
    const double q3 = clamp_y(f, b.q3);
    cairo_rectangle(cr, x - half_px, q3, 2.0 * half_px, q1 - q3);
    set_colour(cr, fill);
    cairo_fill_preserve(cr);
    set_colour(cr, edge);
    cairo_set_line_width(cr, 1.5);
    cairo_stroke(cr);
    // Whiskers with caps half the box wide.
    cairo_move_to(cr, x, q1);
    cairo_line_to(cr, x, clamp_y(f, b.low));
    cairo_move_to(cr, x, q3);
    cairo_line_to(cr, x, clamp_y(f, b.high));
    for (double v : {b.low, b.high}) {
      cairo_move_to(cr, x - 0.5 * half_px, clamp_y(f, v));
      cairo_line_to(cr, x + 0.5 * half_px, clamp_y(f, v));
    }
    cairo_stroke(cr);
    cairo_set_line_width(cr, 2.5);
    cairo_move_to(cr, x - half_px, clamp_y(f, b.median));
    cairo_line_to(cr, x + half_px, clamp_y(f, b.median));
    cairo_stroke(cr);
  }
}

void draw_grid_and_ticks(cairo_t* cr, const Layout& lay) {
  const PlotFrame& f = lay.frame;
  cairo_set_line_width(cr, 1.0);
  set_colour(cr, kGrid);
  for (double v : lay.y_ticks.values) {
    const double y = crisp(f.y_to_px(v));
    cairo_move_to(cr, f.left_px, y);
    cairo_line_to(cr, f.right_px, y);
  }
  for (double v : lay.x_ticks.values) {
    const double x = crisp(f.x_to_px(v));
    cairo_move_to(cr, x, f.top_px);
    cairo_line_to(cr, x, f.bottom_px);
  }
  cairo_stroke(cr);
}

void draw_axes(cairo_t* cr, const Layout& lay) {
  const PlotFrame& f = lay.frame;
  // The frame runs just outside the plot area, so data on its edge stay visible.
  cairo_set_line_width(cr, 1.0);
  set_colour(cr, kAxis);
  cairo_rectangle(cr, f.left_px - 0.5, f.top_px - 0.5, f.right_px - f.left_px + 1.0, f.bottom_px - f.top_px + 1.0);
  for (double v : lay.y_ticks.values) {
    const double y = crisp(f.y_to_px(v));
    cairo_move_to(cr, f.left_px - 1.0, y);
    cairo_line_to(cr, f.left_px - 1.0 - lay.tick_len_px, y);
  }
  for (double v : lay.x_ticks.values) {
    const double x = crisp(f.x_to_px(v));
    cairo_move_to(cr, x, f.bottom_px + 1.0);
    cairo_line_to(cr, x, f.bottom_px + 1.0 + lay.tick_len_px);
  }
  cairo_stroke(cr);

  use_font(cr, lay.tick_font_px);
  set_colour(cr, kText);
  for (std::size_t i = 0; i < lay.y_ticks.values.size(); ++i) {
    const double y = crisp(f.y_to_px(lay.y_ticks.values[i]));
    show_text(cr, f.left_px - 1.0 - lay.tick_len_px - 0.4 * lay.base_px, y + 0.36 * lay.tick_font_px,
              lay.y_ticks.labels[i], 1.0);
  }
  const double x_baseline = f.bottom_px + 1.0 + lay.tick_len_px + 0.35 * lay.base_px + 0.75 * lay.tick_font_px;
  for (std::size_t i = 0; i < lay.x_ticks.values.size(); ++i) {
    show_text(cr, crisp(f.x_to_px(lay.x_ticks.values[i])), x_baseline, lay.x_ticks.labels[i], 0.5);
  }

  use_font(cr, lay.base_px);
  const double mid_x = 0.5 * (f.left_px + f.right_px);
  show_text(cr, mid_x, lay.height_px - lay.pad_px - 0.2 * lay.base_px, lay.x_label, 0.5);
  if (!lay.y_label.empty()) {
    cairo_save(cr);
    cairo_translate(cr, lay.pad_px + 0.8 * lay.base_px, 0.5 * (f.top_px + f.bottom_px));
    cairo_rotate(cr, -0.5 * geometry::kPi);
    show_text(cr, 0.0, 0.0, lay.y_label, 0.5);
    cairo_restore(cr);
  }
  if (!lay.title.empty()) {
    use_font(cr, lay.title_px, true);
    // Centred on the plot area unless that would push it off the picture.
    const double half = 0.5 * text_width(cr, lay.title);
    const double x = std::clamp(mid_x, lay.pad_px + half, lay.width_px - lay.pad_px - half);
    show_text(cr, x, lay.pad_px + 0.85 * lay.title_px, lay.title, 0.5);
  }
}

void draw_legend(cairo_t* cr, const Layout& lay) {
  if (lay.legend.empty()) return;
  const double pad = 0.6 * lay.base_px;
  const double swatch = 1.8 * lay.base_px;
  const double h = static_cast<double>(lay.legend.size()) * lay.legend_row_h + pad;
  cairo_rectangle(cr, lay.legend_x + 0.5, lay.legend_y + 0.5, lay.legend_w, h);
  set_colour(cr, kWhite);
  cairo_fill_preserve(cr);
  set_colour(cr, kLegendEdge);
  cairo_set_line_width(cr, 1.0);
  cairo_stroke(cr);
  use_font(cr, lay.legend_font_px);
  for (std::size_t i = 0; i < lay.legend.size(); ++i) {
    const LegendRow& row = lay.legend[i];
    const double cy = lay.legend_y + 0.5 * pad + (static_cast<double>(i) + 0.5) * lay.legend_row_h;
    const double baseline = cy + 0.36 * lay.legend_font_px;
    const double x0 = lay.legend_x + pad;
    if (row.series < 0) {
      set_colour(cr, kMutedText);
      show_text(cr, x0, baseline, row.text);
      continue;
    }
    // The swatch is drawn solid and full width even when the lines are
    // thin and translucent: it has to tell the colours apart.
    set_colour(cr, kPalette[static_cast<std::size_t>(row.series) % kPalette.size()]);
    cairo_set_line_width(cr, 2.5);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
    cairo_move_to(cr, x0, cy);
    cairo_line_to(cr, x0 + swatch, cy);
    cairo_stroke(cr);
    set_colour(cr, kText);
    show_text(cr, x0 + swatch + 0.5 * lay.base_px, baseline, row.text);
  }
}

void draw_plot(cairo_t* cr, const Layout& lay, const Plot& plot) {
  set_font_options(cr);
  set_colour(cr, kWhite);
  cairo_paint(cr);
  draw_grid_and_ticks(cr, lay);

  const PlotFrame& f = lay.frame;
  cairo_save(cr);
  cairo_rectangle(cr, f.left_px, f.top_px, f.right_px - f.left_px, f.bottom_px - f.top_px);
  cairo_clip(cr);
  draw_boxes(cr, lay, plot);
  // In reverse, so the first series (the first robot, usually the leader)
  // is drawn on top.
  for (std::size_t i = plot.series.size(); i-- > 0;) {
    draw_series(cr, lay, plot.series[i], kPalette[i % kPalette.size()]);
    draw_error_bars(cr, lay, plot.series[i], kPalette[i % kPalette.size()]);
  }
  cairo_restore(cr);

  if (!lay.has_data) {
    use_font(cr, lay.base_px);
    set_colour(cr, kMutedText);
    show_text(cr, 0.5 * (f.left_px + f.right_px), 0.5 * (f.top_px + f.bottom_px), "no data", 0.5);
  }
  draw_axes(cr, lay);
  draw_legend(cr, lay);
}

cairo_status_t append_to_string(void* closure, const unsigned char* data, unsigned int length) {
  // Called from C: an exception must not cross it.
  try {
    static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  } catch (const std::bad_alloc&) {
    return CAIRO_STATUS_NO_MEMORY;
  }
  return CAIRO_STATUS_SUCCESS;
}

// Throws FileError(what + cairo's reason) unless st is success.
void check_cairo(cairo_status_t st, const std::string& what) {
  if (st != CAIRO_STATUS_SUCCESS) throw io::FileError(what + cairo_status_to_string(st));
}

void write_png_plot(const Layout& lay, const Plot& plot, const std::string& path, const std::string& what) {
  const SurfacePtr surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, lay.width_px, lay.height_px));
  check_cairo(cairo_surface_status(surface.get()), what);
  {
    const ContextPtr cr(cairo_create(surface.get()));
    draw_plot(cr.get(), lay, plot);
    // Cairo errors are sticky: one check after drawing catches any on the way.
    check_cairo(cairo_status(cr.get()), what);
  }
  cairo_surface_flush(surface.get());
  io::AtomicFile file(path);
  if (const cairo_status_t st = cairo_surface_write_to_png_stream(surface.get(), write_to_atomic_file, &file);
      st != CAIRO_STATUS_SUCCESS) {
    // A failed write shows as cairo's WRITE_ERROR; the file says why.
    file.check();
    check_cairo(st, what);
  }
  file.commit();
}

void write_svg_plot(const Layout& lay, const Plot& plot, const std::string& path, const std::string& what) {
  // Cairo writes the document to memory, so the file is written (and its
  // errors reported) in one place, and the title can be added: cairo draws
  // text as glyph outlines, which leaves the document no searchable words.
  std::string doc;
  {
    const SurfacePtr surface(cairo_svg_surface_create_for_stream(append_to_string, &doc, lay.width_px, lay.height_px));
    check_cairo(cairo_surface_status(surface.get()), what);
    cairo_svg_surface_set_document_unit(surface.get(), CAIRO_SVG_UNIT_PX);
    {
      const ContextPtr cr(cairo_create(surface.get()));
      draw_plot(cr.get(), lay, plot);
      check_cairo(cairo_status(cr.get()), what);
    }
    cairo_surface_finish(surface.get());
    check_cairo(cairo_surface_status(surface.get()), what);
  }
  const std::string title = printable(plot.title);
  if (!title.empty()) {
    const std::size_t root = doc.find("<svg");
    const std::size_t root_end = root == std::string::npos ? root : doc.find('>', root);
    if (root_end == std::string::npos) throw io::FileError(what + "cairo wrote no <svg> element");
    doc.insert(root_end + 1, "\n<title>" + xml_escaped(title) + "</title>");
  }
  io::write_file_atomically(path, doc);
}

PlotOptions clamped(const PlotOptions& opt) {
  return {std::clamp(opt.width_px, kMinPlotWidthPx, kMaxSidePx),
          std::clamp(opt.height_px, kMinPlotHeightPx, kMaxSidePx)};
}

}  // namespace

PlotFrame plot_frame(const Plot& plot, const PlotOptions& opt) {
  const PlotOptions o = clamped(opt);
  const Measure m;
  return compute_layout(m.cr.get(), plot, o.width_px, o.height_px).frame;
}

void write_plot(const Plot& plot, const std::string& path, PlotFormat format, const PlotOptions& opt) {
  const std::string what =
      std::string("cannot write ") + (format == PlotFormat::png ? "PNG" : "SVG") + " plot '" + path + "': ";
  if (opt.width_px < kMinPlotWidthPx || opt.width_px > kMaxSidePx || opt.height_px < kMinPlotHeightPx ||
      opt.height_px > kMaxSidePx) {
    throw std::invalid_argument(what + "the size must be in [" + std::to_string(kMinPlotWidthPx) + ", " +
                                std::to_string(kMaxSidePx) + "] x [" + std::to_string(kMinPlotHeightPx) + ", " +
                                std::to_string(kMaxSidePx) + "] pixels");
  }
  const Measure m;
  check_cairo(m.status(), what);
  const Layout layout = compute_layout(m.cr.get(), plot, opt.width_px, opt.height_px);
  check_cairo(m.status(), what);
  if (format == PlotFormat::png) {
    write_png_plot(layout, plot, path, what);
  } else {
    write_svg_plot(layout, plot, path, what);
  }
}

}  // namespace formation::render
