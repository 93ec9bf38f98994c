#include "torq/io/json.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <vector>

#include "torq/common/error.hpp"
#include "torq/common/text_file.hpp"

namespace torq::io {

JsonLocation JsonLocation::key(std::string_view name) const {
  JsonLocation child = *this;
  if (!field_.empty()) child.field_ += '.';
  child.field_ += name;
  return child;
}

JsonLocation JsonLocation::index(std::size_t i) const {
  JsonLocation child = *this;
  // Appending piece by piece also avoids GCC 12's false -Wrestrict on "literal" + string.
  child.field_ += '[';
  child.field_ += std::to_string(i);
  child.field_ += ']';
  return child;
}

void JsonLocation::fail(const std::string& what) const {
  throw InputError(source_ + ": " + (field_.empty() ? "" : field_ + ": ") + what);
}

namespace {

/// nlohmann's messages start with "[json.exception.parse_error.101] ", which only helps
/// someone reading its source.
std::string without_exception_id(const std::string& message) {
  const auto end_of_id = message.find("] ");
  return message.starts_with("[json.exception.") && end_of_id != std::string::npos
             ? message.substr(end_of_id + 2)
             : message;
}

/// Parser callback state: the keys seen so far in each object being parsed.
class DuplicateKeyCheck {
 public:
  explicit DuplicateKeyCheck(std::string source) : source_(std::move(source)) {}

  bool operator()(int, Json::parse_event_t event, Json& parsed) {
    switch (event) {
      case Json::parse_event_t::object_start:
        open_objects_.emplace_back();
        break;
      case Json::parse_event_t::object_end:
        open_objects_.pop_back();
        break;
      case Json::parse_event_t::key: {
        const std::string key = parsed.get<std::string>();
        if (!open_objects_.back().insert(key).second)
          throw InputError(source_ + ": key '" + key + "' appears twice in one object");
        break;
      }
      default:
        break;
    }
    return true;
  }

 private:
  std::string source_;
  std::vector<std::set<std::string>> open_objects_;
};

}  // namespace

Json read_json_file(const std::string& path) {
  return parse_json_text(read_text_file(path, "JSON input"), path);
}

Json parse_json_text(const std::string& text, const std::string& source) {
  try {
    return Json::parse(text, DuplicateKeyCheck(source));
  } catch (const Json::exception& e) {
    // parse_error for bad syntax, out_of_range for a number such as 1e999.
    throw InputError(source + ": malformed JSON: " + without_exception_id(e.what()));
  }
}

std::string describe_json_value(const Json& value) {
  if (value.is_string()) return "the string " + value.dump();
  if (value.is_null()) return "null";
  if (value.is_boolean()) return value.get<bool>() ? "true" : "false";
  if (value.is_number()) return "the number " + value.dump();
  return std::string(value.is_array() ? "an array" : "an object");
}

void reject_unknown_keys(const Json& object, const JsonLocation& where,
                         std::initializer_list<std::string_view> allowed) {
  for (const auto& [key, value] : object.items()) {
    bool known = false;
    std::string allowed_list;
    for (std::string_view name : allowed) {
      known = known || key == name;
      allowed_list += (allowed_list.empty() ? "" : ", ") + std::string(name);
    }
    if (!known) where.fail("unknown key '" + key + "' (expected one of: " + allowed_list + ")");
  }
}

namespace {

double read_finite_number(const Json& value, const JsonLocation& where) {
  // is_number() excludes booleans; strings such as "nan" are not numbers either.
  if (!value.is_number()) where.fail("expected a number, got " + describe_json_value(value));
  const double x = value.get<double>();
  // JSON text cannot say NaN, but 1e999 parses to infinity.
  if (!std::isfinite(x)) where.fail("expected a finite number, got " + value.dump());
  return x;
}

}  // namespace

VectorX<double> read_finite_numbers(const Json& value, const JsonLocation& where) {
  if (!value.is_array())
    where.fail("expected an array of numbers, got " + describe_json_value(value));
  VectorX<double> x(static_cast<Eigen::Index>(value.size()));
  for (std::size_t k = 0; k < value.size(); ++k)
    x[static_cast<Eigen::Index>(k)] = read_finite_number(value[k], where.index(k));
  return x;
}

VectorX<double> read_finite_numbers(const Json& value, const JsonLocation& where, int expected_size,
                                    std::string_view size_note) {
  std::string expected = "expected " + std::to_string(expected_size) + " numbers";
  if (!size_note.empty()) expected.append(" ").append(size_note);
  if (!value.is_array()) where.fail(expected + ", got " + describe_json_value(value));
  if (value.size() != static_cast<std::size_t>(expected_size))
    where.fail(expected + ", got " + std::to_string(value.size()));
  return read_finite_numbers(value, where);
}

std::string read_string(const Json& value, const JsonLocation& where) {
  if (!value.is_string()) where.fail("expected a string, got " + describe_json_value(value));
  return value.get<std::string>();
}

Json number_or_null(double x) { return std::isfinite(x) ? Json(x) : Json(nullptr); }

Json to_json(const VectorX<double>& x) {
  Json array = Json::array();
  for (double value : x) array.push_back(number_or_null(value));
  return array;
}

Json to_json(const MatrixX<double>& m) {
  Json rows = Json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    rows.push_back(to_json(VectorX<double>(m.row(i).transpose())));
  return rows;
}

namespace {

std::string compact_text(const Json& value) {
  return value.dump(-1, ' ', false, Json::error_handler_t::replace);
}

/// Arrays of numbers on one line, everything else indented: a 33 x 33 mass matrix is then 33
/// lines rather than a thousand.
void append_readable(std::string& out, const Json& value, int depth) {
  if (!value.is_structured() || value.empty()) {
    out += compact_text(value);
    return;
  }
  const bool flat = value.is_array() && std::none_of(value.begin(), value.end(), [](const Json& x) {
                      return x.is_structured();
                    });
  const char open = value.is_array() ? '[' : '{';
  const char close = value.is_array() ? ']' : '}';
  out += open;
  const std::string indent(2 * (depth + 1), ' ');
  bool first = true;
  for (const auto& item : value.items()) {
    out += first ? "" : ",";
    if (!flat)
      out.append("\n").append(indent);
    else if (!first)
      out += ' ';
    first = false;
    if (value.is_object()) out.append(compact_text(Json(item.key()))).append(": ");
    append_readable(out, item.value(), depth + 1);
  }
  if (!flat) out.append("\n").append(2 * depth, ' ');
  out += close;
}

}  // namespace

std::string to_text(const Json& json) {
  std::string out;
  append_readable(out, json, 0);
  out += '\n';
  return out;
}

namespace {

std::string system_error_text() { return std::strerror(errno); }

/// Writes all of `text` to `fd` and flushes it to the disk; false on any failure.
bool write_all(int fd, const std::string& text) {
  std::size_t written = 0;
  while (written < text.size()) {
    const ssize_t n = ::write(fd, text.data() + written, text.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    written += static_cast<std::size_t>(n);
  }
  return ::fsync(fd) == 0;
}

/// mkstemp creates files readable by the owner only; an output file should get the usual
/// permissions (0666 minus the umask), like any file the shell creates.
void give_default_permissions(int fd) {
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::fchmod(fd, 0666 & ~mask);
}

// The temporary file being written, for remove_temporary_output_file: a fixed buffer, since
// a signal handler may read it at any moment (empty: none).
char g_temporary_file[4096] = "";
volatile std::sig_atomic_t g_temporary_file_set = 0;

/// Records `path` as the temporary file being written, or none.
void track_temporary_file(const std::string* path) {
  g_temporary_file_set = 0;
  if (!path || path->size() >= sizeof g_temporary_file) return;
  std::memcpy(g_temporary_file, path->c_str(), path->size() + 1);
  g_temporary_file_set = 1;
}

}  // namespace

void remove_temporary_output_file() {
  if (g_temporary_file_set) ::unlink(g_temporary_file);
}

void write_file_atomically(const std::string& path, const std::string& text) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  if (!target.has_filename()) throw InputError(path + ": not a file name");
  const fs::path directory = target.has_parent_path() ? target.parent_path() : fs::path(".");
  // The temporary file sits beside the target: a rename is atomic only within one file system.
  std::string temporary_name(1, '.');  // hidden, and never mistaken for the output itself
  temporary_name += target.filename().string();
  temporary_name += ".tmp-XXXXXX";
  std::string temporary = (directory / temporary_name).string();
  const int fd = ::mkstemp(temporary.data());
  if (fd < 0) throw InputError(path + ": cannot create the output file: " + system_error_text());
  track_temporary_file(&temporary);
  give_default_permissions(fd);
  const bool written = write_all(fd, text);
  const std::string write_error = written ? "" : system_error_text();
  if (::close(fd) != 0 || !written) {
    track_temporary_file(nullptr);
    ::unlink(temporary.c_str());
    throw InputError(path + ": cannot write the output file: " +
                     (write_error.empty() ? system_error_text() : write_error));
  }
  const bool renamed = ::rename(temporary.c_str(), path.c_str()) == 0;
  track_temporary_file(nullptr);
  if (!renamed) {
    const std::string rename_error = system_error_text();
    ::unlink(temporary.c_str());
    throw InputError(path + ": cannot write the output file: " + rename_error);
  }
}

}  // namespace torq::io
