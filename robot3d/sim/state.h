#pragma once
// State: everything that changes while organisms are simulated -- the
// physics world with its bodies, joints, geoms and contacts, the time,
// actuator targets, sensor readings, the message buses and the divergence
// flag. It is built from one immutable Model per robot (each must outlive it)
// and stepped by Step(). A world holds one robot (the organism) or several,
// each at its own placement; robot 0 is what the single-robot API addresses.
//
// The bodies, joints and contacts are a PhysicsEngine's (robot3d/physics/physics_engine.h),
// chosen by SimOptions::engine; everything here above it (servos, brakes, touch, collision
// events, IR noise, the buses, the divergence guard) is the same for every engine. Worlds
// are values: several may live in one process and be stepped in any order, or from several
// threads, each giving the results it gives alone.

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "evorof/common/rng.h"
#include "robot3d/actuation/servo.h"
#include "robot3d/comm/message_bus.h"
#include "robot3d/model/model.h"
#include "robot3d/physics/physics_engine.h"
#include "robot3d/world/sim_options.h"

namespace robot3d {

/// Inertial measurement of a module (its main link).
struct ImuReading {
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  ///< link frame in world
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();       ///< rad/s, link frame
  Eigen::Vector3d linear_velocity = Eigen::Vector3d::Zero();        ///< m/s, world frame
};

class State {
 public:
  /// Builds the world on the engine options.physics.engine: organism at its spawn pose, ground,
  /// arena; the engine's generator seeded from options.seed. Throws robot3d::Error for bad
  /// options or an engine this build does not have. The organism is robot 0 of the world,
  /// placed at options.spawn (or resting on the ground, docs/robot3d.md) with heading 0.
  explicit State(const Model& model, SimOptions options = {});
  /// A world of several robots, indexed 0..n-1 in the order given, each at its placement
  /// (options.spawn must be unset). Geoms of different robots collide, IR rays see every
  /// robot, each robot has its own message bus. Throws robot3d::Error for an empty list, a
  /// null model or a non-finite placement.
  State(std::vector<RobotPlacement> robots, SimOptions options = {});
  ~State();
  State(const State&) = delete;
  State& operator=(const State&) = delete;

  /// Back to the spawn pose at t = 0: world rebuilt, targets passive, buses
  /// emptied (every module alive), generators reseeded; the next steps repeat the first
  /// run bit for bit.
  void Reset();
  /// Moves robot `robot` to `position` and `heading_rad` (as in RobotPlacement) and resets the
  /// world (Reset()): the next episode of a task that starts from random poses. Throws
  /// robot3d::Error for a non-finite pose.
  void Place(int robot, const Eigen::Vector3d& position, double heading_rad);

  int robots() const { return static_cast<int>(robots_.size()); }
  const Model& model() const { return *robots_[0].model; }  ///< robot 0's
  const Model& model(int robot) const { return *robots_.at(robot).model; }
  const RobotPlacement& placement(int robot) const { return robots_.at(robot).placement; }
  const SimOptions& options() const { return options_; }
  double time() const { return time_; }          ///< s since spawn
  std::int64_t steps() const { return steps_; }  ///< physics steps since spawn
  bool diverged() const { return diverged_; }
  const std::string& divergence() const { return divergence_; }  ///< why, when diverged

  // Every per-robot accessor below takes the robot index first; the overload without it is
  // robot 0 (the organism of a single-robot world). Joint, module, link, body, geom and
  // sensor indices are into that robot's Model.

  // actuators (joint indices into Model::joints)
  /// Servo joint `joint` to `position` (rad or m) with its kp and URDF limits.
  /// A non-finite target marks the state diverged (a broken controller).
  void SetJointTarget(int joint, double position) { SetJointTarget(0, joint, position); }
  void SetJointTarget(int robot, int joint, double position);
  /// Drive joint `joint` at `velocity` (rad/s or m/s), capped by its URDF limits (wheels).
  void SetJointVelocity(int joint, double velocity) { SetJointVelocity(0, joint, velocity); }
  void SetJointVelocity(int robot, int joint, double velocity);
  /// No motor torque on `joint` (its URDF friction and damping still act).
  void SetJointPassive(int joint) { SetJointPassive(0, joint); }
  void SetJointPassive(int robot, int joint);
  JointMode joint_mode(int joint) const { return joint_mode(0, joint); }
  JointMode joint_mode(int robot, int joint) const { return robots_[robot].joints[joint].mode; }
  double joint_target(int joint) const { return joint_target(0, joint); }
  double joint_target(int robot, int joint) const { return robots_[robot].joints[joint].target; }

  // proprioception
  double JointPosition(int joint) const { return JointPosition(0, joint); }
  double JointPosition(int robot, int joint) const;  ///< rad (hinge, in [-pi, pi]) or m (slider)
  double JointVelocity(int joint) const { return JointVelocity(0, joint); }
  double JointVelocity(int robot, int joint) const;  ///< rad/s or m/s

  // modules
  /// A dead module sends and receives no messages and its joints go limp. The module's
  /// liveness has one owner, its robot's message bus (MessageBus::SetAlive does the same);
  /// the actuators ask it every step.
  void SetModuleAlive(int module, bool alive) { SetModuleAlive(0, module, alive); }
  void SetModuleAlive(int robot, int module, bool alive) { bus(robot).SetAlive(module, alive); }
  bool module_alive(int module) const { return module_alive(0, module); }
  bool module_alive(int robot, int module) const { return bus(robot).alive(module); }
  /// main link origin, world (m)
  Eigen::Vector3d ModulePosition(int module) const { return ModulePosition(0, module); }
  Eigen::Vector3d ModulePosition(int robot, int module) const;
  ImuReading Imu(int module) const { return Imu(0, module); }
  ImuReading Imu(int robot, int module) const;
  /// True when a geom of `module` touched something outside its body in the last step.
  bool Touching(int module) const { return Touching(0, module); }
  bool Touching(int robot, int module) const { return robots_[robot].touching[module] != 0; }
  // collisions (docs/robot3d.md, "Collisions")
  /// Collision events of the robot since spawn: a contact with an arena obstacle (wall, box,
  /// maze cell) or with another robot starts an event unless the robot touched that same
  /// obstacle or robot within the last SimOptions::collision_gap_s, so a continuing contact
  /// (also one that chatters, as a robot pushing against a wall does) is one event. The
  /// ground and the robot's own parts never count.
  std::int64_t collisions(int robot = 0) const { return robots_.at(robot).collisions; }
  /// True when the robot touched an obstacle or another robot in the last step.
  bool colliding(int robot = 0) const { return robots_.at(robot).colliding; }
  /// the robot's centre of mass, world (m)
  Eigen::Vector3d CenterOfMass() const { return CenterOfMass(0); }
  Eigen::Vector3d CenterOfMass(int robot) const;
  /// COM frame of a body, world
  Eigen::Isometry3d BodyPose(int body) const { return BodyPose(0, body); }
  Eigen::Isometry3d BodyPose(int robot, int body) const;
  /// link frame, world
  Eigen::Isometry3d LinkPose(int link) const { return LinkPose(0, link); }
  Eigen::Isometry3d LinkPose(int robot, int link) const;

  // IR distance sensors (indices into Model::ir_sensors)
  /// Casts every IR ray of every robot once; noise comes from each robot's seeded generator.
  void UpdateIrSensors();
  /// Distance (m) in [0, range] from the last UpdateIrSensors(); range when nothing is hit.
  double ir_distance(int sensor) const { return ir_distance(0, sensor); }
  double ir_distance(int robot, int sensor) const { return robots_[robot].ir_distance[sensor]; }

  /// Starts a control tick: every bus delivers the messages due, the IR rays are cast.
  void BeginControlTick();

  /// The robot's message bus along its docking connections (messages never cross robots).
  MessageBus& bus() { return bus(0); }
  const MessageBus& bus() const { return bus(0); }
  MessageBus& bus(int robot) { return *robots_.at(robot).bus; }
  const MessageBus& bus(int robot) const { return *robots_.at(robot).bus; }

  /// One physics step of dt seconds (see Step()).
  void StepOnce(double dt);

  /// World pose of collision geom `g` (Model::collisions) or visual geom (Model::visuals).
  Eigen::Isometry3d CollisionGeomPose(int g) const { return CollisionGeomPose(0, g); }
  Eigen::Isometry3d CollisionGeomPose(int robot, int g) const;
  Eigen::Isometry3d VisualGeomPose(int g) const { return VisualGeomPose(0, g); }
  Eigen::Isometry3d VisualGeomPose(int robot, int g) const;
  /// Translation applied to robot 0 at spawn (m): its placement's position.
  const Eigen::Vector3d& spawn_offset() const { return robots_[0].placement.position; }
  /// Contact points created in the last step (all robots).
  int contact_count() const { return contact_count_; }
  /// The engine this world runs on ("ode", "mujoco").
  const char* engine_name() const { return engine_->name(); }

 private:
  /// what the controller asked of a joint
  struct JointCommand {
    JointMode mode = JointMode::kPassive;
    double target = 0.0;
  };
  /// what changes of one robot, besides its engine's bodies and joints
  struct RobotState {
    const Model* model = nullptr;
    RobotPlacement placement;
    std::vector<JointCommand> joints;  ///< per Model::joints
    std::vector<unsigned char> touching;
    std::vector<double> ir_distance;
    evorof::Rng ir_rng{0};
    std::unique_ptr<MessageBus> bus;  ///< also owns every module's liveness
    // what the robot touches in a step: arena boxes 0..B-1, robots B..B+R-1
    std::vector<int> contacts_now;
    // what it touched within the collision gap, with the time of the last touch (s)
    std::vector<std::pair<int, double>> contacts_recent;
    std::int64_t collisions = 0;
    bool colliding = false;
  };
  void CheckOptions() const;
  void Build();
  void BuildRobot(int robot);
  void RejectTarget(int robot, int joint);
  std::string RobotPrefix(int robot) const;
  void TakeContacts();
  void CountCollisions(double time);
  void ApplyActuators();
  void CheckDivergence();

  SimOptions options_;
  std::vector<RobotState> robots_;
  std::unique_ptr<PhysicsEngine> engine_;
  WorldMotors motors_;  ///< per robot per joint, set by ApplyActuators for each step
  double time_ = 0.0;
  std::int64_t steps_ = 0;
  int contact_count_ = 0;
  bool diverged_ = false;
  std::string divergence_;
};

/// Advances `state` by one physics step of `dt` seconds: actuators, the engine's step,
/// touch and collision events, divergence guard. After divergence it does nothing. `model`
/// must be the model the state was built from (robot 0's).
void Step(const Model& model, State& state, double dt);

/// The same for a world of any number of robots.
void Step(State& state, double dt);

}  // namespace robot3d
