#pragma once
// JSON values for the files tide writes (tide bench --json).

#include <string>
#include <string_view>

namespace tide {

// A JSON string literal of `text` (a scene path may hold quotes, backslashes, controls). JSON
// text is Unicode: bytes that are not well-formed UTF-8 (a path in another encoding) are
// written as U+FFFD, the replacement character, one for each maximal subpart (Unicode 15,
// Sec. 3.9).
std::string json_string(std::string_view text);

// A JSON number: the shortest text that reads back as the same double; null where it is not
// finite (JSON has no infinity or NaN).
std::string json_number(double v);

}  // namespace tide
