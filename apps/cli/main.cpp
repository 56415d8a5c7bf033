// fulcrum: command-line front end of the Fulcrum dynamics engine.
//
//   fulcrum info MODEL.urdf [--floating] [--json] [INERTIA FLAGS]
//   fulcrum dynamics MODEL.urdf --input STATES.json [--floating] [--output FILE] [--compact]
//         [INERTIA FLAGS]
//   fulcrum demo
//   fulcrum run SCENARIO.yaml [--out DIR] [--quiet] [--duration S] [--figures] [--view]
//         [--checkpoint-at K --checkpoint FILE] [--resume FILE] [INERTIA FLAGS]
//   fulcrum view RUN [--out FILE.html] [--fps N] [--signals LIST] [--viewer-dir DIR] [--quiet]
//   fulcrum sweep SWEEP.yaml --out DIR [--jobs N] [--resume] [--logs] [--yes] [--quiet]
//   fulcrum replay LOG.flog [INERTIA FLAGS]
//   fulcrum log-csv LOG.flog [--signals t,q.knee,...] [--output FILE] [--every K] [--list]
//   fulcrum bode --controller 1dof|2dof --ke K [--freqs F1,F2,...] [--servo-time-constant T]
//         [--C C] [--CA CA] [--CB CB] [--output FILE.csv] [--plot FILE.svg] [--measure [--armature J]]
//   fulcrum --help | --version            (also: fulcrum COMMAND --help)
//   INERTIA FLAGS = [--strict-inertia] [--balance-inertia] [--weld-massless] [--massless-armature A]
//
// Every failure prints one line "fulcrum: error: ..." on stderr and exits with
// 1 (bad file or input) or 2 (bad command line). See docs/cli.md.
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <new>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "fulcrum/version.h"
#include "commands.h"
#include "common.h"
#include "bode_command.h"
#include "run_command.h"
#include "sim_commands.h"
#include "sweep_command.h"
#include "view_command.h"

namespace {

using namespace fulcrum::cli;

int fail(int status, const std::string& message) {
  std::cerr << "fulcrum: error: " << oneLine(message) << std::endl;
  return status;
}

int run(int argc, char** argv) {
  CLI::App app{"Fulcrum: whole-body dynamics of humanoid robots from URDF models.", "fulcrum"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(fulcrum::kVersion));
  app.footer("Exit status: 0 success, 1 bad file or input, 2 bad command line. See docs/cli.md.");

  InfoOptions info_opt;
  CLI::App* info = app.add_subcommand("info", "Summary of a URDF model: joints, limits, DoF, mass, height.");
  info->add_option("model", info_opt.model, "URDF file")->required();
  info->add_flag("--floating", info_opt.floating, "Add a 6-DoF free-flyer at the root link");
  info->add_flag("--json", info_opt.json, "Print JSON instead of text");
  addModelLoadFlags(info, info_opt.load);

  DynamicsOptions dyn_opt;
  CLI::App* dyn = app.add_subcommand("dynamics", "Forward dynamics, bias, mass matrix, energies, momenta and link "
                                                 "poses for a list of states (JSON in, JSON out).");
  dyn->add_option("model", dyn_opt.model, "URDF file")->required();
  dyn->add_option("-i,--input", dyn_opt.input, "States (JSON, see docs/cli.md)")->required();
  dyn->add_option("-o,--output", dyn_opt.output, "Write the JSON result here instead of standard output");
  dyn->add_flag("--compact", dyn_opt.compact, "Print the JSON on one line");
  dyn->add_flag("--floating", dyn_opt.floating, "Add a 6-DoF free-flyer at the root link (states need a 'base')");
  addModelLoadFlags(dyn, dyn_opt.load);

  CLI::App* demo = app.add_subcommand("demo", "Info and the dynamics of one state of the bundled robot.");

  SimCommands sim(app);  // replay, log-csv (docs/logs.md)
  BodeCommand bode(app);  // bode (docs/control.md)
  RunCommand run_cmd(app);  // run (docs/scenarios.md)
  ViewCommand view_cmd(app);  // view (docs/viewer.md)
  SweepCommand sweep_cmd(app);  // sweep (docs/sweeps.md)

  // CLI11 would call a mistyped command a missing one: name it instead.
  if (argc >= 2 && argv[1][0] != '-') {
    const std::string cmd = argv[1];
    if (cmd == "simulate")
      return fail(kExitBadUsage, "unknown command 'simulate': scenarios are YAML files (docs/scenarios.md), "
                                 "run by 'fulcrum run SCENARIO.yaml'");
    if (cmd != "info" && cmd != "dynamics" && cmd != "demo" && cmd != "bode" && cmd != "run" && cmd != "view" &&
        cmd != "sweep" && !SimCommands::isCommand(cmd))
      return fail(kExitBadUsage, "unknown command '" + cmd + "' (expected info, dynamics, demo, run, view, sweep, " +
                                     SimCommands::names() + ", bode; run 'fulcrum --help')");
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    return fail(kExitBadUsage, std::string(e.what()) + " (run 'fulcrum --help' for usage)");
  }

  if (*info) return runInfo(info_opt);
  if (*dyn) return runDynamics(dyn_opt);
  if (*demo) return runDemo();
  if (sim.parsed()) return sim.run();
  if (bode.parsed()) return bode.run();
  if (run_cmd.parsed()) return run_cmd.run();
  if (view_cmd.parsed()) return view_cmd.run();
  if (sweep_cmd.parsed()) return sweep_cmd.run();
  return fail(kExitBadUsage, "no command given (run 'fulcrum --help' for usage)");
}

}  // namespace

int main(int argc, char** argv) {
  // A closed pipe on stdout must give a write error, not a signal.
  std::signal(SIGPIPE, SIG_IGN);
  try {
    return run(argc, argv);
  } catch (const InputError& e) {
    return fail(kExitBadInput, e.what());
  } catch (const UsageError& e) {
    return fail(kExitBadUsage, e.what());
  } catch (const fulcrum::ModelError& e) {
    return fail(kExitBadInput, e.what());
  } catch (const std::bad_alloc&) {
    return fail(kExitBadInput, "out of memory");
  } catch (const std::exception& e) {
    return fail(kExitBadInput, std::string("internal error: ") + e.what());
  } catch (...) {
    return fail(kExitBadInput, "internal error: unknown exception");
  }
}
