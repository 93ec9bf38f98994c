#pragma once
// Numbers read from text a person wrote: command-line values, SRDF attributes, Ipopt options.
#include <optional>
#include <string_view>

namespace torq {

/// The whole of `text`, blanks around it aside, as a finite number: nothing for "1abc", "nan",
/// "inf" or "". A leading '+' is taken, as a person writes it (std::from_chars does not).
std::optional<double> parse_finite_number(std::string_view text);

}  // namespace torq
