#include "fulcrum/io/log.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "fulcrum/version.h"

static_assert(std::endian::native == std::endian::little,
              "Fulcrum logs are little-endian and written with memcpy: port the byte order first");
static_assert(sizeof(double) == 8 && sizeof(long) == 8, "logs need 8-byte doubles and longs");

namespace fulcrum::io {

using namespace fulcrum::sim;

namespace {

constexpr char kLogMagic[8] = {'F', 'U', 'L', 'C', 'R', 'L', 'O', 'G'};
constexpr char kTrailerMagic[8] = {'F', 'L', 'O', 'G', 'T', 'R', 'L', 'R'};
constexpr char kEndMagic[8] = {'F', 'L', 'O', 'G', 'E', 'N', 'D', '\n'};
constexpr char kCheckpointMagic[8] = {'F', 'U', 'L', 'C', 'R', 'C', 'K', 'P'};
constexpr std::size_t kPrefixBytes = 40;
constexpr std::size_t kTrailerFixedBytes = 48;  // trailer without the error text

std::string errnoText(int err) { return err ? std::strerror(err) : "unknown error"; }

// Little-endian appends / reads (the host is little-endian: static_assert above).
template <class T>
void put(std::string& out, T x) {
  char b[sizeof(T)];
  std::memcpy(b, &x, sizeof(T));
  out.append(b, sizeof(T));
}

template <class T>
T get(const unsigned char* p) {
  T x;
  std::memcpy(&x, p, sizeof(T));
  return x;
}

void store(unsigned char*& p, double x) {
  std::memcpy(p, &x, 8);
  p += 8;
}
void storeInt(unsigned char*& p, std::int64_t x) {
  std::memcpy(p, &x, 8);
  p += 8;
}

void hashString(std::uint64_t& h, const std::string& s) {
  const std::uint64_t n = s.size();
  h = fnv1a(&n, 8, h);
  h = fnv1a(s.data(), s.size(), h);
}
void hashDoubles(std::uint64_t& h, const double* x, std::size_t n) { h = fnv1a(x, 8 * n, h); }
void hashInt(std::uint64_t& h, std::int64_t x) { h = fnv1a(&x, 8, h); }
void hashTransform(std::uint64_t& h, const Transform& X) {
  hashDoubles(h, X.R.data(), 9);
  hashDoubles(h, X.p.data(), 3);
}
void hashInertia(std::uint64_t& h, const Inertia& I) {
  hashDoubles(h, &I.m, 1);
  hashDoubles(h, I.c.data(), 3);
  hashDoubles(h, I.Ic.data(), 9);
}

}  // namespace

void hex64(std::uint64_t x, char* out) {
  static constexpr char digits[] = "0123456789abcdef";
  out[0] = '0';
  out[1] = 'x';
  for (int k = 0; k < 16; ++k) out[2 + k] = digits[(x >> (60 - 4 * k)) & 0xf];
  out[18] = '\0';
}

std::string hex64(std::uint64_t x) {
  char b[kHex64Size];
  hex64(x, b);
  return b;
}

std::string oneLine(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    if (c == ' ' && (out.empty() || out.back() == ' ')) continue;
    out.push_back(c);
  }
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

std::string shortest(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char b[64];
  const auto r = std::to_chars(b, b + sizeof b, x);
  return std::string(b, r.ptr);
}

std::uint64_t modelHash(const Model& m) {
  std::uint64_t h = kFnvOffset;
  hashString(h, m.name);
  hashInt(h, m.floating ? 1 : 0);
  for (int x : {m.nb, m.nq, m.nv, m.njoints}) hashInt(h, x);
  for (int b = 0; b < m.nb; ++b) {
    hashInt(h, m.parent[b]);
    hashInt(h, static_cast<int>(m.jtype[b]));
    hashTransform(h, m.Xtree[b]);
    hashDoubles(h, m.axis[b].data(), 3);
    hashInertia(h, m.inertia[b]);
    hashInt(h, m.q_idx[b]);
    hashInt(h, m.v_idx[b]);
    hashString(h, m.body_names[b]);
  }
  for (int j = 0; j < m.njoints; ++j) {
    hashString(h, m.joint_names[j]);
    hashInt(h, static_cast<int>(m.joint_types[j]));
    const JointLimits& L = m.limits[j];
    for (double x : {L.lower, L.upper, L.velocity, L.effort}) hashDoubles(h, &x, 1);
    hashInt(h, m.joint_body[j]);
  }
  hashDoubles(h, m.armature.data(), m.armature.size());
  hashDoubles(h, m.damping.data(), m.damping.size());
  hashInt(h, static_cast<std::int64_t>(m.frames.size()));
  for (const Frame& f : m.frames) {
    hashString(h, f.name);
    hashInt(h, f.body);
    hashInt(h, static_cast<int>(f.kind));
    hashTransform(h, f.placement);
  }
  hashInertia(h, m.worldInertia());
  hashDoubles(h, m.gravity.data(), 3);
  return h;
}

std::uint64_t modelFileHash(const std::string& urdf_bytes, const Model& model) {
  return fnv1a(urdf_bytes.data(), urdf_bytes.size(), modelHash(model));
}

// ---- AtomicFile --------------------------------------------------------------

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)), tmp_(path_ + ".tmp") {
  if (path_.empty()) throw LogError("(empty path): no output file given");
  fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw LogError(path_ + ": cannot write " + tmp_ + ": " + errnoText(errno));
  buf_.reserve(1 << 20);
}

AtomicFile::~AtomicFile() {
  if (fd_ >= 0) ::close(fd_);
  if (!committed_) ::unlink(tmp_.c_str());
}

void AtomicFile::flushBuffer() {
  std::size_t done = 0;
  while (done < buf_.size()) {
    const ssize_t n = ::write(fd_, buf_.data() + done, buf_.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw LogError(path_ + ": write failed: " + errnoText(errno));
    }
    done += static_cast<std::size_t>(n);
  }
  buf_.clear();
}

void AtomicFile::write(const void* data, std::size_t n) {
  if (fd_ < 0) throw LogError(path_ + ": write after commit");
  const char* p = static_cast<const char*>(data);
  if (buf_.size() + n > buf_.capacity()) flushBuffer();
  if (n >= buf_.capacity()) {
    buf_.assign(p, p + n);
    flushBuffer();
  } else {
    buf_.insert(buf_.end(), p, p + n);
  }
  written_ += n;
}

void AtomicFile::commit() {
  if (fd_ < 0) throw LogError(path_ + ": committed twice");
  flushBuffer();
  if (::fsync(fd_) != 0) throw LogError(path_ + ": fsync failed: " + errnoText(errno));
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) throw LogError(path_ + ": close failed: " + errnoText(errno));
  if (::rename(tmp_.c_str(), path_.c_str()) != 0)
    throw LogError(path_ + ": cannot rename " + tmp_ + " into place: " + errnoText(errno));
  committed_ = true;
  // Make the rename itself durable.
  std::string dir = std::filesystem::path(path_).parent_path().string();
  if (dir.empty()) dir = ".";
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

void writeFileAtomic(const std::string& path, const std::string& bytes) {
  AtomicFile f(path);
  f.write(bytes.data(), bytes.size());
  f.commit();
}

// ---- layout ------------------------------------------------------------------

const char* fieldTypeName(FieldType t) {
  switch (t) {
    case FieldType::F64: return "f64";
    case FieldType::I64: return "i64";
    case FieldType::U64: return "u64";
  }
  return "?";
}

LogLayout LogLayout::forWorld(const World& w, const std::vector<int>& ext_bodies,
                              const std::vector<std::string>& ext_names) {
  if (ext_bodies.size() != ext_names.size()) throw std::invalid_argument("log layout: ext_bodies and ext_names differ in size");
  const Model& m = w.model();
  LogLayout L;
  auto add = [&L](std::string name, FieldType type = FieldType::F64, std::string label = "") {
    if (label.empty()) label = name;
    L.add(LogField{std::move(name), type, std::move(label)});
  };
  add("step", FieldType::I64);
  add("t");
  // Labels as World's divergence messages name the entries: q[joint 'knee'].
  for (int k = 0; k < m.nq; ++k) add(m.coordinateSignal(k, false), FieldType::F64, "q[" + m.coordinateName(k, false) + "]");
  for (int k = 0; k < m.nv; ++k) add(m.coordinateSignal(k, true), FieldType::F64, "v[" + m.coordinateName(k, true) + "]");
  add("sensor.t");
  for (int j = 0; j < m.njoints; ++j) add("enc.q." + m.joint_names[j]);
  for (int j = 0; j < m.njoints; ++j) add("enc.v." + m.joint_names[j]);
  if (m.floating)
    for (const char* c : {"qw", "qx", "qy", "qz", "wx", "wy", "wz"}) add(std::string("imu.") + c);
  for (const Sole& s : w.contact().soles()) {
    const std::string& n = s.spec.name;
    for (const char* c : {"tx", "ty", "tz", "fx", "fy", "fz", "fn"}) add("ft." + n + "." + c);
    for (const char* c : {"x", "y", "wx", "wy", "wz"}) add("zmp." + n + "." + c);
    add("zmp." + n + ".valid", FieldType::U64);
    add("contact." + n + ".points", FieldType::U64);
    add("contact." + n + ".sliding", FieldType::U64);
  }
  for (const ActuatorSpec& a : w.actuators()) add("cmd." + a.joint);
  for (const ActuatorSpec& a : w.actuators()) add("cmd_rate." + a.joint);
  for (int j = 0; j < m.njoints; ++j) add("tau." + m.joint_names[j]);
  for (std::size_t e = 0; e < ext_bodies.size(); ++e) {
    if (ext_bodies[e] < 0 || ext_bodies[e] >= m.nb) throw std::invalid_argument("log layout: external body out of range");
    for (const char* c : {"tx", "ty", "tz", "fx", "fy", "fz"}) add("ext." + ext_names[e] + "." + c);
  }
  // Collision geometry: per geometry its touching slots, deepest penetration
  // and total force from the ground (world axes).
  for (const Geometry& g : w.contact().geometries()) {
    const std::string n = "geom." + g.spec.name + ".";
    add(n + "points", FieldType::U64);
    add(n + "depth");
    for (const char* c : {"fx", "fy", "fz"}) add(n + c);
  }
  add("hash", FieldType::U64, "state hash");
  L.ext_count_ = ext_bodies.size();
  if (L.size() != fieldCount(w, ext_bodies.size())) throw std::logic_error("log layout: fieldCount disagrees with forWorld");
  return L;
}

std::size_t LogLayout::fieldCount(const World& w, std::size_t ext_bodies) {
  const Model& m = w.model();
  const std::size_t per_sole = 7 + 5 + 3;  // ft.*, zmp.* (x, y, wx, wy, wz), zmp valid, contact points, sliding
  return 2 + m.nq + m.nv + 1 + 2 * m.njoints + (m.floating ? 7 : 0) + per_sole * w.contact().soles().size() +
         2 * w.actuators().size() + m.njoints + 6 * ext_bodies + 5 * w.contact().geometries().size() + 1;
}

void LogLayout::add(LogField f) {
  const int at = static_cast<int>(fields_.size());
  auto group = [&](const char* prefix, int& first, int& n) {
    if (f.name.rfind(prefix, 0) != 0) return;
    if (first < 0) first = at;
    if (first + n == at) ++n;  // contiguous entries only
  };
  group("q.", q_first_, nq_);
  group("v.", v_first_, nv_);
  if (f.name.rfind("ext.", 0) == 0 && f.name.size() > 7 && f.name.compare(f.name.size() - 3, 3, ".tx") == 0)
    ext_first_.push_back(at);
  fields_.push_back(std::move(f));
}

int LogLayout::qField(int k) const {
  if (k < 0 || k >= nq_) throw std::out_of_range("log layout: no q entry " + std::to_string(k));
  return q_first_ + k;
}
int LogLayout::vField(int k) const {
  if (k < 0 || k >= nv_) throw std::out_of_range("log layout: no v entry " + std::to_string(k));
  return v_first_ + k;
}
int LogLayout::externalField(std::size_t e) const {
  if (e >= ext_first_.size()) throw std::out_of_range("log layout: no external wrench " + std::to_string(e));
  return ext_first_[e];
}

namespace {

LogLayout layoutFromJson(const nlohmann::ordered_json& fields);

}  // namespace

LogLayout LogLayout::fromJson(const std::string& fields_json) {
  nlohmann::ordered_json fields;
  try {
    fields = nlohmann::ordered_json::parse(fields_json);
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string("'fields' is not valid JSON (") + e.what() + ")");
  }
  return layoutFromJson(fields);
}

namespace {

LogLayout layoutFromJson(const nlohmann::ordered_json& fields) {
  if (!fields.is_array() || fields.empty()) throw std::invalid_argument("'fields' is not a non-empty array");
  LogLayout L;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    const auto& f = fields[i];
    if (!f.is_object() || !f.contains("name") || !f.contains("type") || !f["name"].is_string() || !f["type"].is_string())
      throw std::invalid_argument("field " + std::to_string(i) + " is not {\"name\": ..., \"type\": ...}");
    const std::string type = f["type"].get<std::string>();
    FieldType t;
    if (type == "f64") t = FieldType::F64;
    else if (type == "i64") t = FieldType::I64;
    else if (type == "u64") t = FieldType::U64;
    else throw std::invalid_argument("field " + std::to_string(i) + " has unknown type '" + type + "'");
    const std::string name = f["name"].get<std::string>();
    L.add(LogField{name, t, name});
  }
  if (L.fields().front().name != "step" || L.fields().front().type != FieldType::I64)
    throw std::invalid_argument("the first field is not 'step' (i64)");
  if (L.fields().back().name != "hash" || L.fields().back().type != FieldType::U64)
    throw std::invalid_argument("the last field is not 'hash' (u64)");
  return L;
}

}  // namespace

int LogLayout::index(const std::string& name) const {
  for (std::size_t i = 0; i < fields_.size(); ++i)
    if (fields_[i].name == name) return static_cast<int>(i);
  return -1;
}

std::string LogLayout::toJson() const {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (const LogField& f : fields_) a.push_back({{"name", f.name}, {"type", fieldTypeName(f.type)}});
  return a.dump();
}

bool LogLayout::sameNamesAndTypes(const LogLayout& o) const {
  if (fields_.size() != o.fields_.size()) return false;
  for (std::size_t i = 0; i < fields_.size(); ++i)
    if (fields_[i].name != o.fields_[i].name || fields_[i].type != o.fields_[i].type) return false;
  return true;
}

void LogLayout::fill(const World& w, const std::vector<Force>& ext, unsigned char* out) const {
  fill(w, ext, out, w.stateHash());
}

void LogLayout::fill(const World& w, const std::vector<Force>& ext, unsigned char* out, std::uint64_t state_hash) const {
  const Model& m = w.model();
  // The record this world makes, counted before anything is written: a layout
  // made for another world must not write past `out`.
  const std::size_t fields = fieldCount(w, ext_count_);
  if (8 * fields != recordBytes())
    throw std::logic_error("log layout: this world's record has " + std::to_string(fields) + " fields, the layout " +
                           std::to_string(size()));
  const SimState& s = w.state();
  const SensorReadings& r = w.sensors();
  unsigned char* p = out;
  storeInt(p, s.step);
  store(p, s.t);
  for (int k = 0; k < m.nq; ++k) store(p, s.q[k]);
  for (int k = 0; k < m.nv; ++k) store(p, s.v[k]);
  store(p, r.t);
  for (int j = 0; j < m.njoints; ++j) store(p, r.q[j]);
  for (int j = 0; j < m.njoints; ++j) store(p, r.v[j]);
  if (m.floating) {
    store(p, r.base_orientation.w());
    store(p, r.base_orientation.x());
    store(p, r.base_orientation.y());
    store(p, r.base_orientation.z());
    for (int c = 0; c < 3; ++c) store(p, r.base_angular_velocity[c]);
  }
  const auto& soles = w.contact().soles();
  for (std::size_t k = 0; k < soles.size(); ++k) {
    const ForceTorqueReading& ft = r.ft[k];
    for (int c = 0; c < 6; ++c) store(p, ft.wrench_sensor.m[c]);
    store(p, ft.normal_force);
    store(p, ft.zmp_sole.x());
    store(p, ft.zmp_sole.y());
    for (int c = 0; c < 3; ++c) store(p, ft.zmp_world[c]);
    storeInt(p, ft.valid_zmp ? 1 : 0);
    std::int64_t touching = 0, sliding = 0;
    for (std::size_t i = 0; i < soles[k].points.size(); ++i) {
      const PointContact st = s.contact[soles[k].first_point + i].status;
      touching += st != PointContact::Lifted;
      sliding += st == PointContact::Sliding;
    }
    storeInt(p, touching);
    storeInt(p, sliding);
  }
  for (double x : s.commands.value) store(p, x);
  for (double x : s.commands.rate) store(p, x);
  const VecX& tau = w.jointTorques();
  for (int j = 0; j < m.njoints; ++j) store(p, tau[m.jointV(j)]);
  for (std::size_t e = 0; e < ext_count_; ++e)
    for (int c = 0; c < 6; ++c) store(p, e < ext.size() ? ext[e].m[c] : 0.0);
  for (std::size_t g = 0; g < w.contact().geometries().size(); ++g) {
    const World::GeometryTouch t = w.geometryTouch(static_cast<int>(g));
    storeInt(p, t.slots);
    store(p, t.depth);
    for (int c = 0; c < 3; ++c) store(p, t.force[c]);
  }
  std::memcpy(p, &state_hash, 8);
}

std::uint64_t recordHash(const unsigned char* record, std::size_t record_bytes) {
  return get<std::uint64_t>(record + record_bytes - 8);
}

// ---- writer ------------------------------------------------------------------

LogWriter::LogWriter(const std::string& path, const std::string& header_json, const LogLayout& layout,
                     std::uint64_t model_hash)
    : file_(path), record_bytes_(layout.recordBytes()) {
  nlohmann::ordered_json header;
  try {
    header = nlohmann::ordered_json::parse(header_json);
  } catch (const nlohmann::json::exception& e) {
    throw LogError(path + ": the log header is not valid JSON (" + e.what() + ")");
  }
  if (!header.is_object()) throw LogError(path + ": the log header is not a JSON object");
  header["format"] = "fulcrum-log";
  header["format_version"] = kLogFormatVersion;
  header["engine_version"] = fulcrum::kVersion;
  header["record_size"] = record_bytes_;
  header["fields"] = nlohmann::ordered_json::parse(layout.toJson());
  const std::string text = header.dump();
  std::string pre(kLogMagic, 8);
  put<std::uint32_t>(pre, kLogFormatVersion);
  put<std::uint32_t>(pre, 0);
  put<std::uint64_t>(pre, text.size());
  put<std::uint64_t>(pre, record_bytes_);
  put<std::uint64_t>(pre, model_hash);
  pre += text;
  file_.write(pre.data(), pre.size());
}

void LogWriter::append(const unsigned char* record) {
  file_.write(record, record_bytes_);
  const std::uint64_t h = recordHash(record, record_bytes_);
  run_hash_ = fnv1a(&h, 8, run_hash_);
  ++records_;
}

void LogWriter::finish(const std::string& error) {
  std::string t(kTrailerMagic, 8);
  put<std::uint64_t>(t, static_cast<std::uint64_t>(records_));
  put<std::uint64_t>(t, run_hash_);
  put<std::uint32_t>(t, error.empty() ? 0u : 1u);
  put<std::uint32_t>(t, static_cast<std::uint32_t>(error.size()));
  t += error;
  put<std::uint64_t>(t, kTrailerFixedBytes + error.size());
  t.append(kEndMagic, 8);
  file_.write(t.data(), t.size());
  file_.commit();
}

// ---- reader ------------------------------------------------------------------

// The bytes of a log: read(offset, n, dst) copies n bytes at offset.
class LogSource {
 public:
  virtual ~LogSource() = default;
  virtual std::uint64_t size() const = 0;
  virtual void read(std::uint64_t offset, std::size_t n, unsigned char* dst) const = 0;  // throws LogError
};

namespace {

class MemorySource : public LogSource {
 public:
  explicit MemorySource(std::vector<unsigned char> b) : b_(std::move(b)) {}
  std::uint64_t size() const override { return b_.size(); }
  void read(std::uint64_t offset, std::size_t n, unsigned char* dst) const override {
    std::memcpy(dst, b_.data() + offset, n);
  }

 private:
  std::vector<unsigned char> b_;
};

class FileSource : public LogSource {
 public:
  FileSource(std::string path, int fd, std::uint64_t size) : path_(std::move(path)), fd_(fd), size_(size) {}
  ~FileSource() override { ::close(fd_); }
  std::uint64_t size() const override { return size_; }
  void read(std::uint64_t offset, std::size_t n, unsigned char* dst) const override {
    std::size_t done = 0;
    while (done < n) {
      const ssize_t k = ::pread(fd_, dst + done, n - done, static_cast<off_t>(offset + done));
      if (k < 0 && errno == EINTR) continue;
      if (k <= 0) throw LogError(path_ + ": cannot read log: " + (k < 0 ? errnoText(errno) : std::string("the file got shorter")));
      done += static_cast<std::size_t>(k);
    }
  }

 private:
  std::string path_;
  int fd_;
  std::uint64_t size_;
};

}  // namespace

LogReader::LogReader(const std::string& path) : path_(path) {
  namespace fs = std::filesystem;
  auto fail = [&](const std::string& what) -> void { throw LogError(path_ + ": " + what); };
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) fail("cannot open log: no such file");
  if (fs::is_directory(st)) fail("cannot read log: it is a directory");
  if (!fs::is_regular_file(st)) fail("cannot read log: not a regular file");
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) fail("cannot read log: " + errnoText(errno));
  struct stat sb {};
  if (::fstat(fd, &sb) != 0) {
    const int err = errno;
    ::close(fd);
    fail("cannot read log: " + errnoText(err));
  }
  src_ = std::make_shared<FileSource>(path, fd, static_cast<std::uint64_t>(sb.st_size));
  if (src_->size() > kMaxLogBytes)
    fail("log of " + std::to_string(src_->size()) + " bytes is larger than the reader's limit of " +
         std::to_string(kMaxLogBytes) + " bytes");
  parse();
}

LogReader::LogReader(const std::string& source, std::vector<unsigned char> bytes) : path_(source) {
  if (bytes.size() > kMaxLogBytes)
    throw LogError(path_ + ": log of " + std::to_string(bytes.size()) + " bytes is larger than the reader's limit of " +
                   std::to_string(kMaxLogBytes) + " bytes");
  src_ = std::make_shared<MemorySource>(std::move(bytes));
  parse();
}

void LogReader::parse() {
  auto fail = [&](const std::string& what) -> void { throw LogError(path_ + ": " + what); };
  const std::uint64_t S = src_->size();
  auto readAt = [&](std::uint64_t off, std::size_t n) {
    std::vector<unsigned char> b(n);
    if (n) src_->read(off, n, b.data());
    return b;
  };
  if (S == 0) fail("empty file, not a Fulcrum log");
  const std::vector<unsigned char> pre = readAt(0, static_cast<std::size_t>(std::min<std::uint64_t>(S, kPrefixBytes)));
  const unsigned char* b = pre.data();
  if (S < 8 || std::memcmp(b, kLogMagic, 8) != 0) fail("not a Fulcrum log");
  if (S < kPrefixBytes) fail("truncated in the prefix (" + std::to_string(S) + " bytes)");
  const auto version = get<std::uint32_t>(b + 8);
  if (version != kLogFormatVersion)
    fail("log format version " + std::to_string(version) + ", this build reads version " +
         std::to_string(kLogFormatVersion));
  if (get<std::uint32_t>(b + 12) != 0) fail("corrupt prefix: reserved bytes are not zero");
  const auto header_len = get<std::uint64_t>(b + 16);
  const auto record_size = get<std::uint64_t>(b + 24);
  model_hash_ = get<std::uint64_t>(b + 32);
  if (header_len > S - kPrefixBytes)
    fail("truncated in the header (header of " + std::to_string(header_len) + " bytes, file of " + std::to_string(S) +
         " bytes)");
  {
    const std::vector<unsigned char> h = readAt(kPrefixBytes, static_cast<std::size_t>(header_len));
    header_.assign(reinterpret_cast<const char*>(h.data()), h.size());
  }
  nlohmann::ordered_json header;
  try {
    header = nlohmann::ordered_json::parse(header_);
  } catch (const nlohmann::json::exception& e) {
    header_.clear();
    fail(std::string("corrupt header: not valid JSON (") + e.what() + ")");
  }
  long planned = 0, start = 0;
  try {
    if (!header.is_object()) throw std::invalid_argument("not a JSON object");
    layout_ = layoutFromJson(header.at("fields"));
    if (header.at("record_size").get<std::uint64_t>() != record_size)
      throw std::invalid_argument("record_size differs from the prefix's");
    // Step counts: JSON integers in [0, 1e9] (the scenario format's largest
    // plan), start within the plan; anything else (a float such as 1.5e300,
    // INT64_MAX, -1) is refused before any arithmetic on it.
    auto steps = [&](const char* key) {
      const auto& x = header.at(key);
      if (!x.is_number_integer())
        throw std::invalid_argument(std::string(key) + " is not an integer (" + x.dump() + ")");
      const auto v = x.get<std::int64_t>();
      if (v < 0 || v > kMaxLogSteps)
        throw std::invalid_argument(std::string(key) + " = " + std::to_string(v) + " is outside [0, " +
                                    std::to_string(kMaxLogSteps) + "]");
      return static_cast<long>(v);
    };
    planned = steps("planned_steps");
    start = steps("start_step");
    if (start > planned)
      throw std::invalid_argument("start_step " + std::to_string(start) + " is after planned_steps " +
                                  std::to_string(planned));
    if (header.at("model_hash").get<std::string>() != hex64(model_hash_))
      throw std::invalid_argument("model_hash differs from the prefix's");
  } catch (const std::invalid_argument& e) {
    fail(std::string("corrupt header: ") + e.what());
  } catch (const nlohmann::json::exception& e) {
    fail(std::string("corrupt header: ") + e.what());
  }
  if (record_size != layout_.recordBytes() || record_size == 0)
    fail("corrupt header: record size " + std::to_string(record_size) + " does not match its " +
         std::to_string(layout_.size()) + " fields");
  first_step_ = start + 1;
  data_offset_ = kPrefixBytes + header_len;
  const std::uint64_t R = record_size;
  const long expected = planned - start;

  // The trailer ends with its length and the end magic.
  std::vector<unsigned char> tail;
  if (S >= data_offset_ + kTrailerFixedBytes) tail = readAt(S - 16, 16);
  const bool ended = !tail.empty() && std::memcmp(tail.data() + 8, kEndMagic, 8) == 0;
  if (!ended) {
    const long have = static_cast<long>((S - data_offset_) / R);
    if (have < expected) fail("truncated at record " + std::to_string(have) + " of " + std::to_string(expected));
    fail("truncated in the trailer (after record " + std::to_string(have) + ")");
  }
  const auto T = get<std::uint64_t>(tail.data());
  if (T < kTrailerFixedBytes || T > S - data_offset_) fail("corrupt trailer: length " + std::to_string(T));
  const std::uint64_t trailer = S - T;
  const std::vector<unsigned char> tr = readAt(trailer, static_cast<std::size_t>(T));
  const unsigned char* t = tr.data();
  if (std::memcmp(t, kTrailerMagic, 8) != 0 || (trailer - data_offset_) % R != 0) {
    const long have = static_cast<long>((trailer - data_offset_) / R);
    fail("corrupt or truncated log: the trailer does not follow a whole record (after record " +
         std::to_string(have) + " of " + std::to_string(expected) + ")");
  }
  records_ = static_cast<long>((trailer - data_offset_) / R);
  const auto n = get<std::uint64_t>(t + 8);
  run_hash_ = get<std::uint64_t>(t + 16);
  const auto status = get<std::uint32_t>(t + 24);
  const auto elen = get<std::uint32_t>(t + 28);
  if (n != static_cast<std::uint64_t>(records_))
    fail("corrupt trailer: it counts " + std::to_string(n) + " records, the file holds " + std::to_string(records_));
  if (kTrailerFixedBytes + elen != T || status > 1 || (status == 1) != (elen > 0))
    fail("corrupt trailer: inconsistent status or error length");
  error_.assign(reinterpret_cast<const char*>(t + 32), elen);
  if (records_ > expected) fail("corrupt: " + std::to_string(records_) + " records, more than the " +
                                std::to_string(expected) + " planned");
  if (status == 0 && records_ != expected)
    fail("corrupt: the run is marked complete with " + std::to_string(records_) + " of " + std::to_string(expected) +
         " records");
  // One streaming pass over the records (chunks of about 1 MiB): the steps and
  // the whole-run hash.
  rec_.resize(static_cast<std::size_t>(R));
  const long per_chunk = static_cast<long>(std::max<std::uint64_t>(1, (std::uint64_t{1} << 20) / R));
  std::vector<unsigned char> chunk;
  std::uint64_t h = kFnvOffset;
  for (long i0 = 0; i0 < records_; i0 += per_chunk) {
    const long k = std::min(per_chunk, records_ - i0);
    chunk.resize(static_cast<std::size_t>(k * static_cast<long>(R)));
    src_->read(recordOffset(i0), chunk.size(), chunk.data());
    for (long j = 0; j < k; ++j) {
      const unsigned char* r = chunk.data() + static_cast<std::size_t>(j) * R;
      const long i = i0 + j;
      const std::int64_t step = get<std::int64_t>(r);
      if (step != first_step_ + i)
        fail("corrupt record " + std::to_string(i) + ": step " + std::to_string(step) + ", expected " +
             std::to_string(first_step_ + i));
      const std::uint64_t rh = recordHash(r, static_cast<std::size_t>(R));
      h = fnv1a(&rh, 8, h);
    }
  }
#ifndef FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION  // fuzzers reach past the hash (docs/fuzzing.md)
  if (h != run_hash_)
#else
  if (false)
#endif
    fail("corrupt: the whole-run hash " + hex64(run_hash_) + " does not match the records' " + hex64(h));
}

const unsigned char* LogReader::record(long i) const {
  if (i < 0 || i >= records_)
    throw std::out_of_range(path_ + ": record " + std::to_string(i) + " of " + std::to_string(records_));
  if (rec_index_ != i) {
    rec_index_ = -1;
    src_->read(recordOffset(i), rec_.size(), rec_.data());
    rec_index_ = i;
  }
  return rec_.data();
}

Force LogReader::external(long i, std::size_t e) const {
  const int f = layout_.externalField(e);
  Force w;
  for (int c = 0; c < 6; ++c) w.m[c] = f64(i, f + c);
  return w;
}

std::string LogReader::headerString(const std::string& key) const {
  const nlohmann::ordered_json h = nlohmann::ordered_json::parse(header_, nullptr, false);
  if (!h.is_object()) return "";
  const auto it = h.find(key);
  if (it == h.end()) return "";
  if (it->is_string()) return it->get<std::string>();
  if (it->is_number()) return it->dump();
  return "";
}

std::uint64_t LogReader::bits(long i, int field) const {
  return get<std::uint64_t>(record(i) + 8 * static_cast<std::size_t>(field));
}

double LogReader::f64(long i, int field) const { return std::bit_cast<double>(bits(i, field)); }

std::int64_t LogReader::i64(long i, int field) const { return static_cast<std::int64_t>(bits(i, field)); }

std::string LogReader::text(long i, int field) const {
  switch (layout_.fields()[field].type) {
    case FieldType::F64: return shortest(f64(i, field));
    case FieldType::I64: return std::to_string(i64(i, field));
    case FieldType::U64: return std::to_string(bits(i, field));
  }
  return "";
}

// ---- checkpoints ---------------------------------------------------------------

std::string encodeCheckpoint(const Checkpoint& c) {
  const SimState& s = c.state;
  if (s.commands.rate.size() != s.commands.value.size())
    throw std::invalid_argument("checkpoint: commands.rate and commands.value differ in size");
  std::string o(kCheckpointMagic, 8);
  put<std::uint32_t>(o, kCheckpointFormatVersion);
  put<std::uint32_t>(o, 0);
  put<std::uint64_t>(o, c.model_hash);
  put<std::uint64_t>(o, c.scenario_hash);
  put<std::uint64_t>(o, c.state_hash);
  put<std::int64_t>(o, s.step);
  put<double>(o, s.t);
  auto vec = [&o](const double* x, std::size_t n) {
    put<std::uint64_t>(o, n);
    for (std::size_t i = 0; i < n; ++i) put<double>(o, x[i]);
  };
  vec(s.q.data(), static_cast<std::size_t>(s.q.size()));
  vec(s.v.data(), static_cast<std::size_t>(s.v.size()));
  put<std::uint64_t>(o, s.contact.size());
  for (const ContactPointState& p : s.contact) {
    for (int k = 0; k < 3; ++k) put<double>(o, p.anchor[k]);
    put<std::uint64_t>(o, static_cast<std::uint64_t>(p.status));
  }
  put<std::uint64_t>(o, s.commands.value.size());
  for (double x : s.commands.value) put<double>(o, x);
  for (double x : s.commands.rate) put<double>(o, x);
  vec(s.controller.data(), s.controller.size());
  put<std::uint64_t>(o, s.rng);
  // Held sensor readings (what the controller saw at the last update).
  const SensorReadings& r = s.sensors;
  put<double>(o, r.t);
  vec(r.q.data(), static_cast<std::size_t>(r.q.size()));
  vec(r.v.data(), static_cast<std::size_t>(r.v.size()));
  put<double>(o, r.base_orientation.w());
  put<double>(o, r.base_orientation.x());
  put<double>(o, r.base_orientation.y());
  put<double>(o, r.base_orientation.z());
  for (int k = 0; k < 3; ++k) put<double>(o, r.base_angular_velocity[k]);
  put<std::uint64_t>(o, r.ft.size());
  for (const ForceTorqueReading& f : r.ft) {
    for (int k = 0; k < 6; ++k) put<double>(o, f.wrench_sensor.m[k]);
    for (int k = 0; k < 3; ++k) put<double>(o, f.zmp_sole[k]);
    for (int k = 0; k < 3; ++k) put<double>(o, f.zmp_world[k]);
    put<double>(o, f.normal_force);
    put<std::uint64_t>(o, f.valid_zmp ? 1 : 0);
  }
  put<std::uint64_t>(o, c.run_state.size());
  for (std::uint64_t x : c.run_state) put<std::uint64_t>(o, x);
  put<std::uint64_t>(o, fnv1a(o.data(), o.size()));
  return o;
}

Checkpoint decodeCheckpoint(const std::string& bytes, const std::string& source) {
  const auto* b = reinterpret_cast<const unsigned char*>(bytes.data());
  const std::size_t S = bytes.size();
  auto fail = [&](const std::string& what) -> void { throw LogError(source + ": " + what); };
  if (S < 8 || std::memcmp(b, kCheckpointMagic, 8) != 0) fail("not a Fulcrum checkpoint");
  std::size_t at = 8;
  auto need = [&](std::size_t n) {
    if (n > S - at) fail("truncated checkpoint (" + std::to_string(S) + " bytes)");
  };
  auto u32 = [&]() { need(4); const auto x = get<std::uint32_t>(b + at); at += 4; return x; };
  auto u64 = [&]() { need(8); const auto x = get<std::uint64_t>(b + at); at += 8; return x; };
  auto f64 = [&]() { need(8); const auto x = get<double>(b + at); at += 8; return x; };
  auto count = [&]() {
    const std::uint64_t n = u64();
    if (n > (S - at) / 8) fail("truncated checkpoint (a count of " + std::to_string(n) + " runs past the end)");
    return static_cast<std::size_t>(n);
  };
  const std::uint32_t version = u32();
  if (version != kCheckpointFormatVersion)
    fail("checkpoint format version " + std::to_string(version) + ", this build reads version " +
         std::to_string(kCheckpointFormatVersion) +
         (version < kCheckpointFormatVersion && version > 0
              ? " (an older Fulcrum wrote it, without the run's metric accumulators; take the checkpoint again "
                "with 'fulcrum run --checkpoint-at')"
              : ""));
  if (u32() != 0) fail("corrupt checkpoint: reserved bytes are not zero");
  Checkpoint c;
  c.model_hash = u64();
  c.scenario_hash = u64();
  c.state_hash = u64();
  SimState& s = c.state;
  s.step = static_cast<long>(u64());
  s.t = f64();
  std::size_t n = count();
  s.q.resize(static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i) s.q[static_cast<Eigen::Index>(i)] = f64();
  n = count();
  s.v.resize(static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i) s.v[static_cast<Eigen::Index>(i)] = f64();
  n = count();
  s.contact.resize(n);
  for (ContactPointState& p : s.contact) {
    for (int k = 0; k < 3; ++k) p.anchor[k] = f64();
    const std::uint64_t st = u64();
    if (st > 2) fail("corrupt checkpoint: contact point status " + std::to_string(st));
    p.status = static_cast<PointContact>(st);
  }
  n = count();
  s.commands.value.resize(n);
  s.commands.rate.resize(n);
  for (double& x : s.commands.value) x = f64();
  for (double& x : s.commands.rate) x = f64();
  n = count();
  s.controller.resize(n);
  for (double& x : s.controller) x = f64();
  s.rng = u64();
  SensorReadings& r = s.sensors;
  r.t = f64();
  n = count();
  r.q.resize(static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i) r.q[static_cast<Eigen::Index>(i)] = f64();
  n = count();
  r.v.resize(static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i) r.v[static_cast<Eigen::Index>(i)] = f64();
  {
    const double w = f64(), x = f64(), y = f64(), z = f64();
    r.base_orientation = Quat(w, x, y, z);
  }
  for (int k = 0; k < 3; ++k) r.base_angular_velocity[k] = f64();
  n = count();
  r.ft.resize(n);
  for (ForceTorqueReading& f : r.ft) {
    for (int k = 0; k < 6; ++k) f.wrench_sensor.m[k] = f64();
    for (int k = 0; k < 3; ++k) f.zmp_sole[k] = f64();
    for (int k = 0; k < 3; ++k) f.zmp_world[k] = f64();
    f.normal_force = f64();
    const std::uint64_t valid = u64();
    if (valid > 1) fail("corrupt checkpoint: bad ZMP flag");
    f.valid_zmp = valid == 1;
  }
  n = count();
  c.run_state.resize(n);
  for (std::uint64_t& x : c.run_state) x = u64();
  const std::size_t body = at;
  const std::uint64_t sum = u64();
  if (at != S) fail("corrupt checkpoint: " + std::to_string(S - at) + " bytes after the end");
#ifndef FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION  // fuzzers reach past the checksum (docs/fuzzing.md)
  if (sum != fnv1a(b, body)) fail("corrupt checkpoint: checksum mismatch");
#else
  (void)sum;
#endif
  if (s.step < 0) fail("corrupt checkpoint: negative step");
  return c;
}

void writeCheckpoint(const std::string& path, const Checkpoint& c) { writeFileAtomic(path, encodeCheckpoint(c)); }

Checkpoint readCheckpoint(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) throw LogError(path + ": cannot open checkpoint: no such file");
  if (!fs::is_regular_file(st)) throw LogError(path + ": cannot read checkpoint: not a regular file");
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw LogError(path + ": cannot read checkpoint: " + errnoText(errno));
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw LogError(path + ": cannot read checkpoint: read error");
  return decodeCheckpoint(bytes, path);
}

std::string toHex(const std::string& bytes) {
  static const char* d = "0123456789abcdef";
  std::string o;
  o.reserve(2 * bytes.size());
  for (unsigned char c : bytes) {
    o.push_back(d[c >> 4]);
    o.push_back(d[c & 15]);
  }
  return o;
}

std::string fromHex(const std::string& hex) {
  if (hex.size() % 2) throw std::invalid_argument("odd number of hex digits");
  auto val = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    throw std::invalid_argument(std::string("not a hex digit: '") + c + "'");
  };
  std::string o(hex.size() / 2, '\0');
  for (std::size_t i = 0; i < o.size(); ++i) o[i] = static_cast<char>(val(hex[2 * i]) * 16 + val(hex[2 * i + 1]));
  return o;
}

}  // namespace fulcrum::io
