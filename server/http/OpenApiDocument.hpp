#pragma once
// server/openapi.json, compiled into the daemon (the build embeds the file's text).
#include <string_view>

namespace liqdem::service {

std::string_view openapi_document();

}  // namespace liqdem::service
