#include "element_text.h"

#include "gesim/model/model_reader.h"
#include "gesim/model/replace_element.h"

namespace gesim::studio {

const char* SectionOf(ElementKind kind) {
  switch (kind) {
    case ElementKind::kParameter:
      return "parameters";
    case ElementKind::kPoint:
      return "points";
    case ElementKind::kVector:
      return "vectors";
    case ElementKind::kConstraint:
      return "constraints";
    case ElementKind::kDriver:
      return "drivers";
    case ElementKind::kGroup:
      return "groups";
    case ElementKind::kConnection:
      return "connections";
    case ElementKind::kOutput:
      return "outputs";
  }
  return "?";
}

std::string ElementTemplate(ElementKind kind, int dimension) {
  const bool planar = dimension == 2;
  switch (kind) {
    case ElementKind::kParameter:
      return "{name: L1, value: 0.5}";
    case ElementKind::kPoint:
      return planar ? "{name: B, at: [0, 1]}" : "{name: B, at: [0, 0, 1]}";
    case ElementKind::kVector:
      return planar ? "{name: u, at: [1, 0]}" : "{name: u, at: [1, 0, 0]}";
    case ElementKind::kConstraint:
      return "{name: AB, kind: distance, points: [A, B], length: 1}";
    case ElementKind::kDriver:
      return "{name: Bx, kind: coordinate, point: B, axis: x, law: {type: linear, value: 0, "
             "rate: 1}}";
    case ElementKind::kGroup:
      return "{name: g1, unknowns: [], equations: []}";
    case ElementKind::kConnection:
      return "{from: g1, to: g2}";
    case ElementKind::kOutput:
      return "{name: AB_length, kind: distance, points: [A, B]}";
  }
  return "{}";
}

ActionResult AddElementText(const model::Model& m, ElementKind kind, const std::string& text,
                            const std::string& group) {
  // The reader's rules and messages for one item of the section, with the model's dimension and
  // parameters known to its expressions.
  const model::ReadResult read = model::ReadElementText(m, SectionOf(kind), text);
  ActionResult refused;
  refused.model = m;
  for (const Diagnostic& d : read.diagnostics) {
    if (d.severity != Diagnostic::Severity::kError) continue;
    refused.error = std::string(ToString(kind)) + ": " + d.message +
                    (d.hint.empty() ? std::string() : "; " + d.hint);
    return refused;
  }
  const model::Model& r = read.model;
  auto one = [&](size_t n) {
    if (n == 1) return true;
    refused.error = std::string(ToString(kind)) + ": write exactly one item, as " +
                    ElementTemplate(kind, m.dimension);
    return false;
  };
  switch (kind) {
    case ElementKind::kParameter:
      return one(r.parameters.size()) ? AddParameter(m, r.parameters[0]) : refused;
    case ElementKind::kPoint:
      return one(r.points.size()) ? AddPoint(m, r.points[0], group) : refused;
    case ElementKind::kVector:
      return one(r.vectors.size()) ? AddVector(m, r.vectors[0], group) : refused;
    case ElementKind::kConstraint:
      return one(r.constraints.size()) ? AddConstraint(m, r.constraints[0], group) : refused;
    case ElementKind::kDriver:
      return one(r.drivers.size()) ? AddDriver(m, r.drivers[0], group) : refused;
    case ElementKind::kGroup:
      return one(r.groups.size()) ? AddGroup(m, r.groups[0]) : refused;
    case ElementKind::kConnection:
      return one(r.connections.size())
                 ? AddConnection(m, r.connections[0].from, r.connections[0].to)
                 : refused;
    case ElementKind::kOutput:
      return one(r.outputs.size()) ? AddOutput(m, r.outputs[0]) : refused;
  }
  return refused;
}

ActionResult EditElementText(const model::Model& m, const ElementRef& element,
                             const std::string& text) {
  const model::ReadResult read = model::ReadElementText(m, SectionOf(element.kind), text);
  for (const Diagnostic& d : read.diagnostics) {
    if (d.severity != Diagnostic::Severity::kError) continue;
    return ActionResult::Refused(m, std::string(ToString(element.kind)) + ": " + d.message +
                                        (d.hint.empty() ? std::string() : "; " + d.hint));
  }
  return model::edit::ReplaceElement(m, element, read.model);
}

}  // namespace gesim::studio
