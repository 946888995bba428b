// The structural check (model_check.h) shared by the files that implement it: model_check.cc
// (the order of the checks, the document, parameters and settings), model_check_mechanism.cc
// (points, vectors, constraints, drivers, outputs) and model_check_groups.cc (a mechanism's
// groups, the DAG, the equation count). A synthetic model's scenario and groups, and the run
// sections, are checked in model_check_run_sections.cc. Not installed.
#ifndef GESIM_MODEL_MODEL_CHECK_INTERNAL_H_
#define GESIM_MODEL_MODEL_CHECK_INTERNAL_H_

#include <cstddef>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "gesim/core/diagnostic.h"
#include "gesim/core/number_text.h"
#include "gesim/model/edit.h"
#include "gesim/model/group_resolution.h"
#include "gesim/model/model.h"
#include "gesim/model/structure_report.h"

namespace gesim::model::internal {

// The shortest text that reads back as exactly x (std::to_string's %f would print -1e-7 as
// "-0.000000").
inline std::string Number(double x) { return NumberText(x); }

class Checker : private StructureReport {
 public:
  explicit Checker(const Model& m) : m_(m) {}

  Diagnostics Run();

 private:
  using StructureReport::Add;
  using StructureReport::At;

  struct Equation {
    Location where;
    int count = 0;
    bool driver = false;
  };

  // The coordinates and equations of a group, or of the whole model.
  struct Census {
    int unknowns = 0;
    int coordinates = 0;
    int constraint_equations = 0;
    int driver_equations = 0;
    std::vector<std::string> counts;  // "NAME: equations", in the order given
    std::vector<std::pair<std::string, Equation>> drivers;

    void Add(const std::string& name, const Equation& e) {
      (e.driver ? driver_equations : constraint_equations) += e.count;
      counts.push_back(name + ": " + std::to_string(e.count));
      if (e.driver) drivers.push_back({name, e});
    }
    int equations() const { return constraint_equations + driver_equations; }
  };

  static Location At(const Scalar& s, const Location& fallback) {
    return s.where.line > 0 ? s.where : fallback;
  }

  bool DimensionOk() const { return m_.dimension == 2 || m_.dimension == 3; }

  // --- the document, parameters and settings (model_check.cc) -------------------------------

  // A finite number; `what` names it in the message.
  bool Finite(const Scalar& s, const Location& where, const std::string& element,
              const std::string& what);
  void FiniteAll(const std::vector<Scalar>& values, const Location& where,
                 const std::string& element, const std::string& what);
  void CheckModel();
  // The text a run writes into JSON (summary.json, progress events, the database) must be
  // UTF-8: the reader refuses a file that is not, this catches a model built in code.
  void CheckText();
  void CheckParameters();
  void CheckSettings();

  // --- the mechanism's elements (model_check_mechanism.cc) ----------------------------------

  void CheckPoints();
  bool IsVector(const Point& p) const;
  // The element a name refers to, or nullptr.
  const Point* Coordinate(const std::string& name) const;
  // Checks that every reference names an existing point or vector of the right sort.
  void CheckReferences(const std::vector<Reference>& refs, const Location& where,
                       const std::string& element);
  // `names` must hold `count` different names.
  bool Distinct(const std::vector<std::string>& names, size_t count, const std::string& role,
                const Location& where, const std::string& element, const std::string& sort);
  void Only3D(const Location& where, const std::string& element, const std::string& what,
              const std::string& hint);
  void CheckConstraint(const Constraint& c);
  void CheckLaw(const MotionLaw& law, const Location& fallback, const std::string& e,
                const std::string& key);
  void CheckAxis(int axis, const Location& w, const std::string& e);
  void CheckDriver(const Driver& d);
  void CheckEquationNames();
  void CheckOutputs();

  // --- a mechanism's groups and the DAG (model_check_groups.cc) -----------------------------

  int UnknownCount() const;
  void CheckGlobal();
  // A group (or the model) with fewer equations than unknown coordinates. More equations than
  // coordinates are left to the numerical check: they may be redundant constraints of a
  // mechanism that still moves, or drivers beyond its mobility, which only the Jacobian's rank
  // tells apart.
  void NotSquare(const Location& where, const std::string& element, const std::string& subject,
                 const Census& c, bool list);
  // The DAG rules, the same for both kinds of model (and the connections a model without
  // groups may not have), from the one resolution of the groups.
  void ReportDagProblems();
  void CheckGroups();
  // Whether `a` is solved before `g`: `a` reaches `g` through connections.
  bool IsAncestor(size_t a, size_t g);
  template <typename E>
  void CheckUses(const E& eq, const char* what);
  void CheckAncestors();

  const Model& m_;
  std::map<std::string, const Point*> coordinates_;  // points and vectors, first definition
  std::map<std::string, Equation> equations_;        // constraints and drivers, first definition
  std::map<std::string, size_t> owner_;              // unknown -> group
  std::map<std::string, size_t> equation_owner_;     // equation -> group
  std::vector<GroupEdge> edges_;                     // by group index, each pair once
  std::vector<std::vector<size_t>> preds_;
  std::map<size_t, std::vector<bool>> ancestors_;
};

}  // namespace gesim::model::internal

#endif  // GESIM_MODEL_MODEL_CHECK_INTERNAL_H_
