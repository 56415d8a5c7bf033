#include "run_command.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "fulcrum/io/log.h"
#include "common.h"
#include "view_command.h"
#include "fulcrum/scenario/scenario.h"

namespace fulcrum::cli {

namespace {

std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// Draws the figures with scripts/plot_run.py when python3 and matplotlib are there.
void figures(const std::string& dir, bool quiet) {
  const std::string script = dataPath("scripts/plot_run.py");
  if (!std::filesystem::exists(script)) {
    std::cerr << "fulcrum: note: no figures: " << script << " is missing\n";
    return;
  }
  // The first python3 that has matplotlib: the one on PATH, else Debian's.
  std::string python;
  for (const char* p : {"python3", "/usr/bin/python3"})
    if (std::system((std::string(p) + " -c 'import matplotlib' >/dev/null 2>&1").c_str()) == 0) {
      python = p;
      break;
    }
  if (python.empty()) {
    std::cerr << "fulcrum: note: no figures: python3 with matplotlib is not installed (Debian: apt-get install "
                 "python3-matplotlib); draw them later with: python3 "
              << script << " " << dir << "\n";
    return;
  }
  const std::string cmd = python + " " + quoted(script) + " " + quoted(dir) + (quiet ? " --quiet" : "");
  std::cout.flush();
  if (std::system(cmd.c_str()) != 0) std::cerr << "fulcrum: note: the figure script failed (" << cmd << ")\n";
}

}  // namespace

RunCommand::RunCommand(CLI::App& app) {
  cmd_ = app.add_subcommand("run", "Run a YAML scenario (docs/scenarios.md): log, signals.csv, sticks.csv, summary.json; "
                                   "optionally write a checkpoint, or resume from one.");
  cmd_->add_option("scenario", scenario_, "Scenario file (YAML)")->required();
  cmd_->add_option("-o,--out", out_, "Output folder (default: out/<scenario name>)");
  cmd_->add_flag("-q,--quiet", quiet_, "Print nothing on success (no summary, no progress bar)");
  cmd_->add_option("--duration", duration_, "Simulated time [s] instead of the scenario's")->check(CLI::PositiveNumber);
  cmd_->add_flag("--figures", figures_, "Draw the figures (scripts/plot_run.py, needs python3-matplotlib)");
  cmd_->add_flag("--view", view_, "Write view.html, the 3D replay page (fulcrum view, docs/viewer.md)");
  cmd_->add_option("--checkpoint-at", checkpoint_at_, "Save the state after step K (K = 0: the initial state)")
      ->check(CLI::NonNegativeNumber);
  cmd_->add_option("--checkpoint", checkpoint_, "Checkpoint file written at --checkpoint-at (atomically)");
  cmd_->add_option("--resume", resume_, "Start from this checkpoint instead of the initial state");
  addModelLoadFlags(cmd_, load_);  // recorded in the log header; replay uses them
}

int RunCommand::run() const {
  if (checkpoint_at_ >= 0 && checkpoint_.empty())
    throw UsageError("--checkpoint-at needs --checkpoint FILE (run 'fulcrum run --help')");
  if (checkpoint_at_ < 0 && !checkpoint_.empty())
    throw UsageError("--checkpoint needs --checkpoint-at K (run 'fulcrum run --help')");
  try {
    scenario::ScenarioSpec spec = scenario::loadScenario(scenario_);
    if (duration_ > 0) scenario::setDuration(spec, duration_);
    spec.inertia_policy = load_;
    scenario::RunOptions opt;
    opt.out_dir = out_.empty() ? (std::filesystem::path("out") / spec.name).string() : out_;
    opt.quiet = quiet_;
    opt.progress = !quiet_ && ::isatty(2);
    opt.checkpoint_at = checkpoint_at_;
    opt.checkpoint_path = checkpoint_;
    opt.resume_path = resume_;
    if (checkpoint_at_ >= 0) {
      const long start = resume_.empty() ? 0 : io::readCheckpoint(resume_).state.step;
      if (checkpoint_at_ < start || checkpoint_at_ > spec.steps)
        throw UsageError("--checkpoint-at " + std::to_string(checkpoint_at_) + " is outside the run's steps " +
                         std::to_string(start) + " to " + std::to_string(spec.steps));
    }
    const scenario::RunResult res = scenario::runScenario(spec, opt);
    for (const std::string& w : res.model_warnings) std::cerr << "fulcrum: warning: " << oneLine(w) << "\n";
    if (!quiet_) {
      std::cout << "scenario " << spec.name << ": " << (res.fell ? "FELL" : "did not fall");
      if (res.fell) std::cout << " (" << res.fell_reason << " at t = " << fmt(res.fell_time_s) << " s)";
      std::cout << "\n";
      const std::string buf = formatFixed(res.wall_time_s, 3);
      const long done = res.last_step - res.first_step + 1;
      std::cout << "steps " << done << " (" << res.first_step << " to " << res.last_step << "), t = " << fmt(res.duration_s)
                << " s, wall time " << buf << " s\n";
      std::cout << "state hash " << res.state_hash << "\n";
      std::cout << "run hash " << res.run_hash << "\n";
      for (const auto& [k, v] : res.headline) std::cout << k << " " << v << "\n";
      for (const std::string& f : res.files) std::cout << "wrote " << f << "\n";
      if (res.checkpoint_written) std::cout << "checkpoint " << checkpoint_ << " at step " << checkpoint_at_ << "\n";
    }
    if (res.error.empty() && (figures_ || spec.outputs.figures)) figures(opt.out_dir, quiet_);
    if (view_) {
      view::ViewOptions vo;
      vo.run = opt.out_dir;
      const view::ViewResult vr = writePage(vo);
      for (const std::string& w : vr.warnings) std::cerr << "fulcrum: warning: " << oneLine(w) << "\n";
      if (!quiet_) std::cout << "wrote " << vr.path << "\n";
    }
    if (!res.error.empty()) {
      std::string msg = spec.source + ": " + oneLine(res.error) + " (the outputs in " + opt.out_dir + " hold the " +
                        std::to_string(res.last_step - res.first_step + 1) + " steps before)";
      if (checkpoint_at_ >= 0 && !res.checkpoint_written)
        msg += "; no checkpoint written (step " + std::to_string(checkpoint_at_) + " not reached)";
      throw InputError(msg);
    }
    return kExitOk;
  } catch (const scenario::ScenarioError& e) {
    throw InputError(oneLine(e.what()));
  } catch (const io::LogError& e) {
    throw InputError(oneLine(e.what()));
  }
}

}  // namespace fulcrum::cli
