#include "model/bodies.hpp"

#include "model/shape_math.hpp"

#include <algorithm>
#include <cmath>

namespace floe {

Eigen::Matrix<double, 9, 1> quadratic_terms(const Eigen::Vector3d& q) {
  Eigen::Matrix<double, 9, 1> t;
  t << q.x(), q.y(), q.z(), q.x() * q.x(), q.y() * q.y(), q.z() * q.z(), q.x() * q.y(),
      q.y() * q.z(), q.z() * q.x();
  return t;
}

Eigen::Matrix3d polar_rotation(const Eigen::Matrix3d& A) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d U = svd.matrixU(), V = svd.matrixV();
  const Eigen::Vector3d s = svd.singularValues();
  double tol = 1e-12 * std::max(s(0), 1e-300);
  // Directions A does not see (a planar or collinear body) carry no rotation
  // information: pair them by cross products so R stays a proper rotation that
  // maps the seen directions correctly. A = 0 (one particle) gives R = I.
  if (s(0) <= 1e-300) return Eigen::Matrix3d::Identity();
  if (s(1) <= tol) {
    Eigen::Vector3d v0 = V.col(0), u0 = U.col(0);
    Eigen::Vector3d a = v0.unitOrthogonal();
    V.col(1) = a;
    V.col(2) = v0.cross(a);
    Eigen::Vector3d b = u0.unitOrthogonal();
    U.col(1) = b;
    U.col(2) = u0.cross(b);
  } else if (s(2) <= tol) {
    V.col(2) = V.col(0).cross(V.col(1));
    U.col(2) = U.col(0).cross(U.col(1));
  }
  Eigen::Matrix3d R = U * V.transpose();
  if (R.determinant() < 0) {
    // A reflection: flip the weakest direction.
    U.col(2) = -U.col(2);
    R = U * V.transpose();
  }
  return R;
}

template <int N>
Eigen::Matrix<double, N, N> pseudo_inverse(const Eigen::Matrix<double, N, N>& A, double rel) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, N, N>> es(A);
  const auto& ev = es.eigenvalues();
  double top = ev.cwiseAbs().maxCoeff();
  Eigen::Matrix<double, N, 1> inv;
  for (int i = 0; i < N; ++i) inv(i) = (top > 0 && ev(i) > rel * top) ? 1.0 / ev(i) : 0.0;
  return es.eigenvectors() * inv.asDiagonal() * es.eigenvectors().transpose();
}
template Eigen::Matrix<double, 3, 3> pseudo_inverse<3>(const Eigen::Matrix<double, 3, 3>&, double);
template Eigen::Matrix<double, 9, 9> pseudo_inverse<9>(const Eigen::Matrix<double, 9, 9>&, double);

namespace {
using Mat3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;
using Mat39 = Eigen::Matrix<double, 3, 9, Eigen::RowMajor>;
using Mat9 = Eigen::Matrix<double, 9, 9, Eigen::RowMajor>;
}  // namespace

void set_rest(Body& body, const double* sums) {
  body.mass = sums[0];
  for (int i = 0; i < 9; ++i) body.sum_mq9[i] = sums[1 + i];
  Mat9 aqq9 = Eigen::Map<const Mat9>(sums + 10);
  // The quadratic terms are fitted about their mean (q~ - mean q~), the least-
  // squares fit with a free translation, so a quadratic deformation is
  // reproduced exactly; the linear terms already have mean zero.
  if (body.mass > 0) {
    Eigen::Map<const Eigen::Matrix<double, 9, 1>> mq(body.sum_mq9);
    aqq9 -= mq * mq.transpose() / body.mass;
  }
  // Relative cut-offs: a flat or thin body has a near-singular Aqq, and the
  // quadratic Aqq~ is ill-conditioned for any small body; directions below the
  // cut-off are left out of the fit instead of amplifying noise.
  Eigen::Map<Mat3>(body.aqq_inv) =
      pseudo_inverse<3>(Eigen::Matrix3d(aqq9.topLeftCorner<3, 3>()), 1e-8);
  Eigen::Map<Mat9>(body.aqq9_inv) = pseudo_inverse<9>(Eigen::Matrix<double, 9, 9>(aqq9), 1e-8);
}

BodyGoal match_body(Body& body, const double* sums) {
  if (body.constraint == Constraint::macklin) {
    // Macklin et al. 2014 hold bodies by rigid shape matching at full stiffness.
    Body rigid = body;
    rigid.mode = MatchMode::rigid;
    rigid.constraint = Constraint::shape_matching;
    BodyGoal g = match_body(rigid, sums);
    std::copy(rigid.com, rigid.com + 3, body.com);
    std::copy(rigid.rotation, rigid.rotation + 9, body.rotation);
    return g;
  }
  BodyGoal g;
  Eigen::Map<Eigen::Vector3d> com(body.com);
  Eigen::Map<Eigen::Vector3d> c(g.c);
  double M = sums[0];
  if (!(M > 0)) {
    c = com;
    return g;
  }
  Eigen::Vector3d d(sums[1], sums[2], sums[3]);
  c = com + d / M;  // Eq. 8, about the reference point
  // The sums are about the reference point r: sum m (x - r) q~^T =
  // sum m (x - c) q~^T + (c - r) sum m q~^T, with sum m q~ from the rest data.
  Mat39 Apq9 = Eigen::Map<const Mat39>(sums + 4);
  Apq9 -= (d / M) * Eigen::Map<const Eigen::Matrix<double, 9, 1>>(body.sum_mq9).transpose();
  Eigen::Matrix3d Apq = Apq9.leftCols<3>();
  Eigen::Matrix3d R = polar_rotation(Apq);  // Eq. 9: Apq = R S
  Eigen::Map<Mat3>(body.rotation) = R;
  com = c;
  Eigen::Map<Mat39> C(g.C);
  C.leftCols<3>() = R;  // Eq. 10: rigid
  if (body.mode == MatchMode::linear) {
    Eigen::Matrix3d A = Apq * Eigen::Map<const Mat3>(body.aqq_inv);
    double det = A.determinant();
    // Volume-preserving, as Mueller et al. 2005: A / cbrt(det A).
    if (det > 1e-12)
      A /= std::cbrt(det);
    else
      A = R;
    C.leftCols<3>() = body.beta * A + (1 - body.beta) * R;  // linear form of C_sm
  } else if (body.mode == MatchMode::quadratic) {
    Mat39 A = Apq9 * Eigen::Map<const Mat9>(body.aqq9_inv);  // Eq. 11
    Mat39 Rt = Mat39::Zero();
    Rt.leftCols<3>() = R;
    C = body.beta * A + (1 - body.beta) * Rt;  // Eq. 14
  }
  // g = C (q~ - mean q~) + c: fold the mean into the translation the kernel adds.
  if (body.mass > 0)
    c -= C * Eigen::Map<const Eigen::Matrix<double, 9, 1>>(body.sum_mq9) / body.mass;
  return g;
}

BodyGoal rigid_fluid_step(Body& body, const double* sums, double dt, double v_out[3],
                          double w_out[3]) {
  BodyGoal g;
  double M = sums[0];
  Eigen::Vector3d V = Eigen::Vector3d::Zero();
  if (M > 0) V = Eigen::Vector3d(sums[1], sums[2], sums[3]) / M;
  Eigen::Vector3d L(sums[4], sums[5], sums[6]);
  Mat3 I = Eigen::Map<const Mat3>(sums + 7);
  // A body of one particle or a line has a singular inertia: the pseudo-inverse
  // leaves the rotation about the unresolved axes at zero.
  Eigen::Vector3d w = pseudo_inverse<3>(Eigen::Matrix3d(I), 1e-10) * L;
  Eigen::Map<Eigen::Vector3d> com(body.com);
  com += V * dt;
  Eigen::Map<Mat3> R(body.rotation);
  double angle = w.norm() * dt;
  if (angle > 0)
    R = Eigen::AngleAxisd(angle, w.normalized()).toRotationMatrix() * Eigen::Matrix3d(R);
  Eigen::Map<Mat39> C(g.C);
  C.leftCols<3>() = R;
  Eigen::Map<Eigen::Vector3d>(g.c) = com;
  for (int a = 0; a < 3; ++a) v_out[a] = V(a), w_out[a] = w(a);
  return g;
}

void spin_from(const double* sums, const double dL[3], double w[3]) {
  Mat3 I = Eigen::Map<const Mat3>(sums + 7);
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  if (I.determinant() > 0) s = I.inverse() * Eigen::Vector3d(dL[0], dL[1], dL[2]);
  for (int a = 0; a < 3; ++a) w[a] = s(a);
}

void spin_to_keep(const double* before, const double* after, double dw[3]) {
  double dL[3] = {before[4] - after[4], before[5] - after[5], before[6] - after[6]};
  spin_from(after, dL, dw);
  for (int a = 0; a < 3; ++a) dw[a] = std::isfinite(dw[a]) ? dw[a] : 0.0;
}

void body_spin(const double before[9], const double after[9], double dt, double w[3]) {
  Eigen::Matrix3d turn = Eigen::Map<const Mat3>(after) * Eigen::Map<const Mat3>(before).transpose();
  Eigen::AngleAxisd aa(turn);
  // The goal's rotation is the polar part of the predicted positions x0 + v dt
  // (Eq. 12): particles turning at w move along the tangent, which the polar
  // decomposition reads as a turn of atan(|w| dt); tan undoes it.
  double angle = std::min(aa.angle(), 1.5);
  Eigen::Vector3d spin = aa.axis() * (std::tan(angle) / dt);
  for (int a = 0; a < 3; ++a) w[a] = std::isfinite(spin(a)) ? spin(a) : 0.0;
}

}  // namespace floe
