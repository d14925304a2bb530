// File names as JSON text. A Linux file name is any bytes but '/' and NUL, JSON text is UTF-8:
// a deck, mesh or output path that is not UTF-8 (a Latin-1 name, say) is still a valid
// argument, and it reaches summary.json and crack.json. nlohmann::json refuses to dump a string
// that is not UTF-8 (type_error.316), so every path goes into JSON through valid_utf8.
#pragma once

#include <string>
#include <string_view>

namespace lsma {

/// `bytes` as UTF-8 text: unchanged when it is UTF-8 already (RFC 3629: no overlong forms, no
/// surrogates, nothing above U+10FFFF); otherwise every byte that does not belong to a
/// well-formed sequence becomes U+FFFD, the replacement character.
std::string valid_utf8(std::string_view bytes);

}  // namespace lsma
