// The sine gait of `robot3d run --controller sine` (robot3d/actuation/sine_gait.h): the
// travelling sine by default, any joint's sine from a sine file, bad files named.

#include "robot3d/actuation/sine_gait.h"

#include <cmath>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "robot3d/actuation/servo.h"
#include "robot3d/common/error.h"
#include "robot3d/model/model.h"
#include "tests/common/error_of.h"

namespace robot3d {
namespace {

TEST(SineGait, TheDefaultIsTheTravellingSine) {
  const Model model = LoadModel("morphologies/caterpillar.urdf");
  const SineGait gait = SineGait::Travelling(model, 0.6, 0.5, std::numbers::pi / 2);
  ASSERT_EQ(gait.joints.size(), model.joints.size());
  for (std::size_t j = 0; j < gait.joints.size(); ++j) {
    ASSERT_TRUE(gait.joints[j]);
    for (double t : {0.0, 0.3, 1.7})
      EXPECT_EQ(gait.joints[j]->Target(t),
                TravellingSine(static_cast<int>(j), t, 0.6, 0.5, std::numbers::pi / 2));
  }
}

TEST(SineGait, ASineFileSetsTheJointsItNames) {
  const Model model = LoadModel("morphologies/caterpillar.urdf");
  SineGait gait = SineGait::Travelling(model, 0.6, 0.5, 1.0);
  ParseSineFile(
      "# per joint\njoint, amplitude_rad, frequency_hz, phase_rad, offset_rad\n"
      "m1_hinge, 0.3, 2, 1.5, -0.2   # the second module\r\n\nm3_hinge,0,0,0,0.4\n",
      "gait.csv", model, gait);
  const int m1 = model.FindJoint("m1_hinge"), m3 = model.FindJoint("m3_hinge");
  EXPECT_DOUBLE_EQ(gait.joints[static_cast<std::size_t>(m1)]->Target(0.1),
                   0.3 * std::sin(2 * std::numbers::pi * 2 * 0.1 + 1.5) - 0.2);
  EXPECT_DOUBLE_EQ(gait.joints[static_cast<std::size_t>(m3)]->Target(5.0), 0.4);
  // the others keep the travelling sine
  EXPECT_EQ(gait.joints[0]->Target(0.25), TravellingSine(0, 0.25, 0.6, 0.5, 1.0));
}

TEST(SineGait, BadSineFilesAreErrorsNamingFileLineAndColumn) {
  const Model model = LoadModel("morphologies/caterpillar.urdf");
  const std::string header = "joint,amplitude_rad,frequency_hz,phase_rad,offset_rad\n";
  auto error = [&](const std::string& text) {
    SineGait gait;
    return test_support::ErrorOf<Error>([&] { ParseSineFile(text, "g.csv", model, gait); });
  };
  EXPECT_EQ(error(""), "g.csv: header: empty: expected the header line "
                       "'joint,amplitude_rad,frequency_hz,phase_rad,offset_rad'");
  EXPECT_EQ(error("joint,amplitude\n"),
            "g.csv:1: header: expected the header line "
            "'joint,amplitude_rad,frequency_hz,phase_rad,offset_rad'");
  EXPECT_EQ(error(header + "m9_hinge,1,1,0,0\n"),
            "g.csv:2: joint: no moving joint 'm9_hinge' in morphologies/caterpillar.urdf");
  EXPECT_EQ(error(header + "m1_hinge,1,1,0,0\nm1_hinge,1,1,0,0\n"),
            "g.csv:3: joint: joint 'm1_hinge' given twice");
  EXPECT_EQ(error(header + "m1_hinge,1,1,0\n"),
            "g.csv:2: row: expected 5 columns "
            "(joint,amplitude_rad,frequency_hz,phase_rad,offset_rad), got 4");
  EXPECT_EQ(error(header + "m1_hinge,1,1,0,\n"),
            "g.csv:2: offset_rad: expected a finite number in [-1000, 1000], got ''");
  EXPECT_EQ(error(header + "m1_hinge,nan,1,0,0\n"),
            "g.csv:2: amplitude_rad: expected a finite number in [0, 1000], got 'nan'");
  EXPECT_EQ(error(header + "m1_hinge,1,-1,0,0\n"),
            "g.csv:2: frequency_hz: expected a finite number in [0, 1000], got '-1'");
  EXPECT_EQ(error(header + "m1_hinge,1,1,1e9,0\n"),
            "g.csv:2: phase_rad: expected a finite number in [-1000, 1000], got '1e9'");
  std::string nul = header + "m1_hinge,1,1,";
  nul.push_back('\0');
  nul += "x,0\n";
  EXPECT_EQ(error(nul).substr(0, 18), "g.csv:2: phase_rad");
}

}  // namespace
}  // namespace robot3d
