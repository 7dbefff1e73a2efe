# Bundles schemas/openapi.json into one self-contained document and embeds it
# in a C++ source file, for selpd's GET /openapi.json. Run as a script:
#
#   cmake -DSCHEMA_DIR=<schemas/> -DVERSION=<x.y.z> -DOUTPUT_JSON=<file>
#         -DOUTPUT_CC=<file> -P SelpBundleOpenApi.cmake
#
# In the source document, every components/schemas entry is {"$ref":
# "<name>.schema.json"} and request examples may be {"externalValue":
# "<path relative to schemas/>"}. The bundle replaces each such entry by the
# schema file itself (without "$schema"; its "#/$defs/..." and
# "<file>[#...]" references rewritten to "#/components/schemas/<Name>..."),
# each externalValue by "value": <the file's JSON>, and sets info/version.
# tests/schemas/contract_test.py applies the same rewriting to check that the
# served document matches the files.
cmake_minimum_required(VERSION 3.25)

foreach(var SCHEMA_DIR VERSION OUTPUT_JSON OUTPUT_CC)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "SelpBundleOpenApi.cmake: -D${var}=... is required")
  endif()
endforeach()

file(READ "${SCHEMA_DIR}/openapi.json" doc)

# Examples: "externalValue": "<path>" -> "value": <contents of the file>.
string(REGEX MATCHALL "\"externalValue\"[ \t\r\n]*:[ \t\r\n]*\"[^\"]*\"" externals
       "${doc}")
list(REMOVE_DUPLICATES externals)
foreach(external IN LISTS externals)
  string(REGEX REPLACE "^.*:[ \t\r\n]*\"([^\"]*)\"$" "\\1" path "${external}")
  file(READ "${SCHEMA_DIR}/${path}" example)
  string(JSON type ERROR_VARIABLE error TYPE "${example}")
  if(error)
    message(FATAL_ERROR "${path} is not valid JSON: ${error}")
  endif()
  string(STRIP "${example}" example)
  string(REPLACE "${external}" "\"value\": ${example}" doc "${doc}")
endforeach()

# The schema files named by components/schemas, and their component names.
string(JSON count LENGTH "${doc}" components schemas)
set(files "")
set(names "")
math(EXPR last "${count} - 1")
foreach(i RANGE ${last})
  string(JSON name MEMBER "${doc}" components schemas ${i})
  string(JSON file ERROR_VARIABLE error GET "${doc}" components schemas
         ${name} "$ref")
  if(NOT error AND file MATCHES "\\.schema\\.json$")
    list(APPEND files "${file}")
    list(APPEND names "${name}")
  endif()
endforeach()

list(LENGTH files file_count)
math(EXPR last "${file_count} - 1")
foreach(i RANGE ${last})
  list(GET files ${i} file)
  list(GET names ${i} name)
  file(READ "${SCHEMA_DIR}/${file}" schema)
  string(JSON schema ERROR_VARIABLE error REMOVE "${schema}" "$schema")
  if(error)
    message(FATAL_ERROR "${file}: ${error}")
  endif()
  string(REPLACE "\"#/$defs/" "\"#/components/schemas/${name}/$defs/" schema
         "${schema}")
  string(REPLACE "\"#\"" "\"#/components/schemas/${name}\"" schema
         "${schema}")
  foreach(j RANGE ${last})
    list(GET files ${j} other_file)
    list(GET names ${j} other_name)
    string(REPLACE "\"${other_file}#/" "\"#/components/schemas/${other_name}/"
                   schema "${schema}")
    string(REPLACE "\"${other_file}\"" "\"#/components/schemas/${other_name}\""
                   schema "${schema}")
  endforeach()
  string(JSON doc SET "${doc}" components schemas ${name} "${schema}")
endforeach()

string(JSON doc SET "${doc}" info version "\"${VERSION}\"")

if(doc MATCHES "\\.schema\\.json[\"#]")
  message(FATAL_ERROR "openapi.json: a reference to a schema file is left "
                      "after bundling (is the file listed in components?)")
endif()
if(doc MATCHES "\\)selp_openapi\"")
  message(FATAL_ERROR "openapi.json contains the raw-string delimiter")
endif()

file(WRITE "${OUTPUT_JSON}" "${doc}\n")
file(WRITE "${OUTPUT_CC}"
     "// Generated from schemas/ by cmake/SelpBundleOpenApi.cmake: do not edit.\n"
     "#include \"openapi_document.h\"\n\n"
     "namespace selp::server::internal {\n\n"
     "std::string_view OpenApiDocument() {\n"
     "  return R\"selp_openapi(${doc})selp_openapi\";\n"
     "}\n\n"
     "}  // namespace selp::server::internal\n")
