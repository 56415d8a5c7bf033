// Numbers do not depend on the process locale: under a comma-decimal locale
// (de_DE.UTF-8, set as a host would: std::locale::global, which also calls
// setlocale) a scenario loads, runs and writes the same bytes as under "C",
// and every number reader and writer of the libraries gives the "C" text.
// The locale comes from scripts/setup.sh (localedef); when it is missing the
// tests skip, except under CI=true where they fail.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <locale>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "fulcrum/control/transfer_function.h"
#include "fulcrum/engine/engine.h"
#include "fulcrum/io/log.h"
#include "fulcrum/scenario/scenario.h"
#include "fulcrum/scenario/sweep.h"

namespace fs = std::filesystem;
using namespace fulcrum;

namespace {

const char* const kCommaLocale = "de_DE.UTF-8";

bool inCi() {
  const char* ci = std::getenv("CI");
  return ci && std::string(ci) == "true";
}

// Switches the whole process to de_DE.UTF-8 for the scope; restores "C".
class CommaLocale {
 public:
  CommaLocale() {
    try {
      std::locale::global(std::locale(kCommaLocale));
      ok_ = true;
    } catch (const std::runtime_error&) {
      ok_ = false;
    }
  }
  ~CommaLocale() { std::locale::global(std::locale::classic()); }
  bool ok() const { return ok_; }

 private:
  bool ok_ = false;
};

#define REQUIRE_COMMA_LOCALE(guard)                                                                      \
  do {                                                                                                   \
    if (!(guard).ok()) {                                                                                 \
      if (inCi()) FAIL() << kCommaLocale << " is not installed (scripts/setup.sh generates it)";        \
      GTEST_SKIP() << kCommaLocale << " is not installed (scripts/setup.sh generates it with localedef)"; \
    }                                                                                                    \
    char b[16];                                                                                          \
    std::snprintf(b, sizeof b, "%.1f", 0.5);                                                             \
    ASSERT_STREQ(b, "0,5") << "the locale does not use a decimal comma: the test would prove nothing";   \
  } while (0)

std::string readAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Every output file of a run: name -> bytes (summary.json without its wall time).
std::map<std::string, std::string> runOutputs(const std::string& scenario, const fs::path& dir) {
  scenario::ScenarioSpec spec = scenario::loadScenario(scenario);
  scenario::setDuration(spec, 0.3);
  scenario::RunOptions opt;
  opt.out_dir = dir.string();
  opt.quiet = true;
  fs::remove_all(dir);
  fs::create_directories(dir);
  const scenario::RunResult res = scenario::runScenario(spec, opt);
  EXPECT_EQ(res.error, "");
  std::map<std::string, std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out[e.path().filename().string()] = readAll(e.path());
  if (out.count("summary.json")) {
    nlohmann::ordered_json j = nlohmann::ordered_json::parse(out["summary.json"]);
    j.erase("wall_time_s");
    out["summary.json"] = j.dump(2);
  }
  return out;
}

}  // namespace

TEST(Locale, ScenarioRunWritesTheSameBytesUnderACommaLocale) {
  const std::string scenario = std::string(FULCRUM_SOURCE_DIR) + "/scenarios/pendulum_moving_floor_2dof.yaml";
  const fs::path base = fs::temp_directory_path() / "fulcrum_locale_test";
  const auto c_out = runOutputs(scenario, base / "c");
  ASSERT_GE(c_out.size(), 3u);
  std::map<std::string, std::string> de_out;
  {
    CommaLocale de;
    REQUIRE_COMMA_LOCALE(de);
    de_out = runOutputs(scenario, base / "de");  // failed before: "physics.dt: expected a finite number, got '0.00025'"
  }
  ASSERT_EQ(de_out.size(), c_out.size());
  for (const auto& [name, bytes] : c_out) {
    ASSERT_TRUE(de_out.count(name)) << name;
    EXPECT_TRUE(de_out.at(name) == bytes) << name << " differs between the C and the de_DE locale";
  }
  fs::remove_all(base);
}

TEST(Locale, NumberReadersAndWritersIgnoreTheLocale) {
  CommaLocale de;
  REQUIRE_COMMA_LOCALE(de);
  double x = 0.0;
  ASSERT_EQ(parseNumber("0.00025", x), NumberStatus::Ok);
  EXPECT_EQ(x, 0.00025);
  EXPECT_EQ(parseNumber("0,00025", x), NumberStatus::NotANumber);  // a comma is never a decimal point
  EXPECT_EQ(parseNumber("1e-400", x), NumberStatus::OutOfRange);
  EXPECT_EQ(formatNumber(0.1), "0.10000000000000001");
  EXPECT_EQ(formatGeneral(1.0 / 3.0, 6), "0.333333");
  EXPECT_EQ(formatFixed(2.5, 3), "2.500");
  EXPECT_EQ(io::shortest(0.00025), "0.00025");
  EXPECT_EQ(control::parseNumberList("1, 0.5,2.25", "num"), (std::vector<double>{1.0, 0.5, 2.25}));
  // A scenario's numbers, and the message of a bad one, as in the "C" locale.
  const std::string urdf = std::string(FULCRUM_SOURCE_DIR) + "/robots/models/paper_pendulum.urdf";
  const scenario::ScenarioSpec s = scenario::parseScenarioText(
      "robot: {urdf: " + urdf + "}\nphysics: {dt: 0.0005, duration: 0.25}\ninitial: {joints: {hip: \"2.5 deg\"}}\n", "x.yaml",
      "/");
  EXPECT_EQ(s.config.dt, 0.0005);
  EXPECT_EQ(s.steps, 500);
  try {
    scenario::parseScenarioText("robot: {urdf: " + urdf + "}\nphysics: {dt: 1e12}\n", "x.yaml", "/");
    ADD_FAILURE() << "an absurd dt was accepted";
  } catch (const scenario::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("physics.dt: absurd value 1e+12"), std::string::npos) << e.what();
  }
}

TEST(Locale, SweepRowsAreTheSameUnderACommaLocale) {
  const std::string sweep = std::string(FULCRUM_TEST_DATA) + "/sweeps/pendulum_grid.yaml";
  auto rowsText = [&] {
    const scenario::SweepSpec sp = scenario::loadSweep(sweep);
    std::string texts;  // each variant's scenario text (the base with the variant's values)
    for (std::size_t i = 0; i < sp.count; ++i) texts += scenario::variantScenario(sp, i).text + "\n---\n";
    return texts;
  };
  const std::string c_text = rowsText();
  CommaLocale de;
  REQUIRE_COMMA_LOCALE(de);
  EXPECT_EQ(rowsText(), c_text);
  EXPECT_NE(c_text.find("amplitude_deg: 10"), std::string::npos) << c_text;
}
