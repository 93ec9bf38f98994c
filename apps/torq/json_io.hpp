#pragma once
// The command line reads and writes JSON with the library's helpers (torq/io), under the
// names it has always used.
#include "torq/io/json.hpp"

namespace torq::cli {

using io::describe_json_value;
using io::Json;
using io::JsonLocation;
using io::number_or_null;
using io::read_finite_numbers;
using io::read_json_file;
using io::read_string;
using io::reject_unknown_keys;
using io::to_json;
using io::to_text;
using io::write_file_atomically;

}  // namespace torq::cli
