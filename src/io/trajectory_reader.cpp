#include "io/trajectory_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>

namespace formation::io {

namespace {

// Splits one CSV line of plain numbers into fields (no quoting is ever written).
bool parse_row(const std::string& line, double (&out)[7]) {
  const char* p = line.data();
  const char* end = line.data() + line.size();
  for (int k = 0; k < 7; ++k) {
    const char* comma = std::find(p, end, ',');
    if ((k < 6) == (comma == end)) return false;
    const auto [ptr, ec] = std::from_chars(p, comma, out[k]);
    if (ec != std::errc() || ptr != comma || !std::isfinite(out[k])) return false;
    p = comma == end ? end : comma + 1;
  }
  return true;
}

}  // namespace

void read_trajectory(const std::string& path, sim::Recording& rec) {
  std::ifstream in(path);
  if (!in) throw FileError(fmt::format("{}: cannot open", path));
  std::string line;
  int line_no = 0;
  // Comment lines before the header: the run id ("# run_id: ...").
  bool got = false;
  while ((got = static_cast<bool>(std::getline(in, line))) && line.starts_with('#')) ++line_no;
  ++line_no;
  if (!got || line.rfind("t,robot,x,y,theta,v,omega", 0) != 0) {
    throw FileError(fmt::format("{}:{}: expected the header t,robot,x,y,theta,v,omega", path, line_no));
  }
  const std::size_t n = rec.robot_count();
  if (n == 0) throw FileError(fmt::format("{}: the run has no robots", path));
  rec.times.clear();
  rec.poses.clear();
  rec.twists.clear();
  std::size_t expect = 0;  // the robot id the next row must have
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    double f[7];
    if (!parse_row(line, f)) throw FileError(fmt::format("{}:{}: expected 7 numbers", path, line_no));
    if (f[1] != static_cast<double>(expect)) {
      throw FileError(
          fmt::format("{}:{}: expected robot {} (every robot at every time, in id order)", path, line_no, expect));
    }
    if (expect == 0) {
      if (!rec.times.empty() && !(f[0] > rec.times.back())) {
        throw FileError(fmt::format("{}:{}: time {} does not increase", path, line_no, f[0]));
      }
      rec.times.push_back(f[0]);
    } else if (f[0] != rec.times.back()) {
      throw FileError(fmt::format("{}:{}: time {} differs from the frame's {}", path, line_no, f[0], rec.times.back()));
    }
    rec.poses.push_back({{f[2], f[3]}, f[4]});
    rec.twists.push_back({f[5], f[6]});
    expect = (expect + 1) % n;
  }
  if (expect != 0) throw FileError(fmt::format("{}:{}: the last frame is missing robots", path, line_no));
  if (rec.times.empty()) throw FileError(fmt::format("{}: no rows", path));
}

}  // namespace formation::io
