#pragma once
// Checks an Authorization header against the daemon's token in time independent of where the
// first differing byte is, so response timing does not reveal the token.
#include <string_view>

namespace liqdem::service {

bool bearer_token_matches(std::string_view authorization_header, std::string_view token);

}  // namespace liqdem::service
