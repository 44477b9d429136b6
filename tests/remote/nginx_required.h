// The remote tests' skip without nginx, which CI (.ci/run) turns into a
// failure with MOCAPDB_REQUIRE_NGINX=1: there a skip would hide that nothing
// was tested. Tests only (the benchmark shares http_fixture_support, not this).
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <string_view>

#include "tests/remote/http_fixture_support.h"

#define MOCAPDB_SKIP_WITHOUT_NGINX()                                                         \
  do {                                                                                       \
    if (!::mocapdb::testing::NginxBinary().empty()) break;                                   \
    const char* required = std::getenv("MOCAPDB_REQUIRE_NGINX");                             \
    if (required != nullptr && std::string_view(required) == "1") {                          \
      FAIL() << "MOCAPDB_REQUIRE_NGINX=1 but nginx is not installed (scripts/install-deps)"; \
    }                                                                                        \
    GTEST_SKIP() << "nginx is not installed (scripts/install-deps)";                         \
  } while (false)
