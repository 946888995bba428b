// The command line's own usage error: an unknown command or option, a missing operand, a value
// the CLI parses itself. It names the CLI's syntax (flags, commands), which the library never
// does: the library throws ArgumentError naming the quantity, and the CLI words it
// (cli_messages.h). Both map to exit code 2.
#ifndef GESIM_APPS_GESIM_USAGE_ERROR_H_
#define GESIM_APPS_GESIM_USAGE_ERROR_H_

#include "gesim/core/error.h"

namespace gesim {

class UsageError : public Error {
 public:
  using Error::Error;
};

}  // namespace gesim

#endif  // GESIM_APPS_GESIM_USAGE_ERROR_H_
