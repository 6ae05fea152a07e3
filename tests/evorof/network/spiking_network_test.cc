#include "evorof/network/spiking_network.h"

#include <gtest/gtest.h>

#include <cmath>

#include "evorof/genome/text_format.h"
#include "tests/evorof/network/spiking_test_util.h"

namespace evorof {
namespace {

std::array<double, 4> Preset(const std::string& name) {
  std::array<double, 4> p{};
  EXPECT_TRUE(IzhikevichPreset(name, p)) << name;
  return p;
}

Genome Parse(const std::string& text) { return ParseGenomeText(text, "test").genome; }

TEST(IzhikevichTest, PresetsAreIzhikevich2003) {
  EXPECT_EQ(Preset("RS"), (std::array<double, 4>{0.02, 0.2, -65, 8}));
  EXPECT_EQ(Preset("IB"), (std::array<double, 4>{0.02, 0.2, -55, 4}));
  EXPECT_EQ(Preset("CH"), (std::array<double, 4>{0.02, 0.2, -50, 2}));
  EXPECT_EQ(Preset("FS"), (std::array<double, 4>{0.1, 0.2, -65, 2}));
  EXPECT_EQ(Preset("LTS"), (std::array<double, 4>{0.02, 0.25, -65, 2}));
  EXPECT_EQ(Preset("TC"), (std::array<double, 4>{0.02, 0.25, -65, 0.05}));
  EXPECT_EQ(Preset("RZ"), (std::array<double, 4>{0.1, 0.26, -65, 2}));
  std::array<double, 4> p{};
  EXPECT_FALSE(IzhikevichPreset("XX", p));
}

// the Brian2 2.5.1 figures measured for the project (../shared/REFERENCES.md):
// RS, I = 10, euler, dt 0.1 ms: 23 spikes in the first second, first at
// 3.3 ms, then 27.0, 72.1, 117.2, 162.3 ms
TEST(IzhikevichTest, RegularSpikingMatchesTheBrian2Reference) {
  const std::vector<double> t = testing::IzhikevichSpikeTimes(Preset("RS"), 10.0, 0.1);
  ASSERT_EQ(t.size(), 23u);
  const double expected[] = {3.3, 27.0, 72.1, 117.2, 162.3};
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(t[static_cast<std::size_t>(k)], expected[k], 0.1 + 1e-9);
}

TEST(IzhikevichTest, FastSpikingFiresFasterThanRegularSpiking) {
  const auto rs = testing::IzhikevichSpikeTimes(Preset("RS"), 10.0, 0.1);
  const auto fs = testing::IzhikevichSpikeTimes(Preset("FS"), 10.0, 0.1);
  EXPECT_GT(fs.size(), 4 * rs.size());
  // chattering: bursts, so some inter-spike intervals are short and some long
  const auto ch = testing::IzhikevichSpikeTimes(Preset("CH"), 10.0, 0.1);
  double shortest = 1e9, longest = 0;
  for (std::size_t k = 1; k < ch.size(); ++k) {
    shortest = std::min(shortest, ch[k] - ch[k - 1]);
    longest = std::max(longest, ch[k] - ch[k - 1]);
  }
  EXPECT_LT(shortest, 3.0);
  EXPECT_GT(longest, 30.0);
  // no current: no spike
  EXPECT_TRUE(testing::IzhikevichSpikeTimes(Preset("RS"), 0.0, 0.1).empty());
}

TEST(LifTest, ConstantCurrentFiresAtTheEulerRate) {
  // tau 10 ms, V_th -50, V_reset = E_L = -65, t_ref 2 ms, R I = 20 mV: the
  // Euler recursion V_{n+1} - V_inf = (1 - dt/tau)(V_n - V_inf) crosses
  // after n steps with (1 - dt/tau)^n <= (V_inf - V_th)/(V_inf - V_reset)
  const Genome g =
      Parse("evorof-genome 1 snn\ninputs 0\noutputs 1\nneuron 0 0 1 10 -50 -65 2\n bias 1\n");
  SpikingOptions o;
  o.model = NeuronModel::kLif;
  o.dt_ms = 0.1;
  o.step_ms = 1000.0;
  o.input_current = 20.0;
  SpikingNetwork net;
  net.Build(g, o);
  net.RecordSpikes(true);
  std::vector<double> out(1);
  net.Step({}, out);
  const double ratio = (-45.0 - -50.0) / (-45.0 - -65.0);
  const int n = static_cast<int>(std::ceil(std::log(ratio) / std::log(1.0 - 0.1 / 10.0) - 1e-9));
  const int refractory =
      19;  // steps held at V_reset: integration resumes 2 ms after the spike step
  const int period = n + refractory;
  ASSERT_GT(net.spikes().size(), 5u);
  EXPECT_NEAR(net.spikes()[0].time_ms, (n - 1) * 0.1, 1e-9);
  EXPECT_NEAR(net.spikes()[1].time_ms - net.spikes()[0].time_ms, period * 0.1, 1e-9);
  // the continuous model: ISI = t_ref + tau ln(RI / (RI - (V_th - E_L))) = 2 + 10 ln 4
  EXPECT_NEAR(net.spikes()[1].time_ms - net.spikes()[0].time_ms, 2.0 + 10.0 * std::log(4.0), 0.2);
  // Brian2 2.5.1, the same model (euler, dt 0.1 ms, refractory 2 ms): spikes at 13.7, 29.4, 45.1 ms
  EXPECT_NEAR(net.spikes()[0].time_ms, 13.7, 1e-9);
  EXPECT_NEAR(net.spikes()[1].time_ms, 29.4, 1e-9);
  EXPECT_NEAR(net.spikes()[2].time_ms, 45.1, 1e-9);
  EXPECT_EQ(static_cast<int>(net.spikes().size()), 1 + (10000 - n) / period);
  EXPECT_NEAR(out[0], static_cast<double>(net.spikes().size()) / (1.0 * o.output_rate_max_hz),
              1e-12);
}

TEST(SpikingNetworkTest, ForwardSpikesArriveInTheSameStepRecurrentOneStepLater) {
  // neuron 2 (driven hard) spikes; output 0 reads it forward, output 1 recurrently.
  // each kick of 8 * 20 mV pushes a resting FS neuron above 30 mV at once
  const Genome g = Parse(
      "evorof-genome 1 snn\ninputs 0\noutputs 2\nneuron 0 0 1 0.1 0.2 -65 2\n forward 2 8\n"
      "neuron 1 0 2 0.1 0.2 -65 2\n recurrent 2 8\n neuron 2 0 1 0.1 0.2 -65 2\n  bias 1\n");
  SpikingOptions o;
  o.dt_ms = 0.1;
  o.step_ms = 100.0;
  o.input_current = 20.0;
  o.synapse_kick_mv = 20.0;
  SpikingNetwork net;
  net.Build(g, o);
  net.RecordSpikes(true);
  std::vector<double> out(2);
  net.Step({}, out);
  std::vector<double> t[3];
  for (const Spike& s : net.spikes()) t[s.slot].push_back(s.time_ms);
  ASSERT_GT(t[2].size(), 3u);  // slots: 0 = output 0, 1 = output 1, 2 = neuron 2
  ASSERT_EQ(t[0].size(), t[2].size());
  for (std::size_t k = 0; k < t[2].size(); ++k) {
    EXPECT_DOUBLE_EQ(t[0][k], t[2][k]);
    if (k < t[1].size()) {
      EXPECT_NEAR(t[1][k], t[2][k] + 0.1, 1e-9);
    }
  }
  EXPECT_EQ(net.last_spike_counts()[0], static_cast<int>(t[0].size()));
  EXPECT_EQ(net.neuron_ids(), (std::vector<std::int32_t>{0, 1, 2}));
}

TEST(SpikingNetworkTest, RateCodedInputsAreRegularSpikeTrains) {
  // every input spike (kick 8 * 20 mV) makes the FS output fire once
  const Genome g =
      Parse("evorof-genome 1 snn\ninputs 1\noutputs 1\nneuron 0 0 1 0.1 0.2 -65 2\n input 0 8\n");
  SpikingOptions o;
  o.dt_ms = 0.5;
  o.step_ms = 100.0;
  o.input_encoding = InputEncoding::kRate;
  o.input_rate_max_hz = 200.0;
  o.synapse_kick_mv = 20.0;
  o.rate_window_steps = 10;
  o.output_rate_max_hz = 100.0;
  SpikingNetwork net;
  net.Build(g, o);
  std::vector<double> out(1);
  std::vector<double> in = {0.5};  // 100 Hz
  for (int s = 0; s < 10; ++s) {
    net.Step(in, out);
    EXPECT_EQ(net.last_spike_counts()[0], 10);
  }
  EXPECT_DOUBLE_EQ(out[0], 1.0);  // 100 Hz over the 1 s window
  in[0] = 3.0;                    // clipped to 1: 200 Hz
  net.Step(in, out);
  EXPECT_EQ(net.last_spike_counts()[0], 20);
  EXPECT_DOUBLE_EQ(out[0], (9 * 10 + 20) / 100.0);
  in[0] = -1.0;
  net.Step(in, out);
  EXPECT_EQ(net.last_spike_counts()[0], 0);
  net.Reset();
  EXPECT_EQ(net.time_ms(), 0.0);
}

TEST(SpikingNetworkTest, MembraneDecodingFiltersThePotential) {
  // LIF with R I = 10 mV below threshold: V -> E_L + 10 = -55 mV
  const Genome g =
      Parse("evorof-genome 1 snn\ninputs 1\noutputs 1\nneuron 0 0 1 10 -50 -65 2\n input 0 1\n");
  SpikingOptions o;
  o.model = NeuronModel::kLif;
  o.dt_ms = 0.1;
  o.step_ms = 10.0;
  o.output_decoding = OutputDecoding::kMembrane;
  o.membrane_tau_ms = 5.0;
  SpikingNetwork net;
  net.Build(g, o);
  std::vector<double> out(1);
  std::vector<double> in = {0.0};
  net.Step(in, out);
  EXPECT_DOUBLE_EQ(out[0], (-65.0 + 80.0) / 110.0);
  in[0] = 1.0;  // current 10
  for (int s = 0; s < 50; ++s) net.Step(in, out);
  EXPECT_NEAR(out[0], (-55.0 + 80.0) / 110.0, 1e-6);
  EXPECT_NEAR(net.membrane(0), -55.0, 1e-6);
}

TEST(SpikingNetworkTest, DeterministicAndResettable) {
  const Genome g = Parse(
      "evorof-genome 1 snn\ninputs 2\noutputs 1\nneuron 0 0 3 0.02 0.2 -65 8\n"
      " neuron 1 0.7 2 0.1 0.2 -65 2\n  input 0 1\n  recurrent 0 -0.5\n input 1 0.5\n bias 0.3\n");
  SpikingOptions o;
  SpikingNetwork a, b;
  a.Build(g, o);
  b.Build(g, o);
  std::vector<double> ya(1), yb(1), trace;
  for (int s = 0; s < 100; ++s) {
    std::vector<double> in = {std::sin(s * 0.1), std::cos(s * 0.3)};
    a.Step(in, ya);
    b.Step(in, yb);
    ASSERT_EQ(ya, yb);
    trace.push_back(ya[0]);
  }
  EXPECT_GT(*std::max_element(trace.begin(), trace.end()), 0.0);
  a.Reset();
  for (int s = 0; s < 100; ++s) {
    std::vector<double> in = {std::sin(s * 0.1), std::cos(s * 0.3)};
    a.Step(in, ya);
    ASSERT_EQ(ya[0], trace[static_cast<std::size_t>(s)]);
  }
}

}  // namespace
}  // namespace evorof
