// The structural check of a mechanism's elements (model_check_mechanism.cc), on edits of
// the clean fixtures whose lines the expected diagnostics name.
#include <gtest/gtest.h>

#include <string>

#include "gesim/model/model_check.h"
#include "gesim/model/model_testing.h"

namespace gesim::model {
namespace {

using fixture::Check;
using fixture::Dump;
using fixture::Edit;
using fixture::Has;
using fixture::kFourBar;
using fixture::kFrame;

TEST(ModelCheckTest, UnknownPoint) {
  auto d = Check(Edit(kFourBar, "points: [B, C], length: L2", "points: [B, X], length: L2"));
  EXPECT_TRUE(Has(d, 18, "coupler", "unknown point 'X'"));
}

TEST(ModelCheckTest, UnknownVector) {
  auto d = Check(Edit(kFrame, "vector: w}", "vector: q}"));
  EXPECT_TRUE(Has(d, 16, "ww", "unknown vector 'q'"));
}

TEST(ModelCheckTest, UnknownOperandPoint) {
  auto d = Check(Edit(kFourBar, "b: [A, B]", "b: [A, Z]"));
  EXPECT_TRUE(Has(d, 21, "phi", "unknown point 'Z'"));
}

TEST(ModelCheckTest, VectorWherePointIsNeeded) {
  auto d = Check(Edit(kFourBar, "points: [A, B], length: L1", "points: [A, ex], length: L1"));
  EXPECT_TRUE(Has(d, 17, "crank", "'ex' is a vector"));
}

TEST(ModelCheckTest, PointWhereVectorIsNeeded) {
  auto d = Check(Edit(kFourBar, "a: ex, b: [A, B]", "a: A, b: [A, B]"));
  EXPECT_TRUE(Has(d, 21, "phi", "'A' is a point"));
}

TEST(ModelCheckTest, UnknownReferenceInAnOutput) {
  auto d = Check(Edit(kFourBar, "point: C, axis: x", "point: K, axis: x"));
  EXPECT_TRUE(Has(d, 28, "Cx", "unknown point or vector 'K'"));
}

TEST(ModelCheckTest, DuplicateNameAcrossPointsAndVectors) {
  auto d = Check(Edit(kFourBar, "{name: ex, fixed", "{name: A, fixed"));
  EXPECT_TRUE(Has(d, 15, "A", "already defined at line 10"));
}

TEST(ModelCheckTest, DuplicateNameAcrossConstraintsAndDrivers) {
  auto d = Check(Edit(kFourBar, "{name: phi, kind: angle", "{name: crank, kind: angle"));
  EXPECT_TRUE(Has(d, 21, "crank", "already defined at line 17"));
}

TEST(ModelCheckTest, DistanceLengthMustBePositive) {
  auto d = Check(Edit(kFourBar, "length: L2", "length: \"L1 - 1\""));
  EXPECT_TRUE(Has(d, 18, "coupler", "length must be positive"));
}

TEST(ModelCheckTest, FixedVectorsHaveUnitLength) {
  auto d = Check(Edit(kFourBar, "{name: ex, fixed: [1, 0]}", "{name: ex, fixed: [1, 1e-4]}"));
  EXPECT_TRUE(Has(d, 15, "ex", "unit length"));
  // Within 1e-9 is accepted: the nearest double to 0.6 and 0.8 are not exact either.
  d = Check(Edit(kFourBar, "{name: ex, fixed: [1, 0]}", "{name: ex, fixed: [0.6, 0.8]}"));
  EXPECT_TRUE(d.empty()) << Dump(d);
}

TEST(ModelCheckTest, TableLaws) {
  const std::string law = "law: {type: linear, value: 1.5, rate: 1}";
  auto d = Check(Edit(kFourBar, law, "law: {type: table, t: [0, 1, 1], values: [0, 1, 2]}"));
  EXPECT_TRUE(Has(d, 21, "phi", "must increase strictly"));
  d = Check(Edit(kFourBar, law, "law: {type: table, t: [0], values: [0]}"));
  EXPECT_TRUE(Has(d, 21, "phi", "at least 2 knots"));
  d = Check(Edit(kFourBar, law, "law: {type: table, t: [0, 1], values: [0, 1, 2]}"));
  EXPECT_TRUE(Has(d, 21, "phi", "2 times but 3 values"));
  d = Check(Edit(kFourBar, law, "law: {type: polynomial, coefficients: []}"));
  EXPECT_TRUE(Has(d, 21, "phi", "has no coefficients"));
}

TEST(ModelCheckTest, AxisMustExistInTheDimension) {
  auto d = Check(Edit(kFourBar, "point: C, axis: x", "point: C, axis: z"));
  EXPECT_TRUE(Has(d, 28, "Cx", "axis z does not exist in a 2D model"));
  d = Check(
      Edit(kFourBar,
           "{name: phi, kind: angle, a: ex, b: [A, B], law: {type: linear, value: 1.5, "
           "rate: 1}}",
           "{name: phi, kind: coordinate, point: B, axis: z, law: {type: constant, value: 1}}"));
  EXPECT_TRUE(Has(d, 21, "phi", "axis z does not exist"));
}

TEST(ModelCheckTest, OrientationDriverOnlyIn3D) {
  auto d = Check(Edit(kFourBar,
                      "{name: phi, kind: angle, a: ex, b: [A, B], law: {type: linear, value: "
                      "1.5, rate: 1}}",
                      "{name: phi, kind: orientation, vectors: [ex, ex, ex], roll: {type: "
                      "constant, value: 0}, pitch: {type: constant, value: 0}, yaw: {type: "
                      "constant, value: 0}}"));
  EXPECT_TRUE(Has(d, 21, "phi", "an orientation driver exists only in 3D"));
}

TEST(ModelCheckTest, UniversalJointOnlyIn3D) {
  auto d = Check(Edit(kFourBar, "{name: crank, kind: distance, points: [A, B], length: L1}",
                      "{name: crank, kind: universal, points: [A, B], vectors: [ex, ex]}"));
  EXPECT_TRUE(Has(d, 17, "crank", "exists only in 3D"));
}

TEST(ModelCheckTest, SpatialAngleDriverNeedsAFixedAxis) {
  const std::string att =
      "{name: att, kind: orientation, vectors: [u, v, w], roll: {type: constant, value: 0}, "
      "pitch: {type: constant, value: 0}, yaw: {type: linear, value: 0, rate: 1}}";
  auto d = Check(Edit(kFrame, att,
                      "{name: att, kind: angle, a: ex, b: u, law: {type: "
                      "constant, value: 0}}"));
  EXPECT_TRUE(Has(d, 21, "att", "needs the axis it measures about"));
  d = Check(Edit(kFrame, att,
                 "{name: att, kind: angle, a: ex, b: u, axis: w, law: {type: "
                 "constant, value: 0}}"));
  EXPECT_TRUE(Has(d, 21, "att", "must be a fixed vector"));
  d = Check(Edit(kFourBar, "a: ex, b: [A, B],", "a: ex, b: [A, B], axis: ex,"));
  EXPECT_TRUE(Has(d, 21, "phi", "a planar angle driver takes no axis"));
}

TEST(ModelCheckTest, JointShapes) {
  auto d = Check(Edit(kFrame, "points: [O, P]}", "points: [P, P]}"));
  EXPECT_TRUE(Has(d, 13, "s", "names 'P' twice"));
  d = Check(Edit(kFrame, "{name: s, kind: spherical, points: [O, P]}",
                 "{name: s, kind: revolute, points: [O, P]}"));
  EXPECT_TRUE(Has(d, 13, "s", "'vectors' must list 2"));
  d = Check(Edit(kFourBar, "{name: crank, kind: distance, points: [A, B], length: L1}",
                 "{name: crank, kind: revolute, points: [A, B], vectors: [ex, ex]}"));
  EXPECT_TRUE(Has(d, 17, "crank", "planar revolute joint takes points only"));
  d = Check(Edit(kFrame, "{name: s, kind: spherical, points: [O, P]}",
                 "{name: s, kind: cylindrical, points: [O, P], vectors: [ez, w], normals: [u]}"));
  EXPECT_TRUE(Has(d, 13, "s", "'normals' must list 2 vectors"));
  d = Check(Edit(kFrame, "{name: uv, kind: dot, a: u, b: v, value: 0}",
                 "{name: uv, kind: dot, a: u, b: v, value: 1.5}"));
  EXPECT_TRUE(Has(d, 17, "uv", "lies in [-1, 1]"));
  d = Check(Edit(kFrame, "{name: s, kind: spherical, points: [O, P]}",
                 "{name: s, kind: linear, target: P, terms: [[1, u]]}"));
  EXPECT_TRUE(Has(d, 13, "s", "needs a base point"));
  d = Check(Edit(kFrame, "{name: s, kind: spherical, points: [O, P]}",
                 "{name: s, kind: linear, target: P, base: u, terms: [[1, u]]}"));
  EXPECT_TRUE(Has(d, 13, "s", "both points or both vectors"));
}

}  // namespace
}  // namespace gesim::model
