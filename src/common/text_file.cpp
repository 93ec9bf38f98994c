#include "torq/common/text_file.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "torq/common/error.hpp"

namespace torq {

std::string read_text_file(const std::string& path, const std::string& what) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error))
    throw InputError(path + ": is a directory, not a " + what + " file");
  std::ifstream file(path);
  if (!file) {
    const std::string message =
        path + ": cannot open the " + what + " file (missing or unreadable)";
    if (!std::filesystem::exists(path, error)) throw MissingFileError(message);
    throw InputError(message);
  }
  std::stringstream text;
  text << file.rdbuf();
  if (file.bad()) throw InputError(path + ": cannot read the " + what + " file");
  return text.str();
}

}  // namespace torq
