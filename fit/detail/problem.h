#pragma once
// Building blocks shared by fit_pose and fit_track: the per-pose terms of one parameter block.

#include <ceres/ceres.h>

#include <vector>

#include "fit/fit_pose.h"

namespace oris::fit::detail {

//! Adds the dimension, contour, interpenetration, symmetry and regulariser terms of one pose
//! on parameter block `c` (kParamCount values) and sets its bounds. Returns whether the symmetry
//! prior was applied.
bool add_pose_terms(ceres::Problem& problem,
                    const LipModel& model,
                    const FitTarget& target,
                    const FitOptions& options,
                    double* c);

//! Solver options for small dense problems (one pose).
ceres::Solver::Options pose_solver_options(const FitOptions& options);

//! Solver options run to tight tolerances (1e-12), silent, dense QR: calibration, fit_shape.
inline ceres::Solver::Options tight_solver_options(int max_iterations) {
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::DENSE_QR;
    so.max_num_iterations = max_iterations;
    so.function_tolerance = 1e-12;
    so.gradient_tolerance = 1e-12;
    so.parameter_tolerance = 1e-12;
    so.logging_type = ceres::SILENT;
    return so;
}

//! A neighbouring frame's contractions the pose is pulled toward: weight * (c - c_anchor).
struct Anchor {
    const double* c;
    double weight;
};

//! Solves one pose from `c` (already inside the bounds), with optional anchors; fills the
//! solver part of `report` (usable, costs, iterations, message, symmetric).
void solve_pose(const LipModel& model,
                const FitTarget& target,
                const FitOptions& options,
                const std::vector<Anchor>& anchors,
                double* c,
                FitReport& report);

//! Fills the residual part of a report from a solved pose.
void fill_residuals(const LipModel& model,
                    const LipDimensions& target_mm,
                    const double* c,
                    double reach_tolerance_mm,
                    FitReport& report);

}  // namespace oris::fit::detail
