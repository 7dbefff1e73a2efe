# libselp_core: pure computation (LTL, automata, voting, ...). No sockets,
# no ODE, no httplib. Sub-libraries follow the dependency DAG
# common <- ltl <- automata <- voting; link structure enforces it.

add_library(selp_common STATIC
  src/common/allocator.cc
  src/common/check.cc
  src/common/error.cc
  src/common/json_request.cc
  src/common/log.cc
  src/common/stop_token.cc
  src/common/xml.cc
)
add_library(selp::common ALIAS selp_common)
target_include_directories(selp_common PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(selp_common PROPERTIES EXPORT_NAME common)
# spdlog is public: its logger type appears in log.h. selp_common is
# installed with the client (client/CMakeLists.txt); the project's warning
# options stay out of its installed interface.
target_link_libraries(selp_common PUBLIC tl::expected spdlog::spdlog
                                         nlohmann_json::nlohmann_json
                                         $<BUILD_INTERFACE:selp_options>)

add_library(selp_ltl STATIC
  src/ltl/formula.cc
  src/ltl/nnf.cc
  src/ltl/parser.cc
  src/ltl/printer.cc
  src/ltl/trace_eval.cc
)
add_library(selp::ltl ALIAS selp_ltl)
target_link_libraries(selp_ltl PUBLIC selp_common)

add_library(selp_automata STATIC
  src/automata/alphabet.cc
  src/automata/bdd.cc
  src/automata/dfa.cc
  src/automata/dfa_cache.cc
  src/automata/ltlf_to_dfa.cc
  src/automata/equivalence.cc
  src/automata/export.cc
  src/automata/ltl_to_gba.cc
  src/automata/buchi.cc
)
add_library(selp::automata ALIAS selp_automata)
target_include_directories(selp_automata PRIVATE src)
target_link_libraries(selp_automata PUBLIC selp_ltl PRIVATE nlohmann_json::nlohmann_json)

add_library(selp_domain STATIC
  src/domain/cost_model.cc
  src/domain/domain.cc
  src/domain/drone.cc
  src/domain/environment.cc
  src/domain/phrasing.cc
  src/domain/tabletop.cc
)
add_library(selp::domain ALIAS selp_domain)
target_link_libraries(selp_domain PUBLIC selp_common)

# The embedded planner's weights are compiled in from data/.
set(SELP_WEIGHTS_FILE ${PROJECT_SOURCE_DIR}/data/planner_weights.json)
set(SELP_PLANNER_WEIGHTS "")
if(EXISTS ${SELP_WEIGHTS_FILE})
  file(READ ${SELP_WEIGHTS_FILE} SELP_PLANNER_WEIGHTS)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${SELP_WEIGHTS_FILE})
endif()
configure_file(src/plan/shipped_weights.cc.in
               ${CMAKE_CURRENT_BINARY_DIR}/shipped_weights.cc @ONLY)

add_library(selp_plan STATIC
  src/plan/embedded_planner.cc
  src/plan/model_backend.cc
  src/plan/plan_checker.cc
  src/plan/planner.cc
  src/plan/planners.cc
  src/plan/planning_problem.cc
  src/plan/product_automaton.cc
  src/plan/task_generator.cc
  ${CMAKE_CURRENT_BINARY_DIR}/shipped_weights.cc
)
add_library(selp::plan ALIAS selp_plan)
target_include_directories(selp_plan PRIVATE src)
target_link_libraries(selp_plan PUBLIC selp_automata selp_domain
                                PRIVATE nlohmann_json::nlohmann_json)

add_library(selp_voting STATIC
  src/voting/equivalence_vote.cc
)
add_library(selp::voting ALIAS selp_voting)
target_link_libraries(selp_voting PUBLIC selp_automata)

# Natural language -> LTL: lifting/grounding and the embedded translator.
# The translator scorer's weights are compiled in from data/, like the
# planner's.
set(SELP_TRANSLATOR_WEIGHTS_FILE ${PROJECT_SOURCE_DIR}/data/translator_weights.json)
set(SELP_TRANSLATOR_WEIGHTS "")
if(EXISTS ${SELP_TRANSLATOR_WEIGHTS_FILE})
  file(READ ${SELP_TRANSLATOR_WEIGHTS_FILE} SELP_TRANSLATOR_WEIGHTS)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${SELP_TRANSLATOR_WEIGHTS_FILE})
endif()
configure_file(src/translate/shipped_translator_weights.cc.in
               ${CMAKE_CURRENT_BINARY_DIR}/shipped_translator_weights.cc @ONLY)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_library(selp_translate STATIC
  src/translate/embedded_translator.cc
  src/translate/grounding.cc
  src/translate/lexicon.cc
  src/translate/lifting.cc
  src/translate/model_translator.cc
  src/translate/reader.cc
  src/translate/scopes.cc
  src/translate/translator_scorer.cc
  ${CMAKE_CURRENT_BINARY_DIR}/shipped_translator_weights.cc
)
add_library(selp::translate ALIAS selp_translate)
target_include_directories(selp_translate PRIVATE src/translate)
target_link_libraries(selp_translate PUBLIC selp_voting selp_domain selp_plan
                                     PRIVATE WordNet::WordNet Eigen3::Eigen
                                             nlohmann_json::nlohmann_json)

# Everything in core/, for consumers that want the whole library.
add_library(selp_core INTERFACE)
add_library(selp::core ALIAS selp_core)
target_link_libraries(selp_core INTERFACE selp_voting selp_plan selp_translate)

# Automaton pictures: the only library that links Graphviz.
add_library(selp_draw STATIC
  src/draw/automaton_svg.cc
)
add_library(selp::draw ALIAS selp_draw)
target_link_libraries(selp_draw PUBLIC selp_automata
                      PRIVATE PkgConfig::GRAPHVIZ ${GRAPHVIZ_PLUGIN_DOT}
                              ${GRAPHVIZ_PLUGIN_CORE})
