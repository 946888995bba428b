#include "gesim/linalg/linear_solver.h"

#include <cstdio>
#include <string>

namespace gesim::linalg {

namespace {
std::string SingularMessage(int pivot, double rcond) {
  char buffer[160];
  std::snprintf(buffer, sizeof buffer,
                "singular matrix: elimination broke down at column %d (rcond estimate %.3g)", pivot,
                rcond);
  return buffer;
}
}  // namespace

SingularMatrixError::SingularMatrixError(int pivot, double rcond)
    : NumericalError(SingularMessage(pivot, rcond)), pivot_(pivot), rcond_(rcond) {}

}  // namespace gesim::linalg
