// Runs the `fulcrum` binary (path FULCRUM_CLI) as a subprocess for the CLI
// tests: captures stdout, stderr and how it ended.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace fulcrum::test {

struct CliRun {
  bool exited = false;   // ended by exit() (not by a signal)
  int status = -1;       // exit status when exited
  int signal = 0;        // terminating signal otherwise
  std::string out, err;

  // The stderr lines (without their '\n').
  std::vector<std::string> errLines() const {
    std::vector<std::string> lines;
    std::istringstream in(err);
    for (std::string l; std::getline(in, l);) lines.push_back(l);
    return lines;
  }
};

inline std::string shellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// A scratch folder for this test process, removed when the process exits.
struct ScratchDir {
  std::filesystem::path path;
  ScratchDir() : path(std::filesystem::temp_directory_path() / ("fulcrum_cli_test_" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(path);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
};

inline const std::filesystem::path& scratchDir() {
  static const ScratchDir dir;
  return dir.path;
}

// A fresh path in the scratch folder (unique within the process).
inline std::string scratchFile(const std::string& stem) {
  static std::atomic<int> counter{0};
  return (scratchDir() / (std::to_string(counter++) + "_" + stem)).string();
}

inline std::string writeScratch(const std::string& stem, const std::string& content) {
  const std::string path = scratchFile(stem);
  std::ofstream(path, std::ios::binary) << content;
  return path;
}

inline std::string readWhole(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs FULCRUM_CLI with the arguments (stdin from /dev/null, killed after
// `timeout_s` seconds so a hang fails the test instead of blocking it).
// With `cwd`, it runs in that folder. $FULCRUM_TEST_TIME_SCALE (an integer,
// default 1) multiplies the timeout: the sanitizer build runs it 5x longer.
inline CliRun runCli(const std::vector<std::string>& args, int timeout_s = 120, const std::string& cwd = "") {
  if (const char* s = std::getenv("FULCRUM_TEST_TIME_SCALE"); s && std::atoi(s) > 1) timeout_s *= std::atoi(s);
  const std::string err_path = scratchFile("stderr.txt");
  std::string cmd = (cwd.empty() ? std::string() : "cd " + shellQuote(cwd) + " && ") + "timeout -s KILL " + std::to_string(timeout_s) + " " + shellQuote(FULCRUM_CLI);
  for (const std::string& a : args) cmd += " " + shellQuote(a);
  cmd += " </dev/null 2>" + shellQuote(err_path);
  CliRun r;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (!pipe) {
    ADD_FAILURE() << "popen failed for: " << cmd;
    return r;
  }
  char buf[65536];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, pipe)) > 0;) r.out.append(buf, n);
  const int st = ::pclose(pipe);
  // The shell runs `timeout`, which passes the child's status through, or
  // exits 128 + 9 when it had to kill it; a child killed by a signal makes
  // the shell exit 128 + signal.
  if (st != -1 && WIFEXITED(st)) {
    const int code = WEXITSTATUS(st);
    if (code > 128) {
      r.signal = code - 128;
    } else {
      r.exited = true;
      r.status = code;
    }
  } else if (st != -1 && WIFSIGNALED(st)) {
    r.signal = WTERMSIG(st);
  }
  r.err = readWhole(err_path);
  std::filesystem::remove(err_path);
  return r;
}

}  // namespace fulcrum::test
