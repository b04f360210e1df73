// Input the loader refuses before spending time or memory on it, and the
// text API the fuzzer loads through. The refusals in the form of a file
// are in tests/scenarios/bad/; these are the ones too large to commit.

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "formation/geometry/angle.hpp"
#include "formation/scenario/scenario.hpp"

namespace fs = std::filesystem;
namespace sc = formation::scenario;

namespace {

const fs::path kFile = fs::path(::testing::TempDir()) / "formation_test_input_limits.yaml";

std::vector<sc::Diagnostic> errors_of(const std::string& text) {
  try {
    sc::load_text(text, kFile);
  } catch (const sc::ScenarioError& e) {
    return e.diagnostics();
  }
  ADD_FAILURE() << "loaded without error";
  return {};
}

// A polygon of n vertices around (x0, 0), alternately 10 and 9.9 m out: simple.
std::string polygon_text(std::size_t n, double x0) {
  std::string out = "[";
  for (std::size_t k = 0; k < n; ++k) {
    const double a = formation::geometry::kTwoPi * static_cast<double>(k) / static_cast<double>(n);
    const double r = k % 2 == 0 ? 10.0 : 9.9;
    out += (k == 0 ? "" : ", ") + std::string("[") + std::to_string(x0 + r * std::cos(a)) + ", " +
           std::to_string(r * std::sin(a)) + "]";
  }
  return out + "]";
}

const std::string kOneRobot = "goal: {position: [-50, 5]}\nrobots:\n  - pose: [-50, 0, 0]\n";

TEST(LoadText, ReadsAScenarioFromText) {
  const sc::Scenario s = sc::load_text(kOneRobot + "sim: {dt: 0.05}\n", kFile);
  ASSERT_EQ(s.robots.size(), 1u);
  EXPECT_DOUBLE_EQ(s.sim.dt_s, 0.05);
  EXPECT_EQ(s.file, kFile);
  const auto errs = errors_of(kOneRobot + "sim: {dt: -1}\n");
  ASSERT_EQ(errs.size(), 1u);
  EXPECT_EQ(errs[0].file, kFile.string());
  EXPECT_EQ(errs[0].line, 4);
}

// Stray flow tokens make yaml-cpp's LoadAll return empty documents without
// end (the loader's fuzzer found it): the load ends, refusing the text.
TEST(LoadText, StrayFlowTokensDoNotLoadForever) {
  EXPECT_FALSE(errors_of("# a comment\n, 0]\n").empty());
  EXPECT_FALSE(errors_of("---\n, 0]\n").empty());
  EXPECT_FALSE(errors_of(kOneRobot + "---\nseed: 2\n").empty());
}

// 20,000 vertices are read and checked (the time is printed, not
// asserted); one more than the limit is refused at the polygon.
TEST(InputLimits, PolygonVertices) {
  const auto start = std::chrono::steady_clock::now();
  const sc::Scenario s =
      sc::load_text(kOneRobot + "world:\n  obstacles:\n    - polygon: " + polygon_text(20000, 100.0) + "\n", kFile);
  std::printf("a 20,000-vertex polygon loaded in %.3f s\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  ASSERT_EQ(s.polygons.size(), 1u);
  EXPECT_EQ(s.polygons[0].size(), 20000u);
  const std::size_t over = sc::kLimits.max_polygon_vertices + 1;
  std::string points = "[";
  for (std::size_t k = 0; k < over; ++k) points += k == 0 ? "[0, 0]" : ", [0, 0]";
  const auto errs = errors_of(kOneRobot + "world:\n  obstacles:\n    - polygon: " + points + "]\n");
  ASSERT_EQ(errs.size(), 1u);
  EXPECT_EQ(errs[0].line, 6);
  EXPECT_EQ(errs[0].column, 16);
  EXPECT_NE(errs[0].message.find("a polygon of 100001 vertices; at most 100000"), std::string::npos) << errs[0].message;
}

// A polygon repeated by aliases counts its vertices every time: far more
// than the limit in all is refused, though each one is within it and the
// text is small; the repeats are not checked again.
TEST(InputLimits, PolygonsRepeatedByAliases) {
  const std::size_t n = 10000;
  const std::size_t repeats = sc::kLimits.max_total_vertices / n + 5;
  std::string text = kOneRobot + "world:\n  obstacles:\n    - polygon: &p " + polygon_text(n, 100.0) + "\n";
  for (std::size_t k = 0; k < repeats; ++k) text += "    - polygon: *p\n";
  const auto errs = errors_of(text);
  ASSERT_EQ(errs.size(), 1u);
  EXPECT_NE(errs[0].message.find("at most 4000000 are allowed in all"), std::string::npos) << errs[0].message;
  // Within the limit the repeats are obstacles like any other.
  std::string few = kOneRobot + "world:\n  obstacles:\n    - polygon: &p [[0, 0], [1, 0], [1, 1]]\n";
  for (int k = 0; k < 3; ++k) few += "    - polygon: *p\n";
  EXPECT_EQ(sc::load_text(few, kFile).polygons.size(), 4u);
}

// Deeply nested YAML is refused with a message, not a crash.
TEST(InputLimits, DeepNesting) {
  for (const std::string& deep : {std::string(100000, '[') + std::string(100000, ']'), [] {
                                    std::string t;
                                    for (int k = 0; k < 50000; ++k) t += "{a: ";
                                    return t + "1" + std::string(50000, '}');
                                  }()}) {
    const auto errs = errors_of(kOneRobot + "world: " + deep + "\n");
    ASSERT_EQ(errs.size(), 1u);
    EXPECT_EQ(errs[0].line, 4);
    EXPECT_NE(errs[0].message.find("nests"), std::string::npos) << errs[0].message;
  }
}

// Numbers spelled as YAML's not-a-number and infinities are not finite.
TEST(InputLimits, NanAndInfinitiesAreRefused) {
  for (const char* v : {".nan", ".NaN", ".inf", "-.inf", "+.INF"}) {
    SCOPED_TRACE(v);
    EXPECT_EQ(errors_of(kOneRobot + "sim: {dt: " + v + "}\n").size(), 1u);
    EXPECT_EQ(errors_of("goal: {position: [5, 5]}\nrobots:\n  - pose: [0, " + std::string(v) + ", 0]\n").size(), 1u);
  }
}

}  // namespace
