#!/usr/bin/env python3
"""Works out herd's determinism contract from its documented formulas, independently of the C++.

The golden numbers in tests/systems/determinism_test.cpp come from this script: horse_seed,
stream_seed, and a few values rolled for horse 0 of run seed 1 from the built-in recipe
(systems/recipes/parade.json). It re-implements splitmix64's finaliser, FNV-1a, xoshiro256**,
uniform draws from the top 53 bits and Box-Muller with herd's own logarithm and cosine series
(systems/src/random.cpp documents each), in Python's IEEE-754 doubles. A change to any of these
numbers is a change every saved seed sees. Run: python3 tests/systems/determinism_golden.py
"""
import json
import math
import os

M = (1 << 64) - 1


def mix64(x):
    x = ((x ^ (x >> 30)) * 0xBF58476D1CE4E5B9) & M
    x = ((x ^ (x >> 27)) * 0x94D049BB133111EB) & M
    return x ^ (x >> 31)


def fnv1a(text):
    h = 0xCBF29CE484222325
    for byte in text.encode():
        h = ((h ^ byte) * 0x100000001B3) & M
    return h


def horse_seed(run_seed, serial):
    return mix64((mix64(run_seed ^ 0x6A09E667F3BCC909) + serial * 0x9E3779B97F4A7C15) & M)


def stream_seed(seed, key):
    return mix64(mix64(seed) ^ fnv1a(key))


def rotl(x, k):
    return ((x << k) | (x >> (64 - k))) & M


class Rng:
    """xoshiro256**, its state the first four outputs of splitmix64 from the seed."""

    def __init__(self, seed):
        self.s = []
        for _ in range(4):
            seed = (seed + 0x9E3779B97F4A7C15) & M
            self.s.append(mix64(seed))

    def next_u64(self):
        s = self.s
        result = (rotl((s[1] * 5) & M, 7) * 9) & M
        t = (s[1] << 17) & M
        s[2] ^= s[0]
        s[3] ^= s[1]
        s[1] ^= s[2]
        s[0] ^= s[3]
        s[2] ^= t
        s[3] = rotl(s[3], 45)
        return result

    def uniform01(self):
        return (self.next_u64() >> 11) * (1.0 / 9007199254740992.0)

    def uniform(self, lo, hi):
        return self.uniform01() * (hi - lo) + lo

    def normal(self, mean, sd):
        u1 = 1.0 - self.uniform01()
        u2 = self.uniform01()
        return sd * (math.sqrt(-2.0 * herd_log(u1)) * herd_cos_2pi(u2)) + mean


def herd_log(x):
    # ln x = e*ln2 + 2*atanh(f), f = (m - 1)/(m + 1), m in [sqrt(1/2), sqrt(2)), series to f^23.
    m, e = math.frexp(x)
    if m < 0.70710678118654752440:
        m *= 2.0
        e -= 1
    f = (m - 1.0) / (m + 1.0)
    f2 = f * f
    series = 1.0 / 23.0
    for k in range(21, 0, -2):
        series = series * f2 + 1.0 / k
    log_m = 2.0 * f * series
    return e * 6.93147180369123816490e-01 + (log_m + e * 1.90821492927058770002e-10)


def sin_poly(a):
    a2 = a * a
    s = 1.0 / 1307674368000.0
    for d in (6227020800.0, 39916800.0, 362880.0, 5040.0, 120.0, 6.0):
        s = s * -a2 + 1.0 / d
    return a * (s * -a2 + 1.0)


def cos_poly(a):
    a2 = a * a
    c = 1.0 / 20922789888000.0
    for d in (87178291200.0, 479001600.0, 3628800.0, 40320.0, 720.0, 24.0):
        c = c * -a2 + 1.0 / d
    c = c * -a2 + 0.5
    return c * -a2 + 1.0


def herd_cos_2pi(t):
    quarters = 4.0 * (t - math.floor(t))
    k = math.floor(quarters + 0.5)
    a = (quarters - k) * 1.57079632679489661923
    return [cos_poly(a), -sin_poly(a), -cos_poly(a), sin_poly(a)][int(k) & 3]


def clamp(v, lo, hi):
    return min(max(v, lo), hi)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    with open(os.path.join(here, "..", "..", "systems", "recipes", "parade.json")) as f:
        recipe = json.load(f)
    print("horse_seed(1, 0)          = 0x%016x" % horse_seed(1, 0))
    print("horse_seed(5, 3)          = 0x%016x" % horse_seed(5, 3))
    print("horse_seed(2^64-1, 12345) = 0x%016x" % horse_seed(M, 12345))
    seed = horse_seed(1, 0)
    print("stream_seed(horse_seed(1, 0), \"/shape/tail\") = 0x%016x" % stream_seed(seed, "/shape/tail"))
    print("stream_seed(7, \"\")        = 0x%016x" % stream_seed(7, ""))

    # Horse 0 of run seed 1, built-in recipe. Every parameter draws from its own stream, keyed
    # by its JSON pointer; the subsystem from the stream "/subsystems" by weight.
    for serial in (0, 1, 2):
        seed = horse_seed(1, serial)
        weights = [s["weight"] for s in recipe["subsystems"]]
        u = Rng(stream_seed(seed, "/subsystems")).uniform01() * sum(weights)
        cumulative, chosen = 0.0, len(weights) - 1
        for i, w in enumerate(weights):
            cumulative += w
            if u < cumulative:
                chosen = i
                break
        shape = recipe["shape"]
        mean, sd = shape["height"]["normal"]
        height = clamp(Rng(stream_seed(seed, "/shape/height")).normal(mean, sd), *shape["height"]["clamp"])
        w = shape["weight"]
        weight = w["scale"] * height + w.get("offset", 0.0)
        weight += Rng(stream_seed(seed, "/shape/weight")).normal(*w["noise"]["normal"])
        weight = clamp(weight, *w["clamp"])
        tail = Rng(stream_seed(seed, "/shape/tail")).uniform(*shape["tail"]["uniform"])
        body = recipe["subsystems"][chosen]["texture_modifiers"][0]
        path = "/subsystems/%d/texture_modifiers/0/lightness" % chosen
        lightness = Rng(stream_seed(seed, path)).uniform(*body["lightness"]["uniform"])
        print("horse %d of run seed 1: subsystem %s, height %r, weight %r, tail %r, %s %r"
              % (serial, recipe["subsystems"][chosen]["name"], height, weight, tail, path, lightness))


if __name__ == "__main__":
    main()
