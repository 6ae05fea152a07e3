// Cross-check against Brian2 (Debian python3-brian, method='euler'): single
// Izhikevich neurons of all seven presets under constant currents fire the
// same number of spikes at the same times over one second and end at the
// same membrane potential, to the bit; LIF neurons fire the same number of
// spikes, each within one integration step. Runs /usr/bin/python3 once.
//
// The table of what was compared (spike counts both sides, mean and largest
// |spike time difference|, whether the final membrane potentials are the same
// double) goes to stdout:
//   build/tests/evorof_brian2_crosscheck_test        (from the source root)

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>
#include <string>

#include "tests/evorof/network/spiking_test_util.h"

namespace evorof {
namespace {

struct BrianCase {
  std::string preset;
  double current = 0, dt = 0;
  double v_end = 0;  // membrane potential after the second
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
    words >> c.preset >> c.current >> c.dt >> c.v_end >> count;
    c.times.resize(count);
    for (double& t : c.times) words >> t;
    if (words.fail()) ADD_FAILURE() << "bad line from brian2: " << line;
    cases.push_back(c);
  }
  return cases;
}

struct Comparison {
  double mean_abs = 0, max_abs = 0;  // over the spikes both have, ms
  bool same_v_end = false;
};

Comparison Compare(const BrianCase& c, const std::vector<double>& ours, double v_end) {
  Comparison r;
  const std::size_t n = std::min(ours.size(), c.times.size());
  for (std::size_t k = 0; k < n; ++k) {
    const double d = std::abs(ours[k] - c.times[k]);
    r.mean_abs += d;
    r.max_abs = std::max(r.max_abs, d);
  }
  if (n > 0) r.mean_abs /= static_cast<double>(n);
  r.same_v_end = v_end == c.v_end;
  return r;
}

void PrintRow(const BrianCase& c, std::size_t ours, const Comparison& r) {
  std::printf("%-4s %6.1f %5.2f %7zu %7zu %12.3g %12.3g %6s\n", c.preset.c_str(), c.current, c.dt,
              c.times.size(), ours, r.mean_abs, r.max_abs, r.same_v_end ? "same" : "differ");
}

void PrintHeader() {
  std::printf("%-4s %6s %5s %7s %7s %12s %12s %6s\n", "", "I", "dt_ms", "brian2", "evorof",
              "mean|dt|_ms", "max|dt|_ms", "v_end");
}

// Spike times are printed by the script with 6 decimals.
constexpr double kPrintedTimeResolutionMs = 1e-6;

void CheckIzhikevich(const std::vector<BrianCase>& cases) {
  const std::vector<std::string> presets = {"RS", "IB", "CH", "FS", "LTS", "TC", "RZ"};
  std::set<std::string> seen;  // preset, current, dt
  double worst_mean = 0;
  PrintHeader();
  for (const BrianCase& c : cases) {
    if (c.preset == "LIF") continue;
    std::array<double, 4> params{};
    if (!IzhikevichPreset(c.preset, params)) {
      ADD_FAILURE() << "unknown preset " << c.preset;
      continue;
    }
    double v_end = 0;
    const std::vector<double> ours =
        testing::IzhikevichSpikeTimes(params, c.current, c.dt, 1000.0, &v_end);
    SCOPED_TRACE(c.preset + " I=" + std::to_string(c.current) + " dt=" + std::to_string(c.dt));
    const Comparison r = Compare(c, ours, v_end);
    PrintRow(c, ours.size(), r);
    worst_mean = std::max(worst_mean, r.mean_abs);
    EXPECT_FALSE(c.times.empty());
    EXPECT_EQ(ours.size(), c.times.size());
    EXPECT_LT(r.mean_abs, 0.1);
    // the same doubles: identical spike times and final membrane potential
    EXPECT_LE(r.max_abs, kPrintedTimeResolutionMs);
    EXPECT_EQ(v_end, c.v_end);
    seen.insert(c.preset + " " + std::to_string(c.current) + " " + std::to_string(c.dt));
  }
  std::printf("worst mean |spike time difference|: %.3g ms over %zu cases\n", worst_mean,
              seen.size());
  // every preset at every current and dt the script simulates
  for (const std::string& p : presets)
    for (double current : {4.0, 5.0, 10.0, 20.0})
      for (double dt : {0.1, 0.25, 0.5})
        EXPECT_TRUE(seen.count(p + " " + std::to_string(current) + " " + std::to_string(dt)))
            << p << " I=" << current << " dt=" << dt << " missing";
}

void CheckLif(const std::vector<BrianCase>& cases) {
  const std::array<double, 4> params = {10.0, -50.0, -65.0, 2.0};
  std::size_t lif_cases = 0;
  PrintHeader();
  for (const BrianCase& c : cases) {
    if (c.preset != "LIF") continue;
    ++lif_cases;
    double v_end = 0;
    const std::vector<double> ours =
        testing::LifSpikeTimes(params, c.current, c.dt, 1000.0, &v_end);
    SCOPED_TRACE("LIF I=" + std::to_string(c.current) + " dt=" + std::to_string(c.dt));
    PrintRow(c, ours.size(), Compare(c, ours, v_end));
    EXPECT_FALSE(c.times.empty());
    EXPECT_EQ(ours.size(), c.times.size());
    if (ours.size() != c.times.size()) continue;
    for (std::size_t k = 0; k < ours.size(); ++k)
      EXPECT_LE(std::abs(ours[k] - c.times[k]), c.dt + 1e-9) << "spike " << k;
  }
  EXPECT_GE(lif_cases, 3u);
}

// One test, so that ctest starts Brian2 (slow) once.
TEST(Brian2CrossCheckTest, SingleNeuronsAgreeWithBrian2) {
  const std::vector<BrianCase> cases = RunBrian();
  ASSERT_FALSE(cases.empty());
  {
    SCOPED_TRACE("Izhikevich");
    CheckIzhikevich(cases);
  }
  {
    SCOPED_TRACE("LIF");
    CheckLif(cases);
  }
}

}  // namespace
}  // namespace evorof
