// Shared pieces of the `fulcrum` command-line tool: error kinds (and so exit
// statuses), file reading and model loading.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "fulcrum/engine/model.h"
#include "fulcrum/engine/numbers.h"

namespace fulcrum::cli {

// Exit statuses (docs/cli.md).
inline constexpr int kExitOk = 0;
inline constexpr int kExitBadInput = 1;  // a file or its content is wrong
inline constexpr int kExitBadUsage = 2;  // the command line is wrong

// A bad file or bad content. what() is one line that starts with the file path.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& what) : std::runtime_error(escapeControlCharacters(what)) {}
};

// A bad command line that the option parser could not catch.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Reads a whole file. Throws InputError "<path>: <reason>" when it does not
// exist, is not a regular file or cannot be read. `what` says what the file
// is for ("URDF file", "input file").
std::string readFile(const std::string& path, const std::string& what);

// The loader's inertia policy (docs/conventions.md, "Inertia policy"), set by
// --strict-inertia, --balance-inertia, --weld-massless, --massless-armature X.
using ModelLoadOptions = InertiaPolicy;

// Adds --strict-inertia, --balance-inertia, --weld-massless and
// --massless-armature X to a command that loads a URDF.
void addModelLoadFlags(CLI::App* cmd, ModelLoadOptions& o);
// The flags that give a policy, as one would type them ("" for the default).
std::string inertiaFlags(const InertiaPolicy& p);

// Writes an output file completely or not at all (fulcrum::io::writeFileAtomic:
// a temporary file, fsync, rename). Throws InputError "<path>: cannot write
// output file: <why>".
void writeOutputFile(const std::string& path, const std::string& text);

struct LoadedModel {
  Model model;
  std::vector<std::string> warnings;
};

// Loads a URDF (checking first that the file is there and readable). Every
// failure becomes an InputError whose message starts with the path.
LoadedModel loadModel(const std::string& path, bool floating, const ModelLoadOptions& load = {});

// The data folder: $FULCRUM_DATA_DIR, else <folder of the executable>/../share/fulcrum
// (an installed prefix's, or the build tree's, which links to the sources).
std::string dataDir();
// dataDir() + "/" + relative.
std::string dataPath(const std::string& relative);

// Shortest text that reads back as the same double ("1e+300", "0.1", "nan").
std::string fmt(double x);

// Replaces line breaks and tabs by spaces and trims, so a message is one line.
std::string oneLine(std::string s);

}  // namespace fulcrum::cli
