#include "torq/transcription/transcription.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "torq/common/error.hpp"
#include "torq/model/coordinate_names.hpp"
#include "torq/transcription/clearance_constraint.hpp"
#include "torq/transcription/contact_wrench_cone_constraint.hpp"
#include "torq/transcription/effort_cost.hpp"
#include "torq/transcription/evident_infeasibility.hpp"
#include "torq/transcription/forward_dynamics_defect.hpp"
#include "torq/transcription/frame_orientation_constraint.hpp"
#include "torq/transcription/frame_position_constraint.hpp"
#include "torq/transcription/friction_pyramid_constraint.hpp"
#include "torq/transcription/inverse_dynamics_defect.hpp"
#include "torq/transcription/memory_estimate.hpp"
#include "torq/transcription/variable_bounds.hpp"

namespace torq {

struct Transcription::PlacedConstraint {
  std::unique_ptr<ConstraintBlock> block;
  int first_row = 0;
  bool dynamics_defect = false;
  std::vector<JacobianBlock> jacobian;
  int first_jacobian_value = 0;
  std::vector<HessianBlock> hessian;
  std::vector<int> hessian_value_index;  // per stored entry of `hessian`
};

struct Transcription::PlacedCost {
  std::unique_ptr<CostBlock> block;
  std::vector<HessianBlock> hessian;
  std::vector<int> hessian_value_index;
};

namespace {

// How far a constant block may be from its bounds (metres, radians, newtons).
constexpr double kConstantBlockTolerance = 1e-6;

std::vector<Contact> contacts_of(const Model<double>& model, const TrajectoryProblem& problem) {
  std::vector<Contact> contacts;
  for (std::size_t c = 0; c < problem.contacts.size(); ++c) {
    const ContactSchedule& schedule = problem.contacts[c];
    const int frame = model.find_frame(schedule.frame);
    if (frame < 0)
      throw InputError("trajectory problem: contacts[" + std::to_string(c) +
                       "].frame: unknown frame '" + schedule.frame + "' in model '" + model.name +
                       "'");
    contacts.push_back({frame, schedule.type});
  }
  return contacts;
}

void check_problem_size(const std::optional<VectorX<double>>& vector, long expected,
                        const std::string& field) {
  if (vector && vector->size() != expected)
    throw InputError("trajectory problem: " + field + ": expected " + std::to_string(expected) +
                     " entries, got " + std::to_string(vector->size()));
}

/// The largest amount by which `values` leave [lower, upper] (0 inside, and for no values).
double largest_bound_violation(const VectorX<double>& values, const VectorX<double>& lower,
                               const VectorX<double>& upper) {
  if (values.size() == 0) return 0.0;
  return std::max({0.0, (lower - values).maxCoeff(), (values - upper).maxCoeff()});
}

/// A frame's position or orientation held at one knot (a target, or a contact in stance).
struct FramePlacementRequest {
  int knot = 0;
  int frame = 0;
  std::optional<Vector3<double>> position;
  std::optional<Matrix3<double>> rotation;
  std::string purpose;

  bool same_quantity(const FramePlacementRequest& other) const {
    return frame == other.frame && position.has_value() == other.position.has_value();
  }
  double distance(const FramePlacementRequest& other) const {
    return position ? (*position - *other.position).norm() : (*rotation - *other.rotation).norm();
  }
};

/// v_M = 0 makes both formulations' last configuration defect q_M = q_{M-1}, so a
/// placement held at the last knot and at the one before is one constraint, not two: kept
/// twice, it would make the constraint Jacobian rank-deficient, which costs the interior-
/// point method huge regularizations. The copy at the last knot is dropped; a different
/// placement there cannot be met and is an input error.
std::vector<FramePlacementRequest> without_implied_placements(
    const std::vector<FramePlacementRequest>& requests, int num_knots, const Model<double>& model) {
  constexpr double kSamePlacement = 1e-9;
  std::vector<FramePlacementRequest> kept;
  for (const FramePlacementRequest& request : requests) {
    bool implied = false;
    if (request.knot == num_knots - 1)
      for (const FramePlacementRequest& before : requests)
        if (before.knot == num_knots - 2 && before.same_quantity(request)) {
          if (before.distance(request) > kSamePlacement)
            throw InputError("trajectory problem: the " + request.purpose + " " +
                             (request.position ? "position" : "orientation") + " of frame '" +
                             model.frames[request.frame].name +
                             "' at the last knot differs from the " + before.purpose +
                             " at the knot before it, but v = 0 at the last knot holds " +
                             "the last two configurations equal");
          implied = true;
        }
    if (!implied) kept.push_back(request);
  }
  return kept;
}

void check_knot(int knot, int num_knots, const std::string& field) {
  if (knot < 0 || knot >= num_knots)
    throw InputError("trajectory problem: " + field + ": knot " + std::to_string(knot) +
                     " is outside 0.." + std::to_string(num_knots - 1));
}

}  // namespace

Transcription::Transcription(const Model<double>& model, const TrajectoryProblem& problem)
    : dynamics_(problem.dynamics) {
  if (problem.num_knots < 2)
    throw InputError("trajectory problem: num_knots: expected at least 2, got " +
                     std::to_string(problem.num_knots));
  if (!(problem.time_step > 0) || !std::isfinite(problem.time_step))
    throw InputError("trajectory problem: time_step: expected a positive number of seconds");
  // Before anything of the problem's size is allocated.
  check_memory_need(model, problem);
  context_ = std::make_unique<TranscriptionContext>(model, contacts_of(model, problem),
                                                    problem.num_knots, problem.time_step);
  validate(problem);
  check_evident_infeasibility(model, problem);
  const VariableBounds bounds = variable_bounds(problem, *context_);
  variable_lower_ = bounds.lower;
  variable_upper_ = bounds.upper;
  add_constraints(problem);
  if (problem.minimize_effort)
    for (int k = 0; k + 1 < problem.num_knots; ++k)
      add(std::make_unique<EffortCost>(variables().torque(k), variables().contact_force(k), k,
                                       problem.num_knots));
  build_sparsity();
  build_knot_layout();
  build_parts(1);
  x_ = initial_guess(VectorX<double>::Zero(model.nq));
  gradient_.setZero(num_variables());
  constraint_values_.setZero(num_constraints_);
}

Transcription::~Transcription() = default;

void Transcription::validate(const TrajectoryProblem& problem) const {
  const Model<double>& model = context_->model;
  const int M = problem.num_knots;
  check_problem_size(problem.initial_configuration, model.nq, "initial_configuration");
  check_problem_size(problem.final_configuration, model.nq, "final_configuration");
  check_problem_size(problem.bounds.lower_configuration, model.nq, "bounds.lower_configuration");
  check_problem_size(problem.bounds.upper_configuration, model.nq, "bounds.upper_configuration");
  check_problem_size(problem.bounds.velocity_limit, model.nv, "bounds.velocity_limit");
  check_problem_size(problem.bounds.torque_limit, model.num_actuated(), "bounds.torque_limit");
  for (std::size_t c = 0; c < problem.contacts.size(); ++c) {
    const ContactSchedule& schedule = problem.contacts[c];
    const std::string field = "contacts[" + std::to_string(c) + "]";
    std::vector<bool> taken(M, false);
    for (std::size_t s = 0; s < schedule.stances.size(); ++s)
      for (int knot : schedule.stances[s].knots) {
        const std::string stance_field = field + ".stances[" + std::to_string(s) + "].knots";
        check_knot(knot, M, stance_field);
        if (taken[knot])
          throw InputError("trajectory problem: " + stance_field + ": knot " +
                           std::to_string(knot) + " is already in stance");
        taken[knot] = true;
      }
    if (!(schedule.friction_coefficient >= 0))
      throw InputError("trajectory problem: " + field +
                       ".friction_coefficient: expected a nonnegative number");
  }
  for (std::size_t c = 0; c < problem.contacts.size(); ++c) {
    const ContactSchedule& schedule = problem.contacts[c];
    if (schedule.type != ContactType::Surface) continue;
    const std::string field = "contacts[" + std::to_string(c) + "]";
    for (double half_length : {schedule.sole_half_length_x, schedule.sole_half_length_y})
      if (!(half_length > 0) || !std::isfinite(half_length))
        throw InputError("trajectory problem: " + field +
                         ".sole_half_length: expected a positive number of metres");
  }
  for (std::size_t t = 0; t < problem.frame_targets.size(); ++t) {
    const FrameTarget& target = problem.frame_targets[t];
    const std::string field = "frame_targets[" + std::to_string(t) + "]";
    if (!model.has_frame(target.frame))
      throw InputError("trajectory problem: " + field + ".frame: unknown frame '" + target.frame +
                       "' in model '" + model.name + "'");
    check_knot(target.knot, M, field + ".knot");
    if (!target.position && !target.rotation)
      throw InputError("trajectory problem: " + field +
                       ": expected a position, a rotation or both");
  }
  for (std::size_t c = 0; c < problem.clearances.size(); ++c) {
    const LinkClearance& clearance = problem.clearances[c];
    const std::string field = "clearances[" + std::to_string(c) + "]";
    if (!model.has_frame(clearance.frame))
      throw InputError("trajectory problem: " + field + ".frame: unknown frame '" +
                       clearance.frame + "' in model '" + model.name + "'");
    for (int knot : clearance.knots) check_knot(knot, M, field + ".knots");
    if (!std::isfinite(clearance.margin))
      throw InputError("trajectory problem: " + field + ".margin: expected a finite number");
    for (const ClearancePoint& point : clearance.points)
      if (!point.position.allFinite() || !(point.radius >= 0) || !std::isfinite(point.radius))
        throw InputError("trajectory problem: " + field +
                         ".points: expected finite positions and nonnegative radii");
  }
}

bool Transcription::depends_only_on_fixed_variables(const ConstraintBlock& block) const {
  for (const JacobianBlock& part : block.jacobian_structure())
    for (int column = part.columns.offset; column < part.columns.end(); ++column)
      if (variable_lower_[column] != variable_upper_[column]) return false;
  return true;
}

void Transcription::check_constant_block(ConstraintBlock& block) const {
  const int rows = block.num_rows();
  const VectorX<double> fixed_point =
      (variable_lower_.array() == variable_upper_.array()).select(variable_lower_, 0.0);
  VectorX<double> values(rows), lower(rows), upper(rows);
  block.evaluate(fixed_point, values, nullptr);
  block.bounds(lower, upper);
  const double violation = largest_bound_violation(values, lower, upper);
  if (violation > kConstantBlockTolerance)
    throw InputError("trajectory problem: the " + block.name() +
                     " depends only on fixed variables (initial or final configuration, "
                     "bounds) and they violate it by " +
                     std::to_string(violation));
}

void Transcription::add(std::unique_ptr<ConstraintBlock> block) {
  // A block over fixed variables only (a contact at knot 0 with a fixed initial
  // configuration, say) is constant: a check on the problem rather than a constraint. Kept,
  // it would add zero rows to the Jacobian, which the linear solver can report as singular.
  if (depends_only_on_fixed_variables(*block)) {
    check_constant_block(*block);
    return;
  }
  PlacedConstraint placed;
  placed.first_row = num_constraints_;
  num_constraints_ += block->num_rows();
  placed.block = std::move(block);
  constraints_.push_back(std::move(placed));
}

void Transcription::add(std::unique_ptr<CostBlock> block) {
  PlacedCost placed;
  placed.block = std::move(block);
  costs_.push_back(std::move(placed));
}

void Transcription::add_constraints(const TrajectoryProblem& problem) {
  TranscriptionContext& context = *context_;
  const Model<double>& model = context.model;
  const int M = problem.num_knots;
  // The dynamics defects, the only part that depends on the formulation.
  for (int k = 0; k + 1 < M; ++k) {
    const std::size_t before = constraints_.size();
    if (dynamics_ == DynamicsFormulation::Forward)
      add(std::make_unique<ForwardDynamicsDefect>(context, k));
    else
      add(std::make_unique<InverseDynamicsDefect>(context, k));
    if (constraints_.size() > before) constraints_.back().dynamics_defect = true;
  }
  // Placements of frames: targets, and contacts in stance, which keep their placement.
  std::vector<FramePlacementRequest> requests;
  for (const FrameTarget& target : problem.frame_targets) {
    const int frame = model.frame_index(target.frame);
    if (target.position) requests.push_back({target.knot, frame, *target.position, {}, "target"});
    if (target.rotation) requests.push_back({target.knot, frame, {}, *target.rotation, "target"});
  }
  for (std::size_t c = 0; c < problem.contacts.size(); ++c) {
    const ContactSchedule& schedule = problem.contacts[c];
    const int frame = context.contacts[c].frame;
    for (const ContactStance& stance : schedule.stances)
      for (int k : stance.knots) {
        requests.push_back({k, frame, stance.position, {}, "contact"});
        if (schedule.type == ContactType::Surface)
          requests.push_back({k, frame, {}, stance.rotation, "contact"});
      }
  }
  for (const FramePlacementRequest& request : without_implied_placements(requests, M, model)) {
    if (request.position)
      add(std::make_unique<FramePositionConstraint>(context, request.knot, request.frame,
                                                    *request.position, request.purpose));
    else
      add(std::make_unique<FrameOrientationConstraint>(context, request.knot, request.frame,
                                                       *request.rotation, request.purpose));
  }
  // Friction pyramids of the point contacts and wrench cones of the surface contacts in
  // stance (at a knot with a force: k < M - 1).
  for (std::size_t c = 0; c < problem.contacts.size(); ++c) {
    const ContactSchedule& schedule = problem.contacts[c];
    const int dimension = context.contacts[c].dimension();
    const std::vector<bool> in_stance = schedule.in_stance_at_each_knot(M);
    for (int k = 0; k + 1 < M; ++k) {
      if (!in_stance[k]) continue;
      const VariableBlock force =
          variables().contact_force(k).sub(context.contact_offsets[c], dimension);
      if (schedule.type == ContactType::Point)
        add(std::make_unique<FrictionPyramidConstraint>(force, schedule.friction_coefficient,
                                                        schedule.frame, k));
      else
        add(std::make_unique<ContactWrenchConeConstraint>(
            force, schedule.friction_coefficient, schedule.sole_half_length_x,
            schedule.sole_half_length_y, schedule.frame, k));
    }
  }
  // Links above the ground. v_M = 0 holds q_M = q_{M-1} (as for placements above), so the
  // rows at the last knot repeat those at the knot before when both are asked for: dropped.
  for (const LinkClearance& clearance : problem.clearances) {
    const int frame = model.frame_index(clearance.frame);
    const std::set<int> knots(clearance.knots.begin(), clearance.knots.end());
    for (int k : knots) {
      if (k == M - 1 && knots.count(M - 2)) continue;
      add(std::make_unique<ClearanceConstraint>(context, k, frame, clearance.points,
                                                clearance.margin));
    }
  }
  constraint_lower_.setZero(num_constraints_);
  constraint_upper_.setZero(num_constraints_);
  for (const PlacedConstraint& placed : constraints_) {
    const int rows = placed.block->num_rows();
    placed.block->bounds(constraint_lower_.segment(placed.first_row, rows),
                         constraint_upper_.segment(placed.first_row, rows));
  }
}

void Transcription::build_sparsity() {
  for (PlacedConstraint& placed : constraints_) {
    placed.jacobian = placed.block->jacobian_structure();
    placed.first_jacobian_value = static_cast<int>(jacobian_rows_.size());
    for (const JacobianBlock& block : placed.jacobian)
      for_each_jacobian_entry(block, [&](int i, int j) {
        jacobian_rows_.push_back(placed.first_row + block.first_row + i);
        jacobian_columns_.push_back(block.columns.offset + j);
      });
  }
  jacobian_values_.setZero(static_cast<int>(jacobian_rows_.size()));

  // Blocks add to shared entries of the Hessian; each entry is stored once, in the order in
  // which the blocks first name it. Per row, the (column, entry) pairs found so far: a row
  // holds a few dozen, and a search down that list is cheaper than a tree node per entry
  // (a std::map took a tenth of a second for the ANYmal jump's 241 200 entries).
  std::vector<std::vector<std::pair<int, int>>> row_entries(num_variables());
  auto index_entries = [&](const std::vector<HessianBlock>& structure, std::vector<int>& index) {
    for (const HessianBlock& block : structure)
      for_each_hessian_entry(block, [&](int, int, int row, int column) {
        std::vector<std::pair<int, int>>& entries = row_entries[row];
        const auto found = std::find_if(entries.begin(), entries.end(),
                                        [column](const auto& e) { return e.first == column; });
        if (found != entries.end()) {
          index.push_back(found->second);
          return;
        }
        const int entry = static_cast<int>(hessian_rows_.size());
        entries.emplace_back(column, entry);
        hessian_rows_.push_back(row);
        hessian_columns_.push_back(column);
        index.push_back(entry);
      });
  };
  for (PlacedConstraint& placed : constraints_) {
    placed.hessian = placed.block->hessian_structure();
    index_entries(placed.hessian, placed.hessian_value_index);
  }
  for (PlacedCost& placed : costs_) {
    placed.hessian = placed.block->hessian_structure();
    index_entries(placed.hessian, placed.hessian_value_index);
  }
  hessian_values_.setZero(static_cast<int>(hessian_rows_.size()));
}

void Transcription::build_knot_layout() {
  const TrajectoryVariables& vars = variables();
  knot_layout_.num_knots = vars.num_knots();
  knot_layout_.variable_knot.resize(num_variables());
  knot_layout_.variable_fixed.resize(num_variables());
  for (int j = 0; j < num_variables(); ++j) {
    knot_layout_.variable_knot[j] = vars.knot_of(j);
    knot_layout_.variable_fixed[j] = variable_lower_[j] == variable_upper_[j];
  }
  // Each row's earliest and latest knot, from its Jacobian entries.
  std::vector<int> first(num_constraints_, vars.num_knots()), last(num_constraints_, -1);
  for (std::size_t e = 0; e < jacobian_rows_.size(); ++e) {
    const int row = jacobian_rows_[e], knot = vars.knot_of(jacobian_columns_[e]);
    first[row] = std::min(first[row], knot);
    last[row] = std::max(last[row], knot);
  }
  knot_layout_.row_knot.resize(num_constraints_);
  knot_layout_.row_couples_next_knot.resize(num_constraints_);
  for (int row = 0; row < num_constraints_; ++row) {
    detail::require(last[row] >= 0 && last[row] - first[row] <= 1,
                    "a constraint row depends on no variable or on knots that are not adjacent");
    knot_layout_.row_knot[row] = first[row];
    knot_layout_.row_couples_next_knot[row] = last[row] > first[row];
  }
  for (std::size_t e = 0; e < hessian_rows_.size(); ++e)
    detail::require(
        std::abs(vars.knot_of(hessian_rows_[e]) - vars.knot_of(hessian_columns_[e])) <= 1,
        "a Hessian entry couples knots that are not adjacent");
}

void Transcription::set_threads(int threads) {
  if (threads < 0)
    throw InputError("threads: expected 0 (one per core) or a positive number, got " +
                     std::to_string(threads));
  const int count = threads == 0 ? WorkerPool::hardware_threads() : threads;
  if (count == this->threads()) return;
  pool_.reset();
  build_parts(count);
  context_->ensure_workspaces(count);
  if (count > 1) pool_ = std::make_unique<WorkerPool>(count);
}

void Transcription::build_parts(int count) {
  const int K = knot_layout_.num_knots;
  const auto block_knot = [&](const PlacedConstraint& placed) {
    return placed.block->num_rows() > 0 ? knot_layout_.row_knot[placed.first_row] : 0;
  };
  // The work of each knot, roughly: its blocks' Jacobian and Hessian entries.
  std::vector<double> work(K, 0.0);
  for (const PlacedConstraint& placed : constraints_) {
    double entries = 1 + placed.hessian_value_index.size();
    for (const JacobianBlock& block : placed.jacobian) entries += block.rows * block.columns.size;
    work[block_knot(placed)] += entries;
  }
  // A cut before knot b is allowed unless a Hessian entry has writers on both sides of it.
  std::vector<int> first_writer(hessian_rows_.size(), K), last_writer(hessian_rows_.size(), -1);
  for (const PlacedConstraint& placed : constraints_)
    for (int e : placed.hessian_value_index) {
      first_writer[e] = std::min(first_writer[e], block_knot(placed));
      last_writer[e] = std::max(last_writer[e], block_knot(placed));
    }
  std::vector<int> spanning(K + 1, 0);  // entries spanning the cut before knot b, by differences
  for (std::size_t e = 0; e < first_writer.size(); ++e)
    if (first_writer[e] < last_writer[e]) {
      ++spanning[first_writer[e] + 1];
      --spanning[last_writer[e] + 1];
    }
  std::vector<bool> can_cut(K + 1, false);
  for (int b = 1, open = spanning[0]; b < K; ++b) {
    open += spanning[b];
    can_cut[b] = open == 0;
  }
  // Cuts where the work done before them is nearest to equal shares.
  double total = 0;
  for (double w : work) total += w;
  std::vector<int> cuts = {0};
  double before = 0;
  int b = 0;
  for (int part = 1; part < count; ++part) {
    const double share = total * part / count;
    while (b < K && (before + work[b] < share || !can_cut[b + 1])) before += work[b++];
    if (b + 1 >= K) break;
    before += work[b++];
    cuts.push_back(b);
  }
  cuts.push_back(K);
  parts_.assign(count, {});  // parts beyond the cuts found stay empty
  for (std::size_t i = 0; i < constraints_.size(); ++i) {
    const int knot = block_knot(constraints_[i]);
    const int part =
        static_cast<int>(std::upper_bound(cuts.begin(), cuts.end(), knot) - cuts.begin()) - 1;
    parts_[part].push_back(static_cast<int>(i));
  }
}

int Transcription::threads_with_work() const {
  return static_cast<int>(std::count_if(
      parts_.begin(), parts_.end(), [](const std::vector<int>& part) { return !part.empty(); }));
}

void Transcription::for_each_constraint_block(
    const std::function<void(PlacedConstraint&)>& evaluate_block) {
  const auto run_part = [&](int part) {
    const TranscriptionContext::ScopedWorkspace workspace(part);
    for (int i : parts_[part]) evaluate_block(constraints_[i]);
  };
  if (pool_)
    pool_->run(run_part);
  else
    run_part(0);
}

VectorX<double> Transcription::initial_guess(const VectorX<double>& configuration) const {
  check_size(configuration.size(), model().nq, "initial guess configuration");
  VectorX<double> x = VectorX<double>::Zero(num_variables());
  for (int k = 0; k < variables().num_knots(); ++k)
    x.segment(variables().configuration(k).offset, model().nq) = configuration;
  return x;
}

VectorX<double> Transcription::typical_variable_magnitudes() const {
  const Model<double>& m = model();
  VectorX<double> magnitudes = VectorX<double>::Ones(num_variables());
  const double weight = std::max(1.0, m.total_mass() * 9.81);
  for (int k = 0; k + 1 < variables().num_knots(); ++k) {
    const VariableBlock tau = variables().torque(k), lambda = variables().contact_force(k);
    // The torques' bounds as posed (the task's torque_limit where it overrides the URDF's
    // effort limit): a torque limited to 5 N m is scaled by 5, not by the URDF's 300.
    for (int i = 0; i < tau.size; ++i) {
      const int j = tau.offset + i;
      const double limit = std::max(std::abs(variable_lower_[j]), std::abs(variable_upper_[j]));
      magnitudes[j] = std::isfinite(limit) ? std::max(1.0, limit) : 1.0;
    }
    magnitudes.segment(lambda.offset, lambda.size).setConstant(weight);
  }
  return magnitudes;
}

std::vector<Transcription::BlockRows> Transcription::constraint_blocks() const {
  std::vector<BlockRows> blocks;
  for (const PlacedConstraint& placed : constraints_)
    blocks.push_back({placed.block->name(), placed.first_row, placed.block->num_rows()});
  return blocks;
}

void Transcription::set_point(const VectorX<double>& x) {
  check_size(x.size(), num_variables(), "decision variables");
  x_ = x;
  objective_ready_ = gradient_ready_ = constraints_ready_ = jacobian_ready_ = false;
}

double Transcription::objective() {
  if (!objective_ready_) {
    objective_ = 0;
    for (const PlacedCost& placed : costs_) objective_ += placed.block->evaluate(x_, nullptr);
    objective_ready_ = true;
  }
  return objective_;
}

const VectorX<double>& Transcription::objective_gradient() {
  if (!gradient_ready_) {
    gradient_.setZero();
    for (const PlacedCost& placed : costs_) placed.block->evaluate(x_, &gradient_);
    gradient_ready_ = true;
  }
  return gradient_;
}

const VectorX<double>& Transcription::constraint_values() {
  if (!constraints_ready_) {
    for_each_constraint_block([&](PlacedConstraint& placed) {
      placed.block->evaluate(
          x_, constraint_values_.segment(placed.first_row, placed.block->num_rows()), nullptr);
    });
    constraints_ready_ = true;
  }
  return constraint_values_;
}

const VectorX<double>& Transcription::jacobian_values() {
  if (!jacobian_ready_) {
    for_each_constraint_block([&](PlacedConstraint& placed) {
      JacobianWriter writer(placed.jacobian, jacobian_values_.data() + placed.first_jacobian_value);
      placed.block->evaluate(
          x_, constraint_values_.segment(placed.first_row, placed.block->num_rows()), &writer);
      detail::require(writer.finished(),
                      "a constraint block wrote fewer Jacobian blocks than declared");
    });
    jacobian_ready_ = constraints_ready_ = true;
  }
  return jacobian_values_;
}

const VectorX<double>& Transcription::hessian_values(double objective_factor,
                                                     const VectorX<double>& multipliers) {
  check_size(multipliers.size(), num_constraints_, "constraint multipliers");
  hessian_values_.setZero();
  for_each_constraint_block([&](PlacedConstraint& placed) {
    if (placed.hessian.empty()) return;
    const auto block_multipliers = multipliers.segment(placed.first_row, placed.block->num_rows());
    // A block without weight adds nothing: skip its second derivatives.
    if (block_multipliers.isZero(0)) return;
    HessianWriter writer(placed.hessian, placed.hessian_value_index, hessian_values_.data());
    placed.block->add_hessian(x_, block_multipliers, writer);
    detail::require(writer.finished(),
                    "a constraint block wrote fewer Hessian blocks than declared");
  });
  if (objective_factor != 0)
    for (const PlacedCost& placed : costs_) {
      HessianWriter writer(placed.hessian, placed.hessian_value_index, hessian_values_.data());
      placed.block->add_hessian(x_, objective_factor, writer);
      detail::require(writer.finished(), "a cost block wrote fewer Hessian blocks than declared");
    }
  return hessian_values_;
}

namespace {

std::string number_text(double value) {
  if (std::isnan(value)) return "nan";  // never "-nan": the sign of a NaN means nothing
  std::ostringstream text;
  text << value;
  return text.str();
}

/// The first entry of `values` that is not finite, or -1.
Eigen::Index first_non_finite(const VectorX<double>& values) {
  for (Eigen::Index i = 0; i < values.size(); ++i)
    if (!std::isfinite(values[i])) return i;
  return -1;
}

}  // namespace

std::string Transcription::describe_non_finite_evaluation(double objective_factor,
                                                          const VectorX<double>* multipliers) {
  const double h = context_->time_step;
  const auto knot_and_time = [&](int knot) {
    return "knot " + std::to_string(knot) + " (t = " + number_text(knot * h) + " s)";
  };
  if (const Eigen::Index i = first_non_finite(x_); i >= 0)
    return "decision variable " + std::to_string(i) + " at " +
           knot_and_time(knot_layout_.variable_knot[i]) + " is " + number_text(x_[i]);
  // Every block on its own, in the order of the rows: the first culprit, not the sum.
  VectorX<double> jacobian = VectorX<double>::Zero(jacobian_values_.size());
  for (std::size_t b = 0; b < constraints_.size(); ++b) {
    PlacedConstraint& placed = constraints_[b];
    const int rows = placed.block->num_rows();
    const std::string where = "the " + placed.block->name() +
                              " (t = " + number_text(knot_layout_.row_knot[placed.first_row] * h) +
                              " s)";
    VectorX<double> values(rows);
    JacobianWriter writer(placed.jacobian, jacobian.data() + placed.first_jacobian_value);
    placed.block->evaluate(x_, values, &writer);
    if (const Eigen::Index row = first_non_finite(values); row >= 0)
      return where + ", row " + std::to_string(row) + ": " + number_text(values[row]);
    const int end = b + 1 < constraints_.size() ? constraints_[b + 1].first_jacobian_value
                                                : static_cast<int>(jacobian.size());
    for (int e = placed.first_jacobian_value; e < end; ++e)
      if (!std::isfinite(jacobian[e]))
        return where + ", row " + std::to_string(jacobian_rows_[e] - placed.first_row) +
               ", its derivative with respect to variable " + std::to_string(jacobian_columns_[e]) +
               ": " + number_text(jacobian[e]);
  }
  for (const PlacedCost& placed : costs_) {
    VectorX<double> gradient = VectorX<double>::Zero(num_variables());
    const double value = placed.block->evaluate(x_, &gradient);
    if (!std::isfinite(value) || !gradient.allFinite())
      return "the cost term " + placed.block->name() + ": " + number_text(value) +
             (gradient.allFinite() ? "" : " (its gradient is not finite)");
  }
  if (!multipliers) return "";
  if (const Eigen::Index row = first_non_finite(*multipliers); row >= 0)
    return "the multiplier of constraint row " + std::to_string(row) + ": " +
           number_text((*multipliers)[row]);
  // Each block's entries only (several blocks add to one entry): zeroed, added, checked.
  VectorX<double> hessian = VectorX<double>::Zero(hessian_values_.size());
  const auto non_finite_entry = [&](const std::vector<int>& entries) {
    return std::any_of(entries.begin(), entries.end(),
                       [&](int e) { return !std::isfinite(hessian[e]); });
  };
  for (PlacedConstraint& placed : constraints_) {
    if (placed.hessian.empty()) continue;
    for (int e : placed.hessian_value_index) hessian[e] = 0;
    HessianWriter writer(placed.hessian, placed.hessian_value_index, hessian.data());
    placed.block->add_hessian(x_, multipliers->segment(placed.first_row, placed.block->num_rows()),
                              writer);
    if (non_finite_entry(placed.hessian_value_index))
      return "the second derivatives of the " + placed.block->name() +
             " (t = " + number_text(knot_layout_.row_knot[placed.first_row] * h) + " s)";
  }
  for (const PlacedCost& placed : costs_) {
    for (int e : placed.hessian_value_index) hessian[e] = 0;
    HessianWriter writer(placed.hessian, placed.hessian_value_index, hessian.data());
    placed.block->add_hessian(x_, objective_factor, writer);
    if (non_finite_entry(placed.hessian_value_index))
      return "the second derivatives of the cost term " + placed.block->name();
  }
  return "";
}

std::string Transcription::variable_name(int column) const {
  const Model<double>& model = context_->model;
  const TrajectoryVariables& variables = context_->variables;
  const int knot = variables.knot_of(column);
  const VariableBlock q = variables.configuration(knot), v = variables.velocity(knot);
  if (column < q.end()) return "q " + configuration_coordinate_name(model, column - q.offset);
  if (column < v.end()) return "v " + velocity_coordinate_name(model, column - v.offset);
  const VariableBlock tau = variables.torque(knot);
  if (column < tau.end())
    return "tau " +
           velocity_coordinate_name(model, model.first_actuated_dof() + column - tau.offset);
  // lambda: the contacts' forces (point: x, y, z in the world) or wrenches (surface: force
  // and moment in the contact frame), stacked.
  int offset = variables.contact_force(knot).offset;
  for (const Contact& contact : context_->contacts) {
    const int local = column - offset;
    if (local < contact.dimension()) {
      static const char* const components[] = {"force x",  "force y",  "force z",
                                               "moment x", "moment y", "moment z"};
      return "lambda " + model.frames[contact.frame].name + " " +
             (contact.type == ContactType::Point ? std::string(1, "xyz"[local])
                                                 : std::string(components[local]));
    }
    offset += contact.dimension();
  }
  return "variable " + std::to_string(column);
}

std::vector<Transcription::Violation> Transcription::worst_violations(const VectorX<double>& x,
                                                                      int count, double threshold) {
  const VectorX<double> values = constraint_values_at(x);
  const double h = context_->time_step;
  const auto amount = [](double value, double lower, double upper) {
    return std::max({0.0, lower - value, value - upper});
  };
  // The worst `count` of each kind, by a partial sort of the violated entries only.
  const auto worst = [count](std::vector<Violation>& list) {
    const auto by_amount = [](const Violation& a, const Violation& b) {
      return a.amount > b.amount;
    };
    const std::size_t kept = std::min<std::size_t>(list.size(), std::max(count, 0));
    std::partial_sort(list.begin(), list.begin() + kept, list.end(), by_amount);
    list.resize(kept);
  };
  std::vector<Violation> rows;
  for (const PlacedConstraint& placed : constraints_)
    for (int r = 0; r < placed.block->num_rows(); ++r) {
      const int i = placed.first_row + r;
      const double a = amount(values[i], constraint_lower_[i], constraint_upper_[i]);
      if (!(a > threshold)) continue;
      const int knot = knot_layout_.row_knot[i];
      rows.push_back({false, placed.block->name(), placed.block->row_name(r), knot, knot * h,
                      values[i], constraint_lower_[i], constraint_upper_[i], a});
    }
  worst(rows);
  std::vector<Violation> bounds;
  for (int j = 0; j < num_variables(); ++j) {
    const double a = amount(x[j], variable_lower_[j], variable_upper_[j]);
    if (!(a > threshold)) continue;
    const int knot = knot_layout_.variable_knot[j];
    bounds.push_back({true, "variable bounds at knot " + std::to_string(knot), variable_name(j),
                      knot, knot * h, x[j], variable_lower_[j], variable_upper_[j], a});
  }
  worst(bounds);
  rows.insert(rows.end(), bounds.begin(), bounds.end());
  return rows;
}

VectorX<double> Transcription::constraint_values_at(const VectorX<double>& x) {
  check_size(x.size(), num_variables(), "decision variables");
  if (constraints_ready_ && x == x_) return constraint_values_;
  // Evaluated beside the cache, not through set_point: a solver holds on to the point it set
  // (Ipopt's new_x), and a report asked for mid-solve must not move it.
  VectorX<double> values(num_constraints_);
  for (PlacedConstraint& placed : constraints_)
    placed.block->evaluate(x, values.segment(placed.first_row, placed.block->num_rows()), nullptr);
  return values;
}

double Transcription::constraint_violation(const VectorX<double>& x) {
  return std::max(
      largest_bound_violation(constraint_values_at(x), constraint_lower_, constraint_upper_),
      largest_bound_violation(x, variable_lower_, variable_upper_));
}

double Transcription::largest_dynamics_defect(const VectorX<double>& x) {
  const VectorX<double> values = constraint_values_at(x);
  double largest = 0;
  for (const PlacedConstraint& placed : constraints_)
    if (placed.dynamics_defect)
      largest = std::max(
          largest,
          values.segment(placed.first_row, placed.block->num_rows()).cwiseAbs().maxCoeff());
  return largest;
}

Transcription::ViolationStationarity Transcription::violation_stationarity(const VectorX<double>& x,
                                                                           double threshold) {
  check_size(x.size(), num_variables(), "decision variables");
  // Values and Jacobian at x beside the current point, as the other reports.
  VectorX<double> values(num_constraints_), jacobian(jacobian_values_.size());
  for (PlacedConstraint& placed : constraints_) {
    JacobianWriter writer(placed.jacobian, jacobian.data() + placed.first_jacobian_value);
    placed.block->evaluate(x, values.segment(placed.first_row, placed.block->num_rows()), &writer);
  }
  ViolationStationarity result;
  VectorX<double> signed_violation = VectorX<double>::Zero(num_constraints_);
  for (int i = 0; i < num_constraints_; ++i) {
    const double below = constraint_lower_[i] - values[i], above = values[i] - constraint_upper_[i];
    if (below > threshold) signed_violation[i] = -below;
    if (above > threshold) signed_violation[i] = above;
    if (signed_violation[i] != 0) ++result.rows;
  }
  result.violation_norm = signed_violation.norm();
  VectorX<double> gradient = VectorX<double>::Zero(num_variables());
  double jacobian_squares = 0;
  for (std::size_t e = 0; e < jacobian_rows_.size(); ++e) {
    const double c = signed_violation[jacobian_rows_[e]];
    if (c == 0) continue;
    gradient[jacobian_columns_[e]] += jacobian[e] * c;
    jacobian_squares += jacobian[e] * jacobian[e];
  }
  result.jacobian_norm = std::sqrt(jacobian_squares);
  // A bound that stops the descent -gradient is not a direction the violation can use.
  for (int j = 0; j < num_variables(); ++j) {
    const bool fixed = variable_lower_[j] == variable_upper_[j];
    const bool stopped_below = x[j] <= variable_lower_[j] && gradient[j] > 0;
    const bool stopped_above = x[j] >= variable_upper_[j] && gradient[j] < 0;
    if (fixed || stopped_below || stopped_above) gradient[j] = 0;
  }
  result.gradient_norm = gradient.norm();
  return result;
}

}  // namespace torq
