#pragma once
// Which Hessian of the Lagrangian a solver uses, for both backends (Ipopt's
// hessian_approximation; torq's interior-point method has its own L-BFGS): its own header so
// that neither backend's header includes the other's.

namespace torq {

enum class HessianApproximation { Exact, LimitedMemory };

}  // namespace torq
