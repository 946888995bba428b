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
int CommandRun(const Arguments& args);
int CommandPlot(const Arguments& args);
int CommandBench(const Arguments& args);
int CommandBackends(const Arguments& args);

// The linear-algebra backends built into this gesim (until the registry of issue #3 lands).
struct BackendInfo {
  std::string name;
  std::string kind;     // dense | sparse
  std::string devices;  // cpu | gpu
  std::string version;
  int max_threads = 1;  // threads one call may use (implicit parallelism)
  std::string description;
};
std::vector<BackendInfo> BuiltInBackends();

// "Release, g++ 12.2.0"
std::string BuildDescription();

}  // namespace gesim::cli

#endif  // GESIM_APPS_GESIM_COMMANDS_H_
