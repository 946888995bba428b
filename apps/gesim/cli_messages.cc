#include "cli_messages.h"

#include "gesim/core/argument_error.h"
#include "gesim/exec/backend_choice.h"
#include "gesim/exec/backend_choice_text.h"

namespace gesim::cli {

namespace {

bool StartsWith(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

std::string InCliTerms(const ArgumentError& e) {
  std::string text = e.what();
  if (e.reason() == "backend-choice") {
    const std::string prefix = exec::kBackendChoicePrefix;
    if (StartsWith(text, prefix)) text = "--backend: " + text.substr(prefix.size());
    const std::string syntax = exec::kBackendChoiceSyntax;
    if (EndsWith(text, syntax)) {
      text = text.substr(0, text.size() - syntax.size()) +
             "write --backend NAME, --backend terminal=NAME,structural=NAME or --backend "
             "GROUP=NAME (see 'gesim backends' for the names)";
    }
  }
  return text;
}

}  // namespace gesim::cli
