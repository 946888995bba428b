#include "gesim/core/error.h"

#include <utility>

namespace gesim {

namespace {
std::string Locate(const std::string& file, int line, const std::string& message) {
  if (file.empty()) return message;
  if (line <= 0) return file + ": error: " + message;
  return file + ":" + std::to_string(line) + ": error: " + message;
}
}  // namespace

ModelError::ModelError(std::string file, int line, std::string element, const std::string& message)
    : Error(Locate(file, line, message)),
      file_(std::move(file)),
      line_(line),
      element_(std::move(element)) {}

}  // namespace gesim
