#include "compare_command.hpp"

#include <algorithm>
#include <iomanip>
#include <iostream>
#include <limits>
#include <sstream>

#include "command_line.hpp"
#include "json_io.hpp"

namespace torq::cli {
namespace {

constexpr const char* kCommand = "torq compare";

void print_compare_help(std::ostream& out) {
  out << R"(usage: torq compare SOLUTION.json [SOLUTION.json...]

Prints solution files of `torq solve` side by side, one column each: task, dynamics,
Hessian, status, iterations, solve time, time per iteration, constraint violation, the
largest violation's name (the row or bound, of those the file lists, violated most), the
largest dynamics defect and the objective.
)";
}

/// One solution file's row values, read with messages naming the file and the field.
struct Column {
  std::vector<std::string> cells;
};

std::string text_of(const Json& json, const JsonLocation& root, const char* key) {
  if (!json.contains(key)) root.key(key).fail("missing (expected a solution file of torq solve)");
  return read_string(json.at(key), root.key(key));
}

double number_of(const Json& json, const JsonLocation& root, const char* key) {
  if (!json.contains(key)) root.key(key).fail("missing (expected a solution file of torq solve)");
  const Json& value = json.at(key);
  if (value.is_null()) return std::numeric_limits<double>::quiet_NaN();  // not finite
  if (!value.is_number())
    root.key(key).fail("expected a number, got " + describe_json_value(value));
  return value.get<double>();
}

std::string fixed(double value, int digits) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(digits) << value;
  return out.str();
}

std::string scientific(double value) {
  std::ostringstream out;
  out << std::scientific << std::setprecision(2) << value;
  return out.str();
}

/// The name of the worst of the file's `violations` ("-" for a file without the list, as
/// written before it existed; "none" for an empty one).
std::string largest_violation(const Json& json, const JsonLocation& root) {
  if (!json.contains("violations")) return "-";
  const Json& list = json.at("violations");
  const JsonLocation where = root.key("violations");
  if (!list.is_array()) where.fail("expected a list, got " + describe_json_value(list));
  std::string name = "none";
  double largest = -1;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const Json& entry = list[i];
    const JsonLocation at = where.index(i);
    if (!entry.is_object()) at.fail("expected an object, got " + describe_json_value(entry));
    const double amount = number_of(entry, at, "amount");
    if (amount > largest) {
      largest = amount;
      name = text_of(entry, at, "where") + ", " + text_of(entry, at, "row") + " (" +
             scientific(amount) + ")";
    }
  }
  return name;
}

/// "ipopt, mumps", "torq, torq" (torq's method on its KKT solver); files written before
/// the linear solver was recorded give the solver alone, and older ones "-".
std::string solver_of(const Json& json, const JsonLocation& root) {
  if (!json.contains("solver")) return "-";
  std::string solver = text_of(json, root, "solver");
  if (json.contains("linear_solver")) solver += ", " + text_of(json, root, "linear_solver");
  return solver;
}

Column read_column(const std::string& path) {
  const Json json = read_json_file(path);
  const JsonLocation root(path);
  if (!json.is_object()) root.fail("expected a solution object");
  const double iterations = number_of(json, root, "iterations");
  const double time = number_of(json, root, "solve_time_s");
  Column column;
  column.cells = {json.contains("task") ? text_of(json, root, "task") : path,
                  text_of(json, root, "dynamics"),
                  text_of(json, root, "hessian"),
                  solver_of(json, root),
                  text_of(json, root, "status"),
                  fixed(iterations, 0),
                  fixed(time, 3),
                  fixed(1e3 * time / std::max(1.0, iterations), 1),
                  scientific(number_of(json, root, "constraint_violation")),
                  largest_violation(json, root),
                  json.contains("max_dynamics_defect")
                      ? scientific(number_of(json, root, "max_dynamics_defect"))
                      : "-",
                  scientific(number_of(json, root, "objective"))};
  return column;
}

}  // namespace

void print_compare_command_summary(std::ostream& out) {
  out << "  compare SOLUTION...      solution files of torq solve side by side\n";
}

int run_compare_command(std::vector<std::string> arguments) {
  std::vector<std::string> paths;
  ArgumentReader args(std::move(arguments), kCommand);
  while (!args.done()) {
    const std::string argument = args.next();
    if (is_help_flag(argument)) {
      print_compare_help(std::cout);
      return 0;
    }
    if (looks_like_option(argument)) args.fail("unknown option '" + argument + "'");
    paths.push_back(argument);
  }
  if (paths.empty()) args.fail("missing the solution files");
  std::vector<Column> columns;
  for (const std::string& path : paths) columns.push_back(read_column(path));

  const std::vector<std::string> labels = {"task",
                                           "dynamics",
                                           "hessian",
                                           "solver",
                                           "status",
                                           "iterations",
                                           "solve time (s)",
                                           "per iteration (ms)",
                                           "constraint violation",
                                           "largest violation",
                                           "max dynamics defect",
                                           "objective"};
  std::size_t label_width = 0;
  for (const std::string& label : labels) label_width = std::max(label_width, label.size());
  std::vector<std::size_t> widths;
  for (const Column& column : columns) {
    std::size_t width = 0;
    for (const std::string& cell : column.cells) width = std::max(width, cell.size());
    widths.push_back(width);
  }
  for (std::size_t row = 0; row < labels.size(); ++row) {
    std::cout << std::left << std::setw(static_cast<int>(label_width)) << labels[row];
    for (std::size_t c = 0; c < columns.size(); ++c)
      std::cout << "   " << std::right << std::setw(static_cast<int>(widths[c]))
                << columns[c].cells[row];
    std::cout << "\n";
  }
  return 0;
}

}  // namespace torq::cli
