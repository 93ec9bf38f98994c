#include "torq/viewer/mesh_files.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>

namespace torq::viewer {
namespace {

bool is_file(const std::filesystem::path& path) {
  std::error_code error;
  return std::filesystem::is_regular_file(path, error);
}

}  // namespace

std::optional<std::string> find_mesh_file(const std::string& filename,
                                          const std::string& urdf_path) {
  namespace fs = std::filesystem;
  std::error_code error;
  const fs::path urdf_folder = fs::absolute(urdf_path, error).parent_path();
  constexpr std::string_view kFile = "file://", kPackage = "package://";
  if (filename.starts_with(kFile)) {
    const fs::path path = filename.substr(kFile.size());
    return is_file(path) ? std::optional(path.string()) : std::nullopt;
  }
  if (filename.starts_with(kPackage)) {
    const std::string rest = filename.substr(kPackage.size());
    const std::size_t slash = rest.find('/');
    if (slash == std::string::npos) return std::nullopt;
    const std::string package = rest.substr(0, slash);
    const fs::path inside = rest.substr(slash + 1);
    // No ROS here to ask where a package is: look where a checkout usually has it.
    for (fs::path folder = urdf_folder; !folder.empty(); folder = folder.parent_path()) {
      if (folder.filename() == package && is_file(folder / inside))
        return (folder / inside).string();
      if (is_file(folder / package / inside)) return (folder / package / inside).string();
      if (folder == folder.parent_path()) break;
    }
    return std::nullopt;
  }
  const fs::path path =
      fs::path(filename).is_absolute() ? fs::path(filename) : urdf_folder / filename;
  return is_file(path) ? std::optional(path.string()) : std::nullopt;
}

std::string mesh_format(const std::string& path) {
  std::string extension = std::filesystem::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension == ".stl") return "stl";
  if (extension == ".dae") return "dae";
  return "";
}

std::string base64(std::string_view bytes) {
  static constexpr char kDigits[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string text;
  text.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
    std::uint32_t group = 0;
    for (std::size_t j = 0; j < 3; ++j)
      group = (group << 8) | (j < n ? static_cast<unsigned char>(bytes[i + j]) : 0u);
    for (std::size_t j = 0; j < 4; ++j)
      text += j <= n ? kDigits[(group >> (18 - 6 * j)) & 0x3f] : '=';
  }
  return text;
}

}  // namespace torq::viewer
