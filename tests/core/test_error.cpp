// The error conventions of core/error.hpp: LSMA_REQUIRE is on in every build, LSMA_ASSERT
// only where NDEBUG is not defined (Debug, the sanitizer build of CI), both throw
// InternalError with file:line and the condition; and the exit code and message the program
// gives each kind of error (2 input, 3 unsolvable, 4 internal).
#include <gtest/gtest.h>

#include <functional>
#include <stdexcept>
#include <string>

#include "lsma/core/error.hpp"
#include "lsma/mesh/structured_mesh.hpp"

namespace lsma {
namespace {

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InternalError& e) {
    return e.what();
  }
  return "";
}

TEST(Require, ThrowsInternalErrorNamingFileLineConditionAndMessage) {
  const int two = 2;
  int line = 0;
  const std::string what = message_of([&] {
    line = __LINE__ + 1;
    LSMA_REQUIRE(two == 3, "two is " + std::to_string(two));
  });
  // The path is relative to the repository, so a reader finds the line.
  EXPECT_EQ(what, "tests/core/test_error.cpp:" + std::to_string(line) +
                      ": check `two == 3` failed: two is 2");
}

TEST(Require, BuildsItsMessageOnlyWhenTheCheckFails) {
  int built = 0;
  const auto msg = [&] {
    ++built;
    return std::string("never");
  };
  EXPECT_NO_THROW(LSMA_REQUIRE(1 + 1 == 2, msg()));
  EXPECT_EQ(built, 0);
  EXPECT_THROW(LSMA_REQUIRE(1 + 1 == 3, msg()), InternalError);
  EXPECT_EQ(built, 1);
}

TEST(Require, IsNoInputErrorSoNoInputHandlerCatchesIt) {
  // dynamic_run adds the deck's position to the InputErrors of the integrator; an
  // InternalError must pass through such a handler untouched.
  bool caught_as_input = false, caught_as_internal = false;
  try {
    try {
      LSMA_REQUIRE(false, "x");
    } catch (const InputError&) {
      caught_as_input = true;
    }
  } catch (const InternalError&) {
    caught_as_internal = true;
  }
  EXPECT_FALSE(caught_as_input);
  EXPECT_TRUE(caught_as_internal);
}

// A library function called in a way no deck can reach: the deck refuses cells < 1 before
// rectangle_mesh runs, so a zero count is the caller's bug, in Release as in Debug.
TEST(Require, GuardsALibraryFunctionCalledWrongly) {
  RectangleSpec spec;
  spec.nx = 0;
  spec.ny = 2;
  spec.lx = spec.ly = 1.0;
  EXPECT_THROW(rectangle_mesh(spec), InternalError);
  try {
    rectangle_mesh(spec);
  } catch (...) {
    const ErrorReport r = report_error(std::current_exception());
    EXPECT_EQ(r.exit_code, 4);
    EXPECT_EQ(r.message.rfind("lsma: internal error: src/lsma/mesh/structured_mesh.cpp:", 0), 0u)
        << r.message;
  }
}

TEST(Assert, IsActiveExactlyInBuildsWithoutNDEBUG) {
  int evaluated = 0;
  const auto check = [&] {
    ++evaluated;
    return false;
  };
#ifdef NDEBUG
  // Release: compiled out, the condition is not even evaluated.
  EXPECT_NO_THROW(LSMA_ASSERT(check()));
  EXPECT_EQ(evaluated, 0);
  EXPECT_FALSE(assertions_enabled());
#else
  int line = 0;
  const std::string what = message_of([&] {
    line = __LINE__ + 1;
    LSMA_ASSERT(check());
  });
  EXPECT_EQ(evaluated, 1);
  EXPECT_EQ(what, "tests/core/test_error.cpp:" + std::to_string(line) + ": check `check()` failed");
  // The library was compiled the same way as this test (its LSMA_ASSERTs are live too).
  EXPECT_TRUE(assertions_enabled());
#endif
}

TEST(Assert, PassesSilentlyWhenTheConditionHolds) {
  int evaluated = 0;
  EXPECT_NO_THROW(LSMA_ASSERT(++evaluated > 0));
  EXPECT_EQ(evaluated, assertions_enabled() ? 1 : 0);
}

ErrorReport report_of_throwing(const std::function<void()>& f) {
  try {
    f();
  } catch (...) {
    return report_error(std::current_exception());
  }
  ADD_FAILURE() << "nothing thrown";
  return {};
}

TEST(ErrorReport, MapsEachKindToItsExitCodeAndPrefix) {
  const ErrorReport input = report_of_throwing([] {
    throw InputError(SourcePos{"deck.toml", 3, 7}, "key 'x': bad");
  });
  EXPECT_EQ(input.exit_code, 2);
  EXPECT_EQ(input.message, "deck.toml:3:7: key 'x': bad");

  const ErrorReport solve = report_of_throwing([] { throw SolveError("singular stiffness"); });
  EXPECT_EQ(solve.exit_code, 3);
  EXPECT_EQ(solve.message, "error: singular stiffness");

  // A run that went wrong on its way (run/run_guard.hpp): exit 3 too, and said so.
  const ErrorReport failed = report_of_throwing([] { throw RunFailure("step 7: u is nan"); });
  EXPECT_EQ(failed.exit_code, 3);
  EXPECT_EQ(failed.message, "error: run failed: step 7: u is nan");

  const ErrorReport internal = report_of_throwing([] { LSMA_REQUIRE(false, "bug"); });
  EXPECT_EQ(internal.exit_code, 4);
  EXPECT_EQ(internal.message.rfind("lsma: internal error: tests/core/test_error.cpp:", 0), 0u)
      << internal.message;
  EXPECT_NE(internal.message.find("check `false` failed: bug"), std::string::npos);

  // Anything else is not the input's fault either.
  const ErrorReport other = report_of_throwing([] { throw std::runtime_error("boom"); });
  EXPECT_EQ(other.exit_code, 4);
  EXPECT_EQ(other.message, "lsma: internal error: boom");
  const ErrorReport alien = report_of_throwing([] { throw 42; });
  EXPECT_EQ(alien.exit_code, 4);
  EXPECT_EQ(alien.message.rfind("lsma: internal error:", 0), 0u);
}

}  // namespace
}  // namespace lsma
