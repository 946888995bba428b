// The library's error for a value the caller passed that is invalid: an unknown name, a count out
// of range, a configuration this machine cannot run, a choice the caller has to make explicitly.
// The message names the quantity, never an application's syntax; `reason` is a short
// machine-readable token ("foreign-samples", "backend-choice", "unknown-mode"; "" when the
// message says all) by which each application adds its own advice (the CLI its flags, the studio
// its wording). `argument` is the quantity at fault as the library spells it (a generator's
// option "t-end"; "" when the message names none), so that a front end can say it its own way
// (the CLI "--t-end", Python "t_end") without reading the message. The CLI maps it to exit code
// 2, as its own UsageError (apps/gesim/usage_error.h), which no library module throws.
#ifndef GESIM_CORE_ARGUMENT_ERROR_H_
#define GESIM_CORE_ARGUMENT_ERROR_H_

#include <string>
#include <utility>

#include "gesim/core/error.h"

namespace gesim {

class ArgumentError : public Error {
 public:
  explicit ArgumentError(const std::string& message, std::string reason = "",
                         std::string argument = "")
      : Error(message), reason_(std::move(reason)), argument_(std::move(argument)) {}
  const std::string& reason() const { return reason_; }
  const std::string& argument() const { return argument_; }

 private:
  std::string reason_;
  std::string argument_;
};

}  // namespace gesim

#endif  // GESIM_CORE_ARGUMENT_ERROR_H_
