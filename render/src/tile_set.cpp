#include "herd/render/tile_set.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace herd::render {

TileRects::TileRects(int width, int height, int tile) : width_(width), height_(height), tile_(tile) {
  assert(tile > 0 && "TileRects: a tile of no texels");
  const auto tiles_x = static_cast<std::size_t>((width + tile - 1) / tile);
  above_.assign(tiles_x + 1, -1);
  here_.assign(tiles_x + 1, -1);
}

void TileRects::add_run(int ty, int tx0, int tx1) {
  assert(ty >= row_ && "TileRects::add_run: rows out of order");
  assert(tx0 >= 0 && tx0 < tx1 && static_cast<std::size_t>(tx0) < above_.size() && "TileRects::add_run: no such run");
  if (ty != row_) {
    // A new row: what the last one ended can grow only if this row is the next.
    if (ty == row_ + 1) {
      above_.swap(here_);
    } else {
      std::fill(above_.begin(), above_.end(), -1);
    }
    std::fill(here_.begin(), here_.end(), -1);
    row_ = ty;
  }
  const TexelRect run{tx0 * tile_, ty * tile_, std::min(width_, tx1 * tile_),
                      std::min(height_, (ty + 1) * tile_)};
  if (run.x0 >= run.x1 || run.y0 >= run.y1) return;
  const auto first = static_cast<std::size_t>(tx0);
  const int above = above_[first];
  if (above >= 0 && rects_[static_cast<std::size_t>(above)].x1 == run.x1) {
    rects_[static_cast<std::size_t>(above)].y1 = run.y1;
    here_[first] = above;
    return;
  }
  here_[first] = static_cast<int>(rects_.size());
  rects_.push_back(run);
}

std::size_t TileRects::texels() const {
  std::size_t n = 0;
  for (const TexelRect& r : rects_) n += r.texels();
  return n;
}

TileSet::TileSet(int width, int height, int tile, bool all) : width_(width), height_(height), tile_(tile) {
  assert(width >= 0 && height >= 0 && tile > 0 && "TileSet: a negative size or a tile of no texels");
  tiles_x_ = (width + tile - 1) / tile;
  tiles_y_ = (height + tile - 1) / tile;
  in_.assign(static_cast<std::size_t>(tiles_x_) * static_cast<std::size_t>(tiles_y_), all ? 1 : 0);
}

bool TileSet::contains(int tx, int ty) const {
  if (tx < 0 || ty < 0 || tx >= tiles_x_ || ty >= tiles_y_) return false;
  return in_[static_cast<std::size_t>(ty) * static_cast<std::size_t>(tiles_x_) +
             static_cast<std::size_t>(tx)] != 0;
}

std::size_t TileSet::count() const { return static_cast<std::size_t>(std::count(in_.begin(), in_.end(), 1)); }

void TileSet::add_texels(int x0, int y0, int x1, int y1) { set_texels(x0, y0, x1, y1, true); }

void TileSet::intersect(const TileSet& other) {
  assert(other.tiles_x_ == tiles_x_ && other.tiles_y_ == tiles_y_ && "TileSet::intersect: another grid");
  for (std::size_t t = 0; t < in_.size(); ++t) in_[t] = in_[t] & other.in_[t];
}

namespace {

// out[i] |= in[i] (grow) or &= (shrink) for n tiles: a plain loop over a row or more at a time,
// cheaper than a sliding window per tile (the filter sweeps each modifier's tiles for every
// slice of every coat).
void combine(std::uint8_t* out, const std::uint8_t* in, std::size_t n, bool grow) {
  if (grow) {
    for (std::size_t i = 0; i < n; ++i) out[i] |= in[i];
  } else {
    for (std::size_t i = 0; i < n; ++i) out[i] &= in[i];
  }
}

}  // namespace

TileSet TileSet::grown(int reach) const { return swept(reach, true); }

TileSet TileSet::shrunk(int reach) const { return swept(reach, false); }

// Each tile combined with its neighbours up to `reach` away along rows, then along columns: the
// (2·reach + 1)² square around it. A neighbour past the edge counts as out when growing and as
// in when shrinking, which leaves the tile as it is, so only neighbours inside are combined.
TileSet TileSet::swept(int reach, bool grow) const {
  if (reach <= 0) return *this;
  const auto tx = static_cast<std::size_t>(tiles_x_);
  const auto ty = static_cast<std::size_t>(tiles_y_);
  std::vector<std::uint8_t> rows = in_;
  for (std::size_t d = 1; d <= static_cast<std::size_t>(reach) && d < tx; ++d) {
    for (std::size_t y = 0; y < ty; ++y) {
      const std::size_t row = y * tx;
      combine(&rows[row], &in_[row + d], tx - d, grow);  // the neighbour d to the right
      combine(&rows[row + d], &in_[row], tx - d, grow);  // and d to the left
    }
  }
  TileSet out = *this;
  out.in_ = rows;
  for (std::size_t d = 1; d <= static_cast<std::size_t>(reach) && d < ty; ++d) {
    combine(&out.in_[0], &rows[d * tx], (ty - d) * tx, grow);  // d rows up
    combine(&out.in_[d * tx], &rows[0], (ty - d) * tx, grow);  // d rows down
  }
  return out;
}

TileRects TileSet::rects() const {
  return rects_where(width_, height_, tile_, [&](int tx, int ty) { return contains(tx, ty); });
}

void TileSet::set_texels(int x0, int y0, int x1, int y1, bool in) {
  x0 = std::max(x0, 0);
  y0 = std::max(y0, 0);
  x1 = std::min(x1, width_);
  y1 = std::min(y1, height_);
  if (x0 >= x1 || y0 >= y1) return;
  for (int ty = y0 / tile_; ty <= (y1 - 1) / tile_; ++ty) {
    const auto row = static_cast<std::size_t>(ty) * static_cast<std::size_t>(tiles_x_);
    for (int tx = x0 / tile_; tx <= (x1 - 1) / tile_; ++tx)
      in_[row + static_cast<std::size_t>(tx)] = in ? 1 : 0;
  }
}

void TileSet::set_where_read(const std::uint8_t* red, int width, int height, bool (*pick)(std::uint8_t),
                             bool in) {
  if (width <= 0 || height <= 0 || width_ == 0 || height_ == 0) return;
  const bool same = width == width_ && height == height_;
  // Texels of this grid whose centre reads image texel i: fetched, texel i itself; sampled at
  // (x + 0.5)·n / size − 0.5 bilinearly, those whose footprint [floor, floor + 1] holds i.
  const auto reach = [](int i, int n, int size, int& lo, int& hi) {
    const double scale = static_cast<double>(size) / n;
    lo = static_cast<int>(std::floor((i - 0.5) * scale - 0.5));
    hi = static_cast<int>(std::ceil((i + 1.5) * scale - 0.5)) + 1;
  };
  for (int y = 0; y < height; ++y) {
    const std::uint8_t* row = red + static_cast<std::size_t>(y) * static_cast<std::size_t>(width);
    int y0 = y, y1 = y + 1;
    if (!same) reach(y, height, height_, y0, y1);
    // Runs of picked texels in the row, one rectangle each.
    for (int x = 0; x < width;) {
      if (!pick(row[x])) {
        ++x;
        continue;
      }
      const int first = x;
      while (x < width && pick(row[x])) ++x;
      int x0 = first, x1 = x;
      if (!same) {
        int unused = 0;
        reach(first, width, width_, x0, unused);
        reach(x - 1, width, width_, unused, x1);
      }
      set_texels(x0, y0, x1, y1, in);
    }
  }
}

void TileSet::add_non_zero(const std::uint8_t* red, int width, int height) {
  set_where_read(
      red, width, height, [](std::uint8_t v) { return v != 0; }, true);
}

void TileSet::keep_full(const std::uint8_t* red, int width, int height) {
  set_where_read(
      red, width, height, [](std::uint8_t v) { return v != 255; }, false);
}

}  // namespace herd::render
