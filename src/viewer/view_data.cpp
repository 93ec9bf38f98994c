#include "torq/viewer/view_data.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>

#include "torq/algorithms/kinematics.hpp"
#include "torq/common/error.hpp"
#include "torq/io/solution_file.hpp"
#include "torq/model/robot_library.hpp"
#include "torq/viewer/link_placements.hpp"
#include "torq/viewer/mesh_files.hpp"
#include "torq/viewer/view_page.hpp"

namespace torq::viewer {
namespace {

using io::describe_json_value;
using io::Json;
using io::JsonLocation;
using io::read_finite_numbers;
using io::read_string;

// Rounding keeps a 1000-knot page to a few megabytes: 10 micrometres and 1e-6 of a
// quaternion are far below what a screen shows. Given as steps per unit: an integer divided
// by a power of ten is the double nearest the decimal, which prints short.
constexpr double kPositionResolution = 1e5;
constexpr double kRotationResolution = 1e6;

double rounded(double x, double steps) { return std::round(x * steps) / steps; }

Json position_json(const Vector3<double>& p) {
  return Json::array({rounded(p.x(), kPositionResolution), rounded(p.y(), kPositionResolution),
                      rounded(p.z(), kPositionResolution)});
}

/// x, y, z, w: three.js's order.
Json quaternion_json(const Matrix3<double>& rotation) {
  const Eigen::Quaterniond q(rotation);
  return Json::array({rounded(q.x(), kRotationResolution), rounded(q.y(), kRotationResolution),
                      rounded(q.z(), kRotationResolution), rounded(q.w(), kRotationResolution)});
}

void append_pose(Json& row, const SE3<double>& placement) {
  for (const Json& x : position_json(placement.translation)) row.push_back(x);
  for (const Json& x : quaternion_json(placement.rotation)) row.push_back(x);
}

/// A number the header shows; null (not finite) or absent shows as null.
Json optional_number(const Json& object, const JsonLocation& where, const char* key) {
  if (!object.contains(key) || object.at(key).is_null()) return nullptr;
  if (!object.at(key).is_number())
    where.key(key).fail("expected a number, got " + describe_json_value(object.at(key)));
  return object.at(key);
}

Json shape_json(const VisualShape& shape) {
  Json json;
  switch (shape.type) {
    case ShapeType::Box:
      json["type"] = "box";
      json["size"] = {shape.size.x(), shape.size.y(), shape.size.z()};
      break;
    case ShapeType::Cylinder:
      json["type"] = "cylinder";
      json["radius"] = shape.radius;
      json["length"] = shape.length;
      break;
    case ShapeType::Sphere:
      json["type"] = "sphere";
      json["radius"] = shape.radius;
      break;
    case ShapeType::Mesh:
      json["type"] = "mesh";
      json["filename"] = shape.mesh_filename;
      json["scale"] = {shape.mesh_scale.x(), shape.mesh_scale.y(), shape.mesh_scale.z()};
      break;  // the file's contents are added by embed_mesh
  }
  json["position"] = position_json(shape.origin.translation);
  json["quaternion"] = quaternion_json(shape.origin.rotation);
  json["color"] = {shape.rgba[0], shape.rgba[1], shape.rgba[2], shape.rgba[3]};
  return json;
}

/// Adds a mesh's file (format and base64 bytes) to its shape, or warns that the page will
/// not draw it: a missing mesh costs a link's looks, not the whole page.
void embed_mesh(Json& shape, const std::string& link, const Robot& robot,
                const std::string& solution_path) {
  const std::string filename = shape["filename"];
  const std::optional<std::string> file =
      robot.builtin ? std::nullopt : find_mesh_file(filename, robot.source);
  const std::string format = file ? mesh_format(*file) : "";
  std::ifstream in(file.value_or(""), std::ios::binary);
  std::ostringstream bytes;
  if (!format.empty() && in) bytes << in.rdbuf();
  if (format.empty() || !in) {
    std::cerr << "torq: warning: " << solution_path << ": link '" << link << "': mesh '" << filename
              << "' " << (file ? "is neither STL nor Collada" : "not found beside the URDF")
              << "; the page does not draw it\n";
    return;
  }
  shape["format"] = format;
  shape["data"] = base64(bytes.str());
}

/// Names of the entries of q or v: the base's six (`base`), then the joints.
std::vector<std::string> coordinate_labels(const Model<double>& model,
                                           std::vector<std::string> base) {
  if (!model.floating_base) base.clear();
  for (const std::string& joint : model.actuated_joint_names()) base.push_back(joint);
  return base;
}

const std::vector<std::string> kConfigurationBase = {"base x",     "base y",     "base z",
                                                     "base psi_x", "base psi_y", "base psi_z"};
const std::vector<std::string> kVelocityBase = {"base v_x", "base v_y", "base v_z",
                                                "base w_x", "base w_y", "base w_z"};

Json limit_json(double x) { return std::isfinite(x) ? Json(x) : Json(nullptr); }

/// `x` to 6 significant digits: what a plot can show, in a third of the text of 17.
double plotted(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", x);
  return std::strtod(text, nullptr);
}

Json rows_json(const std::vector<VectorX<double>>& rows) {
  Json json = Json::array();
  for (const VectorX<double>& row : rows) {
    Json values = Json::array();
    for (int i = 0; i < row.size(); ++i) values.push_back(plotted(row[i]));
    json.push_back(values);
  }
  return json;
}

Json series_json(const std::string& title, const std::string& unit,
                 const std::vector<std::string>& labels, const std::vector<VectorX<double>>& rows,
                 const VectorX<double>& lower, const VectorX<double>& upper) {
  Json lower_json = Json::array(), upper_json = Json::array();
  for (int i = 0; i < lower.size(); ++i) lower_json.push_back(limit_json(lower[i]));
  for (int i = 0; i < upper.size(); ++i) upper_json.push_back(limit_json(upper[i]));
  return {{"title", title},      {"unit", unit},
          {"labels", labels},    {"values", rows_json(rows)},
          {"lower", lower_json}, {"upper", upper_json}};
}

/// The limits the solve used: the solution's `limits` (written by torq solve), else the
/// model's.
struct Limits {
  VectorX<double> lower_q, upper_q, velocity, torque;
};

VectorX<double> read_limit_vector(const Json& limits, const JsonLocation& where, const char* key,
                                  const VectorX<double>& fallback) {
  if (!limits.contains(key)) return fallback;
  const Json& value = limits.at(key);
  const JsonLocation at = where.key(key);
  if (!value.is_array() || static_cast<int>(value.size()) != fallback.size())
    at.fail("expected " + std::to_string(fallback.size()) + " numbers or nulls");
  VectorX<double> x(fallback.size());
  for (std::size_t i = 0; i < value.size(); ++i) {
    if (value[i].is_null())
      x[i] = std::numeric_limits<double>::infinity();
    else if (value[i].is_number())
      x[i] = value[i].get<double>();
    else
      at.index(i).fail("expected a number or null, got " + describe_json_value(value[i]));
  }
  return x;
}

Limits read_limits(const Json& solution, const JsonLocation& root, const Model<double>& model) {
  Limits limits{model.lower_position_limit, model.upper_position_limit, model.velocity_limit,
                model.effort_limit.tail(model.num_actuated())};
  if (!solution.contains("limits")) return limits;
  const Json& json = solution.at("limits");
  const JsonLocation where = root.key("limits");
  if (!json.is_object()) where.fail("expected an object");
  limits.lower_q = -read_limit_vector(json, where, "lower_configuration", -limits.lower_q);
  limits.upper_q = read_limit_vector(json, where, "upper_configuration", limits.upper_q);
  limits.velocity = read_limit_vector(json, where, "velocity", limits.velocity);
  limits.torque = read_limit_vector(json, where, "torque", limits.torque);
  return limits;
}

/// A stance as the page draws it: knots and the contact frame's placement.
Json stance_json(int first, int last, const SE3<double>& placement) {
  return {{"first_knot", first},
          {"last_knot", last},
          {"position", position_json(placement.translation)},
          {"quaternion", quaternion_json(placement.rotation)}};
}

/// The stances a solution file gives, as the page draws them.
Json stances_json(const std::vector<io::SolutionStance>& stances) {
  Json json = Json::array();
  for (const io::SolutionStance& stance : stances)
    json.push_back(stance_json(stance.first_knot, stance.last_knot,
                               SE3<double>(stance.rotation, stance.position)));
  return json;
}

/// Older solution files name no stances: the runs of knots with a non-zero force, placed
/// where the frame is at the run's first knot (a point contact's pyramid stands on the
/// ground, world-aligned; a surface's is in its frame).
Json stances_from_forces(const std::vector<Vector3<double>>& forces,
                         const std::vector<SE3<double>>& placements, bool point, double weight) {
  Json json = Json::array();
  const double threshold = 1e-3 * weight;
  int start = -1;
  for (int k = 0; k <= static_cast<int>(forces.size()); ++k) {
    const bool loaded = k < static_cast<int>(forces.size()) && forces[k].norm() > threshold;
    if (loaded && start < 0) start = k;
    if (!loaded && start >= 0) {
      SE3<double> placement = placements[start];
      if (point) placement.rotation.setIdentity();
      json.push_back(stance_json(start, k - 1, placement));
      start = -1;
    }
  }
  return json;
}

Json read_targets(const Json& solution, const JsonLocation& root, const Model<double>& model,
                  int num_knots) {
  Json targets = Json::array();
  if (!solution.contains("targets")) return targets;
  const JsonLocation where = root.key("targets");
  const Json& list = solution.at("targets");
  if (!list.is_array()) where.fail("expected a list");
  // One entry per frame: the page draws each frame's targets as a set or a path.
  std::vector<std::string> frames;
  std::vector<Json> positions;
  for (std::size_t t = 0; t < list.size(); ++t) {
    const JsonLocation at = where.index(t);
    const Json& target = list[t];
    if (!target.is_object()) at.fail("expected an object {frame, knot, position}");
    const std::string frame =
        read_string(io::required_solution_field(target, at, "frame"), at.key("frame"));
    if (!model.has_frame(frame))
      at.key("frame").fail("unknown frame '" + frame + "' of robot '" + model.name + "'");
    const Json& knot = io::required_solution_field(target, at, "knot");
    if (!knot.is_number_integer() || knot.get<int>() < 0 || knot.get<int>() >= num_knots)
      at.key("knot").fail("expected a knot in [0, " + std::to_string(num_knots - 1) + "]");
    if (!target.contains("position")) continue;  // an orientation alone: nothing to mark
    const VectorX<double> p = read_finite_numbers(target.at("position"), at.key("position"), 3);
    std::size_t i = 0;
    while (i < frames.size() && frames[i] != frame) ++i;
    if (i == frames.size()) {
      frames.push_back(frame);
      positions.push_back(Json::array());
    }
    positions[i].push_back(position_json(p));
  }
  for (std::size_t i = 0; i < frames.size(); ++i)
    targets.push_back({{"frame", frames[i]}, {"positions", positions[i]}});
  return targets;
}

Json read_log(const Json& solution, const JsonLocation& root) {
  Json iteration = Json::array(), objective = Json::array(), infeasibility = Json::array();
  if (solution.contains("log")) {
    const JsonLocation where = root.key("log");
    const Json& log = solution.at("log");
    if (!log.is_array()) where.fail("expected a list of iterations");
    for (std::size_t i = 0; i < log.size(); ++i) {
      const JsonLocation at = where.index(i);
      if (!log[i].is_object()) at.fail("expected an object {iter, objective, infeasibility}");
      iteration.push_back(optional_number(log[i], at, "iter"));
      objective.push_back(optional_number(log[i], at, "objective"));
      infeasibility.push_back(optional_number(log[i], at, "infeasibility"));
    }
  }
  return {{"iteration", iteration}, {"objective", objective}, {"infeasibility", infeasibility}};
}

/// The links' shapes, and their world placements at every knot by torq's forward
/// kinematics: `links` and `poses` (per knot, x y z qx qy qz qw of each link).
void add_links(Json& data, const Robot& robot, const std::vector<VectorX<double>>& q,
               const std::string& path) {
  const Model<double>& model = robot.model;
  Json links = Json::array();
  for (const LinkVisual& link : robot.visuals) {
    Json shapes = Json::array();
    for (const VisualShape& shape : link.shapes) {
      shapes.push_back(shape_json(shape));
      if (shape.type == ShapeType::Mesh) embed_mesh(shapes.back(), link.link, robot, path);
    }
    links.push_back({{"name", link.link}, {"shapes", shapes}});
  }
  data["links"] = links;
  const auto link_placements =
      viewer::frame_placements_along(model, viewer::link_frames(model, robot.visuals), q);
  Json poses = Json::array();
  for (const auto& at_knot : link_placements) {
    Json row = Json::array();
    for (const SE3<double>& placement : at_knot) append_pose(row, placement);
    poses.push_back(row);
  }
  data["poses"] = poses;
}

/// Each contact's frame position at every knot, its force in world axes on every interval,
/// and its stances.
Json contacts_data(const std::vector<io::SolutionContact>& contacts, const Model<double>& model,
                   const std::vector<VectorX<double>>& q,
                   const std::vector<VectorX<double>>& lambda, double weight) {
  const int M = static_cast<int>(q.size());
  std::vector<int> contact_frames;
  for (const io::SolutionContact& contact : contacts)
    contact_frames.push_back(model.frame_index(contact.frame));
  const auto contact_placements = viewer::frame_placements_along(model, contact_frames, q);
  Json contacts_json = Json::array();
  int offset = 0;
  for (std::size_t c = 0; c < contacts.size(); ++c) {
    const io::SolutionContact& contact = contacts[c];
    const bool point = contact.type == ContactType::Point;
    std::vector<SE3<double>> placements;
    Json positions = Json::array(), forces = Json::array();
    std::vector<Vector3<double>> world_forces;
    for (int k = 0; k < M; ++k) {
      placements.push_back(contact_placements[k][c]);
      positions.push_back(position_json(placements.back().translation));
    }
    for (int k = 0; k < M - 1; ++k) {
      // FORMULATION.md: a point force is in world axes, a surface wrench in the frame's.
      const Vector3<double> f = lambda[k].segment<3>(offset);
      world_forces.push_back(point ? f : Vector3<double>(placements[k].rotation * f));
      forces.push_back(position_json(world_forces.back()));
    }
    offset += contact.dimension();
    contacts_json.push_back(
        {{"frame", contact.frame},
         {"type", point ? "point" : "surface"},
         {"friction", contact.friction},
         {"sole", contact.sole ? Json::array({contact.sole->x(), contact.sole->y()}) : Json()},
         {"positions", positions},
         {"forces", forces},
         {"stances", contact.stances
                         ? stances_json(*contact.stances)
                         : stances_from_forces(world_forces, placements, point, weight)}});
  }
  return contacts_json;
}

/// q, v, tau and lambda as the plots take them: labels, values, limits, groups.
Json series_data(const Model<double>& model, const std::vector<io::SolutionContact>& contacts,
                 const std::vector<VectorX<double>>& q, const std::vector<VectorX<double>>& v,
                 const std::vector<VectorX<double>>& tau,
                 const std::vector<VectorX<double>>& lambda, const Limits& limits) {
  int contact_dimension = 0;
  std::vector<std::string> contact_labels;
  for (const io::SolutionContact& contact : contacts) {
    const char* point_axes[] = {"f_x", "f_y", "f_z"};
    const char* surface_axes[] = {"f_x", "f_y", "f_z", "m_x", "m_y", "m_z"};
    const bool point = contact.type == ContactType::Point;
    contact_dimension += contact.dimension();
    for (int i = 0; i < contact.dimension(); ++i)
      contact_labels.push_back(contact.frame + " " + (point ? point_axes : surface_axes)[i]);
  }
  const VectorX<double> none =
      VectorX<double>::Constant(contact_dimension, std::numeric_limits<double>::infinity());
  Json series = {
      {"q", series_json("configuration q", "m, rad", coordinate_labels(model, kConfigurationBase),
                        q, limits.lower_q, limits.upper_q)},
      {"v", series_json("velocity v", "m/s, rad/s", coordinate_labels(model, kVelocityBase), v,
                        -limits.velocity, limits.velocity)},
      {"tau", series_json("joint torque tau", "N m, N", model.actuated_joint_names(), tau,
                          -limits.torque, limits.torque)},
      {"lambda",
       series_json("contact force lambda", "N, N m", contact_labels, lambda, -none, none)},
  };
  // Channels plotted together: each contact's components, and a floating base's six.
  auto group = [](const std::string& label, int first, int count) {
    Json channels = Json::array();
    for (int i = first; i < first + count; ++i) channels.push_back(i);
    return Json{{"label", label}, {"channels", channels}};
  };
  Json contact_groups = Json::array(), base_groups = Json::array();
  for (int c = 0, first = 0; c < static_cast<int>(contacts.size()); ++c) {
    contact_groups.push_back(group(contacts[c].frame, first, contacts[c].dimension()));
    first += contacts[c].dimension();
  }
  if (model.floating_base) base_groups.push_back(group("base", 0, 6));
  series["q"]["groups"] = base_groups;
  series["v"]["groups"] = base_groups;
  series["tau"]["groups"] = Json::array();
  series["lambda"]["groups"] = contact_groups;
  return series;
}

}  // namespace

Json view_data(const io::SolutionFile& file, const std::string& path) {
  const Json& solution = file.document;
  const JsonLocation root(path);
  const Robot& robot = file.robot;
  const Model<double>& model = robot.model;
  const std::vector<io::SolutionContact>& contacts = file.solution.contacts;
  const auto& q = file.solution.q;
  const auto& v = file.solution.v;
  const auto& tau = file.solution.tau;
  const auto& lambda = file.solution.lambda;
  const int M = file.solution.num_knots();
  const Limits limits = read_limits(solution, root, model);

  Json data;
  data["file"] = path;
  data["task"] = file.solution.task;
  data["robot"] = robot.builtin ? robot.source : model.name;
  data["dynamics"] = io::optional_solution_text(solution, root, "dynamics", "-");
  data["hessian"] = io::optional_solution_text(solution, root, "hessian", "-");
  data["status"] = io::optional_solution_text(solution, root, "status", "-");
  data["iterations"] = optional_number(solution, root, "iterations");
  data["solve_time_s"] = optional_number(solution, root, "solve_time_s");
  data["objective"] = optional_number(solution, root, "objective");
  data["constraint_violation"] = optional_number(solution, root, "constraint_violation");
  data["times"] = file.solution.times;
  const double weight = model.total_mass() * -model.gravity.linear.z();
  data["weight"] = weight;

  add_links(data, robot, q, path);
  data["contacts"] = contacts_data(contacts, model, q, lambda, weight);
  data["targets"] = read_targets(solution, root, model, M);
  data["series"] = series_data(model, contacts, q, v, tau, lambda, limits);
  data["log"] = read_log(solution, root);
  return data;
}

Json view_data_of_solution(const std::string& path) {
  return view_data(io::read_solution_file(path), path);
}

std::string view_page_of_solutions(const std::vector<Json>& solutions) {
  Json data;
  data["solutions"] = solutions;
  // Invalid UTF-8 in names from a URDF is replaced, as in every JSON torq writes.
  return view_page_html(data.dump(-1, ' ', false, Json::error_handler_t::replace));
}

}  // namespace torq::viewer
