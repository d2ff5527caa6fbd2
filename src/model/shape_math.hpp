// The linear algebra of shape matching (host, Eigen).
#pragma once
#include <Eigen/Dense>

namespace floe {

/// \brief q~ = [q, q_x^2, q_y^2, q_z^2, q_x q_y, q_y q_z, q_z q_x] (Eq. 11).
Eigen::Matrix<double, 9, 1> quadratic_terms(const Eigen::Vector3d& q);

/// \brief The rotation of A = R S (Eq. 9); robust when A is singular (planar,
/// collinear or single-particle bodies): unseen directions are completed to a rotation.
Eigen::Matrix3d polar_rotation(const Eigen::Matrix3d& A);

/// \brief Pseudo-inverse of a symmetric positive semi-definite matrix; eigenvalues
/// below rel times the largest count as zero (ill-conditioned Aqq).
template <int N>
Eigen::Matrix<double, N, N> pseudo_inverse(const Eigen::Matrix<double, N, N>& A, double rel);

}  // namespace floe
