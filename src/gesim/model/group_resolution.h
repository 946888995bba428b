// The one resolution of a model's DAG of groups: which groups it has (the written ones, the
// implicit global group of a mechanism written without groups, the default DAG T, SG1..SGn of
// a scenario without groups, or a list given by the caller such as the automatic
// decomposition), their topological order and levels, and what is wrong with them (groups
// without a name or with a name used twice, connections naming no group, repeated connections,
// cycles). The coherence check reports the problems; kinematics, synthetic, the executor and the
// studio take the resolved groups from here instead of each sorting the DAG.
#ifndef GESIM_MODEL_GROUP_RESOLUTION_H_
#define GESIM_MODEL_GROUP_RESOLUTION_H_

#include <string>
#include <vector>

#include "gesim/core/diagnostic.h"
#include "gesim/model/model.h"

namespace gesim::model {

// One group of the resolved DAG as every module sees it. A module that needs more (a compiled
// group's unknowns, a drawn group's members) holds this record and adds its own fields.
struct ResolvedGroup {
  std::string name;
  bool terminal = false;          // no predecessors (the paper's terminal group class)
  int level = 0;                  // 0 without predecessors, else one more than the deepest one's
  int size = 0;                   // synthetic: matrix dimension (dimT / dimSG for size 0);
                                  // a mechanism's consumers fill in its unknowns
  int sparsity = 0;               // synthetic: percentage of zeros (the scenario's for -1)
  std::vector<int> predecessors;  // direct DAG parents, indices into the resolved list, ascending
  int line = 0;                   // where the model file defines it (0: generated)
  bool implicit = false;          // not written in the file: global group, default DAG, automatic
};

// The two topological orders in use; both are fixed by the groups and connections alone.
enum class GroupOrder {
  // By level; within a level in the order Kahn's algorithm (first in, first out, from the
  // groups written first) made them ready. The groups of one level are contiguous (mechanisms).
  kLevels,
  // Always the ready group written first: the file's order wherever the DAG allows it
  // (synthetic scenarios).
  kWritten,
};

// A problem of the DAG, with what a caller needs to word its own message, and the coherence
// check's diagnostic.
struct GroupProblem {
  enum class Kind {
    kNoName,                    // group: the one without a name
    kDuplicateName,             // group: the later definition; first: the earlier one
    kConnectionsWithoutGroups,  // connection: the first connection
    kUnknownGroup,              // connection, name: the end that names no group
    kRepeatedConnection,        // connection: the repetition (a warning)
    kCycle,                     // cycle (from the group written first), connection: the last
  };
  Kind kind = Kind::kCycle;
  int group = -1;          // index into GroupResolution::definitions
  int first = -1;          // kDuplicateName
  int connection = -1;     // index into GroupResolution::connections
  std::string name;        // kUnknownGroup
  std::vector<int> cycle;  // kCycle: definitions indices along the connections (a self-loop: one)
  Diagnostic diagnostic;
};

// An edge of the DAG by definition indices, once per pair of groups.
struct GroupEdge {
  int from = 0;
  int to = 0;
  int connection = 0;  // the connection that first wrote it
};

struct GroupResolution {
  // The effective groups and connections as the model format writes them, in file order.
  std::vector<Group> definitions;
  std::vector<Connection> connections;
  std::vector<GroupEdge> edges;  // in connection order; unknown names and repeats left out
  // Every group, resolved: in topological order when ok(); otherwise those that could be
  // ordered, then the others (on or after a cycle) in file order, whose levels mean nothing.
  std::vector<ResolvedGroup> groups;
  std::vector<int> source;             // definitions index of each resolved group
  std::vector<int> position;           // resolved index of each definition
  std::vector<GroupProblem> problems;  // in the order found: names, connections, cycles

  bool ok() const;  // no problem other than repeated connections
  Diagnostics diagnostics() const;
  // The first problem that is an error (null when ok()).
  const GroupProblem* first_error() const;
};

// The groups a model runs with, as written (`implicit` false), or, without groups, the default
// DAG of a scenario (T with size 0, SG1..SGn with size 0 each after T; sparsity -1; at the
// scenario's line) or the global group of a mechanism (every unknown point and vector, every
// constraint and driver; the equations alone do not decompose it, kinematics::Decompose does).
struct GroupList {
  std::vector<Group> groups;
  std::vector<Connection> connections;
  bool implicit = false;
};
GroupList EffectiveGroups(const Model& model);

// Resolves EffectiveGroups(model). Connections written without groups are a problem (the
// default DAG and the global group take none).
GroupResolution ResolveGroups(const Model& model, GroupOrder order = GroupOrder::kLevels);

// Resolves a given list (the automatic decomposition of a mechanism) in place of the model's
// groups and connections; the model gives only its kind (a scenario's sizes).
GroupResolution ResolveGroupList(const Model& model, const GroupList& list,
                                 GroupOrder order = GroupOrder::kLevels);

// Throws ModelError (naming the group and its model line) unless `groups` is a DAG in
// topological order: every predecessor index lies before the group's own (a later or missing
// index means a cycle or a missing group), no predecessor is listed twice, `terminal` is true
// exactly for the groups without predecessors, and `level` is 0 for those and one more than the
// deepest predecessor's for the others. Group names must be unique and not empty. What
// ResolveGroups gives passes when it is ok(); the executor checks a workload's groups with it.
void CheckDag(const std::vector<ResolvedGroup>& groups);

}  // namespace gesim::model

#endif  // GESIM_MODEL_GROUP_RESOLUTION_H_
