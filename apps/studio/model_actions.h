// The studio's editing actions: the model's own (model/edit.h: adding, removing and changing
// elements, pure functions of (model, element) -> model), plus what only the studio does: the
// first edit of a scenario's groups writes out the default DAG it runs, the decomposition
// (kinematics), and ApplyAction(), which turns a result into one undoable edit.
#ifndef GESIM_APPS_STUDIO_MODEL_ACTIONS_H_
#define GESIM_APPS_STUDIO_MODEL_ACTIONS_H_

#include <QString>
#include <string>
#include <vector>

#include "gesim/model/edit.h"
#include "gesim/model/model.h"

namespace gesim::studio {

class Document;

using ActionResult = model::EditResult;
using model::ConnectionName;
using model::ElementKind;
using model::ElementKindFromString;
using model::ElementRef;
using model::kAllElementKinds;
using model::ModelProperties;
using model::ToString;
using model::edit::AddConstraint;
using model::edit::AddDriver;
using model::edit::AddOutput;
using model::edit::AddParameter;
using model::edit::AddPoint;
using model::edit::AddVector;
using model::edit::PropertiesOf;
using model::edit::SetProperties;
using model::edit::UsersOf;

// model/edit.h's actions on the groups, except that in a scenario without groups, the first edit
// of its groups (adding a group or a connection, removing a group) first writes out the default
// DAG it runs (T, then SG1..SGn after T), so that the other groups stay.
ActionResult AddGroup(const model::Model& m, const model::Group& g);
ActionResult AddConnection(const model::Model& m, const std::string& from, const std::string& to);
ActionResult RemoveElement(const model::Model& m, const ElementRef& element);

// The mechanism's automatic decomposition (docs/kinematics.md) written as its groups and
// connections, replacing the groups it had: what `gesim decompose` writes. Refused for a
// synthetic scenario, and for a model that cannot be compiled or is structurally singular
// (the error names the elements).
ActionResult Decompose(const model::Model& m);

// Pushes a successful result onto the document's undo stack (one step); false, with `error`
// set to the refusal, when it was refused.
bool ApplyAction(Document* document, const ActionResult& result, QString* error = nullptr);

}  // namespace gesim::studio

#endif  // GESIM_APPS_STUDIO_MODEL_ACTIONS_H_
