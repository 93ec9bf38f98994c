#include "torq/simulation/mujoco_robot.hpp"

#include <mujoco/mujoco.h>

#include <cmath>
#include <cstring>

#include "torq/common/error.hpp"
#include "torq/spatial/mrp.hpp"

namespace torq::simulation {
namespace {

/// mj_loadXML reads a named file; a virtual file system holds the text in memory, so that no
/// temporary file is written.
mjModel* compile(const std::string& xml, const std::string& name) {
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const std::string file = "torq_model.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), file.c_str(), static_cast<int>(xml.size())) != 0)
    throw InputError("MuJoCo cannot hold the model of robot '" + name + "' in memory");
  const int index = mj_findFileVFS(vfs.get(), file.c_str());
  std::memcpy(vfs->filedata[index], xml.data(), xml.size());
  char error[1000] = "";
  mjModel* m = mj_loadXML(file.c_str(), vfs.get(), error, sizeof error);
  mj_deleteVFS(vfs.get());
  if (!m) throw InputError("MuJoCo rejects the model of robot '" + name + "': " + error);
  return m;
}

/// Distance from a contact frame within which a contact on the frame's own body is the
/// frame's: the other shapes of a foot (TALOS's ankle rod ends at the sole) touch where the
/// sole does, while a knee or a shin is much farther from the foot.
double attribution_radius(const ContactGeometry& contact) {
  if (contact.type == ContactType::Surface && contact.sole) return contact.sole->norm() / 2 + 0.02;
  return 0.05;
}

}  // namespace

MujocoRobot::MujocoRobot(const Robot& robot, const MjcfOptions& options)
    : model_(robot.model), mjcf_(mjcf_from_robot(robot, options)), contacts_(options.contacts) {
  m_ = compile(mjcf_.xml, model_.name);
  d_ = mj_makeData(m_);
  qpos_address_.assign(model_.num_bodies(), -1);
  mujoco_dof_.assign(model_.nv, -1);
  for (int i = 1; i < model_.num_bodies(); ++i) {
    const int joint = mj_name2id(m_, mjOBJ_JOINT, model_.joint_names[i].c_str());
    if (joint < 0) throw std::logic_error("MJCF lost joint '" + model_.joint_names[i] + "'");
    qpos_address_[i] = m_->jnt_qposadr[joint];
    for (int k = 0; k < joint_nv(model_.joint_types[i]); ++k)
      mujoco_dof_[model_.idx_v[i] + k] = m_->jnt_dofadr[joint] + k;
    if (model_.joint_types[i] != JointType::FloatingBaseMRP)
      actuator_.push_back(mj_name2id(m_, mjOBJ_ACTUATOR, model_.joint_names[i].c_str()));
  }
  // Actuators in the order of v (actuated_joint_names), as torq's tau.
  std::vector<int> by_v(actuator_.size());
  {
    int a = 0;
    std::vector<std::pair<int, int>> order;
    for (int i = 1; i < model_.num_bodies(); ++i)
      if (model_.joint_types[i] != JointType::FloatingBaseMRP)
        order.push_back({model_.idx_v[i], actuator_[a++]});
    std::sort(order.begin(), order.end());
    for (std::size_t k = 0; k < order.size(); ++k) by_v[k] = order[k].second;
  }
  actuator_ = by_v;
  for (const ContactGeometry& contact : contacts_)
    contact_frame_.push_back(model_.frame_index(contact.frame));
  geom_roles_.resize(m_->ngeom);
  for (const GeomRole& role : mjcf_.geoms) {
    const int id = mj_name2id(m_, mjOBJ_GEOM, role.name.c_str());
    if (id < 0) throw std::logic_error("MJCF lost geom '" + role.name + "'");
    geom_roles_[id] = role;
  }
}

MujocoRobot::~MujocoRobot() {
  mj_deleteData(d_);
  mj_deleteModel(m_);
}

double MujocoRobot::time_step() const { return m_->opt.timestep; }

void MujocoRobot::set_state(const VectorX<double>& q, const VectorX<double>& v) {
  for (int i = 1; i < model_.num_bodies(); ++i) {
    mjtNum* qpos = d_->qpos + qpos_address_[i];
    const int iq = model_.idx_q[i];
    if (model_.joint_types[i] == JointType::FloatingBaseMRP) {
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
  for (int k = 0; k < model_.nv; ++k) d_->qvel[mujoco_dof_[k]] = v[k];
  mj_forward(m_, d_);
}

VectorX<double> MujocoRobot::configuration() const {
  VectorX<double> q(model_.nq);
  for (int i = 1; i < model_.num_bodies(); ++i) {
    const mjtNum* qpos = d_->qpos + qpos_address_[i];
    const int iq = model_.idx_q[i];
    if (model_.joint_types[i] == JointType::FloatingBaseMRP) {
      for (int k = 0; k < 3; ++k) q[iq + k] = qpos[k];
      const Eigen::Quaterniond quat(qpos[3], qpos[4], qpos[5], qpos[6]);
      q.segment<3>(iq + 3) = mrp_from_rotation(quat.normalized().toRotationMatrix());
    } else {
      q[iq] = qpos[0];
    }
  }
  return q;
}

VectorX<double> MujocoRobot::velocity() const {
  VectorX<double> v(model_.nv);
  for (int k = 0; k < model_.nv; ++k) v[k] = d_->qvel[mujoco_dof_[k]];
  return v;
}

MatrixX<double> MujocoRobot::mass_matrix() const {
  std::vector<mjtNum> row_major(static_cast<std::size_t>(m_->nv) * m_->nv);
  mj_fullM(m_, row_major.data(), d_->qM);
  MatrixX<double> M(model_.nv, model_.nv);
  for (int r = 0; r < model_.nv; ++r)
    for (int c = 0; c < model_.nv; ++c)
      M(r, c) = row_major[static_cast<std::size_t>(mujoco_dof_[r]) * m_->nv + mujoco_dof_[c]];
  return M;
}

VectorX<double> MujocoRobot::bias_forces() const {
  VectorX<double> h(model_.nv);
  for (int k = 0; k < model_.nv; ++k) h[k] = d_->qfrc_bias[mujoco_dof_[k]];
  return h;
}

void MujocoRobot::set_joint_torques(const VectorX<double>& tau) {
  for (std::size_t k = 0; k < actuator_.size(); ++k) d_->ctrl[actuator_[k]] = tau[k];
}

void MujocoRobot::step() { mj_step(m_, d_); }

void MujocoRobot::forward() { mj_forward(m_, d_); }

ContactReading MujocoRobot::contact_forces() const {
  ContactReading reading;
  int dimension = 0;
  std::vector<int> offset;
  for (const ContactGeometry& contact : contacts_) {
    offset.push_back(dimension);
    dimension += contact.type == ContactType::Point ? 3 : 6;
  }
  reading.lambda = VectorX<double>::Zero(dimension);
  for (int n = 0; n < d_->ncon; ++n) {
    const mjContact& contact = d_->contact[n];
    if (contact.efc_address < 0) continue;  // excluded, or beyond the margin: no force
    // The robot's geom and the sign of the force on it: MuJoCo's contact frame has its
    // normal pointing from geom1 to geom2, and mj_contactForce gives the force geom1 exerts
    // on geom2 in that frame.
    const bool robot_is_second = geom_roles_[contact.geom2].link.size() > 0;
    const GeomRole& role = geom_roles_[robot_is_second ? contact.geom2 : contact.geom1];
    mjtNum local[6];
    mj_contactForce(m_, d_, n, local);
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> frame(contact.frame);
    Vector3<double> force = frame.transpose() * Vector3<double>(local[0], local[1], local[2]);
    if (!robot_is_second) force = -force;
    const Vector3<double> point(contact.pos[0], contact.pos[1], contact.pos[2]);

    int owner = role.contact;
    for (std::size_t c = 0; owner < 0 && c < contacts_.size(); ++c) {
      const int site = mj_name2id(m_, mjOBJ_SITE, contacts_[c].frame.c_str());
      const Vector3<double> origin(d_->site_xpos[3 * site], d_->site_xpos[3 * site + 1],
                                   d_->site_xpos[3 * site + 2]);
      if (model_.frames[contact_frame_[c]].body == role.body &&
          (point - origin).norm() < attribution_radius(contacts_[c]))
        owner = static_cast<int>(c);
    }
    if (owner < 0) {
      if (force.norm() > 0 && std::find(reading.other_links.begin(), reading.other_links.end(),
                                        role.link) == reading.other_links.end())
        reading.other_links.push_back(role.link);
      continue;
    }
    if (contacts_[owner].type == ContactType::Point) {
      reading.lambda.segment<3>(offset[owner]) += force;
    } else {
      const int site = mj_name2id(m_, mjOBJ_SITE, contacts_[owner].frame.c_str());
      const Vector3<double> origin(d_->site_xpos[3 * site], d_->site_xpos[3 * site + 1],
                                   d_->site_xpos[3 * site + 2]);
      const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> rotation(d_->site_xmat +
                                                                                    9 * site);
      // A wrench about the frame's origin, in the frame's axes.
      reading.lambda.segment<3>(offset[owner]) += rotation.transpose() * force;
      reading.lambda.segment<3>(offset[owner] + 3) +=
          rotation.transpose() * (point - origin).cross(force);
    }
  }
  return reading;
}

}  // namespace torq::simulation
