#include "herd/systems/parameter.hpp"

#include <algorithm>
#include <cassert>
#include <charconv>
#include <type_traits>
#include <utility>

namespace herd::systems {

namespace {

constexpr ParameterId unbound = ~ParameterId{0};

double draw_noise(const Noise& noise, Rng& rng) {
  return std::visit(
      [&](const auto& d) -> double {
        using D = std::decay_t<decltype(d)>;
        if constexpr (std::is_same_v<D, Uniform>) {
          return rng.uniform(d.min, d.max);
        } else {
          return rng.normal(d.mean, d.sd);
        }
      },
      noise);
}

}  // namespace

std::string format_number(double x) {
  char buffer[64];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof(buffer), x);
  if (ec != std::errc()) return "?";
  return std::string(buffer, end);
}

std::string format_range(Range range) {
  // Appended piece by piece: GCC 12 warns (-Wrestrict, a false positive) on "[" + std::string&&.
  std::string out("[");
  out += format_number(range.min);
  out += ", ";
  out += format_number(range.max);
  out += ']';
  return out;
}

Status check_in_domain(double x, Range domain) {
  if (x >= domain.min && x <= domain.max) return Ok{};
  return Error{format_number(x) + " is outside " + format_range(domain)};
}

double draw(const Rule& rule, Rng& rng) {
  return std::visit(
      [&](const auto& r) -> double {
        using R = std::decay_t<decltype(r)>;
        if constexpr (std::is_same_v<R, Fixed>) {
          return r.value;
        } else if constexpr (std::is_same_v<R, Uniform>) {
          return rng.uniform(r.min, r.max);
        } else if constexpr (std::is_same_v<R, Normal>) {
          return rng.normal(r.mean, r.sd);
        } else if constexpr (std::is_same_v<R, Bernoulli>) {
          return rng.bernoulli(r.p) ? 1.0 : 0.0;
        } else {
          assert(false && "draw: a Bound rule needs its source's value (use ParameterSet::roll)");
          return 0.0;
        }
      },
      rule);
}

ParameterId ParameterSet::add(Parameter parameter) {
  assert(!by_path_.contains(parameter.path) && "ParameterSet::add: duplicate path");
  const auto id = static_cast<ParameterId>(params_.size());
  by_path_.emplace(parameter.path, id);
  key_hashes_.push_back(hash_string(parameter.path));
  params_.push_back(std::move(parameter));
  resolved_ = false;
  return id;
}

std::optional<ParameterId> ParameterSet::find(std::string_view path) const {
  const auto it = by_path_.find(path);
  if (it == by_path_.end()) return std::nullopt;
  return it->second;
}

Status ParameterSet::resolve(std::string_view source_name) {
  const std::string prefix = source_name.empty() ? std::string() : std::string(source_name) + ": ";
  const std::size_t n = params_.size();
  sources_.assign(n, unbound);
  for (std::size_t i = 0; i < n; ++i) {
    if (const auto* bound = std::get_if<Bound>(&params_[i].rule)) {
      const auto source = find(bound->source);
      if (!source) {
        return Error{prefix + params_[i].path + "/bind: no parameter at '" + bound->source + "'"};
      }
      sources_[i] = *source;
    }
  }
  // Each parameter has at most one source, so the graph is a set of chains that may end in a
  // loop: walk each chain, marking what is on the current walk, and emit it source first.
  enum : std::uint8_t { unseen, on_walk, done };
  std::vector<std::uint8_t> state(n, unseen);
  order_.clear();
  order_.reserve(n);
  std::vector<ParameterId> walk;
  for (std::size_t start = 0; start < n; ++start) {
    walk.clear();
    auto id = static_cast<ParameterId>(start);
    while (state[id] == unseen) {
      state[id] = on_walk;
      walk.push_back(id);
      if (sources_[id] == unbound) break;
      id = sources_[id];
    }
    if (state[id] == on_walk && sources_[id] != unbound) {
      // The loop starts at id; list it from there back to id.
      std::string cycle = params_[id].path;
      ParameterId at = sources_[id];
      for (std::size_t guard = 0; guard <= n; ++guard) {
        cycle += " -> ";
        cycle += params_[at].path;
        if (at == id) break;
        at = sources_[at];
      }
      return Error{prefix + params_[id].path + "/bind: binding cycle " + cycle};
    }
    for (auto it = walk.rbegin(); it != walk.rend(); ++it) {
      state[*it] = done;
      order_.push_back(*it);
    }
  }
  resolved_ = true;
  return Ok{};
}

std::vector<double> ParameterSet::roll(std::uint64_t seed) const {
  assert(resolved_ && "ParameterSet::roll before a successful resolve()");
  std::vector<double> values(params_.size(), 0.0);
  const std::uint64_t mixed = mix64(seed);
  for (const ParameterId id : order_) {
    const Parameter& p = params_[id];
    Rng rng(mix64(mixed ^ key_hashes_[id]));  // == stream_seed(seed, p.path)
    double v = 0.0;
    if (const auto* bound = std::get_if<Bound>(&p.rule)) {
      v = bound->scale * values[sources_[id]] + bound->offset;
      if (bound->noise) v += draw_noise(*bound->noise, rng);
    } else {
      v = draw(p.rule, rng);
    }
    if (p.clamp) v = p.clamp->clamp(v);
    values[id] = p.domain.clamp(v);
  }
  return values;
}

}  // namespace herd::systems
