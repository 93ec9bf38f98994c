// The experiments' SVG figures: one panel per plot, names from files escaped, gaps for
// missing points, points outside a log axis left out.
#include "figures.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "apps/cli_runner.hpp"

namespace torq::cli {
namespace {

int count(const std::string& text, const std::string& piece) {
  int n = 0;
  for (auto at = text.find(piece); at != std::string::npos; at = text.find(piece, at + 1)) ++n;
  return n;
}

TEST(Figures, DrawsOnePanelPerPlotWithItsSeries) {
  const Panel times = line_panel("time <by> rate", "rate (Hz)", "time (s)", {20, 10},
                                 {{"forward", {2.0, 1.0}}, {"inverse & co", {1.0, std::nan("")}}},
                                 false);
  Panel log_panel = line_panel("error", "iteration", "infeasibility", {0, 1, 2},
                               {{"inverse", {1.0, 1e-2, 0.0}}}, true);
  log_panel.reference_lines.push_back(1e-3);
  const std::string svg = svg_figure({times, log_panel});
  EXPECT_TRUE(test::Contains(svg, "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"840\""));
  EXPECT_TRUE(test::Contains(svg, "time &lt;by&gt; rate"));
  EXPECT_TRUE(test::Contains(svg, "inverse &amp; co"));
  // forward: a line of two points; inverse & co: one point, no line; the log panel: a line of
  // two points (zero cannot be drawn on a log axis).
  EXPECT_EQ(count(svg, "<path"), 2) << svg;
  EXPECT_EQ(count(svg, "<circle"), 5) << svg;
  EXPECT_TRUE(test::Contains(svg, "stroke=\"#2ca02c\""));  // the 1e-3 line
}

}  // namespace
}  // namespace torq::cli
