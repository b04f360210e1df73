#include "formation/study/sweep.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <exception>
#include <fstream>
#include <iterator>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>
#include <utility>

#include "formation/io/atomic_file.hpp"
#include "formation/run/runner.hpp"
#include "study/summary.hpp"

namespace formation::study {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

std::optional<Shard> parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  if (slash == std::string::npos) return std::nullopt;
  auto whole = [](const std::string& s) -> std::optional<std::size_t> {
    if (s.empty() || s.size() > 9 || s.find_first_not_of("0123456789") != std::string::npos) return std::nullopt;
    return static_cast<std::size_t>(std::stoul(s));
  };
  const auto k = whole(text.substr(0, slash));
  const auto n = whole(text.substr(slash + 1));
  if (!k || !n || *k < 1 || *k > *n) return std::nullopt;
  return Shard{*k, *n};
}

namespace {

constexpr int kFormat = 1;
constexpr const char* kMeta = "sweep.json";
constexpr const char* kRows = "runs.jsonl";
constexpr const char* kCsv = "runs.csv";

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// What sweep.json says of the sweep a directory holds.
struct Meta {
  std::string name;
  std::string spec_file;
  std::string spec_hash;
  std::size_t runs_total = 0;  // of the whole sweep, every shard
  std::optional<Shard> shard;
  std::vector<std::string> grid_keys;
  std::vector<std::string> draw_keys;
};

std::string meta_json(const Meta& m) {
  json j = {
      {"format", kFormat},          {"name", m.name},
      {"spec", m.spec_file},        {"spec_hash", m.spec_hash},
      {"runs_total", m.runs_total}, {"shard", m.shard ? json{{"k", m.shard->k}, {"n", m.shard->n}} : json(nullptr)},
      {"grid_keys", m.grid_keys},   {"draw_keys", m.draw_keys}};
  return j.dump(2, ' ', false, json::error_handler_t::replace) + "\n";
}

std::string read_whole(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw io::FileError(fmt::format("cannot read '{}': {}", p.string(), std::strerror(errno)));
  std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (in.bad()) throw io::FileError(fmt::format("cannot read '{}': {}", p.string(), std::strerror(errno)));
  return text;
}

std::optional<Meta> read_meta(const fs::path& dir) {
  std::error_code ec;
  if (!fs::exists(dir / kMeta, ec)) return std::nullopt;
  try {
    const json j = json::parse(read_whole(dir / kMeta));
    if (j.at("format").get<int>() != kFormat) {
      throw SweepError(fmt::format("'{}' is of another format ({}); this formation writes format {}",
                                   (dir / kMeta).string(), j.at("format").get<int>(), kFormat));
    }
    Meta m;
    m.name = j.at("name").get<std::string>();
    m.spec_file = j.at("spec").get<std::string>();
    m.spec_hash = j.at("spec_hash").get<std::string>();
    m.runs_total = j.at("runs_total").get<std::size_t>();
    if (!j.at("shard").is_null())
      m.shard = Shard{j["shard"].at("k").get<std::size_t>(), j["shard"].at("n").get<std::size_t>()};
    m.grid_keys = j.at("grid_keys").get<std::vector<std::string>>();
    m.draw_keys = j.at("draw_keys").get<std::vector<std::string>>();
    return m;
  } catch (const json::exception& e) {
    throw SweepError(fmt::format("'{}' is not a sweep's: {}", (dir / kMeta).string(), e.what()));
  }
}

std::string shard_text(const std::optional<Shard>& s) {
  return s ? fmt::format("shard {}/{}", s->k, s->n) : std::string("no shard");
}

// The rows of runs.jsonl that are whole: a line torn by a kill (no
// newline at its end, or not a row) is left out.
std::vector<Row> read_rows(const fs::path& dir, std::size_t* torn = nullptr) {
  std::vector<Row> rows;
  std::error_code ec;
  if (!fs::exists(dir / kRows, ec)) return rows;  // a sweep with no run finished yet
  const std::string text = read_whole(dir / kRows);
  std::size_t bad = 0;
  std::size_t at = 0;
  while (at < text.size()) {
    const std::size_t end = text.find('\n', at);
    if (end == std::string::npos) {
      ++bad;  // the last line, cut before its newline
      break;
    }
    if (auto row = parse_json_line(std::string_view(text).substr(at, end - at))) {
      rows.push_back(std::move(*row));
    } else if (end > at) {
      ++bad;
    }
    at = end + 1;
  }
  if (torn) *torn = bad;
  return rows;
}

// Every finished run's row, sorted, in runs.jsonl and runs.csv (replacing
// what was appended), then the summary and the plots.
void write_results(const fs::path& dir, const Meta& meta, std::vector<Row>& rows, std::size_t runs_total,
                   std::vector<std::string>& written) {
  std::sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) { return a.index < b.index; });
  std::string jsonl;
  std::string csv = csv_header(meta.grid_keys, meta.draw_keys);
  for (const Row& r : rows) {
    jsonl += to_json_line(r) + "\n";
    csv += csv_line(r, meta.grid_keys, meta.draw_keys);
  }
  io::write_file_atomically(dir / kRows, jsonl);
  io::write_file_atomically(dir / kCsv, csv);
  written.push_back((dir / kRows).string());
  written.push_back((dir / kCsv).string());
  const auto groups = summarize(rows);
  io::write_file_atomically(dir / "summary.csv", summary_csv(groups, meta.grid_keys, meta.draw_keys));
  io::write_file_atomically(dir / "summary.json", summary_json(groups, meta.name, runs_total));
  io::write_file_atomically(dir / "summary.md", summary_md(groups, meta.name, runs_total));
  for (const char* f : {"summary.csv", "summary.json", "summary.md"}) written.push_back((dir / f).string());
  write_plots(rows, groups, meta.grid_keys, dir / "plots", written);
}

// One sweep at a time in a directory: an advisory lock, released when the
// process ends however it ends.
class DirLock {
 public:
  explicit DirLock(const fs::path& dir) {
    const fs::path p = dir / ".sweep.lock";
    fd_ = ::open(p.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw io::FileError(fmt::format("cannot open '{}': {}", p.string(), std::strerror(errno)));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd_);
      throw SweepError(fmt::format("another sweep is writing into '{}'", dir.string()));
    }
  }
  ~DirLock() { ::close(fd_); }
  DirLock(const DirLock&) = delete;
  DirLock& operator=(const DirLock&) = delete;

 private:
  int fd_ = -1;
};

// runs.jsonl and runs.csv opened for appending: each row goes to the
// system in one write, so a kill leaves at most the last line torn, and
// sync() puts them on the disk.
class Appender {
 public:
  explicit Appender(const fs::path& path) : path_(path) {
    fd_ = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw io::FileError(fmt::format("cannot open '{}': {}", path.string(), std::strerror(errno)));
  }
  ~Appender() {
    if (fd_ >= 0) ::close(fd_);
  }
  Appender(const Appender&) = delete;
  Appender& operator=(const Appender&) = delete;

  void write(std::string_view bytes) {
    while (!bytes.empty()) {
      const ssize_t n = ::write(fd_, bytes.data(), bytes.size());
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) throw io::FileError(fmt::format("cannot write '{}': {}", path_.string(), std::strerror(errno)));
      bytes.remove_prefix(static_cast<std::size_t>(n));
    }
  }
  void sync() {
    if (::fdatasync(fd_) != 0) {
      throw io::FileError(fmt::format("cannot write '{}': {}", path_.string(), std::strerror(errno)));
    }
  }

 private:
  fs::path path_;
  int fd_ = -1;
};

// One run, from its scenario to its row; nullopt when abandoned for `stop`.
std::optional<Row> run_one(const SweepSpec& spec, const RunPlan& plan, const std::atomic<bool>& stop) {
  const auto start = Clock::now();
  LoadedRun loaded = load_run(spec, plan);
  scenario::Scenario& scn = loaded.scenario;
  scn.sim.threads = 1;  // the sweep's parallelism is across runs
  const auto sim = scenario::make_simulation(scn);
  // No directory: a row is all a sweep keeps of a run.
  run::RunSettings settings;
  settings.stop_requested = [&stop] { return stop.load(std::memory_order_relaxed); };
  run::Runner runner(scn, std::move(settings));
  if (runner.run(*sim).end == run::RunEnd::interrupted) return std::nullopt;
  Outcome o = measure(scn, *sim);
  o.wall_time_s = seconds_since(start);
  return make_row(spec, plan, loaded, std::move(o));
}

Meta meta_of(const SweepSpec& spec, const std::string& hash, std::size_t total, const std::optional<Shard>& shard) {
  Meta m;
  m.name = spec.name;
  m.spec_file = spec.file.string();
  m.spec_hash = hash;
  m.runs_total = total;
  m.shard = shard && shard->n > 1 ? shard : std::nullopt;
  for (const GridAxis& a : spec.grid) m.grid_keys.push_back(a.key);
  for (const DrawKey& k : spec.draws.keys) m.draw_keys.push_back(k.key);
  return m;
}

// A directory a sweep may write into: absent, empty, or one holding a sweep.
void prepare_dir(const fs::path& dir) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) {
    throw SweepError(fmt::format("--out '{}' is not a directory", dir.string()));
  }
  fs::create_directories(dir, ec);
  if (ec) throw io::FileError(fmt::format("cannot create '{}': {}", dir.string(), ec.message()));
  if (fs::exists(dir / kMeta, ec)) return;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (entry.path().filename() != ".sweep.lock") {
      throw SweepError(
          fmt::format("'{}' holds files but no {}: not a sweep's directory (use an empty one)", dir.string(), kMeta));
    }
  }
}

}  // namespace

SweepResult run_sweep(const SweepSpec& spec, const SweepOptions& opt) {
  const auto start = Clock::now();
  const std::vector<RunPlan> runs = expand(spec);
  const std::string hash = spec_hash(spec, runs);
  const Meta meta = meta_of(spec, hash, runs.size(), opt.shard);
  check_runs(spec, runs);
  prepare_dir(opt.out);
  const DirLock lock(opt.out);
  if (const auto old = read_meta(opt.out)) {
    if (old->spec_hash != hash) {
      throw SweepError(
          fmt::format("'{}' holds a sweep of another spec ({}, hash {}; this one's is {}): resume only "
                      "with the same spec, or use another --out",
                      opt.out.string(), old->spec_file, old->spec_hash, hash));
    }
    if (shard_text(old->shard) != shard_text(meta.shard)) {
      throw SweepError(fmt::format("'{}' holds {} of this sweep, not {}", opt.out.string(), shard_text(old->shard),
                                   shard_text(meta.shard)));
    }
  } else {
    io::write_file_atomically(opt.out / "spec.yaml", spec.text);
    io::write_file_atomically(opt.out / kMeta, meta_json(meta));
  }

  // The shard's runs, and those already finished.
  std::vector<const RunPlan*> mine;
  for (const RunPlan& r : runs) {
    if (!meta.shard || r.index % meta.shard->n == meta.shard->k - 1) mine.push_back(&r);
  }
  std::vector<Row> rows;
  std::set<std::size_t> done;
  for (Row& r : read_rows(opt.out)) {
    // A row of this spec (the hash says so) at its place, once.
    if (r.index < runs.size() && runs[r.index].key == r.key && done.insert(r.index).second)
      rows.push_back(std::move(r));
  }
  SweepResult result;
  result.total = mine.size();
  result.resumed = rows.size();
  for (const Row& r : rows) result.successes += r.outcome.success() ? 1 : 0;
  std::vector<const RunPlan*> todo;
  for (const RunPlan* r : mine) {
    if (!done.count(r->index)) todo.push_back(r);
  }
  // The files as they should be (no torn line) before anything is appended.
  {
    std::string jsonl;
    std::string csv = csv_header(meta.grid_keys, meta.draw_keys);
    for (const Row& r : rows) {
      jsonl += to_json_line(r) + "\n";
      csv += csv_line(r, meta.grid_keys, meta.draw_keys);
    }
    io::write_file_atomically(opt.out / kRows, jsonl);
    io::write_file_atomically(opt.out / kCsv, csv);
  }

  std::atomic<bool> never{false};
  const std::atomic<bool>& stop = opt.stop ? *opt.stop : never;
  std::atomic<bool> abort{false};
  std::atomic<std::size_t> next{0};
  std::mutex mutex;
  std::condition_variable wake;
  std::deque<Row> ready;
  std::exception_ptr error;
  const std::size_t jobs = std::max<std::size_t>(1, std::min(opt.jobs, todo.size()));
  std::size_t running = todo.empty() ? 0 : jobs;
  std::atomic<bool> halt{false};  // stop or abort, for the runs to poll as one flag
  auto worker = [&] {
    while (!stop.load() && !abort.load()) {
      const std::size_t i = next.fetch_add(1);
      if (i >= todo.size()) break;
      try {
        std::optional<Row> row = run_one(spec, *todo[i], halt);
        if (!row) break;
        const std::lock_guard l(mutex);
        ready.push_back(std::move(*row));
      } catch (...) {
        const std::lock_guard l(mutex);
        if (!error) error = std::current_exception();
        abort = true;
        halt = true;
      }
      wake.notify_one();
    }
    {
      const std::lock_guard l(mutex);
      --running;
    }
    wake.notify_one();
  };
  std::vector<std::thread> threads;
  {
    Appender jsonl(opt.out / kRows);
    Appender csv(opt.out / kCsv);
    for (std::size_t t = 0; t < (todo.empty() ? 0 : jobs); ++t) threads.emplace_back(worker);
    SweepProgress progress{rows.size(), mine.size(), result.successes, result.resumed};
    try {
      for (;;) {
        std::deque<Row> batch;
        bool finished = false;
        {
          std::unique_lock l(mutex);
          wake.wait_for(l, std::chrono::milliseconds(250), [&] { return !ready.empty() || running == 0; });
          batch.swap(ready);
          finished = running == 0 && batch.empty();
        }
        if (stop.load()) halt = true;
        // Appended as they come, then put on the disk together: one sync
        // for all the rows that ended meanwhile.
        for (const Row& r : batch) {
          jsonl.write(to_json_line(r) + "\n");
          csv.write(csv_line(r, meta.grid_keys, meta.draw_keys));
        }
        if (!batch.empty()) {
          jsonl.sync();
          csv.sync();
        }
        for (Row& r : batch) {
          ++progress.done;
          ++result.ran;
          result.run_time_s += r.outcome.wall_time_s;
          if (r.outcome.success()) {
            ++progress.successes;
            ++result.successes;
          }
          rows.push_back(std::move(r));
        }
        if (opt.progress) opt.progress(progress);
        if (finished) break;
      }
    } catch (...) {
      // A row that cannot be written ends the sweep; the workers first.
      abort = true;
      halt = true;
      for (std::thread& t : threads) t.join();
      throw;
    }
    for (std::thread& t : threads) t.join();
  }
  result.interrupted = stop.load() && result.resumed + result.ran < result.total;
  write_results(opt.out, meta, rows, mine.size(), result.written);
  result.wall_time_s = seconds_since(start);
  if (error) std::rethrow_exception(error);
  return result;
}

SweepResult merge_sweeps(const std::vector<fs::path>& dirs, const fs::path& out) {
  const auto start = Clock::now();
  if (dirs.empty()) throw SweepError("merge: no directories to merge");
  std::optional<Meta> meta;
  fs::path first;
  std::map<std::string, fs::path> owner;  // run key -> the directory holding it
  std::vector<Row> rows;
  for (const fs::path& dir : dirs) {
    const auto m = read_meta(dir);
    if (!m) throw SweepError(fmt::format("merge: '{}' holds no sweep ({} is missing)", dir.string(), kMeta));
    if (!meta) {
      meta = m;
      first = dir;
    } else if (m->spec_hash != meta->spec_hash || m->runs_total != meta->runs_total) {
      throw SweepError(fmt::format("merge: '{}' and '{}' hold sweeps of different specs ({}, hash {}; {}, hash {})",
                                   first.string(), dir.string(), meta->spec_file, meta->spec_hash, m->spec_file,
                                   m->spec_hash));
    }
    std::size_t torn = 0;
    for (Row& r : read_rows(dir, &torn)) {
      if (r.index >= meta->runs_total) {
        throw SweepError(
            fmt::format("merge: '{}' has run {}, beyond the sweep's {} runs", dir.string(), r.index, meta->runs_total));
      }
      const auto [it, fresh] = owner.try_emplace(r.key, dir);
      if (!fresh) {
        throw SweepError(fmt::format("merge: run {} (key {}) is in both '{}' and '{}': overlapping shards", r.index,
                                     r.key, it->second.string(), dir.string()));
      }
      rows.push_back(std::move(r));
    }
  }
  std::vector<bool> present(meta->runs_total, false);
  for (const Row& r : rows) present[r.index] = true;
  std::vector<std::size_t> missing;
  for (std::size_t i = 0; i < present.size(); ++i) {
    if (!present[i]) missing.push_back(i);
  }
  if (!missing.empty()) {
    std::string list;
    for (std::size_t k = 0; k < missing.size() && k < 10; ++k) list += (k ? ", " : "") + std::to_string(missing[k]);
    if (missing.size() > 10) list += ", ...";
    throw SweepError(
        fmt::format("merge: {} of the sweep's {} runs are in none of the directories (runs {}): a "
                    "shard is missing or unfinished",
                    missing.size(), meta->runs_total, list));
  }
  prepare_dir(out);
  const DirLock lock(out);
  if (const auto old = read_meta(out); old && old->spec_hash != meta->spec_hash) {
    throw SweepError(fmt::format("merge: '{}' holds a sweep of another spec", out.string()));
  }
  Meta merged = *meta;
  merged.shard.reset();
  io::write_file_atomically(out / "spec.yaml", read_whole(first / "spec.yaml"));
  io::write_file_atomically(out / kMeta, meta_json(merged));
  SweepResult result;
  result.total = merged.runs_total;
  result.resumed = rows.size();
  for (const Row& r : rows) result.successes += r.outcome.success() ? 1 : 0;
  write_results(out, merged, rows, merged.runs_total, result.written);
  result.wall_time_s = seconds_since(start);
  return result;
}

}  // namespace formation::study
