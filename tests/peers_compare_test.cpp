// fulcrum_compare run as a subprocess (docs/peers.md): the JSON matrices on the
// toy robot, and one-line errors with exit 1 (bad input) or 2 (usage).
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_run.h"
#include "test_util.h"

namespace fulcrum::test {
namespace {

void expectOneLineError(const CliRun& r, int status) {
  EXPECT_TRUE(r.exited);
  EXPECT_EQ(r.status, status) << r.err;
  const auto lines = r.errLines();
  ASSERT_EQ(lines.size(), 1u) << r.err;
  EXPECT_EQ(lines[0].rfind("fulcrum_compare: error: ", 0), 0u) << lines[0];
}

TEST(PeersCompare, ToyMatricesAgree) {
  const std::string json = scratchFile("compare.json");
  const CliRun r = runCli({testData("peers_toy.urdf"), "--floating", "--samples", "3", "--seed", "5", "--json", json});
  ASSERT_TRUE(r.exited);
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json J = nlohmann::json::parse(readWhole(json));
  EXPECT_EQ(J["samples"], 3);
  EXPECT_EQ(J["floating"], true);
  EXPECT_EQ(J["engines"][0], "fulcrum");
  ASSERT_TRUE(J.contains("quantities"));
  int compared = 0;
  for (const auto& [key, q] : J["quantities"].items()) {
    ASSERT_EQ(q["engines"][0], "fulcrum") << key;
    const auto& rel = q["max_rel"];
    for (std::size_t j = 0; j < rel.size(); ++j) {
      EXPECT_EQ(rel[j][j].get<double>(), 0.0) << key;
      // mujoco-fused keeps MuJoCo's own inertia diagonalisation (~1e-8, docs/oracle.md).
      const double tol = q["engines"][j] == "mujoco-fused" ? 1e-6 : 1e-9;
      EXPECT_LE(rel[0][j].get<double>(), tol) << key << " fulcrum vs " << q["engines"][j];
      ++compared;
    }
  }
  // Without peers only Fulcrum is there and no matrix is printed.
  if (J["engines"].size() < 2) GTEST_SKIP() << "no peer engine compiled in";
  EXPECT_GT(compared, 0);
}

TEST(PeersCompare, MissingFileIsOneLineExit1) { expectOneLineError(runCli({"/nonexistent/robot.urdf"}), 1); }

TEST(PeersCompare, BadUrdfIsOneLineExit1) {
  expectOneLineError(runCli({writeScratch("bad.urdf", "<robot name=\"x\"><link name=\"a\"/>")}), 1);
}

TEST(PeersCompare, UsageErrorsExit2) {
  expectOneLineError(runCli({testData("peers_toy.urdf"), "--samples", "0"}), 2);
  expectOneLineError(runCli({testData("peers_toy.urdf"), "--bogus"}), 2);
  expectOneLineError(runCli({}), 2);
}

}  // namespace
}  // namespace fulcrum::test
