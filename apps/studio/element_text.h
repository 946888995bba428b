// An element entered as the model file writes it: one list item of its section, e.g.
// "{name: B1, at: [0.5, 0, 1]}" for a point or "{from: platform, to: leg1}" for a connection
// (docs/model-format.md). The model reader parses it, with the model's dimension and parameters
// known to its expressions, so every kind and option of the format can be entered with the same
// words as in the file; the actions (model_actions.h) then add it.
#ifndef GESIM_APPS_STUDIO_ELEMENT_TEXT_H_
#define GESIM_APPS_STUDIO_ELEMENT_TEXT_H_

#include <string>

#include "gesim/model/model.h"
#include "model_actions.h"

namespace gesim::studio {

// The section of the model file the kind's items live in ("points", "connections").
const char* SectionOf(ElementKind kind);

// An example item of `kind` for a model of `dimension`: the text the Add dialog starts from.
std::string ElementTemplate(ElementKind kind, int dimension);

// Reads `text` as one item of kind's section and adds it to `m` (owned by `group`, "" none, for
// points, vectors, constraints and drivers). Text that does not read is refused with the
// reader's message and hint; an element that reads is added or refused by the action.
ActionResult AddElementText(const model::Model& m, ElementKind kind, const std::string& text,
                            const std::string& group = "");

// Reads `text` as one item of the element's section and puts it in the element's place
// (model::edit::ReplaceElement: its list position and group kept, a new name renamed
// everywhere): one undo step. Refused with the reader's message, or the action's.
ActionResult EditElementText(const model::Model& m, const ElementRef& element,
                             const std::string& text);

}  // namespace gesim::studio

#endif  // GESIM_APPS_STUDIO_ELEMENT_TEXT_H_
