// The proof that implicit threads run inside explicit threads (DESIGN.md section 4): E OpenMP
// threads each factorise their own 300 x 300 matrix with dense-blis set to I threads, and the
// test watches the operating system's accounting, not BLIS's: the process's CPU time beside the
// callers' own, and how many threads the process has while the calls run. If BLIS ran each call
// on its calling thread only (the OpenBLAS-openmp trap), no thread other than the E callers
// would work, and the test fails; the I = 1 case is the control showing that the observation
// tells the two apart. Process CPU time is used because libgomp may end a nested team with its
// region, taking the thread's /proc entry with it. CPU time, not wall time, so the test holds on
// a 2-core machine with E x I > cores.
#include <dirent.h>
#include <dlfcn.h>
#include <gtest/gtest.h>
#include <omp.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <map>
#include <memory>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "gesim/linalg/backend_registry.h"

namespace gesim::linalg {
namespace {

constexpr int kSize = 300;
constexpr double kCallerCpuSeconds = 0.4;  // CPU each caller spends in the calls (40 ticks)

// utime + stime (clock ticks) of every thread of this process, from /proc/self/task/*/stat.
std::map<long, long> ThreadTicks() {
  std::map<long, long> ticks;
  DIR* dir = opendir("/proc/self/task");
  if (dir == nullptr) return ticks;
  while (dirent* e = readdir(dir)) {
    if (e->d_name[0] == '.') continue;
    std::ifstream in(std::string("/proc/self/task/") + e->d_name + "/stat");
    std::string line;
    if (!std::getline(in, line)) continue;
    // Fields after the command name in parentheses: state is field 3, utime 14, stime 15.
    std::istringstream rest(line.substr(line.rfind(')') + 2));
    std::vector<std::string> f;
    std::string token;
    while (rest >> token) f.push_back(token);
    if (f.size() < 13) continue;
    ticks[std::stol(e->d_name)] = std::stol(f[11]) + std::stol(f[12]);
  }
  closedir(dir);
  return ticks;
}

double CpuSeconds(clockid_t clock) {
  timespec t{};
  clock_gettime(clock, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

SparsityPattern Full(int n) {
  SparsityPattern p;
  p.rows = p.cols = n;
  for (int j = 0; j <= n; ++j) p.column_starts.push_back(j * n);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) p.row_indices.push_back(i);
  }
  return p;
}

struct Observation {
  std::vector<long> callers;         // OS thread ids of the E explicit threads
  std::vector<double> caller_cpu;    // CPU seconds each caller spent in its calls
  std::map<long, double> other_cpu;  // CPU seconds of every other thread meanwhile
  int threads_during = 0;            // most threads of the process seen while the calls ran
  double max_residual = 0.0;         // ||Ax - b||_inf / (||A||_inf ||x||_inf), worst call
  double process_cpu = 0.0;          // CPU seconds of the whole process meanwhile, exited
                                     // threads included (a nested team may not outlive a call)
};

Observation RunConcurrent(int explicit_threads, int implicit_threads) {
  Observation obs;
  obs.callers.assign(explicit_threads, 0);
  obs.caller_cpu.assign(explicit_threads, 0.0);
  std::vector<double> residual(explicit_threads, 0.0);
  std::map<long, long> before, after;
  const SparsityPattern pattern = Full(kSize);
  // Nested teams may live only as long as one call, so the threads are counted while the calls
  // run, by a sampler outside OpenMP.
  std::atomic<bool> sampling{true};
  std::atomic<int> most_threads{0};
  double sampler_cpu = 0.0;  // written by the sampler before it ends, read after join
  std::thread sampler([&] {
    const double start = CpuSeconds(CLOCK_THREAD_CPUTIME_ID);
    while (sampling.load()) {
      const int now = static_cast<int>(ThreadTicks().size());
      if (now > most_threads.load()) most_threads.store(now);
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    sampler_cpu = CpuSeconds(CLOCK_THREAD_CPUTIME_ID) - start;
  });
#pragma omp parallel num_threads(explicit_threads)
  {
    const int t = omp_get_thread_num();
    obs.callers[t] = static_cast<long>(syscall(SYS_gettid));
    std::mt19937 rng(100u + static_cast<unsigned>(t));
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::vector<double> a(static_cast<size_t>(kSize) * kSize);
    for (double& v : a) v = u(rng);
    for (int i = 0; i < kSize; ++i) a[static_cast<size_t>(i) * kSize + i] += kSize;
    std::unique_ptr<LinearSolver> solver = BackendRegistry::Instance().Create("dense-blis");
    solver->SetThreads(implicit_threads);
    solver->Analyse(pattern);
    solver->Factorise(a);  // warm-up: BLIS's buffers and the nested thread team exist now
#pragma omp barrier
#pragma omp single
    {
      before = ThreadTicks();
      obs.process_cpu = -CpuSeconds(CLOCK_PROCESS_CPUTIME_ID);
    }
    const double start = CpuSeconds(CLOCK_THREAD_CPUTIME_ID);
    std::vector<double> x(kSize);
    int calls = 0;
    double spent = 0.0;
    do {
      solver->Factorise(a);
      std::fill(x.begin(), x.end(), 1.0);
      solver->Solve(x);
      ++calls;
      spent = CpuSeconds(CLOCK_THREAD_CPUTIME_ID) - start;
    } while (spent < kCallerCpuSeconds && calls < 5000);
    obs.caller_cpu[t] = spent;
    // residual of the last solve: b = 1
    double rmax = 0.0, amax = 0.0, xmax = 0.0;
    for (int i = 0; i < kSize; ++i) {
      double s = -1.0, row = 0.0;
      for (int j = 0; j < kSize; ++j) {
        s += a[static_cast<size_t>(j) * kSize + i] * x[j];
        row += std::abs(a[static_cast<size_t>(j) * kSize + i]);
      }
      rmax = std::max(rmax, std::abs(s));
      amax = std::max(amax, row);
      xmax = std::max(xmax, std::abs(x[i]));
    }
    residual[t] = rmax / (amax * xmax);
#pragma omp barrier
#pragma omp single
    {
      after = ThreadTicks();
      obs.process_cpu += CpuSeconds(CLOCK_PROCESS_CPUTIME_ID);
    }
  }
  const double tick = 1.0 / static_cast<double>(sysconf(_SC_CLK_TCK));
  const std::set<long> callers(obs.callers.begin(), obs.callers.end());
  sampling.store(false);
  sampler.join();
  obs.threads_during = most_threads.load() - 1;  // the sampler itself does not count
  obs.process_cpu -= sampler_cpu;                // nor does its CPU time
  for (const auto& [tid, ticks] : after) {
    if (callers.count(tid) != 0) continue;
    const auto b = before.find(tid);
    const long delta = ticks - (b == before.end() ? 0 : b->second);
    obs.other_cpu[tid] = static_cast<double>(delta) * tick;
  }
  obs.max_residual = *std::max_element(residual.begin(), residual.end());
  return obs;
}

double Sum(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return s;
}

// CPU seconds of every thread but the callers: the whole process's CPU time (which keeps the
// time of threads that have exited: libgomp may end a nested team with its region) minus the
// callers' own.
double OtherCpu(const Observation& obs) {
  double callers = 0.0;
  for (double c : obs.caller_cpu) callers += c;
  return std::max(0.0, obs.process_cpu - callers);
}

// E = 2 explicit threads x I = 2 implicit threads: four threads working, two of them not the
// callers, and the non-callers together doing a real share of the work. The panel
// factorisation runs on the caller alone, so the helpers do less than the callers; 0.4 leaves
// room for that while being far from the control's zero.
TEST(NestedThreads, TwoExplicitTimesTwoImplicitThreadsAllWork) {
  ASSERT_NE(BackendRegistry::Instance().Find("dense-blis"), nullptr);
  const Observation obs = RunConcurrent(2, 2);
  const double callers = Sum(obs.caller_cpu);
  const double others = OtherCpu(obs);
  RecordProperty("caller_cpu_s", std::to_string(callers));
  RecordProperty("other_cpu_s", std::to_string(others));
  EXPECT_GE(obs.threads_during, 2 * 2) << "fewer OS threads than E x I";
  EXPECT_GE(others, 0.4 * callers)
      << "the implicit threads did too little: callers " << callers << " s, others " << others
      << " s (a one-thread call gives about 0)";
  EXPECT_LT(obs.max_residual, 1e-13);
}

// The control: I = 1 in the same set-up. No thread but the callers works; if this failed, the
// observation above would prove nothing.
TEST(NestedThreads, OneImplicitThreadLeavesNoHelperWorking) {
  const Observation obs = RunConcurrent(2, 1);
  const double callers = Sum(obs.caller_cpu);
  const double others = OtherCpu(obs);
  EXPECT_LT(others, 0.1 * callers) << "callers " << callers << " s, others " << others << " s";
  EXPECT_LT(obs.max_residual, 1e-13);
}

// The trap of DESIGN.md section 4 is avoided by construction: dense-blis calls BLIS's own API,
// and the symbol it calls lives in libblis (not in whatever libblas.so.3 is: reference BLAS,
// OpenBLAS or BLIS's BLAS layer).
TEST(NestedThreads, DenseBlisCallsLibblisItself) {
  void* symbol = dlsym(RTLD_DEFAULT, "bli_dgemm_ex");
  ASSERT_NE(symbol, nullptr) << "bli_dgemm_ex is not loaded";
  Dl_info info{};
  ASSERT_NE(dladdr(symbol, &info), 0);
  const std::string file = info.dli_fname != nullptr ? info.dli_fname : "";
  EXPECT_NE(file.find("libblis"), std::string::npos) << file;
  EXPECT_EQ(file.find("openblas"), std::string::npos) << file;
}

}  // namespace
}  // namespace gesim::linalg
