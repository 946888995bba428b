// The studio's editing actions: adding and removing every element of a model. Each action is a
// pure function of (model, element) -> model, so that tests build and take apart models through
// exactly what the dialogs call; ApplyAction() turns a result into one undoable edit.
//
// What an action refuses (the model comes back unchanged, with the reason in `error`): a name
// already used in its namespace, a reference to an element that does not exist, a point with the
// wrong number of coordinates, a group member that another group owns, a connection that would
// close a cycle.
//
// Removal, the rule (docs/studio.md "Editing actions"): structural references go with the
// element (a removed point or equation leaves its group's member list, a removed group takes its
// connections with it, its members stay in the model in no group); a use in an equation (a
// constraint, driver or output naming a point or vector, an expression naming a parameter) makes
// the removal refuse, naming the elements that use it, so an equation is never silently broken.
#ifndef GESIM_APPS_STUDIO_MODEL_ACTIONS_H_
#define GESIM_APPS_STUDIO_MODEL_ACTIONS_H_

#include <QString>
#include <string>
#include <vector>

#include "gesim/model/model.h"

namespace gesim::studio {

class Document;

enum class ElementKind {
  kParameter,
  kPoint,
  kVector,
  kConstraint,
  kDriver,
  kGroup,
  kConnection,
  kOutput,
};
inline constexpr ElementKind kAllElementKinds[] = {
    ElementKind::kParameter,  ElementKind::kPoint,  ElementKind::kVector,
    ElementKind::kConstraint, ElementKind::kDriver, ElementKind::kGroup,
    ElementKind::kConnection, ElementKind::kOutput};

const char* ToString(ElementKind kind);  // "parameter", "point", ..., "connection"
// The kind named by ToString(); false when `text` names none.
bool ElementKindFromString(const std::string& text, ElementKind* kind);

// An element by kind and name; a connection is named "FROM -> TO" (ConnectionName()).
struct ElementRef {
  ElementKind kind = ElementKind::kPoint;
  std::string name;
};
std::string ConnectionName(const std::string& from, const std::string& to);

// An action's outcome: the model after it, or (error set) the model unchanged.
struct ActionResult {
  model::Model model;
  std::string error;    // why it was refused; "" when done
  std::string summary;  // the undo step's text: "add point B1", "remove group leg3"
  bool ok() const { return error.empty(); }
};

// `group` ("": none) is the group that owns the new unknown or equation; it must exist. A fixed
// point or vector is a constant of the model and belongs to no group.
ActionResult AddParameter(const model::Model& m, const model::Parameter& p);
ActionResult AddPoint(const model::Model& m, const model::Point& p, const std::string& group = "");
ActionResult AddVector(const model::Model& m, const model::Vector& v,
                       const std::string& group = "");
ActionResult AddConstraint(const model::Model& m, const model::Constraint& c,
                           const std::string& group = "");
ActionResult AddDriver(const model::Model& m, const model::Driver& d,
                       const std::string& group = "");
// A mechanism group with its members (which must exist and be in no other group), or a scenario
// group (no members; its size and sparsity). In a scenario without groups, the first edit of
// its groups (adding a group or a connection, removing a group) first writes out the default
// DAG it runs (T, then SG1..SGn after T), so that the other groups stay.
ActionResult AddGroup(const model::Model& m, const model::Group& g);
ActionResult AddConnection(const model::Model& m, const std::string& from, const std::string& to);
ActionResult AddOutput(const model::Model& m, const model::Output& o);

// The model's own fields: name, description, dimension (only while it has no points or vectors:
// their coordinates follow it) and settings.
struct ModelProperties {
  std::string name;
  std::string description;
  int dimension = 3;
  model::Settings settings;
};
ModelProperties PropertiesOf(const model::Model& m);
ActionResult SetProperties(const model::Model& m, const ModelProperties& p);

// The elements whose equations use `element` ("constraint B1_on_platform", "output leg1_length",
// "parameter L2"); empty when nothing does.
std::vector<std::string> UsersOf(const model::Model& m, const ElementRef& element);

// Removes `element` under the rule above.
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
