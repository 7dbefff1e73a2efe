/// @file
/// selpd's web console: a page at `GET /` (HTML, CSS and JavaScript from
/// server/console/, and the request examples of data/examples/) compiled
/// into the binary, so that nothing is fetched from elsewhere at run time.
/// The page talks to the public JSON API with relative URLs, so it also
/// works behind a proxy and, with its API key field, with authentication.
#pragma once

#include "selp/server/http_server.h"

namespace selp::server {

/// Registers `GET /`, `/console/console.css`, `/console/console.js` and
/// `/console/examples.json` on `server`. They need no API key: a browser
/// cannot send one when it loads a page, and they hold no data.
void AddConsoleRoutes(HttpServer& server);

}  // namespace selp::server
