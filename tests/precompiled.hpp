// The headers most test programs include, compiled once (the test support
// library's precompiled header, reused by every test program: tests/
// CMakeLists.txt). Parsing them was a third of compiling a small test file
// (docs/development.md, "Build and test times"). Only the standard library's
// and the test frameworks' headers: precon's own are left to each file to
// include, so a file that misses one still fails to compile.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>
