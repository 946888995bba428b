// Test support: runs a compiled mechanism through its whole motion, recording positions,
// velocities and accelerations of every step, and checks them against each other (constraint
// residual, central finite differences).
#ifndef GESIM_MECHANISMS_TESTING_TRAJECTORY_H_
#define GESIM_MECHANISMS_TESTING_TRAJECTORY_H_

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "gesim/kinematics/simulation.h"
#include "gesim/kinematics/system.h"

namespace gesim::mechanisms::testing {

struct Trajectory {
  double h = 0.0;  // tIncr
  std::vector<double> t;
  std::vector<std::vector<double>> q, v, a;  // [step][coordinate]
  double max_residual = 0.0;                 // max over steps of ConstraintResidual()
};

// Initialise + every step (or the first `steps`); fails the test on the first solver failure.
inline Trajectory Record(const kinematics::System& system, int steps = -1) {
  Trajectory out;
  out.h = system.settings().t_incr.value;
  kinematics::Simulation sim(system);
  kinematics::StepStatus status = sim.Initialise();
  EXPECT_TRUE(status.ok()) << status.Describe(system);
  if (!status.ok()) return out;
  const int n = steps < 0 ? sim.step_count() : std::min(steps, sim.step_count());
  for (int k = 0; k <= n; ++k) {
    if (k > 0) {
      status = sim.Step();
      EXPECT_TRUE(status.ok()) << status.Describe(system);
      if (!status.ok()) return out;
    }
    out.t.push_back(sim.time());
    out.q.emplace_back(sim.positions().begin(), sim.positions().end());
    out.v.emplace_back(sim.velocities().begin(), sim.velocities().end());
    out.a.emplace_back(sim.accelerations().begin(), sim.accelerations().end());
    out.max_residual = std::max(out.max_residual, sim.ConstraintResidual());
  }
  return out;
}

// Central differences of the recorded solutions, all O(h^2):
//   q'  against (q(t+h) - q(t-h)) / 2h            error h^2/6 q'''
//   q'' against (q'(t+h) - q'(t-h)) / 2h          error h^2/6 q''''
//   q'' against (q(t+h) - 2 q(t) + q(t-h)) / h^2  error h^2/12 q''''
// Each bound takes the largest |q'''| or |q''''| within two steps, estimated from the recorded
// (exact) accelerations, plus the rounding of the differenced quantity divided by h or h^2.
// Newton stops once |Phi| <= the residual tolerance (1e-10), so positions carry errors of
// ~1e-10 that the second difference amplifies by 1/h^2: that check is the coarse one, the
// difference of the velocities the sharp one.
inline void ExpectFiniteDifferencesAgree(const kinematics::System& system, const Trajectory& tr) {
  const size_t steps = tr.q.size();
  ASSERT_GE(steps, 7u) << "too few steps for finite differences";
  const double h = tr.h;
  std::vector<double> jerk(steps), snap(steps);
  for (size_t j = 0; j < system.coordinates().size(); ++j) {
    if (system.coordinates()[j].fixed) continue;
    double qmax = 0.0, vmax = 0.0;
    for (size_t k = 1; k + 1 < steps; ++k) {
      jerk[k] = std::abs(tr.a[k + 1][j] - tr.a[k - 1][j]) / (2.0 * h);
      snap[k] = std::abs(tr.a[k + 1][j] - 2.0 * tr.a[k][j] + tr.a[k - 1][j]) / (h * h);
      qmax = std::max(qmax, std::abs(tr.q[k][j]));
      vmax = std::max(vmax, std::abs(tr.v[k][j]));
    }
    jerk[0] = jerk[1];
    snap[0] = snap[1];
    jerk[steps - 1] = jerk[steps - 2];
    snap[steps - 1] = snap[steps - 2];
    const double q_noise = 2e-10 * (1.0 + qmax), v_noise = 1e-9 * (1.0 + vmax);
    const std::string& name = system.coordinates()[j].name;
    for (size_t k = 1; k + 1 < steps; ++k) {
      const size_t lo = k < 2 ? 0 : k - 2, hi = std::min(steps - 1, k + 2);
      const double local_jerk = *std::max_element(jerk.begin() + lo, jerk.begin() + hi + 1);
      const double local_snap = *std::max_element(snap.begin() + lo, snap.begin() + hi + 1);
      const double tol_v = 1.25 * h * h / 6.0 * local_jerk + q_noise / h;
      const double tol_a = 1.25 * h * h / 6.0 * local_snap + v_noise / h;
      const double tol_a2 = 1.25 * h * h / 12.0 * local_snap + 4.0 * q_noise / (h * h);
      const double fd_v = (tr.q[k + 1][j] - tr.q[k - 1][j]) / (2.0 * h);
      const double fd_a = (tr.v[k + 1][j] - tr.v[k - 1][j]) / (2.0 * h);
      const double fd_a2 = (tr.q[k + 1][j] - 2.0 * tr.q[k][j] + tr.q[k - 1][j]) / (h * h);
      ASSERT_NEAR(tr.v[k][j], fd_v, tol_v) << name << " at t = " << tr.t[k];
      ASSERT_NEAR(tr.a[k][j], fd_a, tol_a) << name << " at t = " << tr.t[k];
      ASSERT_NEAR(tr.a[k][j], fd_a2, tol_a2) << name << " at t = " << tr.t[k];
    }
  }
}

}  // namespace gesim::mechanisms::testing

#endif  // GESIM_MECHANISMS_TESTING_TRAJECTORY_H_
