// Cross-checks torq's reading of URDF files against MuJoCo's own URDF reader (2.2.x) on the
// bundled robots: the joint-space mass matrix M(q), the bias forces h(q, v), the total mass
// and a frame placement. Both libraries read the same bundled URDF text; the only changes
// made for MuJoCo (see prepare_urdf_for_mujoco) leave the dynamics unchanged. Unlike
// mujoco_cross_check_test.cpp, which checks the MJCF torq writes from its Model (the model
// `torq simulate` uses), this route shares nothing with torq's model: it catches an error in
// torq's URDF reader (merging fixed joints, rpy conventions) that both would share.
//
// Coordinates: torq's floating base v = [v_B (world), w_B (base frame), qdot_j] is exactly
// MuJoCo's free-joint qvel = [linear velocity of the body origin in the world frame, angular
// velocity in the body frame], so M and h compare entry by entry once the joints are matched
// by name. Only the orientation coordinates differ (MRP vs quaternion).
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <tinyxml2.h>
#include <unistd.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "mujoco/cross_check.hpp"
#include "torq/algorithms/configuration.hpp"
#include "torq/algorithms/inverse_dynamics.hpp"
#include "torq/algorithms/kinematics.hpp"
#include "torq/algorithms/mass_matrix.hpp"
#include "torq/model/robot_library.hpp"
#include "torq/spatial/mrp.hpp"

namespace torq {
namespace {

using tinyxml2::XMLDocument;
using tinyxml2::XMLElement;

// ---------------------------------------------------------------------------------------
// URDF rewriting for MuJoCo (tinyxml2, independent of torq's own URDF reader)
// ---------------------------------------------------------------------------------------

std::string format_numbers(std::initializer_list<double> values) {
  std::string text;
  char buffer[32];
  for (double x : values) {
    std::snprintf(buffer, sizeof buffer, "%.17g", x);
    if (!text.empty()) text += ' ';
    text += buffer;
  }
  return text;
}

Eigen::Vector3d read_vector3(const XMLElement* element, const char* attribute) {
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  if (const char* text = element ? element->Attribute(attribute) : nullptr) {
    std::istringstream in(text);
    in >> v.x() >> v.y() >> v.z();
  }
  return v;
}

/// URDF rpy (fixed axes x, y, z): R = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Matrix3d rotation_from_rpy(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

/// The <origin> child of `element` (identity if absent) as parentTchild.
Eigen::Isometry3d read_origin(const XMLElement* element) {
  const XMLElement* origin = element->FirstChildElement("origin");
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = rotation_from_rpy(read_vector3(origin, "rpy"));
  T.translation() = read_vector3(origin, "xyz");
  return T;
}

void write_origin(XMLElement* element, const Eigen::Isometry3d& T) {
  XMLElement* origin = element->FirstChildElement("origin");
  if (!origin) origin = element->InsertNewChildElement("origin");
  const Eigen::Vector3d ypr = T.linear().eulerAngles(2, 1, 0);  // R = Rz Ry Rx
  const Eigen::Vector3d& p = T.translation();
  origin->SetAttribute("xyz", format_numbers({p.x(), p.y(), p.z()}).c_str());
  origin->SetAttribute("rpy", format_numbers({ypr[2], ypr[1], ypr[0]}).c_str());
}

/// A link's <inertial>: mass, centre of mass and rotational inertia about the centre of
/// mass, both in the link frame.
struct LinkInertial {
  bool present = false;
  double mass = 0.0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
};

LinkInertial read_inertial(const XMLElement* link) {
  LinkInertial result;
  const XMLElement* inertial = link->FirstChildElement("inertial");
  if (!inertial) return result;
  result.present = true;
  if (const XMLElement* mass = inertial->FirstChildElement("mass"))
    result.mass = mass->DoubleAttribute("value");
  const Eigen::Isometry3d linkTinertial = read_origin(inertial);
  result.com = linkTinertial.translation();
  if (const XMLElement* in = inertial->FirstChildElement("inertia")) {
    Eigen::Matrix3d I;
    I << in->DoubleAttribute("ixx"), in->DoubleAttribute("ixy"), in->DoubleAttribute("ixz"),
        in->DoubleAttribute("ixy"), in->DoubleAttribute("iyy"), in->DoubleAttribute("iyz"),
        in->DoubleAttribute("ixz"), in->DoubleAttribute("iyz"), in->DoubleAttribute("izz");
    result.inertia = linkTinertial.linear() * I * linkTinertial.linear().transpose();
  }
  return result;
}

void write_inertial(XMLElement* link, const LinkInertial& value) {
  if (XMLElement* old = link->FirstChildElement("inertial")) link->DeleteChild(old);
  if (!value.present) return;
  XMLElement* inertial = link->InsertNewChildElement("inertial");
  XMLElement* origin = inertial->InsertNewChildElement("origin");
  origin->SetAttribute("xyz",
                       format_numbers({value.com.x(), value.com.y(), value.com.z()}).c_str());
  origin->SetAttribute("rpy", "0 0 0");
  inertial->InsertNewChildElement("mass")->SetAttribute("value",
                                                        format_numbers({value.mass}).c_str());
  XMLElement* in = inertial->InsertNewChildElement("inertia");
  const Eigen::Matrix3d& I = value.inertia;
  in->SetAttribute("ixx", format_numbers({I(0, 0)}).c_str());
  in->SetAttribute("ixy", format_numbers({I(0, 1)}).c_str());
  in->SetAttribute("ixz", format_numbers({I(0, 2)}).c_str());
  in->SetAttribute("iyy", format_numbers({I(1, 1)}).c_str());
  in->SetAttribute("iyz", format_numbers({I(1, 2)}).c_str());
  in->SetAttribute("izz", format_numbers({I(2, 2)}).c_str());
}

/// The rigid union of `a` and `b`, with `b` given in a frame placed at aTb in a's frame:
/// masses add, the centre of mass is the mass-weighted mean, and each inertia moves to the
/// common centre of mass by the parallel-axis theorem.
LinkInertial combine_inertials(const LinkInertial& a, const LinkInertial& b,
                               const Eigen::Isometry3d& aTb) {
  if (!b.present) return a;
  LinkInertial b_in_a = b;
  b_in_a.com = aTb * b.com;
  b_in_a.inertia = aTb.linear() * b.inertia * aTb.linear().transpose();
  if (!a.present) return b_in_a;

  LinkInertial sum;
  sum.present = true;
  sum.mass = a.mass + b_in_a.mass;
  sum.com = sum.mass > 0 ? ((a.mass * a.com + b_in_a.mass * b_in_a.com) / sum.mass).eval() : a.com;
  const auto about_common_com = [&sum](const LinkInertial& part) -> Eigen::Matrix3d {
    const Eigen::Vector3d d = part.com - sum.com;
    return part.inertia +
           part.mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  };
  sum.inertia = about_common_com(a) + about_common_com(b_in_a);
  return sum;
}

/// MuJoCo's compiler rejects an explicit inertial unless the mass is positive and the
/// principal moments satisfy the triangle inequality A + B >= C.
bool mujoco_rejects_inertial(const LinkInertial& inertial) {
  if (!inertial.present) return false;
  if (inertial.mass <= 0) return true;
  const Eigen::Vector3d moments =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(inertial.inertia).eigenvalues();  // sorted
  return moments[0] <= 0 || moments[0] + moments[1] < moments[2] * (1 - 1e-12);
}

XMLElement* find_link(XMLElement* robot, const std::string& name) {
  for (XMLElement* link = robot->FirstChildElement("link"); link;
       link = link->NextSiblingElement("link"))
    if (name == link->Attribute("name")) return link;
  throw std::runtime_error("URDF has no link '" + name + "'");
}

std::string parent_link_name(const XMLElement* joint) {
  return joint->FirstChildElement("parent")->Attribute("link");
}
std::string child_link_name(const XMLElement* joint) {
  return joint->FirstChildElement("child")->Attribute("link");
}

/// Removes the fixed joint and its child link, folding the child's inertial into the parent
/// link and re-attaching the child's joints to the parent with composed origins.
void merge_fixed_joint_child_into_parent(XMLElement* robot, XMLElement* fixed_joint) {
  XMLElement* parent = find_link(robot, parent_link_name(fixed_joint));
  XMLElement* child = find_link(robot, child_link_name(fixed_joint));
  const Eigen::Isometry3d parentTchild = read_origin(fixed_joint);
  write_inertial(parent,
                 combine_inertials(read_inertial(parent), read_inertial(child), parentTchild));
  for (XMLElement* joint = robot->FirstChildElement("joint"); joint;
       joint = joint->NextSiblingElement("joint")) {
    if (joint == fixed_joint || parent_link_name(joint) != child->Attribute("name")) continue;
    joint->FirstChildElement("parent")->SetAttribute("link", parent->Attribute("name"));
    write_origin(joint, parentTchild * read_origin(joint));
  }
  robot->DeleteChild(fixed_joint);
  robot->DeleteChild(child);
}

/// Finds a fixed joint next to a link whose inertial MuJoCo rejects, or null.
XMLElement* fixed_joint_at_rejected_inertial(XMLElement* robot) {
  for (XMLElement* joint = robot->FirstChildElement("joint"); joint;
       joint = joint->NextSiblingElement("joint")) {
    if (std::string(joint->Attribute("type")) != "fixed") continue;
    if (mujoco_rejects_inertial(read_inertial(find_link(robot, parent_link_name(joint)))) ||
        mujoco_rejects_inertial(read_inertial(find_link(robot, child_link_name(joint)))))
      return joint;
  }
  return nullptr;
}

std::string root_link_name(XMLElement* robot) {
  for (XMLElement* link = robot->FirstChildElement("link"); link;
       link = link->NextSiblingElement("link")) {
    bool is_child = false;
    for (XMLElement* joint = robot->FirstChildElement("joint"); joint && !is_child;
         joint = joint->NextSiblingElement("joint"))
      is_child = child_link_name(joint) == link->Attribute("name");
    if (!is_child) return link->Attribute("name");
  }
  throw std::runtime_error("URDF has no root link");
}

/// The bundled URDF text, rewritten so that MuJoCo 2.2 builds the same rigid-body system as
/// torq does.
std::string prepare_urdf_for_mujoco(const std::string& urdf_text, bool floating_base) {
  XMLDocument doc;
  if (doc.Parse(urdf_text.c_str()) != tinyxml2::XML_SUCCESS)
    throw std::runtime_error(std::string("cannot parse the URDF: ") + doc.ErrorStr());
  XMLElement* robot = doc.FirstChildElement("robot");

  // Geometry plays no part in M or h; dropping it guarantees that no geom contributes mass or
  // inertia, and that no mesh file is looked for.
  for (XMLElement* link = robot->FirstChildElement("link"); link;
       link = link->NextSiblingElement("link"))
    for (const char* tag : {"visual", "collision"})
      while (XMLElement* geometry = link->FirstChildElement(tag)) link->DeleteChild(geometry);

  // MuJoCo rejects physically impossible inertials (e.g. ANYmal's `base`: m = 1e-6 and a
  // rank-1 inertia that a real `base_inertia` link rides on through a fixed joint). torq simply
  // adds up rigidly attached links, so merging such a link with its fixed neighbour (parallel
  // axis theorem, composed origins) is the same rigid body for both.
  while (XMLElement* joint = fixed_joint_at_rejected_inertial(robot))
    merge_fixed_joint_child_into_parent(robot, joint);

  // MuJoCo's URDF reader welds the root link to the world; torq's floating base is a free
  // joint, which MuJoCo's reader makes from a URDF `floating` joint. A link named `world` is
  // MuJoCo's world body itself.
  if (floating_base) {
    const std::string root = root_link_name(robot);
    robot->InsertNewChildElement("link")->SetAttribute("name", "world");
    XMLElement* joint = robot->InsertNewChildElement("joint");
    joint->SetAttribute("name", "floating_base");
    joint->SetAttribute("type", "floating");
    joint->InsertNewChildElement("parent")->SetAttribute("link", "world");
    joint->InsertNewChildElement("child")->SetAttribute("link", root.c_str());
  }

  // Compiler settings, all honoured by the 2.2 URDF reader: keep the inertias exactly as
  // written (no balancing, no lower bounds, none from geoms) and keep every link as its own
  // body (fusestatic="false") so that links on fixed joints, such as LF_FOOT, stay
  // addressable by name.
  XMLElement* mujoco = doc.NewElement("mujoco");
  XMLElement* compiler = mujoco->InsertNewChildElement("compiler");
  compiler->SetAttribute("balanceinertia", "false");
  compiler->SetAttribute("boundmass", "0");
  compiler->SetAttribute("boundinertia", "0");
  compiler->SetAttribute("inertiafromgeom", "false");
  compiler->SetAttribute("discardvisual", "true");
  compiler->SetAttribute("fusestatic", "false");
  robot->InsertFirstChild(mujoco);

  tinyxml2::XMLPrinter printer;
  doc.Print(&printer);
  return printer.CStr();
}

// ---------------------------------------------------------------------------------------
// MuJoCo model and the coordinate correspondence
// ---------------------------------------------------------------------------------------

struct MjModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct MjDataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using MjModelPtr = std::unique_ptr<mjModel, MjModelDeleter>;
using MjDataPtr = std::unique_ptr<mjData, MjDataDeleter>;

/// mj_loadXML reads files only, so the URDF text goes through a temporary file.
MjModelPtr load_mujoco_model(const std::string& urdf_text, const std::string& name) {
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() /
      ("torq_mujoco_" + name + "_" + std::to_string(getpid()) + ".urdf");
  std::ofstream(path) << urdf_text;
  char error[1000] = "";
  MjModelPtr m(mj_loadXML(path.c_str(), nullptr, error, sizeof error));
  std::filesystem::remove(path);
  if (!m) throw std::runtime_error("MuJoCo cannot load " + name + ": " + error);
  return m;
}

/// Where each torq body's joint coordinates live in MuJoCo's qpos and qvel, matched by joint
/// name (the floating base: MuJoCo's free joint on the body of the same name).
struct CoordinateMap {
  std::vector<int> qpos_address;  // per torq body (index 0 unused)
  std::vector<int> dof_address;   // per torq body (index 0 unused)
  std::vector<int> mujoco_dof;    // per entry of torq's v
};

CoordinateMap map_coordinates(const Model<double>& model, const mjModel* m) {
  CoordinateMap map{std::vector<int>(model.num_bodies(), -1),
                    std::vector<int>(model.num_bodies(), -1), std::vector<int>(model.nv, -1)};
  for (int i = 1; i < model.num_bodies(); ++i) {
    int joint = -1;
    if (model.joint_types[i] == JointType::FloatingBaseMRP) {
      const int body = mj_name2id(m, mjOBJ_BODY, model.body_names[i].c_str());
      for (int j = 0; j < m->njnt; ++j)
        if (m->jnt_type[j] == mjJNT_FREE && m->jnt_bodyid[j] == body) joint = j;
    } else {
      joint = mj_name2id(m, mjOBJ_JOINT, model.joint_names[i].c_str());
      const int expected = model.joint_types[i] == JointType::Revolute ? mjJNT_HINGE : mjJNT_SLIDE;
      if (joint >= 0 && m->jnt_type[joint] != expected) joint = -1;
    }
    if (joint < 0)
      throw std::runtime_error("MuJoCo has no joint matching torq's '" + model.joint_names[i] +
                               "'");
    map.qpos_address[i] = m->jnt_qposadr[joint];
    map.dof_address[i] = m->jnt_dofadr[joint];
    for (int k = 0; k < joint_nv(model.joint_types[i]); ++k)
      map.mujoco_dof[model.idx_v[i] + k] = map.dof_address[i] + k;
  }
  return map;
}

/// torq's (q, v) as MuJoCo's (qpos, qvel).
void set_mujoco_state(const Model<double>& model, const CoordinateMap& map,
                      const VectorX<double>& q, const VectorX<double>& v, const mjModel* m,
                      mjData* d) {
  for (int i = 1; i < model.num_bodies(); ++i) {
    mjtNum* qpos = d->qpos + map.qpos_address[i];
    const int iq = model.idx_q[i];
    if (model.joint_types[i] == JointType::FloatingBaseMRP) {
      const Eigen::Quaterniond quat = quaternion_from_mrp(q.segment<3>(iq + 3));
      for (int k = 0; k < 3; ++k) qpos[k] = q[iq + k];
      qpos[3] = quat.w();
      qpos[4] = quat.x();
      qpos[5] = quat.y();
      qpos[6] = quat.z();
    } else {
      qpos[0] = q[iq];
    }
  }
  for (int k = 0; k < model.nv; ++k) d->qvel[map.mujoco_dof[k]] = v[k];
  mj_forward(m, d);
}

/// The robot in both libraries, with the coordinate correspondence.
struct CrossCheckedRobot {
  Robot robot;
  MjModelPtr m;
  MjDataPtr d;
  CoordinateMap map;

  explicit CrossCheckedRobot(const std::string& name)
      : robot(load_robot(name)),
        m(load_mujoco_model(prepare_urdf_for_mujoco(builtin_model_file(name + "/" + name + ".urdf"),
                                                    robot.model.floating_base),
                            name)),
        d(mj_makeData(m.get())),
        map(map_coordinates(robot.model, m.get())) {
    test::disable_everything_but_rigid_body_dynamics(m.get());
  }

  const Model<double>& model() const { return robot.model; }
  const mjModel* mujoco_model() const { return m.get(); }
  void set_state(const VectorX<double>& q, const VectorX<double>& v) const {
    set_mujoco_state(model(), map, q, v, m.get(), d.get());
  }

  /// MuJoCo's M at the state last set, in torq's coordinate order.
  MatrixX<double> mujoco_mass_matrix() const {
    std::vector<mjtNum> row_major(m->nv * m->nv);
    mj_fullM(m.get(), row_major.data(), d->qM);
    MatrixX<double> M(model().nv, model().nv);
    for (int r = 0; r < model().nv; ++r)
      for (int c = 0; c < model().nv; ++c)
        M(r, c) = row_major[map.mujoco_dof[r] * m->nv + map.mujoco_dof[c]];
    return M;
  }

  /// MuJoCo's qfrc_bias at the state last set, in torq's coordinate order.
  VectorX<double> mujoco_bias_forces() const {
    VectorX<double> h(model().nv);
    for (int k = 0; k < model().nv; ++k) h[k] = d->qfrc_bias[map.mujoco_dof[k]];
    return h;
  }
};

// ---------------------------------------------------------------------------------------
// Tests
// ---------------------------------------------------------------------------------------

class MujocoUrdfCrossCheck : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override { robot_ = std::make_unique<CrossCheckedRobot>(GetParam()); }
  std::unique_ptr<CrossCheckedRobot> robot_;
};

TEST_P(MujocoUrdfCrossCheck, SameCoordinatesAndGravity) {
  test::expect_same_coordinates_and_gravity(*robot_);
}
TEST_P(MujocoUrdfCrossCheck, TotalMass) { test::expect_same_total_mass(*robot_); }
TEST_P(MujocoUrdfCrossCheck, MassMatrix) { test::expect_same_mass_matrix(*robot_); }
TEST_P(MujocoUrdfCrossCheck, NonlinearEffects) { test::expect_same_nonlinear_effects(*robot_); }

INSTANTIATE_TEST_SUITE_P(BundledRobots, MujocoUrdfCrossCheck,
                         ::testing::Values("iiwa14", "anymal_b"),
                         [](const auto& info) { return info.param; });

// LF_FOOT is a link on a fixed joint: torq keeps it as a frame of LF_SHANK, MuJoCo
// (fusestatic="false") as a body welded to LF_SHANK through LF_ADAPTER.
TEST(MujocoUrdfCrossCheckAnymal, LeftFrontFootPlacement) {
  const CrossCheckedRobot robot("anymal_b");
  const int body = mj_name2id(robot.m.get(), mjOBJ_BODY, "LF_FOOT");
  ASSERT_GE(body, 0) << "MuJoCo fused LF_FOOT away";
  test::expect_same_frame_placement(robot, "LF_FOOT",
                                    [&](const mjtNum*& position, const mjtNum*& rotation) {
                                      position = robot.d->xpos + 3 * body;
                                      rotation = robot.d->xmat + 9 * body;
                                    });
}

}  // namespace
}  // namespace torq
