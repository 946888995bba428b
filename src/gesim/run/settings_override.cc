#include "gesim/run/settings_override.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "gesim/core/argument_error.h"
#include "gesim/core/text.h"

namespace gesim::run {

namespace {

// Keeps where the setting was written, so that a diagnostic about it still names the line.
void Set(model::Scalar& scalar, double value) {
  scalar.value = value;
  scalar.text.clear();
}

}  // namespace

const std::vector<std::string>& SettingKeys() {
  static const std::vector<std::string> keys = {"tEnd",
                                                "tIncr",
                                                "absoluteTolerance",
                                                "relativeTolerance",
                                                "residualTolerance",
                                                "maxIterations",
                                                "onFailure",
                                                "trajectory",
                                                "trajectoryEvery",
                                                "trajectoryLevels",
                                                "trajectoryFormat"};
  return keys;
}

bool IsSettingKey(const std::string& key) {
  const auto& keys = SettingKeys();
  return std::find(keys.begin(), keys.end(), key) != keys.end();
}

bool IsNumericSetting(const std::string& key) {
  return IsSettingKey(key) && key != "onFailure" && key != "trajectory" &&
         key != "trajectoryLevels" && key != "trajectoryFormat";
}

void SetNumericSetting(model::Settings& settings, const std::string& key, double value) {
  if (key == "tEnd") {
    Set(settings.t_end, value);
  } else if (key == "tIncr") {
    Set(settings.t_incr, value);
  } else if (key == "absoluteTolerance") {
    Set(settings.absolute_tolerance, value);
  } else if (key == "relativeTolerance") {
    Set(settings.relative_tolerance, value);
  } else if (key == "residualTolerance") {
    Set(settings.residual_tolerance, value);
  } else if (key == "maxIterations") {
    if (!(value >= 1.0) || value != std::floor(value) || value > 1e9) {
      throw ArgumentError("setting maxIterations: must be a whole number of at least 1, not " +
                          std::to_string(value));
    }
    settings.max_iterations = static_cast<int>(value);
  } else if (key == "trajectoryEvery") {
    if (!(value >= 1.0) || value != std::floor(value) || value > 1e9) {
      throw ArgumentError("setting trajectoryEvery: must be a whole number of at least 1, not " +
                          std::to_string(value));
    }
    settings.trajectory_every = static_cast<int>(value);
  } else if (IsSettingKey(key)) {
    throw ArgumentError("setting " + key + ": takes a word, not a number");
  } else {
    throw ArgumentError("'" + key + "' is not a setting");
  }
}

void ApplySetting(model::Settings& settings, const std::string& key, const SettingValue& value) {
  const std::string* word = std::get_if<std::string>(&value);
  if (!IsSettingKey(key)) throw ArgumentError("'" + key + "' is not a setting", "setting-value");
  if (IsNumericSetting(key)) {
    if (word) throw ArgumentError(key + " takes a number, not '" + *word + "'", "setting-value");
    const double number = std::get<double>(value);
    if (!std::isfinite(number)) {
      throw ArgumentError(key + " needs a finite number, not " + std::to_string(number),
                          "setting-value");
    }
    if ((key == "maxIterations" || key == "trajectoryEvery") &&
        !(number >= 1.0 && number == std::floor(number) && number <= 1e9)) {
      throw ArgumentError(key + " must be a whole number of at least 1", "setting-value");
    }
    SetNumericSetting(settings, key, number);
    return;
  }
  if (key == "trajectoryLevels") {
    const auto levels = word ? model::ParseTrajectoryLevels(*word) : std::nullopt;
    if (!levels) {
      throw ArgumentError(key + " must list some of q, v, a once each (such as q,v), not " +
                              (word ? "'" + *word + "'" : "a number"),
                          "setting-value");
    }
    settings.trajectory_levels = *levels;
    return;
  }
  if (key == "trajectoryFormat") {
    if (!word || (*word != "csv" && *word != "hdf5")) {
      throw ArgumentError(
          key + " must be csv or hdf5, not " + (word ? "'" + *word + "'" : "a number"),
          "setting-value");
    }
    settings.trajectory_format = *word;
    return;
  }
  const bool on_failure = key == "onFailure";
  const std::string first = on_failure ? "stop" : "coordinates";
  const std::string second = on_failure ? "continue" : "outputs";
  if (!word || (*word != first && *word != second)) {
    throw ArgumentError(key + " must be " + first + " or " + second + ", not " +
                            (word ? "'" + *word + "'" : "a number"),
                        "setting-value");
  }
  if (on_failure) {
    settings.stop_on_failure = *word == first;
  } else {
    settings.write_coordinates = *word == first;
  }
}

void AddOverride(Overrides& overrides, const std::string& key, const SettingValue& value) {
  if (IsSettingKey(key)) {
    model::Settings probe;
    ApplySetting(probe, key, value);  // a bad value is refused before anything is read
    overrides.settings.emplace_back(key, value);
    return;
  }
  const double* number = std::get_if<double>(&value);
  if (!number || !std::isfinite(*number)) {
    throw ArgumentError(key + " is a parameter: it needs a finite number", "parameter-value");
  }
  overrides.parameters[key] = *number;
}

CheckOptions OverrideCheckOptions(const Overrides& overrides, const std::string& file) {
  CheckOptions options;
  options.parameters = overrides.parameters;
  options.check_parameters = [parameters = overrides.parameters, file](const model::Model& read) {
    std::vector<std::string> known;
    for (const auto& p : read.parameters) known.push_back(p.name);
    for (const auto& [key, value] : parameters) {
      if (std::find(known.begin(), known.end(), key) != known.end()) continue;
      throw ArgumentError("'" + key + "' is neither a setting (" + Join(SettingKeys(), ", ") +
                              ") nor a parameter of " + file +
                              (known.empty() ? " (it has none)" : " (" + Join(known, ", ") + ")"),
                          "unknown-override");
    }
  };
  options.adjust = [settings = overrides.settings](model::Model& m) {
    for (const auto& [key, value] : settings) ApplySetting(m.settings, key, value);
  };
  return options;
}

}  // namespace gesim::run
