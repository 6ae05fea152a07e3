#include "robot3d/world/terrain.h"

#include <algorithm>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <numbers>
#include <sstream>

#include <png.h>

#include "evorof/common/rng.h"
#include "evorof/common/utf8.h"
#include "robot3d/common/error.h"

namespace robot3d {
namespace {

constexpr int kMaxSamples = kMaxTerrainCells + 1;

// a grid of columns x rows samples from `origin`, heights zero
Terrain Grid(const char* kind, const Eigen::Vector2d& origin, const Eigen::Vector2d& spacing,
             int columns, int rows) {
  Terrain t;
  t.kind = kind;
  t.origin = origin;
  t.spacing = spacing;
  t.columns = columns;
  t.rows = rows;
  t.heights.assign(static_cast<std::size_t>(columns) * static_cast<std::size_t>(rows), 0.0);
  return t;
}

// file rows run from +y down (a map seen from above); the grid's rows from -y up
void FlipRows(std::vector<double>& samples, int columns, int rows) {
  for (int r = 0; r < rows / 2; ++r)
    std::swap_ranges(samples.begin() + static_cast<std::ptrdiff_t>(r) * columns,
                     samples.begin() + static_cast<std::ptrdiff_t>(r + 1) * columns,
                     samples.begin() + static_cast<std::ptrdiff_t>(rows - 1 - r) * columns);
}

}  // namespace

double Terrain::Highest() const {
  return heights.empty() ? 0.0 : *std::max_element(heights.begin(), heights.end());
}

double Terrain::Lowest() const {
  return heights.empty() ? 0.0 : *std::min_element(heights.begin(), heights.end());
}

double Terrain::HeightAt(const Eigen::Vector2d& point) const {
  if (heights.empty()) return 0.0;
  const double u = (point.x() - origin.x()) / spacing.x();
  const double v = (point.y() - origin.y()) / spacing.y();
  if (!(u >= 0 && v >= 0 && u <= columns - 1 && v <= rows - 1)) return 0.0;
  const int c = std::min(static_cast<int>(u), columns - 2);
  const int r = std::min(static_cast<int>(v), rows - 2);
  const double fu = u - c, fv = v - r;
  const double h00 = Sample(c, r), h10 = Sample(c + 1, r), h01 = Sample(c, r + 1),
               h11 = Sample(c + 1, r + 1);
  // below the diagonal (fu >= fv): the triangle (00, 10, 11); above it (00, 11, 01)
  if (fu >= fv) return h00 + (h10 - h00) * fu + (h11 - h10) * fv;
  return h00 + (h11 - h01) * fu + (h01 - h00) * fv;
}

double Terrain::HighestWithin(const Eigen::Vector2d& centre, double radius) const {
  if (heights.empty()) return 0.0;
  // the samples within the square and the surface at its corners and edges (a plane's
  // highest point over a rectangle is at a sample or on the rectangle's border)
  const auto column = [&](double x) { return (x - origin.x()) / spacing.x(); };
  const auto row = [&](double y) { return (y - origin.y()) / spacing.y(); };
  const double c0 = std::max(0.0, std::ceil(column(centre.x() - radius)));
  const double c1 = std::min(columns - 1.0, std::floor(column(centre.x() + radius)));
  const double r0 = std::max(0.0, std::ceil(row(centre.y() - radius)));
  const double r1 = std::min(rows - 1.0, std::floor(row(centre.y() + radius)));
  double highest = 0.0;
  for (int r = static_cast<int>(r0); r <= static_cast<int>(r1); ++r)
    for (int c = static_cast<int>(c0); c <= static_cast<int>(c1); ++c)
      highest = std::max(highest, Sample(c, r));
  // the square's border: its corners and where it crosses a grid line or a cell's diagonal
  const double x0 = centre.x() - radius, x1 = centre.x() + radius;
  const double y0 = centre.y() - radius, y1 = centre.y() + radius;
  const auto consider = [&](double x, double y) {
    if (x >= x0 && x <= x1 && y >= y0 && y <= y1) highest = std::max(highest, HeightAt({x, y}));
  };
  for (double y : {y0, y1}) {
    consider(x0, y);
    consider(x1, y);
    const double v = row(y), f = v - std::floor(v);
    for (int c = static_cast<int>(c0) - 1; c <= static_cast<int>(c1) + 1; ++c) {
      consider(origin.x() + c * spacing.x(), y);
      consider(origin.x() + (c + f) * spacing.x(), y);
    }
  }
  for (double x : {x0, x1}) {
    const double u = column(x), f = u - std::floor(u);
    for (int r = static_cast<int>(r0) - 1; r <= static_cast<int>(r1) + 1; ++r) {
      consider(x, origin.y() + r * spacing.y());
      consider(x, origin.y() + (r + f) * spacing.y());
    }
  }
  return highest;
}

void TerrainTriangles(const Terrain& t, std::vector<float>& vertices, std::vector<int>& indices) {
  vertices.clear();
  indices.clear();
  if (!t.present()) return;
  const auto add = [&](double x, double y, double z) {
    vertices.push_back(static_cast<float>(x));
    vertices.push_back(static_cast<float>(y));
    vertices.push_back(static_cast<float>(z));
    return static_cast<int>(vertices.size() / 3 - 1);
  };
  for (int r = 0; r < t.rows; ++r)
    for (int c = 0; c < t.columns; ++c)
      add(t.origin.x() + c * t.spacing.x(), t.origin.y() + r * t.spacing.y(), t.Sample(c, r));
  const auto at = [&](int c, int r) { return r * t.columns + c; };
  for (int r = 0; r + 1 < t.rows; ++r) {
    for (int c = 0; c + 1 < t.columns; ++c) {
      // split along the diagonal (c, r) - (c + 1, r + 1), counter-clockwise from above
      indices.insert(indices.end(), {at(c, r), at(c + 1, r), at(c + 1, r + 1)});
      indices.insert(indices.end(), {at(c, r), at(c + 1, r + 1), at(c, r + 1)});
    }
  }
  // the skirt: the border walked counter-clockwise from above, each edge a wall to z = 0 facing
  // outwards
  std::vector<int> border;
  for (int c = 0; c < t.columns; ++c) border.push_back(at(c, 0));
  for (int r = 1; r < t.rows; ++r) border.push_back(at(t.columns - 1, r));
  for (int c = t.columns - 2; c >= 0; --c) border.push_back(at(c, t.rows - 1));
  for (int r = t.rows - 2; r >= 1; --r) border.push_back(at(0, r));
  const std::size_t n = border.size();
  std::vector<int> foot(n);
  for (std::size_t k = 0; k < n; ++k) {
    const auto v = static_cast<std::size_t>(border[k]) * 3;
    foot[k] = add(vertices[v], vertices[v + 1], 0.0);
  }
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t next = (k + 1) % n;
    // a wall of zero height adds nothing
    if (t.heights[static_cast<std::size_t>(border[k])] == 0.0 &&
        t.heights[static_cast<std::size_t>(border[next])] == 0.0)
      continue;
    indices.insert(indices.end(), {foot[k], foot[next], border[next]});
    indices.insert(indices.end(), {foot[k], border[next], border[k]});
  }
}

Terrain RoughTerrain(const Eigen::Vector2d& origin, double cell, int columns, int rows,
                     double amplitude, std::uint64_t seed) {
  Terrain t = Grid("rough", origin, Eigen::Vector2d(cell, cell), columns, rows);
  evorof::Rng rng(evorof::DeriveSeed(seed, "terrain"));
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < columns; ++c) {
      const double draw = rng.Uniform();  // drawn for every sample: the border keeps the order
      const bool border = r == 0 || c == 0 || r == rows - 1 || c == columns - 1;
      t.heights[static_cast<std::size_t>(r) * columns + c] = border ? 0.0 : amplitude * draw;
    }
  }
  return t;
}

Terrain SlopeTerrain(const Eigen::Vector2d& origin, const Eigen::Vector2d& size, double degrees) {
  // a plane: any grid of it is it exactly; samples at most kSlopeCell apart give an engine
  // several contact points under a small body (MuJoCo's hfield one per triangle prism)
  const auto samples = [](double length) {
    return std::clamp(static_cast<int>(std::ceil(length / kSlopeCell)), 1, kMaxTerrainCells) + 1;
  };
  const int columns = samples(size.x()), rows = samples(size.y());
  Terrain t = Grid("slope", origin,
                   Eigen::Vector2d(size.x() / (columns - 1), size.y() / (rows - 1)), columns, rows);
  const double tangent = std::tan(degrees * std::numbers::pi / 180.0);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < columns; ++c)
      t.heights[static_cast<std::size_t>(r) * columns + c] =
          c == columns - 1 ? tangent * size.x() : tangent * (c * t.spacing.x());
  return t;
}

Terrain StepsTerrain(const Eigen::Vector2d& origin, const Eigen::Vector2d& size, double height,
                     double depth) {
  const int per_step = static_cast<int>(std::ceil(depth / kStepRiser - 1e-9));
  const double riser = depth / per_step;
  const int columns = static_cast<int>(std::llround(size.x() / riser)) + 1;
  Terrain t = Grid("steps", origin, Eigen::Vector2d(riser, size.y()), columns, 2);
  for (int c = 0; c < columns; ++c) {
    const double h = height * (c / per_step);
    t.heights[static_cast<std::size_t>(c)] = h;
    t.heights[static_cast<std::size_t>(columns + c)] = h;
  }
  return t;
}

namespace {

// A PNG read from memory with libpng's own reader, so that the samples are the stored ones (the
// simplified API converts by the file's gamma). libpng reports an error by longjmp back to the
// stage that set it: the stages hold nothing with a destructor.
struct PngRead {
  png_structp png = nullptr;
  png_infop info = nullptr;
  const std::string* bytes = nullptr;
  std::size_t at = 0;
  char message[256] = "";
  ~PngRead() {
    if (png) png_destroy_read_struct(&png, info ? &info : nullptr, nullptr);
  }
};

void PngError(png_structp png, png_const_charp text) {
  auto* r = static_cast<PngRead*>(png_get_error_ptr(png));
  std::snprintf(r->message, sizeof r->message, "%s", text);
  png_longjmp(png, 1);
}

void PngWarning(png_structp, png_const_charp) {}

void PngBytes(png_structp png, png_bytep out, png_size_t n) {
  auto* r = static_cast<PngRead*>(png_get_io_ptr(png));
  if (r->bytes->size() - r->at < n) png_error(png, "the file ends early");
  std::memcpy(out, r->bytes->data() + r->at, n);
  r->at += n;
}

// the header, and the reader set to give 8 or 16-bit gray rows; false on an error
bool PngHeader(PngRead& r, png_uint_32& width, png_uint_32& height, int& depth, int& colour) {
  if (setjmp(png_jmpbuf(r.png))) return false;
  png_set_read_fn(r.png, &r, &PngBytes);
  png_read_info(r.png, r.info);
  int interlace = 0, compression = 0, filter = 0;
  png_get_IHDR(r.png, r.info, &width, &height, &depth, &colour, &interlace, &compression, &filter);
  if (colour == PNG_COLOR_TYPE_GRAY && depth < 8) png_set_expand_gray_1_2_4_to_8(r.png);
  png_set_interlace_handling(r.png);
  png_read_update_info(r.png, r.info);
  return true;
}

bool PngPixels(PngRead& r, png_bytepp rows) {
  if (setjmp(png_jmpbuf(r.png))) return false;
  png_read_image(r.png, rows);
  return true;
}

}  // namespace

std::vector<double> ReadHeightPng(const std::string& path, int& columns, int& rows) {
  const auto fail = [&](const std::string& reason) {
    throw Error("cannot read the heightfield PNG '" + evorof::PrintableExcerpt(path, 80) +
                "': " + reason);
  };
  std::string bytes;
  try {
    bytes = ReadInputFile(path);
  } catch (const Error& e) {
    fail(e.what());
  }
  PngRead r;
  r.bytes = &bytes;
  r.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &r, &PngError, &PngWarning);
  if (r.png) r.info = png_create_info_struct(r.png);
  if (!r.png || !r.info) fail("out of memory");
  png_uint_32 width = 0, height = 0;
  int depth = 0, colour = 0;
  if (!PngHeader(r, width, height, depth, colour)) fail(r.message);
  if (colour != PNG_COLOR_TYPE_GRAY) fail("not a grayscale image without alpha (1 to 16 bits)");
  if (width < 2 || height < 2 || width > kMaxSamples || height > kMaxSamples) {
    fail(std::to_string(width) + " x " + std::to_string(height) + " pixels: from 2 to " +
         std::to_string(kMaxSamples) + " a side");
  }
  columns = static_cast<int>(width);
  rows = static_cast<int>(height);
  const std::size_t stride = png_get_rowbytes(r.png, r.info);
  std::vector<png_byte> pixels(stride * height);
  std::vector<png_bytep> row_pointers(height);
  for (png_uint_32 k = 0; k < height; ++k) row_pointers[k] = pixels.data() + k * stride;
  if (!PngPixels(r, row_pointers.data())) fail(r.message);
  // the stored samples: 8-bit (or fewer, widened) over 255, 16-bit big-endian over 65535
  std::vector<double> samples(static_cast<std::size_t>(columns) * static_cast<std::size_t>(rows));
  for (int y = 0; y < rows; ++y) {
    const png_byte* row = row_pointers[static_cast<std::size_t>(y)];
    for (int x = 0; x < columns; ++x) {
      samples[static_cast<std::size_t>(y) * columns + x] =
          depth == 16 ? ((row[2 * x] << 8) | row[2 * x + 1]) / 65535.0 : row[x] / 255.0;
    }
  }
  FlipRows(samples, columns, rows);
  return samples;
}

std::vector<double> ParseHeightCsv(const std::string& text, const std::string& path, int& columns,
                                   int& rows) {
  std::vector<double> samples;
  columns = 0;
  rows = 0;
  std::istringstream in(text);
  std::string raw;
  int number = 0, first_line = 0;
  while (std::getline(in, raw)) {
    ++number;
    const auto fail = [&](const std::string& message) {
      throw Error(SourceLocation{path, number, "terrain"}, message);
    };
    if (!raw.empty() && raw.back() == '\r') raw.pop_back();
    if (const std::size_t bad = evorof::FirstInvalidUtf8(raw); bad != std::string::npos)
      fail("invalid UTF-8 at column " + std::to_string(bad + 1));
    const std::size_t start = raw.find_first_not_of(" \t");
    if (start == std::string::npos || raw[start] == '#') continue;
    int count = 0;
    std::size_t at = 0;
    while (true) {
      const std::size_t comma = raw.find(',', at);
      std::string word =
          raw.substr(at, comma == std::string::npos ? std::string::npos : comma - at);
      const std::size_t lo = word.find_first_not_of(" \t"), hi = word.find_last_not_of(" \t");
      word = lo == std::string::npos ? "" : word.substr(lo, hi - lo + 1);
      std::string quoted = "'";  // appended: GCC 12 warns falsely on a chain of string +
      quoted.append(evorof::PrintableExcerpt(word, 40)).append("'");
      char* end = nullptr;
      const double value = std::strtod(word.c_str(), &end);
      if (word.empty() || end != word.c_str() + word.size() ||
          word.find_first_of("xX") != std::string::npos)
        fail("value " + std::to_string(count + 1) + ": " + quoted + " is not a decimal number");
      if (!std::isfinite(value)) fail(quoted + " is not finite");
      if (value < 0 || value > 1e4) fail(quoted + " is outside [0, 1e4]");
      if (++count > kMaxSamples)
        fail("more than " + std::to_string(kMaxSamples) + " values in a row");
      samples.push_back(value);
      if (comma == std::string::npos) break;
      at = comma + 1;
    }
    if (rows == 0) {
      columns = count;
      first_line = number;
    } else if (count != columns) {
      fail(std::to_string(count) + " values, but the first row (line " +
           std::to_string(first_line) + ") has " + std::to_string(columns));
    }
    if (++rows > kMaxSamples) fail("more than " + std::to_string(kMaxSamples) + " rows");
  }
  if (rows < 2 || columns < 2) {
    throw Error(SourceLocation{path, number, "terrain"},
                "a grid needs at least 2 rows of at least 2 values (has " + std::to_string(rows) +
                    " x " + std::to_string(columns) + ")");
  }
  FlipRows(samples, columns, rows);
  return samples;
}

}  // namespace robot3d
