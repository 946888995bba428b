// gesim backends [--json]: the linear-algebra backends of this build, read from the registry
// (linalg::BackendRegistry), and the known backends that are not built, with the reason.
#include <algorithm>
#include <cctype>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "args.h"
#include "commands.h"
#include "exit_codes.h"
#include "gesim/core/machine.h"
#include "gesim/core/text.h"
#include "gesim/linalg/backend_registry.h"

#ifndef GESIM_BUILD_TYPE
#define GESIM_BUILD_TYPE "unknown"
#endif

namespace gesim::cli {

namespace {

// "KLU 1.3.9 (SuiteSparse 5.12.0)"; a bare number gets the library's name in front.
std::string VersionWithLibrary(const linalg::BackendInfo& b) {
  for (char c : b.version) {
    if (std::isalpha(static_cast<unsigned char>(c))) return b.version;
  }
  return b.library + " " + b.version;
}

std::string Pad(const std::string& s, std::size_t width) {
  return s.size() >= width ? s : s + std::string(width - s.size(), ' ');
}

}  // namespace

std::string BuildDescription() {
  return std::string(GESIM_BUILD_TYPE) + ", " + ThisMachine().compiler;
}

std::string BackendsVersionText() {
  const auto& registry = linalg::BackendRegistry::Instance();
  std::size_t width = 0;
  for (const auto& b : registry.backends()) width = std::max(width, b.name.size());
  for (const auto& m : registry.missing()) width = std::max(width, m.name.size());
  std::string text = "backends:";
  for (const auto& b : registry.backends()) {
    text += "\n  " + Pad(b.name, width) + "  " + VersionWithLibrary(b);
  }
  text += "\nnot built:";
  if (registry.missing().empty()) text += " none";
  for (const auto& m : registry.missing()) text += "\n  " + Pad(m.name, width) + "  " + m.reason;
  return text + "\n";
}

int CommandBackends(const Arguments& arguments) {
  ArgParser parser("gesim backends", "[--json]",
                   "Lists the linear-algebra backends of this gesim (the names --backend takes): "
                   "name, dense or sparse, devices, library and version, whether the backend "
                   "controls its own threads per call, and what it is for; then the known "
                   "backends that this build does not have, and why.");
  parser.Flag("json", 0, "print JSON: {\"backends\": [...], \"missing\": [{\"name\", \"reason\"}]}")
      .Epilog("example:\n  gesim backends\n  gesim run stewart.yaml --backend sparse-klu");
  const Args args = parser.Parse(arguments);
  if (args.help) {
    std::fputs(parser.Help().c_str(), stdout);
    return kExitOk;
  }
  const auto& registry = linalg::BackendRegistry::Instance();
  if (args.Has("json")) {
    nlohmann::ordered_json backends = nlohmann::ordered_json::array();
    for (const auto& b : registry.backends()) {
      backends.push_back({{"name", b.name},
                          {"library", b.library},
                          {"version", b.version},
                          {"kind", linalg::ToString(b.kind)},
                          {"devices", b.devices},
                          {"thread_control", b.thread_control},
                          {"description", b.description}});
    }
    nlohmann::ordered_json missing = nlohmann::ordered_json::array();
    for (const auto& m : registry.missing()) {
      missing.push_back({{"name", m.name}, {"reason", m.reason}});
    }
    const nlohmann::ordered_json out = {{"backends", backends}, {"missing", missing}};
    std::printf("%s\n", out.dump(2).c_str());
    return kExitOk;
  }
  // Columns as wide as their widest cell; the description last, unpadded.
  std::vector<std::vector<std::string>> rows = {
      {"name", "kind", "devices", "library", "version", "threads", "description"}};
  for (const auto& b : registry.backends()) {
    rows.push_back({b.name, linalg::ToString(b.kind), Join(b.devices, ","), b.library, b.version,
                    b.thread_control ? "per-call" : "1", b.description});
  }
  std::vector<std::size_t> widths(rows.front().size(), 0);
  for (const auto& row : rows) {
    for (std::size_t c = 0; c < row.size(); ++c) widths[c] = std::max(widths[c], row[c].size());
  }
  for (const auto& row : rows) {
    std::string line;
    for (std::size_t c = 0; c + 1 < row.size(); ++c) line += Pad(row[c], widths[c]) + "  ";
    std::printf("%s%s\n", line.c_str(), row.back().c_str());
  }
  if (!registry.missing().empty()) {
    std::printf("\nnot built:\n");
    for (const auto& m : registry.missing()) {
      std::printf("%s  %s\n", Pad(m.name, widths[0]).c_str(), m.reason.c_str());
    }
  }
  return kExitOk;
}

}  // namespace gesim::cli
