#include "sweep_command.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>

#include "common.h"
#include "fulcrum/engine/inputs.h"
#include "fulcrum/io/log.h"
#include "fulcrum/scenario/sweep.h"

namespace fulcrum::cli {

namespace {

namespace fs = std::filesystem;

// The progress on stderr: a bar with the rate and the time left on a
// terminal, a plain line every 30 s otherwise.
class SweepProgress {
 public:
  SweepProgress(std::size_t total, std::size_t done, bool quiet)
      : total_(total), start_done_(done), tty_(!quiet && ::isatty(2)), plain_(!quiet && !tty_),
        t0_(std::chrono::steady_clock::now()), last_(t0_) {}
  void update(std::size_t done) {
    if (!tty_ && !plain_) return;
    const auto now = std::chrono::steady_clock::now();
    const double since = std::chrono::duration<double>(now - last_).count();
    if (done < total_ && since < (tty_ ? 0.2 : 30.0)) return;
    last_ = now;
    const double wall = std::chrono::duration<double>(now - t0_).count();
    const double rate = wall > 0 ? static_cast<double>(done - start_done_) / wall : 0.0;
    const double left = rate > 0 ? static_cast<double>(total_ - done) / rate : 0.0;
    char buf[160];
    if (tty_) {
      const int width = 30;
      const int fill = total_ ? static_cast<int>(width * done / total_) : width;
      std::string bar(static_cast<std::size_t>(fill), '#');
      bar.resize(width, '.');
      std::snprintf(buf, sizeof buf, "\r[%s] %zu/%zu variants  %.2f/s  %s %.0f s ", bar.c_str(), done, total_, rate,
                    done < total_ ? "left" : "took", done < total_ ? left : wall);
      std::cerr << buf << (done == total_ ? "\n" : "") << std::flush;
    } else {
      std::snprintf(buf, sizeof buf, "sweep: %zu/%zu variants, %.2f/s, %.0f s left\n", done, total_, rate, left);
      std::cerr << buf << std::flush;
    }
  }

 private:
  std::size_t total_, start_done_;
  bool tty_, plain_;
  std::chrono::steady_clock::time_point t0_, last_;
};

// The rows already complete in a partial results file: the lines after the
// header that end in '\n', whose index is their position. Returns their count
// and the byte length they (and the header) take; a trailing partial line is
// not counted (the caller truncates it).
std::size_t completeRows(const std::string& path, const std::string& text, const std::string& header,
                         std::size_t& keep_bytes) {
  if (text.compare(0, header.size(), header) != 0)
    throw InputError(path + ": its header is not this sweep's (another sweep file?); remove it or run without --resume");
  std::size_t pos = header.size(), rows = 0;
  for (;;) {
    const std::size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) break;
    const std::string line = text.substr(pos, nl - pos);
    const std::string want = std::to_string(rows) + ",";
    if (line.compare(0, want.size(), want) != 0)
      throw InputError(path + ": row " + std::to_string(rows + 1) + " is not variant " + std::to_string(rows) +
                       "; remove the file or run without --resume");
    ++rows;
    pos = nl + 1;
  }
  keep_bytes = pos;
  return rows;
}

void writeAll(int fd, const std::string& s, const std::string& path) {
  std::size_t off = 0;
  while (off < s.size()) {
    const ssize_t w = ::write(fd, s.data() + off, s.size() - off);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) throw InputError(path + ": cannot write: " + std::strerror(errno));
    off += static_cast<std::size_t>(w);
  }
}

}  // namespace

SweepCommand::SweepCommand(CLI::App& app) {
  cmd_ = app.add_subcommand("sweep", "Run every variant of a sweep file (docs/sweeps.md) on a thread pool; "
                                     "write DIR/results.csv.");
  cmd_->add_option("sweep", sweep_, "Sweep file (YAML)")->required();
  cmd_->add_option("-o,--out", out_, "Output folder (results.csv, logs/)")->required();
  cmd_->add_option("-j,--jobs", jobs_, "Threads (default 0: all cores; at most " + std::to_string(kMaxThreads) + ")")
      ->check(CLI::Range(0L, kMaxThreads));
  cmd_->add_flag("--resume", resume_, "Continue an interrupted sweep (DIR/results.csv.partial): skip the rows it has");
  cmd_->add_flag("--logs", logs_, "Write each variant's log to DIR/logs/variant_NNNNNN.flog (fulcrum replay)");
  cmd_->add_flag("--yes", yes_, "Run even when the sweep has more variants than its max_variants");
  cmd_->add_flag("-q,--quiet", quiet_, "No progress and no summary line");
}

int SweepCommand::run() const {
  try {
    scenario::SweepSpec sp = scenario::loadSweep(sweep_);
    scenario::checkVariantCount(sp, yes_);
    // The model files read once: the rows come from the bytes results.inputs hashes.
    sp.files = std::make_shared<const scenario::InputFiles>(scenario::sweepInputFiles(sp));
    std::error_code ec;
    fs::create_directories(out_, ec);
    if (ec || !fs::is_directory(out_, ec))
      throw InputError(out_ + ": cannot create the output folder" + (ec ? ": " + ec.message() : std::string()));
    const std::string final_path = (fs::path(out_) / "results.csv").string();
    const std::string part_path = final_path + ".partial";
    const std::string log_dir = logs_ ? (fs::path(out_) / "logs").string() : std::string();
    if (logs_) {
      fs::create_directories(log_dir, ec);
      if (ec) throw InputError(log_dir + ": cannot create the log folder: " + ec.message());
    }
    const std::string header = scenario::csvHeader(sp);
    // What every row depends on (the sweep text, the base scenario, the model
    // bytes), beside the results: --resume refuses rows of other inputs.
    const std::string inputs_path = (fs::path(out_) / "results.inputs").string();
    const std::string inputs = scenario::sweepInputsRecord(sp);
    auto checkInputs = [&](const std::string& results) {
      std::ifstream in(inputs_path, std::ios::binary);
      const std::string have((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      if (!in && have.empty())
        throw InputError(results + ": no " + inputs_path + " beside it (the hash of the inputs its rows came from); remove "
                         "the results or run without --resume");
      if (have != inputs)
        throw InputError(results + ": its rows come from other inputs (" + oneLine(have) + ", this sweep has " +
                         oneLine(inputs) + "): the sweep file, the base scenario or its model changed; remove it or run "
                         "without --resume");
    };

    // Where to start: 0, or after the complete rows of the partial file.
    std::size_t start = 0, keep = 0;
    if (resume_ && fs::exists(part_path)) {
      checkInputs(part_path);
      std::ifstream in(part_path, std::ios::binary);
      const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      if (text.size() < header.size() && header.compare(0, text.size(), text) == 0) {
        keep = 0;  // killed while writing the header
      } else {
        start = completeRows(part_path, text, header, keep);
      }
      if (start > sp.count) throw InputError(part_path + ": has more rows than the sweep has variants");
    } else if (resume_ && fs::exists(final_path)) {
      checkInputs(final_path);
      std::ifstream in(final_path, std::ios::binary);
      const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      std::size_t k = 0;
      if (completeRows(final_path, text, header, k) == sp.count && k == text.size()) {
        if (!quiet_) std::cout << "sweep " << sp.source << ": " << final_path << " is complete (" << sp.count << " variants)\n";
        return kExitOk;
      }
      throw InputError(final_path + ": not this sweep's complete results; remove it or run without --resume");
    }
    if (keep == 0) writeOutputFile(inputs_path, inputs);  // before the first row
    const int fd = ::open(part_path.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) throw InputError(part_path + ": cannot open: " + std::strerror(errno));
    struct Close {
      int fd;
      ~Close() { ::close(fd); }
    } closer{fd};
    // Drop a trailing partial line (or start afresh), then append whole rows.
    if (::ftruncate(fd, static_cast<off_t>(keep)) != 0 || ::lseek(fd, 0, SEEK_END) < 0)
      throw InputError(part_path + ": cannot truncate: " + std::strerror(errno));
    if (keep == 0) writeAll(fd, header, part_path);

    std::vector<std::size_t> todo;
    for (std::size_t i = start; i < sp.count; ++i) todo.push_back(i);
    SweepProgress progress(sp.count, start, quiet_);
    std::size_t done = start, errors = 0;
    long steps = 0;
    const auto t0 = std::chrono::steady_clock::now();
    scenario::runVariants(sp, todo, jobs_, [&](const scenario::SweepRow& row) {
      writeAll(fd, scenario::csvLine(row), part_path);  // one write per complete row
      ++done;
      steps += row.steps;
      if (!row.error.empty()) ++errors;
      progress.update(done);
    }, log_dir);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (::fsync(fd) != 0) throw InputError(part_path + ": cannot sync: " + std::strerror(errno));
    fs::rename(part_path, final_path, ec);
    if (ec) throw InputError(final_path + ": cannot rename " + part_path + ": " + ec.message());
    if (!quiet_) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "%zu variants (%zu run now, %zu with an error), %ld steps in %.2f s: %.0f variant-steps/s\n",
                    sp.count, todo.size(), errors, steps, wall, wall > 0 ? static_cast<double>(steps) / wall : 0.0);
      std::cout << "sweep " << sp.source << ": " << buf << "wrote " << final_path << "\n";
      if (logs_) std::cout << "logs in " << log_dir << "\n";
    }
    return kExitOk;
  } catch (const scenario::ScenarioError& e) {
    throw InputError(oneLine(e.what()));
  }
}

}  // namespace fulcrum::cli
