// gesim backends [--json]: the linear-algebra backends built in.
#include <cstdio>
#include <nlohmann/json.hpp>

#include "args.h"
#include "commands.h"
#include "exit_codes.h"
#include "gesim/core/machine.h"
#include "gesim/core/version.h"

#ifndef GESIM_BUILD_TYPE
#define GESIM_BUILD_TYPE "unknown"
#endif

namespace gesim::cli {

std::vector<BackendInfo> BuiltInBackends() {
  return {{"dense-small", "dense", "cpu", kVersion, 1,
           "LU with partial pivoting on small dense groups (gesim's own; no allocation after "
           "analysis)"}};
}

std::string BuildDescription() {
  return std::string(GESIM_BUILD_TYPE) + ", " + ThisMachine().compiler;
}

int CommandBackends(const Arguments& arguments) {
  ArgParser parser("gesim backends", "[--json]",
                   "Lists the linear-algebra backends built into this gesim: name, dense or "
                   "sparse, devices, version and threads per call.");
  parser.Flag("json", 0, "print JSON instead of a table");
  const Args args = parser.Parse(arguments);
  if (args.help) {
    std::fputs(parser.Help().c_str(), stdout);
    return kExitOk;
  }
  const auto backends = BuiltInBackends();
  if (args.Has("json")) {
    nlohmann::ordered_json out = nlohmann::ordered_json::array();
    for (const auto& b : backends) {
      out.push_back({{"name", b.name},
                     {"kind", b.kind},
                     {"devices", nlohmann::ordered_json::array({b.devices})},
                     {"version", b.version},
                     {"threads", b.max_threads},
                     {"description", b.description}});
    }
    std::printf("%s\n", out.dump(2).c_str());
    return kExitOk;
  }
  std::printf("%-12s %-6s %-7s %-8s %-7s %s\n", "name", "kind", "devices", "version", "threads",
              "description");
  for (const auto& b : backends) {
    std::printf("%-12s %-6s %-7s %-8s %-7d %s\n", b.name.c_str(), b.kind.c_str(), b.devices.c_str(),
                b.version.c_str(), b.max_threads, b.description.c_str());
  }
  return kExitOk;
}

}  // namespace gesim::cli
