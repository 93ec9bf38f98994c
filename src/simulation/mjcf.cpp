#include "torq/simulation/mjcf.hpp"

#include <tinyxml2.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <set>

#include "torq/common/error.hpp"

namespace torq::simulation {
namespace {

using tinyxml2::XMLElement;

std::string numbers(std::initializer_list<double> values) {
  std::string text;
  char buffer[32];
  for (double x : values) {
    std::snprintf(buffer, sizeof buffer, "%.17g", x);
    if (!text.empty()) text += ' ';
    text += buffer;
  }
  return text;
}

std::string vector_text(const Vector3<double>& v) { return numbers({v.x(), v.y(), v.z()}); }

/// MJCF quaternions are w x y z.
std::string quaternion_text(const Matrix3<double>& rotation) {
  const Eigen::Quaterniond q(rotation);
  return numbers({q.w(), q.x(), q.y(), q.z()});
}

void set_placement(XMLElement* element, const SE3<double>& placement) {
  element->SetAttribute("pos", vector_text(placement.translation).c_str());
  element->SetAttribute("quat", quaternion_text(placement.rotation).c_str());
}

/// Writes one shape as a geom's type and size (MuJoCo: half-lengths; a cylinder along its
/// local z, as in URDF). False for a mesh.
bool set_shape(XMLElement* geom, const VisualShape& shape) {
  switch (shape.type) {
    case ShapeType::Box:
      geom->SetAttribute("type", "box");
      geom->SetAttribute("size", vector_text(shape.size / 2).c_str());
      return true;
    case ShapeType::Cylinder:
      geom->SetAttribute("type", "cylinder");
      geom->SetAttribute("size", numbers({shape.radius, shape.length / 2}).c_str());
      return true;
    case ShapeType::Sphere:
      geom->SetAttribute("type", "sphere");
      geom->SetAttribute("size", numbers({shape.radius}).c_str());
      return true;
    case ShapeType::Mesh:
      return false;
  }
  return false;
}

class MjcfWriter {
 public:
  MjcfWriter(const Robot& robot, const MjcfOptions& options)
      : robot_(robot), model_(robot.model), options_(options), bodies_(model_.num_bodies()) {}

  Mjcf write() {
    for (std::size_t c = 0; c < options_.contacts.size(); ++c) {
      const ContactGeometry& contact = options_.contacts[c];
      if (!model_.has_frame(contact.frame))
        throw InputError("contact frame '" + contact.frame + "' is not a frame of robot '" +
                         model_.name + "'");
      if (contact.type == ContactType::Surface && !contact.sole)
        throw InputError("surface contact '" + contact.frame + "' has no sole size");
    }
    XMLElement* mujoco = document_.NewElement("mujoco");
    document_.InsertFirstChild(mujoco);
    mujoco->SetAttribute("model", model_.name.c_str());

    // Inertias exactly as torq holds them: none from geoms, no balancing or lower bounds.
    XMLElement* compiler = mujoco->InsertNewChildElement("compiler");
    compiler->SetAttribute("angle", "radian");
    compiler->SetAttribute("inertiafromgeom", "false");
    compiler->SetAttribute("balanceinertia", "false");
    compiler->SetAttribute("boundmass", "0");
    compiler->SetAttribute("boundinertia", "0");
    XMLElement* option = mujoco->InsertNewChildElement("option");
    option->SetAttribute("timestep", numbers({options_.time_step}).c_str());
    option->SetAttribute("gravity", vector_text(model_.gravity.linear).c_str());
    option->SetAttribute("integrator", "Euler");
    // Room for every contact of a robot on the ground (boxes meet a plane at up to 4 points).
    XMLElement* size = mujoco->InsertNewChildElement("size");
    size->SetAttribute("njmax", 4000);
    size->SetAttribute("nconmax", 1000);

    // Robot geoms collide with the ground only (contype & conaffinity), never with each
    // other: the plan knows nothing of self-collision, and the shapes of neighbouring links
    // overlap at their joints.
    XMLElement* defaults = mujoco->InsertNewChildElement("default");
    XMLElement* geom_defaults = defaults->InsertNewChildElement("geom");
    geom_defaults->SetAttribute("contype", 1);
    geom_defaults->SetAttribute("conaffinity", 0);
    geom_defaults->SetAttribute("condim", 3);
    // MuJoCo takes the larger friction of the two geoms: the robot's equal the ground's.
    geom_defaults->SetAttribute("friction",
                                numbers({options_.ground_friction, 0.005, 0.0001}).c_str());

    for (int i = 1; i < model_.num_bodies(); ++i) children_[model_.parents[i]].push_back(i);
    find_sole_bodies();
    XMLElement* world = mujoco->InsertNewChildElement("worldbody");
    if (options_.ground) {
      XMLElement* ground = world->InsertNewChildElement("geom");
      ground->SetAttribute("name", "ground");
      ground->SetAttribute("type", "plane");
      ground->SetAttribute("size", "0 0 1");
      ground->SetAttribute("contype", 0);
      ground->SetAttribute("conaffinity", 1);
      result_.geoms.push_back({"ground", "", 0, -1});
    }
    bodies_[0] = world;
    add_body_contents(0);
    for (int child : children_[0]) add_body(world, child);

    XMLElement* actuator = mujoco->InsertNewChildElement("actuator");
    for (int i = 1; i < model_.num_bodies(); ++i) {
      if (model_.joint_types[i] == JointType::FloatingBaseMRP) continue;
      XMLElement* motor = actuator->InsertNewChildElement("motor");
      motor->SetAttribute("name", model_.joint_names[i].c_str());
      motor->SetAttribute("joint", model_.joint_names[i].c_str());
      motor->SetAttribute("gear", "1");
      const double limit = model_.effort_limit[model_.idx_v[i]];
      if (std::isfinite(limit)) {
        motor->SetAttribute("ctrllimited", "true");
        motor->SetAttribute("ctrlrange", numbers({-limit, limit}).c_str());
      }
    }
    tinyxml2::XMLPrinter printer;
    document_.Print(&printer);
    result_.xml = printer.CStr();
    return std::move(result_);
  }

 private:
  void add_body(XMLElement* parent, int i) {
    XMLElement* body = parent->InsertNewChildElement("body");
    bodies_[i] = body;
    body->SetAttribute("name", model_.body_names[i].c_str());
    set_placement(body, model_.joint_placements[i]);
    const Inertia<double>& inertia = model_.inertias[i];
    XMLElement* inertial = body->InsertNewChildElement("inertial");
    inertial->SetAttribute("pos", vector_text(inertia.com).c_str());
    inertial->SetAttribute("mass", numbers({inertia.mass}).c_str());
    const Matrix3<double>& I = inertia.inertia_about_com;
    inertial->SetAttribute("fullinertia",
                           numbers({I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2)}).c_str());
    const std::string& joint_name = model_.joint_names[i];
    if (model_.joint_types[i] == JointType::FloatingBaseMRP) {
      body->InsertNewChildElement("freejoint")->SetAttribute("name", joint_name.c_str());
    } else {
      XMLElement* joint = body->InsertNewChildElement("joint");
      joint->SetAttribute("name", joint_name.c_str());
      joint->SetAttribute("type", model_.joint_types[i] == JointType::Revolute ? "hinge" : "slide");
      joint->SetAttribute("axis", vector_text(model_.joint_axes[i]).c_str());
      const double lower = model_.lower_position_limit[model_.idx_q[i]];
      const double upper = model_.upper_position_limit[model_.idx_q[i]];
      if (std::isfinite(lower) && std::isfinite(upper)) {
        joint->SetAttribute("limited", "true");
        joint->SetAttribute("range", numbers({lower, upper}).c_str());
      }
    }
    add_body_contents(i);
    for (int child : children_[i]) add_body(body, child);
  }

  /// The collision shapes of the links merged into body i, and contact geometry at its
  /// contact frames.
  void add_body_contents(int i) {
    XMLElement* body = bodies_[i];
    for (const LinkVisual& link : robot_.collisions) {
      const int frame = model_.find_frame(link.link);
      if (frame < 0 || model_.frames[frame].body != i || sole_bodies_.count(i)) continue;
      const int contact = contact_of_frame(link.link);
      int k = 0;
      for (const VisualShape& shape : link.shapes) {
        XMLElement* geom = document_.NewElement("geom");
        if (!set_shape(geom, shape)) {
          result_.warnings.push_back("link '" + link.link +
                                     "': a mesh collision shape is left out");
          document_.DeleteNode(geom);
          continue;
        }
        body->InsertEndChild(geom);
        const std::string name = link.link + "/collision" + std::to_string(k++);
        geom->SetAttribute("name", name.c_str());
        set_placement(geom, model_.frames[frame].placement * shape.origin);
        result_.geoms.push_back({name, link.link, i, contact});
      }
    }
    for (std::size_t c = 0; c < options_.contacts.size(); ++c) {
      const ContactGeometry& contact = options_.contacts[c];
      const Frame<double>& frame = model_.frames[model_.frame_index(contact.frame)];
      if (frame.body != i) continue;
      XMLElement* site = body->InsertNewChildElement("site");
      site->SetAttribute("name", contact.frame.c_str());
      set_placement(site, frame.placement);
      site->SetAttribute("size", "0.005");
      SE3<double> placement = frame.placement;
      XMLElement* geom = nullptr;
      if (contact.type == ContactType::Surface) {
        geom = body->InsertNewChildElement("geom");
        geom->SetAttribute("type", "box");
        geom->SetAttribute(
            "size",
            numbers({contact.sole->x() / 2, contact.sole->y() / 2, kSoleThickness / 2}).c_str());
        // The box's bottom face is the sole: it lies on the frame's xy plane.
        placement.translation += frame.placement.rotation.col(2) * (kSoleThickness / 2);
      } else if (!link_has_collision(contact.frame)) {
        geom = body->InsertNewChildElement("geom");
        geom->SetAttribute("type", "sphere");
        geom->SetAttribute("size", numbers({kContactSphereRadius}).c_str());
      }
      if (!geom) continue;
      const std::string name = contact.frame + "/contact";
      geom->SetAttribute("name", name.c_str());
      set_placement(geom, placement);
      result_.geoms.push_back({name, contact.frame, i, static_cast<int>(c)});
    }
  }

  /// A sole box stands for its foot: the collision shapes of the sole's body, and of the
  /// bodies it shares a joint origin with (a two-axis ankle), are left out. Primitive shapes
  /// that bound a foot's meshes (TALOS's) reach below the sole, and the robot would stand on
  /// their corners instead of its soles.
  void find_sole_bodies() {
    for (const ContactGeometry& contact : options_.contacts) {
      if (contact.type != ContactType::Surface) continue;
      int body = model_.frames[model_.frame_index(contact.frame)].body;
      while (body > 0) {
        sole_bodies_.insert(body);
        if (model_.joint_placements[body].translation.norm() > 1e-9) break;
        body = model_.parents[body];
      }
    }
  }

  int contact_of_frame(const std::string& frame) const {
    for (std::size_t c = 0; c < options_.contacts.size(); ++c)
      if (options_.contacts[c].frame == frame) return static_cast<int>(c);
    return -1;
  }

  bool link_has_collision(const std::string& link) const {
    for (const LinkVisual& entry : robot_.collisions)
      if (entry.link == link) {
        for (const VisualShape& shape : entry.shapes)
          if (shape.type != ShapeType::Mesh) return true;
      }
    return false;
  }

  const Robot& robot_;
  const Model<double>& model_;
  const MjcfOptions& options_;
  tinyxml2::XMLDocument document_;
  std::vector<XMLElement*> bodies_;
  std::map<int, std::vector<int>> children_;
  std::set<int> sole_bodies_;
  Mjcf result_;
};

}  // namespace

Mjcf mjcf_from_robot(const Robot& robot, const MjcfOptions& options) {
  return MjcfWriter(robot, options).write();
}

}  // namespace torq::simulation
