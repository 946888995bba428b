#include "gesim/tuning/configuration_space.h"

#include <algorithm>

#include "gesim/core/argument_error.h"
#include "gesim/core/error.h"
#include "gesim/core/machine.h"
#include "gesim/exec/devices.h"
#include "gesim/linalg/backend_registry.h"

namespace gesim::tuning {

namespace {

bool Contains(const std::vector<std::string>& list, const std::string& item) {
  return std::find(list.begin(), list.end(), item) != list.end();
}

std::string PairText(int e, int i) { return "E=" + std::to_string(e) + " I=" + std::to_string(i); }

}  // namespace

SpaceContext MachineSpaceContext() {
  SpaceContext context;
  context.logical_cores = std::max(1, ThisMachine().logical_cores);
  for (const auto& b : linalg::BackendRegistry::Instance().backends()) {
    if (Contains(b.devices, "cpu")) context.cpu_backends.push_back(b.name);
    if (Contains(b.devices, "gpu")) context.gpu_backends.push_back(b.name);
    if (b.thread_control) context.thread_control_backends.push_back(b.name);
  }
  context.gpus_present = context.gpu_backends.empty() ? 0 : exec::GpuCount();
  return context;
}

std::vector<std::pair<int, int>> AllThreadPairs(int max_threads) {
  std::vector<std::pair<int, int>> pairs;
  for (int e = 1; e <= max_threads; ++e) {
    for (int i = 1; e * i <= max_threads; ++i) pairs.emplace_back(e, i);
  }
  return pairs;
}

std::vector<std::string> BackendNames(const std::string& backend_text) {
  std::vector<std::string> names;
  std::size_t start = 0;
  while (start <= backend_text.size()) {
    std::size_t end = backend_text.find(',', start);
    if (end == std::string::npos) end = backend_text.size();
    std::string entry = backend_text.substr(start, end - start);
    const std::size_t eq = entry.find('=');
    if (eq != std::string::npos) entry = entry.substr(eq + 1);
    if (!entry.empty() && !Contains(names, entry)) names.push_back(entry);
    start = end + 1;
  }
  return names;
}

ConfigurationSpace EnumerateConfigurations(const model::Scripts& scripts,
                                           const SpaceContext& context) {
  ConfigurationSpace space;
  space.max_threads = scripts.max_threads > 0 ? scripts.max_threads : context.logical_cores;
  // The format's limit holds on a machine with more cores, and for code-built scripts too.
  space.max_threads = std::min(space.max_threads, model::kMaxThreads);
  if (scripts.threads.empty()) {
    space.thread_pairs = AllThreadPairs(space.max_threads);
  } else {
    for (const auto& [e, i] : scripts.threads) {
      if (e < 1 || i < 1) {
        space.notes.push_back(PairText(e, i) + ": thread counts start at 1");
      } else if (static_cast<long>(e) * i > space.max_threads) {
        space.notes.push_back(PairText(e, i) + ": above maxThreads " +
                              std::to_string(space.max_threads));
      } else if (std::find(space.thread_pairs.begin(), space.thread_pairs.end(),
                           std::make_pair(e, i)) == space.thread_pairs.end()) {
        space.thread_pairs.emplace_back(e, i);
      }
    }
  }

  std::vector<int> gpu_counts;
  for (int g : scripts.gpus.empty() ? std::vector<int>{0} : scripts.gpus) {
    if (g < 0) {
      space.notes.push_back("gpus=" + std::to_string(g) + ": not a GPU count");
    } else if (g > context.gpus_present) {
      space.notes.push_back("gpus=" + std::to_string(g) + ": this machine has " +
                            std::to_string(context.gpus_present) + " GPU(s) for gesim");
    } else if (std::find(gpu_counts.begin(), gpu_counts.end(), g) == gpu_counts.end()) {
      gpu_counts.push_back(g);
    }
  }

  auto add = [&](int e, int i, const std::string& backend, int gpus) {
    exec::Configuration c;
    c.explicit_threads = e;
    c.implicit_threads = i;
    c.backend = backend;
    c.gpus = gpus;
    if (std::find(space.configurations.begin(), space.configurations.end(), c) ==
        space.configurations.end()) {
      space.configurations.push_back(c);
    }
  };
  for (int g : gpu_counts) {
    std::vector<std::string> backends = scripts.backends;
    if (backends.empty()) backends = g == 0 ? context.cpu_backends : context.gpu_backends;
    for (const auto& backend : backends) {
      const std::vector<std::string> names = BackendNames(backend);
      // I > 1 changes nothing for a choice none of whose backends controls its threads.
      const bool threaded = std::any_of(names.begin(), names.end(), [&](const std::string& n) {
        return Contains(context.thread_control_backends, n);
      });
      for (const auto& [e, i] : space.thread_pairs) {
        if (e < g) continue;  // each GPU needs its own explicit thread
        if (i > 1 && !threaded) continue;
        add(e, i, backend, g);
      }
      if (!threaded && std::any_of(space.thread_pairs.begin(), space.thread_pairs.end(),
                                   [](const auto& p) { return p.second > 1; })) {
        space.notes.push_back(backend + ": I > 1 left out (no backend of it controls threads)");
      }
    }
  }
  if (space.configurations.empty()) {
    std::string why;
    for (const auto& n : space.notes) why += (why.empty() ? "" : "; ") + n;
    throw ArgumentError("the scripts leave no configuration to run" +
                        (why.empty() ? std::string() : " (" + why + ")") +
                        "; fix the model's scripts section (threads, gpus, backends)");
  }
  return space;
}

}  // namespace gesim::tuning
