// The viewer's mesh files: found beside a URDF as its <mesh filename> names them, and
// embedded as base64 (checked against RFC 4648's test vectors and a byte-by-byte decoding).
#include "torq/viewer/mesh_files.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace torq::viewer {
namespace {

namespace fs = std::filesystem;

TEST(Base64, Rfc4648TestVectors) {
  EXPECT_EQ(base64(""), "");
  EXPECT_EQ(base64("f"), "Zg==");
  EXPECT_EQ(base64("fo"), "Zm8=");
  EXPECT_EQ(base64("foo"), "Zm9v");
  EXPECT_EQ(base64("foob"), "Zm9vYg==");
  EXPECT_EQ(base64("fooba"), "Zm9vYmE=");
  EXPECT_EQ(base64("foobar"), "Zm9vYmFy");
}

/// The bytes a base64 text stands for, decoded digit by digit (independent of the encoder's
/// three-byte groups).
std::string decoded(const std::string& text) {
  const std::string digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string bytes;
  unsigned bits = 0, count = 0;
  for (const char c : text) {
    if (c == '=') break;
    bits = (bits << 6) | static_cast<unsigned>(digits.find(c));
    count += 6;
    if (count >= 8) {
      count -= 8;
      bytes += static_cast<char>((bits >> count) & 0xff);
    }
  }
  return bytes;
}

TEST(Base64, EveryByteValueRoundTrips) {
  std::string bytes;
  for (int i = 0; i < 256; ++i) bytes += static_cast<char>(i);
  for (std::size_t length : {254u, 255u, 256u}) {
    const std::string text = base64(std::string_view(bytes).substr(0, length));
    EXPECT_EQ(text.size(), (length + 2) / 3 * 4);
    EXPECT_EQ(decoded(text), bytes.substr(0, length));
  }
}

TEST(MeshFormat, ByExtensionInAnyCase) {
  EXPECT_EQ(mesh_format("a/b/leg.STL"), "stl");
  EXPECT_EQ(mesh_format("leg.stl"), "stl");
  EXPECT_EQ(mesh_format("body.Dae"), "dae");
  EXPECT_EQ(mesh_format("body.obj"), "");
  EXPECT_EQ(mesh_format("stl"), "");
}

class MeshFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ =
        fs::temp_directory_path() /
        ("torq_mesh_files_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
         "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    // robot_description/urdf/robot.urdf, its meshes in robot_description/meshes and a sibling
    // package other_package/meshes.
    touch(root_ / "robot_description" / "meshes" / "base.stl");
    touch(root_ / "robot_description" / "urdf" / "near.dae");
    touch(root_ / "other_package" / "meshes" / "arm.stl");
    urdf_ = (root_ / "robot_description" / "urdf" / "robot.urdf").string();
    touch(urdf_);
  }
  void TearDown() override { fs::remove_all(root_); }

  static void touch(const fs::path& path) {
    fs::create_directories(path.parent_path());
    std::ofstream(path) << "solid x\n";
  }

  fs::path root_;
  std::string urdf_;
};

TEST_F(MeshFiles, PackagePathsRelativePathsAndFileUrls) {
  // The package is the folder above the URDF's.
  EXPECT_EQ(find_mesh_file("package://robot_description/meshes/base.stl", urdf_),
            (root_ / "robot_description" / "meshes" / "base.stl").string());
  // A package beside it.
  EXPECT_EQ(find_mesh_file("package://other_package/meshes/arm.stl", urdf_),
            (root_ / "other_package" / "meshes" / "arm.stl").string());
  EXPECT_EQ(find_mesh_file("near.dae", urdf_),
            (root_ / "robot_description" / "urdf" / "near.dae").string());
  const std::string absolute = (root_ / "other_package" / "meshes" / "arm.stl").string();
  EXPECT_EQ(find_mesh_file("file://" + absolute, urdf_), absolute);
}

TEST_F(MeshFiles, MissingFilesAreNotFound) {
  EXPECT_EQ(find_mesh_file("package://robot_description/meshes/missing.stl", urdf_), std::nullopt);
  EXPECT_EQ(find_mesh_file("package://no_slash", urdf_), std::nullopt);
  EXPECT_EQ(find_mesh_file("missing.stl", urdf_), std::nullopt);
  EXPECT_EQ(find_mesh_file("file:///nowhere/at/all.stl", urdf_), std::nullopt);
  // A folder is not a mesh file.
  EXPECT_EQ(find_mesh_file("package://robot_description/meshes", urdf_), std::nullopt);
}

}  // namespace
}  // namespace torq::viewer
