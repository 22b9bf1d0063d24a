#pragma once
// What a clip does with a skinned model, found from the skeleton's structure and the clip alone
// (no joint name assumed): the skin's root, the limbs' end joints (feet), and per clip the root
// motion or its absence, the forward axis, each foot's contact phases and duty factor, the speed
// and stride, and the ground height. One answer per question about the model: every scene and
// `herd info` read these functions.
//
// Feet: the leaf joints that reach lowest over the clip (within a quarter of the model's height
// of the lowest leaf), each with its limb, the chain up to the joint where it branches off the
// body (shoulder, hip). A foot is in contact while it is low (within a fifth of its own vertical
// range of its lowest point) and slow (its ground speed under half the body's speed). The body's
// ground speed is the root's (root motion) or, for a clip that walks in place, the speed at which
// the contact feet stand still on the ground: the mean backward speed of the feet in contact.

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include "herd/anim/clip.hpp"
#include "herd/anim/model.hpp"
#include "herd/anim/result.hpp"
#include "herd/anim/skeleton.hpp"

namespace herd::anim {

/// An axis-aligned box in model units.
struct Bounds {
  glm::vec3 min{0.0f};
  glm::vec3 max{0.0f};
};

/// The bind-pose box of the model's meshes; of its joints' bind positions when it has no vertex.
[[nodiscard]] Bounds model_bounds(const Model& model);

/// The bind-pose box of the skeleton's joints.
[[nodiscard]] Bounds skeleton_bounds(const Skeleton& skeleton);

/// Metres per model unit: 0.01 for a model whose box spans more than `centimetre_span` units
/// (exports in centimetres), else 1.
[[nodiscard]] float metres_per_unit(const Bounds& bounds);

/// Above this many units across, a model is taken to be in centimetres.
inline constexpr float centimetre_span = 20.0f;

/// Scales the model by `factor` (e.g. metres_per_unit(model_bounds(model)), to metres): its
/// mesh positions, joint translations, inverse binds' translations and clips' translation keys.
void scale_model(Model& model, float factor);

/// The skin's root joint: the parentless joint with the most descendants (the first of equals).
[[nodiscard]] int root_joint(const Skeleton& skeleton);

/// A parsed forward axis: "+x", "-x", "+z" or "-z" (any case); nullopt for anything else.
[[nodiscard]] std::optional<glm::vec3> parse_forward(std::string_view text);

/// The name of an axis parse_forward() accepts ("+z"), the nearest one to `axis`.
[[nodiscard]] std::string forward_name(glm::vec3 axis);

/// One contact phase of a foot: phases of the cycle in [0, 1); end < start when it wraps.
struct Contact {
  float start = 0.0f;
  float end = 0.0f;
};

/// The poses of a contact on a grid of `count` poses a cycle (pose i at phase i / count): from
/// `first` (0 <= first < count) up to but not including `end` (past count where it wraps round);
/// end <= first when no pose falls within it.
struct ContactSamples {
  int first = 0;
  int end = 0;
};

/// `contact`'s poses on a grid of `count` (> 0).
[[nodiscard]] ContactSamples contact_samples(const Contact& contact, int count);

/// A limb's end joint and what the clip does with it.
struct Foot {
  int joint = -1;                 ///< the end joint
  int limb_top = -1;              ///< the limb's first joint: the child of the joint it branches from
  bool front = false;             ///< in the front half of the feet along the forward axis (4+ feet)
  float lowest = 0.0f;            ///< lowest height of the joint over the clip (model units)
  float duty_factor = 0.0f;       ///< fraction of the cycle in contact
  /// How far from the joint the foot may pivot and still count as planted (a hoof turns about
  /// its toe at breakover, a paw rolls on its pad): a tenth of the limb's length at rest, at
  /// least twice the joint's lowest height above the ground.
  float pivot_reach = 0.0f;
  std::vector<Contact> contacts;  ///< in cycle order
};

/// One cycle of a clip on its skeleton, in model units and model axes (+Y up).
struct Gait {
  bool root_motion = false;             ///< the clip moves the body forward (else it walks in place)
  bool moves = false;                   ///< the feet travel: false for a clip that stands (speed 0)
  glm::vec3 forward{0.0f, 0.0f, 1.0f};  ///< ±X or ±Z: the direction of travel
  bool forward_given = false;           ///< forward came from the options, not from the clip
  float speed = 0.0f;             ///< units/s along forward: the root's, or the contact feet's ground speed
  float stride = 0.0f;            ///< units travelled while each foot steps once
  int strides_per_cycle = 1;      ///< steps of each foot in one cycle (the most common count)
  float ground = 0.0f;            ///< lowest height of the feet over the clip
  glm::vec3 root_velocity{0.0f};  ///< the body's mean velocity over the cycle (zero in place)
  int root = 0;                   ///< root_joint(skeleton)
  bool root_translates = false;   ///< the clip has a translation track on the root
  std::vector<Foot> feet;         ///< in joint order
};

/// What the caller knows better than the clip.
struct GaitOptions {
  std::optional<glm::vec3> forward;  ///< the forward axis (parse_forward()), else found
  int samples = 0;                   ///< poses sampled over the cycle; 0: 120 a second, 64 to 2048
};

/// Analyses one cycle of `clip` played on `skeleton`'s rest pose. Error when the clip was built
/// for another skeleton or no limb is found (a skeleton without branches).
[[nodiscard]] Result<Gait> analyse_gait(const Skeleton& skeleton, const Clip& clip,
                                        const GaitOptions& options = {});

/// As above, with the ground refined from the mesh: the lowest point over the clip of the vertices
/// the feet's limbs carry most (linear-blend skinned), where the model has such vertices.
[[nodiscard]] Result<Gait> analyse_gait(const Model& model, const Skeleton& skeleton, const Clip& clip,
                                        const GaitOptions& options = {});

/// Foot::pivot_reach per limb length.
inline constexpr float pivot_per_limb = 0.1f;

/// The point of a foot that moves least over `frames` (the foot joint's model matrices over one
/// contact), in the joint's frame and at most `reach` (Foot::pivot_reach) from it: the least-squares fixed point of
/// the frames, which for a hoof turning about its toe is the toe. The joint itself (the origin)
/// when the foot only translates or `reach` is zero.
[[nodiscard]] glm::vec3 contact_pivot(std::span<const glm::mat4> frames, float reach);

/// How far a foot slides over one contact: the largest horizontal (x, z) distance its
/// contact_pivot(frames, reach) moves from where it is in the first frame.
[[nodiscard]] float contact_travel(std::span<const glm::mat4> frames, float reach);

}  // namespace herd::anim
