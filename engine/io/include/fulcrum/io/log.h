// Simulation logs (.flog), checkpoint files and atomic file writing.
//
// A log is one binary file: a fixed prefix (magic, format version, sizes, model
// hash), a JSON header (scenario, model, engine version, field layout), one
// fixed-size record per physics step and a trailer (record count, whole-run
// hash, how the run ended). The exact byte layout is in docs/logs.md.
//
// Every file here is written to "<path>.tmp", fsync'ed and renamed to <path>
// only when complete: a killed writer leaves no half-file under the final name.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "fulcrum/engine/model.h"
#include "fulcrum/sim/world.h"

namespace fulcrum::io {

// A log or checkpoint that cannot be written or read. what() is one line that
// starts with the file path ("run.flog: truncated at record 12 of 400").
class LogError : public std::runtime_error {
 public:
  explicit LogError(const std::string& what) : std::runtime_error(escapeControlCharacters(what)) {}
};

inline constexpr std::uint32_t kLogFormatVersion = 1;
// 2: + noise generator, 3: + held sensors, 4: + the run's accumulators (run_state)
inline constexpr std::uint32_t kCheckpointFormatVersion = 4;
inline constexpr std::uint64_t kFnvOffset = 1469598103934665603ULL;
// The reader's limits: a log larger than this is refused before it is read
// (the reader holds one record at a time, not the file: the bound only keeps
// a corrupt size from meaning hours of reading), and its step counts must lie
// in [0, kMaxLogSteps] (the scenario format's largest plan).
inline constexpr std::uint64_t kMaxLogBytes = std::uint64_t{1} << 40;  // 1 TiB
inline constexpr std::int64_t kMaxLogSteps = 1000000000;

// "0x" and 16 lower-case hex digits.
std::string hex64(std::uint64_t x);
// The same text written in place, without allocating: out holds kHex64Size chars ("0x" + 16 digits + NUL).
inline constexpr std::size_t kHex64Size = 19;
void hex64(std::uint64_t x, char* out);

// FNV-1a over the resolved numbers of a model: name, base kind, sizes, tree,
// joint placements, axes, inertias, limits, armature, damping, frames, world
// inertia and gravity (exact bits of every double).
std::uint64_t modelHash(const Model& model);
// The model hash of a log: FNV-1a over the URDF file bytes, seeded with modelHash.
std::uint64_t modelFileHash(const std::string& urdf_bytes, const Model& model);

// Writes a file atomically: "<path>.tmp" is written, fsync'ed, renamed to path,
// and the directory fsync'ed. Destroyed without commit(), the .tmp is removed.
class AtomicFile {
 public:
  explicit AtomicFile(std::string path);  // throws LogError
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  void write(const void* data, std::size_t n);  // buffered; throws LogError
  void commit();                                // throws LogError
  const std::string& path() const { return path_; }
  std::uint64_t bytesWritten() const { return written_; }

 private:
  void flushBuffer();
  std::string path_, tmp_;
  int fd_ = -1;
  std::vector<char> buf_;
  std::uint64_t written_ = 0;
  bool committed_ = false;
};

void writeFileAtomic(const std::string& path, const std::string& bytes);

// ---- record layout ---------------------------------------------------------

enum class FieldType : unsigned char { F64 = 0, I64 = 1, U64 = 2 };
const char* fieldTypeName(FieldType t);

// One 8-byte scalar of a record. `name` is the signal name (docs/logs.md,
// e.g. "q.knee", "ft.left_sole.fz"); `label` a readable description for
// messages ("v[joint 'knee']").
struct LogField {
  std::string name;
  FieldType type = FieldType::F64;
  std::string label;
};

class LogLayout {
 public:
  LogLayout() = default;
  // The record layout for a world. ext_bodies are the bodies that may receive
  // an external wrench (one 6-vector each per record); ext_names their links.
  static LogLayout forWorld(const sim::World& world, const std::vector<int>& ext_bodies,
                            const std::vector<std::string>& ext_names);
  // From a header's "fields" array (JSON text); throws std::invalid_argument
  // when malformed.
  static LogLayout fromJson(const std::string& fields_json);

  const std::vector<LogField>& fields() const { return fields_; }
  std::size_t size() const { return fields_.size(); }
  std::size_t recordBytes() const { return 8 * fields_.size(); }
  int index(const std::string& name) const;  // -1 when absent
  std::string toJson() const;  // the "fields" array as JSON text
  bool sameNamesAndTypes(const LogLayout& o) const;
  void add(LogField f);

  // Where the named groups are (from the field names, docs/logs.md): the
  // world's q and v entries ("q.*", "v.*", in state order) and the external
  // wrenches ("ext.<link>.tx" .. ".fz", six each). The field of q entry k,
  // v entry k, and the first of wrench e; std::out_of_range beyond them.
  int nq() const { return nq_; }
  int nv() const { return nv_; }
  std::size_t numExternal() const { return ext_first_.size(); }
  int qField(int k) const;
  int vField(int k) const;
  int externalField(std::size_t e) const;
  // The number of fields a world's record has (the one count: forWorld makes
  // it, fill checks it).
  static std::size_t fieldCount(const sim::World& world, std::size_t ext_bodies);

  // Writes the record of the world's current state (after a step). ext holds
  // the wrench applied during that step to each ext body (world axes, about
  // the body's origin). `out` has recordBytes() bytes. Does not allocate.
  void fill(const sim::World& world, const std::vector<Force>& ext, unsigned char* out) const;
  // The same with the world's stateHash() already computed by the caller.
  void fill(const sim::World& world, const std::vector<Force>& ext, unsigned char* out, std::uint64_t state_hash) const;

 private:
  std::vector<LogField> fields_;
  std::size_t ext_count_ = 0;
  int q_first_ = -1, nq_ = 0, v_first_ = -1, nv_ = 0;
  std::vector<int> ext_first_;
};

// The per-step state hash is always the last field of a record ("hash").
std::uint64_t recordHash(const unsigned char* record, std::size_t record_bytes);

// ---- writer / reader -------------------------------------------------------

class LogWriter {
 public:
  // `header_json` (the text of a JSON object) is completed with format,
  // format_version, engine_version, record_size and fields, then written.
  // Throws LogError (also when header_json is not a JSON object).
  LogWriter(const std::string& path, const std::string& header_json, const LogLayout& layout,
            std::uint64_t model_hash);
  void append(const unsigned char* record);
  // Writes the trailer and renames the file into place. error empty: the run
  // completed; otherwise it stopped on that error after the last record.
  void finish(const std::string& error = "");

  long records() const { return records_; }
  std::uint64_t runHash() const { return run_hash_; }
  std::uint64_t bytesWritten() const { return file_.bytesWritten(); }
  const std::string& path() const { return file_.path(); }

 private:
  AtomicFile file_;
  std::size_t record_bytes_;
  long records_ = 0;
  std::uint64_t run_hash_ = kFnvOffset;
};

class LogSource;  // where a LogReader's bytes are (a file, or bytes in memory)

// Reads a log record by record: the prefix, header and trailer are held, the
// records are read from the file when asked for (memory does not grow with
// the log's length). Not for concurrent use from several threads (one record
// buffer); copies share the open file.
class LogReader {
 public:
  // Opens and validates the file (magic, version, sizes, header, trailer,
  // record steps, whole-run hash: one streaming pass). Throws LogError.
  explicit LogReader(const std::string& path);
  // The same checks on bytes already in memory; `source` names them in errors.
  LogReader(const std::string& source, std::vector<unsigned char> bytes);

  const std::string& path() const { return path_; }
  // The header as JSON text (parse it with any JSON library).
  const std::string& header() const { return header_; }
  // A string member of the header ("" when absent or not a string); a number
  // member as its JSON text.
  std::string headerString(const std::string& key) const;
  const LogLayout& layout() const { return layout_; }
  std::uint64_t modelHash() const { return model_hash_; }
  long numRecords() const { return records_; }
  long firstStep() const { return first_step_; }  // step of record 0
  std::uint64_t runHash() const { return run_hash_; }
  bool completed() const { return error_.empty(); }
  const std::string& error() const { return error_; }  // why the run stopped
  std::uint64_t recordOffset(long i) const { return data_offset_ + static_cast<std::uint64_t>(i) * layout_.recordBytes(); }

  // Record i's recordBytes() bytes, valid until the next call on this reader
  // (or a copy of it). Throws LogError when the file cannot be read.
  const unsigned char* record(long i) const;
  std::uint64_t bits(long i, int field) const;
  double f64(long i, int field) const;
  std::int64_t i64(long i, int field) const;
  // Field value as text: shortest round-trip decimal for f64, integers as such.
  std::string text(long i, int field) const;

  // Named fields of record i (the layout's, docs/logs.md): the step, the
  // world's q entry k and v entry k (bits and value), external wrench e (of
  // layout().numExternal(), world axes about the body origin) and the state
  // hash. Throw std::out_of_range for an entry the layout does not have.
  std::int64_t step(long i) const { return i64(i, 0); }
  std::uint64_t qBits(long i, int k) const { return bits(i, layout_.qField(k)); }
  double q(long i, int k) const { return f64(i, layout_.qField(k)); }
  double v(long i, int k) const { return f64(i, layout_.vField(k)); }
  Force external(long i, std::size_t e) const;
  std::uint64_t stateHash(long i) const { return bits(i, static_cast<int>(layout_.size()) - 1); }

 private:
  void parse();

  std::string path_;
  std::shared_ptr<const LogSource> src_;
  mutable std::vector<unsigned char> rec_;
  mutable long rec_index_ = -1;
  std::string header_;
  LogLayout layout_;
  std::uint64_t model_hash_ = 0, run_hash_ = 0;
  std::uint64_t data_offset_ = 0;
  long records_ = 0, first_step_ = 1;
  std::string error_;
};

// ---- checkpoints -----------------------------------------------------------

struct Checkpoint {
  sim::SimState state;
  std::uint64_t model_hash = 0;     // modelFileHash of the model it was taken with
  std::uint64_t scenario_hash = 0;  // scenarioHash of the scenario it was taken in
  std::uint64_t state_hash = 0;     // World::stateHash() when it was taken
  // What a run has accumulated up to the checkpoint beyond the World's state:
  // the whole-run hash and the metric accumulators of `fulcrum run`, as 8-byte
  // words in the scenario library's layout (docs/logs.md). Empty for a
  // checkpoint taken outside a run with outputs (C API, Python).
  std::vector<std::uint64_t> run_state;
};

std::string encodeCheckpoint(const Checkpoint& c);
// `source` names the bytes in errors (a path). Throws LogError.
Checkpoint decodeCheckpoint(const std::string& bytes, const std::string& source);
void writeCheckpoint(const std::string& path, const Checkpoint& c);  // atomic
Checkpoint readCheckpoint(const std::string& path);

// Bytes <-> lower-case hex text (for checkpoints embedded in log headers).
std::string toHex(const std::string& bytes);
std::string fromHex(const std::string& hex);  // throws std::invalid_argument

// Shortest decimal text that reads back as the same double.
std::string shortest(double x);

// A message as one line: line breaks and tabs become spaces, runs of spaces
// collapse, trailing spaces go (what the CLI prints and the bindings raise).
std::string oneLine(std::string s);

}  // namespace fulcrum::io
