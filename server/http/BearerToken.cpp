#include "server/http/BearerToken.hpp"

namespace liqdem::service {

bool bearer_token_matches(std::string_view authorization_header, std::string_view token) {
  constexpr std::string_view kScheme = "Bearer ";
  if (!authorization_header.starts_with(kScheme)) return false;
  const auto given = authorization_header.substr(kScheme.size());
  unsigned char difference = given.size() == token.size() ? 0 : 1;
  for (std::size_t i = 0; i < token.size(); ++i) {
    difference |= static_cast<unsigned char>(token[i] ^ (i < given.size() ? given[i] : 0));
  }
  return difference == 0;
}

}  // namespace liqdem::service
