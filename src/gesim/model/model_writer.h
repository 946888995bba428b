// Saves a Model as YAML (format v1). Loading what was saved gives the same model (SameModel).
#ifndef GESIM_MODEL_MODEL_WRITER_H_
#define GESIM_MODEL_MODEL_WRITER_H_

#include <string>

#include "gesim/model/model.h"

namespace gesim::model {

std::string WriteModelText(const Model& model);

// Writes to a temporary file beside `path` and renames it, so a failed save leaves the old file.
// Throws InputError when the file cannot be written.
void SaveModel(const Model& model, const std::string& path);

}  // namespace gesim::model

#endif  // GESIM_MODEL_MODEL_WRITER_H_
