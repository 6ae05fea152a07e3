// The MuJoCo engine: the world written as MJCF, compiled from memory, stepped as mj_step2 then
// mj_step1 so that poses, velocities and contacts are always those of the current state.
//
// Motors: each joint has a general actuator, force = gain * ctrl + bias * velocity within
// +-max_force, set before every step. A motor that can reach its target velocity within its
// force is a velocity servo of gain kv = motor_stiffness * M / dt (M the joint's effective
// inertia at spawn, 1 / (M^-1)_jj), integrated implicitly (MuJoCo's implicit integrator), so
// stable at any gain; one that cannot pushes with its whole force (as ODE's motor does at its
// limit; MuJoCo's implicit step would otherwise weaken a clamped servo). A motor of force 0
// exerts nothing. MuJoCo's errors never end the process: its error
// handler returns to the step that called it (longjmp out of MuJoCo's C frames), which
// reports the world diverged; its warnings are counted, never printed.

#include "robot3d/physics/mujoco/mujoco_engine.h"

#include <algorithm>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <numbers>

#include <mujoco/mujoco.h>

#include "robot3d/common/error.h"
#include "robot3d/physics/mjcf_writer.h"

namespace robot3d {
namespace {

// MuJoCo's error and warning handlers are process-wide function pointers; what they report
// goes to the calling thread's buffers, and an error jumps back to the guarded call below
thread_local std::jmp_buf* tls_jump = nullptr;
thread_local char tls_error[512];

void OnMujocoError(const char* message) {
  std::snprintf(tls_error, sizeof tls_error, "%s", message);
  if (tls_jump != nullptr) std::longjmp(*tls_jump, 1);
}

void OnMujocoWarning(const char*) {}  // counted in mjData::warning, read after each step

void InstallHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = &OnMujocoError;
    mju_user_warning = &OnMujocoWarning;
  });
}

// Runs fn(arg) so that a MuJoCo error returns false (its message in tls_error) instead of
// ending the process. fn must hold no object with a destructor while it calls MuJoCo.
bool Guarded(void (*fn)(void*), void* arg) {
  std::jmp_buf jump;
  std::jmp_buf* previous = tls_jump;
  tls_jump = &jump;
  if (setjmp(jump) != 0) {
    tls_jump = previous;
    return false;
  }
  fn(arg);
  tls_jump = previous;
  return true;
}

struct LoadCall {
  const char* xml;
  std::size_t size;
  const std::vector<MjcfFile>* files;  ///< what the document refers to, put beside it
  char* error;
  int error_size;
  mjModel* model;
};

void LoadFn(void* p) {
  auto* c = static_cast<LoadCall*>(p);
  auto* vfs = static_cast<mjVFS*>(std::calloc(1, sizeof(mjVFS)));
  if (vfs == nullptr) return;
  mj_defaultVFS(vfs);
  bool made = mj_makeEmptyFileVFS(vfs, "world.xml", static_cast<int>(c->size)) == 0;
  if (made) std::memcpy(vfs->filedata[mj_findFileVFS(vfs, "world.xml")], c->xml, c->size);
  for (const MjcfFile& file : *c->files) {
    made = made &&
           mj_makeEmptyFileVFS(vfs, file.name.c_str(), static_cast<int>(file.bytes.size())) == 0;
    if (made)
      std::memcpy(vfs->filedata[mj_findFileVFS(vfs, file.name.c_str())], file.bytes.data(),
                  file.bytes.size());
  }
  if (made) c->model = mj_loadXML("world.xml", vfs, c->error, c->error_size);
  mj_deleteVFS(vfs);
  std::free(vfs);
}

// MuJoCo's model of `mjcf`, or nullptr with its message in `error`
mjModel* LoadMjcf(const std::string& mjcf, const std::vector<MjcfFile>& files, std::string& error) {
  InstallHandlers();
  char message[1000] = "";
  LoadCall call{mjcf.data(), mjcf.size(), &files, message, sizeof message, nullptr};
  if (!Guarded(&LoadFn, &call)) {
    error = tls_error;
    return nullptr;
  }
  if (call.model == nullptr) error = message[0] ? message : "MuJoCo could not load the model";
  return call.model;
}

// MuJoCo's message, with what it means for a robot3d world where that is known
std::string Explained(std::string error) {
  // one line: MuJoCo's XML messages span several
  for (char& c : error)
    if (c == '\n' || c == '\r') c = ' ';
  // MJCF nests a body in its parent: the XML reader (tinyxml2) stops at 100 levels
  if (error.find("XML_ELEMENT_DEPTH_EXCEEDED") != std::string::npos)
    return "a chain of bodies nested deeper than MuJoCo's XML reader takes (tinyxml2: elements 100 "
           "deep, about 97 bodies): " +
           error;
  // its data are allocated at the largest size: memory grows with the constraint rows squared
  if (error.find("could not create mjData") != std::string::npos)
    return "the world is too large for MuJoCo 2.2.2's memory (it grows with the square of the "
           "contact constraints; use fewer robots or the ode engine): " +
           error;
  return error;
}

// The models compiled lately, by their MJCF text: a world rebuilt on Reset, or the next
// evaluation's world of the same robots, copies its model instead of compiling it again
// (compiling is most of the cost of building a small world). Shared by every thread.
class ModelCache {
 public:
  static ModelCache& Instance() {
    static ModelCache cache;
    return cache;
  }
  ~ModelCache() {
    for (Entry& e : entries_) mj_deleteModel(e.model);
  }
  /// A copy of the compiled `mjcf` with the `files` it refers to (the caller deletes it);
  /// throws robot3d::Error.
  mjModel* Copy(const std::string& mjcf, const std::vector<MjcfFile>& files) {
    std::lock_guard<std::mutex> lock(mutex_);
    // the files are part of the model: the key is the document and every file's bytes
    std::string key = mjcf;
    for (const MjcfFile& f : files)
      key.append(1, '\0').append(f.name).append(1, '\0').append(f.bytes);
    for (std::size_t k = 0; k < entries_.size(); ++k) {
      if (entries_[k].mjcf == key) {
        std::rotate(entries_.begin(), entries_.begin() + static_cast<std::ptrdiff_t>(k),
                    entries_.begin() + static_cast<std::ptrdiff_t>(k) + 1);
        return CopyOf(entries_.front().model);
      }
    }
    std::string error;
    mjModel* model = LoadMjcf(mjcf, files, error);
    if (model == nullptr) {
      throw Error("MuJoCo: " + Explained(error));
    }
    if (entries_.size() == kEntries) {
      mj_deleteModel(entries_.back().model);
      entries_.pop_back();
    }
    entries_.insert(entries_.begin(), Entry{std::move(key), model});
    return CopyOf(model);
  }

 private:
  static constexpr std::size_t kEntries = 8;
  struct Entry {
    std::string mjcf;
    mjModel* model;
  };
  static mjModel* CopyOf(const mjModel* model) {
    mjModel* copy = mj_copyModel(nullptr, model);
    if (copy == nullptr) throw Error("MuJoCo: cannot copy a model");
    return copy;
  }
  std::mutex mutex_;
  std::vector<Entry> entries_;
};

mjModel* CompiledModel(const std::string& mjcf, const std::vector<MjcfFile>& files) {
  return ModelCache::Instance().Copy(mjcf, files);
}

struct ModelData {
  mjModel* m;
  mjData* d;
  /// per MuJoCo geom: its wheel's rollers (null: none); null when the world has no rollers
  const std::vector<const ModelRollers*>* rollers = nullptr;
};

// A contact of a wheel with rollers grips along RollerGrip and slips across it: its frame's
// first tangent turned onto the grip, the friction across it scaled. The constraints (made
// from the contacts in mj_fwdPosition) and the velocity stage that reads them are then made
// again; MuJoCo 2.2's constraint arrays are of fixed size (njmax), so making them twice is
// safe.
void GripRollers(const mjModel* m, mjData* d, const std::vector<const ModelRollers*>& rollers) {
  bool changed = false;
  for (int c = 0; c < d->ncon; ++c) {
    mjContact& con = d->contact[c];
    if (con.dim < 3) continue;
    const int g = rollers[static_cast<std::size_t>(con.geom1)] ? con.geom1 : con.geom2;
    const ModelRollers* r = rollers[static_cast<std::size_t>(g)];
    if (r == nullptr) continue;
    const int body = m->geom_bodyid[g];
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    for (int i = 0; i < 3; ++i) {
      pose.translation()[i] = d->xpos[3 * body + i];
      for (int k = 0; k < 3; ++k) pose.linear()(i, k) = d->xmat[9 * body + 3 * i + k];
    }
    const Eigen::Vector3d normal(con.frame[0], con.frame[1], con.frame[2]);
    const Eigen::Vector3d grip =
        RollerGrip(*r, pose, Eigen::Vector3d(con.pos[0], con.pos[1], con.pos[2]), normal);
    if (grip.squaredNorm() == 0) continue;
    const Eigen::Vector3d across = normal.cross(grip);
    for (int i = 0; i < 3; ++i) {
      con.frame[3 + i] = grip[i];
      con.frame[6 + i] = across[i];
    }
    // a pyramid edge of no friction at all is degenerate: at least 1e-3 of the grip's
    con.friction[1] = con.friction[0] * std::max(r->friction_ratio, 1e-3);
    changed = true;
  }
  if (!changed) return;
  mj_makeConstraint(m, d);
  mj_projectConstraint(m, d);
  mj_fwdVelocity(m, d);
}

struct MakeDataCall {
  const mjModel* m;
  mjData* d;
};

void MakeDataFn(void* p) {
  auto* c = static_cast<MakeDataCall*>(p);
  c->d = mj_makeData(c->m);
}

void ForwardFn(void* p) {
  auto* c = static_cast<ModelData*>(p);
  mj_forward(c->m, c->d);
  if (c->rollers) {
    GripRollers(c->m, c->d, *c->rollers);
    // the stages after the velocity one, of the rebuilt constraints
    mj_fwdActuation(c->m, c->d);
    mj_fwdAcceleration(c->m, c->d);
    mj_fwdConstraint(c->m, c->d);
  }
}

void StepFn(void* p) {
  auto* c = static_cast<ModelData*>(p);
  mj_step2(c->m, c->d);
  mj_step1(c->m, c->d);
  if (c->rollers) GripRollers(c->m, c->d, *c->rollers);
}

const char* WarningName(int w) {
  switch (w) {
    case mjWARN_INERTIA:
      return "a (near) singular inertia matrix";
    case mjWARN_CONTACTFULL:
      return "too many contacts";
    case mjWARN_CNSTRFULL:
      return "too many constraints";
    case mjWARN_BADQPOS:
      return "a bad number in a position";
    case mjWARN_BADQVEL:
      return "a bad number in a velocity";
    case mjWARN_BADQACC:
      return "a bad number in an acceleration";
    case mjWARN_BADCTRL:
      return "a bad number in a control";
    default:
      return "a warning";
  }
}

class MujocoEngine final : public PhysicsEngine {
 public:
  MujocoEngine(const std::vector<RobotPlacement>& robots, const SimOptions& options);
  ~MujocoEngine() override {
    if (d_) mj_deleteData(d_);
    if (m_) mj_deleteModel(m_);
  }
  MujocoEngine(const MujocoEngine&) = delete;
  MujocoEngine& operator=(const MujocoEngine&) = delete;

  const char* name() const override { return "mujoco"; }
  void Step(double dt, const WorldMotors& motors) override;
  const std::vector<ContactPair>& contacts() const override { return contacts_; }
  BodyMotion Body(int robot, int body) const override;
  Eigen::Vector3d PointVelocity(int robot, int body, const Eigen::Vector3d& point) const override;
  double JointPosition(int robot, int joint) const override;
  double JointVelocity(int robot, int joint) const override;
  double CastRay(int robot, int own_body, const Eigen::Vector3d& origin,
                 const Eigen::Vector3d& direction, double range) override;

 private:
  struct Joint {
    int qpos = 0, dof = 0, actuator = 0;
    bool hinge = true;
    double inertia = 0.0;  ///< kg m^2 or kg: the joint's effective inertia at spawn
  };
  struct Robot {
    std::vector<int> bodies;  ///< MuJoCo body id per Model::bodies
    std::vector<Joint> joints;
  };
  void Compile(const MjcfWorld& world);
  double EffectiveInertia(int dof);
  int BodyId(const std::string& name) const;

  SimOptions options_;
  std::vector<Robot> robots_;
  std::vector<ContactSide> geom_side_;  ///< per MuJoCo geom
  /// per MuJoCo geom: its wheel's rollers (null: none); empty when no geom has rollers
  std::vector<const ModelRollers*> geom_rollers_;
  std::vector<int> warnings_seen_;
  std::vector<ContactPair> contacts_;
  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
};

int MujocoEngine::BodyId(const std::string& name) const {
  return mj_name2id(m_, mjOBJ_BODY, name.c_str());
}

// what a force on dof `dof` alone moves: 1 / (M^-1)_dd at spawn (the diagonal M_dd above
// kMaxSolvedDofs degrees of freedom, where nv solves would cost more than the world's build)
double MujocoEngine::EffectiveInertia(int dof) {
  constexpr int kMaxSolvedDofs = 600;
  const double diagonal = d_->qM[m_->dof_Madr[dof]];
  if (m_->nv > kMaxSolvedDofs) return diagonal;
  std::vector<mjtNum> unit(static_cast<std::size_t>(m_->nv), 0.0), x(unit.size(), 0.0);
  unit[static_cast<std::size_t>(dof)] = 1.0;
  mj_solveM(m_, d_, x.data(), unit.data(), 1);
  const double inverse = x[static_cast<std::size_t>(dof)];
  return inverse > 0 && std::isfinite(inverse) ? 1.0 / inverse : diagonal;
}

void MujocoEngine::Compile(const MjcfWorld& world) {
  if (d_) mj_deleteData(d_);
  if (m_) mj_deleteModel(m_);
  d_ = nullptr;
  m_ = CompiledModel(WriteMjcf(world), MjcfFiles(world));
  MakeDataCall make{m_, nullptr};
  if (Guarded(&MakeDataFn, &make)) d_ = make.d;
  if (d_ == nullptr) throw Error("MuJoCo: " + Explained("could not create mjData"));
  ModelData call{m_, d_};
  if (!Guarded(&ForwardFn, &call)) throw Error(std::string("MuJoCo: ") + tls_error);
}

MujocoEngine::MujocoEngine(const std::vector<RobotPlacement>& robots, const SimOptions& options)
    : options_(options) {
  MjcfWorld world{robots, options, 0.005, {}};
  for (std::size_t r = 0; r < robots.size(); ++r) {
    const Model& m = *robots[r].model;
    const int robot = static_cast<int>(r);
    bool statics = false;
    for (const ModelGeom& g : m.collisions) statics = statics || g.body < 0;
    // a body on a joint to the world never touches its robot's static geoms (as on ODE)
    if (statics) {
      for (const ModelJoint& j : m.joints)
        if (j.parent_body < 0) world.exclusions.push_back({robot, j.child_body, -1});
    }
    if (!options.self_collision) {
      const int bodies = static_cast<int>(m.bodies.size());
      if (bodies > 200) {
        throw Error("self_collision = false on MuJoCo: at most 200 bodies per robot (" +
                    std::to_string(bodies) + ")");
      }
      for (int a = -1; a < bodies; ++a)
        for (int b = a + 1; b < bodies; ++b) world.exclusions.push_back({robot, a, b});
    }
  }
  Compile(world);
  // bodies of one robot that overlap at spawn never touch (as on ODE): found on the compiled
  // world, then excluded in the one it steps
  std::vector<std::pair<int, int>> owner(static_cast<std::size_t>(m_->nbody), {-1, -2});
  for (std::size_t r = 0; r < robots.size(); ++r) {
    const int robot = static_cast<int>(r);
    for (std::size_t b = 0; b < robots[r].model->bodies.size(); ++b)
      owner[static_cast<std::size_t>(BodyId(MjcfBodyName(robot, static_cast<int>(b))))] = {
          robot, static_cast<int>(b)};
    const int fixed = BodyId(MjcfBodyName(robot, -1));
    if (fixed >= 0) owner[static_cast<std::size_t>(fixed)] = {robot, -1};
  }
  const std::size_t before = world.exclusions.size();
  for (int c = 0; c < d_->ncon; ++c) {
    const auto& a = owner[static_cast<std::size_t>(m_->geom_bodyid[d_->contact[c].geom1])];
    const auto& b = owner[static_cast<std::size_t>(m_->geom_bodyid[d_->contact[c].geom2])];
    if (a.first >= 0 && a.first == b.first && a.second != b.second)
      world.exclusions.push_back({a.first, a.second, b.second});
  }
  if (world.exclusions.size() > before) Compile(world);

  // what every id of the compiled world is
  robots_.resize(robots.size());
  geom_side_.assign(static_cast<std::size_t>(m_->ngeom), ContactSide{});
  for (int g = 0; g < m_->ngeom; ++g) {
    const char* name = mj_id2name(m_, mjOBJ_GEOM, g);
    if (name != nullptr && std::strncmp(name, "box", 3) == 0) {
      geom_side_[static_cast<std::size_t>(g)].kind = ContactSide::Kind::kObstacle;
      geom_side_[static_cast<std::size_t>(g)].box = std::atoi(name + 3);
    }
  }
  for (std::size_t r = 0; r < robots.size(); ++r) {
    const Model& model = *robots[r].model;
    const int robot = static_cast<int>(r);
    Robot& rb = robots_[r];
    for (std::size_t b = 0; b < model.bodies.size(); ++b)
      rb.bodies.push_back(BodyId(MjcfBodyName(robot, static_cast<int>(b))));
    for (std::size_t g = 0; g < model.collisions.size(); ++g) {
      const int id = mj_name2id(m_, mjOBJ_GEOM, MjcfGeomName(robot, static_cast<int>(g)).c_str());
      ContactSide& side = geom_side_[static_cast<std::size_t>(id)];
      side.kind = ContactSide::Kind::kRobot;
      side.robot = robot;
      side.module = model.collisions[g].module;
      if (const auto& rollers = model.collisions[g].rollers) {
        geom_rollers_.resize(static_cast<std::size_t>(m_->ngeom), nullptr);
        geom_rollers_[static_cast<std::size_t>(id)] = &*rollers;
      }
    }
    for (std::size_t j = 0; j < model.joints.size(); ++j) {
      const int id = mj_name2id(m_, mjOBJ_JOINT, MjcfJointName(robot, static_cast<int>(j)).c_str());
      Joint joint;
      joint.qpos = m_->jnt_qposadr[id];
      joint.dof = m_->jnt_dofadr[id];
      joint.hinge = m_->jnt_type[id] == mjJNT_HINGE;
      joint.actuator =
          mj_name2id(m_, mjOBJ_ACTUATOR, MjcfMotorName(robot, static_cast<int>(j)).c_str());
      joint.inertia = EffectiveInertia(joint.dof);
      rb.joints.push_back(joint);
    }
  }
  if (!geom_rollers_.empty()) {
    // the contacts found at the start grip as the rollers do
    ModelData call{m_, d_, &geom_rollers_};
    if (!Guarded(&ForwardFn, &call)) throw Error(std::string("MuJoCo: ") + tls_error);
  }
  warnings_seen_.assign(mjNWARNING, 0);
  for (int w = 0; w < mjNWARNING; ++w)
    warnings_seen_[static_cast<std::size_t>(w)] = d_->warning[w].number;
  contacts_.reserve(64);
}

void MujocoEngine::Step(double dt, const WorldMotors& motors) {
  // the contacts of this step: found at its start, for the current state
  contacts_.clear();
  for (int c = 0; c < d_->ncon; ++c) {
    const mjContact& contact = d_->contact[c];
    ContactPair pair{geom_side_[static_cast<std::size_t>(contact.geom1)],
                     geom_side_[static_cast<std::size_t>(contact.geom2)], 1};
    // consecutive contact points of one geom pair are one pair
    if (c > 0 && d_->contact[c - 1].geom1 == contact.geom1 &&
        d_->contact[c - 1].geom2 == contact.geom2) {
      ++contacts_.back().points;
      continue;
    }
    contacts_.push_back(pair);
  }
  // each motor: a velocity servo of gain kv = motor_stiffness x the joint's effective inertia
  // per step, integrated implicitly, within +-max_force; a motor that would need more than its
  // force (by the implicit step of the joint alone, the least inertia it can have) pushes
  // with its whole force instead, which cannot overshoot its target within the step
  const double stiffness = options_.physics.mujoco.motor_stiffness;
  for (std::size_t r = 0; r < robots_.size(); ++r) {
    const std::vector<Joint>& joints = robots_[r].joints;
    for (std::size_t j = 0; j < joints.size(); ++j) {
      const Joint& joint = joints[j];
      const JointMotor& motor = motors[r][j];
      const int a = joint.actuator;
      const double force = motor.max_force > 0 ? motor.max_force : 0.0;
      m_->actuator_forcerange[2 * a] = -force;
      m_->actuator_forcerange[2 * a + 1] = force;
      mjtNum& gain = m_->actuator_gainprm[a * mjNGAIN];
      mjtNum& damping = m_->actuator_biasprm[a * mjNBIAS + 2];
      const double error = motor.velocity - d_->qvel[joint.dof];
      const double kv = stiffness * joint.inertia / dt;
      const double needed = kv * error / (1.0 + stiffness);
      if (force == 0.0) {
        gain = 0;
        damping = 0;
        d_->ctrl[a] = 0;
      } else if (std::abs(needed) <= force) {
        gain = kv;
        damping = -kv;
        d_->ctrl[a] = motor.velocity;
      } else {
        gain = 1;
        damping = 0;
        d_->ctrl[a] = std::copysign(force, error);
      }
    }
  }
  m_->opt.timestep = dt;
  ModelData call{m_, d_, geom_rollers_.empty() ? nullptr : &geom_rollers_};
  if (!Guarded(&StepFn, &call)) {
    problems_ = std::string("MuJoCo reported: ") + tls_error;
    return;
  }
  for (int w = 0; w < mjNWARNING; ++w) {
    if (w == mjWARN_VGEOMFULL) continue;
    if (d_->warning[w].number > warnings_seen_[static_cast<std::size_t>(w)]) {
      warnings_seen_[static_cast<std::size_t>(w)] = d_->warning[w].number;
      if (problems_.empty()) problems_ = std::string("MuJoCo reported ") + WarningName(w);
    }
  }
}

BodyMotion MujocoEngine::Body(int robot, int body) const {
  const int id = robots_[robot].bodies[body];
  const mjtNum* p = d_->xpos + 3 * id;
  const mjtNum* q = d_->xquat + 4 * id;
  mjtNum velocity[6];
  mj_objectVelocity(m_, d_, mjOBJ_BODY, id, velocity, 0);
  BodyMotion m;
  m.position = Eigen::Vector3d(p[0], p[1], p[2]);
  m.orientation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
  m.angular_velocity = Eigen::Vector3d(velocity[0], velocity[1], velocity[2]);
  m.linear_velocity = Eigen::Vector3d(velocity[3], velocity[4], velocity[5]);
  return m;
}

Eigen::Vector3d MujocoEngine::PointVelocity(int robot, int body, const Eigen::Vector3d& p) const {
  const BodyMotion m = Body(robot, body);
  return m.linear_velocity + m.angular_velocity.cross(p - m.position);
}

double MujocoEngine::JointPosition(int robot, int joint) const {
  const Joint& j = robots_[robot].joints[joint];
  const double q = d_->qpos[j.qpos];
  if (!j.hinge) return q;
  // [-pi, pi], as ODE's hinge angle
  const double wrapped = std::remainder(q, 2 * std::numbers::pi);
  return wrapped;
}

double MujocoEngine::JointVelocity(int robot, int joint) const {
  return d_->qvel[robots_[robot].joints[joint].dof];
}

double MujocoEngine::CastRay(int robot, int own_body, const Eigen::Vector3d& origin,
                             const Eigen::Vector3d& direction, double range) {
  const mjtNum pnt[3] = {origin.x(), origin.y(), origin.z()};
  const mjtNum vec[3] = {direction.x(), direction.y(), direction.z()};
  const int exclude = own_body >= 0 ? robots_[robot].bodies[own_body] : -1;
  int geom = -1;
  const mjtNum distance = mj_ray(m_, d_, pnt, vec, nullptr, 1, exclude, &geom);
  return distance >= 0 ? distance : range + 1.0;
}

}  // namespace

std::unique_ptr<PhysicsEngine> MakeMujocoEngine(const std::vector<RobotPlacement>& robots,
                                                const SimOptions& options) {
  return std::make_unique<MujocoEngine>(robots, options);
}

MjcfReport LoadMjcfReport(const std::string& mjcf, const std::vector<MjcfFile>& files) {
  MjcfReport report;
  mjModel* m = LoadMjcf(mjcf, files, report.error);
  if (m == nullptr) return report;
  MakeDataCall make{m, nullptr};
  mjData* d = Guarded(&MakeDataFn, &make) ? make.d : nullptr;
  ModelData call{m, d};
  if (d == nullptr || !Guarded(&ForwardFn, &call)) {
    report.error = d == nullptr ? "MuJoCo: cannot allocate the world's data" : tls_error;
  } else {
    for (int b = 0; b < m->nbody; ++b) {
      const char* name = mj_id2name(m, mjOBJ_BODY, b);
      report.bodies.push_back(name ? name : "");
      report.masses.push_back(m->body_mass[b]);
      Eigen::Vector3d i(m->body_inertia[3 * b], m->body_inertia[3 * b + 1],
                        m->body_inertia[3 * b + 2]);
      std::sort(i.data(), i.data() + 3);
      report.inertias.push_back(i);
      report.positions.emplace_back(d->xpos[3 * b], d->xpos[3 * b + 1], d->xpos[3 * b + 2]);
    }
    for (int j = 0; j < m->njnt; ++j) {
      const char* name = mj_id2name(m, mjOBJ_JOINT, j);
      report.joints.push_back(name ? name : "");
      report.joint_axes.emplace_back(d->xaxis[3 * j], d->xaxis[3 * j + 1], d->xaxis[3 * j + 2]);
      report.joint_anchors.emplace_back(d->xanchor[3 * j], d->xanchor[3 * j + 1],
                                        d->xanchor[3 * j + 2]);
    }
    report.actuators = m->nu;
  }
  if (d) mj_deleteData(d);
  mj_deleteModel(m);
  return report;
}

}  // namespace robot3d
