#pragma once
// The experiments' figures: line plots written as SVG by torq itself (no plotting library),
// panels side by side, and a PNG of the same drawn by headless Chromium (a Debian package
// the project installs already for the viewer's tests).
#include <map>
#include <string>
#include <vector>

#include "experiment_support.hpp"

namespace torq::cli {

struct Series {
  std::string name;
  std::vector<double> x, y;  // NaN y: a gap (a run that did not solve)
};

struct Panel {
  std::string title, x_label, y_label;
  bool log_y = false;
  std::vector<Series> series;
  std::vector<double> reference_lines;  // horizontal, e.g. fig. 6's 1e-3
};

/// A panel of one series per entry of `y_by_name`, all over the same x.
Panel line_panel(const std::string& title, const std::string& x_label, const std::string& y_label,
                 const std::vector<double>& x, const std::map<std::string, std::vector<double>>& y_by_name,
                 bool log_y);

/// The SVG text of the panels in a row.
std::string svg_figure(const std::vector<Panel>& panels);

/// Writes DIR/STEM.svg and DIR/STEM.png and returns the Markdown that shows the figure (with a
/// note when the PNG could not be drawn: the SVG is the figure, the PNG a copy).
std::string write_figure(const ExperimentContext& context, const std::string& stem,
                         const std::vector<Panel>& panels);

}  // namespace torq::cli
