// The gesim commands. Each takes the arguments after its name and returns the exit code;
// errors are thrown as gesim errors and turned into exit codes by main (exit_codes.h).
#ifndef GESIM_APPS_GESIM_COMMANDS_H_
#define GESIM_APPS_GESIM_COMMANDS_H_

#include <string>
#include <vector>

namespace gesim::cli {

using Arguments = std::vector<std::string>;

int CommandNew(const Arguments& args);
int CommandCheck(const Arguments& args);
int CommandDecompose(const Arguments& args);
int CommandRun(const Arguments& args);
int CommandPlot(const Arguments& args);
int CommandBench(const Arguments& args);
int CommandBackends(const Arguments& args);
int CommandReport(const Arguments& args);

// The backends part of `gesim --version`, from the registry: each registered backend with its
// library and version, then the known backends that are not built, with the reason.
std::string BackendsVersionText();

// "Release, g++ 12.2.0"
std::string BuildDescription();

}  // namespace gesim::cli

#endif  // GESIM_APPS_GESIM_COMMANDS_H_
