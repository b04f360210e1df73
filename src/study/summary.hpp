#pragma once

// The statistics of a sweep by group (every input but the seed), and the
// files that show them: summary.csv, summary.json, summary.md and plots/
// (docs/sweeps.md, "Summary").

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "formation/study/row.hpp"
#include "study/stats.hpp"

namespace formation::study {

/// One group's figures.
struct GroupSummary {
  std::string group;
  std::string world;
  std::string controller;
  std::vector<std::pair<std::string, std::string>> grid;
  std::optional<std::size_t> draw;
  std::vector<std::pair<std::string, std::string>> drawn;
  std::size_t first_index = 0;  ///< groups are listed in the order of their first run
  std::size_t runs = 0;
  std::size_t successes = 0;                 ///< runs where every robot with a goal arrived
  double success_rate = 0.0;                 ///< successes / runs
  Interval success_interval;                 ///< Wilson 95 %
  double arrival_fraction = 0.0;             ///< robots arrived / robots with a goal, over the runs
  std::size_t contacts = 0;                  ///< runs with any obstacle or robot collision
  std::optional<Quartiles> time_to_arrive;   ///< of successful runs [s]
  std::optional<Quartiles> path_ratio;       ///< of successful runs with a shortest path
  std::optional<double> min_clearance_m;     ///< the least over the runs [m]
  std::optional<double> median_clearance_m;  ///< the median of the runs' least [m]
  double wall_time_s = 0.0;                  ///< of all its runs [s]
};

/// The groups of the rows, in the order of their first run.
std::vector<GroupSummary> summarize(const std::vector<Row>& rows);

/// The figures as a CSV table, one line per group.
std::string summary_csv(const std::vector<GroupSummary>& groups, const std::vector<std::string>& grid_keys,
                        const std::vector<std::string>& draw_keys);
/// As JSON: {"name", "runs", "runs_total", "groups": [...]}.
std::string summary_json(const std::vector<GroupSummary>& groups, const std::string& name, std::size_t runs_total);
/// As Markdown: a table per world.
std::string summary_md(const std::vector<GroupSummary>& groups, const std::string& name, std::size_t runs_total);

/// Writes the plots of the rows into dir (created): for every grid key and
/// world, the success rate against the key's values with Wilson error
/// bars, a line per controller (success-WORLD-KEY), or against the
/// controllers without a grid (success-WORLD); box plots of the time to
/// arrive of each group's successful runs (time-WORLD); each as PNG and
/// SVG. Appends the files written; throws io::FileError naming the file
/// that failed.
void write_plots(const std::vector<Row>& rows, const std::vector<GroupSummary>& groups,
                 const std::vector<std::string>& grid_keys, const std::filesystem::path& dir,
                 std::vector<std::string>& written);

}  // namespace formation::study
