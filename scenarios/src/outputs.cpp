// runScenario: the outputs of a run (signals.csv, sticks.csv, summary.json with
// the metrics, run.flog, a checkpoint) as observers on Runner::run()
// (docs/scenarios.md).
#include <unistd.h>

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include <nlohmann/json.hpp>

#include "fulcrum/engine/centroidal.h"
#include "fulcrum/engine/kinematics.h"
#include "fulcrum/io/log.h"
#include "fulcrum/scenario/scenario.h"

namespace fulcrum::scenario {

using io::shortest;

namespace {

// URDF roll-pitch-yaw of a rotation (R = Rz(yaw) Ry(pitch) Rx(roll)).
Vec3 rpyOf(const Mat3& R) {
  return Vec3(std::atan2(R(2, 1), R(2, 2)), std::asin(std::clamp(-R(2, 0), -1.0, 1.0)), std::atan2(R(1, 0), R(0, 0)));
}

double cross2(const Vec3& o, const Vec3& a, const Vec3& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// Convex hull (monotone chain) of points in the xy plane, counter-clockwise,
// into `out`; `scratch` is working space. Neither allocates once their
// capacities hold 2 x pts.size() + 1 points.
void hull(std::vector<Vec3>& pts, std::vector<Vec3>& scratch, std::vector<Vec3>& out) {
  std::sort(pts.begin(), pts.end(), [](const Vec3& a, const Vec3& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  out.clear();
  if (pts.size() < 3) {
    out.assign(pts.begin(), pts.end());
    return;
  }
  std::vector<Vec3>& h = scratch;
  h.resize(2 * pts.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross2(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross2(h[k - 2], h[k - 1], pts[i - 1]) <= 0) --k;
    h[k++] = pts[i - 1];
  }
  out.assign(h.begin(), h.begin() + static_cast<std::ptrdiff_t>(k - 1));
}

bool insideHull(const std::vector<Vec3>& h, const Vec3& p) {
  if (h.size() < 3) return false;
  for (std::size_t i = 0; i < h.size(); ++i)
    if (cross2(h[i], h[(i + 1) % h.size()], p) < 0) return false;
  return true;
}

bool wants(const OutputSpec& o, const char* g) { return std::find(o.signals.begin(), o.signals.end(), g) != o.signals.end(); }

// The shortest round-trip text of x (as io::shortest) appended to `out`,
// without a temporary string: no allocation while `out` has the capacity.
void appendNumber(std::string& out, double x) {
  if (std::isnan(x)) {
    out += "nan";
    return;
  }
  if (std::isinf(x)) {
    out += x > 0 ? "inf" : "-inf";
    return;
  }
  char b[40];
  const auto r = std::to_chars(b, b + sizeof b, x);
  out.append(b, r.ptr);
}
void appendInt(std::string& out, long x) {
  char b[24];
  const auto r = std::to_chars(b, b + sizeof b, x);
  out.append(b, r.ptr);
}
// ',' then the number.
void csvAppend(std::string& out, double x) {
  out += ',';
  appendNumber(out, x);
}

// A CSV file written row by row as the run goes: "<path>.tmp", renamed to
// path by commit() (io::AtomicFile). A run that stops without commit()
// leaves no file under path. row() is the reusable line buffer; write()
// sends it without allocating (the buffer and the file's keep their capacity).
class CsvStream {
 public:
  void open(const std::string& path, std::size_t row_capacity) {
    file_.emplace(path);
    row_.reserve(row_capacity);
  }
  bool isOpen() const { return file_.has_value(); }
  std::string& row() {
    row_.clear();
    return row_;
  }
  void write() { file_->write(row_.data(), row_.size()); }
  void writeText(const std::string& text) { file_->write(text.data(), text.size()); }
  void commit() {
    if (file_) file_->commit();
  }
  const std::string& path() const { return file_->path(); }

 private:
  std::optional<io::AtomicFile> file_;
  std::string row_;
};

class Progress {
 public:
  explicit Progress(bool on) : on_(on), t0_(std::chrono::steady_clock::now()) {}
  void update(double frac, double t, double total) {
    if (!on_) return;
    const auto now = std::chrono::steady_clock::now();
    const double wall = std::chrono::duration<double>(now - t0_).count();
    if (wall < 2.0 || std::chrono::duration<double>(now - last_).count() < 0.1) return;
    last_ = now;
    constexpr int width = 30;
    const int filled = std::clamp(static_cast<int>(frac * width), 0, width);
    char bar[width + 1];
    std::fill(bar, bar + filled, '#');
    bar[filled] = '\0';
    char buf[160];
    std::snprintf(buf, sizeof buf, "\r[%-*s] %3d%%  t = %.2f / %.2f s  (%.0f s)", width, bar, static_cast<int>(frac * 100), t,
                  total, wall);
    std::cerr << buf << std::flush;
    drawn_ = true;
  }
  void done() {
    if (drawn_) std::cerr << "\r\033[K" << std::flush;
  }

 private:
  bool on_, drawn_ = false;
  std::chrono::steady_clock::time_point t0_, last_{};
};

nlohmann::ordered_json numOrNull(double x, bool have) { return have && std::isfinite(x) ? nlohmann::ordered_json(x) : nullptr; }

bool isTick(const Runner& r, long k) { return k % r.world().config().control_every == 0; }

// The kinematic quantities at the state about to be stepped on each controller
// tick (shared by the CSV, the sticks and the metrics).
class TickKinematics : public RunObserver {
 public:
  explicit TickKinematics(const Runner& r) : d(r.world().model()) {
    const std::size_t n = 4 * r.supportSoles().size();
    corners_.reserve(n);
    poly_.reserve(2 * n + 1);
    scratch_.reserve(2 * n + 1);
  }
  void onStart(const Runner& r) override {
    const sim::World& w = r.world();
    compute(r, r.initialQ(), r.initialV());
    support0 = support_centre;
    com_h0 = com.z() - support0.z();
    compute(r, w.state().q, w.state().v);
  }
  void beforeStep(const Runner& r) override {
    if (isTick(r, r.stepCount())) compute(r, r.world().state().q, r.world().state().v);
  }

  Data d;
  Vec3 com = Vec3::Zero(), L = Vec3::Zero(), rG = Vec3::Zero(), support_centre = Vec3::Zero();
  bool inside = true;
  double com_offset = 0.0;
  Vec3 support0 = Vec3::Zero();  // at the initial state
  double com_h0 = 0.0;

 private:
  void compute(const Runner& r, const VecX& q, const VecX& v) {
    const Model& m = r.world().model();
    const auto& soles = r.world().contact().soles();
    forwardKinematics(m, d, q, v);  // also the centroidal momentum (data.hg, data.com)
    updateFramePlacements(m, d);
    Vec3 c = Vec3::Zero();
    corners_.clear();
    for (int k : r.supportSoles()) {
      const sim::SoleSpec& sp = soles[k].spec;
      const Transform X = solePose(m, d, sp);
      c += X.p;
      for (int corner = 0; corner < 4; ++corner) corners_.push_back(soleCorner(X, sp, corner));
    }
    c /= static_cast<double>(std::max<std::size_t>(1, r.supportSoles().size()));
    support_centre = c;
    com = d.com;
    L = angularMomentumAbout(d, c);
    rG = d.com - c;
    hull(corners_, scratch_, poly_);
    inside = insideHull(poly_, d.com);
    com_offset = std::hypot(d.com.x() - c.x(), d.com.y() - c.y());
  }
  std::vector<Vec3> corners_, poly_, scratch_;
};

// signals.csv: one row per controller tick, written as the run goes.
class SignalsCsv : public RunObserver {
 public:
  SignalsCsv(const Runner& r, const TickKinematics& kin, std::string path) : kin_(kin), path_(std::move(path)) {
    const OutputSpec& out = r.spec().outputs;
    bal_ = r.controller().balance();
    g_torque_ = wants(out, "torque") && bal_;
    g_zmp_ = wants(out, "zmp");
    g_angle_ = wants(out, "foot_angle");
    g_mom_ = wants(out, "momentum");
    g_com_ = wants(out, "com");
    g_base_ = wants(out, "base");
    g_joints_ = wants(out, "joints");
  }
  void onStart(const Runner& r) override {
    if (path_.empty()) return;
    const std::string head = header(r);
    const std::size_t columns = static_cast<std::size_t>(std::count(head.begin(), head.end(), ',')) + 1;
    out_.open(path_, 32 * columns + 64);  // a number is at most 24 characters and its comma
    out_.writeText(head);
  }
  void onStep(const Runner& r) override {
    if (!out_.isOpen()) return;
    const long k = r.world().state().step - 1;  // the step that started at the tick
    if (!isTick(r, k)) return;
    writeRow(r, k);
  }
  void onFinish(const Runner&, const std::string&) override { out_.commit(); }
  const std::string& path() const { return path_; }

 private:
  std::string header(const Runner& r) const {
    const Model& m = r.world().model();
    const auto& soles = r.world().contact().soles();
    std::string text = "t";
    if (g_torque_)
      for (int k : r.supportSoles()) {
        const std::string& n = soles[k].spec.name;
        text += ",tau_d_x." + n + ",tau_d_y." + n + ",tau_x." + n + ",tau_y." + n;
      }
    if (g_zmp_)
      for (const auto& s : soles) {
        const std::string& n = s.spec.name;
        text += ",zmp_x." + n + ",zmp_y." + n + ",zmp_valid." + n + ",fn." + n + ",contact_points." + n;
      }
    if (g_angle_) {
      text += ",floor_roll,floor_pitch";
      for (const auto& s : soles) text += ",foot_roll." + s.spec.name + ",foot_pitch." + s.spec.name;
    }
    if (g_mom_) text += ",L_x,L_y,L_z,rG_x,rG_y,rG_z,tau_ref_x,tau_ref_y";
    if (g_com_) text += ",com_x,com_y,com_z";
    if (g_base_) text += ",base_x,base_y,base_z,base_roll,base_pitch,base_yaw";
    if (g_joints_)
      for (int j = 0; j < m.njoints; ++j) text += ",q." + m.joint_names[j];
    return text + "\n";
  }
  // One row into the stream's reusable buffer: no allocation.
  void writeRow(const Runner& r, long k) {
    const sim::World& w = r.world();
    const Model& m = w.model();
    const auto& soles = w.contact().soles();
    const auto& wr = w.soleWrenches();
    const sim::SensorReadings& sens = w.sensors();
    const Data& d = kin_.d;
    const double t = static_cast<double>(k) * w.config().dt;
    std::string& row = out_.row();
    appendNumber(row, t);
    if (g_torque_) {
      const control::BalanceSnapshot& snap = bal_->last();
      for (std::size_t f = 0; f < r.supportSoles().size(); ++f) {
        csvAppend(row, snap.foot_tau_desired[f].x());
        csvAppend(row, snap.foot_tau_desired[f].y());
        csvAppend(row, snap.foot_tau_measured[f].x());
        csvAppend(row, snap.foot_tau_measured[f].y());
      }
    }
    if (g_zmp_)
      for (std::size_t s = 0; s < soles.size(); ++s) {
        const sim::ForceTorqueReading& ft = sens.ft[s];
        csvAppend(row, ft.valid_zmp ? ft.zmp_sole.x() : 0.0);
        csvAppend(row, ft.valid_zmp ? ft.zmp_sole.y() : 0.0);
        row += ft.valid_zmp ? ",1" : ",0";
        csvAppend(row, ft.normal_force);
        row += ',';
        appendInt(row, wr[s].points_in_contact);
      }
    if (g_angle_) {
      Transform X_WG;
      Motion vg;
      r.ground()->evaluate(t, X_WG, vg);
      const Vec3 g = rpyOf(X_WG.R);
      csvAppend(row, g.x());
      csvAppend(row, g.y());
      for (const auto& s : soles) {
        const Vec3 a = rpyOf(solePose(m, d, s.spec).R);
        csvAppend(row, a.x());
        csvAppend(row, a.y());
      }
    }
    if (g_mom_) {
      for (int i = 0; i < 3; ++i) csvAppend(row, kin_.L[i]);
      for (int i = 0; i < 3; ++i) csvAppend(row, kin_.rG[i]);
      csvAppend(row, bal_ ? bal_->last().tau_desired.x() : 0.0);
      csvAppend(row, bal_ ? bal_->last().tau_desired.y() : 0.0);
    }
    if (g_com_)
      for (int i = 0; i < 3; ++i) csvAppend(row, kin_.com[i]);
    if (g_base_) {
      const Vec3 rpy = rpyOf(d.oMi[0].R);
      for (int i = 0; i < 3; ++i) csvAppend(row, d.oMi[0].p[i]);
      for (int i = 0; i < 3; ++i) csvAppend(row, rpy[i]);
    }
    if (g_joints_)
      for (int j = 0; j < m.njoints; ++j) csvAppend(row, sens.q[j]);
    row += '\n';
    out_.write();
  }

  const TickKinematics& kin_;
  std::string path_;
  CsvStream out_;
  const control::BalanceController* bal_ = nullptr;
  bool g_torque_, g_zmp_, g_angle_, g_mom_, g_com_, g_base_, g_joints_;
};

// sticks.csv: the bodies, frames, soles and ground every sticks_every seconds
// (on ticks), written as the run goes.
class Sticks : public RunObserver {
 public:
  Sticks(const Runner& r, const TickKinematics& kin, std::string path) : kin_(kin), path_(std::move(path)) {
    const double every = r.spec().outputs.sticks_every;
    every_ = every > 0 ? std::max(1L, stepsFor(every, r.world().config().dt)) : 0;
  }
  bool enabled() const { return every_ > 0 && !path_.empty(); }
  void onStart(const Runner& r) override {
    if (!enabled()) return;
    // The longest name of a row bounds its length.
    const Model& m = r.world().model();
    std::size_t name = 16;
    for (const std::string& n : m.body_names) name = std::max(name, n.size());
    for (const Frame& f : m.frames) name = std::max(name, f.name.size());
    for (const auto& s : r.world().contact().soles()) name = std::max(name, s.spec.name.size());
    out_.open(path_, 2 * name + 4 * 32 + 32);
    out_.writeText("t,kind,name,parent,x,y,z\n");
  }
  void beforeStep(const Runner& r) override {
    const sim::World& w = r.world();
    const long k = w.state().step;
    if (!enabled() || !isTick(r, k) || k % every_ != 0) return;
    const Model& m = w.model();
    const Data& d = kin_.d;
    const double t = w.state().t;
    for (int b = 0; b < m.nb; ++b)
      writeRow(t, "body", m.body_names[b], m.parent[b] >= 0 ? m.body_names[m.parent[b]] : kNone, d.oMi[b].p);
    for (const Frame& f : m.frames) {
      // Welded links and extra frames (sensor frames, tips), not the bodies themselves.
      if (f.body < 0 || f.name == m.body_names[f.body]) continue;
      writeRow(t, "frame", f.name, m.body_names[f.body], d.oMi[f.body].actPoint(f.placement.p));
    }
    for (const auto& s : w.contact().soles()) {
      const Transform X = solePose(m, d, s.spec);
      for (int c = 0; c < 4; ++c) writeRow(t, "sole", s.spec.name, kCorner[c], soleCorner(X, s.spec, c));
    }
    Transform X_WG;
    Motion vg;
    r.ground()->evaluate(t, X_WG, vg);
    writeRow(t, "ground", kOrigin, kNone, X_WG.p);
    writeRow(t, "ground", kXAxis, kNone, X_WG.p + X_WG.R.col(0));
    writeRow(t, "ground", kYAxis, kNone, X_WG.p + X_WG.R.col(1));
  }
  void onFinish(const Runner&, const std::string&) override { out_.commit(); }
  const std::string& path() const { return path_; }

 private:
  void writeRow(double t, const char* kind, const std::string& name, const std::string& parent, const Vec3& p) {
    std::string& row = out_.row();
    appendNumber(row, t);
    row += ',';
    row += kind;
    row += ',';
    row += name;
    row += ',';
    row += parent;
    for (int i = 0; i < 3; ++i) csvAppend(row, p[i]);
    row += '\n';
    out_.write();
  }
  inline static const std::string kNone, kOrigin = "origin", kXAxis = "x_axis", kYAxis = "y_axis";
  inline static const std::string kCorner[4] = {"0", "1", "2", "3"};
  const TickKinematics& kin_;
  std::string path_;
  CsvStream out_;
  long every_ = 0;
};

// The metrics, the fall criteria and the run hash (docs/scenarios.md, "Metrics").
class Metrics : public RunObserver {
 public:
  // `r`: the run's collision geometry (max_penetration_m, links_touched).
  Metrics(const TickKinematics& kin, const Runner& r) : kin_(kin), touched_(r.world().contact().geometries().size(), false) {
    for (const sim::Geometry& g : r.world().contact().geometries()) geometry_links_.push_back(g.spec.frame);
  }
  void onStart(const Runner& r) override {
    bal_ = r.controller().balance();
    if (bal_)
      for (const control::SupportFoot& f : bal_->config().support) axis_on_.push_back({!f.roll_joint.empty(), !f.pitch_joint.empty()});
  }
  void beforeStep(const Runner& r) override {
    if (!isTick(r, r.stepCount())) return;
    // The metrics window closes for good once the CoG leans more than max_lean_deg.
    const double lean_deg = std::atan2(std::hypot(kin_.rG.x(), kin_.rG.y()), kin_.rG.z()) * 180.0 / M_PI;
    const double max_lean = r.spec().max_lean_deg;
    if (window && max_lean > 0.0 && lean_deg > max_lean) {
      window = false;
      window_end = r.world().state().t;
    }
  }
  void onStep(const Runner& r) override {
    const sim::World& w = r.world();
    const double dt = w.config().dt;
    const std::uint64_t h = r.stateHash();  // = the record's hash field
    run_hash = sim::fnv1a(&h, 8, run_hash);
    // Per physics step: sole contact.
    const auto& soles = w.contact().soles();
    const auto& wr = w.soleWrenches();
    const auto& support = r.supportSoles();
    bool lifted = false, all_off = !support.empty();
    for (int s : support) {
      const int npts = static_cast<int>(soles[s].points.size());
      if (wr[s].points_in_contact < npts || wr[s].status != sim::FootContact::Touching) lifted = true;
      if (wr[s].points_in_contact > 0) all_off = false;
    }
    if (lifted && window) ++lift_steps;
    // Per physics step: collision geometry (robot.collisions).
    for (std::size_t g = 0; g < touched_.size(); ++g) {
      const sim::World::GeometryTouch t = w.geometryTouch(static_cast<int>(g));
      if (t.slots == 0) continue;
      touched_[g] = true;
      max_penetration_ = std::max(max_penetration_, t.depth);
    }
    airborne = all_off ? airborne + dt : 0.0;
    if (!fell && airborne > r.spec().fell.max_airborne_s + 0.5 * dt) fall("airborne", w.state().t);

    const long k = w.state().step - 1;
    if (!isTick(r, k)) return;
    const double t = static_cast<double>(k) * dt;
    ++ticks;
    const sim::SensorReadings& sens = w.sensors();
    if (bal_ && window) {
      const control::BalanceSnapshot& snap = bal_->last();
      for (std::size_t f = 0; f < support.size(); ++f)
        for (int ax = 0; ax < 2; ++ax) {
          if (!axis_on_[f][ax]) continue;
          const double e = snap.foot_tau_measured[f][ax] - snap.foot_tau_desired[f][ax];
          err2 += e * e;
          des2 += snap.foot_tau_desired[f][ax] * snap.foot_tau_desired[f][ax];
          ++err_n;
        }
    }
    for (int s : support)
      if (window && sens.ft[s].valid_zmp) zmp_max = std::max(zmp_max, std::hypot(sens.ft[s].zmp_sole.x(), sens.ft[s].zmp_sole.y()));
    if (window) {
      ++window_ticks;
      com_max = std::max(com_max, kin_.com_offset);
      inside_all = inside_all && kin_.inside;
      min_base = std::min(min_base, w.model().floating ? kin_.d.oMi[0].p.z() : 0.0);
      L2 += kin_.L.squaredNorm();
    }
    if (!fell && kin_.com.z() - kin_.support0.z() < r.spec().fell.com_height_fraction * kin_.com_h0) fall("com_height", t);
  }
  void onFinish(const Runner& r, const std::string& error) override {
    if (!error.empty()) {
      fell = true;
      fell_reason = "diverged";
      fell_time = r.world().state().t + r.world().config().dt;
    }
  }
  nlohmann::ordered_json json(double dt) const {
    nlohmann::ordered_json m;
    const bool have_torque = err_n > 0;
    m["torque_rms_error"] = numOrNull(std::sqrt(err2 / std::max(1L, err_n)), have_torque);
    m["torque_rms_desired"] = numOrNull(std::sqrt(des2 / std::max(1L, err_n)), have_torque);
    m["foot_lift_time_s"] = static_cast<double>(lift_steps) * dt;
    m["zmp_max_offset_m"] = zmp_max;
    m["com_max_offset_m"] = com_max;
    m["com_inside_support"] = inside_all;
    m["min_base_height_m"] = numOrNull(min_base, window_ticks > 0);
    m["angular_momentum_rms"] = numOrNull(std::sqrt(L2 / std::max(1L, window_ticks)), window_ticks > 0);
    // Where the metrics stop (metrics.max_lean_deg): null when they cover the whole run.
    m["window_end_s"] = window_end >= 0.0 ? nlohmann::ordered_json(window_end) : nullptr;
    // Collision geometry: null without it.
    m["max_penetration_m"] = numOrNull(max_penetration_, !touched_.empty());
    m["links_touched"] = nullptr;
    if (!touched_.empty()) {
      nlohmann::ordered_json links = nlohmann::ordered_json::array();
      for (std::size_t g = 0; g < touched_.size(); ++g) {
        const std::string& link = geometry_links_[g];
        if (touched_[g] && std::find(links.begin(), links.end(), link) == links.end()) links.push_back(link);
      }
      m["links_touched"] = links;
    }
    return m;
  }

  // The accumulators as checkpoint words (io::Checkpoint::run_state, docs/logs.md):
  // a resumed run continues them, so its summary is the uninterrupted run's.
  // The layout tag, then every accumulator in forEachAccumulator's order.
  // With collision geometry, then the deepest penetration and the touched
  // geometries as bits (64 a word); without it nothing more, so a run without
  // collision geometry saves the words it always did.
  std::vector<std::uint64_t> save() const {
    std::vector<std::uint64_t> w{kRunStateTag};
    forEachAccumulator(*this, [&](const auto& x) { w.push_back(toWord(x)); });
    if (!touched_.empty()) {
      w.push_back(toWord(max_penetration_));
      for (std::size_t g = 0; g < touched_.size(); g += 64) {
        std::uint64_t bits = 0;
        for (std::size_t b = 0; b < 64 && g + b < touched_.size(); ++b) bits |= std::uint64_t{touched_[g + b]} << b;
        w.push_back(bits);
      }
    }
    return w;
  }
  // Continues from saved words; throws ScenarioError (source: the checkpoint) when they are not save()'s.
  void restore(const std::vector<std::uint64_t>& w, const std::string& source) {
    auto bad = [&](const std::string& why) { throw ScenarioError(source + ": corrupt checkpoint: run state " + why); };
    const std::size_t words = save().size();
    if (w.size() != words)
      bad("of " + std::to_string(w.size()) + " words, not the " + std::to_string(words) + " of this build's metrics");
    if (w[0] != kRunStateTag) bad("layout " + io::hex64(w[0]) + ", not this build's " + io::hex64(kRunStateTag));
    std::size_t k = 1;
    forEachAccumulator(*this, [&](auto& x) {
      if (!fromWord(w[k], x)) bad("word " + std::to_string(k) + " = " + io::hex64(w[k]) + " is out of range");
      ++k;
    });
    if (fell != !fell_reason.empty()) bad("has a fall without a reason or a reason without a fall");
    if (!touched_.empty()) {
      fromWord(w[k++], max_penetration_);
      for (std::size_t g = 0; g < touched_.size(); g += 64, ++k)
        for (std::size_t b = 0; b < 64 && g + b < touched_.size(); ++b) touched_[g + b] = (w[k] >> b) & 1u;
    }
  }

  static constexpr std::uint64_t kRunStateTag = 0x314D5452554E5246ULL;  // "FRNURTM1": the layout of save()
  std::uint64_t run_hash = io::kFnvOffset;
  long ticks = 0;
  bool fell = false, window = true;
  std::string fell_reason;
  double fell_time = -1.0, window_end = -1.0;

 private:
  static constexpr const char* kFellReasons[] = {"", "airborne", "com_height", "diverged"};
  // Every accumulator, in the checkpoint's order: the one list save() and restore() walk.
  template <class Self, class Visit>
  static void forEachAccumulator(Self& m, Visit&& visit) {
    visit(m.run_hash);
    visit(m.ticks);
    visit(m.fell);
    visit(m.fell_reason);
    visit(m.window);
    visit(m.inside_all);
    visit(m.fell_time);
    visit(m.window_end);
    visit(m.err2);
    visit(m.des2);
    visit(m.zmp_max);
    visit(m.com_max);
    visit(m.min_base);
    visit(m.L2);
    visit(m.airborne);
    visit(m.err_n);
    visit(m.lift_steps);
    visit(m.window_ticks);
  }
  // One accumulator as a word, and back (false: the word is not one save() writes).
  static std::uint64_t toWord(std::uint64_t x) { return x; }
  static std::uint64_t toWord(long x) { return static_cast<std::uint64_t>(x); }
  static std::uint64_t toWord(bool x) { return x ? 1u : 0u; }
  static std::uint64_t toWord(double x) { return std::bit_cast<std::uint64_t>(x); }
  static std::uint64_t toWord(const std::string& fell_reason) {  // its index in kFellReasons
    for (std::size_t k = 1; k < std::size(kFellReasons); ++k)
      if (fell_reason == kFellReasons[k]) return k;
    return 0;
  }
  static bool fromWord(std::uint64_t w, std::uint64_t& x) { return x = w, true; }
  static bool fromWord(std::uint64_t w, long& x) {  // a count: within the largest plan
    x = static_cast<long>(w);
    return w <= static_cast<std::uint64_t>(kMaxSteps);
  }
  static bool fromWord(std::uint64_t w, bool& x) { return x = w == 1, w <= 1; }
  static bool fromWord(std::uint64_t w, double& x) { return x = std::bit_cast<double>(w), true; }
  static bool fromWord(std::uint64_t w, std::string& fell_reason) {
    if (w >= std::size(kFellReasons)) return false;
    fell_reason = kFellReasons[w];
    return true;
  }
  void fall(const char* why, double t) {
    fell = true;
    fell_reason = why;
    fell_time = t;
  }
  const TickKinematics& kin_;
  std::vector<bool> touched_;        // per collision geometry: it touched the ground
  double max_penetration_ = 0.0;     // the deepest slot of any geometry, over the run
  std::vector<std::string> geometry_links_;  // per geometry its link
  const control::BalanceController* bal_ = nullptr;
  std::vector<std::array<bool, 2>> axis_on_;
  double err2 = 0.0, des2 = 0.0, zmp_max = 0.0, com_max = 0.0, min_base = 1e300, L2 = 0.0, airborne = 0.0;
  long err_n = 0, lift_steps = 0, window_ticks = 0;
  bool inside_all = true;
};

// Writes a checkpoint after step K, with the metrics' accumulators (after the
// metrics have seen step K: it comes after them in the observers).
class CheckpointAt : public RunObserver {
 public:
  CheckpointAt(long k, std::string path, const Metrics& metrics) : k_(k), path_(std::move(path)), metrics_(metrics) {}
  void onStart(const Runner& r) override { maybe(r); }
  void onStep(const Runner& r) override { maybe(r); }
  bool written = false;

 private:
  void maybe(const Runner& r) {
    if (written || r.stepCount() != k_) return;
    io::Checkpoint ck = r.checkpoint();
    ck.run_state = metrics_.save();
    io::writeCheckpoint(path_, ck);
    written = true;
  }
  long k_;
  std::string path_;
  const Metrics& metrics_;
};

class ProgressObserver : public RunObserver {
 public:
  explicit ProgressObserver(bool on) : p_(on) {}
  void onStep(const Runner& r) override {
    if (r.stepCount() % 256 == 0)
      p_.update(static_cast<double>(r.stepCount()) / static_cast<double>(r.plannedSteps()), r.world().state().t, r.spec().duration);
  }
  void onFinish(const Runner&, const std::string&) override { p_.done(); }

 private:
  Progress p_;
};

}  // namespace

struct RunOutputs::Impl {
  Impl(const Runner& r, const std::string& log_path, const std::string& start_checkpoint, const std::string& csv_dir)
      : kin(r),
        csv(r, kin, csv_dir.empty() ? "" : (std::filesystem::path(csv_dir) / "signals.csv").string()),
        sticks(r, kin, csv_dir.empty() ? "" : (std::filesystem::path(csv_dir) / "sticks.csv").string()),
        metrics(kin, r) {
    // Without a folder (a sweep's variant) there are no CSV files: the
    // observers only read the runner, so the metrics are the same.
    if (!csv_dir.empty()) observers = {&kin, &sticks, &csv, &metrics};
    else observers = {&kin, &metrics};
    if (!log_path.empty()) {
      log.emplace(log_path, start_checkpoint);
      observers.push_back(&*log);
    }
  }
  TickKinematics kin;
  SignalsCsv csv;
  Sticks sticks;
  Metrics metrics;
  std::optional<LogObserver> log;
  std::vector<RunObserver*> observers;
};

RunOutputs::RunOutputs(const Runner& r, const std::string& log_path, const std::string& start_checkpoint,
                       const std::string& csv_dir)
    : impl_(std::make_unique<Impl>(r, log_path, start_checkpoint, csv_dir)) {}

struct RunOutputsAccess {
  static RunOutputs::Impl& impl(RunOutputs& o) { return *o.impl_; }
};
RunOutputs::~RunOutputs() = default;
const std::vector<RunObserver*>& RunOutputs::observers() const { return impl_->observers; }

// The summary's keys in their order (docs/scenarios.md): the sweep's rows take
// theirs from here.
using ojson = nlohmann::ordered_json;

std::uint64_t wholeRunHash(const io::LogReader& log) {
  std::uint64_t run = log.runHash();
  const ojson h = ojson::parse(log.header(), nullptr, false);
  const ojson none;
  const ojson& start = h.is_object() && h.contains("start_checkpoint") ? h["start_checkpoint"] : none;
  if (!start.is_string() || start.get<std::string>().empty()) return run;
  io::Checkpoint ck;
  try {
    ck = io::decodeCheckpoint(io::fromHex(start.get<std::string>()), log.path() + ": start_checkpoint");
  } catch (const std::invalid_argument& e) {
    throw io::LogError(log.path() + ": start_checkpoint: " + e.what());
  }
  if (ck.run_state.size() < 2 || ck.run_state[0] != Metrics::kRunStateTag) return run;  // no run state: the log's own
  run = ck.run_state[1];
  for (long i = 0; i < log.numRecords(); ++i) {
    const std::uint64_t s = log.stateHash(i);
    run = sim::fnv1a(&s, 8, run);
  }
  return run;
}

const std::vector<std::string>& summaryKeys() {
  static const std::vector<std::string> keys = {
      "scenario", "scenario_path", "fell", "fell_reason", "fell_time_s", "duration_s", "planned_duration_s", "steps",
      "first_step", "controller_ticks", "state_hash", "run_hash", "wall_time_s", "error", "metrics_kind", "view",
      "metrics", "gains", "model"};
  return keys;
}

const std::vector<std::string>& headlineKeys(MetricsKind kind) {
  static const std::vector<std::string> pendulum = {"torque_rms_error", "foot_lift_time_s", "zmp_max_offset_m"};
  static const std::vector<std::string> humanoid = {"com_max_offset_m", "min_base_height_m", "angular_momentum_rms",
                                                    "com_inside_support"};
  return kind == MetricsKind::Pendulum ? pendulum : humanoid;
}

const std::vector<std::string>& metricKeys() {
  static const std::vector<std::string> keys = {"torque_rms_error",   "torque_rms_desired", "foot_lift_time_s",
                                                "zmp_max_offset_m",   "com_max_offset_m",   "com_inside_support",
                                                "min_base_height_m",  "angular_momentum_rms", "window_end_s",
                                                "max_penetration_m",  "links_touched"};
  return keys;
}

const std::vector<std::string>& summaryNestedKeys() {
  static const std::vector<std::string> keys = {"gains.k_px", "gains.k_py",    "gains.k_vx",
                                                "gains.k_vy", "model.mass_kg", "model.initial_com_height_m"};
  return keys;
}

namespace {

// The start of a run: the initial state, or the checkpoint it resumes from
// (with the metrics' accumulators when the checkpoint has them).
struct Start {
  long step = 0;              // the step the run starts after
  long covered_from = 1;      // the first step the metrics and the run hash cover
  std::string checkpoint;     // the checkpoint's bytes ("" for none)
  std::vector<std::uint64_t> run_state;
};

Start resumeFrom(Runner& r, const std::string& resume_path) {
  Start st;
  if (!resume_path.empty()) {
    const io::Checkpoint ck = io::readCheckpoint(resume_path);
    r.restore(ck, resume_path);
    st.checkpoint = io::encodeCheckpoint(ck);
    st.run_state = ck.run_state;
  }
  st.step = r.stepCount();
  // A checkpoint without the accumulators (taken through the C API or Python)
  // gives metrics over the steps run from it only: the summary says so.
  if (st.run_state.empty()) st.covered_from = st.step + 1;
  return st;
}

void makeFolder(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir, ec))
    throw ScenarioError(dir + ": cannot create the output folder: " + (ec ? ec.message() : "not a folder"));
}

// summary.json (docs/scenarios.md, "summary.json"), keys in summaryKeys() order
// with the headline metrics after "view".
nlohmann::ordered_json summaryJson(const ScenarioSpec& spec, const Runner& r, const Metrics& metrics,
                                   const TickKinematics& kin, long covered_from, double wall, const std::string& error) {
  const sim::World& w = r.world();
  const Model& m = w.model();
  const nlohmann::ordered_json mj = metrics.json(w.config().dt);
  nlohmann::ordered_json s;
  s["scenario"] = spec.name;
  s["scenario_path"] = spec.path;
  s["fell"] = metrics.fell;
  s["fell_reason"] = metrics.fell ? nlohmann::ordered_json(metrics.fell_reason) : nullptr;
  s["fell_time_s"] = metrics.fell ? nlohmann::ordered_json(metrics.fell_time) : nullptr;
  s["duration_s"] = w.state().t;
  s["planned_duration_s"] = spec.duration;
  s["steps"] = w.state().step;
  s["first_step"] = covered_from;
  s["controller_ticks"] = metrics.ticks;
  s["state_hash"] = io::hex64(w.stateHash());
  s["run_hash"] = io::hex64(metrics.run_hash);
  s["wall_time_s"] = wall;
  s["error"] = error.empty() ? nullptr : nlohmann::ordered_json(error);
  s["metrics_kind"] = r.metricsKind() == MetricsKind::Pendulum ? "pendulum" : "humanoid";
  s["view"] = spec.outputs.view;
  for (const std::string& k : headlineKeys(r.metricsKind())) s[k] = mj[k];
  s["metrics"] = mj;
  if (const control::BalanceGains* g = r.gains())
    s["gains"] = {{"k_px", g->k_px}, {"k_py", g->k_py}, {"k_vx", g->k_vx}, {"k_vy", g->k_vy}};
  Data d0(m);
  centerOfMass(m, d0, r.initialQ());
  s["model"] = {{"mass_kg", d0.mass}, {"initial_com_height_m", kin.com_h0}};
  return s;
}

// runScenario (files = true) and runScenarioMetrics (files = false: no folder,
// no CSV files, the log only at log_only).
RunResult runWithOutputs(const ScenarioSpec& spec, const RunOptions& opt, bool files, const std::string& log_only) {
  namespace fs = std::filesystem;
  RunResult res;
  Runner r(spec);
  res.model_warnings = r.modelWarnings();
  const Start start = resumeFrom(r, opt.resume_path);
  if (files) makeFolder(opt.out_dir);
  auto file = [&](const char* n) { return (fs::path(opt.out_dir) / n).string(); };

  const std::string log_path = files ? (opt.write_log ? file("run.flog") : std::string()) : log_only;
  RunOutputs outputs(r, log_path, start.checkpoint, files ? opt.out_dir : std::string());
  auto& o = RunOutputsAccess::impl(outputs);
  if (!start.run_state.empty()) o.metrics.restore(start.run_state, opt.resume_path);
  ProgressObserver progress(opt.progress);
  std::optional<CheckpointAt> ckpt;
  std::vector<RunObserver*> obs = outputs.observers();
  if (opt.checkpoint_at >= 0 && !opt.checkpoint_path.empty()) {
    ckpt.emplace(opt.checkpoint_at, opt.checkpoint_path, o.metrics);
    obs.push_back(&*ckpt);
  }
  obs.push_back(&progress);

  const auto wall0 = std::chrono::steady_clock::now();
  if (r.run(obs) != sim::StepStatus::Ok) res.error = r.lastError();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();

  const nlohmann::ordered_json s = summaryJson(spec, r, o.metrics, o.kin, start.covered_from, wall, res.error);
  for (const std::string& k : headlineKeys(r.metricsKind())) res.headline.emplace_back(k, s[k].dump());
  if (o.log) {
    res.files.push_back(log_path);
    res.log_records = o.log->records();
    res.log_bytes = o.log->bytesWritten();
  }
  res.summary = s.dump(2) + "\n";
  res.fell = o.metrics.fell;
  res.fell_reason = o.metrics.fell ? o.metrics.fell_reason : "";
  res.fell_time_s = o.metrics.fell ? o.metrics.fell_time : 0.0;
  res.first_step = start.step + 1;
  res.last_step = r.stepCount();
  res.duration_s = r.world().state().t;
  res.wall_time_s = wall;
  res.state_hash = io::hex64(r.world().stateHash());
  res.run_hash = io::hex64(o.metrics.run_hash);
  res.checkpoint_written = ckpt && ckpt->written;
  if (!files) return res;
  // signals.csv and sticks.csv were written as the run went and renamed into
  // place when it ended (their observers' onFinish).
  res.files.push_back(o.csv.path());
  if (o.sticks.enabled()) res.files.push_back(o.sticks.path());
  io::writeFileAtomic(file("summary.json"), res.summary);
  res.files.push_back(file("summary.json"));
  return res;
}

}  // namespace

RunResult runScenario(const ScenarioSpec& spec, const RunOptions& opt) { return runWithOutputs(spec, opt, true, ""); }

RunResult runScenarioMetrics(const ScenarioSpec& spec, const std::string& log_path) {
  RunOptions opt;
  opt.progress = false;
  return runWithOutputs(spec, opt, false, log_path);
}

}  // namespace fulcrum::scenario
