#include "studio.hpp"

#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <ostream>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "frame_stats.hpp"
#include "herd/anim/file_bytes.hpp"
#include "herd/anim/image_io.hpp"
#include "herd/render/gl.hpp"
#include "herd/render/image_io.hpp"
#include "herd/render/window.hpp"
#include "herd/systems/recipe.hpp"
#include "orbit.hpp"
#include "output_file.hpp"
#include "output_folder.hpp"
#include "studio_scene.hpp"
#include "studio_script.hpp"
#include "studio_state.hpp"
#include "studio_ui.hpp"
#include "vary.hpp"

namespace herd::scenes {
namespace {

using Clock = std::chrono::steady_clock;

// A scripted run steps time by a fixed frame, so its screenshots do not depend on the machine.
constexpr double script_frame_seconds = 1.0 / 30.0;

// Dear ImGui on the window, shut down in the right order however the run ends.
class ImGuiSession {
 public:
  static Result<std::unique_ptr<ImGuiSession>> start(render::Window& window) {
    IMGUI_CHECKVERSION();
    auto session = std::unique_ptr<ImGuiSession>(new ImGuiSession);
    ImGui::CreateContext();
    session->context_ = true;
    ImGuiIO& io = ImGui::GetIO();
    io.IniFilename = nullptr;  // the layout is the studio's, the same every run
    io.LogFilename = nullptr;
    ImGui::StyleColorsDark();
    // install_callbacks: ImGui's GLFW callbacks chain to the window's, which keep the view input.
    if (!ImGui_ImplGlfw_InitForOpenGL(static_cast<GLFWwindow*>(window.native_handle()), true)) {
      return Error{"Dear ImGui: the GLFW backend did not start"};
    }
    session->platform_ = true;
    if (!ImGui_ImplOpenGL3_Init("#version 450 core"))
      return Error{"Dear ImGui: the OpenGL 3 backend did not start"};
    session->renderer_ = true;
    return session;
  }
  ImGuiSession(const ImGuiSession&) = delete;
  ImGuiSession& operator=(const ImGuiSession&) = delete;
  ~ImGuiSession() {
    if (renderer_) ImGui_ImplOpenGL3_Shutdown();
    if (platform_) ImGui_ImplGlfw_Shutdown();
    if (context_) ImGui::DestroyContext();
  }

 private:
  ImGuiSession() = default;
  bool context_ = false;
  bool platform_ = false;
  bool renderer_ = false;
};

// A recipe the studio can switch to must fit the model as loaded: its bones among the skeleton's,
// its masks among those the model was prepared with (mask files are read once, at start).
StudioState::RecipeCheck recipe_check(const VaryModel& source) {
  std::vector<std::string> masks;
  for (const anim::Image& mask : source.model.masks) masks.push_back(mask.name);
  // Copies: the model moves into the scene after this.
  const std::span<const std::string> names = source.skeleton.joint_names();
  std::vector<std::string> joints(names.begin(), names.end());
  std::string name = source.name;
  return [masks, joints, name](const systems::Recipe& recipe) -> Status {
    for (const systems::ImageMaskFile& file : recipe.image_masks) {
      if (std::find(masks.begin(), masks.end(), file.name) == masks.end()) {
        return Error{recipe.source + ": " + file.path +
                     ": mask files are read when the studio starts (herd studio --recipe " + recipe.source +
                     ")"};
      }
    }
    if (Status valid = systems::validate_recipe(recipe, joints, masks); !valid) {
      return Error{valid.error().message + " (model " + name + ")"};
    }
    return Ok{};
  };
}

Status write_screenshot(const std::filesystem::path& file, int width, int height) {
  Result<anim::Image> frame = render::read_frame(0, width, height);
  if (!frame) return Error{file.string() + ": window frame: " + frame.error().message};
  Result<std::vector<std::uint8_t>> png = anim::encode_png(*frame);
  if (!png) return Error{file.string() + ": " + png.error().message};
  return write_file(file, *png);
}

Status save_recipe(const StudioState& state, const std::filesystem::path& file) {
  return write_text_file(file, state.recipe_json(file.parent_path()));
}

Status export_horse(const StudioScene& scene, const std::filesystem::path& folder) {
  Result<OutputFolder> out = OutputFolder::open(folder);
  if (!out) return out.error();
  if (Status written = scene.export_horse(out->path()); !written) return written;
  return out->commit();
}

// Files a script or a button names are put in the output folder, made when first needed.
Result<std::filesystem::path> output_path(const std::filesystem::path& out, const std::string& name) {
  const std::filesystem::path file = out / name;
  std::error_code ec;
  if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path(), ec);
  if (ec) return Error{file.parent_path().string() + ": cannot make the folder: " + ec.message()};
  return file;
}

// Where a script stands: the next line, and the frames the current line still asks for.
struct ScriptCursor {
  std::size_t next = 0;
  int frames_left = 0;
  const ScriptAction* drag = nullptr;
  int drag_frame = 0;
  [[nodiscard]] bool busy() const { return frames_left > 0 || drag != nullptr; }
};

// What the frames took: stats.json and the outcome.
struct StudioTimes {
  FrameTimeHistogram frame;
  FrameTimeHistogram coat_frame;  // frames that made a new coat (a slider dragged)
  FrameTimeHistogram idle_frame;  // frames of no drag that made no coat: the floor the others sit on
  FrameTimeHistogram coat;        // the coats' own making
  FrameTimeHistogram horse;       // the horse and its stage, to the GPU's end
  FrameTimeHistogram panels;      // the panels, to the GPU's end
  FrameTimeHistogram swap;        // presenting
  // Each drag line's frames: which slider costs what.
  std::vector<std::pair<const ScriptAction*, FrameTimeHistogram>> drags;
  std::uint64_t coats = 0;
  std::uint64_t previews = 0;  // of which at half size, during drags
  int coat_latency_frames = 0;

  [[nodiscard]] StudioOutcome outcome() const {
    return {frame.count(),
            frame.quantile(0.5),
            frame.quantile(0.99),
            coat_frame.quantile(0.5),
            coat_frame.quantile(0.99),
            coats,
            coat.quantile(0.5),
            coat_latency_frames};
  }

  [[nodiscard]] nlohmann::ordered_json json(const StudioOptions& options,
                                            const render::Window& window) const {
    nlohmann::ordered_json stats;
    stats["script"] = options.script.string();
    stats["renderer"] = window.info().renderer;
    stats["window"] = {{"width", window.framebuffer_width()}, {"height", window.framebuffer_height()}};
    stats["texture_size"] = options.texture_size;
    stats["frames"] = frame.count();
    stats["frame_ms"] = {
        {"median", frame.quantile(0.5)}, {"p99", frame.quantile(0.99)}, {"mean", frame.mean()}};
    stats["idle_frames"] = idle_frame.count();
    stats["idle_frame_ms"] = {{"median", idle_frame.quantile(0.5)}, {"p99", idle_frame.quantile(0.99)}};
    stats["coat_frames"] = coat_frame.count();
    stats["coat_frame_ms"] = {{"median", coat_frame.quantile(0.5)}, {"p99", coat_frame.quantile(0.99)}};
    stats["coats"] = coats;
    stats["preview_coats"] = previews;
    stats["coat_ms"] = {{"median", coat.quantile(0.5)}, {"max", coat.max()}};
    stats["coat_latency_frames"] = coat_latency_frames;
    nlohmann::ordered_json per_drag = nlohmann::ordered_json::array();
    for (const auto& [line, times] : drags) {
      per_drag.push_back({{"line", line->line},
                          {"path", line->arguments[0]},
                          {"frames", times.count()},
                          {"frame_ms", {{"median", times.quantile(0.5)}, {"p99", times.quantile(0.99)}}}});
    }
    stats["drags"] = std::move(per_drag);
    stats["split_ms_median"] = {
        {"horse", horse.quantile(0.5)}, {"panels", panels.quantile(0.5)}, {"swap", swap.quantile(0.5)}};
    return stats;
  }
};

// The window's frames: the script's lines, the panels, the horse, the files, until the script
// ends or the window closes.
class StudioLoop {
 public:
  StudioLoop(const StudioOptions& options, std::vector<ScriptAction> actions, StudioState& state,
             render::Window& window, StudioScene& scene)
      : options_(options),
        actions_(std::move(actions)),
        state_(state),
        window_(window),
        scene_(scene),
        out_(options.out.empty() ? std::filesystem::path(".") : options.out),
        seen_revision_(state.coat_revision()) {}

  Status run() {
    Clock::time_point last = Clock::now();
    for (frame_ = 0;; ++frame_) {
      const Clock::time_point start = Clock::now();
      window_.poll_events();
      if (!scripted() && window_.should_close()) return Ok{};
      Result<const ScriptAction*> screenshot = run_script_lines();
      if (!screenshot) return screenshot.error();
      if (scripted() && !cursor_.busy() && *screenshot == nullptr && cursor_.next >= actions_.size())
        return Ok{};
      const ScriptAction* dragging = cursor_.drag;
      if (Status stepped = step_script(); !stepped) return stepped;
      coat_made_ = false;
      if (Status drawn = draw(*screenshot); !drawn) return drawn;

      const Clock::time_point now = Clock::now();
      const double ms = std::chrono::duration<double, std::milli>(now - start).count();
      times_.frame.add(ms);
      if (coat_made_) times_.coat_frame.add(ms);
      if (dragging != nullptr) times_.drags.back().second.add(ms);
      if (dragging == nullptr && !coat_made_ && *screenshot == nullptr) times_.idle_frame.add(ms);
      // A screenshot frame shows the state as it is: time stands still for it.
      if (*screenshot == nullptr) {
        const double seconds =
            scripted() ? script_frame_seconds : std::chrono::duration<double>(now - last).count();
        state_.advance(seconds, scene_.frames_per_second());
      }
      last = now;
    }
  }

  [[nodiscard]] const StudioTimes& times() const { return times_; }
  [[nodiscard]] const std::filesystem::path& out() const { return out_; }

 private:
  [[nodiscard]] bool scripted() const { return !options_.script.empty(); }

  Error at_line(const ScriptAction& action, const std::string& message) const {
    return Error{options_.script.string() + ":" + std::to_string(action.line) + ": " + message};
  }

  // The script's lines up to the next one that takes frames; a screenshot line comes back, to be
  // taken of the frame drawn next.
  Result<const ScriptAction*> run_script_lines() {
    while (scripted() && !cursor_.busy() && cursor_.next < actions_.size()) {
      const ScriptAction& a = actions_[cursor_.next++];
      switch (a.verb) {
        case ScriptVerb::frames:
          cursor_.frames_left = a.count;
          break;
        case ScriptVerb::drag:
          cursor_.drag = &a;
          cursor_.drag_frame = 0;
          times_.drags.emplace_back(&a, FrameTimeHistogram{});
          break;
        case ScriptVerb::screenshot:
          return &a;
        case ScriptVerb::save_recipe: {
          Result<std::filesystem::path> file = output_path(out_, a.arguments[0]);
          Status saved = file ? save_recipe(state_, *file) : Status(file.error());
          if (!saved) return at_line(a, saved.error().message);
          break;
        }
        case ScriptVerb::export_horse: {
          if (Result<StudioUpdate> updated = scene_.update(state_, {frame_, true}); !updated)
            return at_line(a, updated.error().message);
          Result<std::filesystem::path> folder = output_path(out_, a.arguments[0]);
          Status exported = folder ? export_horse(scene_, *folder) : Status(folder.error());
          if (!exported) return at_line(a, exported.error().message);
          break;
        }
        default:
          if (Status applied = apply_script_action(state_, a); !applied)
            return at_line(a, applied.error().message);
          break;
      }
    }
    return nullptr;
  }

  // This frame's share of a drag or a `frames` line.
  Status step_script() {
    if (cursor_.drag != nullptr) {
      if (Status set = state_.set(cursor_.drag->arguments[0], drag_value(*cursor_.drag, cursor_.drag_frame));
          !set)
        return at_line(*cursor_.drag, set.error().message);
      if (++cursor_.drag_frame >= cursor_.drag->count) cursor_.drag = nullptr;
    } else if (cursor_.frames_left > 0) {
      --cursor_.frames_left;
    }
    return Ok{};
  }

  // The scene made up to date with the state; a failure is the panels' message in a window, the
  // run's end in a script.
  Status bring_up_to_date(bool settle) {
    if (state_.coat_revision() != seen_revision_) {
      seen_revision_ = state_.coat_revision();
      changed_on_ = frame_;
    }
    Result<StudioUpdate> updated = scene_.update(state_, {frame_, settle});
    if (!updated) {
      if (scripted())
        return Error{options_.script.string() + ": frame " + std::to_string(frame_) + ": " +
                     updated.error().message};
      ui_.message = updated.error().message;
      return Ok{};
    }
    if (updated->coat) {
      coat_made_ = true;
      times_.previews += updated->preview ? 1 : 0;
      times_.coat.add(updated->coat_ms);
      ++times_.coats;
      // The frame that shows a change counts: a change made on this frame and shown on it is 1.
      // (The full coat that follows a drag's preview shows no change of its own.)
      if (shown_revision_ != seen_revision_) {
        shown_revision_ = seen_revision_;
        times_.coat_latency_frames =
            std::max(times_.coat_latency_frames, static_cast<int>(frame_ - changed_on_) + 1);
      }
    }
    return Ok{};
  }

  void build_panels(int width, int height) {
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    build_studio_ui(state_, ui_, StudioTextures{scene_.coat_texture(), scene_.mask_texture()}, width, height);
  }

  // One frame: the scene brought up to date, the panels built (their changes made at once), the
  // horse and the panels drawn, the screenshot or a button's file written, the swap.
  Status draw(const ScriptAction* screenshot) {
    const int width = window_.framebuffer_width();
    const int height = window_.framebuffer_height();
    // What the script (or the last frame's panels) changed is made before the panels show its
    // textures; what the panels change now, after them, before the horse is drawn.
    // A screenshot shows the finished coat, not a drag's preview.
    const bool settle = screenshot != nullptr;
    if (Status made = bring_up_to_date(settle); !made) return made;
    if (static_cast<int>(state_.panel()) != ui_.shown_panel) {
      // A tab bar takes a frame to show a tab picked from outside it (a script, a button on
      // another tab): one pass of the panels that is not drawn lets this frame show it.
      build_panels(width, height);
      ImGui::EndFrame();
    }
    build_panels(width, height);
    // The pointer drives the camera only where the panels do not want it.
    render::ViewInput input = window_.take_view_input();
    const ImGuiIO& io = ImGui::GetIO();
    if (io.WantCaptureMouse) {
      input.drag = glm::vec2(0.0f);
      input.scroll = 0.0f;
    }
    if (io.WantCaptureKeyboard) input.reset = false;
    if (state_.take_view_reset()) input.reset = true;
    orbit_ = steer(orbit_, input, std::max(height, 1));
    if (Status made = bring_up_to_date(settle || ui_.export_requested); !made) return made;

    const Clock::time_point drawing = Clock::now();
    // The panels are drawn over the last frame's pixels where the horse is not: cleared first.
    render::gl::clear_framebuffer(0, 0.0f, 0.0f, 0.0f);
    if (width > 0 && height > 0) {
      if (Status drawn = scene_.draw(state_, render::FrameTarget{0, width, height}, orbit_,
                                     view_area(state_, ui_.layout, width));
          !drawn) {
        return drawn;
      }
    }
    render::gl::finish();
    const Clock::time_point panels = Clock::now();
    ImGui::Render();
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    render::gl::finish();
    const Clock::time_point panels_done = Clock::now();

    if (screenshot != nullptr) {
      Result<std::filesystem::path> file = output_path(out_, screenshot->arguments[0]);
      Status written = file ? write_screenshot(*file, width, height) : Status(file.error());
      if (!written) return at_line(*screenshot, written.error().message);
    }
    if (ui_.save_requested || ui_.export_requested) {
      Result<std::filesystem::path> file =
          output_path(out_, ui_.save_requested ? ui_.save_file : ui_.export_folder);
      Status written = !file                ? Status(file.error())
                       : ui_.save_requested ? save_recipe(state_, *file)
                                            : export_horse(scene_, *file);
      ui_.message = written ? "wrote " + file->string() : written.error().message;
      ui_.save_requested = ui_.export_requested = false;
    }
    window_.swap_buffers();
    const Clock::time_point swapped = Clock::now();
    times_.horse.add(std::chrono::duration<double, std::milli>(panels - drawing).count());
    times_.panels.add(std::chrono::duration<double, std::milli>(panels_done - panels).count());
    times_.swap.add(std::chrono::duration<double, std::milli>(swapped - panels_done).count());
    return Ok{};
  }

  const StudioOptions& options_;
  std::vector<ScriptAction> actions_;
  StudioState& state_;
  render::Window& window_;
  StudioScene& scene_;
  std::filesystem::path out_;
  StudioUiState ui_;
  Orbit orbit_;
  ScriptCursor cursor_;
  StudioTimes times_;
  std::uint64_t frame_ = 0;
  std::uint64_t seen_revision_ = 0;
  std::uint64_t shown_revision_ = ~std::uint64_t{0};  // the coat revision last shown
  std::uint64_t changed_on_ = 0;                      // the frame on which the coat last changed
  bool coat_made_ = false;                            // this frame made a coat
};

}  // namespace

Result<StudioOutcome> run_studio(const StudioOptions& options, render::Logger& logger, std::ostream& err) {
  // The recipe's text is read once: the model is checked against the recipe, the state edits it.
  const std::filesystem::path recipe_file(options.recipe);
  Result<std::string> text = options.recipe.empty() ? std::string(systems::builtin_recipe_json())
                                                    : systems::read_recipe_file(recipe_file);
  if (!text) return text.error();
  Result<systems::Recipe> recipe =
      systems::parse_recipe(*text, options.recipe.empty() ? systems::builtin_recipe_name : options.recipe,
                            recipe_file.parent_path());
  if (!recipe) return recipe.error();
  std::vector<std::string> warnings;
  Result<VaryModel> source = load_vary_model(options.model, *recipe, options.texture_size, options.clip,
                                             options.foot_lock, &warnings);
  for (const std::string& warning : warnings) err << "herd studio: warning: " << warning << '\n';
  if (!source) return source.error();
  const int frames = walk_clip_frames(source->walk);
  StudioState state = StudioState::create(std::move(*text), std::move(*recipe), recipe_file.parent_path(), frames);
  state.check_recipes_with(recipe_check(*source));

  std::vector<ScriptAction> actions;
  if (!options.script.empty()) {
    Result<std::vector<std::uint8_t>> text = anim::read_file_bytes(options.script);
    if (!text) return text.error();
    Result<std::vector<ScriptAction>> parsed = parse_studio_script(
        std::string_view(reinterpret_cast<const char*>(text->data()), text->size()), options.script.string());
    if (!parsed) return parsed.error();
    if (Status checked = check_studio_script(state, *parsed, options.script.string()); !checked)
      return checked.error();
    actions = std::move(*parsed);
  }
  render::WindowConfig window_config;
  window_config.width = options.width;
  window_config.height = options.height;
  window_config.title = "herd studio";
  window_config.vsync = options.script.empty();
  window_config.debug = false;  // the debug layer slows llvmpipe down and says nothing the studio acts on
  Result<std::unique_ptr<render::Window>> window = render::create_window(logger, window_config);
  if (!window)
    return Error{"herd studio needs a display (xvfb-run runs it without one): " + window.error().message};
  Result<std::unique_ptr<ImGuiSession>> imgui = ImGuiSession::start(**window);
  if (!imgui) return imgui.error();
  Result<std::unique_ptr<StudioScene>> scene =
      StudioScene::create(std::move(*source), options.texture_size, logger, (*window)->info());
  if (!scene) return scene.error();

  StudioLoop loop(options, std::move(actions), state, **window, **scene);
  if (Status ran = loop.run(); !ran) return ran.error();
  if (options.stats) {
    Result<std::filesystem::path> file = output_path(loop.out(), "stats.json");
    Status written = file ? write_text_file(*file, loop.times().json(options, **window).dump(2) + "\n")
                          : Status(file.error());
    if (!written) return written.error();
  }
  return loop.times().outcome();
}

}  // namespace herd::scenes
