#pragma once
// State: everything that changes while an organism is simulated -- the
// physics world with its bodies, joints, geoms and contacts, the time,
// actuator targets, sensor readings, the message bus and the divergence flag.
// It is built from an immutable Model (which must outlive it) and stepped by
// Step().
//
// The physics engine (ODE) is private to robot3d: its handles live in
// State::Ode (robot3d/sim/ode_world.h, included by robot3d's .cc files only),
// so nothing that includes this header sees an ODE type. ODE keeps
// process-global state: step one world at a time per process.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "evorof/common/rng.h"
#include "robot3d/actuation/servo.h"
#include "robot3d/comm/message_bus.h"
#include "robot3d/model/model.h"
#include "robot3d/sim/sim_options.h"

namespace robot3d {

/// Inertial measurement of a module (its main link).
struct ImuReading {
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  ///< link frame in world
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();       ///< rad/s, link frame
  Eigen::Vector3d linear_velocity = Eigen::Vector3d::Zero();        ///< m/s, world frame
};

class State {
 public:
  /// Builds the world: organism at its spawn pose, ground, arena. Seeds ODE's
  /// global generator from options.seed (SeedOde).
  explicit State(const Model& model, SimOptions options = {});
  ~State();
  State(const State&) = delete;
  State& operator=(const State&) = delete;

  /// Back to the spawn pose at t = 0: world rebuilt, targets passive, bus
  /// emptied, generators reseeded; the next steps repeat the first run bit for bit.
  void Reset();

  const Model& model() const { return *model_; }
  const SimOptions& options() const { return options_; }
  double time() const { return time_; }          ///< s since spawn
  std::int64_t steps() const { return steps_; }  ///< physics steps since spawn
  bool diverged() const { return diverged_; }
  const std::string& divergence() const { return divergence_; }  ///< why, when diverged

  // actuators (joint indices into Model::joints)
  /// Servo joint `joint` to `position` (rad or m) with its kp and URDF limits.
  /// A non-finite target marks the state diverged (a broken controller).
  void SetJointTarget(int joint, double position);
  /// Drive joint `joint` at `velocity` (rad/s or m/s), capped by its URDF limits (wheels).
  void SetJointVelocity(int joint, double velocity);
  /// No motor torque on `joint` (its URDF friction and damping still act).
  void SetJointPassive(int joint);
  JointMode joint_mode(int joint) const { return joints_[joint].mode; }
  double joint_target(int joint) const { return joints_[joint].target; }

  // proprioception
  double JointPosition(int joint) const;  ///< rad (hinge, in [-pi, pi]) or m (slider)
  double JointVelocity(int joint) const;  ///< rad/s or m/s

  // modules
  /// A dead module sends and receives no messages and its joints go limp. The module's
  /// liveness has one owner, the message bus (MessageBus::SetAlive does the same); the
  /// actuators ask it every step.
  void SetModuleAlive(int module, bool alive) { bus_->SetAlive(module, alive); }
  bool module_alive(int module) const { return bus_->alive(module); }
  Eigen::Vector3d ModulePosition(int module) const;  ///< main link origin, world (m)
  ImuReading Imu(int module) const;
  /// True when a geom of `module` touched something outside its body in the last step.
  bool Touching(int module) const { return touching_[module] != 0; }
  Eigen::Vector3d CenterOfMass() const;        ///< organism centre of mass, world (m)
  Eigen::Isometry3d BodyPose(int body) const;  ///< COM frame, world
  Eigen::Isometry3d LinkPose(int link) const;  ///< link frame, world

  // IR distance sensors (indices into Model::ir_sensors)
  /// Casts every IR ray once; noise comes from the seeded generator.
  void UpdateIrSensors();
  /// Distance (m) in [0, range] from the last UpdateIrSensors(); range when nothing is hit.
  double ir_distance(int sensor) const { return ir_distance_[sensor]; }

  /// Starts a control tick: delivers the messages due and casts the IR rays.
  void BeginControlTick();

  MessageBus& bus() { return *bus_; }
  const MessageBus& bus() const { return *bus_; }

  /// One physics step of dt seconds (see Step()).
  void StepOnce(double dt);

  /// World pose of collision geom `g` (Model::collisions) or visual geom (Model::visuals).
  Eigen::Isometry3d CollisionGeomPose(int g) const;
  Eigen::Isometry3d VisualGeomPose(int g) const;
  /// Translation applied to the organism at spawn (m).
  const Eigen::Vector3d& spawn_offset() const { return spawn_offset_; }
  /// Contacts created in the last step.
  int contact_count() const { return contact_count_; }

 private:
  struct Ode;  ///< every ODE handle (robot3d/sim/ode_world.h)
  /// what the controller asked of a joint
  struct JointCommand {
    JointMode mode = JointMode::kPassive;
    double target = 0.0;
  };
  void Build();
  void RejectTarget(int joint);
  void Collide();
  void ApplyActuators();
  void CheckDivergence();

  const Model* model_;
  SimOptions options_;
  std::unique_ptr<Ode> ode_;
  std::vector<JointCommand> joints_;  ///< per Model::joints
  std::vector<unsigned char> touching_;
  std::vector<double> ir_distance_;
  std::unique_ptr<MessageBus> bus_;  ///< also owns every module's liveness
  evorof::Rng ir_rng_;
  Eigen::Vector3d spawn_offset_ = Eigen::Vector3d::Zero();
  double time_ = 0.0;
  std::int64_t steps_ = 0;
  int contact_count_ = 0;
  bool diverged_ = false;
  std::string divergence_;
};

/// Advances `state` by one physics step of `dt` seconds: actuators, contacts,
/// QuickStep, divergence guard. After divergence it does nothing. `model`
/// must be the model the state was built from.
void Step(const Model& model, State& state, double dt);

}  // namespace robot3d
