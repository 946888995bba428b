// The registry of linear-algebra backends: the rest of gesim chooses a backend by name and asks
// the registry for a solver, never includes a backend's header. A backend whose library was not
// found at build time is not registered; the registry still knows its name and why it is missing
// (for `gesim --version` and `gesim backends`).
#ifndef GESIM_LINALG_BACKEND_REGISTRY_H_
#define GESIM_LINALG_BACKEND_REGISTRY_H_

#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "gesim/core/error.h"
#include "gesim/linalg/batched_lu.h"
#include "gesim/linalg/direct_solve.h"
#include "gesim/linalg/linear_solver.h"

namespace gesim::linalg {

enum class BackendKind { kDense, kSparse };

// "dense" or "sparse".
const char* ToString(BackendKind kind);

struct BackendInfo {
  std::string name;     // "sparse-klu": what models and options name
  std::string library;  // "SuiteSparse KLU"
  std::string version;  // read from the library at run time where it exposes it
  BackendKind kind = BackendKind::kDense;
  std::vector<std::string> devices;  // {"cpu"}
  // Whether SetThreads changes the threads of a call (implicit parallelism). False for a
  // sequential backend, and for one whose threads follow a process-wide BLAS setting only.
  bool thread_control = false;
  std::string description;  // what it is for, one line
  std::function<std::unique_ptr<LinearSolver>()> factory;
  // For GPU backends: makes a solver on GPU `device` (0-based, as the CUDA runtime counts them);
  // `factory` is this at device 0. Null for CPU backends.
  std::function<std::unique_ptr<LinearSolver>(int device)> device_factory = {};
  // Why the backend cannot run on this machine now, or empty when it can; null for backends
  // that always can. A GPU backend is registered whenever it was built, and says "no CUDA
  // device: ..." here on a machine without one (its factory then throws InputError). Calling it
  // may open the CUDA runtime (once per process, milliseconds).
  std::function<std::string()> unavailable = {};
  // For backends that also solve many same-size systems in one call (gpu-batched): makes that
  // interface (batched_lu.h). Null otherwise.
  std::function<std::unique_ptr<BatchedLu>()> batched_factory = {};
  // The backend's library called without gesim, set up on one matrix (direct_solve.h), for the
  // overhead table of `gesim bench solvers`. Null for gesim's own backends and the GPU ones.
  std::function<std::unique_ptr<DirectSolve>(const SparsityPattern& pattern,
                                             std::span<const double> values)>
      direct = {};

  // unavailable() when set, else empty.
  std::string WhyUnavailable() const { return unavailable ? unavailable() : std::string(); }
};

// A backend gesim knows of but this build does not have.
struct MissingBackend {
  std::string name;
  std::string reason;  // "libklu or klu.h not found at build time (install libsuitesparse-dev)"
};

// An unknown backend name (exit code 2 in the CLI: a bad option value).
class UnknownBackendError : public InputError {
 public:
  using InputError::InputError;
};

class BackendRegistry {
 public:
  // The process-wide registry, holding every backend this build was compiled with.
  static BackendRegistry& Instance();

  // Adds a backend (for backends that live outside linalg). Throws InputError when the name is
  // already registered or the factory is empty.
  void Register(BackendInfo info);

  // Registered backends, in registration order (dense-small first).
  const std::vector<BackendInfo>& backends() const { return backends_; }
  // Known backends that are not built, and why.
  const std::vector<MissingBackend>& missing() const { return missing_; }

  // nullptr when `name` is not registered. "auto" (auto_solver.h) is found though it is not in
  // backends(): it is a choice among them, not one more to list or to sweep.
  const BackendInfo* Find(const std::string& name) const;
  // Throws UnknownBackendError naming the registered backends (and, when `name` is a known
  // backend that was not built, why).
  const BackendInfo& Get(const std::string& name) const;
  std::unique_ptr<LinearSolver> Create(const std::string& name) const;
  // On GPU `device` for a backend with a device_factory; the CPU backends ignore it (and
  // device < 0 means "no GPU", as in exec::Schedule::devices()).
  std::unique_ptr<LinearSolver> Create(const std::string& name, int device) const;
  // "dense-small, dense-lapack, sparse-klu, sparse-umfpack".
  std::string Names() const;

 private:
  BackendRegistry();
  // An AutoSolver over the usable backends (dense-small first), GPU ones too when device >= 0.
  std::unique_ptr<LinearSolver> MakeAuto(int device) const;
  std::vector<BackendInfo> backends_;
  BackendInfo auto_;
  std::vector<MissingBackend> missing_;
};

}  // namespace gesim::linalg

#endif  // GESIM_LINALG_BACKEND_REGISTRY_H_
