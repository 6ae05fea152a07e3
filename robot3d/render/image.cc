#include "robot3d/render/image.h"

#include <png.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>

#include "evorof/common/files.h"
#include "robot3d/common/error.h"

namespace robot3d::render {
namespace {

constexpr int kMaxFilmstripSide = 32768;

bool ParsePositiveInt(std::string_view text, int& value) {
  if (text.empty() || text.size() > 9 || text.front() < '0' || text.front() > '9') return false;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  return ec == std::errc() && ptr == end;
}

// per output pixel along one axis: the source pixels it covers and their weights (sum 4096)
struct Taps {
  std::vector<int> first;   // first source index per output index
  std::vector<int> count;   // number of source pixels per output index
  std::vector<int> weight;  // weights, `count` per output index, concatenated
  std::vector<int> offset;  // start of an output index's weights in `weight`
};

Taps AreaTaps(int source, int target) {
  Taps taps;
  const double scale = static_cast<double>(source) / target;
  for (int i = 0; i < target; ++i) {
    const double lo = i * scale, hi = (i + 1) * scale;
    const int first = static_cast<int>(std::floor(lo));
    const int last = std::min(source - 1, static_cast<int>(std::ceil(hi)) - 1);
    taps.first.push_back(first);
    taps.count.push_back(last - first + 1);
    taps.offset.push_back(static_cast<int>(taps.weight.size()));
    int total = 0;
    for (int s = first; s <= last; ++s) {
      const double overlap = std::min<double>(hi, s + 1) - std::max<double>(lo, s);
      const int w = static_cast<int>(std::lround(4096.0 * overlap / scale));
      taps.weight.push_back(w);
      total += w;
    }
    taps.weight[taps.offset.back()] += 4096 - total;  // exact normalisation
  }
  return taps;
}

}  // namespace

bool IsExactAreaFactor(ImageSize source, ImageSize target) {
  auto exact = [](int from, int to) { return from == to || from == 2 * to || 2 * from == 3 * to; };
  return target.width > 0 && target.height > 0 && exact(source.width, target.width) &&
         exact(source.height, target.height) &&
         (source.width == target.width) == (source.height == target.height) &&
         (source.width == 2 * target.width) == (source.height == 2 * target.height);
}

void AreaDownsampleRgba(const std::uint8_t* source, int width, int height, Image& image,
                        std::vector<std::uint16_t>& rows) {
  const int out_width = image.width();
  const int out_height = image.height();
  std::uint8_t* out = image.data();
  const std::size_t stride = static_cast<std::size_t>(width) * 4;
  if (width == out_width && height == out_height) {
    for (std::size_t i = 0, n = static_cast<std::size_t>(width) * height; i < n; ++i) {
      out[3 * i] = source[4 * i];
      out[3 * i + 1] = source[4 * i + 1];
      out[3 * i + 2] = source[4 * i + 2];
    }
    return;
  }
  if (width == 2 * out_width && height == 2 * out_height) {
    // the common 2x2 box
    for (int y = 0; y < out_height; ++y) {
      const std::uint8_t* a = source + static_cast<std::size_t>(2 * y) * stride;
      const std::uint8_t* b = a + stride;
      std::uint8_t* o = out + static_cast<std::size_t>(y) * out_width * 3;
      for (int x = 0; x < out_width; ++x, a += 8, b += 8, o += 3) {
        for (int c = 0; c < 3; ++c) o[c] = static_cast<std::uint8_t>(AreaMean2x(a, b, c));
      }
    }
    return;
  }
  if (2 * width == 3 * out_width && 2 * height == 3 * out_height) {
    // 1.5x: every 3x3 source block gives 2x2 pixels, axis weights (2, 1) and (1, 2) over 3
    for (int by = 0; by < out_height / 2; ++by) {
      const std::uint8_t* r0 = source + static_cast<std::size_t>(3 * by) * stride;
      const std::uint8_t* r1 = r0 + stride;
      const std::uint8_t* r2 = r1 + stride;
      std::uint8_t* o0 = out + static_cast<std::size_t>(2 * by) * out_width * 3;
      std::uint8_t* o1 = o0 + static_cast<std::size_t>(out_width) * 3;
      for (int bx = 0; bx < out_width / 2; ++bx, r0 += 12, r1 += 12, r2 += 12, o0 += 6, o1 += 6) {
        for (int c = 0; c < 3; ++c) {
          unsigned p[4];
          AreaMean15x(r0, r1, r2, c, p);
          o0[c] = static_cast<std::uint8_t>(p[0]);
          o0[3 + c] = static_cast<std::uint8_t>(p[1]);
          o1[c] = static_cast<std::uint8_t>(p[2]);
          o1[3 + c] = static_cast<std::uint8_t>(p[3]);
        }
      }
    }
    return;
  }
  // separable area filter: rows first into 16-bit sums, then columns
  const Taps across = AreaTaps(width, out_width);
  const Taps down = AreaTaps(height, out_height);
  rows.resize(static_cast<std::size_t>(height) * out_width * 3);
  for (int y = 0; y < height; ++y) {
    const std::uint8_t* row = source + static_cast<std::size_t>(y) * stride;
    std::uint16_t* r = &rows[static_cast<std::size_t>(y) * out_width * 3];
    for (int x = 0; x < out_width; ++x) {
      unsigned sum[3] = {0, 0, 0};
      const int* w = &across.weight[across.offset[x]];
      const std::uint8_t* p = row + static_cast<std::size_t>(across.first[x]) * 4;
      for (int k = 0; k < across.count[x]; ++k, p += 4) {
        sum[0] += w[k] * p[0];
        sum[1] += w[k] * p[1];
        sum[2] += w[k] * p[2];
      }
      // keep 8 fractional bits: value * 256
      r[3 * x] = static_cast<std::uint16_t>((sum[0] + 8) >> 4);
      r[3 * x + 1] = static_cast<std::uint16_t>((sum[1] + 8) >> 4);
      r[3 * x + 2] = static_cast<std::uint16_t>((sum[2] + 8) >> 4);
    }
  }
  const std::size_t row_values = static_cast<std::size_t>(out_width) * 3;
  std::vector<std::uint32_t> sum(row_values);
  for (int y = 0; y < out_height; ++y) {
    std::fill(sum.begin(), sum.end(), 0u);
    const int* w = &down.weight[down.offset[y]];
    for (int k = 0; k < down.count[y]; ++k) {
      const std::uint16_t* r = &rows[static_cast<std::size_t>(down.first[y] + k) * row_values];
      for (std::size_t i = 0; i < row_values; ++i)
        sum[i] += static_cast<std::uint32_t>(w[k]) * r[i];
    }
    std::uint8_t* o = out + static_cast<std::size_t>(y) * row_values;
    for (std::size_t i = 0; i < row_values; ++i) {
      o[i] = static_cast<std::uint8_t>(std::min<std::uint32_t>(255, (sum[i] + (1u << 19)) >> 20));
    }
  }
}

ImageSize ParseImageSize(std::string_view text) {
  const std::size_t x = text.find_first_of("xX");
  ImageSize size;
  if (x == std::string_view::npos || !ParsePositiveInt(text.substr(0, x), size.width) ||
      !ParsePositiveInt(text.substr(x + 1), size.height)) {
    throw Error("image size '" + std::string(text) +
                "': expected WIDTHxHEIGHT in pixels, e.g. 1280x720");
  }
  ValidateImageSize(size, "image size '" + std::string(text) + "'");
  return size;
}

void ValidateImageSize(ImageSize size, std::string_view what) {
  if (size.width < kMinImageSide || size.width > kMaxImageSide || size.height < kMinImageSide ||
      size.height > kMaxImageSide) {
    throw Error(std::string(what) + ": " + std::to_string(size.width) + "x" +
                std::to_string(size.height) + " is out of range: width and height must be " +
                std::to_string(kMinImageSide) + ".." + std::to_string(kMaxImageSide) + " pixels");
  }
}

Image::Image(int width, int height, Rgb8 fill)
    : width_(std::max(width, 0)), height_(std::max(height, 0)) {
  pixels_.resize(static_cast<std::size_t>(width_) * height_ * 3);
  for (std::size_t i = 0; i < pixels_.size(); i += 3) {
    pixels_[i] = fill.r;
    pixels_[i + 1] = fill.g;
    pixels_[i + 2] = fill.b;
  }
}

void Image::Paste(const Image& source, int x, int y) {
  const int x0 = std::max(x, 0);
  const int x1 = std::min(x + source.width(), width_);
  if (x1 <= x0) return;
  for (int row = std::max(y, 0); row < std::min(y + source.height(), height_); ++row) {
    std::memcpy(&pixels_[(static_cast<std::size_t>(row) * width_ + x0) * 3],
                source.data() + (static_cast<std::size_t>(row - y) * source.width() + (x0 - x)) * 3,
                static_cast<std::size_t>(x1 - x0) * 3);
  }
}

void WritePng(const std::string& path, const Image& image) {
  if (image.empty()) throw Error("PNG '" + path + "': the image is empty");
  png_image png;
  std::memset(&png, 0, sizeof(png));
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width());
  png.height = static_cast<png_uint_32>(image.height());
  png.format = PNG_FORMAT_RGB;
  // encoded in memory, then written by the checked writer ("cannot write FILE: reason")
  png_alloc_size_t size = 0;
  std::string encoded;
  bool ok =
      png_image_write_get_memory_size(png, size, 0, image.data(), image.width() * 3, nullptr) != 0;
  if (ok) {
    encoded.resize(size);
    ok = png_image_write_to_memory(&png, encoded.data(), &size, 0, image.data(), image.width() * 3,
                                   nullptr) != 0;
  }
  if (!ok) {
    const std::string reason = png.message[0] != '\0' ? png.message : "encoding failed";
    png_image_free(&png);
    throw Error("PNG '" + path + "': " + reason);
  }
  encoded.resize(size);
  evorof::WriteFile(path, encoded);
}

Image ReadPng(const std::string& path) {
  png_image png;
  std::memset(&png, 0, sizeof(png));
  png.version = PNG_IMAGE_VERSION;
  if (png_image_begin_read_from_file(&png, path.c_str()) == 0) {
    const std::string reason = png.message;
    png_image_free(&png);
    throw Error("cannot read PNG '" + path + "': " + reason);
  }
  png.format = PNG_FORMAT_RGB;
  Image image(static_cast<int>(png.width), static_cast<int>(png.height));
  if (png_image_finish_read(&png, nullptr, image.data(), image.width() * 3, nullptr) == 0) {
    const std::string reason = png.message;
    png_image_free(&png);
    throw Error("cannot read PNG '" + path + "': " + reason);
  }
  return image;
}

Image MakeFilmstrip(const std::vector<Image>& frames, const FilmstripLayout& layout) {
  if (frames.empty()) throw Error("filmstrip: no frame to place");
  const ImageSize tile = frames.front().size();
  for (const Image& frame : frames) {
    if (frame.size() != tile) throw Error("filmstrip: frames differ in size");
  }
  const int count = static_cast<int>(frames.size());
  const int columns = layout.columns > 0 ? std::min(layout.columns, count) : count;
  const int rows = (count + columns - 1) / columns;
  const int gap = std::max(layout.gap, 0);
  const long width = static_cast<long>(columns) * (tile.width + gap) + gap;
  const long height = static_cast<long>(rows) * (tile.height + gap) + gap;
  if (width > kMaxFilmstripSide || height > kMaxFilmstripSide) {
    throw Error("filmstrip: " + std::to_string(count) + " frames of " + std::to_string(tile.width) +
                "x" + std::to_string(tile.height) + " would make a " + std::to_string(width) + "x" +
                std::to_string(height) + " image (at most " + std::to_string(kMaxFilmstripSide) +
                " a side): use fewer frames, smaller frames or more rows");
  }
  Image strip(static_cast<int>(width), static_cast<int>(height), layout.background);
  for (int i = 0; i < count; ++i) {
    strip.Paste(frames[i], gap + (i % columns) * (tile.width + gap),
                gap + (i / columns) * (tile.height + gap));
  }
  return strip;
}

}  // namespace robot3d::render
