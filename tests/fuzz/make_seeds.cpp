// Writes the seeds of fuzz_log and fuzz_checkpoint into tests/fuzz/corpus
// from the scenarios in tests/fuzz/assets (run in that folder, so the logs
// name their scenario and model by relative path and replay on any clone):
//   fuzz_make_seeds CORPUS_DIR
// The URDF, scenario and dynamics seeds are files of the repository, copied
// by scripts/fuzz.sh --seeds.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "fulcrum/io/log.h"
#include "fulcrum/scenario/scenario.h"
#include "fuzz_common.h"

using namespace fulcrum;

namespace {

scenario::ScenarioSpec load(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return scenario::parseScenarioText(text, file, ".");
}

void writeBytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
  if (!out) fuzz::finding("cannot write " + path);
  std::printf("%s (%zu bytes)\n", path.c_str(), bytes.size());
}

// A whole run to a log, with a checkpoint seed at `ck_step`.
void record(const std::string& scenario, const std::string& corpus, const std::string& name, long ck_step) {
  scenario::Runner r(load(scenario));
  struct Ck : scenario::RunObserver {
    long at;
    std::string bytes;
    void onStep(const scenario::Runner& run) override {
      if (run.stepCount() == at) bytes = io::encodeCheckpoint(run.checkpoint());
    }
  } ck;
  ck.at = ck_step;
  scenario::LogObserver log(corpus + "/log/" + name + ".flog");
  (void)r.run({&log, &ck});
  std::printf("%s (%ld records)\n", log.path().c_str(), log.records());
  if (!ck.bytes.empty()) writeBytes(corpus + "/checkpoint/" + name + "_" + std::to_string(ck_step) + ".ckpt", ck.bytes);
}

// A run resumed from a checkpoint: its log carries the start checkpoint.
void recordResumed(const std::string& scenario, const std::string& corpus, const std::string& name, long from) {
  scenario::Runner first(load(scenario));
  for (long i = 0; i < from; ++i)
    if (first.step() != sim::StepStatus::Ok) fuzz::finding("the seed run diverged before the checkpoint");
  const std::string bytes = io::encodeCheckpoint(first.checkpoint());
  scenario::Runner r(load(scenario));
  r.restore(io::decodeCheckpoint(bytes, name), name);
  scenario::LogObserver log(corpus + "/log/" + name + ".flog", bytes);
  (void)r.run({&log});
  std::printf("%s (%ld records)\n", log.path().c_str(), log.records());
}

// A checkpoint as `fulcrum run --checkpoint-at` writes it: with the run's
// metric accumulators (Checkpoint::run_state).
void checkpointOfRun(const std::string& scenario, const std::string& corpus, const std::string& name, long at) {
  scenario::RunOptions opt;
  opt.out_dir = corpus + "/../.seed_run_" + std::to_string(::getpid());
  opt.write_log = false;
  opt.checkpoint_at = at;
  opt.checkpoint_path = corpus + "/checkpoint/" + name + "_" + std::to_string(at) + ".ckpt";
  (void)scenario::runScenario(load(scenario), opt);
  std::filesystem::remove_all(opt.out_dir);
  std::printf("%s\n", opt.checkpoint_path.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fuzz_make_seeds CORPUS_DIR (absolute)\n");
    return 2;
  }
  const std::string corpus = argv[1];
  if (chdir(fuzz::assetsDir().c_str()) != 0) fuzz::finding("cannot enter " + fuzz::assetsDir());
  record("pendulum.yaml", corpus, "pendulum", 20);
  record("pendulum_diverge.yaml", corpus, "pendulum_diverge", 3);
  record("humanoid.yaml", corpus, "humanoid", 4);
  recordResumed("pendulum.yaml", corpus, "pendulum_resumed", 16);
  checkpointOfRun("pendulum.yaml", corpus, "pendulum_run", 20);
  return 0;
}
