// How BackendChoice's errors read (ArgumentError, reason "backend-choice"): they begin with
// kBackendChoicePrefix and the syntax errors end with "; " and kBackendChoiceSyntax. An
// application showing them in its own syntax replaces these (the CLI: "--backend: " and
// "write --backend NAME, ...", apps/gesim/cli_messages.h).
#ifndef GESIM_EXEC_BACKEND_CHOICE_TEXT_H_
#define GESIM_EXEC_BACKEND_CHOICE_TEXT_H_

namespace gesim::exec {

inline constexpr const char* kBackendChoicePrefix = "backend choice: ";
inline constexpr const char* kBackendChoiceSyntax =
    "write NAME, terminal=NAME,structural=NAME or GROUP=NAME (the registered backends' names)";

}  // namespace gesim::exec

#endif  // GESIM_EXEC_BACKEND_CHOICE_TEXT_H_
