#include "bench/peers/mujoco_adapter.h"

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <unistd.h>

#include <Eigen/Eigenvalues>
#include <urdf_parser/urdf_parser.h>

namespace fulcrum::oracle {

namespace {

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Erases every [open ... close] span.
void eraseSpans(std::string& s, const std::string& open, const std::string& close) {
  size_t pos = 0;
  while ((pos = s.find(open, pos)) != std::string::npos) {
    const size_t e = s.find(close, pos + open.size());
    if (e == std::string::npos) throw std::runtime_error("unterminated " + open);
    s.erase(pos, e + close.size() - pos);
  }
}

bool isNameEnd(char c) { return c == ' ' || c == '>' || c == '/' || c == '\n' || c == '\t' || c == '\r'; }

// Erases every <tag .../> and <tag ...>...</tag> (the tag must not nest in itself).
void eraseElements(std::string& s, const std::string& tag) {
  const std::string open = "<" + tag, close = "</" + tag + ">";
  size_t pos = 0;
  while ((pos = s.find(open, pos)) != std::string::npos) {
    if (pos + open.size() >= s.size() || !isNameEnd(s[pos + open.size()])) {
      pos += open.size();
      continue;
    }
    const size_t gt = s.find('>', pos);
    if (gt == std::string::npos) throw std::runtime_error("unterminated " + open);
    if (s[gt - 1] == '/') {
      s.erase(pos, gt + 1 - pos);
      continue;
    }
    const size_t e = s.find(close, gt);
    if (e == std::string::npos) throw std::runtime_error("unterminated " + open);
    s.erase(pos, e + close.size() - pos);
  }
}

Mat3 quatToMat(const double* q) {  // MuJoCo order w x y z
  return Quat(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
}

}  // namespace

// ---------------------------------------------------------------------------

std::string urdfForMujoco(const std::string& urdf_xml, const MujocoUrdfOptions& options) {
  std::string s = urdf_xml;
  eraseSpans(s, "<!--", "-->");
  eraseElements(s, "visual");
  eraseElements(s, "collision");
  eraseElements(s, "mujoco");
  size_t robot = s.find("<robot");
  while (robot != std::string::npos && !isNameEnd(s[robot + 6])) robot = s.find("<robot", robot + 6);
  if (robot == std::string::npos) throw std::runtime_error("no <robot> element");
  const size_t gt = s.find('>', robot);
  if (gt == std::string::npos) throw std::runtime_error("unterminated <robot>");
  s.insert(gt + 1,
           std::string("\n  <mujoco><compiler fusestatic=\"") + (options.fuse_static ? "true" : "false") +
               "\" discardvisual=\"true\""
           " balanceinertia=\"false\" inertiafromgeom=\"false\"/></mujoco>\n");
  if (options.floating) {
    if (options.root_link.empty()) throw std::runtime_error("floating: root link name required");
    if (s.find("<link name=\"world\"") != std::string::npos)
      throw std::runtime_error("the URDF already has a link named world");
    const size_t end = s.rfind("</robot>");
    if (end == std::string::npos) throw std::runtime_error("no </robot>");
    s.insert(end, "  <link name=\"world\"/>\n  <joint name=\"" + options.free_joint_name +
                      "\" type=\"floating\"><parent link=\"world\"/><child link=\"" +
                      options.root_link + "\"/></joint>\n");
  }
  return s;
}

// ---------------------------------------------------------------------------

std::unique_ptr<MujocoModel> MujocoModel::loadUrdf(const std::string& urdf_path, bool floating,
                                                   std::string* error, bool fuse_static) {
  const std::string xml = readFile(urdf_path);
  MujocoUrdfOptions opt;
  opt.floating = floating;
  opt.fuse_static = fuse_static;
  if (floating) {
    const urdf::ModelInterfaceSharedPtr u = urdf::parseURDF(xml);
    if (!u || !u->getRoot()) {
      if (error) *error = "urdfdom cannot parse " + urdf_path;
      return nullptr;
    }
    opt.root_link = u->getRoot()->name;
  }
  const std::string prepared = urdfForMujoco(xml, opt);

  static std::atomic<int> counter{0};
  const std::filesystem::path tmp =
      std::filesystem::temp_directory_path() /
      ("fulcrum_oracle_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) + ".urdf");
  {
    std::ofstream out(tmp, std::ios::binary);
    out << prepared;
    if (!out) {
      if (error) *error = "cannot write " + tmp.string();
      return nullptr;
    }
  }
  char err[1024] = "";
  mjModel* m = mj_loadXML(tmp.c_str(), nullptr, err, sizeof(err));
  std::error_code ec;
  std::filesystem::remove(tmp, ec);
  if (!m) {
    if (error) *error = std::string("MuJoCo: ") + err;
    return nullptr;
  }
  std::unique_ptr<MujocoModel> out(new MujocoModel());
  out->m = m;
  out->d = mj_makeData(m);
  if (floating) out->free_joint_name = opt.free_joint_name;
  return out;
}

MujocoModel::~MujocoModel() {
  if (d) mj_deleteData(d);
  if (m) mj_deleteModel(m);
}

void MujocoModel::neutralize() {
  urdf_damping.assign(m->dof_damping, m->dof_damping + m->nv);
  for (int k = 0; k < m->nv; ++k) {
    m->dof_damping[k] = 0.0;
    m->dof_armature[k] = 0.0;
    m->dof_frictionloss[k] = 0.0;
  }
  for (int j = 0; j < m->njnt; ++j) {
    m->jnt_stiffness[j] = 0.0;
    m->jnt_limited[j] = 0;
  }
  m->opt.disableflags |= mjDSBL_CONSTRAINT | mjDSBL_EQUALITY | mjDSBL_FRICTIONLOSS | mjDSBL_LIMIT |
                         mjDSBL_CONTACT | mjDSBL_PASSIVE | mjDSBL_ACTUATION;
}

double MujocoModel::writeExactInertias(const std::string& urdf_path) {
  const urdf::ModelInterfaceSharedPtr u = urdf::parseURDF(readFile(urdf_path));
  if (!u) throw std::runtime_error("urdfdom cannot parse " + urdf_path);
  double worst = 0.0;
  bool flags_changed = false;
  for (int b = 1; b < m->nbody; ++b) {
    const char* nm = mj_id2name(m, mjOBJ_BODY, b);
    const std::string name = nm ? nm : "";
    const urdf::LinkConstSharedPtr link = u->getLink(name);
    if (!link) throw std::runtime_error("MuJoCo body '" + name + "' is not a URDF link");
    if (!link->inertial) {
      if (m->body_mass[b] != 0.0)
        throw std::runtime_error("body '" + name + "': no <inertial> but MuJoCo mass " +
                                 std::to_string(m->body_mass[b]));
      continue;
    }
    const urdf::Inertial& in = *link->inertial;
    if (std::abs(m->body_mass[b] - in.mass) > 1e-15 * std::max(1.0, in.mass))
      throw std::runtime_error("body '" + name + "': mass mismatch");
    const Vec3 c(in.origin.position.x, in.origin.position.y, in.origin.position.z);
    if ((Vec3(m->body_ipos[3 * b], m->body_ipos[3 * b + 1], m->body_ipos[3 * b + 2]) - c)
            .cwiseAbs()
            .maxCoeff() > 1e-12)
      throw std::runtime_error("body '" + name + "': CoM mismatch");
    double qx, qy, qz, qw;
    in.origin.rotation.getQuaternion(qx, qy, qz, qw);
    const Mat3 Ro = Quat(qw, qx, qy, qz).normalized().toRotationMatrix();
    Mat3 I;
    I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    const Mat3 Il = Ro * I * Ro.transpose();  // about the CoM, link axes

    // What MuJoCo built.
    const Mat3 Rq = quatToMat(m->body_iquat + 4 * b);
    const Vec3 lam_mj(m->body_inertia[3 * b], m->body_inertia[3 * b + 1], m->body_inertia[3 * b + 2]);
    const Mat3 Imj = Rq * lam_mj.asDiagonal() * Rq.transpose();
    const double scale = Il.cwiseAbs().maxCoeff();
    if (scale > 0.0) worst = std::max(worst, (Imj - Il).cwiseAbs().maxCoeff() / scale);

    // Exact principal axes. A tensor that is already diagonal in the link
    // frame keeps the identity (MuJoCo may have flagged the body "sameframe").
    Quat qv = Quat::Identity();
    Vec3 lam = Il.diagonal();
    if (Il(0, 1) != 0.0 || Il(0, 2) != 0.0 || Il(1, 2) != 0.0) {
      Eigen::SelfAdjointEigenSolver<Mat3> es(Il);
      Mat3 V = es.eigenvectors();
      if (V.determinant() < 0.0) V.col(2) = -V.col(2);
      qv = Quat(V);
      lam = es.eigenvalues();
    }
    for (int k = 0; k < 3; ++k) m->body_inertia[3 * b + k] = lam[k];
    m->body_iquat[4 * b + 0] = qv.w();
    m->body_iquat[4 * b + 1] = qv.x();
    m->body_iquat[4 * b + 2] = qv.y();
    m->body_iquat[4 * b + 3] = qv.z();
    // MuJoCo skips the inertial-frame rotation of "sameframe" bodies (ipos = 0,
    // iquat = identity at compile time) and treats "simple" ones specially:
    // clear both flags when the written frame is no longer the body frame.
    const bool same = c.isZero(0.0) && qv.w() == 1.0 && qv.vec().isZero(0.0);
    if (!same && m->body_sameframe[b]) {
      m->body_sameframe[b] = 0;
      m->body_simple[b] = 0;
      flags_changed = true;
    }
  }
  if (flags_changed) {  // dof_simplenum: run length of simple dofs (as MuJoCo's compiler)
    int run = 0;
    for (int k = m->nv - 1; k >= 0; --k) {
      run = m->body_simple[m->dof_bodyid[k]] ? run + 1 : 0;
      m->dof_simplenum[k] = run;
    }
  }
  return worst;
}

// ---------------------------------------------------------------------------

StateMap::StateMap(const Model& fm, const MujocoModel& mj) {
  const mjModel* m = mj.m;
  floating_ = fm.floating;
  nv_ = fm.nv;
  if (m->nv != fm.nv) throw std::runtime_error("nv differs: MuJoCo " + std::to_string(m->nv) +
                                               ", Fulcrum " + std::to_string(fm.nv));
  mj_qadr_.assign(fm.njoints, -1);
  mj_vadr_.assign(fm.njoints, -1);
  f_q_.resize(fm.njoints);
  f_v_.resize(fm.njoints);
  f_of_mj_dof_.assign(m->nv, -1);
  for (int j = 0; j < m->njnt; ++j) {
    const int type = m->jnt_type[j];
    const char* nm = mj_id2name(m, mjOBJ_JOINT, j);
    const std::string name = nm ? nm : "";
    if (type == mjJNT_FREE) {
      if (!fm.floating) throw std::runtime_error("MuJoCo has a free joint, Fulcrum model is fixed-base");
      if (free_qadr_ >= 0) throw std::runtime_error("two free joints");
      if (fm.jtype.empty() || fm.jtype[0] != JointType::Free)
        throw std::runtime_error("Fulcrum body 0 is not a free-flyer");
      free_qadr_ = m->jnt_qposadr[j];
      free_vadr_ = m->jnt_dofadr[j];
      const int fv = fm.v_idx[0];
      for (int k = 0; k < 3; ++k) {
        f_of_mj_dof_[free_vadr_ + k] = fv + 3 + k;  // MuJoCo linear -> Fulcrum v_B
        f_of_mj_dof_[free_vadr_ + 3 + k] = fv + k;  // MuJoCo angular -> Fulcrum w_B
      }
      continue;
    }
    const int fj = fm.jointIndex(name);
    if (fj < 0) throw std::runtime_error("MuJoCo joint '" + name + "' not in the Fulcrum model");
    if (mj_qadr_[fj] >= 0) throw std::runtime_error("joint '" + name + "' matched twice");
    const JointType ft = fm.joint_types[fj];
    const bool ok = (type == mjJNT_HINGE && (ft == JointType::Revolute || ft == JointType::Continuous)) ||
                    (type == mjJNT_SLIDE && ft == JointType::Prismatic);
    if (!ok) throw std::runtime_error("joint '" + name + "': types differ");
    mj_qadr_[fj] = m->jnt_qposadr[j];
    mj_vadr_[fj] = m->jnt_dofadr[j];
    f_q_[fj] = fm.jointQ(fj);
    f_v_[fj] = fm.jointV(fj);
    f_of_mj_dof_[mj_vadr_[fj]] = f_v_[fj];
  }
  if (fm.floating && free_qadr_ < 0) throw std::runtime_error("Fulcrum model floats, MuJoCo's does not");
  for (int j = 0; j < fm.njoints; ++j)
    if (mj_qadr_[j] < 0) throw std::runtime_error("Fulcrum joint '" + fm.joint_names[j] + "' not in MuJoCo");
  for (int k = 0; k < m->nv; ++k)
    if (f_of_mj_dof_[k] < 0) throw std::runtime_error("MuJoCo dof " + std::to_string(k) + " unmapped");
}

MatX StateMap::T(const VecX& q) const {
  MatX T = MatX::Zero(nv_, nv_);
  for (int j = 0; j < static_cast<int>(mj_vadr_.size()); ++j) T(mj_vadr_[j], f_v_[j]) = 1.0;
  if (floating_) {
    const Mat3 R = Quat(q[3], q[4], q[5], q[6]).normalized().toRotationMatrix();
    T.block<3, 3>(free_vadr_, 3) = R;                                   // v_world = R v_B
    T.block<3, 3>(free_vadr_ + 3, 0) = Mat3::Identity();               // w_B
  }
  return T;
}

VecX StateMap::Tdotv(const VecX& q, const VecX& v) const {
  VecX out = VecX::Zero(nv_);
  if (floating_) {
    const Mat3 R = Quat(q[3], q[4], q[5], q[6]).normalized().toRotationMatrix();
    const Vec3 w = v.segment<3>(0), vb = v.segment<3>(3);
    out.segment<3>(free_vadr_) = R * w.cross(vb);
  }
  return out;
}

void StateMap::setState(const VecX& q, const VecX& v, mjData* d) const {
  if (floating_) {
    const Vec4 quat = q.segment<4>(3).normalized();
    for (int k = 0; k < 3; ++k) d->qpos[free_qadr_ + k] = q[k];
    for (int k = 0; k < 4; ++k) d->qpos[free_qadr_ + 3 + k] = quat[k];
  }
  for (int j = 0; j < static_cast<int>(mj_qadr_.size()); ++j) d->qpos[mj_qadr_[j]] = q[f_q_[j]];
  const VecX vmj = T(q) * v;
  for (int k = 0; k < nv_; ++k) d->qvel[k] = vmj[k];
}

VecX StateMap::forceToMujoco(const VecX& q, const VecX& f) const { return T(q) * f; }

// ---------------------------------------------------------------------------

MujocoResult evaluateMujoco(const Model& fm, const StateMap& map, MujocoModel& mj, const VecX& q,
                            const VecX& v, const VecX& tau, const std::vector<Force>* fext,
                            const VecX& a) {
  const mjModel* m = mj.m;
  mjData* d = mj.d;
  const int nv = m->nv;
  mj_resetData(m, d);
  map.setState(q, v, d);
  mj_kinematics(m, d);  // xipos, needed to express fext at the body CoM

  for (int i = 0; i < 6 * m->nbody; ++i) d->xfrc_applied[i] = 0.0;
  if (fext) {
    for (int b = 0; b < fm.nb; ++b) {
      const int id = mj_name2id(m, mjOBJ_BODY, fm.body_names[b].c_str());
      if (id < 0) throw std::runtime_error("no MuJoCo body '" + fm.body_names[b] + "'");
      const Force& F = (*fext)[b];
      const Vec3 f = F.lin();
      // Fulcrum's fext is about the body origin (MuJoCo's xpos, the same link
      // frame); MuJoCo's xfrc_applied couple is about the CoM (xipos).
      const Vec3 c(d->xipos[3 * id] - d->xpos[3 * id], d->xipos[3 * id + 1] - d->xpos[3 * id + 1],
                   d->xipos[3 * id + 2] - d->xpos[3 * id + 2]);
      const Vec3 n = F.ang() - c.cross(f);  // couple about the CoM
      for (int k = 0; k < 3; ++k) {
        d->xfrc_applied[6 * id + k] += f[k];
        d->xfrc_applied[6 * id + 3 + k] += n[k];
      }
    }
  }
  VecX tf = tau;
  if (fm.floating) tf.segment<6>(fm.v_idx[0]).setZero();  // passive free joint
  const VecX tmj = map.forceToMujoco(q, tf);
  for (int k = 0; k < nv; ++k) d->qfrc_applied[k] = tmj[k];

  mj_forward(m, d);
  mj_subtreeVel(m, d);

  MujocoResult r;
  MatX Mrow(nv, nv);
  {
    std::vector<mjtNum> dense(static_cast<size_t>(nv) * nv);
    mj_fullM(m, dense.data(), d->qM);
    for (int i = 0; i < nv; ++i)
      for (int j = 0; j < nv; ++j) Mrow(i, j) = dense[static_cast<size_t>(i) * nv + j];
  }
  const MatX T = map.T(q);
  const VecX Tdv = map.Tdotv(q, v);
  VecX bias(nv), qacc(nv);
  for (int k = 0; k < nv; ++k) {
    bias[k] = d->qfrc_bias[k];
    qacc[k] = d->qacc[k];
  }
  r.M = T.transpose() * Mrow * T;
  r.bias = T.transpose() * (bias + Mrow * Tdv);
  r.ddq = T.transpose() * (qacc - Tdv);
  r.mass = 0.0;
  for (int b = 0; b < m->nbody; ++b) r.mass += m->body_mass[b];
  r.com = Vec3(d->subtree_com[0], d->subtree_com[1], d->subtree_com[2]);
  r.lin_mom = r.mass * Vec3(d->subtree_linvel[0], d->subtree_linvel[1], d->subtree_linvel[2]);
  r.ang_mom = Vec3(d->subtree_angmom[0], d->subtree_angmom[1], d->subtree_angmom[2]);
  for (int b = 1; b < m->nbody; ++b) {
    const char* nm = mj_id2name(m, mjOBJ_BODY, b);
    r.body_names.push_back(nm ? nm : "");
    Mat3 R;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) R(i, j) = d->xmat[9 * b + 3 * i + j];
    r.body_pose.emplace_back(R, Vec3(d->xpos[3 * b], d->xpos[3 * b + 1], d->xpos[3 * b + 2]));
  }

  // Inverse dynamics at acceleration a (no external force, no applied force).
  for (int i = 0; i < 6 * m->nbody; ++i) d->xfrc_applied[i] = 0.0;
  for (int k = 0; k < nv; ++k) d->qfrc_applied[k] = 0.0;
  const VecX amj = T * a + Tdv;
  for (int k = 0; k < nv; ++k) d->qacc[k] = amj[k];
  mj_inverse(m, d);
  VecX finv(nv);
  for (int k = 0; k < nv; ++k) finv[k] = d->qfrc_inverse[k];
  r.tau_inv = T.transpose() * finv;
  return r;
}

}  // namespace fulcrum::oracle
