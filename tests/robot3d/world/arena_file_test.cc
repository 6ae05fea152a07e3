// Arena files read as one statement per line: lines that other readers would take apart
// differently (a NUL inside, hexadecimal numbers), a maze without walls and lines that
// contradict each other are refused with file:line.

#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "robot3d/common/error.h"
#include "robot3d/world/arena.h"

namespace robot3d {
namespace {

using ::testing::HasSubstr;
using namespace std::string_literals;

std::string ErrorOf(const std::string& text) {
  try {
    ParseArena(text, "a.arena");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(ArenaFileTest, RefusesWhatAnotherReaderWouldReadDifferently) {
  const struct {
    std::string text;
    const char* expected;
  } cases[] = {
      {"box 0 0 1 1 1\nbox 0 0 1\0 1 1\n"s, "a.arena:2: control character 0 at column 10"},
      {"wall 0 0 1 0 0.5 0.1\x1B[2J\n", "a.arena:1: control character 27 at column 21"},
      {"box 0x10 0 1 1 1\n", "a.arena:1: box: '0x10' is not a decimal number"},
      {"target t 0 0 0X1p-2\n", "a.arena:1: target: '0X1p-2' is not a decimal number"},
      {"maze 0 0 1 1\nbox 5 5 1 1 1\n", "a.arena:1: maze: the maze has no 'row' line"},
      {"maze 0 0 1 1\n", "a.arena:1: maze: the maze has no 'row' line"},
      {"# walls\nmaze 0 0 1 1\nrow ...\nrow ..\n", "a.arena:2: maze: the maze's rows hold no wall cell 'X'"},
      {"ground none\nground friction 0.5\n", "a.arena:2: ground: a second 'ground' line (the first is line 1)"},
      {"ground friction 1\n\nground friction 1\n", "a.arena:3: ground: a second 'ground' line (the first is line 1)"},
      {"obstacle_friction 1\nobstacle_friction 0.2\n", "a.arena:2: obstacle_friction: a second 'obstacle_friction' line"},
  };
  for (const auto& c : cases) {
    const std::string message = ErrorOf(c.text);
    EXPECT_THAT(message, HasSubstr(c.expected)) << c.text;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

TEST(ArenaFileTest, ReadsWhatIsOneStatementPerLine) {
  // a Windows line end, tabs between words, a maze closed by another statement or the end
  const Arena arena = ParseArena(
      "ground\tfriction 0.5\r\nmaze 0 0 1 1\nrow X.\nbox 3 3 1 1 1\nmaze 0 -5 1 1\nrow .X\n",
      "a.arena");
  EXPECT_DOUBLE_EQ(arena.ground_friction, 0.5);
  EXPECT_EQ(arena.boxes.size(), 3u);
  EXPECT_EQ(ErrorOf("box 1e0 -2.5E-1 1 1 1\n"), "");
}

}  // namespace
}  // namespace robot3d
