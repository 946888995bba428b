// The four execution modes of a run (docs/tuning.md): the one place their names are spelled, for
// the model's config section, `gesim run --mode` and gesim-studio's mode box alike.
#ifndef GESIM_RUN_MODE_H_
#define GESIM_RUN_MODE_H_

#include <optional>
#include <string>
#include <vector>

namespace gesim::run {

enum class Mode { kSimple, kNormal, kTraining, kAutotuning };

// "simple", "normal", "training", "autotuning".
const char* ModeName(Mode mode);

// Every mode, in the order above.
const std::vector<Mode>& AllModes();

// "simple, normal, training, autotuning": for messages listing the choices.
std::string ModeList();

// The mode named `name`; nullopt for any other text (the names are case-sensitive).
std::optional<Mode> FindMode(const std::string& name);

// As FindMode, but an unknown name throws ArgumentError: "unknown mode 'NAME'WHERE; modes: ...".
// `where` says where the name came from (" in the config section of FILE"), or "".
Mode ParseMode(const std::string& name, const std::string& where = "");

}  // namespace gesim::run

#endif  // GESIM_RUN_MODE_H_
