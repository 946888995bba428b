// Where a mechanism's points and vectors are, as numbers a view can draw: the positions the
// model file gives (fixed values and initial guesses), and the point each unit vector is drawn
// at (the joint or body it appears with in the equations).
#ifndef GESIM_MODEL_MECHANISM_POSITIONS_H_
#define GESIM_MODEL_MECHANISM_POSITIONS_H_

#include <array>
#include <vector>

#include "gesim/model/model.h"

namespace gesim::model {

using Vec3 = std::array<double, 3>;

// Every point and vector of a model, in the model's order; a planar model's z is 0. A missing
// coordinate (an incoherent model with fewer entries than its dimension) is 0, so an edit in
// progress still draws.
struct MechanismPositions {
  std::vector<Vec3> points;   // model.points[i]
  std::vector<Vec3> vectors;  // model.vectors[i]
};

// The positions the file gives: a fixed element's value, an unknown one's initial guess.
MechanismPositions InitialPositions(const Model& model);

// For each vector (model.vectors order), the index into model.points of the point it is drawn
// at, or -1 when it appears with no point. Taken from the first element that pairs the vector
// with a point: a linear constraint (its base point, else its target), a revolute, universal,
// cylindrical or prismatic joint (its first point), a dot product or an angle whose other
// operand is a point difference (that difference's first point); a vector seen only with other
// vectors (a frame's u, v, w) takes the point of the first of those that has one.
std::vector<int> VectorAnchors(const Model& model);

}  // namespace gesim::model

#endif  // GESIM_MODEL_MECHANISM_POSITIONS_H_
