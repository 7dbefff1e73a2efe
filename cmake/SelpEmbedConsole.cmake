# Compiles the web console's static files into a C++ source (run with
# cmake -P). The examples of data/examples named in EXAMPLES are served
# together as one JSON object, keyed by file name without ".json".
#
#   -DCONSOLE_DIR=server/console -DEXAMPLE_DIR=data/examples
#   -DEXAMPLES=plan_drone_language;... -DOUTPUT_CC=console_files.cc

set(delimiter "selp_console")

# The served files: URL path, media type (served as UTF-8), file.
set(entries
  "/|text/html|${CONSOLE_DIR}/index.html"
  "/console/console.css|text/css|${CONSOLE_DIR}/console.css"
  "/console/console.js|text/javascript|${CONSOLE_DIR}/console.js")

set(examples "{")
set(separator "")
foreach(name IN LISTS EXAMPLES)
  file(READ "${EXAMPLE_DIR}/${name}.json" text)
  string(JSON type ERROR_VARIABLE error TYPE "${text}")
  if(error OR NOT type STREQUAL "OBJECT")
    message(FATAL_ERROR "${name}.json is not a JSON object: ${error}")
  endif()
  string(APPEND examples "${separator}\n\"${name}\": ${text}")
  set(separator ",")
endforeach()
string(APPEND examples "}\n")

set(body "")
function(add_file path type text)
  string(FIND "${text}" ")${delimiter}\"" found)
  if(NOT found EQUAL -1)
    message(FATAL_ERROR "${path} contains the raw-string delimiter")
  endif()
  string(APPEND body
         "      {\"${path}\", \"${type}\", R\"${delimiter}(${text})${delimiter}\"},\n")
  set(body "${body}" PARENT_SCOPE)
endfunction()
foreach(entry IN LISTS entries)
  string(REPLACE "|" ";" parts "${entry}")
  list(GET parts 0 path)
  list(GET parts 1 type)
  list(GET parts 2 file)
  file(READ "${file}" text)
  add_file("${path}" "${type}" "${text}")
endforeach()
add_file("/console/examples.json" "application/json" "${examples}")

file(WRITE "${OUTPUT_CC}.tmp"
     "// Generated from server/console/ and data/examples/ by\n"
     "// cmake/SelpEmbedConsole.cmake: do not edit.\n"
     "#include \"console_files.h\"\n\n"
     "namespace selp::server::internal {\n\n"
     "const std::vector<ConsoleFile>& ConsoleFiles() {\n"
     "  static const std::vector<ConsoleFile> files = {\n"
     "${body}"
     "  };\n"
     "  return files;\n"
     "}\n\n"
     "}  // namespace selp::server::internal\n")
file(COPY_FILE "${OUTPUT_CC}.tmp" "${OUTPUT_CC}" ONLY_IF_DIFFERENT)
file(REMOVE "${OUTPUT_CC}.tmp")
