#pragma once
// Variation recipes (issue 5 §3; seed 8.2.1): coat subsystems chosen per horse by weight, each an
// ordered list of texture modifiers (colour filter, enabled flag, procedural and image masks)
// plus skeleton modifiers mapping the horse's shape values (height, weight, tail) to bone
// operations. Every number in them is a randomised Parameter. Written as JSON; the format is
// documented in systems/recipes/README.md.

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include "herd/anim/foot_lock.hpp"
#include "herd/anim/model.hpp"
#include "herd/anim/result.hpp"
#include "herd/anim/skeleton.hpp"
#include "herd/anim/skeleton_modifier.hpp"
#include "herd/systems/parameter.hpp"

namespace herd::systems {

/// The recipe format version this code reads.
inline constexpr int recipe_version = 1;

/// The domains of a recipe's fields: every rolled value is clamped into its field's, and a fixed
/// value or distribution limit outside it is an Error (check_in_domain's words). Tools that set
/// the same fields by hand (herd studio) check them against the same domains.
namespace field_domains {
inline constexpr Range lightness{-1.0, 1.0};
inline constexpr Range saturation{-1.0, 1.0};
inline constexpr Range flag{0.0, 1.0};
inline constexpr Range frequency{0.0, 1000.0};
inline constexpr Range displacement{-1e4, 1e4};
inline constexpr Range threshold{-1.0, 1.0};
inline constexpr Range sharpness{0.0, 1000.0};
inline constexpr Range distortion{0.0, 100.0};
inline constexpr Range bound{-1000.0, 1000.0};  ///< a procedural texture's bounds, metres
inline constexpr Range falloff{0.0, 100.0};
inline constexpr Range shape{-0.5, 0.5};  ///< height, weight and tail
}  // namespace field_domains

/// The horse's shape values: relative changes, 0 = as modelled, 0.1 = +10 %.
enum class ShapeValue : std::uint8_t { height, weight, tail };
/// Number of ShapeValue values.
inline constexpr int shape_value_count = 3;
/// "height", "weight", "tail".
[[nodiscard]] std::string_view to_string(ShapeValue value);

/// A vector parameter: one parameter per axis (the same id three times when isotropic).
struct Vec3Parameter {
  std::array<ParameterId, 3> axes{};
};

/// One bound of a box: per axis a parameter, or none (unbounded on that side).
struct BoundParameter {
  std::array<std::optional<ParameterId>, 3> axes;
};

/// A procedural texture's parameters (render::ProceduralTexture).
struct ProceduralSpec {
  Vec3Parameter frequency;
  Vec3Parameter displacement;
  ParameterId threshold = 0;
  ParameterId sharpness = 0;
  ParameterId distortion = 0;
  BoundParameter bounds_min;
  BoundParameter bounds_max;
  ParameterId bounds_falloff = 0;
};

/// A texture modifier's parameters (render::TextureModifier).
struct TextureModifierSpec {
  std::string name;
  ParameterId enabled = 0;  ///< a flag
  ParameterId lightness = 0;
  ParameterId saturation = 0;
  std::vector<ProceduralSpec> procedural;
  std::vector<std::string> image_masks;
  /// Times the filter is applied in a row through the same mask (1..8): one pass lifts a value
  /// x by at most 1.4·x + 0.05, so white over a dark coat takes two or three.
  int repeat = 1;
  std::string path;  ///< JSON pointer, for messages
};

/// One bone operation driven by a shape value v: value = base + v · gain (per axis). Scale
/// factors are clamped to [0.01, 100]; rotations are in degrees (Rx · Ry · Rz).
struct BoneOperationSpec {
  anim::BoneOp op = anim::BoneOp::scale;
  std::vector<std::string> bones;
  glm::dvec3 base{1.0};
  glm::dvec3 gain{0.0};
  bool scale_children = true;
  std::string path;  ///< JSON pointer, for messages
};

/// A skeleton modifier: operations driven by one shape value.
struct SkeletonModifierSpec {
  std::string name;
  ShapeValue input = ShapeValue::height;
  ParameterId enabled = 0;  ///< a flag
  std::vector<BoneOperationSpec> operations;
  std::string path;  ///< JSON pointer, for messages
};

/// One coat subsystem (bay, white, grey, dun in the parade).
struct Subsystem {
  std::string name;
  std::string description;
  double weight = 1.0;  ///< relative probability of being chosen, > 0
  std::vector<TextureModifierSpec> texture_modifiers;
  /// Applied after the recipe's shared skeleton modifiers.
  std::vector<SkeletonModifierSpec> skeleton_modifiers;
  std::string path;  ///< JSON pointer, for messages
};

/// Most passes over the coat one subsystem's texture modifiers may take together (coat_passes):
/// a bound on the work and the render targets of one coat, checked when the recipe is parsed.
/// The parade recipe's largest subsystem (bay) takes 39.
inline constexpr std::size_t max_coat_passes = 256;

/// The passes over the coat `subsystem`'s texture modifiers take: one per mask (procedural or
/// image) and one per repeat of each filter, whether or not a modifier is enabled on a roll.
[[nodiscard]] std::size_t coat_passes(const Subsystem& subsystem);

/// An image mask the recipe names by file (`"image_masks": {"belly": "fox_belly.png"}`).
struct ImageMaskFile {
  std::string name;            ///< the mask's name, as texture modifiers' `masks` use it
  std::filesystem::path file;  ///< resolved against the recipe's folder
  std::string path;            ///< JSON pointer, for messages
};

/// A parsed recipe. Build it with parse_recipe / load_recipe: the parameter ids inside refer to
/// its `parameters`, which are resolved.
struct Recipe {
  std::string source;  ///< file name used in messages ("parade.json")
  std::string name;
  std::string description;
  std::array<ParameterId, shape_value_count> shape{};    ///< by ShapeValue
  std::vector<SkeletonModifierSpec> skeleton_modifiers;  ///< shared by every subsystem
  std::vector<Subsystem> subsystems;                     ///< at least one
  std::vector<ImageMaskFile> image_masks;                ///< added to the model's masks
  std::string clip;                  ///< the clip to walk ("clip"), empty: anim::walk_clip's choice
  std::optional<float> speed;        ///< m/s an in-place clip walks at ("speed"), else found from its feet
  std::optional<glm::vec3> forward;  ///< the model's forward axis ("forward": "+z"), else found
  ParameterSet parameters;
};

/// Parses and checks a recipe (syntax, keys, types, ranges, bindings). Errors name
/// `source_name`, the JSON pointer of the field and the reason ("parade.json:
/// /subsystems/2/texture_modifiers/0/lightness/uniform: min 0.5 > max 0.2"); syntax errors give
/// the line and column instead ("parade.json:12:7: parse error: ..."). Relative image mask
/// files are resolved against `directory`.
[[nodiscard]] Result<Recipe> parse_recipe(std::string_view json, std::string_view source_name,
                                          const std::filesystem::path& directory = {});

/// Reads the file at `path` and parses it (image mask files relative to its folder); messages
/// name the file as `path` spells it.
[[nodiscard]] Result<Recipe> load_recipe(const std::filesystem::path& path);

/// The text of the recipe file at `path`, read as load_recipe reads it (a regular file of at most
/// 16 MiB), for a tool that keeps the JSON as well as the recipe (herd studio edits it).
[[nodiscard]] Result<std::string> read_recipe_file(const std::filesystem::path& path);

/// Reads the recipe's image mask files and appends them to `model.masks`. Each must be one
/// channel (a greyscale image) of `coat_width` × `coat_height` texels, the base coat's size
/// (0 × 0: any size, for a coat with no texels to line up with); it replaces a model mask of the
/// same name. An Error naming the recipe, the mask's JSON pointer and the reason; `model` is
/// left unchanged then.
[[nodiscard]] Status add_image_masks(const Recipe& recipe, anim::Model& model, int coat_width,
                                     int coat_height);

/// Readies a loaded model for a recipe's coats, as every scene does before preparing it: the
/// recipe's mask files added (add_image_masks, of the base coat's size, any size for a flat coat),
/// for a model with no base-colour texture its flat coat of `flat_size`² baked in
/// (anim::bake_flat_coat), and for one with several textures, all packed into one coat
/// (anim::pack_coat_atlas; what it cannot pack goes to `warnings`). An Error from any ("model:
/// ..." for the model's own faults); `model` is unchanged then.
[[nodiscard]] Status prepare_model_for_recipe(const Recipe& recipe, anim::Model& model, int flat_size,
                                              std::vector<std::string>* warnings = nullptr);

/// anim::lock_walk on `model.clips[clip]` with the recipe's "forward" and its "speed" (m/s, in
/// the model's own units for the lock); with `lock` false the sliding is only measured.
[[nodiscard]] Result<anim::WalkLock> lock_walk_for_recipe(const Recipe& recipe, anim::Model& model,
                                                          std::size_t clip, bool lock = true);

/// Checks the names a recipe uses against a model: every bone among `joint_names`, every image
/// mask among `mask_names` or the recipe's own `image_masks`.
[[nodiscard]] Status validate_recipe(const Recipe& recipe, std::span<const std::string> joint_names,
                                     std::span<const std::string> mask_names);

/// Same, against a skeleton's joints (the skeleton's name appears in messages).
[[nodiscard]] Status validate_recipe(const Recipe& recipe, const anim::Skeleton& skeleton,
                                     std::span<const std::string> mask_names);

/// The built-in parade recipe's JSON text (systems/recipes/parade.json, embedded at build time).
[[nodiscard]] std::string_view builtin_recipe_json();

/// Name under which the built-in recipe appears in messages.
inline constexpr std::string_view builtin_recipe_name = "parade.json";

/// The built-in parade recipe, parsed.
[[nodiscard]] Result<Recipe> builtin_recipe();

}  // namespace herd::systems
