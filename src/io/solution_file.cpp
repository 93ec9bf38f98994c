#include "torq/io/solution_file.hpp"

#include <cmath>
#include <filesystem>

#include "torq/common/error.hpp"
#include "torq/common/text_file.hpp"

namespace torq::io {
namespace {

Json rows_json(const std::vector<VectorX<double>>& rows) {
  Json array = Json::array();
  for (const VectorX<double>& row : rows) array.push_back(to_json(row));
  return array;
}

Json stances_json(const std::vector<SolutionStance>& stances) {
  Json json = Json::array();
  for (const SolutionStance& stance : stances)
    json.push_back({{"first_knot", stance.first_knot},
                    {"last_knot", stance.last_knot},
                    {"position", to_json(VectorX<double>(stance.position))},
                    {"rotation", to_json(MatrixX<double>(stance.rotation))}});
  return json;
}

SolutionRobot read_robot(const Json& document, const JsonLocation& root) {
  const JsonLocation where = root.key("robot");
  const Json& robot = required_solution_field(document, root, "robot");
  if (!robot.is_object()) where.fail("expected an object, got " + describe_json_value(robot));
  SolutionRobot result;
  result.model = read_string(required_solution_field(robot, where, "model"), where.key("model"));
  if (robot.contains("floating_base")) {
    if (!robot.at("floating_base").is_boolean())
      where.key("floating_base").fail("expected true or false");
    result.floating_base = robot.at("floating_base").get<bool>();
  }
  if (robot.contains("locked_joints")) {
    const Json& locked = robot.at("locked_joints");
    if (!locked.is_object()) where.key("locked_joints").fail("expected an object of numbers");
    for (const auto& [joint, value] : locked.items()) {
      if (!value.is_number() || !std::isfinite(value.get<double>()))
        where.key("locked_joints").key(joint).fail("expected a finite number");
      result.locked_joints[joint] = value.get<double>();
    }
  }
  return result;
}

/// The solution's robot, loaded as the solve loaded it. A URDF path that does not exist as
/// written is tried relative to the solution file (older solution files wrote it relative to
/// the folder the solve ran in).
Robot load_robot_of(const SolutionRobot& named, const Json& document, const JsonLocation& root,
                    const std::string& path) {
  RobotOptions options;
  if (document.at("robot").contains("floating_base")) options.floating_base = named.floating_base;
  options.locked_joints = named.locked_joints;
  std::string model = named.model;
  bool builtin = false;
  for (const std::string& name : builtin_robot_names()) builtin = builtin || name == model;
  std::error_code error;
  if (!builtin && !std::filesystem::exists(model, error)) {
    const auto beside = std::filesystem::path(path).parent_path() / model;
    if (std::filesystem::exists(beside, error)) model = beside.string();
  }
  try {
    return load_robot(model, options);
  } catch (const InputError& e) {
    root.key("robot").key("model").fail(e.what());
  }
}

/// `count` rows of `size` finite numbers each.
std::vector<VectorX<double>> read_rows(const Json& document, const JsonLocation& root,
                                       const char* key, std::size_t count, int size,
                                       const std::string& count_note) {
  const JsonLocation where = root.key(key);
  const Json& value = required_solution_field(document, root, key);
  if (!value.is_array() || value.size() != count)
    where.fail(
        "expected " + std::to_string(count) + " rows (" + count_note + "), got " +
        (value.is_array() ? std::to_string(value.size()) + " rows" : describe_json_value(value)));
  std::vector<VectorX<double>> rows;
  for (std::size_t i = 0; i < value.size(); ++i)
    rows.push_back(read_finite_numbers(value[i], where.index(i), size));
  return rows;
}

std::vector<SolutionStance> read_stances(const Json& stances, const JsonLocation& where,
                                         int num_knots) {
  if (!stances.is_array()) where.fail("expected a list of stances");
  std::vector<SolutionStance> result;
  for (std::size_t s = 0; s < stances.size(); ++s) {
    const JsonLocation at = where.index(s);
    const Json& stance = stances[s];
    if (!stance.is_object()) at.fail("expected an object {first_knot, last_knot, position}");
    auto knot = [&](const char* key) {
      const Json& k = required_solution_field(stance, at, key);
      if (!k.is_number_integer() || k.get<int>() < 0 || k.get<int>() >= num_knots)
        at.key(key).fail("expected a knot in [0, " + std::to_string(num_knots - 1) + "]");
      return k.get<int>();
    };
    SolutionStance entry;
    entry.first_knot = knot("first_knot");
    entry.last_knot = knot("last_knot");
    if (entry.last_knot < entry.first_knot)
      at.key("last_knot").fail("expected a knot >= first_knot");
    entry.position =
        read_finite_numbers(required_solution_field(stance, at, "position"), at.key("position"), 3);
    if (stance.contains("rotation")) {
      const Json& rows = stance.at("rotation");
      if (!rows.is_array() || rows.size() != 3) at.key("rotation").fail("expected 3 rows");
      for (int r = 0; r < 3; ++r)
        entry.rotation.row(r) =
            read_finite_numbers(rows[r], at.key("rotation").index(r), 3).transpose();
    }
    result.push_back(entry);
  }
  return result;
}

std::vector<SolutionContact> read_contacts(const Json& document, const JsonLocation& root,
                                           const Model<double>& model, int num_knots) {
  const JsonLocation where = root.key("contacts");
  const Json& contacts = required_solution_field(document, root, "contacts");
  if (!contacts.is_array()) where.fail("expected a list, got " + describe_json_value(contacts));
  std::vector<SolutionContact> entries;
  for (std::size_t c = 0; c < contacts.size(); ++c) {
    const JsonLocation at = where.index(c);
    const Json& contact = contacts[c];
    if (!contact.is_object()) at.fail("expected an object {frame, type, dim}");
    SolutionContact entry;
    entry.frame = read_string(required_solution_field(contact, at, "frame"), at.key("frame"));
    if (!model.has_frame(entry.frame))
      at.key("frame").fail("unknown frame '" + entry.frame + "' of robot '" + model.name + "'");
    const std::string type =
        read_string(required_solution_field(contact, at, "type"), at.key("type"));
    if (type != "point" && type != "surface")
      at.key("type").fail("expected point or surface, got '" + type + "'");
    entry.type = type == "point" ? ContactType::Point : ContactType::Surface;
    if (contact.contains("dim") && contact.at("dim") != Json(entry.dimension()))
      at.key("dim").fail("expected " + std::to_string(entry.dimension()) + " for a " + type +
                         " contact");
    if (contact.contains("friction")) {
      const Json& mu = contact.at("friction");
      if (!mu.is_number() || !(mu.get<double>() >= 0))
        at.key("friction").fail("expected a number >= 0");
      entry.friction = mu.get<double>();
    }
    if (contact.contains("sole") && entry.type == ContactType::Surface) {
      const VectorX<double> sole = read_finite_numbers(contact.at("sole"), at.key("sole"), 2);
      if (!(sole.minCoeff() > 0)) at.key("sole").fail("expected two lengths > 0");
      entry.sole = Eigen::Vector2d(sole);
    }
    if (contact.contains("stances"))
      entry.stances = read_stances(contact.at("stances"), at.key("stances"), num_knots);
    entries.push_back(std::move(entry));
  }
  return entries;
}

}  // namespace

const Json& required_solution_field(const Json& object, const JsonLocation& where,
                                    const char* key) {
  if (!object.contains(key))
    where.key(key).fail("missing (expected a solution file of torq solve)");
  return object.at(key);
}

std::string optional_solution_text(const Json& object, const JsonLocation& where, const char* key,
                                   const std::string& fallback) {
  return object.contains(key) ? read_string(object.at(key), where.key(key)) : fallback;
}

int Solution::contact_dimension() const {
  int dimension = 0;
  for (const SolutionContact& contact : contacts) dimension += contact.dimension();
  return dimension;
}

Json solution_json(const Solution& solution) {
  Json json;
  json["task"] = solution.task;
  Json locked = Json::object();
  for (const auto& [joint, value] : solution.robot.locked_joints) locked[joint] = value;
  json["robot"] = {{"model", solution.robot.model},
                   {"floating_base", solution.robot.floating_base},
                   {"locked_joints", locked}};
  json["joint_names"] = solution.joint_names;
  Json contacts = Json::array();
  for (const SolutionContact& contact : solution.contacts) {
    const bool point = contact.type == ContactType::Point;
    Json entry = {{"frame", contact.frame},
                  {"type", point ? "point" : "surface"},
                  {"dim", contact.dimension()},
                  {"friction", contact.friction}};
    if (contact.sole) entry["sole"] = {contact.sole->x(), contact.sole->y()};
    if (contact.stances) entry["stances"] = stances_json(*contact.stances);
    contacts.push_back(entry);
  }
  json["contacts"] = contacts;
  if (!solution.dynamics.empty()) json["dynamics"] = solution.dynamics;
  if (!solution.hessian.empty()) json["hessian"] = solution.hessian;
  json["time_step"] = solution.time_step;
  Json times = Json::array();
  for (double t : solution.times) times.push_back(t);
  json["times"] = times;
  json["q"] = rows_json(solution.q);
  json["v"] = rows_json(solution.v);
  json["tau"] = rows_json(solution.tau);
  json["lambda"] = rows_json(solution.lambda);
  return json;
}

SolutionFile read_solution_file(const std::string& path) {
  return read_solution_text(read_text_file(path, "solution"), path);
}

SolutionFile read_solution_text(const std::string& text, const std::string& path) {
  Json document = parse_json_text(text, path);
  const JsonLocation root(path);
  if (!document.is_object()) root.fail("expected a solution object (solution.json)");

  Solution solution;
  solution.robot = read_robot(document, root);
  Robot robot = load_robot_of(solution.robot, document, root, path);
  const Model<double>& model = robot.model;
  solution.robot.floating_base = model.floating_base;
  solution.robot.locked_joints = model.locked_joints;

  solution.task =
      optional_solution_text(document, root, "task", std::filesystem::path(path).stem());
  solution.dynamics = optional_solution_text(document, root, "dynamics", "");
  solution.hessian = optional_solution_text(document, root, "hessian", "");

  const JsonLocation times_at = root.key("times");
  const VectorX<double> times =
      read_finite_numbers(required_solution_field(document, root, "times"), times_at);
  const int M = static_cast<int>(times.size());
  if (M < 2) times_at.fail("expected at least 2 knots, got " + std::to_string(M));
  for (int k = 1; k < M; ++k)
    if (!(times[k] > times[k - 1])) times_at.index(k).fail("expected increasing times");
  solution.times.assign(times.begin(), times.end());
  solution.time_step = (times[M - 1] - times[0]) / (M - 1);
  if (document.contains("time_step")) {
    const Json& h = document.at("time_step");
    if (!h.is_number() || !(h.get<double>() > 0))
      root.key("time_step").fail("expected a number > 0, got " + describe_json_value(h));
    solution.time_step = h.get<double>();
  }

  // The robot's identity: the names of its actuated joints, in order (files of older torq
  // versions may leave them out; their row sizes are still checked below).
  solution.joint_names = model.actuated_joint_names();
  if (document.contains("joint_names") && document.at("joint_names") != Json(solution.joint_names))
    root.key("joint_names")
        .fail("expected the actuated joints of robot '" + model.name + "' (" +
              std::to_string(model.num_actuated()) + " names, in model order)");
  solution.contacts = read_contacts(document, root, model, M);

  const std::string knots_note = std::to_string(M) + " knots in times";
  const std::string intervals_note = std::to_string(M - 1) + " intervals between the knots";
  solution.q = read_rows(document, root, "q", M, model.nq, knots_note);
  solution.v = read_rows(document, root, "v", M, model.nv, knots_note);
  solution.tau = read_rows(document, root, "tau", M - 1, model.num_actuated(), intervals_note);
  solution.lambda = read_rows(document, root, "lambda", M - 1, solution.contact_dimension(),
                              intervals_note + ", contacts stacked");
  return {std::move(solution), std::move(robot), std::move(document)};
}

}  // namespace torq::io
