// Which linear solvers this Ipopt build can use. Ipopt accepts every solver name it knows
// as an option value and only fails when the solve starts. The HSL solvers are loaded at
// run time from libhsl.so, and choosing one that is not there can end the process (Ipopt
// 3.11 exits for MA97), so they are asked of Ipopt's HSL loader; the others are tried once
// on a one-variable problem, for which a missing solver is an Invalid_Option status.
#include <HSLLoader.h>

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>
#include <array>

#include "torq/solvers/ipopt/ipopt_solver.hpp"

namespace torq {

namespace {

/// min (x - 1)^2 over x.
class ProbeProblem : public Ipopt::TNLP {
 public:
  using Index = Ipopt::Index;
  using Number = Ipopt::Number;
  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = 1;
    m = 0;
    nnz_jac_g = 0;
    nnz_h_lag = 1;
    index_style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index, Number* x_l, Number* x_u, Index, Number*, Number*) override {
    x_l[0] = -1e20;
    x_u[0] = 1e20;
    return true;
  }
  bool get_starting_point(Index, bool, Number* x, bool, Number*, Number*, Index, bool,
                          Number*) override {
    x[0] = 0;
    return true;
  }
  bool eval_f(Index, const Number* x, bool, Number& f) override {
    f = (x[0] - 1) * (x[0] - 1);
    return true;
  }
  bool eval_grad_f(Index, const Number* x, bool, Number* g) override {
    g[0] = 2 * (x[0] - 1);
    return true;
  }
  bool eval_g(Index, const Number*, bool, Index, Number*) override { return true; }
  bool eval_jac_g(Index, const Number*, bool, Index, Index, Index*, Index*, Number*) override {
    return true;
  }
  bool eval_h(Index, const Number*, bool, Number obj_factor, Index, const Number*, bool, Index,
              Index* iRow, Index* jCol, Number* values) override {
    if (!values) {
      iRow[0] = jCol[0] = 0;
    } else {
      values[0] = 2 * obj_factor;
    }
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn, Index, const Number*, const Number*, const Number*,
                         Index, const Number*, const Number*, Number, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {}
};

/// Whether Ipopt's loader finds the HSL routine `name` (ma27, ma57, ma77, ma86 or ma97).
bool hsl_solver_loads(const std::string& name) {
  if (!LSL_isHSLLoaded()) {
    std::array<char, 512> message{};
    if (LSL_loadHSL(nullptr, message.data(), static_cast<int>(message.size())) != 0) return false;
  }
  if (name == "ma27") return LSL_isMA27available() != 0;
  if (name == "ma57") return LSL_isMA57available() != 0;
  if (name == "ma77") return LSL_isMA77available() != 0;
  if (name == "ma86") return LSL_isMA86available() != 0;
  if (name == "ma97") return LSL_isMA97available() != 0;
  return false;
}

/// Whether a one-variable problem solves with the linear solver `name`.
bool linear_solver_works(const std::string& name) {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> application = new Ipopt::IpoptApplication(false);
  application->Options()->SetStringValue("sb", "yes");
  application->Options()->SetIntegerValue("print_level", 0);
  if (!application->Options()->SetStringValue("linear_solver", name)) return false;
  if (application->Initialize() != Ipopt::Solve_Succeeded) return false;
  Ipopt::SmartPtr<Ipopt::TNLP> problem = new ProbeProblem;
  return application->OptimizeTNLP(problem) == Ipopt::Solve_Succeeded;
}

}  // namespace

const std::vector<std::string>& available_linear_solvers() {
  static const std::vector<std::string> available = [] {
    std::vector<std::string> names;
    for (const char* name : {"mumps", "pardiso", "wsmp"})
      if (linear_solver_works(name)) names.push_back(name);
    for (const char* name : {"ma27", "ma57", "ma77", "ma86", "ma97"})
      if (hsl_solver_loads(name) && linear_solver_works(name)) names.push_back(name);
    names.push_back(kTorqLinearSolver);  // built with torq: always there
    names.push_back(kTorqPivotedLinearSolver);
    names.push_back(kTorqRiccatiLinearSolver);
    return names;
  }();
  return available;
}

}  // namespace torq
