// Identifiability and the unscaled covariance by our own SVD of the column-scaled Jacobian
// (Eigen JacobiSVD, not ceres::Covariance): a rank-deficient Jacobian is a result to report,
// not a failure.
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>

#include "least_squares_internal.hpp"

namespace wheelset::optimiser::detail {

Uncertainty analyseJacobian(const Eigen::MatrixXd& jacobian, const Eigen::VectorXd& column_unit,
                            double threshold, double null_space_tolerance) {
  const Eigen::Index n = jacobian.cols();
  Uncertainty u;
  u.identifiable.assign(static_cast<std::size_t>(n), false);
  u.singular_values.assign(static_cast<std::size_t>(n), 0.0);
  u.unscaled = Eigen::MatrixXd::Zero(n, n);
  // Columns in units of each parameter's typical size: singular values then compare relative
  // sensitivities, and the threshold means the same whatever units the caller chose.
  const Eigen::MatrixXd scaled = jacobian * column_unit.asDiagonal();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(scaled, Eigen::ComputeFullV);
  const Eigen::VectorXd& s = svd.singularValues();  // min(m, n), descending
  const Eigen::MatrixXd& v = svd.matrixV();          // n x n: the rest are null directions
  const double largest = s.size() > 0 ? s(0) : 0.0;
  for (Eigen::Index k = 0; k < s.size(); ++k) {
    u.singular_values[static_cast<std::size_t>(k)] = s(k);
    if (largest > 0 && s(k) >= threshold * largest) u.rank = static_cast<std::size_t>(k) + 1;
  }
  const auto r = static_cast<Eigen::Index>(u.rank);
  for (Eigen::Index i = 0; i < n; ++i) {
    // A parameter is estimable only if its unit vector is orthogonal to every null direction.
    const double null_component = v.row(i).tail(n - r).norm();
    u.identifiable[static_cast<std::size_t>(i)] = null_component <= null_space_tolerance;
  }
  // Pseudo-inverse of (JD)ᵀ(JD) on the identified subspace, back to internal units.
  const Eigen::MatrixXd vr = v.leftCols(r);
  const Eigen::VectorXd inv_s2 = s.head(r).array().square().inverse();
  u.unscaled = column_unit.asDiagonal() * (vr * inv_s2.asDiagonal() * vr.transpose()) * column_unit.asDiagonal();
  return u;
}

}  // namespace wheelset::optimiser::detail
