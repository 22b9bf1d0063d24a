#include "herd/systems/recipe.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <set>
#include <sstream>
#include <string_view>
#include <system_error>
#include <utility>

#include <nlohmann/json.hpp>

#include "herd/anim/coat_atlas.hpp"
#include "herd/anim/gait.hpp"
#include "herd/anim/model_queries.hpp"
#include "herd/render/image_io.hpp"
#include "herd/render/variation.hpp"

namespace herd::systems {

std::size_t coat_passes(const Subsystem& subsystem) {
  std::size_t passes = 0;
  for (const TextureModifierSpec& modifier : subsystem.texture_modifiers) {
    passes +=
        modifier.procedural.size() + modifier.image_masks.size() + static_cast<std::size_t>(modifier.repeat);
  }
  return passes;
}

namespace {

using nlohmann::json;

// Largest magnitude a number in a recipe may have: keeps every product of two of them finite.
constexpr double max_magnitude = 1e6;
constexpr int max_repeat = 8;

// Thrown inside the parser only; parse_recipe turns it into an Error.
struct ParseFailure {
  std::string message;
};

// A string from the input, cut short and with control characters escaped, for messages.
std::string quote_text(std::string_view text) {
  std::string out = "'";
  const std::size_t limit = 64;
  for (std::size_t i = 0; i < text.size() && i < limit; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c < 0x20 || c == 0x7f) {
      out += '?';
    } else {
      out += static_cast<char>(c);
    }
  }
  if (text.size() > limit) out += "...";
  return out + "'";
}

const char* type_name(const json& j) {
  switch (j.type()) {
    case json::value_t::null:
      return "null";
    case json::value_t::object:
      return "an object";
    case json::value_t::array:
      return "an array";
    case json::value_t::string:
      return "a string";
    case json::value_t::boolean:
      return "a boolean";
    case json::value_t::number_integer:
    case json::value_t::number_unsigned:
    case json::value_t::number_float:
      return "a number";
    default:
      return "a binary value";
  }
}

std::string join(std::initializer_list<std::string_view> names) {
  std::string out;
  for (const auto name : names) {
    if (!out.empty()) out += ", ";
    out += name;
  }
  return out;
}

// A key as a JSON pointer token (RFC 6901: '~' as "~0", '/' as "~1").
std::string pointer_token(std::string_view key) {
  std::string out;
  for (const char c : key) {
    if (c == '~') {
      out += "~0";
    } else if (c == '/') {
      out += "~1";
    } else {
      out += c;
    }
  }
  return out;
}

class Parser {
 public:
  Parser(std::string source, std::filesystem::path directory, Recipe& recipe)
      : source_(std::move(source)), directory_(std::move(directory)), recipe_(recipe) {}

  [[noreturn]] void fail(const std::string& path, const std::string& reason) const {
    throw ParseFailure{source_ + ": " + (path.empty() ? std::string("/") : path) + ": " + reason};
  }

  void expect_type(const json& j, const std::string& path, bool ok, const char* expected) const {
    if (!ok) fail(path, std::string("expected ") + expected + ", got " + type_name(j));
  }

  void check_keys(const json& j, const std::string& path,
                  std::initializer_list<std::string_view> allowed) const {
    expect_type(j, path, j.is_object(), "an object");
    for (const auto& item : j.items()) {
      if (std::find(allowed.begin(), allowed.end(), item.key()) == allowed.end()) {
        fail(path, "unknown key " + quote_text(item.key()) + " (expected one of " + join(allowed) + ")");
      }
    }
  }

  const json* member(const json& j, std::string_view key) const {
    const auto it = j.find(key);
    return it == j.end() ? nullptr : &*it;
  }

  const json& required(const json& j, const std::string& path, std::string_view key) const {
    const json* m = member(j, key);
    if (m == nullptr) fail(path, "missing key '" + std::string(key) + "'");
    return *m;
  }

  double number(const json& j, const std::string& path) const {
    expect_type(j, path, j.is_number(), "a number");
    const double x = j.get<double>();
    if (!std::isfinite(x) || std::abs(x) > max_magnitude) {
      fail(path, format_number(x) + " is outside [-1e6, 1e6]");
    }
    return x;
  }

  std::string string(const json& j, const std::string& path) const {
    expect_type(j, path, j.is_string(), "a string");
    return j.get<std::string>();
  }

  std::string name(const json& j, const std::string& path) const {
    std::string s = string(j, path);
    if (s.empty()) fail(path, "must not be empty");
    return s;
  }

  std::pair<double, double> number_pair(const json& j, const std::string& path) const {
    expect_type(j, path, j.is_array() && j.size() == 2, "an array of two numbers");
    return {number(j[0], path + "/0"), number(j[1], path + "/1")};
  }

  glm::dvec3 number_vec3(const json& j, const std::string& path) const {
    expect_type(j, path, j.is_array() && j.size() == 3, "an array of three numbers");
    return {number(j[0], path + "/0"), number(j[1], path + "/1"), number(j[2], path + "/2")};
  }

  void check_in_domain(double x, Range domain, const std::string& path, const std::string& what) const {
    if (Status inside = systems::check_in_domain(x, domain); !inside) fail(path, what + inside.error().message);
  }

  ParameterId add(std::string path, Rule rule, std::optional<Range> clamp, Range domain) {
    Parameter p;
    p.path = std::move(path);
    p.rule = std::move(rule);
    p.clamp = clamp;
    p.domain = domain;
    return recipe_.parameters.add(std::move(p));
  }

  ParameterId fixed(std::string path, double value, Range domain) {
    return add(std::move(path), Fixed{value}, std::nullopt, domain);
  }

  Uniform uniform(const json& j, const std::string& path, std::optional<Range> domain) const {
    const auto [lo, hi] = number_pair(j, path);
    if (lo > hi) fail(path, "min " + format_number(lo) + " > max " + format_number(hi));
    if (domain) {
      check_in_domain(lo, *domain, path, "min ");
      check_in_domain(hi, *domain, path, "max ");
    }
    return {lo, hi};
  }

  Normal normal(const json& j, const std::string& path, std::optional<Range> domain) const {
    const auto [mean, sd] = number_pair(j, path);
    if (sd < 0.0) fail(path, "sd " + format_number(sd) + " < 0");
    if (domain) check_in_domain(mean, *domain, path, "mean ");
    return {mean, sd};
  }

  // A numeric parameter: a number, or an object with exactly one of fixed / uniform / normal /
  // bind, and an optional clamp.
  ParameterId parameter(const json& j, const std::string& path, Range domain) {
    if (j.is_number()) {
      const double x = number(j, path);
      check_in_domain(x, domain, path, "");
      return fixed(path, x, domain);
    }
    expect_type(j, path, j.is_object(), "a number or a parameter object");
    return parameter_object(j, path, domain, {"fixed", "uniform", "normal", "bind"});
  }

  ParameterId parameter_object(const json& j, const std::string& path, Range domain,
                               std::initializer_list<std::string_view> kinds) {
    const json* bind = member(j, "bind");
    if (bind != nullptr) {
      check_keys(j, path, {"bind", "scale", "offset", "noise", "clamp"});
    } else {
      check_keys(j, path, {"fixed", "uniform", "normal", "bind", "clamp", "probability"});
    }
    for (const std::string_view k : {"fixed", "uniform", "normal", "bind", "probability"}) {
      if (member(j, k) != nullptr && std::find(kinds.begin(), kinds.end(), k) == kinds.end()) {
        fail(path, "'" + std::string(k) + "' is not allowed here (expected one of " + join(kinds) + ")");
      }
    }
    std::string kind;
    for (const auto k : kinds) {
      if (member(j, k) == nullptr) continue;
      if (!kind.empty()) fail(path, "more than one of " + join(kinds));
      kind = std::string(k);
    }
    if (kind.empty()) fail(path, "needs one of " + join(kinds));
    std::optional<Range> clamp;
    if (const json* c = member(j, "clamp")) {
      const auto [lo, hi] = number_pair(*c, path + "/clamp");
      if (lo > hi) fail(path + "/clamp", "min " + format_number(lo) + " > max " + format_number(hi));
      clamp = Range{lo, hi};
    }
    const std::string sub = path + "/" + kind;
    const json& v = *member(j, kind);
    Rule rule;
    if (kind == "fixed") {
      const double x = number(v, sub);
      check_in_domain(x, domain, sub, "");
      rule = Fixed{x};
    } else if (kind == "uniform") {
      rule = uniform(v, sub, domain);
    } else if (kind == "normal") {
      rule = normal(v, sub, domain);
    } else if (kind == "probability") {
      const double p = number(v, sub);
      check_in_domain(p, field_domains::flag, sub, "");
      rule = Bernoulli{p};
    } else {
      Bound b;
      b.source = string(v, sub);
      if (b.source.empty() || b.source.front() != '/') {
        fail(sub, "expected the JSON pointer of another parameter (such as '/shape/height'), got " +
                      quote_text(b.source));
      }
      if (const json* s = member(j, "scale")) b.scale = number(*s, path + "/scale");
      if (const json* o = member(j, "offset")) b.offset = number(*o, path + "/offset");
      if (const json* n = member(j, "noise")) {
        const std::string np = path + "/noise";
        check_keys(*n, np, {"uniform", "normal"});
        if (n->size() != 1) fail(np, "needs exactly one of uniform, normal");
        if (const json* u = member(*n, "uniform")) {
          b.noise = uniform(*u, np + "/uniform", std::nullopt);
        } else {
          b.noise = normal(*member(*n, "normal"), np + "/normal", std::nullopt);
        }
      }
      rule = std::move(b);
    }
    return add(path, std::move(rule), clamp, domain);
  }

  ParameterId optional_parameter(const json& j, const std::string& path, std::string_view key,
                                 double fallback, Range domain) {
    const std::string p = path + "/" + std::string(key);
    if (const json* m = member(j, key)) return parameter(*m, p, domain);
    return fixed(p, fallback, domain);
  }

  // A flag: true, false, {"probability": p} or a binding (enabled when the value is >= 0.5).
  ParameterId flag(const json& j, const std::string& path, std::string_view key) {
    const std::string p = path + "/" + std::string(key);
    const json* m = member(j, key);
    if (m == nullptr) return fixed(p, 1.0, field_domains::flag);
    if (m->is_boolean()) return fixed(p, m->get<bool>() ? 1.0 : 0.0, field_domains::flag);
    expect_type(*m, p, m->is_object(), "true, false or an object with 'probability' or 'bind'");
    return parameter_object(*m, p, field_domains::flag, {"probability", "bind"});
  }

  // A vector: one parameter for all three axes, or an array of three.
  Vec3Parameter vec3(const json& j, const std::string& path, std::string_view key, double fallback,
                     Range domain) {
    const std::string p = path + "/" + std::string(key);
    const json* m = member(j, key);
    Vec3Parameter v;
    if (m == nullptr || !m->is_array()) {
      const ParameterId id = m == nullptr ? fixed(p, fallback, domain) : parameter(*m, p, domain);
      v.axes = {id, id, id};
      return v;
    }
    expect_type(*m, p, m->size() == 3, "a parameter or an array of three");
    for (std::size_t a = 0; a < 3; ++a) v.axes[a] = parameter((*m)[a], p + "/" + std::to_string(a), domain);
    return v;
  }

  BoundParameter bound(const json& j, const std::string& path) {
    expect_type(j, path, j.is_array() && j.size() == 3, "an array of three (parameters or null)");
    BoundParameter b;
    for (std::size_t a = 0; a < 3; ++a) {
      if (!j[a].is_null()) b.axes[a] = parameter(j[a], path + "/" + std::to_string(a), field_domains::bound);
    }
    return b;
  }

  ProceduralSpec procedural(const json& j, const std::string& path) {
    check_keys(j, path, {"frequency", "displacement", "threshold", "sharpness", "distortion", "bounds"});
    ProceduralSpec s;
    const render::ProceduralTexture defaults;
    s.frequency = vec3(j, path, "frequency", defaults.frequency.x, field_domains::frequency);
    s.displacement = vec3(j, path, "displacement", defaults.displacement.x, field_domains::displacement);
    s.threshold = optional_parameter(j, path, "threshold", defaults.threshold, field_domains::threshold);
    s.sharpness = optional_parameter(j, path, "sharpness", defaults.sharpness, field_domains::sharpness);
    s.distortion = optional_parameter(j, path, "distortion", defaults.distortion, field_domains::distortion);
    const std::string bp = path + "/bounds";
    if (const json* b = member(j, "bounds")) {
      check_keys(*b, bp, {"min", "max", "falloff"});
      if (const json* lo = member(*b, "min")) s.bounds_min = bound(*lo, bp + "/min");
      if (const json* hi = member(*b, "max")) s.bounds_max = bound(*hi, bp + "/max");
      s.bounds_falloff = optional_parameter(*b, bp, "falloff", defaults.bounds_falloff, field_domains::falloff);
    } else {
      s.bounds_falloff = fixed(bp + "/falloff", defaults.bounds_falloff, field_domains::falloff);
    }
    return s;
  }

  TextureModifierSpec texture_modifier(const json& j, const std::string& path) {
    check_keys(
        j, path,
        {"name", "description", "enabled", "lightness", "saturation", "masks", "procedural", "repeat"});
    TextureModifierSpec m;
    m.path = path;
    m.name = name(required(j, path, "name"), path + "/name");
    if (const json* d = member(j, "description")) string(*d, path + "/description");
    m.enabled = flag(j, path, "enabled");
    m.lightness = optional_parameter(j, path, "lightness", 0.0, field_domains::lightness);
    m.saturation = optional_parameter(j, path, "saturation", 0.0, field_domains::saturation);
    if (const json* r = member(j, "repeat")) {
      const std::string rp = path + "/repeat";
      expect_type(*r, rp, r->is_number_integer(), "an integer");
      const auto n = r->get<std::int64_t>();
      if (n < 1 || n > max_repeat)
        fail(rp, std::to_string(n) + " is outside [1, " + std::to_string(max_repeat) + "]");
      m.repeat = static_cast<int>(n);
    }
    if (const json* masks = member(j, "masks")) {
      const std::string mp = path + "/masks";
      expect_type(*masks, mp, masks->is_array(), "an array of mask names");
      for (std::size_t i = 0; i < masks->size(); ++i) {
        m.image_masks.push_back(name((*masks)[i], mp + "/" + std::to_string(i)));
      }
    }
    if (const json* procs = member(j, "procedural")) {
      const std::string pp = path + "/procedural";
      expect_type(*procs, pp, procs->is_array(), "an array of procedural textures");
      for (std::size_t i = 0; i < procs->size(); ++i) {
        m.procedural.push_back(procedural((*procs)[i], pp + "/" + std::to_string(i)));
      }
    }
    return m;
  }

  BoneOperationSpec bone_operation(const json& j, const std::string& path) {
    check_keys(j, path, {"op", "bones", "base", "gain", "scale_children"});
    BoneOperationSpec o;
    o.path = path;
    const std::string op = string(required(j, path, "op"), path + "/op");
    if (op == "scale") {
      o.op = anim::BoneOp::scale;
    } else if (op == "translate") {
      o.op = anim::BoneOp::translate;
    } else if (op == "rotate") {
      o.op = anim::BoneOp::rotate;
    } else {
      fail(path + "/op",
           "unknown operation " + quote_text(op) + " (expected one of scale, translate, rotate)");
    }
    const std::string bp = path + "/bones";
    const json& bones = required(j, path, "bones");
    expect_type(bones, bp, bones.is_array() && !bones.empty(), "a non-empty array of bone names");
    for (std::size_t i = 0; i < bones.size(); ++i)
      o.bones.push_back(name(bones[i], bp + "/" + std::to_string(i)));
    o.base = glm::dvec3(o.op == anim::BoneOp::scale ? 1.0 : 0.0);
    if (const json* base = member(j, "base")) {
      o.base = number_vec3(*base, path + "/base");
    } else if (o.op == anim::BoneOp::translate) {
      fail(path, "missing key 'base' (a translation sets the bone's position)");
    }
    if (const json* gain = member(j, "gain")) o.gain = number_vec3(*gain, path + "/gain");
    if (const json* sc = member(j, "scale_children")) {
      const std::string sp = path + "/scale_children";
      expect_type(*sc, sp, sc->is_boolean(), "a boolean");
      if (o.op != anim::BoneOp::scale) fail(sp, "only a scale operation has scale_children");
      o.scale_children = sc->get<bool>();
    }
    return o;
  }

  SkeletonModifierSpec skeleton_modifier(const json& j, const std::string& path) {
    check_keys(j, path, {"name", "description", "input", "enabled", "operations"});
    SkeletonModifierSpec m;
    m.path = path;
    m.name = name(required(j, path, "name"), path + "/name");
    if (const json* d = member(j, "description")) string(*d, path + "/description");
    const std::string input = string(required(j, path, "input"), path + "/input");
    bool found = false;
    for (int v = 0; v < shape_value_count; ++v) {
      if (input == to_string(static_cast<ShapeValue>(v))) {
        m.input = static_cast<ShapeValue>(v);
        found = true;
      }
    }
    if (!found)
      fail(path + "/input",
           "unknown shape value " + quote_text(input) + " (expected one of height, weight, tail)");
    m.enabled = flag(j, path, "enabled");
    const std::string op_path = path + "/operations";
    const json& ops = required(j, path, "operations");
    expect_type(ops, op_path, ops.is_array(), "an array of bone operations");
    for (std::size_t i = 0; i < ops.size(); ++i) {
      m.operations.push_back(bone_operation(ops[i], op_path + "/" + std::to_string(i)));
    }
    return m;
  }

  std::vector<SkeletonModifierSpec> skeleton_modifiers(const json& j, const std::string& path) {
    const std::string p = path + "/skeleton_modifiers";
    std::vector<SkeletonModifierSpec> out;
    const json* m = member(j, "skeleton_modifiers");
    if (m == nullptr) return out;
    expect_type(*m, p, m->is_array(), "an array of skeleton modifiers");
    for (std::size_t i = 0; i < m->size(); ++i)
      out.push_back(skeleton_modifier((*m)[i], p + "/" + std::to_string(i)));
    return out;
  }

  Subsystem subsystem(const json& j, const std::string& path) {
    check_keys(j, path, {"name", "description", "weight", "texture_modifiers", "skeleton_modifiers"});
    Subsystem s;
    s.path = path;
    s.name = name(required(j, path, "name"), path + "/name");
    if (const json* d = member(j, "description")) s.description = string(*d, path + "/description");
    if (const json* w = member(j, "weight")) {
      s.weight = number(*w, path + "/weight");
      if (!(s.weight > 0.0)) fail(path + "/weight", format_number(s.weight) + " is not > 0");
    }
    if (const json* mods = member(j, "texture_modifiers")) {
      const std::string mp = path + "/texture_modifiers";
      expect_type(*mods, mp, mods->is_array(), "an array of texture modifiers");
      for (std::size_t i = 0; i < mods->size(); ++i) {
        s.texture_modifiers.push_back(texture_modifier((*mods)[i], mp + "/" + std::to_string(i)));
      }
      // Refused before any horse is rolled: a coat within every field's domain could still ask
      // for thousands of full-coat passes (50 modifiers of 50 masks repeated 8 times).
      if (const std::size_t passes = coat_passes(s); passes > max_coat_passes) {
        fail(mp, "a coat of this subsystem takes " + std::to_string(passes) +
                     " passes (one per mask, one per repeat " + "of each filter), more than " +
                     std::to_string(max_coat_passes));
      }
    }
    s.skeleton_modifiers = skeleton_modifiers(j, path);
    return s;
  }

  // "image_masks": {"name": "file.png", ...}, files relative to the recipe's folder.
  void image_masks(const json& j) {
    const std::string p = "/image_masks";
    expect_type(j, p, j.is_object(), "an object of mask names and image files");
    for (const auto& item : j.items()) {
      const std::string path = p + "/" + pointer_token(item.key());
      if (item.key().empty()) fail(path, "a mask name must not be empty");
      const std::filesystem::path file(name(item.value(), path));
      recipe_.image_masks.push_back({item.key(), file.is_absolute() ? file : directory_ / file, path});
    }
  }

  void recipe(const json& j) {
    check_keys(j, "",
               {"version", "name", "description", "clip", "speed", "forward", "shape", "skeleton_modifiers",
                "image_masks", "subsystems"});
    if (const json* v = member(j, "version")) {
      expect_type(*v, "/version", v->is_number_integer() || v->is_number_unsigned(), "an integer");
      if (*v != recipe_version) {
        fail("/version", "version " + v->dump() + " is not supported (this build reads version " +
                             std::to_string(recipe_version) + ")");
      }
    }
    if (const json* n = member(j, "name")) recipe_.name = string(*n, "/name");
    if (const json* d = member(j, "description")) recipe_.description = string(*d, "/description");
    if (const json* c = member(j, "clip")) {
      recipe_.clip = string(*c, "/clip");
      if (recipe_.clip.empty()) fail("/clip", "a clip name must not be empty");
    }
    if (const json* v = member(j, "speed")) {
      const double speed = number(*v, "/speed");
      if (!(speed > 0.0) || !(speed <= 1000.0))
        fail("/speed", "expected metres a second above 0 and at most 1000");
      recipe_.speed = static_cast<float>(speed);
    }
    if (const json* f = member(j, "forward")) {
      const std::string axis = string(*f, "/forward");
      recipe_.forward = anim::parse_forward(axis);
      if (!recipe_.forward)
        fail("/forward", "expected \"+x\", \"-x\", \"+z\" or \"-z\", got " + quote_text(axis));
    }
    const json empty = json::object();
    const json* shape = member(j, "shape");
    if (shape != nullptr) check_keys(*shape, "/shape", {"height", "weight", "tail"});
    for (int v = 0; v < shape_value_count; ++v) {
      recipe_.shape[static_cast<std::size_t>(v)] =
          optional_parameter(shape != nullptr ? *shape : empty, "/shape",
                             to_string(static_cast<ShapeValue>(v)), 0.0, field_domains::shape);
    }
    recipe_.skeleton_modifiers = skeleton_modifiers(j, "");
    if (const json* masks = member(j, "image_masks")) image_masks(*masks);
    const json& subs = required(j, "", "subsystems");
    expect_type(subs, "/subsystems", subs.is_array(), "an array of subsystems");
    if (subs.empty()) fail("/subsystems", "needs at least one subsystem");
    std::set<std::string, std::less<>> names;
    for (std::size_t i = 0; i < subs.size(); ++i) {
      const std::string p = "/subsystems/" + std::to_string(i);
      Subsystem s = subsystem(subs[i], p);
      if (!names.insert(s.name).second) fail(p + "/name", "duplicate subsystem name " + quote_text(s.name));
      recipe_.subsystems.push_back(std::move(s));
    }
  }

 private:
  std::string source_;
  std::filesystem::path directory_;
  Recipe& recipe_;
};

// nlohmann's parse_error::byte is the 1-based index of the last byte read.
std::string line_column(std::string_view text, std::size_t byte) {
  const std::size_t end = std::min(byte == 0 ? 0 : byte - 1, text.size());
  std::size_t line = 1;
  std::size_t line_start = 0;
  for (std::size_t i = 0; i < end; ++i) {
    if (text[i] == '\n') {
      ++line;
      line_start = i + 1;
    }
  }
  return std::to_string(line) + ":" + std::to_string(end - line_start + 1);
}

// The reason part of nlohmann's message, without its "[json.exception...] parse error at ...: " head.
std::string parse_reason(const std::string& what) {
  const std::size_t head = what.find("parse error");
  if (head == std::string::npos) return what;
  const std::size_t colon = what.find(": ", head);
  if (colon == std::string::npos) return what.substr(head);
  return what.substr(colon + 2);
}

// Edit distance between two names, letters compared without case.
std::size_t distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                        std::tolower(static_cast<unsigned char>(b[j - 1]));
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (same ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::string lower(std::string_view text) {
  std::string out(text);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

// The (up to) three joint names nearest to `name`, for a message: "; nearest: a, b, c". Names
// that contain it (or that it contains) come first, "tail" finding every tail bone; then by
// edit distance.
std::string nearest_names(std::string_view name, std::span<const std::string> names) {
  const std::string wanted = lower(name);
  std::vector<std::pair<std::size_t, std::string_view>> ranked;
  for (const std::string& candidate : names) {
    const std::string have = lower(candidate);
    const bool related = have.find(wanted) != std::string::npos || wanted.find(have) != std::string::npos;
    ranked.emplace_back((related ? 0 : 1000) + distance(name, candidate), candidate);
  }
  std::stable_sort(ranked.begin(), ranked.end(),
                   [](const auto& x, const auto& y) { return x.first < y.first; });
  std::string out;
  for (std::size_t i = 0; i < ranked.size() && i < 3; ++i)
    out += (i == 0 ? "" : ", ") + std::string(ranked[i].second);
  return out.empty() ? std::string() : "; nearest: " + out;
}

Status check_names(const Recipe& recipe, const std::vector<SkeletonModifierSpec>& modifiers,
                   std::span<const std::string> joint_names, const std::string& skeleton) {
  for (const SkeletonModifierSpec& m : modifiers) {
    for (const BoneOperationSpec& op : m.operations) {
      for (std::size_t i = 0; i < op.bones.size(); ++i) {
        if (std::find(joint_names.begin(), joint_names.end(), op.bones[i]) == joint_names.end()) {
          return Error{recipe.source + ": " + op.path + "/bones/" + std::to_string(i) + ": unknown bone " +
                       quote_text(op.bones[i]) + " (not in " + skeleton +
                       nearest_names(op.bones[i], joint_names) + ")"};
        }
      }
    }
  }
  return Ok{};
}

Status validate_with(const Recipe& recipe, std::span<const std::string> joint_names,
                     std::span<const std::string> mask_names, const std::string& skeleton) {
  if (Status s = check_names(recipe, recipe.skeleton_modifiers, joint_names, skeleton); !s) return s;
  // The recipe's own mask files count as the model's: add_image_masks adds them before preparing.
  std::vector<std::string> masks(mask_names.begin(), mask_names.end());
  for (const ImageMaskFile& file : recipe.image_masks) {
    if (std::find(masks.begin(), masks.end(), file.name) == masks.end()) masks.push_back(file.name);
  }
  std::string known;
  for (const std::string& m : masks) known += (known.empty() ? "" : ", ") + m;
  for (const Subsystem& sub : recipe.subsystems) {
    if (Status s = check_names(recipe, sub.skeleton_modifiers, joint_names, skeleton); !s) return s;
    for (const TextureModifierSpec& tm : sub.texture_modifiers) {
      for (std::size_t i = 0; i < tm.image_masks.size(); ++i) {
        if (std::find(masks.begin(), masks.end(), tm.image_masks[i]) == masks.end()) {
          return Error{recipe.source + ": " + tm.path + "/masks/" + std::to_string(i) + ": unknown mask " +
                       quote_text(tm.image_masks[i]) + " (the model has " + (known.empty() ? "none" : known) +
                       ")"};
        }
      }
    }
  }
  return Ok{};
}

}  // namespace

std::string_view to_string(ShapeValue value) {
  switch (value) {
    case ShapeValue::height:
      return "height";
    case ShapeValue::weight:
      return "weight";
    case ShapeValue::tail:
      return "tail";
  }
  return "unknown";
}

Result<Recipe> parse_recipe(std::string_view text, std::string_view source_name,
                            const std::filesystem::path& directory) {
  const std::string source(source_name.empty() ? "recipe" : source_name);
  json document;
  try {
    document = json::parse(text.begin(), text.end());
  } catch (const json::parse_error& e) {
    return Error{source + ":" + line_column(text, e.byte) + ": parse error: " + parse_reason(e.what())};
  } catch (const json::exception& e) {
    return Error{source + ": parse error: " + std::string(e.what())};
  }
  Recipe recipe;
  recipe.source = source;
  try {
    Parser(source, directory, recipe).recipe(document);
  } catch (const ParseFailure& failure) {
    return Error{failure.message};
  } catch (const json::exception& e) {
    // Only a bug in the checks above can get here; still a message, not a crash.
    return Error{source + ": " + std::string(e.what())};
  }
  if (Status s = recipe.parameters.resolve(source); !s) return s.error();
  return recipe;
}

Result<Recipe> load_recipe(const std::filesystem::path& path) {
  Result<std::string> text = read_recipe_file(path);
  if (!text) return text.error();
  return parse_recipe(*text, path.string(), path.parent_path());
}

Result<std::string> read_recipe_file(const std::filesystem::path& path) {
  const std::string name = path.string();
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) return Error{name + ": cannot read recipe: no such file"};
  if (!std::filesystem::is_regular_file(status))
    return Error{name + ": cannot read recipe: not a regular file"};
  const auto size = std::filesystem::file_size(path, ec);
  constexpr std::uintmax_t max_size = 16u << 20;
  if (ec) return Error{name + ": cannot read recipe (" + ec.message() + ")"};
  if (size > max_size) return Error{name + ": recipe is larger than 16 MiB"};
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{name + ": cannot open recipe"};
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) return Error{name + ": read error"};
  return text;
}

Status add_image_masks(const Recipe& recipe, anim::Model& model, int coat_width, int coat_height) {
  std::vector<anim::Image> loaded;
  for (const ImageMaskFile& mask : recipe.image_masks) {
    const std::string where = recipe.source + ": " + mask.path + ": ";
    Result<anim::Image> image = render::load_image(mask.file);
    if (!image) return Error{where + image.error().message};
    const std::string file = mask.file.string();
    if (image->channels != 1) {
      return Error{where + file + ": " + std::to_string(image->channels) +
                   " channels (a mask is one channel: save it as greyscale)"};
    }
    if (coat_width > 0 && (image->width != coat_width || image->height != coat_height)) {
      return Error{where + file + ": " + std::to_string(image->width) + "x" + std::to_string(image->height) +
                   ", the base coat is " + std::to_string(coat_width) + "x" + std::to_string(coat_height) +
                   " (a mask has the base coat's size)"};
    }
    image->name = mask.name;
    loaded.push_back(std::move(image).value());
  }
  for (anim::Image& image : loaded) {
    // The file wins over a mask of the same name in the model: a GLB herd vary wrote carries the
    // recipe's masks, and varying it again with the same recipe must still work.
    const auto same = std::find_if(model.masks.begin(), model.masks.end(),
                                   [&](const anim::Image& m) { return m.name == image.name; });
    if (same != model.masks.end()) {
      *same = std::move(image);
    } else {
      model.masks.push_back(std::move(image));
    }
  }
  return Ok{};
}

Status prepare_model_for_recipe(const Recipe& recipe, anim::Model& model, int flat_size,
                                std::vector<std::string>* warnings) {
  anim::Model ready = model;
  int width = 0, height = 0;  // a flat coat has no texels a mask must line up with
  if (Result<std::size_t> coat = anim::base_coat_index(model)) {
    width = model.images[*coat].width;
    height = model.images[*coat].height;
  }
  if (Status added = add_image_masks(recipe, ready, width, height); !added) return added;
  if (Status baked = anim::bake_flat_coat(ready, flat_size); !baked) return baked;
  Result<anim::CoatAtlas> packed = anim::pack_coat_atlas(ready, anim::max_atlas_size, warnings);
  if (!packed) return Error{"model: " + packed.error().message};
  model = std::move(ready);
  return Ok{};
}

Result<anim::WalkLock> lock_walk_for_recipe(const Recipe& recipe, anim::Model& model, std::size_t clip,
                                            bool lock) {
  std::optional<float> speed = recipe.speed;
  if (speed) *speed /= anim::metres_per_unit(anim::model_bounds(model));
  return anim::lock_walk(model, clip, {.forward = recipe.forward}, speed, !lock);
}

Status validate_recipe(const Recipe& recipe, std::span<const std::string> joint_names,
                       std::span<const std::string> mask_names) {
  return validate_with(recipe, joint_names, mask_names, "the skeleton");
}

Status validate_recipe(const Recipe& recipe, const anim::Skeleton& skeleton,
                       std::span<const std::string> mask_names) {
  return validate_with(recipe, skeleton.joint_names(), mask_names, "skeleton '" + skeleton.name() + "'");
}

Result<Recipe> builtin_recipe() { return parse_recipe(builtin_recipe_json(), builtin_recipe_name); }

}  // namespace herd::systems
