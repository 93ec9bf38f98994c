#include "torq/model/urdf.hpp"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "torq/common/error.hpp"
#include "torq/common/text_file.hpp"

namespace torq {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// Collects urdfdom's error messages so that they end up in our exception, not on stderr.
class CapturedUrdfLog : public console_bridge::OutputHandler {
 public:
  CapturedUrdfLog() { console_bridge::useOutputHandler(this); }
  ~CapturedUrdfLog() override { console_bridge::restorePreviousOutputHandler(); }
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR)
      messages_ += (messages_.empty() ? "" : "; ") + text;
  }
  const std::string& messages() const { return messages_; }

 private:
  std::string messages_;
};

bool finite(const urdf::Vector3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

SE3<double> to_se3(const urdf::Pose& pose) {
  const Eigen::Quaterniond quat(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  return {quat.normalized().toRotationMatrix(),
          Vector3<double>(pose.position.x, pose.position.y, pose.position.z)};
}

bool finite(const urdf::Pose& pose) {
  return finite(pose.position) && std::isfinite(pose.rotation.x) &&
         std::isfinite(pose.rotation.y) && std::isfinite(pose.rotation.z) &&
         std::isfinite(pose.rotation.w);
}

/// Builds the torq model while walking the URDF tree depth first.
class UrdfModelBuilder {
 public:
  UrdfModelBuilder(const urdf::ModelInterface& urdf, const ModelOptions& options,
                   std::string source)
      : urdf_(urdf), options_(options), source_(std::move(source)) {}

  Model<double> build() {
    check_locked_joints();
    model_.name = urdf_.getName();
    model_.floating_base = options_.floating_base;
    model_.locked_joints = options_.locked_joints;
    const urdf::LinkConstSharedPtr root = urdf_.getRoot();
    if (!root) fail("the URDF has no root link");
    int root_body = 0;
    if (options_.floating_base) {
      root_body = add_body(0, JointType::FloatingBaseMRP, Vector3<double>::Zero(), SE3<double>(),
                           root->name, "root_joint");
      position_limits(-kInfinity, kInfinity, 6);
      velocity_limits(kInfinity, kInfinity, 6);
    }
    add_link(*root, root_body, SE3<double>(), root_body > 0 ? FrameType::Body : FrameType::Link);
    check_every_body_has_mass();
    return std::move(model_);
  }

 private:
  [[noreturn]] void fail(const std::string& what) const { throw InputError(source_ + ": " + what); }

  void check_locked_joints() const {
    for (const auto& [name, value] : options_.locked_joints) {
      const urdf::JointConstSharedPtr joint = urdf_.getJoint(name);
      if (!joint || joint->type == urdf::Joint::FIXED)
        fail("cannot lock joint '" + name + "': the URDF has no movable joint of that name");
      if (!std::isfinite(value))
        fail("locked joint '" + name + "': the value must be a finite number");
      if (joint->limits && joint->type != urdf::Joint::CONTINUOUS &&
          (value < joint->limits->lower || value > joint->limits->upper)) {
        std::ostringstream msg;
        msg << "locked joint '" << name << "' = " << value << " is outside its limits ["
            << joint->limits->lower << ", " << joint->limits->upper << "]";
        fail(msg.str());
      }
    }
  }

  int add_body(int parent, JointType type, const Vector3<double>& axis,
               const SE3<double>& placement, const std::string& body_name,
               const std::string& joint_name) {
    model_.parents.push_back(parent);
    model_.joint_types.push_back(type);
    model_.joint_axes.push_back(axis);
    model_.joint_placements.push_back(placement);
    model_.inertias.push_back(Inertia<double>());
    model_.idx_q.push_back(model_.nq);
    model_.idx_v.push_back(model_.nv);
    model_.body_names.push_back(body_name);
    model_.joint_names.push_back(joint_name);
    model_.nq += joint_nq(type);
    model_.nv += joint_nv(type);
    return model_.num_bodies() - 1;
  }

  void position_limits(double lower, double upper, int count = 1) {
    for (int k = 0; k < count; ++k) {
      lower_.push_back(lower);
      upper_.push_back(upper);
    }
    finish_limits();
  }
  void velocity_limits(double velocity, double effort, int count = 1) {
    for (int k = 0; k < count; ++k) {
      velocity_.push_back(velocity);
      effort_.push_back(effort);
    }
    finish_limits();
  }
  void finish_limits() {
    model_.lower_position_limit = Eigen::Map<VectorX<double>>(lower_.data(), lower_.size());
    model_.upper_position_limit = Eigen::Map<VectorX<double>>(upper_.data(), upper_.size());
    model_.velocity_limit = Eigen::Map<VectorX<double>>(velocity_.data(), velocity_.size());
    model_.effort_limit = Eigen::Map<VectorX<double>>(effort_.data(), effort_.size());
  }

  void add_frame(const std::string& name, int body, const SE3<double>& placement, FrameType type) {
    // Link and joint names may coincide in a URDF; the first frame of a name wins (links are
    // added before the joints below them, so a link name always means the link).
    if (model_.find_frame(name) >= 0) return;
    model_.frames.push_back({name, body, placement, type});
  }

  /// Adds the inertia of `link` (at bodyMlink) to body `body`, then its subtree.
  void add_link(const urdf::Link& link, int body, const SE3<double>& bodyMlink,
                FrameType frame_type) {
    add_frame(link.name, body, bodyMlink, frame_type);
    if (link.inertial) add_inertial(link, body, bodyMlink);
    for (const urdf::JointSharedPtr& joint : link.child_joints) add_joint(*joint, body, bodyMlink);
  }

  void add_inertial(const urdf::Link& link, int body, const SE3<double>& bodyMlink) {
    const urdf::Inertial& in = *link.inertial;
    const double values[] = {in.mass, in.ixx, in.ixy, in.ixz, in.iyy, in.iyz, in.izz};
    for (double x : values)
      if (!std::isfinite(x)) fail("link '" + link.name + "': <inertial> has a non-finite number");
    if (!finite(in.origin))
      fail("link '" + link.name + "': <inertial><origin> has a non-finite number");
    if (in.mass < 0) fail("link '" + link.name + "': <mass> must be >= 0");
    const SE3<double> linkMinertial = to_se3(in.origin);
    Matrix3<double> I;
    I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    check_positive_semidefinite(link, I);
    const Inertia<double> in_link(in.mass, linkMinertial.translation,
                                  linkMinertial.rotation * I * linkMinertial.rotation.transpose());
    if (body == 0) return;  // a link fixed to the world does not move
    model_.inertias[body] += in_link.transformed_by(bodyMlink);
  }

  /// A rotational inertia with a negative principal moment is not a physical body; it can
  /// make the mass matrix indefinite, so that forward dynamics silently returns nonsense.
  void check_positive_semidefinite(const urdf::Link& link, const Matrix3<double>& I) const {
    const double smallest =
        Eigen::SelfAdjointEigenSolver<Matrix3<double>>(I).eigenvalues().minCoeff();
    const double tolerance = 1e-12 * std::max(1.0, I.cwiseAbs().maxCoeff());
    if (smallest < -tolerance) {
      std::ostringstream msg;
      msg << "link '" << link.name
          << "': <inertia> is not positive semi-definite (smallest principal moment " << smallest
          << ")";
      fail(msg.str());
    }
  }

  void check_position_limits(const urdf::Joint& joint) const {
    if (!joint.limits || joint.type == urdf::Joint::CONTINUOUS ||
        joint.limits->lower <= joint.limits->upper)
      return;
    std::ostringstream msg;
    msg << "joint '" << joint.name << "': <limit> lower = " << joint.limits->lower
        << " is above upper = " << joint.limits->upper;
    fail(msg.str());
  }

  void add_joint(const urdf::Joint& joint, int parent_body, const SE3<double>& bodyMlink) {
    const urdf::LinkConstSharedPtr child = urdf_.getLink(joint.child_link_name);
    if (!child)
      fail("joint '" + joint.name + "': unknown child link '" + joint.child_link_name + "'");
    if (!finite(joint.parent_to_joint_origin_transform) || !finite(joint.axis))
      fail("joint '" + joint.name + "': <origin> or <axis> has a non-finite number");
    const SE3<double> bodyMjoint = bodyMlink * to_se3(joint.parent_to_joint_origin_transform);
    Vector3<double> axis(joint.axis.x, joint.axis.y, joint.axis.z);

    JointType type;
    switch (joint.type) {
      case urdf::Joint::FIXED:
        add_frame(joint.name, parent_body, bodyMjoint, FrameType::FixedJoint);
        add_link(*child, parent_body, bodyMjoint, FrameType::Link);
        return;
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS:
        type = JointType::Revolute;
        break;
      case urdf::Joint::PRISMATIC:
        type = JointType::Prismatic;
        break;
      case urdf::Joint::FLOATING:
        fail("joint '" + joint.name +
             "': type 'floating' is not supported (use the floating-base option)");
      case urdf::Joint::PLANAR:
        fail("joint '" + joint.name + "': type 'planar' is not supported");
      default:
        fail("joint '" + joint.name + "': unsupported joint type");
    }
    if (axis.norm() < 1e-12) fail("joint '" + joint.name + "': <axis> must be a non-zero vector");
    axis.normalize();
    check_position_limits(joint);

    if (const auto locked = options_.locked_joints.find(joint.name);
        locked != options_.locked_joints.end()) {
      const SE3<double> moved = bodyMjoint * one_dof_joint_transform(type, axis, locked->second);
      add_frame(joint.name, parent_body, moved, FrameType::FixedJoint);
      add_link(*child, parent_body, moved, FrameType::Link);
      return;
    }

    const int body = add_body(parent_body, type, axis, bodyMjoint, child->name, joint.name);
    const urdf::JointLimits* limits = joint.limits.get();
    if (joint.type == urdf::Joint::CONTINUOUS || !limits)
      position_limits(-kInfinity, kInfinity);
    else
      position_limits(limits->lower, limits->upper);
    velocity_limits(limits && limits->velocity > 0 ? limits->velocity : kInfinity,
                    limits && limits->effort > 0 ? limits->effort : kInfinity);
    add_frame(child->name, body, SE3<double>(), FrameType::Body);
    add_frame(joint.name, body, SE3<double>(), FrameType::Joint);
    add_link(*child, body, SE3<double>(), FrameType::Body);
  }

  /// Without mass in a body or anything it carries, the mass matrix would be singular.
  void check_every_body_has_mass() const {
    std::vector<double> subtree_mass(model_.num_bodies(), 0.0);
    for (int i = model_.num_bodies() - 1; i >= 1; --i) {
      subtree_mass[i] += model_.inertias[i].mass;
      if (subtree_mass[i] <= 0.0)
        fail("link '" + model_.body_names[i] + "' is moved by joint '" + model_.joint_names[i] +
             "' but neither it nor any link it carries has an <inertial> with positive mass");
      if (model_.parents[i] > 0) subtree_mass[model_.parents[i]] += subtree_mass[i];
    }
  }

  const urdf::ModelInterface& urdf_;
  const ModelOptions& options_;
  std::string source_;
  Model<double> model_;
  std::vector<double> lower_, upper_, velocity_, effort_;
};

}  // namespace

Model<double> model_from_urdf_string(const std::string& urdf_xml, const ModelOptions& options,
                                     const std::string& source) {
  urdf::ModelInterfaceSharedPtr urdf;
  {
    CapturedUrdfLog log;
    try {
      urdf = urdf::parseURDF(urdf_xml);
    } catch (const std::exception& e) {
      throw InputError(source + ": invalid URDF: " + e.what());
    }
    // urdfdom logs some errors and still returns a model: an unparsable <inertial> (e.g. mass
    // "nan") is dropped or zeroed and the link kept. Such a model is not what the file says.
    if (!urdf || !log.messages().empty()) {
      throw InputError(source + ": invalid URDF" +
                       (log.messages().empty() ? "" : ": " + log.messages()));
    }
  }
  return UrdfModelBuilder(*urdf, options, source).build();
}

Model<double> model_from_urdf_file(const std::string& path, const ModelOptions& options) {
  return model_from_urdf_string(read_text_file(path, "URDF"), options, path);
}

}  // namespace torq
