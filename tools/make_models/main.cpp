// torq_make_models: generates the robot model files torq bundles (models/<robot>/*.urdf|srdf)
// from the reference URDF/SRDF files, so that the repository never holds a copy of them.
//
//   torq_make_models REFERENCE_ROBOTS_DIR OUTPUT_MODELS_DIR
//
// The URDF writer keeps the kinematic and dynamic figures (inertials, joint origins, axes,
// limits, dynamics, mimic) exactly, in the source order, and replaces every mesh by primitive
// shapes. The SRDF writer keeps only the reference poses (<group_state>). Every number is
// re-printed in the shortest form that reads back as the same double.
//
// All inputs are read and all outputs built in memory before anything is written, so a bad
// input leaves models/ untouched; each output is written to a temporary file and renamed, so
// no file is ever left half-written.

#include <tinyxml2.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <variant>
#include <vector>

namespace fs = std::filesystem;

namespace {

// ---------------------------------------------------------------------------------------------
// What is bundled, and where it comes from.

struct BundledRobot {
  std::string_view name;         // directory and file stem under OUTPUT_MODELS_DIR
  std::string_view source_urdf;  // relative to REFERENCE_ROBOTS_DIR
  std::string_view source_srdf;  // relative to REFERENCE_ROBOTS_DIR; empty if none
  std::string_view upstream;     // repository and commit, for the header comment
  std::string_view license;
};

constexpr std::array kBundledRobots = {
    BundledRobot{"iiwa14", "iiwa14/iiwa14.urdf", "",
                 "https://github.com/JuliaRobotics/TORA.jl robots/iiwa14.urdf @ 039d3d3e",
                 "MIT (TORA.jl), derived from IFL-CAMP/iiwa_stack (BSD-2-Clause)"},
    BundledRobot{"anymal_b", "anymal_b/anymal.urdf", "anymal_b/anymal.srdf",
                 "https://github.com/Gepetto/example-robot-data "
                 "robots/anymal_b_simple_description @ 39aa9437",
                 "BSD-3-Clause (example-robot-data; ANYbotics anymal_b_simple_description)"},
    BundledRobot{
        "talos", "talos/talos_reduced.urdf", "talos/talos.srdf",
        "https://github.com/Gepetto/example-robot-data robots/talos_data @ 39aa9437",
        "LGPL-3.0 (from stack-of-tasks/talos-data); a derived work, distributed under LGPL-3.0"},
};

// ---------------------------------------------------------------------------------------------
// Errors in an input file. The message names the file, the line and what was expected.

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// ---------------------------------------------------------------------------------------------
// The model, as far as torq keeps it.

struct Vec3 {
  double x = 0, y = 0, z = 0;
  bool operator==(const Vec3&) const = default;
};

struct Pose {
  Vec3 xyz;
  Vec3 rpy;
  bool operator==(const Pose&) const = default;
};

struct Inertia {
  double ixx = 0, ixy = 0, ixz = 0, iyy = 0, iyz = 0, izz = 0;
};

struct Inertial {
  Pose origin;
  double mass = 0;
  Inertia inertia;
};

struct Box {
  Vec3 size;
  bool operator==(const Box&) const = default;
};
struct Cylinder {
  double radius = 0, length = 0;
  bool operator==(const Cylinder&) const = default;
};
struct Sphere {
  double radius = 0;
  bool operator==(const Sphere&) const = default;
};
using Geometry = std::variant<Box, Cylinder, Sphere>;

struct Shape {
  Pose origin;
  Geometry geometry;
  bool operator==(const Shape&) const = default;
};

struct Link {
  std::string name;
  std::optional<Inertial> inertial;
  std::vector<Shape> primitives;    // the source's box/cylinder/sphere geometries, no duplicates
  bool has_other_geometry = false;  // a mesh (or other non-primitive) that must be replaced
};

struct Limit {
  std::optional<double> lower, upper, effort, velocity;
};

struct Dynamics {
  std::optional<double> damping, friction;
};

struct Mimic {
  std::string joint;
  std::optional<double> multiplier, offset;
};

struct Joint {
  std::string name;
  std::string type;
  std::string parent;
  std::string child;
  Pose origin;
  std::optional<Vec3> axis;
  std::optional<Limit> limit;
  std::optional<Dynamics> dynamics;
  std::optional<Mimic> mimic;

  bool movable() const { return type != "fixed"; }
};

// Links and joints in the order the source lists them, which the writer keeps.
struct UrdfModel {
  std::string name;
  std::vector<Link> links;
  std::vector<Joint> joints;
  struct Element {
    bool is_link;
    std::size_t index;
  };
  std::vector<Element> order;
};

struct GroupStateJoint {
  std::string name;
  std::vector<double> values;
};

struct GroupState {
  std::string name;
  std::string group;
  std::vector<GroupStateJoint> joints;
};

struct SrdfModel {
  std::string name;
  std::vector<GroupState> group_states;
};

// ---------------------------------------------------------------------------------------------
// Reading XML, with errors that point into the file.

std::string_view trimmed(std::string_view text) {
  constexpr std::string_view kSpace = " \t\r\n";
  const auto first = text.find_first_not_of(kSpace);
  if (first == std::string_view::npos) return {};
  const auto last = text.find_last_not_of(kSpace);
  return text.substr(first, last - first + 1);
}

std::optional<double> parseDouble(std::string_view text) {
  text = trimmed(text);
  double value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || error != std::errc() || end != text.data() + text.size() ||
      !std::isfinite(value)) {
    return std::nullopt;
  }
  return value;
}

std::optional<std::vector<double>> parseDoubleList(std::string_view text) {
  std::vector<double> values;
  std::istringstream words{std::string(text)};
  std::string word;
  while (words >> word) {
    const auto value = parseDouble(word);
    if (!value) return std::nullopt;
    values.push_back(*value);
  }
  return values;
}

class XmlReader {
 public:
  // Errors name the file by the path it was opened with, so the user can find it.
  explicit XmlReader(const fs::path& path) : file_name_(path.string()) {
    if (!fs::is_regular_file(path)) throw InputError(file_name_ + ": file not found");
    if (document_.LoadFile(file_name_.c_str()) != tinyxml2::XML_SUCCESS) {
      throw InputError(file_name_ + ": not well-formed XML: " + document_.ErrorStr());
    }
  }

  const tinyxml2::XMLElement& root(const char* expected_name) const {
    const tinyxml2::XMLElement* root = document_.RootElement();
    if (root == nullptr || std::string_view(root->Name()) != expected_name) {
      fail(root, std::string("expected the root element <") + expected_name + ">");
    }
    return *root;
  }

  [[noreturn]] void fail(const tinyxml2::XMLElement* at, const std::string& what) const {
    std::string where = file_name_;
    if (at != nullptr) where += ":" + std::to_string(at->GetLineNum());
    throw InputError(where + ": " + what);
  }

  std::string text(const tinyxml2::XMLElement& element, const char* attribute) const {
    const char* value = element.Attribute(attribute);
    if (value == nullptr || trimmed(value).empty()) {
      fail(&element, describe(element) + ": expected a non-empty attribute '" + attribute + "'");
    }
    return std::string(trimmed(value));
  }

  std::optional<double> optionalNumber(const tinyxml2::XMLElement& element,
                                       const char* attribute) const {
    const char* value = element.Attribute(attribute);
    if (value == nullptr) return std::nullopt;
    const auto number = parseDouble(value);
    if (!number) {
      fail(&element, describe(element) + ": expected attribute '" + attribute +
                         "' to be a finite number, got '" + value + "'");
    }
    return number;
  }

  double number(const tinyxml2::XMLElement& element, const char* attribute) const {
    const auto value = optionalNumber(element, attribute);
    if (!value)
      fail(&element, describe(element) + ": expected a number attribute '" + attribute + "'");
    return *value;
  }

  std::vector<double> numbers(const tinyxml2::XMLElement& element, const char* attribute) const {
    const std::string value = text(element, attribute);
    auto values = parseDoubleList(value);
    if (!values || values->empty()) {
      fail(&element, describe(element) + ": expected attribute '" + attribute +
                         "' to be a list of numbers, got '" + value + "'");
    }
    return *values;
  }

  std::optional<Vec3> optionalVec3(const tinyxml2::XMLElement& element,
                                   const char* attribute) const {
    if (element.Attribute(attribute) == nullptr) return std::nullopt;
    const auto values = numbers(element, attribute);
    if (values.size() != 3) {
      fail(&element, describe(element) + ": expected attribute '" + attribute +
                         "' to hold 3 numbers, got " + std::to_string(values.size()));
    }
    return Vec3{values[0], values[1], values[2]};
  }

  Vec3 vec3(const tinyxml2::XMLElement& element, const char* attribute) const {
    const auto value = optionalVec3(element, attribute);
    if (!value) fail(&element, describe(element) + ": expected an attribute '" + attribute + "'");
    return *value;
  }

  // The URDF default for a missing <origin> or a missing xyz/rpy is zero.
  Pose optionalOrigin(const tinyxml2::XMLElement& parent) const {
    const tinyxml2::XMLElement* origin = parent.FirstChildElement("origin");
    if (origin == nullptr) return {};
    return {optionalVec3(*origin, "xyz").value_or(Vec3{}),
            optionalVec3(*origin, "rpy").value_or(Vec3{})};
  }

  const tinyxml2::XMLElement& child(const tinyxml2::XMLElement& parent, const char* name) const {
    const tinyxml2::XMLElement* element = parent.FirstChildElement(name);
    if (element == nullptr) {
      fail(&parent, describe(parent) + ": expected a <" + name + "> element");
    }
    return *element;
  }

 private:
  // "<joint name="LF_HAA">" reads better in an error than a bare line number.
  static std::string describe(const tinyxml2::XMLElement& element) {
    std::string description = std::string("<") + element.Name();
    if (const char* name = element.Attribute("name"))
      description += " name=\"" + std::string(name) + "\"";
    return description + ">";
  }

  std::string file_name_;
  tinyxml2::XMLDocument document_;
};

// ---------------------------------------------------------------------------------------------
// URDF reading

Inertial readInertial(const XmlReader& xml, const tinyxml2::XMLElement& element) {
  Inertial inertial;
  inertial.origin = xml.optionalOrigin(element);
  inertial.mass = xml.number(xml.child(element, "mass"), "value");
  const tinyxml2::XMLElement& inertia = xml.child(element, "inertia");
  inertial.inertia = {xml.number(inertia, "ixx"), xml.number(inertia, "ixy"),
                      xml.number(inertia, "ixz"), xml.number(inertia, "iyy"),
                      xml.number(inertia, "iyz"), xml.number(inertia, "izz")};
  return inertial;
}

// A primitive geometry, or nothing for a mesh or any other shape the generator replaces.
std::optional<Geometry> readPrimitive(const XmlReader& xml, const tinyxml2::XMLElement& geometry) {
  const tinyxml2::XMLElement* shape = geometry.FirstChildElement();
  if (shape == nullptr) xml.fail(&geometry, "<geometry>: expected a shape element inside");
  const std::string_view kind = shape->Name();
  if (kind == "box") return Box{xml.vec3(*shape, "size")};
  if (kind == "cylinder") {
    return Cylinder{xml.number(*shape, "radius"), xml.number(*shape, "length")};
  }
  if (kind == "sphere") return Sphere{xml.number(*shape, "radius")};
  return std::nullopt;
}

void readGeometries(const XmlReader& xml, const tinyxml2::XMLElement& element, Link& link) {
  for (const char* tag : {"visual", "collision"}) {
    for (auto* item = element.FirstChildElement(tag); item; item = item->NextSiblingElement(tag)) {
      const auto primitive = readPrimitive(xml, xml.child(*item, "geometry"));
      if (!primitive) {
        link.has_other_geometry = true;
        continue;
      }
      const Shape shape{xml.optionalOrigin(*item), *primitive};
      // A source often gives the same primitive as both visual and collision.
      if (std::find(link.primitives.begin(), link.primitives.end(), shape) ==
          link.primitives.end()) {
        link.primitives.push_back(shape);
      }
    }
  }
}

Link readLink(const XmlReader& xml, const tinyxml2::XMLElement& element) {
  Link link;
  link.name = xml.text(element, "name");
  if (const auto* inertial = element.FirstChildElement("inertial")) {
    link.inertial = readInertial(xml, *inertial);
  }
  readGeometries(xml, element, link);
  return link;
}

Limit readLimit(const XmlReader& xml, const tinyxml2::XMLElement& element) {
  return {xml.optionalNumber(element, "lower"), xml.optionalNumber(element, "upper"),
          xml.optionalNumber(element, "effort"), xml.optionalNumber(element, "velocity")};
}

Joint readJoint(const XmlReader& xml, const tinyxml2::XMLElement& element) {
  static const std::set<std::string> kJointTypes = {"revolute", "continuous", "prismatic",
                                                    "fixed",    "floating",   "planar"};
  Joint joint;
  joint.name = xml.text(element, "name");
  joint.type = xml.text(element, "type");
  if (!kJointTypes.contains(joint.type)) {
    xml.fail(&element,
             "joint '" + joint.name + "': expected a URDF joint type, got '" + joint.type + "'");
  }
  joint.parent = xml.text(xml.child(element, "parent"), "link");
  joint.child = xml.text(xml.child(element, "child"), "link");
  joint.origin = xml.optionalOrigin(element);
  if (const auto* axis = element.FirstChildElement("axis")) joint.axis = xml.vec3(*axis, "xyz");
  if (const auto* limit = element.FirstChildElement("limit")) joint.limit = readLimit(xml, *limit);
  if (const auto* dynamics = element.FirstChildElement("dynamics")) {
    joint.dynamics = Dynamics{xml.optionalNumber(*dynamics, "damping"),
                              xml.optionalNumber(*dynamics, "friction")};
  }
  if (const auto* mimic = element.FirstChildElement("mimic")) {
    joint.mimic = Mimic{xml.text(*mimic, "joint"), xml.optionalNumber(*mimic, "multiplier"),
                        xml.optionalNumber(*mimic, "offset")};
  }
  // The URDF spec requires effort and velocity limits on these types.
  if (joint.type == "revolute" || joint.type == "prismatic") {
    if (!joint.limit || !joint.limit->effort || !joint.limit->velocity) {
      xml.fail(&element, "joint '" + joint.name + "' (" + joint.type +
                             "): expected <limit> with 'effort' and 'velocity'");
    }
  }
  return joint;
}

// Names are unique, joints connect existing links, and no link has two parents.
void checkTree(const XmlReader& xml, const UrdfModel& model) {
  const auto fail = [&](const std::string& what) { xml.fail(nullptr, what); };
  if (model.links.empty()) fail("expected at least one <link>");
  std::set<std::string> links;
  for (const Link& link : model.links) {
    if (!links.insert(link.name).second) fail("link '" + link.name + "' is defined twice");
  }
  std::set<std::string> joints;
  std::set<std::string> children;
  for (const Joint& joint : model.joints) {
    if (!joints.insert(joint.name).second) fail("joint '" + joint.name + "' is defined twice");
    for (const std::string& end : {joint.parent, joint.child}) {
      if (!links.contains(end)) {
        fail("joint '" + joint.name + "' names an unknown link '" + end + "'");
      }
    }
    if (!children.insert(joint.child).second) {
      fail("link '" + joint.child + "' is the child of more than one joint");
    }
  }
}

UrdfModel readUrdf(const fs::path& path) {
  const XmlReader xml(path);
  const tinyxml2::XMLElement& robot = xml.root("robot");
  UrdfModel model;
  model.name = xml.text(robot, "name");
  for (auto* element = robot.FirstChildElement(); element;
       element = element->NextSiblingElement()) {
    const std::string_view tag = element->Name();
    if (tag == "link") {
      model.order.push_back({true, model.links.size()});
      model.links.push_back(readLink(xml, *element));
    } else if (tag == "joint") {
      model.order.push_back({false, model.joints.size()});
      model.joints.push_back(readJoint(xml, *element));
    }
  }
  checkTree(xml, model);
  return model;
}

// ---------------------------------------------------------------------------------------------
// SRDF reading

GroupState readGroupState(const XmlReader& xml, const tinyxml2::XMLElement& element) {
  GroupState state{xml.text(element, "name"), xml.text(element, "group"), {}};
  for (auto* joint = element.FirstChildElement("joint"); joint;
       joint = joint->NextSiblingElement("joint")) {
    state.joints.push_back({xml.text(*joint, "name"), xml.numbers(*joint, "value")});
  }
  return state;
}

SrdfModel readSrdf(const fs::path& path) {
  const XmlReader xml(path);
  const tinyxml2::XMLElement& robot = xml.root("robot");
  SrdfModel model{xml.text(robot, "name"), {}};
  for (auto* element = robot.FirstChildElement("group_state"); element;
       element = element->NextSiblingElement("group_state")) {
    model.group_states.push_back(readGroupState(xml, *element));
  }
  return model;
}

// ---------------------------------------------------------------------------------------------
// Primitive shapes for links whose source geometry was a mesh

using Mat3 = std::array<std::array<double, 3>, 3>;

constexpr double kMinShapeSize = 0.01;            // m; nothing thinner than 1 cm
constexpr double kCylinderRadiusPerLength = 0.1;  // a limb is about ten times longer than thick
constexpr double kGeneratedDecimals = 1e6;        // generated figures are rounded to 1e-6

// The shapes are approximations, so print them rounded rather than with 17 noisy digits.
// Dividing by the exact power of ten yields the double nearest to the rounded decimal.
double rounded(double value) {
  const double result = std::round(value * kGeneratedDecimals) / kGeneratedDecimals;
  return result == 0 ? 0.0 : result;
}

Vec3 rounded(const Vec3& v) { return {rounded(v.x), rounded(v.y), rounded(v.z)}; }

double norm(const Vec3& v) { return std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z); }

// URDF rpy: R = Rz(yaw) * Ry(pitch) * Rx(roll).
Mat3 rotationFromRpy(const Vec3& rpy) {
  const double cr = std::cos(rpy.x), sr = std::sin(rpy.x);
  const double cp = std::cos(rpy.y), sp = std::sin(rpy.y);
  const double cy = std::cos(rpy.z), sy = std::sin(rpy.z);
  return {{{cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr},
           {sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr},
           {-sp, cp * sr, cp * cr}}};
}

Vec3 rpyFromRotation(const Mat3& r) {
  const double cos_pitch = std::hypot(r[0][0], r[1][0]);
  if (cos_pitch < 1e-9) {  // gimbal lock: put the whole rotation about x into roll
    return {std::atan2(-r[1][2], r[1][1]), std::atan2(-r[2][0], cos_pitch), 0.0};
  }
  return {std::atan2(r[2][1], r[2][2]), std::atan2(-r[2][0], cos_pitch),
          std::atan2(r[1][0], r[0][0])};
}

Mat3 multiply(const Mat3& a, const Mat3& b) {
  Mat3 product{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      for (int k = 0; k < 3; ++k) product[i][j] += a[i][k] * b[k][j];
    }
  }
  return product;
}

struct PrincipalAxes {
  std::array<double, 3> moments;
  Mat3 axes;  // columns are the principal axes; a proper rotation
};

// Cyclic Jacobi iteration. Each step is a plane rotation, so `axes` stays a rotation matrix,
// and a diagonal tensor gives the identity back untouched.
PrincipalAxes principalAxes(const Inertia& inertia) {
  Mat3 a = {{{inertia.ixx, inertia.ixy, inertia.ixz},
             {inertia.ixy, inertia.iyy, inertia.iyz},
             {inertia.ixz, inertia.iyz, inertia.izz}}};
  Mat3 v = {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  constexpr std::array<std::pair<int, int>, 3> kPlanes = {{{0, 1}, {0, 2}, {1, 2}}};
  for (int sweep = 0; sweep < 64; ++sweep) {
    const double off = std::abs(a[0][1]) + std::abs(a[0][2]) + std::abs(a[1][2]);
    const double scale = std::abs(a[0][0]) + std::abs(a[1][1]) + std::abs(a[2][2]);
    if (off <= 1e-15 * scale || off == 0) break;
    for (const auto& [p, q] : kPlanes) {
      if (a[p][q] == 0) continue;
      const double theta = (a[q][q] - a[p][p]) / (2 * a[p][q]);
      const double t = (theta >= 0 ? 1.0 : -1.0) / (std::abs(theta) + std::hypot(theta, 1.0));
      const double c = 1 / std::hypot(t, 1.0), s = t * c;
      for (int k = 0; k < 3; ++k) {
        const double akp = a[k][p], akq = a[k][q];
        a[k][p] = c * akp - s * akq;
        a[k][q] = s * akp + c * akq;
      }
      for (int k = 0; k < 3; ++k) {
        const double apk = a[p][k], aqk = a[q][k];
        a[p][k] = c * apk - s * aqk;
        a[q][k] = s * apk + c * aqk;
      }
      for (int k = 0; k < 3; ++k) {
        const double vkp = v[k][p], vkq = v[k][q];
        v[k][p] = c * vkp - s * vkq;
        v[k][q] = s * vkp + c * vkq;
      }
    }
  }
  return {{a[0][0], a[1][1], a[2][2]}, v};
}

Shape cube(const Vec3& centre) {
  return {{rounded(centre), {}}, Box{{kMinShapeSize, kMinShapeSize, kMinShapeSize}}};
}

// The solid box of the link's mass that has the link's principal moments of inertia. Moments
// that break the triangle inequality (or are zero) give the minimum size on that side.
Shape equivalentInertiaBox(const Inertial& inertial) {
  if (inertial.mass <= 0) return cube(inertial.origin.xyz);
  const PrincipalAxes principal = principalAxes(inertial.inertia);
  const auto& [i0, i1, i2] = principal.moments;
  const auto side = [&](double own, double other_a, double other_b) {
    const double squared = 6 * (other_a + other_b - own) / inertial.mass;
    return std::max(kMinShapeSize, std::sqrt(std::max(0.0, squared)));
  };
  const Vec3 size = rounded(Vec3{side(i0, i1, i2), side(i1, i0, i2), side(i2, i0, i1)});
  const Mat3 rotation = multiply(rotationFromRpy(inertial.origin.rpy), principal.axes);
  return {{rounded(inertial.origin.xyz), rounded(rpyFromRotation(rotation))}, Box{size}};
}

// A cylinder from the link origin to a child joint origin; URDF cylinders lie along local z.
Shape cylinderTowards(const Vec3& end) {
  const double length = norm(end);
  const double pitch = std::atan2(std::hypot(end.x, end.y), end.z);
  const double yaw = std::atan2(end.y, end.x);
  const double radius = std::max(kMinShapeSize, kCylinderRadiusPerLength * length);
  return {{rounded(Vec3{end.x / 2, end.y / 2, end.z / 2}), rounded(Vec3{0, pitch, yaw})},
          Cylinder{rounded(radius), rounded(length)}};
}

// Primitives the source already has are kept as they are (and stand in for the link's mesh
// too); a link described only by meshes gets a cylinder per child joint, or an
// equivalent-inertia box if it has no child far enough away; a frame with no geometry keeps none.
std::vector<Shape> shapesForLink(const Link& link, const std::vector<Vec3>& child_offsets) {
  if (!link.primitives.empty()) return link.primitives;
  if (!link.has_other_geometry) return {};
  std::vector<Shape> shapes;
  for (const Vec3& offset : child_offsets) {
    if (norm(offset) >= kMinShapeSize) shapes.push_back(cylinderTowards(offset));
  }
  if (shapes.empty()) {
    shapes.push_back(link.inertial ? equivalentInertiaBox(*link.inertial) : cube(Vec3{}));
  }
  return shapes;
}

std::vector<Vec3> childJointOffsets(const UrdfModel& model, const std::string& link_name) {
  std::vector<Vec3> offsets;
  for (const Joint& joint : model.joints) {
    if (joint.parent == link_name) offsets.push_back(joint.origin.xyz);
  }
  return offsets;
}

// ---------------------------------------------------------------------------------------------
// Writing

// Shortest text that reads back as the same double ("0.05", not "0.050000000000000003").
std::string formatNumber(double value) {
  if (value == 0) return "0";  // also folds the "-0.0" some sources write
  std::array<char, 32> buffer{};
  const auto [end, error] = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value,
                                          std::chars_format::general);
  if (error != std::errc()) throw std::logic_error("cannot format a number");
  return std::string(buffer.data(), end);
}

std::string formatNumbers(const std::vector<double>& values) {
  std::string text;
  for (double value : values) {
    if (!text.empty()) text += ' ';
    text += formatNumber(value);
  }
  return text;
}

std::string formatVec3(const Vec3& v) { return formatNumbers({v.x, v.y, v.z}); }

std::string escapeXml(std::string_view text) {
  std::string escaped;
  for (char c : text) {
    switch (c) {
      case '&':
        escaped += "&amp;";
        break;
      case '<':
        escaped += "&lt;";
        break;
      case '>':
        escaped += "&gt;";
        break;
      case '"':
        escaped += "&quot;";
        break;
      default:
        escaped += c;
    }
  }
  return escaped;
}

using Attributes = std::vector<std::pair<std::string, std::string>>;

// Two spaces per level, attributes in the order given, one element per line.
class XmlWriter {
 public:
  XmlWriter() { out_ << "<?xml version=\"1.0\"?>\n"; }

  void comment(const std::vector<std::string>& lines) {
    for (std::size_t i = 0; i < lines.size(); ++i) {
      out_ << (i == 0 ? "<!-- " : "     ") << lines[i] << (i + 1 == lines.size() ? " -->\n" : "\n");
    }
  }
  void open(std::string_view tag, const Attributes& attributes = {}) {
    line(tag, attributes, ">");
    ++depth_;
  }
  void close(std::string_view tag) {
    --depth_;
    indent();
    out_ << "</" << tag << ">\n";
  }
  void leaf(std::string_view tag, const Attributes& attributes = {}) {
    line(tag, attributes, "/>");
  }

  std::string text() const { return out_.str(); }

 private:
  void indent() { out_ << std::string(2 * depth_, ' '); }
  void line(std::string_view tag, const Attributes& attributes, std::string_view end) {
    indent();
    out_ << '<' << tag;
    for (const auto& [name, value] : attributes) {
      out_ << ' ' << name << "=\"" << escapeXml(value) << '"';
    }
    out_ << end << '\n';
  }

  std::ostringstream out_;
  int depth_ = 0;
};

void addIfPresent(Attributes& attributes, const char* name, const std::optional<double>& value) {
  if (value) attributes.emplace_back(name, formatNumber(*value));
}

void writeOrigin(XmlWriter& xml, const Pose& pose) {
  xml.leaf("origin", {{"xyz", formatVec3(pose.xyz)}, {"rpy", formatVec3(pose.rpy)}});
}

std::vector<std::string> headerComment(const BundledRobot& robot, std::string_view source) {
  return {"Generated by torq_make_models from " + std::string(source) + " of the reference robots,",
          "from " + std::string(robot.upstream) + ".",
          "License: " + std::string(robot.license) + ".",
          "See models/NOTICE for sources, licenses and changes.",
          "Do not edit by hand; regenerate with `make models`."};
}

constexpr std::string_view kMaterialName = "torq_grey";

void writeGeometry(XmlWriter& xml, const Geometry& geometry) {
  xml.open("geometry");
  if (const auto* box = std::get_if<Box>(&geometry)) {
    xml.leaf("box", {{"size", formatVec3(box->size)}});
  } else if (const auto* cylinder = std::get_if<Cylinder>(&geometry)) {
    xml.leaf("cylinder", {{"radius", formatNumber(cylinder->radius)},
                          {"length", formatNumber(cylinder->length)}});
  } else {
    xml.leaf("sphere", {{"radius", formatNumber(std::get<Sphere>(geometry).radius)}});
  }
  xml.close("geometry");
}

void writeShape(XmlWriter& xml, const Shape& shape) {
  xml.open("visual");
  writeOrigin(xml, shape.origin);
  writeGeometry(xml, shape.geometry);
  xml.leaf("material", {{"name", std::string(kMaterialName)}});
  xml.close("visual");
  xml.open("collision");
  writeOrigin(xml, shape.origin);
  writeGeometry(xml, shape.geometry);
  xml.close("collision");
}

void writeInertial(XmlWriter& xml, const Inertial& inertial) {
  const Inertia& i = inertial.inertia;
  xml.open("inertial");
  writeOrigin(xml, inertial.origin);
  xml.leaf("mass", {{"value", formatNumber(inertial.mass)}});
  xml.leaf("inertia", {{"ixx", formatNumber(i.ixx)},
                       {"ixy", formatNumber(i.ixy)},
                       {"ixz", formatNumber(i.ixz)},
                       {"iyy", formatNumber(i.iyy)},
                       {"iyz", formatNumber(i.iyz)},
                       {"izz", formatNumber(i.izz)}});
  xml.close("inertial");
}

void writeLink(XmlWriter& xml, const Link& link, const std::vector<Shape>& shapes) {
  if (!link.inertial && shapes.empty()) {
    xml.leaf("link", {{"name", link.name}});
    return;
  }
  xml.open("link", {{"name", link.name}});
  if (link.inertial) writeInertial(xml, *link.inertial);
  for (const Shape& shape : shapes) writeShape(xml, shape);
  xml.close("link");
}

void writeJoint(XmlWriter& xml, const Joint& joint) {
  xml.open("joint", {{"name", joint.name}, {"type", joint.type}});
  writeOrigin(xml, joint.origin);
  xml.leaf("parent", {{"link", joint.parent}});
  xml.leaf("child", {{"link", joint.child}});
  if (joint.axis) xml.leaf("axis", {{"xyz", formatVec3(*joint.axis)}});
  if (joint.limit) {
    Attributes attributes;
    addIfPresent(attributes, "lower", joint.limit->lower);
    addIfPresent(attributes, "upper", joint.limit->upper);
    addIfPresent(attributes, "effort", joint.limit->effort);
    addIfPresent(attributes, "velocity", joint.limit->velocity);
    xml.leaf("limit", attributes);
  }
  if (joint.dynamics) {
    Attributes attributes;
    addIfPresent(attributes, "damping", joint.dynamics->damping);
    addIfPresent(attributes, "friction", joint.dynamics->friction);
    xml.leaf("dynamics", attributes);
  }
  if (joint.mimic) {
    Attributes attributes = {{"joint", joint.mimic->joint}};
    addIfPresent(attributes, "multiplier", joint.mimic->multiplier);
    addIfPresent(attributes, "offset", joint.mimic->offset);
    xml.leaf("mimic", attributes);
  }
  xml.close("joint");
}

std::string urdfText(const UrdfModel& model, const BundledRobot& robot) {
  XmlWriter xml;
  xml.comment(headerComment(robot, robot.source_urdf));
  xml.open("robot", {{"name", model.name}});
  xml.open("material", {{"name", std::string(kMaterialName)}});
  xml.leaf("color", {{"rgba", "0.7 0.7 0.7 1"}});
  xml.close("material");
  for (const UrdfModel::Element& element : model.order) {
    if (element.is_link) {
      const Link& link = model.links[element.index];
      writeLink(xml, link, shapesForLink(link, childJointOffsets(model, link.name)));
    } else {
      writeJoint(xml, model.joints[element.index]);
    }
  }
  xml.close("robot");
  return xml.text();
}

// Only the joints the generated URDF can move, plus the floating-base pose: "root_joint" is
// the floating base the loader adds (7 values: position, then quaternion x y z w); values for
// fixed joints would mean nothing.
GroupState keepMovableJoints(const GroupState& state, const std::set<std::string>& movable,
                             const std::string& source) {
  GroupState kept{state.name, state.group, {}};
  std::set<std::string> named;
  for (const GroupStateJoint& joint : state.joints) {
    named.insert(joint.name);
    if (movable.contains(joint.name) || (joint.name == "root_joint" && joint.values.size() == 7)) {
      kept.joints.push_back(joint);
    } else {
      std::cout << "  note: " << source << ": group_state '" << state.name << "': dropped '"
                << joint.name << "' (not a movable joint of the URDF)\n";
    }
  }
  for (const std::string& joint : movable) {
    if (!named.contains(joint)) {
      std::cout << "  note: " << source << ": group_state '" << state.name
                << "' gives no value for movable joint '" << joint << "'\n";
    }
  }
  return kept;
}

std::string srdfText(const SrdfModel& srdf, const UrdfModel& urdf, const BundledRobot& robot) {
  std::set<std::string> movable;
  for (const Joint& joint : urdf.joints) {
    if (joint.movable()) movable.insert(joint.name);
  }
  XmlWriter xml;
  xml.comment(headerComment(robot, robot.source_srdf));
  xml.open("robot", {{"name", srdf.name}});
  for (const GroupState& source_state : srdf.group_states) {
    const GroupState state =
        keepMovableJoints(source_state, movable, std::string(robot.source_srdf));
    xml.open("group_state", {{"name", state.name}, {"group", state.group}});
    for (const GroupStateJoint& joint : state.joints) {
      xml.leaf("joint", {{"name", joint.name}, {"value", formatNumbers(joint.values)}});
    }
    xml.close("group_state");
  }
  xml.close("robot");
  return xml.text();
}

// ---------------------------------------------------------------------------------------------
// Output files

struct OutputFile {
  fs::path path;
  std::string content;
};

std::vector<OutputFile> generateRobot(const BundledRobot& robot, const fs::path& reference_dir,
                                      const fs::path& output_dir) {
  const fs::path robot_dir = output_dir / robot.name;
  const std::string stem(robot.name);
  const UrdfModel urdf = readUrdf(reference_dir / robot.source_urdf);
  std::vector<OutputFile> files = {{robot_dir / (stem + ".urdf"), urdfText(urdf, robot)}};
  if (!robot.source_srdf.empty()) {
    const SrdfModel srdf = readSrdf(reference_dir / robot.source_srdf);
    files.push_back({robot_dir / (stem + ".srdf"), srdfText(srdf, urdf, robot)});
  }
  return files;
}

// Written next to the target and renamed over it: readers see the old file or the new one.
void writeFileAtomically(const OutputFile& file) {
  fs::create_directories(file.path.parent_path());
  fs::path temporary = file.path;
  temporary += ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out << file.content;
    out.close();
    if (!out) {
      std::error_code ignored;
      fs::remove(temporary, ignored);
      throw std::runtime_error("cannot write " + temporary.string());
    }
  }
  fs::rename(temporary, file.path);
}

void run(const fs::path& reference_dir, const fs::path& output_dir) {
  if (!fs::is_directory(reference_dir)) {
    throw InputError(reference_dir.string() + ": expected the reference robots directory");
  }
  std::vector<OutputFile> outputs;
  for (const BundledRobot& robot : kBundledRobots) {
    std::cout << robot.name << ":\n";
    for (OutputFile& file : generateRobot(robot, reference_dir, output_dir)) {
      outputs.push_back(std::move(file));
    }
  }
  for (const OutputFile& file : outputs) {
    writeFileAtomically(file);
    std::cout << "wrote " << file.path.string() << '\n';
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: torq_make_models REFERENCE_ROBOTS_DIR OUTPUT_MODELS_DIR\n";
    return 2;
  }
  try {
    run(argv[1], argv[2]);
    return 0;
  } catch (const std::exception& error) {
    std::cerr << "torq_make_models: error: " << error.what() << '\n';
    return 1;
  }
}
