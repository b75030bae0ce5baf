// A Scene as an animated SVG (SMIL), an HTML page with a canvas player, or RGB frames.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "hybridgait/pictures/animation.h"
#include "hybridgait/text/json.h"

namespace hybridgait {
namespace {

// Pixels with one decimal: enough for display, small files.
std::string Px(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", x);
  return b;
}

std::string Number(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.9g", x);
  return b;
}

std::string Caption(const Scene& scene, const SceneFrame& f) {
  char b[96];
  std::snprintf(b, sizeof b, "t = %.2f   stride %d of %d", f.t, f.stride, scene.strides);
  return b;
}

std::string Points(const std::vector<double>& xy) {
  std::string s;
  for (size_t i = 0; i + 1 < xy.size(); i += 2) {
    if (i > 0) s += ' ';
    s += Px(xy[i]) + "," + Px(xy[i + 1]);
  }
  return s;
}

// The distinct paints (fill, stroke, width) of a scene, each drawn shape naming one by index: the
// SVG's classes and the HTML's style table.
class Paints {
 public:
  explicit Paints(const Scene& scene) {
    for (const SceneFrame& f : scene.frames) {
      for (const SceneShape& s : f.shapes) Index(s);
    }
  }
  int Index(const SceneShape& s) {
    const std::string key = Key(s);
    for (size_t i = 0; i < keys_.size(); ++i) {
      if (keys_[i] == key) return static_cast<int>(i);
    }
    keys_.push_back(key);
    shapes_.push_back(s);
    return static_cast<int>(keys_.size() - 1);
  }
  size_t size() const { return shapes_.size(); }
  const SceneShape& operator[](size_t i) const { return shapes_[i]; }
  // "fill:#ddd;stroke:#222;stroke-width:2"
  static std::string Css(const SceneShape& s) {
    return "fill:" + std::string(s.fill) + ";stroke:" + (s.width > 0 ? s.stroke : "none") +
           ";stroke-width:" + Px(s.width);
  }

 private:
  static std::string Key(const SceneShape& s) { return Css(s); }
  std::vector<std::string> keys_;
  std::vector<SceneShape> shapes_;
};

void WriteShapeSvg(const SceneShape& s, Paints* paints, std::ostream& out) {
  const std::string paint = " class=\"p" + std::to_string(paints->Index(s)) + "\"";
  switch (s.kind) {
    case SceneShape::kPolyline:
      out << "<polyline points=\"" << Points(s.xy) << "\"" << paint << "/>";
      break;
    case SceneShape::kPolygon:
      out << "<polygon points=\"" << Points(s.xy) << "\"" << paint << "/>";
      break;
    case SceneShape::kCircle:
      out << "<circle cx=\"" << Px(s.xy[0]) << "\" cy=\"" << Px(s.xy[1]) << "\" r=\""
          << Px(s.radius) << "\"" << paint << "/>";
      break;
  }
}

void WriteSvgBody(const Scene& scene, std::ostream& out) {
  const size_t n = scene.frames.size();
  out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << scene.width << "\" height=\""
      << scene.height << "\" viewBox=\"0 0 " << scene.width << " " << scene.height
      << "\" class=\"animation\" data-model=\"" << scene.model << "\" data-frames=\"" << n
      << "\" data-fps=\"" << Number(scene.fps) << "\" data-duration=\""
      << Number(scene.duration()) << "\" data-strides=\"" << scene.strides
      << "\" data-stride-time=\"" << Number(scene.stride_time) << "\">\n";
  out << "<title>" << scene.model << ": " << scene.strides << " strides, "
      << Number(scene.duration()) << " time units</title>\n";
  Paints paints(scene);
  out << "<style>polyline,polygon,circle{stroke-linecap:round;stroke-linejoin:round}";
  for (size_t i = 0; i < paints.size(); ++i) out << ".p" << i << "{" << Paints::Css(paints[i]) << "}";
  out << "</style>\n<rect width=\"" << scene.width << "\" height=\"" << scene.height
      << "\" fill=\"#fff\"/>\n";
  const std::string dur = Number(scene.duration()) + "s";
  for (size_t k = 0; k < n; ++k) {
    const SceneFrame& f = scene.frames[k];
    // Frame k shows during [k / n, (k + 1) / n) of each loop; discrete SMIL, no script.
    out << "<g class=\"frame\" data-t=\"" << Number(f.t) << "\" display=\""
        << (n == 1 ? "inline" : "none") << "\">";
    if (n > 1) {
      const std::string start = Number(static_cast<double>(k) / n),
                        end = Number(static_cast<double>(k + 1) / n);
      std::string values, times;
      if (k == 0) {
        values = "inline;none";
        times = "0;" + end;
      } else if (k + 1 == n) {
        values = "none;inline";
        times = "0;" + start;
      } else {
        values = "none;inline;none";
        times = "0;" + start + ";" + end;
      }
      out << "<animate attributeName=\"display\" calcMode=\"discrete\" dur=\"" << dur
          << "\" repeatCount=\"indefinite\" values=\"" << values << "\" keyTimes=\"" << times
          << "\"/>";
    }
    for (const SceneShape& s : f.shapes) WriteShapeSvg(s, &paints, out);
    out << "<text x=\"10\" y=\"22\" font-family=\"sans-serif\" font-size=\"15\" fill=\"#222\">"
        << Caption(scene, f) << "</text></g>\n";
  }
  out << "</svg>\n";
}

Json ShapeJson(const SceneShape& s, Paints* paints) {
  // [kind, paint, radius, x0, y0, ...], pixels rounded to 0.1.
  Json a = Json::array({static_cast<int>(s.kind), paints->Index(s), std::round(s.radius * 10) / 10});
  for (double v : s.xy) a.push_back(std::round(v * 10) / 10);
  return a;
}

Json FrameJson(const SceneFrame& f, Paints* paints) {
  Json shapes = Json::array();
  for (const SceneShape& s : f.shapes) shapes.push_back(ShapeJson(s, paints));
  Json foot = f.has_stance_foot ? Json::array({std::round(f.stance_foot[0] * 10) / 10,
                                               std::round(f.stance_foot[1] * 10) / 10})
                                : Json();
  Json ground = Json::array();
  for (double v : f.ground) ground.push_back(std::round(v * 10) / 10);
  return {{"t", std::round(f.t * 1e6) / 1e6}, {"stride", f.stride}, {"flash", f.flash},
          {"stance_foot", foot}, {"ground", ground}, {"shapes", shapes}};
}

// The player: draws frame k of `scene` on the canvas; play/pause, speed, scrub; #t=SECONDS opens it
// paused there. Writes the shown frame's drawn geometry into <output id="drawn">.
constexpr const char* kPlayer = R"JS(
(function () {
  const scene = JSON.parse(document.getElementById('scene').textContent);
  const canvas = document.getElementById('view'), ctx = canvas.getContext('2d');
  const play = document.getElementById('play'), speed = document.getElementById('speed');
  const scrub = document.getElementById('scrub'), clock = document.getElementById('clock');
  const drawn = document.getElementById('drawn');
  const n = scene.frames.length;
  scrub.max = String(n - 1);
  let frame = 0, playing = true, t0 = null, f0 = 0;
  function draw(k) {
    frame = k;
    const f = scene.frames[k];
    ctx.fillStyle = '#fff';
    ctx.fillRect(0, 0, canvas.width, canvas.height);
    ctx.lineCap = 'round';
    ctx.lineJoin = 'round';
    for (const s of f.shapes) {
      const kind = s[0], paint = scene.paints[s[1]], r = s[2];
      const width = paint[0], stroke = paint[1], fill = paint[2];
      ctx.beginPath();
      if (kind === 2) {
        ctx.arc(s[3], s[4], r, 0, 2 * Math.PI);
      } else {
        ctx.moveTo(s[3], s[4]);
        for (let i = 5; i + 1 < s.length; i += 2) ctx.lineTo(s[i], s[i + 1]);
        if (kind === 1) ctx.closePath();
      }
      if (fill !== 'none') { ctx.fillStyle = fill; ctx.fill(); }
      if (width > 0) { ctx.lineWidth = width; ctx.strokeStyle = stroke; ctx.stroke(); }
    }
    ctx.fillStyle = '#222';
    ctx.font = '15px sans-serif';
    const caption = 't = ' + f.t.toFixed(2) + '   stride ' + f.stride + ' of ' + scene.strides;
    ctx.fillText(caption, 10, 22);
    clock.textContent = caption;
    scrub.value = String(k);
    drawn.textContent = JSON.stringify({frame: k, t: f.t, stance_foot: f.stance_foot,
                                        ground: f.ground});
  }
  function tick(now) {
    if (!playing) return;
    if (t0 === null) { t0 = now; f0 = frame; }
    const k = (f0 + Math.floor((now - t0) / 1000 * scene.fps * Number(speed.value))) % n;
    if (k !== frame) draw(k);
    requestAnimationFrame(tick);
  }
  function setPlaying(on) {
    playing = on;
    play.textContent = on ? 'Pause' : 'Play';
    t0 = null;
    if (on) requestAnimationFrame(tick);
  }
  play.addEventListener('click', function () { setPlaying(!playing); });
  speed.addEventListener('change', function () { t0 = null; });
  scrub.addEventListener('input', function () { setPlaying(false); draw(Number(scrub.value)); });
  const m = /^#t=([0-9.]+)$/.exec(location.hash);
  if (m) {
    draw(Math.min(n - 1, Math.round(Number(m[1]) * scene.fps)));
    setPlaying(false);
  } else {
    draw(0);
    setPlaying(n > 1);
  }
})();
)JS";

// A 5 x 7 pixel font for the raster captions: digits, '.', '=', ' ' and the letters of "stride".
struct Glyph {
  char c;
  unsigned char rows[7];
};
constexpr Glyph kFont[] = {
    {'0', {0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E}}, {'1', {0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E}},
    {'2', {0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F}}, {'3', {0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E}},
    {'4', {0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02}}, {'5', {0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E}},
    {'6', {0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E}}, {'7', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08}},
    {'8', {0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E}}, {'9', {0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C}},
    {'.', {0x00, 0x00, 0x00, 0x00, 0x00, 0x0C, 0x0C}}, {'=', {0x00, 0x00, 0x1F, 0x00, 0x1F, 0x00, 0x00}},
    {'t', {0x08, 0x08, 0x1C, 0x08, 0x08, 0x09, 0x06}}, {'s', {0x00, 0x00, 0x0E, 0x10, 0x0E, 0x01, 0x1E}},
    {'r', {0x00, 0x00, 0x16, 0x19, 0x10, 0x10, 0x10}}, {'i', {0x04, 0x00, 0x0C, 0x04, 0x04, 0x04, 0x0E}},
    {'d', {0x01, 0x01, 0x0D, 0x13, 0x11, 0x11, 0x0F}}, {'e', {0x00, 0x00, 0x0E, 0x11, 0x1F, 0x10, 0x0E}},
    {'o', {0x00, 0x00, 0x0E, 0x11, 0x11, 0x11, 0x0E}}, {'f', {0x06, 0x09, 0x08, 0x1C, 0x08, 0x08, 0x08}},
};

struct Rgb {
  double r, g, b;
};

bool ParseColour(const char* text, Rgb* c) {
  const std::string s = text;
  unsigned v = 0;
  if (s.size() == 4 && s[0] == '#' && std::sscanf(s.c_str() + 1, "%3x", &v) == 1) {
    *c = {((v >> 8) & 15) * 17.0, ((v >> 4) & 15) * 17.0, (v & 15) * 17.0};
    return true;
  }
  if (s.size() == 7 && s[0] == '#' && std::sscanf(s.c_str() + 1, "%6x", &v) == 1) {
    *c = {static_cast<double>((v >> 16) & 255), static_cast<double>((v >> 8) & 255),
          static_cast<double>(v & 255)};
    return true;
  }
  return false;
}

class Canvas {
 public:
  Canvas(int w, int h, std::vector<std::uint8_t>* rgb) : w_(w), h_(h), rgb_(rgb) {
    rgb_->assign(static_cast<size_t>(w) * h * 3, 255);
  }
  // Blends `colour` with coverage(x + 0.5, y + 0.5) in [0, 1] over the pixels of a box.
  template <typename Coverage>
  void Paint(double x0, double y0, double x1, double y1, const Rgb& colour, Coverage coverage) {
    const int i0 = std::max(0, static_cast<int>(std::floor(x0))),
              i1 = std::min(w_ - 1, static_cast<int>(std::ceil(x1)));
    const int j0 = std::max(0, static_cast<int>(std::floor(y0))),
              j1 = std::min(h_ - 1, static_cast<int>(std::ceil(y1)));
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) {
        const double a = std::clamp(coverage(i + 0.5, j + 0.5), 0.0, 1.0);
        if (a <= 0) continue;
        std::uint8_t* p = rgb_->data() + (static_cast<size_t>(j) * w_ + i) * 3;
        p[0] = static_cast<std::uint8_t>(std::lround(p[0] + a * (colour.r - p[0])));
        p[1] = static_cast<std::uint8_t>(std::lround(p[1] + a * (colour.g - p[1])));
        p[2] = static_cast<std::uint8_t>(std::lround(p[2] + a * (colour.b - p[2])));
      }
    }
  }

 private:
  int w_, h_;
  std::vector<std::uint8_t>* rgb_;
};

double SegmentDistance(double px, double py, const double* a, const double* b) {
  const double dx = b[0] - a[0], dy = b[1] - a[1], len2 = dx * dx + dy * dy;
  const double s = len2 > 0 ? std::clamp(((px - a[0]) * dx + (py - a[1]) * dy) / len2, 0.0, 1.0)
                            : 0.0;
  return std::hypot(px - a[0] - s * dx, py - a[1] - s * dy);
}

void Bounds(const std::vector<double>& xy, double pad, double* box) {
  box[0] = box[2] = xy[0];
  box[1] = box[3] = xy[1];
  for (size_t i = 0; i + 1 < xy.size(); i += 2) {
    box[0] = std::min(box[0], xy[i]);
    box[2] = std::max(box[2], xy[i]);
    box[1] = std::min(box[1], xy[i + 1]);
    box[3] = std::max(box[3], xy[i + 1]);
  }
  box[0] -= pad;
  box[1] -= pad;
  box[2] += pad;
  box[3] += pad;
}

void RasterizeShape(const SceneShape& s, Canvas* canvas) {
  Rgb fill{}, stroke{};
  const bool filled = ParseColour(s.fill, &fill), stroked = s.width > 0 && ParseColour(s.stroke, &stroke);
  const double half = 0.5 * s.width;
  if (s.kind == SceneShape::kCircle) {
    const double cx = s.xy[0], cy = s.xy[1], r = s.radius, pad = r + half + 1;
    if (filled) {
      canvas->Paint(cx - pad, cy - pad, cx + pad, cy + pad, fill,
                    [&](double x, double y) { return r + 0.5 - std::hypot(x - cx, y - cy); });
    }
    if (stroked) {
      canvas->Paint(cx - pad, cy - pad, cx + pad, cy + pad, stroke, [&](double x, double y) {
        return half + 0.5 - std::fabs(std::hypot(x - cx, y - cy) - r);
      });
    }
    return;
  }
  double box[4];
  Bounds(s.xy, half + 1, box);
  const size_t n = s.xy.size() / 2;
  if (s.kind == SceneShape::kPolygon && filled && n >= 3) {
    // Convex polygon: the signed distance is the largest over its edges' outward distances.
    double orient = 0;
    for (size_t i = 0; i < n; ++i) {
      const size_t j = (i + 1) % n;
      orient += s.xy[2 * i] * s.xy[2 * j + 1] - s.xy[2 * j] * s.xy[2 * i + 1];
    }
    const double sign = orient >= 0 ? 1.0 : -1.0;
    canvas->Paint(box[0], box[1], box[2], box[3], fill, [&](double x, double y) {
      double d = -1e300;
      for (size_t i = 0; i < n; ++i) {
        const size_t j = (i + 1) % n;
        const double ex = s.xy[2 * j] - s.xy[2 * i], ey = s.xy[2 * j + 1] - s.xy[2 * i + 1];
        const double len = std::hypot(ex, ey);
        if (len <= 0) continue;
        d = std::max(d, -sign * (ex * (y - s.xy[2 * i + 1]) - ey * (x - s.xy[2 * i])) / len);
      }
      return 0.5 - d;
    });
  }
  if (stroked && n >= 2) {
    const bool closed = s.kind == SceneShape::kPolygon;
    canvas->Paint(box[0], box[1], box[2], box[3], stroke, [&](double x, double y) {
      double d = 1e300;
      const size_t segments = closed ? n : n - 1;
      for (size_t i = 0; i < segments; ++i) {
        d = std::min(d, SegmentDistance(x, y, &s.xy[2 * i], &s.xy[2 * ((i + 1) % n)]));
      }
      return half + 0.5 - d;
    });
  }
}

void RasterizeText(const std::string& text, int x, int y, int scale, Canvas* canvas) {
  const Rgb ink{34, 34, 34};
  for (char c : text) {
    for (const Glyph& g : kFont) {
      if (g.c != c) continue;
      for (int row = 0; row < 7; ++row) {
        for (int col = 0; col < 5; ++col) {
          if (!((g.rows[row] >> (4 - col)) & 1)) continue;
          const double px = x + col * scale, py = y + row * scale;
          canvas->Paint(px, py, px + scale - 1, py + scale - 1, ink,
                        [](double, double) { return 1.0; });
        }
      }
    }
    x += 6 * scale;
  }
}

}  // namespace

std::string SceneToInlineSvg(const Scene& scene) {
  std::ostringstream out;
  WriteSvgBody(scene, out);
  return out.str();
}

std::string SceneToSvg(const Scene& scene) {
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n" + SceneToInlineSvg(scene);
}

std::string SceneToHtml(const Scene& scene) {
  Paints paints(scene);
  Json frames = Json::array();
  for (const SceneFrame& f : scene.frames) frames.push_back(FrameJson(f, &paints));
  Json paint_table = Json::array();
  for (size_t i = 0; i < paints.size(); ++i) {
    paint_table.push_back({paints[i].width, paints[i].stroke, paints[i].fill});
  }
  const Json data = {{"model", scene.model}, {"fps", scene.fps}, {"strides", scene.strides},
                     {"stride_time", scene.stride_time}, {"paints", paint_table},
                     {"frames", frames}};
  // "</" never appears inside the script element's JSON (model names and colours only).
  std::string json = data.dump();
  for (size_t i = 0; (i = json.find("</", i)) != std::string::npos;) json.replace(i, 2, "<\\/");
  std::ostringstream out;
  out << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
      << "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; "
         "script-src 'unsafe-inline'; style-src 'unsafe-inline'\">\n"
      << "<title>" << scene.model << " animation</title>\n"
      << "<style>body{font-family:sans-serif;margin:1em;color:#222}canvas{border:1px solid #ccc;"
         "display:block}.controls{margin:.5em 0}output{display:none}</style></head><body>\n"
      << "<h1>" << scene.model << "</h1>\n<p>" << scene.strides << " strides, "
      << scene.frames.size() << " frames at " << Number(scene.fps) << " per time unit ("
      << Number(scene.duration()) << " time units).</p>\n"
      << "<canvas id=\"view\" width=\"" << scene.width << "\" height=\"" << scene.height
      << "\"></canvas>\n<div class=\"controls\"><button id=\"play\" type=\"button\">Pause</button>"
      << " <label>speed <select id=\"speed\"><option value=\"0.25\">0.25x</option>"
         "<option value=\"0.5\">0.5x</option><option value=\"1\" selected>1x</option>"
         "<option value=\"2\">2x</option></select></label>"
      << " <input id=\"scrub\" type=\"range\" min=\"0\" max=\"0\" value=\"0\" step=\"1\" "
         "aria-label=\"frame\"> <span id=\"clock\"></span></div>\n"
      << "<noscript><p>The player needs JavaScript; the animated SVG version plays without "
         "it.</p></noscript>\n<output id=\"drawn\"></output>\n"
      << "<script id=\"scene\" type=\"application/json\">" << json << "</script>\n"
      << "<script>" << kPlayer << "</script>\n</body></html>\n";
  return out.str();
}

void RasterizeFrame(const Scene& scene, int k, std::vector<std::uint8_t>* rgb) {
  Canvas canvas(scene.width, scene.height, rgb);
  const SceneFrame& f = scene.frames[static_cast<size_t>(k)];
  for (const SceneShape& s : f.shapes) RasterizeShape(s, &canvas);
  char caption[64];
  std::snprintf(caption, sizeof caption, "t=%.2f  stride %d of %d", f.t, f.stride, scene.strides);
  RasterizeText(caption, 10, 10, 2, &canvas);
}

}  // namespace hybridgait
