#include "formation/world/path_search.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <stdexcept>
#include <string>

namespace formation::world {

namespace {

using geometry::Rect;
using geometry::Vec2;

constexpr double kInf = std::numeric_limits<double>::infinity();
// Clearance queries are capped this far beyond the inflation, in cells (and
// at least kMinReach): far enough that a segment in the open is walked in
// long strides, near enough that a query looks at few obstacles.
constexpr double kReachCells = 8.0;
// The grid's clearance is first bounded a block of this many cells on a
// side at a time.
constexpr int kBlock = 4;
constexpr double kMinReach = 0.25;
// Tightening: at most kTightenRounds rounds, ending once a round shortens
// the path by less than kConverged of it. A segment is split at its
// nearest approach to an obstacle when that is kSplitApart [m] from both
// its ends; a segment farther than kGrazeCells from everything has none.
constexpr int kTightenRounds = 40;
constexpr double kSplitApart = 0.005;
constexpr double kGrazeCells = 1.0;
// Nor is a segment shorter than this many cells split: a polygon of such
// sides round a curve of the inflated footprint's radius is longer than
// the arc by a fraction of a per cent of the arc, and much less round
// larger curves.
constexpr double kShortestSplitCells = 2.0;
constexpr double kConverged = 1e-5;
// A vertex moved toward the line between its neighbours is moved by the
// whole way, or by half of it, ..., halved at most this many times.
constexpr int kBacktracks = 4;
// A polyline is kept to this many points while it is tightened.
constexpr std::size_t kMaxPoints = 4000;

// std::hypot's care for overflow costs more than the whole step of a
// walk; these are metres within a world.
double dist(Vec2 a, Vec2 b) { return std::sqrt(norm2(a - b)); }

// A value of the clearance field as a float no larger than the double, so
// it stays a lower bound.
float round_down(double v) {
  float f = static_cast<float>(v);
  if (static_cast<double>(f) > v) f = std::nextafter(f, -std::numeric_limits<float>::infinity());
  return f;
}

}  // namespace

double polyline_length(const std::vector<Vec2>& points) {
  double len = 0.0;
  for (std::size_t i = 1; i < points.size(); ++i) len += dist(points[i - 1], points[i]);
  return len;
}

FreeSpaceGrid::FreeSpaceGrid(const World& world, double inflation_m, double cell_m, const Rect& region)
    : world_(world), inflation_(inflation_m), cell_(cell_m), region_(region) {
  if (!std::isfinite(inflation_m) || inflation_m < 0.0) {
    throw std::invalid_argument("the inflation of a path search must be finite and >= 0, got " +
                                std::to_string(inflation_m));
  }
  if (!std::isfinite(cell_m) || cell_m <= 0.0) {
    throw std::invalid_argument("the cell of a path search must be > 0, got " + std::to_string(cell_m));
  }
  const double w = region.max.x - region.min.x;
  const double h = region.max.y - region.min.y;
  if (!(w > 0.0 && h > 0.0 && std::isfinite(w) && std::isfinite(h))) {
    throw std::invalid_argument("the region of a path search must have min < max");
  }
  const double cols = std::ceil(w / cell_m);
  const double rows = std::ceil(h / cell_m);
  if (cols * rows > kMaxCells) {
    throw std::invalid_argument("a path search over " + std::to_string(w) + " m x " + std::to_string(h) +
                                " m in cells of " + std::to_string(cell_m) + " m would take more than " +
                                std::to_string(static_cast<long long>(kMaxCells)) + " cells");
  }
  cols_ = static_cast<int>(cols);
  rows_ = static_cast<int>(rows);
  reach_ = std::max(kMinReach, kReachCells * cell_m);
  const std::size_t n = static_cast<std::size_t>(cols_) * static_cast<std::size_t>(rows_);
  clearance_.resize(n);
  safe_.resize(n);
  // A point of a cell is at most half its diagonal from the centre, and the
  // signed distance changes no faster than the point moves.
  const double safe_from = inflation_ + cell_ * std::sqrt(0.5);
  const double cap = inflation_ + reach_;
  // Blocks of kBlock x kBlock cells: one query at the block's middle, capped
  // farther out, bounds the clearance of every cell in it from below; only
  // the cells that bound cannot vouch for (near obstacles) are asked one by one.
  const double block_reach = kBlock * cell_ * std::sqrt(0.5);
  for (int br = 0; br < rows_; br += kBlock) {
    for (int bc = 0; bc < cols_; bc += kBlock) {
      const int r1 = std::min(rows_, br + kBlock), c1 = std::min(cols_, bc + kBlock);
      const Vec2 middle{region_.min.x + 0.5 * (bc + c1) * cell_, region_.min.y + 0.5 * (br + r1) * cell_};
      const double dm = world_.signed_distance(middle, cap + block_reach);
      for (int r = br; r < r1; ++r) {
        for (int c = bc; c < c1; ++c) {
          const int k = index(c, r);
          const double bound = std::min(cap, dm - dist(middle, centre(k)));
          const double d = bound >= safe_from ? bound : world_.signed_distance(centre(k), cap);
          clearance_[static_cast<std::size_t>(k)] = round_down(d);
          safe_[static_cast<std::size_t>(k)] = d >= safe_from ? 1 : 0;
        }
      }
    }
  }
  label_components();
}

Vec2 FreeSpaceGrid::centre(int k) const {
  const int col = k % cols_;
  const int row = k / cols_;
  return {region_.min.x + (col + 0.5) * cell_, region_.min.y + (row + 0.5) * cell_};
}

int FreeSpaceGrid::cell_of(Vec2 p) const {
  const double u = std::floor((p.x - region_.min.x) / cell_);
  const double v = std::floor((p.y - region_.min.y) / cell_);
  if (!(u >= 0.0 && v >= 0.0 && u < cols_ && v < rows_)) return -1;
  return index(static_cast<int>(u), static_cast<int>(v));
}

bool FreeSpaceGrid::point_free(Vec2 p) const {
  const double need = inflation_ + 0.5 * kStep;
  const int k = cell_of(p);
  if (k >= 0 && clearance_[static_cast<std::size_t>(k)] - dist(p, centre(k)) >= need) return true;
  return world_.signed_distance(p, need) >= need;
}

bool FreeSpaceGrid::segment_free(Vec2 a, Vec2 b) const {
  const double len = dist(a, b);
  const Vec2 dir = len > 0.0 ? (1.0 / len) * (b - a) : Vec2{};
  const double need = inflation_ + 0.5 * kStep;
  double t = 0.0;
  for (;;) {
    const Vec2 x = t >= len ? b : a + t * dir;
    // A point within s of x is at least clearance(x) - s clear. The grid's
    // field bounds the clearance from below without a query; where it
    // cannot vouch for a full step, the world is asked.
    double step = 0.0;
    const int k = cell_of(x);
    const double bound = k >= 0 ? clearance_[static_cast<std::size_t>(k)] - dist(x, centre(k)) : -kInf;
    if (bound >= inflation_ + kStep) {
      step = bound - inflation_;
    } else {
      const double d = world_.signed_distance(x, inflation_ + reach_);
      // Between two samples kStep apart, each kStep / 2 clear beyond the
      // inflation, no point is nearer than the inflation.
      if (d < need) return false;
      step = std::max(d - inflation_, kStep);
    }
    if (t >= len) return true;
    t = std::min(t + step, len);
  }
}

bool FreeSpaceGrid::grid_sight(int a, int b) const {
  int x = a % cols_, y = a / cols_;
  const int x1 = b % cols_, y1 = b / cols_;
  const int sx = x1 > x ? 1 : -1, sy = y1 > y ? 1 : -1;
  const long long nx = std::abs(x1 - x), ny = std::abs(y1 - y);
  if (!safe_[static_cast<std::size_t>(index(x, y))]) return false;
  // Walks the cells the segment between the centres passes through in the
  // order it enters them; through a corner it goes straight to the
  // diagonal cell (the corner belongs to both closed squares).
  long long ix = 0, iy = 0;
  while (ix < nx || iy < ny) {
    const long long to_x = (1 + 2 * ix) * ny;  // when the next vertical cell side is crossed, scaled
    const long long to_y = (1 + 2 * iy) * nx;
    if (to_x == to_y) {
      x += sx;
      y += sy;
      ++ix;
      ++iy;
    } else if (to_x < to_y) {
      x += sx;
      ++ix;
    } else {
      y += sy;
      ++iy;
    }
    if (!safe_[static_cast<std::size_t>(index(x, y))]) return false;
  }
  return true;
}

std::vector<int> FreeSpaceGrid::attach(Vec2 p) const {
  std::vector<int> out;
  if (!point_free(p)) return out;
  const double u = std::floor((p.x - region_.min.x) / cell_);
  const double v = std::floor((p.y - region_.min.y) / cell_);
  if (!(std::abs(u) < 1e9 && std::abs(v) < 1e9)) return out;
  const int c0 = static_cast<int>(u), r0 = static_cast<int>(v);
  // Nearest first, so the first found is the nearest reached.
  std::vector<std::pair<double, int>> near;
  for (int r = std::max(0, r0 - kAttachCells); r <= std::min(rows_ - 1, r0 + kAttachCells); ++r) {
    for (int c = std::max(0, c0 - kAttachCells); c <= std::min(cols_ - 1, c0 + kAttachCells); ++c) {
      const int k = index(c, r);
      if (safe_[static_cast<std::size_t>(k)]) near.emplace_back(dist(p, centre(k)), k);
    }
  }
  std::sort(near.begin(), near.end());
  for (const auto& [d, k] : near) {
    if (segment_free(p, centre(k))) out.push_back(k);
  }
  return out;
}

void FreeSpaceGrid::label_components() {
  component_.assign(safe_.size(), -1);
  component_size_.clear();
  std::vector<int> queue;
  for (int seed = 0; seed < static_cast<int>(safe_.size()); ++seed) {
    if (!safe_[static_cast<std::size_t>(seed)] || component_[static_cast<std::size_t>(seed)] >= 0) continue;
    const auto id = static_cast<std::int32_t>(component_size_.size());
    queue.assign(1, seed);
    component_[static_cast<std::size_t>(seed)] = id;
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const int k = queue[head];
      const int col = k % cols_, row = k / cols_;
      // Eight neighbours: two safe cells that touch at a corner are joined
      // through it.
      for (int dr = -1; dr <= 1; ++dr) {
        for (int dc = -1; dc <= 1; ++dc) {
          const int c = col + dc, r = row + dr;
          if (c < 0 || r < 0 || c >= cols_ || r >= rows_) continue;
          const auto n = static_cast<std::size_t>(index(c, r));
          if (safe_[n] && component_[n] < 0) {
            component_[n] = id;
            queue.push_back(static_cast<int>(n));
          }
        }
      }
    }
    component_size_.push_back(queue.size());
  }
}

int FreeSpaceGrid::component(Vec2 p) const {
  const std::vector<int> cells = attach(p);
  return cells.empty() ? -1 : component_[static_cast<std::size_t>(cells.front())];
}

std::vector<Vec2> FreeSpaceGrid::component_points(int id) const {
  std::vector<Vec2> out;
  for (int k = 0; k < static_cast<int>(component_.size()); ++k) {
    if (component_[static_cast<std::size_t>(k)] == id) out.push_back(centre(k));
  }
  return out;
}

std::optional<Path> FreeSpaceGrid::shortest_path(Vec2 from, Vec2 to) const {
  if (!point_free(from) || !point_free(to)) return std::nullopt;
  if (segment_free(from, to)) return Path{{from, to}, dist(from, to)};
  const std::vector<int> starts = attach(from);
  const std::vector<int> ends = attach(to);
  if (starts.empty() || ends.empty()) return std::nullopt;
  // Different components: no search needed to know there is no way.
  const std::int32_t id = component_[static_cast<std::size_t>(starts.front())];
  if (std::none_of(ends.begin(), ends.end(), [&](int k) { return component_[static_cast<std::size_t>(k)] == id; })) {
    return std::nullopt;
  }

  // Lazy Theta* (Nash, Koenig and Tovey 2010) over the safe cells, with the
  // start as a node of its own (`start`, at `from`): a node takes its
  // parent's parent on the assumption that it sees it, checked only when
  // the node is expanded.
  const int n = static_cast<int>(safe_.size());
  const int start = n;
  std::vector<double> g(static_cast<std::size_t>(n) + 1, kInf);
  std::vector<std::int32_t> parent(static_cast<std::size_t>(n) + 1, -1);
  std::vector<std::uint8_t> closed(static_cast<std::size_t>(n), 0);
  std::vector<std::uint8_t> is_end(static_cast<std::size_t>(n), 0);
  for (const int k : ends) is_end[static_cast<std::size_t>(k)] = 1;
  auto point = [&](int k) { return k == start ? from : centre(k); };
  auto sees = [&](int p, int k) { return p == start ? segment_free(from, centre(k)) : grid_sight(p, k); };
  struct Entry {
    double f;
    double g;
    int k;
    bool operator>(const Entry& o) const { return f > o.f || (f == o.f && k > o.k); }
  };
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  g[static_cast<std::size_t>(start)] = 0.0;
  for (const int k : starts) {
    const double gk = dist(from, centre(k));
    g[static_cast<std::size_t>(k)] = gk;
    parent[static_cast<std::size_t>(k)] = start;
    open.push({gk + dist(centre(k), to), gk, k});
  }
  double best = kInf;  // the best way to `to` found so far
  int best_parent = -1;
  while (!open.empty()) {
    const Entry e = open.top();
    open.pop();
    const auto ke = static_cast<std::size_t>(e.k);
    if (closed[ke] || e.g != g[ke]) continue;  // stale
    if (best <= e.f) break;
    // The lazy parent checked: when it does not see the cell, the best
    // closed neighbour becomes the parent.
    const int p = parent[ke];
    if (!sees(p, e.k)) {
      const int col = e.k % cols_, row = e.k / cols_;
      g[ke] = kInf;
      for (int dr = -1; dr <= 1; ++dr) {
        for (int dc = -1; dc <= 1; ++dc) {
          const int c = col + dc, r = row + dr;
          if ((dc == 0 && dr == 0) || c < 0 || r < 0 || c >= cols_ || r >= rows_) continue;
          const int m = index(c, r);
          if (!closed[static_cast<std::size_t>(m)]) continue;
          const double via = g[static_cast<std::size_t>(m)] + dist(centre(m), centre(e.k));
          if (via < g[ke]) {
            g[ke] = via;
            parent[ke] = m;
          }
        }
      }
      if (!std::isfinite(g[ke])) continue;  // cannot happen: it was reached from a closed neighbour
    }
    closed[ke] = 1;
    if (is_end[ke]) {
      // To the end through the cell's parent when it sees the end, else
      // through the cell (which attach checked).
      const int q = parent[ke];
      const double via_parent = g[static_cast<std::size_t>(q)] + distance(point(q), to);
      if (via_parent < best && segment_free(point(q), to)) {
        best = via_parent;
        best_parent = q;
      } else if (g[ke] + distance(centre(e.k), to) < best) {
        best = g[ke] + distance(centre(e.k), to);
        best_parent = e.k;
      }
    }
    const int col = e.k % cols_, row = e.k / cols_;
    const int q = parent[ke];
    const Vec2 pq = point(q);
    for (int dr = -1; dr <= 1; ++dr) {
      for (int dc = -1; dc <= 1; ++dc) {
        const int c = col + dc, r = row + dr;
        if ((dc == 0 && dr == 0) || c < 0 || r < 0 || c >= cols_ || r >= rows_) continue;
        const int m = index(c, r);
        const auto km = static_cast<std::size_t>(m);
        if (!safe_[km] || closed[km]) continue;
        const Vec2 cm = centre(m);
        const double via = g[static_cast<std::size_t>(q)] + dist(pq, cm);
        if (via < g[km]) {
          g[km] = via;
          parent[km] = q;
          open.push({via + dist(cm, to), via, m});
        }
      }
    }
  }
  if (best_parent < 0) return std::nullopt;
  std::vector<Vec2> points{to};
  for (int k = best_parent; k != start; k = parent[static_cast<std::size_t>(k)]) points.push_back(centre(k));
  points.push_back(from);
  std::reverse(points.begin(), points.end());
  tighten(points);
  return Path{points, polyline_length(points)};
}

void FreeSpaceGrid::tighten(std::vector<Vec2>& pts) const {
  // Greedy string pulling: from each kept point to the farthest that it
  // sees. Neighbours of the search's path see each other (through safe
  // cells) even where the exact test, which wants kStep / 2 more, is not
  // sure: the next point is kept then.
  auto pull = [&] {
    std::vector<Vec2> out{pts.front()};
    std::size_t i = 0;
    while (i + 1 < pts.size()) {
      std::size_t j = pts.size() - 1;
      while (j > i + 1 && !segment_free(pts[i], pts[j])) --j;
      out.push_back(pts[j]);
      i = j;
    }
    pts = std::move(out);
  };
  // Moves vertex i toward the nearest point of the line between its
  // neighbours, as far as stays free: the sum of its two segments falls
  // all the way.
  auto relax = [&](std::size_t i) -> bool {
    const Vec2 a = pts[i - 1], b = pts[i + 1], v = pts[i];
    const Vec2 foot = geometry::closest_point({a, b}, v);
    if (dist(foot, v) < 1e-9) return false;
    auto free_at = [&](double t) {
      const Vec2 q = v + t * (foot - v);
      return point_free(q) && segment_free(a, q) && segment_free(q, b);
    };
    // Backtracking: the whole move, else half of it, and so on.
    double lo = 1.0;
    for (int k = 0; k <= kBacktracks && !free_at(lo); ++k) lo = k == kBacktracks ? 0.0 : 0.5 * lo;
    if (lo > 0.0) pts[i] = v + lo * (foot - v);
    return lo > 0.0;
  };
  // Drops the vertices whose neighbours see each other.
  auto drop = [&] {
    std::vector<Vec2> out{pts.front()};
    for (std::size_t i = 1; i + 1 < pts.size(); ++i) {
      if (!segment_free(out.back(), pts[i + 1])) out.push_back(pts[i]);
    }
    out.push_back(pts.back());
    pts = std::move(out);
  };
  // Splits every segment that grazes the edge of the free space at the
  // point where it comes nearest (its contact with an obstacle): the bend
  // on either side can then move in, so a path round a curve gets the
  // vertices to follow it, twice as many each round.
  auto split_contacts = [&] {
    if (pts.size() * 4 > kMaxPoints) return;
    std::vector<Vec2> out{pts.front()};
    for (std::size_t i = 1; i < pts.size(); ++i) {
      const Vec2 a = pts[i - 1], b = pts[i];
      // A segment of a few cells is short enough round any curve.
      if (distance(a, b) < kShortestSplitCells * cell_) {
        out.push_back(b);
        continue;
      }
      const Vec2 c = nearest_approach(a, b);
      if (c != a) {
        // Its contact, and the middles of the parts either side of it.
        const double ta = distance(c, a), tb = distance(c, b);
        const Vec2 m1 = 0.5 * (a + c), m2 = 0.5 * (c + b);
        if (ta > 2.0 * kSplitApart && point_free(m1)) out.push_back(m1);
        if (ta > kSplitApart && tb > kSplitApart && point_free(c)) out.push_back(c);
        if (tb > 2.0 * kSplitApart && point_free(m2)) out.push_back(m2);
      }
      out.push_back(b);
    }
    pts = std::move(out);
  };
  pull();
  double len = polyline_length(pts);
  for (int round = 0; round < kTightenRounds && pts.size() > 2; ++round) {
    split_contacts();
    for (int sweep = 0; sweep < 2; ++sweep) {
      for (std::size_t i = 1; i + 1 < pts.size(); ++i) relax(i);
    }
    drop();
    const double now = polyline_length(pts);
    const bool settled = len - now <= kConverged * len;
    len = now;
    if (settled) break;
  }
}

Vec2 FreeSpaceGrid::nearest_approach(Vec2 a, Vec2 b) const {
  // As segment_free walks, but to the end, keeping the sample of least
  // clearance; only where the grid cannot vouch for kGraze is the world asked.
  const double len = dist(a, b);
  const Vec2 dir = len > 0.0 ? (1.0 / len) * (b - a) : Vec2{};
  const double graze = inflation_ + kGrazeCells * cell_;
  double least = kInf;
  Vec2 at = a;
  double t = 0.0;
  for (;;) {
    const Vec2 x = t >= len ? b : a + t * dir;
    const int k = cell_of(x);
    const double bound = k >= 0 ? clearance_[static_cast<std::size_t>(k)] - dist(x, centre(k)) : -kInf;
    double step = 0.0;
    if (bound >= graze) {
      step = bound - graze + kStep;
    } else {
      const double d = world_.signed_distance(x, inflation_ + reach_);
      if (d < least) {
        least = d;
        at = x;
      }
      step = std::max(d - inflation_, kStep);
    }
    if (t >= len) break;
    t = std::min(t + step, len);
  }
  return at;
}

std::optional<Path> shortest_path(const World& world, Vec2 from, Vec2 to, double inflation_m, double cell_m) {
  Rect region;
  if (world.bounds()) {
    region = *world.bounds();
  } else {
    const Rect e = world.extent();
    const double grow = (std::isfinite(inflation_m) ? inflation_m : 0.0) + 1.0;
    region = {{std::min({e.min.x, from.x, to.x}) - grow, std::min({e.min.y, from.y, to.y}) - grow},
              {std::max({e.max.x, from.x, to.x}) + grow, std::max({e.max.y, from.y, to.y}) + grow}};
  }
  const FreeSpaceGrid grid(world, inflation_m, cell_m, region);
  return grid.shortest_path(from, to);
}

}  // namespace formation::world
