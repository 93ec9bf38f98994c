#pragma once
// A URDF's mesh files, found and embedded in the page of `torq view` (base64), so that the
// page draws them with no file beside it.
#include <optional>
#include <string>
#include <string_view>

namespace torq::viewer {

/// The file a URDF's <mesh filename> names, if it exists: "file://" paths as they are,
/// "package://PACKAGE/PATH" as PATH under a folder PACKAGE in the URDF's folder or one above
/// it (or under the folder above the URDF's that is PACKAGE), other names relative to the
/// URDF's folder.
std::optional<std::string> find_mesh_file(const std::string& filename,
                                          const std::string& urdf_path);

/// "stl" or "dae" from the file's extension (any case), or empty for other formats.
std::string mesh_format(const std::string& path);

/// Standard base64 (RFC 4648) with padding.
std::string base64(std::string_view bytes);

}  // namespace torq::viewer
