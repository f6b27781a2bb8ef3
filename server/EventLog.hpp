#pragma once
// One line per daemon event on stderr (job claimed, finished, recovered), whole lines even when
// several threads log at once.
#include <string_view>

namespace liqdem::service {

void log_event(std::string_view message);

}  // namespace liqdem::service
