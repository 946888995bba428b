// gpu-dense and gpu-dense-host on a device (ctest label "gpu"). Without a CUDA device every test
// is skipped with the reason; the conformance suite runs the same backends through the registry.
#include "gesim/linalg/cuda_dense_lu.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "gesim/core/error.h"
#include "gesim/linalg/backend_registry.h"
#include "gesim/linalg/cuda_device.h"

namespace gesim::linalg {
namespace {

using Interface = CudaDenseLu::Interface;

class CudaDenseLuTest : public ::testing::TestWithParam<Interface> {
 protected:
  void SetUp() override {
    if (const std::string why = cuda::NoDeviceReason(); !why.empty()) GTEST_SKIP() << why;
  }
};

// A pattern keeping entry (i, j) with probability `density`, the diagonal always.
SparsityPattern Pattern(int n, double density, std::mt19937& rng) {
  std::bernoulli_distribution keep(density);
  SparsityPattern p;
  p.rows = p.cols = n;
  p.column_starts.push_back(0);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      if (i == j || keep(rng)) p.row_indices.push_back(i);
    }
    p.column_starts.push_back(static_cast<int>(p.row_indices.size()));
  }
  return p;
}

std::vector<double> Values(const SparsityPattern& p, std::mt19937& rng, Eigen::MatrixXd* dense) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> v(p.nonzeros());
  *dense = Eigen::MatrixXd::Zero(p.rows, p.cols);
  for (int j = 0; j < p.cols; ++j) {
    for (int k = p.column_starts[j]; k < p.column_starts[j + 1]; ++k) {
      v[k] = u(rng) + (p.row_indices[k] == j ? 2.0 : 0.0);
      (*dense)(p.row_indices[k], j) = v[k];
    }
  }
  return v;
}

TEST_P(CudaDenseLuTest, SolvesDenseAndSparsePatternsLikeEigen) {
  std::mt19937 rng(1);
  for (int n : {1, 5, 64, 300}) {
    for (double density : {0.1, 1.0}) {
      SCOPED_TRACE("n = " + std::to_string(n) + ", density " + std::to_string(density));
      const auto p = Pattern(n, density, rng);
      Eigen::MatrixXd a;
      const auto values = Values(p, rng, &a);
      CudaDenseLu lu(GetParam());
      lu.Analyse(p);
      lu.Factorise(values);
      EXPECT_EQ(lu.DeterminantSign(), a.determinant() > 0 ? 1 : -1);
      const Eigen::VectorXd b = Eigen::VectorXd::Random(n);
      std::vector<double> x(b.data(), b.data() + n);
      lu.Solve(x);
      const Eigen::VectorXd ref = a.partialPivLu().solve(b);
      for (int i = 0; i < n; ++i) EXPECT_NEAR(x[i], ref(i), 1e-10 * ref.cwiseAbs().maxCoeff());
    }
  }
}

TEST_P(CudaDenseLuTest, SolvesMoreRightHandSidesThanOneDeviceCallHolds) {
  std::mt19937 rng(2);
  const int n = 40, count = 2 * CudaDenseLu::kDefaultRhsCapacity + 3;
  const auto p = Pattern(n, 1.0, rng);
  Eigen::MatrixXd a;
  const auto values = Values(p, rng, &a);
  CudaDenseLu lu(GetParam());
  lu.Analyse(p);
  lu.Factorise(values);
  const Eigen::MatrixXd b = Eigen::MatrixXd::Random(n, count);
  std::vector<double> x(b.data(), b.data() + b.size());
  lu.Solve(x, count);
  const Eigen::MatrixXd ref = a.partialPivLu().solve(b);
  for (int k = 0; k < n * count; ++k) EXPECT_NEAR(x[k], ref.data()[k], 1e-11);
}

TEST_P(CudaDenseLuTest, RefactorisesAndDetectsSingularMatrices) {
  std::mt19937 rng(3);
  const int n = 30;
  const auto p = Pattern(n, 1.0, rng);
  CudaDenseLu lu(GetParam());
  lu.Analyse(p);
  for (int round = 0; round < 5; ++round) {
    Eigen::MatrixXd a;
    const auto values = Values(p, rng, &a);
    lu.Factorise(values);
    std::vector<double> x(n, 1.0);
    lu.Solve(x);
    const Eigen::VectorXd ref = a.partialPivLu().solve(Eigen::VectorXd::Ones(n));
    for (int i = 0; i < n; ++i) EXPECT_NEAR(x[i], ref(i), 1e-11);
  }
  Eigen::MatrixXd a;
  auto values = Values(p, rng, &a);
  for (int j = 0; j < n; ++j) values[j * n + 7] = values[j * n + 2];  // row 7 = row 2
  try {
    lu.Factorise(values);
    ADD_FAILURE() << "no SingularMatrixError";
  } catch (const SingularMatrixError& e) {
    EXPECT_GE(e.pivot(), 0);
    EXPECT_LT(e.pivot(), n);
    EXPECT_LT(e.rcond(), 1e-10);
  }
  std::vector<double> b(n, 1.0);
  EXPECT_THROW(lu.Solve(b), DimensionError);
}

TEST_P(CudaDenseLuTest, NamesItsInterface) {
  CudaDenseLu lu(GetParam());
  EXPECT_EQ(lu.name(), GetParam() == Interface::kDevice ? "gpu-dense" : "gpu-dense-host");
  EXPECT_EQ(lu.interface(), GetParam());
  EXPECT_THROW({ CudaDenseLu other(GetParam(), cuda::DeviceCount()); }, InputError);
}

TEST(CudaDenseLu, BothInterfacesGiveTheSameSolution) {
  if (const std::string why = cuda::NoDeviceReason(); !why.empty()) GTEST_SKIP() << why;
  std::mt19937 rng(4);
  const auto p = Pattern(200, 0.3, rng);
  Eigen::MatrixXd a;
  const auto values = Values(p, rng, &a);
  CudaDenseLu device(Interface::kDevice), host(Interface::kHostSolve);
  device.Analyse(p);
  host.Analyse(p);
  device.Factorise(values);
  host.Factorise(values);
  EXPECT_EQ(device.DeterminantSign(), host.DeterminantSign());
  std::vector<double> x(200, 1.0), y(200, 1.0);
  device.Solve(x);
  host.Solve(y);
  for (int i = 0; i < 200; ++i) EXPECT_NEAR(x[i], y[i], 1e-12 * std::max(1.0, std::abs(x[i])));
}

// The executor hands each GPU group the device its schedule gives it (Schedule::devices());
// the registry must build the solver there, on every device, and it must solve there.
TEST(CudaDenseLu, TheRegistryBuildsOnTheDeviceAsked) {
  if (const std::string why = cuda::NoDeviceReason(); !why.empty()) GTEST_SKIP() << why;
  const int devices = cuda::DeviceCount();
  std::mt19937 rng(5);
  const auto p = Pattern(50, 0.3, rng);
  Eigen::MatrixXd a;
  const auto values = Values(p, rng, &a);
  for (int d = 0; d < devices; ++d) {
    for (const char* name : {"gpu-dense", "gpu-dense-host"}) {
      SCOPED_TRACE(std::string(name) + " on device " + std::to_string(d));
      auto solver = BackendRegistry::Instance().Create(name, d);
      auto* lu = dynamic_cast<CudaDenseLu*>(solver.get());
      ASSERT_NE(lu, nullptr);
      EXPECT_EQ(lu->device(), d);
      lu->Analyse(p);
      lu->Factorise(values);
      std::vector<double> x(50, 1.0);
      lu->Solve(x);
      const Eigen::VectorXd r =
          a * Eigen::Map<Eigen::VectorXd>(x.data(), 50) - Eigen::VectorXd::Ones(50);
      EXPECT_LT(r.lpNorm<Eigen::Infinity>(), 1e-10);
    }
  }
  if (devices < 2) {
    GTEST_SKIP() << "devices 0.." << devices - 1
                 << " checked; a second CUDA device is needed for the G > 1 split";
  }
}

std::string InterfaceName(const ::testing::TestParamInfo<Interface>& param) {
  return param.param == Interface::kDevice ? "Device" : "HostSolve";
}

INSTANTIATE_TEST_SUITE_P(Interfaces, CudaDenseLuTest,
                         ::testing::Values(Interface::kDevice, Interface::kHostSolve),
                         InterfaceName);

}  // namespace
}  // namespace gesim::linalg
