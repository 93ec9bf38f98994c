#include "figures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <sstream>

#include "torq/io/json.hpp"

namespace torq::cli {
namespace {

constexpr double kPanelWidth = 420, kPanelHeight = 320;
constexpr double kLeft = 70, kRight = 15, kTop = 36, kBottom = 48;
constexpr std::array<const char*, 6> kColours{"#1f77b4", "#d62728", "#2ca02c",
                                              "#9467bd", "#ff7f0e", "#8c564b"};

/// Text for SVG: the names come from task files and runs, so they are escaped.
std::string escaped(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string number(double value) {
  std::ostringstream text;
  text << std::setprecision(3) << value;
  return text.str();
}

/// An axis: the data range mapped to pixels, linear or log10.
struct Axis {
  double low = 0, high = 1, pixel_low = 0, pixel_high = 1;
  bool log = false;
  double map(double value) const {
    const double v = log ? std::log10(value) : value;
    return pixel_low + (v - low) / (high - low) * (pixel_high - pixel_low);
  }
};

Axis fit_axis(std::vector<double> values, bool log, double pixel_low, double pixel_high) {
  Axis axis{0, 1, pixel_low, pixel_high, log};
  std::vector<double> usable;
  for (double v : values)
    if (std::isfinite(v) && (!log || v > 0)) usable.push_back(log ? std::log10(v) : v);
  if (usable.empty()) return axis;
  axis.low = *std::min_element(usable.begin(), usable.end());
  axis.high = *std::max_element(usable.begin(), usable.end());
  if (log) {
    axis.low = std::floor(axis.low);
    axis.high = std::max(axis.low + 1, std::ceil(axis.high));
  } else {
    const double pad = axis.high > axis.low ? 0.05 * (axis.high - axis.low) : 0.5;
    axis.low = axis.low >= 0 && axis.low - pad < 0 ? 0 : axis.low - pad;
    axis.high += pad;
  }
  return axis;
}

/// Tick values of an axis: powers of ten on a log axis, five steps on a linear one.
std::vector<double> ticks(const Axis& axis) {
  std::vector<double> values;
  if (axis.log) {
    for (double e = axis.low; e <= axis.high + 1e-9; ++e) values.push_back(std::pow(10.0, e));
  } else {
    for (int i = 0; i <= 4; ++i) values.push_back(axis.low + (axis.high - axis.low) * i / 4.0);
  }
  return values;
}

void draw_panel(std::ostringstream& svg, const Panel& panel, double x0) {
  std::vector<double> xs, ys = panel.reference_lines;
  for (const Series& s : panel.series) {
    xs.insert(xs.end(), s.x.begin(), s.x.end());
    ys.insert(ys.end(), s.y.begin(), s.y.end());
  }
  const Axis x = fit_axis(xs, false, x0 + kLeft, x0 + kPanelWidth - kRight);
  const Axis y = fit_axis(ys, panel.log_y, kPanelHeight - kBottom, kTop);
  svg << "<g font-family=\"DejaVu Sans, sans-serif\" font-size=\"11\">\n"
      << "<text x=\"" << x0 + kPanelWidth / 2 << "\" y=\"18\" text-anchor=\"middle\" "
      << "font-size=\"13\">" << escaped(panel.title) << "</text>\n"
      << "<rect x=\"" << x.pixel_low << "\" y=\"" << y.pixel_high << "\" width=\""
      << x.pixel_high - x.pixel_low << "\" height=\"" << y.pixel_low - y.pixel_high
      << "\" fill=\"none\" stroke=\"#444\"/>\n";
  for (double t : ticks(x))
    svg << "<text x=\"" << x.map(t) << "\" y=\"" << y.pixel_low + 15
        << "\" text-anchor=\"middle\">" << number(t) << "</text>\n";
  for (double t : ticks(y))
    svg << "<line x1=\"" << x.pixel_low << "\" x2=\"" << x.pixel_high << "\" y1=\"" << y.map(t)
        << "\" y2=\"" << y.map(t) << "\" stroke=\"#ddd\"/>\n<text x=\"" << x.pixel_low - 5
        << "\" y=\"" << y.map(t) + 4 << "\" text-anchor=\"end\">" << number(t) << "</text>\n";
  svg << "<text x=\"" << x0 + kPanelWidth / 2 << "\" y=\"" << kPanelHeight - 10
      << "\" text-anchor=\"middle\">" << escaped(panel.x_label) << "</text>\n"
      << "<text transform=\"translate(" << x0 + 14 << "," << kPanelHeight / 2
      << ") rotate(-90)\" text-anchor=\"middle\">" << escaped(panel.y_label) << "</text>\n";
  for (double line : panel.reference_lines)
    if (!panel.log_y || line > 0)
      svg << "<line x1=\"" << x.pixel_low << "\" x2=\"" << x.pixel_high << "\" y1=\""
          << y.map(line) << "\" y2=\"" << y.map(line)
          << "\" stroke=\"#2ca02c\" stroke-opacity=\"0.5\" stroke-width=\"2\"/>\n";
  for (std::size_t s = 0; s < panel.series.size(); ++s) {
    const Series& series = panel.series[s];
    const char* colour = kColours[s % kColours.size()];
    std::ostringstream path;
    bool pen_down = false;
    int segments = 0;  // a lone point is a marker, not a line
    for (std::size_t i = 0; i < series.x.size(); ++i) {
      const double v = series.y[i];
      if (!std::isfinite(v) || (panel.log_y && v <= 0)) {
        pen_down = false;
        continue;
      }
      if (pen_down) ++segments;
      path << (pen_down ? " L" : " M") << x.map(series.x[i]) << "," << y.map(v);
      pen_down = true;
      if (series.x.size() <= 30)
        svg << "<circle cx=\"" << x.map(series.x[i]) << "\" cy=\"" << y.map(v)
            << "\" r=\"3\" fill=\"" << colour << "\"/>\n";
    }
    if (segments > 0)
      svg << "<path d=\"" << path.str() << "\" fill=\"none\" stroke=\"" << colour
          << "\" stroke-width=\"1.5\"/>\n";
    svg << "<text x=\"" << x.pixel_high - 8 << "\" y=\"" << y.pixel_high + 16 + 14 * s
        << "\" text-anchor=\"end\" fill=\"" << colour << "\">" << escaped(series.name)
        << "</text>\n";
  }
  svg << "</g>\n";
}

/// Draws the SVG into a PNG with headless Chromium; false when it could not.
bool draw_png(const std::filesystem::path& svg, const std::filesystem::path& png, int width,
              int height) {
  const char* browser = std::getenv("TORQ_CHROMIUM");
  const std::string chromium = browser ? browser : "chromium";
  // Quoted for the shell: the paths are torq's own (DIR/NAME.svg), single quotes escaped.
  auto quoted = [](const std::string& text) {
    std::string out = "'";
    for (char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
  };
  std::filesystem::remove(png);
  const std::string command =
      quoted(chromium) + " --headless --no-sandbox --disable-gpu --hide-scrollbars " +
      "--window-size=" + std::to_string(width) + "," + std::to_string(height) +
      " --screenshot=" + quoted(std::filesystem::absolute(png).string()) + " " +
      quoted("file://" + std::filesystem::absolute(svg).string()) + " >/dev/null 2>&1";
  return std::system(command.c_str()) == 0 && std::filesystem::exists(png);
}

}  // namespace

Panel line_panel(const std::string& title, const std::string& x_label, const std::string& y_label,
                 const std::vector<double>& x,
                 const std::map<std::string, std::vector<double>>& y_by_name, bool log_y) {
  Panel panel{title, x_label, y_label, log_y, {}, {}};
  for (const auto& [name, y] : y_by_name) panel.series.push_back({name, x, y});
  return panel;
}

std::string svg_figure(const std::vector<Panel>& panels) {
  const double width = kPanelWidth * static_cast<double>(std::max<std::size_t>(1, panels.size()));
  std::ostringstream svg;
  svg << std::setprecision(6) << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width
      << "\" height=\"" << kPanelHeight << "\" viewBox=\"0 0 " << width << " " << kPanelHeight
      << "\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  for (std::size_t i = 0; i < panels.size(); ++i)
    draw_panel(svg, panels[i], kPanelWidth * static_cast<double>(i));
  svg << "</svg>\n";
  return svg.str();
}

std::string write_figure(const ExperimentContext& context, const std::string& stem,
                         const std::vector<Panel>& panels) {
  const std::filesystem::path svg = context.out / (stem + ".svg");
  const std::filesystem::path png = context.out / (stem + ".png");
  io::write_file_atomically(svg.string(), svg_figure(panels));
  const int width = static_cast<int>(kPanelWidth) * static_cast<int>(std::max<std::size_t>(1, panels.size()));
  const bool drawn = draw_png(svg, png, width, static_cast<int>(kPanelHeight));
  return "![" + stem + "](" + stem + ".svg)" +
         (drawn ? " (PNG: " + stem + ".png)" : " (no PNG: headless Chromium could not draw it)") + "\n";
}

}  // namespace torq::cli
