// A design study (docs/design-studies.md): every variant of one mechanism model over a design of
// experiments (design_of_experiments.h) of its parameters and numeric settings, each variant
// read, checked, compiled and run in simple mode (simple_run.h) with no database, independently
// of the others: the same table whatever the number of threads. The table (study_table.h) goes
// to DIR/study.csv and DIR/study.json, written atomically once every variant ran, and each
// variant's results folder (summary.json, trajectory.csv) to DIR/variants/K when asked.
//
// The seam for distributing a study (over MPI ranks, say): variants() lists the variants and
// RunVariant(k) runs one of them, touching nothing shared; RunStudy is one way to hand them out
// (threads on this machine), MakeStudyTable and WriteStudyTable gather the rows.
#ifndef GESIM_RUN_DESIGN_STUDY_H_
#define GESIM_RUN_DESIGN_STUDY_H_

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "gesim/output/study_table.h"
#include "gesim/run/design_of_experiments.h"
#include "gesim/run/model_check_sequence.h"

namespace gesim::run {

// A range an output must stay in for the variant to count as assembled (a Stewart platform's leg
// limits, say): a variant that leaves it fails with kind "limit" at the first time it does, and
// keeps its outputs' extremes in the table.
struct OutputLimit {
  std::string output;
  double min = 0.0;
  double max = 0.0;
};

// "OUTPUT=MIN:MAX". Throws ArgumentError whose message starts with "limit 'TEXT': " (reason
// "limit"): no name, not two numbers, MIN above MAX.
OutputLimit ParseOutputLimit(const std::string& text);

struct StudySpec {
  std::vector<Variation> variations;
  std::vector<OutputLimit> limits;
  Design design = Design::kGrid;
  int samples = 0;         // Latin hypercube
  std::uint64_t seed = 1;  // Latin hypercube
  // Every variant's backend (exec::BackendChoice texts, `gesim sweep --backend`). None: the
  // model's config backend, else auto. Whatever auto chooses is chosen once, on the base model
  // (DesignStudy::backends()), and every variant runs that choice: auto times a large group's
  // candidates, so letting each variant choose could make variants (and one study run with
  // other threads or ranks) differ.
  std::vector<std::string> backends;
};

struct StudyVariant {
  int index = 0;
  std::vector<double> values;  // one per variation
};

// Where one variant's results folder goes, and whether it stays.
struct VariantRunOptions {
  std::string out_dir;      // the variant's results folder (made, then removed unless kept)
  bool keep_files = false;  // keep summary.json and trajectory.csv in out_dir
  const std::atomic<bool>* cancel = nullptr;
};

// The row of a variant, and whether it ran to its end (false: cancelled, the row means nothing).
struct VariantOutcome {
  output::StudyRow row;
  bool cancelled = false;
};

class DesignStudy {
 public:
  // The study of the model `text` read from `file`: checks the base model (base().coherent()
  // says whether it may be studied; the caller shows its diagnostics), the names (each a
  // numeric setting or a parameter of the file) and makes the design's variants. Throws
  // ArgumentError (reason "variation") for a name that is neither, a setting that takes a word,
  // a maxIterations variation whose values are not all whole (any Latin hypercube of it),
  // no variation, a synthetic scenario, and what the design's functions throw; (reason "limit")
  // for a limit on an output the model lacks; (reason "backend-choice") for spec.backends that
  // do not parse or name a group the base model lacks.
  static DesignStudy Prepare(const std::string& file, const std::string& text,
                             const StudySpec& spec);

  const CheckedModel& base() const { return base_; }
  const std::string& file() const { return file_; }
  const std::string& name() const { return name_; }
  const StudySpec& spec() const { return spec_; }
  const std::vector<std::string>& outputs() const { return outputs_; }
  const std::vector<StudyVariant>& variants() const { return variants_; }
  // The backend every variant runs, one exec::BackendChoice text naming each group of the base
  // model ("crank=dense-small,rod=sparse-klu"): spec.backends (else the config's, else auto)
  // with each group auto would choose for resolved by one step of the base model, as a direct
  // `gesim run` of it chooses (dense-small for a group auto cannot calibrate). Empty for a
  // study whose base model is incoherent.
  const std::vector<std::string>& backends() const { return backends_; }
  // Replaces backends() (a choice made elsewhere: rank 0's, for every rank of an MPI job).
  void UseBackends(std::vector<std::string> backends) { backends_ = std::move(backends); }

  // Runs variant `k` (its values over the base model's parameters and settings, one explicit and
  // one implicit thread). A variant that is incoherent, fails to compile or fails a step is a
  // failed row, not an exception; std::bad_alloc passes through. Safe to call from several
  // threads at once for different k.
  VariantOutcome RunVariant(int k, const VariantRunOptions& options) const;

 private:
  CheckedModel base_;
  std::string file_;
  std::string text_;
  std::string name_;
  StudySpec spec_;
  std::vector<bool> is_setting_;  // per variation
  std::vector<std::string> outputs_;
  std::vector<StudyVariant> variants_;
  std::vector<std::string> backends_;
};

struct StudyOptions {
  int threads = 1;                            // variants run at once, one per thread
  std::string out_dir;                        // DIR
  bool trajectories = false;                  // keep each variant's folder as DIR/variants/K
  const std::atomic<bool>* cancel = nullptr;  // checked between variants and between steps
  // After each variant, in the order they finish (from the worker threads, one at a time).
  std::function<void(int done, int total, const output::StudyRow&)> on_variant;
};

struct StudyOutcome {
  output::StudyTable table;  // in the design's order
  bool cancelled = false;    // then nothing was written
  int assembled = 0;
  int failed = 0;
  std::string csv_path;  // DIR/study.csv
  std::string json_path;
};

// Runs every variant over `options.threads` threads and writes the table. Removes an earlier
// study's DIR/study.csv, DIR/study.json and DIR/variants first, so that nothing stale passes
// for this study's; a cancelled study writes no table. Throws InputError when DIR cannot be made
// or written, std::system_error when a thread cannot be started (the started ones joined).
StudyOutcome RunStudy(const DesignStudy& study, const StudyOptions& options);

// The two ends of RunStudy, for a caller that hands the variants out its own way (over MPI
// ranks, gesim/distributed/distributed_study.h). PrepareStudyFolder makes DIR, refuses a table
// path that cannot be written, removes an earlier study's table and DIR/variants, sets
// outcome's paths and returns the folder under which variant K's results folder goes (K's
// VariantRunOptions::out_dir is that folder / K). Throws InputError.
std::string PrepareStudyFolder(const StudyOptions& options, StudyOutcome* outcome);

// Once every variant ran: removes the variants' working folders (unless kept), gathers `rows`
// into outcome's table, counts them and writes the table. Throws InputError.
void FinishStudy(const DesignStudy& study, const StudyOptions& options,
                 std::vector<output::StudyRow> rows, StudyOutcome* outcome);

// The table of rows gathered in any order (sorted by variant).
output::StudyTable MakeStudyTable(const DesignStudy& study, std::vector<output::StudyRow> rows);

// study.json: the model, the design (variations, design, samples, seed) and every row.
std::string StudyJson(const DesignStudy& study, const output::StudyTable& table);

// Writes DIR/study.csv and DIR/study.json, each atomically. Throws InputError.
void WriteStudyTable(const DesignStudy& study, const output::StudyTable& table,
                     const std::string& dir);

}  // namespace gesim::run

#endif  // GESIM_RUN_DESIGN_STUDY_H_
