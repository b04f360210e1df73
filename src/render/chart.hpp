#pragma once

// The chart engine: line plots, error bars and box plots with axes, units
// and a legend, to PNG or SVG, from plain data (a run's plots, a sweep's
// summary). Private to the library.

#include <optional>
#include <string>
#include <vector>

#include "formation/io/file_error.hpp"

namespace formation::render {

/// One line of a plot: a name for the legend and (x, y) points, x[i] with
/// y[i] (extra entries of the longer vector are ignored). A point with a
/// non-finite coordinate is not drawn and breaks the line there.
struct Series {
  /// Shown in the legend; may be empty.
  std::string name;
  /// Abscissae, in the unit of the plot's x_label.
  std::vector<double> x;
  /// Ordinates, in the unit of the plot's y_label.
  std::vector<double> y;
  /// Error bars, optional: point i gets a bar from y_low[i] to y_high[i]
  /// where both vectors reach i and both ends are finite.
  std::vector<double> y_low;
  std::vector<double> y_high;
};

/// One box of a box plot, at abscissa x, in the y axis' unit: the box from
/// q1 to q3 with a line at the median, whiskers out to low and high.
struct Box {
  double x = 0.0;
  double low = 0.0;
  double q1 = 0.0;
  double median = 0.0;
  double q3 = 0.0;
  double high = 0.0;
};

/// A line plot with axes, units and a legend: plain data, so any layer's
/// numbers (a robot's speed, a formation's error) can be drawn the same way.
struct Plot {
  /// Printed above the plot area; may be empty.
  std::string title;
  /// Under the x axis, with the unit, e.g. "time [s]".
  std::string x_label;
  /// Beside the y axis, with the unit, e.g. "speed [m/s]".
  std::string y_label;
  /// The lines, drawn in palette colours by index.
  std::vector<Series> series;
  /// Bottom of the y axis; unset: the data's minimum less a margin.
  std::optional<double> y_min;
  /// Top of the y axis; unset: the data's maximum plus a margin.
  std::optional<double> y_max;
  /// A categorical x axis when not empty: category i at x = i, its name
  /// under it (shortened to fit) in place of numeric ticks.
  std::vector<std::string> x_categories;
  /// Boxes drawn in the first palette colour, behind the lines.
  std::vector<Box> boxes;
};

/// Picture size; the same numbers serve PNG (pixels) and SVG (user units = px).
struct PlotOptions {
  /// Image width [px]; in [kMinPlotWidthPx, 32767].
  int width_px = 900;
  /// Image height [px]; in [kMinPlotHeightPx, 32767].
  int height_px = 500;
};

/// Narrowest picture write_plot accepts [px]: below it the labels leave no plot area.
inline constexpr int kMinPlotWidthPx = 200;
/// Lowest picture write_plot accepts [px].
inline constexpr int kMinPlotHeightPx = 150;

/// The file format write_plot writes.
enum class PlotFormat { png, svg };

/// Where data lands on a plot's image: the plot area in pixel units from the
/// image's top-left corner (x right, y down; a point lies in pixel
/// (floor(x), floor(y))) and the data range shown at its edges.
struct PlotFrame {
  double left_px = 0.0;    ///< x of the plot area's left edge, where x_min is drawn
  double top_px = 0.0;     ///< y of the plot area's top edge, where y_max is drawn
  double right_px = 1.0;   ///< x of the plot area's right edge, where x_max is drawn
  double bottom_px = 1.0;  ///< y of the plot area's bottom edge, where y_min is drawn
  double x_min = 0.0;      ///< data x at the left edge; < x_max
  double x_max = 1.0;      ///< data x at the right edge
  double y_min = 0.0;      ///< data y at the bottom edge; < y_max
  double y_max = 1.0;      ///< data y at the top edge

  /// The pixel x of data abscissa x.
  double x_to_px(double x) const { return left_px + (x - x_min) / (x_max - x_min) * (right_px - left_px); }
  /// The pixel y of data ordinate y (pixel y runs down).
  double y_to_px(double y) const { return bottom_px - (y - y_min) / (y_max - y_min) * (bottom_px - top_px); }
};

/// The frame write_plot draws the plot in, for the same plot and options
/// (sizes out of range are clamped into it, as write_plot would refuse them).
PlotFrame plot_frame(const Plot& plot, const PlotOptions& opt = {});

/// Draws one plot to a file at path; throws io::FileError naming the path on
/// failure, std::invalid_argument for a size out of range.
void write_plot(const Plot& plot, const std::string& path, PlotFormat format, const PlotOptions& opt = {});

}  // namespace formation::render
