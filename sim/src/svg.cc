// Hand-written SVG pictures of a run: DroneNav as one top view per floor
// plus a side view; TabletopManip as a top view of racks, boxes and the
// blocks' paths. Plain text with fixed number formatting: deterministic.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include "selp/common/xml.h"

#include "runners.h"

namespace selp::sim::internal {
namespace {

using domain::Vec3;

std::string Num(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f", x);
  std::string s = buffer;
  if (s == "-0.0") s = "0.0";
  return s;
}

// Maps world coordinates (metres) into one panel of the picture.
struct Panel {
  double left, top, size;  // pixels
  double x0, y0, extent;   // world window: [x0, x0+extent] x [y0, y0+extent]
  double X(double x) const { return left + (x - x0) / extent * size; }
  double Y(double y) const { return top + size - (y - y0) / extent * size; }
  double L(double length) const { return length / extent * size; }
};

class Svg {
 public:
  Svg(double width, double height) {
    out_ = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + Num(width) +
           "\" height=\"" + Num(height) + "\" viewBox=\"0 0 " + Num(width) +
           " " + Num(height) +
           "\" font-family=\"sans-serif\" font-size=\"10\">\n"
           "<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n";
  }
  void Rect(double x, double y, double w, double h, const std::string& fill,
            const std::string& stroke, double opacity = 1) {
    out_ += "<rect x=\"" + Num(x) + "\" y=\"" + Num(y) + "\" width=\"" +
            Num(w) + "\" height=\"" + Num(h) + "\" fill=\"" + fill +
            "\" stroke=\"" + stroke + "\"" +
            (opacity < 1 ? " opacity=\"" + Num(opacity) + "\"" : "") + "/>\n";
  }
  void Polygon(const std::vector<std::pair<double, double>>& points,
               const std::string& fill, const std::string& stroke) {
    out_ += "<polygon points=\"" + Points(points) + "\" fill=\"" + fill +
            "\" stroke=\"" + stroke + "\"/>\n";
  }
  void Polyline(const std::vector<std::pair<double, double>>& points,
                const std::string& stroke, double width,
                const std::string& dash = "") {
    if (points.size() < 2) return;
    out_ += "<polyline points=\"" + Points(points) +
            "\" fill=\"none\" stroke=\"" + stroke + "\" stroke-width=\"" +
            Num(width) + "\"" +
            (dash.empty() ? "" : " stroke-dasharray=\"" + dash + "\"") +
            " stroke-linejoin=\"round\"/>\n";
  }
  void Circle(double x, double y, double r, const std::string& fill,
              const std::string& stroke) {
    out_ += "<circle cx=\"" + Num(x) + "\" cy=\"" + Num(y) + "\" r=\"" +
            Num(r) + "\" fill=\"" + fill + "\" stroke=\"" + stroke + "\"/>\n";
  }
  void Text(double x, double y, const std::string& text,
            const std::string& anchor = "middle", double size = 10,
            const std::string& fill = "#222222") {
    out_ += "<text x=\"" + Num(x) + "\" y=\"" + Num(y) + "\" text-anchor=\"" +
            anchor + "\" font-size=\"" + Num(size) + "\" fill=\"" + fill +
            "\">" + EscapeXml(text) + "</text>\n";
  }
  // Content up to EndClip() is clipped to the rectangle.
  void BeginClip(double x, double y, double w, double h) {
    const std::string id = "clip" + std::to_string(++clips_);
    out_ += "<clipPath id=\"" + id + "\"><rect x=\"" + Num(x) + "\" y=\"" +
            Num(y) + "\" width=\"" + Num(w) + "\" height=\"" + Num(h) +
            "\"/></clipPath>\n<g clip-path=\"url(#" + id + ")\">\n";
  }
  void EndClip() { out_ += "</g>\n"; }
  std::string Finish() { return out_ + "</svg>\n"; }

 private:
  static std::string Points(const std::vector<std::pair<double, double>>& p) {
    std::string s;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (i) s += ' ';
      s += Num(p[i].first) + "," + Num(p[i].second);
    }
    return s;
  }
  std::string out_;
  int clips_{0};
};

std::string Summary(const SimulationResult& r) {
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "ET %d steps (%.2f s at %d Hz)",
                r.execution_steps, r.sim_time_s, r.control_hz);
  std::string s = buffer;
  return r.success ? "success, " + s
                   : "FAILED (" + r.failure_reason + "), " + s;
}

// A block colour usable in SVG: known colour names only.
std::string Colour(const std::string& name) {
  static const std::map<std::string, std::string> kColours{
      {"red", "#d62728"},    {"green", "#2ca02c"},  {"blue", "#1f77b4"},
      {"yellow", "#e6c229"}, {"orange", "#ff7f0e"}, {"purple", "#9467bd"},
      {"brown", "#8c564b"},  {"pink", "#e377c2"},   {"gray", "#7f7f7f"},
      {"grey", "#7f7f7f"},   {"black", "#222222"},  {"white", "#eeeeee"},
      {"cyan", "#17becf"},   {"magenta", "#c2185b"}};
  auto it = kColours.find(name);
  return it == kColours.end() ? "#7f7f7f" : it->second;
}

}  // namespace

std::string RenderDroneSvg(const domain::Environment& env,
                           const std::vector<int>& plan,
                           const std::vector<TrajectorySample>& samples,
                           const SimulationResult& result) {
  // Floors present, their mean hover height, and the z bands between them.
  std::map<int, std::pair<double, int>> floors;  // floor -> (sum z, count)
  for (const domain::Room& r : env.rooms) {
    auto& f = floors[r.floor];
    f.first += r.position[2];
    ++f.second;
  }
  std::vector<int> floor_ids;
  std::vector<double> floor_z;
  for (const auto& [id, f] : floors) {
    floor_ids.push_back(id);
    floor_z.push_back(f.first / f.second);
  }
  // World window (top view): rooms, start, path, slabs.
  double x0 = env.start[0], x1 = x0, y0 = env.start[1], y1 = y0;
  double z1 = env.start[2];
  for (const domain::Room& r : env.rooms) {
    x0 = std::min(x0, r.position[0] - r.size[0] / 2);
    x1 = std::max(x1, r.position[0] + r.size[0] / 2);
    y0 = std::min(y0, r.position[1] - r.size[1] / 2);
    y1 = std::max(y1, r.position[1] + r.size[1] / 2);
    z1 = std::max(z1, r.position[2] + r.size[2] / 2);
  }
  for (const TrajectorySample& s : samples) {
    x0 = std::min(x0, s.position[0]);
    x1 = std::max(x1, s.position[0]);
    y0 = std::min(y0, s.position[1]);
    y1 = std::max(y1, s.position[1]);
    z1 = std::max(z1, s.position[2]);
  }
  const double extent = std::max({x1 - x0, y1 - y0, 0.5}) + 0.4;
  const double cx = (x0 + x1) / 2, cy = (y0 + y1) / 2;
  const double panel = 240, gap = 20, header = 40;
  const int n = int(floor_ids.size());
  const double side_width = std::max(2 * panel, n * (panel + gap) - gap);
  const double side_height = panel;
  const double width = 2 * gap + std::max(n * (panel + gap) - gap, side_width);
  const double height = header + panel + 2 * gap + 20 + side_height + gap;
  Svg svg(width, height);
  svg.Text(
      gap, 18,
      "DroneNav: " + std::to_string(plan.size()) + " rooms, " + Summary(result),
      "start", 13);
  if (!result.success) {
    svg.Text(gap, 32, result.failure_detail, "start", 10, "#b00020");
  }

  // Arrival point of every completed leg.
  std::vector<std::size_t> arrivals;
  {
    long step = 0;
    for (const LegResult& leg : result.legs) {
      step += leg.steps;
      if (std::size_t(step) < samples.size()) {
        arrivals.push_back(std::size_t(step));
      }
    }
  }
  auto band = [&](std::size_t f, double z) {
    const double lo = f == 0 ? -1e9 : (floor_z[f - 1] + floor_z[f]) / 2;
    const double hi =
        f + 1 == floor_z.size() ? 1e9 : (floor_z[f] + floor_z[f + 1]) / 2;
    return z >= lo && z < hi;
  };
  const auto slabs = BuildingObstacles(env);
  for (int f = 0; f < n; ++f) {
    const Panel p{gap + f * (panel + gap), header,          panel,
                  cx - extent / 2,         cy - extent / 2, extent};
    svg.Rect(p.left, p.top, p.size, p.size, "#fafafa", "#999999");
    svg.BeginClip(p.left, p.top, p.size, p.size);
    for (const StaticBox& b : slabs) {
      if (b.name != "the floor slab of floor " +
                        std::to_string(floor_ids[std::size_t(f)])) {
        continue;
      }
      svg.Rect(p.X(b.centre[0] - b.size[0] / 2),
               p.Y(b.centre[1] + b.size[1] / 2), p.L(b.size[0]), p.L(b.size[1]),
               "#dddddd", "none");
    }
    for (const domain::Room& r : env.rooms) {
      const bool here = r.floor == floor_ids[std::size_t(f)];
      svg.Rect(p.X(r.position[0] - r.size[0] / 2),
               p.Y(r.position[1] + r.size[1] / 2), p.L(r.size[0]),
               p.L(r.size[1]), here ? "#e8f0fe" : "none",
               here ? "#4a6fa5" : "#dddddd");
      if (here) {
        svg.Text(p.X(r.position[0]), p.Y(r.position[1] + r.size[1] / 2) + 10,
                 r.id, "middle", 9);
      }
    }
    // The whole path faint, the part flown at this floor's height bold.
    std::vector<std::pair<double, double>> all, part;
    for (const TrajectorySample& s : samples) {
      all.emplace_back(p.X(s.position[0]), p.Y(s.position[1]));
      if (band(std::size_t(f), s.position[2])) {
        part.emplace_back(p.X(s.position[0]), p.Y(s.position[1]));
      } else {
        svg.Polyline(part, "#d62728", 1.5);
        part.clear();
      }
    }
    svg.Polyline(all, "#bbbbbb", 0.8);
    svg.Polyline(part, "#d62728", 1.5);
    for (std::size_t i = 0; i < arrivals.size(); ++i) {
      const TrajectorySample& s = samples[arrivals[i]];
      if (!band(std::size_t(f), s.position[2])) continue;
      svg.Circle(p.X(s.position[0]), p.Y(s.position[1]), 6, "#d62728",
                 "#ffffff");
      svg.Text(p.X(s.position[0]), p.Y(s.position[1]) + 3.5,
               std::to_string(i + 1), "middle", 9, "#ffffff");
    }
    if (band(std::size_t(f), env.start[2])) {
      svg.Circle(p.X(env.start[0]), p.Y(env.start[1]), 4, "#222222", "none");
      svg.Text(p.X(env.start[0]), p.Y(env.start[1]) - 6, "start");
    }
    svg.EndClip();
    svg.Text(
        p.left + 4, p.top + 12,
        "floor " + std::to_string(floor_ids[std::size_t(f)]) + " (top view)",
        "start");
  }

  // Side view: x horizontal, z vertical.
  const double top = header + panel + 2 * gap + 20;
  const double zx = side_width / side_height;
  const double ext_z = std::max(z1 + 0.3, extent / zx);
  const Panel s{gap, top, side_height, cx - ext_z * zx / 2, -0.05, ext_z};
  auto sx = [&](double x) { return s.left + (x - s.x0) / ext_z * side_height; };
  svg.Rect(gap, top, side_width, side_height, "#fafafa", "#999999");
  svg.BeginClip(gap, top, side_width, side_height);
  svg.Polyline({{gap, s.Y(0)}, {gap + side_width, s.Y(0)}}, "#555555", 2);
  for (const StaticBox& b : slabs) {
    svg.Rect(sx(b.centre[0] - b.size[0] / 2), s.Y(b.centre[2] + b.size[2] / 2),
             s.L(b.size[0]), std::max(1.0, s.L(b.size[2])), "#cccccc", "none");
  }
  // Rooms one behind the other (same floor, overlapping in x) share a label.
  std::vector<std::pair<const domain::Room*, std::string>> labels;
  for (const domain::Room& r : env.rooms) {
    svg.Rect(sx(r.position[0] - r.size[0] / 2),
             s.Y(r.position[2] + r.size[2] / 2), s.L(r.size[0]), s.L(r.size[2]),
             "#e8f0fe", "#4a6fa5", 0.6);
    auto same = std::find_if(labels.begin(), labels.end(), [&](const auto& l) {
      return l.first->floor == r.floor &&
             std::fabs(l.first->position[0] - r.position[0]) < r.size[0];
    });
    if (same == labels.end()) {
      labels.emplace_back(&r, r.id);
    } else {
      same->second += "/" + r.id;
    }
  }
  for (const auto& [room, text] : labels) {
    svg.Text(sx(room->position[0]),
             s.Y(room->position[2] + room->size[2] / 2) + 9, text, "middle", 8);
  }
  std::vector<std::pair<double, double>> path;
  for (const TrajectorySample& t : samples) {
    path.emplace_back(sx(t.position[0]), s.Y(t.position[2]));
  }
  svg.Polyline(path, "#d62728", 1.2);
  for (std::size_t i = 0; i < arrivals.size(); ++i) {
    const TrajectorySample& t = samples[arrivals[i]];
    svg.Circle(sx(t.position[0]), s.Y(t.position[2]), 5, "#d62728", "#ffffff");
    svg.Text(sx(t.position[0]), s.Y(t.position[2]) + 3, std::to_string(i + 1),
             "middle", 8, "#ffffff");
  }
  svg.EndClip();
  svg.Text(gap + 4, top + 12, "side view (x right, z up)", "start");
  return svg.Finish();
}

std::string RenderTabletopSvg(const domain::Environment& env,
                              const std::vector<int>& plan,
                              const std::vector<TrajectorySample>& samples,
                              const std::vector<Vec3>& final_blocks,
                              const SimulationResult& result) {
  const Vec3& base = env.arm.base;
  double x0 = base[0] - 0.15, x1 = base[0] + 0.15;
  double y0 = base[1] - 0.15, y1 = base[1] + 0.15;
  auto grow = [&](double x, double y, double r) {
    x0 = std::min(x0, x - r);
    x1 = std::max(x1, x + r);
    y0 = std::min(y0, y - r);
    y1 = std::max(y1, y + r);
  };
  for (const domain::Block& b : env.blocks)
    grow(b.position[0], b.position[1], 0.05);
  for (const domain::Box& b : env.boxes) {
    grow(b.position[0], b.position[1],
         std::max(b.size[0], b.size[1]) / 2 + 0.03);
  }
  for (const TrajectorySample& s : samples)
    grow(s.position[0], s.position[1], 0.02);
  const double extent = std::max(x1 - x0, y1 - y0) + 0.1;
  const double size = 520, gap = 20, header = 40;
  const Panel p{gap,
                header,
                size,
                (x0 + x1) / 2 - extent / 2,
                (y0 + y1) / 2 - extent / 2,
                extent};
  Svg svg(size + 2 * gap, header + size + gap);
  svg.Text(gap, 18,
           "TabletopManip: " + std::to_string(plan.size()) + " moves, " +
               Summary(result),
           "start", 13);
  if (!result.success) {
    svg.Text(gap, 32, result.failure_detail, "start", 10, "#b00020");
  }
  svg.Rect(p.left, p.top, p.size, p.size, "#f7f3ea", "#999999");
  svg.Text(p.left + 4, p.top + 12, "top view (x right, y up)", "start");

  // Racks: the rectangle around each rack's pedestals, along the rack.
  std::map<std::string, std::vector<const domain::Block*>> racks;
  for (const domain::Block& b : env.blocks) {
    racks[b.rack.empty() ? b.id : b.rack].push_back(&b);
  }
  for (const auto& [name, blocks] : racks) {
    const Vec3& a = blocks.front()->position;
    const Vec3& z = blocks.back()->position;
    double ux = z[0] - a[0], uy = z[1] - a[1];
    const double len = std::hypot(ux, uy);
    if (len > 1e-9) {
      ux /= len;
      uy /= len;
    } else {
      ux = 1;
      uy = 0;
    }
    const double vx = -uy, vy = ux, h = 0.045;
    double lo = 0, hi = 0, mx = 0, my = 0;
    for (const domain::Block* b : blocks) {
      const double t =
          (b->position[0] - a[0]) * ux + (b->position[1] - a[1]) * uy;
      lo = std::min(lo, t);
      hi = std::max(hi, t);
      mx += b->position[0] / double(blocks.size());
      my += b->position[1] / double(blocks.size());
    }
    lo -= h;
    hi += h;
    std::vector<std::pair<double, double>> corners;
    for (auto [t, w] : {std::pair{lo, -h}, {hi, -h}, {hi, h}, {lo, h}}) {
      corners.emplace_back(p.X(a[0] + ux * t + vx * w),
                           p.Y(a[1] + uy * t + vy * w));
    }
    svg.Polygon(corners, "#c8b99a", "#8a7a5a");
    const double r = std::hypot(mx - base[0], my - base[1]);
    const double ox = r > 1e-9 ? (mx - base[0]) / r : 0,
                 oy = r > 1e-9 ? (my - base[1]) / r : 0;
    svg.Text(p.X(mx + ox * 0.08), p.Y(my + oy * 0.08) + 3, name, "middle", 9,
             "#6a5a3a");
  }
  for (const domain::Box& b : env.boxes) {
    svg.Rect(p.X(b.position[0] - b.size[0] / 2),
             p.Y(b.position[1] + b.size[1] / 2), p.L(b.size[0]), p.L(b.size[1]),
             "#ffffff", "#555555");
    svg.Text(p.X(b.position[0]), p.Y(b.position[1] - b.size[1] / 2) + 11, b.id,
             "middle", 9);
  }
  svg.Circle(p.X(base[0]), p.Y(base[1]), p.L(0.08), "#888888", "#444444");
  svg.Text(p.X(base[0]), p.Y(base[1]) + 3, "iiwa", "middle", 9, "#ffffff");

  // The tool path, then each held block's path in its colour.
  std::vector<std::pair<double, double>> tool;
  for (const TrajectorySample& s : samples) {
    tool.emplace_back(p.X(s.position[0]), p.Y(s.position[1]));
  }
  svg.Polyline(tool, "#999999", 0.8, "3,2");
  std::vector<std::pair<double, double>> held;
  std::string holding;
  auto flush = [&] {
    if (!holding.empty()) {
      const int i = env.ActionIndex(holding);
      svg.Polyline(held, Colour(i >= 0 ? env.blocks[std::size_t(i)].color : ""),
                   2.2);
    }
    held.clear();
  };
  for (const TrajectorySample& s : samples) {
    if (s.holding != holding) {
      flush();
      holding = s.holding;
    }
    if (!holding.empty())
      held.emplace_back(p.X(s.position[0]), p.Y(s.position[1]));
  }
  flush();
  const double e = p.L(domain::kDefaultBlockEdge);
  for (std::size_t i = 0; i < env.blocks.size(); ++i) {
    const domain::Block& b = env.blocks[i];
    const std::string colour = Colour(b.color);
    const Vec3& now = i < final_blocks.size() ? final_blocks[i] : b.position;
    const bool moved =
        std::hypot(now[0] - b.position[0], now[1] - b.position[1]) > 0.01;
    if (moved) {
      svg.Rect(p.X(b.position[0]) - e / 2, p.Y(b.position[1]) - e / 2, e, e,
               "none", colour);
    }
    svg.Rect(p.X(now[0]) - e / 2, p.Y(now[1]) - e / 2, e, e, colour, "#333333");
  }
  for (std::size_t i = 0; i < env.blocks.size(); ++i) {
    const domain::Block& b = env.blocks[i];
    svg.Text(p.X(b.position[0]), p.Y(b.position[1]) - e / 2 - 2, b.id, "middle",
             7);
  }
  return svg.Finish();
}

}  // namespace selp::sim::internal
