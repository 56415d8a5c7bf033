// fulcrum::view (docs/viewer.md): the pages of the shared G1 and H1 with their
// real STL meshes (every mesh of the URDF drawn as a mesh, the page within its
// stated size), and summary.json / signals.csv of another run refused.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "fulcrum/scenario/scenario.h"
#include "fulcrum/view/view.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// The stated bound (docs/viewer.md, "Meshes"): a 0.3 s fall of either robot at
// 60 fps, its meshes included, is at most this many bytes.
constexpr std::size_t kSharedRobotPageLimit = 6'000'000;

bool inCi() {
  const char* ci = std::getenv("CI");
  return ci && std::string(ci) == "true";
}

// Skips (or, under CI=true, fails) when an input of the test is absent.
#define REQUIRE_PRESENT(path, what)                                                              \
  do {                                                                                           \
    if (!fs::exists(path)) {                                                                     \
      if (inCi()) FAIL() << (path) << " is absent (" << (what) << "); CI=true: it must be there"; \
      GTEST_SKIP() << (path) << " is absent (" << (what) << ")";                                 \
    }                                                                                            \
  } while (0)

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

json pageData(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"fulcrum-data\">";
  const std::size_t i = html.find(open);
  const std::size_t j = html.find("</script>", i);
  std::string text = html.substr(i + open.size(), j - i - open.size());
  for (std::size_t at = text.find("<\\/"); at != std::string::npos; at = text.find("<\\/", at)) text.replace(at, 3, "</");
  return json::parse(text);
}

// A page written and its data.
struct Page {
  fulcrum::view::ViewResult result;
  json data;
};
Page writePage(const fulcrum::view::ViewOptions& opt) {
  fulcrum::view::ViewResult r = fulcrum::view::writeView(opt);
  json d = pageData(slurp(r.path));
  return {std::move(r), std::move(d)};
}
// The page's first plot has this title; fatal when it has no plots (call it
// in ASSERT_NO_FATAL_FAILURE).
void expectFirstPlot(const json& d, const std::string& title) {
  ASSERT_FALSE(d["plots"].empty());
  EXPECT_EQ(d["plots"][0]["title"], title);
}

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("fulcrum_view_test_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string viewerDir() { return FULCRUM_VIEWER_SOURCE; }

// A 0.3 s fall on two soles (as viewer/test/lib.mjs writes for the shared robots).
fs::path runFall(const std::string& name, const fs::path& urdf, const std::string& left, const std::string& right, double duration = 0.3) {
  const fs::path dir = scratch(name);
  const fs::path yaml = dir / (name + ".yaml");
  std::ofstream(yaml) << "name: " << name << "\nrobot:\n  urdf: " << urdf.string() << "\n  floating: true\n"
                      << "physics: {dt: 0.0005, duration: " << duration << "}\ncontact:\n  soles:\n"
                      << "    - {frame: " << left << ", length: 0.2, width: 0.1}\n"
                      << "    - {frame: " << right << ", length: 0.2, width: 0.1}\n"
                      << "initial: {settle: true}\n";
  fulcrum::scenario::RunOptions opt;
  opt.out_dir = (dir / "run").string();
  opt.quiet = true;
  fulcrum::scenario::runScenario(fulcrum::scenario::loadScenario(yaml.string()), opt);
  return dir / "run";
}

// The kick scenario, shortened.
fs::path runKick(const std::string& name, double duration) {
  fulcrum::scenario::ScenarioSpec spec = fulcrum::scenario::loadScenario(FULCRUM_SOURCE_DIR "/scenarios/humanoid_kick.yaml");
  fulcrum::scenario::setDuration(spec, duration);
  fulcrum::scenario::RunOptions opt;
  opt.out_dir = (scratch(name) / "run").string();
  opt.quiet = true;
  fulcrum::scenario::runScenario(spec, opt);
  return opt.out_dir;
}

// The distinct mesh files of the URDF's <visual> elements (read here with a
// regular expression, not by the loader under test), by file name.
std::set<std::string> visualMeshFiles(const fs::path& urdf) {
  const std::string text = slurp(urdf);
  std::set<std::string> out;
  const std::regex visual(R"(<visual[\s\S]*?</visual>)"), mesh(R"re(<mesh\s+filename="([^"]+)")re");
  for (auto v = std::sregex_iterator(text.begin(), text.end(), visual); v != std::sregex_iterator(); ++v) {
    const std::string block = v->str();
    for (auto m = std::sregex_iterator(block.begin(), block.end(), mesh); m != std::sregex_iterator(); ++m)
      out.insert(fs::path((*m)[1].str()).filename().string());
  }
  return out;
}

void checkSharedRobot(const std::string& robot, const std::string& urdf_name, const std::string& left, const std::string& right) {
  const fs::path urdf = fs::path(FULCRUM_SHARED_ROBOTS) / robot / urdf_name;
  const fs::path run = runFall("fall_" + robot, urdf, left, right);
  fulcrum::view::ViewOptions opt;
  opt.run = run.string();
  opt.viewer_dir = viewerDir();
  const fulcrum::view::ViewResult r = fulcrum::view::writeView(opt);
  const std::string html = slurp(r.path);
  EXPECT_EQ(html.size(), r.bytes);
  EXPECT_LE(r.bytes, kSharedRobotPageLimit) << robot << ": the page is " << r.bytes << " bytes";
  const json d = pageData(html);
  const std::set<std::string> expected = visualMeshFiles(urdf);
  ASSERT_GE(expected.size(), 20u) << urdf << ": its visual meshes";
  std::set<std::string> in_page;
  std::size_t read = 0, kept = 0;
  for (const json& m : d["meshes"]) {
    in_page.insert(fs::path(m["source"].get<std::string>()).filename().string());
    read += m["triangles_read"].get<std::size_t>();
    kept += m["triangles"].get<std::size_t>();
    EXPECT_GT(m["triangles"].get<std::size_t>(), 0u) << m["source"];
  }
  EXPECT_EQ(in_page, expected) << robot << ": every mesh of the URDF in the page";
  // No mesh visual fell back to a box.
  for (const json& link : d["links"])
    for (const json& s : link["shapes"])
      EXPECT_FALSE(s.contains("fallback") && s["fallback"].get<std::string>().rfind("mesh", 0) == 0)
          << robot << ": link " << link["name"] << ": " << s["fallback"];
  for (const std::string& w : r.warnings) EXPECT_EQ(w.find("mesh visual(s) not drawn"), std::string::npos) << w;
  std::cout << robot << ": page " << r.bytes << " bytes, " << d["meshes"].size() << " meshes, " << read << " triangles read, " << kept
            << " drawn\n";
}

}  // namespace

TEST(ViewPage, G1PageHasEveryMeshWithinItsSize) {
  REQUIRE_PRESENT(fs::path(FULCRUM_SHARED_ROBOTS) / "g1", "the shared robots");
  REQUIRE_PRESENT(fs::path(viewerDir()) / "node_modules/three/build/three.core.js", "npm ci in viewer/");
  checkSharedRobot("g1", "g1_29dof_rev_1_0.urdf", "left_ankle_roll_link", "right_ankle_roll_link");
}

TEST(ViewPage, H1PageHasEveryMeshWithinItsSize) {
  REQUIRE_PRESENT(fs::path(FULCRUM_SHARED_ROBOTS) / "h1", "the shared robots");
  REQUIRE_PRESENT(fs::path(viewerDir()) / "node_modules/three/build/three.core.js", "npm ci in viewer/");
  checkSharedRobot("h1", "h1.urdf", "left_ankle_link", "right_ankle_link");
}

// summary.json and signals.csv of another run beside a log: left out of the
// page, with a warning naming the file and both run hashes.
// A resumed run's log holds only the tail, while its summary.json's run hash
// covers the whole run (the checkpoint carries the chain): the page keeps that
// summary and its signals, and scenario::wholeRunHash gives the uninterrupted
// run's hash from the resumed log.
TEST(ViewPage, ResumedRunKeepsItsSummary) {
  REQUIRE_PRESENT(fs::path(viewerDir()) / "node_modules/three/build/three.core.js", "npm ci in viewer/");
  const fs::path whole = runKick("resume_whole", 0.3);
  fulcrum::scenario::ScenarioSpec spec = fulcrum::scenario::loadScenario(FULCRUM_SOURCE_DIR "/scenarios/humanoid_kick.yaml");
  fulcrum::scenario::setDuration(spec, 0.3);
  fulcrum::scenario::RunOptions first;
  first.out_dir = (scratch("resume_first") / "run").string();
  first.quiet = true;
  first.checkpoint_at = 500;
  first.checkpoint_path = (scratch("resume_first") / "k.ckpt").string();
  fulcrum::scenario::runScenario(spec, first);
  fulcrum::scenario::RunOptions second;
  second.out_dir = (scratch("resume_second") / "run").string();
  second.quiet = true;
  second.resume_path = first.checkpoint_path;
  fulcrum::scenario::runScenario(spec, second);
  const std::string hash = json::parse(slurp(whole / "summary.json"))["run_hash"];
  ASSERT_EQ(json::parse(slurp(fs::path(second.out_dir) / "summary.json"))["run_hash"], hash);
  const fulcrum::io::LogReader resumed(second.out_dir + "/run.flog");
  const fulcrum::io::LogReader full((whole / "run.flog").string());
  EXPECT_NE(fulcrum::io::hex64(resumed.runHash()), hash);  // the tail's own chain
  EXPECT_EQ(fulcrum::io::hex64(fulcrum::scenario::wholeRunHash(resumed)), hash);
  EXPECT_EQ(fulcrum::io::hex64(fulcrum::scenario::wholeRunHash(full)), hash);
  fulcrum::view::ViewOptions opt;
  opt.viewer_dir = viewerDir();
  opt.run = second.out_dir;
  const auto [r, d] = writePage(opt);
  EXPECT_TRUE(d["summary"].is_object());
  ASSERT_NO_FATAL_FAILURE(expectFirstPlot(d, "Contact torque, desired vs measured [N m]"));
  for (const std::string& w : r.warnings) EXPECT_EQ(w.find("run_hash"), std::string::npos) << w;
}

TEST(ViewPage, RefusesAnotherRunsSummaryAndSignals) {
  REQUIRE_PRESENT(fs::path(viewerDir()) / "node_modules/three/build/three.core.js", "npm ci in viewer/");
  const fs::path a = runKick("hash_a", 0.2), b = runKick("hash_b", 0.3);
  fulcrum::view::ViewOptions opt;
  opt.viewer_dir = viewerDir();
  // Its own files: the summary and the CSV plots are in the page.
  opt.run = b.string();
  {
    const auto [r, d] = writePage(opt);
    EXPECT_TRUE(d["summary"].is_object());
    ASSERT_NO_FATAL_FAILURE(expectFirstPlot(d, "Contact torque, desired vs measured [N m]"));
    for (const std::string& w : r.warnings) EXPECT_EQ(w.find("run_hash"), std::string::npos) << w;
  }
  // Run a's summary.json and signals.csv beside run b's log.
  const std::string hash_a = json::parse(slurp(a / "summary.json"))["run_hash"];
  const std::string hash_b = json::parse(slurp(b / "summary.json"))["run_hash"];
  ASSERT_NE(hash_a, hash_b);
  fs::copy_file(b / "signals.csv", b.parent_path() / "b_signals.csv");
  fs::copy_file(a / "summary.json", b / "summary.json", fs::copy_options::overwrite_existing);
  fs::copy_file(a / "signals.csv", b / "signals.csv", fs::copy_options::overwrite_existing);
  {
    const auto [r, d] = writePage(opt);
    EXPECT_TRUE(d["summary"].is_null());
    ASSERT_NO_FATAL_FAILURE(expectFirstPlot(d, "F/T torque (log) [N m]"));
    int named = 0;
    for (const std::string& w : r.warnings)
      if (w.find((b / "summary.json").string() + ": run_hash " + hash_a + " is not the log's") == 0 && w.find(hash_b) != std::string::npos &&
          w.find("summary.json and signals.csv left out of the page") != std::string::npos)
        ++named;
    EXPECT_EQ(named, 1) << ::testing::PrintToString(r.warnings);
    int in_page = 0;
    for (const json& w : d["warnings"]) in_page += w.get<std::string>().find("run_hash " + hash_a) != std::string::npos;
    EXPECT_EQ(in_page, 1);
  }
  // Without summary.json, a signals.csv that runs past the log's end is another
  // run's too: run b's (0.3 s, kept aside) beside run a's log (0.2 s).
  fs::remove(a / "summary.json");
  fs::copy_file(b.parent_path() / "b_signals.csv", a / "signals.csv", fs::copy_options::overwrite_existing);
  opt.run = a.string();
  {
    const auto [r, d] = writePage(opt);
    ASSERT_NO_FATAL_FAILURE(expectFirstPlot(d, "F/T torque (log) [N m]"));
    int named = 0;
    for (const std::string& w : r.warnings)
      named += w.rfind((a / "signals.csv").string() + ": its rows (t ", 0) == 0 && w.find("are not the log's run") != std::string::npos;
    EXPECT_EQ(named, 1) << ::testing::PrintToString(r.warnings);
  }
}
