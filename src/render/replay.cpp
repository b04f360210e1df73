#include "formation/render/replay.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "formation/io/atomic_file.hpp"
#include "random/stream.hpp"
#include "render/drawing.hpp"
#include "sensing/range_sensing.hpp"
#include "world/disc_index.hpp"

// The player's sources (src/render/replay/), embedded at build time by
// src/render/replay/embed.cmake.
namespace formation::render::replay_assets {
extern const std::string_view kHtml;
extern const std::string_view kCss;
extern const std::string_view kJs;
}  // namespace formation::render::replay_assets

namespace formation::render {
namespace {

using geometry::Pose2;
using geometry::Vec2;

// Fixed-point poses: units per metre and per radian.
struct Precision {
  double pos = 1000.0;
  double theta = 10000.0;
};
constexpr Precision kFine{1000.0, 10000.0};
constexpr Precision kCoarse{100.0, 1000.0};
constexpr double kTwistScale = 1000.0;  // per m/s and per rad/s
constexpr double kTimeScale = 1e6;      // times in microseconds
// Quantized values stay well inside what JavaScript doubles hold exactly (2^53),
// deltas of deltas included.
constexpr double kMaxQuantized = 1099511627776.0;  // 2^40
// One byte per sensor reading, as the recording keeps them (sim::quantise):
// range / max_range * 255; sim::kNoHit (255) is "nothing in range".
// An occupancy map whose run-length code is larger than this share of the
// budget is halved in resolution until it is not.
constexpr double kMaxMapShare = 0.25;
// The player draws the map from one bitmap; past this many cells it is halved too.
constexpr double kMaxMapCells = 4096.0 * 4096.0;

class Bytes {
 public:
  void put(std::uint8_t b) { data_.push_back(b); }
  // LEB128 of an unsigned value.
  void varint(std::uint64_t v) {
    while (v >= 0x80) {
      data_.push_back(static_cast<std::uint8_t>((v & 0x7f) | 0x80));
      v >>= 7;
    }
    data_.push_back(static_cast<std::uint8_t>(v));
  }
  // Zigzag (0, -1, 1, -2, ...) then LEB128: small magnitudes take one byte.
  void svarint(std::int64_t v) {
    varint(v < 0 ? (static_cast<std::uint64_t>(-(v + 1)) << 1) | 1 : static_cast<std::uint64_t>(v) << 1);
  }
  const std::vector<std::uint8_t>& data() const { return data_; }

 private:
  std::vector<std::uint8_t> data_;
};

std::string base64(const std::vector<std::uint8_t>& in) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const std::uint32_t n = (static_cast<std::uint32_t>(in[i]) << 16) | (static_cast<std::uint32_t>(in[i + 1]) << 8) |
                            static_cast<std::uint32_t>(in[i + 2]);
    out += kAlphabet[(n >> 18) & 63];
    out += kAlphabet[(n >> 12) & 63];
    out += kAlphabet[(n >> 6) & 63];
    out += kAlphabet[n & 63];
  }
  if (i < in.size()) {
    std::uint32_t n = static_cast<std::uint32_t>(in[i]) << 16;
    if (i + 1 < in.size()) n |= static_cast<std::uint32_t>(in[i + 1]) << 8;
    out += kAlphabet[(n >> 18) & 63];
    out += kAlphabet[(n >> 12) & 63];
    out += i + 1 < in.size() ? kAlphabet[(n >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::int64_t quantize(double value, double scale) {
  if (!std::isfinite(value)) return 0;
  return static_cast<std::int64_t>(std::clamp(std::round(value * scale), -kMaxQuantized, kMaxQuantized));
}

// A number with at most `decimals` digits after the point, trailing zeros cut.
std::string num(double v, int decimals = 3) {
  if (!std::isfinite(v)) return "0";
  std::array<char, 64> buf{};
  std::snprintf(buf.data(), buf.size(), "%.*f", decimals, v);
  std::string s(buf.data());
  if (s.find('.') != std::string::npos) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
  }
  if (s == "-0") s = "0";
  return s;
}

// A JSON string that is also safe inside an HTML <script> element: '<', '>'
// and '&' are escaped, so no name can close the element.
std::string json_string(std::string_view s) {
  std::string out = "\"";
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (c < 0x20 || c == '<' || c == '>' || c == '&') {
          std::array<char, 8> buf{};
          std::snprintf(buf.data(), buf.size(), "\\u%04x", static_cast<unsigned>(c));
          out += buf.data();
        } else {
          out += ch;
        }
    }
  }
  out += '"';
  return out;
}

std::string join(const std::vector<std::string>& items) {
  std::string out = "[";
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i > 0) out += ',';
    out += items[i];
  }
  return out + "]";
}

struct OccupancyCells {
  int cols = 0;
  int rows = 0;
  std::vector<std::uint8_t> occupied;  // row-major from the bottom row
};

// Halves the resolution: a coarse cell is occupied when any of its cells is.
OccupancyCells halve(const OccupancyCells& in) {
  OccupancyCells out;
  out.cols = (in.cols + 1) / 2;
  out.rows = (in.rows + 1) / 2;
  out.occupied.assign(static_cast<std::size_t>(out.cols) * out.rows, 0);
  for (int r = 0; r < in.rows; ++r) {
    for (int c = 0; c < in.cols; ++c) {
      if (in.occupied[static_cast<std::size_t>(r) * in.cols + c] != 0) {
        out.occupied[static_cast<std::size_t>(r / 2) * out.cols + c / 2] = 1;
      }
    }
  }
  return out;
}

// Run lengths alternating free and occupied, starting with free.
std::string run_lengths(const OccupancyCells& m) {
  Bytes b;
  std::uint8_t current = 0;
  std::uint64_t run = 0;
  for (const std::uint8_t cell : m.occupied) {
    const std::uint8_t occ = cell != 0 ? 1 : 0;
    if (occ != current) {
      b.varint(run);
      run = 0;
      current = occ;
    }
    ++run;
  }
  b.varint(run);
  return base64(b.data());
}

struct WorldJson {
  std::string json;
  std::optional<std::string> note;  // what was simplified
};

WorldJson world_json(const world::World& world, std::size_t max_bytes) {
  WorldJson out;
  std::string& j = out.json;
  const auto rect = [](const geometry::Rect& r) {
    return "[" + num(r.min.x) + "," + num(r.min.y) + "," + num(r.max.x) + "," + num(r.max.y) + "]";
  };
  j += "{\"bounds\":";
  j += world.bounds() ? rect(*world.bounds()) : "null";
  j += ",\"extent\":" + rect(world.extent());
  std::vector<std::string> polys;
  for (const geometry::Polygon& p : world.polygons()) {
    std::string s = "[";
    for (std::size_t i = 0; i < p.vertices().size(); ++i) {
      if (i > 0) s += ',';
      s += num(p.vertices()[i].x) + "," + num(p.vertices()[i].y);
    }
    polys.push_back(s + "]");
  }
  j += ",\"polygons\":" + join(polys);
  std::vector<std::string> circles;
  for (const geometry::Circle& c : world.circles()) {
    circles.push_back("[" + num(c.center.x) + "," + num(c.center.y) + "," + num(c.radius) + "]");
  }
  j += ",\"circles\":" + join(circles);
  j += ",\"map\":";
  if (const auto& map = world.map(); map && map->cols() > 0 && map->rows() > 0) {
    OccupancyCells cells{map->cols(), map->rows(), {}};
    cells.occupied.resize(static_cast<std::size_t>(cells.cols) * cells.rows);
    for (int r = 0; r < cells.rows; ++r) {
      for (int c = 0; c < cells.cols; ++c) {
        cells.occupied[static_cast<std::size_t>(r) * cells.cols + c] = map->occupied(c, r) ? 1 : 0;
      }
    }
    std::string rle = run_lengths(cells);
    const double limit = kMaxMapShare * static_cast<double>(max_bytes);
    int halvings = 0;
    while ((static_cast<double>(rle.size()) > limit || static_cast<double>(cells.cols) * cells.rows > kMaxMapCells) &&
           cells.cols > 1 && cells.rows > 1) {
      cells = halve(cells);
      rle = run_lengths(cells);
      ++halvings;
    }
    if (halvings > 0) {
      out.note = "occupancy map shown at 1/" + std::to_string(1 << std::min(halvings, 30)) + " resolution (" +
                 std::to_string(cells.cols) + " x " + std::to_string(cells.rows) + " cells)";
    }
    j += "{\"cols\":" + std::to_string(cells.cols) + ",\"rows\":" + std::to_string(cells.rows) + ",\"origin\":[" +
         num(map->origin().x) + "," + num(map->origin().y) + "],\"size\":[" + num(map->size().x) + "," +
         num(map->size().y) + "],\"rle\":\"" + rle + "\"}";
  } else {
    j += "null";
  }
  j += "}";
  return out;
}

std::string model_json(const robot::RobotModel& m) {
  std::vector<std::string> sensors;
  for (const robot::RangeSensorSpec& s : m.sensors) {
    sensors.push_back("[" + num(s.mount.position.x) + "," + num(s.mount.position.y) + "," + num(s.mount.theta, 5) +
                      "," + num(s.fov_rad, 5) + "," + num(s.min_range_m) + "," + num(s.max_range_m) + "," +
                      (s.kind == robot::SensorKind::infrared ? "1" : "0") + "]");
  }
  return "{\"radius\":" + num(m.radius_m) + ",\"sensors\":" + join(sensors) + "}";
}

// The readings of the frames kept: the recorded ones, or (a recording read
// back from trajectory.csv) noise-free ones cast again, computed on demand
// and remembered, so a second try at another decimation reuses them.
class BeamCache {
 public:
  BeamCache(const world::World& world, const sim::Recording& rec) : world_(world), rec_(rec) {
    offsets_.reserve(rec.robot_count() + 1);
    std::size_t total = 0;
    double reach = 0.0;
    double radius = 0.0;
    for (const sim::RobotInfo& r : rec.robots) {
      offsets_.push_back(total);
      total += r.model.sensors.size();
      robot::RobotModel m = r.model;
      for (robot::RangeSensorSpec& s : m.sensors) {
        s.noise_sd_m = 0.0;
        s.rays = std::max(s.rays, 1);
        reach = std::max(reach, geometry::norm(s.mount.position) + std::max(s.max_range_m, 0.0));
      }
      radius = std::max(radius, r.model.radius_m);
      models_.push_back(std::move(m));
    }
    offsets_.push_back(total);
    // Another robot can be seen only if its centre is within reach + radius;
    // with cells that large, the 3 x 3 cells around a robot hold all it can see.
    cell_m_ = std::max(reach + radius, 1e-3);
    frames_.resize(rec.frame_count());
  }

  std::size_t sensor_count() const { return offsets_.back(); }
  std::size_t offset(std::size_t robot) const { return offsets_[robot]; }

  // Every robot's readings in frame f, sensors in order, robots by id: as
  // recorded, or (a recording read back from trajectory.csv) cast again.
  const std::vector<std::uint8_t>& frame(std::size_t f) {
    std::vector<std::uint8_t>& out = frames_[f];
    if (out.empty() && sensor_count() > 0) {
      if (rec_.has_readings()) {
        const auto recorded = rec_.frame_readings(f);
        out.assign(recorded.begin(), recorded.end());
      } else {
        compute(f, out);
      }
    }
    return out;
  }

 private:
  // Grids of more than a few robots; a handful are simply all checked.
  static constexpr std::size_t kBruteForceRobots = 32;

  void compute(std::size_t f, std::vector<std::uint8_t>& out) {
    const std::span<const Pose2> poses = rec_.frame_poses(f);
    const std::size_t n = poses.size();
    discs_.resize(n);
    for (std::size_t i = 0; i < n; ++i) discs_[i] = {poses[i].position, rec_.robots[i].model.radius_m};
    const bool finite = std::all_of(poses.begin(), poses.end(), [](const Pose2& p) {
      return std::isfinite(p.position.x) && std::isfinite(p.position.y);
    });
    const bool grid = n > kBruteForceRobots && finite;
    if (grid) {
      // The simulation's own neighbour grid over the frame's centres.
      centers_.resize(n);
      for (std::size_t i = 0; i < n; ++i) centers_[i] = poses[i].position;
      index_.rebuild(centers_, cell_m_);
    }
    out.assign(sensor_count(), sim::kNoHit);
    random::Stream noise;  // never drawn from: the sensors have no noise
    for (std::size_t id = 0; id < n; ++id) {
      const robot::RobotModel& model = models_[id];
      if (model.sensors.empty()) continue;
      if (!std::isfinite(poses[id].position.x) || !std::isfinite(poses[id].position.y)) continue;
      readings_.resize(model.sensors.size());
      if (grid) {
        local_.clear();
        std::size_t self = 0;
        index_.visit_near(poses[id].position, cell_m_, [&](const world::DiscIndex::Entry& e) {
          if (e.id == id) self = local_.size();
          local_.push_back(discs_[e.id]);
        });
        sensing::read_sensors(world_, {local_, self}, poses[id], model, noise, readings_);
      } else {
        sensing::read_sensors(world_, {discs_, id}, poses[id], model, noise, readings_);
      }
      for (std::size_t s = 0; s < readings_.size(); ++s) {
        out[offsets_[id] + s] = sim::quantise(readings_[s], model.sensors[s].max_range_m);
      }
    }
  }

  const world::World& world_;
  const sim::Recording& rec_;
  std::vector<robot::RobotModel> models_;
  std::vector<std::size_t> offsets_;
  double cell_m_ = 1.0;
  std::vector<std::vector<std::uint8_t>> frames_;
  std::vector<geometry::Circle> discs_;
  std::vector<geometry::Circle> local_;
  std::vector<sensing::RangeReading> readings_;
  std::vector<Vec2> centers_;
  world::DiscIndex index_;
};

// What goes into the page beside the poses.
struct Level {
  bool beams = true;
  bool twists = true;
  Precision precision = kFine;
};

// The frames kept at a stride: 0, s, 2s, ... and always the last.
std::vector<std::size_t> kept_frames(std::size_t frame_count, std::size_t stride) {
  std::vector<std::size_t> kept;
  if (frame_count == 0) return kept;
  for (std::size_t f = 0; f < frame_count; f += stride) kept.push_back(f);
  if (kept.back() != frame_count - 1) kept.push_back(frame_count - 1);
  return kept;
}

// How many frames kept_frames keeps.
std::size_t kept_count(std::size_t frame_count, std::size_t stride) {
  if (frame_count == 0) return 0;
  return (frame_count - 1) / stride + 1 + ((frame_count - 1) % stride != 0 ? 1 : 0);
}

struct FramesJson {
  std::string json;
  std::size_t kept = 0;
  std::size_t frame_bytes = 0;  // the encoded frame data alone
};

// Poses: per frame, per robot, the second difference of x, y and theta
// (wrapped), so steady motion costs a byte a value. Twists: first differences.
// Beams: a mask of the sensors whose byte changed since the robot's last
// kept frame, then those bytes.
FramesJson encode_frames(const sim::Recording& rec, BeamCache& beams, std::size_t stride, const Level& level) {
  const std::vector<std::size_t> kept = kept_frames(rec.frame_count(), stride);
  const std::size_t n = rec.robot_count();
  const std::int64_t half_turn = static_cast<std::int64_t>(std::llround(geometry::kPi * level.precision.theta));
  const std::int64_t turn = 2 * half_turn;

  Bytes times;
  Bytes poses;
  Bytes twists;
  Bytes sensors;
  std::int64_t last_t = 0;
  // Per robot: previous value and previous difference of x, y, theta.
  std::vector<std::array<std::int64_t, 6>> pose_state(n, std::array<std::int64_t, 6>{});
  std::vector<std::array<std::int64_t, 2>> twist_state(n, std::array<std::int64_t, 2>{});
  std::vector<std::uint8_t> last_beams(beams.sensor_count(), sim::kNoHit);

  for (const std::size_t f : kept) {
    const std::int64_t t = quantize(rec.times[f], kTimeScale);
    times.svarint(t - last_t);
    last_t = t;
    const std::span<const Pose2> ps = rec.frame_poses(f);
    for (std::size_t id = 0; id < n; ++id) {
      std::array<std::int64_t, 6>& st = pose_state[id];
      std::int64_t q[3] = {
          quantize(ps[id].position.x, level.precision.pos), quantize(ps[id].position.y, level.precision.pos),
          std::clamp(quantize(geometry::wrap_angle(ps[id].theta), level.precision.theta), -half_turn, half_turn)};
      for (int k = 0; k < 3; ++k) {
        std::int64_t d = q[k] - st[2 * static_cast<std::size_t>(k)];
        if (k == 2) {
          // The shorter way round; the player reduces the sum modulo a turn.
          if (d > half_turn) d -= turn;
          if (d < -half_turn) d += turn;
        }
        poses.svarint(d - st[2 * static_cast<std::size_t>(k) + 1]);
        st[2 * static_cast<std::size_t>(k)] = q[k];
        st[2 * static_cast<std::size_t>(k) + 1] = d;
      }
    }
    if (level.twists) {
      const std::span<const robot::Twist> ts = rec.frame_twists(f);
      for (std::size_t id = 0; id < n; ++id) {
        const std::int64_t q[2] = {quantize(ts[id].v, kTwistScale), quantize(ts[id].omega, kTwistScale)};
        for (int k = 0; k < 2; ++k) {
          twists.svarint(q[k] - twist_state[id][k]);
          twist_state[id][k] = q[k];
        }
      }
    }
    if (level.beams) {
      const std::vector<std::uint8_t>& b = beams.frame(f);
      for (std::size_t id = 0; id < n; ++id) {
        const std::size_t first = beams.offset(id);
        const std::size_t count = beams.offset(id + 1) - first;
        if (count == 0) continue;
        // Models with more than 63 sensors: the mask is sent in chunks of 63.
        for (std::size_t chunk = 0; chunk < count; chunk += 63) {
          const std::size_t end = std::min(count, chunk + 63);
          std::uint64_t mask = 0;
          for (std::size_t s = chunk; s < end; ++s) {
            if (b[first + s] != last_beams[first + s]) mask |= std::uint64_t{1} << (s - chunk);
          }
          sensors.varint(mask);
          for (std::size_t s = chunk; s < end; ++s) {
            if (b[first + s] != last_beams[first + s]) {
              sensors.put(b[first + s]);
              last_beams[first + s] = b[first + s];
            }
          }
        }
      }
    }
  }

  FramesJson out;
  out.kept = kept.size();
  const std::string times64 = base64(times.data());
  const std::string poses64 = base64(poses.data());
  const std::string twists64 = level.twists ? base64(twists.data()) : std::string();
  const std::string beams64 = level.beams ? base64(sensors.data()) : std::string();
  out.frame_bytes = times64.size() + poses64.size() + twists64.size() + beams64.size();
  std::string& j = out.json;
  j += "{\"count\":" + std::to_string(kept.size());
  j += ",\"sourceCount\":" + std::to_string(rec.frame_count());
  j += ",\"stride\":" + std::to_string(stride);
  j += ",\"timeScale\":" + num(kTimeScale, 0);
  j += ",\"posScale\":" + num(level.precision.pos, 0);
  j += ",\"thetaScale\":" + num(level.precision.theta, 0);
  j += ",\"twistScale\":" + num(kTwistScale, 0);
  j += ",\"times\":\"" + times64 + "\"";
  j += ",\"poses\":\"" + poses64 + "\"";
  j += ",\"twists\":" + (level.twists ? "\"" + twists64 + "\"" : std::string("null"));
  j += ",\"beams\":" + (level.beams ? "\"" + beams64 + "\"" : std::string("null"));
  j += "}";
  return out;
}

// A per-robot index as (value, run length) pairs: a swarm's robots mostly
// share one role, model and goal, so 100,000 of them take a few bytes.
std::string runs(const std::vector<std::uint64_t>& values) {
  Bytes b;
  for (std::size_t i = 0; i < values.size();) {
    std::size_t j = i;
    while (j < values.size() && values[j] == values[i]) ++j;
    b.varint(values[i]);
    b.varint(j - i);
    i = j;
  }
  return base64(b.data());
}

std::string robots_json(const sim::Recording& rec, std::vector<std::string>& goals_out) {
  const std::size_t n = rec.robot_count();
  bool default_names = true;
  for (std::size_t id = 0; id < n; ++id) {
    if (rec.robots[id].name != "robot" + std::to_string(id + 1)) default_names = false;
  }
  std::vector<std::string> role_names;
  std::map<std::string, std::size_t> role_index;
  std::vector<std::string> models;
  std::map<std::string, std::size_t> model_index;
  std::map<std::string, std::size_t> goal_index;
  std::vector<std::uint64_t> roles;
  std::vector<std::uint64_t> model_ids;
  std::vector<std::uint64_t> goal_ids;
  for (const sim::RobotInfo& r : rec.robots) {
    const std::string role(sim::to_string(r.role));
    auto [rit, rnew] = role_index.try_emplace(role, role_names.size());
    if (rnew) role_names.push_back(json_string(role));
    roles.push_back(rit->second);
    std::string mj = model_json(r.model);
    auto [mit, mnew] = model_index.try_emplace(mj, models.size());
    if (mnew) models.push_back(std::move(mj));
    model_ids.push_back(mit->second);
    if (r.goal) {
      std::string gj =
          "[" + num(r.goal->position.x) + "," + num(r.goal->position.y) + "," + num(r.goal->tolerance_m) + "]";
      auto [git, gnew] = goal_index.try_emplace(gj, goals_out.size());
      if (gnew) goals_out.push_back(std::move(gj));
      goal_ids.push_back(git->second + 1);
    } else {
      goal_ids.push_back(0);
    }
  }
  std::string j = "{\"count\":" + std::to_string(n);
  j += ",\"names\":";
  if (default_names) {
    j += "null";
  } else {
    std::vector<std::string> names;
    names.reserve(n);
    for (const sim::RobotInfo& r : rec.robots) names.push_back(json_string(r.name));
    j += join(names);
  }
  j += ",\"roleNames\":" + join(role_names);
  j += ",\"roles\":\"" + runs(roles) + "\"";
  j += ",\"models\":" + join(models);
  j += ",\"modelIds\":\"" + runs(model_ids) + "\"";
  j += ",\"goalIds\":\"" + runs(goal_ids) + "\"";
  j += "}";
  return j;
}

struct Choice {
  FramesJson frames;
  std::size_t stride = 1;
  Level level;
};

// The smallest stride whose frames at this level take at most `room` bytes
// of the page, or nullopt when even the first and last frame alone do not.
std::optional<Choice> choose_stride(const sim::Recording& rec, BeamCache& beams, const Level& level,
                                    std::size_t room_bytes) {
  const std::size_t frames = rec.frame_count();
  const std::size_t n = std::max<std::size_t>(rec.robot_count(), 1);
  const std::size_t max_stride = frames > 2 ? frames - 1 : 1;
  const double room = static_cast<double>(room_bytes);
  const auto fits = [&](const FramesJson& fj) { return fj.json.size() <= room_bytes; };
  // The frame data's share of the room it may take (the rest of the JSON is fixed).
  const auto frames_share = [&](const FramesJson& fj) {
    return static_cast<double>(fj.frame_bytes) /
           std::max(room - static_cast<double>(fj.json.size() - fj.frame_bytes), 1.0);
  };
  // A first stride from a rough cost per robot and frame [bytes of base64],
  // so a long run of a big swarm is never encoded (nor its beams cast) in full.
  const double sensors_per_robot = static_cast<double>(beams.sensor_count()) / static_cast<double>(n);
  const double per_robot_frame =
      4.0 / 3.0 * (7.0 + (level.twists ? 3.0 : 0.0) + (level.beams ? 1.0 + 0.3 * sensors_per_robot : 0.0));
  const double estimate = per_robot_frame * static_cast<double>(n) * static_cast<double>(frames) / room;
  std::size_t stride = std::clamp<std::size_t>(static_cast<std::size_t>(std::ceil(estimate)), 1, max_stride);

  // The smallest stride that fits lies in (too_fine, best->stride]: first
  // grow the stride until one fits, then come down.
  std::size_t too_fine = 0;
  std::optional<Choice> best;
  for (int attempt = 0; attempt < 40; ++attempt) {
    FramesJson fj = encode_frames(rec, beams, stride, level);
    if (fits(fj)) {
      best = Choice{std::move(fj), stride, level};
      break;
    }
    too_fine = stride;
    if (stride >= max_stride) return std::nullopt;
    // Bytes go roughly as the number of frames kept, that is as 1 / stride.
    const double grow = std::ceil(static_cast<double>(stride) * frames_share(fj) * 1.03);
    stride = std::min(max_stride, std::max(stride + 1, static_cast<std::size_t>(grow)));
  }
  if (!best) return std::nullopt;
  // Down to the smallest stride whose size, predicted from the bytes per
  // frame kept so far, fits, tried upwards from there: few tries, so few new
  // frames get their beams cast. Bytes per frame only shrink with a finer
  // stride (smaller deltas), so the prediction errs on the safe side.
  if (best->stride - too_fine > 1) {
    const double per_kept = static_cast<double>(best->frames.frame_bytes) / static_cast<double>(best->frames.kept);
    const double avail = room - static_cast<double>(best->frames.json.size() - best->frames.frame_bytes);
    const auto predicted_fits = [&](std::size_t s) {
      return per_kept * static_cast<double>(kept_count(frames, s)) <= avail;
    };
    std::size_t s = std::max(too_fine + 1, static_cast<std::size_t>(per_kept * static_cast<double>(frames) / avail));
    while (s < best->stride && !predicted_fits(s)) ++s;
    for (int attempt = 0; attempt < 3 && s < best->stride; ++attempt, ++s) {
      FramesJson fj = encode_frames(rec, beams, s, level);
      if (fits(fj)) {
        best = Choice{std::move(fj), s, level};
        break;
      }
    }
  }
  return best;
}

std::string ordinal(std::size_t k) {
  const std::size_t mod100 = k % 100;
  const char* suffix = "th";
  if (mod100 < 11 || mod100 > 13) {
    if (k % 10 == 1) suffix = "st";
    if (k % 10 == 2) suffix = "nd";
    if (k % 10 == 3) suffix = "rd";
  }
  return std::to_string(k) + suffix;
}

// Replaces the one occurrence of marker in page.
bool replace_marker(std::string& page, std::string_view marker, std::string_view with) {
  const std::size_t at = page.find(marker);
  if (at == std::string::npos) return false;
  page.replace(at, marker.size(), with);
  return true;
}

}  // namespace

void write_replay(const world::World& world, const sim::Recording& rec, const std::string& path,
                  const ReplayOptions& opt) {
  const std::size_t n = rec.robot_count();
  if (rec.poses.size() != rec.frame_count() * n) {
    throw std::invalid_argument(path + ": recording has " + std::to_string(rec.poses.size()) + " poses for " +
                                std::to_string(rec.frame_count()) + " frames of " + std::to_string(n) + " robots");
  }
  if (rec.twists.size() != rec.poses.size()) {
    throw std::invalid_argument(path + ": recording has mismatched poses and twists");
  }

  std::vector<std::string> notes;
  const WorldJson wj = world_json(world, opt.max_bytes);
  if (wj.note) notes.push_back(*wj.note);
  std::vector<std::string> goals;
  const std::string robots = robots_json(rec, goals);

  // The page without its frames and notes: everything but those is fixed.
  std::string page(replay_assets::kHtml);
  const std::string title = opt.title.empty() ? std::string("formation replay") : opt.title;
  if (!replace_marker(page, "{{style}}", replay_assets::kCss) ||
      !replace_marker(page, "{{script}}", replay_assets::kJs)) {
    throw std::logic_error(path + ": replay player template is missing a marker");
  }
  const std::string head = "{\"format\":1,\"title\":" + json_string(title) + ",\"dt\":" + num(rec.dt_s, 6) +
                           ",\"world\":" + wj.json + ",\"goals\":" + join(goals) + ",\"robots\":" + robots;
  replace_marker(page, "{{title}}", detail::xml_escaped(title));
  const std::size_t data_at = page.find("{{data}}");
  if (data_at == std::string::npos) throw std::logic_error(path + ": replay player template is missing a marker");
  page.erase(data_at, std::string_view("{{data}}").size());

  BeamCache beams(world, rec);
  const bool may_beam = beams.sensor_count() > 0 && n <= kReplayMaxBeamRobots;
  if (beams.sensor_count() > 0 && !may_beam) {
    notes.push_back("beams left out: " + std::to_string(n) + " robots (beams are kept up to " +
                    std::to_string(kReplayMaxBeamRobots) + ")");
  }
  // Ever plainer pages, for when even two frames of the richer one do not fit.
  std::vector<Level> levels;
  if (may_beam) levels.push_back({true, true, kFine});
  levels.push_back({false, true, kFine});
  levels.push_back({false, false, kFine});
  levels.push_back({false, false, kCoarse});

  // Room for the notes, whatever they turn out to say.
  constexpr std::size_t kNotesRoom = 600;
  const std::size_t fixed = page.size() + head.size() + kNotesRoom;

  std::optional<Choice> chosen;
  if (fixed < opt.max_bytes) {
    for (const Level& level : levels) {
      chosen = choose_stride(rec, beams, level, opt.max_bytes - fixed);
      if (chosen) break;
    }
  }
  if (!chosen) {
    throw io::FileError(path + ": a replay of " + std::to_string(n) + " robots does not fit in " +
                        std::to_string(opt.max_bytes) + " bytes, even with two frames");
  }

  if (chosen->stride > 1) {
    notes.push_back("every " + ordinal(chosen->stride) + " frame kept: " + std::to_string(chosen->frames.kept) +
                    " of " + std::to_string(rec.frame_count()) + " frames, to stay under " +
                    std::to_string(opt.max_bytes) + " bytes");
  }
  if (may_beam && !chosen->level.beams) notes.push_back("beams left out to stay under the size limit");
  if (!chosen->level.twists) notes.push_back("speeds (v, omega) left out to stay under the size limit");
  if (chosen->level.precision.pos != kFine.pos) notes.push_back("poses rounded to 1 cm and 0.001 rad");

  std::vector<std::string> note_json;
  note_json.reserve(notes.size());
  for (const std::string& s : notes) note_json.push_back(json_string(s));
  std::string data = head + ",\"frames\":" + chosen->frames.json + ",\"notes\":" + join(note_json) + "}";
  page.insert(data_at, data);
  if (page.size() > opt.max_bytes) {
    throw io::FileError(path + ": the replay came to " + std::to_string(page.size()) + " bytes, over the limit of " +
                        std::to_string(opt.max_bytes));
  }

  io::write_file_atomically(path, page);
}

}  // namespace formation::render
