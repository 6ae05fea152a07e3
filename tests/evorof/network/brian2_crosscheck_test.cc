// Cross-check against Brian2 (Debian python3-brian): single Izhikevich
// (and LIF) neurons under constant current fire at the same times, within
// one integration step, over one second. Runs /usr/bin/python3 once.

#include <gtest/gtest.h>

#include <cstdio>
#include <sstream>
#include <string>

#include "tests/evorof/network/spiking_test_util.h"

namespace evorof {
namespace {

struct BrianCase {
  std::string preset;
  double current = 0, dt = 0;
  std::vector<double> times;
};

std::vector<BrianCase> RunBrian() {
  FILE* pipe =
      popen("/usr/bin/python3 tests/evorof/network/brian2_single_neurons.py 2>/dev/null", "r");
  if (!pipe) return {};
  std::string text;
  char buffer[4096];
  while (std::size_t n = fread(buffer, 1, sizeof buffer, pipe)) text.append(buffer, n);
  const int status = pclose(pipe);
  EXPECT_EQ(status, 0) << "brian2_single_neurons.py failed";
  std::vector<BrianCase> cases;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    BrianCase c;
    std::size_t count = 0;
    words >> c.preset >> c.current >> c.dt >> count;
    c.times.resize(count);
    for (double& t : c.times) words >> t;
    if (words.fail()) ADD_FAILURE() << "bad line from brian2: " << line;
    cases.push_back(c);
  }
  return cases;
}

TEST(Brian2CrossCheckTest, IzhikevichSpikeTimesWithinOneStep) {
  const std::vector<BrianCase> cases = RunBrian();
  ASSERT_GE(cases.size(), 4u);
  bool rs = false, fs = false, lif_seen = false;
  for (const BrianCase& c : cases) {
    std::array<double, 4> params{};
    const bool lif = c.preset == "LIF";
    if (lif) {
      params = {10.0, -50.0, -65.0, 2.0};
    } else {
      ASSERT_TRUE(IzhikevichPreset(c.preset, params)) << c.preset;
    }
    const std::vector<double> ours = lif ? testing::LifSpikeTimes(params, c.current, c.dt)
                                         : testing::IzhikevichSpikeTimes(params, c.current, c.dt);
    SCOPED_TRACE(c.preset + " I=" + std::to_string(c.current) + " dt=" + std::to_string(c.dt));
    ASSERT_FALSE(c.times.empty());
    ASSERT_EQ(ours.size(), c.times.size());
    for (std::size_t k = 0; k < ours.size(); ++k)
      EXPECT_LE(std::abs(ours[k] - c.times[k]), c.dt + 1e-9) << "spike " << k;
    rs |= c.preset == "RS";
    fs |= c.preset == "FS";
    lif_seen |= lif;
  }
  EXPECT_TRUE(rs && fs && lif_seen);
}

}  // namespace
}  // namespace evorof
