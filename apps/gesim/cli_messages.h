// The library's invalid-argument messages (ArgumentError) in the command line's words: the
// library names the quantity ("backend choice: ..."), the CLI the option the user typed
// ("--backend: ..."), so that what users read stays as docs/cli.md shows it.
#ifndef GESIM_APPS_GESIM_CLI_MESSAGES_H_
#define GESIM_APPS_GESIM_CLI_MESSAGES_H_

#include <string>

#include "gesim/core/argument_error.h"

namespace gesim::cli {

// e.what() with the CLI's syntax where its reason has one; else e.what() unchanged.
std::string InCliTerms(const ArgumentError& e);

}  // namespace gesim::cli

#endif  // GESIM_APPS_GESIM_CLI_MESSAGES_H_
