#include "model_checker.h"

#include "gesim/model/model_writer.h"
#include "gesim/run/model_check_sequence.h"

namespace gesim::studio {

CheckResult CheckModelText(const std::string& text, const std::string& file) {
  CheckResult out;
  out.checked = file;
  out.diagnostics = run::CheckModelText(text, file).diagnostics;
  return out;
}

CheckResult CheckModel(const model::Model& model) {
  return CheckModelText(model::WriteModelText(model), "the model as it will be saved");
}

}  // namespace gesim::studio
