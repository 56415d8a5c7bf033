// The simulation subcommands of `fulcrum` (docs/logs.md):
//
//   fulcrum replay LOG.flog
//   fulcrum log-csv LOG.flog [--signals t,q.knee,...] [--output FILE] [--every K] [--list]
//
// Each returns the exit status and throws InputError / UsageError for main().
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "fulcrum/io/log.h"
#include "common.h"

namespace fulcrum::cli {

struct ReplayOptions {
  std::string log;
  ModelLoadOptions load;  // if given, must be the policy the log was recorded with
};
int runReplay(const ReplayOptions& opt);
// The same on a log already read (the log fuzz target).
int replayLog(const io::LogReader& log, const ModelLoadOptions& load = {});

struct LogCsvOptions {
  std::string log;
  std::string signals;  // comma-separated; empty: every field
  std::string output;   // empty: standard output
  long every = 1;
  bool list = false;
};
int runLogCsv(const LogCsvOptions& opt);

// Registers replay and log-csv on the app (main.cpp keeps one alive
// while parsing and running).
class SimCommands {
 public:
  explicit SimCommands(CLI::App& app);
  SimCommands(const SimCommands&) = delete;
  SimCommands& operator=(const SimCommands&) = delete;

  static bool isCommand(const std::string& name);
  static const char* names() { return "replay, log-csv"; }
  bool parsed() const;  // one of them is on the command line
  int run() const;

 private:
  ReplayOptions replay_;
  LogCsvOptions csv_;
  CLI::App* replay_cmd_ = nullptr;
  CLI::App* csv_cmd_ = nullptr;
};

}  // namespace fulcrum::cli
