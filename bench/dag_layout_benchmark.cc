// The graph view's layout (dag_layout.h) on layered DAGs of 100 and 400 nodes: the issue asks
// that a 100-node model lays out in under a second. A benchmark, not a timed test (the numbers
// and the command are in docs/performance.md, "Studio graph layout"):
//
//   build/release/apps/studio/dag_layout_benchmark --benchmark_min_time=0.1
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include "dag_layout.h"

namespace gesim::studio {
namespace {

// `nodes` nodes in sqrt(nodes) layers of sqrt(nodes) nodes; every node below the first layer
// follows two random nodes of the layer above (a fixed seed: the same graph every run).
std::vector<std::pair<int, int>> LayeredDag(int nodes) {
  const int width = static_cast<int>(std::lround(std::sqrt(static_cast<double>(nodes))));
  std::mt19937 rng(5);
  std::vector<std::pair<int, int>> edges;
  for (int v = width; v < nodes; ++v) {
    const int above = (v / width - 1) * width;
    std::uniform_int_distribution<int> pick(above, above + width - 1);
    const int a = pick(rng);
    int b = pick(rng);
    if (b == a) b = above + (a - above + 1) % width;
    edges.emplace_back(a, v);
    edges.emplace_back(b, v);
  }
  return edges;
}

void LayeredDagLayout(benchmark::State& state) {
  const int nodes = static_cast<int>(state.range(0));
  const std::vector<std::pair<int, int>> edges = LayeredDag(nodes);
  long crossings = 0;
  for (auto _ : state) {
    DagLayout layout = LayOutDag(nodes, edges);
    benchmark::DoNotOptimize(layout);
    crossings = CountCrossings(layout, edges);
  }
  state.counters["edges"] = static_cast<double>(edges.size());
  state.counters["crossings"] = static_cast<double>(crossings);
}
BENCHMARK(LayeredDagLayout)->Arg(100)->Arg(400)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace gesim::studio
