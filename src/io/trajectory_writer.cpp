#include "formation/io/trajectory_writer.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <iterator>

namespace formation::io {

TrajectoryWriter::TrajectoryWriter(const std::string& path, int record_every)
    : path_(path), record_every_(record_every < 1 ? 1 : record_every) {
  file_ = std::fopen(path.c_str(), "wb");
  if (!file_) {
    error_ = fmt::format("cannot write '{}': {}", path, std::strerror(errno));
    return;
  }
  buffer_.reserve(1 << 16);
  buffer_ += "t,robot,x,y,theta,v,omega\n";
}

TrajectoryWriter::~TrajectoryWriter() {
  if (file_) {
    flush();
    std::fclose(file_);
  }
}

void TrajectoryWriter::after_step(const sim::Simulation& sim) {
  const std::int64_t started = sim.tick() - 1;
  if (started % record_every_ != 0) return;
  write_rows(sim, static_cast<double>(started) * sim.config().dt_s, false);
}

void TrajectoryWriter::finish(const sim::Simulation& sim) {
  write_rows(sim, sim.time(), true);
  if (file_) {
    flush();
    if (std::fclose(file_) != 0 && error_.empty()) error_ = fmt::format("cannot write '{}'", path_);
    file_ = nullptr;
  }
}

void TrajectoryWriter::write_rows(const sim::Simulation& sim, double t, bool final_rows) {
  if (!file_) return;
  const auto poses = final_rows ? sim.poses() : sim.previous_poses();
  const auto twists = sim.executed();
  for (std::size_t id = 0; id < poses.size(); ++id) {
    const double v = final_rows ? 0.0 : twists[id].v;
    const double w = final_rows ? 0.0 : twists[id].omega;
    // 17 significant digits round-trip doubles exactly; t is tick * dt.
    fmt::format_to(std::back_inserter(buffer_), "{:.10g},{},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}\n", t, id,
                   poses[id].position.x, poses[id].position.y, poses[id].theta, v, w);
  }
  if (buffer_.size() > (1 << 16)) flush();
}

void TrajectoryWriter::flush() {
  if (!file_ || buffer_.empty()) return;
  if (std::fwrite(buffer_.data(), 1, buffer_.size(), file_) != buffer_.size() && error_.empty()) {
    error_ = fmt::format("cannot write '{}': {}", path_, std::strerror(errno));
  }
  buffer_.clear();
}

}  // namespace formation::io
