// Simulating a scene, and writing it in the format its file name asks for (.gif / .mp4 by ffmpeg).
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <system_error>
#include <fstream>
#include <sstream>

#include "hybridgait/core/errors.h"
#include "hybridgait/core/interrupt.h"
#include "hybridgait/pictures/animation.h"
#include "hybridgait/text/atomic_file.h"

namespace hybridgait {

Scene SimulateScene(const HybridModel& model, const ModelDrawing& drawing,
                    const Eigen::Ref<const Eigen::VectorXd>& y0,
                    const Eigen::Ref<const Eigen::VectorXd>& z0,
                    const Eigen::Ref<const Eigen::VectorXd>& p, int strides,
                    SimulatorOptions simulator, const AnimationOptions& options,
                    SimulationResult* r) {
  Require(options.fps > 0 && std::isfinite(options.fps), "the frame rate must be positive");
  simulator.output_interval = 1.0 / options.fps;
  Simulator sim(model, simulator);
  sim.Simulate(y0, z0, p, strides, r);
  return BuildScene(model, drawing, p, *r, options);
}

AnimationFormat AnimationFormatOf(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  const size_t dot = path.find_last_of('.');
  std::string ext = dot == std::string::npos || (slash != std::string::npos && dot < slash)
                        ? ""
                        : path.substr(dot);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".svg") return AnimationFormat::kSvg;
  if (ext == ".html" || ext == ".htm") return AnimationFormat::kHtml;
  if (ext == ".gif") return AnimationFormat::kGif;
  if (ext == ".mp4") return AnimationFormat::kMp4;
  throw InvalidArgument("cannot tell the animation format of '" + path + "' from " +
                        (ext.empty() ? std::string("its name (no extension)")
                                     : "its extension '" + ext + "'") +
                        "; end the file name in .svg, .html, .gif or .mp4");
}

std::string FindFfmpeg() {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path != nullptr ? path : "");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (dir.empty()) continue;
    const std::string candidate = dir + "/ffmpeg";
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return "";
}

void RequireEncoder(AnimationFormat format) {
  if (format != AnimationFormat::kGif && format != AnimationFormat::kMp4) return;
  Require(!FindFfmpeg().empty(),
          std::string("writing ") + (format == AnimationFormat::kGif ? ".gif" : ".mp4") +
              " needs ffmpeg, which is not on PATH; install the Debian package ffmpeg "
              "(apt-get install --no-install-recommends ffmpeg) or write .svg or .html");
}

namespace {

// A scratch directory that is removed with everything in it.
class ScratchDir {
 public:
  ScratchDir() {
    const char* tmp = std::getenv("TMPDIR");
    std::string pattern = std::string(tmp != nullptr && *tmp ? tmp : "/tmp") + "/hybridgait-XXXXXX";
    std::vector<char> buffer(pattern.begin(), pattern.end());
    buffer.push_back('\0');
    if (::mkdtemp(buffer.data()) == nullptr) {
      throw Error("cannot make a scratch directory for ffmpeg in " + pattern + ": " +
                  std::generic_category().message(errno));
    }
    path_ = buffer.data();
  }
  ~ScratchDir() {
    ::unlink((path_ + "/out.gif").c_str());
    ::unlink((path_ + "/out.mp4").c_str());
    ::rmdir(path_.c_str());
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

std::string Encode(const Scene& scene, AnimationFormat format) {
  RequireEncoder(format);
  const ScratchDir scratch;
  const std::string out = scratch.path() + (format == AnimationFormat::kGif ? "/out.gif" : "/out.mp4");
  char fps[32];
  std::snprintf(fps, sizeof fps, "%.9g", scene.fps);
  // GIF: one palette for the whole clip; MP4: H.264, yuv420p for every player.
  const std::string codec = format == AnimationFormat::kGif
                                ? "-vf 'split[a][b];[a]palettegen=max_colors=64[p];[b][p]paletteuse'"
                                : "-c:v libx264 -pix_fmt yuv420p -preset veryfast";
  const std::string command = "'" + FindFfmpeg() + "' -v error -nostdin -f rawvideo -pix_fmt rgb24 -s " +
                              std::to_string(scene.width) + "x" + std::to_string(scene.height) +
                              " -framerate " + fps + " -i - " + codec + " -y '" + out + "'";
  // A failed ffmpeg closes the pipe: write() then fails with EPIPE instead of killing us.
  struct sigaction ignore {}, previous{};
  ignore.sa_handler = SIG_IGN;
  ::sigaction(SIGPIPE, &ignore, &previous);
  FILE* pipe = ::popen(command.c_str(), "w");
  bool written = pipe != nullptr;
  std::vector<std::uint8_t> rgb;
  for (int k = 0; written && !InterruptRequested() && k < static_cast<int>(scene.frames.size()); ++k) {
    RasterizeFrame(scene, k, &rgb);
    written = std::fwrite(rgb.data(), 1, rgb.size(), pipe) == rgb.size();
  }
  // Waits for ffmpeg also after an interrupt (it ends at the closed pipe, or by the same SIGINT
  // from the terminal): no ffmpeg is left running, and the scratch directory goes with its file.
  const int status = pipe != nullptr ? ::pclose(pipe) : -1;
  ::sigaction(SIGPIPE, &previous, nullptr);
  ThrowIfInterrupted("the animation was encoded");
  if (!written || status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw Error("ffmpeg failed to encode the animation (command: " + command +
                "); check that the Debian package ffmpeg is complete");
  }
  std::ifstream in(out, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (!in) throw Error("cannot read ffmpeg's output " + out);
  return bytes.str();
}

}  // namespace

void WriteScene(const Scene& scene, AnimationFormat format, const std::string& path) {
  switch (format) {
    case AnimationFormat::kSvg:
      WriteFileAtomically(path, SceneToSvg(scene));
      return;
    case AnimationFormat::kHtml:
      WriteFileAtomically(path, SceneToHtml(scene));
      return;
    case AnimationFormat::kGif:
    case AnimationFormat::kMp4:
      WriteFileAtomically(path, Encode(scene, format));
      return;
  }
}

}  // namespace hybridgait
