// Network evaluation speed: nanoseconds per gene per step, for rate (ann)
// and spiking (snn) networks of several sizes grown by structural mutation.
//
//   build/tools/benchmarks/evorof/network_benchmark
//
// Counter per_gene_step: CPU time per gene and step (integration step for snn).

#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "evorof/common/rng.h"
#include "evorof/genome/initialization.h"
#include "evorof/genome/mutation.h"
#include "evorof/network/rate_network.h"
#include "evorof/network/spiking_network.h"

namespace evorof {
namespace {

// a recurrent genome of at least `genes` genes: 6 inputs, 2 outputs, grown by
// adding subgenomes and jumpers, with random weights
Genome GrowGenome(std::size_t genes, const std::array<double, kNeuronParameters>& params) {
  Rng rng(DeriveSeed(1, "benchmark"));
  Genome g = MinimalGenome(6, 2, rng, 1.0, params);
  while (g.genes.size() < genes) {
    switch (rng.Below(4)) {
      case 0:
        AddSubgenome(g, rng, 0.5, 1.0, params);
        break;
      case 1:
      case 2:
        AddForwardJumper(g, rng);
        break;
      default:
        AddRecurrentJumper(g, rng, true);
        break;
    }
  }
  for (Gene& gene : g.genes) gene.weight = rng.Uniform(-1.0, 1.0);
  return g;
}

std::vector<std::vector<double>> Inputs(int n) {
  std::vector<std::vector<double>> inputs(64, std::vector<double>(static_cast<std::size_t>(n)));
  for (std::size_t t = 0; t < inputs.size(); ++t)
    for (std::size_t i = 0; i < inputs[t].size(); ++i)
      inputs[t][i] = 0.5 + 0.5 * std::sin(0.1 * static_cast<double>(t * 7 + i));
  return inputs;
}

void BM_RateNetwork(benchmark::State& state) {
  const Genome g = GrowGenome(static_cast<std::size_t>(state.range(0)), {});
  RateNetwork net;
  net.Build(g, Activation{}, Activation{});
  const auto inputs = Inputs(g.inputs);
  std::vector<double> out(static_cast<std::size_t>(g.outputs));
  std::size_t t = 0;
  for (auto _ : state) {
    net.Step(inputs[t++ & 63], out);
    benchmark::DoNotOptimize(out.data());
  }
  const double work = static_cast<double>(state.iterations()) * static_cast<double>(g.genes.size());
  state.counters["genes"] = static_cast<double>(g.genes.size());
  state.counters["per_gene_step"] =
      benchmark::Counter(work, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_RateNetwork)->Arg(16)->Arg(64)->Arg(256)->Arg(1024);

void BM_SpikingNetwork(benchmark::State& state) {
  std::array<double, kNeuronParameters> rs{};
  IzhikevichPreset("RS", rs);
  const bool lif = state.range(1) == 1;
  const std::array<double, kNeuronParameters> params =
      lif ? std::array<double, kNeuronParameters>{10.0, -50.0, -65.0, 2.0} : rs;
  const Genome g = GrowGenome(static_cast<std::size_t>(state.range(0)), params);
  SpikingOptions o;
  o.model = lif ? NeuronModel::kLif : NeuronModel::kIzhikevich;
  o.dt_ms = 0.5;
  o.step_ms = 20.0;  // 40 integration steps per control step
  SpikingNetwork net;
  net.Build(g, o);
  const auto inputs = Inputs(g.inputs);
  std::vector<double> out(static_cast<std::size_t>(g.outputs));
  std::size_t t = 0;
  for (auto _ : state) {
    net.Step(inputs[t++ & 63], out);
    benchmark::DoNotOptimize(out.data());
  }
  const double work =
      static_cast<double>(state.iterations()) * o.substeps() * static_cast<double>(g.genes.size());
  state.counters["genes"] = static_cast<double>(g.genes.size());
  state.counters["per_gene_step"] =
      benchmark::Counter(work, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.SetLabel(lif ? "lif, 40 integration steps per step"
                     : "izhikevich, 40 integration steps per step");
}
BENCHMARK(BM_SpikingNetwork)
    ->Args({16, 0})
    ->Args({64, 0})
    ->Args({256, 0})
    ->Args({1024, 0})
    ->Args({256, 1});

}  // namespace
}  // namespace evorof

BENCHMARK_MAIN();
