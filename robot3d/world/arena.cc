#include "robot3d/world/arena.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "evorof/common/utf8.h"
#include "robot3d/common/error.h"

namespace robot3d {
namespace {

// the largest magnitude of any number in an arena file
constexpr double kArenaNumberLimit = 1e4;

struct LineReader {
  std::string file;
  int line;
  std::string keyword;
  std::vector<std::string> words;

  [[noreturn]] void Fail(const std::string& message) const {
    throw Error(SourceLocation{file, line, evorof::PrintableExcerpt(keyword, 40)}, message);
  }
  void Expect(std::size_t lo, std::size_t hi, const char* usage) const {
    if (words.size() < lo || words.size() > hi) Fail(std::string("usage: ") + usage);
  }
  double Number(std::size_t k) const {
    char* end = nullptr;
    const double value = std::strtod(words[k].c_str(), &end);
    std::string word = "'";
    word.append(evorof::PrintableExcerpt(words[k], 40)).append("'");
    // decimal only, as URDF numbers: strtod would take 0x10 as 16
    if (end == words[k].c_str() || *end != '\0' ||
        words[k].find_first_of("xX") != std::string::npos)
      Fail(word + " is not a decimal number");
    if (!std::isfinite(value)) Fail(word + " is not finite");
    // coordinates, sizes, heights, frictions and angles alike (ODE takes no 1e300 m box)
    if (std::abs(value) > kArenaNumberLimit)
      Fail(word + " is outside the sanity range [-1e4, 1e4]");
    return value;
  }
  double Positive(std::size_t k) const {
    const double value = Number(k);
    if (!(value > 0)) {
      std::string message = "'";
      message.append(evorof::PrintableExcerpt(words[k], 40)).append("' must be > 0");
      Fail(message);
    }
    return value;
  }
};

}  // namespace

Arena ParseArena(const std::string& text, const std::string& file) {
  Arena arena;
  arena.file = file;
  std::istringstream in(text);
  std::string raw;
  int number = 0;
  // an open maze block: origin, cell size, height and the next row index
  bool in_maze = false;
  double maze_x = 0, maze_y = 0, maze_cell = 0, maze_height = 0;
  int maze_row = 0, maze_line = 0, maze_walls = 0;
  // a maze without a wall cell (no 'row' line, or only '.'): refused at its line
  auto close_maze = [&] {
    if (in_maze && maze_walls == 0)
      LineReader{file, maze_line, "maze", {}}.Fail(
          maze_row == 0 ? "the maze has no 'row' line" : "the maze's rows hold no wall cell 'X'");
    in_maze = false;
  };
  // the line of the first 'ground' and 'obstacle_friction' line: a second one contradicts it
  int ground_line = 0, obstacle_friction_line = 0;
  auto once = [](LineReader& r, int& first) {
    if (first > 0)
      r.Fail("a second '" + r.keyword + "' line (the first is line " + std::to_string(first) +
             ")");
    first = r.line;
  };
  while (std::getline(in, raw)) {
    ++number;
    LineReader r{file, number, "", {}};
    if (!raw.empty() && raw.back() == '\r') raw.pop_back();
    // one line of text: a NUL or another control character is no word separator
    for (std::size_t k = 0; k < raw.size(); ++k) {
      const auto c = static_cast<unsigned char>(raw[k]);
      if ((c < 0x20 && c != '\t') || c == 0x7f)
        r.Fail("control character " + std::to_string(c) + " at column " + std::to_string(k + 1));
    }
    if (const std::size_t bad = evorof::FirstInvalidUtf8(raw); bad != std::string::npos)
      r.Fail("invalid UTF-8 at column " + std::to_string(bad + 1));
    std::istringstream words(raw);
    std::string word;
    while (words >> word) r.words.push_back(word);
    if (r.words.empty() || r.words[0][0] == '#') continue;
    r.keyword = r.words[0];
    if (r.keyword != "row") close_maze();
    if (r.keyword == "ground") {
      r.Expect(2, 3, "ground none | ground friction MU");
      once(r, ground_line);
      if (r.words[1] == "none") {
        arena.ground = false;
      } else if (r.words[1] == "friction" && r.words.size() == 3) {
        arena.ground_friction = r.Number(2);
        if (arena.ground_friction < 0) r.Fail("friction must be >= 0");
      } else {
        r.Fail("usage: ground none | ground friction MU");
      }
    } else if (r.keyword == "obstacle_friction") {
      r.Expect(2, 2, "obstacle_friction MU");
      once(r, obstacle_friction_line);
      arena.obstacle_friction = r.Number(1);
      if (arena.obstacle_friction < 0) r.Fail("friction must be >= 0");
    } else if (r.keyword == "wall") {
      r.Expect(7, 7, "wall X0 Y0 X1 Y1 HEIGHT THICKNESS");
      const Eigen::Vector2d a(r.Number(1), r.Number(2)), b(r.Number(3), r.Number(4));
      const double height = r.Positive(5), thickness = r.Positive(6);
      const double length = (b - a).norm();
      if (!(length > 0)) r.Fail("the wall's two ends coincide");
      ArenaBox box{"wall",
                   Eigen::Vector3d(0.5 * (a.x() + b.x()), 0.5 * (a.y() + b.y()), 0.5 * height),
                   Eigen::Vector3d(length + thickness, thickness, height),
                   std::atan2(b.y() - a.y(), b.x() - a.x()), number};
      arena.boxes.push_back(box);
    } else if (r.keyword == "box") {
      r.Expect(6, 7, "box CX CY SX SY SZ [YAW_DEG]");
      const double sz = r.Positive(5);
      ArenaBox box{"box", Eigen::Vector3d(r.Number(1), r.Number(2), 0.5 * sz),
                   Eigen::Vector3d(r.Positive(3), r.Positive(4), sz),
                   r.words.size() == 7 ? r.Number(6) * std::numbers::pi / 180.0 : 0.0, number};
      arena.boxes.push_back(box);
    } else if (r.keyword == "target") {
      r.Expect(5, 5, "target NAME CX CY RADIUS");
      for (const TargetZone& t : arena.targets) {
        if (t.name == r.words[1]) r.Fail("duplicate target zone '" + r.words[1] + "'");
      }
      arena.targets.push_back(
          {r.words[1], Eigen::Vector2d(r.Number(2), r.Number(3)), r.Positive(4)});
    } else if (r.keyword == "maze") {
      r.Expect(5, 5, "maze X0 Y0 CELL HEIGHT   (then one 'row' line per maze row)");
      maze_x = r.Number(1);
      maze_y = r.Number(2);
      maze_cell = r.Positive(3);
      maze_height = r.Positive(4);
      maze_row = 0;
      maze_walls = 0;
      maze_line = number;
      in_maze = true;
    } else if (r.keyword == "row") {
      if (!in_maze) r.Fail("'row' must follow a 'maze' line or another 'row'");
      r.Expect(2, 2, "row CELLS   (X = wall cell, . = free)");
      const std::string& cells = r.words[1];
      for (std::size_t c = 0; c < cells.size(); ++c) {
        if (cells[c] == '.') continue;
        if (cells[c] != 'X')
          r.Fail(std::string("maze cells are 'X' (wall) or '.' (free), got '")
                     .append(evorof::PrintableExcerpt(cells, 80))
                     .append("'"));
        arena.boxes.push_back(
            {"maze",
             Eigen::Vector3d(maze_x + (static_cast<double>(c) + 0.5) * maze_cell,
                             maze_y - (maze_row + 0.5) * maze_cell, 0.5 * maze_height),
             Eigen::Vector3d(maze_cell, maze_cell, maze_height), 0.0, number});
        ++maze_walls;
      }
      ++maze_row;
    } else {
      r.Fail("unknown arena keyword (ground, obstacle_friction, wall, box, target, maze, row)");
    }
  }
  close_maze();
  return arena;
}

Eigen::Vector4d ArenaExtent(const Arena& arena, double half_size) {
  Eigen::Vector4d e(-half_size, -half_size, half_size, half_size);
  auto cover = [&e](double x, double y) {
    e[0] = std::min(e[0], x);
    e[1] = std::min(e[1], y);
    e[2] = std::max(e[2], x);
    e[3] = std::max(e[3], y);
  };
  for (const ArenaBox& box : arena.boxes) {
    const Eigen::Rotation2Dd turn(box.yaw);
    for (double sx : {-0.5, 0.5}) {
      for (double sy : {-0.5, 0.5}) {
        const Eigen::Vector2d corner =
            box.center.head<2>() + turn * Eigen::Vector2d(sx * box.size.x(), sy * box.size.y());
        cover(corner.x(), corner.y());
      }
    }
  }
  for (const TargetZone& t : arena.targets) {
    cover(t.center.x() - t.radius, t.center.y() - t.radius);
    cover(t.center.x() + t.radius, t.center.y() + t.radius);
  }
  return e;
}

double ObstacleClearance(const Arena& arena, const Eigen::Vector2d& point) {
  double nearest = std::numeric_limits<double>::infinity();
  for (const ArenaBox& box : arena.boxes) {
    // the point in the box's frame, then its distance to the rectangle
    const Eigen::Vector2d local = Eigen::Rotation2Dd(-box.yaw) * (point - box.center.head<2>());
    const Eigen::Vector2d outside =
        (local.cwiseAbs() - 0.5 * box.size.head<2>()).cwiseMax(Eigen::Vector2d::Zero());
    nearest = std::min(nearest, outside.norm());
  }
  return nearest;
}

Arena LoadArenaFile(const std::string& path) { return ParseArena(ReadInputFile(path), path); }

}  // namespace robot3d
