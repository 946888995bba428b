#include "gesim/linalg/backend_registry.h"

#include <utility>

#include "gesim/core/version.h"
#include "gesim/linalg/dense_lu.h"
#ifdef GESIM_HAVE_KLU
#include "gesim/linalg/klu_solver.h"
#endif
#ifdef GESIM_HAVE_UMFPACK
#include "gesim/linalg/umfpack_solver.h"
#endif
#ifdef GESIM_HAVE_LAPACK
#include "gesim/linalg/lapack_lu.h"
#endif
#ifdef GESIM_HAVE_BLIS
#include "gesim/linalg/blis_lu.h"
#endif

namespace gesim::linalg {

const char* ToString(BackendKind kind) { return kind == BackendKind::kDense ? "dense" : "sparse"; }

BackendRegistry& BackendRegistry::Instance() {
  static BackendRegistry registry;
  return registry;
}

BackendRegistry::BackendRegistry() {
  Register({.name = "dense-small",
            .library = "gesim dense LU",
            .version = kVersion,
            .kind = BackendKind::kDense,
            .devices = {"cpu"},
            .thread_control = false,
            .description = "LU with partial pivoting for small groups (n up to a few tens), "
                           "replaying the recorded pivot order; no allocation after Analyse",
            .factory = [] { return std::make_unique<DenseLu>(); }});
#ifdef GESIM_HAVE_LAPACK
  Register({.name = "dense-lapack",
            .library = "LAPACK dgetrf/dgetrs",
            .version = LapackLu::LibraryVersion(),
            .kind = BackendKind::kDense,
            .devices = {"cpu"},
            .thread_control = false,
            .description = "LAPACK LU on the system BLAS, for large dense groups (the paper's "
                           "LAPACK role)",
            .factory = [] { return std::make_unique<LapackLu>(); }});
#else
  missing_.push_back({"dense-lapack", GESIM_LAPACK_MISSING});
#endif
#ifdef GESIM_HAVE_BLIS
  Register({.name = "dense-blis",
            .library = "BLIS typed API (bli_dgemm_ex, bli_dtrsm_ex)",
            .version = BlisLu::LibraryVersion(),
            .kind = BackendKind::kDense,
            .devices = {"cpu"},
            .thread_control = true,
            .description = "blocked LU on BLIS with per-call threads that also run inside "
                           "OpenMP parallel regions (nested E x I), for large dense groups",
            .factory = [] { return std::make_unique<BlisLu>(); }});
#else
  missing_.push_back({"dense-blis", GESIM_BLIS_MISSING});
#endif
#ifdef GESIM_HAVE_KLU
  Register({.name = "sparse-klu",
            .library = "SuiteSparse KLU",
            .version = KluSolver::LibraryVersion(),
            .kind = BackendKind::kSparse,
            .devices = {"cpu"},
            .thread_control = false,
            .description = "sequential sparse LU with refactorisation in the pivot order of the "
                           "last full factorisation (the paper's MA27 role)",
            .factory = [] { return std::make_unique<KluSolver>(); }});
#else
  missing_.push_back({"sparse-klu", GESIM_KLU_MISSING});
#endif
#ifdef GESIM_HAVE_UMFPACK
  Register({.name = "sparse-umfpack",
            .library = "SuiteSparse UMFPACK",
            .version = UmfpackSolver::LibraryVersion(),
            .kind = BackendKind::kSparse,
            .devices = {"cpu"},
            .thread_control = false,
            .description = "multifrontal sparse LU on BLAS, symbolic analysis reused, for large "
                           "sparse groups (the paper's PARDISO role)",
            .factory = [] { return std::make_unique<UmfpackSolver>(); }});
#else
  missing_.push_back({"sparse-umfpack", GESIM_UMFPACK_MISSING});
#endif
  // Backends of issue 3 that are not written yet.
  const char* kNotYet = "not implemented yet (issue 3)";
  missing_.push_back({"sparse-mumps", kNotYet});
  missing_.push_back({"gpu-dense", kNotYet});
  missing_.push_back({"gpu-batched", kNotYet});
}

void BackendRegistry::Register(BackendInfo info) {
  if (!info.factory)
    throw InputError("backend registry: backend '" + info.name + "' has no factory");
  if (Find(info.name) != nullptr) {
    throw InputError("backend registry: backend '" + info.name + "' is registered twice");
  }
  std::erase_if(missing_, [&](const MissingBackend& m) { return m.name == info.name; });
  backends_.push_back(std::move(info));
}

const BackendInfo* BackendRegistry::Find(const std::string& name) const {
  for (const auto& b : backends_) {
    if (b.name == name) return &b;
  }
  return nullptr;
}

const BackendInfo& BackendRegistry::Get(const std::string& name) const {
  if (const BackendInfo* b = Find(name)) return *b;
  std::string message = "unknown linear-algebra backend '" + name + "'";
  for (const auto& m : missing_) {
    if (m.name == name) message += " (known but not built: " + m.reason + ")";
  }
  message += "; the backends of this build are: " + Names();
  throw UnknownBackendError(message);
}

std::unique_ptr<LinearSolver> BackendRegistry::Create(const std::string& name) const {
  return Get(name).factory();
}

std::string BackendRegistry::Names() const {
  std::string names;
  for (const auto& b : backends_) names += (names.empty() ? "" : ", ") + b.name;
  return names;
}

}  // namespace gesim::linalg
