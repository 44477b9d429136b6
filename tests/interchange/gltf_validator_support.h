// The Khronos glTF Validator run on files the tests wrote
// (tests/interchange/gltf_validate.js under node), and a program runner.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "tests/test_support.h"

namespace mocapdb::testing {

// Runs `argv[0]` (searched on PATH) with the arguments; output captured.
CommandResult RunProgram(const std::vector<std::string>& argv);

struct ValidatorReport {
  bool available = false;  // false: node or the validator is absent (why in `text`)
  bool clean = false;      // no error and no warning in any file
  std::string text;        // one JSON line per file, or why it could not run
};

ValidatorReport ValidateGltf(const std::vector<std::filesystem::path>& files);

}  // namespace mocapdb::testing

// Validates the files, skipping the test with the reason when the validator is
// absent, failing it with the report when any file has an error or warning.
#define MOCAPDB_EXPECT_VALID_GLTF(files)                                                         \
  do {                                                                                           \
    const ::mocapdb::testing::ValidatorReport report_ = ::mocapdb::testing::ValidateGltf(files); \
    if (!report_.available) GTEST_SKIP() << report_.text;                                        \
    EXPECT_TRUE(report_.clean) << report_.text;                                                  \
  } while (false)
