#include "usolver/report/html_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "usolver/motion/joint_values.hpp"
#include "usolver/motion/rotation.hpp"
#include "usolver/core/errors.hpp"
#include "usolver/core/markup_escape.hpp"

namespace usolver::report {
namespace {

using motion::joint_position_mm;
using motion::joint_rotation;
using motion::kJointValues;
using motion::Vec3;

constexpr const char* solved_colour = "#1f5fbf";
constexpr const char* truth_colour = "#e07b00";
constexpr const char* marker_colour = "#8a8a8a";

std::string num(double v, int decimals = 1) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

const float* values(const std::vector<float>& y, int joints, int t, int j) {
  return &y[(static_cast<std::size_t>(t) * static_cast<std::size_t>(joints) + static_cast<std::size_t>(j)) * kJointValues];
}

// One orthographic view of the capture frame: which axis goes right, Z always up.
struct View {
  const char* name;
  int right_axis;
  double right_sign;
};
constexpr View front_view{"front (+Y right, +Z up)", 1, 1.0};
constexpr View side_view{"side (+X right, +Z up)", 0, 1.0};

// A stick figure panel: the bones of `y` (and of the truth) at frame t, with the markers.
void stick_figure(std::ostream& o, const SolvedTake& s, int t, const View& v) {
  const int J = static_cast<int>(s.joint_names.size());
  const double w = 240, h = 300, span_mm = 2300;  // the panel shows 2.3 m of height
  const double scale = h / span_mm;
  const Vec3 root = joint_position_mm(values(s.solved, J, t, 0));
  const double cx = root[v.right_axis];
  auto x = [&](const Vec3& p) { return w / 2 + v.right_sign * (p[v.right_axis] - cx) * scale; };
  auto y = [&](const Vec3& p) { return h - 20 - p[2] * scale; };
  o << "<svg class=\"fig\" width=\"" << w << "\" height=\"" << h << "\" viewBox=\"0 0 " << w << " " << h << "\">\n";
  o << "<rect width=\"100%\" height=\"100%\" fill=\"#fbfbfb\" stroke=\"#ccc\"/>\n";
  o << "<line x1=\"0\" x2=\"" << w << "\" y1=\"" << h - 20 << "\" y2=\"" << h - 20 << "\" stroke=\"#bbb\"/>\n";  // floor z = 0
  for (int m = 0; m < s.markers; ++m) {
    const auto k = static_cast<std::size_t>(t) * static_cast<std::size_t>(s.markers) + static_cast<std::size_t>(m);
    if (!s.marker_observed[k]) continue;
    const Vec3 p(s.marker_positions_mm[3 * k], s.marker_positions_mm[3 * k + 1], s.marker_positions_mm[3 * k + 2]);
    o << "<circle cx=\"" << num(x(p)) << "\" cy=\"" << num(y(p)) << "\" r=\"2.2\" fill=\"" << marker_colour << "\"/>\n";
  }
  auto bones = [&](const std::vector<float>& ys, const char* colour, double width, const char* extra) {
    for (int j = 1; j < J; ++j) {
      const int p = s.parents[static_cast<std::size_t>(j)];
      if (p < 0) continue;
      const Vec3 a = joint_position_mm(values(ys, J, t, p)), b = joint_position_mm(values(ys, J, t, j));
      o << "<line x1=\"" << num(x(a)) << "\" y1=\"" << num(y(a)) << "\" x2=\"" << num(x(b)) << "\" y2=\"" << num(y(b))
        << "\" stroke=\"" << colour << "\" stroke-width=\"" << width << "\" stroke-linecap=\"round\"" << extra << "/>\n";
    }
  };
  if (!s.truth.empty()) bones(s.truth, truth_colour, 5, " stroke-opacity=\"0.55\"");
  bones(s.solved, solved_colour, 2.2, "");
  o << "<text x=\"6\" y=\"14\" font-size=\"11\">" << v.name << "</text>\n</svg>\n";
}

// The trajectory of one joint's coordinate over the take, solved against truth (Fig. 9).
void trajectory(std::ostream& o, const SolvedTake& s, int joint, int axis) {
  const int J = static_cast<int>(s.joint_names.size());
  const double w = 900, h = 150, left = 60, right = 10, top = 10, bottom = 22;
  double lo = 1e300, hi = -1e300;
  auto coordinate = [&](const std::vector<float>& ys, int t) { return static_cast<double>(values(ys, J, t, joint)[6 + axis]); };
  for (int t = 0; t < s.frames; ++t) {
    lo = std::min(lo, coordinate(s.solved, t)), hi = std::max(hi, coordinate(s.solved, t));
    if (!s.truth.empty()) lo = std::min(lo, coordinate(s.truth, t)), hi = std::max(hi, coordinate(s.truth, t));
  }
  if (hi - lo < 1) hi = lo + 1;
  auto px = [&](int t) { return left + (w - left - right) * t / std::max(1, s.frames - 1); };
  auto py = [&](double v) { return top + (h - top - bottom) * (hi - v) / (hi - lo); };
  auto polyline = [&](const std::vector<float>& ys, const char* colour, double width) {
    o << "<polyline fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"" << width << "\" points=\"";
    const int step = std::max(1, s.frames / 1500);  // at most ~1500 points per line
    for (int t = 0; t < s.frames; t += step) o << num(px(t)) << "," << num(py(coordinate(ys, t))) << " ";
    o << "\"/>\n";
  };
  o << "<svg width=\"" << w << "\" height=\"" << h << "\" viewBox=\"0 0 " << w << " " << h << "\">\n";
  o << "<rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << w - left - right << "\" height=\"" << h - top - bottom
    << "\" fill=\"#fbfbfb\" stroke=\"#ccc\"/>\n";
  if (!s.truth.empty()) polyline(s.truth, truth_colour, 3.5);
  polyline(s.solved, solved_colour, 1.4);
  const char* axis_name[] = {"x", "y", "z"};
  o << "<text x=\"4\" y=\"" << top + 10 << "\" font-size=\"11\">" << num(hi, 0) << "</text>\n";
  o << "<text x=\"4\" y=\"" << h - bottom << "\" font-size=\"11\">" << num(lo, 0) << "</text>\n";
  o << "<text x=\"4\" y=\"" << (h - bottom + top) / 2 + 4 << "\" font-size=\"12\" font-weight=\"bold\">" << axis_name[axis]
    << " mm</text>\n";
  o << "<text x=\"" << left << "\" y=\"" << h - 6 << "\" font-size=\"11\">frame " << s.first_frame << "</text>\n";
  o << "<text x=\"" << w - right << "\" y=\"" << h - 6 << "\" font-size=\"11\" text-anchor=\"end\">frame "
    << s.first_frame + s.frames - 1 << "</text>\n</svg>\n";
}

// Mean position (mm) and rotation (deg) error of each joint over the take.
void joint_errors(std::ostream& o, const SolvedTake& s) {
  const int J = static_cast<int>(s.joint_names.size());
  std::vector<double> pos(static_cast<std::size_t>(J)), rot(static_cast<std::size_t>(J));
  for (int t = 0; t < s.frames; ++t)
    for (int j = 0; j < J; ++j) {
      const float* a = values(s.solved, J, t, j);
      const float* b = values(s.truth, J, t, j);
      pos[static_cast<std::size_t>(j)] += (joint_position_mm(a) - joint_position_mm(b)).norm() / s.frames;
      rot[static_cast<std::size_t>(j)] += motion::geodesic_angle(joint_rotation(a), joint_rotation(b)) * 180.0 / M_PI / s.frames;
    }
  const double worst = std::max(1.0, *std::max_element(pos.begin(), pos.end()));
  const double row = 18, label = 110, bar_w = 600, w = label + bar_w + 130;
  o << "<svg width=\"" << w << "\" height=\"" << row * J + 8 << "\" viewBox=\"0 0 " << w << " " << row * J + 8 << "\">\n";
  for (int j = 0; j < J; ++j) {
    const double yy = 4 + row * j, len = bar_w * pos[static_cast<std::size_t>(j)] / worst;
    o << "<text x=\"" << label - 6 << "\" y=\"" << yy + 12 << "\" font-size=\"12\" text-anchor=\"end\">"
      << escape_markup(s.joint_names[static_cast<std::size_t>(j)]) << "</text>\n";
    o << "<rect x=\"" << label << "\" y=\"" << yy + 2 << "\" width=\"" << num(len) << "\" height=\"" << row - 5 << "\" fill=\""
      << solved_colour << "\"/>\n";
    o << "<text x=\"" << num(label + len + 6) << "\" y=\"" << yy + 12 << "\" font-size=\"12\">"
      << num(pos[static_cast<std::size_t>(j)]) << " mm, " << num(rot[static_cast<std::size_t>(j)]) << "&#176;</text>\n";
  }
  o << "</svg>\n";
}

void check(const SolvedTake& s, const ReportView& v) {
  const auto J = s.joint_names.size();
  const auto F = static_cast<std::size_t>(std::max(0, s.frames));
  auto fail = [](const std::string& what) { throw BadInputError("report: " + what); };
  if (s.frames <= 0 || J == 0) fail("nothing to show: " + std::to_string(s.frames) + " frames, " + std::to_string(J) + " joints");
  if (s.parents.size() != J) fail("parents and joint names disagree");
  if (s.solved.size() != F * J * kJointValues) fail("the solve holds " + std::to_string(s.solved.size()) + " values, not frames * joints * 9");
  if (!s.truth.empty() && s.truth.size() != s.solved.size()) fail("the truth and the solve hold different frame counts");
  const auto M = static_cast<std::size_t>(std::max(0, s.markers));
  if (s.marker_positions_mm.size() != F * M * 3 || s.marker_observed.size() != F * M) fail("marker arrays disagree with the counts");
  if (v.trajectory_joint < 0 || static_cast<std::size_t>(v.trajectory_joint) >= J) fail("no joint " + std::to_string(v.trajectory_joint));
  for (int t : v.figure_frames)
    if (t < 0 || t >= s.frames) fail("frame index " + std::to_string(t) + " is outside the take");
}

}  // namespace

std::string render_html_report(const SolvedTake& s, const ReportView& view) {
  check(s, view);
  std::vector<int> frames = view.figure_frames;
  if (frames.empty())
    for (int k = 1; k <= 4; ++k) frames.push_back(s.frames * k / 5);
  std::ostringstream o;
  o << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>usolver report: " << escape_markup(s.title)
    << "</title>\n<style>body{font-family:sans-serif;margin:24px;color:#222;background:#fff}"
       "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:3px 8px;text-align:right}"
       "th{background:#f0f0f0}td:first-child,th:first-child{text-align:left}.frame{display:inline-block;margin:0 12px 12px 0}"
       ".key span{display:inline-block;width:22px;height:4px;margin:0 6px 3px 14px}</style></head><body>\n";
  o << "<h1>usolver report: " << escape_markup(s.title) << "</h1>\n<table>\n";
  for (const auto& [k, v] : s.facts) o << "<tr><th>" << escape_markup(k) << "</th><td>" << escape_markup(v) << "</td></tr>\n";
  o << "</table>\n<p class=\"key\"><span style=\"background:" << solved_colour << "\"></span>solved";
  if (!s.truth.empty()) o << "<span style=\"background:" << truth_colour << "\"></span>ground truth";
  o << "<span style=\"background:" << marker_colour << "\"></span>observed markers</p>\n";

  o << "<h2>Metrics</h2>\n";
  if (s.metrics.empty()) {
    o << "<p>No ground truth was given, so there is nothing to score against.</p>\n";
  } else {
    o << "<table><tr><th>metric</th><th>value</th><th>unit</th></tr>\n";
    for (const auto& [name, value] : s.metrics)
      o << "<tr><td>" << escape_markup(name) << "</td><td>" << num(value.first, 2) << "</td><td>" << escape_markup(value.second) << "</td></tr>\n";
    o << "</table>\n";
  }

  o << "<h2>Skeleton over the markers</h2>\n";
  for (int t : frames) {
    o << "<div class=\"frame\"><div>frame " << s.first_frame + t << "</div>\n";
    stick_figure(o, s, t, front_view);
    stick_figure(o, s, t, side_view);
    o << "</div>\n";
  }

  const auto& joint = s.joint_names[static_cast<std::size_t>(view.trajectory_joint)];
  o << "<h2>Trajectory of " << escape_markup(joint) << "</h2>\n<p>Global position in the capture frame: the raw solve, "
    << "no post-filter" << (s.truth.empty() ? "" : ", against ground truth")
    << " (the paper's Fig. 9 shows the right wrist's z).</p>\n";
  for (int axis = 0; axis < 3; ++axis) trajectory(o, s, view.trajectory_joint, axis);

  if (!s.truth.empty()) {
    o << "<h2>Error per joint</h2>\n<p>Mean over the take: position (bar) and geodesic rotation.</p>\n";
    joint_errors(o, s);
  }
  o << "</body></html>\n";
  return o.str();
}

}  // namespace usolver::report
