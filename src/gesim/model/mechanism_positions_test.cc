#include "gesim/model/mechanism_positions.h"

#include <gtest/gtest.h>

#include "gesim/model/model_reader.h"

namespace gesim::model {
namespace {

Model Read(const std::string& text) {
  ReadResult r = ReadModelText(text, "test.yaml");
  EXPECT_TRUE(r.ok());
  return r.model;
}

TEST(MechanismPositionsTest, PlanarPositionsAreTheFileValuesWithZeroZ) {
  const Model m = Read(R"(gesim: 1
name: crank
dimension: 2
parameters:
  - {name: L, value: 0.25}
points:
  - {name: A, fixed: [0, 0]}
  - {name: B, at: [L, 2*L]}
vectors:
  - {name: ex, fixed: [1, 0]}
constraints:
  - {name: crank_length, kind: distance, points: [A, B], length: L}
)");
  const MechanismPositions p = InitialPositions(m);
  ASSERT_EQ(p.points.size(), 2u);
  EXPECT_EQ(p.points[0], (Vec3{0, 0, 0}));
  EXPECT_EQ(p.points[1], (Vec3{0.25, 0.5, 0}));  // expressions evaluated
  ASSERT_EQ(p.vectors.size(), 1u);
  EXPECT_EQ(p.vectors[0], (Vec3{1, 0, 0}));
}

TEST(MechanismPositionsTest, ATooShortCoordinateListDrawsAsZero) {
  Model m;
  m.dimension = 3;
  m.points.push_back({"B", {1.0, 2.0}, false, {}});
  EXPECT_EQ(InitialPositions(m).points[0], (Vec3{1, 2, 0}));
}

TEST(MechanismPositionsTest, VectorsAreDrawnAtThePointTheyAppearWith) {
  // A body frame u, v, w at P (u, v through the linear constraint, w only through dot
  // products with u and v), a joint axis c at B through a revolute, n through a dot product
  // with a point difference [A, B], and a lone vector e with no point.
  const Model m = Read(R"(gesim: 1
name: frames
dimension: 3
points:
  - {name: A, fixed: [0, 0, 0]}
  - {name: P, at: [0, 0, 1]}
  - {name: B, at: [1, 0, 1]}
  - {name: Q, at: [1, 0, 1]}
vectors:
  - {name: u, at: [1, 0, 0]}
  - {name: v, at: [0, 1, 0]}
  - {name: w, at: [0, 0, 1]}
  - {name: c, at: [0, 0, 1]}
  - {name: d, at: [0, 0, 1]}
  - {name: n, at: [0, 1, 0]}
  - {name: e, fixed: [1, 0, 0]}
constraints:
  - {name: B_on_body, kind: linear, target: B, base: P, terms: [[1, u], [0, v]]}
  - {name: u_w, kind: dot, a: u, b: w, value: 0}
  - {name: hinge, kind: revolute, points: [B, Q], vectors: [c, d]}
  - {name: axis_n, kind: dot, a: [A, B], b: n, value: 0}
  - {name: e_unit, kind: unit, vector: e}
)");
  const std::vector<int> anchors = VectorAnchors(m);
  ASSERT_EQ(anchors.size(), 7u);
  EXPECT_EQ(anchors[0], 1);   // u at P (the linear constraint's base)
  EXPECT_EQ(anchors[1], 1);   // v at P
  EXPECT_EQ(anchors[2], 1);   // w shares u's point through u . w
  EXPECT_EQ(anchors[3], 2);   // c at the revolute's first point B
  EXPECT_EQ(anchors[4], 2);   // d too
  EXPECT_EQ(anchors[5], 0);   // n at A, the difference's first point
  EXPECT_EQ(anchors[6], -1);  // e appears with no point
}

}  // namespace
}  // namespace gesim::model
