// Editing a model element by element: adding, removing and changing the model's own fields.
// Each action is a pure function of (model, element) -> model, so the studio's dialogs and the
// tests build and take models apart through the same rules; the studio's undo stack only
// records the results (apps/studio/model_actions.h).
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
#ifndef GESIM_MODEL_EDIT_H_
#define GESIM_MODEL_EDIT_H_

#include <string>
#include <vector>

#include "gesim/model/model.h"

namespace gesim::model {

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

// What a reference of an equation or output must name.
enum class Want { kPoint, kVector, kPointOrVector };

// One point or vector an element names, with the key it is written under ("points", "a",
// "target"...). A name missing from the file is an empty `name`.
struct Reference {
  std::string name;
  Want want = Want::kPoint;
  std::string role;
};

// An action's outcome: the model after it, or (error set) the model unchanged.
struct EditResult {
  Model model;
  std::string error;    // why it was refused; "" when done
  std::string summary;  // a one-line description: "add point B1", "remove group leg3"
  bool ok() const { return error.empty(); }

  static EditResult Refused(const Model& unchanged, std::string why);
  static EditResult Done(Model edited, std::string summary);
};

// The model's own fields: name, description, dimension (only while it has no points or vectors:
// their coordinates follow it) and settings.
struct ModelProperties {
  std::string name;
  std::string description;
  int dimension = 3;
  Settings settings;
};

// The actions live in a namespace of their own (the types above do not): the studio wraps some
// of them under the same names, and argument-dependent lookup on its arguments (model::Model,
// model::ElementRef) must not find both.
namespace edit {

// Every point and vector the element mentions, in the order of its keys: what the structural
// check (model_check.h) requires to exist and what a removal refuses to break.
std::vector<Reference> References(const Constraint& c);
std::vector<Reference> References(const Driver& d);
std::vector<Reference> References(const Output& o);
// The references of the constraint, driver or output `element` names; empty for other kinds
// and for a name the model does not have.
std::vector<Reference> References(const Model& m, const ElementRef& element);

// `group` ("": none) is the group that owns the new unknown or equation; it must exist. A fixed
// point or vector is a constant of the model and belongs to no group.
EditResult AddParameter(const Model& m, const Parameter& p);
EditResult AddPoint(const Model& m, const Point& p, const std::string& group = "");
EditResult AddVector(const Model& m, const Vector& v, const std::string& group = "");
EditResult AddConstraint(const Model& m, const Constraint& c, const std::string& group = "");
EditResult AddDriver(const Model& m, const Driver& d, const std::string& group = "");
// A mechanism group with its members (which must exist and be in no other group), or a scenario
// group (no members; its size and sparsity).
EditResult AddGroup(const Model& m, const Group& g);
EditResult AddConnection(const Model& m, const std::string& from, const std::string& to);
EditResult AddOutput(const Model& m, const Output& o);

ModelProperties PropertiesOf(const Model& m);
EditResult SetProperties(const Model& m, const ModelProperties& p);

// The elements whose equations use `element` ("constraint B1_on_platform", "output leg1_length";
// a parameter's users by the name the reader reports them under: "coupler"); empty when nothing
// does.
std::vector<std::string> UsersOf(const Model& m, const ElementRef& element);

// Removes `element` under the rule above.
EditResult RemoveElement(const Model& m, const ElementRef& element);

// Renames `element` to `new_name` with every reference to it: a point's or vector's uses in
// constraints, drivers and outputs and its place in a group, an equation's place in its group, a
// group's connections. The new name must be free in the element's namespace (a parameter's must
// be an identifier, as for AddParameter). Refused for a parameter that expressions use (they
// keep their text: change them first) and for a connection (it has no name of its own).
EditResult RenameElement(const Model& m, const ElementRef& element, const std::string& new_name);

}  // namespace edit
}  // namespace gesim::model

#endif  // GESIM_MODEL_EDIT_H_
