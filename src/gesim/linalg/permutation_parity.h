// The parity of a permutation, for determinant signs of factorisations that permute rows and
// columns.
#ifndef GESIM_LINALG_PERMUTATION_PARITY_H_
#define GESIM_LINALG_PERMUTATION_PARITY_H_

namespace gesim::linalg {

// +1 for an even permutation of 0..n-1, -1 for an odd one. `visited` is scratch of n entries.
int PermutationParity(const int* permutation, int n, char* visited);

}  // namespace gesim::linalg

#endif  // GESIM_LINALG_PERMUTATION_PARITY_H_
