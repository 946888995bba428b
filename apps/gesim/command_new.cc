// gesim new NAME [--PARAM VALUE ...] [-o FILE]: a built-in mechanism as a model file.
#include <algorithm>
#include <cstdio>
#include <map>

#include "args.h"
#include "commands.h"
#include "exit_codes.h"
#include "gesim/core/error.h"
#include "gesim/mechanisms/mechanisms.h"
#include "gesim/model/model_writer.h"

namespace gesim::cli {

namespace {

std::string MechanismNames() {
  std::string names;
  for (const auto& m : mechanisms::BuiltInMechanisms())
    names += (names.empty() ? "" : ", ") + m.name;
  return names;
}

std::string DescribeMechanism(const mechanisms::MechanismInfo& m) {
  std::string out = m.name + ": " + m.description + "\n";
  std::size_t width = 0;
  for (const auto& p : m.parameters)
    width = std::max(width, p.name.size() + p.default_value.size());
  for (const auto& p : m.parameters) {
    const std::string left = "--" + p.name + " " + p.default_value;
    out += "    " + left + std::string(width + 5 - left.size(), ' ') + p.description + "\n";
  }
  return out;
}

}  // namespace

int CommandNew(const Arguments& arguments) {
  ArgParser parser("gesim new", "MECHANISM [--PARAM VALUE ...] [-o FILE]",
                   "Writes a built-in mechanism as a model file (YAML, format v1). Without -o the "
                   "model goes to stdout.");
  parser.Option("output", 'o', "FILE", "the model file to write")
      .Flag("list", 0, "list the mechanisms and their parameters")
      .Positionals(0, 1, "MECHANISM (one of: " + MechanismNames() + ")")
      .ExtraOptions("a parameter of the mechanism (see --list)")
      .Epilog(
          "examples:\n  gesim new stewart -o stewart.yaml\n"
          "  gesim new n-four-bar --loops 40 -o chain.yaml\n  gesim new --list");
  const Args args = parser.Parse(arguments);

  if (args.Has("list") || (args.help && args.positional.empty())) {
    if (args.help) std::fputs((parser.Help() + "\nmechanisms:\n").c_str(), stdout);
    for (const auto& m : mechanisms::BuiltInMechanisms()) {
      std::fputs(DescribeMechanism(m).c_str(), stdout);
    }
    return kExitOk;
  }
  if (args.positional.empty()) {
    throw UsageError("gesim new: name a mechanism (" + MechanismNames() +
                     "); see 'gesim new --list'");
  }
  const std::string name = args.positional.front();
  if (name == "scenario") {
    throw UsageError(
        "gesim new scenario: the paper's synthetic workload scenarios arrive with a later issue "
        "(the synthetic module); built-in mechanisms now: " +
        MechanismNames());
  }
  if (args.help) {
    for (const auto& m : mechanisms::BuiltInMechanisms()) {
      if (m.name == name) {
        std::fputs(("usage: gesim new " + name + " [--PARAM VALUE ...] [-o FILE]\n\n").c_str(),
                   stdout);
        std::fputs(DescribeMechanism(m).c_str(), stdout);
        return kExitOk;
      }
    }
    std::fputs(parser.Help().c_str(), stdout);
    return kExitOk;
  }

  std::map<std::string, std::string> parameters;
  for (const auto& [key, value] : args.extra) {
    if (!parameters.emplace(key, value).second) {
      throw UsageError("gesim new: --" + key + " given twice");
    }
  }
  const model::Model model = mechanisms::MakeMechanism(name, parameters);
  if (!args.Has("output") || args.Value("output") == "-") {
    std::fputs(model::WriteModelText(model).c_str(), stdout);
    return kExitOk;
  }
  const std::string path = args.Value("output");
  model::SaveModel(model, path);
  std::fprintf(stderr, "gesim new: wrote %s (%s; check it with 'gesim check %s')\n", path.c_str(),
               name.c_str(), path.c_str());
  return kExitOk;
}

}  // namespace gesim::cli
