#include "gesim/run/mode.h"

#include "gesim/core/argument_error.h"
#include "gesim/core/error.h"

namespace gesim::run {

const char* ModeName(Mode mode) {
  switch (mode) {
    case Mode::kSimple:
      return "simple";
    case Mode::kNormal:
      return "normal";
    case Mode::kTraining:
      return "training";
    case Mode::kAutotuning:
      return "autotuning";
  }
  return "simple";
}

const std::vector<Mode>& AllModes() {
  static const std::vector<Mode> modes = {Mode::kSimple, Mode::kNormal, Mode::kTraining,
                                          Mode::kAutotuning};
  return modes;
}

std::string ModeList() {
  std::string list;
  for (Mode m : AllModes()) list += (list.empty() ? "" : ", ") + std::string(ModeName(m));
  return list;
}

std::optional<Mode> FindMode(const std::string& name) {
  for (Mode m : AllModes()) {
    if (name == ModeName(m)) return m;
  }
  return std::nullopt;
}

Mode ParseMode(const std::string& name, const std::string& where) {
  if (const std::optional<Mode> mode = FindMode(name)) return *mode;
  throw ArgumentError("unknown mode '" + name + "'" + where + "; modes: " + ModeList(),
                      "unknown-mode");
}

}  // namespace gesim::run
