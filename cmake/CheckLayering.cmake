# CheckLayering.cmake — fails when an #include points up the room order.
#
# Tessera's rooms (top-level directories of libraries), from the bottom up;
# a room includes headers of its own and of rooms below it only:
#   cli -> raster -> shading -> image -> compare -> scenes -> reference -> glsl -> suite -> app
# (the README's "Architecture" and docs/architecture.md draw the same order;
# each room's CMakeLists.txt links only rooms below it). Tests follow their
# room: tests/<room>/ may include rooms up to <room> and tests/; tests/support
# sits at raster's level. bench/, fuzz/, examples/ and the other test folders
# stand above every room; runners/ includes no room at all (below).
#
# Run as a script (ctest runs it, tests/CMakeLists.txt):
#   cmake -DSOURCE_DIR=<repo> [-DEXTRA_FILE=<file> -DEXTRA_ROOM=<room>] -P CheckLayering.cmake
# EXTRA_FILE is checked as if it lay in EXTRA_ROOM (the test that a planted
# upward include is caught). Prints every upward include, then fails.
cmake_minimum_required(VERSION 3.22)

set(rooms cli raster shading image compare scenes reference glsl suite app)

if(NOT DEFINED SOURCE_DIR)
  message(FATAL_ERROR "CheckLayering.cmake: pass -DSOURCE_DIR=<repository root>")
endif()

# The rank of `room` in the order above, or -1 if it is not a room.
function(room_rank room out)
  list(FIND rooms "${room}" rank)
  set(${out} ${rank} PARENT_SCOPE)
endfunction()

set(violations "")

# Checks one file that may include rooms up to rank `limit` (and, where
# `tests_allowed`, tests/). Appends "file: include" to `violations`.
function(check_file file limit tests_allowed)
  file(STRINGS "${file}" lines REGEX "^[ \t]*#[ \t]*include[ \t]*\"[A-Za-z0-9_]+/")
  foreach(line IN LISTS lines)
    string(REGEX MATCH "\"([A-Za-z0-9_]+)/[^\"]*\"" quoted "${line}")
    set(target_dir "${CMAKE_MATCH_1}")
    room_rank("${target_dir}" rank)
    if(rank GREATER -1)
      if(rank GREATER limit)
        list(APPEND violations "${file}: ${quoted}")
      endif()
    elseif(NOT (target_dir STREQUAL "tests" AND tests_allowed))
      list(APPEND violations "${file}: ${quoted} (not a room below it)")
    endif()
  endforeach()
  set(violations "${violations}" PARENT_SCOPE)
endfunction()

foreach(room IN LISTS rooms)
  room_rank(${room} rank)
  file(GLOB_RECURSE sources "${SOURCE_DIR}/${room}/*.h" "${SOURCE_DIR}/${room}/*.cpp")
  foreach(file IN LISTS sources)
    check_file("${file}" ${rank} FALSE)
  endforeach()
  file(GLOB_RECURSE tests "${SOURCE_DIR}/tests/${room}/*.h" "${SOURCE_DIR}/tests/${room}/*.cpp")
  foreach(file IN LISTS tests)
    check_file("${file}" ${rank} TRUE)
  endforeach()
endforeach()
room_rank(raster support_rank)
file(GLOB_RECURSE support "${SOURCE_DIR}/tests/support/*.h" "${SOURCE_DIR}/tests/support/*.cpp")
foreach(file IN LISTS support)
  check_file("${file}" ${support_rank} TRUE)
endforeach()

# runners/ (tessera-gl, tessera-vk, the minimal host) stand outside the
# rooms: they are what a GPU-backend author copies, and read only the files
# `tessera glsl` writes. They include no room's header at all.
file(GLOB_RECURSE runner_sources "${SOURCE_DIR}/runners/*.h" "${SOURCE_DIR}/runners/*.cpp")
foreach(file IN LISTS runner_sources)
  file(STRINGS "${file}" lines REGEX "^[ \t]*#[ \t]*include[ \t]*\"[A-Za-z0-9_]+/")
  foreach(line IN LISTS lines)
    string(REGEX MATCH "\"([A-Za-z0-9_]+)/[^\"]*\"" quoted "${line}")
    room_rank("${CMAKE_MATCH_1}" rank)
    if(rank GREATER -1)
      list(APPEND violations "${file}: ${quoted} (runners/ include no Tessera header)")
    endif()
  endforeach()
endforeach()

if(DEFINED EXTRA_FILE)
  room_rank("${EXTRA_ROOM}" extra_rank)
  if(extra_rank EQUAL -1)
    message(FATAL_ERROR "CheckLayering.cmake: EXTRA_ROOM '${EXTRA_ROOM}' is not a room")
  endif()
  check_file("${EXTRA_FILE}" ${extra_rank} FALSE)
endif()

if(violations)
  list(JOIN violations "\n  " listed)
  message(FATAL_ERROR "#include pointing up the room order (${rooms}):\n  ${listed}")
endif()
message(STATUS "layering: every #include points down the room order")
