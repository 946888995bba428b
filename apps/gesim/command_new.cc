// gesim new NAME [--PARAM VALUE ...] [-o FILE]: a built-in mechanism, or the source paper's
// synthetic scenario (`gesim new scenario`, docs/synthetic.md), as a model file.
#include <algorithm>
#include <climits>
#include <cstdio>
#include <map>

#include "args.h"
#include "commands.h"
#include "exit_codes.h"
#include "gesim/core/atomic_file.h"
#include "gesim/core/error.h"
#include "gesim/mechanisms/mechanisms.h"
#include "gesim/model/model_writer.h"
#include "gesim/synthetic/synthetic_system.h"
#include "usage_error.h"

namespace gesim::cli {

namespace {

// The synthetic scenario's parameters, described as a mechanism's are (--list, --help). The
// defaults are synthetic::ScenarioParameters'.
const mechanisms::MechanismInfo& ScenarioInfo() {
  static const mechanisms::MechanismInfo info = {
      "scenario",
      "the source paper's synthetic workload (its Table 1): a terminal group T and numSG "
      "structural groups after it, each running linear solve, matrix multiply and matrix add on "
      "generated matrices of its size and sparsity (docs/synthetic.md)",
      {{"numSG", "6", "structural groups SG1..SGn after the terminal group"},
       {"dimT", "12", "matrix dimension of the terminal group (1..20000)"},
       {"dimSG", "15", "matrix dimension of each structural group (1..20000)"},
       {"sparsity", "70", "percentage of zeros of every matrix (0..99)"},
       {"nIntIter", "1", "internal iterations per group and time step"},
       {"pattern", "random", "where the nonzeros are: random (as the paper), banded or block"},
       {"routines", "solve,multiply,add", "what each internal iteration runs, in order"},
       {"tEnd", "0.1", "simulated time (s); tEnd / tIncr time steps"},
       {"tIncr", "0.001", "time step (s)"},
       {"seed", "1", "seed of every pattern and value (the same numbers on every run)"},
       {"name", "scenario", "the model's name"}}};
  return info;
}

std::string MechanismNames() {
  std::string names;
  for (const auto& m : mechanisms::BuiltInMechanisms())
    names += (names.empty() ? "" : ", ") + m.name;
  return names + ", " + ScenarioInfo().name;
}

std::string ScenarioParameterNames() {
  std::string names;
  for (const auto& p : ScenarioInfo().parameters) names += (names.empty() ? "--" : ", --") + p.name;
  return names;
}

int IntegerIn(const std::string& option, const std::string& text, int low, int high) {
  const int value = ParseInt(option, text, low);
  if (value > high) {
    throw UsageError(option + " must be at most " + std::to_string(high) + ", not " + text);
  }
  return value;
}

// The scenario model of `gesim new scenario --PARAM VALUE ...`. Bad values are usage errors
// (exit 2) naming the parameter and what is allowed.
model::Model MakeScenario(const std::map<std::string, std::string>& parameters) {
  synthetic::ScenarioParameters p;
  model::Scenario& s = p.scenario;
  for (const auto& [key, value] : parameters) {
    const std::string option = "gesim new scenario: --" + key;
    if (key == "numSG") {
      s.num_sg = IntegerIn(option, value, 0, 100000);
    } else if (key == "dimT") {
      s.dim_t = IntegerIn(option, value, 1, 20000);
    } else if (key == "dimSG") {
      s.dim_sg = IntegerIn(option, value, 1, 20000);
    } else if (key == "sparsity") {
      s.sparsity = IntegerIn(option, value, 0, 99);
    } else if (key == "nIntIter") {
      s.n_int_iter = IntegerIn(option, value, 1, 1000000);
    } else if (key == "pattern") {
      if (!synthetic::ParsePattern(value, &s.pattern)) {
        throw UsageError(option + ": '" + value +
                         "' is not a pattern; give random, banded or block");
      }
    } else if (key == "routines") {
      s.routines.clear();
      std::size_t start = 0;
      while (start <= value.size()) {
        const std::size_t comma = std::min(value.find(',', start), value.size());
        const std::string r = value.substr(start, comma - start);
        if (r != "solve" && r != "multiply" && r != "add") {
          throw UsageError(option + ": '" + r +
                           "' is not a routine; give a comma-separated list of solve, multiply, "
                           "add");
        }
        s.routines.push_back(r);
        start = comma + 1;
      }
    } else if (key == "tEnd" || key == "t-end") {
      p.t_end = ParseDouble(option, value);
    } else if (key == "tIncr" || key == "t-incr") {
      p.t_incr = ParseDouble(option, value);
    } else if (key == "seed") {
      s.seed = static_cast<unsigned>(IntegerIn(option, value, 0, INT_MAX));
    } else if (key == "name") {
      if (value.empty()) throw UsageError(option + ": give a name");
      p.name = value;
    } else {
      throw UsageError("gesim new scenario: unknown parameter --" + key + "; the parameters are " +
                       ScenarioParameterNames() + " (see 'gesim new scenario --help')");
    }
  }
  if (!(p.t_end > 0.0)) throw UsageError("gesim new scenario: --tEnd must be positive");
  if (!(p.t_incr > 0.0) || p.t_incr > p.t_end) {
    throw UsageError("gesim new scenario: --tIncr must be positive and at most --tEnd");
  }
  return synthetic::MakeScenarioModel(p);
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
                   "Writes a built-in mechanism, or the source paper's synthetic scenario, as a "
                   "model file (YAML, format v1). Without -o the model goes to stdout.");
  parser.Option("output", 'o', "FILE", "the model file to write")
      .Flag("list", 0, "list the mechanisms, the scenario and their parameters")
      .Positionals(0, 1, "MECHANISM (one of: " + MechanismNames() + ")")
      .ExtraOptions("a parameter of the mechanism (see --list)")
      .Epilog(
          "examples:\n  gesim new stewart -o stewart.yaml\n"
          "  gesim new n-four-bar --n 40 -o chain.yaml\n"
          "  gesim new scenario --numSG 6 --dimT 12 --dimSG 15 --sparsity 70 -o scenario.yaml\n"
          "  gesim new --list");
  const Args args = parser.Parse(arguments);

  if (args.Has("list") || (args.help && args.positional.empty())) {
    if (args.help) std::fputs((parser.Help() + "\nmechanisms:\n").c_str(), stdout);
    for (const auto& m : mechanisms::BuiltInMechanisms()) {
      std::fputs(DescribeMechanism(m).c_str(), stdout);
    }
    std::fputs(DescribeMechanism(ScenarioInfo()).c_str(), stdout);
    return kExitOk;
  }
  if (args.positional.empty()) {
    throw UsageError("gesim new: name a mechanism (" + MechanismNames() +
                     "); see 'gesim new --list'");
  }
  const std::string name = args.positional.front();
  if (args.help) {
    if (name == ScenarioInfo().name) {
      std::fputs("usage: gesim new scenario [--PARAM VALUE ...] [-o FILE]\n\n", stdout);
      std::fputs(DescribeMechanism(ScenarioInfo()).c_str(), stdout);
      std::fputs(
          "\nexample:\n  gesim new scenario --numSG 6 --dimT 12 --dimSG 15 --sparsity 70 "
          "-o scenario.yaml\n",
          stdout);
      return kExitOk;
    }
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

  // A device, FIFO or folder at -o is refused before any work (docs/cli.md, "Output files").
  if (args.Has("output") && args.Value("output") != "-") {
    RequireWritableFilePath(args.Value("output"));
  }
  std::map<std::string, std::string> parameters;
  for (const auto& [key, value] : args.extra) {
    if (!parameters.emplace(key, value).second) {
      throw UsageError("gesim new: --" + key + " given twice");
    }
  }
  const model::Model model = name == ScenarioInfo().name
                                 ? MakeScenario(parameters)
                                 : mechanisms::MakeMechanism(name, parameters);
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
