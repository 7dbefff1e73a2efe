# libselp_service (selp::service): the HTTP API's JSON layer above core/,
# sim/ and the model backends. problem+json, every endpoint's JSON handler
# (including /simulate, which needs sim/'s ODE physics) and the one endpoint
# table (endpoints.h) that selpd, the CLI's in-process mode and `selp eval`
# register from. No sockets and no httplib: the transports stay in server/
# and client/.

add_library(selp_service STATIC
  src/backend_registry.cc
  src/endpoints.cc
  src/ltl_service.cc
  src/plan_service.cc
  src/problem.cc
  src/simulate_service.cc
  src/translate_service.cc
)
add_library(selp::service ALIAS selp_service)
target_include_directories(selp_service PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(selp_service PUBLIC selp_voting selp_plan selp_translate
                                          selp::sim
                                          nlohmann_json::nlohmann_json
                                   PRIVATE selp_draw)
