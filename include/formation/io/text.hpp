#pragma once

#include <charconv>
#include <cmath>
#include <optional>
#include <string>
#include <string_view>

// Text as files and command lines carry it.
namespace formation::io {

/// The finite number that is the whole of `text` (from_chars' grammar: no
/// spaces, no leading '+'); nullopt for anything else, empty text included.
inline std::optional<double> parse_number(std::string_view text) {
  double v = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

/// A CSV field as RFC 4180 writes it: as it is, or in double quotes (its
/// own quotes doubled) when it holds a comma, a quote or a line break.
inline std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

}  // namespace formation::io
