// The dashboard page (server/dashboard.html), built into the binary so that the daemon serves it
// with no file beside it.
#pragma once

#include <string_view>

namespace grainstorm::server {

std::string_view dashboard_page();

}  // namespace grainstorm::server
