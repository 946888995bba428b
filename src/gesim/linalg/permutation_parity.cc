#include "gesim/linalg/permutation_parity.h"

#include <algorithm>

namespace gesim::linalg {

int PermutationParity(const int* permutation, int n, char* visited) {
  // A cycle of length L is L - 1 transpositions.
  std::fill(visited, visited + n, 0);
  int sign = 1;
  for (int start = 0; start < n; ++start) {
    if (visited[start]) continue;
    int length = 0;
    for (int i = start; !visited[i]; i = permutation[i]) {
      visited[i] = 1;
      ++length;
    }
    if (length % 2 == 0) sign = -sign;
  }
  return sign;
}

}  // namespace gesim::linalg
