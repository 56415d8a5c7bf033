// Checked reading of YAML nodes, shared by the scenario loader (load.cpp) and
// the sweep file parser (sweep.cpp): errors name the file, the key path and
// the line, as one ScenarioError (internal header).
#pragma once

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <initializer_list>
#include <set>
#include <string>

#include <yaml-cpp/yaml.h>

#include "fulcrum/engine/numbers.h"
#include "fulcrum/io/log.h"
#include "fulcrum/scenario/scenario.h"

namespace fulcrum::scenario::detail {

// The file being read; fail() throws "<source>: <key>: <msg> (line N)".
struct Ctx {
  std::string source;

  [[noreturn]] void fail(const std::string& key, const std::string& msg, const YAML::Node& n = YAML::Node()) const {
    std::string s = source + ": " + (key.empty() ? "" : key + ": ") + msg;
    if (n.Mark().line >= 0) s += " (line " + std::to_string(n.Mark().line + 1) + ")";
    throw ScenarioError(s);
  }
};

// "a.b" from a key path and a key ("b" at the top level).
inline std::string join(const std::string& a, const std::string& b) { return a.empty() ? b : a + "." + b; }

// What a node is, for an error message.
inline std::string kindName(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null: return "null";
    case YAML::NodeType::Scalar: return "'" + n.Scalar() + "'";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a mapping";
    default: return "nothing";
  }
}

inline void requireMap(const Ctx& c, const YAML::Node& n, const std::string& key) {
  if (!n.IsMap()) c.fail(key, "expected a mapping, got " + kindName(n), n);
}

// Every key of a mapping must be one of `allowed`, and appear once.
inline void checkKeys(const Ctx& c, const YAML::Node& n, const std::string& key,
                      std::initializer_list<const char*> allowed) {
  requireMap(c, n, key);
  std::set<std::string> seen;
  for (const auto& kv : n) {
    const std::string k = kv.first.Scalar();
    bool ok = false;
    for (const char* a : allowed) ok = ok || k == a;
    if (!ok) {
      std::string list;
      for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      c.fail(join(key, k), "unknown key (expected one of: " + list + ")", kv.first);
    }
    if (!seen.insert(k).second) c.fail(join(key, k), "key given twice", kv.first);
  }
}

// A finite number of magnitude <= kMaxMagnitude.
inline double toDouble(const Ctx& c, const YAML::Node& n, const std::string& key) {
  if (!n.IsScalar()) c.fail(key, "expected a number, got " + kindName(n), n);
  const std::string s = n.Scalar();
  double x = 0.0;
  if (parseNumber(s, x) != NumberStatus::Ok || !std::isfinite(x)) c.fail(key, "expected a finite number, got '" + s + "'", n);
  if (std::abs(x) > kMaxMagnitude) c.fail(key, "absurd value " + io::shortest(x) + " (magnitude above 1e9)", n);
  return x;
}

}  // namespace fulcrum::scenario::detail
