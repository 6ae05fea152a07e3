// The message bus: delivery next tick, latency, seeded drops, module failure.

#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "robot3d/comm/message_bus.h"
#include "robot3d/common/error.h"
#include "robot3d/model/model.h"
#include "robot3d/sim/state.h"

namespace robot3d {
namespace {

// a chain 0 - 1 - 2
std::vector<std::vector<int>> Chain() { return {{1}, {0, 2}, {1}}; }

TEST(MessageBusTest, DeliversAtTheNextTickNotTheSame) {
  MessageBus bus(Chain(), {}, 1);
  bus.AdvanceTick();
  bus.Send(ModuleId{0}, ModuleId{1}, {1.f, 2.f, 3.f, 4.f});
  EXPECT_TRUE(bus.Inbox(ModuleId{1}).empty());
  bus.AdvanceTick();
  ASSERT_EQ(bus.Inbox(ModuleId{1}).size(), 1u);
  EXPECT_EQ(bus.Inbox(ModuleId{1})[0].from, 0);
  EXPECT_EQ(bus.Inbox(ModuleId{1})[0].data[2], 3.f);
  EXPECT_TRUE(bus.Inbox(ModuleId{0}).empty());
  bus.AdvanceTick();
  EXPECT_TRUE(bus.Inbox(ModuleId{1}).empty());  // delivered once
}

TEST(MessageBusTest, AModuleOutOfRangeIsAnErrorNamingIt) {
  MessageBus bus(Chain(), {}, 1);
  const int n = bus.modules();
  const std::string expected = "module " + std::to_string(n) +
                               " is out of range: the message bus has " + std::to_string(n) +
                               " modules";
  for (const auto& call : std::vector<std::function<void()>>{
           [&] { bus.Send(ModuleId{0}, ModuleId{n}, {}); }, [&] { bus.Broadcast(ModuleId{n}, {}); },
           [&] { bus.Inbox(ModuleId{n}); }, [&] { bus.SetAlive(ModuleId{n}, false); },
           [&] { (void)bus.alive(ModuleId{n}); }, [&] { (void)bus.neighbours(ModuleId{n}); }}) {
    try {
      call();
      ADD_FAILURE() << "no error";
    } catch (const Error& e) {
      EXPECT_EQ(std::string(e.what()), expected);
    }
  }
  EXPECT_THROW(bus.Inbox(ModuleId{-1}), Error);
  EXPECT_EQ(bus.sent(), 0);
}

TEST(MessageBusTest, BroadcastReachesEveryNeighbourOnly) {
  MessageBus bus(Chain(), {}, 1);
  bus.Broadcast(ModuleId{1}, {5.f, 0.f, 0.f, 0.f});
  bus.AdvanceTick();
  EXPECT_EQ(bus.Inbox(ModuleId{0}).size(), 1u);
  EXPECT_EQ(bus.Inbox(ModuleId{2}).size(), 1u);
  EXPECT_TRUE(bus.Inbox(ModuleId{1}).empty());
  EXPECT_THROW(bus.Send(ModuleId{0}, ModuleId{2}, {}), std::invalid_argument);  // not docked
}

TEST(MessageBusTest, LatencyDelaysDelivery) {
  MessageBusOptions options;
  options.latency_ticks = 3;
  MessageBus bus(Chain(), options, 1);
  bus.Send(ModuleId{2}, ModuleId{1}, {});
  for (int k = 1; k < 3; ++k) {
    bus.AdvanceTick();
    EXPECT_TRUE(bus.Inbox(ModuleId{1}).empty()) << "tick " << k;
  }
  bus.AdvanceTick();
  EXPECT_EQ(bus.Inbox(ModuleId{1}).size(), 1u);
}

TEST(MessageBusTest, DropsWithTheConfiguredProbabilityReproducibly) {
  MessageBusOptions options;
  options.drop_probability = 0.3;
  auto delivered = [&](std::uint64_t seed) {
    MessageBus bus(Chain(), options, seed);
    std::vector<int> pattern;
    for (int k = 0; k < 10000; ++k) {
      bus.Send(ModuleId{0}, ModuleId{1}, {});
      bus.AdvanceTick();
      pattern.push_back(static_cast<int>(bus.Inbox(ModuleId{1}).size()));
    }
    return pattern;
  };
  const std::vector<int> a = delivered(5);
  int received = 0;
  for (int r : a) received += r;
  // binomial(10000, 0.7): sd 46
  EXPECT_NEAR(received, 7000, 5 * 46);
  EXPECT_EQ(delivered(5), a);
  EXPECT_NE(delivered(6), a);
}

TEST(MessageBusTest, DeadModuleSendsAndReceivesNothing) {
  MessageBus bus(Chain(), {}, 1);
  bus.Send(ModuleId{1}, ModuleId{0}, {});
  bus.SetAlive(ModuleId{1}, false);  // what it had sent is lost
  bus.Send(ModuleId{1}, ModuleId{2}, {});
  bus.Send(ModuleId{0}, ModuleId{1}, {});
  bus.AdvanceTick();
  EXPECT_TRUE(bus.Inbox(ModuleId{0}).empty());
  EXPECT_TRUE(bus.Inbox(ModuleId{2}).empty());
  EXPECT_TRUE(bus.Inbox(ModuleId{1}).empty());
  bus.SetAlive(ModuleId{1}, true);
  bus.Send(ModuleId{1}, ModuleId{2}, {});
  bus.AdvanceTick();
  EXPECT_EQ(bus.Inbox(ModuleId{2}).size(), 1u);
}

TEST(MessageBusTest, StateBusFollowsTheDockingConnections) {
  const Model model = LoadModel("morphologies/t_shape.urdf");
  State state(model);
  const int a1 = model.FindModule("a1"), b0 = model.FindModule("b0"), a0 = model.FindModule("a0");
  const int b1 = model.FindModule("b1");
  EXPECT_EQ(state.bus(robot3d::RobotId{0}).neighbours(ModuleId{a1}).size(), 3u);  // a0, a2, b0
  state.bus(robot3d::RobotId{0}).Send(ModuleId{a1}, ModuleId{b0}, {1.f, 0.f, 0.f, 0.f});
  EXPECT_THROW(state.bus(robot3d::RobotId{0}).Send(ModuleId{a0}, ModuleId{b1}, {}),
               std::invalid_argument);
  state.BeginControlTick();
  ASSERT_EQ(state.bus(robot3d::RobotId{0}).Inbox(ModuleId{b0}).size(), 1u);
  EXPECT_EQ(state.bus(robot3d::RobotId{0}).Inbox(ModuleId{b0})[0].from, a1);
}

// a horizontal arm on a vertical hinge: no gravity torque, so only the servo moves it
constexpr const char* kArmUrdf =
    "<robot name='arm'><link name='world'/><link name='arm'><inertial><origin xyz='0.1 0 0'/>"
    "<mass value='0.2'/><inertia ixx='1e-4' iyy='7e-4' izz='7e-4'/></inertial></link>"
    "<joint name='pivot' type='revolute'><parent link='world'/><child link='arm'/>"
    "<origin xyz='0 0 1'/><axis xyz='0 0 1'/><limit lower='-1.5' upper='1.5' effort='5' "
    "velocity='2'/>"
    "</joint></robot>";

TEST(MessageBusTest, DeadModuleServoGoesLimp) {
  const Model model = Compile(LoadUrdfString(kArmUrdf, "arm.urdf"));
  for (bool alive : {true, false}) {
    State state(model);
    state.bus(robot3d::RobotId{0}).SetAlive(ModuleId{model.joints[0].module}, alive);
    state.actuators().SetJointTarget(robot3d::RobotId{0}, robot3d::JointId{0}, 1.0);
    for (int k = 0; k < 300; ++k) state.Step(0.005);
    if (alive) {
      EXPECT_NEAR(state.kinematics().JointPosition(robot3d::RobotId{0}, robot3d::JointId{0}), 1.0,
                  1e-3);
    } else {
      EXPECT_NEAR(state.kinematics().JointPosition(robot3d::RobotId{0}, robot3d::JointId{0}), 0.0,
                  1e-3);  // drift only
    }
  }
}

TEST(MessageBusTest, ModuleLivenessHasOneOwner) {
  // State::SetModuleAlive and MessageBus::SetAlive set the same flag: the state's joints and
  // the bus agree whichever is called
  const Model model = Compile(LoadUrdfString(kArmUrdf, "arm.urdf"));
  const int m = model.joints[0].module;
  State state(model);
  state.bus(robot3d::RobotId{0}).SetAlive(ModuleId{m}, false);
  EXPECT_FALSE(state.bus(robot3d::RobotId{0}).alive(ModuleId{m}));
  state.bus(robot3d::RobotId{0}).SetAlive(ModuleId{m}, true);
  EXPECT_TRUE(state.bus(robot3d::RobotId{0}).alive(ModuleId{m}));
  state.bus(robot3d::RobotId{0})
      .SetAlive(ModuleId{m}, false);  // through the bus: the joint goes limp as well
  EXPECT_FALSE(state.bus(robot3d::RobotId{0}).alive(ModuleId{m}));
  state.actuators().SetJointTarget(robot3d::RobotId{0}, robot3d::JointId{0}, 1.0);
  for (int k = 0; k < 300; ++k) state.Step(0.005);
  EXPECT_NEAR(state.kinematics().JointPosition(robot3d::RobotId{0}, robot3d::JointId{0}), 0.0,
              1e-3);
  // Reset brings every module back
  state.Reset();
  EXPECT_TRUE(state.bus(robot3d::RobotId{0}).alive(ModuleId{m}));
  EXPECT_TRUE(state.bus(robot3d::RobotId{0}).alive(ModuleId{m}));
}

}  // namespace
}  // namespace robot3d
