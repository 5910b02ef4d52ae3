// Shared checks for the pose I/O tests.
#pragma once

#include <gtest/gtest.h>

#include <cstddef>
#include <functional>
#include <string>

#include "contactid/errors.hpp"

namespace contactid::io::test_support {

/// Runs `parse` and checks that it throws an InputError naming `file` and
/// `line`, whose reason contains every one of `reason_parts`.
inline void expect_input_error(const std::function<void()>& parse, const std::string& file,
                               std::size_t line, std::initializer_list<std::string> reason_parts) {
  try {
    parse();
    ADD_FAILURE() << "no InputError thrown; expected " << file << ":" << line;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), file) << e.what();
    EXPECT_EQ(e.line(), line) << e.what();
    // The text a user reads names them too: "file:line: reason".
    const std::string where = line > 0 ? file + ":" + std::to_string(line) + ": " : file + ": ";
    EXPECT_EQ(std::string(e.what()).rfind(where, 0), 0u) << e.what();
    for (const auto& part : reason_parts) {
      EXPECT_NE(e.reason().find(part), std::string::npos)
          << "reason lacks \"" << part << "\": " << e.what();
    }
  }
}

}  // namespace contactid::io::test_support
