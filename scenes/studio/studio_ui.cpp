#include "studio_ui.hpp"

#include <imgui.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <string>
#include <utility>

namespace herd::scenes {
namespace {

// One slider over a control path: the state's value in, set() out when the user moves it.
void slider(StudioState& state, StudioUiState& ui, const char* label, const std::string& path, float min,
            float max, const char* format = "%.3f") {
  float x = static_cast<float>(state.value(path).value_or(0.0));
  if (ImGui::SliderFloat(label, &x, min, max, format)) {
    if (Status set = state.set(path, static_cast<double>(x)); !set) ui.message = set.error().message;
  }
}

void button(StudioState& state, StudioUiState& ui, const char* label, const char* name) {
  if (ImGui::Button(label)) {
    if (Status pressed = state.press(name); !pressed) ui.message = pressed.error().message;
  }
}

void switch_box(StudioState& state, StudioUiState& ui, const char* label, const char* name, bool on) {
  bool shown = on;
  if (ImGui::Checkbox(label, &shown) && shown != on) {
    if (Status toggled = state.toggle(name); !toggled) ui.message = toggled.error().message;
  }
}

// A panel's Randomize and Clear ("PANEL.randomize", "PANEL.clear").
void randomize_and_clear(StudioState& state, StudioUiState& ui, StudioPanel panel) {
  const std::string name(to_string(panel));
  button(state, ui, "Randomize", (name + ".randomize").c_str());
  ImGui::SameLine();
  button(state, ui, "Clear", (name + ".clear").c_str());
}

void filter_panel(StudioState& state, StudioUiState& ui) {
  ImGui::TextWrapped("A colour filter over the whole coat (seed 2.4).");
  slider(state, ui, "Lightness", "filter.lightness", -1.0f, 1.0f);
  slider(state, ui, "Saturation", "filter.saturation", -1.0f, 1.0f);
  randomize_and_clear(state, ui, StudioPanel::filter);
  ImGui::SameLine();
  switch_box(state, ui, "Rotate model", "rotate", state.view().rotate);
}

void texture_panel(StudioState& state, StudioUiState& ui) {
  ImGui::TextWrapped("One procedural texture and the filter it paints through (seed 3.4).");
  bool on = state.texture().enabled;
  if (ImGui::Checkbox("Apply", &on)) {
    if (Status set = state.set("texture.enabled", on ? 1.0 : 0.0); !set) ui.message = set.error().message;
  }
  // One value for every axis, as the recipe's "frequency": 3, or one an axis below.
  slider(state, ui, "Frequency", "texture.frequency", 0.0f, 12.0f);
  if (ImGui::TreeNode("Frequency per axis")) {
    slider(state, ui, "Frequency X", "texture.frequency.x", 0.0f, 12.0f);
    slider(state, ui, "Frequency Y", "texture.frequency.y", 0.0f, 12.0f);
    slider(state, ui, "Frequency Z", "texture.frequency.z", 0.0f, 12.0f);
    ImGui::TreePop();
  }
  slider(state, ui, "Displacement X", "texture.displacement.x", 0.0f, 200.0f, "%.2f");
  slider(state, ui, "Displacement Y", "texture.displacement.y", 0.0f, 200.0f, "%.2f");
  slider(state, ui, "Displacement Z", "texture.displacement.z", 0.0f, 200.0f, "%.2f");
  slider(state, ui, "Threshold", "texture.threshold", -1.0f, 1.0f);
  slider(state, ui, "Sharpness", "texture.sharpness", 0.0f, 50.0f);
  slider(state, ui, "Distortion", "texture.distortion", 0.0f, 2.0f);
  if (ImGui::TreeNode("Bounds (metres)")) {
    constexpr std::array<const char*, 3> axes = {"x", "y", "z"};
    for (const char* axis : axes) {
      const std::string lo = std::string("Min ") + axis;
      const std::string hi = std::string("Max ") + axis;
      slider(state, ui, lo.c_str(), std::string("texture.bounds_min.") + axis, -3.0f, 3.0f);
      slider(state, ui, hi.c_str(), std::string("texture.bounds_max.") + axis, -3.0f, 3.0f);
    }
    slider(state, ui, "Falloff", "texture.falloff", 0.0f, 1.0f);
    ImGui::TreePop();
  }
  slider(state, ui, "Modifier lightness", "texture.lightness", -1.0f, 1.0f);
  slider(state, ui, "Modifier saturation", "texture.saturation", -1.0f, 1.0f);
  randomize_and_clear(state, ui, StudioPanel::texture);
  ImGui::SameLine();
  switch_box(state, ui, "View texture", "view_texture", state.view().view_texture);
  ImGui::SameLine();
  switch_box(state, ui, "Rotate model", "rotate", state.view().rotate);
}

void shape_panel(StudioState& state, StudioUiState& ui) {
  ImGui::TextWrapped("The shape values the recipe's skeleton modifiers take (seed 5.2).");
  slider(state, ui, "Height", "shape.height", -0.5f, 0.5f);
  slider(state, ui, "Weight", "shape.weight", -0.5f, 0.5f);
  slider(state, ui, "Tail length", "shape.tail", -0.5f, 0.5f);
  switch_box(state, ui, "Show skeleton", "skeleton", state.view().skeleton);
  randomize_and_clear(state, ui, StudioPanel::shape);
}

void recipe_panel(StudioState& state, StudioUiState& ui) {
  const systems::Recipe& recipe = state.recipe();
  ImGui::Text("Recipe: %s (%zu subsystems)", recipe.name.c_str(), recipe.subsystems.size());
  ImGui::InputText("##recipe_file", ui.recipe_file, sizeof ui.recipe_file);
  ImGui::SameLine();
  if (ImGui::Button("Load")) {
    if (Status loaded = state.load_recipe(ui.recipe_file); !loaded) ui.message = loaded.error().message;
  }
  const RecipeControls& controls = state.recipe_controls();
  const std::string current = controls.subsystem ? recipe.subsystems[*controls.subsystem].name : "auto";
  const auto pick = [&](double subsystem) {
    if (Status set = state.set("recipe.subsystem", subsystem); !set) ui.message = set.error().message;
  };
  if (ImGui::BeginCombo("Subsystem", current.c_str())) {
    if (ImGui::Selectable("auto (by weight)", !controls.subsystem)) pick(-1.0);
    for (std::size_t i = 0; i < recipe.subsystems.size(); ++i) {
      if (ImGui::Selectable(recipe.subsystems[i].name.c_str(), controls.subsystem == i))
        pick(static_cast<double>(i));
    }
    ImGui::EndCombo();
  }
  std::uint64_t seed = controls.seed;
  const std::uint64_t step = 1;
  if (ImGui::InputScalar("Seed", ImGuiDataType_U64, &seed, &step, &step, "%llu",
                         ImGuiInputTextFlags_EnterReturnsTrue)) {
    if (Status set = state.set("recipe.seed", static_cast<double>(seed)); !set) ui.message = set.error().message;
  }
  ImGui::Text("Horse %llu (%s)", static_cast<unsigned long long>(controls.horse),
              state.roll().subsystem.c_str());
  ImGui::SameLine();
  button(state, ui, "Previous", "previous_horse");
  ImGui::SameLine();
  button(state, ui, "Next", "next_horse");
  switch_box(state, ui, "Recipe coat", "recipe_coat", controls.coat);

  ImGui::InputText("##save", ui.save_file, sizeof ui.save_file);
  ImGui::SameLine();
  ui.save_requested = ImGui::Button("Save recipe");
  ImGui::InputText("##export", ui.export_folder, sizeof ui.export_folder);
  ImGui::SameLine();
  ui.export_requested = ImGui::Button("Export GLB + PNG");

  ImGui::Separator();
  ImGui::TextUnformatted("Rolled values (Enter holds one fixed in the recipe):");
  // Narrow fields, the pointers beside them, scrolled sideways when they are long.
  ImGui::BeginChild("values", ImVec2(0, 0), true, ImGuiWindowFlags_HorizontalScrollbar);
  ImGui::PushItemWidth(90.0f);
  // Copied: an edit rolls the horse again, which replaces the list being walked.
  const std::vector<systems::RolledValue> values = state.roll().values;
  for (const systems::RolledValue& v : values) {
    double x = v.value;
    if (ImGui::InputDouble(v.path.c_str(), &x, 0.0, 0.0, "%.4g", ImGuiInputTextFlags_EnterReturnsTrue)) {
      if (Status set = state.set(v.path, x); !set) ui.message = set.error().message;
    }
  }
  ImGui::PopItemWidth();
  ImGui::EndChild();
}

void walk_controls(StudioState& state, StudioUiState& ui) {
  switch_box(state, ui, "Walk", "walk", state.view().walk);
  ImGui::SameLine();
  ImGui::SetNextItemWidth(120.0f);
  slider(state, ui, "Speed", "view.speed", 0.0f, 4.0f, "%.2f");
  slider(state, ui, "Frame", "view.frame", 0.0f, static_cast<float>(state.walk_frames() - 1), "%.0f");
}

void texture_view(const StudioTextures& textures, const StudioLayout& layout, int width) {
  ImGui::SetNextWindowPos(ImVec2(static_cast<float>(width) - layout.texture_width, 0.0f));
  ImGui::SetNextWindowSize(ImVec2(layout.texture_width, 2.0f * layout.texture_image + 90.0f));
  ImGui::Begin("Texture", nullptr,
               ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  const ImVec2 edge(layout.texture_image, layout.texture_image);
  ImGui::TextUnformatted("Coat (UV space)");
  if (textures.coat != 0)
    ImGui::Image(reinterpret_cast<ImTextureID>(static_cast<std::uintptr_t>(textures.coat)), edge);
  ImGui::TextUnformatted("Procedural mask");
  if (textures.mask != 0) {
    ImGui::Image(reinterpret_cast<ImTextureID>(static_cast<std::uintptr_t>(textures.mask)), edge);
  } else {
    ImGui::TextDisabled("(the procedural texture is off)");
  }
  ImGui::End();
}

}  // namespace

void build_studio_ui(StudioState& state, StudioUiState& ui, const StudioTextures& textures, int width,
                     int height) {
  const StudioLayout& layout = ui.layout;
  ImGui::SetNextWindowPos(ImVec2(0.0f, 0.0f));
  ImGui::SetNextWindowSize(ImVec2(layout.panel_width, static_cast<float>(height)));
  ImGui::Begin("herd studio", nullptr,
               ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  walk_controls(state, ui);
  ImGui::Separator();
  if (ImGui::BeginTabBar("panels")) {
    constexpr std::array<const char*, studio_panel_count> titles = {"Colour filter", "Procedural texture",
                                                                    "Shape", "Recipe"};
    const int wanted = static_cast<int>(state.panel());
    for (int p = 0; p < studio_panel_count; ++p) {
      // The state picks the tab when something else (a script, a button) showed another panel.
      const ImGuiTabItemFlags flags =
          p == wanted && ui.shown_panel != wanted ? ImGuiTabItemFlags_SetSelected : 0;
      if (!ImGui::BeginTabItem(titles[static_cast<std::size_t>(p)], nullptr, flags)) continue;
      if (ui.shown_panel == wanted && p != wanted) state.show(static_cast<StudioPanel>(p));
      ui.shown_panel = p;
      switch (static_cast<StudioPanel>(p)) {
        case StudioPanel::filter:
          filter_panel(state, ui);
          break;
        case StudioPanel::texture:
          texture_panel(state, ui);
          break;
        case StudioPanel::shape:
          shape_panel(state, ui);
          break;
        case StudioPanel::recipe:
          recipe_panel(state, ui);
          break;
      }
      ImGui::EndTabItem();
    }
    ImGui::EndTabBar();
  }
  if (!ui.message.empty()) {
    ImGui::Separator();
    ImGui::PushTextWrapPos(0.0f);
    ImGui::TextColored(ImVec4(1.0f, 0.55f, 0.4f, 1.0f), "%s", ui.message.c_str());
    ImGui::PopTextWrapPos();
  }
  ImGui::End();
  if (state.view().view_texture) texture_view(textures, layout, width);
}

ViewArea view_area(const StudioState& state, const StudioLayout& layout, int width) {
  const float right = static_cast<float>(width) - (state.view().view_texture ? layout.texture_width : 0.0f);
  return ViewArea{layout.panel_width, std::max(right, layout.panel_width + 1.0f)};
}

}  // namespace herd::scenes
