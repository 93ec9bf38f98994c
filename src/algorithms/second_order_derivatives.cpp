#include "torq/algorithms/second_order_derivatives.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "torq/algorithms/configuration.hpp"
#include "torq/algorithms/forward_dynamics_derivatives.hpp"
#include "torq/algorithms/inverse_dynamics_gradient.hpp"
#include "torq/autodiff/dual.hpp"

namespace torq {
namespace {

// Directions per pass: a dual number of this width carries that many derivatives.
constexpr int kChunk = 8;
using D = Dual<kChunk>;

/// Writes d(g)/d(direction k) into column columns[first + k] of H (k < count), rows from
/// `first_row`.
void scatter(const VectorX<D>& g, const std::vector<int>& columns, int first, int count,
             int first_row, MatrixX<double>& H) {
  for (int i = 0; i < g.size(); ++i)
    for (int k = 0; k < count; ++k) H(first_row + i, columns[first + k]) = g[i].grad[k];
}

/// The rows/columns of the linear arguments mirror those of q and v (the Hessian is
/// symmetric); their own block is zero.
void mirror_linear_arguments(int n_seeded, MatrixX<double>& H) {
  const int n_linear = static_cast<int>(H.rows()) - n_seeded;
  H.topRightCorner(n_seeded, n_linear) = H.bottomLeftCorner(n_linear, n_seeded).transpose();
  H.bottomRightCorner(n_linear, n_linear).setZero();
}

/// The body of a frame, with the frame index checked.
int frame_body(const Model<D>& model, int frame) {
  if (frame < 0 || frame >= static_cast<int>(model.frames.size()))
    throw std::invalid_argument("frame index " + std::to_string(frame) + ": expected 0.." +
                                std::to_string(model.frames.size() - 1));
  return model.frames[frame].body;
}

/// x_dual = x with no derivative, in place.
void constant_into(const ConstVectorRef<double>& x, VectorX<D>& x_dual) {
  x_dual.resize(x.size());
  for (int i = 0; i < x.size(); ++i) x_dual[i] = D(x[i]);
}

}  // namespace

struct SecondOrderDerivatives::Impl {
  explicit Impl(const Model<double>& m)
      : model(m),
        data(m),
        dual_model(m.cast<D>()),
        dual_data(dual_model),
        frame_jacobian(6, m.nv),
        frame_derivative(3, m.nq),
        frame_gradient(m.nq) {
    seeded.reserve(m.nq);
    colour_coordinates();
  }
  const Model<double>& model;
  Data<double> data;
  Model<D> dual_model;
  Data<D> dual_data;
  // Dual copies of the arguments and the dual gradient, kept between calls so that a call
  // allocates nothing once the sizes are set.
  VectorX<D> q, v, a, lambda, mu, gradient;
  // Work space of the frame Hessians: the frame's Jacobian and the derivative of its position
  // or orientation error, dual.
  Matrix6X<D> frame_jacobian;
  Matrix3X<D> frame_derivative;
  VectorX<D> frame_gradient;  // frame_derivative^T mu
  VectorX<double> gradient_value;
  // Work space of forward_dynamics_hessian.
  MatrixX<double> inverse_dynamics_hessian, cross;
  VectorX<double> weights;
  ForwardDynamicsFirstOrder first_order;

  /// Writes the Hessian of mu^T ID over (q, v, a, lambda) into H.
  void inverse_dynamics_hessian_into(const ConstVectorRef<double>& q,
                                     const ConstVectorRef<double>& v,
                                     const ConstVectorRef<double>& a, ContactList contacts,
                                     const ConstVectorRef<double>& lambda,
                                     const ConstVectorRef<double>& mu, MatrixX<double>& H);

  // Colours of the coordinates of q for the inverse-dynamics Hessian (see
  // colour_coordinates): colour[i] (-1 for the base position, never seeded), their number,
  // and owner[c * nb + b], the coordinate of colour c that is an ancestor of body b or on b
  // itself (-1 if none).
  std::vector<int> colour, owner;
  int colours = 0;
  // The offset c_i of a unit v_i in the acceleration (inverse_dynamics_gradient.hpp), per
  // velocity coordinate, 6 x nv.
  Matrix6X<double> acceleration_offset;

  /// Colours the coordinates of q by their depth: the number of coordinates above them on the
  /// path to the root. Two coordinates of one colour are then never ancestor and descendant,
  /// and mu^T ID depends on q_j only through the bodies of j's subtree and the joints that
  /// support it: a change of q_j moves no other part of the tree. So one direction can seed a
  /// whole colour, and in the derivative of an entry of the gradient that belongs to body b
  /// (q_i, v_i, a_i of a joint of b, or the force of a contact on b) only the coordinate of
  /// that colour at or above b contributes. The entries of strict ancestors of a coloured
  /// coordinate mix the colour and are found otherwise (inverse_dynamics_hessian_into).
  /// The base position is not coloured: inverse dynamics is unchanged by a translation of the
  /// whole robot (uniform gravity; point forces keep their world direction and move with
  /// their points), so its columns are zero.
  void colour_coordinates() {
    const int nb = model.num_bodies();
    colour.assign(model.nq, -1);
    std::vector<int> depth(nb, 0);  // coloured coordinates above the first one of body b
    for (int b = 1; b < nb; ++b) {
      const int p = model.parents[b];
      const int base_position = model.joint_types[b] == JointType::FloatingBaseMRP ? 3 : 0;
      const int coloured_in_parent =
          p > 0 ? joint_nq(model.joint_types[p]) -
                      (model.joint_types[p] == JointType::FloatingBaseMRP ? 3 : 0)
                : 0;
      int d = p > 0 ? depth[p] + coloured_in_parent : 0;
      depth[b] = d;
      for (int k = base_position; k < joint_nq(model.joint_types[b]); ++k)
        colour[model.idx_q[b] + k] = d++;
      colours = std::max(colours, d);
    }
    owner.assign(static_cast<std::size_t>(colours) * nb, -1);
    for (int b = 1; b < nb; ++b) {
      const int p = model.parents[b];
      for (int c = 0; c < colours; ++c) owner[c * nb + b] = p > 0 ? owner[c * nb + p] : -1;
      for (int k = 0; k < joint_nq(model.joint_types[b]); ++k) {
        const int i = model.idx_q[b] + k;
        if (colour[i] >= 0) owner[colour[i] * nb + b] = i;
      }
    }
  }

  /// acceleration_offset at the state of the last double evaluation of
  /// inverse_dynamics_gradient (data.ov), as that routine forms it, from the world motion
  /// columns in data.joint_jacobian_world.
  void compute_acceleration_offsets(const ConstVectorRef<double>& v);

  // The coordinates of q seeded by a Hessian: the ones its function can depend on through
  // anything but a linear term (its nonzero columns over q). Capacity nq, kept.
  std::vector<int> seeded;

  /// Seeds the coordinates of the joints that support `body` (its placement depends on no
  /// other), but the base position.
  void seed_supporting(int body) {
    seeded.clear();
    for (int b = body; b > 0; b = model.parents[b]) {
      const int base_position = model.joint_types[b] == JointType::FloatingBaseMRP ? 3 : 0;
      for (int k = joint_nq(model.joint_types[b]) - 1; k >= base_position; --k)
        seeded.push_back(model.idx_q[b] + k);
    }
    std::reverse(seeded.begin(), seeded.end());
  }

  /// Writes the Hessian of mu^T f(q) into H, for a function f of a frame's placement whose
  /// 3 x nq derivative `derivative(model, data, q, J6, out)` writes (frame_derivatives.hpp):
  /// dual numbers over that derivative, seeding the frame's supporting joints only.
  template <typename FrameDerivative>
  void frame_hessian_into(const ConstVectorRef<double>& q_value, int frame,
                          const Vector3<double>& mu, MatrixX<double>& H,
                          const FrameDerivative& derivative) {
    body_hessian_into(q_value, frame_body(dual_model, frame), mu, H, derivative);
  }

  /// frame_hessian_into for a function of the placement of `body`.
  template <typename BodyDerivative>
  void body_hessian_into(const ConstVectorRef<double>& q_value, int body, const Vector3<double>& mu,
                         MatrixX<double>& H, const BodyDerivative& derivative) {
    if (body < 0 || body >= model.num_bodies())
      throw std::invalid_argument("body index " + std::to_string(body) + ": expected 0.." +
                                  std::to_string(model.num_bodies() - 1));
    H.setZero(q_value.size(), q_value.size());
    const Vector3<D> weights = mu.cast<D>();
    seed_supporting(body);
    for_each_chunk(q_value, [&](int count, int first) {
      compute_supporting_joint_jacobians(dual_model, dual_data, q, body);
      derivative(dual_model, dual_data, q, frame_jacobian, frame_derivative);
      frame_gradient.noalias() = frame_derivative.transpose() * weights;
      scatter(frame_gradient, seeded, first, count, 0, H);
    });
  }

  /// Runs `pass(count, first)` for each chunk of the seeded coordinates, with this->q equal to
  /// q_value and a unit derivative along direction k for coordinate seeded[first + k].
  template <typename Pass>
  void for_each_chunk(const ConstVectorRef<double>& q_value, const Pass& pass) {
    const int n = static_cast<int>(seeded.size());
    for (int first = 0; first < n; first += kChunk) {
      const int count = std::min(kChunk, n - first);
      constant_into(q_value, q);
      for (int k = 0; k < count; ++k) q[seeded[first + k]].grad[k] = 1.0;
      pass(count, first);
    }
  }
};

SecondOrderDerivatives::SecondOrderDerivatives(const Model<double>& model)
    : impl_(std::make_unique<Impl>(model)) {}
SecondOrderDerivatives::~SecondOrderDerivatives() = default;

void SecondOrderDerivatives::Impl::compute_acceleration_offsets(const ConstVectorRef<double>& v) {
  const int nb = model.num_bodies();
  const Matrix6X<double>& S = data.joint_jacobian_world;
  acceleration_offset.resize(6, model.nv);
  for (int k = 1; k < nb; ++k) {
    const int iv = model.idx_v[k];
    if (model.joint_types[k] == JointType::FloatingBaseMRP) {
      const Motion<double> vp(v.segment<3>(iv), Vector3<double>::Zero());
      acceleration_offset.middleCols<3>(iv).setZero();
      for (int j = iv + 3; j < iv + 6; ++j) {
        const Motion<double> Sj = Motion<double>::FromVector(S.col(j));
        acceleration_offset.col(j) = (-Sj.cross(vp) - Sj.cross(data.ov[k])).vector();
      }
    } else {
      const int p = model.parents[k];
      const Motion<double> Sj = Motion<double>::FromVector(S.col(iv));
      const Motion<double> vp = p > 0 ? data.ov[p] : Motion<double>::Zero();
      acceleration_offset.col(iv) = (Sj.cross(vp) * -2.0).vector();
    }
  }
}

void SecondOrderDerivatives::Impl::inverse_dynamics_hessian_into(
    const ConstVectorRef<double>& q, const ConstVectorRef<double>& v,
    const ConstVectorRef<double>& a, ContactList contacts, const ConstVectorRef<double>& lambda,
    const ConstVectorRef<double>& mu, MatrixX<double>& H) {
  // Forward mode over the O(n) gradient of mu^T ID (inverse_dynamics_gradient.hpp), one
  // direction per colour of coordinates of q (colour_coordinates): each pass gives columns of
  // the Hessian, rows over (q, v, a, lambda), for the rows at or below each seeded
  // coordinate. Of the rows of strict ancestors, the q rows follow by symmetry and the v and
  // a rows from the derivatives of the subtree sums X_b = sum I_k Psi_k and Y_b = sum B_k^T
  // Psi_k at the coordinate's body b, which the same pass carries: d(dphi/da_i)/dq_j = S_i .
  // dX_b and d(dphi/dv_i)/dq_j = S_i . dY_b + c_i . dX_b, S_i and c_i not depending on q_j.
  // The gradient is linear in v, a and lambda, so no direction over them is needed: the
  // (q, v) block is the transpose of the (v, q) one, the (v, v) block is a function of q alone
  // (inverse_dynamics_velocity_hessian, analytical), the (a, lambda) rows do not depend on v
  // and their own block is zero, and the (q, v)-(a, lambda) blocks follow by symmetry.
  Impl& im = *this;
  check_size(mu.size(), model.nv, "mu (inverse dynamics weights)");
  check_size(a.size(), model.nv, "a");
  const int nb = model.num_bodies();
  const int nq = model.nq, nv = model.nv, nl = contact_dimension(contacts);
  const int nz = nq + 2 * nv + nl;
  H.resize(nz, nz);
  im.gradient_value.resize(nz);
  inverse_dynamics_gradient(model, im.data, q, v, a, contacts, lambda, mu, im.gradient_value);
  // Also fills data.joint_jacobian_world, the columns S_i used below.
  inverse_dynamics_velocity_hessian(model, im.data, H.block(nq, nq, nv, nv));
  compute_acceleration_offsets(v);
  const Matrix6X<double>& world_column = data.joint_jacobian_world;
  constant_into(v, im.v);
  constant_into(a, im.a);
  constant_into(lambda, im.lambda);
  constant_into(mu, im.mu);
  im.gradient.resize(nz);
  H.leftCols(nq).setZero();  // the base position columns, and unrelated pairs, stay zero
  const std::vector<int>& dof_body = data.dof_body;
  for (int first = 0; first < colours; first += kChunk) {
    const int count = std::min(kChunk, colours - first);
    constant_into(q, im.q);
    for (int i = 0; i < nq; ++i)
      if (colour[i] >= first && colour[i] < first + count) im.q[i].grad[colour[i] - first] = 1.0;
    inverse_dynamics_gradient(im.dual_model, im.dual_data, im.q, im.v, im.a, contacts, im.lambda,
                              im.mu, im.gradient);
    // Rows at or below the seeded coordinate of each colour. The q, v and a rows of a joint
    // share its index (nq = nv, q and v laid out joint by joint), so dof_body serves all three.
    for (int k = 0; k < count; ++k) {
      const int* owner_of = &owner[static_cast<std::size_t>(first + k) * nb];
      for (int i = 0; i < nv; ++i) {
        const int j = owner_of[dof_body[i]];
        if (j < 0) continue;
        H(i, j) = im.gradient[i].grad[k];
        H(nq + i, j) = im.gradient[nq + i].grad[k];
        H(nq + nv + i, j) = im.gradient[nq + nv + i].grad[k];
      }
      int row = nq + 2 * nv;
      for (const Contact& contact : contacts) {
        const int j = owner_of[model.frames[contact.frame].body];
        for (int r = row; r < row + contact.dimension(); ++r)
          if (j >= 0) H(r, j) = im.gradient[r].grad[k];
        row += contact.dimension();
      }
    }
    // The v and a rows of strict ancestors, from the subtree sums at the coordinate's body.
    for (int j = 0; j < nq; ++j) {
      if (colour[j] < first || colour[j] >= first + count) continue;
      const int k = colour[j] - first, b = dof_body[j];
      if (model.parents[b] == 0) continue;
      Vector6<double> dX, dY;
      const Force<D>& X = im.dual_data.weighted_inertia[b];
      const Force<D>& Y = im.dual_data.weighted_coupling[b];
      for (int t = 0; t < 3; ++t) {
        dX[t] = X.linear[t].grad[k];
        dX[3 + t] = X.angular[t].grad[k];
        dY[t] = Y.linear[t].grad[k];
        dY[3 + t] = Y.angular[t].grad[k];
      }
      for (int p = model.parents[b]; p > 0; p = model.parents[p]) {
        for (int i = model.idx_v[p]; i < model.idx_v[p] + joint_nv(model.joint_types[p]); ++i) {
          const double S_dX = world_column.col(i).dot(dX);
          H(nq + nv + i, j) = S_dX;
          H(nq + i, j) = world_column.col(i).dot(dY) + acceleration_offset.col(i).dot(dX);
          H(i, j) = H(j, i);  // q rows: by symmetry, column i was (or is) seeded
        }
      }
    }
  }
  H.block(0, nq, nq, nv) = H.block(nq, 0, nv, nq).transpose();
  H.block(nq + nv, nq, nv + nl, nv).setZero();
  mirror_linear_arguments(nq + nv, H);
}

const MatrixX<double>& SecondOrderDerivatives::inverse_dynamics_hessian(
    const ConstVectorRef<double>& q, const ConstVectorRef<double>& v,
    const ConstVectorRef<double>& a, ContactList contacts, const ConstVectorRef<double>& lambda,
    const ConstVectorRef<double>& mu) {
  impl_->inverse_dynamics_hessian_into(q, v, a, contacts, lambda, mu, inverse_dynamics_hessian_);
  return inverse_dynamics_hessian_;
}

void forward_dynamics_first_order(const Model<double>& model, Data<double>& data,
                                  const ConstVectorRef<double>& q, const ConstVectorRef<double>& v,
                                  const ConstVectorRef<double>& tau, ContactList contacts,
                                  const ConstVectorRef<double>& lambda,
                                  ForwardDynamicsFirstOrder& out) {
  forward_dynamics_derivatives(model, data, q, v, tau, contacts, lambda);
  out.ddq = data.ddq;
  out.ddq_dq = data.ddq_dq;
  out.ddq_dv = data.ddq_dv;
  out.ddq_dtau = data.ddq_dtau;
  out.ddq_dlambda.resize(model.nv, contact_dimension(contacts));
  if (out.ddq_dlambda.cols() > 0)
    forward_dynamics_contact_derivative(model, data, contacts, out.ddq_dlambda);
}

const MatrixX<double>& SecondOrderDerivatives::forward_dynamics_hessian(
    const ConstVectorRef<double>& q, const ConstVectorRef<double>& v,
    const ConstVectorRef<double>& tau, ContactList contacts, const ConstVectorRef<double>& lambda,
    const ConstVectorRef<double>& mu) {
  // FD is defined implicitly by ID(q, v, FD, lambda) = tau. With y = M^-1 mu and
  // D = d FD / dz the first derivatives (z = (q, v, tau, lambda)), the second-order
  // implicit-function rule gives
  //   d2 (mu^T FD) / dz2 = -(H_zz + H_za D + D^T H_az),
  // where H is the Hessian of y^T ID at a = FD over (z, a) (tau enters ID - tau linearly,
  // so its rows of H are zero). One inverse-dynamics Hessian and the first derivatives
  // replace differentiating a factorization of M. ID = M(q) a + h(q, v) - J(q)^T lambda is
  // linear in a with a coefficient that depends on q alone, so of H_za only the q rows,
  // H_qa, are nonzero: the product is nq x nz.
  Impl& im = *impl_;
  forward_dynamics_first_order(im.model, im.data, q, v, tau, contacts, lambda, im.first_order);
  return forward_dynamics_hessian(q, v, contacts, lambda, im.first_order, mu);
}

const MatrixX<double>& SecondOrderDerivatives::forward_dynamics_hessian(
    const ConstVectorRef<double>& q, const ConstVectorRef<double>& v, ContactList contacts,
    const ConstVectorRef<double>& lambda, const ForwardDynamicsFirstOrder& first,
    const ConstVectorRef<double>& mu) {
  Impl& im = *impl_;
  const Model<double>& model = im.model;
  check_size(mu.size(), model.nv, "mu (forward dynamics weights)");
  const int nq = model.nq, nv = model.nv, nl = contact_dimension(contacts);
  const int nz = nq + 2 * nv + nl, qv = nq + nv;
  check_size(first.ddq_dlambda.cols(), nl, "the first derivatives' columns of lambda");
  im.weights.noalias() = first.ddq_dtau * mu;  // y = M^-1 mu
  // Hessian of y^T ID over (q, v, a, lambda).
  MatrixX<double>& H_id = im.inverse_dynamics_hessian;
  im.inverse_dynamics_hessian_into(q, v, first.ddq, contacts, lambda, im.weights, H_id);
  const auto H_qa = H_id.block(0, qv, nq, nv);
  MatrixX<double>& cross = im.cross;  // H_qa D, the q rows of H_za D
  cross.resize(nq, nz);
  cross.leftCols(nq).noalias() = H_qa * first.ddq_dq;
  cross.middleCols(nq, nv).noalias() = H_qa * first.ddq_dv;
  cross.middleCols(qv, nv).noalias() = H_qa * first.ddq_dtau;
  if (nl > 0) cross.rightCols(nl).noalias() = H_qa * first.ddq_dlambda;
  // In H_id the order is (q, v, a, lambda); in z it is (q, v, tau, lambda).
  forward_dynamics_hessian_.setZero(nz, nz);
  forward_dynamics_hessian_.topLeftCorner(qv, qv) = -H_id.topLeftCorner(qv, qv);
  forward_dynamics_hessian_.topRightCorner(qv, nl) = -H_id.topRightCorner(qv, nl);
  forward_dynamics_hessian_.bottomLeftCorner(nl, qv) = -H_id.bottomLeftCorner(nl, qv);
  forward_dynamics_hessian_.topRows(nq) -= cross;
  forward_dynamics_hessian_.leftCols(nq) -= cross.transpose();
  return forward_dynamics_hessian_;
}

const MatrixX<double>& SecondOrderDerivatives::frame_position_hessian(
    const ConstVectorRef<double>& q, int frame, const Vector3<double>& mu) {
  impl_->frame_hessian_into(q, frame, mu, frame_hessian_,
                            [&](const Model<D>& model, Data<D>& data, const VectorX<D>& q_dual,
                                Matrix6X<D>& J6, Matrix3X<D>& derivative) {
                              frame_position_derivative(model, data, q_dual, frame, J6, derivative);
                            });
  return frame_hessian_;
}

const MatrixX<double>& SecondOrderDerivatives::body_point_hessian(const ConstVectorRef<double>& q,
                                                                  int body, double weight,
                                                                  const Vector3<double>& offset,
                                                                  const Vector3<double>& mu) {
  const D weight_dual(weight);
  const Vector3<D> offset_dual = offset.cast<D>();
  impl_->body_hessian_into(q, body, mu, frame_hessian_,
                           [&](const Model<D>& model, Data<D>& data, const VectorX<D>& q_dual,
                               Matrix6X<D>&, Matrix3X<D>& derivative) {
                             body_point_derivative(model, data, q_dual, body, weight_dual,
                                                   offset_dual, derivative);
                           });
  return frame_hessian_;
}

const MatrixX<double>& SecondOrderDerivatives::frame_orientation_error_hessian(
    const ConstVectorRef<double>& q, int frame, const Matrix3<double>& reference_rotation,
    const Vector3<double>& mu) {
  const Matrix3<D> reference = reference_rotation.cast<D>();
  impl_->frame_hessian_into(q, frame, mu, frame_hessian_,
                            [&](const Model<D>& model, Data<D>& data, const VectorX<D>& q_dual,
                                Matrix6X<D>& J6, Matrix3X<D>& derivative) {
                              frame_orientation_error_derivative(model, data, q_dual, frame,
                                                                 reference, J6, derivative);
                            });
  return frame_hessian_;
}

const MatrixX<double>& SecondOrderDerivatives::configuration_rate_hessian(
    const ConstVectorRef<double>& q, const ConstVectorRef<double>& v,
    const ConstVectorRef<double>& mu) {
  const Model<double>& model = impl_->model;
  check_size(q.size(), model.nq, "q");
  check_size(v.size(), model.nv, "v");
  check_size(mu.size(), model.nq, "mu (configuration rate weights)");
  const int nq = model.nq, nv = model.nv;
  MatrixX<double>& H = configuration_rate_hessian_;
  H.setZero(nq + nv, nq + nv);
  if (!model.floating_base) return H;  // G = I
  // G(q) v = (..., E(psi) w, ...) depends on the base orientation psi and its rate w alone:
  // one pass of three directions over psi, on fixed-size vectors.
  const int i = model.idx_q[1] + 3;
  Vector3<D> psi;
  for (int k = 0; k < 3; ++k) {
    psi[k] = D(q[i + k]);
    psi[k].grad[k] = 1.0;
  }
  const Vector3<D> w = v.segment<3>(i).cast<D>(), weights = mu.segment<3>(i).cast<D>();
  const Vector3<D> gradient_psi = mrp_rate_derivative<D>(psi, w).transpose() * weights;
  const Vector3<D> gradient_w = mrp_rate_matrix<D>(psi).transpose() * weights;
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) {
      H(i + r, i + k) = gradient_psi[r].grad[k];
      H(nq + i + r, i + k) = gradient_w[r].grad[k];
    }
  mirror_linear_arguments(nq, H);
  return H;
}

}  // namespace torq
