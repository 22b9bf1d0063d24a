// glTF 2.0 import. tinygltf parses the JSON and resolves buffers; every accessor, buffer view and
// index is bounds-checked here before a byte is read, so a malformed file gives an Error, never a
// crash. Images are decoded through OpenImageIO from tinygltf's image-loader callback.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <span>
#include <sstream>
#include <string_view>

#include <tiny_gltf.h>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "gltf_common.hpp"
#include "herd/anim/file_bytes.hpp"
#include "herd/anim/gltf.hpp"
#include "herd/anim/image_io.hpp"
#include "herd/anim/limits.hpp"

namespace herd::anim {
namespace {

namespace fs = std::filesystem;
using gltf_internal::decompose;
using gltf_internal::trs_matrix;

constexpr std::uint32_t glb_magic = 0x46546C67;  // "glTF"
constexpr std::uint32_t chunk_json = 0x4E4F534A;
constexpr std::uint32_t chunk_bin = 0x004E4942;
static_assert(limits::max_file_bytes < (std::uintmax_t{1} << 31), "tinygltf takes a length as unsigned int");

// Extensions whose absence changes nothing we read; any other required extension is refused.
constexpr std::array<std::string_view, 4> harmless_required = {
    "KHR_materials_unlit", "KHR_materials_emissive_strength", "KHR_materials_ior", "KHR_materials_specular"};

std::string first_line(const std::string& text) {
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '.'))
      line.pop_back();
    if (!line.empty()) return line;
  }
  return "unknown error";
}

// A name or URI from the file, made safe for a one-line message: control bytes become '?'.
std::string printable(const std::string& text) {
  std::string out = text.substr(0, 200);
  for (char& c : out) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  }
  return text.size() > out.size() ? out + "..." : out;
}

std::string quoted_name(const std::string& name) {
  return name.empty() ? std::string() : " (\"" + printable(name) + "\")";
}

std::string seconds_text(double seconds) {
  std::ostringstream out;
  out << std::setprecision(10) << seconds << " s";
  return out.str();
}

std::string mib_text(std::uintmax_t bytes) {
  return std::to_string((bytes + limits::mib - 1) / limits::mib) + " MiB";
}

// The member `key` of an object, or null: tinygltf's own Get asserts the value is an object,
// and `extras` is null in files that have none.
const tinygltf::Value& member(const tinygltf::Value& object, const char* key) {
  static const tinygltf::Value none;
  return object.IsObject() && object.Has(key) ? object.Get(key) : none;
}

// Checks the JSON text before tinygltf parses it: tinygltf turns `extras` into Values by
// recursion, so a deep enough nesting overflows the stack, and every value costs it a few
// hundred bytes, however short its text. Counts array elements and object members outside
// strings (an upper bound on the values); returns the reason it is refused, or nothing.
std::optional<std::string> check_json(std::span<const unsigned char> text) {
  int depth = 0;
  std::size_t values = 1;
  bool in_string = false;
  bool escaped = false;
  for (std::size_t at = 0; at < text.size(); ++at) {
    const unsigned char c = text[at];
    if (in_string) {
      if (escaped) {
        escaped = false;
      } else if (c == '\\') {
        escaped = true;
      } else if (c == '"') {
        in_string = false;
      }
      continue;
    }
    switch (c) {
      case '"':
        in_string = true;
        break;
      case '{':
      case '[':
        if (++depth > limits::max_json_depth) {
          return "JSON nests deeper than the limit of " + std::to_string(limits::max_json_depth) +
                 " levels (at byte " + std::to_string(at) + ")";
        }
        ++values;
        break;
      case '}':
      case ']':
        --depth;
        break;
      case ',':
        ++values;
        break;
      default:
        break;
    }
    if (values > limits::max_json_values) {
      return "JSON holds more than the limit of " + std::to_string(limits::max_json_values) + " values";
    }
  }
  return std::nullopt;
}

std::uint32_t read_u32(std::span<const unsigned char> bytes, std::size_t at) {
  std::uint32_t value = 0;
  std::memcpy(&value, bytes.data() + at, 4);  // GLB is little-endian, like every target we build for
  return value;
}

// Checks the GLB container before tinygltf sees it (its own checks miss a chunk header running
// past the end); returns the reason the file is malformed, or nothing.
std::optional<std::string> check_glb(std::span<const unsigned char> bytes) {
  const std::size_t size = bytes.size();
  if (size < 12) return "truncated GLB header (" + std::to_string(size) + " bytes, 12 needed)";
  if (const std::uint32_t version = read_u32(bytes, 4); version != 2) {
    return "GLB version " + std::to_string(version) + " (2 expected)";
  }
  const std::uint64_t length = read_u32(bytes, 8);
  if (length > size) {
    return "truncated: the GLB header declares " + std::to_string(length) + " bytes, the file has " +
           std::to_string(size);
  }
  if (length < size) {
    return "the GLB header declares " + std::to_string(length) + " bytes, the file has " +
           std::to_string(size);
  }
  if (length < 20) return "truncated: no JSON chunk header";
  const std::uint64_t json_length = read_u32(bytes, 12);
  if (read_u32(bytes, 16) != chunk_json) return "the first GLB chunk is not JSON";
  if (json_length == 0) return "empty JSON chunk";
  if (20 + json_length > length) {
    return "JSON chunk length " + std::to_string(json_length) + " runs past the end of the file";
  }
  const std::uint64_t bin_start = 20 + json_length;
  if (bin_start == length) return std::nullopt;
  if (bin_start + 8 > length) return "truncated BIN chunk header";
  const std::uint64_t bin_length = read_u32(bytes, bin_start);
  if (read_u32(bytes, bin_start + 4) != chunk_bin) return "the second GLB chunk is not BIN";
  if (bin_start + 8 + bin_length > length) {
    return "BIN chunk length " + std::to_string(bin_length) + " runs past the end of the file";
  }
  if (bin_length % 4 != 0 || bin_length == 0) {
    return "BIN chunk length " + std::to_string(bin_length) + " is not a positive multiple of 4";
  }
  return std::nullopt;
}

// Filesystem callbacks for tinygltf: plain reads of regular files inside the model's folder, no
// shell-style path expansion, no writes. tinygltf joins each URI to the folder (and then to ".",
// which is refused here unless it is the folder); a URI that is absolute or climbs out with ".."
// is refused by name before anything is opened, so nothing about a file outside shows.
struct FsContext {
  std::string prefix;   ///< the model's folder as tinygltf joins it, with its '/'; empty: none
  std::string refused;  ///< the first URI refused
  std::string reason;
};

std::string fs_expand_path(const std::string& joined, void* user) {
  auto& context = *static_cast<FsContext*>(user);
  auto refuse = [&](const std::string& uri, const char* reason) {
    if (context.refused.empty()) {
      context.refused = uri;
      context.reason = reason;
    }
    return std::string();
  };
  if (context.prefix.empty()) return refuse(joined, "external files are not read for a model given as bytes");
  if (joined.rfind(context.prefix, 0) != 0) return std::string();  // the search in "."
  const std::string uri = joined.substr(context.prefix.size());
  const fs::path relative(uri);
  if (uri.empty() || relative.has_root_directory() || relative.has_root_name()) {
    return refuse(uri, "is not a relative path inside the model's folder");
  }
  for (const fs::path& part : relative) {
    if (part == "..") return refuse(uri, "leaves the model's folder (\"..\")");
  }
  return joined;
}
bool fs_file_exists(const std::string& path, void*) {
  std::error_code error;
  return !path.empty() && fs::is_regular_file(path, error);
}
bool fs_read_file(std::vector<unsigned char>* out, std::string* err, const std::string& path, void*) {
  std::error_code error;
  const auto size = fs::file_size(path, error);
  if (error || size > limits::max_file_bytes) {
    if (err)
      *err += error ? "cannot read\n" : "larger than the limit of " + mib_text(limits::max_file_bytes) + "\n";
    return false;
  }
  std::ifstream in(path, std::ios::binary);
  out->resize(static_cast<std::size_t>(size));
  if (!in || !in.read(reinterpret_cast<char*>(out->data()), static_cast<std::streamsize>(size))) {
    if (err) *err += "cannot read\n";
    return false;
  }
  return true;
}
bool fs_write_file(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err += "the glTF loader writes no files\n";
  return false;
}

struct ImageContext {
  const tinygltf::Model* model = nullptr;  // the model tinygltf is filling: buffers and views come first
  std::string file;
  std::vector<std::string>* warnings = nullptr;
  std::size_t bytes_left = limits::max_image_bytes;  ///< of the decoded-image budget
  std::string fatal;                                 ///< an image over the limits: the load's error
};

// tinygltf's image-loader callback: checks the bytes' range (tinygltf does not for buffer views),
// decodes through OpenImageIO. An undecodable image is a warning, and the image stays empty so
// materials fall back to their base colour.
bool load_image(tinygltf::Image* image, const int index, std::string* err, std::string*, int, int,
                const unsigned char* bytes, int size, void* user) {
  auto& context = *static_cast<ImageContext*>(user);
  const std::string element = "images[" + std::to_string(index) + "]" + quoted_name(image->name);
  if (image->bufferView >= 0) {
    // tinygltf has checked both indices, not the byte range.
    const tinygltf::BufferView& view = context.model->bufferViews[std::size_t(image->bufferView)];
    const tinygltf::Buffer& buffer = context.model->buffers[std::size_t(view.buffer)];
    if (view.byteOffset > buffer.data.size() || view.byteLength > buffer.data.size() - view.byteOffset) {
      if (err) {
        *err += element + ": bufferViews[" + std::to_string(image->bufferView) + "] (bytes " +
                std::to_string(view.byteOffset) + "+" + std::to_string(view.byteLength) +
                ") lies outside its buffer of " + std::to_string(buffer.data.size()) + " bytes\n";
      }
      return false;
    }
  }
  if (size < 0 || (size > 0 && bytes == nullptr)) return false;
  const std::span<const std::uint8_t> encoded(bytes, std::size_t(size));
  auto header = read_image_header(encoded, element);
  if (!header) {
    context.warnings->push_back(context.file + ": " + header.error().message);
    return true;
  }
  // Over a limit is an error, not a texture that falls back: the file asks for too much.
  const std::size_t cost =
      std::size_t(header->width) * std::size_t(header->height) * std::size_t(header->channels);
  if (header->width > limits::max_image_side || header->height > limits::max_image_side) {
    context.fatal = context.file + ": " + element + ": " + std::to_string(header->width) + "x" +
                    std::to_string(header->height) + " pixels exceeds the limit of " +
                    std::to_string(limits::max_image_side) + " a side";
    return false;
  }
  if (cost > context.bytes_left) {
    context.fatal = context.file + ": " + element + ": decoding it takes the images past the limit of " +
                    mib_text(limits::max_image_bytes) + " for all of a model's images";
    return false;
  }
  // Charged before decoding: a forged header that decodes to nothing still costs its allocation.
  context.bytes_left -= cost;
  std::vector<std::string> decode_warnings;
  auto decoded = decode_image(encoded, element, &decode_warnings);
  for (const std::string& line : decode_warnings) context.warnings->push_back(context.file + ": " + line);
  if (!decoded) {
    context.warnings->push_back(context.file + ": " + decoded.error().message);
    return true;
  }
  image->width = decoded->width;
  image->height = decoded->height;
  image->component = decoded->channels;
  image->bits = 8;
  image->pixel_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
  image->image = std::move(decoded->pixels);
  return true;
}

int component_count(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR:
      return 1;
    case TINYGLTF_TYPE_VEC2:
      return 2;
    case TINYGLTF_TYPE_VEC3:
      return 3;
    case TINYGLTF_TYPE_VEC4:
      return 4;
    case TINYGLTF_TYPE_MAT2:
      return 4;
    case TINYGLTF_TYPE_MAT3:
      return 9;
    case TINYGLTF_TYPE_MAT4:
      return 16;
    default:
      return 0;
  }
}

int component_size(int component_type) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return 4;
    default:
      return 0;
  }
}

const char* type_name(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR:
      return "SCALAR";
    case TINYGLTF_TYPE_VEC2:
      return "VEC2";
    case TINYGLTF_TYPE_VEC3:
      return "VEC3";
    case TINYGLTF_TYPE_VEC4:
      return "VEC4";
    case TINYGLTF_TYPE_MAT2:
      return "MAT2";
    case TINYGLTF_TYPE_MAT3:
      return "MAT3";
    case TINYGLTF_TYPE_MAT4:
      return "MAT4";
    default:
      return "unknown type";
  }
}

const char* component_name(int component_type) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
      return "BYTE";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return "UNSIGNED_BYTE";
    case TINYGLTF_COMPONENT_TYPE_SHORT:
      return "SHORT";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return "UNSIGNED_SHORT";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
      return "UNSIGNED_INT";
    case TINYGLTF_COMPONENT_TYPE_INT:
      return "INT";
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return "FLOAT";
    case TINYGLTF_COMPONENT_TYPE_DOUBLE:
      return "DOUBLE";
    default:
      return "unknown component type";
  }
}

/// Where an accessor's elements lie, once every range has been checked.
struct AccessorView {
  const unsigned char* data = nullptr;  ///< null: no bufferView, every element is zero
  std::size_t count = 0;
  std::size_t stride = 0;
  int component_type = 0;
  int components = 0;
};

// Reads one component as a float: floats as they are, integers normalised to [0, 1] or [-1, 1]
// (the only way glTF lets integer data stand for the float attributes we read).
float read_normalised(const unsigned char* p, int component_type) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT: {
      float v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return float(*p) / 255.0f;
    case TINYGLTF_COMPONENT_TYPE_BYTE:
      return std::max(float(std::int8_t(*p)) / 127.0f, -1.0f);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      std::uint16_t v;
      std::memcpy(&v, p, 2);
      return float(v) / 65535.0f;
    }
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      std::int16_t v;
      std::memcpy(&v, p, 2);
      return std::max(float(v) / 32767.0f, -1.0f);
    }
    default:
      return 0.0f;
  }
}

std::uint32_t read_unsigned(const unsigned char* p, int component_type) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return *p;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      std::uint16_t v;
      std::memcpy(&v, p, 2);
      return v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
      std::uint32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    default:
      return 0;
  }
}

class Loader {
 public:
  /// `input_bytes`: what the file and its buffers hold, the base of the decoding budget.
  Loader(const tinygltf::Model& gltf, std::string file, std::vector<std::string>& warnings,
         std::uintmax_t input_bytes)
      : gltf_(gltf), file_(std::move(file)), warnings_(warnings) {
    const std::uintmax_t budget = input_bytes * limits::decode_factor + limits::decode_allowance;
    decode_left_ = std::size_t(std::min<std::uintmax_t>(budget, limits::max_decoded_bytes));
    decode_budget_ = decode_left_;
  }

  Result<Model> run(const std::string& fallback_name);

 private:
  Error error(const std::string& element, const std::string& reason) const {
    return Error{file_ + ": " + element + ": " + reason};
  }
  void warn(const std::string& element, const std::string& reason) {
    warnings_.push_back(file_ + ": " + element + ": " + reason);
  }
  // One warning for a kind of skipped element: how many, the first few, and why.
  void warn_skipped(const std::vector<std::string>& elements, const std::string& what,
                    const std::string& why) {
    if (elements.empty()) return;
    constexpr std::size_t named = 3;
    std::string list;
    for (std::size_t i = 0; i < elements.size() && i < named; ++i) list += (i == 0 ? "" : ", ") + elements[i];
    if (elements.size() > named) list += " and " + std::to_string(elements.size() - named) + " more";
    warnings_.push_back(file_ + ": " + std::to_string(elements.size()) + " mesh node" +
                        (elements.size() == 1 ? " " : "s ") + what + " skipped (" + list + "): " + why);
  }

  Result<AccessorView> view(int index, const std::string& element, std::initializer_list<int> types,
                            std::initializer_list<int> component_types);
  Status charge(const AccessorView& view, int index, const std::string& element);
  Result<std::vector<float>> read_floats(int index, const std::string& element,
                                         std::initializer_list<int> types,
                                         std::initializer_list<int> component_types);
  Result<std::vector<std::uint32_t>> read_uints(int index, const std::string& element,
                                                std::initializer_list<int> types,
                                                std::initializer_list<int> component_types);

  Status check_extensions();
  Status build_hierarchy();
  Result<glm::mat4> local_matrix(int node);
  Status build_skeleton(Model& model, const std::string& fallback_name);
  Status build_images(Model& model);
  Status build_materials(Model& model);
  Status build_meshes(Model& model);
  Status build_primitive(int mesh, int index, Primitive& out);
  Status build_clips(Model& model);

  const tinygltf::Model& gltf_;
  std::string file_;
  std::vector<std::string>& warnings_;

  std::vector<int> parent_;       // per node, -1 for roots
  std::vector<glm::mat4> local_;  // per node
  int skin_ = -1;
  std::vector<int> joint_of_node_;       // per node: our joint index, -1 when not a joint
  std::vector<int> joint_of_skin_slot_;  // skins[skin_].joints position -> our joint index
  std::vector<glm::mat4> fold_;          // per joint: transform of folded non-joint nodes above it
  std::vector<bool> folded_;             // per joint: fold_ is not the identity
  std::vector<int> image_of_gltf_;       // glTF image -> Model::images index, -1 if none
  std::set<int> mask_images_;
  std::vector<int> mesh_order_;  // glTF meshes to import, in order
  std::size_t decode_budget_ = 0;
  std::size_t decode_left_ = 0;  // bytes the accessors may still decode to
};

Result<AccessorView> Loader::view(int index, const std::string& element, std::initializer_list<int> types,
                                  std::initializer_list<int> component_types) {
  if (index < 0 || std::size_t(index) >= gltf_.accessors.size()) {
    return error(element, "accessor " + std::to_string(index) + " out of range (" +
                              std::to_string(gltf_.accessors.size()) + " accessors)");
  }
  const tinygltf::Accessor& accessor = gltf_.accessors[std::size_t(index)];
  const std::string where = element + " (accessors[" + std::to_string(index) + "])";
  if (accessor.sparse.isSparse) return error(where, "sparse accessors are not supported");
  if (std::find(types.begin(), types.end(), accessor.type) == types.end() ||
      std::find(component_types.begin(), component_types.end(), accessor.componentType) ==
          component_types.end()) {
    return error(where, std::string("unexpected format ") + type_name(accessor.type) + " of " +
                            component_name(accessor.componentType));
  }
  AccessorView out;
  out.count = accessor.count;
  out.component_type = accessor.componentType;
  out.components = component_count(accessor.type);
  const std::size_t element_size =
      std::size_t(out.components) * std::size_t(component_size(accessor.componentType));
  if (accessor.bufferView < 0) {
    // glTF: an accessor without a buffer view reads as zeros, from no bytes at all; charge()
    // keeps a forged count from allocating without bound.
    out.stride = element_size;
    return out;
  }
  if (std::size_t(accessor.bufferView) >= gltf_.bufferViews.size()) {
    return error(where, "bufferView " + std::to_string(accessor.bufferView) + " out of range (" +
                            std::to_string(gltf_.bufferViews.size()) + " buffer views)");
  }
  const tinygltf::BufferView& buffer_view = gltf_.bufferViews[std::size_t(accessor.bufferView)];
  const std::string view_where = where + ": bufferViews[" + std::to_string(accessor.bufferView) + "]";
  if (buffer_view.buffer < 0 || std::size_t(buffer_view.buffer) >= gltf_.buffers.size()) {
    return error(view_where, "buffer " + std::to_string(buffer_view.buffer) + " out of range");
  }
  const std::vector<unsigned char>& data = gltf_.buffers[std::size_t(buffer_view.buffer)].data;
  if (buffer_view.byteOffset > data.size() || buffer_view.byteLength > data.size() - buffer_view.byteOffset) {
    return error(view_where, "bytes " + std::to_string(buffer_view.byteOffset) + "+" +
                                 std::to_string(buffer_view.byteLength) + " lie outside buffer " +
                                 std::to_string(buffer_view.buffer) + " of " + std::to_string(data.size()) +
                                 " bytes");
  }
  out.stride = buffer_view.byteStride != 0 ? buffer_view.byteStride : element_size;
  if (out.stride < element_size) {
    return error(view_where, "byteStride " + std::to_string(out.stride) + " is smaller than an element (" +
                                 std::to_string(element_size) + " bytes)");
  }
  const std::size_t length = buffer_view.byteLength;
  if (accessor.count > 0) {
    const bool fits = accessor.byteOffset <= length && element_size <= length - accessor.byteOffset &&
                      (accessor.count - 1) <= (length - accessor.byteOffset - element_size) / out.stride;
    if (!fits) {
      return error(where, std::to_string(accessor.count) + " elements from byte " +
                              std::to_string(accessor.byteOffset) + " do not fit bufferViews[" +
                              std::to_string(accessor.bufferView) + "] of " + std::to_string(length) +
                              " bytes");
    }
  }
  out.data = data.data() + buffer_view.byteOffset + accessor.byteOffset;
  return out;
}

// Every accessor read is charged to one budget before its elements are allocated: a file cannot
// decode to more than a multiple of its own bytes, whether by zeros without a buffer view or by
// one accessor read by ten thousand primitives.
Status Loader::charge(const AccessorView& v, int index, const std::string& element) {
  const std::size_t components = std::size_t(v.components);
  const std::size_t cost_limit = decode_left_ / 4 / std::max<std::size_t>(components, 1);
  if (v.count > cost_limit) {
    return error(element + " (accessors[" + std::to_string(index) + "])",
                 std::to_string(v.count) + " elements take the accessors past the limit of " +
                     mib_text(decode_budget_) + " decoded for this file (" +
                     std::to_string(limits::decode_factor) + " times its bytes plus " +
                     mib_text(limits::decode_allowance) + ", at most " + mib_text(limits::max_decoded_bytes) +
                     ")");
  }
  decode_left_ -= v.count * components * 4;
  return Ok{};
}

Result<std::vector<float>> Loader::read_floats(int index, const std::string& element,
                                               std::initializer_list<int> types,
                                               std::initializer_list<int> component_types) {
  auto found = view(index, element, types, component_types);
  if (!found) return found.error();
  const AccessorView& v = *found;
  if (auto ok = charge(v, index, element); !ok) return ok.error();
  std::vector<float> out(v.count * std::size_t(v.components), 0.0f);
  if (v.data == nullptr) return out;
  const std::size_t size = std::size_t(component_size(v.component_type));
  for (std::size_t i = 0; i < v.count; ++i) {
    const unsigned char* element_data = v.data + i * v.stride;
    for (int c = 0; c < v.components; ++c) {
      const float value = read_normalised(element_data + std::size_t(c) * size, v.component_type);
      if (!std::isfinite(value)) {
        return error(element + " (accessors[" + std::to_string(index) + "])",
                     "element " + std::to_string(i) + " is not a finite number");
      }
      out[i * std::size_t(v.components) + std::size_t(c)] = value;
    }
  }
  return out;
}

Result<std::vector<std::uint32_t>> Loader::read_uints(int index, const std::string& element,
                                                      std::initializer_list<int> types,
                                                      std::initializer_list<int> component_types) {
  auto found = view(index, element, types, component_types);
  if (!found) return found.error();
  const AccessorView& v = *found;
  if (auto ok = charge(v, index, element); !ok) return ok.error();
  std::vector<std::uint32_t> out(v.count * std::size_t(v.components), 0);
  if (v.data == nullptr) return out;
  const std::size_t size = std::size_t(component_size(v.component_type));
  for (std::size_t i = 0; i < v.count; ++i) {
    for (int c = 0; c < v.components; ++c) {
      out[i * std::size_t(v.components) + std::size_t(c)] =
          read_unsigned(v.data + i * v.stride + std::size_t(c) * size, v.component_type);
    }
  }
  return out;
}

Status Loader::check_extensions() {
  for (const std::string& name : gltf_.extensionsRequired) {
    if (std::find(harmless_required.begin(), harmless_required.end(), name) == harmless_required.end()) {
      return error("extensionsRequired", name + " is not supported");
    }
  }
  return Ok{};
}

Result<glm::mat4> Loader::local_matrix(int node) {
  const tinygltf::Node& n = gltf_.nodes[std::size_t(node)];
  const std::string element = "nodes[" + std::to_string(node) + "]" + quoted_name(n.name);
  if (!n.matrix.empty()) {
    if (n.matrix.size() != 16) return error(element + ".matrix", "needs 16 numbers");
    glm::mat4 m;
    for (int i = 0; i < 16; ++i) glm::value_ptr(m)[i] = float(n.matrix[std::size_t(i)]);
    return m;
  }
  Transform t;
  if (!n.translation.empty()) {
    if (n.translation.size() != 3) return error(element + ".translation", "needs 3 numbers");
    t.translation = glm::vec3(n.translation[0], n.translation[1], n.translation[2]);
  }
  if (!n.rotation.empty()) {
    if (n.rotation.size() != 4) return error(element + ".rotation", "needs 4 numbers");
    t.rotation = glm::normalize(
        glm::quat(float(n.rotation[3]), float(n.rotation[0]), float(n.rotation[1]), float(n.rotation[2])));
  }
  if (!n.scale.empty()) {
    if (n.scale.size() != 3) return error(element + ".scale", "needs 3 numbers");
    t.scale = glm::vec3(n.scale[0], n.scale[1], n.scale[2]);
  }
  return trs_matrix(t);
}

Status Loader::build_hierarchy() {
  const std::size_t count = gltf_.nodes.size();
  if (count > limits::max_nodes) {
    return error("nodes",
                 std::to_string(count) + " nodes exceeds the limit of " + std::to_string(limits::max_nodes));
  }
  parent_.assign(count, -1);
  local_.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    for (int child : gltf_.nodes[i].children) {
      const std::string element = "nodes[" + std::to_string(i) + "].children";
      if (child < 0 || std::size_t(child) >= count) {
        return error(element,
                     "node " + std::to_string(child) + " out of range (" + std::to_string(count) + " nodes)");
      }
      if (parent_[std::size_t(child)] != -1 || std::size_t(child) == i) {
        return error(element, "nodes[" + std::to_string(child) + "] has more than one parent");
      }
      parent_[std::size_t(child)] = int(i);
    }
    auto local = local_matrix(int(i));
    if (!local) return local.error();
    local_[i] = *local;
  }
  // With one parent per node a cycle is the only way a walk up never reaches a root. Each walk
  // stops at a node already known to reach one, so a long chain costs its length, not its square.
  std::vector<std::uint8_t> reaches_root(count, 0);
  std::vector<int> walked;
  for (std::size_t i = 0; i < count; ++i) {
    walked.clear();
    for (int n = int(i); n != -1 && !reaches_root[std::size_t(n)]; n = parent_[std::size_t(n)]) {
      if (walked.size() > count) return error("nodes[" + std::to_string(i) + "]", "is part of a node loop");
      walked.push_back(n);
    }
    for (int n : walked) reaches_root[std::size_t(n)] = 1;
  }
  return Ok{};
}

Status Loader::build_skeleton(Model& model, const std::string& fallback_name) {
  if (gltf_.skins.empty()) return Error{file_ + ": no skin (a skinned model is required)"};
  for (std::size_t i = 0; i < gltf_.nodes.size() && skin_ < 0; ++i) {
    const tinygltf::Node& node = gltf_.nodes[i];
    if (node.mesh >= 0 && node.skin >= 0) skin_ = node.skin;
  }
  if (skin_ < 0) return Error{file_ + ": no node has both a mesh and a skin (a skinned mesh is required)"};
  if (std::size_t(skin_) >= gltf_.skins.size()) {
    return error("nodes", "skin " + std::to_string(skin_) + " out of range (" +
                              std::to_string(gltf_.skins.size()) + " skins)");
  }
  const tinygltf::Skin& skin = gltf_.skins[std::size_t(skin_)];
  const std::string element = "skins[" + std::to_string(skin_) + "]" + quoted_name(skin.name);
  if (skin.joints.empty()) return error(element, "no joints");
  if (skin.joints.size() > limits::max_joints) {
    return error(element + ".joints", std::to_string(skin.joints.size()) + " joints exceeds the limit of " +
                                          std::to_string(limits::max_joints));
  }

  joint_of_node_.assign(gltf_.nodes.size(), -1);
  std::vector<int> slot_of_node(gltf_.nodes.size(), -1);
  for (std::size_t slot = 0; slot < skin.joints.size(); ++slot) {
    const int node = skin.joints[slot];
    if (node < 0 || std::size_t(node) >= gltf_.nodes.size()) {
      return error(element + ".joints[" + std::to_string(slot) + "]",
                   "node " + std::to_string(node) + " out of range (" + std::to_string(gltf_.nodes.size()) +
                       " nodes)");
    }
    if (slot_of_node[std::size_t(node)] != -1) {
      return error(element + ".joints[" + std::to_string(slot) + "]",
                   "node " + std::to_string(node) + " listed twice");
    }
    slot_of_node[std::size_t(node)] = int(slot);
  }

  std::vector<float> inverse_binds;
  if (skin.inverseBindMatrices >= 0) {
    auto read = read_floats(skin.inverseBindMatrices, element + ".inverseBindMatrices", {TINYGLTF_TYPE_MAT4},
                            {TINYGLTF_COMPONENT_TYPE_FLOAT});
    if (!read) return read.error();
    if (read->size() < skin.joints.size() * 16) {
      return error(element + ".inverseBindMatrices", std::to_string(read->size() / 16) + " matrices for " +
                                                         std::to_string(skin.joints.size()) + " joints");
    }
    inverse_binds = std::move(*read);
  }

  // Each joint's parent is its nearest joint ancestor; the nodes in between (and, for a root,
  // every node above it) are folded into its rest transform.
  const std::size_t joint_count = skin.joints.size();
  std::vector<int> parent_slot(joint_count, -1);
  std::vector<glm::mat4> above(joint_count, glm::mat4(1.0f));
  std::vector<bool> has_above(joint_count, false);
  for (std::size_t slot = 0; slot < joint_count; ++slot) {
    for (int n = parent_[std::size_t(skin.joints[slot])]; n != -1; n = parent_[std::size_t(n)]) {
      if (slot_of_node[std::size_t(n)] != -1) {
        parent_slot[slot] = slot_of_node[std::size_t(n)];
        break;
      }
      above[slot] = local_[std::size_t(n)] * above[slot];
      has_above[slot] = has_above[slot] || local_[std::size_t(n)] != glm::mat4(1.0f);
    }
  }

  // Parents first, keeping the file's order wherever it already is.
  std::vector<int> order;
  order.reserve(joint_count);
  joint_of_skin_slot_.assign(joint_count, -1);
  std::vector<int> chain;
  for (std::size_t slot = 0; slot < joint_count; ++slot) {
    chain.clear();
    for (int s = int(slot); s != -1 && joint_of_skin_slot_[std::size_t(s)] == -1;
         s = parent_slot[std::size_t(s)]) {
      chain.push_back(s);
    }
    for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
      joint_of_skin_slot_[std::size_t(*it)] = int(order.size());
      order.push_back(*it);
    }
  }

  model.skeleton.name = skin.name.empty() ? fallback_name : skin.name;
  model.skeleton.joints.resize(joint_count);
  fold_.assign(joint_count, glm::mat4(1.0f));
  folded_.assign(joint_count, false);
  for (std::size_t j = 0; j < joint_count; ++j) {
    const std::size_t slot = std::size_t(order[j]);
    const int node = skin.joints[slot];
    const tinygltf::Node& n = gltf_.nodes[std::size_t(node)];
    RawJoint& joint = model.skeleton.joints[j];
    joint.name = n.name.empty() ? "joint_" + std::to_string(j) : n.name;
    joint.parent = parent_slot[slot] == -1 ? -1 : joint_of_skin_slot_[std::size_t(parent_slot[slot])];
    joint_of_node_[std::size_t(node)] = int(j);
    if (has_above[slot]) {
      fold_[j] = above[slot];
      folded_[j] = true;
      auto rest = decompose(above[slot] * local_[std::size_t(node)]);
      if (!rest.exact) {
        warn("nodes[" + std::to_string(node) + "]" + quoted_name(n.name),
             "the transforms folded into this joint shear it; the shear is dropped");
      }
      joint.rest = rest.transform;
    } else if (!n.matrix.empty()) {
      auto rest = decompose(local_[std::size_t(node)]);
      if (!rest.exact)
        warn("nodes[" + std::to_string(node) + "]" + quoted_name(n.name), "matrix is not TRS; shear dropped");
      joint.rest = rest.transform;
    } else {
      // Straight from the node's TRS, so a save → load round trip is exact.
      if (n.translation.size() == 3)
        joint.rest.translation = glm::vec3(n.translation[0], n.translation[1], n.translation[2]);
      if (n.rotation.size() == 4) {
        joint.rest.rotation =
            glm::quat(float(n.rotation[3]), float(n.rotation[0]), float(n.rotation[1]), float(n.rotation[2]));
        const float length = glm::length(joint.rest.rotation);
        if (length <= 0.0f) return error("nodes[" + std::to_string(node) + "].rotation", "zero quaternion");
        if (std::abs(length - 1.0f) > 1e-5f) joint.rest.rotation = glm::normalize(joint.rest.rotation);
      }
      if (n.scale.size() == 3) joint.rest.scale = glm::vec3(n.scale[0], n.scale[1], n.scale[2]);
    }
    if (!inverse_binds.empty()) {
      std::memcpy(glm::value_ptr(joint.inverse_bind), inverse_binds.data() + slot * 16, 16 * sizeof(float));
    }
  }

  // Skipped meshes are summarised, one warning per kind, not one per node.
  std::vector<std::string> unskinned;
  std::vector<std::string> other_skins;
  for (std::size_t i = 0; i < gltf_.nodes.size(); ++i) {
    const tinygltf::Node& node = gltf_.nodes[i];
    if (node.mesh < 0) continue;
    const std::string where = "nodes[" + std::to_string(i) + "]" + quoted_name(node.name);
    if (std::size_t(node.mesh) >= gltf_.meshes.size()) {
      return error(where, "mesh " + std::to_string(node.mesh) + " out of range (" +
                              std::to_string(gltf_.meshes.size()) + " meshes)");
    }
    if (node.skin != skin_) {
      (node.skin < 0 ? unskinned : other_skins).push_back(where);
      continue;
    }
    if (std::find(mesh_order_.begin(), mesh_order_.end(), node.mesh) == mesh_order_.end()) {
      mesh_order_.push_back(node.mesh);
    }
  }
  warn_skipped(unskinned, "without a skin", "herd draws skinned meshes only");
  warn_skipped(other_skins,
               "on another skin than skins[" + std::to_string(skin_) + "]" + quoted_name(skin.name),
               "herd animates one skeleton");
  return Ok{};
}

Status Loader::build_images(Model& model) {
  image_of_gltf_.assign(gltf_.images.size(), -1);
  // Masks written by save_glb: extras.herd_masks = [{"name": ..., "image": i}, ...].
  const tinygltf::Value& masks = member(gltf_.extras, "herd_masks");
  if (masks.IsArray()) {
    for (std::size_t i = 0; i < masks.ArrayLen(); ++i) {
      const tinygltf::Value& entry = masks.Get(int(i));
      const std::string element = "extras.herd_masks[" + std::to_string(i) + "]";
      const tinygltf::Value& name = member(entry, "name");
      const tinygltf::Value& index = member(entry, "image");
      if (!name.IsString() || !index.IsInt() || index.GetNumberAsInt() < 0 ||
          std::size_t(index.GetNumberAsInt()) >= gltf_.images.size()) {
        warn(element, "not a {name, image} pair naming an existing image; ignored");
        continue;
      }
      const int source = index.GetNumberAsInt();
      const tinygltf::Image& image = gltf_.images[std::size_t(source)];
      mask_images_.insert(source);
      if (image.image.empty()) {
        warn(element, "mask \"" + name.Get<std::string>() + "\": images[" + std::to_string(source) +
                          "] could not be loaded; mask dropped");
        continue;
      }
      Image mask;
      mask.name = name.Get<std::string>();
      mask.width = image.width;
      mask.height = image.height;
      mask.channels = 1;
      const std::size_t texels = std::size_t(image.width) * std::size_t(image.height);
      if (image.component == 1) {
        mask.pixels = image.image;
      } else {
        // A mask is one channel; a grey image saved by another tool may come back as RGB(A).
        mask.pixels.resize(texels);
        for (std::size_t t = 0; t < texels; ++t)
          mask.pixels[t] = image.image[t * std::size_t(image.component)];
      }
      model.masks.push_back(std::move(mask));
    }
  }
  for (std::size_t i = 0; i < gltf_.images.size(); ++i) {
    const tinygltf::Image& image = gltf_.images[i];
    if (mask_images_.contains(int(i)) || image.image.empty()) continue;
    Image out;
    if (!image.name.empty()) {
      out.name = image.name;
    } else if (!image.uri.empty() && image.uri.rfind("data:", 0) != 0) {
      out.name = fs::path(image.uri).stem().string();
    } else {
      out.name = "image_" + std::to_string(i);
    }
    out.width = image.width;
    out.height = image.height;
    out.channels = image.component;
    out.pixels = image.image;
    image_of_gltf_[i] = int(model.images.size());
    model.images.push_back(std::move(out));
  }
  return Ok{};
}

Status Loader::build_materials(Model& model) {
  for (std::size_t i = 0; i < gltf_.materials.size(); ++i) {
    const tinygltf::Material& material = gltf_.materials[i];
    const std::string element = "materials[" + std::to_string(i) + "]" + quoted_name(material.name);
    Material out;
    out.name = material.name.empty() ? "material_" + std::to_string(i) : material.name;
    const auto& factor = material.pbrMetallicRoughness.baseColorFactor;
    if (factor.size() == 4) {
      out.base_color = glm::vec4(float(factor[0]), float(factor[1]), float(factor[2]), float(factor[3]));
    } else if (!factor.empty()) {
      return error(element + ".pbrMetallicRoughness.baseColorFactor", "needs 4 numbers");
    }
    const tinygltf::TextureInfo& info = material.pbrMetallicRoughness.baseColorTexture;
    if (info.index >= 0) {
      const std::string where = element + ".pbrMetallicRoughness.baseColorTexture";
      if (std::size_t(info.index) >= gltf_.textures.size()) {
        return error(where, "texture " + std::to_string(info.index) + " out of range (" +
                                std::to_string(gltf_.textures.size()) + " textures)");
      }
      if (info.texCoord != 0)
        warn(where, "uses TEXCOORD_" + std::to_string(info.texCoord) + "; TEXCOORD_0 is used");
      const int source = gltf_.textures[std::size_t(info.index)].source;
      if (source >= 0 && std::size_t(source) >= gltf_.images.size()) {
        return error("textures[" + std::to_string(info.index) + "]",
                     "image " + std::to_string(source) + " out of range (" +
                         std::to_string(gltf_.images.size()) + " images)");
      }
      if (source < 0) {
        warn(where, "textures[" + std::to_string(info.index) +
                        "] has no image we can read; the base colour is used");
      } else if (image_of_gltf_[std::size_t(source)] < 0) {
        warn(where, "images[" + std::to_string(source) + "]" +
                        quoted_name(gltf_.images[std::size_t(source)].name) +
                        (gltf_.images[std::size_t(source)].uri.empty()
                             ? std::string()
                             : " \"" + gltf_.images[std::size_t(source)].uri + "\"") +
                        " could not be loaded; the base colour is used");
      } else {
        out.base_color_texture = image_of_gltf_[std::size_t(source)];
      }
    }
    model.materials.push_back(std::move(out));
  }
  return Ok{};
}

bool draws_triangles(int mode) {
  return mode == -1 || mode == TINYGLTF_MODE_TRIANGLES || mode == TINYGLTF_MODE_TRIANGLE_STRIP ||
         mode == TINYGLTF_MODE_TRIANGLE_FAN;
}

// Turns a triangle list, strip or fan into a triangle list.
void triangulate(int mode, std::vector<std::uint32_t>& indices) {
  if (mode == TINYGLTF_MODE_TRIANGLES || mode == -1) {
    indices.resize(indices.size() - indices.size() % 3);
    return;
  }
  std::vector<std::uint32_t> list;
  for (std::size_t i = 2; i < indices.size(); ++i) {
    if (mode == TINYGLTF_MODE_TRIANGLE_FAN) {
      list.insert(list.end(), {indices[0], indices[i - 1], indices[i]});
    } else if (i % 2 == 0) {
      list.insert(list.end(), {indices[i - 2], indices[i - 1], indices[i]});
    } else {
      list.insert(list.end(), {indices[i - 1], indices[i - 2], indices[i]});
    }
  }
  indices = std::move(list);
}

Status Loader::build_primitive(int mesh, int index, Primitive& out) {
  const tinygltf::Primitive& primitive = gltf_.meshes[std::size_t(mesh)].primitives[std::size_t(index)];
  const std::string element =
      "meshes[" + std::to_string(mesh) + "].primitives[" + std::to_string(index) + "]";
  auto attribute = [&](const char* name) {
    auto it = primitive.attributes.find(name);
    return it == primitive.attributes.end() ? -1 : it->second;
  };
  if (!primitive.targets.empty()) warn(element, "morph targets are ignored");
  const int position = attribute("POSITION");
  if (position < 0) return error(element, "no POSITION");
  const int uv = attribute("TEXCOORD_0");
  if (uv < 0) {
    return error(element + quoted_name(gltf_.meshes[std::size_t(mesh)].name),
                 "no TEXCOORD_0 (herd paints coats and their masks in UV space)");
  }
  if (attribute("JOINTS_0") < 0 || attribute("WEIGHTS_0") < 0) {
    return error(element, "no JOINTS_0/WEIGHTS_0 (a skinned mesh is required)");
  }

  auto positions = read_floats(position, element + ".attributes.POSITION", {TINYGLTF_TYPE_VEC3},
                               {TINYGLTF_COMPONENT_TYPE_FLOAT});
  if (!positions) return positions.error();
  const std::size_t vertex_count = positions->size() / 3;
  if (vertex_count == 0) return error(element, "no vertices");
  if (vertex_count > std::numeric_limits<std::uint32_t>::max()) return error(element, "too many vertices");
  auto check_count = [&](const std::vector<float>& values, int components, const char* name) -> Status {
    if (values.size() != vertex_count * std::size_t(components)) {
      return error(element + ".attributes." + name, std::to_string(values.size() / std::size_t(components)) +
                                                        " elements, POSITION has " +
                                                        std::to_string(vertex_count));
    }
    return Ok{};
  };
  out.positions.resize(vertex_count);
  std::memcpy(out.positions.data(), positions->data(), positions->size() * sizeof(float));

  auto uvs = read_floats(uv, element + ".attributes.TEXCOORD_0", {TINYGLTF_TYPE_VEC2},
                         {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                          TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT});
  if (!uvs) return uvs.error();
  if (auto ok = check_count(*uvs, 2, "TEXCOORD_0"); !ok) return ok.error();
  out.uvs.resize(vertex_count);
  std::memcpy(out.uvs.data(), uvs->data(), uvs->size() * sizeof(float));

  // Every influence of every JOINTS_n/WEIGHTS_n set; the four strongest are kept.
  const std::size_t joint_count = joint_of_skin_slot_.size();
  std::vector<std::vector<std::uint32_t>> joint_sets;
  std::vector<std::vector<float>> weight_sets;
  for (int set = 0;; ++set) {
    const std::string joints_name = "JOINTS_" + std::to_string(set);
    const std::string weights_name = "WEIGHTS_" + std::to_string(set);
    const int joints_accessor = attribute(joints_name.c_str());
    const int weights_accessor = attribute(weights_name.c_str());
    if (joints_accessor < 0 || weights_accessor < 0) break;
    auto joints = read_uints(joints_accessor, element + ".attributes." + joints_name, {TINYGLTF_TYPE_VEC4},
                             {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT});
    if (!joints) return joints.error();
    auto weights =
        read_floats(weights_accessor, element + ".attributes." + weights_name, {TINYGLTF_TYPE_VEC4},
                    {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                     TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT});
    if (!weights) return weights.error();
    if (joints->size() != vertex_count * 4) {
      return error(
          element + ".attributes." + joints_name,
          std::to_string(joints->size() / 4) + " elements, POSITION has " + std::to_string(vertex_count));
    }
    if (auto ok = check_count(*weights, 4, weights_name.c_str()); !ok) return ok.error();
    joint_sets.push_back(std::move(*joints));
    weight_sets.push_back(std::move(*weights));
  }
  out.joints.resize(vertex_count);
  out.weights.resize(vertex_count);
  std::size_t unweighted = 0;
  std::vector<std::pair<float, std::uint32_t>> influences;
  for (std::size_t v = 0; v < vertex_count; ++v) {
    influences.clear();
    for (std::size_t set = 0; set < joint_sets.size(); ++set) {
      for (std::size_t k = 0; k < 4; ++k) {
        const std::uint32_t joint = joint_sets[set][v * 4 + k];
        float weight = weight_sets[set][v * 4 + k];
        if (!(weight > 0.0f)) weight = 0.0f;
        if (joint >= joint_count) {
          if (weight > 0.0f) {
            return error(element + ".attributes.JOINTS_" + std::to_string(set),
                         "vertex " + std::to_string(v) + " uses joint " + std::to_string(joint) +
                             ", the skin has " + std::to_string(joint_count) + " joints");
          }
          influences.emplace_back(0.0f, 0);
          continue;
        }
        influences.emplace_back(weight, std::uint32_t(joint_of_skin_slot_[joint]));
      }
    }
    if (influences.size() > 4) {
      // More than four influences: keep the strongest four.
      std::stable_sort(influences.begin(), influences.end(),
                       [](const auto& a, const auto& b) { return a.first > b.first; });
      influences.resize(4);
    }
    double sum = 0.0;
    for (const auto& influence : influences) sum += influence.first;
    glm::vec4 weights(0.0f);
    std::array<std::uint16_t, 4> joints{0, 0, 0, 0};
    if (sum <= 0.0) {
      ++unweighted;
      weights[0] = 1.0f;  // bound to the root joint, so the vertex follows the whole model
    } else {
      // Renormalise only what is visibly off, so a file we wrote reads back bit for bit.
      const bool renormalise = std::abs(sum - 1.0) > 1e-5;
      for (std::size_t k = 0; k < influences.size(); ++k) {
        weights[int(k)] = renormalise ? float(influences[k].first / sum) : influences[k].first;
        joints[k] = std::uint16_t(influences[k].second);
      }
    }
    out.joints[v] = joints;
    out.weights[v] = weights;
  }
  if (unweighted > 0) {
    warn(element,
         std::to_string(unweighted) + " vertices have no joint weight; they are bound to the root joint");
  }

  if (const int color = attribute("COLOR_0"); color >= 0) {
    const std::string where = element + ".attributes.COLOR_0";
    auto found = view(color, where, {TINYGLTF_TYPE_VEC3, TINYGLTF_TYPE_VEC4},
                      {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                       TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT});
    if (!found) return found.error();
    const int components = found->components;
    auto colors = read_floats(color, where, {TINYGLTF_TYPE_VEC3, TINYGLTF_TYPE_VEC4},
                              {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                               TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT});
    if (!colors) return colors.error();
    if (auto ok = check_count(*colors, components, "COLOR_0"); !ok) return ok.error();
    out.colors.resize(vertex_count);
    for (std::size_t v = 0; v < vertex_count; ++v) {
      const float* c = colors->data() + v * std::size_t(components);
      out.colors[v] = glm::clamp(glm::vec4(c[0], c[1], c[2], components == 4 ? c[3] : 1.0f), 0.0f, 1.0f);
    }
  }

  const int normal = attribute("NORMAL");
  if (normal >= 0) {
    auto normals = read_floats(
        normal, element + ".attributes.NORMAL", {TINYGLTF_TYPE_VEC3},
        {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_BYTE, TINYGLTF_COMPONENT_TYPE_SHORT});
    if (!normals) return normals.error();
    if (auto ok = check_count(*normals, 3, "NORMAL"); !ok) return ok.error();
    out.normals.resize(vertex_count);
    std::memcpy(out.normals.data(), normals->data(), normals->size() * sizeof(float));
  }

  if (primitive.indices >= 0) {
    auto indices = read_uints(primitive.indices, element + ".indices", {TINYGLTF_TYPE_SCALAR},
                              {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                               TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT});
    if (!indices) return indices.error();
    for (std::size_t i = 0; i < indices->size(); ++i) {
      if ((*indices)[i] >= vertex_count) {
        return error(element + ".indices", "index " + std::to_string((*indices)[i]) + " at position " +
                                               std::to_string(i) + " is not below the vertex count " +
                                               std::to_string(vertex_count));
      }
    }
    out.indices = std::move(*indices);
  } else {
    out.indices.resize(vertex_count);
    for (std::size_t i = 0; i < vertex_count; ++i) out.indices[i] = std::uint32_t(i);
  }
  const std::size_t index_count = out.indices.size();
  triangulate(primitive.mode, out.indices);
  if ((primitive.mode == TINYGLTF_MODE_TRIANGLES || primitive.mode == -1) && index_count % 3 != 0) {
    warn(element,
         std::to_string(index_count) + " indices is not a multiple of 3; the last triangle is dropped");
  }

  if (out.normals.empty()) {
    // No normals in the file: area-weighted vertex normals from the triangles.
    out.normals.assign(vertex_count, glm::vec3(0.0f));
    for (std::size_t t = 0; t + 2 < out.indices.size(); t += 3) {
      const glm::vec3& a = out.positions[out.indices[t]];
      const glm::vec3 n =
          glm::cross(out.positions[out.indices[t + 1]] - a, out.positions[out.indices[t + 2]] - a);
      for (int k = 0; k < 3; ++k) out.normals[out.indices[t + std::size_t(k)]] += n;
    }
    for (glm::vec3& n : out.normals) {
      const float length = glm::length(n);
      n = length > 0.0f ? n / length : glm::vec3(0.0f, 1.0f, 0.0f);
    }
  }

  if (primitive.material >= 0 && std::size_t(primitive.material) >= gltf_.materials.size()) {
    return error(element, "material " + std::to_string(primitive.material) + " out of range (" +
                              std::to_string(gltf_.materials.size()) + " materials)");
  }
  out.material = primitive.material;
  return Ok{};
}

Status Loader::build_meshes(Model& model) {
  for (int m : mesh_order_) {
    const tinygltf::Mesh& mesh = gltf_.meshes[std::size_t(m)];
    Mesh out;
    out.name = mesh.name.empty() ? "mesh_" + std::to_string(m) : mesh.name;
    for (std::size_t p = 0; p < mesh.primitives.size(); ++p) {
      const int mode = mesh.primitives[p].mode;
      if (!draws_triangles(mode)) {
        warn("meshes[" + std::to_string(m) + "].primitives[" + std::to_string(p) + "]",
             "mode " + std::to_string(mode) + " draws no triangles; skipped");
        continue;
      }
      Primitive primitive;
      if (auto ok = build_primitive(m, int(p), primitive); !ok) return ok.error();
      out.primitives.push_back(std::move(primitive));
    }
    if (out.primitives.empty()) {
      warn("meshes[" + std::to_string(m) + "]" + quoted_name(mesh.name), "no triangle primitives; skipped");
      continue;
    }
    model.meshes.push_back(std::move(out));
  }
  if (model.meshes.empty()) return Error{file_ + ": no skinned triangle mesh"};
  return Ok{};
}

Status Loader::build_clips(Model& model) {
  // Channels on nodes that are not joints, summarised over every clip in one warning.
  std::size_t off_skin_channels = 0;
  std::set<int> off_skin_nodes;
  for (std::size_t a = 0; a < gltf_.animations.size(); ++a) {
    const tinygltf::Animation& animation = gltf_.animations[a];
    const std::string element = "animations[" + std::to_string(a) + "]" + quoted_name(animation.name);
    RawClip clip;
    clip.name = animation.name.empty() ? "animation_" + std::to_string(a) : animation.name;
    std::set<std::pair<int, int>> targets;
    bool warned_weights = false;
    for (std::size_t c = 0; c < animation.channels.size(); ++c) {
      const tinygltf::AnimationChannel& channel = animation.channels[c];
      const std::string where = "animations[" + std::to_string(a) + "].channels[" + std::to_string(c) + "]";
      if (channel.sampler < 0 || std::size_t(channel.sampler) >= animation.samplers.size()) {
        return error(where, "sampler " + std::to_string(channel.sampler) + " out of range (" +
                                std::to_string(animation.samplers.size()) + " samplers)");
      }
      if (channel.target_node < 0) {
        warn(where, "has no target node; ignored");
        continue;
      }
      if (std::size_t(channel.target_node) >= gltf_.nodes.size()) {
        return error(where, "target node " + std::to_string(channel.target_node) + " out of range (" +
                                std::to_string(gltf_.nodes.size()) + " nodes)");
      }
      ChannelTarget target;
      int components = 3;
      if (channel.target_path == "translation") {
        target = ChannelTarget::translation;
      } else if (channel.target_path == "rotation") {
        target = ChannelTarget::rotation;
        components = 4;
      } else if (channel.target_path == "scale") {
        target = ChannelTarget::scale;
      } else if (channel.target_path == "weights") {
        if (!warned_weights) warn(element, "morph target weights are ignored");
        warned_weights = true;
        continue;
      } else {
        return error(where + ".target.path", "unknown path \"" + channel.target_path + "\"");
      }
      const int joint = joint_of_node_[std::size_t(channel.target_node)];
      if (joint < 0) {
        ++off_skin_channels;
        off_skin_nodes.insert(channel.target_node);
        continue;
      }
      if (!targets.insert({joint, int(target)}).second) {
        warn(where, "a second channel for the same joint and path; ignored");
        continue;
      }

      const tinygltf::AnimationSampler& sampler = animation.samplers[std::size_t(channel.sampler)];
      const std::string sampler_where =
          "animations[" + std::to_string(a) + "].samplers[" + std::to_string(channel.sampler) + "]";
      RawChannel out;
      out.joint = joint;
      out.target = target;
      if (sampler.interpolation == "LINEAR" || sampler.interpolation.empty()) {
        out.interpolation = Interpolation::linear;
      } else if (sampler.interpolation == "STEP") {
        out.interpolation = Interpolation::step;
      } else if (sampler.interpolation == "CUBICSPLINE") {
        out.interpolation = Interpolation::cubic_spline;
      } else {
        return error(sampler_where + ".interpolation",
                     "unknown interpolation \"" + sampler.interpolation + "\"");
      }
      auto times = read_floats(sampler.input, sampler_where + ".input", {TINYGLTF_TYPE_SCALAR},
                               {TINYGLTF_COMPONENT_TYPE_FLOAT});
      if (!times) return times.error();
      if (times->empty()) return error(sampler_where + ".input", "no keys");
      if (times->size() > limits::max_clip_keys) {
        return error(sampler_where + ".input", std::to_string(times->size()) + " keys exceeds the limit of " +
                                                   std::to_string(limits::max_clip_keys));
      }
      if (times->back() > limits::max_clip_duration) {
        return error(sampler_where + ".input", "last key at " + seconds_text(times->back()) +
                                                   " exceeds the limit of " +
                                                   seconds_text(limits::max_clip_duration) + " a clip");
      }
      for (std::size_t k = 0; k < times->size(); ++k) {
        if ((*times)[k] < 0.0f)
          return error(sampler_where + ".input", "negative time at key " + std::to_string(k));
        if (k > 0 && !((*times)[k] > (*times)[k - 1])) {
          return error(sampler_where + ".input", "times do not increase at key " + std::to_string(k));
        }
      }
      std::initializer_list<int> output_types = {TINYGLTF_COMPONENT_TYPE_FLOAT};
      std::initializer_list<int> rotation_types = {
          TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
          TINYGLTF_COMPONENT_TYPE_SHORT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT};
      auto values = read_floats(sampler.output, sampler_where + ".output",
                                {components == 4 ? TINYGLTF_TYPE_VEC4 : TINYGLTF_TYPE_VEC3},
                                components == 4 ? rotation_types : output_types);
      if (!values) return values.error();
      const std::size_t per_key = out.interpolation == Interpolation::cubic_spline ? 3 : 1;
      if (values->size() != times->size() * per_key * std::size_t(components)) {
        return error(sampler_where + ".output", std::to_string(values->size() / std::size_t(components)) +
                                                    " values for " + std::to_string(times->size()) +
                                                    " keys (" + std::to_string(times->size() * per_key) +
                                                    " expected)");
      }
      out.times = std::move(*times);
      out.values = std::move(*values);
      const std::size_t keys = out.times.size();
      const glm::mat4& fold = fold_[std::size_t(joint)];
      const Transform fold_parts = decompose(fold).transform;
      for (std::size_t k = 0; k < keys; ++k) {
        for (std::size_t part = 0; part < per_key; ++part) {
          float* v = out.values.data() + (k * per_key + part) * std::size_t(components);
          // Value (not tangent) quaternions are normalised; a cubic key stores in, value, out.
          const bool is_value = per_key == 1 || part == 1;
          if (target == ChannelTarget::rotation && is_value) {
            glm::quat q(v[3], v[0], v[1], v[2]);
            const float length = glm::length(q);
            if (length <= 0.0f)
              return error(sampler_where + ".output", "zero quaternion at key " + std::to_string(k));
            if (std::abs(length - 1.0f) > 1e-5f) {
              q /= length;
              v[0] = q.x, v[1] = q.y, v[2] = q.z, v[3] = q.w;
            }
          }
          if (folded_[std::size_t(joint)]) {
            // The joint's keys are relative to the folded nodes above it: bring them into its new
            // parent's space (exact for folded transforms without non-uniform scale).
            if (target == ChannelTarget::translation) {
              glm::vec3 t(v[0], v[1], v[2]);
              t = is_value ? glm::vec3(fold * glm::vec4(t, 1.0f)) : glm::mat3(fold) * t;
              v[0] = t.x, v[1] = t.y, v[2] = t.z;
            } else if (target == ChannelTarget::rotation) {
              glm::quat q = fold_parts.rotation * glm::quat(v[3], v[0], v[1], v[2]);
              v[0] = q.x, v[1] = q.y, v[2] = q.z, v[3] = q.w;
            } else {
              for (int i = 0; i < 3; ++i) v[i] *= fold_parts.scale[i];
            }
          }
        }
      }
      clip.duration = std::max(clip.duration, out.times.back());
      clip.channels.push_back(std::move(out));
    }
    if (clip.channels.empty()) {
      warn(element, "no channel animates a joint; skipped");
      continue;
    }
    // save_glb records the clip's own length (a loop may end after its last key).
    const tinygltf::Value& duration = member(animation.extras, "duration");
    if (duration.IsNumber() && duration.GetNumberAsDouble() >= clip.duration &&
        std::isfinite(duration.GetNumberAsDouble())) {
      if (duration.GetNumberAsDouble() > double(limits::max_clip_duration)) {
        return error(element + ".extras.duration", seconds_text(duration.GetNumberAsDouble()) +
                                                       " exceeds the limit of " +
                                                       seconds_text(limits::max_clip_duration) + " a clip");
      }
      clip.duration = float(duration.GetNumberAsDouble());
    }
    model.clips.push_back(std::move(clip));
  }
  if (off_skin_channels > 0) {
    std::string nodes;
    std::size_t listed = 0;
    for (const int node : off_skin_nodes) {
      if (listed++ == 3) {
        nodes += " and " + std::to_string(off_skin_nodes.size() - 3) + " more";
        break;
      }
      nodes += (nodes.empty() ? "nodes[" : ", nodes[") + std::to_string(node) + "]" +
               quoted_name(gltf_.nodes[std::size_t(node)].name);
    }
    warnings_.push_back(file_ + ": animations: " + std::to_string(off_skin_channels) + " channel" +
                        (off_skin_channels == 1 ? "" : "s") +
                        " on nodes that are not joints of the skin ignored (" + nodes + ")");
  }
  return Ok{};
}

Result<Model> Loader::run(const std::string& fallback_name) {
  Model model;
  if (auto ok = check_extensions(); !ok) return ok.error();
  if (auto ok = build_hierarchy(); !ok) return ok.error();
  if (auto ok = build_skeleton(model, fallback_name); !ok) return ok.error();
  if (auto ok = build_images(model); !ok) return ok.error();
  if (auto ok = build_materials(model); !ok) return ok.error();
  if (auto ok = build_meshes(model); !ok) return ok.error();
  if (auto ok = build_clips(model); !ok) return ok.error();
  return model;
}

// `folder`: where external URIs resolve; empty for bytes that come from no folder.
Result<Model> load_bytes(std::span<const unsigned char> bytes, const std::string& file,
                         const fs::path& folder, const std::string& fallback_name,
                         std::vector<std::string>& warnings) {
  if (bytes.size() > limits::max_file_bytes) {
    return Error{file + ": " + std::to_string(bytes.size()) + " bytes exceeds the limit of " +
                 mib_text(limits::max_file_bytes)};
  }
  tinygltf::Model gltf;
  tinygltf::TinyGLTF parser;
  ImageContext images;
  images.model = &gltf;
  images.file = file;
  images.warnings = &warnings;
  FsContext files;
  if (!folder.empty()) {
    files.prefix = folder.string();
    if (files.prefix.back() != '/') files.prefix += '/';
  }
  parser.SetImageLoader(&load_image, &images);
  parser.SetFsCallbacks({&fs_file_exists, &fs_expand_path, &fs_read_file, &fs_write_file, &files});
  parser.SetStoreOriginalJSONForExtrasAndExtensions(false);
  std::string err;
  std::string warn;
  const std::string base_dir = folder.empty() ? std::string() : folder.string();
  bool ok = false;
  if (bytes.size() >= 4 && read_u32(bytes, 0) == glb_magic) {
    if (auto problem = check_glb(bytes)) return Error{file + ": " + *problem};
    if (auto problem = check_json(bytes.subspan(20, read_u32(bytes, 12))))
      return Error{file + ": " + *problem};
    ok = parser.LoadBinaryFromMemory(&gltf, &err, &warn, bytes.data(),
                                     static_cast<unsigned int>(bytes.size()), base_dir);
  } else {
    std::size_t start = 0;
    if (bytes.size() >= 3 && bytes[0] == 0xef && bytes[1] == 0xbb && bytes[2] == 0xbf)
      start = 3;  // UTF-8 BOM
    while (start < bytes.size() && std::isspace(bytes[start])) ++start;
    if (start == bytes.size() || bytes[start] != '{') {
      return Error{file + ": not a glTF file (neither GLB nor a JSON object)"};
    }
    if (auto problem = check_json(bytes)) return Error{file + ": " + *problem};
    ok = parser.LoadASCIIFromString(&gltf, &err, &warn, reinterpret_cast<const char*>(bytes.data()),
                                    static_cast<unsigned int>(bytes.size()), base_dir);
  }
  if (!files.refused.empty())
    return Error{file + ": uri \"" + printable(files.refused) + "\": " + files.reason};
  if (!images.fatal.empty()) return Error{images.fatal};
  if (!warn.empty()) {
    std::istringstream lines(warn);
    for (std::string line; std::getline(lines, line);) {
      if (!line.empty()) warnings.push_back(file + ": " + printable(line));
    }
  }
  if (!ok) return Error{file + ": malformed glTF: " + printable(first_line(err))};

  std::uintmax_t input_bytes = bytes.size();
  for (const tinygltf::Buffer& buffer : gltf.buffers) input_bytes += buffer.data.size();
  Loader loader(gltf, file, warnings, input_bytes);
  return loader.run(fallback_name);
}

Result<Model> load(const fs::path& path, std::vector<std::string>& warnings) {
  Result<std::vector<std::uint8_t>> bytes = read_file_bytes(path);
  if (!bytes) return bytes.error();
  const fs::path folder = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  return load_bytes(*bytes, path.string(), folder, path.stem().string(), warnings);
}

}  // namespace

Result<Model> load_gltf(const std::filesystem::path& path, std::vector<std::string>* warnings) {
  std::vector<std::string> local;
  std::vector<std::string>& sink = warnings != nullptr ? *warnings : local;
  try {
    return load(path, sink);
  } catch (const std::exception& exception) {
    // tinygltf and the standard library may throw (bad_alloc on forged sizes, JSON type errors).
    return Error{path.string() + ": " + exception.what()};
  }
}

Result<Model> load_gltf(std::span<const std::uint8_t> bytes, const std::string& name,
                        std::vector<std::string>* warnings) {
  std::vector<std::string> local;
  std::vector<std::string>& sink = warnings != nullptr ? *warnings : local;
  try {
    return load_bytes(bytes, name, fs::path(), fs::path(name).stem().string(), sink);
  } catch (const std::exception& exception) {
    return Error{name + ": " + exception.what()};
  }
}

}  // namespace herd::anim
