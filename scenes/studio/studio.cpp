#include "studio.hpp"

#include <imgui.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>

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

double milliseconds_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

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
    if (!ImGui_ImplOpenGL3_Init("#version 450 core")) return Error{"Dear ImGui: the OpenGL 3 backend did not start"};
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
        return Error{recipe.source + ": " + file.path + ": mask files are read when the studio starts (herd studio --recipe " +
                     recipe.source + ")"};
      }
    }
    if (Status valid = systems::validate_recipe(recipe, joints, masks); !valid) {
      return Error{valid.error().message + " (model " + name + ")"};
    }
    return Ok{};
  };
}

Status write_screenshot(const std::filesystem::path& file, int width, int height) {
  Result<anim::Image> frame = render::read_window_frame(width, height);
  if (!frame) return Error{file.string() + ": " + frame.error().message};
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

}  // namespace

Result<StudioOutcome> run_studio(const StudioOptions& options, render::Logger& logger, std::ostream& err) {
  Result<systems::Recipe> recipe =
      options.recipe.empty() ? systems::builtin_recipe() : systems::load_recipe(options.recipe);
  if (!recipe) return recipe.error();
  std::vector<std::string> warnings;
  Result<VaryModel> source =
      load_vary_model(options.model, *recipe, options.texture_size, options.clip, options.foot_lock, &warnings);
  for (const std::string& warning : warnings) err << "herd studio: warning: " << warning << '\n';
  if (!source) return source.error();
  const int frames = walk_clip_frames(source->walk);
  Result<StudioState> state =
      options.recipe.empty() ? StudioState::builtin(frames) : StudioState::load(options.recipe, frames);
  if (!state) return state.error();
  state->check_recipes_with(recipe_check(*source));

  std::vector<ScriptAction> actions;
  const std::string script_name = options.script.string();
  if (!options.script.empty()) {
    Result<std::vector<std::uint8_t>> text = anim::read_file_bytes(options.script);
    if (!text) return text.error();
    Result<std::vector<ScriptAction>> parsed =
        parse_studio_script(std::string_view(reinterpret_cast<const char*>(text->data()), text->size()), script_name);
    if (!parsed) return parsed.error();
    if (Status checked = check_studio_script(*state, *parsed, script_name); !checked) return checked.error();
    actions = std::move(*parsed);
  }
  const std::filesystem::path out = options.out.empty() ? std::filesystem::path(".") : options.out;

  render::WindowConfig window_config;
  window_config.width = options.width;
  window_config.height = options.height;
  window_config.title = "herd studio";
  window_config.vsync = options.script.empty();
  window_config.debug = false;  // the debug layer slows llvmpipe down and says nothing the studio acts on
  Result<std::unique_ptr<render::Window>> window = render::create_window(logger, window_config);
  if (!window) return Error{"herd studio needs a display (xvfb-run runs it without one): " + window.error().message};
  Result<std::unique_ptr<ImGuiSession>> imgui = ImGuiSession::start(**window);
  if (!imgui) return imgui.error();
  Result<std::unique_ptr<StudioScene>> scene =
      StudioScene::create(std::move(*source), options.texture_size, logger, (*window)->info());
  if (!scene) return scene.error();

  StudioUiState ui;
  Orbit orbit;
  FrameTimeHistogram frame_ms;
  FrameTimeHistogram drag_ms;
  FrameTimeHistogram coat_ms;
  FrameTimeHistogram draw_ms;  // the horse and its stage, to the GPU's end
  FrameTimeHistogram ui_ms;    // the panels, to the GPU's end
  FrameTimeHistogram swap_ms;  // presenting
  StudioOutcome outcome;
  ScriptCursor cursor;
  std::uint64_t seen_revision = state->coat_revision();
  std::uint64_t changed_on = 0;  // the frame on which the coat last changed
  Clock::time_point last = Clock::now();
  const bool scripted = !options.script.empty();
  const auto at_line = [&](const ScriptAction& a, const std::string& message) {
    return Error{script_name + ":" + std::to_string(a.line) + ": " + message};
  };

  for (std::uint64_t frame = 0;; ++frame) {
    const Clock::time_point start = Clock::now();
    render::Window& w = **window;
    w.poll_events();
    if (!scripted && w.should_close()) break;

    // The script's lines up to the next one that takes frames.
    const ScriptAction* screenshot = nullptr;
    while (scripted && !cursor.busy() && screenshot == nullptr && cursor.next < actions.size()) {
      const ScriptAction& a = actions[cursor.next++];
      switch (a.verb) {
        case ScriptVerb::frames: cursor.frames_left = a.count; break;
        case ScriptVerb::drag:
          cursor.drag = &a;
          cursor.drag_frame = 0;
          break;
        case ScriptVerb::screenshot: screenshot = &a; break;
        case ScriptVerb::save_recipe: {
          Result<std::filesystem::path> file = output_path(out, a.arguments[0]);
          Status saved = file ? save_recipe(*state, *file) : Status(file.error());
          if (!saved) return at_line(a, saved.error().message);
          break;
        }
        case ScriptVerb::export_horse: {
          if (Result<StudioUpdate> updated = (*scene)->update(*state); !updated) return at_line(a, updated.error().message);
          Result<std::filesystem::path> folder = output_path(out, a.arguments[0]);
          Status exported = folder ? export_horse(**scene, *folder) : Status(folder.error());
          if (!exported) return at_line(a, exported.error().message);
          break;
        }
        default:
          if (Status applied = apply_script_action(*state, a); !applied) return at_line(a, applied.error().message);
          break;
      }
    }
    if (scripted && !cursor.busy() && screenshot == nullptr && cursor.next >= actions.size()) break;
    if (cursor.drag != nullptr) {
      if (Status set = state->set(cursor.drag->arguments[0], drag_value(*cursor.drag, cursor.drag_frame)); !set)
        return at_line(*cursor.drag, set.error().message);
      if (++cursor.drag_frame >= cursor.drag->count) cursor.drag = nullptr;
    } else if (cursor.frames_left > 0) {
      --cursor.frames_left;
    }

    const int width = w.framebuffer_width();
    const int height = w.framebuffer_height();
    // What the script (or last frame's panels) changed is made before the panels show its
    // textures; what the panels change now, after them, before the horse is drawn.
    bool coat_made = false;
    const auto bring_up_to_date = [&]() -> Status {
      if (state->coat_revision() != seen_revision) {
        seen_revision = state->coat_revision();
        changed_on = frame;
      }
      Result<StudioUpdate> updated = (*scene)->update(*state);
      if (!updated) return updated.error();
      if (updated->coat) {
        coat_made = true;
        coat_ms.add(updated->coat_ms);
        ++outcome.coats;
        // The frame that shows it counts: a change made on this frame and shown on it is 1.
        outcome.coat_latency_frames = std::max(outcome.coat_latency_frames, static_cast<int>(frame - changed_on) + 1);
      }
      return Ok{};
    };
    const auto report = [&](const Status& status) -> Status {
      if (status || !scripted) {
        if (!status) ui.message = status.error().message;
        return Ok{};
      }
      return Error{script_name + ": frame " + std::to_string(frame) + ": " + status.error().message};
    };
    if (Status made = report(bring_up_to_date()); !made) return made.error();
    if (static_cast<int>(state->panel()) != ui.shown_panel) {
      // A tab bar takes a frame to show a tab picked from outside it (a script, a button on
      // another tab): one pass of the panels that is not drawn lets this frame show it.
      ImGui_ImplOpenGL3_NewFrame();
      ImGui_ImplGlfw_NewFrame();
      ImGui::NewFrame();
      build_studio_ui(*state, ui, StudioTextures{(*scene)->coat_texture(), (*scene)->mask_texture()}, width, height);
      ImGui::EndFrame();
    }
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    build_studio_ui(*state, ui, StudioTextures{(*scene)->coat_texture(), (*scene)->mask_texture()}, width, height);
    // The pointer drives the camera only where the panels do not want it.
    render::ViewInput input = w.take_view_input();
    const ImGuiIO& io = ImGui::GetIO();
    if (io.WantCaptureMouse) input.drag = glm::vec2(0.0f), input.scroll = 0.0f;
    if (io.WantCaptureKeyboard) input.reset = false;
    if (state->take_view_reset()) input.reset = true;
    orbit = steer(orbit, input, std::max(height, 1));
    if (Status made = report(bring_up_to_date()); !made) return made.error();
    const Clock::time_point drawing = Clock::now();
    // The panels are drawn over the last frame's pixels where the horse is not: cleared first.
    render::gl::clear_framebuffer(0, 0.0f, 0.0f, 0.0f);
    if (width > 0 && height > 0) {
      if (Status drawn = (*scene)->draw(*state, render::FrameTarget{0, width, height}, orbit,
                                        view_area(*state, ui.layout, width));
          !drawn) {
        return drawn.error();
      }
    }
    render::gl::finish();
    const Clock::time_point panels = Clock::now();
    ImGui::Render();
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    render::gl::finish();
    const Clock::time_point panels_done = Clock::now();

    if (screenshot != nullptr) {
      Result<std::filesystem::path> file = output_path(out, screenshot->arguments[0]);
      Status written = file ? write_screenshot(*file, width, height) : Status(file.error());
      if (!written) return at_line(*screenshot, written.error().message);
    }
    if (ui.save_requested || ui.export_requested) {
      Result<std::filesystem::path> file = output_path(out, ui.save_requested ? ui.save_file : ui.export_folder);
      Status written = !file                ? Status(file.error())
                       : ui.save_requested ? save_recipe(*state, *file)
                                           : export_horse(**scene, *file);
      ui.message = written ? "wrote " + file->string() : written.error().message;
      ui.save_requested = ui.export_requested = false;
    }
    const Clock::time_point swapping = Clock::now();
    w.swap_buffers();

    const Clock::time_point now = Clock::now();
    draw_ms.add(std::chrono::duration<double, std::milli>(panels - drawing).count());
    ui_ms.add(std::chrono::duration<double, std::milli>(panels_done - panels).count());
    swap_ms.add(std::chrono::duration<double, std::milli>(now - swapping).count());
    const double ms = milliseconds_since(start);
    frame_ms.add(ms);
    if (coat_made) drag_ms.add(ms);
    ++outcome.frames;
    // A screenshot frame shows the state as it is: time stands still for it.
    if (screenshot == nullptr) {
      const double seconds = scripted ? script_frame_seconds : std::chrono::duration<double>(now - last).count();
      state->advance(seconds, (*scene)->frames_per_second());
    }
    last = now;
  }

  outcome.frame_ms_median = frame_ms.quantile(0.5);
  outcome.frame_ms_p99 = frame_ms.quantile(0.99);
  outcome.drag_frame_ms_median = drag_ms.quantile(0.5);
  outcome.drag_frame_ms_p99 = drag_ms.quantile(0.99);
  outcome.coat_ms_median = coat_ms.quantile(0.5);
  if (options.stats) {
    nlohmann::ordered_json stats;
    stats["script"] = script_name;
    stats["renderer"] = (*window)->info().renderer;
    stats["window"] = {{"width", (*window)->framebuffer_width()}, {"height", (*window)->framebuffer_height()}};
    stats["texture_size"] = options.texture_size;
    stats["frames"] = outcome.frames;
    stats["frame_ms"] = {{"median", outcome.frame_ms_median}, {"p99", outcome.frame_ms_p99}, {"mean", frame_ms.mean()}};
    stats["coat_frames"] = drag_ms.count();
    stats["coat_frame_ms"] = {{"median", outcome.drag_frame_ms_median}, {"p99", outcome.drag_frame_ms_p99}};
    stats["coats"] = outcome.coats;
    stats["coat_ms"] = {{"median", outcome.coat_ms_median}, {"max", coat_ms.max()}};
    stats["coat_latency_frames"] = outcome.coat_latency_frames;
    stats["split_ms_median"] = {{"horse", draw_ms.quantile(0.5)}, {"panels", ui_ms.quantile(0.5)},
                                {"swap", swap_ms.quantile(0.5)}};
    Result<std::filesystem::path> file = output_path(out, "stats.json");
    Status written = file ? write_text_file(*file, stats.dump(2) + "\n") : Status(file.error());
    if (!written) return written.error();
  }
  return outcome;
}

}  // namespace herd::scenes
