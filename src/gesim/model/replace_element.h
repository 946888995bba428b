// Editing an element in place: the point, vector, constraint, driver or output `element` names
// becomes `replacement`, keeping its place in its list and in its group, with the rules of the
// Add actions (edit.h) for what the replacement may be (its name free, its coordinates the
// model's dimension, the points and vectors it names present, a fixed point in no group). A new
// name renames it first, with every use (RenameElement). One result: one undo step.
#ifndef GESIM_MODEL_REPLACE_ELEMENT_H_
#define GESIM_MODEL_REPLACE_ELEMENT_H_

#include <string>

#include "gesim/model/edit.h"
#include "gesim/model/model.h"

namespace gesim::model::edit {

// `replacement` holds exactly one item of the element's kind (what ReadElementText reads).
// Refused for an element the model lacks, for parameters, groups and connections (remove and
// add them), and for a replacement that is not one item of the kind.
EditResult ReplaceElement(const Model& m, const ElementRef& element, const Model& replacement);

// The element as one item of its section, as the model file writes it ("{name: B1, at: [0.5,
// 0, 1]}"): the text an edit starts from. "" when the model lacks it.
std::string ElementItemText(const Model& m, const ElementRef& element);

}  // namespace gesim::model::edit

#endif  // GESIM_MODEL_REPLACE_ELEMENT_H_
