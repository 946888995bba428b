// Automatic group decomposition: the finest DAG of square groups of a model written without
// groups (or with `groups: auto`), from the structure of its equations alone.
//
// Two layers. BlockTriangularize works on a bare incidence (scalar equations x unknown scalar
// coordinates): a maximum transversal, then the strongly connected components of the
// dependency graph (the block triangular, Dulmage-Mendelsohn form), with rows and columns that
// must stay together (one element's) kept in one block. Decompose applies it to a model: the
// incidence is the pattern of the compiled terms, so the groups it finds are exactly those the
// solver's Jacobians have. docs/kinematics.md, "Automatic decomposition".
#ifndef GESIM_KINEMATICS_DECOMPOSITION_H_
#define GESIM_KINEMATICS_DECOMPOSITION_H_

#include <string>
#include <vector>

#include "gesim/model/model.h"

namespace gesim::kinematics {

// Which columns (unknown scalar coordinates) each row (scalar equation) uses; compressed rows.
struct Incidence {
  int rows = 0;
  int cols = 0;
  std::vector<int> row_starts;  // rows + 1 entries
  std::vector<int> col_indices;
};

struct BlockTriangularForm {
  // The maximum transversal: the column matched to each row and the row matched to each column,
  // -1 where unmatched. Kept even when the structure is singular (or not square), so that a
  // caller can name what is left over.
  std::vector<int> row_match;
  std::vector<int> col_match;
  int structural_rank = 0;
  bool perfect() const;  // every row and every column matched (then rows == cols)
  // The blocks below were found: the structure is perfect, or its only defect is an
  // over-determined part (rows left over, every column matched).
  bool solvable() const;

  // Only when solvable: the blocks in a topological order (a block uses the columns of earlier
  // blocks only), each with as many rows as columns, except the one block that holds the whole
  // over-determined part (more rows than columns: redundant equations, whose rank the numerical
  // check finds), sorted by level and then by first column; the direct predecessors and the
  // level (0: none) of each block.
  std::vector<std::vector<int>> block_rows;
  std::vector<std::vector<int>> block_cols;
  std::vector<std::vector<int>> block_predecessors;
  std::vector<int> block_level;

  // Only when not perfect: the coarse Dulmage-Mendelsohn parts. Under-determined: the columns
  // reachable by alternating paths from an unmatched column, and the rows that use them (fewer
  // rows than columns). Over-determined: the rows reachable from an unmatched row, and the
  // columns they use (fewer columns than rows). Sorted.
  std::vector<int> underdetermined_cols;
  std::vector<int> underdetermined_rows;
  std::vector<int> overdetermined_rows;
  std::vector<int> overdetermined_cols;
};

// Rows with the same row_element (and columns with the same col_element) end in one block; -1
// links a row or column to nothing. Iterative throughout: no recursion depth grows with the
// model. O(nnz) for the components; the transversal (depth-first augmenting paths with a cheap
// lookahead, as MC21) is O(rows * nnz) at worst and near-linear for mechanisms.
BlockTriangularForm BlockTriangularize(const Incidence& incidence,
                                       const std::vector<int>& row_element,
                                       const std::vector<int>& col_element);

// A model's automatic groups, as the model format writes them.
struct Decomposition {
  std::vector<model::Group> groups;            // topological order: by level, then first unknown
  std::vector<model::Connection> connections;  // every direct dependency (no transitive reduction)
  std::vector<int> levels;                     // per group
};

class SystemData;

// The decomposition of compiled equations (their coordinates and terms). Throws ModelError, naming
// `data.file`, the elements and their lines, when the structure is singular: unknowns no
// equation can determine, or equations that over-determine others.
Decomposition DecomposeEquations(const SystemData& data);

// Compiles the model's equations and decomposes them (whatever its `groups` say). Throws
// ModelError as System::Compile does.
Decomposition Decompose(const model::Model& model, const std::string& file = "");

// The model with the decomposition written as its explicit groups and connections.
model::Model WithGroups(model::Model model, const Decomposition& decomposition);

// Group names from their unknowns: "B", "C+D" (up to four), "P+u+v+w+8_more" (more); unique
// (a clash gets "#2", "#3"). Exposed for tests.
std::string GroupName(const std::vector<std::string>& unknowns);

}  // namespace gesim::kinematics

#endif  // GESIM_KINEMATICS_DECOMPOSITION_H_
