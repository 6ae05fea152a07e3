// Corrupted organism files never crash or hang the loader or the simulator:
// every mutation of a valid URDF either loads and simulates (possibly
// diverging) or is rejected with robot3d::Error.

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "evorof/common/rng.h"
#include "robot3d/common/error.h"
#include "robot3d/model/model.h"
#include "robot3d/sim/state.h"

namespace robot3d {
namespace {

std::string ReadFile(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  std::string text;
  char buffer[4096];
  for (std::size_t n; f && (n = std::fread(buffer, 1, sizeof(buffer), f)) > 0;)
    text.append(buffer, n);
  if (f) std::fclose(f);
  return text;
}

// one random edit: cut a span, duplicate a line, swap a number for an odd value, truncate,
// replace a byte (by an XML special character or any byte)
std::string Mutate(const std::string& text, evorof::Rng& rng) {
  std::string out = text;
  const auto at = static_cast<std::size_t>(rng.Below(out.size()));
  switch (rng.Below(5)) {
    case 0:
      out.erase(at, static_cast<std::size_t>(rng.Below(200)));
      break;
    case 1: {
      const std::size_t begin = out.rfind('\n', at) == std::string::npos ? 0 : out.rfind('\n', at);
      const std::size_t end = out.find('\n', at + 1);
      if (end != std::string::npos) out.insert(end, out.substr(begin, end - begin));
      break;
    }
    case 2: {
      static const char* kOdd[] = {"nan", "-1", "0", "1e300", "-1e300", "inf", "1e-300", "x", ""};
      std::size_t digit = out.find_first_of("0123456789", at);
      if (digit == std::string::npos) break;
      std::size_t end = out.find_first_not_of("0123456789.e-", digit);
      out.replace(digit, end - digit, kOdd[rng.Below(9)]);
      break;
    }
    case 3: {
      static const char kSpecial[] = "&<>\"'=/ ";
      out[at] = rng.Below(2) ? kSpecial[rng.Below(sizeof(kSpecial) - 1)]
                             : static_cast<char>(rng.Below(256));
      break;
    }
    default:
      out.resize(at);
  }
  return out;
}

class CorruptInputTest : public ::testing::TestWithParam<const char*> {};

TEST_P(CorruptInputTest, MutatedUrdfLoadsOrFailsCleanly) {
  const std::string original = ReadFile(GetParam());
  ASSERT_FALSE(original.empty());
  evorof::Rng rng(evorof::DeriveSeed(2024, GetParam()));
  LoadOptions options;
  options.packages["arm_description"] = "tests/robot3d/data/arm_description";
  int rejected = 0, simulated = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const std::string text = Mutate(original, rng);
    try {
      // the fixture's meshes resolve through the package option, not the file name
      const Model model = Compile(LoadUrdfString(text, "mutated.urdf", options));
      State state(model);
      for (int k = 0; k < 20; ++k) state.Step(0.005);
      ++simulated;
    } catch (const Error& e) {
      ++rejected;
      EXPECT_NE(std::string(e.what()).find("mutated.urdf"), std::string::npos) << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << "trial " << trial << ": not a robot3d::Error: " << e.what();
    }
  }
  EXPECT_GT(rejected, 20);
  EXPECT_GT(simulated, 10);  // some mutations keep the file valid
}

INSTANTIATE_TEST_SUITE_P(Files, CorruptInputTest,
                         ::testing::Values("morphologies/caterpillar.urdf",
                                           "tests/robot3d/data/humanoid50.urdf",
                                           "tests/robot3d/data/arm_description/urdf/arm.urdf"));

}  // namespace
}  // namespace robot3d
