#include "aquaservo/plant_sim/state_diagram.h"

#include <cmath>
#include <cstdio>
#include <vector>

namespace aquaservo::plant_sim {

namespace {

struct Box {
  const char* name;
  const char* bits;  // R M H D
  double x, y;       // centre, px
  const char* fill;
};

constexpr double kW = 140, kH = 50;

// The point where the segment from a's centre toward (tx, ty) leaves a.
void edge(const Box& a, double tx, double ty, double& ex, double& ey) {
  const double dx = tx - a.x, dy = ty - a.y;
  const double sx = dx == 0 ? 1e9 : (kW / 2) / std::fabs(dx);
  const double sy = dy == 0 ? 1e9 : (kH / 2) / std::fabs(dy);
  const double s = sx < sy ? sx : sy;
  ex = a.x + dx * s;
  ey = a.y + dy * s;
}

std::string text(double x, double y, const char* s, int size = 13, const char* weight = "normal",
                 const char* anchor = "middle") {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "<text x=\"%.1f\" y=\"%.1f\" font-family=\"sans-serif\" font-size=\"%d\" "
                "font-weight=\"%s\" text-anchor=\"%s\">%s</text>\n",
                x, y, size, weight, anchor, s);
  return buf;
}

// An arrow from box a to box b, offset sideways by off px (two arrows
// between the same pair). Labels are placed separately.
std::string arrow(const Box& a, const Box& b, double off) {
  const double dx = b.x - a.x, dy = b.y - a.y, len = std::sqrt(dx * dx + dy * dy);
  const double nx = -dy / len * off, ny = dx / len * off;
  Box a2 = a, b2 = b;
  a2.x += nx; a2.y += ny; b2.x += nx; b2.y += ny;
  double x0, y0, x1, y1;
  edge(a2, b2.x, b2.y, x0, y0);
  edge(b2, a2.x, a2.y, x1, y1);
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#333\" "
                "stroke-width=\"1.6\" marker-end=\"url(#head)\"/>\n",
                x0, y0, x1, y1);
  return buf;
}

// A transition label of up to two lines at (x, y).
std::string label(double x, double y, const char* l1, const char* l2 = nullptr,
                  const char* anchor = "middle") {
  std::string s = text(x, y, l1, 11, "normal", anchor);
  if (l2 != nullptr) s += text(x, y + 13, l2, 11, "normal", anchor);
  return s;
}

}  // namespace

std::string supervisor_state_diagram_svg() {
  const Box init{"INIT", "1000", 90, 90, "#eeeeee"};
  const Box dis{"DISABLED", "1001", 360, 90, "#dbe9f6"};
  const Box hold{"HOLD", "1011", 620, 90, "#dff0d8"};
  const Box act{"ACTIVE", "1111", 880, 90, "#c9e7c0"};
  const Box react{"FAULT_REACTION", "0111", 620, 300, "#fbe3c5"};
  const Box fhold{"FAULT_HOLD", "0011", 880, 470, "#f6d2d2"};
  const Box fdis{"FAULT_DISABLED", "0001", 360, 470, "#f2bcbc"};
  std::string s =
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"1000\" height=\"560\" viewBox=\"0 0 1000 560\">\n"
      "<rect width=\"1000\" height=\"560\" fill=\"white\"/>\n"
      "<defs><marker id=\"head\" markerWidth=\"10\" markerHeight=\"8\" refX=\"9\" refY=\"4\" "
      "orient=\"auto\"><path d=\"M0,0 L10,4 L0,8 z\" fill=\"#333\"/></marker></defs>\n";
  s += text(500, 28, "aquaservo supervisor: device states after CiA 408 (status word bits 3..0 = R M H D)", 15,
            "bold");
  for (const Box* b : {&init, &dis, &hold, &act, &react, &fhold, &fdis}) {
    char buf[400];
    std::snprintf(buf, sizeof buf,
                  "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.0f\" height=\"%.0f\" rx=\"8\" fill=\"%s\" "
                  "stroke=\"#333\" stroke-width=\"1.5\"/>\n",
                  b->x - kW / 2, b->y - kH / 2, kW, kH, b->fill);
    s += buf;
    s += text(b->x, b->y - 3, b->name, 13, "bold");
    s += text(b->x, b->y + 15, b->bits, 12);
  }
  s += arrow(init, dis, 0) + label(205, 82, "configured");
  s += arrow(dis, hold, -9) + label(490, 66, "request HOLD", "or ACTIVE");
  s += arrow(hold, dis, -9) + label(490, 122, "request", "DISABLED");
  s += arrow(hold, act, -9) + label(750, 66, "request ACTIVE");
  s += arrow(act, hold, -9) + label(750, 122, "request HOLD", "or DISABLED");
  s += arrow(dis, react, 0) + label(455, 210, "fault trips", nullptr, "end");
  s += arrow(hold, react, 0) + label(628, 200, "fault trips", nullptr, "start");
  s += arrow(act, react, 0) + label(790, 200, "fault trips", nullptr, "start");
  s += arrow(react, fhold, 9) + label(790, 375, "next tick,", "reaction HOLD", "start");
  s += arrow(fhold, react, 9) + label(735, 430, "a DISABLE", "fault trips", "end");
  s += arrow(react, fdis, 0) + label(450, 375, "next tick,", "reaction DISABLE", "end");
  s += arrow(fhold, fdis, -9) + label(620, 455, "request DISABLED");
  s += arrow(fhold, hold, 0) + label(778, 290, "fault reset edge,", "cause gone, request HOLD", "start");
  s += arrow(fdis, dis, 0) + label(345, 290, "fault reset edge, cause", "gone, request DISABLED", "end");
  s += text(500, 530,
            "One transition per tick. DISABLED, FAULT_DISABLED: valve enable off, DAC at the closed centre.",
            11);
  s += text(500, 546,
            "HOLD, FAULT_HOLD: the loop holds the position captured at entry. ACTIVE starts from the present position.",
            11);
  s += "</svg>\n";
  return s;
}

}  // namespace aquaservo::plant_sim
