// The exit code main() gives an exception (main.cc's DispatchAndReport), for a rank of an MPI
// job that leaves the report of a failure shared by every rank to another (command_sweep.cc,
// command_run.cc).
#ifndef GESIM_APPS_GESIM_EXIT_CODE_OF_H_
#define GESIM_APPS_GESIM_EXIT_CODE_OF_H_

#include <exception>

#include "exit_codes.h"
#include "gesim/core/argument_error.h"
#include "gesim/core/error.h"
#include "usage_error.h"

namespace gesim::cli {

inline int ExitCodeOf(const std::exception_ptr& failure) {
  try {
    std::rethrow_exception(failure);
  } catch (const UsageError&) {
    return kExitUsage;
  } catch (const ArgumentError&) {
    return kExitUsage;
  } catch (const ModelError&) {
    return kExitIncoherent;
  } catch (...) {
    return kExitFailure;
  }
}

}  // namespace gesim::cli

#endif  // GESIM_APPS_GESIM_EXIT_CODE_OF_H_
