#pragma once
// The studio's panels in Dear ImGui: one tab per demo (Colour filter, Procedural texture, Shape)
// and the Recipe workbench, and View texture's flat coat and mask beside the 3D view. Every
// widget changes the horse through StudioState's set, press, toggle and show, the calls a
// script makes, so what a person does and what a script does cannot differ.

#include <cstdint>
#include <string>

#include "studio_scene.hpp"
#include "studio_state.hpp"

namespace herd::scenes {

/// Where the panels sit, for the 3D view to stay clear of them.
struct StudioLayout {
  float panel_width = 400.0f;    ///< the panels, on the left, the window's height
  float texture_width = 300.0f;  ///< View texture's column, on the right, when shown
  float texture_image = 280.0f;  ///< edge of the coat and of the mask in it
};

/// What the UI keeps between frames besides the state: the file fields, the last message.
struct StudioUiState {
  StudioLayout layout;
  std::string message;         ///< the last refusal or what a button wrote
  char recipe_file[256] = "";  ///< Load: the recipe to read
  char save_file[256] = "studio_recipe.json";
  char export_folder[256] = "studio_horse";
  int shown_panel = -1;           ///< the tab the bar shows (-1: none yet)
  bool save_requested = false;    ///< set by the Save button: the caller writes the recipe
  bool export_requested = false;  ///< set by the Export button: the caller writes the horse
};

/// The textures View texture shows (0: none).
struct StudioTextures {
  std::uint32_t coat = 0;
  std::uint32_t mask = 0;
};

/// Builds this frame's panels (between ImGui::NewFrame and ImGui::Render), changing `state`
/// through its calls; a refusal goes to `ui.message`.
void build_studio_ui(StudioState& state, StudioUiState& ui, const StudioTextures& textures, int width,
                     int height);

/// The window's width between the panels, where the horse is framed (pixels from the left).
[[nodiscard]] ViewArea view_area(const StudioState& state, const StudioLayout& layout, int width);

}  // namespace herd::scenes
