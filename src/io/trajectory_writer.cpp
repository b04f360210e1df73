#include "io/trajectory_writer.hpp"

#include <fmt/format.h>

#include <iterator>

#include "io/run_id.hpp"

namespace formation::io {

namespace fs = std::filesystem;

namespace {
constexpr std::size_t kBlockBytes = 1 << 16;
}  // namespace

fs::path partial_path(const fs::path& path) { return fs::path(path.string() + ".partial"); }

TrajectoryWriter::TrajectoryWriter(const fs::path& path, const TrajectoryOptions& opt)
    : file_(path, opt.partial.empty() ? partial_path(path) : opt.partial),
      record_every_(opt.record_every < 1 ? 1 : opt.record_every),
      flush_every_(opt.flush_every),
      last_flush_(std::chrono::steady_clock::now()) {
  buffer_.reserve(kBlockBytes + 4096);
  buffer_ += "t,robot,x,y,theta,v,omega\n";
}

void TrajectoryWriter::after_step(const sim::Simulation& sim) {
  const std::int64_t started = sim.tick() - 1;
  if (started % record_every_ != 0) return;
  write_rows(sim, static_cast<double>(started) * sim.config().dt_s, false);
  // Checked only when rows were added: one clock read per recorded step,
  // far less than the step itself costs.
  if (buffer_.size() > kBlockBytes || std::chrono::steady_clock::now() - last_flush_ >= flush_every_) flush();
}

void TrajectoryWriter::finish(const sim::Simulation& sim) {
  write_rows(sim, sim.time(), true);
  flush();
  file_.commit();
}

void TrajectoryWriter::write_rows(const sim::Simulation& sim, double t, bool final_rows) {
  const auto poses = final_rows ? sim.poses() : sim.previous_poses();
  const auto twists = sim.executed();
  for (std::size_t id = 0; id < poses.size(); ++id) {
    const double v = final_rows ? 0.0 : twists[id].v;
    const double w = final_rows ? 0.0 : twists[id].omega;
    // 17 significant digits round-trip doubles exactly; t is tick * dt.
    fmt::format_to(std::back_inserter(buffer_), "{:.10g},{},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}\n", t, id,
                   poses[id].position.x, poses[id].position.y, poses[id].theta, v, w);
  }
}

void TrajectoryWriter::flush() {
  last_flush_ = std::chrono::steady_clock::now();
  if (buffer_.empty()) return;
  // The buffer ends at a row's end: one write puts whole rows in the file.
  file_.write(buffer_);
  bytes_ += buffer_.size();
  crc_ = io::crc32(buffer_, crc_);
  buffer_.clear();
}

}  // namespace formation::io
