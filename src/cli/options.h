// The numeric options of every command, parsed by the one number parser (config/number.h)
// with their ranges: a value out of range, not a number, or a syntax other than the scenario
// files' (0x10, inf, 1e999) is refused with exit 2 and one line naming the option, the
// value and what was expected. Options are declared as text (CLI11 converts nothing) and
// parsed here when the command runs.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "campaign/campaign.h"
#include "campaign/engine.h"

namespace uamc::cli {

/// The most OpenMP threads an option may ask for (0 = all the cores the process may use).
inline constexpr std::int64_t kMaxThreads = 1024;

/// An integer in [lo, hi].
std::int64_t option_integer(const std::string& option, const std::string& text, std::int64_t lo, std::int64_t hi);
/// A seed: an integer in [0, 2^64 - 1].
std::uint64_t option_seed(const std::string& option, const std::string& text);
/// A finite number in [lo, hi]; `unit` (e.g. "s") is named in the message.
double option_number(const std::string& option, const std::string& text, double lo, double hi, const std::string& unit = "");
/// A finite number that is one of `allowed`.
double option_choice(const std::string& option, const std::string& text, const std::vector<double>& allowed);
/// --threads: "" (not given) is 0 (all cores); else 0 to kMaxThreads.
int option_threads(const std::string& text, const std::string& option = "--threads");
/// --shard I/N: two integers, 0 <= I < N.
Shard option_shard(const std::string& text);

/// `text` quoted for a POSIX shell when it needs it (a resume hint the user pastes).
std::string shell_quote(const std::string& text);

}  // namespace uamc::cli
