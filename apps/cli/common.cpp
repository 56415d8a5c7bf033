#include "common.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "fulcrum/io/log.h"
#include "fulcrum/engine/model.h"
#include "fulcrum/robots/urdf_loader.h"

namespace fulcrum::cli {

namespace {
constexpr std::uintmax_t kMaxFileBytes = std::uintmax_t{512} << 20;  // 512 MiB
}

std::string oneLine(std::string s) { return io::oneLine(std::move(s)); }

std::string dataDir() {
  if (const char* env = std::getenv("FULCRUM_DATA_DIR"); env && *env) return env;
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return "share/fulcrum";
  return (exe.parent_path() / ".." / "share" / "fulcrum").lexically_normal().string();
}

std::string dataPath(const std::string& relative) { return dataDir() + "/" + relative; }

std::string fmt(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  // The shortest %g text that reads back exactly, without an exponent for
  // numbers below 1e6 ("400", not "4e+02"); locale-independent (to_chars/from_chars).
  const int digits = std::fabs(x) >= 1.0 && std::fabs(x) < 1e6 ? static_cast<int>(std::floor(std::log10(std::fabs(x)))) + 1 : 1;
  std::string s;
  for (int prec = digits; prec <= 17; ++prec) {
    s = formatGeneral(x, prec);
    double back = 0.0;
    if (parseNumber(s, back) == NumberStatus::Ok && back == x) break;
  }
  return s;
}

std::string readFile(const std::string& path, const std::string& what) {
  namespace fs = std::filesystem;
  if (path.empty()) throw InputError("(empty path): no " + what + " given");
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) {
    const std::string reason = ec && ec != std::errc::no_such_file_or_directory ? ec.message()
                                                                               : "no such file";
    throw InputError(path + ": cannot open " + what + ": " + reason);
  }
  if (fs::is_directory(st)) throw InputError(path + ": cannot read " + what + ": it is a directory");
  if (!fs::is_regular_file(st)) throw InputError(path + ": cannot read " + what + ": not a regular file");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (!ec && size > kMaxFileBytes)
    throw InputError(path + ": " + what + " is too large (" + std::to_string(size) + " bytes)");

  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int err = errno;
    throw InputError(path + ": cannot read " + what + ": " + (err ? std::strerror(err) : "open failed"));
  }
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError(path + ": cannot read " + what + ": read error");
  return text;
}

LoadedModel loadModel(const std::string& path, bool floating, const ModelLoadOptions& load) {
  const std::string xml = readFile(path, "URDF file");
  if (xml.find_first_not_of(" \t\r\n") == std::string::npos)
    throw InputError(path + ": URDF file is empty");
  try {
    robots::UrdfResult r = robots::loadUrdfString(xml, path, robots::UrdfOptions::with(floating, load));
    return LoadedModel{std::move(r.model), std::move(r.warnings)};
  } catch (const ModelError& e) {
    std::string msg = oneLine(e.what());
    if (msg.rfind(path, 0) != 0) msg = path + ": " + msg;
    throw InputError(msg);
  }
}

// The inertia-policy flags of every command that loads a URDF.
void addModelLoadFlags(CLI::App* cmd, ModelLoadOptions& o) {
  cmd->add_flag("--strict-inertia", o.strict_inertia,
                "Refuse what the inertia policy would load with a warning (docs/conventions.md)");
  cmd->add_flag("--balance-inertia", o.balance_inertia,
                "Set principal moments that violate the triangle inequality to their mean (as MuJoCo's balanceinertia)");
  cmd->add_flag("--weld-massless", o.weld_massless, "Weld joints that move no inertia");
  cmd->add_option("--massless-armature", o.massless_armature, "Give joints that move no inertia this armature [kg m^2]")
      ->check(CLI::Validator(
          [](std::string& text) {
            double x = 0.0;
            if (parseNumber(text, x) != NumberStatus::Ok || !std::isfinite(x) || x < 0.0)
              return "expected a finite number >= 0, got '" + text + "'";
            return std::string();
          },
          "X >= 0"));
}

std::string inertiaFlags(const InertiaPolicy& p) {
  std::string s;
  auto add = [&](const std::string& f) { s += (s.empty() ? "" : " ") + f; };
  if (p.strict_inertia) add("--strict-inertia");
  if (p.balance_inertia) add("--balance-inertia");
  if (p.weld_massless) add("--weld-massless");
  if (p.massless_armature > 0.0) add("--massless-armature " + fmt(p.massless_armature));
  return s;
}

void writeOutputFile(const std::string& path, const std::string& text) {
  try {
    io::writeFileAtomic(path, text);
  } catch (const io::LogError& e) {
    std::string why = e.what();
    if (why.rfind(path + ": ", 0) == 0) why = why.substr(path.size() + 2);
    throw InputError(path + ": cannot write output file: " + why);
  }
}

}  // namespace fulcrum::cli
