#include "selp/server/console.h"

#include <string>

#include "console_files.h"

namespace selp::server {

void AddConsoleRoutes(HttpServer& server) {
  for (const internal::ConsoleFile& file : internal::ConsoleFiles()) {
    HttpResponse response;
    response.content_type = std::string(file.media_type) + "; charset=utf-8";
    response.body = std::string(file.body);
    // The files change with the binary only; revalidate after a restart.
    response.headers.emplace_back("Cache-Control", "no-cache");
    response.headers.emplace_back("X-Content-Type-Options", "nosniff");
    server.PublicRoute("GET", std::string(file.path),
                       [response = std::move(response)](const HttpRequest&)
                           -> Result<HttpResponse> { return response; });
  }
}

}  // namespace selp::server
