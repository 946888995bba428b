#include "gesim/exec/configuration.h"

#include <cerrno>
#include <climits>
#include <cstdlib>
#include <string>
#include <vector>

#include "gesim/core/argument_error.h"
#include "gesim/core/error.h"

namespace gesim::exec {

namespace {

constexpr const char* kKeySyntax =
    "; a configuration key reads \"E=2 I=1 backend=dense-small gpus=0\", optionally followed by "
    "\"interface=host-solve\"";

// A whole decimal integer >= `min`, or an ArgumentError naming `what` in `key`.
int ParseCount(const std::string& what, const std::string& value, int min, const std::string& key) {
  errno = 0;
  char* end = nullptr;
  const long v = std::strtol(value.c_str(), &end, 10);
  if (value.empty() || *end != '\0' || errno == ERANGE || v < min || v > INT_MAX) {
    throw ArgumentError("configuration '" + key + "': " + what + " must be a whole number >= " +
                        std::to_string(min) + ", not '" + value + "'" + kKeySyntax);
  }
  return static_cast<int>(v);
}

// The backend text without blanks: "structural=sparse-klu, dense-small" and
// "structural=sparse-klu,dense-small" are one configuration.
std::string Compact(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c != ' ' && c != '\t') out += c;
  }
  return out;
}

}  // namespace

const char* ToString(GpuInterface interface) {
  switch (interface) {
    case GpuInterface::kDevice:
      return "device";
    case GpuInterface::kHostSolve:
      return "host-solve";
  }
  return "device";
}

bool ParseGpuInterface(const std::string& text, GpuInterface* interface) {
  if (text == "device") {
    *interface = GpuInterface::kDevice;
  } else if (text == "host-solve") {
    *interface = GpuInterface::kHostSolve;
  } else {
    return false;
  }
  return true;
}

std::string Configuration::Key() const {
  std::string key = "E=" + std::to_string(explicit_threads) +
                    " I=" + std::to_string(implicit_threads) + " backend=" + Compact(backend) +
                    " gpus=" + std::to_string(gpus);
  if (gpus > 0 && gpu_interface != GpuInterface::kDevice) {
    key += std::string(" interface=") + exec::ToString(gpu_interface);
  }
  return key;
}

std::string Configuration::Label() const {
  std::string label = "E=" + std::to_string(explicit_threads) +
                      " I=" + std::to_string(implicit_threads) + " " + backend;
  if (gpus > 0) {
    label += " gpus=" + std::to_string(gpus);
    if (gpu_interface != GpuInterface::kDevice) label += std::string(" ") + ToString(gpu_interface);
  }
  return label;
}

Configuration Configuration::FromKey(const std::string& key) {
  Configuration c;
  bool seen_e = false, seen_i = false, seen_backend = false, seen_gpus = false,
       seen_interface = false;
  std::size_t start = 0;
  while (start < key.size()) {
    const std::size_t space = key.find(' ', start);
    const std::size_t end = space == std::string::npos ? key.size() : space;
    std::string token = key.substr(start, end - start);
    start = end + 1;
    if (token.empty()) continue;
    // Tolerates the "gpus=1, interface=host-solve" spelling too.
    if (token.back() == ',') token.pop_back();
    const std::size_t eq = token.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw ArgumentError("configuration '" + key + "': '" + token + "' is not KEY=VALUE" +
                          kKeySyntax);
    }
    const std::string name = token.substr(0, eq), value = token.substr(eq + 1);
    auto once = [&](bool& seen) {
      if (seen) throw ArgumentError("configuration '" + key + "': " + name + " is given twice");
      seen = true;
    };
    if (name == "E") {
      once(seen_e);
      c.explicit_threads = ParseCount("E (explicit threads)", value, 1, key);
    } else if (name == "I") {
      once(seen_i);
      c.implicit_threads = ParseCount("I (implicit threads)", value, 1, key);
    } else if (name == "backend") {
      once(seen_backend);
      if (value.empty()) {
        throw ArgumentError("configuration '" + key + "': the backend is empty" + kKeySyntax);
      }
      c.backend = value;
    } else if (name == "gpus") {
      once(seen_gpus);
      c.gpus = ParseCount("gpus", value, 0, key);
    } else if (name == "interface") {
      once(seen_interface);
      if (!ParseGpuInterface(value, &c.gpu_interface)) {
        throw ArgumentError("configuration '" + key +
                            "': interface must be device or host-solve, " + "not '" + value + "'");
      }
    } else {
      throw ArgumentError("configuration '" + key + "': unknown key '" + name + "'" + kKeySyntax);
    }
  }
  if (!seen_e || !seen_i || !seen_backend || !seen_gpus) {
    throw ArgumentError("configuration '" + key + "': E, I, backend and gpus are all needed" +
                        kKeySyntax);
  }
  return c;
}

}  // namespace gesim::exec
