// What the mechanism view draws, taken from the model once per edit: its points (fixed or
// unknown), unit vectors as arrows at the point they appear with (model::VectorAnchors), and
// its constraints as what they are (a distance: a link; a linear constraint: an attachment of
// its target to its base; a dot product with a point difference: that difference as an axis;
// spherical, revolute, universal: a joint marker; cylindrical, prismatic: a joint marker with
// its axis), each with the index of the group that owns it (model::ResolveGroups). Positions
// are kept apart (model::MechanismPositions), so that a frame of an animation only moves them.
#ifndef GESIM_APPS_STUDIO_MECHANISM_SCENE_H_
#define GESIM_APPS_STUDIO_MECHANISM_SCENE_H_

#include <string>
#include <vector>

#include "gesim/model/mechanism_positions.h"
#include "gesim/model/model.h"

namespace gesim::studio {

struct MechanismScene {
  struct PointItem {
    std::string name;
    bool fixed = false;
    int group = -1;  // -1: no group (a fixed point)
  };
  struct ArrowItem {  // a unit vector
    std::string name;
    int vector = 0;   // index into the positions' vectors
    int anchor = -1;  // index into the points; -1: drawn at the origin
    int group = -1;
  };
  struct SegmentItem {
    enum class Style { kLink, kAttachment, kAxis };
    std::string name;  // the constraint's
    Style style = Style::kLink;
    int from = 0;  // point indices
    int to = 0;
    int group = -1;
  };
  struct JointItem {
    std::string name;
    int point = 0;
    int axis = -1;  // a vector index: cylindrical and prismatic draw their axis
    bool slides = false;
    int group = -1;
  };

  int dimension = 3;
  std::vector<std::string> groups;  // names, by the index the items use
  std::vector<PointItem> points;    // model.points order (the positions' order)
  std::vector<ArrowItem> arrows;
  std::vector<SegmentItem> segments;
  std::vector<JointItem> joints;

  bool empty() const { return points.empty() && arrows.empty(); }
};

// The scene of a mechanism; a synthetic scenario has none (an empty scene).
MechanismScene BuildScene(const model::Model& model);

// The box holding every point (and the origin when there is none); a planar one has z 0.
void Bounds(const model::MechanismPositions& positions, model::Vec3* lo, model::Vec3* hi);

}  // namespace gesim::studio

#endif  // GESIM_APPS_STUDIO_MECHANISM_SCENE_H_
