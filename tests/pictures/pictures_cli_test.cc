// `hybridgait animate` and the study report end to end: the real binary, headless Chromium (the
// Debian package chromium) to load, dump and screenshot the pages, ffmpeg / ffprobe (Debian ffmpeg)
// to count video frames and decode screenshots. tools/install-deps installs both.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <dirent.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <vector>

#include "run_command.h"

namespace {

using ::testing::HasSubstr;
using Json = nlohmann::json;
using hybridgait::testing::CommandOutput;
using hybridgait::testing::ReadFileText;
using hybridgait::testing::ShellQuote;
using hybridgait::testing::SplitLines;

const std::string kCli = HYBRIDGAIT_CLI_PATH;

class Pictures : public ::testing::Test {
 protected:
  void SetUp() override {
    char pattern[] = "/tmp/hybridgait-pictures-XXXXXX";
    ASSERT_NE(::mkdtemp(pattern), nullptr);
    dir_ = pattern;
  }
  void TearDown() override {
    RunCommand("rm -rf " + ShellQuote(dir_));
  }
  CommandOutput RunCommand(const std::string& command) {
    return hybridgait::testing::RunCommand(command, dir_ + "/.stderr");
  }
  CommandOutput Cli(const std::string& args) { return RunCommand(ShellQuote(kCli) + " " + args); }
  std::string Path(const std::string& name) const { return dir_ + "/" + name; }

  // Files in the scratch directory (hidden ones, the test's own, left out).
  std::vector<std::string> Files() const {
    std::vector<std::string> names;
    if (DIR* d = ::opendir(dir_.c_str())) {
      while (const dirent* e = ::readdir(d)) {
        if (e->d_name[0] != '.') names.push_back(e->d_name);
      }
      ::closedir(d);
    }
    return names;
  }

  // Headless Chromium on `url` with `action` (--dump-dom, --screenshot=FILE). Fills console (the
  // page's console messages, one per line) and page_requests (network requests the page made:
  // the net log's requests whose isolation key is the file:// page; the browser's own background
  // traffic has another key).
  struct Browser {
    CommandOutput output;
    std::vector<std::string> console;
    int page_requests = 0;
  };
  Browser Chromium(const std::string& action, const std::string& url, int width = 1000,
                   int height = 800) {
    Browser b;
    const std::string netlog = Path(".netlog.json");
    b.output = RunCommand(
        "chromium --headless --no-sandbox --disable-gpu --hide-scrollbars --no-first-run "
        "--disable-background-networking --disable-component-update --disable-sync "
        "--disable-extensions --disable-default-apps --user-data-dir=" +
        ShellQuote(Path(".chromium")) + " --enable-logging=stderr --v=0 --log-net-log=" +
        ShellQuote(netlog) + " --window-size=" + std::to_string(width) + "," +
        std::to_string(height) + " " + action + " " + ShellQuote(url));
    for (const std::string& line : SplitLines(b.output.err)) {
      if (line.find(":CONSOLE") != std::string::npos) b.console.push_back(line);
    }
    const std::string log = ReadFileText(netlog);
    for (size_t i = 0; (i = log.find("\"network_isolation_key\":\"file://", i)) != std::string::npos;
         ++i) {
      ++b.page_requests;
    }
    return b;
  }

  // A PNG decoded by ffmpeg into RGB bytes.
  std::vector<unsigned char> DecodePng(const std::string& png) {
    const CommandOutput o =
        RunCommand("ffmpeg -v error -i " + ShellQuote(png) + " -f rawvideo -pix_fmt rgb24 -");
    EXPECT_EQ(o.exit_code, 0) << o.err;
    return std::vector<unsigned char>(o.out.begin(), o.out.end());
  }

  int FfprobeFrames(const std::string& video) {
    const CommandOutput o = RunCommand(
        "ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames "
        "-of csv=p=0 " + ShellQuote(video));
    EXPECT_EQ(o.exit_code, 0) << o.err;
    return std::atoi(o.out.c_str());
  }

  std::string dir_;
};

// The text of the first element with id="ID" in dumped HTML.
std::string ElementText(const std::string& html, const std::string& id) {
  const std::string open = "id=\"" + id + "\">";
  const size_t start = html.find(open);
  if (start == std::string::npos) return "";
  const size_t from = start + open.size();
  return html.substr(from, html.find('<', from) - from);
}

// "N frames" in animate's output line.
int FramesWritten(const std::string& out) {
  std::smatch m;
  return std::regex_search(out, m, std::regex("([0-9]+) frames")) ? std::stoi(m[1]) : -1;
}

double Attribute(const std::string& svg, const std::string& name) {
  std::smatch m;
  if (!std::regex_search(svg, m, std::regex(name + "=\"([^\"]+)\""))) return NAN;
  return std::stod(m[1]);
}

TEST_F(Pictures, BadInputExitsTwoWithOneLineAndWritesNothing) {
  struct Case {
    std::string args, says;
  };
  const std::vector<Case> cases{
      {"passive_biped --out " + ShellQuote(Path("a.png")), "'.png'"},
      {"passive_biped --out " + ShellQuote(Path("noext")), "no extension"},
      {"passive_biped --out " + ShellQuote(Path("missing/a.svg")), "does not exist"},
      {"passive_biped --fps 0 --out " + ShellQuote(Path("a.svg")), "--fps"},
      {"passive_biped --fps -3 --out " + ShellQuote(Path("a.svg")), "--fps"},
      {"passive_biped --fps nan --out " + ShellQuote(Path("a.svg")), "--fps"},
      {"passive_biped --strides 0 --out " + ShellQuote(Path("a.svg")), "--strides"},
      {"passive_biped --set slop=1 --out " + ShellQuote(Path("a.svg")), "slop"},
      {"passive_biped --strides 100 --fps 1000 --out " + ShellQuote(Path("a.svg")), "frames"},
      {"passive_biped", "--out"},
  };
  for (const Case& c : cases) {
    const CommandOutput o = Cli("animate " + c.args);
    EXPECT_EQ(o.exit_code, 2) << c.args;
    const std::vector<std::string> lines = SplitLines(o.err);
    ASSERT_EQ(lines.size(), 1u) << c.args << "\n" << o.err;
    EXPECT_THAT(lines[0], HasSubstr(c.says)) << c.args;
    EXPECT_TRUE(Files().empty()) << c.args;
  }
  // The unwritable directory case names it; a read-only directory is refused too (unless root).
  ASSERT_EQ(::mkdir(Path("ro").c_str(), 0555), 0);
  if (::geteuid() != 0) {
    const CommandOutput o = Cli("animate passive_biped --out " + ShellQuote(Path("ro/a.svg")));
    EXPECT_EQ(o.exit_code, 2);
    EXPECT_EQ(SplitLines(o.err).size(), 1u);
  }
  ::rmdir(Path("ro").c_str());
}

TEST_F(Pictures, GifWithoutFfmpegNamesThePackage) {
  // A PATH without ffmpeg on it.
  for (const char* ext : {"gif", "mp4"}) {
    const CommandOutput o = RunCommand("env PATH=/nonexistent " + ShellQuote(kCli) +
                                       " animate compass_gait --out " +
                                       ShellQuote(Path(std::string("a.") + ext)));
    EXPECT_EQ(o.exit_code, 2);
    ASSERT_EQ(SplitLines(o.err).size(), 1u) << o.err;
    EXPECT_THAT(o.err, HasSubstr("Debian package ffmpeg"));
    EXPECT_TRUE(Files().empty());
  }
}

// The animated SVG is well-formed XML (Chromium's XML parser reports errors in the page it
// dumps); its frames and duration match --strides and the cycle's stride time.
TEST_F(Pictures, AnimatedSvgMatchesStridesAndStrideTime) {
  const CommandOutput cycle = Cli("find-cycle passive_biped --floquet none --json");
  ASSERT_EQ(cycle.exit_code, 0) << cycle.err;
  const double stride_time = Json::parse(cycle.out)["stride_time"].get<double>();
  const int strides = 3;
  const double fps = 24;
  const CommandOutput o = Cli("animate passive_biped --from-cycle --strides 3 --fps 24 --out " +
                              ShellQuote(Path("walk.svg")));
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const std::string svg = ReadFileText(Path("walk.svg"));
  const int frames = static_cast<int>(Attribute(svg, "data-frames"));
  EXPECT_EQ(frames, FramesWritten(o.out));
  EXPECT_EQ(frames, static_cast<int>(std::floor(strides * stride_time * fps)) + 1);
  EXPECT_NEAR(Attribute(svg, "data-duration"), strides * stride_time, 1.0 / fps);
  EXPECT_EQ(Attribute(svg, "data-strides"), strides);
  EXPECT_NEAR(Attribute(svg, "data-stride-time"), stride_time, 1e-6);
  // One SMIL-timed group per frame, each of duration data-duration.
  size_t groups = 0;
  for (size_t i = 0; (i = svg.find("<g class=\"frame\"", i)) != std::string::npos; ++i) ++groups;
  EXPECT_EQ(static_cast<int>(groups), frames);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(svg, m, std::regex("dur=\"([0-9.e+-]+)s\"")));
  EXPECT_NEAR(std::stod(m[1]), frames / fps, 1e-6);

  const Browser b = Chromium("--dump-dom", "file://" + Path("walk.svg"));
  ASSERT_EQ(b.output.exit_code, 0) << b.output.err;
  EXPECT_THAT(b.output.out, HasSubstr("<svg"));
  EXPECT_EQ(b.output.out.find("error on line"), std::string::npos) << "not well-formed XML";
  // The check can fail: a broken copy is reported.
  std::ofstream(Path("broken.svg")) << svg.substr(0, svg.size() / 2);
  const Browser broken = Chromium("--dump-dom", "file://" + Path("broken.svg"));
  EXPECT_THAT(broken.output.out, HasSubstr("error on line"));
}

TEST_F(Pictures, GifAndMp4HaveOneVideoFramePerAnimationFrame) {
  for (const char* ext : {"gif", "mp4"}) {
    const std::string out = Path(std::string("walk.") + ext);
    const CommandOutput o =
        Cli("animate compass_gait --strides 3 --fps 30 --out " + ShellQuote(out));
    ASSERT_EQ(o.exit_code, 0) << o.err;
    const int frames = FramesWritten(o.out);
    EXPECT_GT(frames, 10);
    EXPECT_EQ(FfprobeFrames(out), frames) << ext;
  }
}

// The HTML player in Chromium: opened paused at several times (#t=...), it draws different frames,
// shows the stance foot on the drawn ground line, logs nothing and fetches nothing.
TEST_F(Pictures, HtmlPlayerShowsTheStanceFootOnTheGround) {
  const CommandOutput o =
      Cli("animate passive_biped --strides 2 --fps 30 --out " + ShellQuote(Path("walk.html")));
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const std::string url = "file://" + Path("walk.html");
  std::vector<double> foot_x;
  for (const double t : {0.2, 0.6, 1.0, 1.6, 2.4, 3.0}) {
    char hash[32];
    std::snprintf(hash, sizeof hash, "#t=%.2f", t);
    const Browser b = Chromium("--dump-dom", url + hash);
    ASSERT_EQ(b.output.exit_code, 0) << b.output.err;
    EXPECT_TRUE(b.console.empty()) << b.console.front();
    EXPECT_EQ(b.page_requests, 0);
    const std::string drawn = ElementText(b.output.out, "drawn");
    ASSERT_FALSE(drawn.empty()) << "no drawn geometry at " << hash;
    const Json d = Json::parse(drawn);
    EXPECT_NEAR(d["t"].get<double>(), t, 0.5 / 30) << hash;
    ASSERT_TRUE(d["stance_foot"].is_array()) << drawn;
    const double x = d["stance_foot"][0], y = d["stance_foot"][1];
    const double x0 = d["ground"][0], y0 = d["ground"][1], x1 = d["ground"][2], y1 = d["ground"][3];
    // Distance of the drawn stance foot from the drawn ground line [px].
    const double distance =
        std::fabs((x1 - x0) * (y - y0) - (y1 - y0) * (x - x0)) / std::hypot(x1 - x0, y1 - y0);
    EXPECT_LT(distance, 0.5) << hash << ": " << drawn;
    EXPECT_GT(x, 0);
    EXPECT_LT(x, 640);
    foot_x.push_back(x);
  }
  // Screenshots at two times differ, and the canvas is not blank.
  const Browser a = Chromium("--screenshot=" + ShellQuote(Path("a.png")), url + "#t=0.2", 700, 500);
  const Browser b = Chromium("--screenshot=" + ShellQuote(Path("b.png")), url + "#t=1.0", 700, 500);
  ASSERT_EQ(a.output.exit_code, 0) << a.output.err;
  ASSERT_EQ(b.output.exit_code, 0) << b.output.err;
  const std::vector<unsigned char> pa = DecodePng(Path("a.png")), pb = DecodePng(Path("b.png"));
  ASSERT_EQ(pa.size(), 700u * 500u * 3u);
  ASSERT_EQ(pb.size(), pa.size());
  long differ = 0, dark = 0;
  for (size_t i = 0; i < pa.size(); ++i) {
    differ += std::abs(pa[i] - pb[i]) > 40;
    dark += pa[i] < 80;
  }
  EXPECT_GT(differ, 300) << "the frames at t = 0.2 and t = 1.0 look the same";
  EXPECT_GT(dark, 1000) << "the canvas looks blank";
}

// The study report in Chromium: no console message, no request; every plot box holds a drawing
// (non-white pixels in its box on a screenshot); readable without JavaScript.
TEST_F(Pictures, StudyReportLoadsOfflineWithVisiblePlots) {
  const CommandOutput o = Cli("study " + ShellQuote(std::string(HYBRIDGAIT_STUDIES_DIR) +
                                                    "/passive_biped_slope.toml") +
                              " --out " + ShellQuote(Path("study")));
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const std::string page = Path("study/index.html");
  const std::string html = ReadFileText(page);
  ASSERT_FALSE(html.empty());
  EXPECT_THAT(html, HasSubstr("<table"));
  EXPECT_THAT(html, HasSubstr("slope_branch"));
  EXPECT_THAT(html, HasSubstr("class=\"animation\""));  // the cycle's animation, inline
  // Nothing is loaded from outside the page (the only URLs are SVG namespace names).
  for (const char* outside : {"src=", "href=\"http", "url(", "@import", "https://"}) {
    EXPECT_EQ(html.find(outside), std::string::npos) << outside;
  }

  const int width = 1000, height = 2400;
  const Browser dom = Chromium("--dump-dom", "file://" + page, width, height);
  ASSERT_EQ(dom.output.exit_code, 0) << dom.output.err;
  EXPECT_TRUE(dom.console.empty()) << dom.console.front();
  EXPECT_EQ(dom.page_requests, 0);
  const Json boxes = Json::parse(ElementText(dom.output.out, "layout"));
  ASSERT_EQ(boxes.size(), 2u) << boxes.dump();  // the cycle's animation and the branch plot

  // The screenshot is of the page without its script (which only records the boxes): what a
  // reader without JavaScript sees.
  std::string no_script = html;
  const size_t script = no_script.rfind("<script>");
  ASSERT_NE(script, std::string::npos);
  no_script.erase(script, no_script.find("</script>", script) + 9 - script);
  ASSERT_EQ(no_script.find("<script"), std::string::npos);
  std::ofstream(Path("study/no_script.html")) << no_script;
  const Browser shot = Chromium("--screenshot=" + ShellQuote(Path("report.png")),
                                "file://" + Path("study/no_script.html"), width, height);
  ASSERT_EQ(shot.output.exit_code, 0) << shot.output.err;
  const std::vector<unsigned char> px = DecodePng(Path("report.png"));
  ASSERT_EQ(px.size(), static_cast<size_t>(width) * height * 3);
  for (const Json& box : boxes) {
    const int x0 = box[0].get<int>(), y0 = box[1].get<int>();
    const int x1 = std::min(width, x0 + box[2].get<int>()),
              y1 = std::min(height, y0 + box[3].get<int>());
    ASSERT_LT(y0, height) << "the box lies below the screenshot: " << box.dump();
    long ink = 0, total = 0;
    for (int y = y0; y < y1; ++y) {
      for (int x = x0; x < x1; ++x) {
        const unsigned char* p = &px[(static_cast<size_t>(y) * width + x) * 3];
        ink += p[0] + p[1] + p[2] < 600;
        ++total;
      }
    }
    EXPECT_GT(ink, total / 100) << "box " << box.dump() << " looks blank";
  }

}

// The checks above can fail: a page that logs and fetches is caught by both.
TEST_F(Pictures, BrowserChecksCatchConsoleMessagesAndRequests) {
  std::ofstream(Path("bad.html"))
      << "<!DOCTYPE html><html><body><img src=\"http://127.0.0.1:9/x.png\">"
         "<script>console.error('boom');</script></body></html>";
  const Browser b = Chromium("--dump-dom", "file://" + Path("bad.html"));
  EXPECT_FALSE(b.console.empty());
  EXPECT_GT(b.page_requests, 0);
}

}  // namespace
