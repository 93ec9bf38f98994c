// The page of `torq view`: the data and the script are embedded once each, and no text in
// the data can end its script element.
#include "torq/viewer/view_page.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace torq {
namespace {

TEST(ViewPage, EscapedJsonIsTheSameJsonWithoutMarkup) {
  const nlohmann::json data = {{"task", "</script><script>alert(1)</script> & <!--"}};
  const std::string escaped = viewer::escape_json_for_script(data.dump());
  EXPECT_EQ(escaped.find('<'), std::string::npos);
  EXPECT_EQ(escaped.find('>'), std::string::npos);
  EXPECT_EQ(escaped.find('&'), std::string::npos);
  EXPECT_EQ(nlohmann::json::parse(escaped), data);
}

TEST(ViewPage, EmbedsDataAndScriptOnceAndKeepsNoMarker) {
  const std::string data = R"({"task":"</script><b>bold</b>"})";
  const std::string html = viewer::view_page_html(data);
  EXPECT_TRUE(html.starts_with("<!doctype html>"));
  EXPECT_EQ(html.find("@TORQ_DATA@"), std::string::npos);
  EXPECT_EQ(html.find("@TORQ_SCRIPT@"), std::string::npos);
  EXPECT_EQ(html.find("<b>bold</b>"), std::string::npos) << "names must not become markup";
  const std::string opening = R"(<script type="application/json" id="torq-data">)";
  const std::size_t begin = html.find(opening);
  ASSERT_NE(begin, std::string::npos);
  const std::size_t end = html.find("</script>", begin);
  const std::string embedded = html.substr(begin + opening.size(), end - begin - opening.size());
  EXPECT_EQ(nlohmann::json::parse(embedded), nlohmann::json::parse(data));
  // The script bundle: one more script element, after the data, and nothing else runs.
  std::size_t scripts = 0;
  for (std::size_t at = html.find("<script"); at != std::string::npos;
       at = html.find("<script", at + 1))
    ++scripts;
  EXPECT_EQ(scripts, 2u);
  EXPECT_GT(html.size(), 100000u) << "three.js and uPlot are bundled into the page";
}

}  // namespace
}  // namespace torq
