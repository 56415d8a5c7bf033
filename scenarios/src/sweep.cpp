// Sweeps: the sweep file, the variants, the thread pool and results.csv's
// lines (docs/sweeps.md).
#include "fulcrum/scenario/sweep.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <mutex>
#include <random>
#include <set>
#include <system_error>
#include <thread>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "fulcrum/engine/inputs.h"
#include "fulcrum/engine/numbers.h"
#include "fulcrum/io/log.h"
#include "yaml_check.h"

namespace fulcrum::scenario {
namespace {

constexpr std::size_t kMaxCount = 1000000000;  // variants of any sweep, and values of one parameter

using detail::checkKeys;
using detail::Ctx;
using detail::kindName;

double number(const Ctx& c, const YAML::Node& n, const std::string& key) {
  if (!n) c.fail(key, "missing");
  return detail::toDouble(c, n, key);
}

std::size_t count(const Ctx& c, const YAML::Node& n, const std::string& key, double lo, double hi) {
  const double x = number(c, n, key);
  if (x != std::floor(x) || x < lo || x > hi)
    c.fail(key, "expected a whole number in " + io::shortest(lo) + ".." + io::shortest(hi) + ", got " + n.Scalar(), n);
  return static_cast<std::size_t>(x);
}

// A value as YAML text: a scalar's text, or a list / mapping in flow style.
std::string yamlText(const YAML::Node& n, bool& scalar) {
  scalar = n.IsScalar();
  if (scalar) return n.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

// A number rounded to 12 significant digits (0.1 x 3 is 0.3, not 0.30000000000000004).
std::string rounded(double x) {
  double r = x;
  parseNumber(formatGeneral(x, 12), r);
  return io::shortest(r);
}

// The seeded draws (docs/sweeps.md, "Random draws"): std::mt19937_64, whose
// output sequence the C++ standard fixes, and our own mapping of its 64-bit
// outputs (the std:: distributions differ between standard libraries):
// u = (x >> 11) * 2^-53 in [0, 1); normal by Box-Muller from two draws.
double uniform01(std::mt19937_64& g) { return static_cast<double>(g() >> 11) * 0x1.0p-53; }

void parseRandom(const Ctx& c, const YAML::Node& n, const std::string& key, SweepParameter& p) {
  const std::string kind = n["random"].IsScalar() ? n["random"].Scalar() : "";
  const std::size_t cnt = count(c, n["count"], key + ".count", 1, 1e7);
  const std::uint64_t seed = count(c, n["seed"], key + ".seed", 0, 1e15);
  std::mt19937_64 g(seed);
  auto need = [&](std::initializer_list<const char*> keys) {
    std::vector<const char*> all{"key", "random", "count", "seed"};
    for (const char* k : keys) all.push_back(k);
    for (const auto& kv : n) {
      bool ok = false;
      for (const char* a : all) ok = ok || kv.first.Scalar() == a;
      if (!ok) c.fail(key + "." + kv.first.Scalar(), "not a key of random: " + kind, kv.first);
    }
  };
  if (kind == "uniform") {
    need({"low", "high"});
    const double lo = number(c, n["low"], key + ".low"), hi = number(c, n["high"], key + ".high");
    if (!(hi >= lo)) c.fail(key + ".high", "expected high >= low", n["high"]);
    for (std::size_t k = 0; k < cnt; ++k) p.values.push_back(io::shortest(lo + (hi - lo) * uniform01(g)));
  } else if (kind == "normal") {
    need({"mean", "std"});
    const double mu = number(c, n["mean"], key + ".mean"), sd = number(c, n["std"], key + ".std");
    if (!(sd >= 0)) c.fail(key + ".std", "expected a number >= 0", n["std"]);
    for (std::size_t k = 0; k < cnt; ++k) {
      const double u1 = 1.0 - uniform01(g), u2 = uniform01(g);  // u1 in (0, 1]
      p.values.push_back(io::shortest(mu + sd * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2)));
    }
  } else if (kind == "integer") {
    need({"low", "high"});
    const double lo = number(c, n["low"], key + ".low"), hi = number(c, n["high"], key + ".high");
    if (lo != std::floor(lo) || hi != std::floor(hi) || !(hi >= lo)) c.fail(key + ".high", "expected whole numbers low <= high", n["high"]);
    for (std::size_t k = 0; k < cnt; ++k)
      p.values.push_back(io::shortest(lo + std::floor(uniform01(g) * (hi - lo + 1.0))));
  } else if (kind == "choice") {
    need({"choices"});
    const YAML::Node ch = n["choices"];
    if (!ch || !ch.IsSequence() || ch.size() == 0) c.fail(key + ".choices", "expected a non-empty list", ch ? ch : n);
    for (std::size_t k = 0; k < cnt; ++k) {
      const auto j = static_cast<std::size_t>(uniform01(g) * static_cast<double>(ch.size()));
      bool scalar = true;
      p.values.push_back(yamlText(ch[j], scalar));
      p.scalar.push_back(scalar);
    }
    return;
  } else {
    c.fail(key + ".random", "expected 'uniform', 'normal', 'integer' or 'choice', got " + kindName(n["random"]), n["random"]);
  }
  p.scalar.assign(p.values.size(), true);
}

SweepParameter parseParameter(const Ctx& c, const YAML::Node& n, const std::string& key) {
  if (!n.IsMap()) c.fail(key, "expected a mapping {key, values | range | random}, got " + kindName(n), n);
  SweepParameter p;
  const YAML::Node k = n["key"];
  if (!k || !k.IsScalar() || k.Scalar().empty()) c.fail(key + ".key", "missing (a key path such as ground.amplitude_deg)", n);
  p.key = k.Scalar();
  const int ways = (n["values"] ? 1 : 0) + (n["range"] ? 1 : 0) + (n["random"] ? 1 : 0);
  if (ways != 1) c.fail(key, "give exactly one of values, range, random", n);
  if (const YAML::Node v = n["values"]) {
    checkKeys(c, n, key, {"key", "values"});
    if (!v.IsSequence() || v.size() == 0) c.fail(key + ".values", "expected a non-empty list, got " + kindName(v), v);
    for (std::size_t i = 0; i < v.size(); ++i) {
      bool scalar = true;
      p.values.push_back(yamlText(v[i], scalar));
      p.scalar.push_back(scalar);
    }
  } else if (const YAML::Node r = n["range"]) {
    checkKeys(c, n, key, {"key", "range"});
    checkKeys(c, r, key + ".range", {"start", "stop", "step"});
    const double a = number(c, r["start"], key + ".range.start"), b = number(c, r["stop"], key + ".range.stop"),
                 s = number(c, r["step"], key + ".range.step");
    if (!(s > 0)) c.fail(key + ".range.step", "expected a number > 0, got " + io::shortest(s), r["step"]);
    if (!(b >= a)) c.fail(key + ".range", "empty range (stop " + io::shortest(b) + " < start " + io::shortest(a) + ")", r);
    const double n_steps = std::floor((b - a) / s + 1e-9);
    if (n_steps >= 1e7) c.fail(key + ".range", "more than 1e7 values", r);
    for (long i = 0; i <= static_cast<long>(n_steps); ++i) p.values.push_back(rounded(a + static_cast<double>(i) * s));
    p.scalar.assign(p.values.size(), true);
  } else {
    parseRandom(c, n, key, p);
  }
  return p;
}

// ---- key paths ---------------------------------------------------------------

struct Segment {
  std::string name;
  std::vector<std::size_t> index;  // name[0][1]...
};

std::vector<Segment> splitKeyPath(const std::string& path, const std::string& source) {
  std::vector<Segment> segs;
  std::size_t i = 0;
  auto bad = [&](const std::string& why) { throw ScenarioError(source + ": " + path + ": bad key path (" + why + ")"); };
  while (i <= path.size()) {
    Segment s;
    while (i < path.size() && (std::isalnum(static_cast<unsigned char>(path[i])) || path[i] == '_')) s.name += path[i++];
    if (s.name.empty()) bad("expected a name at character " + std::to_string(i + 1));
    while (i < path.size() && path[i] == '[') {
      std::size_t j = i + 1, k = 0;
      if (j >= path.size() || !std::isdigit(static_cast<unsigned char>(path[j]))) bad("expected a number after '['");
      while (j < path.size() && std::isdigit(static_cast<unsigned char>(path[j]))) {
        k = k * 10 + static_cast<std::size_t>(path[j] - '0');
        if (k > 1000000) bad("index too large");
        ++j;
      }
      if (j >= path.size() || path[j] != ']') bad("expected ']'");
      s.index.push_back(k);
      i = j + 1;
    }
    segs.push_back(s);
    if (i == path.size()) break;
    if (path[i] != '.') bad(std::string("unexpected '") + path[i] + "'");
    ++i;
  }
  return segs;
}

// Sets the node at `path` under the mapping `root` to `value`; missing
// mappings on the way are created (the scenario loader then judges the keys),
// list elements must exist.
void setAt(YAML::Node root, const std::string& path, const YAML::Node& value, const std::string& source) {
  const std::vector<Segment> segs = splitKeyPath(path, source);
  YAML::Node cur = root;
  std::string at;
  for (std::size_t s = 0; s < segs.size(); ++s) {
    const Segment& sg = segs[s];
    const bool last = s + 1 == segs.size();
    at += (at.empty() ? "" : ".") + sg.name;
    if (!cur.IsMap()) throw ScenarioError(source + ": " + path + ": " + at + " is not inside a mapping in the base scenario");
    if (last && sg.index.empty()) {
      cur[sg.name] = value;
      return;
    }
    if (!cur[sg.name]) {
      if (!sg.index.empty()) throw ScenarioError(source + ": " + path + ": the base scenario has no " + at);
      cur[sg.name] = YAML::Node(YAML::NodeType::Map);
    }
    YAML::Node child = cur[sg.name];
    for (std::size_t k = 0; k < sg.index.size(); ++k) {
      const std::size_t idx = sg.index[k];
      if (!child.IsSequence() || idx >= child.size())
        throw ScenarioError(source + ": " + path + ": the base scenario has no " + at + "[" + std::to_string(idx) + "]" +
                            (child.IsSequence() ? " (the list has " + std::to_string(child.size()) + ")" : " (not a list)"));
      at += "[" + std::to_string(idx) + "]";
      if (last && k + 1 == sg.index.size()) {
        child[idx] = value;
        return;
      }
      YAML::Node next = child[idx];
      child.reset(next);
    }
    if (child.IsNull()) {
      child = YAML::Node(YAML::NodeType::Map);
    }
    cur.reset(child);
  }
}

YAML::Node valueNode(const std::string& text, bool scalar) { return scalar ? YAML::Node(text) : YAML::Load(text); }

// The loader's message without its " (line N)": the line is one of the
// generated variant text, not of a file the user wrote.
std::string withoutLine(std::string msg) {
  const std::size_t p = msg.rfind(" (line ");
  if (p != std::string::npos && msg.back() == ')') msg.erase(p);
  return msg;
}

ScenarioSpec buildVariant(const SweepSpec& sp, const std::vector<std::size_t>& choice, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(sp.base_text);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(sp.base_source + ": invalid YAML: " + e.msg);
  }
  if (!root.IsMap()) throw ScenarioError(sp.base_source + ": the base scenario is not a YAML mapping");
  if (!root["name"]) root["name"] = sp.base_name;
  for (const auto& [k, v] : sp.set) setAt(root, k, YAML::Load(v), source);
  for (std::size_t p = 0; p < sp.params.size(); ++p)
    setAt(root, sp.params[p].key, valueNode(sp.params[p].values[choice[p]], sp.params[p].scalar[choice[p]]), source);
  YAML::Emitter e;
  e << root;
  try {
    ScenarioSpec s = parseScenarioText(std::string(e.c_str()) + "\n", source, sp.base_dir);
    s.files = sp.files;
    return s;
  } catch (const ScenarioError& err) {
    throw ScenarioError(withoutLine(err.what()));
  }
}

// The summary.json keys a sweep can collect (scenario.h's lists): top-level
// keys with a scalar value, the keys of "metrics" (also reachable as
// metrics.<name>) and the nested gains.<k>, model.<k>.
bool objectKey(const std::string& k) { return k == "metrics" || k == "gains" || k == "model"; }

std::vector<std::string> collectableKeys() {
  std::vector<std::string> keys;
  for (const std::string& k : summaryKeys())
    if (!objectKey(k)) keys.push_back(k);
  for (const std::string& k : metricKeys()) keys.push_back(k);
  for (const std::string& k : summaryNestedKeys()) keys.push_back(k);
  return keys;
}

bool knownMetric(const std::string& m) {
  for (const std::string& k : collectableKeys())
    if (m == k) return true;
  for (const std::string& k : metricKeys())
    if (m == "metrics." + k) return true;
  return false;
}

std::string metricText(const nlohmann::ordered_json& s, const std::string& name) {
  const nlohmann::ordered_json* v = nullptr;
  const std::size_t dot = name.find('.');
  if (dot != std::string::npos) {
    const std::string a = name.substr(0, dot), b = name.substr(dot + 1);
    if (s.contains(a) && s[a].is_object() && s[a].contains(b)) v = &s[a][b];
  } else if (s.contains(name)) {
    v = &s[name];
  } else if (s.contains("metrics") && s["metrics"].contains(name)) {
    v = &s["metrics"][name];
  }
  if (!v || v->is_null()) return "";
  if (v->is_string()) return v->get<std::string>();
  return v->dump();
}

std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}

// ---- the sweep file ------------------------------------------------------------

// The steps of parseSweepText, in the order their errors take precedence.

YAML::Node sweepDocument(const Ctx& c, const std::string& text) {
  YAML::Node doc;
  try {
    doc = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    c.fail("", "invalid YAML: " + e.msg + " (line " + std::to_string(e.mark.line + 1) + ")");
  }
  if (!doc || doc.IsNull()) c.fail("", "sweep file is empty (expected a YAML mapping)");
  return doc;
}

// base: a scenario file (relative to the sweep file; read from sp.files
// first) or an inline scenario.
void parseBase(const Ctx& c, const YAML::Node& b, const std::string& base_dir, SweepSpec& sp) {
  namespace fs = std::filesystem;
  if (!b) c.fail("base", "missing (a scenario file, relative to the sweep file, or an inline scenario)");
  if (b.IsScalar()) {
    fs::path p = b.Scalar();
    if (p.is_relative()) p = fs::path(base_dir) / p;
    std::string error;
    if (!readInputFile(sp.files.get(), p.string(), "scenario", sp.base_text, error))
      c.fail("base", "cannot read the scenario '" + p.string() + "'", b);
    sp.base_path = p.string();
    sp.base_source = p.filename().string();
    sp.base_dir = p.parent_path().string();
    sp.base_name = p.stem().string();
  } else if (b.IsMap()) {
    YAML::Emitter e;
    e << b;
    sp.base_text = std::string(e.c_str()) + "\n";
    sp.base_source = sp.source + " (base)";
    sp.base_dir = base_dir;
    sp.base_name = fs::path(sp.source).stem().string();
  } else {
    c.fail("base", "expected a scenario file name or an inline scenario, got " + kindName(b), b);
  }
}

void checkName(const Ctx& c, const YAML::Node& n) {
  if (n && (!n.IsScalar() || n.Scalar().empty() || n.Scalar().find('/') != std::string::npos))
    c.fail("name", "expected a non-empty name without '/'", n);
}

// set: fixed (key path, value) pairs for every variant.
void parseSet(const Ctx& c, const YAML::Node& s, SweepSpec& sp) {
  if (!s) return;
  if (!s.IsMap()) c.fail("set", "expected a mapping of key paths to values, got " + kindName(s), s);
  for (const auto& kv : s) {
    bool scalar = true;
    const std::string v = yamlText(kv.second, scalar);
    sp.set.emplace_back(kv.first.Scalar(), scalar ? YAML::Dump(YAML::Node(v)) : v);
  }
}

// combine: product (the default) or zip.
std::string parseCombine(const Ctx& c, const YAML::Node& n) {
  const std::string combine = n ? (n.IsScalar() ? n.Scalar() : "?") : "product";
  if (combine != "product" && combine != "zip") c.fail("combine", "expected 'product' or 'zip', got " + kindName(n), n);
  return combine;
}

// parameters: each one axis, or a zip group of parameters that vary together;
// the key paths well formed, none swept twice.
void parseParameters(const Ctx& c, const YAML::Node& ps, const YAML::Node& doc, SweepSpec& sp) {
  if (!ps || !ps.IsSequence() || ps.size() == 0)
    c.fail("parameters", "expected a non-empty list of {key, values | range | random}", ps ? ps : doc);
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const std::string k = "parameters[" + std::to_string(i) + "]";
    SweepAxis axis;
    if (ps[i].IsMap() && ps[i]["zip"]) {
      checkKeys(c, ps[i], k, {"zip"});
      const YAML::Node z = ps[i]["zip"];
      if (!z.IsSequence() || z.size() == 0) c.fail(k + ".zip", "expected a non-empty list of parameters", z);
      for (std::size_t j = 0; j < z.size(); ++j) {
        axis.params.push_back(sp.params.size());
        sp.params.push_back(parseParameter(c, z[j], k + ".zip[" + std::to_string(j) + "]"));
      }
    } else {
      axis.params.push_back(sp.params.size());
      sp.params.push_back(parseParameter(c, ps[i], k));
    }
    sp.axes.push_back(axis);
  }
  for (const SweepParameter& p : sp.params) splitKeyPath(p.key, sp.source);  // a bad path is an error of the file
  for (const auto& kv : sp.set) splitKeyPath(kv.first, sp.source);
  for (std::size_t a = 0; a < sp.params.size(); ++a)
    for (std::size_t b = a + 1; b < sp.params.size(); ++b)
      if (sp.params[a].key == sp.params[b].key) c.fail(sp.params[b].key, "swept twice", ps);
}

// The axes (combine: zip makes one axis of all), their sizes and the variant count.
void combineAxes(const Ctx& c, const std::string& combine, SweepSpec& sp) {
  if (combine == "zip") {
    SweepAxis all;
    for (const SweepAxis& a : sp.axes) all.params.insert(all.params.end(), a.params.begin(), a.params.end());
    sp.axes = {all};
  }
  sp.count = 1;
  for (SweepAxis& a : sp.axes) {
    a.size = sp.params[a.params[0]].values.size();
    for (std::size_t p : a.params)
      if (sp.params[p].values.size() != a.size)
        c.fail(sp.params[p].key, "zipped with " + sp.params[a.params[0]].key + ": " +
                                    std::to_string(sp.params[p].values.size()) + " values, expected " + std::to_string(a.size));
    if (sp.count > kMaxCount / a.size) c.fail("parameters", "more than 1e9 variants");
    sp.count *= a.size;
  }
}

// metrics: summary.json keys, each once, none of the fixed columns.
void parseMetrics(const Ctx& c, const YAML::Node& m, const YAML::Node& doc, SweepSpec& sp) {
  if (!m || !m.IsSequence() || m.size() == 0)
    c.fail("metrics", "expected a non-empty list of summary.json keys (e.g. [fell, foot_lift_time_s])", m ? m : doc);
  for (std::size_t i = 0; i < m.size(); ++i) {
    const std::string k = "metrics[" + std::to_string(i) + "]";
    if (!m[i].IsScalar()) c.fail(k, "expected a summary.json key, got " + kindName(m[i]), m[i]);
    const std::string name = m[i].Scalar();
    if (name == "state_hash" || name == "error" || name == "wall_time_s")
      c.fail(k, "'" + name + "' is always a column of results.csv", m[i]);
    if (!knownMetric(name)) {
      std::string list;
      for (const std::string& x : collectableKeys())
        if (x != "state_hash" && x != "error" && x != "wall_time_s") list += (list.empty() ? "" : ", ") + x;
      c.fail(k, "unknown metric '" + name + "' (expected one of: " + list + ")", m[i]);
    }
    for (const std::string& prev : sp.metrics)
      if (prev == name) c.fail(k, "metric '" + name + "' given twice", m[i]);
    sp.metrics.push_back(name);
  }
}

// Every value of every parameter through the scenario loader (the others at
// their first values): an unknown key or a bad value is an error of the file.
void checkParameterValues(const SweepSpec& sp) {
  const std::string& source = sp.source;
  std::vector<std::size_t> choice(sp.params.size(), 0);
  for (std::size_t p = 0; p < sp.params.size(); ++p) {
    std::set<std::string> seen;
    for (std::size_t v = 0; v < sp.params[p].values.size(); ++v) {
      if (!seen.insert(sp.params[p].values[v]).second) continue;
      choice.assign(sp.params.size(), 0);
      choice[p] = v;
      try {
        buildVariant(sp, choice, source);
      } catch (const ScenarioError& e) {
        std::string msg = e.what();
        if (msg.rfind(source + ": ", 0) == 0) msg.erase(0, source.size() + 2);
        throw ScenarioError(source + ": " + sp.params[p].key + " = " + sp.params[p].values[v] + ": " + msg);
      }
    }
  }
}

}  // namespace

SweepSpec parseSweepText(const std::string& text, const std::string& source, const std::string& base_dir, bool check_values,
                         std::shared_ptr<const InputFiles> files) {
  const Ctx c{source};
  SweepSpec sp;
  sp.source = source;
  sp.text = text;
  sp.files = std::move(files);
  const YAML::Node doc = sweepDocument(c, text);
  try {
    checkKeys(c, doc, "", {"name", "description", "base", "set", "combine", "parameters", "metrics", "max_variants"});
    parseBase(c, doc["base"], base_dir, sp);
    checkName(c, doc["name"]);
    parseSet(c, doc["set"], sp);
    const std::string combine = parseCombine(c, doc["combine"]);
    parseParameters(c, doc["parameters"], doc, sp);
    combineAxes(c, combine, sp);
    parseMetrics(c, doc["metrics"], doc, sp);
    if (const YAML::Node mv = doc["max_variants"]) sp.max_variants = count(c, mv, "max_variants", 1, 1e9);
  } catch (const YAML::Exception& e) {
    c.fail("", "invalid YAML: " + e.msg + " (line " + std::to_string(e.mark.line + 1) + ")");
  }
  if (check_values) checkParameterValues(sp);
  return sp;
}

SweepSpec loadSweep(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) throw ScenarioError(path + ": cannot open sweep file: no such file");
  if (!fs::is_regular_file(path, ec)) throw ScenarioError(path + ": cannot read sweep file: not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError(path + ": cannot read sweep file");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const fs::path abs = fs::absolute(path, ec);
  SweepSpec sp = parseSweepText(text, fs::path(path).filename().string(), (ec ? fs::path(path) : abs).parent_path().string());
  sp.path = ec ? path : abs.lexically_normal().string();
  return sp;
}

std::vector<std::string> sweepModelPaths(const SweepSpec& sp) {
  // Variant 0's model, and every variant's when robot.urdf is swept or set.
  bool model_swept = false;
  for (const SweepParameter& p : sp.params) model_swept = model_swept || p.key == "robot.urdf";
  for (const auto& [k, v] : sp.set) model_swept = model_swept || k == "robot.urdf";
  std::vector<std::string> models;
  for (std::size_t i = 0; i < (model_swept ? sp.count : std::min<std::size_t>(1, sp.count)); ++i) {
    std::string m;
    try {
      m = variantScenario(sp, i).model_path;
    } catch (const ScenarioError&) {
      continue;  // a bad variant: its row is its error, a function of the texts
    }
    if (std::find(models.begin(), models.end(), m) == models.end()) models.push_back(m);
  }
  return models;
}

namespace {

std::string readModel(const SweepSpec& sp, const std::string& m) {
  std::string bytes, error;
  if (!readInputFile(sp.files.get(), m, "URDF file", bytes, error))
    throw ScenarioError(sp.source + ": cannot read the model '" + m + "' (to hash the sweep's inputs): " + error);
  return bytes;
}

}  // namespace

std::uint64_t sweepInputsHash(const SweepSpec& sp) {
  auto add = [](std::uint64_t h, const std::string& s) {
    const std::uint64_t n = s.size();
    return sim::fnv1a(s.data(), s.size(), sim::fnv1a(&n, 8, h));
  };
  std::uint64_t h = add(add(io::kFnvOffset, sp.text), sp.base_text);
  for (const std::string& m : sweepModelPaths(sp)) h = add(add(h, m), readModel(sp, m));
  return h;
}

std::string sweepInputsRecord(const SweepSpec& sp) { return "fulcrum sweep inputs " + io::hex64(sweepInputsHash(sp)) + "\n"; }

InputFiles sweepInputFiles(const SweepSpec& sp) {
  InputFiles f;
  if (!sp.base_path.empty()) f.put(sp.base_path, sp.base_text);
  for (const std::string& m : sweepModelPaths(sp)) f.put(m, readModel(sp, m));
  return f;
}

void checkVariantCount(const SweepSpec& sp, bool yes) {
  if (!yes && sp.count > sp.max_variants)
    throw ScenarioError(sp.source + ": max_variants: the sweep has " + std::to_string(sp.count) +
                        " variants, more than max_variants = " + std::to_string(sp.max_variants) +
                        " (raise max_variants or pass --yes)");
}

std::vector<std::size_t> variantChoice(const SweepSpec& sp, std::size_t i) {
  std::vector<std::size_t> choice(sp.params.size(), 0);
  for (std::size_t a = sp.axes.size(); a-- > 0;) {
    const std::size_t c = i % sp.axes[a].size;
    i /= sp.axes[a].size;
    for (std::size_t p : sp.axes[a].params) choice[p] = c;
  }
  return choice;
}

ScenarioSpec variantScenario(const SweepSpec& sp, std::size_t i) {
  return buildVariant(sp, variantChoice(sp, i), sp.source + ": variant " + std::to_string(i));
}

// ---- running -------------------------------------------------------------------

SweepRow runVariant(const SweepSpec& sp, std::size_t i, const std::string& log_path) {
  SweepRow row;
  row.index = i;
  const std::vector<std::size_t> choice = variantChoice(sp, i);
  for (std::size_t p = 0; p < sp.params.size(); ++p) row.values.push_back(sp.params[p].values[choice[p]]);
  row.metrics.assign(sp.metrics.size(), "");
  const auto t0 = std::chrono::steady_clock::now();
  try {
    const ScenarioSpec s = variantScenario(sp, i);
    const RunResult res = runScenarioMetrics(s, log_path);
    const nlohmann::ordered_json j = nlohmann::ordered_json::parse(res.summary);
    for (std::size_t m = 0; m < sp.metrics.size(); ++m) row.metrics[m] = metricText(j, sp.metrics[m]);
    row.state_hash = res.state_hash;
    row.error = res.error;
    row.steps = res.last_step - res.first_step + 1;
  } catch (const std::bad_alloc&) {
    row.error = "out of memory";
  } catch (const std::exception& e) {
    row.error = e.what();
  }
  row.error = escapeControlCharacters(row.error);
  row.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return row;
}

std::string variantLogPath(const std::string& log_dir, std::size_t i) {
  char name[48];
  std::snprintf(name, sizeof name, "variant_%06zu.flog", i);
  return (std::filesystem::path(log_dir) / name).string();
}

std::vector<SweepRow> runVariants(const SweepSpec& sp, const std::vector<std::size_t>& indices, unsigned jobs,
                                  const std::function<void(const SweepRow&)>& done, const std::string& log_dir) {
  if (const std::string e = checkThreadCount("jobs", static_cast<long>(jobs)); !e.empty()) throw std::invalid_argument(e);
  const std::size_t n = indices.size();
  std::vector<SweepRow> rows(n);
  if (n == 0) return rows;
  if (jobs == 0) jobs = std::max(1u, std::thread::hardware_concurrency());
  jobs = static_cast<unsigned>(std::min<std::size_t>(jobs, n));
  std::vector<char> ready(n, 0);
  std::mutex mu;
  std::condition_variable cv;
  std::atomic<std::size_t> next{0};
  // Each worker takes the next index, runs it on its own Runner and files the
  // row in its slot: no state is shared but the counter and the slots.
  auto work = [&] {
    for (;;) {
      const std::size_t k = next.fetch_add(1);
      if (k >= n) return;
      SweepRow r = runVariant(sp, indices[k], log_dir.empty() ? std::string() : variantLogPath(log_dir, indices[k]));
      {
        std::lock_guard<std::mutex> lk(mu);
        rows[k] = std::move(r);
        ready[k] = 1;
      }
      cv.notify_all();
    }
  };
  // A thread the system refuses (std::system_error) only narrows the pool; with
  // none started the variants run on this thread after the loop below is skipped.
  std::vector<std::thread> pool;
  pool.reserve(jobs);  // before any thread starts: growing it later could throw with threads running
  for (unsigned t = 0; t < jobs; ++t) {
    try {
      pool.emplace_back(work);
    } catch (const std::system_error&) {
      break;
    }
  }
  if (pool.empty()) work();
  std::exception_ptr failure;
  try {
    // Hand the rows on in order, each as soon as it and all before it are in.
    for (std::size_t emitted = 0; emitted < n; ++emitted) {
      {
        std::unique_lock<std::mutex> lk(mu);
        cv.wait(lk, [&] { return ready[emitted] != 0; });
      }
      if (done) done(rows[emitted]);
    }
  } catch (...) {
    failure = std::current_exception();
    next.store(n);  // the workers finish the variant they run and stop
  }
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  return rows;
}

// ---- results.csv ---------------------------------------------------------------

std::string csvHeader(const SweepSpec& sp) {
  std::string h = "index";
  for (const SweepParameter& p : sp.params) h += "," + csvField(p.key);
  for (const std::string& m : sp.metrics) h += "," + csvField(m);
  return h + ",state_hash,error,wall_time_s\n";
}

std::string csvLine(const SweepRow& r) {
  std::string s = std::to_string(r.index);
  for (const std::string& v : r.values) s += "," + csvField(v);
  for (const std::string& m : r.metrics) s += "," + csvField(m);
  return s + "," + r.state_hash + "," + csvField(r.error) + "," + formatFixed(r.wall_time_s, 6) + "\n";
}

}  // namespace fulcrum::scenario
