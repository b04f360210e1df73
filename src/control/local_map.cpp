#include "formation/control/local_map.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <deque>
#include <limits>
#include <queue>

#include "formation/geometry/angle.hpp"

namespace formation::control {

using geometry::Vec2;

namespace {
// Evidence a reading's end adds to its cell, and a beam through a cell
// takes away; a cell is occupied from kOccupied on. One hit marks a cell, so
// an obstacle counts from the first reading of it; a wall seen for a while
// (kMaxEvidence) takes several beams through it to be forgotten, a robot
// that passed by only a few.
constexpr int kHit = 2;
constexpr int kMiss = -1;
constexpr int kOccupied = 2;
constexpr int kMaxEvidence = 8;
constexpr int kMinEvidence = -2;
// The evidence of a cell marked blocked, which readings do not change.
constexpr int kBlocked = 127;

// Visits the cells the segment a-b passes through, in order from a's
// (Amanatides and Woo's grid walk); stops early when visit returns false.
template <class Visit>
void walk_cells(Vec2 a, Vec2 b, double cell, Visit&& visit) {
  auto index = [cell](double v) { return static_cast<std::int32_t>(std::floor(v / cell)); };
  std::int32_t x = index(a.x), y = index(a.y);
  const std::int32_t x_end = index(b.x), y_end = index(b.y);
  const Vec2 d = b - a;
  const int step_x = d.x > 0 ? 1 : -1, step_y = d.y > 0 ? 1 : -1;
  const double inf = std::numeric_limits<double>::infinity();
  // Distance along the segment (as a fraction of it) to the next vertical
  // and horizontal cell border, and between borders.
  const double delta_x = d.x != 0.0 ? cell / std::abs(d.x) : inf;
  const double delta_y = d.y != 0.0 ? cell / std::abs(d.y) : inf;
  double next_x = d.x != 0.0 ? ((d.x > 0 ? (x + 1) * cell : x * cell) - a.x) / d.x : inf;
  double next_y = d.y != 0.0 ? ((d.y > 0 ? (y + 1) * cell : y * cell) - a.y) / d.y : inf;
  // A segment crosses at most |dx| + |dy| borders; the bound keeps rounding
  // from walking past the end.
  const std::int64_t most = std::int64_t{std::abs(x_end - x)} + std::abs(y_end - y);
  for (std::int64_t k = 0;; ++k) {
    if (!visit(LocalMap::Cell{x, y})) return;
    if (k >= most || (x == x_end && y == y_end)) return;
    if (next_x < next_y) {
      x += step_x;
      next_x += delta_x;
    } else {
      y += step_y;
      next_y += delta_y;
    }
  }
}

}  // namespace

double step_weight(CellCost c) {
  switch (c) {
    case CellCost::free:
      return 1.0;
    case CellCost::soft:
      return 1.6;
    case CellCost::inflated:
      return 6.0;
    case CellCost::lethal:
      return 50.0;
  }
  return 1.0;
}

namespace {
constexpr std::uint8_t kSoftCounted = 1;
constexpr std::uint8_t kSoftPending = 2;

int index_in_tile(LocalMap::Cell c, int bits) {
  const int mask = (1 << bits) - 1;
  return ((c.y & mask) << bits) | (c.x & mask);
}
}  // namespace

template <class T>
T* LocalMap::Tiles<T>::find(std::uint64_t k) {
  if (!cached || k != last_key) {
    const auto it = map.find(k);
    cached = true;
    last_key = k;
    last = it == map.end() ? nullptr : it->second.get();
  }
  return last;
}

template <class T>
T& LocalMap::Tiles<T>::get(std::uint64_t k, bool& made) {
  made = false;
  if (cached && k == last_key && last) return *last;
  auto& slot = map[k];
  if (!slot) {
    slot = std::make_unique<T>();
    made = true;
  }
  cached = true;
  last_key = k;
  last = slot.get();
  return *slot;
}

template <class T>
void LocalMap::Tiles<T>::clear() {
  map.clear();
  cached = false;
  last = nullptr;
}

LocalMap::LocalMap(const LocalMapParams& p) : p_(p) {
  assert(p.cell_m > 0.0 && p.lethal_radius_m >= 0.0 && p.inflation_m >= 0.0 && p.soft_m >= 0.0 &&
         p.edge_hit_range_m >= 0.0);
  const double r_lethal = p.lethal_radius_m;
  const double r_inflated = r_lethal + p.inflation_m;
  const double r_soft = r_inflated + p.soft_m;
  const auto reach = static_cast<std::int32_t>(std::ceil(r_soft / p.cell_m));
  row_reach_.assign(2 * static_cast<std::size_t>(reach) + 1, -1);
  for (std::int32_t dy = -reach; dy <= reach; ++dy) {
    for (std::int32_t dx = -reach; dx <= reach; ++dx) {
      const double d = std::hypot(dx, dy) * p.cell_m;
      if (d > r_soft) continue;
      auto& row = row_reach_[static_cast<std::size_t>(dy) + static_cast<std::size_t>(reach)];
      row = std::max(row, std::abs(dx));
      if (d <= r_inflated) {
        near_disc_.push_back({dx, dy, static_cast<std::uint8_t>(d <= r_lethal ? 0 : 1)});
      } else {
        soft_disc_.emplace_back(dx, dy);
      }
    }
  }
}

std::uint64_t LocalMap::key(std::int32_t tx, std::int32_t ty) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(tx)) << 32) | static_cast<std::uint32_t>(ty);
}

LocalMap::Cell LocalMap::cell_of(Vec2 p) const {
  return {static_cast<std::int32_t>(std::floor(p.x / p_.cell_m)),
          static_cast<std::int32_t>(std::floor(p.y / p_.cell_m))};
}

Vec2 LocalMap::centre_of(Cell c) const { return {(c.x + 0.5) * p_.cell_m, (c.y + 0.5) * p_.cell_m}; }

const LocalMap::Tile* LocalMap::tile(Cell c) const { return tiles_.find(key(c.x >> kTileBits, c.y >> kTileBits)); }

LocalMap::Tile& LocalMap::tile_for(Cell c) {
  const std::int32_t tx = c.x >> kTileBits, ty = c.y >> kTileBits;
  bool made = false;
  Tile& t = tiles_.get(key(tx, ty), made);
  if (made) {
    if (max_tx_ < min_tx_) {
      min_tx_ = max_tx_ = tx;
      min_ty_ = max_ty_ = ty;
    } else {
      min_tx_ = std::min(min_tx_, tx);
      max_tx_ = std::max(max_tx_, tx);
      min_ty_ = std::min(min_ty_, ty);
      max_ty_ = std::max(max_ty_, ty);
    }
  }
  return t;
}

bool LocalMap::occupied(Cell c) const {
  const Tile* t = tile(c);
  return t && t->evidence[index_in_tile(c, kTileBits)] >= kOccupied;
}

bool LocalMap::costs_at_least(Cell c, CellCost level) const {
  if (level == CellCost::free) return true;
  if (level == CellCost::soft) return cost(c) >= CellCost::soft;
  const Tile* t = tile(c);
  if (!t) return false;
  const int i = index_in_tile(c, kTileBits);
  return t->lethal[i] || (level == CellCost::inflated && t->inflated[i]);
}

CellCost LocalMap::cost(Cell c) const {
  if (const Tile* t = tile(c)) {
    const int i = index_in_tile(c, kTileBits);
    if (t->lethal[i]) return CellCost::lethal;
    if (t->inflated[i]) return CellCost::inflated;
  }
  bring_soft_up_to_date();
  const SoftTile* s = soft_tiles_.find(key(c.x >> kTileBits, c.y >> kTileBits));
  return s && s->soft[index_in_tile(c, kTileBits)] ? CellCost::soft : CellCost::free;
}

void LocalMap::spread_near(Cell c, int sign) {
  for (const Offset& o : near_disc_) {
    const Cell n{c.x + o.dx, c.y + o.dy};
    Tile& t = tile_for(n);
    const int i = index_in_tile(n, kTileBits);
    std::uint16_t* layer = o.level == 0 ? t.lethal : t.inflated;
    // A count of the occupied cells within reach; it cannot pass the disc's size.
    assert(sign > 0 || layer[i] > 0);
    layer[i] = static_cast<std::uint16_t>(layer[i] + sign);
  }
}

void LocalMap::spread_soft(Cell c, int sign) const {
  for (const auto& [dx, dy] : soft_disc_) {
    const Cell n{c.x + dx, c.y + dy};
    bool made = false;
    SoftTile& t = soft_tiles_.get(key(n.x >> kTileBits, n.y >> kTileBits), made);
    std::uint16_t& count = t.soft[index_in_tile(n, kTileBits)];
    assert(sign > 0 || count > 0);
    count = static_cast<std::uint16_t>(count + sign);
  }
}

void LocalMap::make_tiles_within_reach(Cell c) {
  const auto reach = static_cast<std::int32_t>(row_reach_.size() / 2);
  auto tile_row = [&](std::size_t k) { return (c.y + static_cast<std::int32_t>(k) - reach) >> kTileBits; };
  // The rows that fall in one row of tiles reach, together, the widest of
  // them: each tile is visited once, not once a row.
  for (std::size_t k = 0; k < row_reach_.size();) {
    const std::int32_t ty = tile_row(k);
    std::int32_t half = -1;
    for (; k < row_reach_.size() && tile_row(k) == ty; ++k) half = std::max(half, row_reach_[k]);
    if (half < 0) continue;
    for (std::int32_t tx = (c.x - half) >> kTileBits; tx <= (c.x + half) >> kTileBits; ++tx) {
      tile_for({tx << kTileBits, ty << kTileBits});
    }
  }
}

void LocalMap::bring_soft_up_to_date() const {
  for (const Cell c : pending_) {
    // A pending cell had its evidence changed, so its tile exists.
    Tile* t = tiles_.find(key(c.x >> kTileBits, c.y >> kTileBits));
    assert(t);
    const int i = index_in_tile(c, kTileBits);
    std::uint8_t& state = t->soft_state[i];
    const bool now = t->evidence[i] >= kOccupied;
    if (now != ((state & kSoftCounted) != 0)) spread_soft(c, now ? 1 : -1);
    state = now ? kSoftCounted : 0;
  }
  pending_.clear();
}

void LocalMap::add_evidence(Cell c, int delta) {
  Tile* t = delta > 0 ? &tile_for(c) : const_cast<Tile*>(tile(c));
  if (!t) return;  // a beam through unknown space: it stays unknown, i.e. free
  const int i = index_in_tile(c, kTileBits);
  std::int8_t& e = t->evidence[i];
  if (e == kBlocked) return;
  const bool was = e >= kOccupied;
  e = static_cast<std::int8_t>(std::clamp(e + delta, kMinEvidence, kMaxEvidence));
  const bool now = e >= kOccupied;
  if (was == now) return;
  spread_near(c, now ? 1 : -1);
  // The soft ring follows when a query needs it; the box it will reach
  // counts now.
  if (!(t->soft_state[i] & kSoftPending)) {
    t->soft_state[i] |= kSoftPending;
    pending_.push_back(c);
  }
  if (now) {
    ++occupied_count_;
    make_tiles_within_reach(c);
  } else {
    --occupied_count_;
  }
}

void LocalMap::mark_blocked(Vec2 p) {
  const Cell c = cell_of(p);
  // Occupied as by any hit (its costs spread, counted once), then pinned.
  add_evidence(c, kMaxEvidence - kMinEvidence);
  tile_for(c).evidence[index_in_tile(c, kTileBits)] = kBlocked;
}

void LocalMap::integrate(const geometry::Pose2& pose, std::span<const RangeObservation> ranges,
                         std::span<const geometry::Circle> teammates) {
  for (const RangeObservation& r : ranges) {
    if (!std::isfinite(r.range_m) || r.range_m < 0.0) continue;
    const Vec2 origin = pose.position + rotate(r.mount, pose.theta);
    const Vec2 axis = geometry::unit(pose.theta + r.bearing_rad);
    const double reach = r.hit ? r.range_m : r.max_range_m;
    const Vec2 end = origin + reach * axis;
    const Cell end_cell = cell_of(end);
    // Nothing is nearer than the reading anywhere in the beam: clear its
    // axis and both edges up to the cell before where it ends. (Where in
    // the beam the echo came from is unknown; its end is marked on the
    // axis and, within edge_hit_range_m, on both edges.)
    const double clear = std::max(0.0, reach - p_.cell_m);
    const double half_fov = 0.5 * std::max(0.0, r.fov_rad);
    // The axis, then the two edges (a beam with an opening).
    const Vec2 rays[3] = {axis, geometry::unit(pose.theta + r.bearing_rad - half_fov),
                          geometry::unit(pose.theta + r.bearing_rad + half_fov)};
    const int ray_count = half_fov > 0.0 ? 3 : 1;
    for (int k = 0; k < ray_count; ++k) {
      walk_cells(origin, origin + clear * rays[k], p_.cell_m, [&](Cell c) {
        if (!(r.hit && c == end_cell)) add_evidence(c, kMiss);
        return true;
      });
    }
    if (!r.hit || r.range_m > p_.max_hit_range_m) continue;
    const bool on_teammate = std::any_of(teammates.begin(), teammates.end(), [&](const geometry::Circle& t) {
      return distance(end, t.center) <= t.radius + 2.0 * p_.cell_m;
    });
    if (on_teammate) continue;
    add_evidence(end_cell, kHit);
    if (r.range_m > p_.edge_hit_range_m) continue;
    for (int k = 1; k < ray_count; ++k) {
      const Cell c = cell_of(origin + r.range_m * rays[k]);
      if (!(c == end_cell)) add_evidence(c, kHit);
    }
  }
}

bool LocalMap::segment_below(Vec2 a, Vec2 b, CellCost worst) const {
  bool below = true;
  walk_cells(a, b, p_.cell_m, [&](Cell c) {
    below = !costs_at_least(c, worst);
    return below;
  });
  return below;
}

std::optional<std::pair<LocalMap::Cell, LocalMap::Cell>> LocalMap::extent() const {
  if (max_tx_ < min_tx_) return std::nullopt;
  return std::pair<Cell, Cell>{{min_tx_ * kTileSide, min_ty_ * kTileSide},
                               {(max_tx_ + 1) * kTileSide - 1, (max_ty_ + 1) * kTileSide - 1}};
}

void LocalMap::clear() {
  tiles_.clear();
  soft_tiles_.clear();
  pending_.clear();
  occupied_count_ = 0;
  min_tx_ = min_ty_ = 0;
  max_tx_ = max_ty_ = -1;
}

std::optional<Vec2> LocalMap::nearest_occupied(Vec2 p, double radius_m) const {
  std::optional<Vec2> best;
  double best_d2 = std::numeric_limits<double>::infinity();
  visit_occupied(p, radius_m, [&](Vec2 q) {
    const double d2 = norm2(q - p);
    if (d2 < best_d2) {
      best_d2 = d2;
      best = q;
    }
  });
  return best;
}

bool hit_within(std::span<const RangeObservation> ranges, double range_m) {
  return std::any_of(ranges.begin(), ranges.end(),
                     [&](const RangeObservation& r) { return r.hit && r.range_m <= range_m; });
}

bool clear_beyond(const LocalMap& map, Vec2 from, Vec2 to, double skip_m, CellCost worst) {
  const double d = distance(from, to);
  const Vec2 start = d > skip_m ? from + (to - from) * (skip_m / d) : to;
  return map.segment_below(start, to, worst);
}

namespace {
// The search's record of the cells of its box, kept in blocks of one map
// tile each, made when the search first reaches them: a box may be a
// million cells, most of which a search toward a goal never touches, and
// filling it all would cost more than searching it.
class SearchCells {
 public:
  struct Node {
    float g = std::numeric_limits<float>::infinity();  // the cheapest way here found so far
    std::int32_t parent = -1;                          // the box index it came from
    std::uint8_t closed = 0;
    CellCost cost = CellCost::free;
  };

  SearchCells(const LocalMap& map, LocalMap::Cell lo, LocalMap::Cell hi)
      : map_(map), bx0_(lo.x >> kBits), by0_(lo.y >> kBits), columns_((hi.x >> kBits) - bx0_ + 1) {
    blocks_of_.assign(static_cast<std::size_t>(columns_) * static_cast<std::size_t>((hi.y >> kBits) - by0_ + 1), -1);
    if (const auto e = map.extent()) extent_ = *e;
  }

  // The cell's node, its cost read from the map with its block.
  Node& at(LocalMap::Cell c) {
    const std::int32_t bx = (c.x >> kBits) - bx0_, by = (c.y >> kBits) - by0_;
    std::int32_t& b =
        blocks_of_[static_cast<std::size_t>(by) * static_cast<std::size_t>(columns_) + static_cast<std::size_t>(bx)];
    if (b < 0) {
      b = static_cast<std::int32_t>(blocks_.size());
      Block& block = blocks_.emplace_back();
      fill_costs(block, (bx + bx0_) << kBits, (by + by0_) << kBits);
    }
    const int mask = (1 << kBits) - 1;
    return blocks_[static_cast<std::size_t>(b)].nodes[((c.y & mask) << kBits) | (c.x & mask)];
  }

 private:
  static constexpr int kBits = 4;
  struct Block {
    Node nodes[1 << (2 * kBits)];
  };

  void fill_costs(Block& block, std::int32_t x0, std::int32_t y0) {
    if (!extent_) return;
    const int side = 1 << kBits;
    for (std::int32_t y = std::max(y0, extent_->first.y); y <= std::min(y0 + side - 1, extent_->second.y); ++y) {
      for (std::int32_t x = std::max(x0, extent_->first.x); x <= std::min(x0 + side - 1, extent_->second.x); ++x) {
        block.nodes[((y - y0) << kBits) | (x - x0)].cost = map_.cost({x, y});
      }
    }
  }

  const LocalMap& map_;
  std::optional<std::pair<LocalMap::Cell, LocalMap::Cell>> extent_;
  std::int32_t bx0_, by0_, columns_;
  std::vector<std::int32_t> blocks_of_;  // each block's place in blocks_ (-1: not made)
  std::deque<Block> blocks_;             // a deque, so nodes stay put as blocks are added
};
}  // namespace

std::optional<std::vector<Vec2>> plan_path(const LocalMap& map, Vec2 from, Vec2 to, double margin_m,
                                           std::size_t max_cells, double window_m) {
  using Cell = LocalMap::Cell;
  const Cell a = map.cell_of(from), b = map.cell_of(to);
  const auto grow = static_cast<std::int32_t>(std::ceil(margin_m / map.cell_m()));
  Cell lo{std::min(a.x, b.x) - grow, std::min(a.y, b.y) - grow};
  Cell hi{std::max(a.x, b.x) + grow, std::max(a.y, b.y) + grow};
  if (const auto e = map.extent()) {
    lo = {std::min(lo.x, e->first.x), std::min(lo.y, e->first.y)};
    hi = {std::max(hi.x, e->second.x), std::max(hi.y, e->second.y)};
  }
  if (std::isfinite(window_m)) {
    const auto reach = static_cast<std::int32_t>(std::ceil(std::max(window_m, map.cell_m()) / map.cell_m()));
    lo = {std::max(lo.x, a.x - reach), std::max(lo.y, a.y - reach)};
    hi = {std::min(hi.x, a.x + reach), std::min(hi.y, a.y + reach)};
  }
  // A goal outside the box is headed for straight from the first cell of
  // the box's rim the search reaches: with the space beyond counted free,
  // the octile distance from there is the rest of the way's cost, so that
  // cell is on the cheapest way.
  const bool goal_inside = b.x >= lo.x && b.x <= hi.x && b.y >= lo.y && b.y <= hi.y;
  const std::int64_t w = std::int64_t{hi.x} - lo.x + 1, h = std::int64_t{hi.y} - lo.y + 1;
  if (w <= 0 || h <= 0 || static_cast<double>(w) * static_cast<double>(h) > static_cast<double>(max_cells)) {
    return std::nullopt;
  }
  const auto n = static_cast<std::size_t>(w * h);
  auto index = [&](Cell c) { return static_cast<std::size_t>((std::int64_t{c.y} - lo.y) * w + (c.x - lo.x)); };
  auto cell_at = [&](std::size_t i) {
    return Cell{static_cast<std::int32_t>(lo.x + static_cast<std::int64_t>(i) % w),
                static_cast<std::int32_t>(lo.y + static_cast<std::int64_t>(i) / w)};
  };
  SearchCells cells(map, lo, hi);
  auto heuristic = [&](Cell c) {
    const double dx = std::abs(c.x - b.x), dy = std::abs(c.y - b.y);
    return static_cast<float>(std::max(dx, dy) + (std::sqrt(2.0) - 1.0) * std::min(dx, dy));
  };
  using Entry = std::pair<float, std::int32_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  const std::size_t ia = index(a), ib = goal_inside ? index(b) : n;
  cells.at(a).g = 0.0f;
  open.push({heuristic(a), static_cast<std::int32_t>(ia)});
  constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  constexpr int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  bool found = false;
  std::size_t exit = ib;  // the cell the path ends in: the goal's, or where it leaves the box
  while (!open.empty()) {
    const auto [f, i] = open.top();
    open.pop();
    const auto ui = static_cast<std::size_t>(i);
    const Cell c = cell_at(ui);
    // Nodes stay where they are as blocks are added.
    SearchCells::Node& here = cells.at(c);
    if (here.closed) continue;
    here.closed = 1;
    const bool on_rim = c.x == lo.x || c.x == hi.x || c.y == lo.y || c.y == hi.y;
    if (ui == ib || (!goal_inside && on_rim && ui != ia)) {
      exit = ui;
      found = true;
      break;
    }
    const bool leaving = here.cost == CellCost::lethal;
    for (int k = 0; k < 8; ++k) {
      const Cell m{c.x + kDx[k], c.y + kDy[k]};
      if (m.x < lo.x || m.x > hi.x || m.y < lo.y || m.y > hi.y) continue;
      SearchCells::Node& next = cells.at(m);
      if (next.closed) continue;
      // Into contact only on the way out of it, and never across a corner
      // both of whose sides are in contact.
      if (next.cost == CellCost::lethal && !leaving) continue;
      if (k >= 4 && !leaving && cells.at({c.x + kDx[k], c.y}).cost == CellCost::lethal &&
          cells.at({c.x, c.y + kDy[k]}).cost == CellCost::lethal) {
        continue;
      }
      const float step = static_cast<float>((k < 4 ? 1.0 : std::sqrt(2.0)) * step_weight(next.cost));
      const float gj = here.g + step;
      if (gj < next.g) {
        next.g = gj;
        next.parent = i;
        open.push({gj + heuristic(m), static_cast<std::int32_t>(index(m))});
      }
    }
  }
  if (!found) return std::nullopt;
  std::vector<Vec2> path;
  for (std::int32_t i = static_cast<std::int32_t>(exit); i >= 0;) {
    const Cell c = cell_at(static_cast<std::size_t>(i));
    path.push_back(map.centre_of(c));
    i = cells.at(c).parent;
  }
  std::reverse(path.begin(), path.end());
  path.front() = from;
  if (goal_inside) {
    path.back() = to;
  } else {
    path.push_back(to);
  }
  return path;
}

}  // namespace formation::control
