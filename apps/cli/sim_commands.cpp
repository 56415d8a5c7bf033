#include "sim_commands.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <vector>

#include "fulcrum/io/log.h"
#include "fulcrum/scenario/replay.h"
#include "fulcrum/scenario/scenario.h"
#include "fulcrum/version.h"
#include "common.h"

namespace fulcrum::cli {

namespace {

using namespace fulcrum::sim;
using namespace fulcrum::io;
using scenario::ScenarioError;

// Library errors become the CLI's input errors (exit 1, one line).
template <class F>
int guarded(F&& f) {
  try {
    return f();
  } catch (const LogError& e) {
    throw InputError(oneLine(e.what()));
  } catch (const ScenarioError& e) {
    throw InputError(oneLine(e.what()));
  }
}

int replay(const LogReader& log, const ModelLoadOptions& load) {
  // The scenario library rebuilds the world and the controller from the
  // recorded YAML text (a JSON scenario's log is refused, naming its format),
  // under the recorded inertia policy: flags that ask for another are refused.
  const std::unique_ptr<scenario::Runner> runner = scenario::makeReplayRunner(log.header(), log.path());
  scenario::Runner& run = *runner;
  const std::string asked = inertiaFlags(load);
  const std::string recorded = inertiaFlags(run.spec().inertia_policy);
  if (!asked.empty() && asked != recorded)
    throw UsageError("replay " + log.path() + ": the log was recorded with " +
                     (recorded.empty() ? std::string("the default inertia policy (no flags)") : "'" + recorded + "'") +
                     ", not '" + asked + "'; replay always uses the recorded policy (drop the flags or give the same)");
  for (const std::string& w : run.modelWarnings()) std::cerr << "fulcrum: warning: " << oneLine(w) << "\n";
  const std::string engine = log.headerString("engine_version");
  if (engine != fulcrum::kVersion)
    std::cerr << "fulcrum: warning: " << log.path() << " was written by engine " << (engine.empty() ? "?" : engine)
              << ", this is " << fulcrum::kVersion << " (bit-identity is only promised for the same binary)\n";
  const scenario::ReplayResult r = scenario::replayLog(run, log);
  if (r.outcome == scenario::ReplayResult::Outcome::Differs) {
    std::cout << "differs at step " << r.step << " (t = " << shortest(r.t) << " s): " << r.what << "\n";
    return kExitBadInput;
  }
  if (r.diverged_as_recorded) {
    std::cout << "identical: " << r.steps << " steps, then the recorded divergence: " << oneLine(log.error()) << "\n";
    return kExitOk;
  }
  std::cout << "identical: " << r.steps << " steps (" << log.firstStep() << " to " << log.firstStep() + r.steps - 1
            << "), run hash " << hex64(log.runHash()) << "\n";
  return kExitOk;
}

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return "";
  const auto b = s.find_last_not_of(" \t");
  return s.substr(a, b - a + 1);
}

int logCsv(const LogCsvOptions& opt) {
  if (opt.every < 1) throw UsageError("--every must be >= 1");
  const LogReader log(opt.log);
  const auto& fields = log.layout().fields();
  if (opt.list) {
    std::ostringstream o;
    for (const LogField& f : fields) o << f.name << " " << fieldTypeName(f.type) << "\n";
    std::cout << o.str();
    std::cout.flush();
    return kExitOk;
  }
  std::vector<int> cols;
  if (trim(opt.signals).empty()) {
    for (std::size_t i = 0; i < fields.size(); ++i) cols.push_back(static_cast<int>(i));
  } else {
    std::stringstream in(opt.signals);
    for (std::string item; std::getline(in, item, ',');) {
      const std::string s = trim(item);
      if (s.empty()) throw UsageError("--signals: empty signal name in '" + opt.signals + "'");
      const std::size_t before = cols.size();
      if (s.back() == '*') {
        const std::string prefix = s.substr(0, s.size() - 1);
        for (std::size_t i = 0; i < fields.size(); ++i)
          if (fields[i].name.compare(0, prefix.size(), prefix) == 0) cols.push_back(static_cast<int>(i));
      } else {
        const int i = log.layout().index(s);
        if (i >= 0) cols.push_back(i);
      }
      if (cols.size() == before)
        throw InputError(log.path() + ": no signal '" + s + "' in this log (list them with 'fulcrum log-csv " + opt.log +
                         " --list')");
    }
  }
  // Streamed: one line at a time, to standard output or to "<output>.tmp"
  // renamed into place at the end (an error on the way leaves no file).
  std::optional<AtomicFile> file;
  if (!opt.output.empty()) {
    try {
      file.emplace(opt.output);
    } catch (const LogError& e) {
      std::string why = e.what();
      if (why.rfind(opt.output + ": ", 0) == 0) why = why.substr(opt.output.size() + 2);
      throw InputError(opt.output + ": cannot write output file: " + why);
    }
  }
  std::string line;
  auto emit = [&]() {
    line += '\n';
    if (file) file->write(line.data(), line.size());
    else std::cout.write(line.data(), static_cast<std::streamsize>(line.size()));
    line.clear();
  };
  for (std::size_t c = 0; c < cols.size(); ++c) line.append(c ? "," : "").append(fields[cols[c]].name);
  emit();
  for (long i = 0; i < log.numRecords(); i += opt.every) {
    for (std::size_t c = 0; c < cols.size(); ++c) {
      if (c) line += ',';
      const int f = cols[c];
      line += fields[f].name == "hash" ? hex64(log.bits(i, f)) : log.text(i, f);
    }
    emit();
    if (!file && !std::cout) throw InputError("(standard output): write failed");
  }
  if (file) {
    try {
      file->commit();
    } catch (const LogError& e) {
      throw InputError(opt.output + ": cannot write output file: " + e.what());
    }
  } else {
    std::cout.flush();
    if (!std::cout) throw InputError("(standard output): write failed");
  }
  if (!log.completed())
    std::cerr << "fulcrum: warning: " << log.path() << ": the run stopped early after " << log.numRecords()
              << " steps: " << oneLine(log.error()) << "\n";
  return kExitOk;
}

}  // namespace

int runReplay(const ReplayOptions& opt) {
  return guarded([&] { return replay(LogReader(opt.log), opt.load); });
}
int replayLog(const LogReader& log, const ModelLoadOptions& load) {
  return guarded([&] { return replay(log, load); });
}
int runLogCsv(const LogCsvOptions& opt) {
  return guarded([&] { return logCsv(opt); });
}

SimCommands::SimCommands(CLI::App& app) {
  replay_cmd_ = app.add_subcommand("replay", "Re-simulate a log from its header and recorded inputs; compare every "
                                             "step bit for bit.");
  replay_cmd_->add_option("log", replay_.log, "Log file (.flog)")->required();
  addModelLoadFlags(replay_cmd_, replay_.load);

  csv_cmd_ = app.add_subcommand("log-csv", "Export signals of a log as CSV.");
  csv_cmd_->add_option("log", csv_.log, "Log file (.flog)")->required();
  csv_cmd_->add_option("-s,--signals", csv_.signals,
                       "Comma-separated signal names, 'prefix*' for all that start so (default: all)");
  csv_cmd_->add_option("-o,--output", csv_.output, "Write the CSV here (atomically) instead of standard output");
  csv_cmd_->add_option("--every", csv_.every, "Keep every K-th record")->check(CLI::PositiveNumber);
  csv_cmd_->add_flag("--list", csv_.list, "List the log's signals (name and type) instead");
}

bool SimCommands::isCommand(const std::string& name) {
  return name == "replay" || name == "log-csv";
}

bool SimCommands::parsed() const { return replay_cmd_->parsed() || csv_cmd_->parsed(); }

int SimCommands::run() const {
  if (replay_cmd_->parsed()) return runReplay(replay_);
  return runLogCsv(csv_);
}

}  // namespace fulcrum::cli
