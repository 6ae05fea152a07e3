#include "robot3d/render/image.h"

#include <png.h>

#include <algorithm>
#include <charconv>
#include <cstring>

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

}  // namespace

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
  if (png_image_write_to_file(&png, path.c_str(), 0, image.data(), image.width() * 3, nullptr) ==
      0) {
    const std::string reason = png.message[0] != '\0' ? png.message : "write failed";
    png_image_free(&png);
    throw Error("cannot write PNG '" + path + "': " + reason);
  }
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
