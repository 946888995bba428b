#include "gesim/linalg/backend_registry.h"

#include <algorithm>
#include <utility>
#include <vector>

#include "gesim/core/text.h"
#include "gesim/core/version.h"
#include "gesim/linalg/auto_solver.h"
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
#ifdef GESIM_HAVE_MUMPS
#include "gesim/linalg/mumps_solver.h"
#endif
#ifdef GESIM_HAVE_CUDA
#include "gesim/linalg/batched_lu_solver.h"
#include "gesim/linalg/cuda_batched_lu.h"
#include "gesim/linalg/cuda_dense_lu.h"
#include "gesim/linalg/cuda_device.h"
#include "gesim/linalg/cuda_library.h"
#endif

namespace gesim::linalg {

#ifdef GESIM_HAVE_CUDA
namespace {
// A per-group solver on a batched backend (a batch of one).
template <class Batched>
std::unique_ptr<LinearSolver> MakeBatchedLuSolver(int device = 0) {
  return std::make_unique<BatchedLuSolver>(std::make_unique<Batched>(device));
}
}  // namespace
#endif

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
            .factory = [] { return std::make_unique<LapackLu>(); },
            .direct = MakeLapackDirect});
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
            .factory = [] { return std::make_unique<KluSolver>(); },
            .direct = MakeKluDirect});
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
            .factory = [] { return std::make_unique<UmfpackSolver>(); },
            .direct = MakeUmfpackDirect});
#else
  missing_.push_back({"sparse-umfpack", GESIM_UMFPACK_MISSING});
#endif
#ifdef GESIM_HAVE_MUMPS
  Register({.name = "sparse-mumps",
            .library = "MUMPS (sequential)",
            .version = MumpsSolver::LibraryVersion(),
            .kind = BackendKind::kSparse,
            .devices = {"cpu"},
            // This MUMPS build has no OpenMP: its only threads are the BLAS's, a process-wide
            // setting that one call cannot change.
            .thread_control = false,
            .description = "multifrontal sparse LU, analysis once, threshold pivoting, for "
                           "large sparse groups; calls serialised process-wide (MUMPS instances "
                           "share state)",
            .factory = [] { return std::make_unique<MumpsSolver>(); },
            .direct = MakeMumpsDirect});
#else
  missing_.push_back({"sparse-mumps", GESIM_MUMPS_MISSING});
#endif
#ifdef GESIM_HAVE_CUDA
  // Registered whenever CUDA was found at build time; the device is looked for at run time
  // (WhyUnavailable), and neither this constructor nor the version string opens a CUDA library.
  const auto no_device = [] { return cuda::NoDeviceReason(); };
  using Interface = CudaDenseLu::Interface;
  Register(
      {.name = "gpu-dense",
       .library = "cuSOLVER cusolverDnDgetrf/cusolverDnDgetrs",
       .version = cuda::BuildToolkitVersion(),
       .kind = BackendKind::kDense,
       .devices = {"gpu"},
       .thread_control = false,
       .description = "dense LU on an NVIDIA GPU, matrix, factors and right-hand sides kept "
                      "on the device (the paper's MAGMA role, GPU interface)",
       .factory = [] { return std::make_unique<CudaDenseLu>(Interface::kDevice); },
       .device_factory =
           [](int device) { return std::make_unique<CudaDenseLu>(Interface::kDevice, device); },
       .unavailable = no_device});
  Register(
      {.name = "gpu-dense-host",
       .library = "cuSOLVER cusolverDnDgetrf, gesim triangular solves",
       .version = cuda::BuildToolkitVersion(),
       .kind = BackendKind::kDense,
       .devices = {"gpu"},
       .thread_control = false,
       .description = "dense LU factorised on an NVIDIA GPU and solved on the CPU (the "
                      "paper's MAGMA role, CPU interface)",
       .factory = [] { return std::make_unique<CudaDenseLu>(Interface::kHostSolve); },
       .device_factory =
           [](int device) { return std::make_unique<CudaDenseLu>(Interface::kHostSolve, device); },
       .unavailable = no_device});
  Register({.name = "gpu-batched",
            .library = "cuBLAS cublasDgetrfBatched/cublasDgetrsBatched",
            .version = cuda::BuildToolkitVersion(),
            .kind = BackendKind::kDense,
            .devices = {"gpu"},
            .thread_control = false,
            .description = "batched LU of many same-size small groups in one GPU call "
                           "(batched_factory); per group, a batch of one",
            .factory = [] { return MakeBatchedLuSolver<CudaBatchedLu>(); },
            .device_factory = [](int device) { return MakeBatchedLuSolver<CudaBatchedLu>(device); },
            .unavailable = no_device,
            .batched_factory = [] { return std::make_unique<CudaBatchedLu>(); }});
#else
  missing_.push_back({"gpu-dense", GESIM_CUDA_MISSING});
  missing_.push_back({"gpu-dense-host", GESIM_CUDA_MISSING});
  missing_.push_back({"gpu-batched", GESIM_CUDA_MISSING});
#endif
  bool any_thread_control = false;
  for (const auto& b : backends_) any_thread_control = any_thread_control || b.thread_control;
  auto_ = {.name = kAutoBackend,
           .library = "gesim (calibrates the other backends)",
           .version = kVersion,
           .kind = BackendKind::kDense,
           .devices = {"cpu"},
           .thread_control = any_thread_control,
           .description =
               "per group: dense-small when small, else the fastest backend on the "
               "group's own Jacobian (a calibration at the start of the run)",
           .factory = [this] { return MakeAuto(-1); },
           .device_factory = [this](int device) { return MakeAuto(device); }};
}

std::unique_ptr<LinearSolver> BackendRegistry::MakeAuto(int device) const {
  std::vector<AutoCandidate> candidates;
  for (const auto& b : backends_) {
    const bool cpu = std::find(b.devices.begin(), b.devices.end(), "cpu") != b.devices.end();
    const bool gpu = std::find(b.devices.begin(), b.devices.end(), "gpu") != b.devices.end();
    // GPU backends only for a group the schedule gave a device; their host-solve twins and the
    // batched interface are other ways to reach the same kernels.
    if (!cpu && !(gpu && device >= 0 && b.device_factory && !b.batched_factory &&
                  !b.name.ends_with("-host"))) {
      continue;
    }
    if (!b.WhyUnavailable().empty()) continue;
    if (cpu) {
      candidates.push_back({b.name, b.factory});
    } else {
      candidates.push_back({b.name, [f = b.device_factory, device] { return f(device); }});
    }
  }
  return std::make_unique<AutoSolver>(std::move(candidates));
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
  if (name == auto_.name) return &auto_;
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

std::unique_ptr<LinearSolver> BackendRegistry::Create(const std::string& name, int device) const {
  const BackendInfo& info = Get(name);
  return device >= 0 && info.device_factory ? info.device_factory(device) : info.factory();
}

std::string BackendRegistry::Names() const {
  std::vector<std::string> names;
  for (const auto& b : backends_) names.push_back(b.name);
  return Join(names);
}

}  // namespace gesim::linalg
