#pragma once
// Ceres on a bounded parameter block, with the bounds handled as an active set.
// Ceres projects each step onto the box: a parameter whose unconstrained optimum lies
// outside it (a damping the data would make negative) is clipped at every step, the
// Gauss–Newton model then overstates every decrease (step quality 0.01–0.15) and the
// solve creeps for dozens of iterations, stopping by the function tolerance short of
// the constrained optimum. Here a parameter that sits on its bound is held there and the
// rest solved freely (a few iterations); a held one whose gradient points into the box
// is released and the solve repeated, so the result is the constrained optimum.
#include <ceres/ceres.h>

#include <string>

#include "biped/identify/fit_parameters.h"

namespace biped::identify {

struct BoundedSolve {
  ceres::Solver::Summary summary;  // the last solve (its termination is the result's)
  std::string report;              // every solve's FullReport, in order
  int solves = 0;                  // Ceres solves run
  int held = 0;                    // parameters held on a bound in the end
};

// Solves `problem` over its parameter block `x` (ps.size() values, the bounds set by
// ps.setBounds) with `options` (its callbacks kept), holding parameters that reach a
// bound (ceres::SubsetManifold) and releasing them by the sign of the cost's gradient.
// Other parameter blocks of the problem are solved as given. The problem's manifold on
// `x` is removed again before returning. `title` heads each solve's report.
BoundedSolve solveBounded(ceres::Problem& problem, double* x, const ParameterSet& ps,
                          const ceres::Solver::Options& options, const std::string& title);

}  // namespace biped::identify
