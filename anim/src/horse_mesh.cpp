// The built-in horse's mesh: generalised cylinders swept along the body, neck, head, legs and
// tail, each with shaped cross-sections whose radii follow a horse's anatomy. Parts overlap
// into one another (the legs and neck grow out of the barrel), so the surface reads closed.
// Every sweep is one UV chart (cylindrical unwrap, seam on its least visible side), packed into
// the atlas by shelves; skin weights come from the bone chain of the part that made a vertex.
#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <functional>
#include <numbers>
#include <string_view>

#include "herd/anim/horse.hpp"
#include "horse_internal.hpp"

namespace herd::anim {

std::string_view horse_part_name(HorsePart part) {
  static constexpr std::array<std::string_view, horse_part_count> names = {
      "body", "belly", "neck",      "mane",      "head", "muzzle",
      "eye",  "ear",   "leg_upper", "leg_lower", "hoof", "tail"};
  const auto index = static_cast<std::size_t>(part);
  assert(index < names.size() && "horse_part_name: not a HorsePart");
  return names[index];
}

namespace {

constexpr float pi = std::numbers::pi_v<float>;
constexpr int atlas_size = 1024;
constexpr float atlas_gap_px = 14.0f;  // the contract asks for 8 px between charts; keep slack
constexpr float atlas_border_px = 6.0f;
// The legs are long thin charts, their lower halves mostly the dark points: at 5 % fewer texels
// a metre they leave the body and head their density in the atlas (the atlas packs every chart
// at one common scale, which the longer, sloped pasterns had lowered by 1 %).
constexpr float leg_texel_scale = 0.95f;

/// One cross-section key: centre, half-width along x, half-heights toward the frame's up and down
/// sides, superellipse exponent (2 = ellipse, more = boxier). Zero radii close the end in a pole.
struct Key {
  glm::vec3 c;
  float rx;
  float up;
  float down;
  float power = 2.0f;
};

/// What a vertex's part label, weights, hair direction and shape tweaks are computed from.
struct VertexContext {
  float a = 0.0f;      // 0..1 along the sweep
  float theta = 0.0f;  // angle around the ring, 0 toward +x (frame side), pi/2 toward the frame's up
  glm::vec3 center{0.0f};
  glm::vec3 tangent{0.0f, 0.0f, 1.0f};
  glm::vec3 up{0.0f, 1.0f, 0.0f};
  glm::vec3 position{0.0f};
  [[nodiscard]] float up_amount() const { return std::sin(theta); }
};

struct Influence {
  int joint;
  float weight;
};
using Influences = std::vector<Influence>;

struct Sweep {
  std::string_view name;
  std::vector<Key> keys;
  int rings = 16;
  int segments = 16;
  float seam = -0.5f * pi;  // the frame's down side
  float texel_scale = 1.0f;
  glm::vec3 axis{0.0f};  // nonzero: every ring is perpendicular to it (flat hoof soles)
  std::function<HorsePart(const VertexContext&)> part;
  std::function<void(const VertexContext&, Influences&)> weights;
  std::function<glm::vec3(const VertexContext&)> hair;                // model-space direction
  std::function<glm::vec3(const VertexContext&)> displace = nullptr;  // optional offset
};

float smoothstep(float e0, float e1, float x) {
  const float t = std::clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
  return t * t * (3.0f - 2.0f * t);
}

// 1 inside [b, c], 0 outside [a, d], smooth in between.
float bump(float x, float a, float b, float c, float d) {
  return smoothstep(a, b, x) * (1.0f - smoothstep(c, d, x));
}

// Tangent at a key for monotone cubic Hermite interpolation: zero at local extrema and limited
// so the curve never overshoots its keys (a hoof sole stays flat, a cap stays closed).
float monotone_tangent(float before, float at, float after) {
  const float d0 = at - before;
  const float d1 = after - at;
  if (d0 * d1 <= 0.0f) return 0.0f;
  const float m = 0.5f * (d0 + d1);
  const float limit = 3.0f * std::min(std::abs(d0), std::abs(d1));
  return std::copysign(std::min(std::abs(m), limit), m);
}

float hermite(float p0, float p1, float p2, float p3, float t) {
  const float m1 = monotone_tangent(p0, p1, p2);
  const float m2 = monotone_tangent(p1, p2, p3);
  const float t2 = t * t;
  const float t3 = t2 * t;
  return (2.0f * t3 - 3.0f * t2 + 1.0f) * p1 + (t3 - 2.0f * t2 + t) * m1 + (-2.0f * t3 + 3.0f * t2) * p2 +
         (t3 - t2) * m2;
}

glm::vec3 hermite(glm::vec3 p0, glm::vec3 p1, glm::vec3 p2, glm::vec3 p3, float t) {
  return {hermite(p0.x, p1.x, p2.x, p3.x, t), hermite(p0.y, p1.y, p2.y, p3.y, t),
          hermite(p0.z, p1.z, p2.z, p3.z, t)};
}

/// A sweep's keys as a smooth profile, parametrised 0..1 by "profile length" (centre travel plus
/// radius change), so rings crowd where the shape changes fastest, caps included. Between keys
/// it is a monotone cubic, so it never overshoots them.
class Profile {
 public:
  explicit Profile(const std::vector<Key>& keys) : keys_(keys) {
    assert(keys_.size() >= 2 && "a sweep needs at least two keys");
    cumulative_.push_back(0.0f);
    for (std::size_t k = 1; k < keys_.size(); ++k) {
      const Key& p = keys_[k - 1];
      const Key& q = keys_[k];
      const float dr = ((q.rx + q.up + q.down) - (p.rx + p.up + p.down)) / 3.0f;
      cumulative_.push_back(cumulative_.back() + std::sqrt(glm::dot(q.c - p.c, q.c - p.c) + dr * dr) + 1e-6f);
    }
  }

  [[nodiscard]] Key at(float a) const {
    const float target = std::clamp(a, 0.0f, 1.0f) * cumulative_.back();
    std::size_t k = 1;
    while (k + 1 < cumulative_.size() && cumulative_[k] < target) ++k;
    const float t = (target - cumulative_[k - 1]) / (cumulative_[k] - cumulative_[k - 1]);
    const Key& k1 = keys_[k - 1];
    const Key& k2 = keys_[k];
    const Key k0 = k >= 2 ? keys_[k - 2] : extend(k1, k2);
    const Key k3 = k + 1 < keys_.size() ? keys_[k + 1] : extend(k2, k1);
    Key out;
    out.c = hermite(k0.c, k1.c, k2.c, k3.c, t);
    out.rx = std::max(0.0f, hermite(k0.rx, k1.rx, k2.rx, k3.rx, t));
    out.up = std::max(0.0f, hermite(k0.up, k1.up, k2.up, k3.up, t));
    out.down = std::max(0.0f, hermite(k0.down, k1.down, k2.down, k3.down, t));
    out.power = k1.power + (k2.power - k1.power) * t;
    return out;
  }

  [[nodiscard]] static bool is_pole(const Key& k) { return std::max({k.rx, k.up, k.down}) < 1e-6f; }

 private:
  // A phantom key beyond an end that continues the end interval's slope.
  static Key extend(const Key& end, const Key& inner) {
    return Key{2.0f * end.c - inner.c, 2.0f * end.rx - inner.rx, 2.0f * end.up - inner.up,
               2.0f * end.down - inner.down, end.power};
  }
  std::vector<Key> keys_;
  std::vector<float> cumulative_;
};

glm::vec3 frame_up(glm::vec3 tangent) {
  glm::vec3 up = glm::cross(tangent, glm::vec3(1.0f, 0.0f, 0.0f));
  const float len = glm::length(up);
  assert(len > 1e-4f && "sweep axes must not run along x");
  return up / len;
}

float super(float c, float power) { return std::copysign(std::pow(std::abs(c), 2.0f / power), c); }

glm::vec3 ring_point(const Key& k, glm::vec3 up, glm::vec3 side, float theta) {
  const float c = super(std::cos(theta), k.power);
  const float s = super(std::sin(theta), k.power);
  return k.c + side * (k.rx * c) + up * ((s > 0.0f ? k.up : k.down) * s);
}

/// A sampled sweep before it joins the mesh: grid of rings (a pole ring holds one vertex).
struct SweepGrid {
  std::vector<Key> rings;
  std::vector<glm::vec3> tangents;
  std::vector<float> a;
};

SweepGrid sample_profile(const Sweep& sweep) {
  const Profile profile(sweep.keys);
  SweepGrid grid;
  for (int i = 0; i < sweep.rings; ++i) {
    const float a = static_cast<float>(i) / static_cast<float>(sweep.rings - 1);
    grid.a.push_back(a);
    grid.rings.push_back(profile.at(a));
  }
  const int n = sweep.rings;
  grid.tangents.resize(n);
  for (int i = 0; i < n; ++i) {
    const glm::vec3 d = grid.rings[std::min(i + 1, n - 1)].c - grid.rings[std::max(i - 1, 0)].c;
    grid.tangents[i] = glm::length(d) > 1e-6f ? glm::normalize(d) : glm::vec3(0.0f);
  }
  if (glm::length(sweep.axis) > 0.0f) {
    std::fill(grid.tangents.begin(), grid.tangents.end(), glm::normalize(sweep.axis));
    return grid;
  }
  // Rings that share a centre (a flat hoof sole) keep the axis of their neighbours.
  for (int i = 1; i < n; ++i)
    if (glm::length(grid.tangents[i]) == 0.0f) grid.tangents[i] = grid.tangents[i - 1];
  for (int i = n - 2; i >= 0; --i)
    if (glm::length(grid.tangents[i]) == 0.0f) grid.tangents[i] = grid.tangents[i + 1];
  return grid;
}

/// Surface point of a sweep at (a, theta): for landmarks and for parts laid onto other parts.
glm::vec3 surface_point(const Sweep& sweep, float a, float theta) {
  const Profile profile(sweep.keys);
  const float da = 1e-3f;
  const Key k = profile.at(a);
  const glm::vec3 t =
      glm::length(sweep.axis) > 0.0f
          ? glm::normalize(sweep.axis)
          : glm::normalize(profile.at(std::min(a + da, 1.0f)).c - profile.at(std::max(a - da, 0.0f)).c);
  const glm::vec3 up = frame_up(t);
  return ring_point(k, up, glm::cross(up, t), theta);
}

/// The mesh under construction, plus what each vertex's chart and sweep needs later.
struct Builder {
  Primitive mesh;
  std::vector<HorsePart> parts;
  std::vector<glm::vec2> hair_uv;
  std::vector<ChartSize> chart_sizes;
  std::vector<int> vertex_chart;
};

std::pair<std::array<std::uint16_t, 4>, glm::vec4> finish_weights(Influences influences) {
  std::sort(influences.begin(), influences.end(),
            [](const Influence& x, const Influence& y) { return x.joint < y.joint; });
  Influences merged;
  for (const Influence& in : influences) {
    if (in.weight <= 0.0f) continue;
    if (!merged.empty() && merged.back().joint == in.joint) {
      merged.back().weight += in.weight;
    } else {
      merged.push_back(in);
    }
  }
  std::stable_sort(merged.begin(), merged.end(),
                   [](const Influence& x, const Influence& y) { return x.weight > y.weight; });
  if (merged.size() > 4) merged.resize(4);
  // Influences under 1 % only add noise to the palette blend; drop them before normalising.
  float strongest = merged.empty() ? 0.0f : merged.front().weight;
  std::erase_if(merged, [&](const Influence& in) { return in.weight < 0.01f * strongest; });
  assert(!merged.empty() && "every horse vertex needs a bone");
  float total = 0.0f;
  for (const Influence& in : merged) total += in.weight;
  std::array<std::uint16_t, 4> joints{0, 0, 0, 0};
  glm::vec4 weights(0.0f);
  float assigned = 0.0f;
  for (std::size_t i = 0; i < merged.size(); ++i) {
    joints[i] = static_cast<std::uint16_t>(merged[i].joint);
    // The last weight takes the remainder so the four sum to 1 in float arithmetic.
    weights[static_cast<int>(i)] = i + 1 == merged.size() ? 1.0f - assigned : merged[i].weight / total;
    assigned += weights[static_cast<int>(i)];
  }
  return {joints, weights};
}

void add_sweep(Builder& b, const Sweep& sweep) {
  const SweepGrid grid = sample_profile(sweep);
  const int n = sweep.rings;
  const int m = sweep.segments;
  const int chart = static_cast<int>(b.chart_sizes.size());
  const auto first_vertex = static_cast<std::uint32_t>(b.mesh.positions.size());

  // Grid positions (pole rings repeat their single point) and per-vertex context.
  std::vector<VertexContext> ctx(static_cast<std::size_t>(n) * (m + 1));
  std::vector<bool> pole(n, false);
  for (int i = 0; i < n; ++i) {
    pole[i] = Profile::is_pole(grid.rings[i]);
    assert((!pole[i] || i == 0 || i == n - 1) && "only a sweep's end rings may be poles");
    const glm::vec3 up = frame_up(grid.tangents[i]);
    const glm::vec3 side = glm::cross(up, grid.tangents[i]);
    for (int j = 0; j <= m; ++j) {
      VertexContext& c = ctx[static_cast<std::size_t>(i) * (m + 1) + j];
      c.a = grid.a[i];
      c.theta = sweep.seam + 2.0f * pi * static_cast<float>(j) / static_cast<float>(m);
      c.center = grid.rings[i].c;
      c.tangent = grid.tangents[i];
      c.up = up;
      c.position = ring_point(grid.rings[i], up, side, c.theta);
      if (sweep.displace) c.position += sweep.displace(c);
      // Nothing reaches below the ground the soles stand on.
      c.position.y = std::max(c.position.y, 0.0f);
    }
  }
  auto at = [&](int i, int j) -> VertexContext& { return ctx[static_cast<std::size_t>(i) * (m + 1) + j]; };

  // Local UVs: rows at the mean surface distance between rings, each ring unrolled by arc length
  // about the chart's centre line (less stretch than a plain angle-to-u map where radii shrink).
  std::vector<float> row_v(n, 0.0f);
  for (int i = 1; i < n; ++i) {
    float d = 0.0f;
    for (int j = 0; j < m; ++j) d += glm::length(at(i, j).position - at(i - 1, j).position);
    row_v[i] = row_v[i - 1] + d / static_cast<float>(m);
  }
  std::vector<glm::vec2> local_uv(ctx.size());
  float width = 0.0f;
  for (int i = 0; i < n; ++i) {
    std::vector<float> s(m + 1, 0.0f);
    for (int j = 1; j <= m; ++j) s[j] = s[j - 1] + glm::length(at(i, j).position - at(i, j - 1).position);
    width = std::max(width, s[m]);
    for (int j = 0; j <= m; ++j)
      local_uv[static_cast<std::size_t>(i) * (m + 1) + j] = {s[j] - 0.5f * s[m], row_v[i]};
  }
  for (glm::vec2& uv : local_uv) uv.x += 0.5f * width;
  b.chart_sizes.push_back({width * sweep.texel_scale, row_v[n - 1] * sweep.texel_scale});

  // Vertices: one per pole ring, m + 1 per ring otherwise (the seam column is duplicated).
  std::vector<std::uint32_t> vid(ctx.size());
  std::vector<std::uint32_t> topo(ctx.size());  // seam-merged ids for smooth normals
  std::uint32_t next = first_vertex;
  std::uint32_t next_topo = 0;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j <= m; ++j) {
      const std::size_t g = static_cast<std::size_t>(i) * (m + 1) + j;
      if (pole[i] && j > 0) {
        vid[g] = vid[static_cast<std::size_t>(i) * (m + 1)];
        topo[g] = topo[static_cast<std::size_t>(i) * (m + 1)];
        continue;
      }
      if (j == m) {
        topo[g] = topo[static_cast<std::size_t>(i) * (m + 1)];
      } else {
        topo[g] = next_topo++;
      }
      vid[g] = next++;
      const VertexContext& c = ctx[g];
      glm::vec2 uv = local_uv[g];
      if (pole[i]) uv.x = 0.5f * width;
      b.mesh.positions.push_back(c.position);
      b.mesh.uvs.push_back(uv * sweep.texel_scale);  // chart-local until packed
      b.parts.push_back(sweep.part(c));
      b.vertex_chart.push_back(chart);
      Influences influences;
      sweep.weights(c, influences);
      const auto [joints, weights] = finish_weights(std::move(influences));
      b.mesh.joints.push_back(joints);
      b.mesh.weights.push_back(weights);
    }
  }

  // Triangles, counter-clockwise seen from outside; the pole side of a quad collapses.
  std::vector<glm::vec3> topo_normal(next_topo, glm::vec3(0.0f));
  for (int i = 0; i + 1 < n; ++i) {
    for (int j = 0; j < m; ++j) {
      const std::size_t a = static_cast<std::size_t>(i) * (m + 1) + j;
      const std::size_t bq = a + 1;
      const std::size_t c = a + (m + 1);
      const std::size_t d = c + 1;
      std::array<std::array<std::size_t, 3>, 2> tris{{{a, bq, c}, {bq, d, c}}};
      for (int t = 0; t < 2; ++t) {
        if (t == 0 && pole[i]) continue;
        if (t == 1 && pole[i + 1]) continue;
        const auto& tri = tris[t];
        const glm::vec3 face = glm::cross(ctx[tri[1]].position - ctx[tri[0]].position,
                                          ctx[tri[2]].position - ctx[tri[0]].position);
        for (const std::size_t g : tri) {
          b.mesh.indices.push_back(vid[g]);
          topo_normal[topo[g]] += face;
        }
      }
    }
  }
  b.mesh.normals.resize(b.mesh.positions.size());
  for (std::size_t g = 0; g < ctx.size(); ++g) {
    const glm::vec3 nrm = topo_normal[topo[g]];
    b.mesh.normals[vid[g]] = glm::length(nrm) > 0.0f ? glm::normalize(nrm) : ctx[g].tangent;
  }
  assert(b.mesh.normals.size() == b.mesh.positions.size() && "one normal per vertex");

  // Hair direction in chart space: the model-space direction expressed in the grid's two tangent
  // directions, then carried to UV by the same combination of UV differences.
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j <= m; ++j) {
      if (pole[i] && j > 0) continue;
      const std::size_t g = static_cast<std::size_t>(i) * (m + 1) + j;
      const int i0 = std::max(i - 1, 0);
      const int i1 = std::min(i + 1, n - 1);
      const int j0 = std::max(j - 1, 0);
      const int j1 = std::min(j + 1, m);
      const glm::vec3 ei = at(i1, j).position - at(i0, j).position;
      const glm::vec3 ej = at(i, j1).position - at(i, j0).position;
      const glm::vec2 fi = local_uv[static_cast<std::size_t>(i1) * (m + 1) + j] -
                           local_uv[static_cast<std::size_t>(i0) * (m + 1) + j];
      const glm::vec2 fj = local_uv[static_cast<std::size_t>(i) * (m + 1) + j1] -
                           local_uv[static_cast<std::size_t>(i) * (m + 1) + j0];
      const glm::vec3 h = sweep.hair(ctx[g]);
      const float g11 = glm::dot(ei, ei);
      const float g12 = glm::dot(ei, ej);
      const float g22 = glm::dot(ej, ej);
      const float det = g11 * g22 - g12 * g12;
      glm::vec2 dir(0.0f, 1.0f);
      if (det > 1e-12f) {
        const float alpha = (g22 * glm::dot(ei, h) - g12 * glm::dot(ej, h)) / det;
        const float beta = (g11 * glm::dot(ej, h) - g12 * glm::dot(ei, h)) / det;
        const glm::vec2 d = alpha * fi + beta * fj;
        if (glm::length(d) > 1e-9f) dir = glm::normalize(d);
      }
      b.hair_uv.push_back(dir);
    }
  }
  assert(b.hair_uv.size() == b.mesh.positions.size() && "one hair direction per vertex");
}

// ---- Weights -------------------------------------------------------------------------------

/// Bones along a scalar coordinate s: bone k owns s in [bounds[k-1], bounds[k]], blended over
/// ±blend[k] around each boundary.
struct Chain {
  std::vector<int> bones;
  std::vector<float> bounds;  // bones.size() - 1 increasing boundaries
  std::vector<float> blend;   // half-width of each boundary's blend
};

void chain_weights(const Chain& chain, float s, float scale, Influences& out) {
  const std::size_t n = chain.bones.size();
  std::vector<float> step(n + 1, 0.0f);  // step[k]: how far s is past boundary k-1
  step[0] = 1.0f;
  for (std::size_t k = 1; k < n; ++k)
    step[k] =
        smoothstep(chain.bounds[k - 1] - chain.blend[k - 1], chain.bounds[k - 1] + chain.blend[k - 1], s);
  step[n] = 0.0f;
  for (std::size_t k = 0; k < n; ++k) {
    const float w = std::max(0.0f, step[k] - step[k + 1]);
    if (w > 0.0f) out.push_back({chain.bones[k], w * scale});
  }
}

/// Arc-length coordinate of the point on a polyline nearest to p.
float polyline_coordinate(std::span<const glm::vec3> points, glm::vec3 p) {
  float best = 1e30f;
  float coordinate = 0.0f;
  float start = 0.0f;
  for (std::size_t k = 0; k + 1 < points.size(); ++k) {
    const glm::vec3 d = points[k + 1] - points[k];
    const float len = glm::length(d);
    const float t = std::clamp(glm::dot(p - points[k], d) / (len * len), 0.0f, 1.0f);
    const float dist = glm::length(points[k] + t * d - p);
    if (dist < best) {
      best = dist;
      coordinate = start + t * len;
    }
    start += len;
  }
  return coordinate;
}

/// Chain whose boundaries are the polyline's interior points' arc-length coordinates; each
/// boundary blends over at most 45 % of the shorter bone beside it.
Chain polyline_chain(std::vector<int> bones, std::span<const glm::vec3> points, float blend) {
  assert(points.size() == bones.size() + 1 && "a polyline chain has one point more than bones");
  Chain chain;
  chain.bones = std::move(bones);
  float s = 0.0f;
  for (std::size_t k = 1; k + 1 < points.size(); ++k) {
    const float before = glm::length(points[k] - points[k - 1]);
    const float after = glm::length(points[k + 1] - points[k]);
    s += before;
    chain.bounds.push_back(s);
    chain.blend.push_back(std::min(blend, 0.45f * std::min(before, after)));
  }
  return chain;
}

glm::vec3 joint(int j) { return horse_joint_position(j); }

// ---- The parts -----------------------------------------------------------------------------

glm::vec3 mirror(glm::vec3 p, float sign) { return {p.x * sign, p.y, p.z}; }

Sweep body_sweep() {
  Sweep s;
  s.name = "body";
  s.rings = 76;
  s.segments = 60;
  // z, top line, bottom line, half-width: a 1.6 m horse's croup, loin, barrel, withers and chest.
  struct Row {
    float z, top, bottom, half_width, power;
  };
  const std::array<Row, 15> rows = {{
      {-0.965f, 1.37f, 1.37f, 0.0f, 2.0f},
      {-0.957f, 1.45f, 1.22f, 0.09f, 2.0f},
      {-0.93f, 1.52f, 1.09f, 0.17f, 2.2f},
      {-0.86f, 1.565f, 1.0f, 0.215f, 2.3f},
      {-0.74f, 1.58f, 1.00f, 0.245f, 2.4f},
      {-0.58f, 1.585f, 0.99f, 0.26f, 2.4f},
      {-0.42f, 1.57f, 0.97f, 0.275f, 2.4f},
      {-0.24f, 1.545f, 0.91f, 0.30f, 2.15f},
      {-0.04f, 1.535f, 0.87f, 0.31f, 2.1f},
      {0.16f, 1.55f, 0.855f, 0.305f, 2.15f},
      {0.36f, 1.595f, 0.865f, 0.28f, 2.2f},
      {0.52f, 1.605f, 0.91f, 0.25f, 2.3f},
      {0.68f, 1.52f, 1.0f, 0.23f, 2.3f},
      {0.80f, 1.42f, 1.09f, 0.19f, 2.2f},
      {0.875f, 1.26f, 1.26f, 0.0f, 2.0f},
  }};
  for (const Row& r : rows) {
    // The barrel is widest above its middle, like an egg with the small end down.
    const float widest = r.bottom + 0.58f * (r.top - r.bottom);
    s.keys.push_back({{0.0f, widest, r.z}, r.half_width, r.top - widest, widest - r.bottom, r.power});
  }
  // The shoulder's muscles over the shoulder blade (withers down to the point of shoulder) and the
  // hindquarter's round mass above the stifle stand out of the barrel's side.
  s.displace = [](const VertexContext& c) {
    const glm::vec3 p = c.position;
    if (glm::length(p - c.center) < 1e-6f) return glm::vec3(0.0f);  // a pole: no side to stand out of
    const glm::vec3 out = glm::normalize(p - c.center);
    glm::vec3 offset(0.0f);
    for (const float side : {1.0f, -1.0f}) {
      const float on_side = smoothstep(0.05f, 0.2f, side * p.x);
      const glm::vec3 a = mirror({0.2f, 1.47f, 0.5f}, side);
      const glm::vec3 b = mirror({0.22f, 1.13f, 0.74f}, side);
      const float t = std::clamp(glm::dot(p - a, b - a) / glm::dot(b - a, b - a), 0.0f, 1.0f);
      const float shoulder = 1.0f - smoothstep(0.04f, 0.15f, glm::length(p - (a + t * (b - a))));
      const float quarter =
          1.0f - smoothstep(0.06f, 0.24f, glm::length(p - mirror({0.22f, 1.25f, -0.64f}, side)));
      offset += out * (on_side * (0.016f * shoulder + 0.02f * quarter));
    }
    return offset;
  };
  s.part = [](const VertexContext& c) {
    const bool under = c.up_amount() < -0.62f && c.position.z > -0.45f && c.position.z < 0.6f;
    return under ? HorsePart::belly : HorsePart::body;
  };
  const Chain spine{{horse_joint::pelvis, horse_joint::spine_1, horse_joint::spine_2, horse_joint::spine_3,
                     horse_joint::chest},
                    {joint(horse_joint::spine_1).z, joint(horse_joint::spine_2).z,
                     joint(horse_joint::spine_3).z, joint(horse_joint::chest).z},
                    {0.11f, 0.11f, 0.09f, 0.09f}};
  s.weights = [spine](const VertexContext& c, Influences& out) {
    const glm::vec3 p = c.position;
    Influences extra;
    // The barrel follows the belly bone (the weight modifier swells it), most at the bottom.
    const float lower = std::clamp((0.45f - c.up_amount()) / 1.1f, 0.0f, 1.0f);
    extra.push_back({horse_joint::belly, 0.85f * lower * bump(p.z, -0.62f, -0.32f, 0.22f, 0.5f)});
    // Skin over the shoulder and the thigh moves with the leg of its own side only.
    for (const float side : {1.0f, -1.0f}) {
      const float on_side = smoothstep(0.03f, 0.15f, side * p.x);
      const glm::vec3 shoulder = mirror({0.2f, 1.05f, 0.64f}, side);
      const glm::vec3 thigh = mirror({0.2f, 1.05f, -0.62f}, side);
      const int humerus = (side > 0.0f ? horse_joint::front_left : horse_joint::front_right) + 1;
      const int femur = side > 0.0f ? horse_joint::hind_left : horse_joint::hind_right;
      extra.push_back(
          {humerus, 0.55f * on_side * (1.0f - smoothstep(0.1f, 0.3f, glm::length(p - shoulder)))});
      extra.push_back({femur, 0.55f * on_side * (1.0f - smoothstep(0.15f, 0.36f, glm::length(p - thigh)))});
    }
    float taken = 0.0f;
    for (const Influence& in : extra) taken += in.weight;
    taken = std::min(taken, 0.9f);
    chain_weights(spine, c.center.z, 1.0f - taken, out);
    for (const Influence& in : extra) out.push_back(in);
  };
  s.hair = [](const VertexContext& c) {
    // Body hair lies backward and a little down toward the belly.
    return glm::normalize(glm::vec3(0.0f, -0.35f * std::cos(c.theta) * std::cos(c.theta), -1.0f));
  };
  return s;
}

Sweep neck_sweep() {
  Sweep s;
  s.name = "neck";
  s.rings = 44;
  s.segments = 44;
  s.keys = {
      {{0.0f, 1.25f, 0.44f}, 0.0f, 0.0f, 0.0f},     {{0.0f, 1.31f, 0.52f}, 0.14f, 0.17f, 0.16f},
      {{0.0f, 1.38f, 0.63f}, 0.16f, 0.25f, 0.23f},  {{0.0f, 1.46f, 0.77f}, 0.18f, 0.255f, 0.235f},
      {{0.0f, 1.58f, 0.93f}, 0.145f, 0.21f, 0.19f}, {{0.0f, 1.70f, 1.07f}, 0.115f, 0.145f, 0.15f},
      {{0.0f, 1.78f, 1.16f}, 0.11f, 0.10f, 0.14f},  {{0.0f, 1.82f, 1.21f}, 0.085f, 0.07f, 0.11f},
      {{0.0f, 1.83f, 1.23f}, 0.0f, 0.0f, 0.0f},
  };
  s.part = [](const VertexContext&) { return HorsePart::neck; };
  const std::array<glm::vec3, 6> points = {glm::vec3(0.0f, 1.30f, 0.45f), joint(horse_joint::neck_1),
                                           joint(horse_joint::neck_2),    joint(horse_joint::neck_3),
                                           joint(horse_joint::head),      glm::vec3(0.0f, 1.86f, 1.28f)};
  const Chain chain = polyline_chain(
      {horse_joint::chest, horse_joint::neck_1, horse_joint::neck_2, horse_joint::neck_3, horse_joint::head},
      points, 0.09f);
  s.weights = [chain, points](const VertexContext& c, Influences& out) {
    chain_weights(chain, polyline_coordinate(points, c.center), 1.0f, out);
  };
  // Neck hair runs from the head toward the shoulders.
  s.hair = [](const VertexContext& c) { return -c.tangent; };
  return s;
}

Sweep head_sweep() {
  Sweep s;
  s.name = "head";
  s.rings = 44;
  s.segments = 44;
  s.texel_scale = 1.5f;  // the face carries the eyes, muzzle and markings
  s.keys = {
      {{0.0f, 1.845f, 1.115f}, 0.0f, 0.0f, 0.0f},      {{0.0f, 1.83f, 1.13f}, 0.07f, 0.05f, 0.06f},
      {{0.0f, 1.79f, 1.165f}, 0.105f, 0.075f, 0.125f}, {{0.0f, 1.72f, 1.22f}, 0.125f, 0.085f, 0.18f},
      {{0.0f, 1.63f, 1.29f}, 0.105f, 0.08f, 0.15f},    {{0.0f, 1.54f, 1.36f}, 0.083f, 0.07f, 0.10f},
      {{0.0f, 1.46f, 1.42f}, 0.068f, 0.064f, 0.078f},  {{0.0f, 1.39f, 1.47f}, 0.08f, 0.068f, 0.085f},
      {{0.0f, 1.34f, 1.505f}, 0.07f, 0.052f, 0.07f},   {{0.0f, 1.315f, 1.525f}, 0.035f, 0.022f, 0.035f},
      {{0.0f, 1.31f, 1.53f}, 0.0f, 0.0f, 0.0f},
  };
  return s;
}

constexpr float eye_a = 0.3f;
constexpr float eye_theta = 0.42f;
constexpr float eye_radius = 0.032f;
constexpr float nostril_radius = 0.022f;

void finish_head(Sweep& s, const HorseLandmarks& marks) {
  s.part = [marks](const VertexContext& c) {
    if (glm::length(c.position - marks.eye_left) < eye_radius * 1.35f ||
        glm::length(c.position - marks.eye_right) < eye_radius * 1.35f)
      return HorsePart::eye;
    return c.a > 0.74f ? HorsePart::muzzle : HorsePart::head;
  };
  s.displace = [marks](const VertexContext& c) {
    // The eyes bulge a little from the side of the skull.
    glm::vec3 offset(0.0f);
    const glm::vec3 p = c.position;
    for (const glm::vec3 eye : {marks.eye_left, marks.eye_right}) {
      const float d = glm::length(p - eye) / eye_radius;
      if (d < 1.0f) {
        const float f = (1.0f - d * d);
        offset += glm::normalize(p - c.center) * (0.011f * f * f);
      }
    }
    // The nostrils open into the muzzle, each under a flared rim.
    for (const glm::vec3 nostril : {marks.nostril_left, marks.nostril_right}) {
      const float d = glm::length(p - nostril) / nostril_radius;
      if (d < 1.6f) {
        const float hollow = d < 1.0f ? (1.0f - d * d) * (1.0f - d * d) : 0.0f;
        const float rim = bump(d, 0.8f, 1.05f, 1.2f, 1.6f);
        offset += glm::normalize(p - c.center) * (0.005f * rim - 0.012f * hollow);
      }
    }
    return offset;
  };
  s.weights = [](const VertexContext& c, Influences& out) {
    const float neck = 0.6f * (1.0f - smoothstep(0.02f, 0.16f, c.a));
    const float muzzle = smoothstep(0.6f, 0.82f, c.a);
    const float jaw = 0.75f * smoothstep(-0.1f, -0.55f, c.up_amount()) * bump(c.a, 0.08f, 0.2f, 0.55f, 0.74f);
    const float head = std::max(0.0f, 1.0f - neck - muzzle - jaw);
    out.push_back({horse_joint::neck_3, neck});
    out.push_back({horse_joint::muzzle, muzzle});
    out.push_back({horse_joint::jaw, jaw});
    out.push_back({horse_joint::head, head});
  };
  s.hair = [](const VertexContext& c) { return c.tangent; };
}

Sweep ear_sweep(float side) {
  Sweep s;
  s.name = side > 0.0f ? "ear_l" : "ear_r";
  s.rings = 18;
  s.segments = 14;
  s.texel_scale = 1.3f;
  s.keys = {
      {mirror({0.045f, 1.80f, 1.165f}, side), 0.0f, 0.0f, 0.0f},
      {mirror({0.052f, 1.83f, 1.17f}, side), 0.03f, 0.022f, 0.022f},
      {mirror({0.062f, 1.88f, 1.18f}, side), 0.036f, 0.024f, 0.022f},
      {mirror({0.074f, 1.94f, 1.19f}, side), 0.031f, 0.02f, 0.018f},
      {mirror({0.084f, 1.99f, 1.197f}, side), 0.018f, 0.012f, 0.011f},
      {mirror({0.09f, 2.02f, 1.2f}, side), 0.0f, 0.0f, 0.0f},
  };
  s.part = [](const VertexContext&) { return HorsePart::ear; };
  const int ear = side > 0.0f ? horse_joint::ear_l : horse_joint::ear_r;
  const glm::vec3 base = joint(ear);
  s.weights = [ear, base](const VertexContext& c, Influences& out) {
    const float w = smoothstep(base.y - 0.045f, base.y + 0.035f, c.center.y);
    out.push_back({ear, w});
    out.push_back({horse_joint::head, 1.0f - w});
  };
  s.hair = [](const VertexContext& c) { return c.tangent; };
  return s;
}

/// Mane: a crest standing on top of the neck, laid along the neck's top line.
Sweep mane_sweep(const Sweep& neck) {
  Sweep s;
  s.name = "mane";
  s.rings = 40;
  s.segments = 16;
  const std::array<float, 7> along = {0.16f, 0.22f, 0.36f, 0.52f, 0.68f, 0.8f, 0.86f};
  const std::array<std::array<float, 3>, 7> radii = {{{0.0f, 0.0f, 0.0f},
                                                      {0.018f, 0.02f, 0.03f},
                                                      {0.024f, 0.04f, 0.04f},
                                                      {0.027f, 0.05f, 0.04f},
                                                      {0.026f, 0.048f, 0.04f},
                                                      {0.022f, 0.038f, 0.035f},
                                                      {0.0f, 0.0f, 0.0f}}};
  for (std::size_t k = 0; k < along.size(); ++k) {
    const glm::vec3 top = surface_point(neck, along[k], 0.5f * pi);
    const glm::vec3 below = surface_point(neck, along[k], -0.5f * pi);
    // Sunk a little into the neck so its base never shows a gap.
    const glm::vec3 inward = glm::normalize(below - top);
    s.keys.push_back({top + inward * 0.015f, radii[k][0], radii[k][1], radii[k][2], 2.0f});
  }
  s.part = [](const VertexContext&) { return HorsePart::mane; };
  const std::array<glm::vec3, 6> points = {glm::vec3(0.0f, 1.30f, 0.45f), joint(horse_joint::neck_1),
                                           joint(horse_joint::neck_2),    joint(horse_joint::neck_3),
                                           joint(horse_joint::head),      glm::vec3(0.0f, 1.86f, 1.28f)};
  // Same chain as the neck under it, through the mane joints that ride on neck_1 and neck_2.
  const Chain chain = polyline_chain(
      {horse_joint::chest, horse_joint::mane_1, horse_joint::mane_2, horse_joint::neck_3, horse_joint::head},
      points, 0.09f);
  s.weights = [chain, points](const VertexContext& c, Influences& out) {
    // Measured from the neck's core under the crest, where the neck's own rings are centred.
    chain_weights(chain, polyline_coordinate(points, c.center - 0.2f * c.up), 1.0f, out);
  };
  // Mane hair grows up and away from the crest.
  s.hair = [](const VertexContext& c) { return c.up; };
  return s;
}

Sweep forelock_sweep(const Sweep& head) {
  Sweep s;
  s.name = "forelock";
  s.rings = 14;
  s.segments = 14;
  s.texel_scale = 1.3f;
  const std::array<float, 5> along = {0.09f, 0.13f, 0.2f, 0.27f, 0.31f};
  const std::array<std::array<float, 3>, 5> radii = {{{0.0f, 0.0f, 0.0f},
                                                      {0.035f, 0.025f, 0.02f},
                                                      {0.045f, 0.016f, 0.015f},
                                                      {0.03f, 0.01f, 0.012f},
                                                      {0.0f, 0.0f, 0.0f}}};
  for (std::size_t k = 0; k < along.size(); ++k) {
    const glm::vec3 front = surface_point(head, along[k], 0.5f * pi);
    s.keys.push_back({front + glm::vec3(0.0f, 0.004f, 0.0f), radii[k][0], radii[k][1], radii[k][2], 2.0f});
  }
  s.part = [](const VertexContext&) { return HorsePart::mane; };
  s.weights = [](const VertexContext& c, Influences& out) {
    const float w = smoothstep(0.0f, 0.35f, c.a);
    out.push_back({horse_joint::forelock, w});
    out.push_back({horse_joint::head, 1.0f - w});
  };
  s.hair = [](const VertexContext& c) { return c.tangent; };
  return s;
}

Sweep front_leg_sweep(float side) {
  Sweep s;
  s.name = side > 0.0f ? "leg_fl" : "leg_fr";
  s.texel_scale = leg_texel_scale;
  s.rings = 80;
  s.segments = 24;
  const float x = horse_front_leg_x;
  // (z, y, x, half-width, front, back): upper arm in the chest, forearm, knee, cannon with the
  // tendons behind it, fetlock, pastern, down into the hoof.
  struct Row {
    float z, y, x, rx, front, back;
  };
  const std::array<Row, 17> rows = {{
      {0.60f, 1.34f, 0.11f, 0.0f, 0.0f, 0.0f},
      {0.60f, 1.27f, 0.12f, 0.06f, 0.08f, 0.08f},
      {0.60f, 1.13f, 0.15f, 0.08f, 0.12f, 0.12f},
      {0.565f, 0.99f, x, 0.08f, 0.10f, 0.105f},
      {0.56f, 0.87f, x, 0.07f, 0.085f, 0.075f},
      {0.565f, 0.72f, x, 0.055f, 0.06f, 0.055f},
      {0.552f, 0.58f, x, 0.043f, 0.041f, 0.04f},
      {0.55f, 0.51f, x, 0.052f, 0.052f, 0.046f},
      {0.549f, 0.46f, x, 0.04f, 0.034f, 0.04f},
      {0.548f, 0.37f, x, 0.03f, 0.022f, 0.042f},
      {0.547f, 0.28f, x, 0.031f, 0.023f, 0.046f},
      {0.545f, 0.22f, x, 0.044f, 0.036f, 0.058f},
      {0.577f, 0.175f, x, 0.037f, 0.03f, 0.04f},
      {0.608f, 0.13f, x, 0.038f, 0.034f, 0.034f},
      {0.632f, 0.095f, x, 0.042f, 0.038f, 0.037f},
      {0.638f, 0.07f, x, 0.03f, 0.028f, 0.028f},
      {0.64f, 0.06f, x, 0.0f, 0.0f, 0.0f},
  }};
  for (const Row& r : rows) s.keys.push_back({{side * r.x, r.y, r.z}, r.rx, r.front, r.back});
  const int base = side > 0.0f ? horse_joint::front_left : horse_joint::front_right;
  const float knee_y = joint(base + 3).y;
  s.part = [knee_y](const VertexContext& c) {
    return c.center.y > knee_y + 0.03f ? HorsePart::leg_upper : HorsePart::leg_lower;
  };
  const Chain chain{
      {base, base + 1, base + 2, base + 3, base + 4, base + 5},
      {-joint(base + 1).y, -joint(base + 2).y, -joint(base + 3).y, -joint(base + 4).y, -joint(base + 5).y},
      {0.07f, 0.07f, 0.055f, 0.045f, 0.025f}};
  s.weights = [chain](const VertexContext& c, Influences& out) {
    chain_weights(chain, -c.center.y, 1.0f, out);
  };
  s.hair = [](const VertexContext& c) { return c.tangent; };
  return s;
}

Sweep hind_leg_sweep(float side) {
  Sweep s;
  s.name = side > 0.0f ? "leg_hl" : "leg_hr";
  s.texel_scale = leg_texel_scale;
  s.rings = 84;
  s.segments = 28;
  const float x = horse_hind_leg_x;
  struct Row {
    float z, y, x, rx, front, back;
  };
  // Thigh inside the hindquarters, stifle in front, gaskin, hock with its point behind, cannon,
  // fetlock, pastern.
  const std::array<Row, 16> rows = {{
      {-0.62f, 1.33f, 0.10f, 0.0f, 0.0f, 0.0f},
      {-0.62f, 1.25f, 0.11f, 0.07f, 0.12f, 0.13f},
      {-0.625f, 1.1f, 0.14f, 0.09f, 0.2f, 0.27f},
      {-0.645f, 0.95f, 0.17f, 0.095f, 0.18f, 0.2f},
      {-0.69f, 0.8f, x, 0.08f, 0.09f, 0.125f},
      {-0.725f, 0.67f, x, 0.052f, 0.052f, 0.07f},
      {-0.742f, 0.575f, x, 0.052f, 0.05f, 0.095f},
      {-0.74f, 0.5f, x, 0.045f, 0.042f, 0.05f},
      {-0.738f, 0.42f, x, 0.033f, 0.027f, 0.046f},
      {-0.736f, 0.29f, x, 0.033f, 0.027f, 0.047f},
      {-0.7345f, 0.22f, x, 0.044f, 0.037f, 0.058f},
      {-0.703f, 0.175f, x, 0.037f, 0.03f, 0.04f},
      {-0.671f, 0.13f, x, 0.038f, 0.034f, 0.034f},
      {-0.647f, 0.095f, x, 0.042f, 0.038f, 0.037f},
      {-0.641f, 0.07f, x, 0.03f, 0.028f, 0.028f},
      {-0.64f, 0.06f, x, 0.0f, 0.0f, 0.0f},
  }};
  for (const Row& r : rows) s.keys.push_back({{side * r.x, r.y, r.z}, r.rx, r.front, r.back});
  const int base = side > 0.0f ? horse_joint::hind_left : horse_joint::hind_right;
  const float hock_y = joint(base + 2).y;
  s.part = [hock_y](const VertexContext& c) {
    return c.center.y > hock_y + 0.03f ? HorsePart::leg_upper : HorsePart::leg_lower;
  };
  const Chain chain{{horse_joint::pelvis, base, base + 1, base + 2, base + 3, base + 4},
                    {-1.24f, -joint(base + 1).y, -joint(base + 2).y, -joint(base + 3).y, -joint(base + 4).y},
                    {0.04f, 0.08f, 0.06f, 0.045f, 0.025f}};
  s.weights = [chain](const VertexContext& c, Influences& out) {
    chain_weights(chain, -c.center.y, 1.0f, out);
  };
  s.hair = [](const VertexContext& c) { return c.tangent; };
  return s;
}

Sweep hoof_sweep(float side, bool front) {
  Sweep s;
  s.name = front ? (side > 0.0f ? "hoof_fl" : "hoof_fr") : (side > 0.0f ? "hoof_hl" : "hoof_hr");
  s.rings = 22;
  s.segments = 28;
  const float x = side * (front ? horse_front_leg_x : horse_hind_leg_x);
  const float z0 = front ? 0.625f : -0.655f;  // each toe 7.8 cm ahead of its coronet joint
  // Coronet band, the wall flaring to the toe, a flat sole on the ground.
  s.keys = {
      {{x, 0.118f, z0 - 0.004f}, 0.0f, 0.0f, 0.0f},       {{x, 0.108f, z0 - 0.002f}, 0.036f, 0.034f, 0.032f},
      {{x, 0.09f, z0}, 0.047f, 0.046f, 0.042f},           {{x, 0.05f, z0 + 0.012f}, 0.054f, 0.058f, 0.047f},
      {{x, 0.014f, z0 + 0.022f}, 0.059f, 0.067f, 0.051f}, {{x, 0.0f, z0 + 0.024f}, 0.06f, 0.069f, 0.052f},
      {{x, 0.0f, z0 + 0.024f}, 0.04f, 0.046f, 0.035f},    {{x, 0.0f, z0 + 0.024f}, 0.0f, 0.0f, 0.0f},
  };
  s.axis = {0.0f, -1.0f, 0.0f};  // horizontal rings: the sole lies flat on the ground
  s.part = [](const VertexContext&) { return HorsePart::hoof; };
  const int base = front ? (side > 0.0f ? horse_joint::front_left : horse_joint::front_right) + 4
                         : (side > 0.0f ? horse_joint::hind_left : horse_joint::hind_right) + 3;
  const float coronet = joint(base + 1).y;
  s.weights = [base, coronet](const VertexContext& c, Influences& out) {
    const float w = smoothstep(coronet - 0.025f, coronet + 0.025f, c.center.y);
    out.push_back({base, w});
    out.push_back({base + 1, 1.0f - w});
  };
  s.hair = [](const VertexContext& c) { return c.tangent; };
  return s;
}

Sweep tail_sweep() {
  Sweep s;
  s.name = "tail";
  s.rings = 48;
  s.segments = 24;
  s.seam = 0.5f * pi;  // on the side facing the buttocks
  s.texel_scale = 0.8f;
  s.keys = {
      {{0.0f, 1.46f, -0.83f}, 0.0f, 0.0f, 0.0f},        {{0.0f, 1.49f, -0.86f}, 0.045f, 0.04f, 0.04f},
      {{0.0f, 1.475f, -0.93f}, 0.05f, 0.045f, 0.045f},  {{0.0f, 1.41f, -0.995f}, 0.058f, 0.048f, 0.05f},
      {{0.0f, 1.29f, -1.035f}, 0.075f, 0.052f, 0.058f}, {{0.0f, 1.13f, -1.055f}, 0.09f, 0.058f, 0.064f},
      {{0.0f, 0.96f, -1.065f}, 0.095f, 0.06f, 0.066f},  {{0.0f, 0.79f, -1.072f}, 0.087f, 0.055f, 0.06f},
      {{0.0f, 0.66f, -1.078f}, 0.062f, 0.04f, 0.045f},  {{0.0f, 0.585f, -1.08f}, 0.03f, 0.02f, 0.024f},
      {{0.0f, 0.565f, -1.08f}, 0.0f, 0.0f, 0.0f},
  };
  s.part = [](const VertexContext&) { return HorsePart::tail; };
  std::vector<glm::vec3> points = {glm::vec3(0.0f, 1.45f, -0.80f)};
  std::vector<int> bones = {horse_joint::pelvis};
  for (int k = 0; k < 8; ++k) {
    points.push_back(joint(horse_joint::tail_1 + k));
    bones.push_back(horse_joint::tail_1 + k);
  }
  points.push_back(glm::vec3(0.0f, 0.55f, -1.08f));
  const Chain chain = polyline_chain(bones, points, 0.05f);
  s.weights = [chain, points](const VertexContext& c, Influences& out) {
    chain_weights(chain, polyline_coordinate(points, c.center), 1.0f, out);
  };
  s.hair = [](const VertexContext& c) { return c.tangent; };
  return s;
}

}  // namespace

HorseBody build_horse_body() {
  HorseBody horse;
  horse.skeleton = build_horse_skeleton();

  const Sweep body = body_sweep();
  const Sweep neck = neck_sweep();
  Sweep head = head_sweep();
  HorseLandmarks& marks = horse.landmarks;
  marks.eye_left = surface_point(head, eye_a, eye_theta);
  marks.eye_right = surface_point(head, eye_a, pi - eye_theta);
  marks.nostril_left = surface_point(head, 0.93f, 0.55f);
  marks.nostril_right = surface_point(head, 0.93f, pi - 0.55f);
  marks.forehead = surface_point(head, 0.27f, 0.5f * pi);
  finish_head(head, marks);

  std::vector<Sweep> sweeps;
  sweeps.push_back(body);
  sweeps.push_back(neck);
  sweeps.push_back(mane_sweep(neck));
  sweeps.push_back(head);
  sweeps.push_back(forelock_sweep(head));
  sweeps.push_back(ear_sweep(1.0f));
  sweeps.push_back(ear_sweep(-1.0f));
  for (const float side : {1.0f, -1.0f}) {
    sweeps.push_back(front_leg_sweep(side));
    sweeps.push_back(hind_leg_sweep(side));
    sweeps.push_back(hoof_sweep(side, true));
    sweeps.push_back(hoof_sweep(side, false));
  }
  sweeps.push_back(tail_sweep());

  Builder b;
  for (const Sweep& sweep : sweeps) add_sweep(b, sweep);

  const std::vector<ChartPlacement> placed =
      pack_charts(b.chart_sizes, atlas_size, atlas_gap_px, atlas_border_px);
  for (std::size_t v = 0; v < b.mesh.uvs.size(); ++v) {
    const ChartPlacement& p = placed[static_cast<std::size_t>(b.vertex_chart[v])];
    b.mesh.uvs[v] = p.offset + p.scale * b.mesh.uvs[v];
  }

  float top = 0.0f;
  for (std::size_t v = 0; v < b.mesh.positions.size(); ++v) {
    const glm::vec3 p = b.mesh.positions[v];
    // The withers: the highest point of the back between the shoulder blades.
    if (b.parts[v] == HorsePart::body && p.z > 0.3f && p.z < 0.6f) top = std::max(top, p.y);
  }
  marks.withers_height = top;

  b.mesh.material = 0;
  horse.mesh = std::move(b.mesh);
  horse.vertex_part = std::move(b.parts);
  horse.hair_direction_uv = std::move(b.hair_uv);
  return horse;
}

}  // namespace herd::anim
