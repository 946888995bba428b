#include "gesim/kinematics/decomposition.h"

#include <algorithm>
#include <map>
#include <set>
#include <string>
#include <unordered_set>
#include <utility>
#include <vector>

#include "gesim/core/error.h"
#include "gesim/kinematics/system_data.h"

namespace gesim::kinematics {

namespace {

// Maximum transversal by depth-first augmenting paths from each row, with MC21's cheap
// lookahead (a free column of the row on top of the stack ends the search at once). The
// depth-first search keeps its own stack: a chain of N loops would otherwise recurse N deep.
void MaximumTransversal(const Incidence& a, BlockTriangularForm& f) {
  const int nr = a.rows;
  f.row_match.assign(nr, -1);
  f.col_match.assign(a.cols, -1);
  std::vector<int> cheap(nr), next(nr), via(nr, -1), mark(nr, -1), stack;
  for (int r = 0; r < nr; ++r) cheap[r] = a.row_starts[r];
  stack.reserve(nr);
  int rank = 0;
  for (int start = 0; start < nr; ++start) {
    stack.clear();
    stack.push_back(start);
    mark[start] = start;
    next[start] = a.row_starts[start];
    int found = -1;
    while (!stack.empty() && found < 0) {
      const int r = stack.back();
      const int end = a.row_starts[r + 1];
      while (cheap[r] < end) {
        const int c = a.col_indices[cheap[r]++];
        if (f.col_match[c] < 0) {
          found = c;
          break;
        }
      }
      if (found >= 0) break;
      bool pushed = false;
      while (next[r] < end) {
        const int c = a.col_indices[next[r]++];
        const int r2 = f.col_match[c];
        if (mark[r2] == start) continue;
        mark[r2] = start;
        via[r2] = c;
        next[r2] = a.row_starts[r2];
        stack.push_back(r2);
        pushed = true;
        break;
      }
      if (!pushed) stack.pop_back();
    }
    if (found < 0) continue;
    // Augment along the stack: each row takes the column the row above it gave up.
    int c = found;
    for (size_t i = stack.size(); i-- > 0;) {
      const int r = stack[i];
      const int previous = via[r];
      f.row_match[r] = c;
      f.col_match[c] = r;
      c = previous;
    }
    ++rank;
  }
  f.structural_rank = rank;
}

// Strongly connected components of a graph in compressed form, by Tarjan's algorithm with an
// explicit stack. Components come out sinks first: with edges pointing from a row to the rows
// it depends on, that is a solve order. Returns the component of each node and their count.
int StrongComponents(int n, const std::vector<int>& starts, const std::vector<int>& targets,
                     std::vector<int>& component) {
  std::vector<int> index(n, -1), low(n, 0), next(n, 0), call, stack;
  std::vector<bool> on_stack(n, false);
  component.assign(n, -1);
  int counter = 0, components = 0;
  for (int root = 0; root < n; ++root) {
    if (index[root] >= 0) continue;
    call.push_back(root);
    while (!call.empty()) {
      const int v = call.back();
      if (index[v] < 0) {
        index[v] = low[v] = counter++;
        next[v] = starts[v];
        stack.push_back(v);
        on_stack[v] = true;
      }
      bool descended = false;
      while (next[v] < starts[v + 1]) {
        const int w = targets[next[v]++];
        if (index[w] < 0) {
          call.push_back(w);
          descended = true;
          break;
        }
        if (on_stack[w]) low[v] = std::min(low[v], index[w]);
      }
      if (descended) continue;
      call.pop_back();
      if (!call.empty()) low[call.back()] = std::min(low[call.back()], low[v]);
      if (low[v] == index[v]) {
        int w = -1;
        do {
          w = stack.back();
          stack.pop_back();
          on_stack[w] = false;
          component[w] = components;
        } while (w != v);
        ++components;
      }
    }
  }
  return components;
}

// Breadth-first along alternating paths. From columns: column -> the rows using it -> their
// matched columns. From rows: row -> its columns -> their matched rows.
void CoarseParts(const Incidence& a, BlockTriangularForm& f) {
  std::vector<int> col_starts(a.cols + 1, 0), col_rows(a.col_indices.size());
  for (int c : a.col_indices) ++col_starts[c + 1];
  for (int c = 0; c < a.cols; ++c) col_starts[c + 1] += col_starts[c];
  {
    std::vector<int> fill(col_starts.begin(), col_starts.end() - 1);
    for (int r = 0; r < a.rows; ++r) {
      for (int k = a.row_starts[r]; k < a.row_starts[r + 1]; ++k) {
        col_rows[fill[a.col_indices[k]]++] = r;
      }
    }
  }
  std::vector<bool> col_seen(a.cols, false), row_seen(a.rows, false);
  std::vector<int> queue;
  for (int c = 0; c < a.cols; ++c) {
    if (f.col_match[c] < 0) {
      col_seen[c] = true;
      queue.push_back(c);
    }
  }
  for (size_t i = 0; i < queue.size(); ++i) {
    const int c = queue[i];
    f.underdetermined_cols.push_back(c);
    for (int k = col_starts[c]; k < col_starts[c + 1]; ++k) {
      const int r = col_rows[k];
      if (row_seen[r]) continue;
      row_seen[r] = true;
      f.underdetermined_rows.push_back(r);
      const int c2 = f.row_match[r];
      if (c2 >= 0 && !col_seen[c2]) {
        col_seen[c2] = true;
        queue.push_back(c2);
      }
    }
  }
  col_seen.assign(a.cols, false);
  row_seen.assign(a.rows, false);
  queue.clear();
  for (int r = 0; r < a.rows; ++r) {
    if (f.row_match[r] < 0) {
      row_seen[r] = true;
      queue.push_back(r);
    }
  }
  for (size_t i = 0; i < queue.size(); ++i) {
    const int r = queue[i];
    f.overdetermined_rows.push_back(r);
    for (int k = a.row_starts[r]; k < a.row_starts[r + 1]; ++k) {
      const int c = a.col_indices[k];
      if (col_seen[c]) continue;
      col_seen[c] = true;
      f.overdetermined_cols.push_back(c);
      const int r2 = f.col_match[c];
      if (r2 >= 0 && !row_seen[r2]) {
        row_seen[r2] = true;
        queue.push_back(r2);
      }
    }
  }
  for (auto* v : {&f.underdetermined_cols, &f.underdetermined_rows, &f.overdetermined_rows,
                  &f.overdetermined_cols}) {
    std::sort(v->begin(), v->end());
  }
}

// Edges that tie the members of each element to its first member, both ways.
void LinkElements(const std::vector<int>& element_of, const std::vector<int>& node_of,
                  std::vector<std::pair<int, int>>& edges) {
  int elements = 0;
  for (int e : element_of) elements = std::max(elements, e + 1);
  std::vector<int> first(elements, -1);
  for (size_t i = 0; i < element_of.size(); ++i) {
    const int e = element_of[i];
    if (e < 0) continue;
    const int node = node_of[i];
    if (first[e] < 0) {
      first[e] = node;
    } else if (first[e] != node) {
      edges.emplace_back(node, first[e]);
      edges.emplace_back(first[e], node);
    }
  }
}

}  // namespace

bool BlockTriangularForm::solvable() const { return !block_rows.empty() || row_match.empty(); }

bool BlockTriangularForm::perfect() const {
  return structural_rank == static_cast<int>(row_match.size()) &&
         structural_rank == static_cast<int>(col_match.size());
}

BlockTriangularForm BlockTriangularize(const Incidence& a, const std::vector<int>& row_element,
                                       const std::vector<int>& col_element) {
  BlockTriangularForm f;
  MaximumTransversal(a, f);
  if (!f.perfect()) {
    CoarseParts(a, f);
    // Only an over-determined part (every column matched, rows left over: redundant equations,
    // or more drivers than the mobility, which the rank tells apart) can still be solved: it
    // becomes one block with more rows than columns. Anything under-determined cannot.
    if (!f.underdetermined_cols.empty() || f.overdetermined_rows.empty()) return f;
  }
  // Dependency graph on rows: row r -> the row matched to each column it uses (that row's block
  // determines the column). The element links add two-way edges, so that merging the blocks of
  // one element and re-condensing the cycles the merge creates is one more component search.
  const int n = a.rows;
  std::vector<std::pair<int, int>> edges;
  edges.reserve(a.col_indices.size());
  for (int r = 0; r < n; ++r) {
    for (int k = a.row_starts[r]; k < a.row_starts[r + 1]; ++k) {
      const int r2 = f.col_match[a.col_indices[k]];
      if (r2 != r) edges.emplace_back(r, r2);
    }
  }
  for (int r : f.overdetermined_rows) {  // empty when perfect
    if (r != f.overdetermined_rows.front()) {
      edges.emplace_back(r, f.overdetermined_rows.front());
      edges.emplace_back(f.overdetermined_rows.front(), r);
    }
  }
  std::vector<int> identity(n);
  for (int r = 0; r < n; ++r) identity[r] = r;
  LinkElements(row_element, identity, edges);
  LinkElements(col_element, f.col_match, edges);
  std::vector<int> starts(n + 1, 0), targets(edges.size());
  for (const auto& e : edges) ++starts[e.first + 1];
  for (int r = 0; r < n; ++r) starts[r + 1] += starts[r];
  {
    std::vector<int> fill(starts.begin(), starts.end() - 1);
    for (const auto& e : edges) targets[fill[e.first]++] = e.second;
  }
  std::vector<int> component;
  const int nb = StrongComponents(n, starts, targets, component);

  // Components come out in a solve order: levels, direct predecessors.
  std::vector<std::vector<int>> rows(nb), cols(nb);
  for (int r = 0; r < n; ++r) {
    rows[component[r]].push_back(r);
    if (f.row_match[r] >= 0) cols[component[r]].push_back(f.row_match[r]);
  }
  // A block of equations that use no unknown at all cannot be solved (nor ordered).
  for (int b = 0; b < nb; ++b) {
    if (cols[b].empty()) return f;
  }
  std::vector<std::vector<int>> preds(nb);
  std::vector<int> level(nb, 0);
  for (int b = 0; b < nb; ++b) {
    for (int r : rows[b]) {
      for (int k = a.row_starts[r]; k < a.row_starts[r + 1]; ++k) {
        const int p = component[f.col_match[a.col_indices[k]]];
        if (p != b) preds[b].push_back(p);
      }
    }
    std::sort(preds[b].begin(), preds[b].end());
    preds[b].erase(std::unique(preds[b].begin(), preds[b].end()), preds[b].end());
    for (int p : preds[b]) level[b] = std::max(level[b], level[p] + 1);
  }
  for (auto& c : cols) std::sort(c.begin(), c.end());
  // Final order: by level, then by first column (the model order of the unknowns).
  std::vector<int> order(nb);
  for (int b = 0; b < nb; ++b) order[b] = b;
  std::sort(order.begin(), order.end(), [&](int x, int y) {
    return std::pair(level[x], cols[x].front()) < std::pair(level[y], cols[y].front());
  });
  std::vector<int> position(nb);
  for (int i = 0; i < nb; ++i) position[order[i]] = i;
  for (int b : order) {
    f.block_rows.push_back(std::move(rows[b]));
    f.block_cols.push_back(std::move(cols[b]));
    std::vector<int> p;
    for (int x : preds[b]) p.push_back(position[x]);
    std::sort(p.begin(), p.end());
    f.block_predecessors.push_back(std::move(p));
    f.block_level.push_back(level[b]);
  }
  return f;
}

std::string GroupName(const std::vector<std::string>& unknowns) {
  constexpr size_t kShown = 4;
  std::string name;
  for (size_t i = 0; i < unknowns.size() && i < kShown; ++i) {
    name += (i ? "+" : "") + unknowns[i];
  }
  if (unknowns.size() > kShown) name += "+" + std::to_string(unknowns.size() - kShown) + "more";
  return name;
}

namespace {

// "B (line 4), C (line 5)": the elements of a list of coordinates or equations, each once; the
// first kShown of them, then how many more (a message stays readable for a large model).
std::string ElementList(const std::vector<std::pair<std::string, int>>& elements) {
  constexpr size_t kShown = 12;
  std::string out;
  std::set<std::string> seen;
  for (const auto& [name, line] : elements) {
    if (!seen.insert(name).second || seen.size() > kShown) continue;
    out += (out.empty() ? "" : ", ") + name;
    if (line > 0) out += " (line " + std::to_string(line) + ")";
  }
  if (seen.size() > kShown) out += " and " + std::to_string(seen.size() - kShown) + " more";
  return out;
}

[[noreturn]] void FailSingular(const SystemData& d, const BlockTriangularForm& f,
                               const std::vector<int>& unknowns) {
  std::map<std::string, int> element_line;
  for (const auto* list : {&d.model.points, &d.model.vectors}) {
    for (const auto& p : *list) element_line[p.name] = p.where.line;
  }
  auto coords = [&](const std::vector<int>& cols) {
    std::vector<std::pair<std::string, int>> out;
    for (int c : cols) {
      const std::string& el = d.coordinates[unknowns[c]].element;
      out.emplace_back(el, element_line[el]);
    }
    return out;
  };
  auto eqs = [&](const std::vector<int>& rows) {
    std::vector<std::pair<std::string, int>> out;
    for (int r : rows) out.emplace_back(d.equations[r].element, d.equations[r].line);
    return out;
  };
  std::string message = "the equations are structurally singular (" +
                        std::to_string(f.structural_rank) + " of " +
                        std::to_string(f.col_match.size()) + " unknown coordinates and " +
                        std::to_string(f.row_match.size()) + " equations can be matched)";
  int line = 0;
  std::string element;
  if (!f.underdetermined_cols.empty()) {
    message += "; no equation can determine " + std::to_string(f.underdetermined_cols.size()) +
               " coordinate(s) of " + ElementList(coords(f.underdetermined_cols));
    if (!f.underdetermined_rows.empty()) {
      message += " (only " + std::to_string(f.underdetermined_rows.size()) +
                 " equation(s) use them: " + ElementList(eqs(f.underdetermined_rows)) + ")";
    }
    const std::string& el = d.coordinates[unknowns[f.underdetermined_cols.front()]].element;
    element = el;
    line = element_line[el];
  }
  if (!f.overdetermined_rows.empty()) {
    message += "; " + std::to_string(f.overdetermined_rows.size()) + " equation(s) " +
               ElementList(eqs(f.overdetermined_rows)) + " over-determine " +
               std::to_string(f.overdetermined_cols.size()) + " coordinate(s)";
    if (!f.overdetermined_cols.empty())
      message += " of " + ElementList(coords(f.overdetermined_cols));
    if (element.empty()) {
      element = d.equations[f.overdetermined_rows.front()].element;
      line = d.equations[f.overdetermined_rows.front()].line;
    }
  }
  message +=
      "; constrain or drive the undetermined unknowns, and remove (or redirect) the equations "
      "that over-determine the others";
  throw ModelError(d.file, line, element, message);
}

}  // namespace

Decomposition DecomposeEquations(const SystemData& d) {
  // Columns: the unknown coordinates, in model order; rows: the scalar equations.
  std::vector<int> column(d.dimension + 1, -1), unknowns;
  for (int c = 0; c < d.dimension; ++c) {
    if (d.coordinates[c].fixed) continue;
    column[c] = static_cast<int>(unknowns.size());
    unknowns.push_back(c);
  }
  Incidence a;
  a.rows = static_cast<int>(d.equations.size());
  a.cols = static_cast<int>(unknowns.size());
  a.row_starts.assign(1, 0);
  std::vector<int> row;
  for (int e = 0; e < a.rows; ++e) {
    row.clear();
    for (const RawTerm& t : d.equation_terms[e]) {
      for (int x : {t.a, t.b}) {
        if (column[x] >= 0) row.push_back(column[x]);
      }
    }
    std::sort(row.begin(), row.end());
    row.erase(std::unique(row.begin(), row.end()), row.end());
    a.col_indices.insert(a.col_indices.end(), row.begin(), row.end());
    a.row_starts.push_back(static_cast<int>(a.col_indices.size()));
  }
  // Elements: one id per constraint or driver, one per point or vector. The compiler numbers
  // an element's equations and coordinates consecutively, so an id is a run of one name.
  std::vector<int> row_element(a.rows), col_element(a.cols);
  for (int e = 0; e < a.rows; ++e) {
    const bool same = e > 0 && d.equations[e].element == d.equations[e - 1].element;
    row_element[e] = same ? row_element[e - 1] : (e > 0 ? row_element[e - 1] + 1 : 0);
  }
  for (int c = 0; c < a.cols; ++c) {
    const bool same =
        c > 0 && d.coordinates[unknowns[c]].element == d.coordinates[unknowns[c - 1]].element;
    col_element[c] = same ? col_element[c - 1] : (c > 0 ? col_element[c - 1] + 1 : 0);
  }

  const BlockTriangularForm f = BlockTriangularize(a, row_element, col_element);
  if (!f.solvable()) FailSingular(d, f, unknowns);

  Decomposition out;
  out.groups.reserve(f.block_rows.size());
  std::unordered_set<std::string> names;
  names.reserve(f.block_rows.size());
  for (size_t b = 0; b < f.block_rows.size(); ++b) {
    model::Group g;
    for (int c : f.block_cols[b]) {
      const std::string& el = d.coordinates[unknowns[c]].element;
      if (g.unknowns.empty() || g.unknowns.back() != el) g.unknowns.push_back(el);
    }
    std::vector<int> rows = f.block_rows[b];
    std::sort(rows.begin(), rows.end());
    for (int r : rows) {
      const std::string& el = d.equations[r].element;
      if (g.equations.empty() || g.equations.back() != el) g.equations.push_back(el);
    }
    std::string name = GroupName(g.unknowns);
    for (int k = 2; !names.insert(name).second; ++k)
      name = GroupName(g.unknowns) + "#" + std::to_string(k);
    g.name = std::move(name);
    out.groups.push_back(std::move(g));
    out.levels.push_back(f.block_level[b]);
  }
  for (size_t b = 0; b < f.block_rows.size(); ++b) {
    for (int p : f.block_predecessors[b]) {
      model::Connection c;
      c.from = out.groups[p].name;
      c.to = out.groups[b].name;
      out.connections.push_back(std::move(c));
    }
  }
  return out;
}

Decomposition Decompose(const model::Model& model, const std::string& file) {
  return DecomposeEquations(*CompileEquations(model, file));
}

model::Model WithGroups(model::Model model, const Decomposition& decomposition) {
  model.groups = decomposition.groups;
  model.connections = decomposition.connections;
  model.auto_groups = false;
  return model;
}

}  // namespace gesim::kinematics
