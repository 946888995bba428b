#include "gesim/model/expression.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <numbers>
#include <vector>

namespace gesim::model {

namespace {

// Recursive descent over
//   expr    := term (('+' | '-') term)*
//   term    := unary (('*' | '/') unary)*
//   unary   := ('-' | '+')* power             a loop: signs cost no stack
//   power   := primary ('^' unary)?          right associative; -2^2 = -4
//   primary := number | name | name '(' expr (',' expr)* ')' | '(' expr ')'
// Positions in messages are 1-based character offsets into the text.
class Parser {
 public:
  Parser(const std::string& text,
         const std::function<std::optional<double>(const std::string&)>& lookup)
      : text_(text), lookup_(lookup) {}

  ExpressionResult Run() {
    ExpressionResult result;
    if (text_.size() > kMaxExpressionLength) {
      result.error = "the expression has " + std::to_string(text_.size()) +
                     " characters, more than the limit of " + std::to_string(kMaxExpressionLength);
      result.limit = true;
      return result;
    }
    SkipSpace();
    if (pos_ == text_.size()) {
      result.error = "empty expression";
      return result;
    }
    double v = Expr();
    if (error_.empty()) {
      SkipSpace();
      if (pos_ < text_.size()) Fail("unexpected '" + std::string(1, text_[pos_]) + "'");
    }
    result.error = error_;
    result.limit = limit_;
    result.value = error_.empty() ? v : 0.0;
    return result;
  }

 private:
  void SkipSpace() {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
  }

  bool Accept(char c) {
    SkipSpace();
    if (pos_ < text_.size() && text_[pos_] == c) {
      ++pos_;
      return true;
    }
    return false;
  }

  // Records the first error only; parsing then unwinds returning 0.
  double Fail(const std::string& message, size_t at) {
    if (error_.empty()) error_ = message + " at " + std::to_string(at + 1);
    return 0.0;
  }
  double Fail(const std::string& message) { return Fail(message, pos_); }

  // Counts one level of nesting for as long as it lives. Each way into a recursion (a
  // parenthesis, a function's arguments, an exponent) holds one, so the recursion stops at the
  // limit with an error instead of running off the stack.
  class Nesting {
   public:
    explicit Nesting(Parser& parser) : parser_(parser) {
      if (++parser_.depth_ > kMaxExpressionDepth && parser_.error_.empty()) {
        parser_.Fail("nested more than " + std::to_string(kMaxExpressionDepth) + " deep");
        parser_.limit_ = true;
      }
    }
    ~Nesting() { --parser_.depth_; }
    Nesting(const Nesting&) = delete;
    Nesting& operator=(const Nesting&) = delete;
    bool too_deep() const { return parser_.depth_ > kMaxExpressionDepth; }

   private:
    Parser& parser_;
  };

  double Expr() {
    double v = Term();
    while (error_.empty()) {
      if (Accept('+')) {
        v += Term();
      } else if (Accept('-')) {
        v -= Term();
      } else {
        break;
      }
    }
    return v;
  }

  double Term() {
    double v = Unary();
    while (error_.empty()) {
      if (Accept('*')) {
        v *= Unary();
      } else if (Accept('/')) {
        v /= Unary();
      } else {
        break;
      }
    }
    return v;
  }

  // A run of signs is read in a loop, not by recursion: a million of them cost no stack.
  double Unary() {
    bool negative = false;
    for (;;) {
      if (Accept('-')) {
        negative = !negative;
      } else if (!Accept('+')) {
        break;
      }
    }
    const double v = Power();
    return negative ? -v : v;
  }

  double Power() {
    double base = Primary();
    if (error_.empty() && Accept('^')) {
      const Nesting nesting(*this);  // an exponent nests: 1^1^1 is 1^(1^1)
      if (nesting.too_deep()) return 0.0;
      return std::pow(base, Unary());
    }
    return base;
  }

  double Primary() {
    SkipSpace();
    if (pos_ == text_.size()) return Fail("unexpected end of expression");
    const char c = text_[pos_];
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') return Number();
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') return Name();
    if (c == '(') {
      ++pos_;
      const Nesting nesting(*this);
      if (nesting.too_deep()) return 0.0;
      double v = Expr();
      if (error_.empty() && !Accept(')')) {
        if (pos_ == text_.size()) return Fail("missing ')'");
        return Fail("expected ')' but found '" + std::string(1, text_[pos_]) + "'");
      }
      return v;
    }
    return Fail("unexpected '" + std::string(1, c) + "'");
  }

  double Number() {
    const size_t start = pos_;
    auto digits = [&] {
      while (pos_ < text_.size() && std::isdigit(static_cast<unsigned char>(text_[pos_]))) ++pos_;
    };
    digits();
    if (pos_ < text_.size() && text_[pos_] == '.') {
      ++pos_;
      digits();
    }
    if (pos_ < text_.size() && (text_[pos_] == 'e' || text_[pos_] == 'E')) {
      size_t e = pos_ + 1;
      if (e < text_.size() && (text_[e] == '+' || text_[e] == '-')) ++e;
      if (e < text_.size() && std::isdigit(static_cast<unsigned char>(text_[e]))) {
        pos_ = e;
        digits();
      }
    }
    double v = 0.0;
    auto [end, ec] = std::from_chars(text_.data() + start, text_.data() + pos_, v);
    if (ec != std::errc() || end != text_.data() + pos_) {
      return Fail("malformed number '" + text_.substr(start, pos_ - start) + "'", start);
    }
    return v;
  }

  double Name() {
    const size_t start = pos_;
    while (pos_ < text_.size() &&
           (std::isalnum(static_cast<unsigned char>(text_[pos_])) || text_[pos_] == '_')) {
      ++pos_;
    }
    const std::string name = text_.substr(start, pos_ - start);
    SkipSpace();
    if (pos_ < text_.size() && text_[pos_] == '(') {
      ++pos_;
      const Nesting nesting(*this);
      if (nesting.too_deep()) return 0.0;
      std::vector<double> args;
      if (!Accept(')')) {
        do {
          args.push_back(Expr());
          if (!error_.empty()) return 0.0;
        } while (Accept(','));
        if (!Accept(')')) {
          if (pos_ == text_.size()) return Fail("missing ')' after the arguments of " + name);
          return Fail("expected ',' or ')' but found '" + std::string(1, text_[pos_]) + "'");
        }
      }
      return Call(name, args, start);
    }
    if (name == "pi") return std::numbers::pi;
    if (name == "deg") return std::numbers::pi / 180.0;
    if (std::optional<double> v = lookup_ ? lookup_(name) : std::nullopt) return *v;
    return Fail("unknown parameter '" + name + "'", start);
  }

  double Call(const std::string& name, const std::vector<double>& x, size_t at) {
    struct Unary {
      const char* name;
      double (*f)(double);
    };
    static const Unary kUnary[] = {
        {"sin", [](double v) { return std::sin(v); }},
        {"cos", [](double v) { return std::cos(v); }},
        {"tan", [](double v) { return std::tan(v); }},
        {"asin", [](double v) { return std::asin(v); }},
        {"acos", [](double v) { return std::acos(v); }},
        {"atan", [](double v) { return std::atan(v); }},
        {"sqrt", [](double v) { return std::sqrt(v); }},
        {"abs", [](double v) { return std::fabs(v); }},
        {"exp", [](double v) { return std::exp(v); }},
        {"log", [](double v) { return std::log(v); }},
    };
    for (const Unary& u : kUnary) {
      if (name != u.name) continue;
      if (x.size() != 1) {
        return Fail(name + "() takes 1 argument, got " + std::to_string(x.size()), at);
      }
      return u.f(x[0]);
    }
    if (name == "atan2" || name == "min" || name == "max") {
      if (x.size() != 2) {
        return Fail(name + "() takes 2 arguments, got " + std::to_string(x.size()), at);
      }
      if (name == "atan2") return std::atan2(x[0], x[1]);
      return name == "min" ? std::fmin(x[0], x[1]) : std::fmax(x[0], x[1]);
    }
    return Fail("unknown function '" + name + "'", at);
  }

  const std::string& text_;
  const std::function<std::optional<double>(const std::string&)>& lookup_;
  size_t pos_ = 0;
  int depth_ = 0;
  bool limit_ = false;
  std::string error_;
};

}  // namespace

ExpressionResult Evaluate(const std::string& text,
                          const std::function<std::optional<double>(const std::string&)>& lookup) {
  return Parser(text, lookup).Run();
}

bool IsIdentifier(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
  });
}

bool IsReservedName(const std::string& name) {
  static const char* const kReserved[] = {"pi",   "deg",  "sin",   "cos",  "tan",
                                          "asin", "acos", "atan",  "sqrt", "abs",
                                          "exp",  "log",  "atan2", "min",  "max"};
  for (const char* r : kReserved) {
    if (name == r) return true;
  }
  return false;
}

}  // namespace gesim::model
