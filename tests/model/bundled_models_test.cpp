// The bundled models carry the figures of the reference files they were generated from
// (../shared/robots): masses, inertias, joint placements, axes, limits, frames and poses.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "torq/model/robot_library.hpp"

namespace torq {
namespace {

const std::filesystem::path kReferenceDir = TORQ_REFERENCE_ROBOTS_DIR;

struct BundledCase {
  std::string robot;           // bundled name
  std::string reference_urdf;  // relative to the reference directory
  std::string reference_srdf;  // empty if none
};

std::string read_file(const std::filesystem::path& path) {
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

void expect_near(double a, double b, const std::string& what) {
  if (std::isinf(a) || std::isinf(b))
    EXPECT_EQ(a, b) << what;
  else
    EXPECT_NEAR(a, b, 1e-12 * (1 + std::abs(b))) << what;
}

void expect_same_model(const Model<double>& bundled, const Model<double>& reference) {
  ASSERT_EQ(bundled.nq, reference.nq);
  ASSERT_EQ(bundled.nv, reference.nv);
  ASSERT_EQ(bundled.num_bodies(), reference.num_bodies());
  EXPECT_NEAR(bundled.total_mass(), reference.total_mass(), 1e-12);
  for (int i = 1; i < bundled.num_bodies(); ++i) {
    const std::string body = reference.body_names[i];
    EXPECT_EQ(bundled.body_names[i], body);
    EXPECT_EQ(bundled.joint_names[i], reference.joint_names[i]);
    EXPECT_EQ(bundled.parents[i], reference.parents[i]) << body;
    EXPECT_EQ(bundled.joint_types[i], reference.joint_types[i]) << body;
    EXPECT_LT((bundled.joint_axes[i] - reference.joint_axes[i]).norm(), 1e-12) << body;
    EXPECT_LT((bundled.joint_placements[i].translation - reference.joint_placements[i].translation)
                  .norm(),
              1e-12)
        << body;
    EXPECT_LT(
        (bundled.joint_placements[i].rotation - reference.joint_placements[i].rotation).norm(),
        1e-12)
        << body;
    EXPECT_NEAR(bundled.inertias[i].mass, reference.inertias[i].mass, 1e-12) << body;
    EXPECT_LT((bundled.inertias[i].com - reference.inertias[i].com).norm(), 1e-12) << body;
    EXPECT_LT(
        (bundled.inertias[i].inertia_about_com - reference.inertias[i].inertia_about_com).norm(),
        1e-12)
        << body;
  }
  for (int k = 0; k < bundled.nq; ++k) {
    expect_near(bundled.lower_position_limit[k], reference.lower_position_limit[k],
                "lower limit " + std::to_string(k));
    expect_near(bundled.upper_position_limit[k], reference.upper_position_limit[k],
                "upper limit " + std::to_string(k));
  }
  for (int k = 0; k < bundled.nv; ++k) {
    expect_near(bundled.velocity_limit[k], reference.velocity_limit[k],
                "velocity limit " + std::to_string(k));
    expect_near(bundled.effort_limit[k], reference.effort_limit[k],
                "effort limit " + std::to_string(k));
  }
  ASSERT_EQ(bundled.frames.size(), reference.frames.size());
  for (std::size_t f = 0; f < bundled.frames.size(); ++f) {
    EXPECT_EQ(bundled.frames[f].name, reference.frames[f].name);
    EXPECT_EQ(bundled.frames[f].body, reference.frames[f].body) << reference.frames[f].name;
    EXPECT_LT((bundled.frames[f].placement.translation - reference.frames[f].placement.translation)
                  .norm(),
              1e-12)
        << reference.frames[f].name;
    EXPECT_LT(
        (bundled.frames[f].placement.rotation - reference.frames[f].placement.rotation).norm(),
        1e-12)
        << reference.frames[f].name;
  }
}

void PrintTo(const BundledCase& c, std::ostream* out) { *out << c.robot; }

class BundledModels : public ::testing::TestWithParam<BundledCase> {};

TEST_P(BundledModels, MatchTheReferenceFiles) {
  const BundledCase& c = GetParam();
  const std::filesystem::path urdf = kReferenceDir / c.reference_urdf;
  if (!std::filesystem::exists(urdf)) GTEST_SKIP() << "reference file not available: " << urdf;
  const Robot bundled = load_robot(c.robot);
  // The reference with the same options: same base, same locked joints at the same values.
  ModelOptions options;
  options.floating_base = bundled.model.floating_base;
  options.locked_joints = bundled.model.locked_joints;
  const Model<double> reference = model_from_urdf_file(urdf.string(), options);
  expect_same_model(bundled.model, reference);

  if (c.reference_srdf.empty()) return;
  const auto reference_poses = read_srdf_poses(read_file(kReferenceDir / c.reference_srdf));
  ASSERT_EQ(bundled.reference_configurations.size(), reference_poses.size());
  for (const auto& [pose, values] : reference_poses) {
    ASSERT_TRUE(bundled.reference_configurations.count(pose)) << pose;
    const VectorX<double> expected = configuration_from_pose(reference, values);
    EXPECT_LT((bundled.reference_configurations.at(pose) - expected).norm(), 1e-12) << pose;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Robots, BundledModels,
    ::testing::Values(BundledCase{"iiwa14", "iiwa14/iiwa14.urdf", ""},
                      BundledCase{"anymal_b", "anymal_b/anymal.urdf", "anymal_b/anymal.srdf"},
                      BundledCase{"talos", "talos/talos_reduced.urdf", "talos/talos.srdf"}),
    [](const auto& info) { return info.param.robot; });

TEST(BundledModels, HaveThePaperDegreesOfFreedom) {
  const Robot iiwa = load_robot("iiwa14"), anymal = load_robot("anymal_b"),
              talos = load_robot("talos");
  EXPECT_FALSE(iiwa.model.floating_base);
  EXPECT_EQ(iiwa.model.nv, 7);
  EXPECT_TRUE(anymal.model.floating_base);
  EXPECT_EQ(anymal.model.nq, 18);
  EXPECT_EQ(anymal.model.num_actuated(), 12);
  EXPECT_TRUE(anymal.reference_configurations.count("standing"));
  EXPECT_TRUE(talos.model.floating_base);
  EXPECT_EQ(talos.model.num_actuated(), 27);
  EXPECT_TRUE(talos.reference_configurations.count("half_sitting"));
  for (const char* frame : {"left_sole_link", "right_sole_link"})
    EXPECT_TRUE(talos.model.has_frame(frame));
  for (const char* frame : {"LF_FOOT", "RF_FOOT", "LH_FOOT", "RH_FOOT"})
    EXPECT_TRUE(anymal.model.has_frame(frame));
  EXPECT_TRUE(iiwa.model.has_frame("iiwa_link_ee"));
}

TEST(BundledModels, ShipNoMeshesAndCreditTheirSources) {
  const std::filesystem::path models = std::filesystem::path(TORQ_SOURCE_DIR) / "models";
  const std::string notice = read_file(models / "NOTICE");
  for (const char* source : {"TORA.jl", "example-robot-data", "LGPL-3.0", "BSD-3-Clause", "MIT"})
    EXPECT_NE(notice.find(source), std::string::npos) << source;
  for (const char* file : {"iiwa14/iiwa14.urdf", "anymal_b/anymal_b.urdf", "talos/talos.urdf"}) {
    const std::string urdf = builtin_model_file(file);
    EXPECT_EQ(urdf.find("<mesh"), std::string::npos) << file;
    EXPECT_EQ(urdf.find("package://"), std::string::npos) << file;
  }
}

}  // namespace
}  // namespace torq
