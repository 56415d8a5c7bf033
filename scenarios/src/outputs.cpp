// runScenario: the outputs of a run (signals.csv, sticks.csv, summary.json with
// the metrics, run.flog, a checkpoint) as observers on Runner::run()
// (docs/scenarios.md).
#include <unistd.h>

#include <algorithm>
#include <array>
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

using sim::shortest;

namespace {

Transform solePose(const Model& m, const Data& d, const sim::SoleSpec& s) { return d.oMf[m.frameIndex(s.frame)] * s.placement; }

// URDF roll-pitch-yaw of a rotation (R = Rz(yaw) Ry(pitch) Rx(roll)).
Vec3 rpyOf(const Mat3& R) {
  return Vec3(std::atan2(R(2, 1), R(2, 2)), std::asin(std::clamp(-R(2, 0), -1.0, 1.0)), std::atan2(R(1, 0), R(0, 0)));
}

double cross2(const Vec3& o, const Vec3& a, const Vec3& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// Convex hull (monotone chain) of points in the xy plane, counter-clockwise.
void hull(std::vector<Vec3>& pts, std::vector<Vec3>& out) {
  std::sort(pts.begin(), pts.end(), [](const Vec3& a, const Vec3& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  out.clear();
  if (pts.size() < 3) {
    out = pts;
    return;
  }
  std::vector<Vec3> h(2 * pts.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross2(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross2(h[k - 2], h[k - 1], pts[i - 1]) <= 0) --k;
    h[k++] = pts[i - 1];
  }
  h.resize(k - 1);
  out = h;
}

bool insideHull(const std::vector<Vec3>& h, const Vec3& p) {
  if (h.size() < 3) return false;
  for (std::size_t i = 0; i < h.size(); ++i)
    if (cross2(h[i], h[(i + 1) % h.size()], p) < 0) return false;
  return true;
}

bool wants(const OutputSpec& o, const char* g) { return std::find(o.signals.begin(), o.signals.end(), g) != o.signals.end(); }

// ',' and the shortest round-trip text of x (as io::shortest), without a
// temporary string.
void csvAppend(std::string& out, double x) {
  if (!std::isfinite(x)) {
    out += ',';
    out += shortest(x);
    return;
  }
  char b[40];
  b[0] = ',';
  const auto r = std::to_chars(b + 1, b + sizeof b, x);
  out.append(b, r.ptr);
}

class Progress {
 public:
  explicit Progress(bool on) : on_(on), t0_(std::chrono::steady_clock::now()) {}
  void update(double frac, double t, double total) {
    if (!on_) return;
    const auto now = std::chrono::steady_clock::now();
    const double wall = std::chrono::duration<double>(now - t0_).count();
    if (wall < 2.0 || std::chrono::duration<double>(now - last_).count() < 0.1) return;
    last_ = now;
    const int width = 30, filled = static_cast<int>(frac * width);
    char buf[160];
    std::snprintf(buf, sizeof buf, "\r[%-*s] %3d%%  t = %.2f / %.2f s  (%.0f s)", width,
                  std::string(static_cast<std::size_t>(std::clamp(filled, 0, width)), '#').c_str(),
                  static_cast<int>(frac * 100), t, total, wall);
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
  explicit TickKinematics(const Runner& r) : d(r.world().model()) {}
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
      for (int a = 0; a < 2; ++a)
        for (int b = 0; b < 2; ++b) corners_.push_back(X.actPoint(Vec3((a - 0.5) * sp.length, (b - 0.5) * sp.width, 0.0)));
    }
    c /= static_cast<double>(std::max<std::size_t>(1, r.supportSoles().size()));
    support_centre = c;
    com = d.com;
    L = angularMomentumAbout(d, c);
    rG = d.com - c;
    hull(corners_, poly_);
    inside = insideHull(poly_, d.com);
    com_offset = std::hypot(d.com.x() - c.x(), d.com.y() - c.y());
  }
  std::vector<Vec3> corners_, poly_;
};

// signals.csv: one row per controller tick.
class SignalsCsv : public RunObserver {
 public:
  SignalsCsv(const Runner& r, const TickKinematics& kin) : kin_(kin) {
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
    const Model& m = r.world().model();
    const auto& soles = r.world().contact().soles();
    text = "t";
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
    text += "\n";
  }
  void onStep(const Runner& r) override {
    const sim::World& w = r.world();
    const long k = w.state().step - 1;  // the step that started at the tick
    if (!isTick(r, k)) return;
    const Model& m = w.model();
    const auto& soles = w.contact().soles();
    const auto& wr = w.soleWrenches();
    const sim::SensorReadings& sens = w.sensors();
    const Data& d = kin_.d;
    const double t = static_cast<double>(k) * w.config().dt;
    row_ = shortest(t);
    if (g_torque_) {
      const control::BalanceSnapshot& snap = bal_->last();
      for (std::size_t f = 0; f < r.supportSoles().size(); ++f) {
        csvAppend(row_, snap.foot_tau_desired[f].x());
        csvAppend(row_, snap.foot_tau_desired[f].y());
        csvAppend(row_, snap.foot_tau_measured[f].x());
        csvAppend(row_, snap.foot_tau_measured[f].y());
      }
    }
    if (g_zmp_)
      for (std::size_t s = 0; s < soles.size(); ++s) {
        const sim::ForceTorqueReading& ft = sens.ft[s];
        csvAppend(row_, ft.valid_zmp ? ft.zmp_sole.x() : 0.0);
        csvAppend(row_, ft.valid_zmp ? ft.zmp_sole.y() : 0.0);
        row_ += ft.valid_zmp ? ",1" : ",0";
        csvAppend(row_, ft.normal_force);
        row_ += ',';
        row_ += std::to_string(wr[s].points_in_contact);
      }
    if (g_angle_) {
      Transform X_WG;
      Motion vg;
      r.ground()->evaluate(t, X_WG, vg);
      const Vec3 g = rpyOf(X_WG.R);
      csvAppend(row_, g.x());
      csvAppend(row_, g.y());
      for (const auto& s : soles) {
        const Vec3 a = rpyOf(solePose(m, d, s.spec).R);
        csvAppend(row_, a.x());
        csvAppend(row_, a.y());
      }
    }
    if (g_mom_) {
      for (int i = 0; i < 3; ++i) csvAppend(row_, kin_.L[i]);
      for (int i = 0; i < 3; ++i) csvAppend(row_, kin_.rG[i]);
      csvAppend(row_, bal_ ? bal_->last().tau_desired.x() : 0.0);
      csvAppend(row_, bal_ ? bal_->last().tau_desired.y() : 0.0);
    }
    if (g_com_)
      for (int i = 0; i < 3; ++i) csvAppend(row_, kin_.com[i]);
    if (g_base_) {
      const Vec3 rpy = rpyOf(d.oMi[0].R);
      for (int i = 0; i < 3; ++i) csvAppend(row_, d.oMi[0].p[i]);
      for (int i = 0; i < 3; ++i) csvAppend(row_, rpy[i]);
    }
    if (g_joints_)
      for (int j = 0; j < m.njoints; ++j) csvAppend(row_, sens.q[j]);
    row_ += '\n';
    text += row_;
  }

  std::string text;

 private:
  const TickKinematics& kin_;
  const control::BalanceController* bal_ = nullptr;
  bool g_torque_, g_zmp_, g_angle_, g_mom_, g_com_, g_base_, g_joints_;
  std::string row_;
};

// sticks.csv: the bodies, frames, soles and ground every sticks_every seconds (on ticks).
class Sticks : public RunObserver {
 public:
  Sticks(const Runner& r, const TickKinematics& kin) : kin_(kin) {
    const double every = r.spec().outputs.sticks_every;
    every_ = every > 0 ? std::max(1L, stepsFor(every, r.world().config().dt)) : 0;
  }
  bool enabled() const { return every_ > 0; }
  void beforeStep(const Runner& r) override {
    const sim::World& w = r.world();
    const long k = w.state().step;
    if (every_ == 0 || !isTick(r, k) || k % every_ != 0) return;
    const Model& m = w.model();
    const Data& d = kin_.d;
    const std::string ts = shortest(w.state().t);
    for (int b = 0; b < m.nb; ++b) {
      const Vec3& p = d.oMi[b].p;
      text += ts + ",body," + m.body_names[b] + "," + (m.parent[b] >= 0 ? m.body_names[m.parent[b]] : "") + "," +
              shortest(p.x()) + "," + shortest(p.y()) + "," + shortest(p.z()) + "\n";
    }
    for (const Frame& f : m.frames) {
      // Welded links and extra frames (sensor frames, tips), not the bodies themselves.
      if (f.body < 0 || f.name == m.body_names[f.body]) continue;
      const Vec3 p = d.oMi[f.body].actPoint(f.placement.p);
      text += ts + ",frame," + f.name + "," + m.body_names[f.body] + "," + shortest(p.x()) + "," + shortest(p.y()) + "," +
              shortest(p.z()) + "\n";
    }
    for (const auto& s : w.contact().soles()) {
      const Transform X = solePose(m, d, s.spec);
      for (int c = 0; c < 4; ++c) {
        const int a = c == 1 || c == 2, b = c >= 2;
        const Vec3 p = X.actPoint(Vec3((a - 0.5) * s.spec.length, (b - 0.5) * s.spec.width, 0.0));
        text += ts + ",sole," + s.spec.name + "," + std::to_string(c) + "," + shortest(p.x()) + "," + shortest(p.y()) + "," +
                shortest(p.z()) + "\n";
      }
    }
    Transform X_WG;
    Motion vg;
    r.ground()->evaluate(w.state().t, X_WG, vg);
    for (int a = 0; a < 3; ++a) {
      const Vec3 p = a == 0 ? X_WG.p : Vec3(X_WG.p + X_WG.R.col(a - 1));
      text += ts + ",ground," + (a == 0 ? "origin" : a == 1 ? "x_axis" : "y_axis") + ",," + shortest(p.x()) + "," +
              shortest(p.y()) + "," + shortest(p.z()) + "\n";
    }
  }

  std::string text = "t,kind,name,parent,x,y,z\n";

 private:
  const TickKinematics& kin_;
  long every_ = 0;
};

// The metrics, the fall criteria and the run hash (docs/scenarios.md, "Metrics").
class Metrics : public RunObserver {
 public:
  explicit Metrics(const TickKinematics& kin) : kin_(kin) {}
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
    return m;
  }

  std::uint64_t run_hash = sim::kFnvOffset;
  long ticks = 0;
  bool fell = false, window = true;
  std::string fell_reason;
  double fell_time = -1.0, window_end = -1.0;

 private:
  void fall(const char* why, double t) {
    fell = true;
    fell_reason = why;
    fell_time = t;
  }
  const TickKinematics& kin_;
  const control::BalanceController* bal_ = nullptr;
  std::vector<std::array<bool, 2>> axis_on_;
  double err2 = 0.0, des2 = 0.0, zmp_max = 0.0, com_max = 0.0, min_base = 1e300, L2 = 0.0, airborne = 0.0;
  long err_n = 0, lift_steps = 0, window_ticks = 0;
  bool inside_all = true;
};

// Writes a checkpoint after step K.
class CheckpointAt : public RunObserver {
 public:
  CheckpointAt(long k, std::string path) : k_(k), path_(std::move(path)) {}
  void onStart(const Runner& r) override { maybe(r); }
  void onStep(const Runner& r) override { maybe(r); }
  bool written = false;

 private:
  void maybe(const Runner& r) {
    if (written || r.stepCount() != k_) return;
    sim::writeCheckpoint(path_, r.checkpoint());
    written = true;
  }
  long k_;
  std::string path_;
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
  Impl(const Runner& r, const std::string& log_path, const std::string& start_checkpoint, bool signals = true)
      : kin(r), csv(r, kin), sticks(r, kin), metrics(kin) {
    // Without the signals (a sweep's variant), the CSV texts are not built:
    // the observers only read the runner, so the metrics are the same.
    if (signals) observers = {&kin, &sticks, &csv, &metrics};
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

RunOutputs::RunOutputs(const Runner& r, const std::string& log_path, const std::string& start_checkpoint, bool signals)
    : impl_(std::make_unique<Impl>(r, log_path, start_checkpoint, signals)) {}

struct RunOutputsAccess {
  static RunOutputs::Impl& impl(RunOutputs& o) { return *o.impl_; }
};
RunOutputs::~RunOutputs() = default;
const std::vector<RunObserver*>& RunOutputs::observers() const { return impl_->observers; }

namespace {

// runScenario (files = true) and runScenarioMetrics (files = false: no folder,
// no CSV texts, the log only at opt.log_path).
RunResult runWithOutputs(const ScenarioSpec& spec, const RunOptions& opt, bool files, const std::string& log_only) {
  namespace fs = std::filesystem;
  RunResult res;
  Runner r(spec);
  sim::World& w = r.world();
  const Model& m = w.model();
  const double dt = w.config().dt;
  res.model_warnings = r.modelWarnings();

  std::string start_checkpoint;
  if (!opt.resume_path.empty()) {
    const sim::Checkpoint ck = sim::readCheckpoint(opt.resume_path);
    r.restore(ck, opt.resume_path);
    start_checkpoint = sim::encodeCheckpoint(ck);
  }
  const long start = r.stepCount();

  std::error_code ec;
  if (files) {
    fs::create_directories(opt.out_dir, ec);
    if (ec || !fs::is_directory(opt.out_dir, ec))
      throw ScenarioError(opt.out_dir + ": cannot create the output folder: " + (ec ? ec.message() : "not a folder"));
  }
  const std::string dir = fs::path(opt.out_dir).string();
  auto file = [&](const char* n) { return (fs::path(dir) / n).string(); };

  const std::string log_path = files ? (opt.write_log ? file("run.flog") : std::string()) : log_only;
  RunOutputs outputs(r, log_path, start_checkpoint, files);
  const TickKinematics& kin = RunOutputsAccess::impl(outputs).kin;
  const SignalsCsv& csv = RunOutputsAccess::impl(outputs).csv;
  const Sticks& sticks = RunOutputsAccess::impl(outputs).sticks;
  const Metrics& metrics = RunOutputsAccess::impl(outputs).metrics;
  const std::optional<LogObserver>& log = RunOutputsAccess::impl(outputs).log;
  ProgressObserver progress(opt.progress);
  std::optional<CheckpointAt> ckpt;
  std::vector<RunObserver*> obs = outputs.observers();
  if (opt.checkpoint_at >= 0 && !opt.checkpoint_path.empty()) {
    ckpt.emplace(opt.checkpoint_at, opt.checkpoint_path);
    obs.push_back(&*ckpt);
  }
  obs.push_back(&progress);

  const auto wall0 = std::chrono::steady_clock::now();
  if (r.run(obs) != sim::StepStatus::Ok) res.error = r.lastError();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();

  const nlohmann::ordered_json mj = metrics.json(dt);
  nlohmann::ordered_json s;
  s["scenario"] = spec.name;
  s["scenario_path"] = spec.path;
  s["fell"] = metrics.fell;
  s["fell_reason"] = metrics.fell ? nlohmann::ordered_json(metrics.fell_reason) : nullptr;
  s["fell_time_s"] = metrics.fell ? nlohmann::ordered_json(metrics.fell_time) : nullptr;
  s["duration_s"] = w.state().t;
  s["planned_duration_s"] = spec.duration;
  s["steps"] = w.state().step;
  s["first_step"] = start + 1;
  s["controller_ticks"] = metrics.ticks;
  s["state_hash"] = sim::hex64(w.stateHash());
  s["run_hash"] = sim::hex64(metrics.run_hash);
  s["wall_time_s"] = wall;
  s["error"] = res.error.empty() ? nullptr : nlohmann::ordered_json(res.error);
  const bool pend = r.metricsKind() == MetricsKind::Pendulum;
  s["metrics_kind"] = pend ? "pendulum" : "humanoid";
  s["view"] = spec.outputs.view;
  std::vector<const char*> head;
  if (pend) head = {"torque_rms_error", "foot_lift_time_s", "zmp_max_offset_m"};
  else head = {"com_max_offset_m", "min_base_height_m", "angular_momentum_rms", "com_inside_support"};
  for (const char* k : head) {
    s[k] = mj[k];
    res.headline.emplace_back(k, mj[k].dump());
  }
  s["metrics"] = mj;
  if (const control::BalanceGains* g = r.gains())
    s["gains"] = {{"k_px", g->k_px}, {"k_py", g->k_py}, {"k_vx", g->k_vx}, {"k_vy", g->k_vy}};
  {
    Data d0(m);
    centerOfMass(m, d0, r.initialQ());
    s["model"] = {{"mass_kg", d0.mass}, {"initial_com_height_m", kin.com_h0}};
  }

  if (log) {
    res.files.push_back(log_path);
    res.log_records = log->records();
    res.log_bytes = log->bytesWritten();
  }
  res.summary = s.dump(2) + "\n";
  res.fell = metrics.fell;
  res.fell_reason = metrics.fell ? metrics.fell_reason : "";
  res.fell_time_s = metrics.fell ? metrics.fell_time : 0.0;
  res.first_step = start + 1;
  res.last_step = w.state().step;
  res.duration_s = w.state().t;
  res.wall_time_s = wall;
  res.state_hash = sim::hex64(w.stateHash());
  res.run_hash = sim::hex64(metrics.run_hash);
  res.checkpoint_written = ckpt && ckpt->written;
  if (!files) return res;
  sim::writeFileAtomic(file("signals.csv"), csv.text);
  res.files.push_back(file("signals.csv"));
  if (sticks.enabled()) {
    sim::writeFileAtomic(file("sticks.csv"), sticks.text);
    res.files.push_back(file("sticks.csv"));
  }
  sim::writeFileAtomic(file("summary.json"), res.summary);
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
