// The values of options, parsed the one way every subcommand and the server
// share: numbers, frame ranges and durations. Errors name the option (`what`).
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

#include "mocapdb/motion.h"
#include "mocapdb/status.h"

namespace mocapdb::cli {

// Parses a non-negative integer or a floating-point number; errors name `what`.
Result<uint64_t> ParseUnsigned(const std::string& text, const std::string& what);
Result<double> ParseDouble(const std::string& text, const std::string& what);

// Parses "A:B" (0-based, half-open; "A:" means to the end, ":B" from 0) against
// a motion of frame_count frames; the spellings "[A, B)" and "A-B" that older
// outputs printed read the same (spec/cli.md, "Frame ranges"). Errors name the
// argument.
Result<FrameRange> ParseFrameRange(const std::string& text, uint32_t frame_count);

// A duration with its unit: "500us", "2ms" or "1.5s" (spec/cli.md, "Time
// budgets"); a bare number is refused, for its unit would be a guess.
using Microseconds = std::chrono::duration<double, std::micro>;
Result<Microseconds> ParseDuration(const std::string& text, const std::string& what);
// `duration` in whole microseconds, rounded up (a budget of 0.5us is not none)
// and saturated at the largest count a signed 64-bit clock holds.
uint64_t WholeMicroseconds(Microseconds duration);

}  // namespace mocapdb::cli
