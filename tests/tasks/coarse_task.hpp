#pragma once
// The shipped task files at coarse rates, for the tests that solve or factorize the reference
// tasks in seconds rather than minutes.
#include <gtest/gtest.h>

#include <filesystem>
#include <iterator>
#include <regex>
#include <string>

#include "torq/common/text_file.hpp"
#include "torq/tasks/task.hpp"

namespace torq::test {

/// The shipped task `name` (tasks/NAME.yaml) with its one `rate:` line set to `rate`.
inline Task coarse_task(const std::string& name, int rate) {
  const std::filesystem::path path =
      std::filesystem::path(TORQ_SOURCE_DIR) / "tasks" / (name + ".yaml");
  const std::string text = read_text_file(path.string(), "task file");
  const std::regex rate_line("^rate:[^\n]*$", std::regex::multiline);
  EXPECT_EQ(std::distance(std::sregex_iterator(text.begin(), text.end(), rate_line), {}), 1)
      << path;
  return parse_task(std::regex_replace(text, rate_line, "rate: " + std::to_string(rate)),
                    path.string(), path.parent_path().string());
}

}  // namespace torq::test
