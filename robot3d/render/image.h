#pragma once
// RGB8 images: sizes parsed from the command line, PNG files (libpng),
// filmstrips (frames side by side).

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace robot3d::render {

/// Width and height of an image, in pixels.
struct ImageSize {
  int width = 0;
  int height = 0;
  bool operator==(const ImageSize&) const = default;
};

/// Smallest and largest accepted width or height, in pixels.
inline constexpr int kMinImageSide = 16;
inline constexpr int kMaxImageSide = 8192;

/// Parses "WIDTHxHEIGHT" (e.g. "1280x720"); throws robot3d::Error naming the text when it is
/// malformed or a side is outside [kMinImageSide, kMaxImageSide].
ImageSize ParseImageSize(std::string_view text);

/// Throws robot3d::Error when a side is outside [kMinImageSide, kMaxImageSide]; `what` names the
/// size in the message (e.g. "--size").
void ValidateImageSize(ImageSize size, std::string_view what);

/// An 8-bit RGB colour.
struct Rgb8 {
  std::uint8_t r = 0, g = 0, b = 0;
  bool operator==(const Rgb8&) const = default;
};

/// An RGB8 image, rows from top to bottom, 3 bytes per pixel, no padding.
class Image {
 public:
  Image() = default;
  /// A width x height image filled with `fill`.
  Image(int width, int height, Rgb8 fill = {});

  int width() const { return width_; }
  int height() const { return height_; }
  ImageSize size() const { return {width_, height_}; }
  bool empty() const { return pixels_.empty(); }

  /// Pixel (x, y), x from the left, y from the top.
  Rgb8 at(int x, int y) const {
    const std::uint8_t* p = &pixels_[(static_cast<std::size_t>(y) * width_ + x) * 3];
    return {p[0], p[1], p[2]};
  }
  void set(int x, int y, Rgb8 c) {
    std::uint8_t* p = &pixels_[(static_cast<std::size_t>(y) * width_ + x) * 3];
    p[0] = c.r;
    p[1] = c.g;
    p[2] = c.b;
  }

  /// Raw bytes (width * height * 3), rows top to bottom.
  std::uint8_t* data() { return pixels_.data(); }
  const std::uint8_t* data() const { return pixels_.data(); }
  std::size_t byte_size() const { return pixels_.size(); }

  /// Copies `source` with its top-left corner at (x, y), clipped to this image.
  void Paste(const Image& source, int x, int y);

 private:
  int width_ = 0;
  int height_ = 0;
  std::vector<std::uint8_t> pixels_;
};

/// A frame as the renderer draws it, before it is averaged down: RGBA8 rows top to bottom at
/// the drawing (supersampled) size, and the size it is averaged down to.
struct RgbaFrame {
  std::vector<std::uint8_t> rgba;  ///< width * height * 4 bytes
  int width = 0;                   ///< of the drawing
  int height = 0;
  ImageSize size;  ///< the frame's size once averaged down, at most width x height
};

/// The exact kernels of AreaDownsampleRgba on RGBA8 rows (alpha ignored), channel `c`:
/// the rounded mean of the 2x2 pixels at a (upper row) and b (the row below) for 2x ...
inline unsigned AreaMean2x(const std::uint8_t* a, const std::uint8_t* b, int c) {
  return (a[c] + a[4 + c] + b[c] + b[4 + c] + 2u) >> 2;
}
/// ... and for 1.5x the 2x2 output pixels (top left, top right, bottom left, bottom right)
/// of the 3x3 pixels at r0, r1, r2, axis weights (2, 1) and (1, 2) over 3.
inline void AreaMean15x(const std::uint8_t* r0, const std::uint8_t* r1, const std::uint8_t* r2,
                        int c, unsigned (&p)[4]) {
  // columns first: (2 p0 + p1) and (p1 + 2 p2) per source row
  const unsigned a0 = 2u * r0[c] + r0[4 + c], b0 = r0[4 + c] + 2u * r0[8 + c];
  const unsigned a1 = 2u * r1[c] + r1[4 + c], b1 = r1[4 + c] + 2u * r1[8 + c];
  const unsigned a2 = 2u * r2[c] + r2[4 + c], b2 = r2[4 + c] + 2u * r2[8 + c];
  p[0] = (2 * a0 + a1 + 4) / 9;
  p[1] = (2 * b0 + b1 + 4) / 9;
  p[2] = (a1 + 2 * a2 + 4) / 9;
  p[3] = (b1 + 2 * b2 + 4) / 9;
}

/// True when a drawing of `source` averages down to `target` by 1x, 1.5x or 2x on both axes,
/// the factors with exact integer kernels (and fast paths in AreaDownsampleRgba and
/// DownsampleToYuv420); rows 0..k of the result then come from source rows 0..k*factor only.
bool IsExactAreaFactor(ImageSize source, ImageSize target);

/// Area-averages an RGBA8 buffer of width x height pixels (rows top to bottom, alpha ignored)
/// into `image`, whose size must be at most width x height: each output pixel is the mean of
/// the source area it covers (weights in 1/4096, exact for 1x, 1.5x and 2x). `scratch` is
/// working memory kept between calls.
void AreaDownsampleRgba(const std::uint8_t* rgba, int width, int height, Image& image,
                        std::vector<std::uint16_t>& scratch);

/// Writes `image` as an 8-bit RGB PNG; throws robot3d::Error naming `path` when it cannot.
void WritePng(const std::string& path, const Image& image);

/// Reads a PNG as RGB8 (any PNG colour type is converted); throws robot3d::Error on failure.
Image ReadPng(const std::string& path);

/// Layout of a filmstrip: frames in rows of `columns` (0: all in one row), `gap` pixels apart.
struct FilmstripLayout {
  int columns = 0;
  int gap = 4;                     ///< pixels between frames and around the border
  Rgb8 background{255, 255, 255};  ///< colour of the gaps
};

/// Places equally sized frames side by side (the paper's Fig. 10 style); throws robot3d::Error
/// when there is no frame, the sizes differ or the result would exceed 32768 pixels a side.
Image MakeFilmstrip(const std::vector<Image>& frames, const FilmstripLayout& layout = {});

}  // namespace robot3d::render
