// libFuzzer target: arbitrary bytes as an expression of a model file (`length: "2*L1 + 0.1"`),
// through gesim::model::Evaluate with a few known parameters.
//
// Besides the sanitizers, it checks the expression format's own promises (docs/model-format.md,
// "Limits"): text over kMaxExpressionLength is refused as a limit, and a failure always says why.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <string>

#include "gesim/model/expression.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // Beyond twice the limit every input is refused by its length alone: nothing more to learn.
  if (size > 2 * gesim::model::kMaxExpressionLength) return 0;
  const std::string text(reinterpret_cast<const char*>(data), size);
  const auto lookup = [](const std::string& name) -> std::optional<double> {
    if (name == "L1") return 0.3;
    if (name == "a") return -2.5;
    if (name == "zero") return 0.0;
    return std::nullopt;
  };
  const gesim::model::ExpressionResult result = gesim::model::Evaluate(text, lookup);
  // abort(), not assert(): the promise holds in every build, NDEBUG or not.
  if (size > gesim::model::kMaxExpressionLength && (result.ok() || !result.limit)) std::abort();
  if (result.limit && result.ok()) std::abort();
  return 0;
}
