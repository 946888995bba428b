// Editing an element in place: the element `element` names becomes `replacement`, keeping its
// place in its list and in its group, with the rules of the Add actions (edit.h) for what the
// replacement may be (its name free, its coordinates the model's dimension, the points and
// vectors it names present, a fixed point in no group, a group's members in no other group, a
// connection between groups closing no cycle). A new name renames it first, with every use
// (RenameElement: a group's connections follow; a parameter that expressions use keeps its
// name). A parameter's new value or expression reaches every expression that names it. One
// result: one undo step.
#ifndef GESIM_MODEL_REPLACE_ELEMENT_H_
#define GESIM_MODEL_REPLACE_ELEMENT_H_

#include <string>

#include "gesim/model/edit.h"
#include "gesim/model/model.h"

namespace gesim::model::edit {

// `replacement` holds exactly one item of the element's kind (what ReadElementText reads).
// Refused for an element the model lacks and for a replacement that is not one item of the
// kind. A connection is named "FROM -> TO" (ConnectionName); its replacement's ends may differ.
EditResult ReplaceElement(const Model& m, const ElementRef& element, const Model& replacement);

// The element as one item of its section, as the model file writes it ("{name: B1, at: [0.5,
// 0, 1]}"): the text an edit starts from. "" when the model lacks it.
std::string ElementItemText(const Model& m, const ElementRef& element);

}  // namespace gesim::model::edit

#endif  // GESIM_MODEL_REPLACE_ELEMENT_H_
