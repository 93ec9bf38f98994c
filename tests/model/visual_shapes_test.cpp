// URDF <visual> elements read for drawing: every geometry kind, origins and colours, and
// the bundled robots' links.
#include "torq/model/visual_shapes.hpp"

#include <gtest/gtest.h>

#include "torq/common/error.hpp"
#include "torq/model/robot_library.hpp"

namespace torq {
namespace {

constexpr const char* kShapesUrdf = R"(<robot name="shapes">
  <material name="red"><color rgba="1 0 0 0.5"/></material>
  <link name="base">
    <visual><origin xyz="0 0 0.1" rpy="0 0 1.5707963267948966"/>
      <geometry><box size="0.3 0.2 0.1"/></geometry><material name="red"/></visual>
    <visual><geometry><sphere radius="0.05"/></geometry></visual>
  </link>
  <link name="arm">
    <visual><geometry><cylinder radius="0.02" length="0.4"/></geometry></visual>
    <visual><geometry><mesh filename="package://arm.stl" scale="2 2 2"/></geometry></visual>
  </link>
  <link name="bare"/>
  <joint name="elbow" type="revolute"><parent link="base"/><child link="arm"/>
    <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="weld" type="fixed"><parent link="arm"/><child link="bare"/></joint>
</robot>)";

TEST(VisualShapes, ReadsEveryGeometryWithItsOriginAndColour) {
  const std::vector<LinkVisual> links = visual_shapes_from_urdf_string(kShapesUrdf, "shapes.urdf");
  ASSERT_EQ(links.size(), 2u) << "a link without <visual> has nothing to draw";
  const LinkVisual& arm = links[0].link == "arm" ? links[0] : links[1];
  const LinkVisual& base = links[0].link == "base" ? links[0] : links[1];
  ASSERT_EQ(base.shapes.size(), 2u);
  EXPECT_EQ(base.shapes[0].type, ShapeType::Box);
  EXPECT_TRUE(base.shapes[0].size.isApprox(Vector3<double>(0.3, 0.2, 0.1)));
  EXPECT_TRUE(base.shapes[0].origin.translation.isApprox(Vector3<double>(0, 0, 0.1)));
  EXPECT_TRUE(base.shapes[0]
                  .origin.act(Vector3<double>(1, 0, 0))
                  .isApprox(Vector3<double>(0, 1, 0.1), 1e-12))
      << "rpy yaw of 90 degrees turns x into y";
  EXPECT_EQ(base.shapes[0].rgba, (std::array<double, 4>{1, 0, 0, 0.5}));
  EXPECT_EQ(base.shapes[1].type, ShapeType::Sphere);
  EXPECT_DOUBLE_EQ(base.shapes[1].radius, 0.05);
  EXPECT_EQ(base.shapes[1].rgba, (std::array<double, 4>{0.7, 0.7, 0.7, 1})) << "no material: grey";
  ASSERT_EQ(arm.shapes.size(), 2u);
  EXPECT_EQ(arm.shapes[0].type, ShapeType::Cylinder);
  EXPECT_DOUBLE_EQ(arm.shapes[0].radius, 0.02);
  EXPECT_DOUBLE_EQ(arm.shapes[0].length, 0.4);
  EXPECT_EQ(arm.shapes[1].type, ShapeType::Mesh);
  EXPECT_EQ(arm.shapes[1].mesh_filename, "package://arm.stl");
  EXPECT_TRUE(arm.shapes[1].mesh_scale.isApprox(Vector3<double>(2, 2, 2)));
}

TEST(VisualShapes, NotAUrdfIsAnInputErrorNamingTheSource) {
  try {
    visual_shapes_from_urdf_string("<robot", "broken.urdf");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_TRUE(std::string(e.what()).starts_with("broken.urdf: ")) << e.what();
  }
}

TEST(VisualShapes, BundledRobotsHaveShapesOnLinksOfTheirModels) {
  for (const std::string& name : builtin_robot_names()) {
    const Robot robot = load_robot(name);
    EXPECT_GE(robot.visuals.size(), 5u) << name;
    for (const LinkVisual& link : robot.visuals)
      EXPECT_TRUE(robot.model.has_frame(link.link)) << name << ": " << link.link;
  }
}

}  // namespace
}  // namespace torq
