#include "cli_messages.h"

#include <gtest/gtest.h>

#include <string>

#include "gesim/core/argument_error.h"
#include "gesim/exec/backend_choice.h"

namespace gesim::cli {
namespace {

std::string CliTextOf(const std::string& backend_text) {
  try {
    exec::BackendChoice::Parse({backend_text});
  } catch (const ArgumentError& e) {
    EXPECT_EQ(e.reason(), "backend-choice");
    // The library's own text names the choice, never the option.
    EXPECT_EQ(std::string(e.what()).find("--backend"), std::string::npos) << e.what();
    return InCliTerms(e);
  }
  ADD_FAILURE() << "'" << backend_text << "' parsed";
  return "";
}

TEST(CliMessagesTest, BackendChoiceErrorsReadAsTheOptionWithItsSyntax) {
  EXPECT_EQ(CliTextOf("terminal=dense-small,,structural=dense-small"),
            "--backend: empty entry in 'terminal=dense-small,,structural=dense-small'; write "
            "--backend NAME, --backend terminal=NAME,structural=NAME or --backend GROUP=NAME "
            "(see 'gesim backends' for the names)");
  const std::string unknown = CliTextOf("no-such-backend");
  EXPECT_EQ(unknown.rfind("--backend: ", 0), 0u) << unknown;
  EXPECT_NE(unknown.find("no-such-backend"), std::string::npos) << unknown;
}

TEST(CliMessagesTest, OtherReasonsKeepTheLibrarysText) {
  EXPECT_EQ(InCliTerms(ArgumentError("unknown mode 'x'", "unknown-mode")), "unknown mode 'x'");
  EXPECT_EQ(InCliTerms(ArgumentError("backend choice: odd", "")), "backend choice: odd");
}

}  // namespace
}  // namespace gesim::cli
