#include "robot3d/common/ode_library.h"

#include <gtest/gtest.h>
#include <ode/ode.h>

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

}  // namespace
}  // namespace robot3d
