# Fails when a server layer includes a layer above it (README, "Code"):
#   runtime ← session ← sweep ← codec ← http ← cli, and only http/httplib_include.hpp includes
# httplib.h; and when a header of the core library (include/quadlab) includes a threading header.
# Run as: cmake -DSERVER=<repo>/server -DINCLUDE=<repo>/include -P check_layers.cmake
set(layers runtime session sweep codec http cli)
set(failures "")

# The header names of each layer (headers are included by name, without a folder).
foreach(layer IN LISTS layers)
  file(GLOB headers RELATIVE ${SERVER}/${layer} ${SERVER}/${layer}/*.hpp)
  set(headers_${layer} ${headers})
endforeach()

# Each of `sources` that includes a header matching `pattern` is a failure.
function(forbid_in sources pattern why)
  foreach(source IN LISTS sources)
    file(STRINGS ${source} hits REGEX "^[ \t]*#[ \t]*include[ \t]*[<\"](${pattern})[>\"]")
    if(hits)
      list(APPEND failures "${source}: ${hits} (${why})")
      set(failures ${failures} PARENT_SCOPE)
    endif()
  endforeach()
endfunction()

function(forbid layer pattern why)
  file(GLOB sources ${SERVER}/${layer}/*.hpp ${SERVER}/${layer}/*.cpp)
  forbid_in("${sources}" "${pattern}" "${why}")
  set(failures ${failures} PARENT_SCOPE)
endfunction()

# Each layer may not include the headers of the layers above it.
set(above "")
list(REVERSE layers)
foreach(layer IN LISTS layers)
  if(above)
    string(REPLACE "." "\\." alternatives "${above}")
    string(REPLACE ";" "|" alternatives "${alternatives}")
    forbid(${layer} "${alternatives}" "a header of a layer above ${layer}")
  endif()
  list(APPEND above ${headers_${layer}})
endforeach()

# The runtime layer includes the standard library, Eigen, the core library and itself, nothing else.
file(GLOB runtime_sources ${SERVER}/runtime/*.hpp ${SERVER}/runtime/*.cpp)
string(REPLACE "." "\\." runtime_headers "${headers_runtime}")
string(REPLACE ";" "|" runtime_headers "${runtime_headers}")
foreach(source IN LISTS runtime_sources)
  file(STRINGS ${source} includes REGEX "^[ \t]*#[ \t]*include")
  foreach(line IN LISTS includes)
    if(NOT line MATCHES "^[ \t]*#[ \t]*include[ \t]*(<[a-z_]+>|<Eigen/[A-Za-z]+>|\"quadlab/[a-z_]+\\.hpp\"|\"(${runtime_headers})\")")
      list(APPEND failures "${source}: ${line} (the runtime layer is std, Eigen and the core library only)")
    endif()
  endforeach()
endforeach()

forbid(session "nlohmann/[^>\"]*|httplib\\.h|CLI/[^>\"]*" "the session layer is core and threads only")
forbid(sweep "nlohmann/[^>\"]*|httplib\\.h|CLI/[^>\"]*" "the sweep layer is core and threads only")
forbid(codec "httplib\\.h|CLI/[^>\"]*" "the codec layer knows no HTTP")
file(GLOB http_sources ${SERVER}/http/*.hpp ${SERVER}/http/*.cpp)
foreach(source IN LISTS http_sources)
  get_filename_component(name ${source} NAME)
  if(NOT name STREQUAL "httplib_include.hpp")
    file(STRINGS ${source} hits REGEX "^[ \t]*#[ \t]*include[ \t]*<httplib\\.h>")
    if(hits)
      list(APPEND failures "${source}: includes <httplib.h> (use httplib_include.hpp: it owns the include order)")
    endif()
  endif()
endforeach()

# The top level holds main.cpp, CMakeLists.txt and the layers' folders only.
file(GLOB top RELATIVE ${SERVER} ${SERVER}/*)
list(REMOVE_ITEM top main.cpp CMakeLists.txt runtime session sweep codec http cli)
if(top)
  list(APPEND failures "server/ has files outside the layers: ${top}")
endif()

# The core library stays free of threads: the server layers bring them.
file(GLOB_RECURSE core_headers ${INCLUDE}/quadlab/*.hpp)
if(NOT core_headers)
  list(APPEND failures "no headers under ${INCLUDE}/quadlab (pass -DINCLUDE=<repo>/include)")
endif()
forbid_in("${core_headers}" "thread|mutex|condition_variable|atomic|future" "the core library has no threads")

if(failures)
  list(JOIN failures "\n  " report)
  message(FATAL_ERROR "layering violations:\n  ${report}")
endif()
message(STATUS "server layers: runtime ← session ← sweep ← codec ← http ← cli, no include upward; include/quadlab has no threads")
