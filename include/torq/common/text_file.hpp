#pragma once
#include <string>

namespace torq {

/// The whole text of a file. Throws InputError naming the file and `what` it should be
/// (e.g. "URDF") when it is missing, a directory or unreadable.
std::string read_text_file(const std::string& path, const std::string& what);

}  // namespace torq
