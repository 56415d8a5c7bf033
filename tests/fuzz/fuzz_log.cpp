// The log reader, then what `fulcrum log-csv` and `fulcrum replay` do with a
// log that reads. Invariant: bytes either read or throw LogError with a
// one-line message; every field of every record of a log that reads has a
// text; a log that reads either replays or is refused with InputError (a
// difference is reported on stdout, status 1). The fuzz build skips the
// whole-run hash (FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION), so mutated
// records reach the replay.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "../../apps/cli/common.h"
#include "../../apps/cli/sim_commands.h"
#include "fulcrum/io/log.h"
#include "fuzz_common.h"

using namespace fulcrum;

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  if (chdir(fuzz::assetsDir().c_str()) != 0) fuzz::finding("cannot enter the assets folder " + fuzz::assetsDir());
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* bytes, std::size_t size) {
  std::vector<unsigned char> b(bytes, bytes + size);
  try {
    const io::LogReader log("fuzz.flog", std::move(b));
    std::size_t chars = 0;
    for (long i = 0; i < log.numRecords(); ++i)
      for (std::size_t f = 0; f < log.layout().size(); ++f) chars += log.text(i, static_cast<int>(f)).size();
    if (log.numRecords() > 0 && chars == 0) fuzz::finding("records without text");
    try {
      const int status = cli::replayLog(log);
      if (status != 0 && status != 1) fuzz::finding("replay returned " + std::to_string(status));
    } catch (const cli::InputError& e) {
      fuzz::checkMessage("replay", e.what());
    }
  } catch (const io::LogError& e) {
    fuzz::checkMessage("LogReader", e.what());
  }
  return 0;
}
