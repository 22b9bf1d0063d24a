// Writes the seed corpora of the fuzz targets, small files made by herd itself:
//   make_seeds DIR  ->  DIR/gltf/horse_small.glb, DIR/gltf/horse_small.gltf, DIR/recipe/parade.json,
//                       DIR/cli/COMMAND_N (typical command lines, as cli_fuzz.cpp reads them)
// The horse is the built-in one shrunk: its 48-joint skeleton, the first triangles of its mesh,
// 8² coat and masks, the walk's first keys. Run again only when the writer or the recipe changes.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "herd/anim/gltf.hpp"
#include "herd/anim/horse.hpp"
#include "herd/systems/recipe.hpp"

namespace {

namespace fs = std::filesystem;
using herd::anim::Model;
using herd::anim::Primitive;

constexpr std::size_t kept_triangles = 24;
constexpr std::size_t kept_keys = 3;

void shrink(Model& model) {
  for (auto& mesh : model.meshes) {
    for (Primitive& p : mesh.primitives) {
      std::map<std::uint32_t, std::uint32_t> renumbered;
      Primitive small;
      small.material = p.material;
      for (std::size_t i = 0; i < std::min(p.indices.size(), kept_triangles * 3); ++i) {
        const std::uint32_t old = p.indices[i];
        auto [at, added] = renumbered.emplace(old, std::uint32_t(renumbered.size()));
        if (added) {
          small.positions.push_back(p.positions[old]);
          small.normals.push_back(p.normals[old]);
          small.uvs.push_back(p.uvs[old]);
          small.joints.push_back(p.joints[old]);
          small.weights.push_back(p.weights[old]);
        }
        small.indices.push_back(at->second);
      }
      p = std::move(small);
    }
  }
  for (auto& clip : model.clips) {
    float duration = 0.0f;
    for (auto& channel : clip.channels) {
      const std::size_t keys = std::min(channel.times.size(), kept_keys);
      const std::size_t per_key = channel.values.size() / channel.times.size();
      channel.times.resize(keys);
      channel.values.resize(keys * per_key);
      duration = std::max(duration, channel.times.back());
    }
    clip.duration = duration + 0.01f;
  }
}

std::vector<char> read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<char>(std::istreambuf_iterator<char>(in), {});
}

void write(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), std::streamsize(bytes.size()));
}

std::string base64(const std::vector<char>& bytes, std::size_t from, std::size_t length) {
  static const char* alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < length; i += 3) {
    std::uint32_t chunk = 0;
    for (std::size_t k = 0; k < 3; ++k) {
      chunk = chunk << 8 | (i + k < length ? std::uint8_t(bytes[from + i + k]) : 0u);
    }
    for (std::size_t k = 0; k < 4; ++k) {
      out.push_back(k <= (length - i) ? alphabet[(chunk >> (18 - 6 * k)) & 63] : '=');
    }
  }
  return out;
}

// The same model as a .gltf: the GLB's JSON with its BIN chunk as a data URI.
std::string as_gltf(const std::vector<char>& glb) {
  auto u32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    for (int i = 3; i >= 0; --i) v = v << 8 | std::uint8_t(glb[at + std::size_t(i)]);
    return v;
  };
  const std::uint32_t json_length = u32(12);
  nlohmann::json json = nlohmann::json::parse(glb.begin() + 20, glb.begin() + 20 + json_length);
  const std::size_t bin_at = 20 + json_length;
  json["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64(glb, bin_at + 8, u32(bin_at));
  return json.dump();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_seeds DIR\n");
    return 2;
  }
  const fs::path dir = argv[1];
  fs::create_directories(dir / "gltf");
  fs::create_directories(dir / "recipe");
  Model horse = herd::anim::build_horse(8);
  shrink(horse);
  const fs::path glb = dir / "gltf" / "horse_small.glb";
  if (auto saved = herd::anim::save_glb(horse, glb); !saved) {
    std::fprintf(stderr, "make_seeds: %s\n", saved.error().message.c_str());
    return 1;
  }
  write(dir / "gltf" / "horse_small.gltf", as_gltf(read(glb)));
  write(dir / "recipe" / "parade.json", std::string(herd::systems::builtin_recipe_json()));

  // The command's index in the table, then its arguments, each ended by a NUL byte.
  fs::create_directories(dir / "cli");
  const std::vector<std::vector<std::string>> lines = {
      {"parade", "--headless", "--horses", "9", "--seed", "2", "--frames", "1", "--out", "frames"},
      {"parade", "--size", "1280x720", "--texture-size", "512", "--mask-scale", "2", "--time-scale", "1.5"},
      {"vary", "--count", "4", "--seed", "7", "--texture-size", "256", "--out", "coats"},
      {"soak", "--seconds", "10", "--horses", "9", "--recycle-rate", "6", "--out", "soak"},
      {"horse", "--out", "horse.glb"},
      {"info", "horse.glb", "--json"},
  };
  const auto all = herd::cli::commands();
  std::map<std::string, int> written;
  for (const auto& line : lines) {
    std::size_t index = 0;
    while (index < all.size() && all[index].name != line[0]) ++index;
    if (index == all.size()) continue;
    std::string bytes(1, char(index));
    for (std::size_t i = 1; i < line.size(); ++i) bytes += line[i] + '\0';
    write(dir / "cli" / (line[0] + "_" + std::to_string(written[line[0]]++)), bytes);
  }
  return 0;
}
