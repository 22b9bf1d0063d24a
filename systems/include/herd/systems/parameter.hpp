#pragma once
// Randomised parameters (seed ch. 6): every numeric parameter is fixed, uniform(min, max) or
// normal(mean, sd) (Box–Muller), every flag Bernoulli(p), and any parameter can be bound to
// another through a linear function with its own noise (weight follows height).
//
// Draws: each parameter has its own random stream, seeded from the horse's seed and the
// parameter's path (stream_seed), so a value depends only on the seed, the path and the rule:
// adding, removing or reordering other parameters never changes it. Bindings are evaluated
// after their source, in dependency order.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <variant>
#include <vector>

#include "herd/anim/result.hpp"
#include "herd/systems/random.hpp"

namespace herd::systems {

/// A closed interval.
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  /// x clamped into the interval.
  [[nodiscard]] double clamp(double x) const { return x < min ? min : (x > max ? max : x); }
};

/// `x` as the recipe's messages write numbers (the shortest form that reads back exactly).
[[nodiscard]] std::string format_number(double x);
/// "[min, max]".
[[nodiscard]] std::string format_range(Range range);
/// Ok when `x` lies in `domain`; else an Error "X is outside [MIN, MAX]" (the recipe's words).
[[nodiscard]] Status check_in_domain(double x, Range domain);

/// Always the same value.
struct Fixed {
  double value = 0.0;
};
/// Uniform in [min, max): x·(max − min) + min.
struct Uniform {
  double min = 0.0;
  double max = 1.0;
};
/// Normal with mean and standard deviation (sd ≥ 0), by Box–Muller.
struct Normal {
  double mean = 0.0;
  double sd = 1.0;
};
/// A flag: 1 with probability p, else 0.
struct Bernoulli {
  double p = 0.5;
};
/// Extra randomness added to a bound value.
using Noise = std::variant<Uniform, Normal>;
/// value = scale · value(source) + offset (+ a draw of noise).
struct Bound {
  std::string source;  ///< path of the source parameter
  double scale = 1.0;
  double offset = 0.0;
  std::optional<Noise> noise;
};

/// How a parameter gets its value.
using Rule = std::variant<Fixed, Uniform, Normal, Bernoulli, Bound>;

/// One randomised parameter.
struct Parameter {
  std::string path;  ///< its name and random-stream key (a JSON pointer in recipes)
  Rule rule = Fixed{};
  std::optional<Range> clamp;  ///< optional user limits applied to the drawn value
  Range domain;                ///< the field's own limits, applied last, always
};

/// Draws one value of a rule that is not Bound from `rng` (asserts on Bound).
double draw(const Rule& rule, Rng& rng);

/// Index of a parameter in a ParameterSet.
using ParameterId = std::uint32_t;

/// A set of parameters whose bindings are resolved into an evaluation order.
class ParameterSet {
 public:
  /// Adds a parameter (its path must be new) and returns its id.
  ParameterId add(Parameter parameter);

  /// Links every binding to its source and orders the parameters so that sources come first.
  /// Errors (prefixed with `source_name`): a binding to an unknown path, or a cycle (the message
  /// lists it). Must succeed before roll().
  [[nodiscard]] Status resolve(std::string_view source_name);

  /// Every parameter's value for the horse seeded `seed`, indexed by id.
  [[nodiscard]] std::vector<double> roll(std::uint64_t seed) const;

  /// The parameters, indexed by id.
  [[nodiscard]] std::span<const Parameter> parameters() const { return params_; }
  /// The id of the parameter at `path`, if any.
  [[nodiscard]] std::optional<ParameterId> find(std::string_view path) const;
  /// Evaluation order (sources before the parameters bound to them); valid after resolve().
  [[nodiscard]] std::span<const ParameterId> order() const { return order_; }

 private:
  std::vector<Parameter> params_;
  std::vector<std::uint64_t> key_hashes_;  // hash_string(path), cached for stream seeds
  std::vector<ParameterId> sources_;       // per parameter: its binding source, or ~0 when unbound
  std::vector<ParameterId> order_;
  std::map<std::string, ParameterId, std::less<>> by_path_;
  bool resolved_ = false;
};

}  // namespace herd::systems
