#pragma once

// Reading a PNG back for pixel probes in the render tests.

#include <cairo.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <ostream>
#include <string>

#include "formation/geometry/vec2.hpp"

namespace formation::testing {

/// An 8-bit colour.
struct Rgb8 {
  int r = 0;
  int g = 0;
  int b = 0;
};

/// For failure messages.
inline std::ostream& operator<<(std::ostream& os, Rgb8 c) {
  return os << "rgb(" << c.r << ", " << c.g << ", " << c.b << ")";
}

/// A PNG read back through cairo, probed pixel by pixel.
class PngImage {
 public:
  explicit PngImage(const std::string& path) : surface_(cairo_image_surface_create_from_png(path.c_str())) {}
  bool ok() const { return cairo_surface_status(surface_.get()) == CAIRO_STATUS_SUCCESS; }
  int width() const { return cairo_image_surface_get_width(surface_.get()); }
  int height() const { return cairo_image_surface_get_height(surface_.get()); }
  /// The pixel a continuous pixel coordinate falls in (a failed expectation when off the image).
  Rgb8 at(double px, double py) const {
    const int x = static_cast<int>(std::floor(px));
    const int y = static_cast<int>(std::floor(py));
    EXPECT_TRUE(x >= 0 && y >= 0 && x < width() && y < height()) << "probe (" << x << ", " << y << ") off the image";
    if (x < 0 || y < 0 || x >= width() || y >= height()) return {};
    cairo_surface_flush(surface_.get());
    const unsigned char* row = cairo_image_surface_get_data(surface_.get()) +
                               static_cast<std::ptrdiff_t>(y) * cairo_image_surface_get_stride(surface_.get());
    std::uint32_t v = 0;
    std::memcpy(&v, row + 4 * x, 4);
    // Opaque pixels, so premultiplied and straight colour agree.
    return {static_cast<int>((v >> 16) & 0xff), static_cast<int>((v >> 8) & 0xff), static_cast<int>(v & 0xff)};
  }
  Rgb8 at(geometry::Vec2 px) const { return at(px.x, px.y); }
  /// True when some pixel within radius_px of (px, py) satisfies pred.
  template <class Pred>
  bool any_near(double px, double py, int radius_px, Pred pred) const {
    for (int dy = -radius_px; dy <= radius_px; ++dy) {
      for (int dx = -radius_px; dx <= radius_px; ++dx) {
        if (pred(at(px + dx, py + dy))) return true;
      }
    }
    return false;
  }

 private:
  struct Deleter {
    void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
  };
  std::unique_ptr<cairo_surface_t, Deleter> surface_;
};

}  // namespace formation::testing
