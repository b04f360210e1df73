#pragma once

// What the render layer's drawing code shares: cairo handles as RAII
// types, cairo's output into an atomic file, a colour, and escaping text
// for XML and HTML.

#include <cairo.h>

#include <memory>
#include <string>
#include <string_view>

#include "formation/io/atomic_file.hpp"

namespace formation::render::detail {

struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextDeleter {
  void operator()(cairo_t* cr) const { cairo_destroy(cr); }
};
using SurfacePtr = std::unique_ptr<cairo_surface_t, SurfaceDeleter>;
using ContextPtr = std::unique_ptr<cairo_t, ContextDeleter>;

/// A cairo_write_func_t into the io::AtomicFile given as closure: cairo's
/// *_for_stream surfaces and PNG writer then write where every output goes,
/// and the file keeps why a write failed (a full disk, say) for its check().
inline cairo_status_t write_to_atomic_file(void* closure, const unsigned char* data, unsigned int length) {
  auto* file = static_cast<io::AtomicFile*>(closure);
  return file->write_or_keep_failure({reinterpret_cast<const char*>(data), length}) ? CAIRO_STATUS_SUCCESS
                                                                                    : CAIRO_STATUS_WRITE_ERROR;
}

/// A colour, components in [0, 1].
struct Rgb {
  double r;
  double g;
  double b;
};

inline constexpr Rgb kWhite{1.0, 1.0, 1.0};
inline constexpr Rgb kText{0.1, 0.1, 0.1};

inline void set_colour(cairo_t* cr, Rgb c, double alpha = 1.0) { cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha); }

/// Text with &, <, > and " escaped, for XML and HTML bodies and attributes.
inline std::string xml_escaped(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (const char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

}  // namespace formation::render::detail
