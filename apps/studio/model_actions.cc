#include "model_actions.h"

#include <string>
#include <utility>

#include "document.h"
#include "gesim/core/error.h"
#include "gesim/kinematics/decomposition.h"
#include "gesim/model/group_resolution.h"

namespace gesim::studio {
namespace {

using model::Model;

// A scenario without groups runs the default DAG (T, then SG1..SGn, each after T). The first
// edit of its groups writes that DAG out (sizes 0 and sparsity -1 keep dimT, dimSG and the
// scenario's sparsity), so that adding or removing one group keeps the others.
Model WithWrittenScenarioDag(const Model& m) {
  if (!m.is_synthetic() || !m.groups.empty()) return m;
  model::GroupList dag = model::EffectiveGroups(m);
  Model out = m;
  out.groups = std::move(dag.groups);
  out.connections = std::move(dag.connections);
  for (model::Group& g : out.groups) g.where = {};  // new elements: no place in the file yet
  return out;
}

// `result` of an action on `written` (m with its default DAG written out), or m unchanged
// with the refusal.
ActionResult KeepWhenRefused(const Model& m, ActionResult result) {
  if (!result.ok()) result.model = m;
  return result;
}

}  // namespace

ActionResult AddGroup(const Model& m, const model::Group& g) {
  return KeepWhenRefused(m, model::edit::AddGroup(WithWrittenScenarioDag(m), g));
}

ActionResult AddConnection(const Model& m, const std::string& from, const std::string& to) {
  return KeepWhenRefused(m, model::edit::AddConnection(WithWrittenScenarioDag(m), from, to));
}

ActionResult RemoveElement(const Model& m, const ElementRef& element) {
  const bool group = element.kind == ElementKind::kGroup;
  return KeepWhenRefused(
      m, model::edit::RemoveElement(group ? WithWrittenScenarioDag(m) : m, element));
}

ActionResult Decompose(const Model& m) {
  if (m.is_synthetic()) {
    return ActionResult::Refused(
        m,
        "cannot decompose a synthetic scenario: its groups run generated matrices, "
        "it has no equations");
  }
  kinematics::Decomposition d;
  try {
    d = kinematics::Decompose(m);
  } catch (const Error& e) {
    return ActionResult::Refused(m, std::string("cannot decompose the model: ") + e.what());
  }
  const std::size_t groups = d.groups.size();
  return ActionResult::Done(
      kinematics::WithGroups(m, d),
      "decompose into " + std::to_string(groups) + " group" + (groups == 1 ? "" : "s"));
}

bool ApplyAction(Document* document, const ActionResult& result, QString* error) {
  if (!result.ok()) {
    if (error) *error = QString::fromStdString(result.error);
    return false;
  }
  document->Edit(result.model, QString::fromStdString(result.summary));
  return true;
}

}  // namespace gesim::studio
