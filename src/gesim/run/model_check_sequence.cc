#include "gesim/run/model_check_sequence.h"

#include <exception>
#include <new>
#include <utility>

#include "gesim/kinematics/model_check_numeric.h"
#include "gesim/model/model_check.h"

namespace gesim::run {

CheckedModel CheckModelText(const std::string& text, const std::string& file,
                            const CheckOptions& options) {
  CheckedModel out;
  model::ReadResult read = model::ReadModelText(text, file);
  if (read.ok() && !options.parameters.empty()) {
    if (options.check_parameters) options.check_parameters(read.model);
    read = model::ReadModelText(text, file, options.parameters);
  }
  out.model = std::move(read.model);
  out.diagnostics = std::move(read.diagnostics);  // warnings only when it read cleanly
  if (HasErrors(out.diagnostics)) return out;
  if (options.adjust) options.adjust(out.model);
  Diagnostics structure = model::CheckStructure(out.model);
  const bool clean = !HasErrors(structure);
  out.diagnostics.insert(out.diagnostics.end(), structure.begin(), structure.end());
  if (clean && options.numeric_check && !out.model.is_synthetic()) {
    try {
      Diagnostics numerics = kinematics::CheckNumerics(out.model);
      out.diagnostics.insert(out.diagnostics.end(), numerics.begin(), numerics.end());
    } catch (const std::bad_alloc&) {
      throw;  // the applications say "out of memory" with their advice
    } catch (const std::exception& e) {
      // The numeric check reports through diagnostics; anything it throws is still a finding.
      Diagnostic d;
      d.message = std::string("the numerical check failed: ") + e.what();
      out.diagnostics.push_back(d);
    }
  }
  return out;
}

CheckedModel CheckModelFile(const std::string& path, const CheckOptions& options) {
  // Read once: a second open could find another file, or block (issue 16).
  return CheckModelText(model::ReadModelFileText(path), path, options);
}

}  // namespace gesim::run
