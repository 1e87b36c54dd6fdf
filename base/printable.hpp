#pragma once
// Text from files and users made safe for one line of a terminal.

#include <cstddef>
#include <string>
#include <string_view>

namespace cagebench {

// `text` safe to print on one terminal line: control characters and bytes that are not part of
// valid UTF-8 written as \xNN, and cut after `max_bytes` input bytes (then ending in "...").
std::string printable_text(std::string_view text, std::size_t max_bytes = 1000);

}  // namespace cagebench
