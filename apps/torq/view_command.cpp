#include "view_command.hpp"

#include <filesystem>
#include <iostream>

#include "command_line.hpp"
#include "json_io.hpp"
#include "torq/viewer/view_data.hpp"

namespace torq::cli {
namespace {

constexpr const char* kCommand = "torq view";

void print_view_help(std::ostream& out) {
  out << R"(usage: torq view SOLUTION.json [MORE.json...] [--out FILE.html]

Writes one self-contained HTML page (it works offline, with no server) that shows the
solutions of torq solve: a 3-D animation of the first solution's robot with its contact
forces, friction pyramids and targets, the other solutions as ghosts over or beside it,
plots of q, v, tau and lambda with their limits, and the solver's convergence.

options:
  --out FILE.html   the page to write (default: view.html beside the first solution)
)";
}

}  // namespace

void print_view_command_summary(std::ostream& out) {
  out << "  view SOLUTION... [--out FILE.html]\n"
         "                           an HTML page animating and plotting the solutions\n";
}

int run_view_command(std::vector<std::string> arguments) {
  std::vector<std::string> paths;
  std::string out;
  ArgumentReader args(std::move(arguments), kCommand);
  while (!args.done()) {
    const std::string argument = args.next();
    if (is_help_flag(argument)) {
      print_view_help(std::cout);
      return 0;
    }
    if (looks_like_option(argument)) {
      const Option option = split_option(argument);
      if (option.name != "--out") args.fail("unknown option '" + option.name + "'");
      out = args.value_of(option);
      if (out.empty()) args.fail("--out needs a file name");
      continue;
    }
    paths.push_back(argument);
  }
  if (paths.empty()) args.fail("missing the solution files");
  if (out.empty())
    out = (std::filesystem::path(paths.front()).parent_path() / "view.html").string();

  // Every file is read and checked before anything is written: a bad one leaves no page.
  std::vector<Json> solutions;
  for (const std::string& path : paths) solutions.push_back(viewer::view_data_of_solution(path));
  write_file_atomically(out, viewer::view_page_of_solutions(solutions));
  std::cout << "wrote " << out << "\n";
  return 0;
}

}  // namespace torq::cli
