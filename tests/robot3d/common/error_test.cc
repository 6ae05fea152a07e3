#include "robot3d/common/error.h"

#include <gtest/gtest.h>

#include <string>
#include <type_traits>

#include "evorof/common/error.h"

namespace robot3d {
namespace {

static_assert(std::is_base_of_v<evorof::Error, Error>, "robot3d::Error is an evorof::Error");

// one `catch (const evorof::Error&)` (exit code 2) sees robot3d's errors whole
TEST(Robot3dErrorTest, CaughtAsEvorofErrorWithMessageAndLocation) {
  try {
    throw Error(SourceLocation{"organism.urdf", 12, "joint 'j1'"}, "axis is zero");
  } catch (const evorof::Error& e) {
    EXPECT_STREQ(e.what(), "organism.urdf:12: joint 'j1': axis is zero");
    EXPECT_EQ(e.where().file, "organism.urdf");
    EXPECT_EQ(e.where().line, 12);
    EXPECT_EQ(e.where().element, "joint 'j1'");
    EXPECT_NE(dynamic_cast<const Error*>(&e), nullptr);
    return;
  }
  FAIL() << "robot3d::Error was not caught as evorof::Error";
}

TEST(Robot3dErrorTest, MessageOnlyHasEmptyLocation) {
  try {
    throw Error("no such file");
  } catch (const evorof::Error& e) {
    EXPECT_STREQ(e.what(), "no such file");
    EXPECT_TRUE(e.where().file.empty());
    EXPECT_EQ(e.where().line, 0);
    EXPECT_TRUE(e.where().element.empty());
    return;
  }
  FAIL() << "robot3d::Error was not caught as evorof::Error";
}

// a handler for robot3d::Error placed first still sees it first
TEST(Robot3dErrorTest, DerivedHandlerFirstStillMatches) {
  int handler = 0;
  try {
    throw Error(SourceLocation{"arena.txt", 3, ""}, "bad line");
  } catch (const Error& e) {
    handler = 1;
    EXPECT_EQ(e.where().line, 3);
  } catch (const evorof::Error&) {
    handler = 2;
  }
  EXPECT_EQ(handler, 1);
}

}  // namespace
}  // namespace robot3d
