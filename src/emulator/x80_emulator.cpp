#include "formation/emulator/x80_emulator.hpp"

#include <poll.h>

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>

#include "emulator/faulty_channel.hpp"
#include "emulator/x80_board.hpp"

namespace formation::emulator {

using geometry::Circle;

struct Emulator::Robot {
  Robot(const EmulatorConfig& config, std::size_t i)
      : spec(config.robots[i]),
        socket(config.host, config.port == 0 ? std::uint16_t{0} : static_cast<std::uint16_t>(config.port + i)),
        board(config.world, spec.start, config.board),
        inbound(config.faults, 2 * i),
        outbound(config.faults, 2 * i + 1) {}
  EmulatedRobot spec;
  UdpServer socket;
  X80Board board;
  x80::StreamDecoder decoder;
  FaultyChannel inbound;
  FaultyChannel outbound;
  std::optional<UdpPeer> host;  // the one it answers
  double host_heard = 0.0;
  std::uint64_t foreign = 0;
};

namespace {

// Whether a datagram holds a whole frame for the board: what it takes to
// become the host a robot answers.
bool has_board_frame(const std::vector<std::uint8_t>& datagram) {
  x80::StreamDecoder probe;
  probe.push(datagram, true);
  while (auto f = probe.next())
    if (f->device == static_cast<std::uint8_t>(x80::Device::pms5005)) return true;
  return false;
}

}  // namespace

Emulator::Emulator(EmulatorConfig config) : config_(std::move(config)) {
  if (!config_.world) throw AddressError("the emulator needs a world");
  if (config_.robots.empty()) throw AddressError("the emulator needs at least one robot");
  if (config_.port != 0 && config_.port + config_.robots.size() - 1 > 65535)
    throw AddressError("ports " + std::to_string(config_.port) + " and on do not fit " +
                       std::to_string(config_.robots.size()) + " robots");
  for (std::size_t i = 0; i < config_.robots.size(); ++i) {
    if (config_.port != 0 && config_.port + i > 65535)
      throw AddressError("no port after " + std::to_string(config_.port) + " for robot " + config_.robots[i].name);
    robots_.push_back(std::make_unique<Robot>(config_, i));
    // Any free port for the first robot, the ones after it for the rest.
    if (i == 0 && config_.port == 0) config_.port = robots_[0]->socket.port();
  }
  started_ = clock();
}

Emulator::~Emulator() = default;

std::uint16_t Emulator::port(std::size_t i) const { return robots_[i]->socket.port(); }

const std::string& Emulator::name(std::size_t i) const { return robots_[i]->spec.name; }

double Emulator::clock() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count() - started_;
}

Emulator::Snapshot Emulator::snapshot(std::size_t i) const {
  const std::lock_guard lock(mutex_);
  const Robot& r = *robots_[i];
  return {r.board.pose(), r.board.wheels(), r.board.stats(), r.decoder.stats(), r.foreign};
}

void Emulator::poll_once(double now) {
  const std::lock_guard lock(mutex_);
  const bool faulty = config_.faults.any();
  std::vector<x80::Frame> out;
  auto deliver = [&](Robot& r, const std::vector<std::uint8_t>& datagram) {
    r.decoder.push(datagram, true);
    while (auto frame = r.decoder.next()) r.board.receive(*frame, now, out);
  };
  std::vector<Circle> footprints;
  for (const auto& r : robots_) footprints.push_back({r->board.pose().position, r->board.radius()});
  std::vector<Circle> others;
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    Robot& r = *robots_[i];
    out.clear();
    // A bounded number a round, so a flood on one port cannot starve the
    // others (nor the physics).
    for (int k = 0; k < 256; ++k) {
      auto d = r.socket.receive();
      if (!d) break;
      const bool from_host = r.host && d->from == *r.host;
      if (!from_host) {
        const bool host_alive = r.host && now - r.host_heard <= config_.peer_timeout_s;
        if (host_alive || !has_board_frame(d->bytes)) {
          ++r.foreign;
          continue;
        }
        r.host = d->from;  // a new host: nothing of the old one's half frames
        r.decoder.reset();
      }
      r.host_heard = now;
      if (faulty) {
        r.inbound.offer(std::move(d->bytes), now);
      } else {
        deliver(r, d->bytes);
      }
    }
    while (auto d = r.inbound.due(now)) deliver(r, *d);
    others.clear();
    for (std::size_t j = 0; j < footprints.size(); ++j)
      if (j != i) others.push_back(footprints[j]);
    r.board.advance(now, out, others);
    // One frame a datagram, as the board's WiFi module sends them.
    for (const x80::Frame& f : out) {
      std::vector<std::uint8_t> bytes = x80::encode_frame(f);
      if (faulty) {
        r.outbound.offer(std::move(bytes), now);
      } else if (r.host) {
        r.socket.send(*r.host, bytes);
      }
    }
    while (auto d = r.outbound.due(now))
      if (r.host) r.socket.send(*r.host, *d);
  }
}

void Emulator::serve(const std::atomic<bool>& stop, double report_every_s, const std::function<void()>& report) {
  std::vector<pollfd> fds;
  for (const auto& r : robots_) fds.push_back({r->socket.fd(), POLLIN, 0});
  const bool reporting = report_every_s > 0.0 && report;
  double next_report = clock() + report_every_s;
  while (!stop.load()) {
    // Wake for datagrams, and every 2 ms anyway for the physics and the streams.
    ::poll(fds.data(), fds.size(), 2);
    const double now = clock();
    poll_once(now);
    if (reporting && now >= next_report) {
      report();
      next_report = now + report_every_s;
    }
  }
}

}  // namespace formation::emulator
