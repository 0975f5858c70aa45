// `fala preview`: plays an utterance live in a window with its audio. Each
// drawn frame shows the posture at the audio clock's time (OpenAL Soft's
// playback position, fala::media::AudioPlayer), so the face stays locked to
// what is heard however fast the machine draws. Left-drag orbits, the scroll
// wheel zooms, space replays from the start, Esc (or closing the window) quits.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>

#include <GLFW/glfw3.h>

#include "fala/compose/talking_head.h"
#include "fala/face/head_animator.h"
#include "fala/media/audio.h"
#include "fala/media/audio_player.h"
#include "fala/motion/face_life.h"
#include "fala/motion/trajectory.h"
#include "fala/phonetics/transcription_io.h"
#include "fala/render/image.h"
#include "fala/render/window.h"

#include "commands/options.h"
#include "commands/registry.h"

namespace fala::cli {
namespace {
namespace fs = std::filesystem;

struct Options : HeadOptions, LifeOptions {
  std::string audio, phones, size = "640x480";
  bool exitAfterPlayback = false;
  std::string screenshot;  ///< PNG of the last drawn frame (also FALA_SCREENSHOT)
};

struct Stats {
  int64_t drawn = 0;       ///< frames drawn
  double lastClock_s = 0;  ///< audio clock of the last frame drawn
};

/// Space bar edge: true once per press.
bool spacePressed(GLFWwindow* w, bool& wasDown) {
  const bool down = glfwGetKey(w, GLFW_KEY_SPACE) == GLFW_PRESS;
  const bool pressed = down && !wasDown;
  wasDown = down;
  return pressed;
}

Stats playLoop(render::Window& window, face::HeadAnimator& animator,
               const motion::FiducialTrajectory& trajectory, const motion::FaceLifeSchedule& life,
               media::AudioPlayer& player, const Options& o, std::vector<uint8_t>* lastFrame) {
  Stats stats;
  face::HeadMesh deformed;
  bool spaceDown = false;
  player.start();
  while (!window.shouldClose()) {
    window.pollEvents();
    if (glfwGetKey(window.handle(), GLFW_KEY_ESCAPE) == GLFW_PRESS) window.requestClose();
    if (spacePressed(window.handle(), spaceDown)) player.start(), animator.reset();
    const double t_s = player.clock_s();  // the audio being heard now
    const motion::FaceLifeFrame lifeFrame = life.at(t_s);
    animator.pose(trajectory.at(t_s), life.options().any() ? &lifeFrame : nullptr, deformed);
    window.renderer().update(deformed);
    window.drawFrame();
    ++stats.drawn;
    stats.lastClock_s = t_s;
    // The clock reaches exactly duration_s() at the end: the last frame drawn
    // shows the final posture.
    const bool ending = o.exitAfterPlayback && t_s >= player.duration_s();
    if (ending && lastFrame) *lastFrame = window.readBackBuffer();
    window.swapBuffers();
    if (ending) break;
  }
  player.stop();
  return stats;
}

void run(const Options& o) {
  // The head first: a missing or bad head or landmarks file is reported before any other work.
  const compose::Head head =
      compose::loadHead(o.head, o.landmarks.empty() ? std::nullopt : std::optional<fs::path>(o.landmarks));
  phonetics::ReadOptions read;
  read.phoneTier = o.phoneTier;
  const phonetics::Transcription phones = phonetics::readTranscription(o.phones, read);
  const media::AudioBuffer audio = media::readAudio(o.audio);
  const visemes::VisemeModel model = loadModel(o.model);
  compose::checkAudioCoversTranscription(audio, o.audio, phones, compose::ClipOptions{});
  const auto trajectory = motion::FiducialTrajectory::build(visemes::assignVisemes(phones, model),
                                                            trajectoryOptions(o.timing, model));
  face::HeadAnimator animator(head.mesh, head.landmarks, face::RigOptions{.sourceName = head.name});
  const auto life =
      motion::FaceLifeSchedule::build(parseFaceLife(o.faceLife, o.lifeSeed), audio.duration_s() + 60.0);
  const render::CameraPreset camera = render::parseCameraPreset(o.camera, "--camera");
  const compose::FrameSize size = compose::parseSize(o.size);

  render::WindowOptions wo;
  wo.title = "fala preview - " + fs::path(o.audio).filename().string() +
             " (drag: orbit, scroll: zoom, space: replay, Esc: quit)";
  if (const std::string credit = face::headCredit(o.head); !credit.empty()) wo.title += " - " + credit;
  wo.width = size.width;
  wo.height = size.height;
  wo.samples = o.samples;
  render::Window window(wo);
  window.renderer().upload(head.mesh);
  const float aspect =
      static_cast<float>(window.framebufferWidth()) / static_cast<float>(window.framebufferHeight());
  window.camera() = render::framePreset(head.landmarks, aspect, camera);

  media::AudioPlayer player(audio);
  std::string shot = o.screenshot;
  if (const char* env = std::getenv("FALA_SCREENSHOT"); shot.empty() && env && *env) shot = env;
  std::vector<uint8_t> last;
  const auto start = std::chrono::steady_clock::now();
  const Stats stats = playLoop(window, animator, trajectory, life, player, o, shot.empty() ? nullptr : &last);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!shot.empty() && !last.empty()) {
    render::writePng(shot, last, window.framebufferWidth(), window.framebufferHeight());
  }
  std::printf(
      "preview: %lld frames drawn in %.2f s (%.1f fps), MSAA %d samples, audio clock at %.3f of %.3f s, "
      "device '%s'%s\n",
      static_cast<long long>(stats.drawn), wall_s, wall_s > 0 ? stats.drawn / wall_s : 0.0, window.samples(),
      stats.lastClock_s, player.duration_s(), player.deviceName().c_str(),
      last.empty() ? "" : (", last frame in " + shot).c_str());
}

void setup(CLI::App& app) {
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "preview",
      "Play an utterance live in a window with its audio: drag to orbit, scroll to zoom, space to replay,\n"
      "Esc to quit. Each frame shows the posture at the audio clock.");
  cmd->add_option("audio", o->audio, "The utterance's audio")->required()->check(CLI::ExistingFile);
  cmd->add_option("transcription", o->phones, "Its timed phones: TextGrid, .lab or phone-duration text")
      ->required()
      ->check(CLI::ExistingFile);
  addHeadOptions(*cmd, *o);
  addLifeOptions(*cmd, *o);
  o->samples = 4;  // a live window is watched: smooth edges (docs/render.md "Anti-aliasing")
  addSamplesOption(*cmd, o->samples);
  cmd->add_option("--size", o->size, "Window size WIDTHxHEIGHT")->capture_default_str();
  cmd->add_flag("--exit-after-playback", o->exitAfterPlayback,
                "Quit when the audio has played once (for tests)");
  cmd->add_option("--screenshot", o->screenshot,
                  "With --exit-after-playback: write the last frame as PNG (or set FALA_SCREENSHOT)");
  cmd->callback([o] { run(*o); });
}

}  // namespace
FALA_COMMAND(setup);
}  // namespace fala::cli
