#pragma once
// Whether an interior-point method's Newton step carries Mehrotra's corrector, for both
// backends (Ipopt's corrector_type; torq's interior-point method has its own): its own header
// so that neither backend's header includes the other's.

namespace torq {

/// - None: the Newton step of the barrier problem with the current mu.
/// - Affine: Mehrotra's corrector (Mehrotra, SIAM J. Optim. 1992; Ipopt's corrector_type
///   affine): each bound's linearized complementarity aims at mu minus the product of the
///   changes of its distance and multiplier along the affine-scaling step (the Newton step
///   with mu = 0), which adds the step's second-order term.
enum class Corrector { None, Affine };

}  // namespace torq
