// gesim decompose FILE [-o OUT]: the model with its automatic decomposition written out as
// explicit groups and connections, in the writer's canonical form.
#include <cstdio>
#include <string>

#include "args.h"
#include "commands.h"
#include "exit_codes.h"
#include "gesim/core/error.h"
#include "gesim/kinematics/decomposition.h"
#include "gesim/model/model_writer.h"
#include "model_input.h"
#include "usage_error.h"

namespace gesim::cli {

int CommandDecompose(const Arguments& arguments) {
  ArgParser parser(
      "gesim decompose", "FILE [-o OUT]",
      "Splits a mechanism model into the finest DAG of square groups (the block triangular form "
      "of its equations, with each point, vector, constraint and driver kept in one group) and "
      "writes the model back with these groups and their connections, in canonical form. "
      "Groups the file already has are replaced. The model must be coherent ('gesim check').\n"
      "Without -o the model goes to stdout. Exit code 0, 3 when the model is incoherent or "
      "structurally singular (FILE:LINE: error: ... on stderr), 1 when a file cannot be read or "
      "written.");
  parser.Option("output", 'o', "OUT", "the model file to write (replaced atomically)")
      .Positionals(1, 1, "FILE (the model file to decompose)")
      .Epilog("example:\n  gesim decompose chain.yaml -o chain-groups.yaml");
  const Args args = parser.Parse(arguments);
  if (args.help) {
    std::fputs(parser.Help().c_str(), stdout);
    return kExitOk;
  }
  const std::string file = args.positional.front();
  const CheckedModel checked = ReadAndCheck(file, Overrides{});
  PrintDiagnostics(checked.diagnostics, file);
  if (!checked.coherent()) return kExitIncoherent;
  if (checked.model.is_synthetic()) {
    throw UsageError("gesim decompose: " + file +
                     " is a synthetic scenario; it has no equations to decompose");
  }
  const kinematics::Decomposition decomposition = kinematics::Decompose(checked.model, file);
  const model::Model out = kinematics::WithGroups(checked.model, decomposition);
  if (!args.Has("output") || args.Value("output") == "-") {
    std::fputs(model::WriteModelText(out).c_str(), stdout);
    return kExitOk;
  }
  const std::string path = args.Value("output");
  model::SaveModel(out, path);
  std::fprintf(stderr, "gesim decompose: wrote %s (%zu groups, %zu connections)\n", path.c_str(),
               decomposition.groups.size(), decomposition.connections.size());
  return kExitOk;
}

}  // namespace gesim::cli
