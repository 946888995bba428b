// The structural check of the sections beside the mechanism: a synthetic model's scenario and
// groups, and the scripts and config sections every model may have. CheckStructure
// (model_check.h) calls them; each adds its findings to `report`.
#ifndef GESIM_MODEL_MODEL_CHECK_RUN_SECTIONS_H_
#define GESIM_MODEL_MODEL_CHECK_RUN_SECTIONS_H_

#include "gesim/model/model.h"
#include "gesim/model/structure_report.h"

namespace gesim::model {

// The largest dimension of a synthetic group's matrices.
inline constexpr int kMaxSyntheticDimension = 20000;

void CheckScenario(const Model& m, StructureReport& report);  // m has a scenario
void CheckNoMechanism(const Model& m, StructureReport& report);
void CheckSyntheticGroups(const Model& m, StructureReport& report);
void CheckScripts(const Model& m, StructureReport& report);
void CheckConfig(const Model& m, StructureReport& report);

}  // namespace gesim::model

#endif  // GESIM_MODEL_MODEL_CHECK_RUN_SECTIONS_H_
