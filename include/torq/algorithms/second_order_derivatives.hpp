#pragma once
// Exact second derivatives: Hessians of weighted sums mu^T f for the functions whose
// derivatives build the Hessian of the Lagrangian of a transcription (inverse and forward
// dynamics, frame position and orientation error, the floating-base map G(q) v).
//
// Method: forward-mode automatic differentiation (Dual numbers, a chunk of directions per
// pass) over analytical first-order routines. For inverse dynamics the differentiated
// routine is the O(n) gradient of mu^T ID (inverse_dynamics_gradient.hpp), not the nv x nv
// Jacobians, so a pass costs O(n) instead of O(n^2), and only q is seeded: that gradient is
// linear in v, a and lambda, so the blocks over them follow by symmetry, are zero, or (the
// v-v block) are computed analytically. Coordinates on different branches of the tree share
// a direction (coloured by depth, as a sparse Jacobian is compressed), so the number of
// passes follows the depth of the tree, not its size: one pass for ANYmal, two for TALOS.
// The forward-dynamics Hessian follows from the
// inverse-dynamics one by the implicit-function rule (see the implementation), which avoids
// differentiating a factorization of M.
#include <memory>

#include "torq/algorithms/contact.hpp"
#include "torq/model/model.hpp"

namespace torq {

/// The first derivatives of ddq = FD(q, v, tau, lambda) at one point, as
/// forward_dynamics_derivatives and forward_dynamics_contact_derivative leave them: what the
/// forward-dynamics Hessian builds on, kept by a caller that has already computed them.
struct ForwardDynamicsFirstOrder {
  VectorX<double> ddq;
  MatrixX<double> ddq_dq, ddq_dv, ddq_dtau, ddq_dlambda;  // ddq_dtau = M^-1; nv x dim lambda
};

/// FD's first derivatives at (q, v, tau, lambda), tau the generalized forces (nv), into
/// `out`, with `data` as the work space (forward_dynamics_derivatives, then
/// forward_dynamics_contact_derivative). Allocates nothing once `out` has the sizes.
void forward_dynamics_first_order(const Model<double>& model, Data<double>& data,
                                  const ConstVectorRef<double>& q, const ConstVectorRef<double>& v,
                                  const ConstVectorRef<double>& tau, ContactList contacts,
                                  const ConstVectorRef<double>& lambda,
                                  ForwardDynamicsFirstOrder& out);

class SecondOrderDerivatives {
 public:
  /// Builds the dual-number copies of the model and its work space, once. Each Hessian is
  /// returned by reference to a matrix of this object, valid until the next call of the same
  /// routine. The inverse- and forward-dynamics and frame Hessians allocate nothing per call
  /// once a call with the same contact dimension has sized their work space.
  explicit SecondOrderDerivatives(const Model<double>& model);
  ~SecondOrderDerivatives();
  SecondOrderDerivatives(const SecondOrderDerivatives&) = delete;
  SecondOrderDerivatives& operator=(const SecondOrderDerivatives&) = delete;

  /// Hessian of mu^T ID(q, v, a, lambda) with respect to z = (q, v, a, lambda).
  const MatrixX<double>& inverse_dynamics_hessian(const ConstVectorRef<double>& q,
                                                  const ConstVectorRef<double>& v,
                                                  const ConstVectorRef<double>& a,
                                                  ContactList contacts,
                                                  const ConstVectorRef<double>& lambda,
                                                  const ConstVectorRef<double>& mu);

  /// Hessian of mu^T FD(q, v, tau, lambda) with respect to z = (q, v, tau, lambda), tau the
  /// generalized forces (nv).
  const MatrixX<double>& forward_dynamics_hessian(const ConstVectorRef<double>& q,
                                                  const ConstVectorRef<double>& v,
                                                  const ConstVectorRef<double>& tau,
                                                  ContactList contacts,
                                                  const ConstVectorRef<double>& lambda,
                                                  const ConstVectorRef<double>& mu);
  /// The same from FD's first derivatives at (q, v, tau, lambda), which the caller computed
  /// (the forward dynamics defect's Jacobian pass at the same point), instead of computing
  /// them again; tau itself enters only through them.
  const MatrixX<double>& forward_dynamics_hessian(const ConstVectorRef<double>& q,
                                                  const ConstVectorRef<double>& v,
                                                  ContactList contacts,
                                                  const ConstVectorRef<double>& lambda,
                                                  const ForwardDynamicsFirstOrder& first_order,
                                                  const ConstVectorRef<double>& mu);

  /// Hessian of mu^T p(q), p the world position of a frame (nq x nq).
  const MatrixX<double>& frame_position_hessian(const ConstVectorRef<double>& q, int frame,
                                                const Vector3<double>& mu);

  /// Hessian of mu^T (weight p_b(q) + R_b(q) offset), a weighted point of body `body`
  /// (frame_derivatives.hpp), nq x nq.
  const MatrixX<double>& body_point_hessian(const ConstVectorRef<double>& q, int body,
                                            double weight, const Vector3<double>& offset,
                                            const Vector3<double>& mu);

  /// Hessian of mu^T log(R_ref^T R(q)), the orientation error of a frame (nq x nq).
  const MatrixX<double>& frame_orientation_error_hessian(const ConstVectorRef<double>& q, int frame,
                                                         const Matrix3<double>& reference_rotation,
                                                         const Vector3<double>& mu);

  /// Hessian of mu^T G(q) v with respect to z = (q, v).
  const MatrixX<double>& configuration_rate_hessian(const ConstVectorRef<double>& q,
                                                    const ConstVectorRef<double>& v,
                                                    const ConstVectorRef<double>& mu);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  // One result per kind of Hessian, so that a transcription, which asks for every kind at each
  // knot, does not resize one matrix back and forth.
  MatrixX<double> inverse_dynamics_hessian_, forward_dynamics_hessian_, frame_hessian_,
      configuration_rate_hessian_;
};

}  // namespace torq
