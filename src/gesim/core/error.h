// Typed errors of gesim. Every failure names what it is about (file, line, element, group,
// time, quantity) so the applications can show it without guessing.
#ifndef GESIM_CORE_ERROR_H_
#define GESIM_CORE_ERROR_H_

#include <stdexcept>
#include <string>

namespace gesim {

// Base of every gesim error.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Bad input: a file that cannot be read or parsed, The applications map it to exit code 1 (I/O)
// unless it is a ModelError. An invalid value the caller passed is an ArgumentError
// (core/argument_error.h).
class InputError : public Error {
 public:
  using Error::Error;
};

// An incoherent model (exit code 3). `file` and `line` locate the element at fault; line 0 means
// the model was not read from a file.
class ModelError : public Error {
 public:
  ModelError(std::string file, int line, std::string element, const std::string& message);
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& element() const { return element_; }

 private:
  std::string file_;
  int line_;
  std::string element_;
};

// Numerical trouble while solving (exit code 1): singular Jacobian, no convergence, branch flip.
class NumericalError : public Error {
 public:
  using Error::Error;
};

}  // namespace gesim

#endif  // GESIM_CORE_ERROR_H_
