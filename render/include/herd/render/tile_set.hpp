#pragma once
// A set of the square tiles of a texture, row-major: where a mask can be non-zero, so a pass
// that reads it shades with it only there. CPU only.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

namespace herd::render {

/// A rectangle of texels, [x0, x1) × [y0, y1).
struct TexelRect {
  int x0 = 0;
  int y0 = 0;
  int x1 = 0;
  int y1 = 0;
  [[nodiscard]] std::size_t texels() const {
    return static_cast<std::size_t>(x1 - x0) * static_cast<std::size_t>(y1 - y0);
  }
  friend bool operator==(const TexelRect&, const TexelRect&) = default;
};

/// Rectangles covering tiles of a texture, built a row of tiles at a time, rows in order: a run
/// of tiles in a row grows the rectangle above it when that spans the same tiles, else starts
/// one. A tiled pass draws a quad per rectangle: fewer triangles to set up than one per run.
class TileRects {
 public:
  TileRects(int width, int height, int tile);
  /// Adds tiles [tx0, tx1) of row ty (≥ every row added before; clipped to the texture).
  void add_run(int ty, int tx0, int tx1);
  [[nodiscard]] const std::vector<TexelRect>& rects() const { return rects_; }
  /// Texels the rectangles hold.
  [[nodiscard]] std::size_t texels() const;

 private:
  int width_;
  int height_;
  int tile_;
  int row_ = -1;
  std::vector<TexelRect> rects_;
  std::vector<int> above_;  // per first tile: the rectangle ending at the row above (-1: none)
  std::vector<int> here_;   // the same for the rectangles the current row ends
};

/// Calls `emit(ty, tx0, tx1, code)` for each run [tx0, tx1) of neighbouring tiles of row ty with
/// the same code, in a `tiles_x` × `tiles_y` grid, rows in order (as TileRects::add_run wants
/// them). `code_of(tx, ty)` is called once per tile in row-major order and gives a tile's code
/// (a std::optional; empty for a tile in no run).
template <typename CodeOf, typename Emit>
void for_each_run(int tiles_x, int tiles_y, CodeOf&& code_of, Emit&& emit) {
  using Code = decltype(code_of(0, 0));
  for (int ty = 0; ty < tiles_y; ++ty) {
    int run = -1;
    Code run_code;
    for (int tx = 0; tx <= tiles_x; ++tx) {
      const Code code = tx < tiles_x ? code_of(tx, ty) : Code{};
      if (run >= 0 && code != run_code) {
        emit(ty, run, tx, *run_code);
        run = -1;
      }
      if (code && run < 0) {
        run = tx;
        run_code = code;
      }
    }
  }
}

/// Rectangles covering the tiles of `tile` × `tile` texels of a `width` × `height` texture that
/// `in(tx, ty)` picks (called once per tile, in row-major order).
template <typename In>
[[nodiscard]] TileRects rects_where(int width, int height, int tile, In&& in) {
  TileRects rects(width, height, tile);
  for_each_run(
      (width + tile - 1) / tile, (height + tile - 1) / tile,
      [&](int tx, int ty) { return in(tx, ty) ? std::optional<int>(0) : std::nullopt; },
      [&](int ty, int tx0, int tx1, int) { rects.add_run(ty, tx0, tx1); });
  return rects;
}

/// Tiles of a texture's grid, a flag each.
class TileSet {
 public:
  TileSet() = default;
  /// The tiles of `tile` × `tile` texels (the last row and column may be cut) of a `width` ×
  /// `height` texture; every tile in the set when `all`, none otherwise.
  TileSet(int width, int height, int tile, bool all = false);

  [[nodiscard]] int width() const { return width_; }
  [[nodiscard]] int height() const { return height_; }
  [[nodiscard]] int tile() const { return tile_; }
  [[nodiscard]] int tiles_x() const { return tiles_x_; }
  [[nodiscard]] int tiles_y() const { return tiles_y_; }
  /// Whether tile (tx, ty) is in the set (false outside the grid).
  [[nodiscard]] bool contains(int tx, int ty) const;
  /// Tiles in the set.
  [[nodiscard]] std::size_t count() const;

  /// Adds every tile meeting the texel rectangle [x0, x1) × [y0, y1) (clipped to the texture).
  void add_texels(int x0, int y0, int x1, int y1);
  /// Keeps only the tiles `other` (the same grid) also holds.
  void intersect(const TileSet& other);
  /// The set and every tile within `reach` tiles of it (Chebyshev): where a pass reading up
  /// to reach · tile texels away can meet the set.
  [[nodiscard]] TileSet grown(int reach) const;
  /// The tiles of the set whose every tile within `reach` is in it too (tiles past the
  /// texture's edge count as in): where a pass reading that far away meets only the set.
  [[nodiscard]] TileSet shrunk(int reach) const;

  /// Adds the tiles an R8 image (`width` × `height` bytes, row 0 first, as GL's texel rows) of
  /// any size is non-zero in, for a texture of this grid that reads it at each texel's centre:
  /// fetched texel for texel when the sizes agree, else sampled bilinearly (a texel's footprint
  /// reaches the neighbours of the image texel under it).
  void add_non_zero(const std::uint8_t* red, int width, int height);
  /// Keeps only the tiles where every texel of such an image read is 255 (the mask is 1).
  void keep_full(const std::uint8_t* red, int width, int height);
  /// Rectangles covering the set.
  [[nodiscard]] TileRects rects() const;

  friend bool operator==(const TileSet&, const TileSet&) = default;

 private:
  [[nodiscard]] TileSet swept(int reach, bool grow) const;  // grown() or shrunk()
  void set_texels(int x0, int y0, int x1, int y1, bool in);
  // Sets (in) or clears every tile reading an image texel that `pick` picks.
  void set_where_read(const std::uint8_t* red, int width, int height, bool (*pick)(std::uint8_t), bool in);
  int width_ = 0;
  int height_ = 0;
  int tile_ = 1;
  int tiles_x_ = 0;
  int tiles_y_ = 0;
  std::vector<std::uint8_t> in_;
};

}  // namespace herd::render
