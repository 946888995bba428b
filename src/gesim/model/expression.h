// Arithmetic expressions of model numbers: + - * / ^ (right associative, binds tighter than unary
// minus: -2^2 = -4), parentheses, unary minus, the constants pi and deg (pi/180), the functions
// sin cos tan asin acos atan sqrt abs exp log (one argument) and atan2 min max (two), and
// parameter names. Domain errors are not errors here: sqrt(-1) gives NaN, 1/0 gives inf, and the
// coherence check reports the non-finite number where it is used.
#ifndef GESIM_MODEL_EXPRESSION_H_
#define GESIM_MODEL_EXPRESSION_H_

#include <cstddef>
#include <functional>
#include <optional>
#include <string>

namespace gesim::model {

// Limits of the format (docs/model-format.md, "Limits"): an expression from an untrusted file
// costs time linear in its length and stack bounded by the depth, never more. The depth counts
// parentheses, function calls, signs and the exponents of ^ that enclose a number or a name.
inline constexpr int kMaxExpressionDepth = 200;
inline constexpr std::size_t kMaxExpressionLength = 10000;

struct ExpressionResult {
  double value = 0.0;
  std::string error;   // empty on success: "unknown parameter 'L3' at 1", "unexpected ')' at 5"
  bool limit = false;  // the error is a limit of the format (too long or too deeply nested)
  bool ok() const { return error.empty(); }
};

// `lookup` returns a parameter's value, or nullopt when there is no such parameter. Text longer
// than kMaxExpressionLength, or nested deeper than kMaxExpressionDepth, is an error.
ExpressionResult Evaluate(const std::string& text,
                          const std::function<std::optional<double>(const std::string&)>& lookup);

// True for a name expressions can use: [A-Za-z_][A-Za-z0-9_]* (a parameter's name must be one).
bool IsIdentifier(const std::string& s);

// True for the names expressions reserve (pi, deg and the functions): no parameter may use them.
bool IsReservedName(const std::string& name);

}  // namespace gesim::model

#endif  // GESIM_MODEL_EXPRESSION_H_
