// Arithmetic expressions of model numbers: + - * / ^, parentheses, unary minus, the constants
// pi and deg (pi/180), the functions sin cos tan asin acos atan atan2 sqrt abs exp log min max,
// and parameter names.
#ifndef GESIM_MODEL_EXPRESSION_H_
#define GESIM_MODEL_EXPRESSION_H_

#include <functional>
#include <optional>
#include <string>

namespace gesim::model {

struct ExpressionResult {
  double value = 0.0;
  std::string error;  // empty on success: "unknown parameter 'L3'", "unexpected ')' at 5"
  bool ok() const { return error.empty(); }
};

// `lookup` returns a parameter's value, or nullopt when there is no such parameter.
ExpressionResult Evaluate(const std::string& text,
                          const std::function<std::optional<double>(const std::string&)>& lookup);

}  // namespace gesim::model

#endif  // GESIM_MODEL_EXPRESSION_H_
