#include "robot3d/physics/ode/ode_library.h"

#include <gtest/gtest.h>
#include <ode/ode.h>

#include "robot3d/model/model.h"
#include "robot3d/sim/state.h"

namespace robot3d {
namespace {

// the project requires ODE built in double precision (Debian's libode-dev)
TEST(OdeLibraryTest, DoublePrecision) {
  EXPECT_NE(OdeConfiguration().find("ODE_double_precision"), std::string::npos)
      << OdeConfiguration();
  EXPECT_EQ(sizeof(dReal), sizeof(double));
}

TEST(OdeLibraryTest, SeedMakesGlobalGeneratorReproducible) {
  SeedOde(1234);
  const unsigned long a = dRand();
  SeedOde(1234);
  EXPECT_EQ(dRand(), a);
  EXPECT_EQ(dRandGetSeed(), (1234ul * 1664525ul + 1013904223ul) & 0xffffffffUL);
}

// ODE's messages return into ODE: they are recorded, taken once
TEST(OdeLibraryTest, MessagesAreRecordedNotPrinted) {
  EnsureOdeInitialised();
  TakeOdeMessages();
  dMessage(3, "LCP internal error, s <= 0 (s=%d)", -1);
  dMessage(2, "second");
  EXPECT_EQ(TakeOdeMessages(), "ODE 3: LCP internal error, s <= 0 (s=-1); ODE 2: second");
  EXPECT_EQ(TakeOdeMessages(), "");
}

// ODE's error and debug handlers throw an internal error (ODE would abort when they return):
// nothing ends the process, and the message recorded before is named
TEST(OdeLibraryTest, AnOdeErrorIsAnInternalErrorException) {
  EnsureOdeInitialised();
  TakeOdeMessages();
  dMessage(3, "first");
  try {
    dError(7, "bad argument %d", 5);
    FAIL() << "dError returned";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "internal error: ODE 7: bad argument 5 after ODE 3: first");
    EXPECT_EQ(e.exit_code(), evorof::kExitInternal);
  }
  EXPECT_EQ(TakeOdeMessages(), "");
  EXPECT_THROW(dDebug(8, "assertion"), Error);
}

// a message during a step stops the simulation as diverged, with ODE's words
TEST(OdeLibraryTest, AMessageDuringAStepIsADivergence) {
  const Model model = Compile(LoadUrdfString(
      "<robot name='r'><link name='a'><inertial><mass value='1'/><inertia ixx='0.01' "
      "iyy='0.01' izz='0.01'/></inertial><collision><geometry><sphere radius='0.1'/>"
      "</geometry></collision></link></robot>",
      "ball.urdf"));
  State state(model);
  state.Step(0.005);
  ASSERT_FALSE(state.diverged()) << state.divergence();
  dMessage(3, "LCP internal error");
  state.Step(0.005);
  EXPECT_TRUE(state.diverged());
  EXPECT_EQ(state.divergence(), "ODE reported: ODE 3: LCP internal error");
  EXPECT_EQ(state.steps(), 1);
}

}  // namespace
}  // namespace robot3d
